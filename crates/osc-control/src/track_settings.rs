//! Everything `track` can be told, with documented defaults, through a validated builder.

use crate::error::ControlError;
use crate::settings::{ControllerSettings, JointTracking};
use crate::simulation::{ExpectedWrench, SimulationSettings};
use osc_contact::ContactLaw;
use osc_core::spatial::Vector3;

/// Settings of a tracking run. Defaults: the optimal-foot-trajectory settings of
/// [`osc_opt::Settings::default`] (Anderson law, 600 Hz, sole depth 0.055 m, no belt); stiff foot
/// tracking, `Kp = 3·10⁴ s⁻²` (`Kv = 2√Kp`, a 170 rad/s critically damped task loop: the
/// exponential contact law turns a millimetre of foot error into tens of percent of the load,
/// and on subject01 softer feet (`Kp ≤ 10⁴`) let a stance foot roll until the run diverges);
/// the paper's PD joint tracking (eq 10) with the controller's default joint gains; one
/// simulation step per sample, a 6 Hz low-pass of the measured
/// coordinates (OpenSim ID's), the ground height estimated from the measured COP, and 0.1 s of
/// simulation before the analysed range (when the data have it) so that the start-up transient
/// is over when the metrics begin. The controller's expected wrench is the measured one
/// ([`ExpectedWrench::Measured`], METHOD §3), the reference is the optimal feet smoothed at
/// `differentiation_cutoff` with no load weighting (`reference_load_weight = 0`) but free to
/// leave the optimal poses within 40 ms of the stance/swing switches (`reference_transition`), and the
/// distal joints (the MTPs) are tracked with `Kp = 10⁴` (`distal_joint_kp`).
#[derive(Clone, Debug)]
pub struct TrackSettings {
    pub optimisation: osc_opt::Settings,
    pub controller: ControllerSettings,
    /// The simulation's limits; its `dt` is replaced by `1 / (sample_rate · substeps)`.
    pub simulation: SimulationSettings,
    /// Simulation steps per sample of the foot trajectories (≥ 1).
    pub substeps: usize,
    /// Low-pass cutoff of the measured coordinates \[Hz\] (`None`: none).
    pub lowpass_hz: Option<f64>,
    /// Height of the walking surface along −g \[m\]; `None`: the median height of the measured
    /// COP while loaded.
    pub ground_height: Option<f64>,
    /// Level the soles to the measured kinematics: each foot's layout re-levelled so that it lies
    /// flat on the ground at the foot's foot-flat instant ([`crate::foot_flat`],
    /// [`osc_opt::opensim_contact_levelled`]), for the optimal feet and the simulation alike.
    /// Default off. Subject01 (IK holds subtalar_l at 15°, which rolls the default sole ≈12° in
    /// the left foot-flat): left GRF error 5.5 → 3.5 % BW, hip_rotation_l 4.0 → 2.6° RMS, but
    /// subtalar_l 5.8 → 6.5°, right sliding 9.6 → 11.5 mm and residual force peaks 1.1 → 1.9 kN
    /// (BENCHMARKS.md).
    pub level_soles: bool,
    /// Simulated time before the analysed range \[s\].
    pub settle_time: f64,
    /// A foot is in stance while its measured normal force exceeds this \[N\] (gait events).
    pub stance_threshold: f64,
    /// A contact point counts as loaded (for sliding and penetration) above this normal force \[N\].
    pub loaded_point_threshold: f64,
    /// The controller's `ŵ` (default: the measured wrench, METHOD §3).
    pub expected_wrench: ExpectedWrench,
    /// `W` in the data weights `w_k = 1 + W (F_n,k / m g)⁴` of the smoothing splines through the
    /// optimal foot poses (`F_n,k` the foot's measured normal force): 0 (default) smooths all
    /// samples alike at `differentiation_cutoff`, as [`osc_opt::differentiate()`]; large values
    /// keep the loaded samples on the solver's poses (whose contact wrench is the measured one)
    /// and smooth only the light ones. The solver's poses jitter from sample to sample (its
    /// deviation-rate box, stalled samples), so on subject01 `W = 10⁶` brings the reference's
    /// own GRF error from 13 / 5 % BW to 1.8 / 1.1 % BW but raises the residual peaks ~8-fold.
    pub reference_load_weight: f64,
    /// `(window, weight)`: the smoothing splines' data weights are multiplied by `weight` within
    /// `window` \[s\] of each stance/swing switch of the foot (default `(0.04, 0.01)`; `(0, 1)`:
    /// off). The optimal feet jump there in one sample (swing: the measured pose; stance: pressed
    /// into the belt and carried with it; subject01: 13 mm down at the right heel strike, 38 mm at
    /// the toe-offs); at uniform weights the spline spreads the jump into the stance, where the
    /// stiff contact turns it into GRF error, and into the accelerations (residual and hip
    /// torque spikes). Subject01, against uniform weights: reference GRF error 13.4 / 5.2 →
    /// 6.9 / 3.9 % BW, residual force peak 1.6 → 1.1 kN, hip-flexion torque correlation with ID
    /// 0.64 / 0.36 → 0.72 / 0.63.
    pub reference_transition: (f64, f64),
    /// Joint-tracking `Kp` of the distal dofs, which move a contact body but no foot frame
    /// (gait2392: the MTP joints), in the joint tracking's units (N·m/rad for the PD); `Kv = 2√Kp`.
    /// `None`: the controller's common gains. Coordinates named in the controller's
    /// `coordinate_gains` keep their own. Default `10⁴`: the toes carry the stiff contact and the
    /// optimal feet hold the MTP at the measured angle.
    pub distal_joint_kp: Option<f64>,
    /// Use the belt velocity read from the measured feet ([`osc_opt::estimate_belt_velocity`])
    /// instead of `optimisation.belt_velocity`. Default off. Off, a run whose belt velocity is
    /// zero while the measured feet ride at more than [`BELT_GUARD`] in stance stops with
    /// `BadInput` (a treadmill trial without its belt: METHOD §6 never assumes overground
    /// walking silently).
    pub estimate_belt: bool,
}

/// The accurate configuration's foot `Kp` \[s⁻²\] ([`TrackSettings::accurate_builder`]): stiffer
/// than the default `3·10⁴`, which with the model's expected wrench lets the stance feet drift
/// from the refined reference.
pub const ACCURATE_FOOT_KP: f64 = 3.0e5;
/// The accurate configuration's weak-direction stiffness \[N/m\]: it works in `3·10⁴–10⁵`; at
/// `3·10⁵` the refined left reference reaches 122 % BW on subject01.
pub const ACCURATE_WEAK_DIRECTION_STIFFNESS: f64 = 1.0e5;

/// Speed of the loaded feet \[m/s\] above which a run with no belt velocity is refused.
pub const BELT_GUARD: f64 = 0.3;

impl Default for TrackSettings {
    fn default() -> Self {
        TrackSettings {
            optimisation: osc_opt::Settings::default(),
            controller: ControllerSettings {
                foot_kp: 3.0e4,
                foot_kv: 2.0 * 3.0e4f64.sqrt(),
                joint_tracking: JointTracking::Pd,
                ..ControllerSettings::default()
            },
            simulation: SimulationSettings::default(),
            substeps: 1,
            lowpass_hz: Some(6.0),
            ground_height: None,
            level_soles: false,
            settle_time: 0.1,
            stance_threshold: 20.0,
            loaded_point_threshold: 10.0,
            expected_wrench: ExpectedWrench::Measured,
            reference_load_weight: 0.0,
            reference_transition: (0.04, 0.01),
            distal_joint_kp: Some(1.0e4),
            estimate_belt: false,
        }
    }
}

impl TrackSettings {
    pub fn builder() -> TrackSettingsBuilder {
        TrackSettingsBuilder { s: TrackSettings::default(), opt: osc_opt::Settings::builder() }
    }

    /// A builder that starts from the accurate configuration instead of the defaults (the
    /// belt, rates and everything else stay to be set as usual; a later `law` or `controller`
    /// replaces the preset's whole). Against the defaults: the optimal feet's weak directions
    /// held at the measured pose at `10⁵ N/m` ([`osc_opt::Settings::weak_direction_stiffness`]),
    /// the stance-wide refinement ([`osc_opt::Refinement::default`]) with the Anderson law's
    /// continuous set-point rule ([`osc_contact::SpringZeroUpdate::Elastic`], which the
    /// refinement needs), the contact model's expected wrench ([`ExpectedWrench::Model`]) and
    /// stiffer feet (`Kp = 3·10⁵`, `Kv = 2√Kp`). On subject01's right stride every joint angle
    /// stays within 1.9° RMS and 3.3° in stance (defaults 5.8°, 15.5°), GRF error 2.9 / 2.7 % BW
    /// (defaults 3.9 / 5.5), at about six times the defaults' cost (BENCHMARKS.md, "Weak
    /// directions held at the measured pose").
    pub fn accurate_builder() -> TrackSettingsBuilder {
        let law = osc_contact::AndersonLaw::default().with_spring_zero_update(osc_contact::SpringZeroUpdate::Elastic);
        let c = TrackSettings::default().controller;
        let kp = ACCURATE_FOOT_KP;
        TrackSettings::builder()
            .law(law)
            .weak_direction_stiffness(Some(ACCURATE_WEAK_DIRECTION_STIFFNESS))
            .refinement(Some(osc_opt::Refinement::default()))
            .expected_wrench(ExpectedWrench::Model)
            .controller(ControllerSettings { foot_kp: kp, foot_kv: 2.0 * kp.sqrt(), ..c })
    }

    /// The simulation step \[s\].
    pub fn dt(&self) -> f64 {
        1.0 / (self.optimisation.sample_rate * self.substeps as f64)
    }
}

/// Builder of [`TrackSettings`]; the optimisation settings are built (and validated) with it.
pub struct TrackSettingsBuilder {
    s: TrackSettings,
    opt: osc_opt::SettingsBuilder,
}

impl TrackSettingsBuilder {
    /// Treadmill belt velocity in ground axes \[m/s\] (subject01: (−1.13, 0, 0)).
    pub fn belt_velocity(mut self, v: Vector3<f64>) -> Self {
        self.opt = self.opt.belt_velocity(v);
        self
    }
    pub fn law(mut self, law: impl Into<ContactLaw>) -> Self {
        self.opt = self.opt.law(law.into());
        self
    }
    pub fn sample_rate(mut self, hz: f64) -> Self {
        self.opt = self.opt.sample_rate(hz);
        self
    }
    pub fn sole_depth(mut self, m: f64) -> Self {
        self.opt = self.opt.sole_depth(m);
        self
    }
    /// The sole's point pairs ([`osc_opt::Settings::sole_pairs`]).
    pub fn sole_pairs(mut self, pairs: [osc_contact::SolePair; 4]) -> Self {
        self.opt = self.opt.sole_pairs(pairs);
        self
    }
    /// Replaces the optimisation settings builder as a whole (the belt, law, rate, depth, sole
    /// pairs and stance threshold set above are then those of `opt`).
    pub fn optimisation(mut self, opt: osc_opt::SettingsBuilder) -> Self {
        self.opt = opt;
        self
    }
    pub fn controller(mut self, c: ControllerSettings) -> Self {
        self.s.controller = c;
        self
    }
    pub fn simulation(mut self, s: SimulationSettings) -> Self {
        self.s.simulation = s;
        self
    }
    pub fn substeps(mut self, n: usize) -> Self {
        self.s.substeps = n;
        self
    }
    pub fn lowpass_hz(mut self, hz: Option<f64>) -> Self {
        self.s.lowpass_hz = hz;
        self
    }
    pub fn ground_height(mut self, h: Option<f64>) -> Self {
        self.s.ground_height = h;
        self
    }
    pub fn level_soles(mut self, on: bool) -> Self {
        self.s.level_soles = on;
        self
    }
    pub fn settle_time(mut self, t: f64) -> Self {
        self.s.settle_time = t;
        self
    }
    /// The stance threshold of the gait events and of the optimal feet (as Python's
    /// `stance_threshold`) \[N\].
    pub fn stance_threshold(mut self, n: f64) -> Self {
        self.s.stance_threshold = n;
        self.opt = self.opt.stance_threshold(n);
        self
    }
    pub fn expected_wrench(mut self, e: ExpectedWrench) -> Self {
        self.s.expected_wrench = e;
        self
    }
    pub fn reference_load_weight(mut self, w: f64) -> Self {
        self.s.reference_load_weight = w;
        self
    }
    pub fn reference_transition(mut self, window: f64, weight: f64) -> Self {
        self.s.reference_transition = (window, weight);
        self
    }
    pub fn distal_joint_kp(mut self, kp: Option<f64>) -> Self {
        self.s.distal_joint_kp = kp;
        self
    }
    /// The optimal feet's stance-wide refinement ([`osc_opt::Settings::refinement`]).
    pub fn refinement(mut self, refinement: Option<osc_opt::Refinement>) -> Self {
        self.opt = self.opt.refinement(refinement);
        self
    }
    /// The optimal feet's weak directions held at the measured pose
    /// ([`osc_opt::Settings::weak_direction_stiffness`]).
    pub fn weak_direction_stiffness(mut self, stiffness: Option<f64>) -> Self {
        self.opt = self.opt.weak_direction_stiffness(stiffness);
        self
    }
    /// Use a second thread where the work splits ([`osc_opt::Settings::parallel`]: the filter's
    /// coordinates, the feet's optimal trajectories, the measured feet's kinematics, the inverse
    /// dynamics beside the simulation; the same results, default on).
    pub fn parallel(mut self, on: bool) -> Self {
        self.opt = self.opt.parallel(on);
        self
    }
    /// Read the belt velocity from the measured feet ([`TrackSettings::estimate_belt`]).
    pub fn estimate_belt_velocity(mut self, on: bool) -> Self {
        self.s.estimate_belt = on;
        self
    }

    pub fn build(mut self) -> Result<TrackSettings, ControlError> {
        self.s.optimisation = self.opt.build()?;
        let s = &self.s;
        if s.substeps == 0 {
            return Err(ControlError::InvalidSetting { name: "substeps", value: 0.0, reason: "must be ≥ 1" });
        }
        s.simulation.check()?;
        for (name, value) in [
            ("settle_time", s.settle_time),
            ("stance_threshold", s.stance_threshold),
            ("loaded_point_threshold", s.loaded_point_threshold),
            ("reference_load_weight", s.reference_load_weight),
            ("distal_joint_kp", s.distal_joint_kp.unwrap_or(0.0)),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidSetting { name, value, reason: "must be finite and ≥ 0" });
            }
        }
        let (window, weight) = s.reference_transition;
        if !(window.is_finite() && window >= 0.0) {
            return Err(ControlError::InvalidSetting { name: "reference transition window", value: window, reason: "must be finite and ≥ 0" });
        }
        if !(weight > 0.0 && weight <= 1.0) {
            return Err(ControlError::InvalidSetting { name: "reference transition weight", value: weight, reason: "must be in (0, 1]" });
        }
        if let Some(hz) = s.lowpass_hz {
            if !(hz.is_finite() && hz > 0.0) {
                return Err(ControlError::InvalidSetting { name: "lowpass_hz", value: hz, reason: "must be finite and > 0" });
            }
        }
        if let Some(h) = s.ground_height {
            if !h.is_finite() {
                return Err(ControlError::InvalidSetting { name: "ground_height", value: h, reason: "must be finite" });
            }
        }
        Ok(self.s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_new_settings_have_their_documented_defaults_and_are_validated() {
        let s = TrackSettings::builder().build().unwrap();
        assert_eq!(s.expected_wrench, ExpectedWrench::Measured);
        assert_eq!((s.reference_load_weight, s.distal_joint_kp, s.reference_transition), (0.0, Some(1.0e4), (0.04, 0.01)));
        for (w, e) in [(-0.1, 0.5), (f64::NAN, 0.5), (0.04, 0.0), (0.04, 1.5), (0.04, f64::NAN)] {
            assert!(TrackSettings::builder().reference_transition(w, e).build().is_err(), "{w} {e}");
        }
        assert!(TrackSettings::builder().reference_transition(0.0, 1.0).build().is_ok());
        let s = TrackSettings::builder().expected_wrench(ExpectedWrench::Model).reference_load_weight(1e6).distal_joint_kp(None).build().unwrap();
        assert_eq!((s.expected_wrench, s.reference_load_weight, s.distal_joint_kp), (ExpectedWrench::Model, 1e6, None));
        for (w, kp) in [(-1.0, None), (f64::NAN, None), (0.0, Some(-1.0)), (0.0, Some(f64::INFINITY))] {
            let r = TrackSettings::builder().reference_load_weight(w).distal_joint_kp(kp).build();
            assert!(matches!(r, Err(ControlError::InvalidSetting { .. })), "{w} {kp:?}");
        }
    }
}
