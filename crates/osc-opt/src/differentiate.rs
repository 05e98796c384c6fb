//! Smooth differentiation of a pose trajectory (METHOD §5, last step): quintic smoothing splines
//! on the position and on the rotation vector `φ(t) = log(R(t) R_refᵀ)` of a chart centred on a
//! reference rotation (the middle sample's), so the rotation is handled on SO(3):
//! `R = exp([φ]×) R_ref`, `ω = J_l(φ) φ̇`, `α = J_l(φ) φ̈ + (d/dt J_l(φ)) φ̇`, with `J_l` the left
//! Jacobian of SO(3) (its time derivative by a central difference along the spline).
//! The chart is valid while `|φ| < π`; a foot turns well below that in a stride.

use crate::error::{OptError, Result};
use nalgebra::Matrix3;
use osc_core::spatial::{exp3, log3, skew, Motion, Se3, Vector3};
use osc_io::filter::{smoothing_parameter_for_cutoff, Smoothing, SmoothingSpline};

/// A smoothed pose with its velocity and acceleration (world axes at the frame origin:
/// `lin` = ṗ, p̈; `ang` = ω, ω̇).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootMotion {
    pub pose: Se3,
    pub velocity: Motion,
    pub acceleration: Motion,
}

/// The left Jacobian of SO(3): `d/dt exp([φ]×) = [J_l(φ) φ̇]× exp([φ]×)`.
pub fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    let k = skew(phi);
    Matrix3::identity() + k * a + k * k * b
}

/// Quintic splines through (or, with `cutoff_hz`, smoothing like a low-pass at that cutoff)
/// the poses at `time`, evaluated back at `time`. `time` must be uniform when `cutoff_hz` is
/// given (the cutoff→smoothing-parameter relation assumes it).
pub fn differentiate(time: &[f64], poses: &[Se3], cutoff_hz: Option<f64>) -> Result<Vec<FootMotion>> {
    differentiate_weighted(time, poses, cutoff_hz, None)
}

/// As [`differentiate`], with per-sample data weights `w` (positive; `None`: all 1): the
/// splines minimise `Σ w_k |x_k − s(t_k)|² + p ∫ |s⁽³⁾|²`, `p` set for `cutoff_hz` at unit
/// weight, so heavy samples stay near their poses and light ones take the smoothing.
pub fn differentiate_weighted(time: &[f64], poses: &[Se3], cutoff_hz: Option<f64>, w: Option<&[f64]>) -> Result<Vec<FootMotion>> {
    if time.len() != poses.len() || time.len() < 6 || w.is_some_and(|w| w.len() != time.len()) {
        return Err(OptError::BadMeasurement(format!(
            "differentiate: {} times, {} poses{} (at least 6 needed)",
            time.len(),
            poses.len(),
            w.map_or(String::new(), |w| format!(" and {} weights", w.len()))
        )));
    }
    let n = time.len();
    let r_ref = poses[n / 2].rot;
    let smoothing = match cutoff_hz {
        None => Smoothing::Interpolate,
        Some(fc) => {
            let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
            Smoothing::Parameter(smoothing_parameter_for_cutoff(dt, fc, 5, 0.5)?)
        }
    };
    let mut cols = vec![vec![0.0; n]; 6];
    for (k, x) in poses.iter().enumerate() {
        let phi = log3(&(x.rot * r_ref.transpose()));
        for j in 0..3 {
            cols[j][k] = x.trans[j];
            cols[3 + j][k] = phi[j];
        }
    }
    let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
    let splines = SmoothingSpline::fit_weighted_many(time, &refs, w, 5, smoothing)?;
    // Value, rate and acceleration of the position and of the rotation vector at `t`.
    let at = |t: f64| -> [(Vector3<f64>, Vector3<f64>); 3] {
        let s: Vec<[f64; 3]> = splines.iter().map(|s| s.derivatives::<3>(t)).collect();
        std::array::from_fn(|d| (Vector3::new(s[0][d], s[1][d], s[2][d]), Vector3::new(s[3][d], s[4][d], s[5][d])))
    };
    let phi_at = |t: f64| Vector3::new(splines[3].eval(t, 0), splines[4].eval(t, 0), splines[5].eval(t, 0));
    let mut out = Vec::with_capacity(n);
    let span = time[n - 1] - time[0];
    for &t in time {
        let [(p, phi), (v, dphi), (a, ddphi)] = at(t);
        let jl = left_jacobian(&phi);
        // d/dt J_l along the spline, by a central difference.
        let h = 1e-6 * span.max(1e-3);
        let phi_p = phi_at(t + h);
        let phi_m = phi_at(t - h);
        let djl = (left_jacobian(&phi_p) - left_jacobian(&phi_m)) / (2.0 * h);
        out.push(FootMotion {
            pose: Se3 { rot: exp3(&phi) * r_ref, trans: p },
            velocity: Motion::new(v, jl * dphi),
            acceleration: Motion::new(a, jl * ddphi + djl * dphi),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod weighted_tests {
    use super::*;

    fn poses() -> (Vec<f64>, Vec<Se3>) {
        let time: Vec<f64> = (0..60).map(|k| k as f64 / 600.0).collect();
        // A smooth motion with a step in the middle (as the solver's poses at toe-off).
        let poses = time
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let jump = if k >= 30 { 0.01 } else { 0.0 };
                Se3 { rot: exp3(&Vector3::new(0.3 * t, 0.1, -2.0 * t * t)), trans: Vector3::new(t, 0.05 * (20.0 * t).sin() + jump, 0.0) }
            })
            .collect();
        (time, poses)
    }

    #[test]
    fn unit_weights_are_the_optimisers_differentiation_and_large_ones_keep_their_samples() {
        let (time, poses) = poses();
        let ones = vec![1.0; time.len()];
        let a = differentiate_weighted(&time, &poses, Some(20.0), Some(&ones)).unwrap();
        let b = differentiate(&time, &poses, Some(20.0)).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!((x.pose.trans - y.pose.trans).norm() < 1e-12);
            assert!((x.velocity.ang - y.velocity.ang).norm() < 1e-9 && (x.acceleration.lin - y.acceleration.lin).norm() < 1e-7);
        }
        // Heavy weights on the first half: those samples stay put, the step is smoothed after it.
        let w: Vec<f64> = (0..time.len()).map(|k| if k < 30 { 1e9 } else { 1.0 }).collect();
        let c = differentiate_weighted(&time, &poses, Some(20.0), Some(&w)).unwrap();
        for k in 0..30 {
            assert!((c[k].pose.trans - poses[k].trans).norm() < 1e-6, "sample {k}");
            assert!(log3(&(c[k].pose.rot * poses[k].rot.transpose())).norm() < 1e-6, "sample {k}");
        }
        assert!((b[25].pose.trans - poses[25].trans).norm() > 1e-4, "unit weights smooth the step");
        assert!(differentiate_weighted(&time, &poses, Some(20.0), Some(&ones[1..])).is_err());
        let mut bad = ones.clone();
        bad[3] = 0.0;
        assert!(differentiate_weighted(&time, &poses, Some(20.0), Some(&bad)).is_err());
    }
}
