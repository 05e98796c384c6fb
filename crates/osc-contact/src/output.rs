//! What an evaluation writes: per point, per body, per foot, and the generalized forces; and the
//! ground-reaction summary in the force-plate convention of OpenSim GRF files.

use crate::contact_model::{ContactModel, FootId};
use crate::error::{ContactError, Result};
use crate::ground::Ground;
use crate::law::{PointForce, PointKinematics};
use nalgebra::DVector;
use osc_core::spatial::{Force, Vector3};
use osc_core::JointIndex;

/// One contact point after an evaluation. World axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointContact {
    /// Where the force acts \[m\] (the body point; for spheres midway between sphere and plane).
    pub position: Vector3<f64>,
    /// Velocity of the body's material point there [m/s].
    pub velocity: Vector3<f64>,
    /// What the law saw.
    pub kinematics: PointKinematics,
    /// What the law gave.
    pub force: PointForce,
    /// `F_n n + F_t`, the force on the body \[N\].
    pub force_world: Vector3<f64>,
}

/// A foot's ground reaction as a force plate (OpenSim GRF file) reports it, in world (ground)
/// axes: the force on the foot, the centre of pressure on the ground plane, and the free moment
/// about the COP, which has only a normal component.
///
/// From the foot's wrench `(F, M_o)` about the world origin: `M_p = M_o − p × F` about the
/// ground point `p`, `F_n = n·F`; if `F_n > threshold`, `cop = p + (n × M_p)/F_n` (the point of
/// the plane about which the tangential moment vanishes) and `free_moment = (n·(M_p − (cop − p)
/// × F)) n`. Below the threshold (swing) there is no meaningful COP: `loaded` is false, `cop` is
/// the projection onto the plane of the foot's point centroid and the free moment is zero (the
/// wrench itself stays exact in [`FootOutput::wrench`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundReaction {
    /// Force of the ground on the foot \[N\].
    pub force: Vector3<f64>,
    /// Centre of pressure, on the ground plane \[m\].
    pub cop: Vector3<f64>,
    /// Free moment about the COP [N·m], along the normal.
    pub free_moment: Vector3<f64>,
    /// Its signed size `n·free_moment` [N·m].
    pub normal_moment: f64,
    /// `n·F` \[N\].
    pub normal_force: f64,
    /// `n·F > threshold`: the COP and free moment are meaningful.
    pub loaded: bool,
}

impl GroundReaction {
    /// The summary of a wrench `w` (world axes, about the world origin) on a foot; `centre` is
    /// used for the COP when unloaded (projected onto the plane).
    pub fn from_wrench(ground: &Ground, w: &Force, threshold: f64, centre: &Vector3<f64>) -> GroundReaction {
        let n = ground.normal();
        let p = ground.point();
        let m_p = w.ang - p.cross(&w.lin);
        let fn_ = n.dot(&w.lin);
        if fn_ > threshold {
            let s = n.cross(&m_p) / fn_;
            let t = n.dot(&(m_p - s.cross(&w.lin)));
            GroundReaction { force: w.lin, cop: p + s, free_moment: n * t, normal_moment: t, normal_force: fn_, loaded: true }
        } else {
            GroundReaction {
                force: w.lin,
                cop: ground.project(centre),
                free_moment: Vector3::zeros(),
                normal_moment: 0.0,
                normal_force: fn_,
                loaded: false,
            }
        }
    }

    /// The wrench about the world origin that a force plate reading `(force, cop, free_moment)`
    /// stands for: `[F; cop × F + T]` (for turning measured GRF into wrenches).
    pub fn wrench(&self) -> Force {
        Force::new(self.force, self.cop.cross(&self.force) + self.free_moment)
    }
}

/// One foot after an evaluation. World axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootOutput {
    /// The ground's wrench on the foot, about the world origin.
    pub wrench: Force,
    /// The same wrench about the foot frame's origin (METHOD §2's `w_k`).
    pub wrench_at_frame: Force,
    /// Where the foot frame's origin was \[m\].
    pub frame_origin: Vector3<f64>,
    /// The force-plate summary.
    pub grf: GroundReaction,
}

impl FootOutput {
    /// The wrench about any point `p` (world coordinates).
    pub fn wrench_about(&self, p: &Vector3<f64>) -> Force {
        self.wrench.at_point(p)
    }
}

/// Everything [`ContactModel::evaluate`] writes, allocated once by [`ContactOutput::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContactOutput {
    /// `[npoints]` per contact point, in the contact model's point order.
    pub points: Vec<PointContact>,
    /// `[njoints]` the contact wrench on each body, world axes about the world origin: the form
    /// `rnea` and `forward_dynamics` take as external wrenches.
    pub body_wrenches: Vec<Force>,
    /// `[nfeet]` per foot.
    pub feet: Vec<FootOutput>,
    /// `[nv]` generalized contact forces `τ_c = Σ_k J_kᵀ w_k`.
    pub tau: DVector<f64>,
    /// `[njoints]` scratch: subtree sums of `body_wrenches`.
    pub(crate) subtree: Vec<Force>,
}

impl ContactOutput {
    pub fn new(contact: &ContactModel) -> Self {
        let (nj, nv) = contact.model_size();
        ContactOutput {
            points: vec![PointContact::default(); contact.npoints()],
            body_wrenches: vec![Force::zero(); nj],
            feet: vec![FootOutput::default(); contact.feet().len()],
            tau: DVector::zeros(nv),
            subtree: vec![Force::zero(); nj],
        }
    }

    pub fn foot(&self, id: FootId) -> Result<&FootOutput> {
        self.feet.get(id.0).ok_or(ContactError::FootOutOfRange(id.0))
    }

    /// The contact wrench on the body of `joint` about the point `p` (world coordinates).
    pub fn body_wrench_about(&self, joint: JointIndex, p: &Vector3<f64>) -> Result<Force> {
        let w = self.body_wrenches.get(joint).ok_or(ContactError::ModelMismatch {
            what: "joint index",
            expected: self.body_wrenches.len(),
            got: joint,
        })?;
        Ok(w.at_point(p))
    }

    pub(crate) fn check(&self, contact: &ContactModel) -> Result<()> {
        let (nj, nv) = contact.model_size();
        if self.points.len() != contact.npoints() {
            return Err(ContactError::PointCountMismatch {
                what: "contact output",
                expected: contact.npoints(),
                got: self.points.len(),
            });
        }
        for (what, expected, got) in [
            ("contact output (bodies)", nj, self.body_wrenches.len()),
            ("contact output (scratch)", nj, self.subtree.len()),
            ("contact output (dofs)", nv, self.tau.len()),
            ("contact output (feet)", contact.feet().len(), self.feet.len()),
        ] {
            if expected != got {
                return Err(ContactError::ModelMismatch { what, expected, got });
            }
        }
        Ok(())
    }
}
