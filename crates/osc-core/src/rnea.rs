//! Recursive Newton–Euler inverse dynamics, in world axes: `τ = M a + b + g − Σ Jᵀ f_ext`.

use crate::check;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::kinematics::{update_accelerations, update_placements, update_velocities};
use crate::model::Model;
use crate::spatial::{Force, Motion};
use nalgebra::DVector;

/// External wrenches, one per joint's body (index 0, the world, is ignored), each in **world axes
/// about the world origin**. Convert a wrench `[f; τ_p]` given about a point `p` with
/// [`Force::about_origin_from_point`].
pub type ExternalWrenches<'a> = &'a [Force];

/// Inverse dynamics `τ = rnea(q, v, a, f_ext)`; fills `data.tau`.
pub fn rnea<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    fext: Option<ExternalWrenches>,
) -> Result<&'d DVector<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    check::velocity(model, "a", a)?;
    check_external(model, fext)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    update_accelerations(model, data, a);
    body_forces(model, data, Accel::Full, fext);
    backward(model, data, |d| &mut d.tau);
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, v) = b + g` = rnea(q, v, 0); fills `data.nle`.
pub fn nonlinear_effects<'d>(model: &Model, data: &'d mut Data, q: &[f64], v: &[f64]) -> Result<&'d DVector<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    update_nonlinear_effects(model, data, None);
    Ok(&data.nle)
}

/// Gravity torques `g(q)` = rnea(q, 0, 0); fills `data.gravity_torque`.
pub fn gravity_torques<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d DVector<f64>> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    body_forces(model, data, Accel::None, None);
    backward(model, data, |d| &mut d.gravity_torque);
    Ok(&data.gravity_torque)
}

/// Unchecked stage: `data.nle` from the velocity stage (`o_v`, `o_a_bias`), optionally minus
/// the generalized external forces.
pub(crate) fn update_nonlinear_effects(model: &Model, data: &mut Data, fext: Option<ExternalWrenches>) {
    body_forces(model, data, Accel::Bias, fext);
    backward(model, data, |d| &mut d.nle);
}

pub(crate) fn check_external(model: &Model, fext: Option<ExternalWrenches>) -> Result<()> {
    if let Some(f) = fext {
        if f.len() != model.njoints() {
            return Err(Error::WrongLength { what: "external wrenches (one per joint)", expected: model.njoints(), got: f.len() });
        }
        for (i, w) in f.iter().enumerate() {
            if let Some(k) = w.lin.iter().chain(w.ang.iter()).position(|x| !x.is_finite()) {
                return Err(Error::NonFinite { what: "external wrench", index: 6 * i + k, value: w.to_vector()[k] });
            }
        }
    }
    Ok(())
}

#[derive(Clone, Copy)]
enum Accel {
    /// `o_a`: accelerations of the last `update_accelerations`.
    Full,
    /// `o_a_bias`: accelerations at `v̇ = 0`.
    Bias,
    /// Static: no velocity, no acceleration (gravity only).
    None,
}

/// `f_i = I_i (a_i − g) + v_i ×* (I_i v_i) − f_ext,i` for every body.
fn body_forces(model: &Model, data: &mut Data, accel: Accel, fext: Option<ExternalWrenches>) {
    let g = Motion::new(model.gravity, nalgebra::Vector3::zeros());
    for i in 1..model.njoints() {
        let y = &data.o_inertia[i];
        let mut f = match accel {
            Accel::Full => {
                let v = &data.o_v[i];
                y.mul_motion(&(data.o_a[i] - g)) + v.cross_force(&y.mul_motion(v))
            }
            Accel::Bias => {
                let v = &data.o_v[i];
                y.mul_motion(&(data.o_a_bias[i] - g)) + v.cross_force(&y.mul_motion(v))
            }
            Accel::None => y.mul_motion(&(-g)),
        };
        if let Some(fe) = fext {
            f -= fe[i];
        }
        data.o_f[i] = f;
    }
}

/// Backward sweep: `τ_k = S_kᵀ f_i`, then `f_λ += f_i`.
fn backward(model: &Model, data: &mut Data, out: fn(&mut Data) -> &mut DVector<f64>) {
    for i in (1..model.njoints()).rev() {
        let j = &model.joints[i];
        let f = data.o_f[i];
        for k in j.idx_v..j.idx_v + j.nv {
            let t = data.o_s[k].dot(&f);
            out(data)[k] = t;
        }
        let p = model.parents[i];
        if p > 0 {
            data.o_f[p] += f;
        }
    }
}
