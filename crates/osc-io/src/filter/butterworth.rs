//! Digital Butterworth low-pass filters, zero-lag forward–backward filtering, and OpenSim's own
//! IIR filter and padding.
//!
//! # Design (bilinear transform with pre-warping)
//!
//! The analog Butterworth low-pass of order n and cutoff Ω has |H(jω)|² = 1 / (1 + (ω/Ω)²ⁿ); its
//! poles lie on a circle, and it factors into quadratics
//! `s² + 2ζₖ Ω s + Ω²` with ζₖ = sin(π(2k+1)/(2n)), k = 0..⌊n/2⌋−1, times `s + Ω` when n is odd.
//! The bilinear transform s = (1 − z⁻¹)/(1 + z⁻¹) maps it to a digital filter; with the
//! *pre-warped* analog cutoff Ω = tan(π f_c Δt) the digital filter has exactly |H| = 1/√2
//! (−3.01 dB) at f_c. Each quadratic becomes the second-order section
//!
//! ```text
//!          Ω² (1 + 2 z⁻¹ + z⁻²)                        a₀ = 1 + 2ζΩ + Ω²
//! H_k(z) = ───────────────────────────────────────,     a₁ = 2(Ω² − 1)
//!          a₀ + a₁ z⁻¹ + a₂ z⁻²                        a₂ = 1 − 2ζΩ + Ω²
//! ```
//!
//! and the first-order factor becomes `Ω(1 + z⁻¹) / ((1 + Ω) + (Ω − 1) z⁻¹)`. Sections are stored
//! normalised (a₀ = 1); each has DC gain exactly 1.
//!
//! # Forward–backward filtering
//!
//! [`Butterworth::filtfilt`] runs the cascade forward, reverses, runs it again and reverses back:
//! the phase cancels (zero lag) and the magnitude squares, |H_ff| = |H|² = 1/(1 + (Ω_d/Ω)²ⁿ) with
//! Ω_d = tan(π f Δt), so the amplitude is 0.5 (−6 dB) at the cutoff and the effective order is 2n.
//! To keep the ends from ringing, the signal is first extended ([`Padding`]; the default, like
//! scipy's `filtfilt`, is an odd reflection of 3·(n+1) samples), and each section starts from its
//! steady state for a constant input equal to the first sample it sees (scipy's `sosfilt_zi`
//! scaled by that sample): with direct form II transposed states, z₁ = (G − b₀)·u₀ and
//! z₂ = (b₂ − a₂G)·u₀, where G is the section's DC gain. The padding is removed at the end.
//!
//! # OpenSim
//!
//! [`opensim_lowpass_iir`] and [`opensim_pad`] re-implement `OpenSim::Signal::LowpassIIR` and
//! `OpenSim::Signal::Pad` (opensim-core `OpenSim/Common/Signal.cpp`) operation for operation; see
//! their docs for the source facts.

use super::{check_cutoff, check_dt, check_finite, FilterError};

/// Largest Butterworth order accepted by [`Butterworth::lowpass`].
pub const MAX_ORDER: usize = 20;

/// One second-order section `(b₀ + b₁z⁻¹ + b₂z⁻²) / (1 + a₁z⁻¹ + a₂z⁻²)`; `a[0]` is always 1.
/// A first-order section has `b[2] = a[2] = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    pub b: [f64; 3],
    pub a: [f64; 3],
}

impl Biquad {
    /// Gain at z = 1.
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (self.a[0] + self.a[1] + self.a[2])
    }

    /// Complex response at normalised angular frequency θ = 2π f Δt: (re, im).
    fn response(&self, theta: f64) -> (f64, f64) {
        let (c1, s1) = (theta.cos(), -theta.sin());
        let (c2, s2) = ((2.0 * theta).cos(), -(2.0 * theta).sin());
        let nr = self.b[0] + self.b[1] * c1 + self.b[2] * c2;
        let ni = self.b[1] * s1 + self.b[2] * s2;
        let dr = self.a[0] + self.a[1] * c1 + self.a[2] * c2;
        let di = self.a[1] * s1 + self.a[2] * s2;
        let d2 = dr * dr + di * di;
        ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2)
    }

    /// Filter `x` in place (direct form II transposed), starting from the steady state for a
    /// constant input equal to `x[0]`.
    fn filter_in_place(&self, x: &mut [f64]) {
        let [b0, b1, b2] = self.b;
        let [_, a1, a2] = self.a;
        let u0 = match x.first() {
            Some(&v) => v,
            None => return,
        };
        let g = self.dc_gain();
        let mut z1 = (g - b0) * u0;
        let mut z2 = (b2 - a2 * g) * u0;
        for v in x.iter_mut() {
            let u = *v;
            let y = b0 * u + z1;
            z1 = b1 * u - a1 * y + z2;
            z2 = b2 * u - a2 * y;
            *v = y;
        }
    }
}

/// How [`Butterworth::filtfilt`] extends the signal at both ends before filtering.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Padding {
    /// No extension (steady-state initial conditions are still used).
    None,
    /// Odd reflection about each end sample, `2x₀ − x_k` for k = len..1 (scipy's `odd_ext`; the
    /// same values as [`opensim_pad`]). Keeps value and slope continuous at the ends.
    Odd(usize),
    /// Even reflection, `x_k` for k = len..1 (scipy's `even_ext`).
    Even(usize),
    /// Odd reflection of 3·(order+1) samples: scipy `filtfilt`'s default
    /// (`padlen = 3·max(len(a), len(b))`).
    Default,
}

/// A digital Butterworth low-pass filter as a cascade of second-order sections.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    order: usize,
    cutoff_hz: f64,
    dt: f64,
    sections: Vec<Biquad>,
}

impl Butterworth {
    /// Design an order-`order` low-pass with −3 dB at `cutoff_hz` for sample interval `dt` (s).
    pub fn lowpass(order: usize, cutoff_hz: f64, dt: f64) -> Result<Self, FilterError> {
        if order == 0 || order > MAX_ORDER {
            return Err(FilterError::BadOrder { order, max: MAX_ORDER });
        }
        check_dt(dt)?;
        check_cutoff(cutoff_hz, dt)?;
        let w = (std::f64::consts::PI * cutoff_hz * dt).tan(); // pre-warped Ω
        let w2 = w * w;
        let mut sections = Vec::with_capacity(order.div_ceil(2));
        for k in 0..order / 2 {
            let zeta = (std::f64::consts::PI * (2 * k + 1) as f64 / (2 * order) as f64).sin();
            let a0 = 1.0 + 2.0 * zeta * w + w2;
            let g = w2 / a0;
            sections
                .push(Biquad { b: [g, 2.0 * g, g], a: [1.0, 2.0 * (w2 - 1.0) / a0, (1.0 - 2.0 * zeta * w + w2) / a0] });
        }
        if order % 2 == 1 {
            let g = w / (1.0 + w);
            sections.push(Biquad { b: [g, g, 0.0], a: [1.0, (w - 1.0) / (w + 1.0), 0.0] });
        }
        Ok(Self { order, cutoff_hz, dt, sections })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// Sample interval (s) the filter was designed for.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The second-order sections, applied in this order.
    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Transfer function coefficients `(b, a)` in powers of z⁻¹ (length order+1, `a[0] = 1`),
    /// the product of the sections.
    pub fn to_ba(&self) -> (Vec<f64>, Vec<f64>) {
        let mut b = vec![1.0];
        let mut a = vec![1.0];
        for s in &self.sections {
            let len = if s.a[2] == 0.0 && s.b[2] == 0.0 { 2 } else { 3 };
            b = poly_mul(&b, &s.b[..len]);
            a = poly_mul(&a, &s.a[..len]);
        }
        (b, a)
    }

    /// |H(e^{j2πfΔt})| of one forward pass at frequency `f_hz`.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let theta = 2.0 * std::f64::consts::PI * f_hz * self.dt;
        self.sections
            .iter()
            .map(|s| {
                let (re, im) = s.response(theta);
                re.hypot(im)
            })
            .product()
    }

    /// One forward pass (causal, with steady-state initial conditions for a constant equal to
    /// `x[0]`). Has the filter's phase lag.
    pub fn filter(&self, x: &[f64]) -> Result<Vec<f64>, FilterError> {
        check_finite("x", x)?;
        let mut y = x.to_vec();
        for s in &self.sections {
            s.filter_in_place(&mut y);
        }
        Ok(y)
    }

    /// Zero-lag forward–backward filtering with end padding (see the module docs).
    pub fn filtfilt(&self, x: &[f64], padding: Padding) -> Result<Vec<f64>, FilterError> {
        check_finite("x", x)?;
        if x.is_empty() {
            return Err(FilterError::TooFewSamples { what: "filtfilt", needed: 1, got: 0 });
        }
        let (mut y, pad) = match padding {
            Padding::None => (x.to_vec(), 0),
            Padding::Odd(p) => (opensim_pad(x, p)?, p),
            Padding::Default => {
                let p = 3 * (self.order + 1);
                (opensim_pad(x, p)?, p)
            }
            Padding::Even(p) => (even_pad(x, p)?, p),
        };
        for s in &self.sections {
            s.filter_in_place(&mut y);
        }
        y.reverse();
        for s in &self.sections {
            s.filter_in_place(&mut y);
        }
        y.reverse();
        Ok(y[pad..pad + x.len()].to_vec())
    }
}

/// [`Butterworth::lowpass`] then [`Butterworth::filtfilt`]: zero-lag low-pass of total order
/// 2·`order`, amplitude 0.5 at `cutoff_hz`.
pub fn filtfilt(x: &[f64], dt: f64, cutoff_hz: f64, order: usize, padding: Padding) -> Result<Vec<f64>, FilterError> {
    Butterworth::lowpass(order, cutoff_hz, dt)?.filtfilt(x, padding)
}

fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

fn even_pad(x: &[f64], pad: usize) -> Result<Vec<f64>, FilterError> {
    let n = x.len();
    if pad >= n {
        return Err(FilterError::PadTooLong { pad, len: n });
    }
    let mut s = Vec::with_capacity(n + 2 * pad);
    s.extend((1..=pad).rev().map(|j| x[j]));
    s.extend_from_slice(x);
    s.extend((0..pad).map(|k| x[n - 2 - k]));
    Ok(s)
}

/// OpenSim's `Signal::Pad(aPad, aN, aSignal)`: prepend and append `pad` samples reflected and
/// negated about the end samples, so that value and slope stay continuous:
///
/// ```text
/// s[i]         = 2x[0]   − x[pad − i],  i = 0..pad
/// s[pad + i]   = x[i],                  i = 0..n
/// s[pad+n+k]   = 2x[n−1] − x[n−2−k],    k = 0..pad
/// ```
///
/// OpenSim applies it to the time column too (`Storage::pad`), which extends a uniform time
/// column uniformly. OpenSim throws for `pad > n` and reads out of bounds for `pad = n`; here any
/// `pad ≥ n` is [`FilterError::PadTooLong`]. `pad = 0` returns a copy.
pub fn opensim_pad(x: &[f64], pad: usize) -> Result<Vec<f64>, FilterError> {
    if pad == 0 {
        return Ok(x.to_vec());
    }
    let n = x.len();
    if pad >= n {
        return Err(FilterError::PadTooLong { pad, len: n });
    }
    let mut s = Vec::with_capacity(n + 2 * pad);
    s.extend((0..pad).map(|i| 2.0 * x[0] - x[pad - i]));
    s.extend_from_slice(x);
    s.extend((0..pad).map(|k| 2.0 * x[n - 1] - x[n - 2 - k]));
    Ok(s)
}

/// The coefficients OpenSim's `Signal::LowpassIIR` computes (its own closed form of the
/// 3rd-order Butterworth, bilinear transform with pre-warping):
///
/// ```text
/// ω_a = tan(2π f_c Δt / 2),  D = (ω_a + 1)(ω_a² + ω_a + 1)
/// num = ω_a³/D · [1, 3, 3, 1]
/// den = [1, (3ω_a³ + 2ω_a² − 2ω_a − 3)/D, (3ω_a³ − 2ω_a² − 2ω_a + 3)/D, (ω_a − 1)(ω_a² − ω_a + 1)/D]
/// ```
///
/// Returned as `(num, den)` in powers of z⁻¹ (OpenSim names them `a` and `b`). They equal
/// [`Butterworth::lowpass`]`(3, …).to_ba()` to rounding.
pub fn opensim_lowpass_iir_coefficients(dt: f64, cutoff_hz: f64) -> Result<([f64; 4], [f64; 4]), FilterError> {
    check_dt(dt)?;
    check_cutoff(cutoff_hz, dt)?;
    let wc = 2.0 * std::f64::consts::PI * cutoff_hz;
    let wa = (wc * dt / 2.0).tan();
    let wa2 = wa * wa;
    let wa3 = wa2 * wa;
    let d = (wa + 1.0) * (wa2 + wa + 1.0);
    let num = [wa3 / d, 3.0 * wa3 / d, 3.0 * wa3 / d, wa3 / d];
    let den = [
        1.0,
        (3.0 * wa3 + 2.0 * wa2 - 2.0 * wa - 3.0) / d,
        (3.0 * wa3 - 2.0 * wa2 - 2.0 * wa + 3.0) / d,
        (wa - 1.0) * (wa2 - wa + 1.0) / d,
    ];
    Ok((num, den))
}

/// OpenSim's `Signal::LowpassIIR(T, fc, N, sig, sigf)`, operation for operation: the 3rd-order
/// Butterworth of [`opensim_lowpass_iir_coefficients`] run as a direct-form difference equation
///
/// ```text
/// y[i] = Σ_{k=0..3} num[k]·x[i−k] − Σ_{k=1..3} den[k]·y[i−k],   i = 3..N−1,
/// y[0..3] = x[0..3]        (the first three samples pass unfiltered: OpenSim's "initial state")
/// ```
///
/// once forward, then once more on the reversed result, reversed back. There is no padding
/// inside: OpenSim's InverseDynamicsTool pads beforehand ([`opensim_pad`] by ⌊N/2⌋).
///
/// Differences from OpenSim, all at invalid inputs: OpenSim clamps `fc ≥ fs/2` to 0.49·fs with a
/// warning; here that is [`FilterError::CutoffAboveNyquist`]. OpenSim returns −1 for `T = 0` or
/// `N = 0`; here fewer than 4 samples (its `Storage::lowpassIIR` minimum) is
/// [`FilterError::TooFewSamples`].
pub fn opensim_lowpass_iir(dt: f64, cutoff_hz: f64, x: &[f64]) -> Result<Vec<f64>, FilterError> {
    let (num, den) = opensim_lowpass_iir_coefficients(dt, cutoff_hz)?;
    if x.len() < 4 {
        return Err(FilterError::TooFewSamples { what: "opensim_lowpass_iir", needed: 4, got: x.len() });
    }
    check_finite("x", x)?;
    let pass = |u: &[f64]| -> Vec<f64> {
        let mut y = u.to_vec();
        for i in 3..u.len() {
            y[i] = num[0] * u[i] + num[1] * u[i - 1] + num[2] * u[i - 2] + num[3] * u[i - 3]
                - den[1] * y[i - 1]
                - den[2] * y[i - 2]
                - den[3] * y[i - 3];
        }
        y
    };
    let mut r = pass(x);
    r.reverse();
    let mut y = pass(&r);
    y.reverse();
    Ok(y)
}
