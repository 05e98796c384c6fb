//! OpenSim's inverse dynamics on the subject01 walking trial with the paper's 20-dof model (the
//! lumbar locked): the Rust twin of `crates/osc-py/README_opensim_example.py`.
//! Run: `cargo run --release --example subject01_inverse_dynamics` (data from
//! `$OSC_SHARED/data/opensim-gait2392`, OSC_SHARED defaulting to `../shared`).

#[path = "support/mod.rs"]
mod support;

use osc::io::inverse_dynamics::{inverse_dynamics, InverseDynamicsSettings};
use osc::io::storage::write_storage;
use std::time::Instant;
use support::{subject01, Subject01};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), support::Failure> {
    let Subject01 { osim, motion, loads } = subject01()?;
    println!("subject01 with the lumbar locked: nv = {}, mass = {:.1} kg", osim.model.nv(), osim.model.total_mass());
    for line in &osim.summary.skipped {
        println!("  skipped {line}");
    }
    let settings = InverseDynamicsSettings { lowpass_hz: Some(6.0), time_range: Some((0.5, 2.0)) };
    let t0 = Instant::now();
    let tau = inverse_dynamics(&osim, &motion, Some(&loads), &settings)?;
    let dt = t0.elapsed();
    let out = std::env::temp_dir().join("subject01_id.sto");
    write_storage(&out, &tau)?;
    let knee = tau.column("knee_angle_r_moment")?;
    let peak = knee.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    println!("inverse dynamics: {} rows × {} columns in {:.1} ms, written to {}", tau.nrows(), tau.ncols(), dt.as_secs_f64() * 1e3, out.display());
    println!("peak right knee moment: {peak:.1} N·m");
    Ok(())
}
