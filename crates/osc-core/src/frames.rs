//! Frames: placements, velocities, Jacobians and bias accelerations (`J̇ v`).
//!
//! The `get_*` functions read what a kinematics stage left in `Data` (placements for placements
//! and Jacobians; velocities for velocities and bias) and compute nothing else, so a control step
//! runs the kinematics once. The functions without `get_` run the kinematics they need first.

use crate::check;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::kinematics::{update_placements, update_velocities};
use crate::model::{FrameId, Model, NO_DOF};
use crate::spatial::{Motion, Se3};
use nalgebra::DMatrix;

/// Axes in which a frame's velocity, Jacobian or acceleration is expressed. The reference point
/// is always the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ReferenceFrame {
    /// World axes (Pinocchio's LOCAL_WORLD_ALIGNED). The project's default.
    #[default]
    LocalWorldAligned,
    /// The frame's own axes (Pinocchio's LOCAL).
    Local,
}

/// World placement of `frame` at `q`.
pub fn frame_placement(model: &Model, data: &mut Data, q: &[f64], frame: FrameId) -> Result<Se3> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    get_frame_placement(model, data, frame)
}

/// World placement of `frame` from the placements in `data`.
pub fn get_frame_placement(model: &Model, data: &Data, frame: FrameId) -> Result<Se3> {
    check::data(model, data)?;
    let f = model.frame(frame)?;
    Ok(data.o_m_i[f.joint] * f.placement)
}

/// Fills `data.o_m_f` for every frame from the placements in `data`.
pub fn update_frame_placements(model: &Model, data: &mut Data) -> Result<()> {
    check::data(model, data)?;
    for (k, f) in model.frames.iter().enumerate() {
        data.o_m_f[k] = data.o_m_i[f.joint] * f.placement;
    }
    Ok(())
}

/// Velocity `J v` of `frame` from the velocities in `data`.
pub fn get_frame_velocity(model: &Model, data: &Data, frame: FrameId, reference: ReferenceFrame) -> Result<Motion> {
    check::data(model, data)?;
    let f = model.frame(frame)?;
    let o_m_f = data.o_m_i[f.joint] * f.placement;
    let v = data.o_v[f.joint].at_point(&o_m_f.trans);
    Ok(express(&o_m_f, v, reference))
}

/// Frame Jacobian `J` (6 × nv) of `frame` at `q`, written into `out`.
pub fn frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
    out: &mut DMatrix<f64>,
) -> Result<()> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    update_placements(model, data, q);
    get_frame_jacobian(model, data, frame, reference, out)
}

/// Frame Jacobian from the placements in `data`: the velocity of the frame origin and the angular
/// velocity, `[v; ω] = J v`. `out` must be 6 × nv; columns off the frame's path to the root are zero.
pub fn get_frame_jacobian(
    model: &Model,
    data: &Data,
    frame: FrameId,
    reference: ReferenceFrame,
    out: &mut DMatrix<f64>,
) -> Result<()> {
    check::data(model, data)?;
    if out.nrows() != 6 || out.ncols() != model.nv {
        return Err(Error::WrongLength { what: "Jacobian output (6 × nv, elements)", expected: 6 * model.nv, got: out.len() });
    }
    write_frame_jacobian(model, data, frame, reference, out, 0)
}

/// Writes the frame Jacobian into rows `row0..row0 + 6` of `out` (nv columns); for stacked tasks.
pub fn write_frame_jacobian(
    model: &Model,
    data: &Data,
    frame: FrameId,
    reference: ReferenceFrame,
    out: &mut DMatrix<f64>,
    row0: usize,
) -> Result<()> {
    let f = model.frame(frame)?;
    let o_m_f = data.o_m_i[f.joint] * f.placement;
    for c in 0..model.nv {
        for r in row0..row0 + 6 {
            out[(r, c)] = 0.0;
        }
    }
    let last = model.last_dof[f.joint];
    if last == NO_DOF {
        return Ok(());
    }
    for &d in std::iter::once(&last).chain(model.dof_ancestors(last)) {
        let col = express(&o_m_f, data.o_s[d].at_point(&o_m_f.trans), reference);
        for r in 0..3 {
            out[(row0 + r, d)] = col.lin[r];
            out[(row0 + 3 + r, d)] = col.ang[r];
        }
    }
    Ok(())
}

/// Bias acceleration `J̇ v` of `frame` at `(q, v)`: the classical acceleration of the frame origin
/// and the angular acceleration when `v̇ = 0`.
pub fn frame_bias_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: FrameId,
    reference: ReferenceFrame,
) -> Result<Motion> {
    check::data(model, data)?;
    check::configuration(model, q)?;
    check::velocity(model, "v", v)?;
    update_placements(model, data, q);
    update_velocities(model, data, v);
    get_frame_bias_acceleration(model, data, frame, reference)
}

/// `J̇ v` from the velocity stage in `data`: with the body's spatial velocity `(v_o, ω)` and
/// bias acceleration `(a_o, α)` about the world origin, the frame origin `p` has classical
/// acceleration `a_o + α × p + ω × (v_o + ω × p)`.
pub fn get_frame_bias_acceleration(model: &Model, data: &Data, frame: FrameId, reference: ReferenceFrame) -> Result<Motion> {
    check::data(model, data)?;
    let f = model.frame(frame)?;
    let o_m_f = data.o_m_i[f.joint] * f.placement;
    let classical = classical_acceleration(&data.o_v[f.joint], &data.o_a_bias[f.joint], &o_m_f);
    Ok(express(&o_m_f, classical, reference))
}

/// Classical acceleration `[p̈; ω̇]` of the origin of `o_m_f`, in world axes, for a body with
/// spatial velocity `v` and spatial acceleration `a` (world axes, about the world origin).
pub fn classical_acceleration(v: &Motion, a: &Motion, o_m_f: &Se3) -> Motion {
    let p = &o_m_f.trans;
    let v_p = v.at_point(p);
    let a_p = a.at_point(p);
    Motion::new(a_p.lin + v.ang.cross(&v_p.lin), a_p.ang)
}

#[inline]
fn express(o_m_f: &Se3, m: Motion, reference: ReferenceFrame) -> Motion {
    match reference {
        ReferenceFrame::LocalWorldAligned => m,
        ReferenceFrame::Local => {
            let rt = o_m_f.rot.transpose();
            Motion::new(rt * m.lin, rt * m.ang)
        }
    }
}
