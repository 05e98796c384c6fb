//! The kinematic tree: immutable once built, shared freely (it is `Send + Sync`).

use crate::error::{Error, Result};
use crate::joint::JointKind;
use crate::spatial::{Inertia, Se3, Vector3};

/// Index of a joint, and of the body it moves. Index 0 is the universe (the fixed world body).
pub type JointIndex = usize;

/// Index of a frame, resolved once by [`Model::frame_id`] so hot paths never look up names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameId(pub usize);

/// A joint with its place in `q` and `v`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointModel {
    pub kind: JointKind,
    /// First index of this joint in `q`.
    pub idx_q: usize,
    /// First index of this joint in `v` (and in τ, the rows of M, the columns of Jacobians).
    pub idx_v: usize,
    pub nq: usize,
    pub nv: usize,
}

/// A named frame fixed to a body: a link of a URDF, a body of an .osim, a task frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub name: String,
    /// The joint whose body carries the frame (0: the world).
    pub joint: JointIndex,
    /// Placement of the frame in that body's frame.
    pub placement: Se3,
}

/// A kinematic tree of joints in depth-first order (parents before children, subtrees
/// contiguous), with body inertias, frames and gravity. Built by [`crate::ModelBuilder`].
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) joint_names: Vec<String>,
    pub(crate) parents: Vec<JointIndex>,
    pub(crate) joints: Vec<JointModel>,
    pub(crate) placements: Vec<Se3>,
    pub(crate) inertias: Vec<Inertia>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    /// `dof_parent[k]`: the nearest dof on the path from dof k to the root (the parent in the
    /// tree expanded to one dof per node), `NO_DOF` at the root. M's sparsity follows it.
    pub(crate) dof_parent: Vec<usize>,
    /// `dof_names[k]`: the coordinate name of dof k (the joint's own name for 1-dof joints,
    /// the coordinate names of coupled joints, `<joint>_vx … _wz` for free flyers).
    pub(crate) dof_names: Vec<String>,
    /// `dof_joint[k]`: the joint owning dof k.
    pub(crate) dof_joint: Vec<JointIndex>,
    /// `last_dof[i]`: the last dof on the path from joint i to the root (`NO_DOF` if none).
    pub(crate) last_dof: Vec<usize>,
    /// For each dof k, the dofs on its path to the root, nearest first (k excluded), flattened:
    /// `dof_ancestors[dof_ancestor_start[k]..dof_ancestor_start[k + 1]]`. The tree factor of M
    /// stores its rows in the same layout.
    pub(crate) dof_ancestors: Vec<usize>,
    pub(crate) dof_ancestor_start: Vec<usize>,
    /// `subtree_end[i]`: one past the last joint of the subtree rooted at i.
    pub(crate) subtree_end: Vec<JointIndex>,
    /// Kinematics fast path of each joint.
    pub(crate) paths: Vec<crate::joint::JointPath>,
    /// True when the joint placement's rotation is exactly the identity (skips a 3×3 product).
    pub(crate) placement_rot_identity: Vec<bool>,
    /// Centre of mass and rotational inertia about it of each body, in its frame (the inertia in
    /// the form the kinematics places it).
    pub(crate) body_com: Vec<Vector3<f64>>,
    pub(crate) body_i_com: Vec<crate::spatial::Matrix3<f64>>,
    /// The free-flyer joints (their quaternions are checked in every configuration).
    pub(crate) free_flyers: Vec<JointIndex>,
    /// True when some joint has a configuration-dependent motion subspace.
    pub(crate) has_variable_subspace: bool,
}

/// Marks "no dof" in [`Model::dof_parents`]-style arrays.
pub const NO_DOF: usize = usize::MAX;

impl Model {
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joints including the universe (index 0).
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    pub fn nq(&self) -> usize {
        self.nq
    }

    pub fn nv(&self) -> usize {
        self.nv
    }

    pub fn nframes(&self) -> usize {
        self.frames.len()
    }

    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Joint names, index 0 being `"universe"`.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    pub fn joint(&self, i: JointIndex) -> &JointModel {
        &self.joints[i]
    }

    pub fn joints(&self) -> &[JointModel] {
        &self.joints
    }

    pub fn parent(&self, i: JointIndex) -> JointIndex {
        self.parents[i]
    }

    /// Placement of joint i's frame in its parent body.
    pub fn joint_placement(&self, i: JointIndex) -> &Se3 {
        &self.placements[i]
    }

    /// Inertia of the body moved by joint i, in that body's frame.
    pub fn body_inertia(&self, i: JointIndex) -> &Inertia {
        &self.inertias[i]
    }

    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    pub fn frame(&self, id: FrameId) -> Result<&Frame> {
        self.frames.get(id.0).ok_or(Error::FrameOutOfRange(id.0))
    }

    pub fn frame_id(&self, name: &str) -> Result<FrameId> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .map(FrameId)
            .ok_or_else(|| Error::UnknownFrame(name.to_string()))
    }

    pub fn joint_id(&self, name: &str) -> Result<JointIndex> {
        self.joint_names
            .iter()
            .position(|n| n == name)
            .filter(|&i| i > 0)
            .ok_or_else(|| Error::UnknownJoint(name.to_string()))
    }

    /// Names of the dofs in v order (coordinates of an .osim model, joints of a URDF).
    pub fn dof_names(&self) -> &[String] {
        &self.dof_names
    }

    /// The dof (index in v) of a coordinate name.
    pub fn dof_index(&self, name: &str) -> Result<usize> {
        self.dof_names.iter().position(|n| n == name).ok_or_else(|| Error::UnknownJoint(name.to_string()))
    }

    /// Dof parent array (see the field doc); `NO_DOF` marks the root.
    pub fn dof_parents(&self) -> &[usize] {
        &self.dof_parent
    }

    /// The dofs on the path from dof k to the root, nearest first (k excluded).
    pub fn dof_ancestors(&self, k: usize) -> &[usize] {
        &self.dof_ancestors[self.dof_ancestor_start[k]..self.dof_ancestor_start[k + 1]]
    }

    /// One past the last joint of the subtree rooted at joint i.
    pub fn subtree_end(&self, i: JointIndex) -> JointIndex {
        self.subtree_end[i]
    }

    /// True if joint `ancestor` lies on the path from joint `j` to the root (or is `j`).
    pub fn is_ancestor(&self, ancestor: JointIndex, j: JointIndex) -> bool {
        ancestor <= j && j < self.subtree_end[ancestor]
    }

    /// Mass of all moving bodies.
    pub fn total_mass(&self) -> f64 {
        self.inertias.iter().skip(1).map(|y| y.mass).sum()
    }

    /// The same model under another gravity (for example none, for energy-conservation checks).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Result<Model> {
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(crate::error::ModelError::InvalidGravity([gravity.x, gravity.y, gravity.z]).into());
        }
        self.gravity = gravity;
        Ok(self)
    }

    /// The neutral configuration (all joints at zero, identity quaternions).
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for j in &self.joints[1..] {
            j.kind.neutral(&mut q[j.idx_q..j.idx_q + j.nq]);
        }
        q
    }
}
