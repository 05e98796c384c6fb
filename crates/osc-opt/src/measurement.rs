//! From OpenSim files to a [`Measurement`]: the measured foot poses by forward kinematics of the
//! low-passed IK coordinates (OpenSim's ID processing: pad, IIR low-pass forward and backward,
//! quintic spline), and the measured ground wrenches from the GRF table, both at the solver's
//! sample rate.

use crate::error::{OptError, Result};
use crate::parallel::{halves, map_in_parallel};
use crate::settings::Settings;
use crate::solver::{MeasuredFoot, Measurement};
use osc_contact::{ContactModel, FootId, FootSpec, Ground, PointSpec, RigidFoot, SoleLayout};
use osc_core::spatial::{Force, Se3, Vector3};
use osc_core::{forward_kinematics, get_frame_placement, Data, Model};
use osc_io::coordinate_splines::CoordinateSplines;
use osc_io::filter::SmoothingSpline;
use osc_io::osim::OsimModel;
use osc_io::table::Table;

/// The most samples a measurement may have: every sample holds both feet's poses, wrenches and
/// contact points through the solver and the tracker (a few kB), so a sample rate given in the
/// wrong unit would otherwise exhaust the memory (1 GHz over a stride asks for 10 GB at once).
pub const MAX_SAMPLES: usize = 200_000;

/// One foot's columns in an OpenSim GRF table: `{prefix}ground_force_v{x,y,z}` (N),
/// `{prefix}ground_force_p{x,y,z}` (COP, m) and `{prefix}ground_torque_{x,y,z}` (N·m about the
/// COP), all in ground; and the foot frame of the model that carries it.
#[derive(Clone, Debug)]
pub struct OpenSimFoot {
    pub frame: String,
    pub prefix: String,
}

impl OpenSimFoot {
    pub fn new(frame: &str, prefix: &str) -> Self {
        OpenSimFoot { frame: frame.into(), prefix: prefix.into() }
    }
    /// gait2392's feet in the contact model's order of `opensim_feet` (right, left):
    /// `calcn_r` with `ground_*`, `calcn_l` with `1_ground_*`.
    pub fn gait2392() -> Vec<OpenSimFoot> {
        vec![OpenSimFoot::new("calcn_r", ""), OpenSimFoot::new("calcn_l", "1_")]
    }
}

/// The sole layout of the settings: their pairs, `sole_depth` below the heel origin.
fn sole_layout(settings: &Settings) -> SoleLayout {
    SoleLayout::default().with_pairs(settings.sole_pairs).with_sole_depth(settings.sole_depth)
}

/// The contact model of gait2392 feet: the settings' 8-point layout per foot, `settings.sole_depth`
/// below the calcaneus origin, on `ground` (its belt replaced by the settings'), with the
/// settings' law; and the rigid feet (points captured at the model's neutral configuration:
/// subject01's mtp angles are 0 throughout).
pub fn opensim_contact(model: &Model, settings: &Settings, ground: Ground) -> Result<(ContactModel, Vec<RigidFoot>)> {
    let ground = ground.with_belt_velocity(settings.belt_velocity)?;
    let contact = ContactModel::builder()
        .law(settings.law.clone())
        .ground(ground)
        .opensim_feet(sole_layout(settings))
        .build(model)?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &model.neutral()).map_err(|e| OptError::BadMeasurement(e.to_string()))?;
    let feet = (0..contact.feet().len())
        .map(|k| contact.rigid_foot(model, &data, FootId(k)))
        .collect::<std::result::Result<_, _>>()?;
    Ok((contact, feet))
}

/// As [`opensim_contact`], but each foot's 8 points re-levelled (in the heel frame, the MTP at its
/// neutral angle) so that they lie on a plane parallel to the ground, `settings.sole_depth` below
/// the origin (each pair its lift above it), when the foot is at `flat[f]` (a measured foot-flat
/// pose of foot `f`); the toes points stay on the toes body. This calibrates the sole
/// to the measured kinematics: subject01's IK holds subtalar_l at 15°, which rolls the default
/// layout's sole plane ≈12° against the belt in the left foot's foot-flat.
pub fn opensim_contact_levelled(
    model: &Model,
    settings: &Settings,
    ground: Ground,
    flat: &[Se3],
) -> Result<(ContactModel, Vec<RigidFoot>)> {
    // The settings' layout on gait2392's feet (sole depth 0, so a point's height along the
    // layout's `up` is its pair's lift; the left foot mirrored as in `opensim_contact`).
    let probe = ContactModel::builder().opensim_feet(sole_layout(settings).with_sole_depth(0.0)).build(model)?;
    if flat.len() != probe.feet().len() {
        return Err(OptError::BadMeasurement(format!("{} foot-flat poses for {} feet", flat.len(), probe.feet().len())));
    }
    let n = *ground.normal();
    let ground = ground.with_belt_velocity(settings.belt_velocity)?;
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &model.neutral()).map_err(|e| OptError::BadMeasurement(e.to_string()))?;
    let mut builder = ContactModel::builder().law(settings.law.clone()).ground(ground);
    let lift = match &settings.law {
        osc_contact::ContactLaw::HuntCrossley(l) => l.radius(),
        _ => 0.0,
    };
    let placement = |name: &str| -> Result<Se3> {
        let id = model.frame_id(name).map_err(|e| OptError::BadMeasurement(e.to_string()))?;
        get_frame_placement(model, &data, id).map_err(|e| OptError::BadMeasurement(e.to_string()))
    };
    for (foot, x) in probe.feet().iter().zip(flat) {
        let o_m_h = placement(&foot.frame_name)?;
        let h_m_o = o_m_h.inverse();
        let up0 = o_m_h.rot.transpose() * (-model.gravity() / model.gravity().norm());
        let up = x.rot.transpose() * n; // the ground normal in the heel frame at foot-flat
        let pts = probe.points()[foot.points.clone()]
            .iter()
            .map(|p| {
                // In the heel frame, levelled, each point its pair's lift above the plane.
                let b = h_m_o.transform_point(&data.o_m_i[p.joint].transform_point(&p.local));
                let b = b - up * (up.dot(&b) + settings.sole_depth - lift - up0.dot(&b));
                // Back in the frame the layout put it in (the toes' for the toes pair), at the
                // neutral pose, so that the MTP still carries the toes' load.
                let x = placement(&p.frame)?.inverse().transform_point(&o_m_h.transform_point(&b));
                Ok(PointSpec::new(&p.frame, [x.x, x.y, x.z]))
            })
            .collect::<Result<Vec<_>>>()?;
        builder = builder.foot(FootSpec::explicit(&foot.name, &foot.frame_name, pts));
    }
    let contact = builder.build(model)?;
    let feet = (0..contact.feet().len())
        .map(|k| contact.rigid_foot(model, &data, FootId(k)))
        .collect::<std::result::Result<_, _>>()?;
    Ok((contact, feet))
}

/// The measurement on `[t0, t1]` at `settings.sample_rate`: poses of the `feet` frames from the IK
/// table `ik` (columns named by coordinate, degrees if it says so), low-passed at `cutoff_hz`
/// like OpenSim's ID tool; wrenches from `grf` (interpolated linearly, unfiltered), moment about
/// the world origin.
pub fn opensim_measurement(
    osim: &OsimModel,
    ik: &Table,
    grf: &Table,
    feet: &[OpenSimFoot],
    range: (f64, f64),
    settings: &Settings,
    cutoff_hz: Option<f64>,
) -> Result<Measurement> {
    let coordinates = CoordinateSplines::new(osim, ik, cutoff_hz).map_err(|e| OptError::BadMeasurement(e.to_string()))?;
    measurement_of(&osim.model, &coordinates.splines, grf, feet, range, settings)
}

/// [`opensim_measurement`] of coordinates already filtered (`coordinates`: one spline per dof of
/// `model`, in q order, radians), for a caller that needs them too.
pub fn measurement_of(
    model: &Model,
    coordinates: &[SmoothingSpline],
    grf: &Table,
    feet: &[OpenSimFoot],
    (t0, t1): (f64, f64),
    settings: &Settings,
) -> Result<Measurement> {
    let bad = |m: String| OptError::BadMeasurement(m);
    if model.nq() != model.nv() {
        return Err(bad("the model has non-scalar joints; OpenSim coordinates cannot be mapped to q".into()));
    }
    if coordinates.len() != model.nq() {
        return Err(bad(format!("{} coordinate splines for {} dofs", coordinates.len(), model.nq())));
    }
    if t1 <= t0 || t1.is_nan() || t0.is_nan() {
        return Err(bad(format!("empty time range [{t0}, {t1}]")));
    }
    let intervals = ((t1 - t0) * settings.sample_rate).round();
    if !(intervals < MAX_SAMPLES as f64) {
        return Err(bad(format!(
            "{t0}–{t1} s at {} Hz is {intervals:.0} samples; at most {MAX_SAMPLES} (100 s at 2 kHz): lower the \
             sample rate or shorten the time range",
            settings.sample_rate
        )));
    }
    let n = intervals as usize + 1;
    let time: Vec<f64> = (0..n).map(|k| t0 + k as f64 / settings.sample_rate).collect();
    let grf = grf.resample_linear(&time).map_err(|e| bad(e.to_string()))?;
    let mut frames = Vec::new();
    let mut out = Vec::new();
    for f in feet {
        frames.push(model.frame_id(&f.frame).map_err(|e| bad(e.to_string()))?);
        let col = |what: &str, axis: &str| -> Result<Vec<f64>> {
            let v = grf.column(&format!("{}{what}{axis}", f.prefix)).map_err(|e| bad(e.to_string()))?.to_vec();
            match v.iter().position(|x| !x.is_finite()) {
                Some(k) => Err(bad(format!(
                    "{}: the ground reaction on {} ({what}{axis}) is {} at t = {} s",
                    grf.shown_as("<ground reactions>"),
                    f.frame,
                    v[k],
                    time[k]
                ))),
                None => Ok(v),
            }
        };
        let v = |what: &str| -> Result<[Vec<f64>; 3]> { Ok([col(what, "x")?, col(what, "y")?, col(what, "z")?]) };
        let (force, point, torque) = (v("ground_force_v")?, v("ground_force_p")?, v("ground_torque_")?);
        let wrenches = (0..n)
            .map(|k| {
                let fv = Vector3::new(force[0][k], force[1][k], force[2][k]);
                let p = Vector3::new(point[0][k], point[1][k], point[2][k]);
                let t = Vector3::new(torque[0][k], torque[1][k], torque[2][k]);
                Force::new(fv, t).about_origin_from_point(&p)
            })
            .collect();
        out.push(MeasuredFoot { poses: Vec::with_capacity(n), wrenches });
    }
    // The feet by forward kinematics, sample by sample: the samples in two halves, on two
    // threads with `settings.parallel` (each sample on its own, so the same poses either way).
    let parts = map_in_parallel(settings.parallel, halves(settings.parallel, &time), |times| -> Result<Vec<Vec<Se3>>> {
        let mut data = Data::new(model);
        let mut q = vec![0.0; model.nq()];
        let mut poses = vec![Vec::with_capacity(times.len()); frames.len()];
        for &t in times {
            for (k, s) in coordinates.iter().enumerate() {
                q[k] = s.eval(t, 0);
            }
            forward_kinematics(model, &mut data, &q).map_err(|e| bad(e.to_string()))?;
            for (foot, &frame) in poses.iter_mut().zip(&frames) {
                foot.push(get_frame_placement(model, &data, frame).map_err(|e| bad(e.to_string()))?);
            }
        }
        Ok(poses)
    })?;
    for part in parts {
        for (foot, poses) in out.iter_mut().zip(part) {
            foot.poses.extend(poses);
        }
    }
    Ok(Measurement { time, feet: out })
}
