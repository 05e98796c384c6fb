//! The built-in human lower-body model: the 20-dof structure of OpenSim's gait2392 with its
//! lumbar joint welded (pelvis 6, hips 3, knees, ankles, subtalar and MTP joints 1 each),
//! authored by the project from published anthropometry and scaled by height and body mass.
//! Figures and their provenance: `models/human_lower_body/` (README.md, anthropometry.csv).
//!
//! It is returned as an [`OsimModel`] with gait2392's body, joint and coordinate names, so that
//! everything downstream treats it as an imported gait2392 model locked to 20 dof. Sign
//! conventions are gait2392's: positive hip flexion, adduction and internal rotation, knee
//! extension (flexion is negative), ankle dorsiflexion, subtalar inversion, MTP extension;
//! left-side rotation axes are the mirror images of the right-side ones, negated (rotation axes
//! are pseudo-vectors), so that the same angle moves both legs the same anatomical way.
//!
//! Simplification: the knee is a revolute joint about the femur's z axis (gait2392 lets the
//! tibia translate with the knee angle, by splines).

mod figures;
mod table;

pub use figures::Figures;

use crate::error::IoError;
use crate::osim::{add_body, CoordinateInfo, ImportSummary, MotionType, OsimModel};
use osc_core::spatial::{Inertia, Matrix3, Se3, Vector3};
use osc_core::{BodyId, CoupledJoint, JointKind, ModelBuilder, TransformAxis};
use table::Table;

/// Heights the tables can describe \[m\] (adults; outside this range they would be extrapolated).
pub const HEIGHT_RANGE: [f64; 2] = [1.0, 2.5];
/// Body masses accepted \[kg\].
pub const MASS_RANGE: [f64; 2] = [20.0, 300.0];

/// The built-in model's parameters, validated; [`build`](Self::build) makes the model.
#[derive(Clone, Debug)]
pub struct HumanLowerBody {
    height: f64,
    mass: f64,
    figures: Figures,
}

/// The model of this height \[m\] and body mass \[kg\]: `HumanLowerBody::new(height_m, mass_kg)?.build()`
/// (the defaults are 1.75 m and 75 kg).
pub fn human_lower_body(height_m: f64, mass_kg: f64) -> Result<OsimModel, IoError> {
    HumanLowerBody::new(height_m, mass_kg)?.build()
}

fn check(quantity: &'static str, unit: &'static str, value: f64, [min, max]: [f64; 2]) -> Result<(), IoError> {
    if value >= min && value <= max {
        Ok(())
    } else {
        Err(IoError::Anthropometry { quantity, value, unit, min, max })
    }
}

/// The mirror image in the sagittal plane (z → −z) of a position.
fn mirror(p: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(p.x, p.y, -p.z)
}

/// The left-side axis of a right-side rotation axis: mirrored and negated.
fn left_axis(a: Vector3<f64>) -> Vector3<f64> {
    -mirror(a)
}

fn mirror_inertia(y: &Inertia) -> Inertia {
    let p = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    Inertia::from_parts(y.mass, p * y.h, p * y.i_o * p)
}

/// A gait2392-style CustomJoint: coordinate k drives `rotations[k]`, then the translations in
/// order; the remaining axes are held at zero.
fn custom_joint(joint: &str, coordinates: &[&str], rotations: &[Vector3<f64>], translations: &[Vector3<f64>]) -> Result<JointKind, IoError> {
    let axes = |list: &[Vector3<f64>], first: usize| -> [TransformAxis; 3] {
        let fallback = [Vector3::x(), Vector3::y(), Vector3::z()];
        std::array::from_fn(|k| match list.get(k) {
            Some(a) => TransformAxis::identity(*a, first + k),
            None => TransformAxis::zero(fallback[k]),
        })
    };
    let names = coordinates.iter().map(|s| s.to_string()).collect();
    let j = CoupledJoint::new(joint, names, axes(rotations, 0), axes(translations, rotations.len()), Se3::identity())
        .map_err(|e| IoError::Model { path: MODEL_NAME.into(), source: e.into() })?;
    Ok(JointKind::Coupled(Box::new(j)))
}

const MODEL_NAME: &str = "human_lower_body";

impl Default for HumanLowerBody {
    fn default() -> Self {
        HumanLowerBody::new(Self::DEFAULT_HEIGHT, Self::DEFAULT_MASS).expect("the default height and mass are valid")
    }
}

impl HumanLowerBody {
    /// The default height \[m\].
    pub const DEFAULT_HEIGHT: f64 = 1.75;
    /// The default body mass \[kg\].
    pub const DEFAULT_MASS: f64 = 75.0;

    /// Checks the height \[m\] and body mass \[kg\] against [`HEIGHT_RANGE`] and [`MASS_RANGE`]
    /// (NaN fails) and scales the tables.
    pub fn new(height_m: f64, mass_kg: f64) -> Result<Self, IoError> {
        check("height", "m", height_m, HEIGHT_RANGE)?;
        check("mass", "kg", mass_kg, MASS_RANGE)?;
        let figures = Figures::new(&Table::embedded()?, height_m, mass_kg)?;
        Ok(HumanLowerBody { height: height_m, mass: mass_kg, figures })
    }

    pub fn height(&self) -> f64 {
        self.height
    }

    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The scaled segment figures.
    pub fn figures(&self) -> &Figures {
        &self.figures
    }

    /// The sole below the calcn origin \[m\]: `SoleLayout::default().with_sole_depth(d)` puts
    /// the default contact points on the soles.
    pub fn sole_depth(&self) -> f64 {
        self.figures.sole_depth
    }

    /// `pelvis_ty` at which the soles touch y = 0 at the neutral pose (its default) \[m\].
    pub fn hip_height(&self) -> f64 {
        self.figures.hip_height
    }

    /// The model, with its coordinates (gait2392's names and order, no lumbar ones).
    pub fn build(&self) -> Result<OsimModel, IoError> {
        let f = &self.figures;
        let err = |e: osc_core::ModelError| IoError::Model { path: MODEL_NAME.into(), source: e.into() };
        let mut b = ModelBuilder::new(MODEL_NAME);
        b.gravity(Vector3::new(0.0, -9.80665, 0.0));
        let mut coordinates = Vec::with_capacity(20);
        let mut coordinate = |joint: &str, name: String, range: [f64; 2], default_value: f64, motion: MotionType| {
            coordinates.push(CoordinateInfo { name, joint: joint.into(), default_value, range, clamped: false, locked: false, motion });
        };

        let pelvis_names = ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz"];
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let kind = custom_joint("ground_pelvis", &pelvis_names, &[z, x, y], &[x, y, z])?;
        let pelvis = add_body(&mut b, ModelBuilder::WORLD, "ground_pelvis", "pelvis", kind, Se3::identity(), f.pelvis).map_err(err)?;
        let quarter = std::f64::consts::FRAC_PI_2;
        for n in &pelvis_names[..3] {
            coordinate("ground_pelvis", n.to_string(), [-quarter, quarter], 0.0, MotionType::Rotational);
        }
        for (n, range, default) in [("pelvis_tx", [-5.0, 5.0], 0.0), ("pelvis_ty", [-1.0, 2.0], f.hip_height), ("pelvis_tz", [-3.0, 3.0], 0.0)] {
            coordinate("ground_pelvis", n.to_string(), range, default, MotionType::Translational);
        }

        for side in ["r", "l"] {
            let right = side == "r";
            let axis = |a: Vector3<f64>| if right { a } else { left_axis(a) };
            let place = |p: Vector3<f64>| Se3::from_translation(if right { p } else { mirror(p) });
            let body = |y: &Inertia| if right { *y } else { mirror_inertia(y) };
            let mut leg = |parent: BodyId, joint: &str, child: &str, coords: &[&str], axes: &[Vector3<f64>], at: Vector3<f64>, inertia: &Inertia| {
                let joint = format!("{joint}_{side}");
                let names: Vec<String> = coords.iter().map(|c| format!("{c}_{side}")).collect();
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                let axes: Vec<Vector3<f64>> = axes.iter().map(|a| axis(*a)).collect();
                let kind = custom_joint(&joint, &names, &axes, &[])?;
                add_body(&mut b, parent, &joint, &format!("{child}_{side}"), kind, place(at), body(inertia)).map_err(err)
            };
            let hip_at = Vector3::new(0.0, 0.0, 0.5 * f.hip_separation);
            let femur = leg(pelvis, "hip", "femur", &["hip_flexion", "hip_adduction", "hip_rotation"], &[z, x, y], hip_at, &f.femur)?;
            let tibia = leg(femur, "knee", "tibia", &["knee_angle"], &[z], Vector3::new(0.0, -f.thigh_length, 0.0), &f.tibia)?;
            let talus = leg(tibia, "ankle", "talus", &["ankle_angle"], &[f.ankle_axis], Vector3::new(0.0, -f.shank_length, 0.0), &f.talus)?;
            let heel = Vector3::new(-f.heel_to_ankle, f.sole_depth - f.ankle_height, 0.0);
            let calcn = leg(talus, "subtalar", "calcn", &["subtalar_angle"], &[f.subtalar_axis], heel, &f.calcn)?;
            leg(calcn, "mtp", "toes", &["mtp_angle"], &[f.mtp_axis], Vector3::new(f.heel_to_mtp, 0.0, 0.0), &f.toes)?;

            let j = |n: &str| format!("{n}_{side}");
            let r = |lo: f64, hi: f64| [lo.to_radians(), hi.to_radians()];
            for (joint, name, range) in [
                ("hip", "hip_flexion", r(-40.0, 120.0)),
                ("hip", "hip_adduction", r(-45.0, 30.0)),
                ("hip", "hip_rotation", r(-45.0, 45.0)),
                ("knee", "knee_angle", r(-120.0, 10.0)),
                ("ankle", "ankle_angle", r(-40.0, 30.0)),
                ("subtalar", "subtalar_angle", r(-20.0, 20.0)),
                ("mtp", "mtp_angle", r(-30.0, 70.0)),
            ] {
                coordinate(&j(joint), j(name), range, 0.0, MotionType::Rotational);
            }
        }
        b.add_frame("ground", ModelBuilder::WORLD, Se3::identity()).map_err(err)?;
        let model = b.build().map_err(|e| IoError::Model { path: MODEL_NAME.into(), source: e })?;
        let summary = ImportSummary { skipped: Vec::new(), locked: Vec::new(), bodies: 11, markers: 0 };
        Ok(OsimModel { model, coordinates, summary })
    }
}
