//! When a linearly implicit step is not to be trusted, and how it is taken again.
//!
//! The step ([`crate::simulation`]) linearises the contact law at the step's start. The
//! exponential normal springs stiffen by `e^{d₂ Δh}` over a height change `Δh`: at 600 Hz a point
//! that moves 1.5 mm in one step ends at 11 times the force the linearisation allowed for, the
//! step overshoots, the next one overshoots back, and the loop diverges by a period-two
//! oscillation (the built-in trial's left push-off, the toe points, 2026-12-22). A check after
//! each step compares every point's normal force with the start's linearisation along the
//! motion the step made, `F_n + ∂F_n/∂h Δh + ∂F_n/∂ḣ Δḣ`; where they differ by more than
//! [`crate::SimulationSettings::linearisation_tolerance`] of the force (default a quarter; floor
//! [`FORCE_FLOOR`]), or where the step diverged, the step is taken again as two half steps, each
//! checked the same way, down to [`crate::SimulationSettings::max_halvings`] levels (default 4). On subject01's right stride
//! the mismatch has a median of 6·10⁻⁴ and a largest of 0.18 (at the push-offs, 0.77 and 1.38 s):
//! no step is taken again and nothing changes, bit for bit. On the built-in trial the default
//! step reaches 0.25–1.6 at push-off, where it is halved.

use crate::error::ControlError;
use crate::simulation::Simulator;
use osc_contact::ContactState;

/// Forces below this do not count as the scale of the mismatch \[N\].
pub const FORCE_FLOOR: f64 = 10.0;

/// The most levels of halving [`crate::SimulationSettings::max_halvings`] may ask for (steps of
/// `dt/1024`).
pub const MAX_HALVINGS: usize = 10;

/// Per point, what the step's linearisation of its normal force started from.
#[derive(Clone, Copy, Debug, Default)]
struct NormalStart {
    force: f64,
    height: f64,
    normal_velocity: f64,
    dn_dh: f64,
    dn_dhdot: f64,
}

/// The state at a step's start, kept to take the step again: the configuration, the
/// velocities, the contact state and each point's normal-force linearisation. Allocated once.
#[derive(Clone, Debug)]
pub struct StepStart {
    q: Vec<f64>,
    v: Vec<f64>,
    state: ContactState,
    normal: Vec<NormalStart>,
}

impl StepStart {
    pub fn new(sim: &Simulator, q: &[f64], v: &[f64]) -> Self {
        StepStart {
            q: q.to_vec(),
            v: v.to_vec(),
            state: sim.contact_state.clone(),
            normal: vec![NormalStart::default(); sim.contact_output.points.len()],
        }
    }

    /// Keeps `(q, v)`, the contact state and the linearisation of the evaluation `sim` holds
    /// (its [`Simulator::observe`] at `(q, v)`).
    pub fn save(&mut self, sim: &Simulator, q: &[f64], v: &[f64]) {
        self.q.copy_from_slice(q);
        self.v.copy_from_slice(v);
        self.state.points.copy_from_slice(&sim.contact_state.points);
        for ((n, pc), jac) in self.normal.iter_mut().zip(&sim.contact_output.points).zip(&sim.point_jacobians) {
            *n = NormalStart {
                force: pc.force.normal,
                height: pc.kinematics.height,
                normal_velocity: pc.kinematics.normal_velocity,
                dn_dh: jac.dn_dh,
                dn_dhdot: jac.dn_dhdot,
            };
        }
    }

    /// Puts `(q, v)` and the contact state back.
    pub fn restore(&self, sim: &mut Simulator, q: &mut [f64], v: &mut [f64]) {
        q.copy_from_slice(&self.q);
        v.copy_from_slice(&self.v);
        sim.contact_state.points.copy_from_slice(&self.state.points);
    }

    /// The largest relative mismatch, over the points, between the normal force of the
    /// evaluation `sim` holds now (at the step's end) and the linearisation saved at its start.
    pub fn linearisation_error(&self, sim: &Simulator) -> f64 {
        self.normal.iter().zip(&sim.contact_output.points).fold(0.0, |worst, (n, pc)| {
            let k = &pc.kinematics;
            let linear = n.force + n.dn_dh * (k.height - n.height) + n.dn_dhdot * (k.normal_velocity - n.normal_velocity);
            let scale = n.force.max(pc.force.normal).max(FORCE_FLOOR);
            worst.max((pc.force.normal - linear).abs() / scale)
        })
    }
}

/// What a checked step needs of its caller: the reference at a time, the observation (the
/// controller and the contact at the current state, against the reference at `t`) and the
/// integration over `dt` from there.
pub trait SteppedLoop {
    /// Sets the reference to time `t` and observes the state `(q, v)` against it.
    fn observe_at(&mut self, t: f64, q: &[f64], v: &[f64]) -> Result<(), ControlError>;
    /// Integrates `(q, v)` over `dt` from `t` (after an observation at `t`).
    fn advance_by(&mut self, t: f64, dt: f64, q: &mut [f64], v: &mut [f64]) -> Result<(), ControlError>;
    fn simulator(&mut self) -> &mut Simulator;
}

/// One step of `dt` from `t` (observed there) to `t_end` (the caller's clock, `t + dt` up to
/// rounding), ending observed at `t_end`; taken again as two checked half steps where the
/// linearisation check fails or the step diverged ([`ControlError::Diverged`], returned as it
/// is at the last level), `level` halvings deep at most the simulator's `max_halvings`
/// (and `starts.len() − 1`). `starts[level]` keeps the start of a step at that level. Returns
/// how many steps were taken again.
pub fn checked_step<L: SteppedLoop>(
    lp: &mut L,
    starts: &mut [StepStart],
    level: usize,
    (t, t_end): (f64, f64),
    dt: f64,
    q: &mut [f64],
    v: &mut [f64],
) -> Result<usize, ControlError> {
    if level >= starts.len() {
        return Err(ControlError::BadInput(format!("checked_step at halving level {level} with {} step starts (one per level needed)", starts.len())));
    }
    starts[level].save(lp.simulator(), q, v);
    let outcome = lp.advance_by(t, dt, q, v).and_then(|()| lp.observe_at(t_end, q, v));
    let sim = lp.simulator();
    let (tolerance, levels) = (sim.settings.linearisation_tolerance, sim.settings.max_halvings);
    let last_level = level >= levels.min(starts.len() - 1);
    match outcome {
        // A step that diverged is taken again in halves too, while levels are left.
        Err(ControlError::Diverged { .. }) if !last_level => {}
        Err(e) => return Err(e),
        Ok(()) if last_level || starts[level].linearisation_error(sim) <= tolerance => return Ok(0),
        Ok(()) => {}
    }
    starts[level].restore(lp.simulator(), q, v);
    lp.observe_at(t, q, v)?;
    let t_mid = t + 0.5 * dt;
    let first = checked_step(lp, starts, level + 1, (t, t_mid), 0.5 * dt, q, v)?;
    let second = checked_step(lp, starts, level + 1, (t_mid, t_end), 0.5 * dt, q, v)?;
    Ok(1 + first + second)
}
