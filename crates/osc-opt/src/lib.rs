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
//!   pose and the twist: `∂W/∂δ = d_pose + d_twist · diag(1, J_l(φ)⁻¹)/Δt`
//!   ([`osc_contact::RigidFoot`]'s analytic derivatives; `J_l` the left Jacobian of SO(3) at
//!   `φ = log(R R_prevᵀ)`, [`left_jacobian`]).
//! - Stance (measured normal force above `stance_threshold`): the QP `min ½(e+δ)ᵀH(e+δ)`
//!   (`e` the deviation from `X_exp`) s.t. `W + (∂W/∂δ) δ = W_meas`, the wrench taken about the
//!   measured COP so that its six rows are force, COP and free moment, and a deviation box
//!   (`max_position_deviation`, `max_rotation_deviation`). The equality has as many rows as δ:
//!   where `∂W/∂δ` is regular the wrench fixes the step and the weights only act through the box.
//!   Where that QP is infeasible (singular `∂W/∂δ`, box), a second problem with a slack `σ`
//!   (`J δ − σ = r`, `σ` weighted 10⁸ in row-normalised units) takes over. After the first
//!   sample the moment rows' slack weighs 10⁻⁴ of the force rows' (*force first*): where the
//!   measured COP lies outside the loaded points (heel strike, push-off, see below), the force is
//!   matched exactly and the COP and free moment in the least-squares sense, instead of the
//!   force giving way to an unreachable COP. Optionally ([`Settings::wrench_penalty`]) the
//!   wrench is a penalty instead of an equality.
//! - Dense steps, Clarabel where they cannot decide ([`FootSample::qp_solves`] counts its
//!   calls). The exact QP: where the row-scaled `J` is regular (full-pivoting LU, pivots within
//!   10⁴) its only candidate is `J⁻¹ r`, the step when inside the box; outside it (beyond its
//!   rounding error, pivots within 10¹⁰) the exact QP is infeasible and the slack problem takes
//!   over; Clarabel decides only for a (nearly) singular `J`. The slack (or penalty) problem is a
//!   strictly convex box QP once σ is eliminated: it is solved densely by an active-set method
//!   (the last solution's active set first; subproblems by QR of `[W^½ J_F; H_F^½]`) whose
//!   result is accepted only where it meets the KKT conditions, so it is the QP's unique
//!   solution; Clarabel solves it where that fails (a singular subproblem, 40 active-set
//!   iterations). In swing, where the measured foot keeps every point clear it is the solution
//!   (closed form); otherwise the unconstrained minimiser `−e` is taken when it keeps every
//!   point clear, and when not, the nearest clear step in the weighted norm, a least-distance
//!   problem solved exactly by Lawson & Hanson's NNLS ([`least_distance`]; a few µs where
//!   Clarabel took ≈ 60); Clarabel only where that fails.
//! - Deviation rate ([`Settings::max_deviation_rate`], default 0.2 m/s, 2 rad/s): after the first
//!   sample, a box around the warm start bounds how fast the solution may move relative to the
//!   measured foot (not along the normal). **A departure from METHOD §5**, which has no coupling
//!   between samples but the contact state and the finite-difference twist: without it, an
//!   unreachable wrench at light load (20–100 N at heel strike) sends the foot a few centimetres
//!   and 20–30° away in one sample, where the shear set points then pin it for the rest of the
//!   stance. Where the wrench can be matched the box is inactive and the solution is METHOD's.
//! - Globalisation: steps longer than `trust_radius` (in `[δp; 0.1 m·δθ]`) are scaled down, then
//!   backtracking on the row-scaled residual norm (only the full step is tried where the
//!   linearisation says the step does not descend). After a step the line search had to cut,
//!   the slack problem's box is narrowed to that step's size (per component, relative to
//!   `trust_radius` and `trust_radius/0.1 m`), and widened again (×2) after full steps: the QP
//!   then gives the direction of the region where the linearisation holds, instead of a cut-down
//!   step towards an unreachable point (at heel strike this matches the force to < 0.1 N where
//!   the cut-down steps stalled up to 10 N away). A foot far from the measured load (the first
//!   stance sample after swing) is first moved along the normal until the normal force matches
//!   (bisection). In stance the warm start moves the material point under the measured COP with
//!   the belt, so that the friction of a foot arriving from swing does not start saturated (where
//!   the wrench has no derivative along the slip and the SQP stalls).
//! - Swing: the same objective s.t. every point's linearised height ≥ `swing_clearance` (by
//!   default where the law gives 0.05 N per point at rest); converged when the step vanishes.
//! - Clarabel: per foot four problems set up once in [`FootTrajectorySolver::new`] (stance
//!   exact: 6 variables, 18 rows = 6 equality + 12 box; stance with slack, all rows alike and
//!   force first: 12 variables, same rows; swing: 6 variables, n_points inequality rows; all
//!   dense blocks kept as structural entries), and updated with `update_q`/`update_A`/`update_b`
//!   before each call (presolve and
//!   equilibration off, as Clarabel's data-updating API requires; rows are scaled here instead).
//! - Warm start: the previous sample's solution moved by the measured motion between the two
//!   samples. The contact state (Anderson set points) is reset at the first sample's measured
//!   pose and advanced once per sample with the solved motion.
//! - The two feet are independent given their measured wrenches, and are solved one after the
//!   other.
//! - Optionally ([`Settings::refinement`], [`Refinement`]) the per-sample solution is then
//!   refined as one least-squares problem over all samples of each foot (wrench, smoothness,
//!   deviation; module [`refine`]): the directions the wrench does not fix stop shaking
//!   (subject01: second differences in stance 652 → 24 m/s² on the right) at a force residual of
//!   a few newtons. Use it with the Anderson law's continuous set-point rule
//!   ([`osc_contact::SpringZeroUpdate::Elastic`]).
//! - [`estimate_belt_velocity`] reads a treadmill's belt from the measured feet (the velocity
//!   of each loaded foot's point under its COP, median), for trials whose belt speed is not known
//!   and as a check of a given one.
//! - [`opensim_contact`] and [`opensim_measurement`] build the contact model of gait2392 feet
//!   and the measurement from OpenSim IK/GRF files (OpenSim-ID-like coordinate filtering, GRF
//!   interpolated linearly at the solver rate).
//!
//! Every sample reports its [`SampleStatus`], iterations, deviation from the measured pose, the
//! wrench residual (N, N·m about the measured COP), the model's and the measured GRF summaries,
//! and the contact points (for sliding).
//!
//! ## Known limitations (subject01)
//! Use [`opensim_contact_levelled`]: subject01's IK holds subtalar_l at 15°, which rolls the
//! default layout's left sole ≈12° against the belt. With it and the defaults, the stance force
//! residual is 0.004 % of body weight RMS (0.03 N, both feet) and the free moment 0.66 /
//! 0.94 N·m RMS (right / left), but the COP error is 21 / 13 mm RMS and loaded points slide up to 13 / 7 mm
//! (figures in BENCHMARKS.md). That is geometry, not the solver: a loaded point that does not
//! slide keeps its place on the belt, so a rigid foot's COP stays within the belt interval of its
//! loaded points. Over the right stance the measured COP travels 368 mm along the belt (71 mm
//! behind where the measured heel pair lands at 0.62 s, 85 mm ahead of the toe pair at 1.40 s)
//! while the 8-point sole spans 206 mm: no placement of it gets below 17 mm RMS without
//! sliding; 5 mm needs a sole ≥ 0.30 m long, i.e. rolling heel and toe geometry (curved soles
//! with more points) or an MTP joint with toe-tip points. In those samples the SQP ends
//! `Stalled` at the force-first least-squares point; foot-flat converges. The sole is a setting
//! ([`Settings::sole_pairs`], lifted pairs for a rounded heel or toes): a sole spanning the
//! marker-outlined foot with a rounded heel brings the right foot's COP error to 12.5 mm RMS but
//! the left's up to 21.6 mm (BENCHMARKS.md), so the default stays the flat 206 mm sole.

pub(crate) mod banded;
pub mod belt;
pub mod differentiate;
pub mod error;
pub mod least_distance;
pub mod measurement;
pub mod refine;
pub mod settings;
pub mod solver;
mod weak_directions;

pub use belt::{estimate_belt_velocity, BeltEstimate};
pub use differentiate::{differentiate, differentiate_weighted, left_jacobian, FootMotion};
pub use error::{OptError, Result};
/// The threading helper of [`Settings::parallel`], from osc-core (where the tracker's filter uses it too).
pub use osc_core::parallel::{self, map_in_parallel};
pub use measurement::{measurement_of, opensim_contact, opensim_contact_levelled, opensim_measurement, OpenSimFoot, MAX_SAMPLES};
pub use refine::{Refinement, RefinementReport};
pub use settings::{QpSolver, Settings, SettingsBuilder};
pub use solver::{
    pose_difference, pose_step, twist_between, FootSample, FootTrajectorySolver, MeasuredFoot, Measurement,
    SampleStatus, Solution,
};
