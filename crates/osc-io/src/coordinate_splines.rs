//! A motion's coordinates as OpenSim's InverseDynamicsTool differentiates them (pad, low-pass,
//! quintic spline: [`OpenSimIdProcessing`]), in the model's dof order. Built once per motion and
//! cutoff and shared by everything that reads the filtered coordinates (the inverse dynamics, the
//! tracker's measured feet and its joint reference), which would otherwise filter the same
//! columns again.

use crate::error::IoError;
use crate::filter::{opensim::OpenSimIdProcessing, SmoothingSpline};
use crate::osim::{MotionType, OsimModel};
use crate::table::Table;
use osc_core::parallel::{halves, map_in_parallel};

/// The largest rotation a coordinate may take \[rad\]: 10⁴ rad, some 1600 turns, is far beyond any
/// joint and any unwrapped pelvis heading; a larger value is a corrupt sample.
pub const MAX_ROTATION: f64 = 1e4;

/// The largest translation a coordinate may take \[m\]: 10 km. Placements and inertias are
/// held in world coordinates, where a body of mass `m` and inertia `I` at `d` metres from the
/// origin loses about `log₁₀(m d²/I)` of its 16 digits (a thigh: 4 at 10 m, 10 at 10 km), and
/// beyond about 10¹⁵⁰ m its inertia overflows.
pub const MAX_TRANSLATION: f64 = 1e4;

/// The filtered coordinates of one motion.
#[derive(Clone, Debug)]
pub struct CoordinateSplines {
    /// The motion's name (or `<motion>`), for error messages.
    pub origin: String,
    /// The processing grid: the splines' knots and the times the ID tool reports at.
    pub processing: OpenSimIdProcessing,
    /// One per dof of the model, in q order; radians for rotational coordinates.
    pub splines: Vec<SmoothingSpline>,
    /// Each dof's motion type.
    pub motion: Vec<MotionType>,
}

impl CoordinateSplines {
    /// The columns of `motion` named by the model's dofs (degrees converted to radians for
    /// rotational coordinates if the table says it is in degrees), processed with `lowpass_hz`
    /// (`None`: OpenSim's −1, no padding and no filtering).
    pub fn new(osim: &OsimModel, motion: &Table, lowpass_hz: Option<f64>) -> Result<Self, IoError> {
        Self::new_in_parallel(osim, motion, lowpass_hz, false)
    }

    /// [`new`](Self::new), with `parallel` the coordinates in two halves, one on a second thread
    /// ([`osc_core::map_in_parallel`]). Each column is filtered and splined by itself, so the
    /// splines are the same either way.
    pub fn new_in_parallel(osim: &OsimModel, motion: &Table, lowpass_hz: Option<f64>, parallel: bool) -> Result<Self, IoError> {
        let model = &osim.model;
        let origin = motion.shown_as("<motion>");
        let filter_err = |e: crate::filter::FilterError| IoError::Processing { what: "coordinates".into(), message: e.to_string() };
        let mut columns = Vec::with_capacity(model.nv());
        let mut kinds = Vec::with_capacity(model.nv());
        for name in model.dof_names() {
            let info = osim.coordinate(name).ok_or_else(|| IoError::NotACoordinate { path: origin.clone(), name: name.clone() })?;
            let col = motion.column(name).map_err(|_| IoError::MissingCoordinate {
                path: origin.clone(),
                coordinate: name.clone(),
                model: model.name().to_string(),
            })?;
            if let Some(k) = col.iter().position(|x| !x.is_finite()) {
                return Err(IoError::NonFiniteValue { path: origin.clone(), column: name.clone(), value: col[k], time: motion.time()[k] });
            }
            let scale = if motion.in_degrees() && info.motion == MotionType::Rotational { std::f64::consts::PI / 180.0 } else { 1.0 };
            let (limit, limit_unit) = match info.motion {
                MotionType::Rotational => (MAX_ROTATION, " rad"),
                MotionType::Translational => (MAX_TRANSLATION, " m"),
                MotionType::Coupled => (MAX_ROTATION.min(MAX_TRANSLATION), ""),
            };
            if let Some(k) = col.iter().position(|x| !((x * scale).abs() <= limit)) {
                let unit = if scale != 1.0 { " deg" } else { limit_unit };
                return Err(IoError::ImplausibleValue {
                    path: origin.clone(),
                    column: name.clone(),
                    value: col[k],
                    unit,
                    limit,
                    limit_unit,
                    time: motion.time()[k],
                });
            }
            columns.push(col.iter().map(|x| x * scale).collect::<Vec<f64>>());
            kinds.push(info.motion);
        }
        let processing = OpenSimIdProcessing::new(motion.time(), lowpass_hz).map_err(filter_err)?;
        let refs: Vec<&[f64]> = columns.iter().map(|x| x.as_slice()).collect();
        let parts = halves(parallel, &refs);
        let splines = map_in_parallel(parallel, parts, |part| processing.splines(part)).map_err(filter_err)?.into_iter().flatten().collect();
        Ok(Self { origin, processing, splines, motion: kinds })
    }

    /// Per dof, whether it is rotational.
    pub fn rotational(&self) -> Vec<bool> {
        self.motion.iter().map(|m| *m == MotionType::Rotational).collect()
    }
}
