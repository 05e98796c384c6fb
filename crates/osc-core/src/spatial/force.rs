use super::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector `[f; τ]` (wrench or momentum): `lin` is the force, `ang` the moment
/// about the frame origin, both in the frame's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    pub lin: Vector3<f64>,
    pub ang: Vector3<f64>,
}

impl Force {
    pub const fn new(lin: Vector3<f64>, ang: Vector3<f64>) -> Self {
        Self { lin, ang }
    }

    pub fn zero() -> Self {
        Self::default()
    }

    /// From a `[force; moment]` 6-slice.
    pub fn from_slice(s: &[f64]) -> Self {
        Self::new(Vector3::new(s[0], s[1], s[2]), Vector3::new(s[3], s[4], s[5]))
    }

    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z)
    }

    /// A wrench given as a force and a moment about the point `p` (same axes), re-expressed
    /// about the frame origin: the moment gains `p × f`.
    #[inline]
    pub fn about_origin_from_point(&self, p: &Vector3<f64>) -> Force {
        Force::new(self.lin, self.ang + p.cross(&self.lin))
    }

    /// The moment of this wrench about the point `p` (same axes): `τ − p × f`.
    #[inline]
    pub fn at_point(&self, p: &Vector3<f64>) -> Force {
        Force::new(self.lin, self.ang - p.cross(&self.lin))
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force::new(self.lin + o.lin, self.ang + o.ang)
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.lin += o.lin;
        self.ang += o.ang;
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force::new(self.lin - o.lin, self.ang - o.ang)
    }
}

impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, o: Force) {
        self.lin -= o.lin;
        self.ang -= o.ang;
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force::new(-self.lin, -self.ang)
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force::new(self.lin * s, self.ang * s)
    }
}
