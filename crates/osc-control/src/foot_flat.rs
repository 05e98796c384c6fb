//! A foot-flat instant per foot, for levelling the soles to the measured kinematics
//! ([`osc_opt::opensim_contact_levelled`]): among the samples where the foot carries more than
//! half its peak measured normal force, the one where the measured foot turns slowest (a foot
//! flat on the belt rides it without rotating).

use crate::error::ControlError;
use osc_core::spatial::{Se3, Vector3};
use osc_opt::{pose_difference, Measurement};

/// The measured pose of each foot at its foot-flat instant, and the instants' sample indices.
/// `BadInput` for a foot that never carries load in the measurement.
pub fn foot_flat_poses(measurement: &Measurement, up: &Vector3<f64>) -> Result<Vec<(usize, Se3)>, ControlError> {
    measurement
        .feet
        .iter()
        .enumerate()
        .map(|(f, foot)| {
            let load = |k: usize| foot.wrenches[k].lin.dot(up);
            let n = foot.poses.len();
            let peak = (0..n).map(load).fold(0.0, f64::max);
            let turn = |k: usize| pose_difference(&foot.poses[k + 1], &foot.poses[k - 1]).fixed_rows::<3>(3).norm();
            (1..n.saturating_sub(1))
                .filter(|&k| peak > 0.0 && load(k) > 0.5 * peak)
                .min_by(|&a, &b| turn(a).total_cmp(&turn(b)))
                .map(|k| (k, foot.poses[k]))
                .ok_or_else(|| ControlError::BadInput(format!("level_soles: foot {f} carries no load in the measured range")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use osc_core::spatial::{exp3, Force};
    use osc_opt::MeasuredFoot;

    /// A foot that pitches at 1 rad/s except for samples 40–49, where it is still, loaded by
    /// 300 N from sample 20 to 79 (and 800 N at 25: the peak is not the choice).
    #[test]
    fn the_loaded_sample_where_the_foot_turns_slowest_is_chosen() {
        let n = 100;
        let mut angle = 0.0;
        let poses: Vec<Se3> = (0..n)
            .map(|k| {
                if !(40..50).contains(&k) {
                    angle += 0.01;
                }
                Se3 { rot: exp3(&Vector3::new(0.0, 0.0, angle)), trans: Vector3::new(0.01 * k as f64, 0.0, 0.0) }
            })
            .collect();
        let load = |k: usize| if k == 25 { 800.0 } else if (20..80).contains(&k) { 300.0 } else { 0.0 };
        let wrenches = (0..n).map(|k| Force::new(Vector3::new(0.0, load(k), 0.0), Vector3::zeros())).collect();
        let unloaded = MeasuredFoot { poses: poses.clone(), wrenches: vec![Force::zero(); n] };
        let m = Measurement { time: (0..n).map(|k| k as f64 / 100.0).collect(), feet: vec![MeasuredFoot { poses, wrenches }] };
        // Half the 800 N peak is 400 N: only sample 25 qualifies.
        assert_eq!(foot_flat_poses(&m, &Vector3::y()).unwrap()[0].0, 25);
        let mut m = m;
        m.feet[0].wrenches[25] = Force::new(Vector3::new(0.0, 300.0, 0.0), Vector3::zeros());
        let (k, x) = foot_flat_poses(&m, &Vector3::y()).unwrap()[0];
        assert!((40..49).contains(&k), "sample {k}"); // poses 39–49 are the same
        assert_eq!(x, m.feet[0].poses[k]);
        m.feet.push(unloaded);
        let e = foot_flat_poses(&m, &Vector3::y()).unwrap_err();
        assert!(matches!(&e, ControlError::BadInput(s) if s.contains("foot 1 carries no load")), "{e}");
    }
}
