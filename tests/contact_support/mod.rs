//! Helpers shared by the contact tests (included with `#[path = "contact_support/mod.rs"] mod support;`;
//! as a test target of its own it holds no tests).
#![allow(dead_code)]

use osc::core::spatial::{Inertia, Matrix3, Se3, Vector3};
use osc::core::{JointKind, Model, ModelBuilder};

pub const G: f64 = 9.80665;

#[path = "../common/mod.rs"]
mod common;
pub use common::shared_dir;

/// subject01's scaled gait2392 model (23 dof), if the shared data is there.
pub fn subject01() -> Option<Model> {
    let path = shared_dir()?.join("data/opensim-gait2392/subject01_simbody.osim");
    Some(osc::io::osim::load_osim(path, &[]).unwrap().model)
}

/// A free-floating rigid body ("foot", frame `foot` at its origin) of mass `mass` with its
/// centre of mass at `com`, in a y-up world (g = 9.80665 m/s²).
pub fn free_body(mass: f64, com: [f64; 3]) -> Model {
    let mut b = ModelBuilder::new("free foot");
    b.gravity(Vector3::new(0.0, -G, 0.0));
    let i = Inertia::from_com(mass, com.into(), Matrix3::from_diagonal(&(Vector3::new(1.4e-3, 4.0e-3, 4.2e-3) * (mass / 1.2))));
    let body = b.add_joint(ModelBuilder::WORLD, "foot", JointKind::FreeFlyer, Se3::identity(), i).unwrap();
    b.add_frame("foot", body, Se3::identity()).unwrap();
    b.build().unwrap()
}

/// Free-flyer configuration `[x y z qx qy qz qw]` from a position and a rotation vector.
pub fn free_q(p: [f64; 3], rotvec: [f64; 3]) -> Vec<f64> {
    let r = nalgebra::Rotation3::from_scaled_axis(Vector3::from(rotvec));
    let u = nalgebra::UnitQuaternion::from_rotation_matrix(&r);
    vec![p[0], p[1], p[2], u.i, u.j, u.k, u.w]
}

/// A small deterministic generator (xorshift64*).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        Vector3::new(self.uniform(lo, hi), self.uniform(lo, hi), self.uniform(lo, hi))
    }
}

/// Largest `|a − b|` over the entries, relative to `max(floor, max|b|)`.
pub fn rel_err(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(floor, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}
