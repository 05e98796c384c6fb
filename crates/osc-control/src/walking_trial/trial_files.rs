//! The trial as OpenSim files: building the tables from the simulation's record (truth and
//! "measured" copies), writing them to a folder and reading them back.
//!
//! Files (in `data/walking_trial/`):
//! - `walk_ik.mot`: measured coordinates (degrees), truth + offsets + noise;
//! - `walk_grf.mot` + `walk_grf.xml`: measured ground reactions, OpenSim GRF columns
//!   (`ground_force_v*`, `ground_force_p*`, `ground_torque_*` for `calcn_r`, the same with `1_`
//!   for `calcn_l`) and the ExternalLoads that apply them;
//! - `walk_truth.mot`, `walk_truth_grf.mot`, `walk_truth_forces.sto`: the true coordinates,
//!   ground reactions and generalized forces at the motion's rate;
//! - `trial.json`: what the trial was made from (model size, belt, offsets, noise, seed) and the
//!   analysed stride.

use super::noise::Gaussian;
use super::ground_reactions::TrialSample;
use super::{trial_track_settings, WalkingTrial, WalkingTrialSettings};
use crate::error::ControlError;
use crate::track_settings::TrackSettings;
use osc_contact::GroundReaction;
use osc_io::external_loads::parse_external_loads;
use osc_io::inverse_dynamics::AppliedLoads;
use osc_io::osim::{MotionType, OsimModel};
use osc_io::storage::{format_storage, parse_storage};
use osc_io::table::Table;
use serde_json::json;
use std::path::Path;

/// The trial's file names, in the order [`WalkingTrial::write`] writes them.
pub const TRIAL_FILES: [&str; 7] =
    ["walk_ik.mot", "walk_grf.mot", "walk_grf.xml", "walk_truth.mot", "walk_truth_grf.mot", "walk_truth_forces.sto", "trial.json"];

/// Values are stored to 1e-6 (degrees, metres, newtons): far below the noise, and short files.
fn stored(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

const FEET: [(&str, &str); 2] = [("calcn_r", ""), ("calcn_l", "1_")];

/// The GRF columns of OpenSim's GRF files: per foot force and COP, then per foot torque.
fn grf_labels() -> Vec<String> {
    let mut labels = Vec::new();
    for (_, p) in FEET {
        for a in ["x", "y", "z"] {
            labels.push(format!("{p}ground_force_v{a}"));
        }
        for a in ["x", "y", "z"] {
            labels.push(format!("{p}ground_force_p{a}"));
        }
    }
    for (_, p) in FEET {
        for a in ["x", "y", "z"] {
            labels.push(format!("{p}ground_torque_{a}"));
        }
    }
    labels
}

/// One GRF row from the feet's ground reactions (free moment about the COP; COP 0 while a foot
/// is unloaded, as force-plate software writes it).
fn grf_row(grf: &[GroundReaction], noise: Option<(&mut Gaussian, &WalkingTrialSettings)>) -> Vec<f64> {
    let mut row = Vec::with_capacity(18);
    let mut jitter: Vec<f64> = vec![0.0; 18];
    if let Some((g, s)) = noise {
        for (k, j) in jitter.iter_mut().enumerate() {
            let sd = match k % 18 {
                0..=2 | 6..=8 => s.force_noise,
                3..=5 | 9..=11 => s.cop_noise,
                _ => s.moment_noise,
            };
            *j = sd * g.sample();
        }
    }
    for (f, r) in grf.iter().enumerate() {
        for a in 0..3 {
            row.push(r.force[a] + jitter[6 * f + a]);
        }
        for a in 0..3 {
            // The COP lies on the plane (y = 0): noise only along it.
            let cop = if r.loaded { r.cop[a] + if a == 1 { 0.0 } else { jitter[6 * f + 3 + a] } } else { 0.0 };
            row.push(cop);
        }
    }
    for (f, r) in grf.iter().enumerate() {
        for a in 0..3 {
            // The free moment is along the normal (y).
            let m = if r.loaded { r.free_moment[a] + if a == 1 { jitter[12 + 3 * f + a] } else { 0.0 } } else { 0.0 };
            row.push(m);
        }
    }
    row
}

fn table(name: &str, time: Vec<f64>, labels: Vec<String>, rows: &[Vec<f64>], in_degrees: bool) -> Result<Table, ControlError> {
    let columns = (0..labels.len()).map(|j| rows.iter().map(|r| stored(r[j])).collect()).collect();
    let mut t = Table::new(name, time, labels, columns)?;
    t.set_in_degrees(in_degrees);
    Ok(t)
}

fn external_loads_xml() -> String {
    let mut forces = String::new();
    for (k, (body, p)) in FEET.iter().enumerate() {
        forces.push_str(&format!(
            "      <ExternalForce name=\"{body}_plate{k}\">\n        <isDisabled>false</isDisabled>\n        <applied_to_body>{body}</applied_to_body>\n        <force_expressed_in_body>ground</force_expressed_in_body>\n        <point_expressed_in_body>ground</point_expressed_in_body>\n        <force_identifier>{p}ground_force_v</force_identifier>\n        <point_identifier>{p}ground_force_p</point_identifier>\n        <torque_identifier>{p}ground_torque_</torque_identifier>\n      </ExternalForce>\n"
        ));
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- The built-in walking trial's force plates (made by osc: data/walking_trial/README.md). -->\n<OpenSimDocument Version=\"30000\">\n  <ExternalLoads name=\"walking_trial\">\n    <objects>\n{forces}    </objects>\n    <datafile>walk_grf.mot</datafile>\n  </ExternalLoads>\n</OpenSimDocument>\n"
    )
}

/// The tables of the trial from the truth's samples (at the GRF rate from t = 0).
pub(super) fn assemble(
    s: &WalkingTrialSettings,
    osim: OsimModel,
    samples: &[TrialSample],
    track_settings: TrackSettings,
) -> Result<WalkingTrial, ControlError> {
    let model = &osim.model;
    let per_motion = (s.grf_rate / s.motion_rate).round() as usize;
    if per_motion == 0 || ((per_motion as f64) * s.motion_rate - s.grf_rate).abs() > 1e-9 {
        return Err(ControlError::BadInput(format!("the GRF rate {} Hz is not a multiple of the motion rate {} Hz", s.grf_rate, s.motion_rate)));
    }
    let names: Vec<String> = osim.coordinates.iter().map(|c| c.name.clone()).collect();
    let dofs: Vec<usize> = names.iter().map(|n| model.dof_index(n)).collect::<Result<_, _>>()?;
    let rotational: Vec<bool> = osim.coordinates.iter().map(|c| c.motion == MotionType::Rotational).collect();
    let coords = |q: &[f64]| -> Vec<f64> {
        dofs.iter().zip(&rotational).map(|(&d, &rot)| if rot { q[d].to_degrees() } else { q[d] }).collect()
    };
    let motion_samples: Vec<&TrialSample> = samples.iter().step_by(per_motion).collect();
    let motion_time: Vec<f64> = (0..motion_samples.len()).map(|i| i as f64 / s.motion_rate).collect();
    let grf_time: Vec<f64> = (0..samples.len()).map(|i| i as f64 / s.grf_rate).collect();

    let truth_rows: Vec<Vec<f64>> = motion_samples.iter().map(|r| coords(&r.q)).collect();
    let truth = table("walking_trial_truth", motion_time.clone(), names.clone(), &truth_rows, true)?;

    let mut noise = Gaussian::new(s.seed);
    let mut offsets = vec![0.0; names.len()];
    for (name, value) in &s.biases {
        let j = names.iter().position(|n| n == name).ok_or_else(|| {
            ControlError::BadInput(format!("bias on {name}: the built-in model has no such coordinate"))
        })?;
        offsets[j] = *value;
    }
    let measured_rows: Vec<Vec<f64>> = truth_rows
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .map(|(j, x)| x + offsets[j] + noise.sample() * if rotational[j] { s.angle_noise_deg } else { s.translation_noise })
                .collect()
        })
        .collect();
    let motion = table("walk_ik", motion_time.clone(), names.clone(), &measured_rows, true)?;

    let truth_grf_rows: Vec<Vec<f64>> = motion_samples.iter().map(|r| grf_row(&r.grf, None)).collect();
    let truth_grf = table("walking_trial_truth_grf", motion_time.clone(), grf_labels(), &truth_grf_rows, false)?;
    let grf_rows: Vec<Vec<f64>> = samples.iter().map(|r| grf_row(&r.grf, Some((&mut noise, s)))).collect();
    let grf = table("walk_grf", grf_time, grf_labels(), &grf_rows, false)?;

    let force_labels: Vec<String> =
        names.iter().zip(&rotational).map(|(n, &rot)| format!("{n}_{}", if rot { "moment" } else { "force" })).collect();
    let force_rows: Vec<Vec<f64>> = motion_samples.iter().map(|r| dofs.iter().map(|&d| r.tau[d]).collect()).collect();
    let truth_forces = table("walking_trial_truth_forces", motion_time, force_labels, &force_rows, false)?;

    let loads = parse_external_loads(&external_loads_xml(), "walk_grf.xml")?;
    let period = s.pattern.stride_time;
    let span = period * s.strides as f64;
    let time_range = (span - period, span - 1.0 / s.motion_rate);
    Ok(WalkingTrial {
        settings: s.clone(),
        model: osim,
        motion,
        loads: AppliedLoads { loads, data: grf },
        truth,
        truth_grf,
        truth_forces,
        track_settings,
        time_range,
    })
}

/// The `trial.json` text: what the trial was made from, and the analysed stride.
fn description(trial: &WalkingTrial) -> String {
    let s = &trial.settings;
    let p = &s.pattern;
    let v = json!({
        "schema": 1,
        "made_by": "cargo run --release --example make_walking_trial",
        "model": {"built_in": "human_lower_body", "height_m": s.height, "mass_kg": s.mass},
        "belt_velocity_m_s": [-p.belt_speed, 0.0, 0.0],
        "ground_height_m": 0.0,
        "time_range_s": [trial.time_range.0, trial.time_range.1],
        "stride_time_s": p.stride_time,
        "strides": s.strides,
        "motion_rate_hz": s.motion_rate,
        "grf_rate_hz": s.grf_rate,
        "biases": s.biases.iter().map(|(n, b)| json!({"coordinate": n, "offset": b})).collect::<Vec<_>>(),
        "noise": {"angle_deg": s.angle_noise_deg, "translation_m": s.translation_noise, "force_n": s.force_noise,
                  "cop_m": s.cop_noise, "free_moment_nm": s.moment_noise, "seed": s.seed},
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}

impl WalkingTrial {
    /// The trial's files' contents, in [`TRIAL_FILES`] order.
    pub fn file_texts(&self) -> Vec<(&'static str, String)> {
        let texts = [
            format_storage(&self.motion),
            format_storage(&self.loads.data),
            external_loads_xml(),
            format_storage(&self.truth),
            format_storage(&self.truth_grf),
            format_storage(&self.truth_forces),
            description(self),
        ];
        TRIAL_FILES.iter().copied().zip(texts).collect()
    }

    /// Writes the trial's files into `folder` (created if missing).
    pub fn write(&self, folder: impl AsRef<Path>) -> Result<(), ControlError> {
        let folder = folder.as_ref();
        let fail = |path: &Path, e: std::io::Error| ControlError::Write { path: path.display().to_string(), reason: e.to_string() };
        std::fs::create_dir_all(folder).map_err(|e| fail(folder, e))?;
        for (name, text) in self.file_texts() {
            let path = folder.join(name);
            std::fs::write(&path, text).map_err(|e| fail(&path, e))?;
        }
        Ok(())
    }

    /// The trial from its files' texts (in [`TRIAL_FILES`] order); `origin` names them in errors.
    pub fn from_texts(texts: &[&str; 7], origin: &str) -> Result<WalkingTrial, ControlError> {
        let at = |name: &str| format!("{origin}/{name}");
        let json: serde_json::Value = serde_json::from_str(texts[6])
            .map_err(|e| ControlError::BadInput(format!("{}: {e}", at("trial.json"))))?;
        let num = |path: &[&str]| -> Result<f64, ControlError> {
            let mut v = &json;
            for k in path {
                v = &v[*k];
            }
            v.as_f64().ok_or_else(|| ControlError::BadInput(format!("{}: no number at {}", at("trial.json"), path.join("."))))
        };
        let mut settings = WalkingTrialSettings {
            height: num(&["model", "height_m"])?,
            mass: num(&["model", "mass_kg"])?,
            ..WalkingTrialSettings::default()
        };
        settings.pattern.belt_speed = -json["belt_velocity_m_s"][0]
            .as_f64()
            .ok_or_else(|| ControlError::BadInput(format!("{}: no belt_velocity_m_s", at("trial.json"))))?;
        settings.pattern.stride_time = num(&["stride_time_s"])?;
        settings.biases = json["biases"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|b| Some((b["coordinate"].as_str()?.to_string(), b["offset"].as_f64()?)))
                    .collect()
            })
            .unwrap_or_default();
        let range = &json["time_range_s"];
        let (a, b) = (range[0].as_f64(), range[1].as_f64());
        let (Some(a), Some(b)) = (a, b) else {
            return Err(ControlError::BadInput(format!("{}: no time_range_s", at("trial.json"))));
        };
        let model = osc_io::human_lower_body(settings.height, settings.mass)?;
        let track_settings = trial_track_settings(&settings)?;
        // Each table counts as read from its file, so that errors about its values name it.
        let table = |k: usize| -> Result<Table, ControlError> {
            let mut t = parse_storage(texts[k], &at(TRIAL_FILES[k]))?;
            t.set_source(Some(at(TRIAL_FILES[k])));
            Ok(t)
        };
        Ok(WalkingTrial {
            model,
            motion: table(0)?,
            loads: AppliedLoads { loads: parse_external_loads(texts[2], &at(TRIAL_FILES[2]))?, data: table(1)? },
            truth: table(3)?,
            truth_grf: table(4)?,
            truth_forces: table(5)?,
            settings,
            track_settings,
            time_range: (a, b),
        })
    }
}
