//! How close a tracking run of the built-in trial comes to the trial's truth: per coordinate
//! the RMS difference from the true angles of the measured (filtered) and of the tracked
//! coordinates, and per foot the RMS distance of the tracked foot from the true one, over the
//! analysed range.

use super::WalkingTrial;
use crate::error::ControlError;
use crate::tracking_result::TrackingResult;
use osc_core::{forward_kinematics, get_frame_placement, Data};

/// RMS differences against the truth (degrees for rotational coordinates, millimetres for
/// translations and feet).
#[derive(Clone, Debug, PartialEq)]
pub struct TruthComparison {
    pub coordinates: Vec<String>,
    /// Filtered measured coordinates − truth.
    pub measured_rms: Vec<f64>,
    /// Tracked (simulated) coordinates − truth.
    pub tracked_rms: Vec<f64>,
    pub feet: Vec<String>,
    /// Foot frame origin of the measured / tracked motion − the true one.
    pub foot_measured_rms_mm: Vec<f64>,
    pub foot_tracked_rms_mm: Vec<f64>,
}

impl TruthComparison {
    /// The tracked and measured RMS of `coordinate`.
    pub fn coordinate(&self, name: &str) -> Option<(f64, f64)> {
        let j = self.coordinates.iter().position(|c| c == name)?;
        Some((self.measured_rms[j], self.tracked_rms[j]))
    }
}

/// Compares `result` (a `track` run on `trial`) with the trial's truth.
pub fn compare_with_truth(result: &TrackingResult, trial: &WalkingTrial) -> Result<TruthComparison, ControlError> {
    let model = &trial.model.model;
    let range = result.analysed();
    if range.is_empty() {
        return Err(ControlError::BadInput("the tracking result has no samples in its analysed range".into()));
    }
    let times: Vec<f64> = result.time[range.clone()].to_vec();
    let truth = trial.truth.resample_linear(&times)?;
    let nv = model.nv();
    let names = &result.coordinate_names;
    // True q at the result's samples, radians, model order.
    let mut true_q = vec![vec![0.0; nv]; times.len()];
    for (d, name) in names.iter().enumerate() {
        let col = truth.column(name)?;
        let scale = if result.rotational[d] && truth.in_degrees() { 1f64.to_radians() } else { 1.0 };
        for (i, x) in col.iter().enumerate() {
            true_q[i][d] = x * scale;
        }
    }
    let rms = |series: &[Vec<f64>]| -> Vec<f64> {
        (0..nv)
            .map(|d| {
                let unit = if result.rotational[d] { 1f64.to_degrees() } else { 1e3 };
                let s: f64 = range.clone().zip(&true_q).map(|(k, t)| (series[k][d] - t[d]).powi(2)).sum();
                unit * (s / times.len() as f64).sqrt()
            })
            .collect()
    };
    let measured_rms = rms(&result.q_reference);
    let tracked_rms = rms(&result.q);
    let mut data = Data::new(model);
    let mut feet = Vec::new();
    let (mut foot_measured, mut foot_tracked) = (Vec::new(), Vec::new());
    for foot in &result.feet {
        let frame = model.frame_id(&foot.body)?;
        let (mut sm, mut st) = (0.0, 0.0);
        for (i, k) in range.clone().enumerate() {
            forward_kinematics(model, &mut data, &true_q[i])?;
            let x = get_frame_placement(model, &data, frame)?;
            sm += (foot.measured[k].trans - x.trans).norm_squared();
            st += (foot.simulated[k].trans - x.trans).norm_squared();
        }
        feet.push(foot.body.clone());
        foot_measured.push(1e3 * (sm / times.len() as f64).sqrt());
        foot_tracked.push(1e3 * (st / times.len() as f64).sqrt());
    }
    Ok(TruthComparison {
        coordinates: names.clone(),
        measured_rms,
        tracked_rms,
        feet,
        foot_measured_rms_mm: foot_measured,
        foot_tracked_rms_mm: foot_tracked,
    })
}
