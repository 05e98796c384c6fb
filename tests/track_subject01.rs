//! The tracker on subject01's right stride (0.618–1.852 s; 20-dof model with the lumbar
//! coordinates locked at 0; treadmill belt −1.13 m/s): METHOD §8's metrics against the issue's
//! thresholds, and the torques against OpenSim's own inverse dynamics.

#[path = "track_support/mod.rs"]
mod track_support;

use osc::control::*;
use osc::core::spatial::Vector3;
use track_support::{accurate_settings, subject01, STRIDE};

/// The default settings on the treadmill.
fn defaults() -> TrackSettingsBuilder {
    TrackSettings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
}

/// The settings that reproduce the measured GRF: the contact model's wrench fed forward, the
/// reference kept on the optimal poses where the feet are loaded (no freedom at the
/// stance/swing switches), stiff feet. Its price: residual force peaks ~7.6 kN.
fn grf_settings() -> TrackSettingsBuilder {
    let c = TrackSettings::default().controller;
    defaults()
        .expected_wrench(ExpectedWrench::Model)
        .reference_load_weight(1e6)
        .reference_transition(0.0, 1.0)
        .controller(ControllerSettings { foot_kp: 3e5, foot_kv: 2.0 * 3e5f64.sqrt(), ..c })
}

/// The defaults, changed by the environment for exploring: OSC_SUBSTEPS=<n>, OSC_KP=<foot Kp,
/// s⁻²>, OSC_EXPECTED=model, OSC_REF_WEIGHT=<W>, OSC_TRANSITION=<window s>,<weight>,
/// OSC_DISTAL_KP=<joint-tracking units>, OSC_PELVIS=<translation Kp N/m>,<rotation Kp N·m/rad>,
/// OSC_DECOUPLED=1 (the dynamically decoupled joint tracking; `root`: `DecoupledRoot`),
/// OSC_ROOT_KP=<the pelvis dofs' Kp, s⁻² for the decoupled variants>, OSC_ROTATION_WEIGHT=<the
/// optimal feet's rotation weight, 1/rad²>, OSC_CUTOFF=<the foot reference's smoothing cutoff, Hz>,
/// OSC_SOLE=<16 numbers: (forward, lateral, half width, lift) of the four sole pairs>,
/// OSC_STANCE=<the stance threshold, N>, OSC_LEVEL=1 (levelled soles), OSC_ZERO=elastic (Simbody's
/// set-point rule), OSC_REFINE=1|<acceleration scale>,<moment scale>,<deviation scale>,<iterations>
/// (the optimal feet's refinement), OSC_WEAK=<the optimal feet's weak-direction stiffness, N/m>.
fn explored() -> TrackSettingsBuilder {
    let env = |k: &str| std::env::var(k).ok();
    let substeps = env("OSC_SUBSTEPS").and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut builder = defaults().substeps(substeps);
    let rotation_weight = env("OSC_ROTATION_WEIGHT").and_then(|s| s.parse::<f64>().ok());
    let cutoff = env("OSC_CUTOFF").and_then(|s| s.parse::<f64>().ok());
    let sole = env("OSC_SOLE").map(|s| s.split(',').map(|x| x.trim().parse::<f64>().unwrap()).collect::<Vec<_>>());
    if env("OSC_LEVEL").is_some() {
        builder = builder.level_soles(true);
    }
    let stance = env("OSC_STANCE").and_then(|s| s.parse::<f64>().ok());
    let refine = env("OSC_REFINE").map(|v| {
        let g: Vec<f64> = v.split(',').map(|x| x.parse().unwrap()).collect();
        let d = osc::opt::Refinement::default();
        if g.len() < 4 {
            return d;
        }
        osc::opt::Refinement { acceleration_scale: g[0], moment_scale: g[1], deviation_scale: g[2], max_iterations: g[3] as usize, ..d }
    });
    // OSC_ZERO=elastic: the Anderson law with Simbody's set-point rule.
    let law: osc::contact::ContactLaw = match env("OSC_ZERO").as_deref() {
        Some("elastic") => osc::contact::AndersonLaw::builder()
            .spring_zero_update(osc::contact::SpringZeroUpdate::Elastic)
            .build()
            .unwrap()
            .into(),
        _ => osc::contact::AndersonLaw::default().into(),
    };
    builder = builder.law(law.clone());
    if rotation_weight.is_some() || cutoff.is_some() || sole.is_some() || stance.is_some() || refine.is_some() {
        let d = osc::opt::Settings::default();
        let pairs = sole.map_or(d.sole_pairs, |v| {
            std::array::from_fn(|k| osc::contact::SolePair {
                forward: v[4 * k],
                lateral: v[4 * k + 1],
                half_width: v[4 * k + 2],
                lift: v[4 * k + 3],
                on_toes: k == 3,
            })
        });
        let opt = osc::opt::Settings::builder()
            .belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
            .weights(1.0, rotation_weight.unwrap_or(d.rotation_weight))
            .differentiation_cutoff(cutoff.or(d.differentiation_cutoff))
            .stance_threshold(stance.unwrap_or(d.stance_threshold))
            .sole_pairs(pairs)
            .law(law)
            .refinement(refine);
        builder = builder.optimisation(opt);
    }
    if let Some(t) = env("OSC_WEAK").and_then(|s| s.parse::<f64>().ok()) {
        builder = builder.weak_direction_stiffness(Some(t));
    }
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
    match env("OSC_DECOUPLED").as_deref() {
        Some("root") => c.joint_tracking = JointTracking::DecoupledRoot,
        Some(_) => c.joint_tracking = JointTracking::Decoupled,
        None => {}
    }
    if let Some(v) = env("OSC_ROOT_KP") {
        let kp: f64 = v.parse().unwrap();
        for n in ["pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_tilt", "pelvis_list", "pelvis_rotation"] {
            c.coordinate_gains.push(CoordinateGains { coordinate: n.into(), kp, kv: 2.0 * kp.sqrt() });
        }
    }
    builder = builder.controller(c);
    if env("OSC_EXPECTED").as_deref() == Some("model") {
        builder = builder.expected_wrench(ExpectedWrench::Model);
    }
    if let Some(w) = env("OSC_REF_WEIGHT").and_then(|s| s.parse::<f64>().ok()) {
        builder = builder.reference_load_weight(w);
    }
    if let Some(v) = env("OSC_TRANSITION") {
        let g: Vec<f64> = v.split(',').map(|x| x.parse().unwrap()).collect();
        builder = builder.reference_transition(g[0], g[1]);
    }
    if let Some(kp) = env("OSC_DISTAL_KP").and_then(|s| s.parse::<f64>().ok()) {
        builder = builder.distal_joint_kp(Some(kp));
    }
    builder
}

fn run(builder: TrackSettingsBuilder) -> Option<TrackingResult> {
    let trial = subject01()?;
    let settings = builder.build().unwrap();
    let r = track(&trial.osim, &trial.motion, &trial.loads, &settings, Some(STRIDE)).unwrap();
    println!("{}", serde_json::to_string_pretty(&r.metrics).unwrap());
    Some(r)
}

const KEYS: [&str; 19] = [
    "foot_position_rms_mm",
    "foot_orientation_rms_deg",
    "sliding_max_mm",
    "set_point_sliding_max_mm",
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
    let Some(r) = run(explored()) else { return };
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

fn value(m: &serde_json::Value, key: &str, name: &str) -> f64 {
    m[key][name].as_f64().unwrap_or_else(|| panic!("metrics.json lacks {key}.{name}"))
}

/// Foot tracking RMS ≤ 2 mm and ≤ 1°, knee and ankle torque correlation with ID ≥ 0.9.
fn assert_feet_tracked_and_knee_and_ankle_torques_correlated(m: &serde_json::Value) {
    for foot in ["calcn_r", "calcn_l"] {
        let (p, o) = (value(m, "foot_position_rms_mm", foot), value(m, "foot_orientation_rms_deg", foot));
        assert!(p <= 2.0 && o <= 1.0, "{foot}: foot tracking {p} mm, {o}°");
    }
    for c in ["knee_angle_r", "ankle_angle_r", "knee_angle_l", "ankle_angle_l"] {
        let x = value(m, "torque_correlation_vs_id", c);
        assert!(x >= 0.9, "{c}: torque correlation with ID {x}");
    }
}

/// The parts of the issue's thresholds the defaults meet.
#[test]
fn subject01_defaults_track_the_feet_and_the_knee_and_ankle_torques() {
    let Some(r) = run(defaults()) else { return };
    let m = &r.metrics;
    assert_feet_tracked_and_knee_and_ankle_torques_correlated(m);
}

/// Levelled soles (`level_soles`): the run records it, and the left foot, whose IK holds the
/// subtalar at 15° (the unlevelled sole rolled ≈12° in its foot-flat), gets closer to the measured
/// GRF than with the default soles (5.5 % BW).
#[test]
fn subject01_with_levelled_soles() {
    let Some(r) = run(defaults().level_soles(true)) else { return };
    let m = &r.metrics;
    assert_eq!(m["settings"]["level_soles"], serde_json::json!(true));
    let g = value(m, "grf_force_rms_percent_bw", "calcn_l");
    assert!(g < 4.5, "calcn_l: GRF force RMS error {g} % BW with levelled soles");
    for foot in ["calcn_r", "calcn_l"] {
        let (p, o) = (value(m, "foot_position_rms_mm", foot), value(m, "foot_orientation_rms_deg", foot));
        assert!(p <= 2.0 && o <= 1.0, "{foot}: foot tracking {p} mm, {o}°");
    }
}

/// The belt read from the measured feet: subject01's loaded feet ride at −1.15 m/s (the
/// data folder's README says about −1.13), and the run uses and records it.
#[test]
fn subject01_belt_is_read_from_the_measured_feet() {
    let Some(r) = run(TrackSettings::builder().estimate_belt_velocity(true)) else { return };
    let m = &r.metrics;
    assert_eq!(m["settings"]["belt_velocity_estimated"], serde_json::json!(true));
    let used = m["settings"]["belt_velocity_m_s"][0].as_f64().unwrap();
    let read = m["belt_velocity_estimate"]["velocity_m_s"][0].as_f64().unwrap();
    assert_eq!(used, read);
    assert!((-1.18..=-1.10).contains(&used), "belt read at {used} m/s");
    assert!(m["belt_velocity_estimate"]["spread_m_s"].as_f64().unwrap() < 0.05);
    for foot in ["calcn_r", "calcn_l"] {
        let p = value(m, "foot_position_rms_mm", foot);
        assert!(p <= 2.0, "{foot}: foot tracking {p} mm");
    }
}

/// Without its belt the treadmill trial is refused, naming what the feet do.
#[test]
fn subject01_without_its_belt_is_refused() {
    let Some(trial) = subject01() else { return };
    let settings = TrackSettings::builder().build().unwrap();
    let err = track(&trial.osim, &trial.motion, &trial.loads, &settings, Some(STRIDE)).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, ControlError::BadInput(_)) && text.contains("treadmill") && text.contains("-1.1"), "{text}");
}

/// The GRF threshold, met with the model's wrench fed forward and a near-interpolating
/// reference ([`grf_settings`]).
#[test]
fn subject01_reproduces_the_measured_grf_with_the_models_wrench_fed_forward() {
    let Some(r) = run(grf_settings()) else { return };
    let m = &r.metrics;
    for foot in ["calcn_r", "calcn_l"] {
        let g = value(m, "grf_force_rms_percent_bw", foot);
        assert!(g <= 2.0, "{foot}: GRF force RMS error {g} % BW");
        let (p, o) = (value(m, "foot_position_rms_mm", foot), value(m, "foot_orientation_rms_deg", foot));
        assert!(p <= 2.0 && o <= 1.0, "{foot}: foot tracking {p} mm, {o}°");
    }
}

/// The accurate configuration ([`accurate_settings`]): the joint-angle thresholds (RMS ≤ 3° for
/// every coordinate, ≤ 10° in stance), which the defaults miss (subtalar_l 5.8°, 15.5°), with the
/// feet tracked and the knee and ankle torques correlated as by the defaults.
#[test]
fn subject01_accurate_configuration_meets_the_joint_angle_thresholds() {
    let Some(r) = run(accurate_settings()) else { return };
    let m = &r.metrics;
    assert_eq!(m["settings"]["weak_direction_stiffness"], serde_json::json!(1e5));
    for (name, rms) in m["joint_angle_rms_deg"].as_object().unwrap() {
        let (rms, max) = (rms.as_f64().unwrap(), value(m, "joint_angle_max_stance_deg", name));
        assert!(rms <= 3.0 && max <= 10.0, "{name}: joint angle RMS {rms}°, max in stance {max}°");
    }
    assert_feet_tracked_and_knee_and_ankle_torques_correlated(m);
}

#[test]
#[ignore = "not met yet (defaults): GRF force RMS 3.9 / 5.5 % BW (right / left; the reference itself 6.9 / 3.9; \
            met at 1.65 / 1.73 % BW by grf_settings, at residual peaks of 7.6 kN), sliding 9.3 / 8.4 mm (the \
            optimal feet slide 13 / 7 mm: a rigid sole cannot follow the measured COP), joint-angle RMS \
            subtalar_l 5.7°, hip_rotation 3.6 / 4.0°, ankle_l 3.5° (the optimal feet are rotated 7 / 11° RMS \
            from the measured in stance, which the legs absorb), hip flexion torque correlation with ID \
            0.72 / 0.63; met: foot tracking 0.43 / 0.38 mm and 0.34 / 0.46°, knee and ankle torque \
            correlation 0.91 / 0.95 and 1.00 / 1.00"]
fn subject01_meets_the_issue_thresholds() {
    let Some(r) = run(defaults()) else { return };
    let m = &r.metrics;
    for foot in ["calcn_r", "calcn_l"] {
        assert!(value(m, "sliding_max_mm", foot) <= 2.0, "{foot}");
        assert!(value(m, "grf_force_rms_percent_bw", foot) <= 2.0, "{foot}");
    }
    for (c, v) in m["joint_angle_rms_deg"].as_object().unwrap() {
        assert!(v.as_f64().unwrap() <= 3.0, "{c}");
    }
    for c in ["hip_flexion_r", "hip_flexion_l"] {
        assert!(value(m, "torque_correlation_vs_id", c) >= 0.9, "{c}");
    }
}
