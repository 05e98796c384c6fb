//! OpenSim's inverse dynamics on the subject01 walking trial with the paper's 20-dof model (the
//! lumbar locked): the Rust twin of `crates/osc-py/README_opensim_example.py`.
//! Run: `cargo run --release --example subject01_inverse_dynamics` (data from
//! `$OSC_SHARED/data/opensim-gait2392`, OSC_SHARED defaulting to `../shared`).

use osc::io::external_loads::load_data;
use osc::io::inverse_dynamics::{inverse_dynamics, AppliedLoads, InverseDynamicsSettings};
use osc::io::osim::load_osim;
use osc::io::storage::{read_storage, write_storage};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let shared = std::env::var_os("OSC_SHARED")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("shared"));
    let trial = shared.join("data").join("opensim-gait2392");
    if !trial.is_dir() {
        return Err(format!("{} not found: set OSC_SHARED to the folder holding data/opensim-gait2392", trial.display()).into());
    }
    let lock: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = load_osim(trial.join("subject01_simbody.osim"), &lock)?;
    println!("subject01 with the lumbar locked: nv = {}, mass = {:.1} kg", osim.model.nv(), osim.model.total_mass());
    for line in &osim.summary.skipped {
        println!("  skipped {line}");
    }
    let motion = read_storage(trial.join("subject01_walk1_ik.mot"))?;
    let (loads, data) = load_data(trial.join("subject01_walk1_grf.xml"))?;
    let settings = InverseDynamicsSettings { lowpass_hz: Some(6.0), time_range: Some((0.5, 2.0)) };
    let t0 = Instant::now();
    let tau = inverse_dynamics(&osim, &motion, Some(&AppliedLoads { loads, data }), &settings)?;
    let dt = t0.elapsed();
    let out = std::env::temp_dir().join("subject01_id.sto");
    write_storage(&out, &tau)?;
    let knee = tau.column("knee_angle_r_moment")?;
    let peak = knee.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    println!("inverse dynamics: {} rows × {} columns in {:.1} ms, written to {}", tau.nrows(), tau.ncols(), dt.as_secs_f64() * 1e3, out.display());
    println!("peak right knee moment: {peak:.1} N·m");
    Ok(())
}
