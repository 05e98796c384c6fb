//! Gains of the controller, through a validated builder, with documented defaults.

use crate::error::ControlError;

/// How the joint-angle tracking torques are formed before their null-space projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum JointTracking {
    /// Paper eq 10: `τ_j = Kp (q_exp ⊖ q) + Kv (q̇_exp − q̇)`.
    #[default]
    Pd,
    /// Dynamically decoupled: `τ_j = M (q̈_exp + Kp e + Kv ė)`.
    Decoupled,
    /// Decoupled for the root (pelvis) dofs, PD for the others:
    /// `τ_j = M S_r (q̈_exp + Kp e + Kv ė)_r + (Kp e + Kv ė)_joints` (root gains in s⁻², s⁻¹).
    /// The paper's PD leaves the pelvis to a weak spring (400 N/m on 72 kg): the body then does
    /// not accelerate as measured and the residuals carry the difference, `m (a_com,sim −
    /// a_com,measured)`; feeding the measured pelvis accelerations through `M` lets the joints
    /// carry it instead (subject01: residual force RMS 298 / 174 / 188 → 250 / 183 / 158 N,
    /// moments 102 / 37 / 86 → 87 / 29 / 63 N·m, BENCHMARKS.md).
    DecoupledRoot,
}

/// One coordinate's own joint-tracking gains, in place of [`ControllerSettings::joint_kp`] and
/// [`ControllerSettings::joint_kv`] (same units: N·m/rad and N·m·s/rad, or N/m and N·s/m, for
/// the PD; s⁻² and s⁻¹ for the decoupled variant and the root dofs of `DecoupledRoot`).
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateGains {
    /// A dof name of the model (an OpenSim coordinate); resolved by [`crate::OscController::new`].
    pub coordinate: String,
    pub kp: f64,
    pub kv: f64,
}

/// Controller gains. Defaults: foot `Kp = 400 s⁻²` (a 20 rad/s, critically damped task-space
/// loop), `Kv = 2√Kp`; joints `Kp = 400 s⁻²`, `Kv = 2√Kp`, decoupled tracking off (paper's PD, whose
/// gains are then N·m/rad and N·m·s/rad); no task-space damping.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSettings {
    pub foot_kp: f64,
    pub foot_kv: f64,
    pub joint_kp: f64,
    pub joint_kv: f64,
    pub joint_tracking: JointTracking,
    /// Added to the diagonal of `J M⁻¹ Jᵀ` before inversion (0: exact); see `TaskSpace::damping`.
    pub task_damping: f64,
    /// Per-coordinate joint gains overriding `joint_kp`/`joint_kv` (default: none; a coordinate
    /// named twice takes its last entry).
    pub coordinate_gains: Vec<CoordinateGains>,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        let kp: f64 = 400.0;
        Self { foot_kp: kp, foot_kv: 2.0 * kp.sqrt(), joint_kp: kp, joint_kv: 2.0 * kp.sqrt(), joint_tracking: JointTracking::Pd, task_damping: 0.0, coordinate_gains: Vec::new() }
    }
}

impl ControllerSettings {
    pub fn builder() -> ControllerSettingsBuilder {
        ControllerSettingsBuilder { s: Self::default(), foot_kv_set: false, joint_kv_set: false }
    }
}

/// Builder of [`ControllerSettings`]; a damping gain left unset follows `2√Kp`.
pub struct ControllerSettingsBuilder {
    s: ControllerSettings,
    foot_kv_set: bool,
    joint_kv_set: bool,
}

impl ControllerSettingsBuilder {
    pub fn foot_gains(mut self, kp: f64, kv: Option<f64>) -> Self {
        self.s.foot_kp = kp;
        if let Some(kv) = kv {
            self.s.foot_kv = kv;
            self.foot_kv_set = true;
        }
        self
    }

    pub fn joint_gains(mut self, kp: f64, kv: Option<f64>) -> Self {
        self.s.joint_kp = kp;
        if let Some(kv) = kv {
            self.s.joint_kv = kv;
            self.joint_kv_set = true;
        }
        self
    }

    /// Joint gains of one coordinate (`kv` unset: `2√kp`), overriding the common ones.
    pub fn coordinate_gains(mut self, coordinate: &str, kp: f64, kv: Option<f64>) -> Self {
        let kv = kv.unwrap_or_else(|| 2.0 * kp.max(0.0).sqrt());
        self.s.coordinate_gains.push(CoordinateGains { coordinate: coordinate.to_string(), kp, kv });
        self
    }

    pub fn joint_tracking(mut self, t: JointTracking) -> Self {
        self.s.joint_tracking = t;
        self
    }

    pub fn task_damping(mut self, d: f64) -> Self {
        self.s.task_damping = d;
        self
    }

    pub fn build(mut self) -> Result<ControllerSettings, ControlError> {
        let check = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(ControlError::InvalidSetting { name, value, reason: "must be finite and ≥ 0" })
            }
        };
        check("foot_kp", self.s.foot_kp)?;
        check("joint_kp", self.s.joint_kp)?;
        check("task_damping", self.s.task_damping)?;
        if !self.foot_kv_set {
            self.s.foot_kv = 2.0 * self.s.foot_kp.sqrt();
        }
        if !self.joint_kv_set {
            self.s.joint_kv = 2.0 * self.s.joint_kp.sqrt();
        }
        check("foot_kv", self.s.foot_kv)?;
        check("joint_kv", self.s.joint_kv)?;
        for g in &self.s.coordinate_gains {
            check("coordinate kp", g.kp)?;
            check("coordinate kv", g.kv)?;
        }
        Ok(self.s)
    }
}
