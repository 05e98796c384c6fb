//! Criterion benchmarks of the tracker on subject01 (20-dof model, lumbar locked at 0; belt
//! −1.13 m/s; defaults: Anderson law, 600 Hz, one linearly implicit step per sample):
//! - `simulator_step_subject01_mid_stance`: one `Simulator::step` (controller, contact with its
//!   linearisation, the implicit step's assembly and LU, integration) at the state of a first
//!   `track` run at 1.0 s (right mid-stance, 723 N on the right sole, left foot in swing), the
//!   same step every iteration;
//! - `track_subject01_right_stride`: the whole `track` of the right stride 0.618–1.852 s (with
//!   0.1 s settling): filtering, measured feet, optimal foot trajectories, simulation, inverse
//!   dynamics and metrics, the work split over two threads (`parallel`: the feet, the measured
//!   feet's kinematics, the ID beside the simulation);
//! - `track_subject01_right_stride_one_thread`: the same on one thread (`parallel` off),
//!   the same results;
//! - `track_subject01_right_stride_accurate`: the same with `accurate_settings()` of
//!   `tests/track_support` (weak directions held at 1e5 N/m, refined optimal feet with Simbody's
//!   set-point rule, the model's expected wrench, foot Kp 3e5), the configuration that meets the
//!   joint-angle thresholds.
//!
//! Run: `cargo bench --bench tracking` (reads `$OSC_SHARED/data/opensim-gait2392`, default
//! `../shared`; skips when absent).

#[path = "../tests/track_support/mod.rs"]
mod track_support;

use criterion::{criterion_group, criterion_main, Criterion};
use osc::control::track;
use std::hint::black_box;
use track_support::*;

fn tracking(c: &mut Criterion) {
    let Some(trial) = subject01() else {
        eprintln!("SKIPPED: ../shared not found (set OSC_SHARED); no tracking benchmark run");
        return;
    };
    let settings = settings().build().unwrap();
    let model = &trial.osim.model;
    let first = track(&trial.osim, &trial.motion, &trial.loads, &settings, Some(STRIDE)).unwrap();
    let mut case = StepCase::new(model, &first, &settings, 1.0);
    let (mut q, mut v) = (case.q.clone(), case.v.clone());
    c.bench_function("simulator_step_subject01_mid_stance", |b| {
        b.iter(|| {
            case.step(model, black_box(&mut q), black_box(&mut v)).unwrap();
        })
    });
    let mut group = c.benchmark_group("track");
    group.sample_size(10).measurement_time(std::time::Duration::from_secs(10));
    group.bench_function("track_subject01_right_stride", |b| {
        b.iter(|| track(&trial.osim, black_box(&trial.motion), &trial.loads, &settings, Some(STRIDE)).unwrap())
    });
    let one_thread = track_support::settings().parallel(false).build().unwrap();
    group.bench_function("track_subject01_right_stride_one_thread", |b| {
        b.iter(|| track(&trial.osim, black_box(&trial.motion), &trial.loads, &one_thread, Some(STRIDE)).unwrap())
    });
    let accurate = accurate_settings().build().unwrap();
    group.bench_function("track_subject01_right_stride_accurate", |b| {
        b.iter(|| track(&trial.osim, black_box(&trial.motion), &trial.loads, &accurate, Some(STRIDE)).unwrap())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1)).measurement_time(std::time::Duration::from_secs(5));
    targets = tracking
}
criterion_main!(benches);
