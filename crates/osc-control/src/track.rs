//! The tracking pipeline (paper §3, METHOD §5–8): filter the measured coordinates → measured
//! feet → optimal feet → one forward simulation under the operational-space controller with the
//! contact model in the loop → metrics.

use crate::controller::{FootTarget, OscController};
use crate::error::ControlError;
use crate::initial_state::initial_state;
use crate::metrics::compute_metrics;
use crate::reference::TrackingReference;
use crate::simulation::{distal_dofs, SimulationSettings, Simulator, StepReference};
use crate::step_control::{checked_step, SteppedLoop, StepStart};
use crate::track_settings::{TrackSettings, BELT_GUARD};
use crate::tracking_result::{FootSeries, PointSample, TrackingResult, WallTime};
use nalgebra::{Matrix6, Vector6};
use crate::settings::{ControllerSettings, CoordinateGains};
use osc_contact::{ContactModel, ContactState, FootEvaluation, Ground, GroundReaction, PointState, RigidFoot, WrenchPoint};
use osc_core::spatial::{Force, Se3, Vector3};
use osc_core::{get_frame_placement, Data, FrameId, Model, TaskSpace};
use osc_io::coordinate_splines::CoordinateSplines;
use osc_io::inverse_dynamics::{inverse_dynamics_of, AppliedLoads};
use osc_io::osim::OsimModel;
use osc_io::table::Table;
use crate::foot_flat::foot_flat_poses;
use osc_opt::{differentiate, estimate_belt_velocity, measurement_of, BeltEstimate, FootMotion, opensim_contact, opensim_contact_levelled, FootTrajectorySolver, OpenSimFoot, SampleStatus, Solution};
use std::time::Instant;

fn bad(msg: String) -> ControlError {
    ControlError::BadInput(msg)
}

/// Tracks `motion` (OpenSim IK coordinates) of `osim` under `loads` (the ExternalLoads and their
/// data table: one force per foot, applied to the foot bodies `calcn_r`/`calcn_l`, expressed in
/// ground) over `time_range` (default: the span both files cover).
pub fn track(
    osim: &OsimModel,
    motion: &Table,
    loads: &AppliedLoads,
    settings: &TrackSettings,
    time_range: Option<(f64, f64)>,
) -> Result<TrackingResult, ControlError> {
    let start = Instant::now();
    let mut wall = WallTime::default();
    let model = &osim.model;
    let mut opt = settings.optimisation.clone();
    let (a0, a1, s0) = analysed_range(motion, &loads.data, time_range, settings.settle_time)?;

    // Filter.
    let t = Instant::now();
    let coordinates = coordinate_splines(osim, motion, settings.lowpass_hz, opt.parallel)?;
    wall.filter = t.elapsed().as_secs_f64();

    // Measured feet: the loads per foot, the ground, the contact model and the measurement.
    let t = Instant::now();
    let up = -model.gravity() / model.gravity().norm();
    let ground_height = match settings.ground_height {
        Some(h) => h,
        None => estimate_ground_height(&loads.data, loads, &up, settings.stance_threshold)?,
    };
    let ground = Ground::new(up * ground_height, up, opt.belt_velocity)?;
    let (contact, rigid_feet) = opensim_contact(model, &opt, ground)?;
    let (grf, foot_specs) = foot_columns(loads, &contact)?;
    let measurement = measurement_of(model, &coordinates.splines, &grf, &foot_specs, (s0, a1), &opt)?;
    let belt_estimate = belt_of(&measurement, &ground, &opt, settings.estimate_belt)?;
    if let (true, Some(e)) = (settings.estimate_belt, belt_estimate) {
        opt.belt_velocity = e.velocity; // the contact models below put it on the ground
    }
    let (contact, rigid_feet) = if settings.level_soles {
        let flat: Vec<Se3> = foot_flat_poses(&measurement, &up)?.into_iter().map(|(_, x)| x).collect();
        opensim_contact_levelled(model, &opt, ground, &flat)?
    } else if settings.estimate_belt {
        opensim_contact(model, &opt, ground)?
    } else {
        (contact, rigid_feet)
    };
    wall.measured_feet = t.elapsed().as_secs_f64();

    // Optimal feet.
    let t = Instant::now();
    let mut solver = FootTrajectorySolver::new(opt.clone(), &contact, rigid_feet.clone())?;
    let solution = solver.solve(&measurement)?;
    let body_weight = model.total_mass() * model.gravity().norm();
    let motions = reference_motions(&solution, settings, &opt, body_weight)?;
    wall.optimal_feet = t.elapsed().as_secs_f64();

    // Simulate.
    let t = Instant::now();
    let nfeet = contact.feet().len();
    let frames: Vec<FrameId> = contact.feet().iter().map(|f| f.frame).collect();
    let reference = TrackingReference {
        t0: measurement.time[0],
        h: 1.0 / opt.sample_rate,
        feet: motions,
        wrenches: measurement.feet.iter().map(|f| f.wrenches.clone()).collect(),
        coordinates: &coordinates.splines,
    };
    let n = reference.nsamples();
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = Data::new(model);
    let (mut q_ref, mut v_ref, mut a_ref) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let targets: Vec<FootTarget> = (0..nfeet).map(|f| reference.foot_target(f, reference.t0)).collect();
    reference.coordinates_into(reference.t0, &mut q_ref, &mut v_ref, &mut a_ref);
    let mut task = TaskSpace::new(model, &frames)?;
    let (mut q, mut v) = initial_state(model, &mut data, &mut task, &q_ref, &v_ref, &targets)?;
    osc_core::forward_kinematics(model, &mut data, &q)?;
    let controller = OscController::new(model, &frames, controller_settings(model, &contact, &frames, settings))?;
    let sim_settings = SimulationSettings { dt: settings.dt(), ..settings.simulation.clone() };
    let mut sim = Simulator::new(model, &data, controller, contact, sim_settings)?;
    sim.set_expected_wrench(settings.expected_wrench);
    // The contact state the optimal feet were solved with (set points under the measured feet
    // at the first sample), not one under the simulation's initial feet.
    for (f, foot) in rigid_feet.iter().enumerate() {
        foot.reset_state(&sim.contact, &measurement.feet[f].poses[0], &mut sim.contact_state)?;
    }
    let initial_feet: Vec<Se3> = measurement.feet.iter().map(|f| f.poses[0]).collect();
    // Beside the simulation, on a second thread with `parallel`: the reference's GRF and
    // the inverse dynamics of the same data, which the metrics compare with.
    let side_contact = sim.contact.clone();
    let side = || -> Result<_, ControlError> {
        let grf = reference_grf(&side_contact, &rigid_feet, &reference, &initial_feet)?;
        Ok((grf, inverse_dynamics_of(osim, &coordinates, Some(loads), Some((a0, a1)))?))
    };
    let bodies = body_list(model);
    let mut rec = Recorder::new(nfeet, n);
    let mut regularised_steps = 0;
    let mut halved_steps = 0;
    let substeps = settings.substeps;
    let time_of = |k: usize, sub: usize| reference.t0 + (k as f64 + sub as f64 / substeps as f64) * reference.h;
    let dt = sim.settings.dt;
    let mut starts: Vec<StepStart> = (0..=sim.settings.max_halvings).map(|_| StepStart::new(&sim, &q, &v)).collect();
    let simulate = || -> Result<(), ControlError> {
        let mut lp = TrackLoop {
            model,
            data: &mut data,
            sim: &mut sim,
            reference: &reference,
            targets,
            expected: vec![Force::zero(); nfeet],
            q_ref,
            v_ref,
            a_ref,
            rec: &mut rec,
            record_applied_at: None,
        };
        lp.observe_at(time_of(0, 0), &q, &v)?;
        for k in 0..n {
            for sub in 0..substeps {
                // The state at `time`, observed (by the previous step, or above).
                let time = time_of(k, sub);
                if lp.sim.controller.task().min_pivot < 1e-6 {
                    regularised_steps += 1;
                }
                if sub == 0 {
                    lp.rec.record(model, lp.data, lp.sim, &bodies, (&q, &v), &lp.q_ref)?;
                }
                if k + 1 == n {
                    break;
                }
                lp.record_applied_at = (sub == 0).then_some(time);
                halved_steps += checked_step(&mut lp, &mut starts, 0, (time, time_of(k, sub + 1)), dt, &mut q, &mut v)?;
            }
        }
        drop(lp);
        rec.last_residuals(model, &data);
        Ok(())
    };
    // Where the system gives no thread, the side job runs after the simulation.
    let (simulated, side) = osc_core::parallel::beside(opt.parallel, simulate, side);
    simulated?;
    let (grf_reference, id) = side?;
    wall.simulate = t.elapsed().as_secs_f64();

    // The metrics.
    let t = Instant::now();
    let feet = (0..nfeet)
        .map(|f| FootSeries {
            body: sim.contact.feet()[f].frame_name.clone(),
            measured: solution.feet[f].iter().map(|s| s.measured).collect(),
            optimal: reference.feet[f].iter().map(|m| m.pose).collect(),
            simulated: std::mem::take(&mut rec.foot_poses[f]),
            grf_measured: solution.feet[f].iter().map(|s| s.measured_grf).collect(),
            grf_simulated: std::mem::take(&mut rec.grf[f]),
            grf_reference: grf_reference[f].clone(),
            stance: solution.feet[f].iter().map(|s| s.measured_grf.normal_force > settings.stance_threshold).collect(),
            points: std::mem::take(&mut rec.points[f]),
        })
        .collect();
    let mut result = TrackingResult {
        model_name: model.name().to_string(),
        coordinate_names: model.dof_names().to_vec(),
        rotational: coordinates.rotational(),
        bodies: bodies.iter().map(|(name, _, parent)| (name.clone(), *parent)).collect(),
        body_mass: model.total_mass(),
        time: measurement.time.clone(),
        time_range: (a0, a1),
        q: rec.q,
        v: rec.v,
        tau: rec.tau,
        q_reference: rec.q_reference,
        residuals: rec.residuals,
        feet,
        body_origins: rec.body_origins,
        inverse_dynamics: id,
        motion_repeated_instants: coordinates.processing.repeated_instants().iter().map(|&i| coordinates.processing.input_time()[i]).collect(),
        optimal_feet_unconverged: solution
            .feet
            .iter()
            .map(|f| f.iter().filter(|s| s.status != SampleStatus::Converged).count())
            .collect(),
        regularised_steps,
        halved_steps,
        belt_estimate,
        belt_velocity: opt.belt_velocity,
        wall_time: wall,
        metrics: serde_json::Value::Null,
    };
    result.wall_time.metrics = t.elapsed().as_secs_f64();
    result.wall_time.total = start.elapsed().as_secs_f64();
    result.metrics = compute_metrics(&result, sim.contact.law(), settings)?;
    Ok(result)
}

/// The feet's reference motions: each foot's optimal poses differentiated smoothly (weighted
/// towards the loaded samples and freed near the stance/swing switches, as the settings say),
/// each foot on its own thread with `parallel`.
fn reference_motions(solution: &Solution, settings: &TrackSettings, opt: &osc_opt::Settings, body_weight: f64) -> Result<Vec<Vec<FootMotion>>, ControlError> {
    let motions = osc_opt::map_in_parallel(opt.parallel, &solution.feet, |foot| {
        let poses: Vec<_> = foot.iter().map(|s| s.pose).collect();
        let (window, eps) = settings.reference_transition;
        if settings.reference_load_weight == 0.0 && (window == 0.0 || eps == 1.0) {
            return differentiate(&solution.time, &poses, opt.differentiation_cutoff);
        }
        let mut w: Vec<f64> = foot
            .iter()
            .map(|s| 1.0 + settings.reference_load_weight * (s.measured_grf.normal_force.max(0.0) / body_weight).powi(4))
            .collect();
        // Within `window` of a stance/swing switch the spline may leave the samples.
        let half = (window * opt.sample_rate).round() as usize;
        let mut near = vec![false; foot.len()];
        for k in 1..foot.len() {
            if foot[k].stance != foot[k - 1].stance {
                near[k.saturating_sub(half)..(k + half).min(foot.len())].iter_mut().for_each(|x| *x = true);
            }
        }
        w.iter_mut().zip(&near).filter(|(_, n)| **n).for_each(|(x, _)| *x *= eps);
        osc_opt::differentiate_weighted(&solution.time, &poses, opt.differentiation_cutoff, Some(&w))
    })?;
    Ok(motions)
}

/// The belt velocity read from the measured feet (`None` where no foot is loaded, unless it is to
/// be used: then that is an error), and the guard of [`TrackSettings::estimate_belt`]: no belt
/// while the loaded feet ride at more than [`BELT_GUARD`] is refused.
fn belt_of(m: &osc_opt::Measurement, ground: &Ground, opt: &osc_opt::Settings, estimate: bool) -> Result<Option<BeltEstimate>, ControlError> {
    let e = match estimate_belt_velocity(m, ground, 0.5) {
        Ok(e) => e,
        Err(err) if estimate => return Err(err.into()),
        Err(_) => return Ok(None),
    };
    if !estimate && opt.belt_velocity == Vector3::zeros() && e.velocity.norm() > BELT_GUARD {
        let v = e.velocity;
        return Err(bad(format!(
            "the loaded feet ride at ({:.3}, {:.3}, {:.3}) m/s (median of {} samples) but the belt velocity is zero: \
             a treadmill trial? give its belt velocity, or let it be estimated (belt_velocity 'estimate')",
            v.x, v.y, v.z, e.samples
        )));
    }
    Ok(Some(e))
}

/// The controller settings of the run: the tracker's distal-joint gains on the dofs that move a
/// contact body but no foot frame, unless the settings name those coordinates themselves.
fn controller_settings(model: &Model, contact: &ContactModel, frames: &[FrameId], settings: &TrackSettings) -> ControllerSettings {
    let mut c = settings.controller.clone();
    if let Some(kp) = settings.distal_joint_kp {
        let named: Vec<CoordinateGains> = std::mem::take(&mut c.coordinate_gains);
        for k in distal_dofs(model, contact, frames) {
            c.coordinate_gains.push(CoordinateGains { coordinate: model.dof_names()[k].clone(), kp, kv: 2.0 * kp.sqrt() });
        }
        c.coordinate_gains.extend(named);
    }
    c
}

/// The contact model's GRF along the reference, per foot and sample: each foot rigid at its
/// reference pose and twist, the contact state carried from the optimal feet's initial one
/// (set points under the measured feet `initial`) and advanced once per sample, as the solver
/// does. What the tracker can at best reproduce.
fn reference_grf(
    contact: &ContactModel,
    feet: &[RigidFoot],
    reference: &TrackingReference,
    initial: &[Se3],
) -> Result<Vec<Vec<GroundReaction>>, ControlError> {
    let mut out = Vec::with_capacity(feet.len());
    let mut state = ContactState { points: vec![PointState::default(); contact.npoints()] };
    for (f, foot) in feet.iter().enumerate() {
        let motion = &reference.feet[f];
        foot.reset_state(contact, &initial[f], &mut state)?;
        let mut eval = FootEvaluation::new(foot);
        let mut grf = Vec::with_capacity(motion.len());
        for (k, m) in motion.iter().enumerate() {
            foot.evaluate_wrench(contact, &m.pose, &m.velocity, &state, WrenchPoint::FootOrigin, &mut eval)?;
            grf.push(eval.grf);
            if k + 1 < motion.len() {
                foot.advance_state(contact, &mut state, &eval, reference.h)?;
            }
        }
        out.push(grf);
    }
    Ok(out)
}

/// `(a0, a1, s0)`: the analysed range and the simulation's start (settle time earlier, within
/// the span both tables cover).
pub fn analysed_range(motion: &Table, grf: &Table, range: Option<(f64, f64)>, settle: f64) -> Result<(f64, f64, f64), ControlError> {
    let span = |t: &Table, what: &str| t.time_range().ok_or_else(|| bad(format!("the {what} table has no rows")));
    let (m0, m1) = span(motion, "motion")?;
    let (g0, g1) = span(grf, "ground reaction force")?;
    let (c0, c1) = (m0.max(g0), m1.min(g1));
    let (a0, a1) = range.unwrap_or((c0, c1));
    if !(a0 < a1) || a0 < c0 - 1e-9 || a1 > c1 + 1e-9 {
        return Err(bad(format!(
            "time range [{a0}, {a1}] s is not inside the span both the motion ({m0}–{m1} s) and the GRF ({g0}–{g1} s) cover"
        )));
    }
    Ok((a0, a1, (a0 - settle).max(c0)))
}

/// The filtered measured coordinates (OpenSim's ID processing), in the model's dof order: one
/// set for the measured feet, the joint reference and the inverse dynamics.
fn coordinate_splines(osim: &OsimModel, motion: &Table, lowpass_hz: Option<f64>, parallel: bool) -> Result<CoordinateSplines, ControlError> {
    if osim.model.nq() != osim.model.nv() {
        return Err(bad("the model has ball or free joints; OpenSim coordinates cannot be mapped to q".into()));
    }
    Ok(CoordinateSplines::new_in_parallel(osim, motion, lowpass_hz, parallel)?)
}

/// The GRF columns of each contact foot, renamed `f{k}_ground_force_v*`, `f{k}_ground_force_p*`,
/// `f{k}_ground_torque_*` (the names `opensim_measurement` reads), from the ExternalForce applied
/// to the foot's body.
pub fn foot_columns(loads: &AppliedLoads, contact: &osc_contact::ContactModel) -> Result<(Table, Vec<OpenSimFoot>), ControlError> {
    let data = &loads.data;
    let mut labels = Vec::new();
    let mut cols = Vec::new();
    let mut specs = Vec::new();
    for (k, foot) in contact.feet().iter().enumerate() {
        let force = loads
            .loads
            .forces
            .iter()
            .find(|f| f.enabled && f.applied_to_body == foot.frame_name)
            .ok_or_else(|| bad(format!("the external loads '{}' apply no force to the foot body {}", loads.loads.name, foot.frame_name)))?;
        for (what, frame) in [("force", &force.force_expressed_in_body), ("point", &force.point_expressed_in_body)] {
            if frame != "ground" {
                return Err(bad(format!("external force {}: its {what} is expressed in {frame}; only ground is supported", force.name)));
            }
        }
        let c = force.columns(data)?;
        let (Some(fc), Some(pc)) = (c.force, c.point) else {
            return Err(bad(format!("external force {} needs force and point columns in {}", force.name, data.name())));
        };
        let prefix = format!("f{k}_");
        for (name, idx) in [("ground_force_v", Some(fc)), ("ground_force_p", Some(pc)), ("ground_torque_", c.torque)] {
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                labels.push(format!("{prefix}{name}{axis}"));
                cols.push(match idx {
                    Some(i) => data.column_at(i[a])?.to_vec(),
                    None => vec![0.0; data.nrows()],
                });
            }
        }
        specs.push(OpenSimFoot::new(&foot.frame_name, &prefix));
    }
    // Named and sourced as the loads' table, so that errors about its values name that file.
    let name = if data.name().is_empty() { "grf by foot" } else { data.name() };
    let mut by_foot = Table::new(name, data.time().to_vec(), labels, cols)?;
    by_foot.set_source(data.source().map(str::to_string));
    Ok((by_foot, specs))
}

/// The median height (along `up`) of the measured COPs while their force exceeds `threshold`.
pub fn estimate_ground_height(data: &Table, loads: &AppliedLoads, up: &Vector3<f64>, threshold: f64) -> Result<f64, ControlError> {
    let mut heights = Vec::new();
    for force in loads.loads.forces.iter().filter(|f| f.enabled) {
        let c = force.columns(data)?;
        let (Some(fc), Some(pc)) = (c.force, c.point) else { continue };
        let col = |i: usize| data.column_at(i);
        let (f, p) = ([col(fc[0])?, col(fc[1])?, col(fc[2])?], [col(pc[0])?, col(pc[1])?, col(pc[2])?]);
        for r in 0..data.nrows() {
            let fv = Vector3::new(f[0][r], f[1][r], f[2][r]);
            if fv.dot(up) > threshold {
                heights.push(Vector3::new(p[0][r], p[1][r], p[2][r]).dot(up));
            }
        }
    }
    if heights.is_empty() {
        return Err(bad(format!("no sample of the loads '{}' exceeds {threshold} N: the ground height cannot be estimated", loads.loads.name)));
    }
    heights.sort_by(|a, b| a.total_cmp(b));
    Ok(heights[heights.len() / 2])
}

/// Every body with its joint and parent body: `(name, joint, parent index)`; a body's name is
/// the first frame on its joint.
fn body_list(model: &Model) -> Vec<(String, usize, Option<usize>)> {
    let mut out: Vec<(String, usize, Option<usize>)> = Vec::new();
    for j in 1..model.njoints() {
        let name = model.frames().iter().find(|f| f.joint == j).map_or_else(|| model.joint_names()[j].clone(), |f| f.name.clone());
        let parent = out.iter().position(|(_, pj, _)| *pj == model.parent(j));
        out.push((name, j, parent));
    }
    out
}

/// The simulation loop's side of [`checked_step`]: the reference at any time, the simulator and
/// the recorder of the applied torques of each sample's first step.
struct TrackLoop<'a, 'r> {
    model: &'a Model,
    data: &'a mut Data,
    sim: &'a mut Simulator,
    reference: &'a TrackingReference<'r>,
    targets: Vec<FootTarget>,
    expected: Vec<Force>,
    q_ref: Vec<f64>,
    v_ref: Vec<f64>,
    a_ref: Vec<f64>,
    rec: &'a mut Recorder,
    /// The start time of the step whose applied torques are a sample's (`None`: a later
    /// substep's).
    record_applied_at: Option<f64>,
}

impl SteppedLoop for TrackLoop<'_, '_> {
    fn observe_at(&mut self, t: f64, q: &[f64], v: &[f64]) -> Result<(), ControlError> {
        for (f, (target, expected)) in self.targets.iter_mut().zip(self.expected.iter_mut()).enumerate() {
            *target = self.reference.foot_target(f, t);
            *expected = self.reference.expected_wrench(f, t, &target.pose.trans);
        }
        self.reference.coordinates_into(t, &mut self.q_ref, &mut self.v_ref, &mut self.a_ref);
        let r = StepReference { targets: &self.targets, expected: &self.expected, q: &self.q_ref, v: &self.v_ref, a: &self.a_ref };
        self.sim.observe(self.model, self.data, t, q, v, &r)
    }

    fn advance_by(&mut self, t: f64, dt: f64, q: &mut [f64], v: &mut [f64]) -> Result<(), ControlError> {
        let r = StepReference { targets: &self.targets, expected: &self.expected, q: &self.q_ref, v: &self.v_ref, a: &self.a_ref };
        let full = self.sim.settings.dt;
        self.sim.settings.dt = dt;
        let advanced = self.sim.advance(self.model, self.data, t, q, v, &r);
        self.sim.settings.dt = full;
        advanced?;
        if self.record_applied_at == Some(t) {
            self.rec.applied(self.model, self.data, self.sim.applied.as_slice());
        }
        Ok(())
    }

    fn simulator(&mut self) -> &mut Simulator {
        self.sim
    }
}

/// The per-sample series the loop records.
struct Recorder {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
    q_reference: Vec<Vec<f64>>,
    residuals: Vec<[f64; 6]>,
    foot_poses: Vec<Vec<osc_core::spatial::Se3>>,
    grf: Vec<Vec<osc_contact::GroundReaction>>,
    points: Vec<Vec<Vec<PointSample>>>,
    body_origins: Vec<Vec<Vector3<f64>>>,
}

impl Recorder {
    fn new(nfeet: usize, n: usize) -> Self {
        Recorder {
            q: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            tau: Vec::with_capacity(n),
            q_reference: Vec::with_capacity(n),
            residuals: Vec::with_capacity(n),
            foot_poses: vec![Vec::with_capacity(n); nfeet],
            grf: vec![Vec::with_capacity(n); nfeet],
            points: vec![Vec::with_capacity(n); nfeet],
            body_origins: Vec::with_capacity(n),
        }
    }

    /// Replaces the last sample's torques by those the step from it applied, and adds their
    /// residuals.
    /// residuals; called again for the same sample (a step taken again), it replaces them.
    fn applied(&mut self, model: &Model, data: &Data, tau: &[f64]) {
        if let Some(t) = self.tau.last_mut() {
            t.copy_from_slice(tau);
            let w = residual_wrench(model, data, tau);
            if self.residuals.len() < self.tau.len() {
                self.residuals.push(w);
            } else if let Some(last) = self.residuals.last_mut() {
                *last = w;
            }
        }
    }

    /// The residuals of the last sample, which no step follows: of the controller's torques.
    fn last_residuals(&mut self, model: &Model, data: &Data) {
        if let Some(t) = self.tau.last().filter(|_| self.residuals.len() < self.tau.len()) {
            self.residuals.push(residual_wrench(model, data, t));
        }
    }

    /// The state in `data` (after the controller and the contact evaluation at a sample).
    fn record(
        &mut self,
        model: &Model,
        data: &Data,
        sim: &Simulator,
        bodies: &[(String, usize, Option<usize>)],
        (q, v): (&[f64], &[f64]),
        q_ref: &[f64],
    ) -> Result<(), ControlError> {
        self.q.push(q.to_vec());
        self.v.push(v.to_vec());
        // The residuals follow with the torques the step applies ([`Recorder::applied`]).
        self.tau.push(sim.controller.tau.as_slice().to_vec());
        self.q_reference.push(q_ref.to_vec());
        let out = &sim.contact_output;
        for (f, foot) in sim.contact.feet().iter().enumerate() {
            self.foot_poses[f].push(get_frame_placement(model, data, foot.frame)?);
            self.grf[f].push(out.feet[f].grf);
            self.points[f].push(
                out.points[foot.points.clone()]
                    .iter()
                    .zip(&sim.contact_state.points[foot.points.clone()])
                    .map(|(p, state)| PointSample {
                        position: p.position,
                        height: p.kinematics.height,
                        normal_force: p.force.normal,
                        slip: p.kinematics.slip,
                        set_point: state.set_point,
                    })
                    .collect(),
            );
        }
        self.body_origins.push(bodies.iter().map(|(_, j, _)| data.o_m_i[*j].trans).collect());
        Ok(())
    }
}

/// The root joint's generalized forces as one wrench in ground axes: `Sᵀ f = τ_root` for the
/// root's world motion subspace `S` (6 × 6), force `f.lin` and moment about the root body's
/// origin (RRA reports its residual actuators this way, about a pelvis point).
fn residual_wrench(model: &Model, data: &Data, tau: &[f64]) -> [f64; 6] {
    let root = model.joint(1);
    if root.nv != 6 {
        let mut out = [0.0; 6];
        for (k, o) in out.iter_mut().enumerate().take(root.nv) {
            *o = tau[root.idx_v + k];
        }
        return out;
    }
    let mut st = Matrix6::zeros();
    let mut rhs = Vector6::zeros();
    for k in 0..6 {
        let s = data.o_s[root.idx_v + k].to_vector();
        st.set_row(k, &s.transpose());
        rhs[k] = tau[root.idx_v + k];
    }
    let f = st.lu().solve(&rhs).unwrap_or_else(|| Vector6::from_element(f64::NAN));
    let (force, moment) = (Vector3::new(f[0], f[1], f[2]), Vector3::new(f[3], f[4], f[5]));
    let p = data.o_m_i[1].trans;
    let m = moment - p.cross(&force);
    [force.x, force.y, force.z, m.x, m.y, m.z]
}
