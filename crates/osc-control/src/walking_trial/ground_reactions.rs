//! The true ground reactions and generalized forces of the designed stride, by inverse
//! dynamics: the wrench the ground must put on the body to produce the designed motion (the
//! root's generalized forces of the unloaded inverse dynamics), shared between the feet in
//! stance, then the joint torques with those ground reactions applied. Dynamically consistent
//! by construction: `M q̈ + h = τ + Σ Jᵀ w` at every sample, with the pelvis entries of `τ` the
//! truth's residuals (non-zero only where the required centre of pressure would leave the part
//! of the sole on the ground).
//!
//! Sharing: in single support the stance foot takes the whole wrench; in double support the
//! split is the one that puts the two feet's joint COP nearest the required one (the sagittal
//! balance decides the weight transfer), within short ramps after heel strike and before
//! toe-off that keep the forces continuous. Each foot's COP is the middle of its sole's part on
//! the ground (the heel while rolling onto the foot, the whole sole when flat, the toe tips
//! while rolling off), shifted with the other's so that the moments add up to the required one,
//! then kept on that part; the free moment is shared like the weight.

use super::design::DesignedStride;
use super::gait_pattern::{smoothstep, FootGeometry, GaitPattern};
use crate::error::ControlError;
use nalgebra::{Matrix6, Vector6};
use osc_contact::{ContactModel, GroundReaction};
use osc_core::spatial::{Force, Vector3};
use osc_core::{forward_kinematics, get_frame_placement, rnea, Data, Model};

/// One sample of the truth.
#[derive(Clone, Debug)]
pub struct TrialSample {
    pub time: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    /// Generalized forces: joint torques, and on the pelvis dofs the residuals.
    pub tau: Vec<f64>,
    /// Per foot (the contact model's order).
    pub grf: Vec<GroundReaction>,
    /// Per foot, the ground wrench (world axes, about the world origin).
    pub wrenches: Vec<Force>,
}

/// How much of the load a foot may take at stance phase `s` (0 in swing): ramps of
/// [`CONTACT_RAMP`] of the stride after heel strike and before toe-off keep the ground
/// reactions continuous.
fn load_limit(pattern: &GaitPattern, s: f64) -> f64 {
    if s > pattern.duty {
        0.0
    } else {
        smoothstep(s / CONTACT_RAMP) * smoothstep((pattern.duty - s) / CONTACT_RAMP)
    }
}

/// Phase fraction over which a foot's load may rise after heel strike (and fall before toe-off).
const CONTACT_RAMP: f64 = 0.02;

/// The part of the sole on the ground at stance phase `s`, as a range along the foot's x axis.
fn sole_on_ground(pattern: &GaitPattern, foot: &FootGeometry, s: f64) -> (f64, f64) {
    const PIVOT_HALF_LENGTH: f64 = 0.02;
    if s < pattern.foot_flat {
        (foot.heel.x, foot.heel.x + 2.0 * PIVOT_HALF_LENGTH)
    } else if s > pattern.heel_off {
        (foot.toe.x - 2.0 * PIVOT_HALF_LENGTH, foot.toe.x)
    } else {
        (foot.heel.x, foot.toe.x)
    }
}

/// The designed motion's ground reactions and generalized forces at `times` \[s\].
pub fn designed_ground_reactions(
    model: &Model,
    contact: &ContactModel,
    pattern: &GaitPattern,
    design: &DesignedStride,
    times: &[f64],
) -> Result<Vec<TrialSample>, ControlError> {
    let nv = model.nv();
    let root = model.joint(1);
    if root.nv != 6 {
        return Err(ControlError::BadInput(format!("the trial needs a 6-dof root joint; {} has {}", model.joint_names()[1], root.nv)));
    }
    let feet = contact.feet();
    let ground = contact.ground();
    let up = *ground.normal();
    let mut data = Data::new(model);
    let (mut q, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let mut fext = vec![Force::zero(); model.njoints()];
    let mut out = Vec::with_capacity(times.len());
    for &t in times {
        design.at(t, &mut q, &mut v, &mut a);
        // The wrench the ground must supply: the root's generalized forces of the unloaded
        // inverse dynamics, `Sᵀ W = τ_root` with S the root's world motion subspace.
        let tau0 = rnea(model, &mut data, &q, &v, &a, None)?.clone_owned();
        let s_root = Matrix6::from_fn(|r, c| {
            let m = &data.o_s[root.idx_v + r];
            if c < 3 {
                m.lin[c]
            } else {
                m.ang[c - 3]
            }
        });
        let tau_root = Vector6::from_fn(|r, _| tau0[root.idx_v + r]);
        let w = s_root.lu().solve(&tau_root).ok_or_else(|| {
            ControlError::BadInput(format!("the root joint's motion subspace is singular at t = {t:.3} s"))
        })?;
        let total = Force::new(Vector3::new(w[0], w[1], w[2]), Vector3::new(w[3], w[4], w[5]));
        forward_kinematics(model, &mut data, &q)?;
        // Nominal COPs: the middle of the part of each sole on the ground.
        let phases: Vec<f64> = design.feet.iter().map(|f| (t / pattern.stride_time - f.phase).rem_euclid(1.0)).collect();
        let limits: Vec<f64> = phases.iter().map(|&s| load_limit(pattern, s)).collect();
        let fy = up.dot(&total.lin);
        if !(fy > 0.0) || limits.iter().all(|&l| l <= 0.0) {
            return Err(ControlError::BadInput(format!(
                "the designed motion needs a ground reaction of {fy:.0} N along the normal at t = {t:.3} s, with no foot on the ground"
            )));
        }
        let poses: Vec<_> = feet.iter().map(|f| get_frame_placement(model, &data, f.frame)).collect::<Result<_, _>>()?;
        let nominal: Vec<Vector3<f64>> = design
            .feet
            .iter()
            .zip(&poses)
            .zip(&phases)
            .map(|((g, x), &s)| {
                let (lo, hi) = sole_on_ground(pattern, g, s);
                let p = x.transform_point(&Vector3::new(0.5 * (lo + hi), g.heel.y, 0.5 * (g.z_range.0 + g.z_range.1)));
                p - up * up.dot(&(p - ground.point()))
            })
            .collect();
        // The global COP of the required wrench on the ground plane.
        let centroid = nominal.iter().fold(Vector3::zeros(), |a, p| a + p) / nominal.len() as f64;
        let global = GroundReaction::from_wrench(ground, &total, 0.0, &centroid);
        // Shares: with both feet down, the split that puts the feet's joint COP nearest the
        // global one (the sagittal balance decides the weight transfer), within the ramps.
        let mut shares = limits.clone();
        if limits.iter().filter(|&&l| l > 0.0).count() == 2 {
            let d = nominal[0] - nominal[1];
            let a = ((global.cop - nominal[1]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            let a = a.clamp(1.0 - limits[1], limits[0]);
            shares = vec![a, 1.0 - a];
        } else {
            for sh in shares.iter_mut() {
                *sh = if *sh > 0.0 { 1.0 } else { 0.0 };
            }
        }
        let sum: f64 = shares.iter().sum();
        let mean: Vector3<f64> = nominal.iter().zip(&shares).fold(Vector3::zeros(), |acc, (p, w)| acc + p * (*w / sum));
        let shift = global.cop - mean;
        for (fi, f) in feet.iter().enumerate() {
            fext[f.joint] = Force::zero();
            let alpha = shares[fi] / sum;
            if alpha <= 0.0 {
                continue;
            }
            let g = &design.feet[fi];
            let x = &poses[fi];
            let (lo, hi) = sole_on_ground(pattern, g, phases[fi]);
            let mut local = x.inverse().transform_point(&(nominal[fi] + shift));
            local.x = local.x.clamp(lo, hi);
            local.z = local.z.clamp(g.z_range.0, g.z_range.1);
            let p = x.transform_point(&local);
            let cop = p - up * up.dot(&(p - ground.point()));
            let force = total.lin * alpha;
            let free = up * (alpha * global.normal_moment);
            fext[f.joint] += Force::new(force, cop.cross(&force) + free);
        }
        let tau = rnea(model, &mut data, &q, &v, &a, Some(&fext))?.as_slice().to_vec();
        let grf = feet
            .iter()
            .zip(&poses)
            .map(|(f, x)| GroundReaction::from_wrench(ground, &fext[f.joint], contact.cop_threshold(), &x.trans))
            .collect();
        let wrenches = feet.iter().map(|f| fext[f.joint]).collect();
        out.push(TrialSample { time: t, q: q.clone(), v: v.clone(), a: a.clone(), tau, grf, wrenches });
    }
    Ok(out)
}
