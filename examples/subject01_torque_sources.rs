//! Where the tracker's joint torques part from OpenSim's inverse dynamics on subject01: the
//! simulated kinematics or the simulated ground reactions. After one `track` of the right stride
//! (the defaults, or `--accurate` for `TrackSettings::accurate_builder`), inverse dynamics is
//! run again with each input taken from the simulation or from the measurement, and with single
//! GRF components taken from the simulation, and each is correlated with the ID of the measured
//! data (the `torque_correlation_vs_id` reference). BENCHMARKS.md, "Where the hip torque's
//! difference comes from".
//! Run: `cargo run --release --example subject01_torque_sources [-- --accurate]` (data from
//! `$OSC_SHARED/data/opensim-gait2392`, OSC_SHARED defaulting to `../shared`).

#[path = "support/mod.rs"]
mod support;

use osc::control::{track, TrackSettings, TrackingResult};
use osc::core::spatial::Vector3;
use osc::io::inverse_dynamics::{inverse_dynamics, AppliedLoads, InverseDynamicsSettings};
use osc::io::table::Table;
use support::{subject01, Failure, Subject01};

const STRIDE: (f64, f64) = (0.618, 1.852);
const COORDINATES: [&str; 6] = ["hip_flexion_r", "hip_flexion_l", "knee_angle_r", "knee_angle_l", "ankle_angle_r", "ankle_angle_l"];

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Failure> {
    let Subject01 { osim, motion, loads: measured_loads } = subject01()?;
    let accurate = std::env::args().any(|a| a == "--accurate");
    let builder = if accurate { TrackSettings::accurate_builder() } else { TrackSettings::builder() };
    let settings = builder.belt_velocity(Vector3::new(-1.13, 0.0, 0.0)).build()?;
    let r = track(&osim, &motion, &measured_loads, &settings, Some(STRIDE))?;
    let simulated_motion = r.simulated_motion()?;
    let simulated_loads = r.simulated_loads()?;
    let id = |m: &Table, l: &AppliedLoads, lowpass_hz: Option<f64>| -> Result<Table, Failure> {
        Ok(inverse_dynamics(&osim, m, Some(l), &InverseDynamicsSettings { lowpass_hz, time_range: Some(STRIDE) })?)
    };

    println!("subject01 right stride, {}: correlation of each torque with ID of the measured data", if accurate { "accurate configuration" } else { "defaults" });
    println!("(kinematics: measured = the IK motion low-passed at 6 Hz as ID; simulated = the tracker's, unfiltered or at 6 Hz)");
    let reference = &r.inverse_dynamics;
    let header = |first: &str| {
        print!("{first:42}");
        for c in COORDINATES {
            print!(" {c:>16}");
        }
        println!();
    };
    let row = |label: &str, time: &[f64], column: &dyn Fn(&str) -> Option<Vec<f64>>| -> Result<(), Failure> {
        print!("{label:42}");
        for c in COORDINATES {
            let name = format!("{c}_moment");
            let values = column(&name).ok_or_else(|| format!("no {name}"))?;
            let sim: Vec<f64> = reference.time().iter().map(|&t| linear(time, &values, t)).collect();
            print!(" {:16.3}", correlation(&sim, reference.column(&name)?));
        }
        println!();
        Ok(())
    };
    header("kinematics / ground reactions");
    row("tracker's torques", &r.time, &|name| tracker_torque(&r, name))?;
    for (label, m, l, lowpass) in [
        ("simulated / simulated", &simulated_motion, &simulated_loads, None),
        ("simulated at 6 Hz / simulated", &simulated_motion, &simulated_loads, Some(6.0)),
        ("measured / simulated", &motion, &simulated_loads, Some(6.0)),
        ("simulated / measured", &simulated_motion, &measured_loads, None),
        ("simulated at 6 Hz / measured", &simulated_motion, &measured_loads, Some(6.0)),
    ] {
        let table = id(m, l, lowpass)?;
        row(label, table.time(), &|name| table.column(name).ok().map(<[f64]>::to_vec))?;
    }

    // The measured kinematics and GRF, one GRF component from the simulation.
    println!();
    header("measured, with one GRF component simulated");
    let measured_grf = r.tables()?.into_iter().find(|(n, _)| *n == "grf_measured.sto").map(|(_, t)| t).ok_or("no grf_measured.sto")?;
    for (label, suffix) in [
        ("fore-aft force (x)", "_force_vx"),
        ("vertical force (y)", "_force_vy"),
        ("lateral force (z)", "_force_vz"),
        ("COP fore-aft (x)", "_force_px"),
        ("COP lateral (z)", "_force_pz"),
        ("free moment", "_torque_y"),
    ] {
        let mut hybrid = simulated_loads.clone();
        for name in hybrid.data.labels().to_vec() {
            if name != "time" && !name.ends_with(suffix) {
                let measured = measured_grf.column(&name)?.to_vec();
                hybrid.data.column_mut(&name)?.copy_from_slice(&measured);
            }
        }
        let table = id(&motion, &hybrid, Some(6.0))?;
        row(label, table.time(), &|name| table.column(name).ok().map(<[f64]>::to_vec))?;
    }
    Ok(())
}

/// The tracker's generalized force of the coordinate whose ID column is `name`, per sample.
fn tracker_torque(r: &TrackingResult, name: &str) -> Option<Vec<f64>> {
    let coordinate = name.trim_end_matches("_moment");
    let c = r.coordinate_names.iter().position(|n| n == coordinate)?;
    Some(r.tau.iter().map(|row| row[c]).collect())
}

/// `values` at `t`, linear between the samples at `time` (as the metrics take the tracker's).
fn linear(time: &[f64], values: &[f64], t: f64) -> f64 {
    let k = time.partition_point(|&s| s < t).clamp(1, time.len() - 1);
    let s = (t - time[k - 1]) / (time[k] - time[k - 1]);
    values[k - 1] * (1.0 - s) + values[k] * s
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma) * (x - ma);
        bb += (y - mb) * (y - mb);
    }
    ab / (aa * bb).sqrt()
}
