//! Spatial algebra (Featherstone) on nalgebra fixed-size types.
//!
//! Every 6-vector is ordered `[linear; angular]`, as in the public API of the whole project:
//! a [`Motion`] is `[v; ω]`, a [`Force`] is `[f; τ]`. A spatial quantity is always "expressed in"
//! a frame and "about" that frame's origin; the algorithms of this crate keep theirs in world
//! axes about the world origin, which makes accumulating them along the tree a plain sum.

mod force;
mod inertia;
mod motion;
mod se3;
mod so3;

pub use force::Force;
pub use inertia::Inertia;
pub use motion::Motion;
pub use se3::Se3;
pub use so3::{exp3, log3, skew};

pub use nalgebra::{Matrix3, Vector3, Vector6};
