//! The reference a tracking run follows, at any time of the simulation: the optimal foot motions
//! (pose, velocity, acceleration at the solver's samples, interpolated between them), the
//! expected ground wrenches (the measured GRF, linear between samples) and the filtered measured
//! coordinates (their smoothing splines, with exact derivatives).

use crate::controller::FootTarget;
use osc_core::spatial::{exp3, log3, Force, Motion, Se3, Vector3};
use osc_io::filter::SmoothingSpline;
use osc_opt::FootMotion;

/// Quintic Hermite basis on `s ∈ [0, 1]` (value, first and second derivative in s) for the end
/// values `(p0, p0', p0'', p1'', p1', p1)`, the derivatives scaled to s.
fn quintic_hermite(s: f64) -> [[f64; 6]; 3] {
    let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
    [
        [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
            0.5 * s3 - s4 + 0.5 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        ],
        [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4,
            1.5 * s2 - 4.0 * s3 + 2.5 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
        ],
        [
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            1.0 - 9.0 * s + 18.0 * s2 - 10.0 * s3,
            3.0 * s - 12.0 * s2 + 10.0 * s3,
            -24.0 * s + 84.0 * s2 - 60.0 * s3,
            60.0 * s - 180.0 * s2 + 120.0 * s3,
        ],
    ]
}

/// Value, rate and acceleration of a quintic through `(x0, ẋ0, ẍ0)` and `(x1, ẋ1, ẍ1)` over `h`.
fn hermite3(b: &[[f64; 6]; 3], h: f64, x: [Vector3<f64>; 6]) -> [Vector3<f64>; 3] {
    let scale = [1.0, h, h * h, h * h, h, 1.0];
    let mut out = [Vector3::zeros(); 3];
    for (d, o) in out.iter_mut().enumerate() {
        for k in 0..6 {
            *o += x[k] * (b[d][k] * scale[k]);
        }
        *o /= h.powi(d as i32);
    }
    out
}

/// The tracking reference on a uniform sample grid `t0 + k h`, `k < n`.
#[derive(Clone, Debug)]
pub struct TrackingReference<'a> {
    pub t0: f64,
    pub h: f64,
    /// Per foot, per sample: the smoothed optimal foot motion.
    pub feet: Vec<Vec<FootMotion>>,
    /// Per foot, per sample: the measured ground wrench on the foot, world axes about the origin.
    pub wrenches: Vec<Vec<Force>>,
    /// Per dof, the filtered measured coordinate (shared with the measured feet and the
    /// inverse dynamics).
    pub coordinates: &'a [SmoothingSpline],
}

impl TrackingReference<'_> {
    pub fn nsamples(&self) -> usize {
        self.feet.first().map_or(0, |f| f.len())
    }

    /// Sample interval index and fraction of `t` (clamped to the grid's last interval).
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.nsamples();
        let x = ((t - self.t0) / self.h).max(0.0);
        let k = (x.floor() as usize).min(n.saturating_sub(2));
        let s = (x - k as f64).clamp(0.0, 1.0);
        (k, s)
    }

    /// The target of foot `f` at time `t`: the sample itself on the grid; between samples a
    /// quintic Hermite interpolant of the position and of the rotation vector from the earlier
    /// sample (its rate and acceleration taken as ω and ω̇, exact at the samples).
    pub fn foot_target(&self, f: usize, t: f64) -> FootTarget {
        let (k, s) = self.locate(t);
        let (a, b) = (&self.feet[f][k], &self.feet[f][k + 1]);
        if s == 0.0 {
            return FootTarget { pose: a.pose, velocity: a.velocity, acceleration: a.acceleration };
        }
        let basis = quintic_hermite(s);
        let p = hermite3(
            &basis,
            self.h,
            [a.pose.trans, a.velocity.lin, a.acceleration.lin, b.acceleration.lin, b.velocity.lin, b.pose.trans],
        );
        let phi1 = log3(&(b.pose.rot * a.pose.rot.transpose()));
        let r = hermite3(
            &basis,
            self.h,
            [Vector3::zeros(), a.velocity.ang, a.acceleration.ang, b.acceleration.ang, b.velocity.ang, phi1],
        );
        FootTarget {
            pose: Se3::new(exp3(&r[0]) * a.pose.rot, p[0]),
            velocity: Motion::new(p[1], r[1]),
            acceleration: Motion::new(p[2], r[2]),
        }
    }

    /// The measured ground wrench on foot `f` at `t` (linear between samples), about `point`.
    pub fn expected_wrench(&self, f: usize, t: f64, point: &Vector3<f64>) -> Force {
        let (k, s) = self.locate(t);
        let w = self.wrenches[f][k] * (1.0 - s) + self.wrenches[f][k + 1] * s;
        w.at_point(point)
    }

    /// The filtered measured coordinates and their first two derivatives at `t`.
    pub fn coordinates_into(&self, t: f64, q: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        for (k, sp) in self.coordinates.iter().enumerate() {
            [q[k], v[k], a[k]] = sp.derivatives::<3>(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quintic_basis_reproduces_its_end_conditions() {
        for (s, expect) in [(0.0, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), (1.0, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0])] {
            let b = quintic_hermite(s);
            for k in 0..6 {
                assert!((b[0][k] - expect[k]).abs() < 1e-14);
            }
        }
        let (b0, b1) = (quintic_hermite(0.0), quintic_hermite(1.0));
        assert_eq!((b0[1][1], b1[1][4], b0[2][2], b1[2][3]), (1.0, 1.0, 1.0, 1.0));
        // A quintic polynomial is reproduced exactly in between.
        let f = |t: f64| [1.0 + 2.0 * t - t.powi(3) + 0.5 * t.powi(5), 2.0 - 3.0 * t * t + 2.5 * t.powi(4), -6.0 * t + 10.0 * t.powi(3)];
        let h = 0.3;
        let v = |t: f64| Vector3::new(f(t)[0], 0.0, 0.0);
        let d = |t: f64, i: usize| Vector3::new(f(t)[i], 0.0, 0.0);
        let x = [v(0.0), d(0.0, 1), d(0.0, 2), d(h, 2), d(h, 1), v(h)];
        let r = hermite3(&quintic_hermite(0.4), h, x);
        for i in 0..3 {
            assert!((r[i].x - f(0.4 * h)[i]).abs() < 1e-12, "derivative {i}: {} vs {}", r[i].x, f(0.4 * h)[i]);
        }
    }
}
