use super::{Force, Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial motion vector `[v; ω]` (twist or spatial acceleration): `lin` is the velocity of the
/// point at the frame origin, `ang` the angular velocity, both in the frame's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    pub lin: Vector3<f64>,
    pub ang: Vector3<f64>,
}

impl Motion {
    pub const fn new(lin: Vector3<f64>, ang: Vector3<f64>) -> Self {
        Self { lin, ang }
    }

    pub fn zero() -> Self {
        Self::default()
    }

    /// From a `[linear; angular]` 6-slice.
    pub fn from_slice(s: &[f64]) -> Self {
        Self::new(Vector3::new(s[0], s[1], s[2]), Vector3::new(s[3], s[4], s[5]))
    }

    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.lin.x, self.lin.y, self.lin.z, self.ang.x, self.ang.y, self.ang.z)
    }

    /// The motion cross product `self × m` (Featherstone's `crm(self) m`).
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion::new(self.ang.cross(&m.lin) + self.lin.cross(&m.ang), self.ang.cross(&m.ang))
    }

    /// The force cross product `self ×* f` (Featherstone's `crf(self) f`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force::new(self.ang.cross(&f.lin), self.ang.cross(&f.ang) + self.lin.cross(&f.lin))
    }

    /// The power pairing `self · f`.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.lin.dot(&f.lin) + self.ang.dot(&f.ang)
    }

    /// The same rigid motion described at the point `p` (same axes): `[v + ω × p; ω]`.
    #[inline]
    pub fn at_point(&self, p: &Vector3<f64>) -> Motion {
        Motion::new(self.lin + self.ang.cross(p), self.ang)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.lin + o.lin, self.ang + o.ang)
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, o: Motion) {
        self.lin += o.lin;
        self.ang += o.ang;
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion::new(self.lin - o.lin, self.ang - o.ang)
    }
}

impl SubAssign for Motion {
    #[inline]
    fn sub_assign(&mut self, o: Motion) {
        self.lin -= o.lin;
        self.ang -= o.ang;
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion::new(-self.lin, -self.ang)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion::new(self.lin * s, self.ang * s)
    }
}
