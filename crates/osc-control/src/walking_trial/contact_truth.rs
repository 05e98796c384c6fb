//! The truth whose ground reactions the contact model itself produces.
//!
//! The designed feet rest exactly on the ground, where the contact model gives no force. So the
//! feet are moved, by the project's own optimal-foot-trajectory solver, to the poses nearest the
//! designed ones at which the contact model produces the ground wrenches the designed motion
//! needs ([`super::ground_reactions`]): a few millimetres of sinking and shear. The legs follow
//! by inverse kinematics (the pelvis keeps its design), the contact model is evaluated along the
//! resulting motion (its state carried forward), and the generalized forces come from inverse
//! dynamics under those contact forces. The truth is therefore dynamically consistent,
//! `M q̈ + h = τ + Σ Jᵀ w(q, q̇)`, with `w` the contact model's own output; what the feet could
//! not take shows up as the truth's pelvis residuals.

use super::design::DesignedStride;
use super::gait_pattern::GaitPattern;
use super::ground_reactions::{designed_ground_reactions, TrialSample};
use super::leg_ik::LegIk;
use crate::error::ControlError;
use osc_contact::{ContactModel, ContactOutput, RigidFoot};
use osc_core::{forward_kinematics, forward_kinematics_velocity, get_frame_placement, rnea, Data, Model};
use crate::optimal_feet::optimal_foot_motions;
use osc_opt::{MeasuredFoot, Measurement};

/// Samples simulated before and after the recorded strides, so that the solver's start-up and
/// the differences' ends fall outside them.
const MARGIN: usize = 60;

/// The truth at the solver's sample rate over `strides` strides from t = 0.
pub fn contact_consistent_truth(
    model: &Model,
    contact: &ContactModel,
    rigid_feet: Vec<RigidFoot>,
    pattern: &GaitPattern,
    design: &DesignedStride,
    settings: &osc_opt::Settings,
    strides: usize,
) -> Result<Vec<TrialSample>, ControlError> {
    let rate = settings.sample_rate;
    let n = (pattern.stride_time * strides as f64 * rate).round() as usize;
    let times: Vec<f64> = (0..n + 2 * MARGIN).map(|k| (k as f64 - MARGIN as f64) / rate).collect();
    let designed = designed_ground_reactions(model, contact, pattern, design, &times)?;

    // The feet that make the needed wrenches through the contact model.
    let mut data = Data::new(model);
    let feet = contact.feet();
    let mut measurement = Measurement {
        time: times.clone(),
        feet: feet.iter().map(|_| MeasuredFoot { poses: Vec::with_capacity(times.len()), wrenches: Vec::new() }).collect(),
    };
    for sample in &designed {
        forward_kinematics(model, &mut data, &sample.q)?;
        for (f, foot) in feet.iter().enumerate() {
            measurement.feet[f].poses.push(get_frame_placement(model, &data, foot.frame)?);
            measurement.feet[f].wrenches.push(sample.wrenches[f]);
        }
    }
    let (_, motions) = optimal_foot_motions(settings, contact, rigid_feet, &measurement)?;

    // The legs on those feet; velocities and accelerations by central differences.
    let sides: Vec<&str> = feet.iter().map(|f| if f.frame_name.ends_with("_l") { "l" } else { "r" }).collect();
    let mut ik = LegIk::new(model, &sides)?;
    let mut qs = Vec::with_capacity(times.len());
    for (k, sample) in designed.iter().enumerate() {
        let mut q = sample.q.clone();
        let targets: Vec<_> = motions.iter().map(|m| m[k].pose).collect();
        let err = ik.solve(model, &mut data, &mut q, &targets)?;
        if !(err < 1e-9) {
            return Err(ControlError::BadInput(format!(
                "the legs cannot reach the contact-consistent feet at t = {:.3} s (error {err:.1e})",
                sample.time
            )));
        }
        qs.push(q);
    }
    let nv = model.nv();
    let mut out = ContactOutput::new(contact);
    let mut state = None;
    let mut truth = Vec::with_capacity(n);
    for k in 1..qs.len() - 1 {
        let v: Vec<f64> = (0..nv).map(|j| 0.5 * (qs[k + 1][j] - qs[k - 1][j]) * rate).collect();
        let a: Vec<f64> = (0..nv).map(|j| (qs[k + 1][j] - 2.0 * qs[k][j] + qs[k - 1][j]) * rate * rate).collect();
        forward_kinematics_velocity(model, &mut data, &qs[k], &v)?;
        let st = match state.as_mut() {
            Some(s) => s,
            None => state.insert(contact.new_state(model, &data)?),
        };
        contact.evaluate(model, &data, st, &mut out)?;
        contact.advance_state(st, &out, 1.0 / rate)?;
        if k < MARGIN || k >= MARGIN + n {
            continue;
        }
        let tau = rnea(model, &mut data, &qs[k], &v, &a, Some(&out.body_wrenches))?.as_slice().to_vec();
        truth.push(TrialSample {
            time: (k - MARGIN) as f64 / rate,
            q: qs[k].clone(),
            v,
            a,
            tau,
            grf: out.feet.iter().map(|f| f.grf).collect(),
            wrenches: out.feet.iter().map(|f| f.wrench).collect(),
        });
    }
    Ok(truth)
}
