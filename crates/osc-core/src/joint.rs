//! Joint kinds: their configuration spaces, transforms and motion subspaces.
//!
//! A joint connects its parent body to its own (child) body. Its transform `X_J(q)` places the
//! child body frame in the joint frame, which sits at a constant placement in the parent body.
//! Its motion subspace `S` (6 × nv, in the child body frame) maps joint velocities to the
//! child's velocity relative to the parent. For the kinds here `S` is constant; kinds whose `S`
//! depends on `q` (OpenSim's function-coupled joints) report it through
//! [`JointKind::has_constant_subspace`] and fill `S(q)` and `Ṡ q̇` in [`JointKind::update_subspace`] and [`JointKind::subspace_rate`],
//! so the algorithms never special-case them.

use crate::coupled_joint::{CoupledJoint, CoupledTerms};
use crate::spatial::{exp3, log3, skew, Matrix3, Motion, Se3, Vector3};
use nalgebra::{Quaternion, UnitQuaternion};

/// Tolerance on `|‖quaternion‖ − 1|` accepted in a configuration.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// Rotation by `q` \[rad\] about a unit `axis` of the joint frame (right-hand rule).
    Revolute { axis: Vector3<f64> },
    /// Translation by `q` \[m\] along a unit `axis` of the joint frame.
    Prismatic { axis: Vector3<f64> },
    /// Six dofs. `q = [x y z qx qy qz qw]`: position and unit quaternion (scalar last) of the child
    /// in the joint frame; `v = [linear; angular]` velocity of the child in its own (local) frame.
    FreeFlyer,
    /// No dof: welded. Only the builder sees it; building merges the child into its parent.
    Fixed,
    /// k coordinates driving three rotations and three translations through functions
    /// (OpenSim's CustomJoint); `q` and `v` are the coordinates and their rates.
    Coupled(Box<CoupledJoint>),
}

impl JointKind {
    pub fn nq(&self) -> usize {
        match self {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::FreeFlyer => 7,
            JointKind::Fixed => 0,
            JointKind::Coupled(c) => c.nq(),
        }
    }

    pub fn nv(&self) -> usize {
        match self {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::FreeFlyer => 6,
            JointKind::Fixed => 0,
            JointKind::Coupled(c) => c.nq(),
        }
    }

    /// Short name for messages and summaries.
    pub fn type_name(&self) -> &'static str {
        match self {
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::FreeFlyer => "free_flyer",
            JointKind::Fixed => "fixed",
            JointKind::Coupled(_) => "coupled",
        }
    }

    /// True when `S` does not depend on `q` (then `Ṡ q̇ = 0` and `S` is written once, by `Data::new`).
    pub fn has_constant_subspace(&self) -> bool {
        match self {
            JointKind::Coupled(c) => c.as_revolute().is_some(),
            _ => true,
        }
    }

    /// The joint transform `X_J(q)`: the child body frame in the joint frame.
    #[inline]
    pub fn transform(&self, q: &[f64]) -> Se3 {
        match self {
            JointKind::Revolute { axis } => Se3::new(axis_rotation(axis, q[0]), Vector3::zeros()),
            JointKind::Prismatic { axis } => Se3::from_translation(axis * q[0]),
            JointKind::FreeFlyer => Se3::new(quaternion_matrix(&q[3..7]), Vector3::new(q[0], q[1], q[2])),
            JointKind::Fixed => Se3::identity(),
            JointKind::Coupled(c) => c.transform(q),
        }
    }

    /// Writes the constant motion subspace columns (child frame) into `s` (length nv).
    pub fn constant_subspace(&self, s: &mut [Motion]) {
        match self {
            JointKind::Revolute { axis } => s[0] = Motion::new(Vector3::zeros(), *axis),
            JointKind::Prismatic { axis } => s[0] = Motion::new(*axis, Vector3::zeros()),
            JointKind::FreeFlyer => {
                for (k, col) in s.iter_mut().enumerate() {
                    let mut e = [0.0; 6];
                    e[k] = 1.0;
                    *col = Motion::from_slice(&e);
                }
            }
            JointKind::Coupled(c) => {
                if let Some(axis) = c.as_revolute() {
                    s[0] = Motion::new(Vector3::zeros(), axis);
                }
            }
            JointKind::Fixed => {}
        }
    }

    /// For kinds with a configuration-dependent subspace: writes `S(q)` (child frame) into `s`.
    /// Constant kinds leave `s` as `Data::new` wrote it.
    #[inline]
    pub fn update_subspace(&self, q: &[f64], s: &mut [Motion]) {
        if let JointKind::Coupled(c) = self {
            c.subspace(q, s);
        }
    }

    /// [`transform`](Self::transform) and [`update_subspace`](Self::update_subspace) at once; a
    /// coupled joint evaluates its functions and rotations once for both and keeps them in
    /// `terms` for [`subspace_rate_of`](Self::subspace_rate_of).
    #[inline]
    pub fn transform_and_subspace(&self, q: &[f64], s: &mut [Motion], terms: &mut CoupledTerms) -> Se3 {
        match self {
            JointKind::Coupled(c) => c.transform_and_subspace(q, s, terms),
            _ => self.transform(q),
        }
    }

    /// [`subspace_rate`](Self::subspace_rate) from the terms [`transform_and_subspace`](Self::transform_and_subspace)
    /// kept at the same q.
    #[inline]
    pub fn subspace_rate_of(&self, terms: &CoupledTerms, qd: &[f64]) -> Motion {
        match self {
            JointKind::Coupled(c) => c.subspace_rate_of(terms, qd),
            _ => Motion::zero(),
        }
    }

    /// `Ṡ q̇` in the child frame: zero for constant subspaces.
    #[inline]
    pub fn subspace_rate(&self, q: &[f64], qd: &[f64]) -> Motion {
        match self {
            JointKind::Coupled(c) => c.subspace_rate(q, qd),
            _ => Motion::zero(),
        }
    }

    /// The neutral configuration (zero, identity quaternion).
    pub fn neutral(&self, q: &mut [f64]) {
        q.fill(0.0);
        if let JointKind::FreeFlyer = self {
            q[6] = 1.0;
        }
    }

    /// `q ⊕ v`: the configuration reached from `q` after moving with constant velocity `v` for a
    /// unit time. Free flyer: `pose · exp6(v)` (v a local twist), as Pinocchio. Its quaternion is
    /// the product `q ⊗ exp(ω/2)`, not renormalised: it keeps the input's norm to rounding (and
    /// every use normalises), so that `q ⊕ 0 = q` exactly and steps do not flip its sign.
    pub fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        match self {
            JointKind::FreeFlyer => {
                let (nu, w) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
                let shift = quaternion_matrix(&q[3..7]) * (so3_left_jacobian(&w) * nu);
                for k in 0..3 {
                    out[k] = q[k] + shift[k];
                }
                let d = half_angle_quaternion(&w);
                let (x, y, z, s) = (q[3], q[4], q[5], q[6]);
                out[3] = s * d[0] + x * d[3] + y * d[2] - z * d[1];
                out[4] = s * d[1] - x * d[2] + y * d[3] + z * d[0];
                out[5] = s * d[2] + x * d[1] - y * d[0] + z * d[3];
                out[6] = s * d[3] - x * d[0] - y * d[1] - z * d[2];
            }
            _ => {
                for k in 0..q.len() {
                    out[k] = q[k] + v[k];
                }
            }
        }
    }

    /// `q1 ⊖ q0`: the velocity `v` with `q0 ⊕ v = q1`.
    pub fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        match self {
            JointKind::FreeFlyer => {
                let rel = self.transform(q0).inverse() * self.transform(q1);
                let m = log6(&rel);
                out[..3].copy_from_slice(m.lin.as_slice());
                out[3..6].copy_from_slice(m.ang.as_slice());
            }
            _ => {
                for k in 0..q0.len() {
                    out[k] = q1[k] - q0[k];
                }
            }
        }
    }

    /// The inverse of the differential of `exp` at `theta`, applied to `xi`, truncated after the
    /// second-order term: `ξ − ½[θ, ξ] + 1/12 [θ, [θ, ξ]]`. Runge–Kutta–Munthe-Kaas methods need it
    /// to stay 4th-order accurate on the free flyer's SE(3); vector-space joints return `ξ`.
    pub fn dexp_inv(&self, theta: &[f64], xi: &[f64], out: &mut [f64]) {
        match self {
            JointKind::FreeFlyer => {
                let t = Motion::from_slice(theta);
                let x = Motion::from_slice(xi);
                let tx = t.cross(&x);
                let r = x - tx * 0.5 + t.cross(&tx) * (1.0 / 12.0);
                out[..3].copy_from_slice(r.lin.as_slice());
                out[3..6].copy_from_slice(r.ang.as_slice());
            }
            _ => out.copy_from_slice(xi),
        }
    }
}

/// How the kinematics evaluates a joint: a fast path for the common kinds, chosen once when the
/// model is built, and the general path through [`JointKind`] for everything else.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum JointPath {
    /// Revolute about the x (0), y (1) or z (2) axis of the joint frame.
    RevoluteAligned(usize),
    Revolute(Vector3<f64>),
    /// A coupled joint that is a plain revolute one ([`CoupledJoint::as_revolute`]): the general
    /// path's operations less those on exact zeros and ones (the functions' values, the identity
    /// rotations and offsets, the zero translation and `Ṡ q̇`), so the same numbers to the bit.
    CoupledRevolute(Vector3<f64>),
    Prismatic(Vector3<f64>),
    FreeFlyer,
    /// No dof (the universe).
    Fixed,
    /// Through `JointKind::transform` and the local subspace: configuration-dependent joints.
    General,
}

impl JointPath {
    pub(crate) fn of(kind: &JointKind) -> Self {
        match kind {
            JointKind::Revolute { axis } => Self::revolute(axis),
            JointKind::Prismatic { axis } => JointPath::Prismatic(*axis),
            JointKind::FreeFlyer => JointPath::FreeFlyer,
            JointKind::Fixed => JointPath::Fixed,
            JointKind::Coupled(c) => c.as_revolute().map_or(JointPath::General, JointPath::CoupledRevolute),
        }
    }

    fn revolute(axis: &Vector3<f64>) -> Self {
        match (0..3).find(|&k| axis[k] == 1.0) {
            Some(k) => JointPath::RevoluteAligned(k),
            None => JointPath::Revolute(*axis),
        }
    }
}

/// Rotation by `angle` about the unit `axis` (Rodrigues), exact for axis-aligned axes.
#[inline]
pub fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Matrix3::new(
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
}

/// Rotation matrix of the quaternion `[qx qy qz qw]`, normalised first (inputs are checked to be
/// unit within [`QUATERNION_NORM_TOLERANCE`] before they get here).
#[inline]
pub fn quaternion_matrix(q: &[f64]) -> Matrix3<f64> {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (x, y, z, w) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )
}

/// Writes a pose as `[x y z qx qy qz qw]`, with `qw ≥ 0`.
pub fn write_pose(m: &Se3, out: &mut [f64]) {
    out[..3].copy_from_slice(m.trans.as_slice());
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m.rot);
    let uq = UnitQuaternion::from_rotation_matrix(&rot);
    let qv: &Quaternion<f64> = uq.as_ref();
    let s = if qv.w < 0.0 { -1.0 } else { 1.0 };
    out[3] = s * qv.i;
    out[4] = s * qv.j;
    out[5] = s * qv.k;
    out[6] = s * qv.w;
}

/// The unit quaternion `[sin(θ/2) w/θ, cos(θ/2)]` (scalar last) of the rotation `exp3(w)`,
/// `θ = |w|`; exactly the identity at `w = 0`.
fn half_angle_quaternion(w: &Vector3<f64>) -> [f64; 4] {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    // sin(θ/2)/θ and cos(θ/2), by their Taylor series where θ is small.
    let (s, c) = if t < 1e-4 { (0.5 - t2 / 48.0, 1.0 - t2 / 8.0) } else { ((0.5 * t).sin() / t, (0.5 * t).cos()) };
    [s * w.x, s * w.y, s * w.z, c]
}

/// The left Jacobian of SO(3) at `w`, `V = 1 + (1 − cos θ)/θ² [w]× + (θ − sin θ)/θ³ [w]×²`,
/// which maps a twist's linear part to the translation of `exp6`.
fn so3_left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let (b, c) = if t < 1e-4 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    let k = skew(w);
    Matrix3::identity() + k * b + k * k * c
}

/// The rigid transform reached by the constant twist `m = [v; ω]` (local) in unit time.
pub fn exp6(m: &Motion) -> Se3 {
    Se3::new(exp3(&m.ang), so3_left_jacobian(&m.ang) * m.lin)
}

/// The twist `m` with `exp6(m) = x`.
pub fn log6(x: &Se3) -> Motion {
    let w = log3(&x.rot);
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let k = skew(&w);
    // V⁻¹ = 1 − ½[w]× + (1/θ²)(1 − θ sin θ / (2(1 − cos θ))) [w]×²
    let c = if t < 1e-4 { 1.0 / 12.0 + t2 / 720.0 } else { (1.0 - t * t.sin() / (2.0 * (1.0 - t.cos()))) / t2 };
    let v_inv = Matrix3::identity() - k * 0.5 + k * k * c;
    Motion::new(v_inv * x.trans, w)
}
