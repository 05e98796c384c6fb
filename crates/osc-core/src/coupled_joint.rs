//! Function-coupled joints (OpenSim's `CustomJoint`, Simbody's function-based mobilizer).
//!
//! k coordinates drive six transform axes. The joint transform from the parent-side joint frame
//! F to the child-side frame M is `R = R(a₁, θ₁) R(a₂, θ₂) R(a₃, θ₃)` (body-fixed rotations about
//! unit axes, in order) and `p = Σᵢ tᵢ bᵢ` (translations along unit axes of F), with every
//! `θⱼ = fⱼ(q_cⱼ)` and `tᵢ = gᵢ(q_cᵢ)` a function of one coordinate (or a constant). M sits at
//! the constant `child_offset` in the child body, so the body frame is `X_FM · child_offset⁻¹`.
//!
//! Motion subspace, in M at its origin: column c is
//! `[Rᵀ Σᵢ gᵢ'(q) bᵢ δ(cᵢ = c); Σⱼ fⱼ'(q) wⱼ δ(cⱼ = c)]` with `w₁ = R₃ᵀR₂ᵀa₁`, `w₂ = R₃ᵀa₂`,
//! `w₃ = a₃` (each rotation axis seen from M). Its rate times q̇ follows from differentiating:
//! linear `−ω × v + Rᵀ Σᵢ gᵢ'' q̇ᵢ² bᵢ`, angular `Σⱼ fⱼ'' q̇ⱼ² wⱼ + θ̇₁ ẇ₁ + θ̇₂ ẇ₂` with
//! `ẇ₂ = −θ̇₃ a₃ × w₂` and `ẇ₁ = −θ̇₃ a₃ × w₁ − θ̇₂ w₂ × w₁`. Both are mapped to the body frame by
//! the constant `child_offset`.

use crate::error::ModelError;
use crate::function::{CoordinateFunction, FunctionValue};
use crate::joint::axis_rotation;
use crate::spatial::{Motion, Se3, Vector3};
use nalgebra::Matrix3;

/// One of the six axes: a unit direction and the function of one coordinate (or none) that
/// gives the rotation angle \[rad\] or translation \[m\] along it.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformAxis {
    pub axis: Vector3<f64>,
    /// Index of the driving coordinate among the joint's coordinates; `None` for a constant.
    pub coordinate: Option<usize>,
    pub function: CoordinateFunction,
}

impl TransformAxis {
    /// An axis held at zero.
    pub fn zero(axis: Vector3<f64>) -> Self {
        Self { axis, coordinate: None, function: CoordinateFunction::Constant(0.0) }
    }

    /// An axis equal to coordinate `c` (`LinearFunction 1·q + 0`).
    pub fn identity(axis: Vector3<f64>, c: usize) -> Self {
        Self { axis, coordinate: Some(c), function: CoordinateFunction::Linear { slope: 1.0, intercept: 0.0 } }
    }

    #[inline]
    fn eval(&self, q: &[f64]) -> FunctionValue {
        self.function.eval(self.coordinate.map_or(0.0, |c| q[c]))
    }

    #[inline]
    fn rate(&self, qd: &[f64]) -> f64 {
        self.coordinate.map_or(0.0, |c| qd[c])
    }
}

/// What `S(q)` and `Ṡ q̇` need from q: the axes seen from M, `R` and the axis functions' values.
/// The kinematics keep them from the placements' pass for the velocities' at the same q.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoupledTerms {
    w: [Vector3<f64>; 3],
    rot: Matrix3<f64>,
    v: [FunctionValue; 3],
    tv: [FunctionValue; 3],
}

impl Default for CoupledTerms {
    fn default() -> Self {
        let zero = FunctionValue { f: 0.0, df: 0.0, ddf: 0.0 };
        Self { w: [Vector3::zeros(); 3], rot: Matrix3::identity(), v: [zero; 3], tv: [zero; 3] }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct CoupledJoint {
    /// Names of the joint's coordinates, in q order.
    pub coordinates: Vec<String>,
    pub rotations: [TransformAxis; 3],
    pub translations: [TransformAxis; 3],
    /// Placement of the child-side joint frame M in the child body.
    pub child_offset: Se3,
    child_offset_inv: Se3,
}

impl CoupledJoint {
    /// Validates the axes (finite, non-zero; normalised here) and that every coordinate drives
    /// some axis through a non-constant function, and no axis names a missing coordinate.
    pub fn new(
        joint: &str,
        coordinates: Vec<String>,
        rotations: [TransformAxis; 3],
        translations: [TransformAxis; 3],
        child_offset: Se3,
    ) -> Result<Self, ModelError> {
        let bad = |reason: String| Err(ModelError::InvalidCoupledJoint { joint: joint.into(), reason });
        let k = coordinates.len();
        let mut axes: Vec<TransformAxis> = rotations.into_iter().chain(translations).collect();
        for (n, a) in axes.iter_mut().enumerate() {
            let norm = a.axis.norm();
            let moving = a.coordinate.is_some() && !a.function.is_constant();
            if !(norm.is_finite() && norm > 1e-12) {
                if moving {
                    return bad(format!("axis {} ({:?}) is not a non-zero finite vector", n + 1, a.axis));
                }
                // A zero axis with a constant zero function is harmless (OpenSim writes 0 0 0).
                a.axis = Vector3::x();
            } else {
                a.axis /= norm;
            }
            if let Some(c) = a.coordinate {
                if c >= k {
                    return bad(format!("axis {} names coordinate {c} of only {k}", n + 1));
                }
            }
        }
        for (c, name) in coordinates.iter().enumerate() {
            if !axes.iter().any(|a| a.coordinate == Some(c) && !a.function.is_constant()) {
                return bad(format!("coordinate '{name}' drives no axis"));
            }
        }
        let t: [TransformAxis; 3] = [axes[3].clone(), axes[4].clone(), axes[5].clone()];
        let r: [TransformAxis; 3] = [axes[0].clone(), axes[1].clone(), axes[2].clone()];
        Ok(Self { coordinates, rotations: r, translations: t, child_offset, child_offset_inv: child_offset.inverse() })
    }

    /// A joint with no coordinates (every axis constant), for welding a fully locked joint at
    /// its transform; not a joint of a model.
    pub fn new_unchecked(rotations: [TransformAxis; 3], translations: [TransformAxis; 3], child_offset: Se3) -> Self {
        Self { coordinates: Vec::new(), rotations, translations, child_offset, child_offset_inv: child_offset.inverse() }
    }

    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// The axis (unit, in the joint frame) when the joint is a plain revolute joint: one
    /// coordinate, driving one rotation axis as `1·q + 0`, the other axes held at exactly zero
    /// and the child frame at the joint frame (OpenSim's ankle, subtalar and MTP joints). Its
    /// transform is then `R(a, q)` and its subspace the constant `[0; a]`, which the kinematics
    /// evaluates by the revolute path instead of the functions and their derivatives.
    pub fn as_revolute(&self) -> Option<Vector3<f64>> {
        let held_at_zero = |a: &TransformAxis| matches!(a.function, CoordinateFunction::Constant(c) if c == 0.0) || a.coordinate.is_none() && a.function.eval(0.0).f == 0.0;
        let identity = |a: &TransformAxis| {
            a.coordinate == Some(0) && matches!(a.function, CoordinateFunction::Linear { slope, intercept } if slope == 1.0 && intercept == 0.0)
        };
        if self.coordinates.len() != 1 || self.child_offset != Se3::identity() || !self.translations.iter().all(held_at_zero) {
            return None;
        }
        let driven: Vec<&TransformAxis> = self.rotations.iter().filter(|a| !held_at_zero(a)).collect();
        match driven.as_slice() {
            [a] if identity(a) => Some(a.axis),
            _ => None,
        }
    }

    /// Rotation factors and angles: `(R₁, R₂, R₃, θ values)`.
    #[inline]
    fn rotation_parts(&self, q: &[f64]) -> ([nalgebra::Matrix3<f64>; 3], [FunctionValue; 3]) {
        let v = [self.rotations[0].eval(q), self.rotations[1].eval(q), self.rotations[2].eval(q)];
        let r = [
            axis_rotation(&self.rotations[0].axis, v[0].f),
            axis_rotation(&self.rotations[1].axis, v[1].f),
            axis_rotation(&self.rotations[2].axis, v[2].f),
        ];
        (r, v)
    }

    /// The translation functions' values at q.
    #[inline]
    fn translation_values(&self, q: &[f64]) -> [FunctionValue; 3] {
        [self.translations[0].eval(q), self.translations[1].eval(q), self.translations[2].eval(q)]
    }

    /// `p = Σᵢ tᵢ bᵢ` from the translation values.
    #[inline]
    fn translation(&self, tv: &[FunctionValue; 3]) -> Vector3<f64> {
        let mut p = Vector3::zeros();
        for (t, v) in self.translations.iter().zip(tv) {
            p += t.axis * v.f;
        }
        p
    }

    /// `X(q)`: the child body frame in the parent-side joint frame, `X_FM(q) · child_offset⁻¹`.
    pub fn transform(&self, q: &[f64]) -> Se3 {
        let (r, _) = self.rotation_parts(q);
        let p = self.translation(&self.translation_values(q));
        Se3::new(r[0] * r[1] * r[2], p) * self.child_offset_inv
    }

    /// The axes' directions seen from M: `(w₁, w₂, w₃)`, and `R = R₁R₂R₃`.
    #[inline]
    fn axes_in_m(&self, r: &[nalgebra::Matrix3<f64>; 3]) -> ([Vector3<f64>; 3], nalgebra::Matrix3<f64>) {
        let a = [&self.rotations[0].axis, &self.rotations[1].axis, &self.rotations[2].axis];
        let w3 = *a[2];
        let w2 = r[2].transpose() * a[1];
        let w1 = r[2].transpose() * (r[1].transpose() * a[0]);
        ([w1, w2, w3], r[0] * r[1] * r[2])
    }

    /// The terms of `S` and `Ṡ q̇` at q.
    fn terms(&self, q: &[f64]) -> CoupledTerms {
        let (r, v) = self.rotation_parts(q);
        let (w, rot) = self.axes_in_m(&r);
        CoupledTerms { w, rot, v, tv: self.translation_values(q) }
    }

    /// Writes `S(q)` (body frame) into `s` (k columns).
    pub fn subspace(&self, q: &[f64], s: &mut [Motion]) {
        self.write_subspace(&self.terms(q), s);
    }

    /// [`transform`](Self::transform) and [`subspace`](Self::subspace) at once, and their
    /// terms into `terms` (for [`subspace_rate_of`](Self::subspace_rate_of)): the axis
    /// functions, rotations and their product evaluated once (the same operations as the two).
    pub fn transform_and_subspace(&self, q: &[f64], s: &mut [Motion], terms: &mut CoupledTerms) -> Se3 {
        *terms = self.terms(q);
        self.write_subspace(terms, s);
        Se3::new(terms.rot, self.translation(&terms.tv)) * self.child_offset_inv
    }

    /// `S` from its terms.
    fn write_subspace(&self, terms: &CoupledTerms, s: &mut [Motion]) {
        let CoupledTerms { w, rot, v, tv } = terms;
        let rt = rot.transpose();
        for (c, col) in s.iter_mut().enumerate() {
            let mut m = Motion::zero();
            for (j, ax) in self.rotations.iter().enumerate() {
                if ax.coordinate == Some(c) {
                    m.ang += w[j] * v[j].df;
                }
            }
            for (t, tvi) in self.translations.iter().zip(tv) {
                if t.coordinate == Some(c) {
                    m.lin += rt * (t.axis * tvi.df);
                }
            }
            *col = self.child_offset.act_motion(&m);
        }
    }

    /// `Ṡ(q, q̇) q̇` in the body frame.
    pub fn subspace_rate(&self, q: &[f64], qd: &[f64]) -> Motion {
        self.subspace_rate_of(&self.terms(q), qd)
    }

    /// [`subspace_rate`](Self::subspace_rate) from the terms at q.
    pub fn subspace_rate_of(&self, terms: &CoupledTerms, qd: &[f64]) -> Motion {
        let CoupledTerms { w, rot, v, tv } = terms;
        let rt = rot.transpose();
        let th = [
            v[0].df * self.rotations[0].rate(qd),
            v[1].df * self.rotations[1].rate(qd),
            v[2].df * self.rotations[2].rate(qd),
        ];
        let omega = w[0] * th[0] + w[1] * th[1] + w[2] * th[2];
        let (mut p_dot, mut p_curv) = (Vector3::zeros(), Vector3::zeros());
        for (t, tv) in self.translations.iter().zip(tv) {
            let rate = t.rate(qd);
            p_dot += t.axis * (tv.df * rate);
            p_curv += t.axis * (tv.ddf * rate * rate);
        }
        let lin = -omega.cross(&(rt * p_dot)) + rt * p_curv;
        let a3 = &self.rotations[2].axis;
        let w2_dot = -(a3 * th[2]).cross(&w[1]);
        let w1_dot = -(a3 * th[2]).cross(&w[0]) - (w[1] * th[1]).cross(&w[0]);
        let mut ang = w1_dot * th[0] + w2_dot * th[1];
        for (j, ax) in self.rotations.iter().enumerate() {
            let rate = ax.rate(qd);
            ang += w[j] * (v[j].ddf * rate * rate);
        }
        self.child_offset.act_motion(&Motion::new(lin, ang))
    }
}
