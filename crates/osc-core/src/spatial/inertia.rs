use super::{skew, Force, Matrix3, Motion, Vector3};
use std::ops::{Add, AddAssign};

/// A rigid body's spatial inertia, stored as mass `m`, first mass moment `h = m c` and the
/// rotational inertia `i_o` about the frame origin (not about the centre of mass). In this form
/// inertias expressed in the same frame add componentwise, which composite-body algorithms use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inertia {
    pub mass: f64,
    /// First mass moment `m c` [kg·m].
    pub h: Vector3<f64>,
    /// Rotational inertia about the frame origin [kg·m²], symmetric.
    pub i_o: Matrix3<f64>,
}

impl Inertia {
    pub fn zero() -> Self {
        Self::default()
    }

    pub fn from_parts(mass: f64, h: Vector3<f64>, i_o: Matrix3<f64>) -> Self {
        Self { mass, h, i_o }
    }

    /// From mass, centre of mass `com` and the rotational inertia `i_com` about the centre of mass
    /// (both in the frame's axes).
    pub fn from_com(mass: f64, com: Vector3<f64>, i_com: Matrix3<f64>) -> Self {
        let c = skew(&com);
        Self::from_parts(mass, com * mass, i_com - c * c * mass)
    }

    /// The inertia of a body of mass `m` with centre of mass `com` and rotational inertia `i_com`
    /// about it (both in body axes), the body placed at `x`: expressed in the frame `x` maps into.
    /// Cheaper than `x.act_inertia(..)`: `R I_c Rᵀ` is formed as a symmetric product and the
    /// parallel-axis term `m (|c|² 1 − c cᵀ)` from the placed centre of mass.
    #[inline]
    pub fn placed(m: f64, com: &Vector3<f64>, i_com: &Matrix3<f64>, x: &super::Se3) -> Inertia {
        let r = &x.rot;
        let c = r * com + x.trans;
        let t = r * i_com;
        let e = |a: usize, b: usize| t[(a, 0)] * r[(b, 0)] + t[(a, 1)] * r[(b, 1)] + t[(a, 2)] * r[(b, 2)];
        let (xx, yy, zz, xy, xz, yz) = (e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2));
        let h = c * m;
        let c2 = c.norm_squared();
        let (pxy, pxz, pyz) = (xy - h.x * c.y, xz - h.x * c.z, yz - h.y * c.z);
        let i_o = Matrix3::new(
            xx + m * c2 - h.x * c.x,
            pxy,
            pxz,
            pxy,
            yy + m * c2 - h.y * c.y,
            pyz,
            pxz,
            pyz,
            zz + m * c2 - h.z * c.z,
        );
        Inertia::from_parts(m, h, i_o)
    }

    /// Centre of mass in the frame; the origin for a massless body.
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass.
    pub fn inertia_at_com(&self) -> Matrix3<f64> {
        let c = skew(&self.com());
        self.i_o + c * c * self.mass
    }

    /// Momentum `I v`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force::new(
            v.lin * self.mass + v.ang.cross(&self.h),
            self.h.cross(&v.lin) + self.i_o * v.ang,
        )
    }

    /// Kinetic energy `½ vᵀ I v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

impl Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia::from_parts(self.mass + o.mass, self.h + o.h, self.i_o + o.i_o)
    }
}

impl AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}
