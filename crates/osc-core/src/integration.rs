//! Time integration of the unconstrained dynamics `v̇ = FD(q, v, τ)` on the configuration manifold.

use crate::check;
use crate::configuration::integrate_unchecked;
use crate::data::Data;
use crate::error::Result;
use crate::forward_dynamics::forward_dynamics;
use crate::model::Model;
use nalgebra::DVector;

/// Classical 4th-order Runge–Kutta in its Munthe-Kaas form (RKMK4): stages are taken in the
/// tangent space at the step's start, `q_s = q ⊕ θ_s`, with the free flyer's stage velocities
/// mapped by `dexp⁻¹(θ_s)`, so the method keeps order 4 on SE(3). All buffers are allocated by
/// `new`; `step` allocates nothing.
#[derive(Clone, Debug)]
pub struct Rk4 {
    kq: [DVector<f64>; 4],
    ka: [DVector<f64>; 4],
    theta: DVector<f64>,
    q_stage: DVector<f64>,
    v_stage: DVector<f64>,
}

impl Rk4 {
    pub fn new(model: &Model) -> Self {
        let z = DVector::zeros(model.nv());
        Self {
            kq: [z.clone(), z.clone(), z.clone(), z.clone()],
            ka: [z.clone(), z.clone(), z.clone(), z.clone()],
            theta: z.clone(),
            q_stage: DVector::zeros(model.nq()),
            v_stage: z,
        }
    }

    /// Advances `(q, v)` by `dt` under constant joint torques `tau`.
    pub fn step(&mut self, model: &Model, data: &mut Data, q: &mut [f64], v: &mut [f64], tau: &[f64], dt: f64) -> Result<()> {
        check::configuration(model, q)?;
        check::velocity(model, "v", v)?;
        check::velocity(model, "tau", tau)?;
        const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
        for s in 0..4 {
            // θ_s = dt c_s K_{s−1}; stage state q ⊕ θ_s, v + dt c_s a_{s−1}.
            let c = C[s] * dt;
            for k in 0..model.nv() {
                self.theta[k] = if s == 0 { 0.0 } else { c * self.kq[s - 1][k] };
                self.v_stage[k] = if s == 0 { v[k] } else { v[k] + c * self.ka[s - 1][k] };
            }
            integrate_unchecked(model, q, self.theta.as_slice(), self.q_stage.as_mut_slice());
            let a = forward_dynamics(model, data, self.q_stage.as_slice(), self.v_stage.as_slice(), tau, None)?;
            self.ka[s].copy_from(a);
            for j in &model.joints()[1..] {
                let r = j.idx_v..j.idx_v + j.nv;
                j.kind.dexp_inv(&self.theta.as_slice()[r.clone()], &self.v_stage.as_slice()[r.clone()], &mut self.kq[s].as_mut_slice()[r]);
            }
        }
        for k in 0..model.nv() {
            self.theta[k] = dt / 6.0 * (self.kq[0][k] + 2.0 * self.kq[1][k] + 2.0 * self.kq[2][k] + self.kq[3][k]);
            v[k] += dt / 6.0 * (self.ka[0][k] + 2.0 * self.ka[1][k] + 2.0 * self.ka[2][k] + self.ka[3][k]);
        }
        self.q_stage.as_mut_slice().copy_from_slice(q);
        integrate_unchecked(model, self.q_stage.as_slice(), self.theta.as_slice(), q);
        Ok(())
    }
}
