//! The treadmill belt's velocity from the measured feet (METHOD §6: "estimate or take the belt
//! speed as a setting; never assume overground walking silently").
//!
//! A loaded foot does not slip: the material point under its centre of pressure moves with the
//! ground, the belt, whether the foot is flat (every point rides with the belt) or rolling over
//! its heel or its toes (the point under the COP is the one at rest relative to the ground). So
//! in each sample where a foot carries at least `load_fraction` of its peak measured normal
//! force, the velocity of the measured foot's material point at the measured COP,
//! `u = v + ω × (c − o)` (`v`, `ω` by central differences of the measured poses), projected on
//! the ground plane, is one reading of the belt velocity. The estimate is the component-wise
//! median over both feet's readings; `spread` is the median distance of the readings from it.
//! Overground the estimate is ≈ 0.

use crate::error::{OptError, Result};
use crate::solver::Measurement;
use osc_contact::{Ground, GroundReaction};
use osc_core::spatial::{log3, Vector3};

/// The belt velocity read from the measured feet ([`estimate_belt_velocity`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeltEstimate {
    /// Tangential to the ground, ground axes \[m/s\].
    pub velocity: Vector3<f64>,
    /// How many samples (both feet) were read.
    pub samples: usize,
    /// Median distance of the readings from `velocity` \[m/s\].
    pub spread: f64,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The belt velocity of the walking surface `ground` (its own belt velocity is not used) from
/// the measured feet and wrenches of `m`, reading the samples where a foot carries more than
/// `load_fraction` (in (0, 1)) of its peak normal force. `BadMeasurement` when no sample
/// qualifies (no foot is ever loaded) or `load_fraction` is outside (0, 1).
pub fn estimate_belt_velocity(m: &Measurement, ground: &Ground, load_fraction: f64) -> Result<BeltEstimate> {
    if !(load_fraction > 0.0 && load_fraction < 1.0) {
        return Err(OptError::InvalidSetting { name: "load_fraction", value: load_fraction, reason: "must be in (0, 1)" });
    }
    let n = m.time.len();
    let normal = *ground.normal();
    let mut readings: Vec<Vector3<f64>> = Vec::new();
    for foot in &m.feet {
        if foot.poses.len() != n || foot.wrenches.len() != n {
            return Err(OptError::BadMeasurement(format!("{} poses and {} wrenches for {n} samples", foot.poses.len(), foot.wrenches.len())));
        }
        let load = |k: usize| normal.dot(&foot.wrenches[k].lin);
        let peak = (0..n).map(load).fold(0.0, f64::max);
        if !(peak > 0.0) {
            continue;
        }
        for k in (1..n.saturating_sub(1)).filter(|&k| load(k) > load_fraction * peak) {
            let (a, b, x) = (&foot.poses[k - 1], &foot.poses[k + 1], &foot.poses[k]);
            let h = m.time[k + 1] - m.time[k - 1];
            let v = (b.trans - a.trans) / h;
            let w = log3(&(b.rot * a.rot.transpose())) / h;
            let cop = GroundReaction::from_wrench(ground, &foot.wrenches[k], 0.0, &x.trans).cop;
            let u = ground.tangential(&(v + w.cross(&(cop - x.trans))));
            if u.iter().all(|c| c.is_finite()) {
                readings.push(u);
            }
        }
    }
    if readings.is_empty() {
        return Err(OptError::BadMeasurement(
            "no sample where a foot is loaded: the belt velocity cannot be read from the measured feet".into(),
        ));
    }
    let velocity = Vector3::from_fn(|i, _| median(&mut readings.iter().map(|u| u[i]).collect::<Vec<_>>()));
    let spread = median(&mut readings.iter().map(|u| (u - velocity).norm()).collect::<Vec<_>>());
    Ok(BeltEstimate { velocity, samples: readings.len(), spread })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::MeasuredFoot;
    use osc_core::spatial::{exp3, Force, Se3};

    /// A foot that rides a belt at (−1.2, 0, 0.05) m/s: flat, then rolling over its toes about a
    /// point of the belt, with the COP at that point; a second foot never loaded.
    #[test]
    fn a_foot_riding_and_rolling_on_the_belt_gives_the_belt_velocity() {
        let ground = Ground::new(Vector3::zeros(), Vector3::y(), Vector3::zeros()).unwrap();
        let belt = Vector3::new(-1.2, 0.0, 0.05);
        let (n, dt) = (200, 1.0 / 600.0);
        let time: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let pivot_local = Vector3::new(0.15, -0.05, 0.0); // the toes, below and ahead of the origin
        let mut poses = Vec::new();
        let mut wrenches = Vec::new();
        for &t in &time {
            let pitch = if t < 0.15 { 0.0 } else { 2.0 * (t - 0.15) }; // heel rising from 0.15 s
            let rot = exp3(&Vector3::new(0.0, 0.0, pitch));
            let pivot = Vector3::new(0.3, 0.0, 0.1) + belt * t;
            poses.push(Se3 { rot, trans: pivot - rot * pivot_local });
            // 700 N straight up at the pivot.
            wrenches.push(Force::new(Vector3::new(0.0, 700.0, 0.0), Vector3::zeros()).about_origin_from_point(&pivot));
        }
        let idle = MeasuredFoot { poses: poses.clone(), wrenches: vec![Force::zero(); n] };
        let m = Measurement { time, feet: vec![MeasuredFoot { poses, wrenches }, idle] };
        let e = estimate_belt_velocity(&m, &ground, 0.5).unwrap();
        // Central differences: exact while flat, O(h²) (a few µm/s) while rolling.
        assert!((e.velocity - belt).norm() < 1e-5, "{:?}", e.velocity);
        assert!(e.spread < 1e-5 && e.samples == n - 2, "{e:?}");
    }

    #[test]
    fn no_loaded_foot_or_a_bad_fraction_is_an_error() {
        let ground = Ground::new(Vector3::zeros(), Vector3::y(), Vector3::zeros()).unwrap();
        let poses = vec![Se3::identity(); 5];
        let m = Measurement { time: (0..5).map(|k| k as f64).collect(), feet: vec![MeasuredFoot { poses, wrenches: vec![Force::zero(); 5] }] };
        assert!(matches!(estimate_belt_velocity(&m, &ground, 0.5), Err(OptError::BadMeasurement(_))));
        for f in [0.0, 1.0, f64::NAN] {
            assert!(matches!(estimate_belt_velocity(&m, &ground, f), Err(OptError::InvalidSetting { .. })));
        }
    }
}
