//! Settings of the optimisation, through a validated builder ([`SettingsBuilder::build`]).

use crate::error::{OptError, Result};
use crate::refine::Refinement;
use osc_contact::{AndersonLaw, ContactLaw, PointKinematics, PointState, SoleLayout, SolePair};
use osc_core::spatial::Vector3;

/// What the solver does, fixed once built (see the field docs for units and defaults).
#[derive(Clone, Debug)]
pub struct Settings {
    /// Weight of the position deviation from the measured foot \[1/m²\]. Default 1.
    pub position_weight: f64,
    /// Weight of the orientation deviation \[1/rad²\]. Default 0.01 (1 rad weighs as 0.1 m).
    pub rotation_weight: f64,
    /// Stance: stop when every force residual is below this \[N\]. Default 1e-3 N.
    pub force_tolerance: f64,
    /// Stance: stop when every moment residual (about the measured COP) is below this \[N·m\].
    /// Default 1e-4 N·m.
    pub moment_tolerance: f64,
    /// Stop when the SQP step is below this (position m, rotation rad). Default 1e-9.
    pub step_tolerance: f64,
    /// SQP iterations per sample and foot. Default 30.
    pub max_iterations: usize,
    /// Trust radius: an SQP step longer than this (norm of `[δp; 0.1 m·δθ]`) is scaled down \[m\].
    /// Default 0.01 m.
    pub trust_radius: f64,
    /// Sample rate of the solution \[Hz\] (measured data are resampled to it by the data
    /// preparation helpers; the solver itself takes the given time column). Default 600 Hz
    /// (the subject01 force-plate rate).
    pub sample_rate: f64,
    /// The contact law (METHOD §6). Default [`AndersonLaw::default`].
    pub law: ContactLaw,
    /// Belt velocity (tangential to the ground) \[m/s\]. Default zero (overground).
    pub belt_velocity: Vector3<f64>,
    /// A foot is in stance when its measured normal force exceeds this \[N\]. Default 20 N.
    pub stance_threshold: f64,
    /// In swing every contact point stays at least this high above the ground \[m\]. Default:
    /// the height at which the law, at rest, gives 0.05 N per point ([`Settings::law_clearance`]).
    pub swing_clearance: f64,
    /// Stance: the solution stays within this of the measured position, per axis \[m\].
    /// Default 0.05 m.
    pub max_position_deviation: f64,
    /// Stance: … and within this of the measured orientation, per rotation-vector component
    /// \[rad\]. Default 0.35 rad (20°).
    pub max_rotation_deviation: f64,
    /// Stance: the solution moves at most this fast relative to the measured foot, per axis
    /// (m/s, rad/s): `|X_opt,k ⊖ (X_opt,k−1 ⊕ ΔX_exp,k)| ≤ rate · Δt` per component (a box around
    /// the warm start), except along the world axis of the ground normal and at the first sample.
    /// `None`: no limit. Default `(0.2 m/s, 2 rad/s)`: where the wrench cannot be matched (heel
    /// strike, push-off) the deviation builds up over samples instead of jumping.
    pub max_deviation_rate: Option<(f64, f64)>,
    /// `None` (default): the stance wrench is a hard equality (a slack with a large weight is
    /// the fallback where the linearisation is singular). `Some((F, M))`: a penalty instead,
    /// `½‖r_F/F‖² + ½‖r_M/M‖²` added to the deviation cost, so that directions the wrench hardly
    /// determines are held by the weights \[N, N·m\].
    pub wrench_penalty: Option<(f64, f64)>,
    /// Depth of the sole plane below the heel-body origin for [`crate::opensim_contact`] \[m\].
    /// Default 0.055 m, for subject01: the calcaneus origin is 52–60 mm above the belt in
    /// foot-flat, less the ≈1.5 mm the default Anderson law sits above the plane under a
    /// quarter of body weight per point.
    pub sole_depth: f64,
    /// The sole's four point pairs for [`crate::opensim_contact`] (fractions of the heel-to-MTP
    /// length, [`SoleLayout`]). Default: [`SoleLayout::default`]'s flat 206 mm sole.
    pub sole_pairs: [SolePair; 4],
    /// Low-pass cutoff of the smooth differentiation of the solution \[Hz\]; `None`: interpolate.
    /// Default 20 Hz.
    pub differentiation_cutoff: Option<f64>,
    /// How each SQP iteration's QP is solved. Default [`QpSolver::Dense`].
    pub qp_solver: QpSolver,
    /// The stance-wide refinement of the per-sample solution ([`crate::refine`]); `None`: the
    /// per-sample solution as it is. Default `None`.
    pub refinement: Option<Refinement>,
    /// Stance (experimental): directions of the foot pose along which the linearised wrench
    /// changes by less than this \[N/m\] (moments counted at 0.1 m, rotations at
    /// `√(w_r/w_p)` m/rad, 0.1 m/rad at the default weights) are held at the measured pose
    /// instead of chasing the wrench residual (a truncated-SVD step, [`crate::solver`]; the exact
    /// equality only, not the penalty form). Two loaded points leave the pitch about their line
    /// free, and the per-sample solution otherwise drifts along it. Nearer the measured feet,
    /// further from the measured GRF (the refinement takes most of it back): BENCHMARKS.md,
    /// "Weak directions". `None` (default): every direction follows the wrench.
    pub weak_direction_stiffness: Option<f64>,
    /// Use a second thread where the work splits into independent parts: each foot's optimal
    /// trajectory (solve, refinement, differentiation) on its own thread, the measured feet's
    /// kinematics in two halves of the samples, and in the tracker the filter of the measured
    /// coordinates in two halves of them and the inverse dynamics beside the simulation. The
    /// parts do not depend on each other, so the results are identical either way; off,
    /// everything runs on the caller's thread (for callers that already run one job per core).
    /// Default on.
    pub parallel: bool,
}

/// How the solver solves each SQP iteration's QP (the same QP either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum QpSolver {
    /// Decided densely where that is exact, Clarabel elsewhere: a regular stance Jacobian's
    /// exact QP is `J⁻¹ r` or infeasible; the slack QP is a strictly convex box QP, solved by an
    /// active-set method whose answer is kept only if it satisfies the QP's KKT conditions;
    /// a swing step that keeps every point clear is the unconstrained one. Clarabel solves
    /// what none of these settles (nearly singular `J`, unverified active sets, binding swing
    /// clearances). Subject01's stride: ~12 ms, no Clarabel call (METHOD §5 says "a QP
    /// solver"; the issue named Clarabel: a departure in speed, not in the solution).
    #[default]
    Dense,
    /// Every QP by Clarabel (the method; ~300 ms for subject01's stride). For checks.
    Clarabel,
}

impl Default for Settings {
    fn default() -> Self {
        SettingsBuilder::new().build().expect("the defaults are valid")
    }
}

impl Settings {
    pub fn builder() -> SettingsBuilder {
        SettingsBuilder::new()
    }

    /// The height above the plane at which `law`, at rest and unstretched, gives `force` per
    /// point (bisection; the sphere law's heights are of the sphere centres).
    pub fn law_clearance(law: &ContactLaw, force: f64) -> f64 {
        let f = |h: f64| {
            let k = PointKinematics {
                height: h,
                normal_velocity: 0.0,
                tangential_position: Vector3::zeros(),
                slip: Vector3::zeros(),
            };
            law.force(&k, &PointState::default()).normal
        };
        let (mut lo, mut hi) = (-0.05, 0.2);
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if f(m) > force {
                lo = m
            } else {
                hi = m
            }
        }
        hi
    }
}

/// Builder of [`Settings`]; [`SettingsBuilder::build`] checks every value.
#[derive(Clone, Debug)]
pub struct SettingsBuilder {
    s: Settings,
    clearance: Option<f64>,
}

impl Default for SettingsBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SettingsBuilder {
    pub fn new() -> Self {
        SettingsBuilder {
            s: Settings {
                position_weight: 1.0,
                rotation_weight: 0.01,
                force_tolerance: 1e-3,
                moment_tolerance: 1e-4,
                step_tolerance: 1e-9,
                max_iterations: 30,
                trust_radius: 0.01,
                sample_rate: 600.0,
                law: AndersonLaw::default().into(),
                belt_velocity: Vector3::zeros(),
                stance_threshold: 20.0,
                swing_clearance: f64::NAN,
                differentiation_cutoff: Some(20.0),
                sole_depth: 0.055,
                sole_pairs: SoleLayout::default().pairs,
                wrench_penalty: None,
                max_position_deviation: 0.05,
                max_rotation_deviation: 0.35,
                max_deviation_rate: Some((0.2, 2.0)),
                qp_solver: QpSolver::Dense,
                refinement: None,
                weak_direction_stiffness: None,
                parallel: true,
            },
            clearance: None,
        }
    }
    pub fn weights(mut self, position: f64, rotation: f64) -> Self {
        self.s.position_weight = position;
        self.s.rotation_weight = rotation;
        self
    }
    pub fn tolerances(mut self, force: f64, moment: f64) -> Self {
        self.s.force_tolerance = force;
        self.s.moment_tolerance = moment;
        self
    }
    pub fn step_tolerance(mut self, tol: f64) -> Self {
        self.s.step_tolerance = tol;
        self
    }
    pub fn max_iterations(mut self, n: usize) -> Self {
        self.s.max_iterations = n;
        self
    }
    pub fn trust_radius(mut self, r: f64) -> Self {
        self.s.trust_radius = r;
        self
    }
    pub fn sample_rate(mut self, hz: f64) -> Self {
        self.s.sample_rate = hz;
        self
    }
    pub fn law(mut self, law: impl Into<ContactLaw>) -> Self {
        self.s.law = law.into();
        self
    }
    pub fn belt_velocity(mut self, v: Vector3<f64>) -> Self {
        self.s.belt_velocity = v;
        self
    }
    pub fn stance_threshold(mut self, newtons: f64) -> Self {
        self.s.stance_threshold = newtons;
        self
    }
    pub fn swing_clearance(mut self, metres: f64) -> Self {
        self.clearance = Some(metres);
        self
    }
    pub fn max_deviation(mut self, metres: f64, radians: f64) -> Self {
        self.s.max_position_deviation = metres;
        self.s.max_rotation_deviation = radians;
        self
    }
    pub fn max_deviation_rate(mut self, rate: Option<(f64, f64)>) -> Self {
        self.s.max_deviation_rate = rate;
        self
    }
    pub fn wrench_penalty(mut self, scales: Option<(f64, f64)>) -> Self {
        self.s.wrench_penalty = scales;
        self
    }
    pub fn sole_depth(mut self, metres: f64) -> Self {
        self.s.sole_depth = metres;
        self
    }
    pub fn sole_pairs(mut self, pairs: [SolePair; 4]) -> Self {
        self.s.sole_pairs = pairs;
        self
    }
    pub fn differentiation_cutoff(mut self, hz: Option<f64>) -> Self {
        self.s.differentiation_cutoff = hz;
        self
    }
    pub fn qp_solver(mut self, solver: QpSolver) -> Self {
        self.s.qp_solver = solver;
        self
    }
    pub fn refinement(mut self, refinement: Option<Refinement>) -> Self {
        self.s.refinement = refinement;
        self
    }
    /// [`Settings::weak_direction_stiffness`].
    pub fn weak_direction_stiffness(mut self, stiffness: Option<f64>) -> Self {
        self.s.weak_direction_stiffness = stiffness;
        self
    }
    /// [`Settings::parallel`].
    pub fn parallel(mut self, on: bool) -> Self {
        self.s.parallel = on;
        self
    }

    pub fn build(self) -> Result<Settings> {
        let mut s = self.s;
        let bad = |name, value, reason| Err(OptError::InvalidSetting { name, value, reason });
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(s.position_weight) {
            return bad("position_weight", s.position_weight, "must be positive and finite");
        }
        if !pos(s.rotation_weight) {
            return bad("rotation_weight", s.rotation_weight, "must be positive and finite");
        }
        if !pos(s.force_tolerance) {
            return bad("force_tolerance", s.force_tolerance, "must be positive and finite");
        }
        if !pos(s.moment_tolerance) {
            return bad("moment_tolerance", s.moment_tolerance, "must be positive and finite");
        }
        if !(s.step_tolerance.is_finite() && s.step_tolerance >= 0.0) {
            return bad("step_tolerance", s.step_tolerance, "must be non-negative and finite");
        }
        if s.max_iterations == 0 {
            return bad("max_iterations", 0.0, "at least one iteration");
        }
        if !pos(s.trust_radius) {
            return bad("trust_radius", s.trust_radius, "must be positive and finite");
        }
        if !pos(s.sample_rate) {
            return bad("sample_rate", s.sample_rate, "must be positive and finite");
        }
        if !s.belt_velocity.iter().all(|x| x.is_finite()) {
            return bad("belt_velocity", f64::NAN, "must be finite");
        }
        if !(s.stance_threshold.is_finite() && s.stance_threshold >= 0.0) {
            return bad("stance_threshold", s.stance_threshold, "must be non-negative and finite");
        }
        if let Some(c) = s.differentiation_cutoff {
            if !pos(c) || c >= 0.5 * s.sample_rate {
                return bad("differentiation_cutoff", c, "must be positive and below the Nyquist frequency");
            }
        }
        if !pos(s.max_position_deviation) {
            return bad("max_position_deviation", s.max_position_deviation, "must be positive and finite");
        }
        if !pos(s.max_rotation_deviation) {
            return bad("max_rotation_deviation", s.max_rotation_deviation, "must be positive and finite");
        }
        if let Some((v, w)) = s.max_deviation_rate {
            if !(pos(v) && pos(w)) {
                return bad("max_deviation_rate", if pos(v) { w } else { v }, "rates must be positive and finite");
            }
        }
        if let Some((fs, ms)) = s.wrench_penalty {
            if !(pos(fs) && pos(ms)) {
                return bad("wrench_penalty", if pos(fs) { ms } else { fs }, "scales must be positive and finite");
            }
        }
        if !s.sole_depth.is_finite() {
            return bad("sole_depth", s.sole_depth, "must be finite");
        }
        if let Some(value) = s.sole_pairs.iter().find_map(|p| p.invalid_value()) {
            return bad("sole_pairs", value, "forward, lateral and lift must be finite, half widths finite and ≥ 0");
        }
        if let Some((name, value)) = s.refinement.and_then(|r| r.invalid_value()) {
            return bad(name, value, "must be positive and finite");
        }
        if let Some(k) = s.weak_direction_stiffness.filter(|k| !pos(*k)) {
            return bad("weak_direction_stiffness", k, "must be positive and finite");
        }
        s.swing_clearance = match self.clearance {
            Some(c) if c.is_finite() => c,
            Some(c) => return bad("swing_clearance", c, "must be finite"),
            None => Settings::law_clearance(&s.law, 0.05),
        };
        Ok(s)
    }
}
