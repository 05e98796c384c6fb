//! Analytic identities of the dynamics on random states, for every URDF in `$OSC_SHARED/models`
//! (free-flyer and fixed base) and for small hand-built trees.

mod common;

use common::{random_configuration, rel_err, Rng};
use nalgebra::{DMatrix, DVector, Vector3};
use osc::core::spatial::{log3, Inertia, Matrix3, Se3};
use osc::core::{
    compute_all_terms, crba, factorize_mass_matrix, forward_dynamics, frame_jacobian, frame_placement,
    get_frame_bias_acceleration, get_frame_velocity, integrate, kinetic_energy, nonlinear_effects, rnea, Data, FrameId,
    CoordinateFunction, CoupledJoint, CubicSpline, JointKind, Model, ModelBuilder, ReferenceFrame, Rk4, SplineEnds,
    TransformAxis,
};

const SAMPLES: u64 = 6;

/// Small trees that exercise what the URDFs do not: prismatic joints, oblique axes, fixed joints
/// carrying mass and frames, branching at a free flyer, a single floating body.
fn hand_built_models() -> Vec<(String, Model)> {
    let body = |m: f64, c: [f64; 3], d: [f64; 3]| {
        Inertia::from_com(m, Vector3::from(c), Matrix3::from_diagonal(&Vector3::from(d)))
    };
    let place = |xyz: [f64; 3], rpy: [f64; 3]| Se3::from_xyz_rpy(xyz, rpy);
    let mut out = Vec::new();

    // Revolute–prismatic–revolute chain with oblique axes on a fixed base.
    let mut b = ModelBuilder::new("rpr_chain");
    let l1 = b
        .add_joint(ModelBuilder::WORLD, "j1", JointKind::Revolute { axis: Vector3::new(0.3, -0.5, 0.8) }, place([0.0, 0.0, 0.1], [0.1, 0.2, 0.3]), body(2.0, [0.1, 0.0, 0.2], [0.02, 0.03, 0.04]))
        .unwrap();
    let l2 = b
        .add_joint(l1, "j2", JointKind::Prismatic { axis: Vector3::new(1.0, 1.0, 0.0) }, place([0.2, 0.1, 0.0], [0.0, -0.4, 0.0]), body(1.5, [0.0, 0.1, 0.0], [0.01, 0.02, 0.02]))
        .unwrap();
    let l3 = b
        .add_joint(l2, "j3", JointKind::Revolute { axis: Vector3::new(0.0, 0.0, 1.0) }, place([0.0, 0.3, 0.0], [0.5, 0.0, 0.2]), body(0.7, [0.05, 0.0, -0.1], [0.005, 0.004, 0.003]))
        .unwrap();
    b.add_frame("tip", l3, place([0.1, 0.2, -0.3], [0.3, 0.2, 0.1])).unwrap();
    out.push(("rpr_chain".to_string(), b.build().unwrap()));

    // A free-flying trunk with two branches; one branch ends in a fixed, massive end link.
    let mut b = ModelBuilder::new("branched");
    let trunk = b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::identity(), body(5.0, [0.0, 0.0, 0.1], [0.2, 0.3, 0.1])).unwrap();
    let mut parent = trunk;
    for (k, side) in ["a", "b"].iter().enumerate() {
        let y = if k == 0 { 0.2 } else { -0.2 };
        let h = b.add_joint(trunk, &format!("hip_{side}"), JointKind::Revolute { axis: Vector3::y() }, place([0.0, y, -0.1], [0.0, 0.0, 0.0]), body(2.0, [0.0, 0.0, -0.2], [0.03, 0.03, 0.01])).unwrap();
        let knee = b.add_joint(h, &format!("knee_{side}"), JointKind::Revolute { axis: Vector3::new(0.1, 1.0, 0.0) }, place([0.0, 0.0, -0.4], [0.0, 0.0, 0.1]), body(1.0, [0.0, 0.0, -0.2], [0.02, 0.02, 0.005])).unwrap();
        let foot = b.add_joint(knee, &format!("weld_{side}"), JointKind::Fixed, place([0.05, 0.0, -0.4], [0.0, 0.3, 0.0]), body(0.8, [0.05, 0.0, 0.0], [0.002, 0.004, 0.004])).unwrap();
        b.add_frame(&format!("foot_{side}"), foot, place([0.1, 0.0, -0.02], [0.0, 0.0, 0.0])).unwrap();
        parent = foot;
    }
    let _ = parent;
    out.push(("branched".to_string(), b.build().unwrap()));

    // A floating pelvis with OpenSim-style function-coupled joints: a Z-X-Y hip and a knee whose
    // rotation drives spline translations of the tibia (scaled, as OpenSim scales its knee).
    let mut b = ModelBuilder::new("coupled_leg");
    let pelvis = b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::identity(), body(10.0, [-0.07, 0.0, 0.0], [0.1, 0.09, 0.05])).unwrap();
    let hip = CoupledJoint::new(
        "hip",
        vec!["hip_flexion".into(), "hip_adduction".into(), "hip_rotation".into()],
        [TransformAxis::identity(Vector3::z(), 0), TransformAxis::identity(Vector3::x(), 1), TransformAxis::identity(Vector3::y(), 2)],
        [TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y()), TransformAxis::zero(Vector3::z())],
        place([0.01, -0.02, 0.03], [0.1, 0.0, -0.2]),
    )
    .unwrap();
    let femur = b.add_joint(pelvis, "hip", JointKind::Coupled(Box::new(hip)), place([-0.07, -0.07, 0.08], [0.0, 0.0, 0.0]), body(8.0, [0.0, -0.17, 0.0], [0.11, 0.03, 0.11])).unwrap();
    let knots: Vec<f64> = (0..7).map(|k| -2.0 + 0.6 * k as f64).collect();
    let tx: Vec<f64> = knots.iter().map(|x: &f64| 0.004 * (1.3 * x).sin() - 0.002 * x).collect();
    let ty: Vec<f64> = knots.iter().map(|x: &f64| -0.40 + 0.01 * x * x).collect();
    let spline = |y: &[f64], ends| CoordinateFunction::Multiplier {
        scale: 1.14,
        inner: Box::new(CoordinateFunction::Spline(CubicSpline::new(&knots, y, ends).unwrap())),
    };
    let knee = CoupledJoint::new(
        "knee",
        vec!["knee_angle".into()],
        [TransformAxis::identity(Vector3::z(), 0), TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y())],
        [
            TransformAxis { axis: Vector3::x(), coordinate: Some(0), function: spline(&tx, SplineEnds::Fmm) },
            TransformAxis { axis: Vector3::y(), coordinate: Some(0), function: spline(&ty, SplineEnds::Natural) },
            TransformAxis { axis: Vector3::z(), coordinate: Some(0), function: CoordinateFunction::Polynomial(vec![0.001, -0.002, 0.003]) },
        ],
        place([0.0, 0.02, 0.0], [0.0, 0.3, 0.0]),
    )
    .unwrap();
    let tibia = b.add_joint(femur, "knee", JointKind::Coupled(Box::new(knee)), Se3::identity(), body(3.5, [0.0, -0.18, 0.0], [0.05, 0.005, 0.05])).unwrap();
    b.add_frame("shank_marker", tibia, place([0.03, -0.3, 0.02], [0.0, 0.0, 0.0])).unwrap();
    out.push(("coupled_leg".to_string(), b.build().unwrap()));

    // One floating rigid body.
    let mut b = ModelBuilder::new("floating_body");
    let f = b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::identity(), body(3.0, [0.1, -0.05, 0.02], [0.05, 0.08, 0.11])).unwrap();
    b.add_frame("marker", f, place([0.3, 0.1, 0.2], [0.2, 0.1, 0.0])).unwrap();
    out.push(("floating_body".to_string(), b.build().unwrap()));
    out
}

fn all_models() -> Vec<(String, Model)> {
    let mut m = common::shared_models();
    m.extend(hand_built_models());
    m
}

fn for_each_state(mut f: impl FnMut(&str, &Model, &mut Data, &[f64], &[f64], &[f64])) {
    for (name, model) in all_models() {
        let mut data = Data::new(&model);
        let mut rng = Rng::new(7);
        for _ in 0..SAMPLES {
            let q = random_configuration(&model, &mut rng);
            let v = rng.vec(model.nv(), -1.0, 1.0);
            let a = rng.vec(model.nv(), -1.0, 1.0);
            f(&name, &model, &mut data, &q, &v, &a);
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for_each_state(|name, model, data, q, _, _| {
        let m = crba(model, data, q).unwrap().clone();
        assert_eq!(m, m.transpose(), "{name}: M not symmetric");
        assert!(m.clone().cholesky().is_some(), "{name}: M not positive definite (dense Cholesky)");
        factorize_mass_matrix(model, data).unwrap_or_else(|e| panic!("{name}: {e}"));
    });
}

#[test]
fn rnea_equals_mass_matrix_times_a_plus_h() {
    for_each_state(|name, model, data, q, v, a| {
        let m = crba(model, data, q).unwrap().clone();
        let h = nonlinear_effects(model, data, q, v).unwrap().clone();
        let tau = rnea(model, data, q, v, a, None).unwrap().clone();
        let expected = &m * DVector::from_column_slice(a) + h;
        let e = rel_err(tau.as_slice(), expected.as_slice());
        assert!(e < 1e-10, "{name}: rnea − (M a + h) relative {e:e}");
    });
}

#[test]
fn crba_columns_equal_rnea_with_unit_accelerations_minus_h() {
    for_each_state(|name, model, data, q, v, _| {
        let m = crba(model, data, q).unwrap().clone();
        let h = nonlinear_effects(model, data, q, v).unwrap().clone();
        for k in 0..model.nv() {
            let mut e_k = vec![0.0; model.nv()];
            e_k[k] = 1.0;
            let col = rnea(model, data, q, v, &e_k, None).unwrap() - &h;
            let e = rel_err(col.as_slice(), m.column(k).as_slice());
            assert!(e < 1e-10, "{name}: column {k} of M vs RNEA, relative {e:e}");
        }
    });
}

#[test]
fn kinetic_energy_is_half_v_m_v() {
    for_each_state(|name, model, data, q, v, _| {
        let m = crba(model, data, q).unwrap().clone();
        let vv = DVector::from_column_slice(v);
        let expected = 0.5 * vv.dot(&(&m * &vv));
        let t = kinetic_energy(model, data, q, v).unwrap();
        assert!((t - expected).abs() <= 1e-12 * expected.abs().max(1.0), "{name}: T {t} vs ½vᵀMv {expected}");
    });
}

/// Frame pose along `q ⊕ t·dir`.
fn pose_along(model: &Model, data: &mut Data, q: &[f64], dir: &[f64], t: f64, frame: FrameId) -> Se3 {
    let step: Vec<f64> = dir.iter().map(|d| d * t).collect();
    let mut qt = vec![0.0; model.nq()];
    integrate(model, q, &step, &mut qt).unwrap();
    frame_placement(model, data, &qt, frame).unwrap()
}

#[test]
fn frame_jacobians_match_finite_differences() {
    let h = 1e-6;
    for_each_state(|name, model, data, q, _, _| {
        let nv = model.nv();
        let mut jac = DMatrix::zeros(6, nv);
        for fi in 0..model.nframes() {
            let f = FrameId(fi);
            for reference in [ReferenceFrame::LocalWorldAligned, ReferenceFrame::Local] {
                frame_jacobian(model, data, q, f, reference, &mut jac).unwrap();
                let x0 = frame_placement(model, data, q, f).unwrap();
                for k in 0..nv {
                    let mut dir = vec![0.0; nv];
                    dir[k] = 1.0;
                    let xp = pose_along(model, data, q, &dir, h, f);
                    let xm = pose_along(model, data, q, &dir, -h, f);
                    let lin = (xp.trans - xm.trans) / (2.0 * h);
                    let ang = (log3(&(xp.rot * x0.rot.transpose())) - log3(&(xm.rot * x0.rot.transpose()))) / (2.0 * h);
                    let (lin, ang) = match reference {
                        ReferenceFrame::LocalWorldAligned => (lin, ang),
                        ReferenceFrame::Local => (x0.rot.transpose() * lin, x0.rot.transpose() * ang),
                    };
                    let fd: Vec<f64> = lin.iter().chain(ang.iter()).copied().collect();
                    let col: Vec<f64> = jac.column(k).iter().copied().collect();
                    let e = rel_err(&col, &fd);
                    assert!(e < 1e-6, "{name}: frame {} dof {k} {reference:?}: J vs FD {e:e}", model.frames()[fi].name);
                }
            }
        }
    });
}

#[test]
fn frame_bias_matches_finite_difference_of_frame_velocity() {
    let h = 1e-5;
    for_each_state(|name, model, data, q, v, _| {
        for fi in 0..model.nframes() {
            let f = FrameId(fi);
            let mut vel_at = |t: f64| {
                let step: Vec<f64> = v.iter().map(|x| x * t).collect();
                let mut qt = vec![0.0; model.nq()];
                integrate(model, q, &step, &mut qt).unwrap();
                compute_all_terms(model, data, &qt, v).unwrap();
                get_frame_velocity(model, data, f, ReferenceFrame::LocalWorldAligned).unwrap().to_vector()
            };
            let fd = (vel_at(h) - vel_at(-h)) / (2.0 * h);
            compute_all_terms(model, data, q, v).unwrap();
            let bias = get_frame_bias_acceleration(model, data, f, ReferenceFrame::LocalWorldAligned).unwrap().to_vector();
            let e = rel_err(bias.as_slice(), fd.as_slice());
            assert!(e < 1e-6, "{name}: frame {}: J̇v vs FD {e:e}", model.frames()[fi].name);
        }
    });
}

#[test]
fn forward_dynamics_inverts_rnea() {
    for_each_state(|name, model, data, q, v, a| {
        let tau = rnea(model, data, q, v, a, None).unwrap().clone();
        let a2 = forward_dynamics(model, data, q, v, tau.as_slice(), None).unwrap().clone();
        let e = rel_err(a2.as_slice(), a);
        assert!(e < 1e-10, "{name}: FD(RNEA(a)) − a relative {e:e}");
        let tau2 = rnea(model, data, q, v, a2.as_slice(), None).unwrap().clone();
        let e = rel_err(tau2.as_slice(), tau.as_slice());
        assert!(e < 1e-10, "{name}: RNEA(FD(τ)) − τ relative {e:e}");
    });
}

#[test]
fn integrate_and_difference_are_inverse() {
    for_each_state(|name, model, _, q, v, _| {
        let mut q1 = vec![0.0; model.nq()];
        integrate(model, q, v, &mut q1).unwrap();
        let mut back = vec![0.0; model.nv()];
        osc::core::difference(model, q, &q1, &mut back).unwrap();
        let e = rel_err(&back, v);
        assert!(e < 1e-12, "{name}: (q ⊕ v) ⊖ q − v relative {e:e}");
    });
}

/// `q ⊕ 0 = q` bit for bit (the free flyer's quaternion is multiplied by the exact identity,
/// not rebuilt from a rotation matrix), and a long walk of small steps keeps the quaternion's
/// norm to rounding without renormalising.
#[test]
fn integrate_by_zero_is_the_identity_and_keeps_the_quaternion_norm() {
    for_each_state(|name, model, _, q, v, _| {
        let mut q1 = vec![0.0; model.nq()];
        integrate(model, q, &vec![0.0; model.nv()], &mut q1).unwrap();
        assert_eq!(q1, q, "{name}: q ⊕ 0");
        let mut qk = q.to_vec();
        let step: Vec<f64> = v.iter().map(|x| x * 1e-3).collect();
        for _ in 0..10_000 {
            integrate(model, &qk.clone(), &step, &mut qk).unwrap();
        }
        for j in model.joints().iter().filter(|j| j.kind == osc::core::JointKind::FreeFlyer) {
            let n0: f64 = q[j.idx_q + 3..j.idx_q + 7].iter().map(|x| x * x).sum::<f64>().sqrt();
            let n1: f64 = qk[j.idx_q + 3..j.idx_q + 7].iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((n1 - n0).abs() < 1e-12, "{name}: quaternion norm {n0} → {n1} after 10⁴ steps");
        }
    });
}

#[test]
fn passive_gravity_free_simulation_conserves_energy() {
    let dt: f64 = 1e-4;
    for (name, model) in all_models() {
        let model = model.with_gravity(Vector3::zeros()).unwrap();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(11);
        let mut q = random_configuration(&model, &mut rng);
        let mut v = rng.vec(model.nv(), -1.0, 1.0);
        let tau = vec![0.0; model.nv()];
        let mut rk4 = Rk4::new(&model);
        let e0 = kinetic_energy(&model, &mut data, &q, &v).unwrap();
        for _ in 0..(1.0 / dt).round() as usize {
            rk4.step(&model, &mut data, &mut q, &mut v, &tau, dt).unwrap();
        }
        let e1 = kinetic_energy(&model, &mut data, &q, &v).unwrap();
        let drift = (e1 - e0).abs() / e0;
        println!("{name}: relative energy drift over 1 s {drift:.2e}");
        assert!(drift < 1e-6, "{name}: energy drift {drift:e} (E0 = {e0}, E1 = {e1})");
    }
}

#[test]
fn task_space_inertia_and_null_space_projector() {
    // Two 6-dof foot tasks need a model with enough dofs on each leg: the gait20 models.
    let mut cases: Vec<(String, Model, Vec<&str>)> = Vec::new();
    for (name, model) in common::shared_models() {
        if name.starts_with("gait20") && name.ends_with("(FreeFlyer)") {
            cases.push((name, model, vec!["foot_r", "foot_l"]));
        }
    }
    for (name, model, feet) in cases {
        let mut data = Data::new(&model);
        let frames: Vec<FrameId> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let mut task = osc::core::TaskSpace::new(&model, &frames).unwrap();
        let mut rng = Rng::new(5);
        for _ in 0..SAMPLES {
            let q = random_configuration(&model, &mut rng);
            let v = rng.vec(model.nv(), -1.0, 1.0);
            compute_all_terms(&model, &mut data, &q, &v).unwrap();
            task.update(&model, &data).unwrap();
            let m = data.mass_matrix.clone();
            let m_inv = m.clone().try_inverse().unwrap();
            let j = &task.jacobian;
            // Λ (J M⁻¹ Jᵀ) = 1, against a dense inverse.
            let lambda_inv = j * &m_inv * j.transpose();
            let id = &task.lambda * &lambda_inv;
            let e = (id - DMatrix::identity(j.nrows(), j.nrows())).amax();
            assert!(e < 1e-8, "{name}: Λ (J M⁻¹ Jᵀ) − 1 = {e:e}");
            // J̄ = M⁻¹ Jᵀ Λ and N = 1 − Jᵀ J̄ᵀ.
            let jbar = &m_inv * j.transpose() * &task.lambda;
            let e = rel_err(task.jbar_t.transpose().as_slice(), jbar.as_slice());
            assert!(e < 1e-8, "{name}: J̄ relative {e:e}");
            // Null-space property: J M⁻¹ N τ = 0 for any τ.
            let tau = DVector::from_vec(rng.vec(model.nv(), -10.0, 10.0));
            let foot_acc = j * &m_inv * (&task.null_projector * &tau);
            let scale = (j * &m_inv * &tau).amax();
            assert!(foot_acc.amax() < 1e-10 * scale.max(1.0), "{name}: J M⁻¹ N τ = {:e}", foot_acc.amax());
            // Applying N without forming it gives the same torques.
            let mut projected = vec![0.0; model.nv()];
            task.project_null_space(tau.as_slice(), &mut projected).unwrap();
            let e = rel_err(&projected, (&task.null_projector * &tau).as_slice());
            assert!(e < 1e-12, "{name}: project_null_space vs N τ relative {e:e}");
            // Bias rows equal the frames' J̇ v.
            for (t, f) in frames.iter().enumerate() {
                let b = get_frame_bias_acceleration(&model, &data, *f, ReferenceFrame::LocalWorldAligned).unwrap().to_vector();
                assert_eq!(task.bias.rows(6 * t, 6).clone_owned(), b);
            }
        }
    }
}

#[test]
fn data_of_another_model_is_refused() {
    let models = hand_built_models();
    let (a, b) = (&models[0].1, &models[1].1);
    let mut data_b = Data::new(b);
    let q = a.neutral();
    let e = crba(a, &mut data_b, &q).unwrap_err();
    assert!(matches!(e, osc::core::Error::DataMismatch { .. }), "{e}");
    assert!(e.to_string().contains("Data::new"), "{e}");
    let e = get_frame_velocity(a, &data_b, FrameId(0), ReferenceFrame::LocalWorldAligned).unwrap_err();
    assert!(matches!(e, osc::core::Error::DataMismatch { .. }), "{e}");
}
