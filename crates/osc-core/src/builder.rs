//! Validated construction of a [`Model`]; fixed joints are merged here.

use crate::error::{Error, ModelError};
use crate::joint::JointKind;
use crate::model::{Frame, JointModel, Model, NO_DOF};
use crate::spatial::{Inertia, Matrix3, Se3, Vector3};
use std::collections::HashSet;

/// A body handle while building: index into the builder's bodies; [`ModelBuilder::WORLD`] is the universe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BodyId(pub usize);

struct PendingBody {
    joint_name: String,
    parent: usize,
    kind: JointKind,
    placement: Se3,
    inertia: Inertia,
}

struct PendingFrame {
    name: String,
    body: usize,
    placement: Se3,
}

/// Builds a [`Model`]: add bodies parent first, each with the joint that moves it, then frames.
///
/// `build` merges every body attached by [`JointKind::Fixed`] into its nearest moving ancestor
/// (inertias combined, frames kept with their composed placements), orders the remaining joints
/// depth-first (children in the order they were added) and checks the order invariants the
/// algorithms rely on.
pub struct ModelBuilder {
    name: String,
    bodies: Vec<PendingBody>,
    frames: Vec<PendingFrame>,
    gravity: Vector3<f64>,
}

impl Default for ModelBuilder {
    fn default() -> Self {
        Self::new("model")
    }
}

impl ModelBuilder {
    /// The world body.
    pub const WORLD: BodyId = BodyId(0);

    pub fn new(name: &str) -> Self {
        let world = PendingBody {
            joint_name: "universe".into(),
            parent: 0,
            kind: JointKind::Fixed,
            placement: Se3::identity(),
            inertia: Inertia::zero(),
        };
        Self { name: name.into(), bodies: vec![world], frames: Vec::new(), gravity: Vector3::new(0.0, 0.0, -9.81) }
    }

    pub fn gravity(&mut self, g: Vector3<f64>) -> &mut Self {
        self.gravity = g;
        self
    }

    /// Adds a body moved by a joint of `kind` named `joint_name`, whose joint frame sits at
    /// `placement` in the parent body, with `inertia` in the new body's frame.
    /// Revolute and prismatic axes are normalised here.
    pub fn add_joint(
        &mut self,
        parent: BodyId,
        joint_name: &str,
        kind: JointKind,
        placement: Se3,
        inertia: Inertia,
    ) -> Result<BodyId, ModelError> {
        if parent.0 >= self.bodies.len() {
            return Err(ModelError::UnknownParent { joint: joint_name.into(), parent: parent.0 });
        }
        let kind = normalised(joint_name, kind)?;
        if !is_rigid_transform(&placement) {
            return Err(ModelError::InvalidPlacement { joint: joint_name.into() });
        }
        check_inertia(joint_name, &inertia)?;
        self.bodies.push(PendingBody { joint_name: joint_name.into(), parent: parent.0, kind, placement, inertia });
        Ok(BodyId(self.bodies.len() - 1))
    }

    /// Adds a frame fixed to `body` at `placement` in the body's frame.
    pub fn add_frame(&mut self, name: &str, body: BodyId, placement: Se3) -> Result<(), ModelError> {
        if body.0 >= self.bodies.len() {
            return Err(ModelError::UnknownBody { frame: name.into(), body: body.0 });
        }
        if !is_rigid_transform(&placement) {
            return Err(ModelError::InvalidPlacement { joint: format!("frame {name}") });
        }
        self.frames.push(PendingFrame { name: name.into(), body: body.0, placement });
        Ok(())
    }

    pub fn build(self) -> Result<Model, Error> {
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(ModelError::InvalidGravity([self.gravity.x, self.gravity.y, self.gravity.z]).into());
        }
        let n = self.bodies.len();
        // Each body's anchor: itself if it moves (or is the world), else the anchor of its parent;
        // `anchor_m_body` places the body in its anchor's frame.
        let mut anchor = vec![0usize; n];
        let mut anchor_m_body = vec![Se3::identity(); n];
        for b in 1..n {
            let body = &self.bodies[b];
            if body.kind == JointKind::Fixed {
                anchor[b] = anchor[body.parent];
                anchor_m_body[b] = anchor_m_body[body.parent] * body.placement;
            } else {
                anchor[b] = b;
            }
        }
        // Depth-first order of the moving bodies.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
        for b in 1..n {
            if anchor[b] == b {
                children[anchor[self.bodies[b].parent]].push(b);
            }
        }
        let mut order = Vec::new();
        let mut stack = vec![0usize];
        while let Some(b) = stack.pop() {
            order.push(b);
            stack.extend(children[b].iter().rev());
        }
        let mut joint_of = vec![usize::MAX; n];
        for (j, &b) in order.iter().enumerate() {
            joint_of[b] = j;
        }

        let mut names_seen = HashSet::new();
        let nj = order.len();
        let mut joint_names = Vec::with_capacity(nj);
        let mut parents = Vec::with_capacity(nj);
        let mut joints = Vec::with_capacity(nj);
        let mut placements = Vec::with_capacity(nj);
        let mut inertias = vec![Inertia::zero(); nj];
        let (mut nq, mut nv) = (0, 0);
        for &b in &order {
            let body = &self.bodies[b];
            if !names_seen.insert(body.joint_name.clone()) {
                return Err(ModelError::DuplicateName(body.joint_name.clone()).into());
            }
            joint_names.push(body.joint_name.clone());
            let (parent, placement) = if b == 0 {
                (0, Se3::identity())
            } else {
                let p = anchor[body.parent];
                (joint_of[p], anchor_m_body[body.parent] * body.placement)
            };
            parents.push(parent);
            placements.push(placement);
            let kind = if b == 0 { JointKind::Fixed } else { body.kind.clone() };
            let (jq, jv) = (kind.nq(), kind.nv());
            joints.push(JointModel { kind, idx_q: nq, idx_v: nv, nq: jq, nv: jv });
            nq += jq;
            nv += jv;
        }
        for b in 1..n {
            let j = joint_of[anchor[b]];
            inertias[j] += anchor_m_body[b].act_inertia(&self.bodies[b].inertia);
        }

        let mut frame_names = HashSet::new();
        let mut frames = Vec::with_capacity(self.frames.len());
        for f in self.frames {
            if !frame_names.insert(f.name.clone()) {
                return Err(ModelError::DuplicateName(f.name).into());
            }
            frames.push(Frame {
                name: f.name,
                joint: joint_of[anchor[f.body]],
                placement: anchor_m_body[f.body] * f.placement,
            });
        }

        let mut model = Model {
            name: self.name,
            joint_names,
            parents,
            joints,
            placements,
            inertias,
            frames,
            gravity: self.gravity,
            nq,
            nv,
            dof_parent: Vec::new(),
            dof_joint: Vec::new(),
            dof_names: Vec::new(),
            dof_ancestors: Vec::new(),
            dof_ancestor_start: Vec::new(),
            last_dof: Vec::new(),
            subtree_end: Vec::new(),
            paths: Vec::new(),
            body_com: Vec::new(),
            body_i_com: Vec::new(),
            free_flyers: Vec::new(),
            placement_rot_identity: Vec::new(),
            has_variable_subspace: false,
        };
        finish_topology(&mut model)?;
        Ok(model)
    }
}

/// Derived arrays (dof tree, subtrees) and the order invariants: parent < child, subtrees contiguous.
fn finish_topology(m: &mut Model) -> Result<(), Error> {
    let nj = m.joints.len();
    for i in 1..nj {
        if m.parents[i] >= i {
            return Err(ModelError::Order { joint: i, reason: "parent index not below child index" }.into());
        }
    }
    let mut subtree_end: Vec<usize> = (0..nj).map(|i| i + 1).collect();
    for i in (1..nj).rev() {
        let p = m.parents[i];
        subtree_end[p] = subtree_end[p].max(subtree_end[i]);
    }
    for i in 1..nj {
        let p = m.parents[i];
        if !(p < i && subtree_end[i] <= subtree_end[p]) {
            return Err(ModelError::Order { joint: i, reason: "subtree not contiguous" }.into());
        }
    }
    // Contiguity: every joint inside [i, subtree_end[i]) must descend from i.
    for i in 1..nj {
        for k in i + 1..subtree_end[i] {
            if m.parents[k] < i {
                return Err(ModelError::Order { joint: k, reason: "subtree not contiguous" }.into());
            }
        }
    }
    let mut dof_parent = vec![NO_DOF; m.nv];
    let mut dof_joint = vec![0; m.nv];
    let mut last_dof = vec![NO_DOF; nj];
    for i in 1..nj {
        let j = &m.joints[i];
        let mut prev = last_dof[m.parents[i]];
        for k in j.idx_v..j.idx_v + j.nv {
            dof_parent[k] = prev;
            dof_joint[k] = i;
            prev = k;
        }
        last_dof[i] = prev;
    }
    let mut dof_ancestors = Vec::new();
    let mut dof_ancestor_start = vec![0];
    for k in 0..m.nv {
        let mut d = dof_parent[k];
        while d != NO_DOF {
            dof_ancestors.push(d);
            d = dof_parent[d];
        }
        dof_ancestor_start.push(dof_ancestors.len());
    }
    m.dof_ancestors = dof_ancestors;
    let mut dof_names = Vec::with_capacity(m.nv);
    for (j, name) in m.joints.iter().zip(&m.joint_names).skip(1) {
        match &j.kind {
            JointKind::Coupled(c) => dof_names.extend(c.coordinates.iter().cloned()),
            JointKind::FreeFlyer => dof_names.extend(["vx", "vy", "vz", "wx", "wy", "wz"].iter().map(|s| format!("{name}_{s}"))),
            _ => dof_names.extend((0..j.nv).map(|_| name.clone())),
        }
    }
    let mut seen = HashSet::new();
    if let Some(dup) = dof_names.iter().find(|n| !seen.insert(n.as_str())) {
        return Err(ModelError::DuplicateName(dup.clone()).into());
    }
    m.dof_names = dof_names;
    m.dof_ancestor_start = dof_ancestor_start;
    m.body_com = m.inertias.iter().map(|y| y.com()).collect();
    m.body_i_com = m.inertias.iter().map(|y| y.inertia_at_com()).collect();
    m.free_flyers = (0..nj).filter(|&i| m.joints[i].kind == JointKind::FreeFlyer).collect();
    m.paths = m.joints.iter().map(|j| crate::joint::JointPath::of(&j.kind)).collect();
    m.placement_rot_identity = m.placements.iter().map(|p| p.rot == Matrix3::identity()).collect();
    m.has_variable_subspace = m.joints.iter().any(|j| !j.kind.has_constant_subspace());
    m.dof_parent = dof_parent;
    m.dof_joint = dof_joint;
    m.last_dof = last_dof;
    m.subtree_end = subtree_end;
    Ok(())
}

fn normalised(joint: &str, kind: JointKind) -> Result<JointKind, ModelError> {
    let unit = |a: Vector3<f64>| {
        let n = a.norm();
        if n.is_finite() && n > 1e-12 {
            Ok(a / n)
        } else {
            Err(ModelError::InvalidAxis { joint: joint.into(), axis: [a.x, a.y, a.z] })
        }
    };
    Ok(match kind {
        JointKind::Revolute { axis } => JointKind::Revolute { axis: unit(axis)? },
        JointKind::Prismatic { axis } => JointKind::Prismatic { axis: unit(axis)? },
        other => other,
    })
}

fn is_rigid_transform(m: &Se3) -> bool {
    let finite = m.rot.iter().chain(m.trans.iter()).all(|x| x.is_finite());
    finite && (m.rot.transpose() * m.rot - Matrix3::identity()).amax() < 1e-9 && m.rot.determinant() > 0.0
}

/// Physical validity of a body inertia: m ≥ 0, and the rotational inertia about the centre of
/// mass symmetric positive semi-definite with principal moments obeying the triangle inequality
/// (to a relative 1e-9, so values rounded in a file still pass). A massless body (m = 0) must have
/// no rotational inertia. Returns the reason when it is not valid.
pub fn validate_inertia(y: &Inertia) -> Result<(), String> {
    if !(y.mass.is_finite() && y.h.iter().all(|x| x.is_finite()) && y.i_o.iter().all(|x| x.is_finite())) {
        return Err("not finite".into());
    }
    if y.mass < 0.0 {
        return Err(format!("negative mass {}", y.mass));
    }
    let ic = y.inertia_at_com();
    if y.mass == 0.0 {
        if ic.amax() > 0.0 || y.h.amax() > 0.0 {
            return Err("zero mass with a non-zero inertia".into());
        }
        return Ok(());
    }
    let tol = 1e-9 * ic.amax();
    if (ic - ic.transpose()).amax() > tol {
        return Err("rotational inertia not symmetric".into());
    }
    let eig = ic.symmetric_eigenvalues();
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a.min(b).min(c) < -tol {
        return Err(format!("rotational inertia not positive definite (principal moments {a:e}, {b:e}, {c:e})"));
    }
    if a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return Err(format!("principal moments {a:e}, {b:e}, {c:e} violate the triangle inequality"));
    }
    Ok(())
}

fn check_inertia(joint: &str, y: &Inertia) -> Result<(), ModelError> {
    validate_inertia(y).map_err(|reason| ModelError::InvalidInertia { joint: joint.into(), reason })
}
