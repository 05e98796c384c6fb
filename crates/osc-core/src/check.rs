//! Input validation at the public entry points: lengths, finiteness, unit quaternions.

use crate::error::{Error, Result};
use crate::joint::QUATERNION_NORM_TOLERANCE;
use crate::data::Data;
use crate::model::Model;

pub(crate) fn finite(what: &'static str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(Error::WrongLength { what, expected, got: x.len() });
    }
    // x·0 is 0 for finite x and NaN otherwise: a branch-free sum, then a search only on failure.
    if x.iter().fold(0.0, |s, v| s + v * 0.0) == 0.0 {
        return Ok(());
    }
    let index = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(Error::NonFinite { what, index, value: x[index] })
}

/// A configuration: length nq, finite, unit quaternions.
pub(crate) fn configuration(model: &Model, q: &[f64]) -> Result<()> {
    finite("q", q, model.nq())?;
    for &i in &model.free_flyers {
        let j = &model.joints[i];
        {
            let quat = &q[j.idx_q + 3..j.idx_q + 7];
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
                return Err(Error::NotUnitQuaternion { joint: model.joint_names()[i].clone(), norm });
            }
        }
    }
    Ok(())
}

pub(crate) fn velocity(model: &Model, what: &'static str, v: &[f64]) -> Result<()> {
    finite(what, v, model.nv())
}

/// `data` was made for a model of this shape (`Data::new(model)`).
pub(crate) fn data(model: &Model, data: &Data) -> Result<()> {
    let (nj, nv, nf) = (data.o_m_i.len(), data.o_s.len(), data.o_m_f.len());
    if nj != model.njoints() || nv != model.nv() || nf != model.nframes() || data.mass_factor.d.len() != model.nv() {
        return Err(Error::DataMismatch { model: model.name().to_string(), njoints: nj, nv });
    }
    Ok(())
}
