//! Forward kinematics: placements, velocities and accelerations of every body, in world axes.
//!
//! The stage functions `update_*` trust their inputs (the checked entry points validate them) and
//! each needs the previous stage done on the same `Data`.

use crate::check;
use crate::data::Data;
use crate::error::Result;
use crate::model::Model;
use crate::joint::{axis_rotation, JointPath};
use crate::spatial::{Inertia, Motion, Se3, Vector3};

/// Placements `o_m_i`, world motion subspaces `o_s` and world inertias `o_inertia` at `q`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    Ok(())
}

/// As [`forward_kinematics`], plus velocities `o_v` and the velocity-product accelerations `o_a_bias`.
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    Ok(())
}

/// As [`forward_kinematics_velocity`], plus the accelerations `o_a` for joint accelerations `a`.
pub fn forward_kinematics_acceleration(model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) -> Result<()> {
    check::velocity(model, "a", a)?;
    forward_kinematics_velocity(model, data, q, v)?;
    update_accelerations(model, data, a);
    Ok(())
}

/// Stage 1 (unchecked): `oMi = oMλ · placement · X_J(q)`, `oS = oMi · S`, `oI = oMi · I`.
/// The common joint kinds take fast paths that never form `X_J` or multiply by zeros.
pub(crate) fn update_placements(model: &Model, data: &mut Data, q: &[f64]) {
    for i in 1..model.njoints() {
        let j = &model.joints[i];
        let parent = &data.o_m_i[model.parents[i]];
        let pl = &model.placements[i];
        // The joint frame in the world.
        let (mut rot, mut trans) = if model.placement_rot_identity[i] {
            (parent.rot, parent.rot * pl.trans + parent.trans)
        } else {
            (parent.rot * pl.rot, parent.rot * pl.trans + parent.trans)
        };
        let iv = j.idx_v;
        match model.paths[i] {
            JointPath::RevoluteAligned(ax) => {
                let (s, c) = q[j.idx_q].sin_cos();
                let (a, b) = match ax {
                    0 => (1, 2),
                    1 => (2, 0),
                    _ => (0, 1),
                };
                let (ca, cb) = (rot.column(a).into_owned(), rot.column(b).into_owned());
                rot.set_column(a, &(ca * c + cb * s));
                rot.set_column(b, &(cb * c - ca * s));
                let w = rot.column(ax).into_owned();
                data.o_s[iv] = Motion::new(trans.cross(&w), w);
            }
            JointPath::Revolute(axis) => {
                let w = rot * axis;
                rot *= axis_rotation(&axis, q[j.idx_q]);
                data.o_s[iv] = Motion::new(trans.cross(&w), w);
            }
            JointPath::CoupledRevolute(axis) => {
                // As the general path: the rotation first, the axis then seen through it.
                rot *= axis_rotation(&axis, q[j.idx_q]);
                let w = rot * axis;
                data.o_s[iv] = Motion::new(trans.cross(&w), w);
            }
            JointPath::Prismatic(axis) => {
                let d = rot * axis;
                trans += d * q[j.idx_q];
                data.o_s[iv] = Motion::new(d, Vector3::zeros());
            }
            JointPath::FreeFlyer => {
                let x_j = j.kind.transform(&q[j.idx_q..j.idx_q + 7]);
                trans += rot * x_j.trans;
                rot *= x_j.rot;
                for k in 0..3 {
                    let c = rot.column(k).into_owned();
                    data.o_s[iv + k] = Motion::new(c, Vector3::zeros());
                    data.o_s[iv + 3 + k] = Motion::new(trans.cross(&c), c);
                }
            }
            JointPath::Fixed => {}
            JointPath::General => {
                let qi = &q[j.idx_q..j.idx_q + j.nq];
                let dofs = iv..iv + j.nv;
                let x_j = j.kind.transform_and_subspace(qi, &mut data.s_local[dofs.clone()], &mut data.coupled_terms[i]);
                trans += rot * x_j.trans;
                rot *= x_j.rot;
                let o_m_i = Se3::new(rot, trans);
                for k in dofs {
                    data.o_s[k] = o_m_i.act_motion(&data.s_local[k]);
                }
            }
        }
        let o_m_i = Se3::new(rot, trans);
        let y = &model.inertias[i];
        data.o_inertia[i] =
            if y.mass > 0.0 { Inertia::placed(y.mass, &model.body_com[i], &model.body_i_com[i], &o_m_i) } else { Inertia::zero() };
        data.o_m_i[i] = o_m_i;
    }
}

/// Stage 2 (unchecked): `v_i = v_λ + S q̇`, and the acceleration at `v̇ = 0`,
/// `a_i = a_λ + v_i × (S q̇) + oMi · (Ṡ q̇)` (world-frame derivative of `S` fixed in body i).
/// Runs after [`update_placements`] at the configuration (it reads the coupled joints' terms).
pub(crate) fn update_velocities(model: &Model, data: &mut Data, v: &[f64]) {
    for i in 1..model.njoints() {
        let j = &model.joints[i];
        let p = model.parents[i];
        let mut v_j = Motion::zero();
        for k in j.idx_v..j.idx_v + j.nv {
            v_j += data.o_s[k] * v[k];
        }
        let o_v = data.o_v[p] + v_j;
        let mut a_bias = data.o_a_bias[p] + o_v.cross(&v_j);
        if model.has_variable_subspace && model.paths[i] == JointPath::General {
            // The terms of the placements' pass at the same q.
            let c = j.kind.subspace_rate_of(&data.coupled_terms[i], &v[j.idx_v..j.idx_v + j.nv]);
            data.c_local[i] = c;
            a_bias += data.o_m_i[i].act_motion(&c);
        }
        data.o_v[i] = o_v;
        data.o_a_bias[i] = a_bias;
    }
}

/// Stage 3 (unchecked): `a_i = a_λ + (bias of joint i) + S q̈`.
pub(crate) fn update_accelerations(model: &Model, data: &mut Data, a: &[f64]) {
    for i in 1..model.njoints() {
        let j = &model.joints[i];
        let p = model.parents[i];
        let mut acc = data.o_a[p] + (data.o_a_bias[i] - data.o_a_bias[p]);
        for k in j.idx_v..j.idx_v + j.nv {
            acc += data.o_s[k] * a[k];
        }
        data.o_a[i] = acc;
    }
}
