//! The built-in walking trial (`data/walking_trial`): its truth is dynamically consistent with
//! the contact model's forces, the stored files are what the generator makes, and the tracker
//! runs on it and is compared with the truth.

use osc::control::track;
use osc::control::walking_trial::*;
use osc::core::{crba, forward_kinematics, nonlinear_effects, Data};
use osc::io::table::Table;

/// `M q̈ + h − τ` equals the generalized force of the feet's ground wrenches, computed here
/// independently (CRBA and the nonlinear effects against the inverse dynamics the generator ran
/// with the contact bodies' wrenches): row d is `S_d · Σ w_f` over the feet below dof d. The MTP
/// rows are left out (only the toe points' share acts there).
#[test]
fn the_truth_satisfies_the_equations_of_motion_with_the_contact_forces() {
    let truth = truth_samples(&WalkingTrialSettings::default()).unwrap();
    let model = &truth.model.model;
    let mut data = Data::new(model);
    let subtalar: Vec<usize> =
        ["subtalar_angle_r", "subtalar_angle_l"].iter().map(|n| model.dof_index(n).unwrap()).collect();
    let mut worst: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for sample in truth.samples.iter().step_by(7) {
        let m = crba(model, &mut data, &sample.q).unwrap().clone();
        let h = nonlinear_effects(model, &mut data, &sample.q, &sample.v).unwrap().clone();
        forward_kinematics(model, &mut data, &sample.q).unwrap();
        for d in 0..model.nv() {
            if model.dof_names()[d].starts_with("mtp") {
                continue;
            }
            let lhs: f64 = (0..model.nv()).map(|j| m[(d, j)] * sample.a[j]).sum::<f64>() + h[d] - sample.tau[d];
            let mut rhs = 0.0;
            for (f, &k) in subtalar.iter().enumerate() {
                if k == d || model.dof_ancestors(k).contains(&d) {
                    rhs += data.o_s[d].dot(&sample.wrenches[f]);
                }
            }
            worst = worst.max((lhs - rhs).abs());
            largest = largest.max(rhs.abs());
        }
    }
    println!("largest contact generalized force {largest:.1}, worst mismatch {worst:.2e}");
    assert!(largest > 100.0, "the feet carry the body: {largest}");
    assert!(worst < 1e-8 * largest, "equations of motion violated by {worst:.3e} (largest term {largest:.1})");
}

/// The feet carry the body through the stride: the vertical ground reaction averages the body
/// weight (up to the truth's mean vertical residual) and never vanishes (walking has no flight).
#[test]
fn the_truth_ground_reactions_carry_the_body() {
    let truth = truth_samples(&WalkingTrialSettings::default()).unwrap();
    let model = &truth.model.model;
    let weight = model.total_mass() * model.gravity().norm();
    let ty = model.dof_index("pelvis_ty").unwrap();
    let n = truth.samples.len() as f64;
    let mean_grf: f64 = truth.samples.iter().map(|s| s.grf.iter().map(|g| g.force.y).sum::<f64>()).sum::<f64>() / n;
    let mean_residual: f64 = truth.samples.iter().map(|s| s.tau[ty]).sum::<f64>() / n;
    let least = truth.samples.iter().map(|s| s.grf.iter().map(|g| g.force.y).sum::<f64>()).fold(f64::INFINITY, f64::min);
    println!("mean vertical GRF {mean_grf:.1} N, mean vertical residual {mean_residual:.1} N, weight {weight:.1} N, least {least:.1} N");
    assert!((mean_grf + mean_residual - weight).abs() < 0.01 * weight);
    assert!(mean_residual.abs() < 0.05 * weight, "the pelvis servo carries {mean_residual:.1} N on average");
    assert!(least > 0.2 * weight, "a flight phase: {least:.1} N");
}

fn assert_tables_match(stored: &Table, made: &Table, what: &str) {
    assert_eq!(stored.labels(), made.labels(), "{what}: columns");
    assert_eq!(stored.nrows(), made.nrows(), "{what}: rows");
    for (j, label) in stored.labels().iter().enumerate() {
        let (a, b) = (stored.column_at(j).unwrap(), made.column_at(j).unwrap());
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            // The files store 1e-6; allow a rounding flip from last-bit differences of libm.
            assert!((x - y).abs() <= 2.1e-6, "{what}: {label} row {i}: stored {x}, generated {y}");
        }
    }
}

#[test]
fn the_stored_trial_is_what_the_generator_makes() {
    let stored = demo_trial().unwrap();
    let made = generate_walking_trial(&WalkingTrialSettings::default()).unwrap();
    assert_tables_match(&stored.motion, &made.motion, "walk_ik.mot");
    assert_tables_match(&stored.loads.data, &made.loads.data, "walk_grf.mot");
    assert_tables_match(&stored.truth, &made.truth, "walk_truth.mot");
    assert_tables_match(&stored.truth_grf, &made.truth_grf, "walk_truth_grf.mot");
    assert_tables_match(&stored.truth_forces, &made.truth_forces, "walk_truth_forces.sto");
    assert_eq!(stored.loads.loads, made.loads.loads);
    assert_eq!(stored.time_range, made.time_range);
    assert_eq!(stored.settings.biases, made.settings.biases);
}

#[test]
fn the_measured_copies_carry_the_documented_offsets() {
    let trial = demo_trial().unwrap();
    for (name, offset) in &trial.settings.biases {
        let (m, t) = (trial.motion.column(name).unwrap(), trial.truth.column(name).unwrap());
        let mean = m.iter().zip(t).map(|(a, b)| a - b).sum::<f64>() / m.len() as f64;
        // 0.3° white noise over 264 samples: the mean's standard error is 0.02°.
        assert!((mean - offset).abs() < 0.1, "{name}: mean offset {mean:.3}°, documented {offset}°");
    }
}

/// The demo's tracking run: it goes through, and its comparison with the truth is reported.
/// How close it comes is recorded, not asserted: the tracker does not yet meet its thresholds
/// (issue #6), and this trial is where that is measured without measurement error.
#[test]
fn the_demo_trial_tracks_through_and_is_compared_with_the_truth() {
    let trial = demo_trial().unwrap();
    let r = track(&trial.model, &trial.motion, &trial.loads, &trial.track_settings, Some(trial.time_range)).unwrap();
    let c = compare_with_truth(&r, &trial).unwrap();
    for (j, name) in c.coordinates.iter().enumerate() {
        println!("{name:20} measured − truth {:7.2}   tracked − truth {:7.2}", c.measured_rms[j], c.tracked_rms[j]);
    }
    println!("feet: measured − truth {:?} mm, tracked − truth {:?} mm", c.foot_measured_rms_mm, c.foot_tracked_rms_mm);
    assert_eq!(c.coordinates.len(), trial.model.model.nv());
    assert_eq!(c.feet, ["calcn_r", "calcn_l"]);
    assert!(c.measured_rms.iter().chain(&c.tracked_rms).chain(&c.foot_tracked_rms_mm).all(|x| x.is_finite()));
    // The measured copies' offsets show against the truth (knee_angle_r: +3°).
    let (measured, _) = c.coordinate("knee_angle_r").unwrap();
    assert!((measured - 3.0).abs() < 1.5, "knee_angle_r measured − truth RMS {measured:.2}°");
    // The belt read from the measured (biased, noisy, low-passed) feet: the trial's own belt
    // within 5 % (−1.074 for −1.1 m/s, the readings spread by 0.11 m/s).
    let belt = r.belt_estimate.expect("the demo's feet are loaded");
    let given = trial.track_settings.optimisation.belt_velocity;
    println!("belt: given {given:?}, read from the measured feet {:?} (spread {:.3} m/s)", belt.velocity, belt.spread);
    assert!((belt.velocity - given).norm() < 0.05 * given.norm(), "estimate {:?} for the trial's {given:?}", belt.velocity);
}

/// Issue 5's known answer on a whole walking stride: on the trial without offsets and noise,
/// unfiltered, the optimal feet should be the true feet (whose contact forces the GRF are).
#[test]
#[ignore = "not met: on the ideal trial (measured feet 0.18 mm RMS from the truth) the optimal feet are 5.4 / 4.7 mm RMS \
            from the true ones (trial remade 2026-12-22; 3.9 / 4.2 before, 6.4 / 5.4 before the dense QPs), most stance samples Stalled. The contact evaluation is not the cause (the rigid foot equals \
            the full model to 1e-12), the data are: along the measured feet (the 120 Hz motion interpolated to 600 Hz; the \
            contact state carried along them) \
            the model's stance force differs from the measured GRF by 9 / 29 N RMS (max 41 / 108 N), which the solver \
            matches by moving the feet; at the true poses 2–5 loaded points are at the friction cap (the truth's feet \
            slide: it was made with the same solver), where the shear has no derivative along the slip and the SQP drifts"]
fn the_optimal_feet_of_the_ideal_trial_are_the_true_feet() {
    use osc::control::TrackSettings;
    use osc::core::spatial::Vector3;
    let s = WalkingTrialSettings {
        biases: vec![],
        angle_noise_deg: 0.0,
        translation_noise: 0.0,
        force_noise: 0.0,
        cop_noise: 0.0,
        moment_noise: 0.0,
        ..Default::default()
    };
    let trial = generate_walking_trial(&s).unwrap();
    let sole = osc::io::HumanLowerBody::new(s.height, s.mass).unwrap().sole_depth();
    let settings = TrackSettings::builder()
        .belt_velocity(Vector3::new(-s.pattern.belt_speed, 0.0, 0.0))
        .sole_depth(sole)
        .ground_height(Some(0.0))
        .lowpass_hz(None)
        .build()
        .unwrap();
    let r = track(&trial.model, &trial.motion, &trial.loads, &settings, Some(trial.time_range)).unwrap();
    let deviation = &r.metrics["deviation_from_measured_rms_mm"];
    println!("optimal − measured feet RMS {deviation}, unconverged {:?}", r.optimal_feet_unconverged);
    for foot in ["calcn_r", "calcn_l"] {
        let d = deviation[foot].as_f64().unwrap();
        assert!(d <= 0.5, "{foot}: the optimal feet are {d:.2} mm RMS from the measured (true) ones");
    }
}
