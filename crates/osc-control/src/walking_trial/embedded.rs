//! The built-in trial's files, compiled into the library so that the demo needs no files.

use super::trial_files::TRIAL_FILES;
use super::WalkingTrial;
use crate::error::ControlError;

macro_rules! trial_file {
    ($name:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/walking_trial/", $name))
    };
}

const TEXTS: [&str; 7] = [
    trial_file!("walk_ik.mot"),
    trial_file!("walk_grf.mot"),
    trial_file!("walk_grf.xml"),
    trial_file!("walk_truth.mot"),
    trial_file!("walk_truth_grf.mot"),
    trial_file!("walk_truth_forces.sto"),
    trial_file!("trial.json"),
];

/// The built-in walking trial (`data/walking_trial/`): the built-in model, the measured motion
/// and ground reactions, the truth, and the tracker's settings for it.
pub fn demo_trial() -> Result<WalkingTrial, ControlError> {
    debug_assert_eq!(TRIAL_FILES.len(), TEXTS.len());
    WalkingTrial::from_texts(&TEXTS, "data/walking_trial")
}
