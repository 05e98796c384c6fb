//! Contact laws: the force one contact point receives from the ground, from its height above the
//! plane, the rate of that height, its slip velocity relative to the belt and (for the Anderson
//! law) its tangential position relative to a moving set point.
//!
//! Every law is a validated settings struct built by its builder, with the published defaults of
//! METHOD §6; [`ContactLaw`] wraps them. The force on the body at one point is
//! `f = F_n n + F_t`, with `F_t` tangential. Each law also gives the partial derivatives of
//! `(F_n, F_t)` with respect to its inputs ([`PointJacobian`]), from which the foot wrench
//! derivatives are assembled.

use crate::error::{ContactError, Result};
use osc_core::spatial::{Matrix3, Vector3};

/// What a law needs to know about one contact point. All vectors in world axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointKinematics {
    /// Height `h = n·(c − p_g)` of the body point `c` above the plane \[m\] (negative: below).
    /// For the sphere law `c` is the sphere's centre.
    pub height: f64,
    /// `ḣ = n·u`, the normal velocity of the body's material point at the application point [m/s].
    pub normal_velocity: f64,
    /// The application point projected onto the plane (world coordinates) \[m\]; the Anderson
    /// law's spring stretch is `tangential_position − set_point`.
    pub tangential_position: Vector3<f64>,
    /// Tangential slip velocity relative to the moving belt, `(1 − n nᵀ) u − v_belt` [m/s].
    pub slip: Vector3<f64>,
}

/// The force of the ground on the body at one point: `f = normal · n + tangential`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointForce {
    /// `F_n` \[N\], along the ground normal.
    pub normal: f64,
    /// `F_t` \[N\], in the plane.
    pub tangential: Vector3<f64>,
    /// Anderson law: the friction cap `μ F_n` binds (its set point moves in `advance`).
    pub saturated: bool,
}

/// Partial derivatives of a [`PointForce`] with respect to the [`PointKinematics`] (the state
/// held fixed).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointJacobian {
    /// `∂F_n/∂h` [N/m].
    pub dn_dh: f64,
    /// `∂F_n/∂ḣ` [N·s/m].
    pub dn_dhdot: f64,
    /// `∂F_t/∂h` [N/m].
    pub dt_dh: Vector3<f64>,
    /// `∂F_t/∂ḣ` [N·s/m].
    pub dt_dhdot: Vector3<f64>,
    /// `∂F_t/∂(tangential position)` [N/m].
    pub dt_dpos: Matrix3<f64>,
    /// `∂F_t/∂(slip)` [N·s/m].
    pub dt_dslip: Matrix3<f64>,
}

/// The explicit state of one contact point: the Anderson law's spring set point and its sliding
/// fraction. The other laws carry it along (the set point moves with the belt) and ignore it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointState {
    /// Set point `p0` of the shear spring, a point of the ground plane (world coordinates) \[m\].
    pub set_point: Vector3<f64>,
    /// Sliding fraction `s ∈ [0, 1]` (0: sticking, μ = μ_s; 1: sliding, μ = μ_k).
    pub sliding: f64,
}

/// The contact laws of METHOD §6.
#[derive(Clone, Debug, PartialEq)]
pub enum ContactLaw {
    Gerritsen(GerritsenLaw),
    Anderson(AndersonLaw),
    HuntCrossley(HuntCrossleyLaw),
}

impl Default for ContactLaw {
    fn default() -> Self {
        ContactLaw::Gerritsen(GerritsenLaw::default())
    }
}

impl From<GerritsenLaw> for ContactLaw {
    fn from(l: GerritsenLaw) -> Self {
        ContactLaw::Gerritsen(l)
    }
}

impl From<AndersonLaw> for ContactLaw {
    fn from(l: AndersonLaw) -> Self {
        ContactLaw::Anderson(l)
    }
}

impl From<HuntCrossleyLaw> for ContactLaw {
    fn from(l: HuntCrossleyLaw) -> Self {
        ContactLaw::HuntCrossley(l)
    }
}

impl ContactLaw {
    pub fn name(&self) -> &'static str {
        match self {
            ContactLaw::Gerritsen(_) => GERRITSEN,
            ContactLaw::Anderson(_) => ANDERSON,
            ContactLaw::HuntCrossley(_) => HUNT_CROSSLEY,
        }
    }

    /// The law's shear force comes from a spring to a set point that moves only where friction
    /// limits the force (Anderson), so a loaded point's displacement relative to the belt splits
    /// into the spring's stretch and the set point's own sliding. The other laws make their
    /// friction from the slip velocity: every displacement is sliding.
    pub fn has_shear_set_point(&self) -> bool {
        matches!(self, ContactLaw::Anderson(_))
    }

    /// The force at one point.
    #[inline]
    pub fn force(&self, k: &PointKinematics, state: &PointState) -> PointForce {
        match self {
            ContactLaw::Gerritsen(l) => l.eval::<false>(k).0,
            ContactLaw::Anderson(l) => l.eval::<false>(k, state).0,
            ContactLaw::HuntCrossley(l) => l.eval::<false>(k).0,
        }
    }

    /// The force at one point and its partial derivatives.
    #[inline]
    pub fn force_jacobian(&self, k: &PointKinematics, state: &PointState) -> (PointForce, PointJacobian) {
        match self {
            ContactLaw::Gerritsen(l) => l.eval::<true>(k),
            ContactLaw::Anderson(l) => l.eval::<true>(k, state),
            ContactLaw::HuntCrossley(l) => l.eval::<true>(k),
        }
    }

    /// Advances one point's state over `dt` after an evaluation `(k, f)` at the step's start:
    /// for the Anderson law the set point moves as its [`SpringZeroUpdate`] says (by default,
    /// when the cap bound, to `p0 = p_t + F_t/k_t`: the spring alone then gives the capped
    /// force) and the sliding fraction relaxes (time constant
    /// τ) towards 1 if the cap bound, towards 0 if `|slip| < v_settle`, else stays. For every law
    /// the set point then moves with the belt, `p0 += v_belt dt`. `dt ≥ 0` (checked by the
    /// callers [`crate::ContactModel::advance_state`] and [`crate::RigidFoot::advance_state`]).
    pub fn advance(&self, state: &mut PointState, k: &PointKinematics, f: &PointForce, belt_velocity: &Vector3<f64>, dt: f64) {
        if let ContactLaw::Anderson(l) = self {
            match l.zero_update {
                SpringZeroUpdate::Total => {
                    if f.saturated {
                        state.set_point = k.tangential_position + f.tangential / l.k_t;
                    }
                }
                SpringZeroUpdate::Elastic => {
                    // The cap of the evaluation (its sliding fraction, before the update below).
                    let cap = (l.mu_s - state.sliding.clamp(0.0, 1.0) * (l.mu_s - l.mu_k)) * f.normal;
                    let elastic = -(k.tangential_position - state.set_point) * l.k_t;
                    let e = elastic.norm();
                    if e > cap {
                        state.set_point = k.tangential_position + elastic * (cap / (e * l.k_t));
                    }
                }
            }
            let target = if f.saturated {
                Some(1.0)
            } else if k.slip.norm() < l.v_settle {
                Some(0.0)
            } else {
                None
            };
            if let Some(target) = target {
                // Exact for the frozen target over the step; clamped so that a caller's
                // out-of-range value (or a negative dt) cannot leave [0, 1].
                state.sliding = (target + (state.sliding - target) * (-dt / l.tau).exp()).clamp(0.0, 1.0);
            }
        }
        state.set_point += belt_velocity * dt;
    }

    /// Where the force acts, relative to the body point `c`: `x = c + (β + γ h) n`; `(β, γ)`.
    /// `(0, 0)` for the point laws; for the spheres `(−R/2, −1/2)`, the point midway between the
    /// sphere's surface and the plane (Simbody's SmoothSphereHalfSpaceForce).
    #[inline]
    pub fn application_offset(&self) -> (f64, f64) {
        match self {
            ContactLaw::HuntCrossley(l) => (-0.5 * l.radius, -0.5),
            _ => (0.0, 0.0),
        }
    }

    /// The sphere radius of the sphere law, 0 for the point laws. Default layouts lift the
    /// sphere centres by it, so that the spheres touch the sole plane.
    pub fn sphere_radius(&self) -> f64 {
        match self {
            ContactLaw::HuntCrossley(l) => l.radius,
            _ => 0.0,
        }
    }
}

const GERRITSEN: &str = "Gerritsen contact law";
const ANDERSON: &str = "Anderson contact law";
const HUNT_CROSSLEY: &str = "Hunt-Crossley contact law";

fn check(law: &'static str, name: &'static str, value: f64, ok: bool, requirement: &'static str) -> Result<()> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ContactError::InvalidParameter { law, name, requirement, value })
    }
}

/// `g(s) = tanh(a s)/s` and `g'(s)/s`, smooth through `s = 0` (series below `a s = 0.01`).
#[inline]
fn tanh_over_s(a: f64, s: f64) -> (f64, f64) {
    let x = a * s;
    if x < 1e-2 {
        let x2 = x * x;
        let g = a * (1.0 - x2 / 3.0 + 2.0 * x2 * x2 / 15.0 - 17.0 * x2 * x2 * x2 / 315.0);
        let dg_s = a * a * a * (-2.0 / 3.0 + 8.0 * x2 / 15.0 - 102.0 * x2 * x2 / 315.0);
        (g, dg_s)
    } else {
        let t = x.tanh();
        let g = t / s;
        let dg = (a * (1.0 - t * t) * s - t) / (s * s);
        (g, dg / s)
    }
}

// ---------------------------------------------------------------------------------------------
// Gerritsen / van den Bogert

/// The cubic normal law with multiplicative damping and smooth (logistic) friction of the
/// gait2d lineage (Gerritsen et al. 1995; Ackermann & van den Bogert 2010; csu-hmc/gait2d):
///
/// `d = max(0, −h)`, `F_n = (k d³ − h)(1 − b ḣ)`,
/// `F_t = −μ F_n (2/(1 + exp(−|w|/v0)) − 1) w/|w| = −μ F_n tanh(|w|/(2 v0)) w/|w|`
///
/// with `w` the slip relative to the belt. The `−h` term is gait2d's bidirectional 1 N/m spring
/// that keeps the law smooth and its gradient non-zero off the ground. The 2-D law's friction
/// along x becomes isotropic in the plane (along the slip direction). As published, `F_n` is not
/// clamped: above the plane it is a tiny pull (−h newtons), and when lifting off faster than
/// `1/b` the damping makes it negative.
#[derive(Clone, Debug, PartialEq)]
pub struct GerritsenLaw {
    k: f64,
    b: f64,
    mu: f64,
    v0: f64,
}

impl Default for GerritsenLaw {
    /// `k = 5·10⁷ N/m³`, `b = 0.85 s/m`, `μ = 1`, `v0 = 0.01 m/s`.
    fn default() -> Self {
        GerritsenLaw { k: 5e7, b: 0.85, mu: 1.0, v0: 0.01 }
    }
}

/// Builder of a [`GerritsenLaw`], starting from the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct GerritsenLawBuilder(GerritsenLaw);

impl GerritsenLawBuilder {
    /// Stiffness `k` [N/m³], > 0.
    pub fn stiffness(mut self, k: f64) -> Self {
        self.0.k = k;
        self
    }
    /// Damping `b` [s/m], ≥ 0.
    pub fn damping(mut self, b: f64) -> Self {
        self.0.b = b;
        self
    }
    /// Friction coefficient `μ`, ≥ 0.
    pub fn friction(mut self, mu: f64) -> Self {
        self.0.mu = mu;
        self
    }
    /// Friction transition velocity `v0` [m/s], > 0.
    pub fn transition_velocity(mut self, v0: f64) -> Self {
        self.0.v0 = v0;
        self
    }
    pub fn build(self) -> Result<GerritsenLaw> {
        let l = self.0;
        check(GERRITSEN, "stiffness k", l.k, l.k > 0.0, "> 0")?;
        check(GERRITSEN, "damping b", l.b, l.b >= 0.0, "≥ 0")?;
        check(GERRITSEN, "friction μ", l.mu, l.mu >= 0.0, "≥ 0")?;
        check(GERRITSEN, "transition velocity v0", l.v0, l.v0 > 0.0, "> 0")?;
        Ok(l)
    }
}

impl GerritsenLaw {
    pub fn builder() -> GerritsenLawBuilder {
        GerritsenLawBuilder(GerritsenLaw::default())
    }
    pub fn stiffness(&self) -> f64 {
        self.k
    }
    pub fn damping(&self) -> f64 {
        self.b
    }
    pub fn friction(&self) -> f64 {
        self.mu
    }
    pub fn transition_velocity(&self) -> f64 {
        self.v0
    }

    /// The normal force of a point at rest at height `h`: `k d³ − h`.
    pub fn static_normal_force(&self, h: f64) -> f64 {
        let d = (-h).max(0.0);
        self.k * d * d * d - h
    }

    #[inline]
    fn eval<const J: bool>(&self, k: &PointKinematics) -> (PointForce, PointJacobian) {
        let h = k.height;
        let d = (-h).max(0.0);
        let e = self.k * d * d * d - h;
        let de_dh = -3.0 * self.k * d * d - 1.0;
        let damp = 1.0 - self.b * k.normal_velocity;
        let fn_ = e * damp;
        let s = k.slip.norm();
        let (g, dg_s) = tanh_over_s(0.5 / self.v0, s);
        let c = -self.mu * fn_ * g;
        let ft = k.slip * c;
        let f = PointForce { normal: fn_, tangential: ft, saturated: false };
        if !J {
            return (f, PointJacobian::default());
        }
        let dn_dh = de_dh * damp;
        let dn_dhdot = -self.b * e;
        let w = &k.slip;
        let j = PointJacobian {
            dn_dh,
            dn_dhdot,
            dt_dh: w * (-self.mu * g * dn_dh),
            dt_dhdot: w * (-self.mu * g * dn_dhdot),
            dt_dpos: Matrix3::zeros(),
            dt_dslip: (Matrix3::identity() * g + w * w.transpose() * dg_s) * (-self.mu * fn_),
        };
        (f, j)
    }
}

// ---------------------------------------------------------------------------------------------
// Anderson (Simbody ExponentialSpringForce)

/// F. C. Anderson's exponential spring (Simbody's `ExponentialSpringForce`, after Anderson &
/// Pandy 1999), with its defaults:
///
/// normal: `F_n = clamp(d1 exp(−d2 (h − d0)) (1 − c_n ḣ), 0, F_max)`;
/// shear: a damped linear spring to the set point `p0`, `F_t = −k_t (p_t − p0) − c_t w`, capped
/// at `μ F_n` (scaled back along itself when longer), `μ = μ_s − s (μ_s − μ_k)` with the
/// sliding fraction `s` of the [`PointState`].
///
/// The set point and the sliding fraction are explicit state, changed only by
/// [`ContactLaw::advance`]: the set point as the [`SpringZeroUpdate`] says (default METHOD §6's
/// `p0 = p_t + F_t/k_t` when the cap binds); `s` relaxes as Simbody's sliding state; `p0` moves
/// with the belt.
#[derive(Clone, Debug, PartialEq)]
pub struct AndersonLaw {
    d0: f64,
    d1: f64,
    d2: f64,
    c_n: f64,
    max_normal: f64,
    k_t: f64,
    c_t: f64,
    mu_s: f64,
    mu_k: f64,
    tau: f64,
    v_settle: f64,
    zero_update: SpringZeroUpdate,
}

/// How the Anderson law's shear-spring set point moves where friction limits the force.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpringZeroUpdate {
    /// METHOD §6: when the whole shear force (spring and damper) reaches the cap `μ F_n`, the
    /// set point moves to `p0 = p_t + F_t/k_t` with the capped force, so that the spring alone
    /// gives it. Where the cap starts to bind, the set point jumps by `c_t w/k_t` (the damper's
    /// share, `w` the slip velocity): the contact state is discontinuous in the motion.
    #[default]
    Total,
    /// Simbody's `ExponentialSpringForce`: only when the spring's (elastic) part alone exceeds
    /// the cap does the set point move, to where the elastic part equals the cap along its own
    /// direction, `p0 = p_t + μ F_n f_e/(k_t |f_e|)`; the damper is not counted. Continuous in the
    /// motion (at the boundary the new set point is the old one), which a trajectory optimisation
    /// over many samples needs ([`crate`]'s users: `osc_opt::Refinement`).
    Elastic,
}

impl Default for AndersonLaw {
    /// `d0 = 0.0065905 m`, `d1 = 0.5336 N`, `d2 = 1150 m⁻¹`, `c_n = 0.5 s/m`,
    /// `F_max = 10⁵ N`, `k_t = 20000 N/m`, `c_t = 2√(k_t · 1 kg) ≈ 282.8 N·s/m` (critical
    /// damping of 1 kg), `μ_s = 0.7`, `μ_k = 0.5`, `τ = 0.01 s`, `v_settle = 0.01 m/s`.
    fn default() -> Self {
        AndersonLaw {
            d0: 0.0065905,
            d1: 0.5336,
            d2: 1150.0,
            c_n: 0.5,
            max_normal: 1e5,
            k_t: 20000.0,
            c_t: 2.0 * 20000f64.sqrt(),
            mu_s: 0.7,
            mu_k: 0.5,
            tau: 0.01,
            v_settle: 0.01,
            zero_update: SpringZeroUpdate::Total,
        }
    }
}

/// Builder of an [`AndersonLaw`], starting from the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct AndersonLawBuilder(AndersonLaw);

impl AndersonLawBuilder {
    /// Shape `d0` \[m\] (any finite), `d1` \[N\] > 0, `d2` [1/m] > 0.
    pub fn shape(mut self, d0: f64, d1: f64, d2: f64) -> Self {
        (self.0.d0, self.0.d1, self.0.d2) = (d0, d1, d2);
        self
    }
    /// Normal viscosity `c_n` [s/m], ≥ 0.
    pub fn normal_viscosity(mut self, c_n: f64) -> Self {
        self.0.c_n = c_n;
        self
    }
    /// Upper clamp of `F_n` \[N\], > 0.
    pub fn max_normal_force(mut self, f: f64) -> Self {
        self.0.max_normal = f;
        self
    }
    /// Shear stiffness `k_t` [N/m] > 0; the viscosity becomes `2√(k_t · 1 kg)` (critical for
    /// 1 kg, as Simbody) unless set after this call.
    pub fn shear_stiffness(mut self, k_t: f64) -> Self {
        self.0.k_t = k_t;
        self.0.c_t = 2.0 * k_t.abs().sqrt();
        self
    }
    /// Shear viscosity `c_t` [N·s/m], ≥ 0.
    pub fn shear_viscosity(mut self, c_t: f64) -> Self {
        self.0.c_t = c_t;
        self
    }
    /// Static and kinetic friction coefficients, `0 ≤ μ_k ≤ μ_s`.
    pub fn friction(mut self, mu_s: f64, mu_k: f64) -> Self {
        (self.0.mu_s, self.0.mu_k) = (mu_s, mu_k);
        self
    }
    /// Time constant of the sliding fraction \[s\], > 0.
    pub fn sliding_time_constant(mut self, tau: f64) -> Self {
        self.0.tau = tau;
        self
    }
    /// Slip speed below which the sliding fraction decays to 0 [m/s], > 0.
    pub fn settle_velocity(mut self, v: f64) -> Self {
        self.0.v_settle = v;
        self
    }
    /// How the set point moves where friction limits the force (default [`SpringZeroUpdate::Total`]).
    pub fn spring_zero_update(mut self, u: SpringZeroUpdate) -> Self {
        self.0.zero_update = u;
        self
    }
    pub fn build(self) -> Result<AndersonLaw> {
        let l = self.0;
        check(ANDERSON, "d0", l.d0, true, "finite")?;
        check(ANDERSON, "d1", l.d1, l.d1 > 0.0, "> 0")?;
        check(ANDERSON, "d2", l.d2, l.d2 > 0.0, "> 0")?;
        check(ANDERSON, "normal viscosity c_n", l.c_n, l.c_n >= 0.0, "≥ 0")?;
        check(ANDERSON, "max normal force", l.max_normal, l.max_normal > 0.0, "> 0")?;
        check(ANDERSON, "shear stiffness k_t", l.k_t, l.k_t > 0.0, "> 0")?;
        check(ANDERSON, "shear viscosity c_t", l.c_t, l.c_t >= 0.0, "≥ 0")?;
        check(ANDERSON, "static friction μ_s", l.mu_s, l.mu_s >= 0.0, "≥ 0")?;
        check(ANDERSON, "kinetic friction μ_k", l.mu_k, l.mu_k >= 0.0 && l.mu_k <= l.mu_s, "in [0, μ_s]")?;
        check(ANDERSON, "sliding time constant τ", l.tau, l.tau > 0.0, "> 0")?;
        check(ANDERSON, "settle velocity", l.v_settle, l.v_settle > 0.0, "> 0")?;
        Ok(l)
    }
}

impl AndersonLaw {
    pub fn builder() -> AndersonLawBuilder {
        AndersonLawBuilder(AndersonLaw::default())
    }
    /// `(d0, d1, d2)`.
    pub fn shape(&self) -> (f64, f64, f64) {
        (self.d0, self.d1, self.d2)
    }
    pub fn normal_viscosity(&self) -> f64 {
        self.c_n
    }
    pub fn max_normal_force(&self) -> f64 {
        self.max_normal
    }
    pub fn shear_stiffness(&self) -> f64 {
        self.k_t
    }
    pub fn shear_viscosity(&self) -> f64 {
        self.c_t
    }
    /// `(μ_s, μ_k)`.
    pub fn friction(&self) -> (f64, f64) {
        (self.mu_s, self.mu_k)
    }
    pub fn sliding_time_constant(&self) -> f64 {
        self.tau
    }
    pub fn settle_velocity(&self) -> f64 {
        self.v_settle
    }
    pub fn spring_zero_update(&self) -> SpringZeroUpdate {
        self.zero_update
    }
    /// This law with another set-point rule (every rule is valid with any parameters).
    pub fn with_spring_zero_update(mut self, u: SpringZeroUpdate) -> Self {
        self.zero_update = u;
        self
    }

    /// The normal force of a point at rest at height `h`: `d1 exp(−d2 (h − d0))` (clamped).
    pub fn static_normal_force(&self, h: f64) -> f64 {
        (self.d1 * (-self.d2 * (h - self.d0)).exp()).clamp(0.0, self.max_normal)
    }

    /// The height at which a point at rest carries `load` newtons: `h = d0 − ln(load/d1)/d2`.
    pub fn static_height(&self, load: f64) -> f64 {
        self.d0 - (load / self.d1).ln() / self.d2
    }

    #[inline]
    fn eval<const J: bool>(&self, k: &PointKinematics, state: &PointState) -> (PointForce, PointJacobian) {
        let e = self.d1 * (-self.d2 * (k.height - self.d0)).exp();
        let raw = e * (1.0 - self.c_n * k.normal_velocity);
        let inside = raw > 0.0 && raw < self.max_normal;
        let fn_ = raw.clamp(0.0, self.max_normal);
        let (dn_dh, dn_dhdot) = if inside { (-self.d2 * raw, -self.c_n * e) } else { (0.0, 0.0) };
        let mu = self.mu_s - state.sliding.clamp(0.0, 1.0) * (self.mu_s - self.mu_k);
        let cap = mu * fn_;
        let r = k.tangential_position - state.set_point;
        let trial = -r * self.k_t - k.slip * self.c_t;
        let len = trial.norm();
        if len <= cap {
            let f = PointForce { normal: fn_, tangential: trial, saturated: false };
            if !J {
                return (f, PointJacobian::default());
            }
            let j = PointJacobian {
                dn_dh,
                dn_dhdot,
                dt_dh: Vector3::zeros(),
                dt_dhdot: Vector3::zeros(),
                dt_dpos: Matrix3::identity() * -self.k_t,
                dt_dslip: Matrix3::identity() * -self.c_t,
            };
            return (f, j);
        }
        // len > cap ≥ 0: scale back to the cap.
        let dir = trial / len;
        let f = PointForce { normal: fn_, tangential: dir * cap, saturated: true };
        if !J {
            return (f, PointJacobian::default());
        }
        let proj = (Matrix3::identity() - dir * dir.transpose()) * (cap / len);
        let j = PointJacobian {
            dn_dh,
            dn_dhdot,
            dt_dh: dir * (mu * dn_dh),
            dt_dhdot: dir * (mu * dn_dhdot),
            dt_dpos: proj * -self.k_t,
            dt_dslip: proj * -self.c_t,
        };
        (f, j)
    }
}

// ---------------------------------------------------------------------------------------------
// Smooth Hunt–Crossley spheres

/// Smooth Hunt–Crossley spheres on a plane (Simbody/OpenSim `SmoothSphereHalfSpaceForce`,
/// Falisse et al. 2019, after Sherman et al. 2011), for a sphere of radius `R` centred at the
/// contact point, with indentation `δ = R − h`, `δ̇ = −ḣ`:
///
/// `k = ½ E^(2/3)`, `F_H = (4/3) k √(R k) (δ² + c_f)^(3/4) (½ + ½ tanh(b_d δ))`,
/// `F_n = F_H (1 + (3/2) c δ̇) (½ + ½ tanh(b_v (δ̇ + 2/(3c))))`,
/// `v_s = √(|w|² + c_f)`, `v_r = v_s/v_t`,
/// `F_t = −F_n (min(v_r, 1)(μ_d + 2(μ_s − μ_d)/(1 + v_r²)) + μ_v v_s) w/v_s`,
///
/// applied midway between the sphere surface and the plane, `x = c − ½(R + h) n`. The `min`
/// makes the friction only C⁰ at `v_s = v_t`, as published.
#[derive(Clone, Debug, PartialEq)]
pub struct HuntCrossleyLaw {
    radius: f64,
    stiffness: f64,
    dissipation: f64,
    mu_s: f64,
    mu_d: f64,
    mu_v: f64,
    v_t: f64,
    cf: f64,
    bd: f64,
    bv: f64,
}

impl Default for HuntCrossleyLaw {
    /// `R = 0.032 m`, `E = 10⁶ N/m²`, `c = 2 s/m`, `μ_s = μ_d = 0.8`, `μ_v = 0.5 s/m`,
    /// `v_t = 0.2 m/s`; smoothing `c_f = 10⁻⁵`, `b_d = 300 m⁻¹`, `b_v = 50 s/m` (Simbody's).
    fn default() -> Self {
        HuntCrossleyLaw {
            radius: 0.032,
            stiffness: 1e6,
            dissipation: 2.0,
            mu_s: 0.8,
            mu_d: 0.8,
            mu_v: 0.5,
            v_t: 0.2,
            cf: 1e-5,
            bd: 300.0,
            bv: 50.0,
        }
    }
}

/// Builder of a [`HuntCrossleyLaw`], starting from the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct HuntCrossleyLawBuilder(HuntCrossleyLaw);

impl HuntCrossleyLawBuilder {
    /// Sphere radius `R` \[m\], > 0.
    pub fn radius(mut self, r: f64) -> Self {
        self.0.radius = r;
        self
    }
    /// Stiffness `E` [N/m²], > 0.
    pub fn stiffness(mut self, e: f64) -> Self {
        self.0.stiffness = e;
        self
    }
    /// Dissipation `c` [s/m], > 0.
    pub fn dissipation(mut self, c: f64) -> Self {
        self.0.dissipation = c;
        self
    }
    /// Static, dynamic (≥ 0) and viscous (≥ 0, s/m) friction coefficients.
    pub fn friction(mut self, mu_s: f64, mu_d: f64, mu_v: f64) -> Self {
        (self.0.mu_s, self.0.mu_d, self.0.mu_v) = (mu_s, mu_d, mu_v);
        self
    }
    /// Transition velocity `v_t` [m/s], > 0.
    pub fn transition_velocity(mut self, v: f64) -> Self {
        self.0.v_t = v;
        self
    }
    /// Smoothing constants `c_f` > 0, `b_d` > 0 [1/m], `b_v` > 0 [s/m].
    pub fn smoothing(mut self, cf: f64, bd: f64, bv: f64) -> Self {
        (self.0.cf, self.0.bd, self.0.bv) = (cf, bd, bv);
        self
    }
    pub fn build(self) -> Result<HuntCrossleyLaw> {
        let l = self.0;
        check(HUNT_CROSSLEY, "radius R", l.radius, l.radius > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "stiffness E", l.stiffness, l.stiffness > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "dissipation c", l.dissipation, l.dissipation > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "static friction μ_s", l.mu_s, l.mu_s >= 0.0, "≥ 0")?;
        check(HUNT_CROSSLEY, "dynamic friction μ_d", l.mu_d, l.mu_d >= 0.0, "≥ 0")?;
        check(HUNT_CROSSLEY, "viscous friction μ_v", l.mu_v, l.mu_v >= 0.0, "≥ 0")?;
        check(HUNT_CROSSLEY, "transition velocity v_t", l.v_t, l.v_t > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "smoothing c_f", l.cf, l.cf > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "smoothing b_d", l.bd, l.bd > 0.0, "> 0")?;
        check(HUNT_CROSSLEY, "smoothing b_v", l.bv, l.bv > 0.0, "> 0")?;
        Ok(l)
    }
}

impl HuntCrossleyLaw {
    pub fn builder() -> HuntCrossleyLawBuilder {
        HuntCrossleyLawBuilder(HuntCrossleyLaw::default())
    }
    pub fn radius(&self) -> f64 {
        self.radius
    }
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }
    pub fn dissipation(&self) -> f64 {
        self.dissipation
    }
    /// `(μ_s, μ_d, μ_v)`.
    pub fn friction(&self) -> (f64, f64, f64) {
        (self.mu_s, self.mu_d, self.mu_v)
    }
    pub fn transition_velocity(&self) -> f64 {
        self.v_t
    }
    /// `(c_f, b_d, b_v)`.
    pub fn smoothing(&self) -> (f64, f64, f64) {
        (self.cf, self.bd, self.bv)
    }

    /// The smoothed Hertz force `F_H(δ)` and `dF_H/dδ`.
    #[inline]
    fn hertz(&self, delta: f64) -> (f64, f64) {
        let kk = 0.5 * self.stiffness.powf(2.0 / 3.0);
        let a = (4.0 / 3.0) * kk * (self.radius * kk).sqrt();
        let q = (delta * delta + self.cf).sqrt();
        let sq = q.sqrt();
        let pos = a * q * sq;
        let dpos = 1.5 * a * delta / sq;
        let t = (self.bd * delta).tanh();
        let s = 0.5 + 0.5 * t;
        (pos * s, dpos * s + pos * 0.5 * self.bd * (1.0 - t * t))
    }

    /// The normal force of a sphere at rest whose centre is at height `h`: `F_H(R − h)`.
    pub fn static_normal_force(&self, h: f64) -> f64 {
        let tb = (self.bv * 2.0 / (3.0 * self.dissipation)).tanh();
        self.hertz(self.radius - h).0 * (0.5 + 0.5 * tb)
    }

    #[inline]
    fn eval<const J: bool>(&self, k: &PointKinematics) -> (PointForce, PointJacobian) {
        let delta = self.radius - k.height;
        let ddot = -k.normal_velocity;
        let c = self.dissipation;
        let (fh, dfh) = self.hertz(delta);
        let damp = 1.0 + 1.5 * c * ddot;
        let tv = (self.bv * (ddot + 2.0 / (3.0 * c))).tanh();
        let s2 = 0.5 + 0.5 * tv;
        let fn_ = fh * damp * s2;
        let w = &k.slip;
        let vs = (w.norm_squared() + self.cf).sqrt();
        let vr = vs / self.v_t;
        let dmu = self.mu_s - self.mu_d;
        let den = 1.0 + vr * vr;
        let (m, dm) = if vr < 1.0 {
            let m = vr * (self.mu_d + 2.0 * dmu / den) + self.mu_v * vs;
            let dm = (self.mu_d + 2.0 * dmu / den - 4.0 * dmu * vr * vr / (den * den)) / self.v_t + self.mu_v;
            (m, dm)
        } else {
            let m = self.mu_d + 2.0 * dmu / den + self.mu_v * vs;
            (m, -4.0 * dmu * vr / (den * den) / self.v_t + self.mu_v)
        };
        let g = m / vs;
        let ft = w * (-fn_ * g);
        let f = PointForce { normal: fn_, tangential: ft, saturated: false };
        if !J {
            return (f, PointJacobian::default());
        }
        // Derivatives in (δ, δ̇), then to (h, ḣ) with the signs of δ = R − h, δ̇ = −ḣ.
        let dn_ddelta = dfh * damp * s2;
        let dn_dddot = fh * (1.5 * c * s2 + damp * 0.5 * self.bv * (1.0 - tv * tv));
        let (dn_dh, dn_dhdot) = (-dn_ddelta, -dn_dddot);
        let dg = (dm * vs - m) / (vs * vs);
        let j = PointJacobian {
            dn_dh,
            dn_dhdot,
            dt_dh: w * (-g * dn_dh),
            dt_dhdot: w * (-g * dn_dhdot),
            dt_dpos: Matrix3::zeros(),
            dt_dslip: (Matrix3::identity() * g + w * w.transpose() * (dg / vs)) * -fn_,
        };
        (f, j)
    }
}
