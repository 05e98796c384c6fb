//! The designed coordinates of one periodic stride: the pattern's pelvis coordinates and, by leg
//! inverse kinematics, the leg coordinates that put the feet on the pattern's poses; sampled
//! finely, with velocities and accelerations by periodic central differences.

use super::gait_pattern::{FootGeometry, GaitPattern};
use super::leg_ik::LegIk;
use crate::error::ControlError;
use osc_contact::ContactModel;
use osc_core::spatial::{Se3, Vector3};
use osc_core::{forward_kinematics, get_frame_placement, Data, Model};

/// Knee flexion kept at least this much in stance, and in swing (a straight swing knee is a
/// singular leg: the joint accelerations that keep the foot on its path spike) \[rad\]; the
/// pelvis is lowered until it is.
const MIN_STANCE_KNEE_FLEXION: f64 = 0.035;
const MIN_SWING_KNEE_FLEXION: f64 = 0.15;

/// One stride of designed coordinates at `rate` Hz, periodic: sample `k` is time `k / rate`.
#[derive(Clone, Debug)]
pub struct DesignedStride {
    pub rate: f64,
    pub q: Vec<Vec<f64>>,
    pub v: Vec<Vec<f64>>,
    pub a: Vec<Vec<f64>>,
    /// The mean pelvis height chosen \[m\].
    pub pelvis_height: f64,
    pub feet: Vec<FootGeometry>,
}

impl DesignedStride {
    /// `(q, v, a)` at time `t` (any, the stride repeats), linear between samples.
    pub fn at(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        let n = self.q.len();
        let x = (t * self.rate).rem_euclid(n as f64);
        let k = (x.floor() as usize).min(n - 1);
        let (k1, w) = ((k + 1) % n, x - k as f64);
        for (out, series) in [(q, &self.q), (v, &self.v), (a, &self.a)] {
            for (j, o) in out.iter_mut().enumerate() {
                *o = (1.0 - w) * series[k][j] + w * series[k1][j];
            }
        }
    }
}

/// The feet of the built-in model for the pattern, from the contact model's points at the
/// neutral configuration (pelvis at the origin, so the foot frames are level): flat on the ground
/// plane `ground_y`, where they stand at neutral in x and z.
pub fn foot_geometry(model: &Model, contact: &ContactModel, ground_y: f64, sole_depth: f64) -> Result<Vec<FootGeometry>, ControlError> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &model.neutral())?;
    let mut feet = Vec::new();
    for (k, foot) in contact.feet().iter().enumerate() {
        let x = get_frame_placement(model, &data, foot.frame)?;
        let inv = x.inverse();
        let local: Vec<Vector3<f64>> = contact.points()[foot.points.clone()]
            .iter()
            .map(|p| inv.transform_point(&data.o_m_i[p.joint].transform_point(&p.local)))
            .collect();
        let mean_of = |pick: &dyn Fn(&Vector3<f64>) -> bool| {
            let sel: Vec<_> = local.iter().filter(|p| pick(p)).collect();
            sel.iter().fold(Vector3::zeros(), |s, p| s + **p) / sel.len() as f64
        };
        let xmin = local.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
        let xmax = local.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
        let heel = mean_of(&|p| p.x < xmin + 1e-3);
        let toe = mean_of(&|p| p.x > xmax - 1e-3);
        let flat = Se3::new(x.rot, Vector3::new(x.trans.x, ground_y + sole_depth, x.trans.z));
        let zmin = local.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let zmax = local.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
        feet.push(FootGeometry { flat, heel, toe, z_range: (zmin, zmax), phase: if k == 0 { 0.0 } else { 0.5 } });
    }
    Ok(feet)
}

/// The designed stride at `rate` Hz: the pelvis lowered from `standing_height` in 5 mm steps
/// until both knees stay flexed by [`MIN_STANCE_KNEE_FLEXION`] in stance (and
/// [`MIN_SWING_KNEE_FLEXION`] in swing) and the inverse
/// kinematics converges at every sample.
pub fn design_stride(
    model: &Model,
    pattern: &GaitPattern,
    feet: Vec<FootGeometry>,
    standing_height: f64,
    rate: f64,
) -> Result<DesignedStride, ControlError> {
    let n = (pattern.stride_time * rate).round() as usize;
    if n < 8 {
        return Err(ControlError::BadInput(format!("{rate} Hz gives {n} samples per stride: too few")));
    }
    let mut ik = LegIk::new(model, &["r", "l"])?;
    let pelvis: Vec<usize> = ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz"]
        .iter()
        .map(|c| model.dof_index(c))
        .collect::<Result<_, _>>()?;
    let knees = [model.dof_index("knee_angle_r")?, model.dof_index("knee_angle_l")?];
    let mut data = Data::new(model);
    let mut last_reason = String::new();
    for attempt in 0..40 {
        let height = standing_height - 0.01 - 0.005 * attempt as f64;
        let mut q = model.neutral();
        for &k in &knees {
            q[k] = -0.3;
        }
        let mut samples = Vec::with_capacity(n);
        let mut ok = true;
        for i in 0..n {
            let t = i as f64 / rate;
            let p = pattern.pelvis(t, height);
            for (d, value) in pelvis.iter().zip(p) {
                q[*d] = value;
            }
            let targets: Vec<Se3> = feet.iter().map(|f| pattern.foot_pose(f, t)).collect();
            let err = ik.solve(model, &mut data, &mut q, &targets)?;
            let in_stance = |foot: &FootGeometry| (t / pattern.stride_time - foot.phase).rem_euclid(1.0) <= pattern.duty;
            let bent = knees.iter().zip(&feet).all(|(&k, f)| {
                q[k] <= if in_stance(f) { -MIN_STANCE_KNEE_FLEXION } else { -MIN_SWING_KNEE_FLEXION }
            });
            if !(err < 1e-9) || !bent {
                last_reason = format!("at t = {t:.3} s: IK error {err:.2e}, knees {:.1}°/{:.1}°", q[knees[0]].to_degrees(), q[knees[1]].to_degrees());
                ok = false;
                break;
            }
            samples.push(q.clone());
        }
        if ok {
            let (v, a) = periodic_derivatives(&samples, rate);
            return Ok(DesignedStride { rate, q: samples, v, a, pelvis_height: height, feet });
        }
    }
    Err(ControlError::BadInput(format!("no pelvis height lets the legs reach the designed feet ({last_reason})")))
}

/// Central differences of a periodic series: first and second derivatives.
fn periodic_derivatives(q: &[Vec<f64>], rate: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = q.len();
    let mut v = vec![vec![0.0; q[0].len()]; n];
    let mut a = v.clone();
    for i in 0..n {
        let (prev, next) = (&q[(i + n - 1) % n], &q[(i + 1) % n]);
        for j in 0..q[0].len() {
            v[i][j] = 0.5 * (next[j] - prev[j]) * rate;
            a[i][j] = (next[j] - 2.0 * q[i][j] + prev[j]) * rate * rate;
        }
    }
    (v, a)
}
