//! The stance-wide refinement of the per-sample solution ([`Refinement`]): one least-squares
//! problem over every sample of a foot at once,
//!
//! `Φ(X) = ½ Σ_k ‖S (W_k(X) − W_meas,k)‖² + ½ Σ_k ‖L a_k(X)‖² / a₀² + ½ Σ_k ‖D (X_k ⊖ X_exp,k)‖² / d₀²`,
//!
//! the wrench mismatch of the per-sample problem (rows scaled by `S = diag(1/F₀, 1/M₀)`; swing
//! samples aim at no force), the foot's second difference `a_k = (ΔX_k+1/Δt − ΔX_k/Δt)/Δt` near
//! stance (rotations counted as 0.1 m·rad, `L`), and the weighted deviation from the measured
//! foot (`D` from the settings' weights). The per-sample solution fixes the foot where the
//! wrench does; where it does not (directions the wrench hardly determines, LU pivot ratios of
//! 10⁻¹⁰–10⁻⁴ at heel strike and push-off) it drifts from sample to sample, and that drift is
//! what the controller's reference differentiates into accelerations. Here those directions are
//! held by the smoothness term instead.
//!
//! Levenberg–Marquardt from the per-sample solution: each iteration linearises every residual
//! in the world-aligned perturbations `δ_k` of the samples it involves (the wrench through the
//! pose and the backward-difference twist, with the contact state of the last roll held fixed,
//! as in the per-sample SQP; the smoothness through three samples) and solves the block-banded
//! normal equations by a block Cholesky (`banded.rs`, 6 × 6 blocks); a step is accepted only if `Φ`,
//! with the contact state rolled forward along the trial exactly as the per-sample solver does
//! (the same law, reset and advance), decreases. It stops when the quadratic model's predicted
//! decrease, or an accepted step's, falls below 10⁻⁶ `Φ` (larger damping only shrinks the
//! prediction, so no further try could pass). The samples' residuals, GRF and points are those
//! of the last roll.
//!
//! The contact state must move continuously with the motion for this to converge: with the
//! Anderson law's default set-point rule ([`osc_contact::SpringZeroUpdate::Total`]) the set
//! point jumps by the damper's share where the cap starts to bind, the rolled `Φ` jumps with it
//! and most steps are refused (subject01: 9 / 4 accepted steps, force residual 10 / 24 N RMS);
//! with Simbody's rule ([`osc_contact::SpringZeroUpdate::Elastic`]) 20 / 17 steps bring it to
//! 2.3 / 1.6 N RMS (BENCHMARKS.md).

use crate::banded::BlockBand;
use crate::differentiate::left_jacobian;
use crate::error::{OptError, Result};
use crate::solver::{measured_sample, pose_difference, pose_step, twist_between, FootSample, Measurement};
use nalgebra::{Matrix3, Matrix6, Vector6};
use osc_contact::{ContactModel, ContactState, FootEvaluation, RigidFoot, WrenchPoint};
use osc_core::spatial::{Motion, Se3, Vector3};

/// Length that makes a rotation comparable to a translation \[m/rad\] (as the SQP's trust box).
const ROT_LENGTH: f64 = 0.1;

/// A step that lowers `Φ` by less than this fraction ends the refinement.
const STOP_DECREASE: f64 = 1e-6;

/// Settings of the refinement (all scales positive and finite, checked by the settings' builder).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refinement {
    /// A force residual of this size costs 1 \[N\]. Default 1 N.
    pub force_scale: f64,
    /// A moment residual (about the measured COP) of this size costs 1 \[N·m\]. Default 1 N·m
    /// (a COP 1.4 mm off under 700 N: the force first, as the per-sample problem).
    pub moment_scale: f64,
    /// A second difference of the foot of this size costs 1 \[m/s²; rotations rad/s² × 0.1 m\].
    /// Default 30 m/s².
    pub acceleration_scale: f64,
    /// A deviation from the measured foot of this size costs 1 (rotations weighted as the
    /// settings' weights) \[m\]. Default 0.05 m.
    pub deviation_scale: f64,
    /// The smoothness term acts on samples within this many samples of a stance sample.
    /// Default 30 (50 ms at 600 Hz).
    pub margin: usize,
    /// Levenberg–Marquardt iterations. Default 40.
    pub max_iterations: usize,
}

impl Default for Refinement {
    fn default() -> Self {
        Refinement {
            force_scale: 1.0,
            moment_scale: 1.0,
            acceleration_scale: 30.0,
            deviation_scale: 0.05,
            margin: 30,
            max_iterations: 40,
        }
    }
}

impl Refinement {
    /// The name and value of the first invalid field, if any.
    pub fn invalid_value(&self) -> Option<(&'static str, f64)> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        [
            ("refinement.force_scale", self.force_scale),
            ("refinement.moment_scale", self.moment_scale),
            ("refinement.acceleration_scale", self.acceleration_scale),
            ("refinement.deviation_scale", self.deviation_scale),
        ]
        .into_iter()
        .find(|(_, v)| !pos(*v))
    }
}

/// What one foot's refinement did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefinementReport {
    /// `Φ` at the per-sample solution and at the refined one.
    pub objective_before: f64,
    pub objective_after: f64,
    /// Accepted Levenberg–Marquardt steps.
    pub iterations: usize,
}

/// `diag(I, J⁻¹)` for a `[δp; δθ]` column block, `J` a Jacobian of SO(3) (identity if singular).
fn chart(j: Matrix3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::identity();
    if let Some(inv) = j.try_inverse() {
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&inv);
    }
    m
}

/// `∂(X_a ⊖ X_b)/∂δ_a` and `∂(X_a ⊖ X_b)/∂δ_b` at `φ = log(R_a R_bᵀ)`.
fn difference_jacobians(a: &Se3, b: &Se3) -> (Matrix6<f64>, Matrix6<f64>) {
    let phi = pose_difference(a, b).fixed_rows::<3>(3).into_owned();
    (chart(left_jacobian(&phi)), -chart(left_jacobian(&-phi)))
}

/// One foot's problem: the per-sample data that do not change with the iterate.
pub(crate) struct FootProblem<'a> {
    pub contact: &'a ContactModel,
    pub foot: &'a RigidFoot,
    pub time: &'a [f64],
    pub measured: &'a [Se3],
    /// The wrench's reference point (measured COP in stance, the measured foot's projection in
    /// swing) and the target `[force; moment]` about it.
    pub about: Vec<Vector3<f64>>,
    pub target: Vec<Vector6<f64>>,
    pub first_twist: Motion,
    /// Samples whose smoothness row counts.
    pub smooth: Vec<bool>,
    pub settings: Refinement,
    /// `D` of the deviation rows.
    pub deviation_weights: Vector6<f64>,
}

impl<'a> FootProblem<'a> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        contact: &'a ContactModel,
        foot: &'a RigidFoot,
        m: &'a Measurement,
        f: usize,
        stance_threshold: f64,
        position_weight: f64,
        rotation_weight: f64,
        settings: Refinement,
    ) -> Self {
        let mf = &m.feet[f];
        let n = m.time.len();
        let (mut stance, mut about, mut target) = (vec![false; n], Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let (_, st, p) = measured_sample(contact, &mf.wrenches[k], &mf.poses[k], stance_threshold);
            stance[k] = st;
            about.push(p);
            target.push(if st { mf.wrenches[k].at_point(&p).to_vector() } else { Vector6::zeros() });
        }
        let mut smooth = vec![false; n];
        for k in (0..n).filter(|&k| stance[k]) {
            for s in smooth.iter_mut().take((k + settings.margin + 1).min(n)).skip(k.saturating_sub(settings.margin)) {
                *s = true;
            }
        }
        let r = (rotation_weight / position_weight).sqrt();
        let deviation_weights = Vector6::new(1.0, 1.0, 1.0, r, r, r) / settings.deviation_scale;
        FootProblem {
            contact,
            foot,
            time: &m.time,
            measured: &mf.poses,
            about,
            target,
            first_twist: twist_between(&mf.poses[1], &mf.poses[0], m.time[1] - m.time[0]),
            smooth,
            settings,
            deviation_weights,
        }
    }

    fn scale(&self) -> Vector6<f64> {
        let (f, m) = (1.0 / self.settings.force_scale, 1.0 / self.settings.moment_scale);
        Vector6::new(f, f, f, m, m, m)
    }

    fn twist(&self, x: &[Se3], k: usize) -> Motion {
        if k == 0 {
            self.first_twist
        } else {
            twist_between(&x[k], &x[k - 1], self.time[k] - self.time[k - 1])
        }
    }

    /// Rolls the contact state along `x` (reset at the first measured pose, as the solver does),
    /// recording the state each sample is evaluated with in `states` and filling `evals`, and
    /// returns `Φ`.
    pub fn roll(&self, x: &[Se3], evals: &mut [FootEvaluation], states: &mut [ContactState]) -> Result<f64> {
        let n = x.len();
        let mut state = states[0].clone();
        self.foot.reset_state(self.contact, &self.measured[0], &mut state)?;
        for k in 0..n {
            states[k].clone_from(&state);
            let v = self.twist(x, k);
            self.foot.evaluate_wrench(self.contact, &x[k], &v, &state, WrenchPoint::World(self.about[k]), &mut evals[k])?;
            if k + 1 < n {
                self.foot.advance_state(self.contact, &mut state, &evals[k], self.time[k + 1] - self.time[k])?;
            }
        }
        Ok(self.objective(x, evals))
    }

    /// The derivatives of every sample's wrench at `x` into `evals`, which a [`roll`](Self::roll)
    /// along `x` filled (the states it recorded are held fixed).
    pub fn derivatives(&self, x: &[Se3], evals: &mut [FootEvaluation], states: &[ContactState]) -> Result<()> {
        for k in 0..x.len() {
            let v = self.twist(x, k);
            self.foot.evaluate_derivatives(self.contact, &x[k], &v, &states[k], WrenchPoint::World(self.about[k]), &mut evals[k])?;
        }
        Ok(())
    }

    fn objective(&self, x: &[Se3], evals: &[FootEvaluation]) -> f64 {
        let s = self.scale();
        let mut phi = 0.0;
        for k in 0..x.len() {
            phi += 0.5 * (evals[k].wrench.to_vector() - self.target[k]).component_mul(&s).norm_squared();
            if let Some((r, _)) = self.smoothness(x, k, None) {
                phi += 0.5 * r.norm_squared();
            }
            phi += 0.5 * self.deviation(x, k).norm_squared();
        }
        phi
    }

    /// The scaled second difference at `k` and, given every sample's
    /// [`difference_jacobians`] with its predecessor (`jacs[k]` for `x[k] ⊖ x[k−1]`), its blocks
    /// for `k−1, k, k+1` (zero without them).
    #[allow(clippy::type_complexity)]
    fn smoothness(&self, x: &[Se3], k: usize, jacs: Option<&[(Matrix6<f64>, Matrix6<f64>)]>) -> Option<(Vector6<f64>, [Matrix6<f64>; 3])> {
        if k == 0 || k + 1 >= x.len() || !self.smooth[k] {
            return None;
        }
        let (t0, t1, t2) = (self.time[k - 1], self.time[k], self.time[k + 1]);
        let (h0, h1) = (t1 - t0, t2 - t1);
        let c = 2.0 / (h0 + h1) / self.settings.acceleration_scale;
        let l = Vector6::new(1.0, 1.0, 1.0, ROT_LENGTH, ROT_LENGTH, ROT_LENGTH) * c;
        let d1 = pose_difference(&x[k + 1], &x[k]) / h1;
        let d0 = pose_difference(&x[k], &x[k - 1]) / h0;
        let r = (d1 - d0).component_mul(&l);
        let mut blocks = [Matrix6::zeros(); 3];
        if let Some(jacs) = jacs {
            let ((a1, b1), (a0, b0)) = (jacs[k + 1], jacs[k]);
            let lm = Matrix6::from_diagonal(&l);
            blocks = [lm * (-b0 / h0), lm * (b1 / h1 - a0 / h0), lm * (a1 / h1)];
        }
        Some((r, blocks))
    }

    fn deviation(&self, x: &[Se3], k: usize) -> Vector6<f64> {
        pose_difference(&x[k], &self.measured[k]).component_mul(&self.deviation_weights)
    }

    /// The normal equations `H`, `g = Jᵀ r` of the residuals at `x` (evaluated with derivatives
    /// in `evals`); `jacs` (one entry per sample) is the workspace of the difference Jacobians.
    fn assemble(&self, x: &[Se3], evals: &[FootEvaluation], jacs: &mut [(Matrix6<f64>, Matrix6<f64>)], h: &mut BlockBand, g: &mut [f64]) {
        h.fill_zero();
        g.iter_mut().for_each(|v| *v = 0.0);
        let s = self.scale();
        let sm = Matrix6::from_diagonal(&s);
        let n = x.len();
        // Each sample's difference with its predecessor enters its wrench row and the
        // smoothness rows of it and of its predecessor: computed once.
        for k in 1..n {
            jacs[k] = difference_jacobians(&x[k], &x[k - 1]);
        }
        let jacs = &*jacs;
        for k in 0..n {
            let e = &evals[k];
            let r = (e.wrench.to_vector() - self.target[k]).component_mul(&s);
            if k == 0 {
                add_rows(h, g, &r, &[(0, sm * e.d_pose)]);
            } else {
                let dt = self.time[k] - self.time[k - 1];
                let (a, b) = jacs[k];
                add_rows(h, g, &r, &[(k - 1, sm * e.d_twist * b / dt), (k, sm * (e.d_pose + e.d_twist * a / dt))]);
            }
            if let Some((r, b)) = self.smoothness(x, k, Some(jacs)) {
                add_rows(h, g, &r, &[(k - 1, b[0]), (k, b[1]), (k + 1, b[2])]);
            }
            let (a, _) = difference_jacobians(&x[k], &self.measured[k]);
            add_rows(h, g, &self.deviation(x, k), &[(k, Matrix6::from_diagonal(&self.deviation_weights) * a)]);
        }
    }
}

/// Adds the rows `r + Σ J_b δ_b` to the normal equations (blocks in increasing sample order).
fn add_rows(h: &mut BlockBand, g: &mut [f64], r: &Vector6<f64>, blocks: &[(usize, Matrix6<f64>)]) {
    for (bi, ji) in blocks {
        let gi = ji.tr_mul(r);
        for a in 0..6 {
            g[6 * bi + a] += gi[a];
        }
        for (bj, jj) in blocks.iter().filter(|(bj, _)| bj <= bi) {
            h.add_block(*bi, *bj, &ji.tr_mul(jj));
        }
    }
}

/// Refines one foot's per-sample solution in place (see the module docs) and returns what it did.
pub(crate) fn refine_foot(p: &FootProblem, samples: &mut [FootSample], state: &ContactState) -> Result<RefinementReport> {
    let n = samples.len();
    let mut x: Vec<Se3> = samples.iter().map(|s| s.pose).collect();
    let mut evals = vec![FootEvaluation::new(p.foot); n];
    let mut trial_evals = evals.clone();
    let mut states = vec![state.clone(); n];
    let mut trial_states = states.clone();
    let mut trial = x.clone();
    let mut h = BlockBand::zeros(n);
    let mut g = vec![0.0; 6 * n];
    let mut phi = p.roll(&x, &mut evals, &mut states)?;
    let before = phi;
    let mut accepted = 0;
    let mut mu = 1e-6;
    let mut m = h.clone();
    let mut d = vec![0.0; 6 * n];
    let mut scale = vec![0.0; 6 * n];
    let mut jacs = vec![(Matrix6::zeros(), Matrix6::zeros()); n];
    'outer: for _ in 0..p.settings.max_iterations {
        p.derivatives(&x, &mut evals, &states)?;
        p.assemble(&x, &evals, &mut jacs, &mut h, &mut g);
        for (i, v) in scale.iter_mut().enumerate() {
            *v = h.diagonal(i).max(1e-12);
        }
        loop {
            m.copy_from(&h);
            for (i, v) in scale.iter().enumerate() {
                m.add_diagonal(i, mu * v + 1e-12);
            }
            if m.factor().is_err() {
                if mu > 1e12 {
                    break 'outer;
                }
                mu *= 10.0;
                continue;
            }
            d.iter_mut().zip(&g).for_each(|(di, gi)| *di = -gi);
            m.solve_factored(&mut d);
            // The decrease the quadratic model predicts, ½ (μ δᵀ D δ − gᵀ δ) since
            // (H + μ D) δ = −g: it only shrinks as μ grows, so once it is negligible no
            // step can do better and the refinement has converged.
            let predicted: f64 = 0.5 * d.iter().zip(&g).zip(&scale).map(|((di, gi), si)| mu * si * di * di - gi * di).sum::<f64>();
            if !(predicted > STOP_DECREASE * phi) {
                break 'outer;
            }
            for k in 0..n {
                trial[k] = pose_step(&x[k], &Vector6::from_column_slice(&d[6 * k..6 * k + 6]));
            }
            let phi_t = p.roll(&trial, &mut trial_evals, &mut trial_states)?;
            if phi_t.is_finite() && phi_t < phi {
                let rel = (phi - phi_t) / phi.max(1e-300);
                std::mem::swap(&mut x, &mut trial);
                std::mem::swap(&mut evals, &mut trial_evals);
                std::mem::swap(&mut states, &mut trial_states);
                phi = phi_t;
                // (A gain-ratio rule for μ, Marquardt's or Nielsen's, ends higher on subject01:
                // the rolled Φ is not smooth where the contact state changes regime.)
                mu = (mu / 3.0).max(1e-12);
                accepted += 1;
                if rel < STOP_DECREASE {
                    break 'outer;
                }
                break;
            }
            mu *= 4.0;
        }
    }
    finish(p, samples, &x, &mut evals, &mut states, before, accepted)
}

/// Writes the refined poses and what the contact model gives along them (rolled) into `samples`.
fn finish(
    p: &FootProblem,
    samples: &mut [FootSample],
    x: &[Se3],
    evals: &mut [FootEvaluation],
    states: &mut [ContactState],
    before: f64,
    iterations: usize,
) -> Result<RefinementReport> {
    let phi = p.roll(x, evals, states)?;
    if !phi.is_finite() {
        return Err(OptError::BadMeasurement("refinement: the objective is not finite".into()));
    }
    for (k, s) in samples.iter_mut().enumerate() {
        let e = &evals[k];
        let r = e.wrench.to_vector() - p.target[k];
        let dev = pose_difference(&x[k], &p.measured[k]);
        s.pose = x[k];
        s.twist = p.twist(x, k);
        s.position_deviation = dev.fixed_rows::<3>(0).norm();
        s.rotation_deviation = dev.fixed_rows::<3>(3).norm();
        s.force_residual = Vector3::new(r[0], r[1], r[2]);
        s.moment_residual = Vector3::new(r[3], r[4], r[5]);
        s.grf = e.grf;
        s.points.clone_from(&e.points);
    }
    Ok(RefinementReport { objective_before: before, objective_after: phi, iterations })
}
