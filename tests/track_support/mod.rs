//! Helpers shared by the tracker tests on subject01 (included with
//! `#[path = "track_support/mod.rs"] mod track_support;`; as a test target of its own it holds no
//! tests): the trial as `track` reads it, the settings, and comparisons of two runs.
#![allow(dead_code)]

#[path = "../common/mod.rs"]
mod common;
pub use common::shared_dir;

use osc::control::{TrackSettings, TrackSettingsBuilder, TrackingResult};
use osc::core::spatial::Vector3;
use osc::io::inverse_dynamics::AppliedLoads;
use osc::io::osim::OsimModel;
use osc::io::table::Table;

/// subject01's right stride, heel strike to heel strike \[s\].
pub const STRIDE: (f64, f64) = (0.618, 1.852);

/// subject01 walk1 as `track` reads it: the 20-dof model (lumbar coordinates locked at 0), the
/// IK motion and the ExternalLoads with their data.
pub struct Subject01 {
    pub osim: OsimModel,
    pub motion: Table,
    pub loads: AppliedLoads,
}

/// The trial, or `None` (with a printed "SKIPPED:" reason) when the shared data are absent.
pub fn subject01() -> Option<Subject01> {
    let dir = shared_dir()?.join("data/opensim-gait2392");
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = osc::io::osim::load_osim(dir.join("subject01_simbody.osim"), &locks).unwrap();
    let motion = osc::io::storage::read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let (loads, data) = osc::io::external_loads::load_data(dir.join("subject01_walk1_grf.xml")).unwrap();
    Some(Subject01 { osim, motion, loads: AppliedLoads { loads, data } })
}

/// The defaults with subject01's treadmill belt (−1.13 m/s along x); with `OSC_ACCURATE=1` in
/// the environment, [`accurate_settings`] (for exploring: the tests' thresholds are the defaults').
pub fn settings() -> TrackSettingsBuilder {
    if std::env::var("OSC_ACCURATE").is_ok_and(|v| v == "1") {
        return accurate_settings();
    }
    TrackSettings::builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
}

/// The accurate configuration (`TrackSettings::accurate_builder`) on subject01's belt.
pub fn accurate_settings() -> TrackSettingsBuilder {
    TrackSettings::accurate_builder().belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
}

pub fn rms(x: impl IntoIterator<Item = f64>) -> f64 {
    let (s, n) = x.into_iter().fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { f64::NAN } else { (s / n as f64).sqrt() }
}

pub fn max_abs(x: impl IntoIterator<Item = f64>) -> f64 {
    x.into_iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Indices of `b`'s samples at `a`'s analysed samples (the same times to 1 µs).
pub fn matched_samples(a: &TrackingResult, b: &TrackingResult) -> Vec<(usize, usize)> {
    a.analysed()
        .map(|i| {
            let j = b.time.iter().position(|&t| (t - a.time[i]).abs() < 1e-6).unwrap_or_else(|| panic!("no sample at {} s", a.time[i]));
            (i, j)
        })
        .collect()
}

/// Per coordinate, `(name, rotational, RMS, max, mean)` of `a.q − b.q` over `a`'s analysed range,
/// in degrees for rotational coordinates and mm for translations.
pub fn coordinate_differences(a: &TrackingResult, b: &TrackingResult) -> Vec<(String, bool, f64, f64, f64)> {
    let pairs = matched_samples(a, b);
    a.coordinate_names
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let s = if a.rotational[c] { 180.0 / std::f64::consts::PI } else { 1e3 };
            let d: Vec<f64> = pairs.iter().map(|&(i, j)| (a.q[i][c] - b.q[j][c]) * s).collect();
            let mean = d.iter().sum::<f64>() / d.len() as f64;
            (name.clone(), a.rotational[c], rms(d.iter().copied()), max_abs(d.iter().copied()), mean)
        })
        .collect()
}

/// Per foot, `(body, RMS, max)` of the distance \[mm\] between the simulated foot frame origins
/// of `a` and `b`, and `(RMS, max)` of their orientation difference \[deg\], over `a`'s
/// analysed range.
pub fn foot_differences(a: &TrackingResult, b: &TrackingResult) -> Vec<(String, [f64; 4])> {
    let pairs = matched_samples(a, b);
    a.feet
        .iter()
        .zip(&b.feet)
        .map(|(fa, fb)| {
            let p: Vec<f64> = pairs.iter().map(|&(i, j)| (fa.simulated[i].trans - fb.simulated[j].trans).norm() * 1e3).collect();
            let r: Vec<f64> = pairs
                .iter()
                .map(|&(i, j)| osc::core::spatial::log3(&(fa.simulated[i].rot * fb.simulated[j].rot.transpose())).norm().to_degrees())
                .collect();
            (fa.body.clone(), [rms(p.iter().copied()), max_abs(p.iter().copied()), rms(r.iter().copied()), max_abs(r.iter().copied())])
        })
        .collect()
}

/// A per-foot number of `metrics.json`.
pub fn foot_metric(r: &TrackingResult, key: &str, foot: &str) -> f64 {
    r.metrics[key][foot].as_f64().unwrap_or_else(|| panic!("metrics.json has no number {key}.{foot}"))
}

/// One simulator of a tracking run set up at a recorded state, and the reference of one step
/// there: the state `(q, v)` of the run's sample nearest to the time asked for, the ground through the COP of a loaded
/// foot at that sample (the simulated COP lies on the plane), the run's contact model and
/// controller settings, a fresh contact state (set points under the points); the targets are
/// the optimal foot poses at rest, the expected wrenches the measured GRF at the foot frames,
/// the joint reference the filtered measured coordinates at rest.
pub struct StepCase {
    pub sim: osc::control::Simulator,
    pub data: osc::core::Data,
    pub time: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub targets: Vec<osc::control::FootTarget>,
    pub expected: Vec<osc::core::spatial::Force>,
    pub q_ref: Vec<f64>,
    pub zeros: Vec<f64>,
    contact_state: osc::contact::ContactState,
}

impl StepCase {
    pub fn new(model: &osc::core::Model, r: &TrackingResult, settings: &TrackSettings, time: f64) -> StepCase {
        use osc::control::{FootTarget, OscController, SimulationSettings, Simulator};
        use osc::core::spatial::{Force, Motion};
        let k = (0..r.time.len()).min_by(|&a, &b| (r.time[a] - time).abs().total_cmp(&(r.time[b] - time).abs())).unwrap();
        let time = r.time[k];
        let up = -model.gravity() / model.gravity().norm();
        let loaded = r.feet.iter().find(|f| f.grf_simulated[k].loaded).unwrap_or_else(|| panic!("no foot loaded at {time} s"));
        let ground = osc::contact::Ground::new(up * loaded.grf_simulated[k].cop.dot(&up), up, Vector3::zeros()).unwrap();
        let (contact, _) = osc::opt::opensim_contact(model, &settings.optimisation, ground).unwrap();
        let frames: Vec<_> = contact.feet().iter().map(|f| f.frame).collect();
        let (q, v) = (r.q[k].clone(), r.v[k].clone());
        let mut data = osc::core::Data::new(model);
        osc::core::forward_kinematics(model, &mut data, &q).unwrap();
        let controller = OscController::new(model, &frames, settings.controller.clone()).unwrap();
        let sim_settings = SimulationSettings { dt: settings.dt(), ..settings.simulation.clone() };
        let sim = Simulator::new(model, &data, controller, contact, sim_settings).unwrap();
        let targets = r
            .feet
            .iter()
            .map(|f| FootTarget { pose: f.optimal[k], velocity: Motion::zero(), acceleration: Motion::zero() })
            .collect();
        let expected = r
            .feet
            .iter()
            .map(|f| {
                let g = &f.grf_measured[k];
                Force::new(g.force, g.free_moment).about_origin_from_point(&g.cop).at_point(&f.optimal[k].trans)
            })
            .collect();
        let contact_state = sim.contact_state.clone();
        StepCase { sim, data, time, q, v, targets, expected, q_ref: r.q_reference[k].clone(), zeros: vec![0.0; model.nv()], contact_state }
    }

    /// Takes the simulator's current contact state (set up at `(q, v)`) as the one every step
    /// starts from.
    pub fn reset_contact_state(&mut self) {
        self.contact_state = self.sim.contact_state.clone();
    }

    /// One simulator step from `(q, v)` and the initial contact state into `(q_out, v_out)`
    /// (the same step every call).
    pub fn step(&mut self, model: &osc::core::Model, q_out: &mut [f64], v_out: &mut [f64]) -> Result<(), osc::control::ControlError> {
        self.sim.contact_state.clone_from(&self.contact_state);
        q_out.copy_from_slice(&self.q);
        v_out.copy_from_slice(&self.v);
        let r = osc::control::StepReference {
            targets: &self.targets,
            expected: &self.expected,
            q: &self.q_ref,
            v: &self.zeros,
            a: &self.zeros,
        };
        self.sim.step(model, &mut self.data, self.time, q_out, v_out, &r)
    }
}
