//! Loads the 20-dof lower-body URDF, prints its dofs, mass matrix and bias forces, and times the
//! mass matrix. Run: `cargo run --release --example gait20_mass_matrix [path/to/model.urdf]`
//! (default: `$OSC_SHARED/models/gait20.urdf`, OSC_SHARED defaulting to `../shared`).

#[path = "support/mod.rs"]
mod support;

use osc::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), support::Failure> {
    let path = match std::env::args().nth(1) {
        Some(p) => PathBuf::from(p),
        None => support::shared_path("models/gait20.urdf")
            .map_err(|e| format!("{e} (or pass a URDF path)"))?,
    };
    let model = load_urdf(&path, RootJoint::FreeFlyer)?;
    let mut data = Data::new(&model);
    println!("{}: nq = {}, nv = {}, mass = {:.3} kg", path.display(), model.nq(), model.nv(), model.total_mass());
    println!("joints: {}", model.joint_names()[1..].join(", "));

    // Standing, knees bent 20°, walking forward at 1.2 m/s.
    let mut q = model.neutral();
    q[2] = 0.95;
    for knee in ["knee_r", "knee_l"] {
        let j = model.joint(model.joint_id(knee)?);
        q[j.idx_q] = 20f64.to_radians();
    }
    let mut v = vec![0.0; model.nv()];
    v[0] = 1.2;

    let m = crba(&model, &mut data, &q)?.clone();
    println!("\nmass matrix M(q) [{} × {}]:", m.nrows(), m.ncols());
    for r in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|c| format!("{:7.3}", m[(r, c)])).collect();
        println!("  {}", row.join(" "));
    }
    let h = nonlinear_effects(&model, &mut data, &q, &v)?;
    println!("\nbias forces h(q, v) = b + g:\n  {:?}", h.iter().map(|x| (x * 1e3).round() / 1e3).collect::<Vec<_>>());

    let n = 100_000;
    let t0 = Instant::now();
    for _ in 0..n {
        crba(&model, &mut data, std::hint::black_box(&q))?;
    }
    let dt = t0.elapsed().as_secs_f64() / n as f64;
    println!("\ncrba (with forward kinematics): {:.3} µs per call (mean of {n}; see BENCHMARKS.md for criterion medians)", dt * 1e6);
    Ok(())
}
