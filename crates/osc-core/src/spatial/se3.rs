use super::{Force, Inertia, Matrix3, Motion, Vector3};
use std::ops::Mul;

/// A rigid transform `aMb`: the placement of frame b in frame a. A point with coordinates `x_b`
/// in b has coordinates `rot * x_b + trans` in a (Pinocchio's `SE3`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    pub rot: Matrix3<f64>,
    pub trans: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Se3 {
    pub const fn new(rot: Matrix3<f64>, trans: Vector3<f64>) -> Self {
        Self { rot, trans }
    }

    pub fn identity() -> Self {
        Self::new(Matrix3::identity(), Vector3::zeros())
    }

    pub fn from_translation(trans: Vector3<f64>) -> Self {
        Self::new(Matrix3::identity(), trans)
    }

    /// URDF's `origin`: translation and fixed-axis roll-pitch-yaw, `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        let rot = Matrix3::new(
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            -sp,
            cp * sr,
            cp * cr,
        );
        Self::new(rot, Vector3::from(xyz))
    }

    /// `bMa` from `aMb`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rot.transpose();
        Se3::new(rt, -(rt * self.trans))
    }

    /// A point of b in a.
    #[inline]
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * p + self.trans
    }

    /// A motion expressed in b, re-expressed in a.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let ang = self.rot * m.ang;
        Motion::new(self.rot * m.lin + self.trans.cross(&ang), ang)
    }

    /// A motion expressed in a, re-expressed in b.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rot.transpose();
        Motion::new(rt * (m.lin - self.trans.cross(&m.ang)), rt * m.ang)
    }

    /// A force expressed in b, re-expressed in a.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot * f.lin;
        Force::new(lin, self.rot * f.ang + self.trans.cross(&lin))
    }

    /// A force expressed in a, re-expressed in b.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rot.transpose();
        Force::new(rt * f.lin, rt * (f.ang - self.trans.cross(&f.lin)))
    }

    /// A spatial inertia expressed in b, re-expressed in a.
    ///
    /// With `h' = R h + m p` and the rotational inertia about the new origin
    /// `I' = R I Rᵀ − (R h) pᵀ − p (R h)ᵀ − m p pᵀ + (2 (R h)·p + m |p|²) 1`
    /// (parallel-axis theorem written for inertias about the frame origin).
    #[inline]
    pub fn act_inertia(&self, y: &Inertia) -> Inertia {
        let p = &self.trans;
        let hr = self.rot * y.h;
        let rir = self.rot * y.i_o * self.rot.transpose();
        let cross_terms = hr * p.transpose() + p * hr.transpose() + p * p.transpose() * y.mass;
        let diag = 2.0 * hr.dot(p) + y.mass * p.norm_squared();
        Inertia::from_parts(y.mass, hr + p * y.mass, rir - cross_terms + Matrix3::from_diagonal_element(diag))
    }
}

impl Mul for Se3 {
    type Output = Se3;
    /// `aMc = aMb * bMc`.
    #[inline]
    fn mul(self, o: Se3) -> Se3 {
        Se3::new(self.rot * o.rot, self.rot * o.trans + self.trans)
    }
}

impl Mul<&Se3> for &Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, o: &Se3) -> Se3 {
        Se3::new(self.rot * o.rot, self.rot * o.trans + self.trans)
    }
}
