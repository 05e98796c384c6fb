//! The checked simulation step (`osc::control::step_control`): the linearisation check of the
//! contact's normal forces, and the built-in trial, whose left push-off the default step cannot
//! take in one piece (no shared data needed).

#[path = "track_support/mod.rs"]
mod track_support;

use osc::control::step_control::StepStart;
use osc::control::walking_trial::demo_trial;
use osc::control::{track, StepReference};
use std::sync::OnceLock;
use track_support::StepCase;

/// The built-in trial tracked at its settings, once for the file.
fn demo() -> &'static (osc::control::walking_trial::WalkingTrial, osc::control::TrackingResult) {
    static RUN: OnceLock<(osc::control::walking_trial::WalkingTrial, osc::control::TrackingResult)> = OnceLock::new();
    RUN.get_or_init(|| {
        let trial = demo_trial().unwrap();
        let r = track(&trial.model, &trial.motion, &trial.loads, &trial.track_settings, Some(trial.time_range)).unwrap();
        (trial, r)
    })
}

/// Observes `(q, v)` with the case's reference.
fn observe(case: &mut StepCase, model: &osc::core::Model, q: &[f64], v: &[f64]) {
    let r = StepReference { targets: &case.targets, expected: &case.expected, q: &case.q_ref, v: &case.zeros, a: &case.zeros };
    case.sim.observe(model, &mut case.data, case.time, q, v, &r).unwrap();
}

/// In mid-stance, sinking the body by 1.5 mm (what a point does in one step at push-off when the
/// step oscillates) leaves the exponential law's linearisation far behind; 1 µm does not; and a
/// restored start is the saved one.
#[test]
fn the_check_tells_a_millimetre_step_from_a_micrometre_one() {
    let (trial, r) = demo();
    let model = &trial.model.model;
    let mut case = StepCase::new(model, r, &trial.track_settings, 1.35);
    let (q0, v0) = (case.q.clone(), case.v.clone());
    observe(&mut case, model, &q0, &v0);
    let loaded: f64 = case.sim.contact_output.points.iter().map(|p| p.force.normal).sum();
    assert!(loaded > 300.0, "a foot in stance at {} s ({loaded} N)", case.time);
    let mut start = StepStart::new(&case.sim, &q0, &v0);
    start.save(&case.sim, &q0, &v0);
    let ty = model.dof_names().iter().position(|n| n == "pelvis_ty").unwrap();
    let mut errors = Vec::new();
    for sink in [1e-6, 1.5e-3] {
        let mut q = q0.clone();
        q[ty] -= sink;
        observe(&mut case, model, &q, &v0);
        errors.push(start.linearisation_error(&case.sim));
    }
    println!("linearisation error after sinking 1 µm / 1.5 mm: {errors:?}");
    assert!(errors[0] < 1e-3, "1 µm: {}", errors[0]);
    assert!(errors[1] > case.sim.settings.linearisation_tolerance, "1.5 mm: {}", errors[1]);
    // Restore after a step moved everything.
    let (mut q, mut v) = (q0.clone(), v0.clone());
    let saved_state = case.sim.contact_state.clone();
    case.step(model, &mut q, &mut v).unwrap();
    assert_ne!(q, q0);
    start.restore(&mut case.sim, &mut q, &mut v);
    assert_eq!((&q, &v), (&q0, &v0));
    assert_eq!(case.sim.contact_state.points, saved_state.points);
}

/// The built-in trial's left push-off needs halved steps (the default step alone diverged there
/// by a period-two oscillation of the toe points' forces, 2026-12-22); they are counted in the
/// result and its metrics.
#[test]
fn the_built_in_trial_tracks_through_with_halved_steps() {
    let (_, r) = demo();
    println!("halved steps: {}", r.halved_steps);
    assert!(r.halved_steps > 0);
    assert_eq!(r.metrics["halved_steps"].as_u64(), Some(r.halved_steps as u64));
}

/// Where the check holds (mid-stance of the right foot, swing of the left) the checked loop is
/// the plain one, bit for bit: the same run with halving off gives the same motion.
#[test]
fn where_no_step_is_halved_the_loop_is_the_plain_one() {
    let (trial, _) = demo();
    let range = (1.25, 1.45);
    let checked = track(&trial.model, &trial.motion, &trial.loads, &trial.track_settings, Some(range)).unwrap();
    let mut s = trial.track_settings.clone();
    s.simulation.max_halvings = 0;
    let plain = track(&trial.model, &trial.motion, &trial.loads, &s, Some(range)).unwrap();
    assert_eq!((checked.halved_steps, plain.halved_steps), (0, 0));
    assert_eq!(checked.q, plain.q);
    assert_eq!(checked.tau, plain.tau);
    assert_eq!(checked.residuals, plain.residuals);
}

/// A loop that has no step starts for the level it is asked to step at gets an error, not a
/// panic (the starts are the caller's: one per halving level).
#[test]
fn a_checked_step_without_its_start_is_an_error() {
    struct Idle<'a>(&'a mut osc::control::Simulator);
    impl osc::control::step_control::SteppedLoop for Idle<'_> {
        fn observe_at(&mut self, _: f64, _: &[f64], _: &[f64]) -> Result<(), osc::control::ControlError> {
            Ok(())
        }
        fn advance_by(&mut self, _: f64, _: f64, _: &mut [f64], _: &mut [f64]) -> Result<(), osc::control::ControlError> {
            Ok(())
        }
        fn simulator(&mut self) -> &mut osc::control::Simulator {
            self.0
        }
    }
    let (trial, r) = demo();
    let model = &trial.model.model;
    let mut case = StepCase::new(model, r, &trial.track_settings, 1.35);
    let (mut q, mut v) = (case.q.clone(), case.v.clone());
    let mut lp = Idle(&mut case.sim);
    let e = osc::control::step_control::checked_step(&mut lp, &mut [], 0, (1.35, 1.36), 0.01, &mut q, &mut v).unwrap_err();
    assert!(e.to_string().contains("halving level 0 with 0 step starts"), "{e}");
}
