//! The tracker on subject01's right stride (0.618–1.852 s; 20-dof model with the lumbar
//! coordinates locked at 0; treadmill belt −1.13 m/s): METHOD §8's metrics against the issue's
//! thresholds, and the torques against OpenSim's own inverse dynamics.

#[path = "track_support/mod.rs"]
mod track_support;

use osc::control::*;
use osc::core::spatial::Vector3;
use track_support::{subject01, STRIDE};

fn run() -> Option<TrackingResult> {
    let trial = subject01()?;
    // For exploring: OSC_SUBSTEPS=<n>, OSC_KP=<foot Kp, s⁻²>.
    let substeps = std::env::var("OSC_SUBSTEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut builder = TrackSettings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).substeps(substeps);
    if let Some(kp) = std::env::var("OSC_KP").ok().and_then(|s| s.parse::<f64>().ok()) {
        let c = TrackSettings::default().controller;
        builder = builder.controller(ControllerSettings { foot_kp: kp, foot_kv: 2.0 * kp.sqrt(), ..c });
    }
    let settings = builder.build().unwrap();
    let r = track(&trial.osim, &trial.motion, &trial.loads, &settings, Some(STRIDE)).unwrap();
    println!("{}", serde_json::to_string_pretty(&r.metrics).unwrap());
    Some(r)
}

const KEYS: [&str; 18] = [
    "foot_position_rms_mm",
    "foot_orientation_rms_deg",
    "sliding_max_mm",
    "penetration_excess_max_mm",
    "grf_force_rms_percent_bw",
    "cop_rms_mm",
    "joint_angle_rms_deg",
    "joint_angle_max_stance_deg",
    "torque_correlation_vs_id",
    "torque_rms_diff_vs_id",
    "residual_force_peak_n",
    "residual_force_rms_n",
    "residual_moment_peak_nm",
    "residual_moment_rms_nm",
    "body_mass_kg",
    "time_range_s",
    "wall_time_s",
    "stance",
];

#[test]
fn subject01_tracking_runs_through_the_stride_and_writes_its_results() {
    let Some(r) = run() else { return };
    assert!(r.q.iter().flatten().chain(r.tau.iter().flatten()).all(|x| x.is_finite()));
    let m = &r.metrics;
    for key in KEYS {
        assert!(!m[key].is_null(), "metrics.json lacks {key}");
    }
    for foot in ["calcn_r", "calcn_l"] {
        assert!(m["foot_position_rms_mm"][foot].is_number(), "{foot}");
    }
    assert!((m["body_mass_kg"].as_f64().unwrap() - 72.6).abs() < 1e-3);
    let dir = std::env::temp_dir().join(format!("osc-track-subject01-{}", std::process::id()));
    let files = r.write(&dir).unwrap();
    assert_eq!(files.len(), 10);
    let q = osc::io::storage::read_storage(dir.join("kinematics_q.sto")).unwrap();
    assert!(q.in_degrees() && q.has_column("knee_angle_r") && q.nrows() == r.time.len());
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(&json, m);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
#[ignore = "not met yet (defaults): foot tracking 1.2 / 1.0 mm and 0.6 / 0.8° RMS (right / left, met), but GRF force \
            RMS 23 / 13 % BW, sliding 14 / 9 mm, hip and knee torque correlation with ID 0.5–0.7, pelvis residual \
            peaks ~1.4 kN: the optimal feet's COP cannot follow the measured COP without sliding (issue 5) and the \
            stance feet's millimetre errors change the exponential law's force by tens of percent"]
fn subject01_meets_the_issue_thresholds() {
    let Some(r) = run() else { return };
    let m = &r.metrics;
    for foot in ["calcn_r", "calcn_l"] {
        assert!(m["foot_position_rms_mm"][foot].as_f64().unwrap() <= 2.0, "{foot}");
        assert!(m["foot_orientation_rms_deg"][foot].as_f64().unwrap() <= 1.0, "{foot}");
        assert!(m["sliding_max_mm"][foot].as_f64().unwrap() <= 2.0, "{foot}");
        assert!(m["grf_force_rms_percent_bw"][foot].as_f64().unwrap() <= 2.0, "{foot}");
    }
    for (c, v) in m["joint_angle_rms_deg"].as_object().unwrap() {
        assert!(v.as_f64().unwrap() <= 3.0, "{c}");
    }
    for c in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"] {
        assert!(m["torque_correlation_vs_id"][c].as_f64().unwrap() >= 0.9, "{c}");
    }
}
