//! The simulation's initial state: the measured configuration moved, in the kinetic-energy
//! metric, until the feet sit at their optimal poses, and the measured velocity corrected the
//! same way to the optimal foot velocities (`δq = J̄ e`, `J̄ = M⁻¹ Jᵀ Λ`: the smallest change of
//! kinetic-energy norm that achieves the foot correction `e`).

use crate::controller::FootTarget;
use crate::error::ControlError;
use osc_core::spatial::log3;
use osc_core::{compute_all_terms, get_frame_placement, integrate, Data, Model, TaskSpace};

/// `(q, v)` from the measured `(q_exp, v_exp)` with every foot of `task` at its target pose and
/// velocity; Gauss–Newton to a foot error below 1 µm / 1 µrad (at most 20 iterations).
pub fn initial_state(
    model: &Model,
    data: &mut Data,
    task: &mut TaskSpace,
    q_exp: &[f64],
    v_exp: &[f64],
    targets: &[FootTarget],
) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
    let (nv, m) = (model.nv(), task.dim());
    let mut q = q_exp.to_vec();
    let zero = vec![0.0; nv];
    let mut e = vec![0.0; m];
    let mut dq = vec![0.0; nv];
    let mut next = vec![0.0; model.nq()];
    let mut converged = false;
    // Dofs that move no foot frame (all-zero Jacobian columns: the MTPs) keep their measured
    // values: J̄ = M⁻¹ Jᵀ Λ would move them through the inertia coupling without changing the
    // feet, rotating the toes (and their contact points) away from the rigid feet the optimal
    // poses were solved for — 4.7 kN on subject01's loaded left foot at the first sample.
    let mut moves_a_foot = vec![true; nv];
    for _ in 0..20 {
        compute_all_terms(model, data, &q, &zero)?;
        task.update(model, data)?;
        for (k, flag) in moves_a_foot.iter_mut().enumerate() {
            *flag = (0..m).any(|r| task.jacobian[(r, k)] != 0.0);
        }
        let mut err = 0.0f64;
        for (t, target) in targets.iter().enumerate() {
            let x = get_frame_placement(model, data, task.frames()[t])?;
            let ep = target.pose.trans - x.trans;
            let er = log3(&(target.pose.rot * x.rot.transpose()));
            for r in 0..3 {
                e[6 * t + r] = ep[r];
                e[6 * t + 3 + r] = er[r];
            }
            err = err.max(ep.amax()).max(er.amax());
        }
        if err < 1e-6 {
            converged = true;
            break;
        }
        for k in 0..nv {
            dq[k] = if moves_a_foot[k] { (0..m).map(|b| task.jbar_t[(b, k)] * e[b]).sum() } else { 0.0 };
        }
        integrate(model, &q, &dq, &mut next)?;
        q.copy_from_slice(&next);
    }
    if !converged {
        return Err(ControlError::BadInput(
            "the initial configuration cannot put the feet at their optimal poses (20 Gauss–Newton iterations)".into(),
        ));
    }
    // v = v_exp + J̄ (V_target − J v_exp), at the corrected configuration.
    let mut v = v_exp.to_vec();
    for (t, target) in targets.iter().enumerate() {
        let vt = target.velocity.to_vector();
        for r in 0..6 {
            let row = 6 * t + r;
            let jv: f64 = (0..nv).map(|k| task.jacobian[(row, k)] * v_exp[k]).sum();
            e[row] = vt[r] - jv;
        }
    }
    for k in (0..nv).filter(|&k| moves_a_foot[k]) {
        v[k] += (0..m).map(|b| task.jbar_t[(b, k)] * e[b]).sum::<f64>();
    }
    Ok((q, v))
}
