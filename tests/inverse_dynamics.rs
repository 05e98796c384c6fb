//! Trial-level inverse dynamics against OpenSim's own ID tool on subject01 (23-dof model, and the
//! 20-dof model with the lumbar locked): per coordinate, the RMS difference over 0.55–1.95 s must
//! stay within 2 % of that coordinate's peak |τ|.

mod common;

use osc::io::external_loads::load_data;
use osc::io::inverse_dynamics::{inverse_dynamics, AppliedLoads, InverseDynamicsSettings};
use osc::io::osim::load_osim;
use osc::io::storage::read_storage;
use osc::io::table::Table;

const WINDOW: (f64, f64) = (0.55, 1.95);
const LIMIT_PERCENT: f64 = 2.0;

/// Per reference column: (label, RMS difference, peak |τ|), over the window, rows matched by time.
fn compare(ours: &Table, reference: &Table) -> Vec<(String, f64, f64)> {
    let mut rows = Vec::new();
    for label in reference.labels() {
        let theirs = reference.column(label).unwrap();
        let mine = ours.column(label).unwrap_or_else(|_| panic!("our output has no column {label}"));
        let (mut sum, mut n, mut peak) = (0.0, 0usize, 0.0f64);
        for (i, &t) in reference.time().iter().enumerate() {
            if t < WINDOW.0 || t > WINDOW.1 {
                continue;
            }
            let j = ours.time().iter().position(|&s| (s - t).abs() < 1e-5).unwrap_or_else(|| panic!("no row of ours at t = {t}"));
            sum += (mine[j] - theirs[i]).powi(2);
            n += 1;
            peak = peak.max(theirs[i].abs());
        }
        rows.push((label.clone(), (sum / n as f64).sqrt(), peak));
    }
    rows
}

fn run(model_file: &str, locks: &[(String, Option<f64>)], reference_file: &str) {
    let Some(shared) = common::shared_dir() else { return };
    let dir = shared.join("data").join("opensim-gait2392");
    let osim = load_osim(dir.join(model_file), locks).unwrap();
    let motion = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let (loads, data) = load_data(dir.join("subject01_walk1_grf.xml")).unwrap();
    let settings = InverseDynamicsSettings { lowpass_hz: Some(6.0), time_range: Some((0.5, 2.0)) };
    let ours = inverse_dynamics(&osim, &motion, Some(&AppliedLoads { loads, data }), &settings).unwrap();
    let reference = read_storage(dir.join("reference").join("id").join(reference_file)).unwrap();
    let rows = compare(&ours, &reference);
    println!("\n{model_file} vs {reference_file}: RMS difference over {:?} s, % of peak |τ| (limit {LIMIT_PERCENT} %)", WINDOW);
    let mut failures = Vec::new();
    for (label, rms, peak) in &rows {
        let pct = 100.0 * rms / peak.max(1e-9);
        println!("  {label:<26} rms {rms:>9.2e}  peak {peak:>9.3}  {pct:>9.2e} %");
        if pct > LIMIT_PERCENT {
            failures.push(format!("{label}: {pct:.3} %"));
        }
    }
    assert!(failures.is_empty(), "{model_file}: over {LIMIT_PERCENT} %: {}", failures.join(", "));
}

#[test]
fn id_of_subject01_matches_opensim_23_dof() {
    run("subject01_simbody.osim", &[], "opensim_id_subject01_simbody_0.5-2.0s.sto");
}

#[test]
fn id_of_subject01_matches_opensim_20_dof_locked_lumbar() {
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    run("subject01_simbody.osim", &locks, "opensim_id_subject01_simbody_20dof_0.5-2.0s.sto");
}
