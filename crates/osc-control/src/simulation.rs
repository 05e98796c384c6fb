//! The forward simulation step (METHOD §7): controller, contact, forward dynamics, integration.
//!
//! ## Integrator: linearly implicit Euler on the closed loop
//! The closed-loop system `M v̇ = f(q, v) = τ_ctrl(q, v) + Σ Jᵀ w(q, v) − h(q, v)` is stiff
//! through the contact law (the exponential normal spring reaches ~10⁶ N/m under body weight;
//! the shear springs 20 kN/m per point act on the light toes) and, with the paper's PD joint
//! gains, through the small joint inertias. An explicit method needs steps of ~10⁻⁵–10⁻⁴ s there.
//! Each step instead solves
//!
//! `(M − dt ∂f/∂v − dt² ∂f/∂q) v̇ = f + dt (∂f/∂q) v`,  `v⁺ = v + dt v̇`,  `q⁺ = q ⊕ dt v⁺`,
//!
//! a Rosenbrock–Euler (linearly implicit, first order) step, with the derivatives that make the
//! loop stiff and nothing else:
//! - contact: per point the law's partial derivatives ([`osc_contact::PointJacobian`]) mapped to
//!   the wrench of its body about the world origin as a function of the body's spatial
//!   displacement and velocity, then `Σ_b J_bᵀ (dt² D_X + dt D_V) J_b` over the contact bodies,
//!   and on the right the shear springs' change as their set points ride the belt over the step
//!   (`−∂F_t/∂p_t v_belt dt` per point; without it a treadmill stance foot carried at belt speed
//!   is pushed forward by `k_t |v_belt| dt` per loaded point, 38 N at subject01's 1.13 m/s and
//!   600 Hz, and the step-start shear settles ~60 N off the measured one);
//! - foot task feedback: `∂τ/∂q ≈ −Kp Jᵀ Λ J`, `∂τ/∂v ≈ −Kv Jᵀ Λ J`;
//! - joint tracking in the null space: `−Kp N`, `−Kv N` (PD) or `−Kp N M`, `−Kv N M` (decoupled,
//!   `N M = M − Jᵀ Λ J`).
//!
//! Terms left explicit (Coriolis, `∂Λ/∂q`, `J̇ v`) are smooth and slow. Under
//! [`ExpectedWrench::Model`] the controller cancels the contact's generalized forces, taken at
//! the step's end like the feedback: the contact terms then cancel from the matrix. The contact
//! state (Anderson set points) advances once per step after the evaluation at its start. The matrix is
//! factorised by a dense LU (it is not symmetric); the cost is a few microseconds at nv = 20.
//! The step-halving study in `tests/track_convergence.rs` measures the order and the error at
//! the default step; `benches/tracking.rs` the cost. Where the contact law's normal force leaves
//! the step's linearisation (a point sinking a millimetre in one step at push-off), the tracking
//! loop takes the step again in halves ([`crate::step_control`]).

use crate::controller::{FootTarget, OscController};
use crate::dense_lu::DenseLu;
use crate::error::ControlError;
use crate::settings::JointTracking;
use crate::step_control::MAX_HALVINGS;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector6};
use osc_contact::{ContactModel, ContactOutput, ContactState, PointJacobian};
use osc_core::spatial::{skew, Force};
use osc_core::model::NO_DOF;
use osc_core::{get_frame_placement, integrate, Data, FrameId, Model};

/// Dofs that move a contact body but no foot frame (gait2392: the MTP joints), ascending.
pub fn distal_dofs(model: &Model, contact: &ContactModel, frames: &[FrameId]) -> Vec<usize> {
    let nv = model.nv();
    let mark = |j: usize, on: &mut Vec<bool>| {
        let jm = model.joint(j);
        if jm.nv > 0 {
            let last = jm.idx_v + jm.nv - 1;
            on[jm.idx_v..=last].iter_mut().for_each(|x| *x = true);
            model.dof_ancestors(last).iter().for_each(|&k| on[k] = true);
        }
    };
    let (mut supporting, mut moving) = (vec![false; nv], vec![false; nv]);
    for f in frames {
        if let Ok(frame) = model.frame(*f) {
            mark(frame.joint, &mut supporting);
        }
    }
    for p in contact.points() {
        mark(p.joint, &mut moving);
    }
    (0..nv).filter(|&k| moving[k] && !supporting[k]).collect()
}

/// Limits beyond which a run is declared diverged, the step size, and when a step is taken
/// again in halves ([`crate::step_control`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSettings {
    /// Integration step \[s\].
    pub dt: f64,
    /// Largest mismatch between a contact point's normal force after a step and the step's
    /// linearisation of it, relative to the force (floor 10 N), before the step is taken again as
    /// two half steps. Default 0.25 (ordinary steps stay below 0.01).
    pub linearisation_tolerance: f64,
    /// Levels of halving before a step is accepted as it is; 0: never taken again. Default 4
    /// (down to 1/16 of `dt`).
    pub max_halvings: usize,
    /// Deepest penetration of any contact point below the ground before the run stops \[m\].
    pub max_penetration: f64,
    /// Largest |v| entry (m/s or rad/s) before the run stops.
    pub max_speed: f64,
    /// Largest foot position error against its target before the run stops \[m\].
    pub max_foot_error: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            dt: 1.0 / 600.0,
            linearisation_tolerance: 0.25,
            max_halvings: 4,
            max_penetration: 0.05,
            max_speed: 100.0,
            max_foot_error: 0.25,
        }
    }
}

impl SimulationSettings {
    /// Every value in range (what [`Simulator::new`] and `TrackSettings::build` check).
    pub fn check(&self) -> Result<(), ControlError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(ControlError::InvalidSetting { name: "dt", value: self.dt, reason: "must be finite and > 0" });
        }
        if self.max_halvings > MAX_HALVINGS {
            return Err(ControlError::InvalidSetting {
                name: "max_halvings",
                value: self.max_halvings as f64,
                reason: "must be ≤ 10 (steps of dt/1024)",
            });
        }
        for (name, value) in [
            ("linearisation_tolerance", self.linearisation_tolerance),
            ("max_penetration", self.max_penetration),
            ("max_speed", self.max_speed),
            ("max_foot_error", self.max_foot_error),
        ] {
            if !(value > 0.0) {
                return Err(ControlError::InvalidSetting { name, value, reason: "must be > 0" });
            }
        }
        Ok(())
    }
}

/// What the step needs from the reference at the step's start time.
pub struct StepReference<'a> {
    pub targets: &'a [FootTarget],
    /// Expected ground wrenches on the feet, world axes, about each foot frame origin.
    pub expected: &'a [Force],
    pub q: &'a [f64],
    pub v: &'a [f64],
    pub a: &'a [f64],
}

/// One simulation: the controller, the contact model on its ground, the contact state and every
/// buffer a step needs (allocated by `new`).
#[derive(Clone, Debug)]
pub struct Simulator {
    pub controller: OscController,
    pub contact: ContactModel,
    pub contact_state: ContactState,
    /// The contact evaluation at the start of the last step.
    pub contact_output: ContactOutput,
    /// Per contact point, the law's derivatives at that evaluation (for the step's
    /// linearisation and the check of it, [`crate::step_control`]).
    pub point_jacobians: Vec<PointJacobian>,
    pub settings: SimulationSettings,
    /// `[nv]` the accelerations of the last step.
    pub acceleration: DVector<f64>,
    /// Smallest pivot ratio of the step matrix's LU in the last step (conditioning gauge).
    pub pivot_ratio: f64,
    lu: DenseLu,
    rhs: Vec<f64>,
    scratch: Vec<f64>,
    step_q: Vec<f64>,
    /// `m × nv`: ΛJ, and the controller's step matrix before its product with Jᵀ (see
    /// [`Simulator::assemble_controller`]).
    lj: DMatrix<f64>,
    task_y: DMatrix<f64>,
    /// `[m]` the joint feedback's rate through the task space.
    task_mix: Vec<f64>,
    /// The controller's part of the step matrix (`−dt ∂τ/∂v − dt² ∂τ/∂q`) and of its right-hand
    /// side, for [`Simulator::applied`].
    ctrl_matrix: DMatrix<f64>,
    ctrl_rhs: Vec<f64>,
    /// `[nv]` the generalized forces the controller applied over the last step: its torques at
    /// the step's end as the linearly implicit step integrates them (the recorded `τ` of the
    /// controller is their value at the step's start). Its root-joint entries are the residuals.
    pub applied: DVector<f64>,
    d_x: Vec<Matrix6<f64>>,
    d_v: Vec<Matrix6<f64>>,
    /// Per contact body, the change of its contact wrench over a step from the set points'
    /// motion with the belt (world axes, about the world origin).
    d_belt: Vec<Vector6<f64>>,
    /// Contact bodies (joint indices) and each one's last dof.
    contact_joints: Vec<(usize, usize)>,
    /// The dofs that move some contact body, ascending (each one's ancestors among them).
    contact_dofs: Vec<usize>,
    /// Per dof, the step's contact stiffness `dt² D_X + dt D_V` and right-hand side
    /// `dt D_X V + d_belt` summed over the contact bodies it moves.
    k_sub: Vec<Matrix6<f64>>,
    dxv_sub: Vec<Vector6<f64>>,
    task_rate: Vec<f64>,
    joint_rate: Vec<f64>,
    /// Dofs that move a contact body but no foot frame (the toes' MTP joints).
    distal_dofs: Vec<usize>,
    expected_wrench: ExpectedWrench,
    /// `[nfeet]` zero wrenches (the controller's `ŵ` under [`ExpectedWrench::Model`]).
    no_wrench: Vec<Force>,
}

/// What the controller takes as the ground's action on the feet (METHOD §3's `ŵ`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExpectedWrench {
    /// The measured ground wrench on each foot frame (paper eq 8, METHOD §3), from the step's
    /// reference; the contact model's generalized forces on the *distal* dofs (those that move a
    /// contact body but no foot frame: gait2392's MTP joints) are compensated from the model,
    /// because a wrench on the foot frame cannot say how much of it the toes carry. Without that
    /// the toes' contact moment on the MTP joint acts on the feet through the inertia coupling
    /// unopposed (subject01: 23 → 10 % BW GRF error on the right foot).
    #[default]
    Measured,
    /// The contact model's generalized forces at the current state, all of them: the closed loop
    /// then gives `J v̇ + J̇ v = a*` whatever the contact does, the feet follow their reference
    /// and the simulated GRF is the contact model's along it (it equals the measured one as
    /// far as the reference does; the residuals take the difference). A departure from METHOD §3.
    Model,
}

impl Simulator {
    pub fn new(
        model: &Model,
        data: &Data,
        controller: OscController,
        contact: ContactModel,
        settings: SimulationSettings,
    ) -> Result<Self, ControlError> {
        settings.check()?;
        let nv = model.nv();
        let task_dim = controller.task().dim();
        let controller_feet = controller.task().frames().len();
        let mut joints: Vec<usize> = contact.points().iter().map(|p| p.joint).collect();
        joints.sort_unstable();
        joints.dedup();
        let contact_joints: Vec<(usize, usize)> = joints
            .into_iter()
            .filter(|&j| j > 0)
            .map(|j| {
                let jm = model.joint(j);
                (j, jm.idx_v + jm.nv - 1)
            })
            .collect();
        let mut contact_dofs: Vec<usize> =
            contact_joints.iter().flat_map(|&(_, last)| std::iter::once(last).chain(model.dof_ancestors(last).iter().copied())).collect();
        contact_dofs.sort_unstable();
        contact_dofs.dedup();
        let distal_dofs = distal_dofs(model, &contact, controller.task().frames());
        let contact_state = contact.new_state(model, data)?;
        let contact_output = ContactOutput::new(&contact);
        let point_jacobians = vec![PointJacobian::default(); contact.points().len()];
        Ok(Simulator {
            controller,
            contact_state,
            contact_output,
            point_jacobians,
            contact,
            settings,
            acceleration: DVector::zeros(nv),
            pivot_ratio: 1.0,
            lu: DenseLu::new(nv),
            rhs: vec![0.0; nv],
            scratch: vec![0.0; nv],
            step_q: vec![0.0; model.nq()],
            lj: DMatrix::zeros(task_dim, nv),
            task_y: DMatrix::zeros(task_dim, nv),
            task_mix: vec![0.0; task_dim],
            ctrl_matrix: DMatrix::zeros(nv, nv),
            ctrl_rhs: vec![0.0; nv],
            applied: DVector::zeros(nv),
            d_x: vec![Matrix6::zeros(); model.njoints()],
            d_v: vec![Matrix6::zeros(); model.njoints()],
            d_belt: vec![Vector6::zeros(); model.njoints()],
            contact_joints,
            contact_dofs,
            k_sub: vec![Matrix6::zeros(); nv],
            dxv_sub: vec![Vector6::zeros(); nv],
            task_rate: vec![0.0; task_dim],
            joint_rate: vec![0.0; nv],
            distal_dofs,
            expected_wrench: ExpectedWrench::Measured,
            no_wrench: vec![Force::zero(); controller_feet],
        })
    }

    /// The controller's `ŵ` from now on (default [`ExpectedWrench::Measured`]).
    pub fn set_expected_wrench(&mut self, e: ExpectedWrench) {
        self.expected_wrench = e;
    }

    pub fn expected_wrench(&self) -> ExpectedWrench {
        self.expected_wrench
    }

    /// The distal dofs: those that move a contact body but no foot frame (ascending).
    pub fn distal_dofs(&self) -> &[usize] {
        &self.distal_dofs
    }

    /// One step from `(q, v)` at time `t` (for error messages): updates `q`, `v` and the contact
    /// state in place. On return `self.controller` holds the torques applied and
    /// `self.contact_output` the contact evaluation at the step's start.
    pub fn step(
        &mut self,
        model: &Model,
        data: &mut Data,
        t: f64,
        q: &mut [f64],
        v: &mut [f64],
        reference: &StepReference,
    ) -> Result<(), ControlError> {
        self.observe(model, data, t, q, v, reference)?;
        self.advance(model, data, t, q, v, reference)
    }

    /// The integration half of [`Simulator::step`], after an [`Simulator::observe`] at `(q, v)`
    /// (whose results it uses).
    pub fn advance(
        &mut self,
        model: &Model,
        data: &mut Data,
        t: f64,
        q: &mut [f64],
        v: &mut [f64],
        reference: &StepReference,
    ) -> Result<(), ControlError> {
        let dt = self.settings.dt;
        let nv = model.nv();
        if self.expected_wrench == ExpectedWrench::Measured {
            self.linearise_contact();
        }
        self.assemble(model, data, v, reference)?;
        self.pivot_ratio = self.lu.factorize();
        if self.pivot_ratio == 0.0 {
            return Err(ControlError::Diverged { time: t, cause: "the step matrix is singular".into() });
        }
        self.lu.solve(&mut self.rhs, &mut self.scratch);
        for r in 0..nv {
            let mut f = self.controller.tau[r] + self.ctrl_rhs[r];
            for c in 0..nv {
                f -= self.ctrl_matrix[(r, c)] * self.rhs[c];
            }
            self.applied[r] = f;
        }
        for k in 0..nv {
            let a = self.rhs[k];
            if !a.is_finite() {
                return Err(ControlError::Diverged { time: t, cause: format!("acceleration of dof {} is not finite", model.dof_names()[k]) });
            }
            self.acceleration[k] = a;
            v[k] += dt * a;
            self.scratch[k] = dt * v[k];
        }
        integrate(model, q, &self.scratch[..nv], &mut self.step_q)?;
        q.copy_from_slice(&self.step_q);
        self.contact.advance_state(&mut self.contact_state, &self.contact_output, dt)?;
        if let Some(k) = (0..nv).find(|&k| !(v[k].abs() <= self.settings.max_speed)) {
            return Err(ControlError::Diverged {
                time: t + dt,
                cause: format!("speed of {} is {} (limit {})", model.dof_names()[k], v[k], self.settings.max_speed),
            });
        }
        Ok(())
    }

    /// The controller's torques and the contact evaluation at `(q, v)`, without a step (what
    /// `step` does first); fails on a diverged state.
    pub fn observe(
        &mut self,
        model: &Model,
        data: &mut Data,
        t: f64,
        q: &[f64],
        v: &[f64],
        reference: &StepReference,
    ) -> Result<(), ControlError> {
        let expected = match self.expected_wrench {
            ExpectedWrench::Measured => reference.expected,
            ExpectedWrench::Model => {
                if self.no_wrench.len() != reference.expected.len() {
                    let nt = self.controller.task().frames().len();
                    return Err(ControlError::WrongCount { what: "expected wrenches", expected: nt, got: reference.expected.len() });
                }
                &self.no_wrench[..]
            }
        };
        self.controller.compute(model, data, q, v, reference.targets, expected, (reference.q, reference.v, reference.a))?;
        self.contact.evaluate(model, data, &self.contact_state, &mut self.contact_output)?;
        let law = self.contact.law();
        for ((jac, pc), ps) in self.point_jacobians.iter_mut().zip(&self.contact_output.points).zip(&self.contact_state.points) {
            *jac = law.force_jacobian(&pc.kinematics, ps).1;
        }
        // The contact's generalized forces the controller compensates from the model: all of
        // them (Model), or those on the distal dofs, which the measured wrench on the foot
        // frame cannot reach (Measured).
        let tau_c = &self.contact_output.tau;
        let c = &mut self.controller;
        match self.expected_wrench {
            ExpectedWrench::Model => {
                for k in 0..model.nv() {
                    c.tau[k] -= tau_c[k];
                    c.tau_task[k] -= tau_c[k];
                }
            }
            ExpectedWrench::Measured => {
                for &k in &self.distal_dofs {
                    c.tau[k] -= tau_c[k];
                    c.tau_task[k] -= tau_c[k];
                }
            }
        }
        self.check_contact(model, data, t, reference.targets)
    }

    /// Stops on a contact point deeper than the limit or a foot farther from its target.
    fn check_contact(&self, model: &Model, data: &Data, t: f64, targets: &[FootTarget]) -> Result<(), ControlError> {
        for (&frame, target) in self.controller.task().frames().iter().zip(targets) {
            let x = get_frame_placement(model, data, frame)?;
            let e = (x.trans - target.pose.trans).norm();
            if !(e <= self.settings.max_foot_error) {
                return Err(ControlError::Diverged {
                    time: t,
                    cause: format!(
                        "foot frame {} is {:.0} mm from its target (limit {:.0} mm)",
                        model.frame(frame)?.name,
                        e * 1e3,
                        self.settings.max_foot_error * 1e3
                    ),
                });
            }
        }
        for (i, p) in self.contact_output.points.iter().enumerate() {
            let h = p.kinematics.height;
            if !(h >= -self.settings.max_penetration) {
                let foot = &self.contact.feet()[self.contact.points()[i].foot].name;
                return Err(ControlError::Diverged {
                    time: t,
                    cause: format!("contact point {i} of foot {foot} is {:.1} mm below the ground", -h * 1e3),
                });
            }
        }
        Ok(())
    }

    /// Per contact body, `D_X` and `D_V`: the derivatives of its contact wrench (world axes,
    /// about the world origin) with respect to its spatial displacement and velocity (same
    /// axes and point), from each point's law derivatives; the arm's change is kept in `D_X`,
    /// the application-point offset of the sphere law is neglected.
    fn linearise_contact(&mut self) {
        for &(j, _) in &self.contact_joints {
            self.d_x[j] = Matrix6::zeros();
            self.d_v[j] = Matrix6::zeros();
            self.d_belt[j] = Vector6::zeros();
        }
        let ground = self.contact.ground();
        let n = *ground.normal();
        let p = Matrix3::identity() - n * n.transpose();
        // The set points move with the belt over the step (`advance_state`): the shear spring at
        // the step's end pulls towards `p0 + v_belt dt`, i.e. `−∂F_t/∂p_t · v_belt dt` more.
        let belt_step = p * ground.belt_velocity() * self.settings.dt;
        for (i, pt) in self.contact.points().iter().enumerate() {
            let pc = &self.contact_output.points[i];
            let jac = &self.point_jacobians[i];
            let a_x = n * (jac.dn_dh * n.transpose()) + jac.dt_dh * n.transpose() + jac.dt_dpos * p;
            let a_u = n * (jac.dn_dhdot * n.transpose()) + jac.dt_dhdot * n.transpose() + jac.dt_dslip * p;
            let x = pc.position;
            let xs = skew(&x);
            add_point_derivative(&mut self.d_x[pt.joint], &a_x, &xs, &skew(&pc.force_world));
            add_point_derivative(&mut self.d_v[pt.joint], &a_u, &xs, &Matrix3::zeros());
            let f_belt = -(jac.dt_dpos * belt_step);
            let db = &mut self.d_belt[pt.joint];
            { let mut blk = db.fixed_rows_mut::<3>(0); blk += f_belt; }
            { let mut blk = db.fixed_rows_mut::<3>(3); blk += x.cross(&f_belt); }
        }
    }

    /// The step matrix into the LU workspace and the right-hand side into `rhs`.
    fn assemble(&mut self, model: &Model, data: &Data, v: &[f64], reference: &StepReference) -> Result<(), ControlError> {
        self.assemble_controller(model, data, v, reference)?;
        let nv = model.nv();
        let a_mat = self.lu.matrix_mut();
        for ((a, mm), ctrl) in a_mat.as_mut_slice().iter_mut().zip(data.mass_matrix.as_slice()).zip(self.ctrl_matrix.as_slice()) {
            *a = mm + ctrl;
        }
        for r in 0..nv {
            self.rhs[r] = self.controller.tau[r] + self.contact_output.tau[r] - data.nle[r] + self.ctrl_rhs[r];
        }
        self.assemble_contact(model, data);
        Ok(())
    }

    /// The controller's part of the step: `ctrl_matrix = ckv JᵀΛJ + N_M diag(g)` with
    /// `ckv = dt Kv + dt² Kp`, `g = dt Kv_j + dt² Kp_j` per dof and the joint tracking's stiffness
    /// `N_M` = N (PD) or N M = M − JᵀΛJ (decoupled), column by column; `ctrl_rhs` its feedback
    /// against the reference's motion over the step. With `N = 1 − Jᵀ J̄ᵀ` both terms share one
    /// product with Jᵀ: `ctrl_matrix = Jᵀ Y + diag(g)` (or `+ M diag(g)`) with
    /// `Y = ckv ΛJ − (J̄ᵀ or ΛJ) diag(g)`, O(m·|support|·nv) where the two forms cost O(m·nv²) each.
    fn assemble_controller(&mut self, model: &Model, data: &Data, v: &[f64], reference: &StepReference) -> Result<(), ControlError> {
        let dt = self.settings.dt;
        let nv = model.nv();
        let s = self.controller.settings();
        let (ckv, ckp, tracking) = (dt * s.foot_kv + dt * dt * s.foot_kp, dt * s.foot_kp, s.joint_tracking);
        let foot_kv = s.foot_kv;
        let task = self.controller.task();
        let (j, lambda, jbar_t) = (&task.jacobian, &task.lambda, &task.jbar_t);
        let m = j.nrows();
        self.lj.gemm(1.0, lambda, j, 0.0);
        // The feedback evaluated at the step's end against the reference at the step's end:
        // dt Kp (V_ref − V) + dt Kv a_ref in task space (mapped by JᵀΛ), the same with the joint
        // reference; without the reference's motion over the step the loop would lag it by V dt.
        for (t, target) in reference.targets.iter().enumerate() {
            let (vr, ar) = (target.velocity.to_vector(), target.acceleration.to_vector());
            for r in 0..6 {
                let row = 6 * t + r;
                let jv: f64 = (0..nv).map(|k| j[(row, k)] * v[k]).sum();
                self.task_rate[row] = ckp * (vr[r] - jv) + dt * foot_kv * ar[r];
            }
        }
        let (jkp, jkv) = self.controller.joint_gains();
        let root = self.controller.root_dofs();
        for k in 0..nv {
            self.joint_rate[k] = dt * jkp[k] * (reference.v[k] - v[k]) + dt * jkv[k] * reference.a[k];
        }
        // Whether dof c's joint-tracking column is N M (decoupled) or N.
        let decoupled = |c: usize| match tracking {
            JointTracking::Pd => false,
            JointTracking::Decoupled => true,
            JointTracking::DecoupledRoot => root.contains(&c),
        };
        // Y, and u = (ΛJ or J̄ᵀ) joint_rate for the right-hand side's `N_M joint_rate = ... − Jᵀ u`.
        self.task_mix.fill(0.0);
        for (c, y) in self.task_y.as_mut_slice().chunks_exact_mut(m).enumerate() {
            let g = dt * jkv[c] + dt * dt * jkp[c];
            let src = column(if decoupled(c) { &self.lj } else { jbar_t }, c);
            for (b, (y_b, lj_b)) in y.iter_mut().zip(column(&self.lj, c)).enumerate() {
                *y_b = ckv * lj_b - g * src[b];
                self.task_mix[b] += src[b] * self.joint_rate[c];
            }
        }
        task.transpose_mul(&self.task_y, &mut self.ctrl_matrix)?;
        for c in 0..nv {
            let g = dt * jkv[c] + dt * dt * jkp[c];
            if decoupled(c) {
                for r in 0..nv {
                    self.ctrl_matrix[(r, c)] += g * data.mass_matrix[(r, c)];
                }
            } else {
                self.ctrl_matrix[(c, c)] += g;
            }
        }
        for r in 0..nv {
            let mut f = if decoupled(r) { 0.0 } else { self.joint_rate[r] };
            for ((lj_b, j_b), (rate, mix)) in column(&self.lj, r).iter().zip(column(j, r)).zip(self.task_rate.iter().zip(&self.task_mix)) {
                f += lj_b * rate - j_b * mix;
            }
            for c in (0..nv).filter(|&c| decoupled(c)) {
                f += data.mass_matrix[(r, c)] * self.joint_rate[c];
            }
            self.ctrl_rhs[r] = f;
        }
        Ok(())
    }

    /// The contact's part of the step (under [`ExpectedWrench::Measured`]):
    /// `−Σ_b J_bᵀ (dt² D_X + dt D_V) J_b` and `dt J_bᵀ D_X V_b` on the right. Entry (a, c) of
    /// the sum has the bodies that both dofs move; where a is an ancestor of c those are the ones
    /// c moves, so with each dof's sum over the bodies it moves (`k_sub`, gathered from the
    /// leaves) every pair of dofs on a path is formed once instead of once per body.
    fn assemble_contact(&mut self, model: &Model, data: &Data) {
        // With the model's wrench fed forward the closed loop does not depend on the contact: its
        // compensation, like the controller's feedback, is taken at the step's end, and the
        // contact's stiffness cancels from the step matrix.
        if self.expected_wrench == ExpectedWrench::Model {
            return;
        }
        let dt = self.settings.dt;
        for &c in &self.contact_dofs {
            self.k_sub[c] = Matrix6::zeros();
            self.dxv_sub[c] = Vector6::zeros();
        }
        for &(jb, last) in &self.contact_joints {
            self.k_sub[last] += self.d_x[jb] * (dt * dt) + self.d_v[jb] * dt;
            self.dxv_sub[last] += self.d_x[jb] * data.o_v[jb].to_vector() * dt + self.d_belt[jb];
        }
        // Towards the root (a parent dof has the lower index).
        let parents = model.dof_parents();
        for &c in self.contact_dofs.iter().rev() {
            let p = parents[c];
            if p != NO_DOF {
                let (k, d) = (self.k_sub[c], self.dxv_sub[c]);
                self.k_sub[p] += k;
                self.dxv_sub[p] += d;
            }
        }
        let a_mat = self.lu.matrix_mut();
        for &c in &self.contact_dofs {
            let sc = data.o_s[c].to_vector();
            let k = &self.k_sub[c];
            let (ks, kts) = (k * sc, k.tr_mul(&sc));
            a_mat[(c, c)] -= sc.dot(&ks);
            self.rhs[c] += sc.dot(&self.dxv_sub[c]);
            for &a in model.dof_ancestors(c) {
                let sa = data.o_s[a].to_vector();
                a_mat[(a, c)] -= sa.dot(&ks);
                a_mat[(c, a)] -= kts.dot(&sa);
            }
        }
    }
}

/// Column `c` of a column-major matrix as a slice.
fn column(x: &DMatrix<f64>, c: usize) -> &[f64] {
    let m = x.nrows();
    &x.as_slice()[c * m..(c + 1) * m]
}

/// Adds a point's part of its body's wrench derivative: with `G = [1, −[x]×]` (the point's
/// displacement from the body's spatial one) the force rows `A G` and the moment rows
/// `[x]× A G − [f]× G` (the arm's change), by 3 × 3 blocks: `[A, −A[x]×; [x]×A − [f]×,
/// ([f]× − [x]×A)[x]×]`.
fn add_point_derivative(d: &mut Matrix6<f64>, a: &Matrix3<f64>, xs: &Matrix3<f64>, fs: &Matrix3<f64>) {
    let xa = xs * a - fs;
    let blocks = [(0, 0, *a), (0, 3, -(a * xs)), (3, 0, xa), (3, 3, -(xa * xs))];
    for (r, c, b) in blocks {
        let mut blk = d.fixed_view_mut::<3, 3>(r, c);
        blk += b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::ControllerSettings;
    use osc_contact::{AndersonLaw, FootSpec, Ground, PointSpec};
    use osc_core::spatial::{Inertia, Motion, Se3, Vector3};
    use osc_core::{forward_kinematics, JointKind, ModelBuilder};

    const BELT: f64 = -1.13;
    const MASS: f64 = 1.2;

    /// A free-floating foot with four sole points 1 cm below its origin, on a y-up belt.
    fn foot() -> (Model, ContactModel, FrameId) {
        let mut b = ModelBuilder::new("foot");
        b.gravity(Vector3::new(0.0, -9.80665, 0.0));
        let inertia = Inertia::from_com(MASS, Vector3::new(0.1, 0.0, 0.0), Matrix3::from_diagonal_element(4e-3));
        let body = b.add_joint(ModelBuilder::WORLD, "foot", JointKind::FreeFlyer, Se3::identity(), inertia).unwrap();
        b.add_frame("calcn", body, Se3::identity()).unwrap();
        let model = b.build().unwrap();
        let sole = [[0.02, -0.01, -0.03], [0.02, -0.01, 0.03], [0.18, -0.01, -0.04], [0.18, -0.01, 0.04]];
        let points = sole.iter().map(|p| PointSpec::new("calcn", *p)).collect();
        let ground = Ground::new(Vector3::zeros(), Vector3::y(), Vector3::new(BELT, 0.0, 0.0)).unwrap();
        let contact = ContactModel::builder()
            .law(AndersonLaw::default())
            .ground(ground)
            .foot(FootSpec::explicit("foot", "calcn", points))
            .build(&model)
            .unwrap();
        let frame = model.frame_id("calcn").unwrap();
        (model, contact, frame)
    }

    /// Runs `steps` steps of the foot carried by the belt at height `y` (its points `y − 1 cm`
    /// above the ground), `expected` fed forward; returns the mean fore-aft contact force over the
    /// last half and the largest foot position error.
    fn ride(mode: ExpectedWrench, y: f64, expected: Force, steps: usize) -> (f64, f64) {
        let (model, contact, frame) = foot();
        let mut data = Data::new(&model);
        let mut q = model.neutral();
        q[1] = y;
        let mut v = vec![0.0; model.nv()];
        v[0] = BELT;
        forward_kinematics(&model, &mut data, &q).unwrap();
        let controller = OscController::new(&model, &[frame], ControllerSettings::builder().foot_gains(3e4, None).build().unwrap()).unwrap();
        let mut sim = Simulator::new(&model, &data, controller, contact, SimulationSettings::default()).unwrap();
        sim.set_expected_wrench(mode);
        let dt = sim.settings.dt;
        let (mut fx, mut n, mut worst) = (0.0, 0, 0.0f64);
        let zero = vec![0.0; model.nv()];
        for k in 0..steps {
            let t = k as f64 * dt;
            let pose = Se3 { rot: Matrix3::identity(), trans: Vector3::new(BELT * t, y, 0.0) };
            let targets = [FootTarget { pose, velocity: Motion::new(Vector3::new(BELT, 0.0, 0.0), Vector3::zeros()), acceleration: Motion::zero() }];
            let (qr, vr) = (q.clone(), v.clone());
            let r = StepReference { targets: &targets, expected: &[expected], q: &qr, v: &vr, a: &zero };
            sim.observe(&model, &mut data, t, &q, &v, &r).unwrap();
            let x = get_frame_placement(&model, &data, frame).unwrap();
            worst = worst.max((x.trans - pose.trans).norm());
            if k >= steps / 2 {
                fx += sim.contact_output.feet[0].wrench.lin.x;
                n += 1;
            }
            sim.advance(&model, &mut data, t, &mut q, &mut v, &r).unwrap();
        }
        (fx / n as f64, worst)
    }

    #[test]
    fn the_steps_contact_linearisation_predicts_the_contact_at_the_steps_end_on_a_belt() {
        // A foot carried by the belt at the height where the law carries its weight. The step
        // integrates the contact wrench linearised to its end, `w + D_X dt V⁺ + D_V (V⁺ − V)`
        // plus the set points' ride with the belt; that must be the wrench the contact model
        // gives at the step's end with the advanced state. Without the belt term it missed it
        // by k_t |v_belt| dt = 38 N per sticking point, fore-aft.
        let (model, contact, frame) = foot();
        let y = AndersonLaw::default().static_height(MASS * 9.80665 / 4.0) + 0.01;
        let weight = Force::new(Vector3::new(0.0, MASS * 9.80665, 0.0), Vector3::zeros());
        let mut data = Data::new(&model);
        let mut q = model.neutral();
        q[1] = y;
        let mut v = vec![0.0; model.nv()];
        v[0] = BELT;
        forward_kinematics(&model, &mut data, &q).unwrap();
        let controller = OscController::new(&model, &[frame], ControllerSettings::builder().foot_gains(3e4, None).build().unwrap()).unwrap();
        let mut sim = Simulator::new(&model, &data, controller, contact, SimulationSettings::default()).unwrap();
        let dt = sim.settings.dt;
        let zero = vec![0.0; model.nv()];
        let mut worst = 0.0f64;
        for k in 0..120 {
            let t = k as f64 * dt;
            let pose = Se3 { rot: Matrix3::identity(), trans: Vector3::new(BELT * t, y, 0.0) };
            let targets = [FootTarget { pose, velocity: Motion::new(Vector3::new(BELT, 0.0, 0.0), Vector3::zeros()), acceleration: Motion::zero() }];
            let (qr, vr) = (q.clone(), v.clone());
            let r = StepReference { targets: &targets, expected: &[weight], q: &qr, v: &vr, a: &zero };
            sim.observe(&model, &mut data, t, &q, &v, &r).unwrap();
            let (w0, v0) = (sim.contact_output.body_wrenches[1].to_vector(), data.o_v[1].to_vector());
            sim.advance(&model, &mut data, t, &mut q, &mut v, &r).unwrap();
            osc_core::forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
            let v1 = data.o_v[1].to_vector();
            let predicted = w0 + sim.d_x[1] * (v1 * dt) + sim.d_v[1] * (v1 - v0) + sim.d_belt[1];
            sim.contact.evaluate(&model, &data, &sim.contact_state, &mut sim.contact_output).unwrap();
            let actual = sim.contact_output.body_wrenches[1].to_vector();
            if k > 10 {
                worst = worst.max((predicted.fixed_rows::<3>(0) - actual.fixed_rows::<3>(0)).norm());
            }
        }
        assert!(worst < 0.05, "linearised contact force off by {worst} N at the step's end");
    }

    #[test]
    fn with_the_models_wrench_fed_forward_the_feet_follow_whatever_the_contact_does() {
        // Pressed 1 mm below where the law carries the weight and told nothing about it: the
        // model's wrench fed forward keeps the foot on its target; the measured (here: none) does not.
        let law = AndersonLaw::default();
        let y = law.static_height(MASS * 9.80665 / 4.0) + 0.01 - 1e-3;
        let (_, worst) = ride(ExpectedWrench::Model, y, Force::zero(), 300);
        assert!(worst < 1e-6, "foot error {worst} m");
        let (_, worst) = ride(ExpectedWrench::Measured, y, Force::zero(), 300);
        assert!(worst > 1e-5, "foot error {worst} m");
    }
}
