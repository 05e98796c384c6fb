//! The operational-space controller's two defining properties (METHOD §3–4): with the simulated
//! contact wrench equal to the expected one the feet accelerate exactly as desired,
//! `J v̇ + J̇ v = a*`, and the null-space joint torques never change that.

mod common;
#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use common::{random_configuration, Rng};
use nalgebra::{DVector, Vector3};
use osc::control::{ControllerSettings, FootTarget, JointTracking, OscController};
use osc::core::spatial::{exp3, Force, Motion, Se3};
use osc::core::{forward_dynamics, get_frame_bias_acceleration, get_frame_jacobian, Data, FrameId, Model, ReferenceFrame};
use osc::io::osim::load_osim;
use osc::io::urdf::{load_urdf, RootJoint};

fn models() -> Vec<(String, Model, [&'static str; 2])> {
    let Some(shared) = common::shared_dir() else { return Vec::new() };
    let gait20 = load_urdf(shared.join("models/gait20.urdf"), RootJoint::FreeFlyer).unwrap();
    let lock: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let subject01 = load_osim(shared.join("data/opensim-gait2392/subject01_simbody.osim"), &lock).unwrap().model;
    vec![("gait20".into(), gait20, ["foot_r", "foot_l"]), ("subject01 20 dof".into(), subject01, ["calcn_r", "calcn_l"])]
}

/// Random targets near the current feet, random expected wrenches, random joint reference.
struct Case {
    q: Vec<f64>,
    v: Vec<f64>,
    targets: Vec<FootTarget>,
    expected: Vec<Force>,
    q_ref: Vec<f64>,
    v_ref: Vec<f64>,
    a_ref: Vec<f64>,
}

fn case(model: &Model, data: &mut Data, feet: &[FrameId], rng: &mut Rng) -> Case {
    let q = random_configuration(model, rng);
    let v = rng.vec(model.nv(), -1.0, 1.0);
    let mut targets = Vec::new();
    for &f in feet {
        let x = osc::core::frame_placement(model, data, &q, f).unwrap();
        let dp = Vector3::from_vec(rng.vec(3, -0.02, 0.02));
        let dr = exp3(&Vector3::from_vec(rng.vec(3, -0.05, 0.05)));
        let m = |rng: &mut Rng, s: f64| Motion::new(Vector3::from_vec(rng.vec(3, -s, s)), Vector3::from_vec(rng.vec(3, -s, s)));
        targets.push(FootTarget { pose: Se3::new(dr * x.rot, x.trans + dp), velocity: m(rng, 0.5), acceleration: m(rng, 2.0) });
    }
    let expected = feet
        .iter()
        .map(|_| Force::new(Vector3::new(rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0), rng.uniform(200.0, 600.0)), Vector3::from_vec(rng.vec(3, -5.0, 5.0))))
        .collect();
    let q_ref = random_configuration(model, rng);
    let (v_ref, a_ref) = (rng.vec(model.nv(), -1.0, 1.0), rng.vec(model.nv(), -1.0, 1.0));
    Case { q, v, targets, expected, q_ref, v_ref, a_ref }
}

/// Foot accelerations `J v̇ + J̇ v` under `tau` with the expected wrenches acting on the feet.
fn foot_accelerations(model: &Model, data: &mut Data, feet: &[FrameId], c: &Case, tau: &DVector<f64>) -> DVector<f64> {
    let mut fext = vec![Force::zero(); model.njoints()];
    for (f, w) in feet.iter().zip(&c.expected) {
        let p = osc::core::frame_placement(model, data, &c.q, *f).unwrap().trans;
        fext[model.frame(*f).unwrap().joint] += w.about_origin_from_point(&p);
    }
    let vdot = forward_dynamics(model, data, &c.q, &c.v, tau.as_slice(), Some(&fext)).unwrap().clone();
    let mut out = DVector::zeros(6 * feet.len());
    let mut jac = nalgebra::DMatrix::zeros(6, model.nv());
    for (t, &f) in feet.iter().enumerate() {
        get_frame_jacobian(model, data, f, ReferenceFrame::LocalWorldAligned, &mut jac).unwrap();
        let bias = get_frame_bias_acceleration(model, data, f, ReferenceFrame::LocalWorldAligned).unwrap().to_vector();
        out.rows_mut(6 * t, 6).copy_from(&(&jac * &vdot + bias));
    }
    out
}

#[test]
fn feet_accelerate_as_desired_when_the_contact_wrench_is_the_expected_one() {
    for (name, model, feet) in models() {
        let feet: Vec<FrameId> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(21);
        for tracking in [JointTracking::Pd, JointTracking::Decoupled, JointTracking::DecoupledRoot] {
            let settings = ControllerSettings::builder().joint_tracking(tracking).build().unwrap();
            let mut ctl = OscController::new(&model, &feet, settings).unwrap();
            for _ in 0..5 {
                let c = case(&model, &mut data, &feet, &mut rng);
                let tau = ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets, &c.expected, (&c.q_ref, &c.v_ref, &c.a_ref)).unwrap().clone();
                let a_star = ctl.desired_acceleration.clone();
                let acc = foot_accelerations(&model, &mut data, &feet, &c, &tau);
                let e = common::rel_err(acc.as_slice(), a_star.as_slice());
                assert!(e < 1e-9, "{name} {tracking:?}: J v̇ + J̇v − a* relative {e:e}");
                // The null-space part changes the joints, not the feet.
                let task_only = ctl.tau_task.clone();
                let acc_task = foot_accelerations(&model, &mut data, &feet, &c, &task_only);
                let e = common::rel_err(acc.as_slice(), acc_task.as_slice());
                assert!(e < 1e-9, "{name} {tracking:?}: N τ_j moved the feet ({e:e})");
                assert!(ctl.tau_null.amax() > 1e-3, "{name}: the joint term is not exercised");
                assert_eq!(ctl.residuals().len(), 6);
                if tracking == JointTracking::DecoupledRoot {
                    check_root_decoupled(&model, &mut data, &ctl, &c);
                }
            }
        }
    }
}

/// `DecoupledRoot`: `τ_j = M S_r (q̈_ref + Kp e + Kv ė)_root + (Kp e + Kv ė)_joints`, rebuilt
/// from the mass matrix and the gains.
fn check_root_decoupled(model: &Model, data: &mut Data, ctl: &OscController, c: &Case) {
    let nv = model.nv();
    let m = osc::core::crba(model, data, &c.q).unwrap().clone();
    let mut e = vec![0.0; nv];
    osc::core::difference(model, &c.q, &c.q_ref, &mut e).unwrap();
    let (kp, kv) = ctl.joint_gains();
    let root = ctl.root_dofs();
    let pd = |k: usize| kp[k] * e[k] + kv[k] * (c.v_ref[k] - c.v[k]);
    let a = DVector::from_fn(nv, |k, _| if root.contains(&k) { c.a_ref[k] + pd(k) } else { 0.0 });
    let mut expect = &m * a;
    for k in (0..nv).filter(|k| !root.contains(k)) {
        expect[k] += pd(k);
    }
    let err = common::rel_err(ctl.tau_joint.as_slice(), expect.as_slice());
    assert!(err < 1e-12, "DecoupledRoot τ_j relative error {err:e}");
}

#[test]
fn the_closed_loop_decays_foot_errors_at_the_chosen_gains() {
    // With a* built from pure PD (target at rest), a* equals Kp e − Kv V: check the formula on
    // one foot by reading back the error from the controller's inputs.
    for (name, model, feet) in models().into_iter().take(1) {
        let feet: Vec<FrameId> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(5);
        let settings = ControllerSettings::builder().foot_gains(100.0, None).build().unwrap();
        assert_eq!(settings.foot_kv, 20.0, "Kv defaults to 2√Kp");
        let mut ctl = OscController::new(&model, &feet, settings).unwrap();
        let mut c = case(&model, &mut data, &feet, &mut rng);
        c.v.iter_mut().for_each(|x| *x = 0.0);
        for t in &mut c.targets {
            t.velocity = Motion::zero();
            t.acceleration = Motion::zero();
        }
        ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets, &c.expected, (&c.q_ref, &c.v_ref, &c.a_ref)).unwrap();
        for (t, &f) in feet.iter().enumerate() {
            let x = osc::core::frame_placement(&model, &mut data, &c.q, f).unwrap();
            let e_p = c.targets[t].pose.trans - x.trans;
            for r in 0..3 {
                assert!((ctl.desired_acceleration[6 * t + r] - 100.0 * e_p[r]).abs() < 1e-12, "{name}");
            }
        }
    }
}

#[test]
fn bad_controller_inputs_are_refused() {
    assert!(ControllerSettings::builder().foot_gains(-1.0, None).build().is_err());
    assert!(ControllerSettings::builder().joint_gains(f64::NAN, None).build().is_err());
    for (_, model, feet) in models().into_iter().take(1) {
        let feet: Vec<FrameId> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let mut data = Data::new(&model);
        let mut ctl = OscController::new(&model, &feet, ControllerSettings::default()).unwrap();
        let mut c = case(&model, &mut data, &feet, &mut Rng::new(2));
        let e = ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets[..1], &c.expected, (&c.q_ref, &c.v_ref, &c.a_ref)).unwrap_err();
        assert!(e.to_string().contains("foot targets"), "{e}");
        c.targets[0].acceleration.lin.x = f64::NAN;
        let e = ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets, &c.expected, (&c.q_ref, &c.v_ref, &c.a_ref)).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
    }
}

#[test]
fn a_controller_step_does_not_allocate() {
    for (name, model, feet) in models() {
        let feet: Vec<FrameId> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let mut data = Data::new(&model);
        let mut ctl = OscController::new(&model, &feet, ControllerSettings::default()).unwrap();
        let c = case(&model, &mut data, &feet, &mut Rng::new(8));
        let reference = (c.q_ref.as_slice(), c.v_ref.as_slice(), c.a_ref.as_slice());
        ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets, &c.expected, reference).unwrap();
        let n = counting_alloc::allocations(|| {
            ctl.compute(&model, &mut data, &c.q, &c.v, &c.targets, &c.expected, reference).unwrap();
        });
        assert_eq!(n, 0, "{name}: {n} allocations in a controller step");
    }
}
