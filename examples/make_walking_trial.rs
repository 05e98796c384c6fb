//! Remakes the built-in walking trial (`data/walking_trial/`, see its README): designs a
//! treadmill stride of the built-in model, simulates it with the contact model, and writes the
//! truth and the "measured" copies.
//!
//! `cargo run --release --example make_walking_trial [-- FOLDER]` (default `data/walking_trial`).

use osc::control::walking_trial::{generate_walking_trial, WalkingTrialSettings};
use std::time::Instant;

fn main() {
    let folder = std::env::args().nth(1).unwrap_or_else(|| "data/walking_trial".to_string());
    let start = Instant::now();
    let trial = match generate_walking_trial(&WalkingTrialSettings::default()) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = trial.write(&folder) {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    println!(
        "wrote the walking trial to {folder} in {:.2} s: {} motion rows, {} GRF rows, analysed stride {:.3}–{:.3} s",
        start.elapsed().as_secs_f64(),
        trial.motion.nrows(),
        trial.loads.data.nrows(),
        trial.time_range.0,
        trial.time_range.1
    );
}
