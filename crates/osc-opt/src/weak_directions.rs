//! The stance step where the wrench hardly determines the foot: a truncated singular value
//! decomposition of the linearised wrench, in physical units.
//!
//! With two points loaded (heel strike on the heel pair, push-off on the toe pair) the foot may
//! pitch about their line without changing any contact force, and the moment about that line is
//! out of reach; with more points some combinations are only weakly determined. The exact step
//! `J⁻¹ r` and the slack problem (whose slacks weigh 10⁸ times the deviation) then chase the
//! out-of-reach residual along those directions, as far as the boxes let them, sample after
//! sample, and the foot drifts from the measured one by millimetres and degrees.
//!
//! Here the wrench rows are in newtons (moments divided by [`MOMENT_ARM`]) and the pose in
//! metres of the deviation cost's metric, `y = S δ` with `S = diag(1, 1, 1, √(w_r/w_p) ×3)`
//! (rotations 0.1 m/rad at the default weights). With `J S⁻¹ = U Σ Vᵀ`, the directions whose
//! stiffness `σ_i` is at least `k_min` N/m take the least-squares step `Σ v_i (u_iᵀ r)/σ_i`, and
//! the weaker ones return the foot to the measured pose, `−Σ v_i v_iᵀ S e`: among the steps that
//! solve the determined part of the wrench, the one nearest the measured foot.

use nalgebra::{Matrix6, Vector6};

/// The arm that turns a moment row into newtons \[m\] (the solver's rotation length).
const MOMENT_ARM: f64 = 0.1;

/// The step, or `None` if every direction is at least `k_min` stiff (the usual exact step
/// applies). `j δ = r` is the linearised wrench (`[force; moment]` rows, N and N·m), `e = X ⊖
/// X_exp` the deviation, `(w_p, w_r)` the position and rotation weights (positive), and the
/// step is scaled, keeping its direction, into the box `lo ≤ δ ≤ hi` (which holds 0).
pub(crate) fn weak_direction_step(
    j: &Matrix6<f64>,
    r: &Vector6<f64>,
    e: &Vector6<f64>,
    (wp, wr): (f64, f64),
    k_min: f64,
    lo: &Vector6<f64>,
    hi: &Vector6<f64>,
) -> Option<Vector6<f64>> {
    let s = (wr / wp).sqrt();
    let root = Vector6::new(1.0, 1.0, 1.0, s, s, s);
    let mut scaled = *j;
    let mut rhs = *r;
    for i in 3..6 {
        scaled.row_mut(i).scale_mut(1.0 / MOMENT_ARM);
        rhs[i] /= MOMENT_ARM;
    }
    for c in 0..6 {
        scaled.column_mut(c).scale_mut(1.0 / root[c]);
    }
    let svd = scaled.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let sigma = svd.singular_values;
    if !sigma.iter().all(|x| x.is_finite()) || sigma.iter().all(|&x| x >= k_min) {
        return None;
    }
    let ye = e.component_mul(&root);
    let mut y = Vector6::zeros();
    for i in 0..6 {
        let v = vt.row(i).transpose();
        if sigma[i] >= k_min {
            y += v * (u.column(i).dot(&rhs) / sigma[i]);
        } else {
            y -= v * v.dot(&ye);
        }
    }
    let d = y.component_div(&root);
    let mut scale = 1.0f64;
    for i in 0..6 {
        if d[i] > hi[i] {
            scale = scale.min(hi[i].max(0.0) / d[i]);
        } else if d[i] < lo[i] {
            scale = scale.min(lo[i].min(0.0) / d[i]);
        }
    }
    Some(d * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wrench that does not see the last rotation: the determined part is solved, the free
    /// direction returns to the measured pose, a stiff problem is left to the exact step, and a
    /// box scales the step along its direction.
    #[test]
    fn determined_directions_solve_and_free_ones_return_to_the_measured_pose() {
        // 10⁶ N/m along the translations, 10⁵ N·m/rad about x and y, nothing about z.
        let j = Matrix6::from_diagonal(&Vector6::new(1e6, 1e6, 1e6, 1e5, 1e5, 0.0));
        let r = Vector6::new(1.0, 2.0, 3.0, 40.0, 50.0, 7.0);
        let e = Vector6::new(0.01, 0.0, 0.0, 0.0, 0.0, 0.2);
        let w = (1.0, 0.01);
        let big = Vector6::from_element(1.0);
        let d = weak_direction_step(&j, &r, &e, w, 1e3, &-big, &big).unwrap();
        let want = Vector6::new(1e-6, 2e-6, 3e-6, 4e-4, 5e-4, -0.2);
        assert!((d - want).norm() < 1e-12, "{d:?}");
        // In the metric the rotations are 10⁷ N/m stiff (10⁵ N·m/rad, moments at 0.1 m, 0.1 m per
        // rad), the translations 10⁶ N/m: at 10⁷ N/m the translations are weak too.
        let d = weak_direction_step(&j, &r, &e, w, 1e7, &-big, &big).unwrap();
        assert!((d - Vector6::new(-0.01, 0.0, 0.0, 4e-4, 5e-4, -0.2)).norm() < 1e-12, "{d:?}");
        let stiff = Matrix6::from_diagonal(&Vector6::new(1e6, 1e6, 1e6, 1e5, 1e5, 1e5));
        assert!(weak_direction_step(&stiff, &r, &e, w, 1e3, &-big, &big).is_none());
        let hi = Vector6::from_element(0.1);
        let d = weak_direction_step(&j, &r, &e, w, 1e3, &-hi, &hi).unwrap();
        assert!((d - want * 0.5).norm() < 1e-12, "{d:?}");
    }
}
