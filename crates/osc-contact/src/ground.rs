//! The ground: a plane through a point with a unit normal, whose surface may move tangentially
//! (a treadmill belt).

use crate::error::{ContactError, Result};
use osc_core::spatial::Vector3;

/// Tolerance on `|n| = 1` for a user's normal (it is then renormalised exactly).
pub const UNIT_NORMAL_TOLERANCE: f64 = 1e-9;

/// A plane `{x : n·(x − p) = 0}` whose material surface moves with the belt velocity `v_b`
/// (`n·v_b = 0`). Heights are `n·(x − p)`, positive above the ground (the side `n` points to).
/// Slip velocities are measured relative to the belt: a point moving at `v_b` does not slide.
///
/// Nothing assumes an axis: an OpenSim (y-up) treadmill is
/// `Ground::new([0.0, -0.0075, 0.0].into(), [0.0, 1.0, 0.0].into(), [-1.13, 0.0, 0.0].into())`,
/// the default is [`Ground::from_gravity`]: `n = −g/|g|` through the origin, a still surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    point: Vector3<f64>,
    normal: Vector3<f64>,
    belt_velocity: Vector3<f64>,
}

impl Ground {
    /// A ground through `point` with unit `normal` (|n| = 1 within 1e-9) and tangential
    /// `belt_velocity` [m/s] (normal component at most 1e-9·max(1, |v_b|)).
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>, belt_velocity: Vector3<f64>) -> Result<Ground> {
        finite("point", &point)?;
        finite("normal", &normal)?;
        finite("belt velocity", &belt_velocity)?;
        let norm = normal.norm();
        if (norm - 1.0).abs() > UNIT_NORMAL_TOLERANCE {
            return Err(ContactError::NonUnitNormal { normal: normal.into(), norm });
        }
        let normal = normal / norm;
        let vn = normal.dot(&belt_velocity);
        if vn.abs() > 1e-9 * belt_velocity.norm().max(1.0) {
            return Err(ContactError::BeltNotTangential { velocity: belt_velocity.into(), normal_component: vn });
        }
        Ok(Ground { point, normal, belt_velocity: belt_velocity - normal * vn })
    }

    /// The still ground through the origin with `n = −g/|g|`.
    pub fn from_gravity(gravity: Vector3<f64>) -> Result<Ground> {
        let g = gravity.norm();
        if !(g.is_finite() && g > 0.0) {
            return Err(ContactError::NoGravity(gravity.into()));
        }
        Ground::new(Vector3::zeros(), -gravity / g, Vector3::zeros())
    }

    /// The same plane with another (tangential) belt velocity.
    pub fn with_belt_velocity(self, belt_velocity: Vector3<f64>) -> Result<Ground> {
        Ground::new(self.point, self.normal, belt_velocity)
    }

    /// The same plane and belt moved to pass through `point`.
    pub fn with_point(self, point: Vector3<f64>) -> Result<Ground> {
        Ground::new(point, self.normal, self.belt_velocity)
    }

    pub fn point(&self) -> &Vector3<f64> {
        &self.point
    }

    /// Unit normal, pointing out of the ground.
    pub fn normal(&self) -> &Vector3<f64> {
        &self.normal
    }

    /// Velocity of the ground's surface [m/s], tangential.
    pub fn belt_velocity(&self) -> &Vector3<f64> {
        &self.belt_velocity
    }

    /// Signed height `n·(x − p)` of a point above the plane \[m\].
    #[inline]
    pub fn height(&self, x: &Vector3<f64>) -> f64 {
        self.normal.dot(&(x - self.point))
    }

    /// Orthogonal projection of a point onto the plane.
    #[inline]
    pub fn project(&self, x: &Vector3<f64>) -> Vector3<f64> {
        x - self.normal * self.height(x)
    }

    /// Tangential part `(1 − n nᵀ) u` of a vector.
    #[inline]
    pub fn tangential(&self, u: &Vector3<f64>) -> Vector3<f64> {
        u - self.normal * self.normal.dot(u)
    }
}

fn finite(what: &'static str, v: &Vector3<f64>) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ContactError::NonFiniteGround { what, value: (*v).into() })
    }
}
