//! The tracker on subject01's right stride (0.618–1.852 s; 20-dof model with the lumbar
//! coordinates locked at 0; treadmill belt −1.13 m/s): METHOD §8's metrics against the issue's
//! thresholds, and the torques against OpenSim's own inverse dynamics.

#[path = "contact_support/mod.rs"]
mod support;

use osc::control::*;
use osc::core::spatial::Vector3;
use osc::io::inverse_dynamics::AppliedLoads;
use support::shared_dir;

const STRIDE: (f64, f64) = (0.618, 1.852);

fn run() -> Option<TrackingResult> {
    let dir = shared_dir()?.join("data/opensim-gait2392");
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = osc::io::osim::load_osim(dir.join("subject01_simbody.osim"), &locks).unwrap();
    let ik = osc::io::storage::read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let (loads, data) = osc::io::external_loads::load_data(dir.join("subject01_walk1_grf.xml")).unwrap();
    // For exploring: OSC_SUBSTEPS=<n>, OSC_KP=<foot Kp, s⁻²>, OSC_EXPECTED=model, OSC_REF_WEIGHT=<W>,
    // OSC_DISTAL_KP=<N·m/rad>, OSC_PELVIS=<translation Kp N/m>,<rotation Kp N·m/rad>.
    let env = |k: &str| std::env::var(k).ok();
    let substeps = env("OSC_SUBSTEPS").and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut builder = TrackSettings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).substeps(substeps);
    let mut c = TrackSettings::default().controller;
    if let Some(kp) = env("OSC_KP").and_then(|s| s.parse::<f64>().ok()) {
        c = ControllerSettings { foot_kp: kp, foot_kv: 2.0 * kp.sqrt(), ..c };
    }
    if let Some(v) = env("OSC_PELVIS") {
        let g: Vec<f64> = v.split(',').map(|x| x.parse().unwrap()).collect();
        for (n, kp, m) in [("pelvis_tx", g[0], 72.6), ("pelvis_ty", g[0], 72.6), ("pelvis_tz", g[0], 72.6)]
            .into_iter()
            .chain(["pelvis_tilt", "pelvis_list", "pelvis_rotation"].map(|n| (n, g[1], 10.0)))
        {
            c.coordinate_gains.push(CoordinateGains { coordinate: n.into(), kp, kv: 2.0 * (kp * m).sqrt() });
        }
    }
    builder = builder.controller(c);
    if env("OSC_EXPECTED").as_deref() == Some("model") {
        builder = builder.expected_wrench(ExpectedWrench::Model);
    }
    if let Some(w) = env("OSC_REF_WEIGHT").and_then(|s| s.parse::<f64>().ok()) {
        builder = builder.reference_load_weight(w);
    }
    if let Some(kp) = env("OSC_DISTAL_KP").and_then(|s| s.parse::<f64>().ok()) {
        builder = builder.distal_joint_kp(Some(kp));
    }
    let settings = builder.build().unwrap();
    let r = track(&osim, &ik, &AppliedLoads { loads, data }, &settings, Some(STRIDE)).unwrap();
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
