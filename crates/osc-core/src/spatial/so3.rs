use super::{Matrix3, Vector3};

/// The cross-product matrix: `skew(a) b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The rotation `exp([ω]×)` (Rodrigues), with Taylor series below 1e-4 rad.
pub fn exp3(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (1.0 - t2 / 6.0 + t2 * t2 / 120.0, 0.5 - t2 / 24.0 + t2 * t2 / 720.0)
    } else {
        (t.sin() / t, (1.0 - t.cos()) / t2)
    };
    let k = skew(w);
    Matrix3::identity() + k * a + k * k * b
}

/// The rotation vector `ω` with `exp3(ω) = r`, `|ω| ≤ π`. `r` must be a rotation matrix.
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let cos_t = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let axis_sin = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5;
    let sin_t = axis_sin.norm();
    let t = sin_t.atan2(cos_t);
    if t < 1e-4 {
        // ω ≈ (1 + t²/6) · axis·sin(t)
        return axis_sin * (1.0 + t * t / 6.0);
    }
    if std::f64::consts::PI - t > 1e-4 {
        return axis_sin * (t / sin_t);
    }
    // Near π the antisymmetric part vanishes: read the axis from the symmetric part,
    // R = 1 + (1 − cos t)(aaᵀ − 1) + sin t [a]×, choosing the best-conditioned column.
    let s = (r + r.transpose()) * 0.5 - Matrix3::identity() * cos_t;
    let d = Vector3::new(s[(0, 0)], s[(1, 1)], s[(2, 2)]);
    let k = d.imax();
    let mut axis = s.column(k).into_owned();
    axis /= axis.norm();
    // Fix the sign with the small antisymmetric part when there is one.
    if axis.dot(&axis_sin) < 0.0 {
        axis = -axis;
    }
    axis * t
}
