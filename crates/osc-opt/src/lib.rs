//! # osc-opt
//!
//! Optimal foot trajectories (METHOD §5): for every sample and foot, the pose `X_opt` closest to
//! the measured pose `X_exp` (weighted, [`Settings`]) at which the contact model's wrench equals
//! the measured ground wrench (stance), or at which every contact point stays above a clearance
//! (swing: no contact force); then smooth differentiation of `X_opt(t)` to the foot velocities
//! and accelerations the controller needs ([`differentiate()`]).
//!
//! ## Method
//! - Per foot and sample the unknown is a world-aligned perturbation `δ = [δp; δθ]` of the
//!   current iterate, `X ← (exp([δθ]×) R, p + δp)`. The foot twist is the finite difference to
//!   the previous sample's solution (`[Δp; log(R R_prevᵀ)]/Δt`, [`twist_between`]; at the first
//!   sample the measured forward difference, held fixed), so the wrench depends on δ through the
//!   pose and the twist: `∂W/∂δ ≈ d_pose + d_twist/Δt` ([`osc_contact::RigidFoot`]'s analytic
//!   derivatives; the Jacobian of `log` is taken as identity, which changes the SQP's convergence
//!   rate, not its fixed point).
//! - Stance (measured normal force above `stance_threshold`): the QP `min ½(e+δ)ᵀH(e+δ)`
//!   (`e` the deviation from `X_exp`) s.t. `W + (∂W/∂δ) δ = W_meas`, the wrench taken about the
//!   measured COP so that its six rows are force, COP and free moment, and a deviation box
//!   (`max_position_deviation`, `max_rotation_deviation`). The equality has as many rows as δ:
//!   where `∂W/∂δ` is regular the wrench fixes the step and the weights only act through the box.
//!   Where that QP is infeasible (singular `∂W/∂δ`, box), a second problem with a slack `σ`
//!   (`J δ − σ = r`, `σ` weighted 10⁸ in row-normalised units) takes over. Optionally
//!   ([`Settings::wrench_penalty`]) the wrench is a penalty instead of an equality.
//! - Globalisation: steps longer than `trust_radius` (in `[δp; 0.1 m·δθ]`) are scaled down, then
//!   backtracking on the row-scaled residual norm. A foot far from the measured load (the first
//!   stance sample after swing) is first moved along the normal until the normal force matches
//!   (bisection). In stance the warm start moves the material point under the measured COP with
//!   the belt, so that the friction of a foot arriving from swing does not start saturated (where
//!   the wrench has no derivative along the slip and the SQP stalls).
//! - Swing: the same objective s.t. every point's linearised height ≥ `swing_clearance` (by
//!   default where the law gives 0.05 N per point at rest); converged when the step vanishes.
//! - Clarabel: per foot three problems set up once in [`FootTrajectorySolver::new`] (stance
//!   exact: 6 variables, 18 rows = 6 equality + 12 box; stance with slack: 12 variables, same
//!   rows; swing: 6 variables, n_points inequality rows; all dense blocks kept as structural
//!   entries), and updated with `update_q`/`update_A`/`update_b` every iteration (presolve and
//!   equilibration off, as Clarabel's data-updating API requires; rows are scaled here instead).
//! - Warm start: the previous sample's solution moved by the measured motion between the two
//!   samples. The contact state (Anderson set points) is reset at the first sample's measured
//!   pose and advanced once per sample with the solved motion.
//! - The two feet are independent given their measured wrenches, and are solved one after the
//!   other.
//! - [`opensim_contact`] and [`opensim_measurement`] build the contact model of gait2392 feet
//!   and the measurement from OpenSim IK/GRF files (OpenSim-ID-like coordinate filtering, GRF
//!   interpolated linearly at the solver rate).
//!
//! Every sample reports its [`SampleStatus`], iterations, deviation from the measured pose, the
//! wrench residual (N, N·m about the measured COP), the model's and the measured GRF summaries,
//! and the contact points (for sliding).
//!
//! ## Known limitations (subject01)
//! Foot-flat stance converges to the measured wrench. At heel strike (one or two heel points
//! loaded), heel rise (the feet are rigid at the MTP, which subject01's IK holds at 0) and for
//! the left foot (IK holds subtalar_l at 15°, so the sole is rolled ≈12° against the belt) the
//! SQP often stalls with a residual: see `tests/opt_subject01.rs` for the figures. In stance the
//! wrench hardly determines the tangential position (the exponential normal law lets a tiny
//! pitch move the COP), so the solution's deviation there comes from the heel-strike transient
//! and is kept by the rate terms rather than pulled back by the weights.

pub mod differentiate;
pub mod error;
pub mod measurement;
pub mod settings;
pub mod solver;

pub use differentiate::{differentiate, left_jacobian, FootMotion};
pub use error::{OptError, Result};
pub use measurement::{opensim_contact, opensim_contact_levelled, opensim_measurement, OpenSimFoot};
pub use settings::{Settings, SettingsBuilder};
pub use solver::{
    pose_difference, pose_step, twist_between, FootSample, FootTrajectorySolver, MeasuredFoot, Measurement,
    SampleStatus, Solution,
};
