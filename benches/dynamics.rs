//! Criterion benchmarks of the dynamics kernels on the shared gait20 and Talos models.
//! Run: `cargo bench --bench dynamics` (needs `../shared`, or OSC_SHARED; skips otherwise).

mod common;

use common::shared_dir;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use osc::core::*;
use osc::io::urdf::{load_urdf, RootJoint};
use std::hint::black_box;

/// A reproducible, moderate state: joint angles 0.3 sin(k), a tilted free flyer.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    for j in model.joints() {
        match j.kind {
            JointKind::FreeFlyer => {
                q[j.idx_q..j.idx_q + 7].copy_from_slice(&[0.1, -0.2, 0.9, 0.0998, 0.0, 0.0, 0.995]);
            }
            JointKind::Fixed => {}
            _ => q[j.idx_q] = 0.3 * (j.idx_q as f64).sin(),
        }
    }
    let n = model.nq();
    let norm = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
    if n >= 7 && matches!(model.joint(1).kind, JointKind::FreeFlyer) {
        for k in 3..7 {
            q[k] /= norm;
        }
    }
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.5 * (k as f64 * 0.7).cos()).collect();
    let a: Vec<f64> = (0..model.nv()).map(|k| 0.4 * (k as f64 * 1.3).sin()).collect();
    (q, v, a)
}

fn bench_model(c: &mut Criterion, label: &str, model: &Model, feet: [&str; 2]) {
    let mut data = Data::new(model);
    let (q, v, a) = state(model);
    let tau = rnea(model, &mut data, &q, &v, &a, None).unwrap().clone();
    let frames = [model.frame_id(feet[0]).unwrap(), model.frame_id(feet[1]).unwrap()];
    let mut task = TaskSpace::new(model, &frames).unwrap();
    let mut jac = DMatrix::zeros(6, model.nv());
    let mut g = c.benchmark_group(label);

    g.bench_function("forward_kinematics", |b| b.iter(|| forward_kinematics(model, &mut data, black_box(&q)).unwrap()));
    g.bench_function("crba", |b| b.iter(|| {
        crba(model, &mut data, black_box(&q)).unwrap();
    }));
    g.bench_function("nonlinear_effects", |b| b.iter(|| {
        nonlinear_effects(model, &mut data, black_box(&q), black_box(&v)).unwrap();
    }));
    g.bench_function("rnea", |b| b.iter(|| {
        rnea(model, &mut data, black_box(&q), black_box(&v), black_box(&a), None).unwrap();
    }));
    forward_kinematics_velocity(model, &mut data, &q, &v).unwrap();
    g.bench_function("two_foot_jacobians_and_bias_from_kinematics", |b| b.iter(|| {
        for f in frames {
            get_frame_jacobian(model, &data, f, ReferenceFrame::LocalWorldAligned, &mut jac).unwrap();
            black_box(get_frame_bias_acceleration(model, &data, f, ReferenceFrame::LocalWorldAligned).unwrap());
        }
    }));
    g.bench_function("two_foot_jacobians_and_bias_with_kinematics", |b| b.iter(|| {
        forward_kinematics_velocity(model, &mut data, black_box(&q), black_box(&v)).unwrap();
        for f in frames {
            get_frame_jacobian(model, &data, f, ReferenceFrame::LocalWorldAligned, &mut jac).unwrap();
            black_box(get_frame_bias_acceleration(model, &data, f, ReferenceFrame::LocalWorldAligned).unwrap());
        }
    }));
    crba(model, &mut data, &q).unwrap();
    g.bench_function("cholesky_tree_factorisation", |b| b.iter(|| factorize_mass_matrix(model, &mut data).unwrap()));
    let m = data.mass_matrix.clone();
    g.bench_function("cholesky_dense_nalgebra", |b| b.iter(|| black_box(black_box(&m).clone().cholesky().unwrap())));
    g.bench_function("forward_dynamics", |b| b.iter(|| {
        forward_dynamics(model, &mut data, black_box(&q), black_box(&v), black_box(tau.as_slice()), None).unwrap();
    }));
    g.bench_function("osc_step", |b| b.iter(|| {
        compute_all_terms(model, &mut data, black_box(&q), black_box(&v)).unwrap();
        task.update(model, &data).unwrap();
    }));
    let mut projected = TaskSpace::new(model, &frames).unwrap();
    projected.form_null_projector = false;
    let tau_j: Vec<f64> = (0..model.nv()).map(|k| (k as f64).cos()).collect();
    let mut n_tau = vec![0.0; model.nv()];
    g.bench_function("osc_step_null_space_applied_not_formed", |b| b.iter(|| {
        compute_all_terms(model, &mut data, black_box(&q), black_box(&v)).unwrap();
        projected.update(model, &data).unwrap();
        projected.project_null_space(black_box(&tau_j), &mut n_tau).unwrap();
    }));
    let mut ctl = osc::control::OscController::new(model, &frames, osc::control::ControllerSettings::default()).unwrap();
    let targets: Vec<osc::control::FootTarget> = frames
        .iter()
        .map(|&f| osc::control::FootTarget {
            pose: frame_placement(model, &mut data, &q, f).unwrap(),
            velocity: osc::core::spatial::Motion::zero(),
            acceleration: osc::core::spatial::Motion::zero(),
        })
        .collect();
    let expected = vec![osc::core::spatial::Force::new([0.0, 0.0, 300.0].into(), [0.0; 3].into()); 2];
    let (q_ref, v_ref) = (q.clone(), vec![0.0; model.nv()]);
    g.bench_function("controller_step", |b| b.iter(|| {
        ctl.compute(model, &mut data, black_box(&q), black_box(&v), &targets, &expected, (&q_ref, &v_ref, &v_ref)).unwrap();
    }));
    g.bench_function("compute_all_terms", |b| b.iter(|| {
        compute_all_terms(model, &mut data, black_box(&q), black_box(&v)).unwrap();
    }));
    g.finish();
}

fn dynamics(c: &mut Criterion) {
    let Some(shared) = shared_dir() else {
        eprintln!("SKIPPED: ../shared not found (set OSC_SHARED); no dynamics benchmarks run");
        return;
    };
    let gait20 = load_urdf(shared.join("models/gait20.urdf"), RootJoint::FreeFlyer).unwrap();
    bench_model(c, "gait20", &gait20, ["foot_r", "foot_l"]);
    let talos = load_urdf(shared.join("models/talos_stripped.urdf"), RootJoint::FreeFlyer).unwrap();
    bench_model(c, "talos", &talos, ["left_sole_link", "right_sole_link"]);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = dynamics
}
criterion_main!(benches);
