//! Inverse dynamics of a measured motion, as OpenSim's InverseDynamicsTool computes it: the
//! coordinates are padded, low-passed (OpenSim's IIR filter, forward and backward) and splined
//! (interpolating quintic) for velocities and accelerations; the external loads (ground reaction
//! forces) are splined from their own file; RNEA gives every coordinate's generalized force.
//! The output is a table with OpenSim's labels `<coordinate>_moment` or `_force` and time rows
//! where OpenSim reports them.

use crate::error::IoError;
use crate::external_loads::{ExternalLoads, ForceColumns};
use crate::coordinate_splines::CoordinateSplines;
use crate::osim::{MotionType, OsimModel};
use crate::table::Table;
use osc_core::spatial::{Force, Se3, Vector3};
use osc_core::{forward_kinematics, get_frame_placement, rnea, CubicSpline, Data, FrameId, JointIndex, SplineEnds};

/// Settings of [`inverse_dynamics`].
#[derive(Clone, Debug, PartialEq)]
pub struct InverseDynamicsSettings {
    /// Low-pass cutoff for the coordinates \[Hz\]; `None`: no filtering (OpenSim's −1).
    pub lowpass_hz: Option<f64>,
    /// Times to report \[s\]; `None`: the whole motion.
    pub time_range: Option<(f64, f64)>,
}

impl Default for InverseDynamicsSettings {
    fn default() -> Self {
        Self { lowpass_hz: Some(6.0), time_range: None }
    }
}

/// External loads with their data table (from [`crate::external_loads::load_data`]).
#[derive(Clone, Debug)]
pub struct AppliedLoads {
    pub loads: ExternalLoads,
    pub data: Table,
}

/// One external force, resolved against the model and splined.
struct LoadSplines {
    joint: JointIndex,
    /// The body's frame, for forces or points expressed in it.
    body: FrameId,
    force_frame: Option<FrameId>,
    point_frame: Option<FrameId>,
    force: Option<[CubicSpline; 3]>,
    point: Option<[CubicSpline; 3]>,
    torque: Option<[CubicSpline; 3]>,
}

/// Generalized forces of `osim`'s coordinates along `motion` (columns named by coordinate;
/// degrees if the table says so), with `loads` applied.
pub fn inverse_dynamics(
    osim: &OsimModel,
    motion: &Table,
    loads: Option<&AppliedLoads>,
    settings: &InverseDynamicsSettings,
) -> Result<Table, IoError> {
    let coordinates = CoordinateSplines::new(osim, motion, settings.lowpass_hz)?;
    inverse_dynamics_of(osim, &coordinates, loads, settings.time_range)
}

/// [`inverse_dynamics`] of coordinates already filtered (for a caller that needs them too),
/// reported over `time_range` (`None`: the whole motion).
pub fn inverse_dynamics_of(
    osim: &OsimModel,
    coordinates: &CoordinateSplines,
    loads: Option<&AppliedLoads>,
    time_range: Option<(f64, f64)>,
) -> Result<Table, IoError> {
    let model = &osim.model;
    let origin = &coordinates.origin;
    let splines = &coordinates.splines;
    let input = coordinates.processing.input_time();
    let (first, last) = (input[0], input[input.len() - 1]);
    let (t0, t1) = time_range.unwrap_or((first, last));
    if !(t0 <= t1 && t0 <= last && t1 >= first) {
        return Err(IoError::Processing {
            what: "time range".into(),
            message: format!("[{t0}, {t1}] s does not overlap the motion's [{first}, {last}] s"),
        });
    }
    let times = coordinates.processing.report_times(t0, t1);
    if times.is_empty() {
        return Err(IoError::Processing { what: "time range".into(), message: format!("no sample of the motion in [{t0}, {t1}] s") });
    }

    let load_splines = match loads {
        Some(l) => resolve_loads(osim, l, (times[0], times[times.len() - 1]))?,
        None => Vec::new(),
    };

    let nv = model.nv();
    let mut data = Data::new(model);
    let (mut q, mut v, mut a) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let mut fext = vec![Force::zero(); model.njoints()];
    let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(times.len()); nv];
    let model_err = |e: osc_core::Error| IoError::Model { path: origin.clone(), source: e };
    for &t in &times {
        for (k, s) in splines.iter().enumerate() {
            [q[k], v[k], a[k]] = s.derivatives::<3>(t);
        }
        fext.iter_mut().for_each(|f| *f = Force::zero());
        if !load_splines.is_empty() {
            forward_kinematics(model, &mut data, &q).map_err(model_err)?;
            for l in &load_splines {
                fext[l.joint] += world_wrench(model, &data, l, t).map_err(model_err)?;
            }
        }
        let tau = rnea(model, &mut data, &q, &v, &a, Some(&fext)).map_err(model_err)?;
        for (k, col) in out.iter_mut().enumerate() {
            col.push(tau[k]);
        }
    }
    let labels = model
        .dof_names()
        .iter()
        .zip(&coordinates.motion)
        .map(|(n, m)| format!("{n}_{}", if *m == MotionType::Rotational { "moment" } else { "force" }))
        .collect();
    let mut table = Table::new("Inverse Dynamics Generalized Forces", times, labels, out)
        .map_err(|source| IoError::Table { path: origin.clone(), source })?;
    table.set_in_degrees(false);
    Ok(table)
}

/// Load samples kept beyond the reported times on each side. A natural cubic spline's response to
/// a change at one knot decays by about 2 − √3 ≈ 0.27 per knot, so beyond this many knots the
/// cropped spline equals the full one to far below rounding.
const LOAD_SPLINE_MARGIN: usize = 60;

fn resolve_loads(osim: &OsimModel, l: &AppliedLoads, window: (f64, f64)) -> Result<Vec<LoadSplines>, IoError> {
    let model = &osim.model;
    let origin = l.data.name().to_string();
    let all = l.data.time();
    let first = all.partition_point(|&t| t < window.0).saturating_sub(LOAD_SPLINE_MARGIN);
    let last = (all.partition_point(|&t| t <= window.1) + LOAD_SPLINE_MARGIN).min(all.len());
    let frame = |name: &str, force: &str| {
        model.frame_id(name).map_err(|_| IoError::UnknownLoadBody { force: force.to_string(), body: name.to_string(), model: model.name().to_string() })
    };
    let t = &all[first..last];
    // Natural cubic interpolation of the load data (the same interpolant as a degree-3
    // `SmoothingSpline::interpolate`, by the tridiagonal O(n) algorithm).
    let spline3 = |cols: Option<[usize; 3]>, what: &str| -> Result<Option<[CubicSpline; 3]>, IoError> {
        let Some(c) = cols else { return Ok(None) };
        let one = |j: usize| -> Result<CubicSpline, IoError> {
            let x = &l.data.column_at(j).map_err(|source| IoError::Table { path: origin.clone(), source })?[first..last];
            CubicSpline::new(t, x, SplineEnds::Natural).map_err(|e| IoError::Processing { what: format!("{origin}: {what}"), message: e.to_string() })
        };
        Ok(Some([one(c[0])?, one(c[1])?, one(c[2])?]))
    };
    let mut out = Vec::new();
    for f in l.loads.forces.iter().filter(|f| f.enabled) {
        let body = frame(&f.applied_to_body, &f.name)?;
        let joint = model.frame(body).map_err(|e| IoError::Model { path: origin.clone(), source: e })?.joint;
        let in_ground = |b: &str| b == "ground";
        let force_frame = if in_ground(&f.force_expressed_in_body) { None } else { Some(frame(&f.force_expressed_in_body, &f.name)?) };
        let point_frame = if in_ground(&f.point_expressed_in_body) { None } else { Some(frame(&f.point_expressed_in_body, &f.name)?) };
        let ForceColumns { force, point, torque } = f.columns(&l.data)?;
        out.push(LoadSplines {
            joint,
            body,
            force_frame,
            point_frame,
            force: spline3(force, &format!("{} force", f.name))?,
            point: spline3(point, &format!("{} point", f.name))?,
            torque: spline3(torque, &format!("{} torque", f.name))?,
        });
    }
    Ok(out)
}

/// The load at `t` as a wrench on its body, world axes about the world origin.
fn world_wrench(model: &osc_core::Model, data: &Data, l: &LoadSplines, t: f64) -> osc_core::Result<Force> {
    let eval = |s: &Option<[CubicSpline; 3]>| s.as_ref().map_or(Vector3::zeros(), |s| Vector3::new(s[0].eval(t).f, s[1].eval(t).f, s[2].eval(t).f));
    let rot_of = |f: Option<FrameId>| -> osc_core::Result<Option<Se3>> { f.map(|f| get_frame_placement(model, data, f)).transpose() };
    let (mut force, mut torque) = (eval(&l.force), eval(&l.torque));
    if let Some(x) = rot_of(l.force_frame)? {
        force = x.rot * force;
        torque = x.rot * torque;
    }
    // A force without a point acts at the body's origin.
    let point = match (&l.point, rot_of(l.point_frame)?) {
        (None, _) => get_frame_placement(model, data, l.body)?.trans,
        (Some(_), Some(x)) => x.transform_point(&eval(&l.point)),
        (Some(_), None) => eval(&l.point),
    };
    Ok(Force::new(force, torque).about_origin_from_point(&point))
}
