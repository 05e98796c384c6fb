//! A foot treated as one rigid body (its MTP held at the angle it had when the points were
//! captured): its contact wrench at a given pose and twist, with the analytic derivatives the
//! foot-trajectory optimisation needs.
//!
//! Pose `X = (R, o)` of the foot frame, twist `V = [v; ω]` (world axes at the frame origin, as
//! `get_frame_velocity(.., LocalWorldAligned)`). Pose derivatives are taken with respect to the
//! world-aligned perturbation `ξ = [δp; δθ]`: `X(ξ) = (exp([δθ]×) R, o + δp)`, `V` held fixed.
//!
//! For a point `b` of the foot frame: `s = R b`, `c = o + s`, `h = n·(c − p_g)`, application
//! point `x = c + (β + γ h) n`, arm `r = x − o`, material velocity `u = v + ω × r`,
//! `ḣ = n·u`, slip `w = (1 − n nᵀ) u − v_belt`, tangential position `p_t = x − n n·(x − p_g)`,
//! force `f = F_n n + F_t`, wrench about the frame origin `[Σ f; Σ r × f]`. With
//! `Dc = [1, −\[s\]×]`, `Dh = nᵀ Dc`, `Dx = Dc + γ n Dh`, `Dr = Dx − [1, 0]`, `Du = [ω]× Dr`,
//! `D(r × f) = −[f]× Dr + [r]× Df`; and in V, `Du = [1, −[r]×]`. The law's partial
//! derivatives ([`crate::PointJacobian`]) close the chain.

use crate::contact_model::{ContactModel, ContactState, FootId};
use crate::error::{ContactError, Result};
use crate::law::PointState;
use crate::output::{GroundReaction, PointContact};
use nalgebra::{Matrix3x6, Matrix6};
use osc_core::spatial::{skew, Force, Matrix3, Motion, Se3, Vector3};
use osc_core::{get_frame_placement, Data, Model};

/// About which point [`RigidFoot::evaluate`] reports the wrench and its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WrenchPoint {
    /// The foot frame's origin `o` (moving with the pose): METHOD §2's `w_k`.
    FootOrigin,
    /// A point fixed in the world (a force plate's origin, the measured COP).
    World(Vector3<f64>),
}

/// A foot's contact points expressed in its reference frame, for evaluation at any pose.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidFoot {
    foot: FootId,
    name: String,
    /// Global index of the foot's first point (its points are contiguous).
    first: usize,
    /// The points (sphere centres for the sphere law) in the foot frame \[m\].
    local: Vec<Vector3<f64>>,
}

/// What [`RigidFoot::evaluate`] writes, allocated once by [`FootEvaluation::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct FootEvaluation {
    /// The wrench on the foot about the requested point (world axes).
    pub wrench: Force,
    /// The same wrench about the world origin.
    pub wrench_at_world_origin: Force,
    /// The force-plate summary.
    pub grf: GroundReaction,
    /// `∂wrench/∂ξ`, 6 × 6, rows `[force; moment]`, columns `[δp; δθ]`.
    pub d_pose: Matrix6<f64>,
    /// `∂wrench/∂V`, 6 × 6, columns `[v; ω]`.
    pub d_twist: Matrix6<f64>,
    /// Per point.
    pub points: Vec<PointContact>,
}

impl FootEvaluation {
    pub fn new(foot: &RigidFoot) -> Self {
        FootEvaluation {
            wrench: Force::zero(),
            wrench_at_world_origin: Force::zero(),
            grf: GroundReaction::default(),
            d_pose: Matrix6::zeros(),
            d_twist: Matrix6::zeros(),
            points: vec![PointContact::default(); foot.local.len()],
        }
    }
}

impl ContactModel {
    /// The foot's points in its reference frame, from the placements in `data` (so the toes sit
    /// at the MTP angle of that configuration).
    pub fn rigid_foot(&self, model: &Model, data: &Data, foot: FootId) -> Result<RigidFoot> {
        let f = self.foot(foot)?;
        let mut r =
            RigidFoot { foot, name: f.name.clone(), first: f.points.start, local: vec![Vector3::zeros(); f.points.len()] };
        r.update(self, model, data)?;
        Ok(r)
    }
}

impl RigidFoot {
    pub fn foot(&self) -> FootId {
        self.foot
    }

    /// The points in the foot frame \[m\].
    pub fn points(&self) -> &[Vector3<f64>] {
        &self.local
    }

    /// Recaptures the points from the placements in `data` (after the MTP angle changed).
    pub fn update(&mut self, contact: &ContactModel, model: &Model, data: &Data) -> Result<()> {
        contact.check_model(model)?;
        contact.check_data(data)?;
        let f = contact.foot(self.foot)?;
        if self.local.len() != f.points.len() {
            return Err(ContactError::PointCountMismatch { what: "rigid foot", expected: f.points.len(), got: self.local.len() });
        }
        let o_m_f = get_frame_placement(model, data, f.frame)?;
        let f_m_o = o_m_f.inverse();
        for (k, p) in contact.points()[f.points.clone()].iter().enumerate() {
            self.local[k] = f_m_o.transform_point(&data.o_m_i[p.joint].transform_point(&p.local));
        }
        Ok(())
    }

    /// Sets this foot's part of `state` for the foot at `pose`: set points at the points'
    /// positions on the plane, not sliding.
    pub fn reset_state(&self, contact: &ContactModel, pose: &Se3, state: &mut ContactState) -> Result<()> {
        self.check_state(contact, state)?;
        for (k, b) in self.local.iter().enumerate() {
            let c = pose.transform_point(b);
            let (_, _, kin) = contact.point_kinematics(&c, &Motion::zero());
            state.points[self.first + k] = PointState { set_point: kin.tangential_position, sliding: 0.0 };
        }
        Ok(())
    }

    /// Advances this foot's part of `state` over `dt` after an evaluation `eval`.
    pub fn advance_state(&self, contact: &ContactModel, state: &mut ContactState, eval: &FootEvaluation, dt: f64) -> Result<()> {
        self.check_state(contact, state)?;
        self.check_eval(eval)?;
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(ContactError::InvalidTimeStep(dt));
        }
        let belt = contact.ground().belt_velocity();
        for (k, pc) in eval.points.iter().enumerate() {
            contact.law().advance(&mut state.points[self.first + k], &pc.kinematics, &pc.force, belt, dt);
        }
        Ok(())
    }

    /// `state` is a state of the contact model this foot came from (its points fit in it).
    fn check_state(&self, contact: &ContactModel, state: &ContactState) -> Result<()> {
        contact.check_state(state)?;
        let f = contact.foot(self.foot)?;
        if f.points.start != self.first || f.points.len() != self.local.len() {
            return Err(ContactError::PointCountMismatch { what: "rigid foot", expected: f.points.len(), got: self.local.len() });
        }
        Ok(())
    }

    fn check_eval(&self, eval: &FootEvaluation) -> Result<()> {
        if eval.points.len() != self.local.len() {
            return Err(ContactError::PointCountMismatch {
                what: "foot evaluation",
                expected: self.local.len(),
                got: eval.points.len(),
            });
        }
        Ok(())
    }

    /// The contact wrench on the foot at `pose` with twist `twist` (see the module docs) about
    /// `about`, its force-plate summary, and `∂wrench/∂ξ`, `∂wrench/∂V`. Allocates nothing.
    pub fn evaluate(
        &self,
        contact: &ContactModel,
        pose: &Se3,
        twist: &Motion,
        state: &ContactState,
        about: WrenchPoint,
        out: &mut FootEvaluation,
    ) -> Result<()> {
        self.evaluate_wrench(contact, pose, twist, state, about, out)?;
        self.evaluate_derivatives(contact, pose, twist, state, about, out)
    }

    /// [`evaluate`](Self::evaluate) without the derivatives (`d_pose`, `d_twist` keep what they
    /// held): the wrench, its summary and the points, for evaluations whose derivatives may not
    /// be needed (a line search's trials). They cost most of a full evaluation.
    pub fn evaluate_wrench(&self, contact: &ContactModel, pose: &Se3, twist: &Motion, state: &ContactState, about: WrenchPoint, out: &mut FootEvaluation) -> Result<()> {
        self.check_inputs(contact, pose, twist, state, out)?;
        let law = contact.law();
        let ground = contact.ground();
        let n = *ground.normal();
        let (beta, gamma) = law.application_offset();
        let o = pose.trans;
        let (v, w_ang) = (twist.lin, twist.ang);
        // The twist about the world origin, for the point kinematics.
        let v_origin = Motion::new(v - w_ang.cross(&o), w_ang);
        let (mut f_sum, mut m_sum) = (Vector3::zeros(), Vector3::zeros());
        let mut centre = Vector3::zeros();
        for (k, b) in self.local.iter().enumerate() {
            let s = pose.rot * b;
            let c = o + s;
            let (x, u, kin) = contact.point_kinematics(&c, &v_origin);
            let pf = law.force(&kin, &state.points[self.first + k]);
            let f = n * pf.normal + pf.tangential;
            let r = x - o;
            f_sum += f;
            m_sum += r.cross(&f);
            centre += x;
            out.points[k] = PointContact { position: x, velocity: u, kinematics: kin, force: pf, force_world: f };
            debug_assert!((x - (c + n * (beta + gamma * kin.height))).norm() < 1e-12);
        }
        // About the requested point.
        if let WrenchPoint::World(p) = about {
            m_sum += (o - p).cross(&f_sum);
        }
        let wrench = Force::new(f_sum, m_sum);
        let at_origin = match about {
            WrenchPoint::FootOrigin => wrench.about_origin_from_point(&o),
            WrenchPoint::World(p) => wrench.about_origin_from_point(&p),
        };
        out.wrench = wrench;
        out.wrench_at_world_origin = at_origin;
        centre /= self.local.len().max(1) as f64;
        out.grf = GroundReaction::from_wrench(ground, &at_origin, contact.cop_threshold(), &centre);
        Ok(())
    }

    /// The derivatives `d_pose`, `d_twist` of [`evaluate`](Self::evaluate), into an `out` that
    /// [`evaluate_wrench`](Self::evaluate_wrench) filled with the same arguments (its points and
    /// force are read back).
    pub fn evaluate_derivatives(&self, contact: &ContactModel, pose: &Se3, twist: &Motion, state: &ContactState, about: WrenchPoint, out: &mut FootEvaluation) -> Result<()> {
        self.check_inputs(contact, pose, twist, state, out)?;
        let law = contact.law();
        let n = *contact.ground().normal();
        let nt = n.transpose();
        let (_, gamma) = law.application_offset();
        let o = pose.trans;
        let id = Matrix3::identity();
        let wx = skew(&twist.ang);
        // With δx = T δc (T = 1 + γ n nᵀ: the application point rides on the height), δc =
        // [1, −[s]×] [δp; δθ], δr = δx − [1, 0], the slip δw = P [ω]× δr and the tangential
        // position δp_t = P δx (P = 1 − n nᵀ), a point's force derivative is
        // `δf = a nᵀ δc + E [ω]× δr + (∂F_t/∂p_t) P δx` with a = n ∂F_n/∂h + ∂F_t/∂h and
        // E = (n ∂F_n/∂ḣ + ∂F_t/∂ḣ) nᵀ + (∂F_t/∂w) P, so δf = C δc − [E[ω]×, 0] with
        // C = a nᵀ + ((∂F_t/∂p_t) P + E[ω]×) T; and for the twist δf = E [1, −[r]×] [δv; δω].
        // The 3 × 3 blocks cost a third of the 3 × 6 chain they replace (same derivative).
        let p = id - n * nt;
        let t = id + n * nt * gamma;
        let (mut df_p, mut df_th, mut dm_p, mut dm_th) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
        let (mut dfv_v, mut dfv_w, mut dmv_v, mut dmv_w) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
        for (k, b) in self.local.iter().enumerate() {
            let s = pose.rot * b;
            let pc = &out.points[k];
            let (x, f) = (pc.position, pc.force_world);
            let (_, jac) = law.force_jacobian(&pc.kinematics, &state.points[self.first + k]);
            let r = x - o;
            let (sx, rx) = (skew(&s), skew(&r));
            let a = n * jac.dn_dh + jac.dt_dh;
            let e = (n * jac.dn_dhdot + jac.dt_dhdot) * nt + jac.dt_dslip * p;
            let ew = e * wx;
            let c = a * nt + (jac.dt_dpos * p + ew) * t;
            let cs = c * sx;
            // Pose: δf = [C − E[ω]×, −C[s]×]; δm = −[f]× δr + [r]× δf with
            // δr = [γ n nᵀ, −T[s]×].
            let dfp = c - ew;
            df_p += dfp;
            df_th -= cs;
            dm_p += rx * dfp - f.cross(&n) * nt * gamma;
            dm_th += skew(&f) * t * sx - rx * cs;
            // Twist: δf = [E, −E[r]×], δm = [r]× δf.
            let er = e * rx;
            dfv_v += e;
            dfv_w -= er;
            dmv_v += rx * e;
            dmv_w -= rx * er;
        }
        let block = |p: &Matrix3<f64>, th: &Matrix3<f64>| {
            let mut m = Matrix3x6::zeros();
            m.fixed_view_mut::<3, 3>(0, 0).copy_from(p);
            m.fixed_view_mut::<3, 3>(0, 3).copy_from(th);
            m
        };
        let (df, mut dm) = (block(&df_p, &df_th), block(&dm_p, &dm_th));
        let (dfv, mut dmv) = (block(&dfv_v, &dfv_w), block(&dmv_v, &dmv_w));
        let mut i0 = Matrix3x6::zeros();
        i0.fixed_view_mut::<3, 3>(0, 0).copy_from(&id);
        // About the requested point.
        if let WrenchPoint::World(p) = about {
            let op = skew(&(o - p));
            dm += op * df - skew(&out.wrench.lin) * i0;
            dmv += op * dfv;
        }
        out.d_pose.fixed_view_mut::<3, 6>(0, 0).copy_from(&df);
        out.d_pose.fixed_view_mut::<3, 6>(3, 0).copy_from(&dm);
        out.d_twist.fixed_view_mut::<3, 6>(0, 0).copy_from(&dfv);
        out.d_twist.fixed_view_mut::<3, 6>(3, 0).copy_from(&dmv);
        Ok(())
    }

    /// The state and the output fit this foot, and the pose and twist are finite.
    fn check_inputs(&self, contact: &ContactModel, pose: &Se3, twist: &Motion, state: &ContactState, out: &FootEvaluation) -> Result<()> {
        self.check_state(contact, state)?;
        self.check_eval(out)?;
        // x · 0 is 0 for every finite x and NaN for ±∞ and NaN: one sum, no branch per entry
        // (the check runs on every evaluation).
        let zero = |v: &[f64]| v.iter().fold(0.0, |a, x| a + x * 0.0);
        let probe = zero(pose.rot.as_slice()) + zero(pose.trans.as_slice()) + zero(twist.lin.as_slice()) + zero(twist.ang.as_slice());
        if probe != 0.0 {
            return Err(ContactError::NonFinitePose(self.name.clone()));
        }
        Ok(())
    }
}
