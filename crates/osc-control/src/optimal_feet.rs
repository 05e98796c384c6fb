//! The optimal foot trajectories of a measurement and their smooth motions (pose, twist,
//! acceleration per sample): the solver of METHOD §5 followed by the SO(3)-aware smoothing
//! differentiation the controller's references need, each foot on its own thread with
//! `Settings::parallel`.

use crate::error::ControlError;
use osc_contact::{ContactModel, RigidFoot};
use osc_opt::{differentiate, map_in_parallel, FootMotion, FootTrajectorySolver, Measurement, Settings, Solution};

/// Solves `measurement` and differentiates each foot's optimal poses (cutoff
/// `settings.differentiation_cutoff`).
pub fn optimal_foot_motions(
    settings: &Settings,
    contact: &ContactModel,
    rigid_feet: Vec<RigidFoot>,
    measurement: &Measurement,
) -> Result<(Solution, Vec<Vec<FootMotion>>), ControlError> {
    let mut solver = FootTrajectorySolver::new(settings.clone(), contact, rigid_feet)?;
    let solution = solver.solve(measurement)?;
    let motions = map_in_parallel(settings.parallel, &solution.feet, |foot| {
        let poses: Vec<_> = foot.iter().map(|s| s.pose).collect();
        differentiate(&solution.time, &poses, settings.differentiation_cutoff)
    })?;
    Ok((solution, motions))
}
