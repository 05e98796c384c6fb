//! The contact model: a ground, a law and the feet's contact points, built once against a
//! [`Model`] (names resolved to joints and frames once), then evaluated every step without
//! allocating.

use crate::error::{ContactError, Result};
use crate::ground::Ground;
use crate::law::{ContactLaw, PointKinematics, PointState};
use crate::layout::{PointSpec, SoleLayout};
use crate::output::{ContactOutput, GroundReaction, PointContact};
use osc_core::spatial::{Force, Motion, Se3, Vector3};
use osc_core::{FrameId, JointIndex, Model};
use std::collections::HashSet;
use std::ops::Range;

/// Index of a foot, resolved once by [`ContactModel::foot_id`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FootId(pub usize);

/// How a foot's points are given.
#[derive(Clone, Debug, PartialEq)]
enum Points {
    Layout { heel: String, toes: String, layout: SoleLayout },
    Explicit(Vec<PointSpec>),
}

/// A foot to build: a name, a reference frame (the foot's task frame: wrenches "at the foot"
/// are about its origin) and its points.
#[derive(Clone, Debug, PartialEq)]
pub struct FootSpec {
    name: String,
    frame: String,
    points: Points,
}

impl FootSpec {
    /// The default 8-point sole layout ([`SoleLayout::default`]) on the heel and toes bodies;
    /// the foot frame is the heel body's.
    pub fn default_layout(name: &str, heel: &str, toes: &str) -> Self {
        FootSpec {
            name: name.into(),
            frame: heel.into(),
            points: Points::Layout { heel: heel.into(), toes: toes.into(), layout: SoleLayout::default() },
        }
    }

    /// Explicit points (on any bodies); `frame` is the foot's reference frame.
    pub fn explicit(name: &str, frame: &str, points: Vec<PointSpec>) -> Self {
        FootSpec { name: name.into(), frame: frame.into(), points: Points::Explicit(points) }
    }

    /// Another sole layout (for a foot made by [`FootSpec::default_layout`]; ignored otherwise).
    pub fn layout(mut self, layout: SoleLayout) -> Self {
        if let Points::Layout { layout: l, .. } = &mut self.points {
            *l = layout;
        }
        self
    }

    /// Another reference frame for the foot.
    pub fn frame(mut self, frame: &str) -> Self {
        self.frame = frame.into();
        self
    }
}

/// Builds a [`ContactModel`]: settings are checked by `build`, against the model.
#[derive(Clone, Debug)]
pub struct ContactModelBuilder {
    ground: Option<Ground>,
    law: ContactLaw,
    feet: Vec<FootSpec>,
    cop_threshold: f64,
}

impl Default for ContactModelBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ContactModelBuilder {
    pub fn new() -> Self {
        ContactModelBuilder { ground: None, law: ContactLaw::default(), feet: Vec::new(), cop_threshold: 1.0 }
    }

    /// The ground (default: [`Ground::from_gravity`] of the model's gravity).
    pub fn ground(mut self, ground: Ground) -> Self {
        self.ground = Some(ground);
        self
    }

    /// The contact law (default: [`crate::GerritsenLaw`] with its published constants).
    pub fn law(mut self, law: impl Into<ContactLaw>) -> Self {
        self.law = law.into();
        self
    }

    /// Normal force \[N\] below which a foot's ground reaction reports no centre of pressure
    /// (default 1 N): see [`GroundReaction`].
    pub fn cop_threshold(mut self, newtons: f64) -> Self {
        self.cop_threshold = newtons;
        self
    }

    pub fn foot(mut self, foot: FootSpec) -> Self {
        self.feet.push(foot);
        self
    }

    /// The two feet of an OpenSim gait model: `"right"` on `calcn_r`/`toes_r`, `"left"` on
    /// `calcn_l`/`toes_l`, both with `layout` (mirrored for the left foot, [`SoleLayout::left`]).
    pub fn opensim_feet(self, layout: SoleLayout) -> Self {
        self.foot(FootSpec::default_layout("right", "calcn_r", "toes_r").layout(layout))
            .foot(FootSpec::default_layout("left", "calcn_l", "toes_l").layout(layout.left()))
    }

    pub fn build(self, model: &Model) -> Result<ContactModel> {
        let ground = match self.ground {
            Some(g) => g,
            None => Ground::from_gravity(model.gravity())?,
        };
        if !(self.cop_threshold.is_finite() && self.cop_threshold >= 0.0) {
            return Err(ContactError::InvalidParameter {
                law: "contact model",
                name: "cop_threshold",
                requirement: "finite and ≥ 0",
                value: self.cop_threshold,
            });
        }
        if self.feet.is_empty() {
            return Err(ContactError::NoFeet);
        }
        let frame = |name: &str| -> Result<(FrameId, JointIndex, Se3)> {
            let id = model
                .frame_id(name)
                .map_err(|_| ContactError::UnknownBody { name: name.to_string(), model: model.name().to_string() })?;
            let f = model.frame(id)?;
            Ok((id, f.joint, f.placement))
        };
        let mut names = HashSet::new();
        let mut points = Vec::new();
        let mut feet = Vec::new();
        for spec in &self.feet {
            if !names.insert(spec.name.clone()) {
                return Err(ContactError::DuplicateFoot(spec.name.clone()));
            }
            let list = match &spec.points {
                Points::Layout { heel, toes, layout } => {
                    layout.points(model, &spec.name, heel, toes, self.law.sphere_radius())?
                }
                Points::Explicit(p) => p.clone(),
            };
            if list.is_empty() {
                return Err(ContactError::EmptyFoot(spec.name.clone()));
            }
            let start = points.len();
            for (k, p) in list.iter().enumerate() {
                if !p.position.iter().all(|x| x.is_finite()) {
                    return Err(ContactError::NonFinitePoint { foot: spec.name.clone(), index: k, position: p.position.into() });
                }
                let (_, joint, placement) = frame(&p.frame)?;
                points.push(ContactPoint {
                    frame: p.frame.clone(),
                    frame_position: p.position,
                    joint,
                    local: placement.transform_point(&p.position),
                    foot: feet.len(),
                });
            }
            let (fid, fjoint, fplacement) = frame(&spec.frame)?;
            feet.push(Foot {
                name: spec.name.clone(),
                frame_name: spec.frame.clone(),
                frame: fid,
                joint: fjoint,
                placement: fplacement,
                points: start..points.len(),
            });
        }
        Ok(ContactModel {
            ground,
            law: self.law,
            cop_threshold: self.cop_threshold,
            points,
            feet,
            njoints: model.njoints(),
            nv: model.nv(),
            nframes: model.nframes(),
        })
    }
}

/// One contact point, resolved: the body (joint) that carries it and its position there.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPoint {
    /// The frame it was given in, and its position there \[m\].
    pub frame: String,
    pub frame_position: Vector3<f64>,
    /// The joint whose body carries it, and its position in that body's frame \[m\].
    pub joint: JointIndex,
    pub local: Vector3<f64>,
    /// The foot it belongs to.
    pub foot: usize,
}

/// A foot, resolved: its reference frame and its points (a contiguous range of the model's).
#[derive(Clone, Debug, PartialEq)]
pub struct Foot {
    pub name: String,
    pub frame_name: String,
    pub frame: FrameId,
    /// The joint carrying the foot frame and the frame's placement in that body.
    pub joint: JointIndex,
    pub placement: Se3,
    pub points: Range<usize>,
}

/// Ground, law and contact points of a model, immutable once built (settings can be replaced
/// with the validated setters). Build with [`ContactModel::builder`].
///
/// Per step: run `forward_kinematics_velocity` (placements, world motion subspaces and
/// velocities in `Data`), then [`ContactModel::evaluate`] into a preallocated
/// [`ContactOutput`], then [`ContactModel::advance_state`] once the step is accepted.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactModel {
    ground: Ground,
    law: ContactLaw,
    cop_threshold: f64,
    points: Vec<ContactPoint>,
    feet: Vec<Foot>,
    njoints: usize,
    nv: usize,
    nframes: usize,
}

impl ContactModel {
    pub fn builder() -> ContactModelBuilder {
        ContactModelBuilder::new()
    }

    pub fn ground(&self) -> &Ground {
        &self.ground
    }

    /// Replaces the ground (for example with an estimated belt speed).
    pub fn set_ground(&mut self, ground: Ground) {
        self.ground = ground;
    }

    pub fn law(&self) -> &ContactLaw {
        &self.law
    }

    /// Replaces the law (the points stay where they are).
    pub fn set_law(&mut self, law: impl Into<ContactLaw>) {
        self.law = law.into();
    }

    pub fn cop_threshold(&self) -> f64 {
        self.cop_threshold
    }

    pub fn points(&self) -> &[ContactPoint] {
        &self.points
    }

    pub fn npoints(&self) -> usize {
        self.points.len()
    }

    pub fn feet(&self) -> &[Foot] {
        &self.feet
    }

    pub fn foot(&self, id: FootId) -> Result<&Foot> {
        self.feet.get(id.0).ok_or(ContactError::FootOutOfRange(id.0))
    }

    pub fn foot_id(&self, name: &str) -> Result<FootId> {
        self.feet.iter().position(|f| f.name == name).map(FootId).ok_or_else(|| ContactError::UnknownFoot(name.into()))
    }

    /// `(njoints, nv)` of the model it was built for.
    pub fn model_size(&self) -> (usize, usize) {
        (self.njoints, self.nv)
    }

    pub(crate) fn check_model(&self, model: &Model) -> Result<()> {
        for (what, expected, got) in [
            ("model (joints)", self.njoints, model.njoints()),
            ("model (dofs)", self.nv, model.nv()),
            ("model (frames)", self.nframes, model.nframes()),
        ] {
            if expected != got {
                return Err(ContactError::ModelMismatch { what, expected, got });
            }
        }
        Ok(())
    }

    /// `data` was made for a model of this contact model's size.
    pub(crate) fn check_data(&self, data: &osc_core::Data) -> Result<()> {
        for (what, expected, got) in [
            ("data (placements)", self.njoints, data.o_m_i.len()),
            ("data (velocities)", self.njoints, data.o_v.len()),
            ("data (motion subspaces)", self.nv, data.o_s.len()),
            ("data (frames)", self.nframes, data.o_m_f.len()),
        ] {
            if expected != got {
                return Err(ContactError::ModelMismatch { what, expected, got });
            }
        }
        Ok(())
    }

    pub(crate) fn check_state(&self, state: &ContactState) -> Result<()> {
        if state.points.len() != self.points.len() {
            return Err(ContactError::PointCountMismatch {
                what: "contact state",
                expected: self.points.len(),
                got: state.points.len(),
            });
        }
        Ok(())
    }

    /// The kinematics the law sees at a body point `c` of a body with spatial velocity `v_o`
    /// (world axes about the world origin); returns the application point, its velocity and them.
    #[inline]
    pub(crate) fn point_kinematics(&self, c: &Vector3<f64>, v_o: &Motion) -> (Vector3<f64>, Vector3<f64>, PointKinematics) {
        let g = &self.ground;
        let n = g.normal();
        let h = g.height(c);
        let (beta, gamma) = self.law.application_offset();
        let x = c + n * (beta + gamma * h);
        let u = v_o.lin + v_o.ang.cross(&x);
        let k = PointKinematics {
            height: h,
            normal_velocity: n.dot(&u),
            tangential_position: g.project(&x),
            slip: g.tangential(&u) - g.belt_velocity(),
        };
        (x, u, k)
    }

    /// A state whose set points are the points' current positions on the plane (no shear
    /// stretch) and which is not sliding, from the placements in `data`.
    pub fn new_state(&self, model: &Model, data: &osc_core::Data) -> Result<ContactState> {
        let mut s = ContactState { points: vec![PointState::default(); self.points.len()] };
        self.reset_state(model, data, &mut s)?;
        Ok(s)
    }

    /// Resets `state` as [`ContactModel::new_state`] does, without allocating.
    pub fn reset_state(&self, model: &Model, data: &osc_core::Data, state: &mut ContactState) -> Result<()> {
        self.check_model(model)?;
        self.check_data(data)?;
        self.check_state(state)?;
        for (p, s) in self.points.iter().zip(state.points.iter_mut()) {
            let c = data.o_m_i[p.joint].transform_point(&p.local);
            let (_, _, k) = self.point_kinematics(&c, &Motion::zero());
            *s = PointState { set_point: k.tangential_position, sliding: 0.0 };
        }
        Ok(())
    }

    /// Contact forces of every point, the wrenches they put on the bodies and feet, the feet's
    /// ground reactions and the generalized forces `τ = Σ Jᵀ w`, from the placements, world
    /// motion subspaces and velocities in `data` (run `forward_kinematics_velocity` first).
    /// Allocates nothing.
    pub fn evaluate(&self, model: &Model, data: &osc_core::Data, state: &ContactState, out: &mut ContactOutput) -> Result<()> {
        self.check_model(model)?;
        self.check_data(data)?;
        self.check_state(state)?;
        out.check(self)?;
        for w in out.body_wrenches.iter_mut() {
            *w = Force::zero();
        }
        let n = *self.ground.normal();
        for (i, p) in self.points.iter().enumerate() {
            let c = data.o_m_i[p.joint].transform_point(&p.local);
            let (x, u, k) = self.point_kinematics(&c, &data.o_v[p.joint]);
            let f = self.law.force(&k, &state.points[i]);
            let fw = n * f.normal + f.tangential;
            out.points[i] = PointContact { position: x, velocity: u, kinematics: k, force: f, force_world: fw };
            out.body_wrenches[p.joint] += Force::new(fw, x.cross(&fw));
        }
        for (fi, foot) in self.feet.iter().enumerate() {
            let mut w = Force::zero();
            let mut centre = Vector3::zeros();
            for pc in &out.points[foot.points.clone()] {
                w += Force::new(pc.force_world, pc.position.cross(&pc.force_world));
                centre += pc.position;
            }
            centre /= foot.points.len() as f64;
            let o_m_f = data.o_m_i[foot.joint] * foot.placement;
            let fo = &mut out.feet[fi];
            fo.wrench = w;
            fo.frame_origin = o_m_f.trans;
            fo.wrench_at_frame = w.at_point(&o_m_f.trans);
            fo.grf = GroundReaction::from_wrench(&self.ground, &w, self.cop_threshold, &centre);
        }
        // τ = Σ_bodies Sᵀ w over the supporting dofs: accumulate the wrenches of each subtree
        // (children have larger indices) and project on the joint's world motion subspace.
        out.subtree.copy_from_slice(&out.body_wrenches);
        for j in (1..model.njoints()).rev() {
            let jm = model.joint(j);
            for d in jm.idx_v..jm.idx_v + jm.nv {
                out.tau[d] = data.o_s[d].dot(&out.subtree[j]);
            }
            let w = out.subtree[j];
            out.subtree[model.parent(j)] += w;
        }
        Ok(())
    }

    /// Advances the contact state over `dt` \[s\] after an [`evaluate`](Self::evaluate) at the
    /// step's start (see [`ContactLaw::advance`]): the one place the state changes.
    pub fn advance_state(&self, state: &mut ContactState, out: &ContactOutput, dt: f64) -> Result<()> {
        self.check_state(state)?;
        out.check(self)?;
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(ContactError::InvalidTimeStep(dt));
        }
        let belt = self.ground.belt_velocity();
        for (s, pc) in state.points.iter_mut().zip(&out.points) {
            self.law.advance(s, &pc.kinematics, &pc.force, belt, dt);
        }
        Ok(())
    }
}

/// The explicit state of a contact model: one [`PointState`] per contact point (in the model's
/// point order). Created by [`ContactModel::new_state`]; changed only by
/// [`ContactModel::advance_state`], [`ContactModel::reset_state`] or the caller.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactState {
    pub points: Vec<PointState>,
}
