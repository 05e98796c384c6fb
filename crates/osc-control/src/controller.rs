//! The controller (METHOD §3–4, paper eqs 3–13).
//!
//! - Desired foot accelerations, world axes at each foot frame origin:
//!   `a* = a_opt + Kp e + Kv (V_opt − V)`, `e = [p_opt − p; log(R_opt Rᵀ)]` (eq 7).
//! - Task force `F = Λ (a* − J̇ v) − ŵ` with `Λ = (J M⁻¹ Jᵀ)⁻¹` (eqs 4, 8) and `ŵ` the expected
//!   ground wrench on the feet (from the measured GRF); task torques `τ_task = Jᵀ F + h` (eq 9).
//!   If the contact wrench acting in the simulation equals `ŵ`, then `J v̇ + J̇ v = a*` exactly.
//! - Joint tracking `τ_j` (eq 10, or its dynamically decoupled variant) projected by
//!   `N = 1 − Jᵀ J̄ᵀ`, `J̄ = M⁻¹ Jᵀ Λ` (eqs 11–12), so it never accelerates the feet;
//!   `τ = τ_task + N τ_j` (eq 13). The generalized forces of the root joint are the residuals.

use crate::error::ControlError;
use crate::settings::{ControllerSettings, JointTracking};
use nalgebra::DVector;
use osc_core::spatial::{log3, Force, Motion, Se3};
use osc_core::{compute_all_terms, difference, get_frame_placement, FrameId, Model, TaskSpace};

/// Where a foot frame should be: pose, velocity `[v; ω]` and classical acceleration `[a; α]`,
/// world axes at the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootTarget {
    pub pose: Se3,
    pub velocity: Motion,
    pub acceleration: Motion,
}

/// The controller of one model and one set of foot frames; every buffer allocated by `new`.
#[derive(Clone, Debug)]
pub struct OscController {
    settings: ControllerSettings,
    task: TaskSpace,
    /// `[m]` desired foot accelerations `a*`.
    pub desired_acceleration: DVector<f64>,
    /// `[m]` task force `F`.
    pub task_force: DVector<f64>,
    /// `[nv]` `τ_task = Jᵀ F + h`.
    pub tau_task: DVector<f64>,
    /// `[nv]` joint-tracking torques before projection.
    pub tau_joint: DVector<f64>,
    /// `[nv]` `N τ_j`.
    pub tau_null: DVector<f64>,
    /// `[nv]` the total `τ`; its root-joint entries are the residuals.
    pub tau: DVector<f64>,
    /// `[nv]` the joint gains per dof (`joint_kp`/`joint_kv`, or a coordinate's own).
    joint_kp: DVector<f64>,
    joint_kv: DVector<f64>,
    dq: DVector<f64>,
    scratch: DVector<f64>,
    residual_dofs: std::ops::Range<usize>,
}

impl OscController {
    pub fn new(model: &Model, feet: &[FrameId], settings: ControllerSettings) -> Result<Self, ControlError> {
        let mut task = TaskSpace::new(model, feet)?;
        task.damping = settings.task_damping;
        task.form_null_projector = false;
        let (m, nv) = (task.dim(), model.nv());
        let root = if model.njoints() > 1 { model.joint(1) } else { model.joint(0) };
        let mut joint_kp = DVector::from_element(nv, settings.joint_kp);
        let mut joint_kv = DVector::from_element(nv, settings.joint_kv);
        for g in &settings.coordinate_gains {
            let k = model.dof_names().iter().position(|n| *n == g.coordinate).ok_or_else(|| {
                ControlError::BadInput(format!("coordinate gains: the model '{}' has no coordinate {}", model.name(), g.coordinate))
            })?;
            for (name, value) in [("coordinate kp", g.kp), ("coordinate kv", g.kv)] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(ControlError::InvalidSetting { name, value, reason: "must be finite and ≥ 0" });
                }
            }
            joint_kp[k] = g.kp;
            joint_kv[k] = g.kv;
        }
        Ok(Self {
            settings,
            task,
            desired_acceleration: DVector::zeros(m),
            task_force: DVector::zeros(m),
            tau_task: DVector::zeros(nv),
            tau_joint: DVector::zeros(nv),
            tau_null: DVector::zeros(nv),
            tau: DVector::zeros(nv),
            joint_kp,
            joint_kv,
            dq: DVector::zeros(nv),
            scratch: DVector::zeros(nv),
            residual_dofs: root.idx_v..root.idx_v + root.nv,
        })
    }

    pub fn settings(&self) -> &ControllerSettings {
        &self.settings
    }

    /// The joint gains per dof `(Kp, Kv)`: the common ones with the coordinate overrides.
    pub fn joint_gains(&self) -> (&[f64], &[f64]) {
        (self.joint_kp.as_slice(), self.joint_kv.as_slice())
    }

    /// The task space of the last `compute` (J, J̇v, Λ, J̄ᵀ).
    pub fn task(&self) -> &TaskSpace {
        &self.task
    }

    /// The root joint's dofs (the pelvis), whose `τ` are the residuals.
    pub fn root_dofs(&self) -> std::ops::Range<usize> {
        self.residual_dofs.clone()
    }

    /// The residuals: `τ` on the root joint's dofs (the pelvis).
    pub fn residuals(&self) -> &[f64] {
        &self.tau.as_slice()[self.residual_dofs.clone()]
    }

    /// Torques at state `(q, v)` for foot `targets`, expected ground wrenches `expected`
    /// (world axes, about each foot frame origin) and the joint reference `(q_ref, v_ref, a_ref)`
    /// (`a_ref` used by the decoupled variant only). Runs `compute_all_terms` on `data`.
    #[allow(clippy::too_many_arguments)]
    pub fn compute<'a>(
        &'a mut self,
        model: &Model,
        data: &mut osc_core::Data,
        q: &[f64],
        v: &[f64],
        targets: &[FootTarget],
        expected: &[Force],
        reference: (&[f64], &[f64], &[f64]),
    ) -> Result<&'a DVector<f64>, ControlError> {
        let nt = self.task.frames().len();
        for (what, got) in [("foot targets", targets.len()), ("expected wrenches", expected.len())] {
            if got != nt {
                return Err(ControlError::WrongCount { what, expected: nt, got });
            }
        }
        let (q_ref, v_ref, a_ref) = reference;
        let nv = model.nv();
        for (what, len, expected_len) in [("v_ref", v_ref.len(), nv), ("a_ref", a_ref.len(), nv)] {
            if len != expected_len {
                return Err(ControlError::WrongCount { what, expected: expected_len, got: len });
            }
        }
        let finite = |x: &Motion| x.lin.iter().chain(x.ang.iter()).all(|v| v.is_finite());
        if !targets.iter().all(|t| finite(&t.velocity) && finite(&t.acceleration) && t.pose.trans.iter().chain(t.pose.rot.iter()).all(|v| v.is_finite())) {
            return Err(ControlError::NonFinite { what: "foot target" });
        }
        if !expected.iter().all(|w| w.lin.iter().chain(w.ang.iter()).all(|v| v.is_finite())) {
            return Err(ControlError::NonFinite { what: "expected wrench" });
        }
        compute_all_terms(model, data, q, v)?;
        self.task.update(model, data)?;
        let (kp, kv) = (self.settings.foot_kp, self.settings.foot_kv);
        let j = &self.task.jacobian;
        let m = 6 * nt;
        for (t, target) in targets.iter().enumerate() {
            let x = get_frame_placement(model, data, self.task.frames()[t])?;
            let e_p = target.pose.trans - x.trans;
            let e_r = log3(&(target.pose.rot * x.rot.transpose()));
            for r in 0..6 {
                let row = 6 * t + r;
                let vel: f64 = (0..nv).map(|k| j[(row, k)] * v[k]).sum();
                let (a_opt, v_opt, e) = if r < 3 {
                    (target.acceleration.lin[r], target.velocity.lin[r], e_p[r])
                } else {
                    (target.acceleration.ang[r - 3], target.velocity.ang[r - 3], e_r[r - 3])
                };
                self.desired_acceleration[row] = a_opt + kp * e + kv * (v_opt - vel);
            }
        }
        // F = Λ (a* − J̇v) − ŵ.
        for a in 0..m {
            let mut f = 0.0;
            for b in 0..m {
                f += self.task.lambda[(a, b)] * (self.desired_acceleration[b] - self.task.bias[b]);
            }
            let w = &expected[a / 6];
            f -= if a % 6 < 3 { w.lin[a % 6] } else { w.ang[a % 6 - 3] };
            self.task_force[a] = f;
        }
        // τ_task = Jᵀ F + h.
        for k in 0..nv {
            let mut s = data.nle[k];
            for r in 0..m {
                s += j[(r, k)] * self.task_force[r];
            }
            self.tau_task[k] = s;
        }
        // Joint tracking, then its null-space projection.
        difference(model, q, q_ref, self.dq.as_mut_slice())?;
        let (jkp, jkv) = (&self.joint_kp, &self.joint_kv);
        match self.settings.joint_tracking {
            JointTracking::Pd => {
                for k in 0..nv {
                    self.tau_joint[k] = jkp[k] * self.dq[k] + jkv[k] * (v_ref[k] - v[k]);
                }
            }
            JointTracking::Decoupled => {
                for k in 0..nv {
                    self.scratch[k] = a_ref[k] + jkp[k] * self.dq[k] + jkv[k] * (v_ref[k] - v[k]);
                }
                self.tau_joint.gemv(1.0, &data.mass_matrix, &self.scratch, 0.0);
            }
            JointTracking::DecoupledRoot => {
                for k in 0..nv {
                    let root = self.residual_dofs.contains(&k);
                    self.scratch[k] =
                        if root { a_ref[k] + jkp[k] * self.dq[k] + jkv[k] * (v_ref[k] - v[k]) } else { 0.0 };
                }
                self.tau_joint.gemv(1.0, &data.mass_matrix, &self.scratch, 0.0);
                for k in (0..nv).filter(|k| !self.residual_dofs.contains(k)) {
                    self.tau_joint[k] += jkp[k] * self.dq[k] + jkv[k] * (v_ref[k] - v[k]);
                }
            }
        }
        self.task.project_null_space(self.tau_joint.as_slice(), self.tau_null.as_mut_slice())?;
        for k in 0..nv {
            self.tau[k] = self.tau_task[k] + self.tau_null[k];
        }
        Ok(&self.tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::CoordinateGains;
    use osc_core::spatial::{Inertia, Matrix3, Se3, Vector3};
    use osc_core::{JointKind, ModelBuilder};

    /// A prismatic slider carrying a two-link planar arm with a frame at its tip.
    fn arm() -> (Model, FrameId) {
        let mut b = ModelBuilder::new("arm");
        let i = Inertia::from_com(1.0, Vector3::new(0.1, 0.0, 0.0), Matrix3::from_diagonal_element(1e-2));
        let z = Vector3::z();
        let s = b.add_joint(ModelBuilder::WORLD, "slide", JointKind::Prismatic { axis: Vector3::x() }, Se3::identity(), i).unwrap();
        let l1 = b.add_joint(s, "shoulder", JointKind::Revolute { axis: z }, Se3::identity(), i).unwrap();
        let l2 = b.add_joint(l1, "elbow", JointKind::Revolute { axis: z }, Se3::from_translation(Vector3::new(0.2, 0.0, 0.0)), i).unwrap();
        b.add_frame("tip", l2, Se3::from_translation(Vector3::new(0.2, 0.0, 0.0))).unwrap();
        let model = b.build().unwrap();
        let tip = model.frame_id("tip").unwrap();
        (model, tip)
    }

    #[test]
    fn coordinate_gains_override_the_common_ones_and_unknown_names_are_refused() {
        let (model, tip) = arm();
        let s = ControllerSettings::builder().joint_gains(400.0, None).coordinate_gains("elbow", 1e4, None).build().unwrap();
        let c = OscController::new(&model, &[tip], s).unwrap();
        let k = model.dof_index("elbow").unwrap();
        let (kp, kv) = c.joint_gains();
        for j in 0..model.nv() {
            let (p, v) = if j == k { (1e4, 200.0) } else { (400.0, 40.0) };
            assert!((kp[j] - p).abs() < 1e-12 && (kv[j] - v).abs() < 1e-12, "dof {j}: {} {}", kp[j], kv[j]);
        }
        let s = ControllerSettings::builder().coordinate_gains("wrist", 1.0, None).build().unwrap();
        assert!(matches!(OscController::new(&model, &[tip], s), Err(ControlError::BadInput(m)) if m.contains("wrist")));
        assert!(matches!(
            ControllerSettings::builder().coordinate_gains("elbow", -1.0, None).build(),
            Err(ControlError::InvalidSetting { name: "coordinate kp", .. })
        ));
        let s = ControllerSettings {
            coordinate_gains: vec![CoordinateGains { coordinate: "elbow".into(), kp: 1.0, kv: f64::NAN }],
            ..ControllerSettings::default()
        };
        assert!(matches!(OscController::new(&model, &[tip], s), Err(ControlError::InvalidSetting { name: "coordinate kv", .. })));
    }
}
