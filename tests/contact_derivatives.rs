//! Analytic derivatives of a foot's contact wrench with respect to the foot pose (world-aligned
//! perturbation [δp; δθ]) and twist, against central finite differences, for every law, about the
//! foot origin and about a fixed world point, on a free body and on subject01's two-body foot.

#[path = "contact_support/mod.rs"]
mod support;

use nalgebra::Matrix6;
use osc::contact::*;
use osc::core::spatial::{exp3, Motion, Se3, Vector3};
use osc::core::*;
use support::{free_body, rel_err, subject01, Rng};

fn laws() -> Vec<ContactLaw> {
    vec![
        GerritsenLaw::default().into(),
        AndersonLaw::default().into(),
        HuntCrossleyLaw::default().into(),
        HuntCrossleyLaw::builder().friction(1.0, 0.6, 0.3).build().unwrap().into(),
    ]
}

/// The height band (of the foot points) where each law is in its interesting range.
fn height_offset(law: &ContactLaw) -> f64 {
    match law {
        ContactLaw::Gerritsen(_) => -0.008,
        ContactLaw::Anderson(_) => 0.002,
        ContactLaw::HuntCrossley(l) => l.radius() - 0.006,
    }
}

/// Branch signature of an evaluation: where the laws have kinks (the Anderson cap, the
/// Hunt–Crossley `min(v_r, 1)`), so that a finite difference straddling one is recognised.
fn branches(law: &ContactLaw, e: &FootEvaluation) -> Vec<bool> {
    e.points
        .iter()
        .map(|p| match law {
            ContactLaw::HuntCrossley(l) => {
                let (cf, _, _) = l.smoothing();
                (p.kinematics.slip.norm_squared() + cf).sqrt() < l.transition_velocity()
            }
            _ => p.force.saturated,
        })
        .collect()
}

struct Stats {
    worst_pose: f64,
    worst_twist: f64,
    columns: usize,
    skipped: usize,
}

/// Checks `d_pose` and `d_twist` at (pose, twist) against central differences.
#[allow(clippy::too_many_arguments)]
fn check(
    law: &ContactLaw,
    contact: &ContactModel,
    foot: &RigidFoot,
    pose: &Se3,
    twist: &Motion,
    state: &ContactState,
    about: WrenchPoint,
    stats: &mut Stats,
) {
    let mut e0 = FootEvaluation::new(foot);
    foot.evaluate(contact, pose, twist, state, about, &mut e0).unwrap();
    let mut ep = FootEvaluation::new(foot);
    let mut em = FootEvaluation::new(foot);
    let scale = 1.0 + e0.wrench.lin.norm();
    let mut fd_pose = Matrix6::zeros();
    let mut fd_twist = Matrix6::zeros();
    let mut skip_pose = [false; 6];
    let mut skip_twist = [false; 6];
    for k in 0..6 {
        let eps = 1e-7;
        let perturb_pose = |s: f64| {
            let mut d = [0.0; 6];
            d[k] = s * eps;
            let dp = Vector3::new(d[0], d[1], d[2]);
            let dth = Vector3::new(d[3], d[4], d[5]);
            Se3::new(exp3(&dth) * pose.rot, pose.trans + dp)
        };
        foot.evaluate(contact, &perturb_pose(1.0), twist, state, about, &mut ep).unwrap();
        foot.evaluate(contact, &perturb_pose(-1.0), twist, state, about, &mut em).unwrap();
        skip_pose[k] = branches(law, &ep) != branches(law, &em);
        let col = (ep.wrench.to_vector() - em.wrench.to_vector()) / (2.0 * eps);
        fd_pose.set_column(k, &col);

        let perturb_twist = |s: f64| {
            let mut v = twist.to_vector();
            v[k] += s * eps;
            Motion::from_slice(v.as_slice())
        };
        foot.evaluate(contact, pose, &perturb_twist(1.0), state, about, &mut ep).unwrap();
        foot.evaluate(contact, pose, &perturb_twist(-1.0), state, about, &mut em).unwrap();
        skip_twist[k] = branches(law, &ep) != branches(law, &em);
        let col = (ep.wrench.to_vector() - em.wrench.to_vector()) / (2.0 * eps);
        fd_twist.set_column(k, &col);
    }
    for k in 0..6 {
        for (an, fd, skip, worst, what) in [
            (&e0.d_pose, &fd_pose, skip_pose[k], &mut stats.worst_pose, "pose"),
            (&e0.d_twist, &fd_twist, skip_twist[k], &mut stats.worst_twist, "twist"),
        ] {
            stats.columns += 1;
            if skip {
                stats.skipped += 1;
                continue;
            }
            let a: Vec<f64> = an.column(k).iter().copied().collect();
            let f: Vec<f64> = fd.column(k).iter().copied().collect();
            let err = rel_err(&a, &f, scale);
            *worst = worst.max(err);
            assert!(err < 1e-7, "{} ({about:?}) d/d{what} column {k}: analytic {a:?}\n  vs FD {f:?}", law.name());
        }
    }
}

#[test]
fn free_foot_wrench_derivatives_match_finite_differences() {
    let model = free_body(1.2, [0.05, 0.02, 0.0]);
    let mut rng = Rng::new(21);
    for law in laws() {
        // Eight points on a 0.25 m × 0.08 m sole, and the foot tilted so that some press in and
        // some do not.
        let pts: Vec<PointSpec> =
            [-0.05, 0.0, 0.08, 0.2].iter().flat_map(|&x| [-0.04, 0.04].map(|z| PointSpec::new("foot", [x, -0.01, z]))).collect();
        let ground = Ground::new(Vector3::new(0.0, -0.0075, 0.0), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
        let contact = ContactModel::builder()
            .law(law.clone())
            .ground(ground)
            .foot(FootSpec::explicit("f", "foot", pts))
            .build(&model)
            .unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &model.neutral()).unwrap();
        let foot = contact.rigid_foot(&model, &data, FootId(0)).unwrap();
        let mut stats = Stats { worst_pose: 0.0, worst_twist: 0.0, columns: 0, skipped: 0 };
        let mut saturated = (0, 0);
        for _ in 0..12 {
            let rot = exp3(&Vector3::new(rng.uniform(-0.08, 0.08), rng.uniform(-0.6, 0.6), rng.uniform(-0.08, 0.08)));
            // Foot origin such that the sole's centre sits at the law's interesting height.
            let centre = rot * Vector3::new(0.075, -0.01, 0.0);
            let y = -0.0075 + height_offset(&law) - centre.y + rng.uniform(-0.003, 0.003);
            let pose = Se3::new(rot, Vector3::new(rng.uniform(-0.5, 0.5), y, rng.uniform(-0.5, 0.5)));
            let twist = Motion::new(rng.vec3(-0.3, 0.3), rng.vec3(-1.0, 1.0));
            let mut state = ContactState { points: vec![PointState::default(); contact.npoints()] };
            foot.reset_state(&contact, &pose, &mut state).unwrap();
            for s in &mut state.points {
                s.set_point += Vector3::new(rng.uniform(-2e-3, 2e-3), 0.0, rng.uniform(-2e-3, 2e-3));
                s.sliding = rng.uniform(0.0, 1.0);
            }
            let p = Vector3::new(rng.uniform(-1.0, 1.0), -0.0075, rng.uniform(-1.0, 1.0));
            for about in [WrenchPoint::FootOrigin, WrenchPoint::World(p)] {
                check(&law, &contact, &foot, &pose, &twist, &state, about, &mut stats);
            }
            let mut e = FootEvaluation::new(&foot);
            foot.evaluate(&contact, &pose, &twist, &state, WrenchPoint::FootOrigin, &mut e).unwrap();
            assert!(e.grf.normal_force > 10.0, "{}: in contact ({} N)", law.name(), e.grf.normal_force);
            for pc in &e.points {
                if pc.force.saturated {
                    saturated.0 += 1
                } else {
                    saturated.1 += 1
                }
            }
        }
        println!(
            "{}: worst relative error d/dpose {:.2e}, d/dtwist {:.2e} ({} columns, {} skipped at kinks; {} / {} points saturated)",
            law.name(),
            stats.worst_pose,
            stats.worst_twist,
            stats.columns,
            stats.skipped,
            saturated.0,
            saturated.0 + saturated.1
        );
        assert!(stats.skipped * 10 < stats.columns, "too many columns straddle a kink");
        if matches!(law, ContactLaw::Anderson(_)) {
            assert!(saturated.0 > 5 && saturated.1 > 5, "both branches of the Anderson cap: {saturated:?}");
        }
    }
}

#[test]
fn subject01_foot_wrench_derivatives_match_finite_differences() {
    let Some(model) = subject01() else { return };
    let mut rng = Rng::new(4);
    for law in laws() {
        // A bent MTP: the toes points are captured at that angle, in the calcn frame.
        let mut q = model.neutral();
        q[model.dof_index("mtp_angle_r").unwrap()] = 0.35;
        q[model.dof_index("ankle_angle_r").unwrap()] = 0.2;
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let calcn = model.frame_id("calcn_r").unwrap();
        let pose = get_frame_placement(&model, &data, calcn).unwrap();
        // The ground at the heel pair's sole height (Anderson: carries ~1 kN there), or 2 cm above
        // the calcn origin (the heel and midfoot pairs press in, the forefoot just touches).
        let ground_y = pose.trans.y + if matches!(law, ContactLaw::Anderson(_)) { 0.0032 } else { 0.02 };
        let ground = Ground::new(Vector3::new(0.0, ground_y, 0.0), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
        let contact = ContactModel::builder()
            .law(law.clone())
            .ground(ground)
            .foot(FootSpec::default_layout("right", "calcn_r", "toes_r"))
            .build(&model)
            .unwrap();
        let foot = contact.rigid_foot(&model, &data, contact.foot_id("right").unwrap()).unwrap();
        let mut stats = Stats { worst_pose: 0.0, worst_twist: 0.0, columns: 0, skipped: 0 };
        let mut e = FootEvaluation::new(&foot);
        let state = contact.new_state(&model, &data).unwrap();
        foot.evaluate(&contact, &pose, &Motion::zero(), &state, WrenchPoint::FootOrigin, &mut e).unwrap();
        let pressing = e.points.iter().filter(|p| p.force.normal > 5.0).count();
        assert!(
            e.grf.normal_force > 50.0 && (2..8).contains(&pressing),
            "{}: {} N on {pressing} points",
            law.name(),
            e.grf.normal_force
        );
        for _ in 0..6 {
            let twist = Motion::new(rng.vec3(-0.3, 0.3), rng.vec3(-1.0, 1.0));
            let mut state = contact.new_state(&model, &data).unwrap();
            for s in &mut state.points {
                s.set_point += Vector3::new(rng.uniform(-2e-3, 2e-3), 0.0, rng.uniform(-2e-3, 2e-3));
            }
            for about in [WrenchPoint::FootOrigin, WrenchPoint::World(Vector3::new(0.5, ground_y, 0.1))] {
                check(&law, &contact, &foot, &pose, &twist, &state, about, &mut stats);
            }
        }
        println!(
            "subject01 right foot, {}: worst d/dpose {:.2e}, d/dtwist {:.2e}",
            law.name(),
            stats.worst_pose,
            stats.worst_twist
        );
        assert!(stats.skipped * 10 < stats.columns);
    }
}
