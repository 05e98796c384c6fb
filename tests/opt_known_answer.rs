//! The optimal-foot-trajectory solver (osc-opt) on a known answer: a free foot driven along a
//! known trajectory through the contact model gives a GRF; from a perturbed "measured"
//! trajectory (centimetre offsets, a few degrees) the solver recovers the trajectory and the GRF.
//! Also: the settings are validated, swing keeps the foot clear, and the smooth
//! differentiation reproduces analytic velocities and accelerations.

#[path = "contact_support/mod.rs"]
mod support;

use osc::contact::*;
use osc::core::spatial::{exp3, Force, Motion, Se3, Vector3};
use osc::core::*;
use osc::opt::*;
use support::free_body;

const DT: f64 = 1.0 / 600.0;

/// A rectangle of 8 points 1 cm below the foot origin.
fn sole() -> Vec<PointSpec> {
    let mut v = Vec::new();
    for x in [-0.02, 0.04, 0.10, 0.16] {
        for z in [-0.035, 0.035] {
            v.push(PointSpec::new("foot", [x, -0.01, z]));
        }
    }
    v
}

/// The known trajectory: riding a belt at −1.13 m/s with a little slip, bobbing, pitching,
/// rolling and yawing by a degree or two; its origin at `y0` (+ `lift`).
fn truth(t: f64, lift: f64, y0: f64) -> Se3 {
    let w = 2.0 * std::f64::consts::PI * 2.5;
    let p = Vector3::new(
        0.3 - 1.13 * t + 0.0002 * (w * t).sin(),
        y0 + 0.001 * (w * t).sin() + lift,
        0.02 + 0.0002 * (0.7 * w * t).cos(),
    );
    let rv = Vector3::new(0.01 * (w * t).sin(), 0.3 + 0.005 * (0.5 * w * t).sin(), 0.02 * (w * t).cos());
    Se3 { rot: exp3(&rv), trans: p }
}

struct Case {
    contact: ContactModel,
    feet: Vec<RigidFoot>,
    truth: Vec<Se3>,
    truth_grf: Vec<GroundReaction>,
    measured: Measurement,
}

fn known_case(law: ContactLaw, n: usize, lift: impl Fn(f64) -> f64, depth: f64) -> Case {
    let model = free_body(1.2, [0.08, 0.02, 0.0]);
    let ground = Ground::new(Vector3::zeros(), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
    let contact = ContactModel::builder()
        .law(law)
        .ground(ground)
        .foot(FootSpec::explicit("f", "foot", sole()))
        .build(&model)
        .unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &model.neutral()).unwrap();
    let rigid = contact.rigid_foot(&model, &data, FootId(0)).unwrap();
    let time: Vec<f64> = (0..n).map(|k| k as f64 * DT).collect();
    let truth: Vec<Se3> = time.iter().map(|&t| truth(t, lift(t), depth)).collect();
    // The GRF of the known motion, with the solver's finite-difference twists.
    let mut state = ContactState { points: vec![PointState::default(); contact.npoints()] };
    rigid.reset_state(&contact, &truth[0], &mut state).unwrap();
    let mut eval = FootEvaluation::new(&rigid);
    let (mut wrenches, mut grf) = (Vec::new(), Vec::new());
    for k in 0..n {
        let v =
            if k == 0 { twist_between(&truth[1], &truth[0], DT) } else { twist_between(&truth[k], &truth[k - 1], DT) };
        rigid.evaluate(&contact, &truth[k], &v, &state, WrenchPoint::World(Vector3::zeros()), &mut eval).unwrap();
        wrenches.push(eval.wrench);
        grf.push(eval.grf.clone());
        rigid.advance_state(&contact, &mut state, &eval, DT).unwrap();
    }
    // Measured: 1.5 cm, −1 cm, 1.2 cm off, and 4° about a skew axis in the foot frame (a marker
    // cluster misplaced on the foot).
    let off =
        Se3 { rot: exp3(&(Vector3::new(1.0, 2.0, -1.5).normalize() * 4f64.to_radians())), trans: Vector3::zeros() };
    let poses = truth
        .iter()
        .map(|x| Se3 { rot: x.rot * off.rot, trans: x.trans + Vector3::new(0.015, -0.01, 0.012) })
        .collect();
    let measured = Measurement { time, feet: vec![MeasuredFoot { poses, wrenches }] };
    Case { contact, feet: vec![rigid], truth, truth_grf: grf, measured }
}

fn check_recovery(case: &Case, settings: Settings, what: &str) {
    let mut solver = FootTrajectorySolver::new(settings, &case.contact, case.feet.clone()).unwrap();
    let sol = solver.solve(&case.measured).unwrap();
    let (mut max_p, mut max_r, mut max_f, mut max_it) = (0.0f64, 0.0f64, 0.0f64, 0);
    for (k, s) in sol.feet[0].iter().enumerate() {
        if k % 45 == 0 {
            println!(
                "  {what} k={k}: GRF {:.1?} N, COP {:.4?}, free moment {:.3} N·m",
                s.grf.force, s.grf.cop, s.grf.normal_moment
            );
        }
        assert_eq!(s.status, SampleStatus::Converged, "{what}: sample {k}: {s:?}");
        assert!(s.stance);
        let e = pose_difference(&s.pose, &case.truth[k]);
        max_p = max_p.max(e.fixed_rows::<3>(0).norm());
        max_r = max_r.max(e.fixed_rows::<3>(3).norm());
        max_f = max_f.max((s.grf.force - case.truth_grf[k].force).norm());
        max_it = max_it.max(s.iterations);
        assert!(s.position_deviation > 0.015, "the measured pose is off");
    }
    println!(
        "{what}: {} samples in {:.2} ms: max error {:.2e} mm, {:.2e} deg, GRF {:.2e} N; max {max_it} SQP iterations",
        sol.time.len(),
        sol.wall_time * 1e3,
        max_p * 1e3,
        max_r.to_degrees(),
        max_f
    );
    assert!(max_p <= 0.5e-3 && max_r.to_degrees() <= 0.1 && max_f <= 0.5, "{what}");
}

#[test]
fn the_solver_recovers_a_known_trajectory_and_its_grf() {
    let n = 180; // 0.3 s at 600 Hz
                 // The sole points 1 cm into the ground (≈ 400 N for the cubic law).
    let case = known_case(GerritsenLaw::default().into(), n, |_| 0.0, 0.0);
    let f0 = case.truth_grf[0].force;
    println!("known GRF at t = 0: {f0:.1?} N, COP {:.4?}", case.truth_grf[0].cop);
    assert!(f0.y > 200.0 && f0.x.abs() > 10.0 && f0.x.abs() < 0.5 * f0.y, "a loaded, sheared foot, not sliding");
    let settings =
        Settings::builder().law(GerritsenLaw::default()).belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).build().unwrap();
    check_recovery(&case, settings, "Gerritsen");
    // The sphere law (also stateless), its centres lifted by the radius.
    let hc = HuntCrossleyLaw::default();
    let case = known_case(hc.clone().into(), n, |_| 0.0, hc.radius() - 0.005);
    let settings = Settings::builder().law(hc).belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).build().unwrap();
    check_recovery(&case, settings, "Hunt-Crossley");
}

#[test]
fn swing_keeps_every_point_clear_of_the_ground() {
    // The known trajectory lifted by 5 cm: no force measured; the measured poses (2 cm lower,
    // partly through the ground) are pushed up to the clearance.
    let case = known_case(AndersonLaw::default().into(), 60, |_| 0.05, 0.0);
    let mut m = case.measured.clone();
    let foot = &mut m.feet[0];
    for (x, w) in foot.poses.iter_mut().zip(foot.wrenches.iter_mut()) {
        x.trans.y -= 0.06;
        *w = Force::zero();
    }
    let settings = Settings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).build().unwrap();
    let clearance = settings.swing_clearance;
    assert!(clearance > 0.0 && clearance < 0.05, "{clearance}");
    let mut solver = FootTrajectorySolver::new(settings, &case.contact, case.feet.clone()).unwrap();
    let sol = solver.solve(&m).unwrap();
    for s in &sol.feet[0] {
        assert!(!s.stance && s.status == SampleStatus::Converged, "{s:?}");
        let lowest = s.points.iter().map(|p| p.kinematics.height).fold(f64::INFINITY, f64::min);
        assert!(lowest > clearance - 1e-6, "{lowest}");
        assert!(s.grf.force.norm() < 8.0 * 0.05 * 1.5, "{:?}", s.grf.force);
    }
    // Measured poses that are already clear are kept.
    let mut m2 = case.measured.clone();
    for w in &mut m2.feet[0].wrenches {
        *w = Force::zero();
    }
    let sol = solver.solve(&m2).unwrap();
    for (s, x) in sol.feet[0].iter().zip(&m2.feet[0].poses) {
        assert!(pose_difference(&s.pose, x).norm() < 1e-6, "{s:?}");
    }
}

#[test]
fn settings_are_validated() {
    let e = |b: SettingsBuilder| b.build().unwrap_err();
    assert!(matches!(
        e(Settings::builder().weights(0.0, 1.0)),
        OptError::InvalidSetting { name: "position_weight", .. }
    ));
    assert!(matches!(
        e(Settings::builder().weights(1.0, -1.0)),
        OptError::InvalidSetting { name: "rotation_weight", .. }
    ));
    assert!(matches!(
        e(Settings::builder().tolerances(f64::NAN, 1.0)),
        OptError::InvalidSetting { name: "force_tolerance", .. }
    ));
    assert!(matches!(
        e(Settings::builder().max_iterations(0)),
        OptError::InvalidSetting { name: "max_iterations", .. }
    ));
    assert!(matches!(e(Settings::builder().trust_radius(0.0)), OptError::InvalidSetting { name: "trust_radius", .. }));
    assert!(matches!(e(Settings::builder().sample_rate(-600.0)), OptError::InvalidSetting { name: "sample_rate", .. }));
    assert!(matches!(
        e(Settings::builder().sample_rate(100.0).differentiation_cutoff(Some(60.0))),
        OptError::InvalidSetting { name: "differentiation_cutoff", .. }
    ));
    assert!(matches!(
        e(Settings::builder().belt_velocity(Vector3::new(f64::INFINITY, 0.0, 0.0))),
        OptError::InvalidSetting { name: "belt_velocity", .. }
    ));
    let mut pairs = Settings::default().sole_pairs;
    pairs[1].half_width = -0.1;
    assert!(matches!(e(Settings::builder().sole_pairs(pairs)), OptError::InvalidSetting { name: "sole_pairs", .. }));
    pairs[1].half_width = 0.1;
    pairs[0].lift = f64::NAN;
    assert!(matches!(e(Settings::builder().sole_pairs(pairs)), OptError::InvalidSetting { name: "sole_pairs", .. }));
    for k in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            e(Settings::builder().weak_direction_stiffness(Some(k))),
            OptError::InvalidSetting { name: "weak_direction_stiffness", .. }
        ));
    }
    println!("{}", e(Settings::builder().weights(0.0, 1.0)));
    let s = Settings::default();
    assert_eq!(s.law.name(), ContactLaw::from(AndersonLaw::default()).name());
    // The default clearance: where the Anderson law gives 0.05 N per point at rest.
    let k = PointKinematics {
        height: s.swing_clearance,
        normal_velocity: 0.0,
        tangential_position: Vector3::zeros(),
        slip: Vector3::zeros(),
    };
    assert!((s.law.force(&k, &PointState::default()).normal - 0.05).abs() < 1e-6);
    // A belt that is not tangential to the contact model's ground is refused by the solver.
    let case = known_case(AndersonLaw::default().into(), 10, |_| 0.0, 0.0);
    let bad = Settings::builder().belt_velocity(Vector3::new(0.0, 1.0, 0.0)).build().unwrap();
    assert!(matches!(FootTrajectorySolver::new(bad, &case.contact, case.feet.clone()), Err(OptError::Contact(_))));
    // Measurements that do not fit are refused.
    let mut solver = FootTrajectorySolver::new(Settings::default(), &case.contact, case.feet.clone()).unwrap();
    let mut m = case.measured.clone();
    m.feet[0].wrenches.pop();
    assert!(matches!(solver.solve(&m), Err(OptError::BadMeasurement(_))));
    let mut m = case.measured.clone();
    m.time[3] = m.time[2];
    assert!(matches!(solver.solve(&m), Err(OptError::BadMeasurement(_))));
}

#[test]
fn smooth_differentiation_matches_analytic_rates_on_so3() {
    // p(t), R(t) = exp([φ(t)]×) R0 with a rotation of up to ~1 rad: analytic ω from the left
    // Jacobian and α by a fine central difference of it.
    let r0 = exp3(&Vector3::new(0.2, -0.4, 0.1));
    let phi = |t: f64| Vector3::new(0.5 * (3.0 * t).sin(), 0.8 * t * t, -0.3 * (2.0 * t).cos());
    let dphi = |t: f64| Vector3::new(1.5 * (3.0 * t).cos(), 1.6 * t, 0.6 * (2.0 * t).sin());
    let pos = |t: f64| Vector3::new(t.sin(), 0.1 * t * t * t, (2.0 * t).cos());
    let omega = |t: f64| left_jacobian(&phi(t)) * dphi(t);
    let time: Vec<f64> = (0..=600).map(|k| k as f64 / 600.0).collect();
    let poses: Vec<Se3> = time.iter().map(|&t| Se3 { rot: exp3(&phi(t)) * r0, trans: pos(t) }).collect();
    // ω from the rotation itself: (R(t+h) R(t−h)ᵀ) ≈ exp(2h[ω]×).
    let h = 1e-5;
    for &t in &[0.3, 0.7] {
        let w = osc::core::spatial::log3(&(exp3(&phi(t + h)) * exp3(&phi(t - h)).transpose())) / (2.0 * h);
        assert!((w - omega(t)).norm() < 1e-6, "left Jacobian: {w:?} vs {:?}", omega(t));
    }
    let out = differentiate(&time, &poses, None).unwrap();
    let (mut ev, mut ew, mut ea, mut eal) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, &t) in time.iter().enumerate().filter(|(_, &t)| (0.05..=0.95).contains(&t)) {
        let m = &out[k];
        let v = Vector3::new(t.cos(), 0.3 * t * t, -2.0 * (2.0 * t).sin());
        let a = Vector3::new(-t.sin(), 0.6 * t, -4.0 * (2.0 * t).cos());
        let alpha = (omega(t + h) - omega(t - h)) / (2.0 * h);
        ev = ev.max((m.velocity.lin - v).norm());
        ew = ew.max((m.velocity.ang - omega(t)).norm());
        ea = ea.max((m.acceleration.lin - a).norm());
        eal = eal.max((m.acceleration.ang - alpha).norm());
        assert!(pose_difference(&m.pose, &poses[k]).norm() < 1e-9);
    }
    println!("interpolating quintic: |Δv| {ev:.1e}, |Δω| {ew:.1e}, |Δa| {ea:.1e}, |Δα| {eal:.1e}");
    assert!(ev < 1e-6 && ew < 1e-6 && ea < 1e-4 && eal < 1e-4);
    // Smoothed at 20 Hz the slow motion passes almost unchanged.
    let out = differentiate(&time, &poses, Some(20.0)).unwrap();
    let m = &out[300];
    assert!((m.velocity.ang - omega(0.5)).norm() < 1e-2, "{:?} vs {:?}", m.velocity.ang, omega(0.5));
    let _ = Motion::zero();
}

/// The dense QP path (the default) and Clarabel for every QP solve the same QPs: on the known
/// case both recover the trajectory, Clarabel is called only in the second, and their solutions
/// agree to Clarabel's accuracy.
#[test]
fn the_dense_qp_path_and_clarabel_give_the_same_solution() {
    let case = known_case(GerritsenLaw::default().into(), 120, |_| 0.0, 0.0);
    let settings = |qp| {
        Settings::builder()
            .law(GerritsenLaw::default())
            .belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
            .qp_solver(qp)
            .build()
            .unwrap()
    };
    check_recovery(&case, settings(QpSolver::Clarabel), "Gerritsen, Clarabel for every QP");
    let solve = |qp| FootTrajectorySolver::new(settings(qp), &case.contact, case.feet.clone()).unwrap().solve(&case.measured).unwrap();
    let (dense, clarabel) = (solve(QpSolver::Dense), solve(QpSolver::Clarabel));
    let calls = |s: &Solution| s.feet[0].iter().map(|x| x.qp_solves).sum::<usize>();
    assert!(calls(&clarabel) > 0, "Clarabel was not called");
    let worst = dense.feet[0]
        .iter()
        .zip(&clarabel.feet[0])
        .map(|(a, b)| pose_difference(&a.pose, &b.pose).norm())
        .fold(0.0f64, f64::max);
    println!("dense: {} Clarabel calls, Clarabel path: {}; largest pose difference {worst:.2e}", calls(&dense), calls(&clarabel));
    assert!(worst < 1e-7, "the two QP paths differ by {worst:.2e}");
}

/// The solver's answer is a fixed point: its own poses, with the wrenches its contact model
/// gives along them, come back unchanged (the measured pose meets the tolerances, so it is the
/// nearest pose that does). The Anderson law, whose set points carry the history, on a foot that
/// comes down from swing, lands (sliding first, at light load) and stays.
#[test]
fn fed_its_own_answer_the_solver_returns_it() {
    let (lift0, rate) = (0.015, 0.3); // 1.5 cm up at t = 0, down at 0.3 m/s
    let case = known_case(AndersonLaw::default().into(), 240, |t| (lift0 - rate * t).max(0.0), 0.004);
    let settings = Settings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).build().unwrap();
    let mut solver = FootTrajectorySolver::new(settings, &case.contact, case.feet.clone()).unwrap();
    let first = solver.solve(&case.measured).unwrap();
    let stance = first.feet[0].iter().filter(|s| s.stance).count();
    assert!(stance > 100 && stance < 240, "{stance} stance samples: the foot must land");
    let wrench_of = |s: &FootSample| {
        let (mut f, mut m) = (Vector3::zeros(), Vector3::zeros());
        for p in &s.points {
            f += p.force_world;
            m += p.position.cross(&p.force_world);
        }
        Force::new(f, m)
    };
    let own = Measurement {
        time: first.time.clone(),
        feet: vec![MeasuredFoot {
            poses: first.feet[0].iter().map(|s| s.pose).collect(),
            wrenches: first.feet[0].iter().map(wrench_of).collect(),
        }],
    };
    let again = solver.solve(&own).unwrap();
    let worst = first.feet[0]
        .iter()
        .zip(&again.feet[0])
        .map(|(a, b)| pose_difference(&a.pose, &b.pose).norm())
        .fold(0.0f64, f64::max);
    println!("{stance} stance samples; largest change of the solver's own answer: {worst:.2e}");
    assert!(worst < 1e-9, "fed its own answer, the solver moved it by {worst:.2e}");
    assert!(again.feet[0].iter().all(|s| s.status == SampleStatus::Converged));
}
