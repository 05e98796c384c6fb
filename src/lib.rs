//! # osc
//!
//! Turns measured human movement into a physically consistent forward-dynamic simulation:
//! the facade over the member crates. `osc::core` is the dynamics core, `osc::io` the model and
//! experiment file import. `use osc::prelude::*` brings the everyday names.

pub use osc_core as core;
pub use osc_io as io;
pub use osc_contact as contact;
pub use osc_opt as opt;
pub use osc_control as control;

pub mod prelude {
    pub use osc_core::spatial::{Force, Inertia, Motion, Se3};
    pub use osc_core::{
        center_of_mass, compute_all_terms, crba, forward_dynamics, forward_kinematics, frame_bias_acceleration,
        frame_jacobian, frame_placement, gravity_torques, integrate, kinetic_energy, nonlinear_effects,
        potential_energy, rnea, Data, FrameId, JointKind, Model, ModelBuilder, ReferenceFrame, TaskSpace,
    };
    pub use osc_io::urdf::{load_urdf, RootJoint};
}

