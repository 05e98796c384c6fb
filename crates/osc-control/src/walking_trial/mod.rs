//! The built-in walking trial: a treadmill stride of the built-in model
//! ([`osc_io::human_lower_body()`]) made by the project, so that the tracker can be shown working
//! with no data and against a known truth.
//!
//! How it is made ([`generate_walking_trial`]):
//! 1. a walking pattern ([`GaitPattern`]): pelvis coordinates, and foot poses that roll over heel
//!    and toes while their pivot moves with the belt (rigid feet, MTP at 0);
//! 2. leg inverse kinematics gives the designed coordinates of one periodic stride;
//! 3. inverse dynamics gives the ground wrench the motion needs, shared between the feet on the
//!    ground (`ground_reactions`); the optimal-foot-trajectory solver moves the feet (by
//!    millimetres) to where the contact model produces it, the legs follow, and the contact
//!    model evaluated along that motion gives the true ground reactions; inverse dynamics under
//!    them the true generalized forces, the pelvis ones being the truth's residuals
//!    (`contact_truth`). By construction `M q̈ + h = τ + Σ Jᵀ w(q, q̇)`;
//! 4. the "measured" copies: the true coordinates with constant offsets (skin-marker bias, a few
//!    degrees, listed in [`WalkingTrialSettings::biases`]) and white noise, the true ground
//!    reactions with white noise, as OpenSim files (IK .mot in degrees, GRF .mot, ExternalLoads).
//!
//! The files live in `data/walking_trial/` (remade by `cargo run --release --example
//! make_walking_trial`); [`demo_trial`] reads the copies compiled into the library.

mod contact_truth;
mod design;
mod embedded;
mod gait_pattern;
mod leg_ik;
mod noise;
mod ground_reactions;
mod trial_files;
mod truth_comparison;

pub use design::DesignedStride;
pub use embedded::demo_trial;
pub use gait_pattern::{FootGeometry, GaitPattern};
pub use ground_reactions::TrialSample;
pub use trial_files::TRIAL_FILES;
pub use truth_comparison::{compare_with_truth, TruthComparison};

use crate::error::ControlError;
use crate::track_settings::TrackSettings;
use osc_contact::Ground;
use osc_core::spatial::Vector3;
use osc_io::external_loads::ExternalLoads;
use osc_io::inverse_dynamics::AppliedLoads;
use osc_io::osim::OsimModel;
use osc_io::table::Table;

/// What the trial is made from. Every field has the default of [`Default`].
#[derive(Clone, Debug, PartialEq)]
pub struct WalkingTrialSettings {
    /// Subject height \[m\] and body mass \[kg\] of the built-in model.
    pub height: f64,
    pub mass: f64,
    pub pattern: GaitPattern,
    /// Recorded strides.
    pub strides: usize,
    /// Sample rates of the motion (IK) and of the ground reactions \[Hz\].
    pub motion_rate: f64,
    pub grf_rate: f64,
    /// Constant offsets added to the measured coordinates: (coordinate, degrees or metres).
    pub biases: Vec<(String, f64)>,
    /// Standard deviations of the white noise on the measured coordinates (degrees; metres
    /// for the pelvis translations), forces \[N\], centres of pressure \[m\] and free moments \[N·m\].
    pub angle_noise_deg: f64,
    pub translation_noise: f64,
    pub force_noise: f64,
    pub cop_noise: f64,
    pub moment_noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for WalkingTrialSettings {
    /// A 1.75 m, 75 kg subject on a 1.1 m/s belt; two strides;
    /// 120 Hz motion and 600 Hz ground reactions (the solver's rate); marker-like offsets of 2–3° on hips, knees and
    /// ankles and 0.3° noise; 5 N, 2 mm and 0.5 N·m noise on the force plates.
    fn default() -> Self {
        let b = |name: &str, value: f64| (name.to_string(), value);
        WalkingTrialSettings {
            height: 1.75,
            mass: 75.0,
            pattern: GaitPattern::default(),
            strides: 2,
            motion_rate: 120.0,
            grf_rate: 600.0,
            biases: vec![
                b("hip_flexion_r", 2.0),
                b("knee_angle_r", 3.0),
                b("ankle_angle_r", -2.0),
                b("hip_adduction_l", 2.0),
                b("knee_angle_l", -2.0),
                b("ankle_angle_l", 2.0),
            ],
            angle_noise_deg: 0.3,
            translation_noise: 0.001,
            force_noise: 5.0,
            cop_noise: 0.002,
            moment_noise: 0.5,
            seed: 2392,
        }
    }
}

/// A walking trial of the built-in model with its truth.
#[derive(Clone, Debug)]
pub struct WalkingTrial {
    pub settings: WalkingTrialSettings,
    /// The built-in model of `settings.height` and `settings.mass`.
    pub model: OsimModel,
    /// "Measured" coordinates (IK .mot, degrees): truth + offsets + noise.
    pub motion: Table,
    /// "Measured" ground reactions (GRF .mot, OpenSim column names) and the loads naming them.
    pub loads: AppliedLoads,
    /// True coordinates (degrees), true ground reactions and true generalized forces (pelvis
    /// residuals and joint torques) at the motion's rate.
    pub truth: Table,
    pub truth_grf: Table,
    pub truth_forces: Table,
    /// The tracker's settings for this trial (belt, ground, sole of the built-in model).
    pub track_settings: TrackSettings,
    /// The analysed stride \[s\]: the last recorded one.
    pub time_range: (f64, f64),
}

/// The belt and ground of the trial: a level treadmill at y = 0, the belt along −x.
fn ground(pattern: &GaitPattern) -> Result<Ground, ControlError> {
    Ok(Ground::new(Vector3::zeros(), Vector3::y(), Vector3::new(-pattern.belt_speed, 0.0, 0.0))?)
}

/// The tracker's settings for a trial made with `settings`.
pub fn trial_track_settings(settings: &WalkingTrialSettings) -> Result<TrackSettings, ControlError> {
    let body = osc_io::HumanLowerBody::new(settings.height, settings.mass)?;
    TrackSettings::builder()
        .belt_velocity(Vector3::new(-settings.pattern.belt_speed, 0.0, 0.0))
        .sole_depth(body.sole_depth())
        .ground_height(Some(0.0))
        .build()
}

/// Makes the trial (a tenth of a second in a release build).
pub fn generate_walking_trial(settings: &WalkingTrialSettings) -> Result<WalkingTrial, ControlError> {
    let s = settings;
    for (name, value) in [("motion_rate", s.motion_rate), ("grf_rate", s.grf_rate)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ControlError::InvalidSetting { name, value, reason: "must be finite and > 0" });
        }
    }
    if s.strides == 0 {
        return Err(ControlError::InvalidSetting { name: "strides", value: 0.0, reason: "must be ≥ 1" });
    }
    let truth = truth_samples(s)?;
    trial_files::assemble(s, truth.model, &truth.samples, truth.track_settings)
}

/// The truth of a trial before it is written: the model, its contact model, the designed stride
/// and the samples (full precision, at the GRF rate).
pub struct TrialTruth {
    pub model: OsimModel,
    pub contact: osc_contact::ContactModel,
    pub design: DesignedStride,
    pub samples: Vec<TrialSample>,
    pub track_settings: TrackSettings,
}

/// The truth of the trial `settings` describe (steps 1–3 of the module's recipe).
pub fn truth_samples(settings: &WalkingTrialSettings) -> Result<TrialTruth, ControlError> {
    let s = settings;
    let body = osc_io::HumanLowerBody::new(s.height, s.mass)?;
    let osim = body.build()?;
    let model = &osim.model;
    let track_settings = trial_track_settings(s)?;
    let opt = &track_settings.optimisation;
    let (contact, rigid_feet) = osc_opt::opensim_contact(model, opt, ground(&s.pattern)?)?;
    let feet = design::foot_geometry(model, &contact, 0.0, body.sole_depth())?;
    let design = design::design_stride(model, &s.pattern, feet, body.hip_height(), DESIGN_RATE)?;
    if (opt.sample_rate - s.grf_rate).abs() > 1e-9 {
        return Err(ControlError::BadInput(format!(
            "the GRF rate ({} Hz) must be the foot-trajectory solver's sample rate ({} Hz)",
            s.grf_rate, opt.sample_rate
        )));
    }
    // The truth's feet by the solver's reference path, Clarabel for every QP (the same QPs as
    // the dense default; the feet it settles on differ where samples stall, and the demo tracks
    // the trial made this way).
    let mut truth_opt = opt.clone();
    truth_opt.qp_solver = osc_opt::QpSolver::Clarabel;
    let samples = contact_truth::contact_consistent_truth(model, &contact, rigid_feet, &s.pattern, &design, &truth_opt, s.strides)?;
    Ok(TrialTruth { model: osim, contact, design, samples, track_settings })
}

/// Sample rate of the designed stride's inverse kinematics \[Hz\].
const DESIGN_RATE: f64 = 1000.0;

impl WalkingTrial {
    /// The measured motion's ExternalLoads (as in its XML file).
    pub fn external_loads(&self) -> &ExternalLoads {
        &self.loads.loads
    }
}

