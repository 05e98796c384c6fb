//! # osc-contact
//!
//! Foot–ground contact (METHOD §6): a ground plane that may move tangentially (a treadmill
//! belt), contact points fixed to the foot bodies, the published contact laws, and what the
//! dynamics and the foot-trajectory optimisation need from them:
//!
//! - [`Ground`]: a point and a unit normal (default `−g/|g|` through the origin), and a belt
//!   velocity; slip is measured relative to the belt.
//! - Contact points: explicit ([`PointSpec`]) or the default 8-point sole layout per foot on the
//!   heel (calcaneus) and toes bodies ([`SoleLayout`]), computed from the model.
//! - Laws ([`ContactLaw`]), each a validated settings struct with the defaults of METHOD §6:
//!   [`GerritsenLaw`] (cubic, smooth friction), [`AndersonLaw`] (exponential normal law, damped
//!   shear spring with a moving set point), [`HuntCrossleyLaw`] (smooth Hunt–Crossley spheres).
//!   Per point: `law.force(&PointKinematics, &PointState) -> PointForce`.
//! - The Anderson set points are explicit [`ContactState`]; only
//!   [`ContactModel::advance_state`] (or [`RigidFoot::advance_state`]) changes it.
//! - [`ContactModel`]: built once against a model (names resolved once), evaluated after the
//!   kinematics into a preallocated [`ContactOutput`]: per point forces, per body wrenches (world
//!   origin; the external-wrench form of `rnea`/`forward_dynamics`), per foot wrenches and the
//!   force-plate summary [`GroundReaction`] (force, COP on the plane, free moment about it), and
//!   the generalized forces `τ = Σ Jᵀ w`. No allocation per evaluation.
//! - [`RigidFoot`]: one foot as a rigid body at a given pose and twist, with the analytic
//!   derivatives of its wrench with respect to the pose and the twist.
//!
//! Conventions (METHOD §1): SI units, world axes, spatial vectors `[linear; angular]`; the force
//! of a point is the ground's force on the body, `f = F_n n + F_t`.
//!
//! Where the implementation fills in or departs from METHOD §6 (each law's docs give its
//! equations): the 2-D gait2d friction acts along the 3-D slip direction; the Anderson law keeps
//! Simbody's static/kinetic friction pair (0.7/0.5) with its sliding state, its normal clamp
//! `[0, 10⁵ N]`, and moves its set point by METHOD's rule `p0 = p_t + F_t/k_t` (Simbody caps the
//! elastic part alone); the spheres use Simbody's smoothing constants and application point
//! (midway between sphere and plane) and sit on the same 8-point layout as the point laws (lifted
//! by their radius), not on Falisse's 6 spheres per foot.
//!
//! ```
//! use osc_contact::{ContactModel, ContactOutput, FootSpec, Ground, PointSpec};
//! use osc_core::spatial::{Inertia, Matrix3, Se3, Vector3};
//! use osc_core::{forward_kinematics_velocity, Data, JointKind, ModelBuilder};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // A free-floating 1.2 kg "foot" in a y-up world, four sole points 1 cm below its origin.
//! let mut b = ModelBuilder::new("foot");
//! b.gravity(Vector3::new(0.0, -9.80665, 0.0));
//! let inertia = Inertia::from_com(1.2, Vector3::new(0.1, 0.03, 0.0), Matrix3::from_diagonal_element(4e-3));
//! let foot = b.add_joint(ModelBuilder::WORLD, "foot", JointKind::FreeFlyer, Se3::identity(), inertia)?;
//! b.add_frame("calcn", foot, Se3::identity())?;
//! let model = b.build()?;
//! let sole = [[0.02, -0.01, -0.03], [0.02, -0.01, 0.03], [0.18, -0.01, -0.04], [0.18, -0.01, 0.04]];
//! let points = sole.iter().map(|p| PointSpec::new("calcn", *p)).collect();
//! let ground = Ground::new([0.0, -0.0075, 0.0].into(), [0.0, 1.0, 0.0].into(), [-1.13, 0.0, 0.0].into())?;
//! let contact = ContactModel::builder().ground(ground).foot(FootSpec::explicit("right", "calcn", points)).build(&model)?;
//!
//! let mut data = Data::new(&model);
//! let mut q = model.neutral();
//! q[1] = 0.0;                                            // the sole 2.5 mm into the belt
//! let v = vec![0.0; model.nv()];
//! forward_kinematics_velocity(&model, &mut data, &q, &v)?;
//! let mut state = contact.new_state(&model, &data)?;
//! let mut out = ContactOutput::new(&contact);
//! contact.evaluate(&model, &data, &state, &mut out)?;    // forces, wrenches, GRF, τ
//! let grf = &out.feet[0].grf;
//! assert!(grf.loaded && grf.force.y > 0.0 && (grf.cop.y + 0.0075).abs() < 1e-12);
//! contact.advance_state(&mut state, &out, 1e-3)?;        // the one explicit state update
//! # Ok(()) }
//! ```

pub mod contact_model;
pub mod error;
pub mod ground;
pub mod law;
pub mod layout;
pub mod output;
pub mod rigid_foot;

pub use contact_model::{ContactModel, ContactModelBuilder, ContactPoint, ContactState, Foot, FootId, FootSpec};
pub use error::{ContactError, Result};
pub use ground::Ground;
pub use law::{
    AndersonLaw, AndersonLawBuilder, ContactLaw, GerritsenLaw, GerritsenLawBuilder, HuntCrossleyLaw, HuntCrossleyLawBuilder,
    PointForce, PointJacobian, PointKinematics, PointState, SpringZeroUpdate,
};
pub use layout::{PointSpec, SoleLayout, SolePair};
pub use output::{ContactOutput, FootOutput, GroundReaction, PointContact};
pub use rigid_foot::{FootEvaluation, RigidFoot, WrenchPoint};
