//! `parallel`: the work split over two threads (each foot's optimal trajectory solved, refined
//! and differentiated on its own; the measured feet's kinematics and the filter's coordinates
//! in two halves; the inverse dynamics and the reference's GRF beside the simulation) gives the sequential results bit for
//! bit, since the parts do not read each other. The built-in trial, no shared data needed.

use osc::control::walking_trial::demo_trial;
use osc::control::{track, TrackingResult};
use osc::opt::Refinement;

fn tracked(parallel: bool, refine: bool) -> TrackingResult {
    let trial = demo_trial().unwrap();
    let mut settings = trial.track_settings.clone();
    settings.optimisation.parallel = parallel;
    if refine {
        settings.optimisation.refinement = Some(Refinement::default());
    }
    track(&trial.model, &trial.motion, &trial.loads, &settings, Some(trial.time_range)).unwrap()
}

/// The metrics without their wall times (the only thing threads may change).
fn metrics_without_wall_time(r: &TrackingResult) -> serde_json::Value {
    let mut m = r.metrics.clone();
    m.as_object_mut().unwrap().remove("wall_time_s");
    m
}

fn assert_identical(a: &TrackingResult, b: &TrackingResult) {
    assert_eq!(a.q, b.q, "simulated coordinates");
    assert_eq!(a.tau, b.tau, "applied generalised forces");
    assert_eq!(a.residuals, b.residuals, "residuals");
    for (fa, fb) in a.feet.iter().zip(&b.feet) {
        assert_eq!(fa.measured, fb.measured, "{}: measured poses", fa.body);
        assert_eq!(fa.optimal, fb.optimal, "{}: optimal poses", fa.body);
        assert_eq!(fa.simulated, fb.simulated, "{}: simulated poses", fa.body);
        assert_eq!(fa.grf_reference, fb.grf_reference, "{}: the reference's GRF", fa.body);
    }
    assert_eq!(a.optimal_feet_unconverged, b.optimal_feet_unconverged);
    assert_eq!(a.inverse_dynamics, b.inverse_dynamics, "inverse dynamics");
    assert_eq!(metrics_without_wall_time(a), metrics_without_wall_time(b));
}

#[test]
fn two_threads_give_the_sequential_results() {
    let (on, off) = (tracked(true, false), tracked(false, false));
    assert_eq!(on.metrics["settings"]["parallel"], true);
    assert_eq!(off.metrics["settings"]["parallel"], false);
    let mut on = on;
    on.metrics["settings"]["parallel"] = false.into();
    assert_identical(&on, &off);
}

#[test]
fn two_threads_give_the_sequential_refinement() {
    let (mut on, off) = (tracked(true, true), tracked(false, true));
    assert!(on.metrics["settings"]["optimal_feet_refinement"].is_object());
    on.metrics["settings"]["parallel"] = false.into();
    assert_identical(&on, &off);
}
