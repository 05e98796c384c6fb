//! Moving on the configuration manifold: `q ⊕ v` and `q1 ⊖ q0`.

use crate::check;
use crate::error::Result;
use crate::model::Model;

/// `out = q ⊕ v` (v a velocity over unit time; pass `v·dt` for a step). Quaternions stay unit.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) -> Result<()> {
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    if out.len() != model.nq() {
        return Err(crate::Error::WrongLength { what: "output q", expected: model.nq(), got: out.len() });
    }
    integrate_unchecked(model, q, v, out);
    Ok(())
}

pub(crate) fn integrate_unchecked(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) {
    for j in &model.joints[1..] {
        let (qs, vs) = (j.idx_q..j.idx_q + j.nq, j.idx_v..j.idx_v + j.nv);
        j.kind.integrate(&q[qs.clone()], &v[vs], &mut out[qs]);
    }
}

/// `out = q1 ⊖ q0`: the velocity (over unit time) that takes `q0` to `q1`.
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) -> Result<()> {
    check::configuration(model, q0)?;
    check::configuration(model, q1)?;
    if out.len() != model.nv() {
        return Err(crate::Error::WrongLength { what: "output v", expected: model.nv(), got: out.len() });
    }
    for j in &model.joints[1..] {
        let qs = j.idx_q..j.idx_q + j.nq;
        j.kind.difference(&q0[qs.clone()], &q1[qs], &mut out[j.idx_v..j.idx_v + j.nv]);
    }
    Ok(())
}
