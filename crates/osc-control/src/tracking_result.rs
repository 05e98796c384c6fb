//! What a tracking run produced: time series of the simulated and reference motion, torques,
//! residuals, ground reactions and foot poses, the metrics of METHOD §8 and the wall times.

use osc_contact::GroundReaction;
use osc_core::spatial::{Se3, Vector3};
use osc_io::table::Table;

/// One contact point at one sample of the simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSample {
    /// Application point, world \[m\].
    pub position: Vector3<f64>,
    /// Height above the ground \[m\] (negative: penetration).
    pub height: f64,
    /// Normal force \[N\].
    pub normal_force: f64,
    /// Tangential velocity relative to the belt \[m/s\].
    pub slip: Vector3<f64>,
    /// The contact state's set point of the point's shear spring (world, on the plane) \[m\]:
    /// the Anderson law moves it (relative to the belt) only where friction limits the force.
    /// The other laws carry it with the belt.
    pub set_point: Vector3<f64>,
}

/// The time series of one foot (samples as [`TrackingResult::time`]).
#[derive(Clone, Debug)]
pub struct FootSeries {
    /// The foot's body (the frame the controller tracks and the loads are applied to).
    pub body: String,
    /// Foot poses by forward kinematics of the filtered measured coordinates.
    pub measured: Vec<Se3>,
    /// The optimal foot trajectory (METHOD §5), smoothed as the controller follows it.
    pub optimal: Vec<Se3>,
    pub simulated: Vec<Se3>,
    pub grf_measured: Vec<GroundReaction>,
    pub grf_simulated: Vec<GroundReaction>,
    /// The contact model's GRF along the reference (the foot rigid at its optimal pose and
    /// velocity as the controller follows them, the solver's contact state carried along).
    pub grf_reference: Vec<GroundReaction>,
    /// Measured normal force above the stance threshold.
    pub stance: Vec<bool>,
    /// Per sample, the foot's contact points.
    pub points: Vec<Vec<PointSample>>,
}

/// Wall time of each stage \[s\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallTime {
    /// The measured coordinates' filter and splines (two halves of the coordinates, one on a
    /// second thread, with `parallel`).
    pub filter: f64,
    /// The ground, the contact model and the measured feet.
    pub measured_feet: f64,
    /// The optimal foot trajectories and the feet's references (a thread per foot with
    /// `parallel`).
    pub optimal_feet: f64,
    /// The simulation, and beside it (on a second thread with `parallel`) the reference's
    /// GRF and the inverse dynamics the metrics compare with.
    pub simulate: f64,
    /// Assembling the result.
    pub metrics: f64,
    pub total: f64,
}

/// The result of [`crate::track()`].
#[derive(Clone, Debug)]
pub struct TrackingResult {
    pub model_name: String,
    /// The model's coordinates (dofs), in q order.
    pub coordinate_names: Vec<String>,
    /// Per coordinate: rotational (radians inside, degrees in files) or translational.
    pub rotational: Vec<bool>,
    /// Body names and parents (index into `bodies`, `None` for a body on the ground).
    pub bodies: Vec<(String, Option<usize>)>,
    pub body_mass: f64,
    /// Sample times of every series \[s\] (the simulated span: settle time plus analysed range).
    pub time: Vec<f64>,
    /// The analysed range \[s\] (metrics cover it).
    pub time_range: (f64, f64),
    /// Simulated coordinates, one row per sample (nq entries).
    pub q: Vec<Vec<f64>>,
    pub v: Vec<Vec<f64>>,
    /// Generalized forces applied by the controller (nv per row) over the step from each sample
    /// ([`crate::Simulator::applied`]: the controller's torques at the step's end, as the implicit
    /// step integrates them; at the last sample, at the sample); the root joint's are the residuals.
    pub tau: Vec<Vec<f64>>,
    /// Filtered measured coordinates at the same samples.
    pub q_reference: Vec<Vec<f64>>,
    /// Pelvis residuals in RRA's form: `[FX, FY, FZ, MX, MY, MZ]`, ground axes, force \[N\] and
    /// moment \[N·m\] about the root body's origin.
    pub residuals: Vec<[f64; 6]>,
    pub feet: Vec<FootSeries>,
    /// Per sample, every body's origin (world) in `bodies` order.
    pub body_origins: Vec<Vec<Vector3<f64>>>,
    /// Inverse dynamics of the same filtered data with the measured loads (OpenSim ID columns).
    pub inverse_dynamics: Table,
    /// Times of the motion's samples dropped as repeats of the instant before them (less than
    /// [`osc_io::filter::opensim::SAME_INSTANT`] later: an integrator's output, such as RRA's) \[s\].
    pub motion_repeated_instants: Vec<f64>,
    /// Samples whose optimal-foot solve did not converge, per foot.
    pub optimal_feet_unconverged: Vec<usize>,
    /// Simulation steps whose task-space inverse needed regularisation (smallest pivot of
    /// `J M⁻¹ Jᵀ` below 1e-8 relative): near-singular foot Jacobians.
    pub regularised_steps: usize,
    /// Steps taken again as half steps where the contact law's linearisation failed
    /// ([`crate::step_control`]), counting each level.
    pub halved_steps: usize,
    /// The belt velocity read from the measured feet ([`osc_opt::estimate_belt_velocity`]);
    /// `None` where no foot is loaded. Whether it was used is [`crate::TrackSettings::estimate_belt`].
    pub belt_estimate: Option<osc_opt::BeltEstimate>,
    /// The belt velocity the run used (given, or the estimate) \[m/s\].
    pub belt_velocity: Vector3<f64>,
    pub wall_time: WallTime,
    /// METHOD §8 metrics, in the `metrics.json` schema.
    pub metrics: serde_json::Value,
}

impl TrackingResult {
    /// Index of the first sample in the analysed range and one past the last.
    pub fn analysed(&self) -> std::ops::Range<usize> {
        let (t0, t1) = self.time_range;
        let a = self.time.iter().position(|&t| t >= t0 - 1e-9).unwrap_or(self.time.len());
        let b = self.time.iter().rposition(|&t| t <= t1 + 1e-9).map_or(a, |k| k + 1);
        a..b.max(a)
    }
}
