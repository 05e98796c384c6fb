//! Natural interpolating and smoothing splines of odd degree 2m−1 (m = 1..4), after Woltring's
//! GCVSPL (Woltring 1986, "A FORTRAN package for generalized, cross-validatory spline smoothing
//! and differentiation", Adv. Eng. Software 8:104–113), in our own banded formulation.
//!
//! # Problem
//!
//! Given knots x₁ < … < xₙ, data yᵢ and weights wᵢ > 0, the smoothing spline minimises
//!
//! ```text
//! Σᵢ wᵢ (yᵢ − s(xᵢ))²  +  p ∫ (s⁽ᵐ⁾(x))² dx          (Woltring's criterion and units of p)
//! ```
//!
//! over all functions with square-integrable m-th derivative. The minimiser is a *natural spline*
//! of degree 2m−1 with knots at the data: a polynomial of degree 2m−1 on each interval, C^{2m−2}
//! at the knots, s⁽ʲ⁾ = 0 for j = m..2m−2 at x₁ and xₙ, and a polynomial of degree m−1 outside
//! [x₁, xₙ]. p = 0 gives the natural interpolating spline (degree 3: the natural cubic spline;
//! degree 5: the natural quintic spline, what OpenSim's GCVSpline computes with error variance 0).
//!
//! # Smoothing step (Reinsch's method generalised to any m), O(n·m²)
//!
//! Let D be the (n−m)×n matrix of m-th divided differences,
//! `(Ds)_j = [x_j, …, x_{j+m}] s = Σ_l s_{j+l} / Π_{r≠l} (x_{j+l} − x_{j+r})`, and G the Gram
//! matrix `G_jk = ∫ M_j M_k` of the order-m B-splines M_j on knots x_j..x_{j+m}, normalised to
//! ∫M_j = 1 (Curry–Schoenberg). For a natural spline, s⁽ᵐ⁾ = Σ β_j M_j, and Peano's theorem
//! `[x_j..x_{j+m}] s = (1/m!) ∫ M_j s⁽ᵐ⁾` gives Ds = Gβ/m!, so the penalty is
//! `∫(s⁽ᵐ⁾)² = βᵀGβ = (m!)² (Ds)ᵀ G⁻¹ (Ds)`. With λ = p·(m!)² and W = diag(w), the normal
//! equations become the symmetric positive definite band system (half-bandwidth m)
//!
//! ```text
//! (G + λ D W⁻¹ Dᵀ) u = D y,      s = y − λ W⁻¹ Dᵀ u,
//! ```
//!
//! solved by banded LDLᵀ. The residual degrees of freedom are
//! `tr(I − A) = λ tr(D W⁻¹ Dᵀ Σ)` with Σ = (G + λDW⁻¹Dᵀ)⁻¹; only the band of Σ is needed, which
//! the Hutchinson–de Hoog recursion gives in O(n·m²). From them, as in GCVSPL (n = sample count,
//! RSS = Σ wᵢ(yᵢ − sᵢ)²):
//!
//! ```text
//! GCV(p)       = (RSS/n) / (tr(I−A)/n)²               (Craven & Wahba; minimised for Smoothing::Gcv)
//! R(p; σ²)     = RSS/n − σ² (2·tr(I−A)/n − 1)         (predicted mean-squared error; Smoothing::ErrorVariance)
//! σ̂²           = RSS / tr(I−A)                         (error variance estimate, reported)
//! ```
//!
//! The search over p brackets the minimum on a grid of λ/λ₀ = 10^(−12..12) in steps of 10^0.5
//! (λ₀ = tr G / tr DW⁻¹Dᵀ balances the two terms) and refines it by golden-section search in log λ.
//! (GCVSPL brackets by doubling/halving from a similar scale and refines by golden section in p.)
//!
//! # Interpolation step: the natural spline through the smoothed values, O(n·m²)
//!
//! On interval i (length hᵢ, local u = (x − xᵢ)/hᵢ) the spline is the Hermite polynomial of
//! degree 2m−1 fixed by s, s′, …, s⁽ᵐ⁻¹⁾ at both ends. The unknown derivatives s⁽ᵏ⁾(xᵢ),
//! k = 1..m−1, follow from continuity of s⁽ʲ⁾, j = m..2m−2, at the interior knots and
//! s⁽ʲ⁾ = 0 at the two end knots: n(m−1) equations, block-tridiagonal with (m−1)×(m−1) blocks
//! (for m = 2 the classic tridiagonal system of the natural cubic spline), solved by banded
//! Gaussian elimination with partial pivoting. Unknowns and equations are scaled by powers of the
//! mean knot spacing so that the system is O(1) for near-uniform knots.
//!
//! Evaluation: binary search for the interval, then Horner's rule on the local power basis;
//! s⁽ᵈ⁾(x) = hᵢ⁻ᵈ q⁽ᵈ⁾(u). Outside [x₁, xₙ] the natural extension (the degree m−1 Taylor
//! polynomial at the end knot) is used.
//!
//! # What the natural end conditions imply
//!
//! The spline reproduces polynomials of degree ≤ m−1 exactly everywhere. A polynomial of
//! degree ≤ 2m−1 is reproduced exactly only where the end conditions have died out: their effect
//! decays geometrically away from each end (per knot by ≈0.27 for cubic, ≈0.43 for quintic), so
//! it is below rounding some 30–45 knots in. OpenSim pads by ⌊n/2⌋ samples before fitting for
//! this reason.

#![allow(clippy::needless_range_loop)] // index-based numeric kernels read closer to the equations

use super::banded::{Band, Ldl, SymBand};
use super::{check_finite, check_increasing, check_same_len, FilterError};

/// How the smoothing parameter p is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Smoothing {
    /// p = 0: the natural interpolating spline. (OpenSim's `GCVSpline` with error variance 0,
    /// i.e. GCVSPL mode 3 with VAL = 0, which drives p to GCVSPL's lower clamp p·el = 10⁻¹⁵.)
    Interpolate,
    /// A fixed p ≥ 0 in Woltring's units (see the module docs and
    /// [`smoothing_parameter_for_cutoff`]).
    Parameter(f64),
    /// p minimising the generalized cross-validation function (GCVSPL mode 2).
    Gcv,
    /// p minimising the predicted mean-squared error for a known error variance σ² ≥ 0
    /// (GCVSPL mode 3; σ² = 0 is interpolation).
    ErrorVariance(f64),
}

/// Statistics of a fit (GCVSPL's WK(1..6)); NaN where not defined (interpolation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitInfo {
    /// Smoothing parameter p used (Woltring's units); 0 for interpolation.
    pub p: f64,
    /// GCV function value at p.
    pub gcv: f64,
    /// Weighted mean squared residual RSS/n.
    pub mean_squared_residual: f64,
    /// Residual degrees of freedom tr(I − A).
    pub residual_dof: f64,
    /// Error variance estimate RSS/tr(I − A).
    pub error_variance: f64,
    /// Number of smoothing-system solutions the search used.
    pub evaluations: usize,
}

impl FitInfo {
    fn interpolating() -> Self {
        Self {
            p: 0.0,
            gcv: f64::NAN,
            mean_squared_residual: 0.0,
            residual_dof: 0.0,
            error_variance: f64::NAN,
            evaluations: 0,
        }
    }
}

/// Knots [`SmoothingSpline`]'s interval search walks from its guess before it searches.
const INTERVAL_WALK: usize = 4;

/// A natural spline of degree 2m−1 (interpolating or smoothing), ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingSpline {
    /// Half order m (degree 2m−1).
    m: usize,
    /// Knots x₁..xₙ.
    x: Vec<f64>,
    /// Spline values at the knots (= the data when interpolating).
    values: Vec<f64>,
    /// Local power-basis coefficients, 2m per interval: q(u) = Σ_k coef[2m·i + k] uᵏ.
    coef: Vec<f64>,
    /// s⁽ᵏ⁾(x₁), k = 0..m−1, for the natural extension below x₁.
    left: Vec<f64>,
    /// s⁽ᵏ⁾(xₙ), k = 0..m−1, for the natural extension above xₙ.
    right: Vec<f64>,
    info: FitInfo,
}

impl SmoothingSpline {
    /// Natural spline of `degree` (1, 3, 5 or 7) through or near `(x, y)` with unit weights.
    pub fn fit(x: &[f64], y: &[f64], degree: usize, smoothing: Smoothing) -> Result<Self, FilterError> {
        Self::fit_weighted(x, y, None, degree, smoothing)
    }

    /// As [`fit`](Self::fit) with data weights `w` (all positive; `None` = 1). Needs at least
    /// 2m = degree+1 points (as GCVSPL).
    pub fn fit_weighted(
        x: &[f64],
        y: &[f64],
        w: Option<&[f64]>,
        degree: usize,
        smoothing: Smoothing,
    ) -> Result<Self, FilterError> {
        Ok(Self::fit_weighted_many(x, &[y], w, degree, smoothing)?.remove(0))
    }

    /// [`fit_weighted`](Self::fit_weighted) of several columns on the same knots and weights,
    /// each as if fitted alone: what depends on the knots and weights only (the interpolation's
    /// band elimination; with a fixed p, the smoothing system's factorisation and its residual
    /// degrees of freedom) is computed once for all of them.
    pub fn fit_weighted_many(
        x: &[f64],
        columns: &[&[f64]],
        w: Option<&[f64]>,
        degree: usize,
        smoothing: Smoothing,
    ) -> Result<Vec<Self>, FilterError> {
        if !(degree % 2 == 1 && degree <= 7) {
            return Err(FilterError::BadSplineDegree { degree });
        }
        let m = degree.div_ceil(2);
        for y in columns {
            check_same_len("knots and values", x, y)?;
        }
        if x.len() < 2 * m {
            return Err(FilterError::TooFewSamples { what: "spline knots", needed: 2 * m, got: x.len() });
        }
        check_finite("knots", x)?;
        for y in columns {
            check_finite("values", y)?;
        }
        check_increasing("knots", x)?;
        let weights: Vec<f64> = match w {
            Some(w) => {
                check_same_len("knots and weights", x, w)?;
                if let Some(i) = w.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
                    return Err(FilterError::BadWeight { index: i, value: w[i] });
                }
                w.to_vec()
            }
            None => vec![1.0; x.len()],
        };
        let interpolated = || columns.iter().map(|y| (y.to_vec(), FitInfo::interpolating())).collect::<Vec<_>>();
        let fitted: Vec<(Vec<f64>, FitInfo)> = match smoothing {
            Smoothing::Interpolate => interpolated(),
            Smoothing::Parameter(p) => {
                if !(p.is_finite() && p >= 0.0) {
                    return Err(FilterError::BadParameter {
                        what: "smoothing parameter p",
                        value: p,
                        expected: "finite, ≥ 0",
                    });
                }
                if p == 0.0 {
                    interpolated()
                } else {
                    let pen = Penalty::new(m, x, &weights);
                    let system = pen.factor(p * pen.m_fact2)?;
                    columns
                        .iter()
                        .map(|y| {
                            let e = pen.smooth(&system, y);
                            let info = e.info(p, x.len(), 1);
                            (e.s, info)
                        })
                        .collect()
                }
            }
            Smoothing::Gcv => columns.iter().map(|y| search(m, x, y, &weights, Criterion::Gcv)).collect::<Result<_, _>>()?,
            Smoothing::ErrorVariance(v) => {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(FilterError::BadParameter {
                        what: "error variance",
                        value: v,
                        expected: "finite, ≥ 0",
                    });
                }
                if v == 0.0 {
                    interpolated()
                } else {
                    columns.iter().map(|y| search(m, x, y, &weights, Criterion::Variance(v))).collect::<Result<_, _>>()?
                }
            }
        };
        let values: Vec<&[f64]> = fitted.iter().map(|(v, _)| v.as_slice()).collect();
        let interpolants = natural_interpolants(m, x, &values)?;
        Ok(fitted
            .into_iter()
            .zip(interpolants)
            .map(|((values, info), (coef, left, right))| Self { m, x: x.to_vec(), values, coef, left, right, info })
            .collect())
    }

    /// The natural interpolating spline of `degree` through `(x, y)`.
    pub fn interpolate(x: &[f64], y: &[f64], degree: usize) -> Result<Self, FilterError> {
        Self::fit(x, y, degree, Smoothing::Interpolate)
    }

    /// The natural interpolating splines of `degree` through several columns on the same knots
    /// `x` (the band system is eliminated once for all of them).
    pub fn interpolate_many(x: &[f64], columns: &[&[f64]], degree: usize) -> Result<Vec<Self>, FilterError> {
        Self::fit_weighted_many(x, columns, None, degree, Smoothing::Interpolate)
    }

    /// Natural cubic spline (degree 3).
    pub fn cubic(x: &[f64], y: &[f64], smoothing: Smoothing) -> Result<Self, FilterError> {
        Self::fit(x, y, 3, smoothing)
    }

    /// Natural quintic spline (degree 5), OpenSim's `GCVSpline` degree.
    pub fn quintic(x: &[f64], y: &[f64], smoothing: Smoothing) -> Result<Self, FilterError> {
        Self::fit(x, y, 5, smoothing)
    }

    /// Degree 2m−1.
    pub fn degree(&self) -> usize {
        2 * self.m - 1
    }

    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// s(xᵢ) at the knots.
    pub fn fitted_values(&self) -> &[f64] {
        &self.values
    }

    pub fn info(&self) -> &FitInfo {
        &self.info
    }

    /// The `d`-th derivative at `t` (d = 0 the value). Derivatives above the degree are 0; at a
    /// knot the right-hand limit is used (all derivatives below the degree are continuous).
    /// NaN `t` gives NaN.
    pub fn eval(&self, t: f64, d: usize) -> f64 {
        match self.interval(t) {
            Some(i) => self.eval_in(i, t, d),
            None => self.eval_outside(t, d),
        }
    }

    /// The derivatives 0..K at `t` (as [`eval`](Self::eval) of each), locating `t` once.
    pub fn derivatives<const K: usize>(&self, t: f64) -> [f64; K] {
        match self.interval(t) {
            Some(i) => {
                let (h, u, c) = self.local(i, t);
                std::array::from_fn(|d| piece_derivative(c, h, u, d))
            }
            None => std::array::from_fn(|d| self.eval_outside(t, d)),
        }
    }

    /// The knot interval holding `t`; `None` outside [x₁, xₙ] or for NaN.
    fn interval(&self, t: f64) -> Option<usize> {
        let n = self.x.len();
        if !(t >= self.x[0] && t <= self.x[n - 1]) {
            return None;
        }
        // The last knot ≤ t: guessed from the mean spacing (exact on the uniform grids of
        // filtered data) and walked a few knots to the answer; a binary search where the knots
        // are too uneven for that. The same interval either way.
        let guess = ((t - self.x[0]) / (self.x[n - 1] - self.x[0]) * (n - 1) as f64) as usize;
        let mut i = guess.min(n - 1);
        for _ in 0..INTERVAL_WALK {
            if self.x[i] > t {
                i -= 1;
            } else if i + 1 < n && self.x[i + 1] <= t {
                i += 1;
            } else {
                return Some(i.min(n - 2));
            }
        }
        Some(self.x.partition_point(|&xi| xi <= t).saturating_sub(1).min(n - 2))
    }

    /// The `d`-th derivative at `t` in interval `i`.
    fn eval_in(&self, i: usize, t: f64, d: usize) -> f64 {
        let (h, u, c) = self.local(i, t);
        piece_derivative(c, h, u, d)
    }

    /// Interval `i`'s width h, the local coordinate `u = (t − xᵢ) / h` of `t` and its polynomial's
    /// coefficients in u.
    fn local(&self, i: usize, t: f64) -> (f64, f64, &[f64]) {
        let m2 = 2 * self.m;
        let h = self.x[i + 1] - self.x[i];
        (h, (t - self.x[i]) / h, &self.coef[i * m2..(i + 1) * m2])
    }

    /// The `d`-th derivative at `t` outside the knots (or NaN `t`).
    fn eval_outside(&self, t: f64, d: usize) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        if d >= 2 * self.m {
            return 0.0;
        }
        let n = self.x.len();
        let (x0, xn) = (self.x[0], self.x[n - 1]);
        let (ends, xe) = if t < x0 { (&self.left, x0) } else { (&self.right, xn) };
        // Natural extension: Σ_{k=d}^{m−1} s⁽ᵏ⁾(xe) (t−xe)^{k−d}/(k−d)!
        let dt = t - xe;
        let mut v = 0.0;
        for k in (d..self.m).rev() {
            v = v * dt / ((k - d + 1) as f64) + ends[k];
        }
        // The loop above computes Σ ends[k]·dt^{k−d}/(k−d)! by nested multiplication.
        if d < self.m { v } else { 0.0 }
    }

    /// [`eval`](Self::eval) at every `t`, into `out` (same length).
    pub fn eval_into(&self, t: &[f64], d: usize, out: &mut [f64]) -> Result<(), FilterError> {
        check_same_len("evaluation points and output", t, out)?;
        for (o, &ti) in out.iter_mut().zip(t) {
            *o = self.eval(ti, d);
        }
        Ok(())
    }

    /// [`eval`](Self::eval) at every `t`.
    pub fn eval_many(&self, t: &[f64], d: usize) -> Vec<f64> {
        t.iter().map(|&ti| self.eval(ti, d)).collect()
    }
}

/// Woltring's relation between the smoothing parameter and an equivalent low-pass: on uniform
/// samples Δt apart, the smoothing spline of half order m acts like the zero-phase filter
/// `H(ω) = 1 / (1 + p Δt ω²ᵐ)` (ω in rad/s; Woltring's GCVSPL memo). This returns the p for which
/// H(2π·`cutoff_hz`) = `gain`: `p = (1/gain − 1) / (Δt (2π f_c)²ᵐ)`. `gain = 0.5` is Woltring's
/// cutoff; OpenSim's `Signal::SmoothSpline` uses gain 1/√2 (factor √2 − 1) and fits twice.
/// The relation is asymptotic (ωΔt ≪ 1).
pub fn smoothing_parameter_for_cutoff(dt: f64, cutoff_hz: f64, degree: usize, gain: f64) -> Result<f64, FilterError> {
    super::check_dt(dt)?;
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0) {
        return Err(FilterError::CutoffNotPositive { cutoff_hz });
    }
    if !(degree % 2 == 1 && degree <= 7) {
        return Err(FilterError::BadSplineDegree { degree });
    }
    if !(gain > 0.0 && gain < 1.0) {
        return Err(FilterError::BadParameter { what: "gain at the cutoff", value: gain, expected: "in (0, 1)" });
    }
    let m = degree.div_ceil(2) as i32;
    let w = 2.0 * std::f64::consts::PI * cutoff_hz;
    Ok((1.0 / gain - 1.0) / (dt * w.powi(2 * m)))
}

/// The `d`-th derivative in t of the piece `q(u) = Σ c_k u^k`, `u = (t − xᵢ) / h`:
/// `q^(d)(u) / h^d` with `q^(d)(u) = Σ_{k≥d} c_k k!/(k−d)! u^{k−d}`.
#[inline]
fn piece_derivative(c: &[f64], h: f64, u: f64, d: usize) -> f64 {
    if d >= c.len() {
        return 0.0;
    }
    let mut v = 0.0;
    for k in (d..c.len()).rev() {
        v = v * u + c[k] * FALLING[k][d];
    }
    v / h.powi(d as i32)
}

/// `FALLING[k][d]` = [`falling`]`(k, d)` for the pieces' degrees (< 2 · MAX_HALF_ORDER): the
/// evaluation's table instead of a product per coefficient (integers, so the same values).
const FALLING: [[f64; 2 * MAX_HALF_ORDER]; 2 * MAX_HALF_ORDER] = {
    let mut t = [[0.0; 2 * MAX_HALF_ORDER]; 2 * MAX_HALF_ORDER];
    let mut k = 0;
    while k < 2 * MAX_HALF_ORDER {
        let mut d = 0;
        while d <= k {
            let mut p = 1.0;
            let mut v = k + 1 - d;
            while v <= k {
                p *= v as f64;
                v += 1;
            }
            t[k][d] = p;
            d += 1;
        }
        k += 1;
    }
    t
};

/// k!/(k−d)! (1 when d = 0).
fn falling(k: usize, d: usize) -> f64 {
    ((k - d + 1)..=k).map(|v| v as f64).product()
}

fn factorial(k: usize) -> f64 {
    (1..=k).map(|v| v as f64).product()
}

// ---------------------------------------------------------------------------------------------
// Smoothing step
// ---------------------------------------------------------------------------------------------

/// The parts of the smoothing system that do not depend on p.
struct Penalty {
    m: usize,
    /// Divided-difference rows: d[j·(m+1) + l] multiplies s_{j+l}.
    d: Vec<f64>,
    /// 1/wᵢ.
    winv: Vec<f64>,
    w: Vec<f64>,
    /// Gram matrix of the normalised order-m B-splines (half-bandwidth m−1, stored with band m).
    g: SymBand,
    /// D W⁻¹ Dᵀ (half-bandwidth m).
    p: SymBand,
    m_fact2: f64,
}

/// Gauss–Legendre nodes and weights on [0, 1], m points (exact to degree 2m−1 ≥ 2(m−1)).
fn gauss01(m: usize) -> Vec<(f64, f64)> {
    let raw: &[(f64, f64)] = match m {
        1 => &[(0.0, 2.0)],
        2 => &[(-0.577_350_269_189_625_8, 1.0), (0.577_350_269_189_625_8, 1.0)],
        3 => &[(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)],
        _ => &[
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ],
    };
    raw.iter().map(|&(t, w)| (0.5 * (t + 1.0), 0.5 * w)).collect()
}

/// Normalised B-spline N (partition-of-unity scaling) of order `knots.len() − 1` on `knots`, at
/// `t`, by the Cox–de Boor recursion.
fn bspline(knots: &[f64], t: f64) -> f64 {
    let k = knots.len() - 1;
    let mut v = [0.0f64; 8];
    for l in 0..k {
        v[l] = if knots[l] <= t && t < knots[l + 1] { 1.0 } else { 0.0 };
    }
    for r in 2..=k {
        for l in 0..=k - r {
            let a = (t - knots[l]) / (knots[l + r - 1] - knots[l]) * v[l];
            let b = (knots[l + r] - t) / (knots[l + r] - knots[l + 1]) * v[l + 1];
            v[l] = a + b;
        }
    }
    v[0]
}

impl Penalty {
    fn new(m: usize, x: &[f64], w: &[f64]) -> Self {
        let n = x.len();
        let nd = n - m;
        let mut d = vec![0.0; nd * (m + 1)];
        for j in 0..nd {
            for l in 0..=m {
                let mut den = 1.0;
                for r in 0..=m {
                    if r != l {
                        den *= x[j + l] - x[j + r];
                    }
                }
                d[j * (m + 1) + l] = 1.0 / den;
            }
        }
        let winv: Vec<f64> = w.iter().map(|v| 1.0 / v).collect();
        // P = D W⁻¹ Dᵀ: P_jk = Σ_{i=j}^{k+m} D[j][i−j] D[k][i−k] / w_i  (k ≤ j ≤ k+m)
        let mut p = SymBand::zeros(nd, m);
        for j in 0..nd {
            for k in j.saturating_sub(m)..=j {
                let mut v = 0.0;
                for i in j..=k + m {
                    v += d[j * (m + 1) + (i - j)] * d[k * (m + 1) + (i - k)] * winv[i];
                }
                *p.at(j, k) = v;
            }
        }
        // G_jk = ∫ M_j M_k, M_j = m/(x_{j+m} − x_j) N_j, by Gauss–Legendre on each interval.
        let gauss = gauss01(m);
        let mut g = SymBand::zeros(nd, m);
        let mut vals = vec![0.0; m];
        for i in 0..n - 1 {
            let h = x[i + 1] - x[i];
            // B-splines j with support covering interval i: j = i−m+1 ..= i, 0 ≤ j < nd.
            let j_lo = (i + 1).saturating_sub(m);
            let j_hi = i.min(nd.saturating_sub(1));
            if nd == 0 || j_lo > j_hi {
                continue;
            }
            for &(u, wg) in &gauss {
                let t = x[i] + u * h;
                for j in j_lo..=j_hi {
                    let knots = &x[j..=j + m];
                    vals[j - j_lo] = m as f64 / (x[j + m] - x[j]) * bspline(knots, t);
                }
                for j in j_lo..=j_hi {
                    for k in j_lo..=j {
                        *g.at(j, k) += wg * h * vals[j - j_lo] * vals[k - j_lo];
                    }
                }
            }
        }
        let mf = factorial(m);
        Self { m, d, winv, w: w.to_vec(), g, p, m_fact2: mf * mf }
    }

    /// Solve the smoothing system at λ = p·(m!)².
    fn evaluate(&self, y: &[f64], lambda: f64) -> Result<Eval, FilterError> {
        Ok(self.smooth(&self.factor(lambda)?, y))
    }

    /// The smoothing system at λ factored, with its residual degrees of freedom (neither depends
    /// on the data).
    fn factor(&self, lambda: f64) -> Result<System, FilterError> {
        let m = self.m;
        let nd = self.g.n;
        let a = self.g.add_scaled(lambda, &self.p);
        let ldl = a.ldl("smoothing spline (G + λ·D·W⁻¹·Dᵀ)")?;
        let sigma = ldl.inverse_band();
        let mut tr = 0.0;
        for j in 0..nd {
            tr += sigma.get(j, j) * self.p.get(j, j);
            for k in j.saturating_sub(m)..j {
                tr += 2.0 * sigma.get(j, k) * self.p.get(j, k);
            }
        }
        tr *= lambda;
        Ok(System { ldl, lambda, tr })
    }

    /// The smoothed values of `y` and their fit statistics.
    fn smooth(&self, system: &System, y: &[f64]) -> Eval {
        let m = self.m;
        let n = y.len();
        let nd = n - m;
        let lambda = system.lambda;
        let mut u: Vec<f64> = (0..nd).map(|j| (0..=m).map(|l| self.d[j * (m + 1) + l] * y[j + l]).sum()).collect();
        system.ldl.solve(&mut u);
        let mut s = y.to_vec();
        for j in 0..nd {
            for l in 0..=m {
                let i = j + l;
                s[i] -= lambda * self.winv[i] * self.d[j * (m + 1) + l] * u[j];
            }
        }
        let rss: f64 = (0..n).map(|i| self.w[i] * (y[i] - s[i]).powi(2)).sum();
        Eval { s, rss, tr: system.tr }
    }
}

/// [`Penalty::factor`]'s result.
struct System {
    ldl: Ldl,
    lambda: f64,
    tr: f64,
}

struct Eval {
    s: Vec<f64>,
    rss: f64,
    tr: f64,
}

impl Eval {
    fn gcv(&self, n: usize) -> f64 {
        let nf = n as f64;
        let t = self.tr / nf;
        if t > 1e-12 {
            (self.rss / nf) / (t * t)
        } else {
            f64::INFINITY
        }
    }

    fn info(&self, p: f64, n: usize, evaluations: usize) -> FitInfo {
        FitInfo {
            p,
            gcv: self.gcv(n),
            mean_squared_residual: self.rss / n as f64,
            residual_dof: self.tr,
            error_variance: if self.tr > 0.0 { self.rss / self.tr } else { f64::NAN },
            evaluations,
        }
    }
}

#[derive(Clone, Copy)]
enum Criterion {
    Gcv,
    Variance(f64),
}

impl Criterion {
    fn value(self, e: &Eval, n: usize) -> f64 {
        match self {
            Criterion::Gcv => e.gcv(n),
            Criterion::Variance(v) => e.rss / n as f64 - v * (2.0 * e.tr / n as f64 - 1.0),
        }
    }
}

/// Minimise the criterion over log λ: grid bracket, then golden section.
fn search(m: usize, x: &[f64], y: &[f64], w: &[f64], crit: Criterion) -> Result<(Vec<f64>, FitInfo), FilterError> {
    let n = x.len();
    let pen = Penalty::new(m, x, w);
    let lambda0 = pen.g.trace() / pen.p.trace();
    let mut evals = 0usize;
    let mut f = |e10: f64| -> Result<f64, FilterError> {
        evals += 1;
        let e = pen.evaluate(y, lambda0 * 10f64.powf(e10))?;
        let v = crit.value(&e, n);
        Ok(if v.is_nan() { f64::INFINITY } else { v })
    };
    let step = 0.5;
    let grid: Vec<f64> = (-24..=24).map(|k| k as f64 * step).collect();
    let mut vals = Vec::with_capacity(grid.len());
    for &e in &grid {
        vals.push(f(e)?);
    }
    let mut best = 0;
    for (k, v) in vals.iter().enumerate() {
        if *v < vals[best] {
            best = k;
        }
    }
    let (mut a, mut b) = (grid[best] - step, grid[best] + step);
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while b - a > 1e-6 {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    let mut e10 = 0.5 * (a + b);
    if f(e10)? > vals[best] {
        e10 = grid[best];
    }
    let lambda = lambda0 * 10f64.powf(e10);
    let e = pen.evaluate(y, lambda)?;
    let info = e.info(lambda / pen.m_fact2, n, evals + 2);
    Ok((e.s, info))
}

// ---------------------------------------------------------------------------------------------
// Interpolation step
// ---------------------------------------------------------------------------------------------

/// Hermite data on the unit interval for half order m: `c` maps the end data
/// (q(0), q′(0), …, q⁽ᵐ⁻¹⁾(0), q(1), …, q⁽ᵐ⁻¹⁾(1)) to power-basis coefficients (2m×2m, row
/// major); `e0`/`e1` map them to q⁽ʲ⁾(0) / q⁽ʲ⁾(1) for j = m..2m−1 (m×2m).
struct Hermite {
    c: Vec<f64>,
    e0: Vec<f64>,
    e1: Vec<f64>,
}

fn hermite(m: usize) -> Result<Hermite, FilterError> {
    let m2 = 2 * m;
    // c_k = α_k/k! for k < m; V c_hi = β − U c_lo with V_{j,i} = (m+i)!/(m+i−j)!, U_{j,k} = k!/(k−j)!.
    let v = nalgebra::DMatrix::<f64>::from_fn(m, m, |j, i| falling(m + i, j));
    let vinv = v.try_inverse().ok_or(FilterError::Singular { what: "Hermite basis", row: 0 })?;
    let mut c = vec![0.0; m2 * m2];
    for k in 0..m {
        c[k * m2 + k] = 1.0 / factorial(k);
    }
    for i in 0..m {
        for l in 0..m {
            // α_l part: −Σ_j Vinv[i][j] U[j][l] / l!
            let mut s = 0.0;
            for j in 0..=l {
                s -= vinv[(i, j)] * falling(l, j) / factorial(l);
            }
            c[(m + i) * m2 + l] = s;
            // β_l part
            c[(m + i) * m2 + m + l] = vinv[(i, l)];
        }
    }
    let mut e0 = vec![0.0; m * m2];
    let mut e1 = vec![0.0; m * m2];
    for r in 0..m {
        let j = m + r;
        for l in 0..m2 {
            e0[r * m2 + l] = factorial(j) * c[j * m2 + l];
            e1[r * m2 + l] = (j..m2).map(|k| falling(k, j) * c[k * m2 + l]).sum();
        }
    }
    Ok(Hermite { c, e0, e1 })
}

/// The largest half-order m of a supported spline (degree 2m − 1 = 7).
const MAX_HALF_ORDER: usize = 4;

/// Piecewise coefficients and end derivatives of one natural interpolant.
type Interpolant = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Coefficients of the natural interpolating splines of half order m through (x, s) for several
/// columns s on the same knots, plus the derivatives 0..m−1 at both ends: the band system
/// depends on the knots only, so it is assembled and eliminated once for all columns.
fn natural_interpolants(m: usize, x: &[f64], columns: &[&[f64]]) -> Result<Vec<Interpolant>, FilterError> {
    let n = x.len();
    let m2 = 2 * m;
    let herm = hermite(m)?;
    let hbar = (x[n - 1] - x[0]) / (n - 1) as f64;
    let q = m - 1;
    // v[c][i·m + k] = hbar^k s_c^(k)(x_i)
    let mut v: Vec<Vec<f64>> = columns
        .iter()
        .map(|s| {
            let mut vc = vec![0.0; n * m];
            for i in 0..n {
                vc[i * m] = s[i];
            }
            vc
        })
        .collect();
    if q > 0 {
        let nn = n * q;
        let bw = 2 * m - 3;
        let mut a = Band::zeros(nn, bw, bw);
        // rhs[row] −= coef · s[knot], kept as (row, knot, coef) to apply to every column.
        let mut rhs_terms: Vec<(usize, usize, f64)> = Vec::new();
        for i in 0..n {
            for r in 0..q {
                let j = m + r; // derivative order being matched
                let row = i * q + r;
                // (interval index, sign, which end map)
                let sides =
                    [(i.checked_sub(1), 1.0, &herm.e1), (if i + 1 < n { Some(i) } else { None }, -1.0, &herm.e0)];
                for (iv, sign, e) in sides {
                    let Some(iv) = iv else { continue };
                    let rho = (x[iv + 1] - x[iv]) / hbar;
                    // Powers of ρ by products: `powi` is a libm call per use.
                    let mut rho_pow = [1.0; 2 * MAX_HALF_ORDER];
                    for p in 1..rho_pow.len() {
                        rho_pow[p] = rho_pow[p - 1] * rho;
                    }
                    let scale = sign / rho_pow[j];
                    for l in 0..m2 {
                        let (knot, k) = if l < m { (iv, l) } else { (iv + 1, l - m) };
                        let coef = scale * e[r * m2 + l] * rho_pow[k];
                        if k == 0 {
                            rhs_terms.push((row, knot, coef));
                        } else {
                            a.add(row, knot * q + k - 1, coef);
                        }
                    }
                }
            }
        }
        let mut rhs: Vec<Vec<f64>> = columns
            .iter()
            .map(|s| {
                let mut r = vec![0.0; nn];
                for &(row, knot, coef) in &rhs_terms {
                    r[row] -= coef * s[knot];
                }
                r
            })
            .collect();
        a.solve_many(&mut rhs, "natural spline interpolation")?;
        for (vc, rc) in v.iter_mut().zip(&rhs) {
            for i in 0..n {
                for k in 1..m {
                    vc[i * m + k] = rc[i * q + k - 1];
                }
            }
        }
    }
    let mut out = Vec::with_capacity(columns.len());
    for vc in &v {
        let mut coef = vec![0.0; (n - 1) * m2];
        let mut data = vec![0.0; m2];
        for i in 0..n - 1 {
            let rho = (x[i + 1] - x[i]) / hbar;
            let mut sc = 1.0;
            for k in 0..m {
                data[k] = sc * vc[i * m + k];
                data[m + k] = sc * vc[(i + 1) * m + k];
                sc *= rho;
            }
            for k in 0..m2 {
                coef[i * m2 + k] = (0..m2).map(|l| herm.c[k * m2 + l] * data[l]).sum();
            }
        }
        let left = (0..m).map(|k| vc[k] / hbar.powi(k as i32)).collect();
        let right = (0..m).map(|k| vc[(n - 1) * m + k] / hbar.powi(k as i32)).collect();
        out.push((coef, left, right));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_falling_factorial_table_is_the_product() {
        for k in 0..2 * MAX_HALF_ORDER {
            for d in 0..=k {
                assert_eq!(FALLING[k][d], falling(k, d), "k = {k}, d = {d}");
            }
        }
    }

    /// The guessed-and-walked interval is the binary search's on uniform, uneven and clustered
    /// knots, at the knots themselves and between them.
    #[test]
    fn the_interval_search_is_the_binary_search() {
        let grids: [Vec<f64>; 3] = [
            (0..200).map(|k| 0.618 + k as f64 / 600.0).collect(),
            (0..60).map(|k| (k as f64).powf(1.7) * 0.01).collect(),
            (0..40).map(|k| if k < 20 { k as f64 * 1e-4 } else { 1.0 + k as f64 }).collect(),
        ];
        for x in grids {
            let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
            let s = SmoothingSpline::cubic(&x, &y, Smoothing::Interpolate).unwrap();
            let n = x.len();
            let (a, b) = (x[0], x[n - 1]);
            let ts = x.iter().copied().chain((0..997).map(|k| a + (b - a) * k as f64 / 996.0));
            for t in ts {
                let want = x.partition_point(|&xi| xi <= t).saturating_sub(1).min(n - 2);
                assert_eq!(s.interval(t), Some(want), "t = {t}");
            }
            assert_eq!(s.interval(a - 1e-9), None);
            assert_eq!(s.interval(f64::NAN), None);
        }
    }
}
