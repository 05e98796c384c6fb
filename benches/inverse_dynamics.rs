//! Criterion benchmark of the inverse dynamics pipeline on subject01 (0.5–2.0 s, 6 Hz low-pass):
//! the OpenSim ID tool's processing (padding, IIR filter, quintic splines) plus RNEA with the
//! ground reactions, from tables already read. Run: `cargo bench --bench inverse_dynamics`.

mod common;

use common::shared_dir;
use criterion::{criterion_group, criterion_main, Criterion};
use osc::io::external_loads::load_data;
use osc::io::inverse_dynamics::{inverse_dynamics, AppliedLoads, InverseDynamicsSettings};
use osc::io::osim::load_osim;
use osc::io::storage::read_storage;
use std::hint::black_box;

fn id(c: &mut Criterion) {
    let Some(shared) = shared_dir() else {
        eprintln!("SKIPPED: ../shared not found (set OSC_SHARED); no inverse dynamics benchmark run");
        return;
    };
    let dir = shared.join("data/opensim-gait2392");
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let motion = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let (loads, data) = load_data(dir.join("subject01_walk1_grf.xml")).unwrap();
    let loads = AppliedLoads { loads, data };
    let settings = InverseDynamicsSettings { lowpass_hz: Some(6.0), time_range: Some((0.5, 2.0)) };
    for (label, model_locks) in [("23dof", vec![]), ("20dof", locks)] {
        let osim = load_osim(dir.join("subject01_simbody.osim"), &model_locks).unwrap();
        c.bench_function(&format!("inverse_dynamics_subject01_0.5-2.0s_{label}"), |b| {
            b.iter(|| inverse_dynamics(&osim, black_box(&motion), Some(&loads), &settings).unwrap())
        });
    }
    c.bench_function("load_osim_subject01", |b| b.iter(|| load_osim(dir.join("subject01_simbody.osim"), &[]).unwrap()));
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(3));
    targets = id
}
criterion_main!(benches);
