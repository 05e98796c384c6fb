//! The per-sample SQP (METHOD §5): one small QP per foot and iteration, solved densely where
//! that is exact and by Clarabel elsewhere.

use crate::differentiate::left_jacobian;
use crate::error::{OptError, Result};
use crate::least_distance::{LdpOutcome, LeastDistance};
use crate::weak_directions::weak_direction_step;
use crate::refine::{refine_foot, FootProblem, RefinementReport};
use crate::settings::{QpSolver, Settings};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT, ZeroConeT,
};
use nalgebra::{Matrix6, Vector6};
use osc_contact::{
    ContactModel, ContactState, FootEvaluation, GroundReaction, PointContact, PointState, RigidFoot, WrenchPoint,
};
use osc_core::spatial::{exp3, log3, skew, Force, Motion, Se3, Vector3};
use std::time::Instant;

/// Length that makes a rotation comparable to a translation in the trust region \[m/rad\].
const ROT_LENGTH: f64 = 0.1;

/// One foot's measurement over the samples.
#[derive(Clone, Debug, Default)]
pub struct MeasuredFoot {
    /// The measured foot-frame poses (forward kinematics of the filtered joint angles).
    pub poses: Vec<Se3>,
    /// The measured ground wrench on the foot, world axes, moment about the world origin.
    pub wrenches: Vec<Force>,
}

/// The data of METHOD §5: sample times and, per foot (in the contact model's foot order), its
/// measured poses and ground wrenches.
#[derive(Clone, Debug, Default)]
pub struct Measurement {
    /// Sample times \[s\], strictly increasing.
    pub time: Vec<f64>,
    pub feet: Vec<MeasuredFoot>,
}

/// How the SQP of one sample and foot ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleStatus {
    /// Residuals (stance) or step and clearance violation (swing) below tolerance.
    Converged,
    /// `max_iterations` reached first; the last iterate is kept.
    IterationLimit,
    /// Clarabel found the linearised QP infeasible; the last iterate is kept.
    Infeasible,
    /// The steps vanished with the residual above tolerance (a local minimum of the residual).
    Stalled,
    /// Clarabel failed otherwise (numerical error, insufficient progress).
    SolverFailure,
}

/// The solution of one sample for one foot.
#[derive(Clone, Debug)]
pub struct FootSample {
    /// The optimal foot pose X_opt.
    pub pose: Se3,
    /// Its finite-difference twist (world axes at the foot origin), as used in the contact model.
    pub twist: Motion,
    /// The measured pose X_exp.
    pub measured: Se3,
    /// Stance (measured normal force above the threshold) or swing.
    pub stance: bool,
    pub status: SampleStatus,
    pub iterations: usize,
    /// How many of the iterations called Clarabel (the others took a dense step: `J⁻¹ r`, or the
    /// box QP's active-set solution verified by its KKT conditions, or swing's closed forms and
    /// least-distance step).
    pub qp_solves: usize,
    /// `|p_opt − p_exp|` \[m\].
    pub position_deviation: f64,
    /// `|log(R_opt R_expᵀ)|` \[rad\].
    pub rotation_deviation: f64,
    /// Contact-model minus measured force \[N\] (in swing: the model's force).
    pub force_residual: Vector3<f64>,
    /// Contact-model minus measured moment about the measured COP \[N·m\] (swing: about the
    /// foot origin's projection).
    pub moment_residual: Vector3<f64>,
    /// The contact model's force-plate summary at the solution.
    pub grf: GroundReaction,
    /// The measured one.
    pub measured_grf: GroundReaction,
    /// The contact points at the solution (positions, slip relative to the belt, forces).
    pub points: Vec<PointContact>,
}

/// Everything [`FootTrajectorySolver::solve`] returns.
#[derive(Clone, Debug)]
pub struct Solution {
    pub time: Vec<f64>,
    /// `feet[f][k]`: foot `f` at sample `k`.
    pub feet: Vec<Vec<FootSample>>,
    /// Wall time of the solve \[s\].
    pub wall_time: f64,
    /// Per foot, what the stance-wide refinement did ([`Settings::refinement`]; empty without).
    pub refinement: Vec<RefinementReport>,
}

/// What the twist of a sample is computed from.
enum Before {
    /// The previous sample's solution: finite difference.
    Pose(Se3),
    /// The first sample: a fixed twist.
    Twist(Motion),
}

impl Before {
    fn twist(&self, x: &Se3, dt: f64) -> Motion {
        match self {
            Before::Pose(p) => twist_between(x, p, dt),
            Before::Twist(v) => *v,
        }
    }
}

/// The Clarabel problems of one foot, built once and updated before each call, and the dense
/// solver's per-foot state.
struct FootQp {
    /// `J δ = r`.
    exact: DefaultSolver<f64>,
    /// `J δ − σ = r`, the fallback where the exact one is infeasible (singular `J`), all rows'
    /// slacks weighted alike (the first sample).
    stance: DefaultSolver<f64>,
    /// The same with the moment rows' slacks weighted [`MOMENT_SLACK_FACTOR`] times less (the
    /// other samples: force first).
    stance_force_first: DefaultSolver<f64>,
    swing: DefaultSolver<f64>,
    npts: usize,
    /// The active set of the last stance box QP (the next one's first guess).
    active: [Bound; 6],
    /// Swing: the linearised clearance rows `a_swing δ ≤ b_swing` (column-major, `npts` × 6).
    a_swing: Vec<f64>,
    b_swing: Vec<f64>,
    /// Swing's dense solver and its right-hand side and multipliers (`npts` each).
    ldp: LeastDistance,
    ldp_f: Vec<f64>,
    ldp_lambda: Vec<f64>,
}

fn dense_csc(m: usize, n: usize) -> CscMatrix<f64> {
    let colptr = (0..=n).map(|j| j * m).collect();
    let rowval = (0..n).flat_map(|_| 0..m).collect();
    CscMatrix::new(m, n, colptr, rowval, vec![1.0; m * n])
}

/// The stance constraint matrix, 18 rows: `J δ (− σ) = r` (zero cone), then the deviation box
/// `δ ≤ …`, `−δ ≤ …` (nonnegative cone). Columns: δ (8 entries each: J's column, +1, −1), then,
/// with `slack`, σ (one −1 each).
fn stance_csc(j: &Matrix6<f64>, slack: bool) -> CscMatrix<f64> {
    let mut colptr: Vec<usize> = (0..=6).map(|c| c * 8).collect();
    let mut rowval = Vec::new();
    for c in 0..6 {
        rowval.extend(0..6);
        rowval.extend([6 + c, 12 + c]);
    }
    if slack {
        colptr.extend((1..=6).map(|c| 48 + c));
        rowval.extend(0..6);
    }
    CscMatrix::new(18, if slack { 12 } else { 6 }, colptr, rowval, stance_values(j, slack))
}

fn stance_values(j: &Matrix6<f64>, slack: bool) -> Vec<f64> {
    let mut v = Vec::with_capacity(54);
    for c in 0..6 {
        v.extend(j.column(c).iter());
        v.extend([1.0, -1.0]);
    }
    if slack {
        v.extend([-1.0; 6]);
    }
    v
}

/// How near the guess \[m, rad\] the measured pose must be to be tried as the stance sample's
/// answer before the iteration (see `solve_sample`).
const MEASURED_CHECK_RADIUS: (f64, f64) = (0.005, 0.05);

/// Weight of the stance slack (in row-normalised units, metres) against the pose weights.
const SLACK_WEIGHT: f64 = 1e8;

/// Weight of the moment rows' slack relative to the force rows' (row-normalised units): where
/// the wrench cannot be matched (the measured COP outside the loaded points), the force is
/// matched first and the moment rows give way.
const MOMENT_SLACK_FACTOR: f64 = 1e-4;



/// How far (m, rad) a dense step may poke out of the deviation box and still be taken.
const BOX_SLACK: f64 = 1e-12;

/// What the linear system `a δ = b` (the row-scaled stance equality) says about the exact QP.
enum Exact {
    /// Its unique solution, inside the box: the QP's solution.
    Step(Vector6<f64>),
    /// Its unique solution lies outside the box: the exact QP is infeasible (the slack problem
    /// takes over).
    Infeasible,
    /// `a` is (nearly) singular or the solution sits on the edge of the box: Clarabel decides.
    Unknown,
}

/// The exact stance QP through a full-pivoting LU of `a`: the step `a⁻¹ b` when the pivots are
/// within 10⁴ of each other and it stays in the box `lo ≤ δ ≤ hi`; infeasible when the pivots
/// are within 10¹⁰ and it leaves the box by more than its rounding error (≈ ε‖δ‖ / pivot ratio)
/// and 10⁻⁹.
fn exact_stance_step(a: &Matrix6<f64>, b: &Vector6<f64>, lo: &Vector6<f64>, hi: &Vector6<f64>) -> Exact {
    let lu = a.full_piv_lu();
    let u = lu.u();
    let (pmin, pmax) =
        (0..6).fold((f64::INFINITY, 0.0f64), |(l, h), i| (l.min(u[(i, i)].abs()), h.max(u[(i, i)].abs())));
    let ratio = pmin / pmax;
    let Some(d) = lu.solve(b).filter(|d| ratio > 1e-10 && d.iter().all(|x| x.is_finite())) else {
        return Exact::Unknown;
    };
    let outside = (0..6).map(|i| (d[i] - hi[i]).max(lo[i] - d[i])).fold(f64::NEG_INFINITY, f64::max);
    if ratio > 1e-4 && outside <= BOX_SLACK {
        Exact::Step(d)
    } else if outside > 1e-9 + 1e-15 * d.amax() / ratio {
        Exact::Infeasible
    } else {
        Exact::Unknown
    }
}

/// Bound state of one variable of the box QP: free, at its lower or at its upper bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Bound {
    Free,
    Lower,
    Upper,
}

/// Iterations of the active-set method of [`dense_box_step`] before Clarabel is called.
const ACTIVE_SET_ITERATIONS: usize = 40;

/// The stance QP with the wrench rows as a slack (`σ = a δ − b`, weights `w`), σ eliminated:
/// `min ½δᵀHδ + heᵀδ + ½ (aδ − b)ᵀ W (aδ − b)` over the box `lo ≤ δ ≤ hi` — the slack problem
/// of [`FootQp`] (and, with unit weights, the penalty form).
struct BoxQp<'a> {
    a: &'a Matrix6<f64>,
    b: &'a Vector6<f64>,
    he: &'a Vector6<f64>,
    h: &'a Vector6<f64>,
    w: &'a Vector6<f64>,
    lo: &'a Vector6<f64>,
    hi: &'a Vector6<f64>,
}

impl BoxQp<'_> {
    /// The minimiser with the variables of `set` held at their bounds and the others free (no
    /// bounds): the least-squares problem `[H_F^½; W^½ a_F] δ_F ≈ [−H_F^-½ he_F; W^½ (b − a_X δ_X)]`
    /// by QR (the 10⁸ weights cost the square root of their condition, not all of it); a bound
    /// variable is the row `δ_j = bound` with a zero column in the wrench rows.
    fn subspace(&self, set: &[Bound; 6]) -> Option<Vector6<f64>> {
        let mut diag = [0.0; 6];
        let mut top = Vector6::zeros();
        let mut dense = Matrix6::zeros();
        let sw = self.w.map(f64::sqrt);
        let mut bottom = sw.component_mul(self.b);
        for j in 0..6 {
            match set[j] {
                Bound::Free => {
                    for i in 0..6 {
                        dense[(i, j)] = sw[i] * self.a[(i, j)];
                    }
                    diag[j] = self.h[j].sqrt();
                    top[j] = -self.he[j] / diag[j];
                }
                bound => {
                    let v = if bound == Bound::Lower { self.lo[j] } else { self.hi[j] };
                    for i in 0..6 {
                        bottom[i] -= sw[i] * self.a[(i, j)] * v;
                    }
                    diag[j] = 1.0;
                    top[j] = v;
                }
            }
        }
        diagonal_over_dense_least_squares(&diag, dense, top, bottom)
    }

    /// The bound variable of `set` whose multiplier has the wrong sign by most (relative to the
    /// scale of the gradient's terms, beyond 10⁻⁹ of it), if any.
    fn worst_multiplier(&self, d: &Vector6<f64>, set: &[Bound; 6]) -> Option<usize> {
        let ws = self.w.component_mul(&(self.a * d - self.b));
        let grad = self.h.component_mul(d) + self.he + self.a.transpose() * ws;
        let scale = self.h.component_mul(d).abs() + self.he.abs() + self.a.abs().transpose() * ws.abs();
        let mut worst = None;
        let mut most = 1e-9;
        for j in 0..6 {
            // At the upper bound the multiplier is −grad, at the lower +grad; both ≥ 0.
            let wrong = match set[j] {
                Bound::Upper if self.hi[j] > self.lo[j] => grad[j],
                Bound::Lower if self.hi[j] > self.lo[j] => -grad[j],
                _ => continue,
            } / (scale[j] + 1e-300);
            if wrong > most {
                (most, worst) = (wrong, Some(j));
            }
        }
        worst
    }

    fn clamp(&self, d: &Vector6<f64>) -> Vector6<f64> {
        d.zip_zip_map(self.lo, self.hi, |x, l, u| x.clamp(l, u))
    }
}

/// The least-squares solution of `[D; B] x ≈ [c; e]`, `D = diag(d)` and `B` dense (6 × 6 each),
/// by Householder QR that keeps the structure: column j's reflection mixes row j of `D` with the
/// rows of `B` only (rows below j in `D` are still zero in column j, and a reflection fills no
/// other row), so each reflector has 7 entries instead of 12 − j. `None` when R is singular or
/// the solution is not finite.
fn diagonal_over_dense_least_squares(
    d: &[f64; 6],
    mut b: Matrix6<f64>,
    mut c: Vector6<f64>,
    mut e: Vector6<f64>,
) -> Option<Vector6<f64>> {
    let mut r = Matrix6::from_diagonal(&Vector6::from_column_slice(d));
    for j in 0..6 {
        let sigma = b.column(j).norm_squared();
        if sigma == 0.0 {
            // Nothing below the diagonal: the column is reduced already.
            continue;
        }
        let x0 = r[(j, j)];
        let norm = (x0 * x0 + sigma).sqrt();
        // R_jj of the sign opposite to x0, so v0 = x0 − R_jj does not cancel.
        let rjj = if x0 >= 0.0 { -norm } else { norm };
        let v0 = x0 - rjj;
        let beta = 2.0 / (v0 * v0 + sigma);
        let vb = b.column(j).into_owned();
        for k in j + 1..6 {
            let s = beta * (v0 * r[(j, k)] + vb.dot(&b.column(k)));
            r[(j, k)] -= s * v0;
            b.column_mut(k).axpy(-s, &vb, 1.0);
        }
        let s = beta * (v0 * c[j] + vb.dot(&e));
        c[j] -= s * v0;
        e.axpy(-s, &vb, 1.0);
        r[(j, j)] = rjj;
    }
    if (0..6).any(|i| r[(i, i)] == 0.0 || r[(i, i)].is_nan()) {
        return None;
    }
    r.solve_upper_triangular(&c).filter(|x| x.iter().all(|v| v.is_finite()))
}

/// [`BoxQp`]'s solution. It is strictly convex, so a point that meets its KKT conditions (free
/// variables inside the box, the multipliers of the bound ones of the right sign) is its unique
/// solution. First the active set `active` (the last solution's) is tried and verified; failing
/// that, a primal active-set method from the clamped candidate (move towards the subspace
/// minimiser until a bound blocks, which then enters; at the minimiser, the bound with the most
/// wrong-signed multiplier leaves). `None` after [`ACTIVE_SET_ITERATIONS`] or a singular
/// subproblem: Clarabel solves it. On success `active` holds the solution's active set.
fn dense_box_step(q: &BoxQp, active: &mut [Bound; 6]) -> Option<Vector6<f64>> {
    let free_inside =
        |d: &Vector6<f64>, set: &[Bound; 6]| (0..6).all(|j| set[j] != Bound::Free || (d[j] <= q.hi[j] + BOX_SLACK && d[j] >= q.lo[j] - BOX_SLACK));
    let d = q.subspace(active)?;
    if free_inside(&d, active) && q.worst_multiplier(&d, active).is_none() {
        return Some(q.clamp(&d));
    }
    let mut x = q.clamp(&d);
    let mut set: [Bound; 6] = std::array::from_fn(|j| {
        if x[j] == q.hi[j] {
            Bound::Upper
        } else if x[j] == q.lo[j] {
            Bound::Lower
        } else {
            Bound::Free
        }
    });
    // (Where clamping keeps the tried active set, its subspace minimiser is d.)
    let mut known = (set == *active).then_some(d);
    for _ in 0..ACTIVE_SET_ITERATIONS {
        let d = match known.take() {
            Some(d) => d,
            None => q.subspace(&set)?,
        };
        // The first bound met on the way from x to d.
        let mut alpha = 1.0;
        let mut block = None;
        for j in (0..6).filter(|&j| set[j] == Bound::Free) {
            let (t, bound) = if d[j] > q.hi[j] + BOX_SLACK {
                ((q.hi[j] - x[j]) / (d[j] - x[j]), Bound::Upper)
            } else if d[j] < q.lo[j] - BOX_SLACK {
                ((q.lo[j] - x[j]) / (d[j] - x[j]), Bound::Lower)
            } else {
                continue;
            };
            if t < alpha {
                (alpha, block) = (t.max(0.0), Some((j, bound)));
            }
        }
        match block {
            Some((j, bound)) => {
                x += (d - x) * alpha;
                x[j] = if bound == Bound::Upper { q.hi[j] } else { q.lo[j] };
                set[j] = bound;
            }
            None => {
                x = d;
                match q.worst_multiplier(&x, &set) {
                    Some(j) => set[j] = Bound::Free,
                    None => {
                        *active = set;
                        return Some(q.clamp(&x));
                    }
                }
            }
        }
    }
    None
}

/// The active set of a box QP's solution `d` (bounds within 10⁻⁹ m or rad).
fn active_set(d: &Vector6<f64>, lo: &Vector6<f64>, hi: &Vector6<f64>) -> [Bound; 6] {
    std::array::from_fn(|j| {
        if d[j] >= hi[j] - 1e-9 {
            Bound::Upper
        } else if d[j] <= lo[j] + 1e-9 {
            Bound::Lower
        } else {
            Bound::Free
        }
    })
}

/// `None` when Clarabel solved the QP, else the sample's status.
fn qp_status(s: SolverStatus) -> Option<SampleStatus> {
    match s {
        SolverStatus::Solved | SolverStatus::AlmostSolved => None,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Some(SampleStatus::Infeasible),
        _ => Some(SampleStatus::SolverFailure),
    }
}

fn diag_csc(h: &[f64; 6]) -> CscMatrix<f64> {
    CscMatrix::new(6, 6, (0..=6).collect(), (0..6).collect(), h.to_vec())
}

impl FootQp {
    /// Swing row `i`: the point at `sv` from the foot origin (world axes) stays clear,
    /// `h + [n; s × n]·δ ≥ clearance` linearised as `a_i δ ≤ b_i` with `b_i = h − clearance`.
    fn set_clearance_row(&mut self, i: usize, n: &Vector3<f64>, sv: &Vector3<f64>, b: f64) {
        let dh_ang = -(n.transpose() * skew(sv));
        for j in 0..3 {
            self.a_swing[j * self.npts + i] = -n[j];
            self.a_swing[(j + 3) * self.npts + i] = -dh_ang[j];
        }
        self.b_swing[i] = b;
    }

    /// Swing's QP `min ½ (δ − δ₀)ᵀ H (δ − δ₀)` s.t. `a_swing δ ≤ b_swing` (δ₀ = `free`, the
    /// unconstrained minimiser) as a least-distance problem in `y = H^½ (δ − δ₀)`:
    /// `−a_swing H^-½ y ≥ a_swing δ₀ − b_swing`. `None` where the dense solver fails.
    fn nearest_clear_step(&mut self, h: &Vector6<f64>, free: &Vector6<f64>) -> Result<Option<Vector6<f64>>> {
        let sh = h.map(f64::sqrt);
        let (a, npts) = (&self.a_swing, self.npts);
        for i in 0..npts {
            self.ldp_f[i] = (0..6).map(|j| a[j * npts + i] * free[j]).sum::<f64>() - self.b_swing[i];
        }
        let mut y = [0.0; 6];
        let out = self.ldp.solve(|i, j| -a[j * npts + i] / sh[j], &self.ldp_f, &mut y, &mut self.ldp_lambda)?;
        Ok((out == LdpOutcome::Solved).then(|| free + Vector6::from_fn(|j, _| y[j] / sh[j])))
    }

    fn new(foot: usize, npts: usize, h: &[f64; 6], slack_weight: f64) -> Result<Self> {
        let err = |e: &dyn std::fmt::Display| OptError::QpSetup { foot, reason: e.to_string() };
        let settings = || {
            DefaultSettingsBuilder::<f64>::default()
                .verbose(false)
                .presolve_enable(false)
                .input_sparse_dropzeros(false)
                .equilibrate_enable(false)
                .max_iter(100)
                .tol_gap_abs(1e-11)
                .tol_gap_rel(1e-11)
                .tol_feas(1e-11)
                .tol_ktratio(1e-9)
                .build()
                .map_err(|e| err(&e))
        };
        // Stance, exact: J δ = r (zero cone) and the deviation box (nonnegative cone).
        let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(6), NonnegativeConeT(12)];
        let a = stance_csc(&(Matrix6::identity() * 2.0), false);
        let exact =
            DefaultSolver::new(&diag_csc(h), &[0.0; 6], &a, &[1.0; 18], &cones, settings()?).map_err(|e| err(&e))?;
        // Stance, fallback: variables [δ; σ], J δ − σ = r, σ weighted by `slack_weight`: always
        // feasible; σ → 0 where the wrench can be matched.
        let slack_problem = |mf: f64| -> Result<DefaultSolver<f64>> {
            let mut diag = h.to_vec();
            diag.extend([slack_weight; 3]);
            diag.extend([slack_weight * mf; 3]);
            let p = CscMatrix::new(12, 12, (0..=12).collect(), (0..12).collect(), diag);
            let a = stance_csc(&(Matrix6::identity() * 2.0), true);
            DefaultSolver::new(&p, &[0.0; 12], &a, &[1.0; 18], &cones, settings()?).map_err(|e| err(&e))
        };
        let stance = slack_problem(1.0)?;
        let stance_force_first = slack_problem(if slack_weight == SLACK_WEIGHT { MOMENT_SLACK_FACTOR } else { 1.0 })?;
        // Swing: −Dh δ + s = h − clearance, s ≥ 0.
        let p = diag_csc(h);
        let a = dense_csc(npts, 6);
        let cones: [SupportedConeT<f64>; 1] = [NonnegativeConeT(npts)];
        let swing =
            DefaultSolver::new(&p, &[0.0; 6], &a, &vec![1.0; npts], &cones, settings()?).map_err(|e| err(&e))?;
        Ok(FootQp {
            exact,
            stance,
            stance_force_first,
            swing,
            npts,
            active: [Bound::Free; 6],
            a_swing: vec![0.0; npts * 6],
            b_swing: vec![0.0; npts],
            ldp: LeastDistance::new(npts, 6),
            ldp_f: vec![0.0; npts],
            ldp_lambda: vec![0.0; npts],
        })
    }
}

/// The optimal-foot-trajectory solver: the contact model (with the settings' law and belt),
/// the rigid feet, and one pair of Clarabel problems per foot, all built once by
/// [`FootTrajectorySolver::new`].
pub struct FootTrajectorySolver {
    settings: Settings,
    contact: ContactModel,
    feet: Vec<FootWorker>,
}

/// One foot's part of the solver: its rigid foot, its QPs and its evaluations. A foot's samples
/// read only its own measurement and contact points, so the feet are solved independently (on
/// their own threads with [`Settings::parallel`]).
struct FootWorker {
    /// The foot's index in the contact model.
    index: usize,
    foot: RigidFoot,
    qp: FootQp,
    /// The evaluation at the current iterate.
    eval: FootEvaluation,
    /// The line search's trial evaluation (swapped with `eval` when accepted).
    trial: FootEvaluation,
}

/// One measured sample as the wrench equations see it: its force-plate summary, stance (normal
/// force above `stance_threshold`), and the point the wrench is taken about (the measured COP in
/// stance, the measured foot's projection on the ground in swing).
pub(crate) fn measured_sample(contact: &ContactModel, wrench: &Force, measured: &Se3, stance_threshold: f64) -> (GroundReaction, bool, Vector3<f64>) {
    let ground = contact.ground();
    let grf = GroundReaction::from_wrench(ground, wrench, contact.cop_threshold(), &measured.trans);
    let stance = grf.normal_force > stance_threshold;
    let about = if stance { grf.cop } else { ground.project(&measured.trans) };
    (grf, stance, about)
}

/// `[p − p_ref; log(R R_refᵀ)]`: the world-aligned difference of two poses.
pub fn pose_difference(x: &Se3, reference: &Se3) -> Vector6<f64> {
    let dp = x.trans - reference.trans;
    let dr = log3(&(x.rot * reference.rot.transpose()));
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// `(exp([δθ]×) R, p + δp)`.
pub fn pose_step(x: &Se3, d: &Vector6<f64>) -> Se3 {
    let dr = Vector3::new(d[3], d[4], d[5]);
    Se3 { rot: exp3(&dr) * x.rot, trans: x.trans + Vector3::new(d[0], d[1], d[2]) }
}

/// The finite-difference twist the solver uses: `[p − p_prev; log(R R_prevᵀ)]/dt` (world axes at
/// the foot origin). At the first sample, where there is no previous solution, the measured
/// forward difference `twist_between(X_exp,1, X_exp,0, dt)` is used, held fixed during the SQP.
pub fn twist_between(x: &Se3, prev: &Se3, dt: f64) -> Motion {
    let d = pose_difference(x, prev) / dt;
    Motion::new(Vector3::new(d[0], d[1], d[2]), Vector3::new(d[3], d[4], d[5]))
}

impl FootTrajectorySolver {
    /// `contact` gives the ground, the feet and the COP threshold; its law and belt velocity are
    /// replaced by the settings'. `feet[f]` is the rigid form of the contact model's foot `f`.
    pub fn new(settings: Settings, contact: &ContactModel, feet: Vec<RigidFoot>) -> Result<Self> {
        let mut contact = contact.clone();
        contact.set_law(settings.law.clone());
        let ground = (*contact.ground()).with_belt_velocity(settings.belt_velocity)?;
        contact.set_ground(ground);
        if feet.len() != contact.feet().len() {
            return Err(OptError::BadFoot {
                index: feet.len(),
                reason: format!("{} rigid feet for {} feet of the contact model", feet.len(), contact.feet().len()),
            });
        }
        let (wp, wr) = (settings.position_weight, settings.rotation_weight);
        let h = [wp, wp, wp, wr, wr, wr];
        let mut workers = Vec::with_capacity(feet.len());
        for (k, f) in feet.into_iter().enumerate() {
            if f.foot().0 != k {
                return Err(OptError::BadFoot {
                    index: k,
                    reason: format!("is foot {} of the contact model", f.foot().0),
                });
            }
            let slack = if settings.wrench_penalty.is_some() { 1.0 } else { SLACK_WEIGHT };
            let qp = FootQp::new(k, f.points().len(), &h, slack)?;
            let eval = FootEvaluation::new(&f);
            workers.push(FootWorker { index: k, qp, trial: eval.clone(), eval, foot: f });
        }
        Ok(FootTrajectorySolver { settings, contact, feet: workers })
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The contact model the solver evaluates (the settings' law and belt).
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }

    fn check(&self, m: &Measurement) -> Result<()> {
        let n = m.time.len();
        if n < 2 {
            return Err(OptError::BadMeasurement(format!("{n} sample(s), at least 2 needed")));
        }
        if m.time.windows(2).any(|w| w[1] <= w[0] || w[1].is_nan() || !w[0].is_finite() || !w[1].is_finite()) {
            return Err(OptError::BadMeasurement("time must be finite and increase strictly".into()));
        }
        if m.feet.len() != self.feet.len() {
            return Err(OptError::BadMeasurement(format!(
                "{} measured feet for {} feet",
                m.feet.len(),
                self.feet.len()
            )));
        }
        for (f, mf) in m.feet.iter().enumerate() {
            if mf.poses.len() != n || mf.wrenches.len() != n {
                return Err(OptError::BadMeasurement(format!(
                    "foot {f}: {} poses and {} wrenches for {n} samples",
                    mf.poses.len(),
                    mf.wrenches.len()
                )));
            }
            let finite = mf.poses.iter().all(|x| x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite()))
                && mf.wrenches.iter().all(|w| w.lin.iter().chain(w.ang.iter()).all(|v| v.is_finite()));
            if !finite {
                return Err(OptError::BadMeasurement(format!("foot {f}: non-finite pose or wrench")));
            }
        }
        Ok(())
    }

    /// Solves every sample of `m` in sequence, each foot with warm starts and its contact state
    /// carried forward (reset at the first sample's measured pose), then refines each foot where
    /// the settings ask. With [`Settings::parallel`] each foot runs on its own thread; the
    /// results are the same either way.
    pub fn solve(&mut self, m: &Measurement) -> Result<Solution> {
        self.check(m)?;
        let start = Instant::now();
        let (settings, contact) = (&self.settings, &self.contact);
        let solved = crate::parallel::map_in_parallel(settings.parallel, &mut self.feet, |w| w.solve_foot(settings, contact, m))?;
        let (feet, refinement) = solved.into_iter().unzip::<_, _, Vec<_>, Vec<_>>();
        let refinement = refinement.into_iter().flatten().collect();
        Ok(Solution { time: m.time.clone(), feet, wall_time: start.elapsed().as_secs_f64(), refinement })
    }
}

impl FootWorker {
    /// This foot's samples of `m` in sequence, and the refinement's report if the settings ask
    /// for one.
    fn solve_foot(&mut self, s: &Settings, contact: &ContactModel, m: &Measurement) -> Result<(Vec<FootSample>, Option<RefinementReport>)> {
        let f = self.index;
        let n = m.time.len();
        let mf = &m.feet[f];
        let mut state = ContactState { points: vec![PointState::default(); contact.npoints()] };
        self.foot.reset_state(contact, &mf.poses[0], &mut state)?;
        self.qp.active = [Bound::Free; 6];
        let first_twist = twist_between(&mf.poses[1], &mf.poses[0], m.time[1] - m.time[0]);
        let mut prev = mf.poses[0];
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let dt = if k == 0 { m.time[1] - m.time[0] } else { m.time[k] - m.time[k - 1] };
            let guess = if k == 0 {
                mf.poses[0]
            } else {
                let d = pose_difference(&mf.poses[k], &mf.poses[k - 1]);
                let mut g = pose_step(&prev, &d);
                // In stance, the foot's material point under the measured COP starts out
                // riding with the belt (tangentially): a foot coming down from swing at
                // another speed would saturate every point's friction, where the wrench
                // has no derivative along the slip.
                let ground = contact.ground();
                let grf = GroundReaction::from_wrench(ground, &mf.wrenches[k], contact.cop_threshold(), &g.trans);
                if grf.normal_force > s.stance_threshold {
                    let b = prev.inverse().transform_point(&grf.cop);
                    let target = grf.cop + s.belt_velocity * dt;
                    let moved = g.transform_point(&b);
                    g.trans += ground.tangential(&(target - moved));
                }
                g
            };
            let before = if k == 0 { Before::Twist(first_twist) } else { Before::Pose(prev) };
            let sample = self.solve_sample(s, contact, &guess, &before, dt, &mf.poses[k], &mf.wrenches[k], &state)?;
            if k + 1 < n {
                self.foot.advance_state(contact, &mut state, &self.eval, m.time[k + 1] - m.time[k])?;
            }
            prev = sample.pose;
            out.push(sample);
        }
        let refinement = match s.refinement {
            Some(r) => {
                let p = FootProblem::new(contact, &self.foot, m, f, s.stance_threshold, s.position_weight, s.rotation_weight, r);
                Some(refine_foot(&p, &mut out, &state)?)
            }
            None => None,
        };
        Ok((out, refinement))
    }

    /// One sample of this foot; leaves the evaluation at the solution in `self.eval`.
    #[allow(clippy::too_many_arguments)]
    fn solve_sample(
        &mut self,
        s: &Settings,
        contact: &ContactModel,
        guess: &Se3,
        before: &Before,
        dt: f64,
        measured: &Se3,
        wrench: &Force,
        state: &ContactState,
    ) -> Result<FootSample> {
        let f = self.index;
        let ground = *contact.ground();
        let n = *ground.normal();
        let (measured_grf, stance, about) = measured_sample(contact, wrench, measured, s.stance_threshold);
        let target = wrench.at_point(&about).to_vector();
        let (wp, wr) = (s.position_weight, s.rotation_weight);
        let h = Vector6::new(wp, wp, wp, wr, wr, wr);
        // Swing with the measured foot clear of the ground: it is the solution (closed form).
        let clear = !stance
            && self.foot.points().iter().all(|b| ground.height(&(measured.trans + measured.rot * b)) >= s.swing_clearance);
        let mut x = if clear { *measured } else { *guess };
        let mut status = SampleStatus::IterationLimit;
        let mut iterations = 0;
        let mut qp_calls = 0;
        let foot = &self.foot;
        let eval = &mut self.eval;
        let trial = &mut self.trial;
        let qp = &mut self.qp;
        // The wrench only: most evaluations (line-search trials that fail, the bisection, the
        // last iterate) never need the derivatives; `derivatives` adds them where an iteration
        // linearises at `x`.
        let evaluate = |x: &Se3, eval: &mut FootEvaluation| -> Result<Vector6<f64>> {
            foot.evaluate_wrench(contact, x, &before.twist(x, dt), state, WrenchPoint::World(about), eval)?;
            Ok(target - eval.wrench.to_vector())
        };
        let derivatives = |x: &Se3, eval: &mut FootEvaluation| -> Result<()> {
            Ok(foot.evaluate_derivatives(contact, x, &before.twist(x, dt), state, WrenchPoint::World(about), eval)?)
        };
        // The merit: the residual with the rows scaled as in the QP (so the Gauss–Newton step of
        // the QP is a descent direction for it).
        let mut row_scale = Vector6::from_element(1.0);
        let penalty = s.wrench_penalty;
        let force_first = matches!(before, Before::Pose(_)) && penalty.is_none();
        let msq = if force_first { MOMENT_SLACK_FACTOR.sqrt() } else { 1.0 };
        let merit = |r: &Vector6<f64>, scale: &Vector6<f64>, x: &Se3| match penalty {
            None => {
                let v = r.component_mul(scale);
                (v.fixed_rows::<3>(0).norm_squared() + msq * msq * v.fixed_rows::<3>(3).norm_squared()).sqrt()
            }
            Some(_) => {
                let e = pose_difference(x, measured);
                0.5 * e.dot(&h.component_mul(&e)) + 0.5 * r.component_mul(scale).norm_squared()
            }
        };
        let converged = |r: &Vector6<f64>| {
            r.fixed_rows::<3>(0).amax() <= s.force_tolerance && r.fixed_rows::<3>(3).amax() <= s.moment_tolerance
        };
        let mut r = evaluate(&x, eval)?;
        if stance {
            // The measured pose, where it already meets the tolerances, is the solution (no
            // deviation at all). Without this check the iteration starts from the guess and, where
            // the wrench leaves directions free (two points loaded: the foot may pitch about
            // their line), stops at another pose that meets them: fed its own answer, the solver
            // would not return it. Tried only near the guess (the previous sample's answer moved as
            // the measured foot moved), where the solver fed its own answer is; on subject01 the
            // measured pose never passes (results identical with and without the radius), and
            // trying it everywhere costs one evaluation per stance sample, 14 % of the solve.
            let near = pose_difference(measured, &x);
            let close = near.fixed_rows::<3>(0).norm() <= MEASURED_CHECK_RADIUS.0 && near.fixed_rows::<3>(3).norm() <= MEASURED_CHECK_RADIUS.1;
            let rm = if close { Some(evaluate(measured, trial)?) } else { None };
            if let Some(rm) = rm.filter(|rm| converged(rm)) {
                x = *measured;
                r = rm;
                std::mem::swap(eval, trial);
            }
        }
        if stance {
            // Far from the measured load (e.g. at heel strike, coming from swing): first move
            // the foot along the normal until the normal force matches (bisection; the normal
            // force decreases with height for every law).
            let fz = |e: &FootEvaluation| n.dot(&e.wrench.lin);
            let want = measured_grf.normal_force;
            let now = fz(eval);
            if !(now > 0.05 * want && now < 20.0 * want) {
                let (mut lo, mut hi) = (-0.05, 0.05);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let xt = Se3 { rot: x.rot, trans: x.trans + n * mid };
                    evaluate(&xt, eval)?;
                    if fz(eval) > want {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                x.trans += n * (0.5 * (lo + hi));
                r = evaluate(&x, eval)?;
            }
        }
        // Stance: a trust box on the step (per component, [δp; δθ] within `trust` times
        // `trust_radius`, `trust_radius / ROT_LENGTH`), shrunk to a step that the line search had
        // to cut and grown again after full steps, so that the QP's direction is that of the
        // region the linearisation holds in.
        let tr0 = Vector6::new(1.0, 1.0, 1.0, 1.0 / ROT_LENGTH, 1.0 / ROT_LENGTH, 1.0 / ROT_LENGTH) * s.trust_radius;
        let mut trust = 1.0f64;
        for it in 0..=s.max_iterations {
            if clear || (stance && converged(&r)) {
                status = SampleStatus::Converged;
                break;
            }
            if it == s.max_iterations {
                break;
            }
            iterations = it + 1;
            let e = pose_difference(&x, measured);
            let he = h.component_mul(&e);
            let mut jac = Matrix6::zeros();
            let mut d = if stance {
                derivatives(&x, eval)?;
                // J δ − σ = r, rows normalised (Clarabel's equilibration is off so that updates
                // keep the set-up's scaling meaningful).
                let j: Matrix6<f64> = match before {
                    Before::Pose(prev) => {
                        // V = [Δp; log(R R_prevᵀ)]/Δt: ∂V/∂δθ = J_l(φ)⁻¹/Δt, φ = log(R R_prevᵀ).
                        let phi = pose_difference(&x, prev).fixed_rows::<3>(3).into_owned();
                        let mut dv = Matrix6::identity();
                        if let Some(inv) = left_jacobian(&phi).try_inverse() {
                            dv.fixed_view_mut::<3, 3>(3, 3).copy_from(&inv);
                        }
                        eval.d_pose + eval.d_twist * dv / dt
                    }
                    Before::Twist(_) => eval.d_pose,
                };
                jac = j;
                let mut a = Matrix6::zeros();
                let mut b = [0.0; 18];
                let bound = [s.max_position_deviation, s.max_rotation_deviation];
                let g = pose_difference(&x, guess);
                for i in 0..6 {
                    let (mut hi, mut lo) = (bound[i / 3] - e[i], -bound[i / 3] - e[i]);
                    // The rate box (not at the first sample, and not along the world axis of the
                    // normal: the normal force needs the height free).
                    let along_normal = i < 3 && n[i].abs() > 0.9;
                    if let (Some((v, w)), Before::Pose(_), false) = (s.max_deviation_rate, before, along_normal) {
                        let r = if i < 3 { v * dt } else { w * dt };
                        hi = hi.min(r - g[i]);
                        lo = lo.max(-r - g[i]);
                    }
                    b[6 + i] = hi.max(0.0);
                    b[12 + i] = (-lo).max(0.0);
                }
                for i in 0..6 {
                    let norm = match penalty {
                        Some((fs, ms)) => {
                            if i < 3 {
                                fs
                            } else {
                                ms
                            }
                        }
                        None => j.row(i).norm().max(1e-300),
                    };
                    row_scale[i] = 1.0 / norm;
                    a.set_row(i, &(j.row(i) / norm));
                    b[i] = r[i] / norm;
                }
                let rhs = Vector6::from_column_slice(&b[..6]);
                let hi = Vector6::from_column_slice(&b[6..12]);
                let lo = -Vector6::from_column_slice(&b[12..18]);
                let upd = |e: clarabel::solver::DataUpdateError| OptError::QpSetup { foot: f, reason: e.to_string() };
                // The slack problem's box holds the trust box too.
                let mut bt = b;
                for i in (0..6).filter(|_| trust < 1.0) {
                    bt[6 + i] = b[6 + i].min(tr0[i] * trust);
                    bt[12 + i] = b[12 + i].min(tr0[i] * trust);
                }
                let hit = Vector6::from_column_slice(&bt[6..12]);
                let lot = -Vector6::from_column_slice(&bt[12..18]);
                // The exact QP (`a δ = b` in the box): where `a` is regular its solution is
                // `a⁻¹ b` or nothing; Clarabel decides only where `a` is (nearly) singular.
                let dense = s.qp_solver == QpSolver::Dense;
                // Where the wrench leaves directions (nearly) free, the measured pose holds them.
                let weak = match (s.weak_direction_stiffness, penalty) {
                    (Some(k), None) => weak_direction_step(&j, &r, &e, (wp, wr), k, &lot, &hit),
                    _ => None,
                };
                let exact = match penalty {
                    _ if weak.is_some() => weak,
                    Some(_) => None,
                    None => match if dense { exact_stance_step(&a, &rhs, &lo, &hi) } else { Exact::Unknown } {
                        Exact::Step(d) => Some(d),
                        Exact::Infeasible => None,
                        Exact::Unknown => {
                            qp_calls += 1;
                            let exact = &mut qp.exact;
                            exact.update_q(&he.as_slice().to_vec()).map_err(upd)?;
                            exact.update_A(&stance_values(&a, false)).map_err(upd)?;
                            exact.update_b(&b.to_vec()).map_err(upd)?;
                            exact.solve();
                            matches!(exact.solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved)
                                .then(|| Vector6::from_column_slice(&exact.solution.x[..6]))
                        }
                    },
                };
                // Else the slack problem (the penalty form): dense from the last active set,
                // Clarabel where that does not verify.
                let slack = || {
                    let ws = if penalty.is_some() {
                        1.0
                    } else {
                        SLACK_WEIGHT
                    };
                    let mf = if force_first { MOMENT_SLACK_FACTOR } else { 1.0 };
                    Vector6::new(ws, ws, ws, ws * mf, ws * mf, ws * mf)
                };
                let boxed = if exact.is_none() && dense {
                    dense_box_step(&BoxQp { a: &a, b: &rhs, he: &he, h: &h, w: &slack(), lo: &lot, hi: &hit }, &mut qp.active)
                } else {
                    None
                };
                if let Some(d) = exact {
                    d
                } else if let Some(d) = boxed {
                    d
                } else {
                    qp_calls += 1;
                    let mut q = [0.0; 12];
                    q[..6].copy_from_slice(he.as_slice());
                    let solver = if force_first { &mut qp.stance_force_first } else { &mut qp.stance };
                    solver.update_q(&q.to_vec()).map_err(upd)?;
                    solver.update_A(&stance_values(&a, true)).map_err(upd)?;
                    solver.update_b(&bt.to_vec()).map_err(upd)?;
                    solver.solve();
                    match qp_status(solver.solution.status) {
                        Some(st) => {
                            status = st;
                            break;
                        }
                        None => {
                            let d = Vector6::from_column_slice(&solver.solution.x[..6]);
                            qp.active = active_set(&d, &lot, &hit);
                            d
                        }
                    }
                }
            } else {
                // Every point at least `swing_clearance` above the plane, heights linearised.
                for (i, b) in foot.points().iter().enumerate() {
                    let sv = x.rot * b;
                    qp.set_clearance_row(i, &n, &sv, ground.height(&(x.trans + sv)) - s.swing_clearance);
                }
                // The unconstrained minimiser −e, if it keeps every point clear.
                let free = -e;
                let clear = (0..qp.npts).all(|i| {
                    let ad: f64 = (0..6).map(|j| qp.a_swing[j * qp.npts + i] * free[j]).sum();
                    qp.b_swing[i] - ad >= -1e-12
                });
                // Else the nearest clear step in the weighted norm: with y = H^½ (δ + e) a
                // least-distance problem, `−A H^-½ y ≥ A(−e) − b`; Clarabel where it fails.
                let dense_step = match s.qp_solver {
                    QpSolver::Dense if clear => Some(free),
                    QpSolver::Dense => qp.nearest_clear_step(&h, &free)?,
                    _ => None,
                };
                if let Some(d) = dense_step {
                    d
                } else {
                    qp_calls += 1;
                    let solver = &mut qp.swing;
                    solver
                        .update_q(&he.as_slice().to_vec())
                        .and_then(|_| solver.update_A(&qp.a_swing))
                        .and_then(|_| solver.update_b(&qp.b_swing))
                        .map_err(|e| OptError::QpSetup { foot: f, reason: e.to_string() })?;
                    solver.solve();
                    match qp_status(solver.solution.status) {
                        Some(st) => {
                            status = st;
                            break;
                        }
                        None => Vector6::from_column_slice(&solver.solution.x[..6]),
                    }
                }
            };
            let len = (d.fixed_rows::<3>(0).norm_squared()
                + ROT_LENGTH * ROT_LENGTH * d.fixed_rows::<3>(3).norm_squared())
            .sqrt();
            if len > s.trust_radius {
                d *= s.trust_radius / len;
            }
            if stance {
                // Backtracking on the residual merit (the wrench law can be exponential).
                let m0 = merit(&r, &row_scale, &x);
                let mut alpha = 1.0;
                let mut accepted = false;
                // Where the linearisation says the step does not descend (the slope of the merit
                // along it, `−(D r)ᵀ(D J d)/m`, above the −10⁻⁴ m the test below asks for), only
                // the full step is tried: halving it would only follow the linearisation
                // further.
                let tries = match penalty {
                    None => {
                        let wgt = Vector6::new(1.0, 1.0, 1.0, msq, msq, msq).component_mul(&row_scale);
                        let slope = -wgt.component_mul(&r).dot(&wgt.component_mul(&(jac * d))) / m0.max(1e-300);
                        if slope >= -1e-4 * m0 {
                            1
                        } else {
                            30
                        }
                    }
                    Some(_) => 30,
                };
                for _ in 0..tries {
                    let xt = pose_step(&x, &(d * alpha));
                    let rt = evaluate(&xt, trial)?;
                    if merit(&rt, &row_scale, &xt) < (1.0 - 1e-4 * alpha) * m0 {
                        std::mem::swap(eval, trial);
                        x = xt;
                        r = rt;
                        accepted = true;
                        let used = (0..6).map(|i| (d[i] * alpha).abs() / tr0[i]).fold(0.0, f64::max);
                        trust = if alpha < 1.0 { used } else { (2.0 * trust).min(1.0) };
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    // No decrease along the step: a local minimum of the residual (or a kink of
                    // the law, e.g. the friction cap): the wrench cannot be matched here. (`eval`
                    // and `r` are still those at x.)
                    status = if converged(&r) { SampleStatus::Converged } else { SampleStatus::Stalled };
                    break;
                }
                if len * alpha <= s.step_tolerance {
                    status = if converged(&r) { SampleStatus::Converged } else { SampleStatus::Stalled };
                    break;
                }
            } else {
                x = pose_step(&x, &d);
                r = evaluate(&x, eval)?;
                if len <= s.step_tolerance.max(1e-8) {
                    status = SampleStatus::Converged;
                    break;
                }
            }
        }
        let twist = before.twist(&x, dt);
        let w = eval.wrench.to_vector();
        let r = w - if stance { target } else { Vector6::zeros() };
        let e = pose_difference(&x, measured);
        Ok(FootSample {
            pose: x,
            twist,
            measured: *measured,
            stance,
            status,
            iterations,
            qp_solves: qp_calls,
            position_deviation: e.fixed_rows::<3>(0).norm(),
            rotation_deviation: e.fixed_rows::<3>(3).norm(),
            force_residual: Vector3::new(r[0], r[1], r[2]),
            moment_residual: Vector3::new(r[3], r[4], r[5]),
            grf: eval.grf,
            measured_grf,
            points: eval.points.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic generator (xorshift64), values in [−1, 1).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The dense box QP against the Clarabel slack problem it stands in for, on random
    /// stance-like problems (row-normalised `a`, residuals the box cannot absorb, both weightings,
    /// the active set carried from one problem to the next as in the SQP): the dense solution
    /// stays in the box, is near Clarabel's, and its objective is not above that of Clarabel's
    /// answer clamped into the box.
    /// Swing's least-distance step against the Clarabel problem it stands in for, on clearance
    /// rows of a foot's shape (8 points of a 0.2 × 0.08 m sole, tilted up to 0.3 rad, the
    /// points 0–2 cm below clearance): feasible, not worse than Clarabel's and close to it.
    #[test]
    fn swing_least_distance_step_matches_clarabel() {
        let h = [1.0, 1.0, 1.0, 0.01, 0.01, 0.01];
        let hv = Vector6::from_column_slice(&h);
        let npts = 8;
        let mut qp = FootQp::new(0, npts, &h, SLACK_WEIGHT).unwrap();
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let n = Vector3::new(0.0, 1.0, 0.0);
        let mut active_rows = 0;
        for case in 0..300 {
            let tilt = Vector3::new(0.3 * rng.next(), 0.3 * rng.next(), 0.3 * rng.next());
            let rot = exp3(&tilt);
            for i in 0..npts {
                let b = Vector3::new(0.1 * (i % 4) as f64 / 1.5 - 0.1, -0.05, 0.04 * if i < 4 { 1.0 } else { -1.0 });
                qp.set_clearance_row(i, &n, &(rot * b), 0.01 * (rng.next() - 1.0));
            }
            let e = Vector6::from_fn(|i, _| if i < 3 { 0.02 } else { 0.2 } * rng.next());
            let free = -e;
            let d = qp.nearest_clear_step(&hv, &free).unwrap().expect("the least-distance solver solves it");
            let he = hv.component_mul(&e);
            let solver = &mut qp.swing;
            solver.update_q(&he.as_slice().to_vec()).unwrap();
            solver.update_A(&qp.a_swing).unwrap();
            solver.update_b(&qp.b_swing).unwrap();
            solver.solve();
            assert!(qp_status(solver.solution.status).is_none(), "case {case}: {:?}", solver.solution.status);
            let dc = Vector6::from_column_slice(&solver.solution.x[..6]);
            let objective = |d: &Vector6<f64>| 0.5 * (d + e).dot(&hv.component_mul(&(d + e)));
            let mut tight = 0;
            for i in 0..npts {
                let ad: f64 = (0..6).map(|j| qp.a_swing[j * npts + i] * d[j]).sum();
                assert!(ad <= qp.b_swing[i] + 1e-12, "case {case}: row {i} violated by {}", ad - qp.b_swing[i]);
                tight += usize::from(ad > qp.b_swing[i] - 1e-9);
            }
            // The KKT conditions, which prove it optimal: H (δ − δ₀) + a_swingᵀ λ = 0, λ ≥ 0,
            // λ_i (b_i − a_i δ) = 0.
            let lambda = &qp.ldp_lambda;
            for j in 0..6 {
                let g = h[j] * (d[j] - free[j]) + (0..npts).map(|i| qp.a_swing[j * npts + i] * lambda[i]).sum::<f64>();
                assert!(g.abs() < 1e-12, "case {case}: stationarity {g} in {j}");
            }
            for i in 0..npts {
                let ad: f64 = (0..6).map(|j| qp.a_swing[j * npts + i] * d[j]).sum();
                assert!(lambda[i] >= 0.0 && (lambda[i] * (qp.b_swing[i] - ad)).abs() < 1e-14, "case {case}: λ_{i} = {}", lambda[i]);
            }
            assert!(objective(&d) <= objective(&dc) * (1.0 + 1e-8) + 1e-15, "case {case}: dense {}, Clarabel {}", objective(&d), objective(&dc));
            // Close to Clarabel's in the objective's metric (its accuracy; the rotations weigh
            // 10⁻² and Clarabel leaves them a few µrad off where the rows nearly tie).
            let gap = (d - dc).zip_map(&hv, |x, w| (x * w.sqrt()).abs()).max();
            assert!(gap < 1e-6, "case {case}: dense {d:?}, Clarabel {dc:?}");
            active_rows += tight;
        }
        assert!(active_rows > 300, "{active_rows} tight rows: the cases constrain the step");
    }

    #[test]
    fn dense_box_qp_matches_clarabel() {
        let h = [1.0, 1.0, 1.0, 0.01, 0.01, 0.01];
        let hv = Vector6::from_column_slice(&h);
        let mut qp = FootQp::new(0, 8, &h, SLACK_WEIGHT).unwrap();
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut active = [Bound::Free; 6];
        let (mut bound, mut free) = (0, 0);
        for case in 0..400 {
            let force_first = case % 2 == 0;
            let mut a = Matrix6::from_fn(|_, _| rng.next());
            for i in 0..6 {
                let norm = a.row(i).norm();
                a.set_row(i, &(a.row(i) / norm));
            }
            let rhs = Vector6::from_fn(|_, _| 0.01 * rng.next());
            let he = Vector6::from_fn(|i, _| h[i] * 0.02 * rng.next());
            let hi = Vector6::from_fn(|_, _| 0.004 * (rng.next() + 1.0));
            let lo = Vector6::from_fn(|_, _| -0.004 * (rng.next() + 1.0));
            let mf = if force_first { MOMENT_SLACK_FACTOR } else { 1.0 };
            let w = Vector6::new(1.0, 1.0, 1.0, mf, mf, mf) * SLACK_WEIGHT;
            let q = BoxQp { a: &a, b: &rhs, he: &he, h: &hv, w: &w, lo: &lo, hi: &hi };
            let d = dense_box_step(&q, &mut active).expect("the dense active-set method solves it");
            let mut b = [0.0; 18];
            b[..6].copy_from_slice(rhs.as_slice());
            b[6..12].copy_from_slice(hi.as_slice());
            b[12..].copy_from_slice((-lo).as_slice());
            let mut qv = [0.0; 12];
            qv[..6].copy_from_slice(he.as_slice());
            let solver = if force_first { &mut qp.stance_force_first } else { &mut qp.stance };
            solver.update_q(&qv.to_vec()).unwrap();
            solver.update_A(&stance_values(&a, true)).unwrap();
            solver.update_b(&b.to_vec()).unwrap();
            solver.solve();
            assert!(qp_status(solver.solution.status).is_none(), "case {case}: {:?}", solver.solution.status);
            let dc = Vector6::from_column_slice(&solver.solution.x[..6]);
            let objective = |d: &Vector6<f64>| {
                let s = a * d - rhs;
                0.5 * d.dot(&hv.component_mul(d)) + he.dot(d) + 0.5 * s.dot(&w.component_mul(&s))
            };
            assert!((0..6).all(|i| lo[i] <= d[i] && d[i] <= hi[i]), "case {case}: {d:?} outside the box");
            // Clarabel's answer may leave the box by its tolerance: clamped into it, it is a
            // feasible point, which the QP's solution cannot be worse than.
            let (fd, fc) = (objective(&d), objective(&dc.zip_zip_map(&lo, &hi, |x, l, u| x.clamp(l, u))));
            assert!(fd <= fc + 1e-10 * fc.abs(), "case {case}: dense {fd}, Clarabel clamped into the box {fc}");
            assert!((d - dc).amax() < 1e-4, "case {case}: dense {d:?}, Clarabel {dc:?}");
            let n = active.iter().filter(|b| **b != Bound::Free).count();
            (bound, free) = (bound + n, free + 6 - n);
        }
        assert!(bound > 400 && free > 400, "bound {bound}, free {free}: both kinds of solutions");
    }
}
