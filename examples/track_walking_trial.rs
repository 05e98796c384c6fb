//! Tracks the built-in walking trial (no files needed) and prints how close the tracked motion
//! comes to the trial's known truth, next to the measured (biased, noisy) coordinates.
//! The same task as `examples/python/track_walking_trial.py`.
//!
//! `cargo run --release --example track_walking_trial [-- OUT_FOLDER]` (writes the result files
//! there when given).

use osc::control::track;
use osc::control::walking_trial::{compare_with_truth, demo_trial};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let trial = demo_trial()?;
    let result = track(&trial.model, &trial.motion, &trial.loads, &trial.track_settings, Some(trial.time_range))?;
    let c = compare_with_truth(&result, &trial)?;
    println!("tracked the built-in walking trial, {:.3}–{:.3} s, in {:.3} s", trial.time_range.0, trial.time_range.1, result.wall_time.total);
    println!("{:<18} {:>16} {:>16}", "coordinate", "measured − truth", "tracked − truth");
    for name in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"] {
        let (m, t) = c.coordinate(name).ok_or("coordinate missing")?;
        println!("{name:<18} {m:>14.2} ° {t:>14.2} °");
    }
    for (k, foot) in c.feet.iter().enumerate() {
        println!("{foot:<18} {:>13.1} mm {:>13.1} mm", c.foot_measured_rms_mm[k], c.foot_tracked_rms_mm[k]);
    }
    if let Some(folder) = std::env::args().nth(1) {
        let written = result.write(&folder)?;
        println!("wrote {} files to {folder}", written.len());
    }
    Ok(())
}
