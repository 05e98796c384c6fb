//! Inverse kinematics of the built-in model's legs: given the pelvis coordinates, the six leg
//! coordinates (hip flexion, adduction, rotation, knee, ankle, subtalar) that put each foot
//! frame at its target pose, by Newton steps on the foot's frame Jacobian (6 equations, 6
//! unknowns per leg; the MTP joint stays where it is).

use crate::error::ControlError;
use nalgebra::{DMatrix, Matrix6, Vector6};
use osc_core::frames::ReferenceFrame;
use osc_core::spatial::{log3, Se3};
use osc_core::{forward_kinematics, get_frame_jacobian, get_frame_placement, Data, FrameId, Model};

const LEG: [&str; 6] = ["hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle", "subtalar_angle"];

/// The legs' dofs and foot frames, resolved once.
pub struct LegIk {
    dofs: Vec<[usize; 6]>,
    frames: Vec<FrameId>,
    jacobian: DMatrix<f64>,
}

impl LegIk {
    /// For the legs of sides `sides` (e.g. `["r", "l"]`) and their foot frames `calcn_{side}`.
    pub fn new(model: &Model, sides: &[&str]) -> Result<Self, ControlError> {
        if model.nq() != model.nv() {
            return Err(ControlError::BadInput(format!(
                "leg inverse kinematics needs coordinates as configuration (nq = nv); the model has nq = {}, nv = {}",
                model.nq(),
                model.nv()
            )));
        }
        let mut dofs = Vec::new();
        let mut frames = Vec::new();
        for side in sides {
            let mut d = [0; 6];
            for (k, name) in LEG.iter().enumerate() {
                d[k] = model.dof_index(&format!("{name}_{side}"))?;
            }
            dofs.push(d);
            frames.push(model.frame_id(&format!("calcn_{side}"))?);
        }
        Ok(LegIk { dofs, frames, jacobian: DMatrix::zeros(6, model.nv()) })
    }

    /// Moves the leg coordinates of `q` (the rest is kept) so that the foot frames reach
    /// `targets` (one per side); returns the largest remaining error (metres or radians).
    pub fn solve(&mut self, model: &Model, data: &mut Data, q: &mut [f64], targets: &[Se3]) -> Result<f64, ControlError> {
        if targets.len() != self.frames.len() {
            return Err(ControlError::WrongCount { what: "foot targets", expected: self.frames.len(), got: targets.len() });
        }
        let mut worst = f64::INFINITY;
        for _ in 0..100 {
            forward_kinematics(model, data, q)?;
            worst = 0.0;
            for leg in 0..self.frames.len() {
                let x = get_frame_placement(model, data, self.frames[leg])?;
                let target = &targets[leg];
                let ep = target.trans - x.trans;
                let er = log3(&(target.rot * x.rot.transpose()));
                let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
                worst = f64::max(worst, e.amax());
                get_frame_jacobian(model, data, self.frames[leg], ReferenceFrame::LocalWorldAligned, &mut self.jacobian)?;
                let a = Matrix6::from_fn(|r, c| self.jacobian[(r, self.dofs[leg][c])]);
                let step = a.lu().solve(&e).ok_or_else(|| {
                    ControlError::BadInput(format!("leg inverse kinematics: the leg of foot {leg} is singular (straight knee?)"))
                })?;
                // Newton steps limited to 0.2 rad: far from the solution the linearisation
                // overshoots (a knee spun through full turns), near it the limit is inactive.
                let scale = (0.2 / step.amax()).min(1.0);
                for (c, &d) in self.dofs[leg].iter().enumerate() {
                    q[d] += scale * step[c];
                }
            }
            if worst < 1e-11 {
                break;
            }
        }
        Ok(worst)
    }
}
