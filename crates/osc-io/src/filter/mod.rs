//! Signal processing for measured kinematics: zero-lag Butterworth low-pass filtering, natural
//! smoothing splines (cubic, quintic, GCV) and the two ways to get a coordinate and its first and
//! second time derivatives that the rest of the library uses.
//!
//! All functions are pure functions on slices; they validate their inputs and return a typed
//! [`FilterError`] instead of panicking.
//!
//! * [`butterworth`]: digital Butterworth low-pass design (bilinear transform with frequency
//!   pre-warping, as second-order sections), forward–backward (`filtfilt`) filtering with
//!   documented end padding and steady-state initial conditions, and exact re-implementations of
//!   OpenSim's `Signal::LowpassIIR` and `Signal::Pad`.
//! * [`spline`]: natural splines of odd degree 2m−1 (m = 1..4: linear, cubic, quintic, heptic)
//!   that interpolate or smooth, with the smoothing parameter fixed, chosen by generalized
//!   cross-validation (Woltring's GCVSPL criterion) or by a known error variance. Banded O(n·m²)
//!   algorithms throughout.
//! * [`opensim`]: the coordinate processing of OpenSim's InverseDynamicsTool (pad → resample if
//!   the time column is not exactly uniform → 3rd-order IIR forward and backward → quintic
//!   GCVSPL spline), step by step.
//! * [`smooth_and_differentiate`]: one call from `(time, x, cutoff)` to `(x_f, ẋ_f, ẍ_f)` with
//!   either OpenSim-ID-like processing or a plain Butterworth filtfilt + natural cubic spline.

pub mod butterworth;
pub mod opensim;
pub mod spline;

mod banded;

pub use butterworth::{
    filtfilt, opensim_lowpass_iir, opensim_lowpass_iir_coefficients, opensim_pad, Biquad, Butterworth, Padding,
};
pub use opensim::OpenSimIdProcessing;
pub use spline::{smoothing_parameter_for_cutoff, FitInfo, Smoothing, SmoothingSpline};

use thiserror::Error;

/// Why a filter or spline could not be computed. Every variant names the offending quantity.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FilterError {
    /// The signal is too short for the operation.
    #[error("{what}: {got} sample(s), at least {needed} needed")]
    TooFewSamples { what: &'static str, needed: usize, got: usize },
    /// Two slices that must pair up have different lengths.
    #[error("{what}: {left} value(s) against {right}")]
    LengthMismatch { what: &'static str, left: usize, right: usize },
    /// A NaN or infinity in the input.
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite { what: &'static str, index: usize, value: f64 },
    /// The independent variable (time, knots) must increase strictly.
    #[error("{what} does not increase strictly at sample {index} ({previous} then {value})")]
    NotIncreasing { what: &'static str, index: usize, previous: f64, value: f64 },
    /// A filter that needs uniform sampling got a non-uniform time column.
    #[error(
        "time is not uniformly sampled: interval {index} is {dt} s but the mean interval is {mean} s \
         (relative tolerance {tolerance})"
    )]
    NonUniformSampling { index: usize, dt: f64, mean: f64, tolerance: f64 },
    /// The sample interval is zero, negative or not finite.
    #[error("sample interval {dt} s is not a positive finite number")]
    BadSampleInterval { dt: f64 },
    /// The cutoff frequency is zero, negative or not finite.
    #[error("cutoff frequency {cutoff_hz} Hz is not a positive finite number")]
    CutoffNotPositive { cutoff_hz: f64 },
    /// The cutoff frequency is at or above half the sampling frequency.
    #[error("cutoff frequency {cutoff_hz} Hz is not below the Nyquist frequency {nyquist_hz} Hz")]
    CutoffAboveNyquist { cutoff_hz: f64, nyquist_hz: f64 },
    /// The Butterworth order is outside 1..=max.
    #[error("Butterworth order {order} is not supported (1..={max})")]
    BadOrder { order: usize, max: usize },
    /// The spline degree is not one of 1, 3, 5, 7.
    #[error("spline degree {degree} is not supported (odd, 1..=7)")]
    BadSplineDegree { degree: usize },
    /// Padding needs more samples than there are (reflection uses samples 1..=pad from each end).
    #[error("padding by {pad} sample(s) needs at least {} samples, the signal has {len}", pad + 1)]
    PadTooLong { pad: usize, len: usize },
    /// A smoothing parameter, error variance or gain that is negative, zero where it may not be,
    /// or not finite.
    #[error("{what} = {value} is out of range ({expected})")]
    BadParameter { what: &'static str, value: f64, expected: &'static str },
    /// A data weight that is not positive and finite.
    #[error("weight[{index}] = {value} is not a positive finite number")]
    BadWeight { index: usize, value: f64 },
    /// A linear system turned out singular (or not positive definite) during factorisation.
    #[error("{what}: the linear system is singular or not positive definite at row {row}")]
    Singular { what: &'static str, row: usize },
}

/// How [`smooth_and_differentiate`] processes the samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// What OpenSim's InverseDynamicsTool does with `lowpass_cutoff_frequency_for_coordinates`
    /// (see [`opensim`] for the source facts): pad by ⌊n/2⌋ samples at each end with
    /// [`opensim_pad`] (odd reflection), resample on the minimum time step with an interpolating
    /// natural quintic spline if the time column is not uniform to machine precision, low-pass
    /// with [`opensim_lowpass_iir`] (3rd-order Butterworth, forward then backward, so 6th order and
    /// zero lag overall, amplitude 0.5 at the cutoff), then fit an interpolating natural quintic
    /// spline (GCVSPL with error variance 0) and differentiate it analytically. Values and
    /// derivatives are evaluated at the input times. Time need not be uniform.
    OpenSimId,
    /// Butterworth low-pass of the given order applied forward and backward ([`filtfilt`], so
    /// order 2·`order`, zero lag, amplitude 0.5 at the cutoff) with the given end padding, then an
    /// interpolating natural cubic spline through the filtered samples, differentiated
    /// analytically. Time must be uniform to a relative 1e-4 ([`uniform_interval`]).
    ButterworthCubic { order: usize, padding: Padding },
}

/// `(x_f, ẋ_f, ẍ_f)`: filtered values and their first and second time derivatives, one per input
/// sample.
pub type Smoothed = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Low-pass `x(time)` at `cutoff_hz` and return `(x_f, ẋ_f, ẍ_f)` at the input times.
///
/// See [`Method`] for the two processing chains. The derivatives are those of the fitted spline:
/// for [`Method::OpenSimId`] a quintic (C⁴, so ẍ is C²), for [`Method::ButterworthCubic`] a cubic
/// (C², so ẍ is piecewise linear and continuous).
pub fn smooth_and_differentiate(
    time: &[f64],
    x: &[f64],
    cutoff_hz: f64,
    method: Method,
) -> Result<Smoothed, FilterError> {
    check_same_len("time and x", time, x)?;
    let spline = match method {
        Method::OpenSimId => OpenSimIdProcessing::new(time, Some(cutoff_hz))?.spline(x)?,
        Method::ButterworthCubic { order, padding } => {
            check_finite("x", x)?;
            let dt = uniform_interval(time, UNIFORM_TOLERANCE)?;
            let filter = Butterworth::lowpass(order, cutoff_hz, dt)?;
            let xf = filter.filtfilt(x, padding)?;
            SmoothingSpline::interpolate(time, &xf, 3)?
        }
    };
    let mut out = (vec![0.0; time.len()], vec![0.0; time.len()], vec![0.0; time.len()]);
    spline.eval_into(time, 0, &mut out.0)?;
    spline.eval_into(time, 1, &mut out.1)?;
    spline.eval_into(time, 2, &mut out.2)?;
    Ok(out)
}

/// Relative tolerance on the sample intervals used by [`Method::ButterworthCubic`]: OpenSim files
/// print time with 8 decimals, which at 60 Hz gives intervals differing by 6·10⁻⁷ relative.
pub const UNIFORM_TOLERANCE: f64 = 1e-4;

/// The mean sample interval of `time`, after checking that it is finite, strictly increasing and
/// uniform: every interval within `rel_tol`·mean of the mean.
pub fn uniform_interval(time: &[f64], rel_tol: f64) -> Result<f64, FilterError> {
    if time.len() < 2 {
        return Err(FilterError::TooFewSamples { what: "time", needed: 2, got: time.len() });
    }
    check_finite("time", time)?;
    check_increasing("time", time)?;
    let n = time.len();
    let mean = (time[n - 1] - time[0]) / (n - 1) as f64;
    for (i, w) in time.windows(2).enumerate() {
        let dt = w[1] - w[0];
        if (dt - mean).abs() > rel_tol * mean {
            return Err(FilterError::NonUniformSampling { index: i, dt, mean, tolerance: rel_tol });
        }
    }
    Ok(mean)
}

pub(crate) fn check_finite(what: &'static str, x: &[f64]) -> Result<(), FilterError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(FilterError::NonFinite { what, index, value: x[index] }),
        None => Ok(()),
    }
}

#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(b > a)` also rejects NaN
pub(crate) fn check_increasing(what: &'static str, x: &[f64]) -> Result<(), FilterError> {
    for (i, w) in x.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(FilterError::NotIncreasing { what, index: i + 1, previous: w[0], value: w[1] });
        }
    }
    Ok(())
}

pub(crate) fn check_same_len(what: &'static str, a: &[f64], b: &[f64]) -> Result<(), FilterError> {
    if a.len() != b.len() {
        return Err(FilterError::LengthMismatch { what, left: a.len(), right: b.len() });
    }
    Ok(())
}

pub(crate) fn check_dt(dt: f64) -> Result<(), FilterError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(FilterError::BadSampleInterval { dt });
    }
    Ok(())
}

/// Cutoff in (0, Nyquist) for sample interval `dt` (already checked).
pub(crate) fn check_cutoff(cutoff_hz: f64, dt: f64) -> Result<(), FilterError> {
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0) {
        return Err(FilterError::CutoffNotPositive { cutoff_hz });
    }
    let nyquist_hz = 0.5 / dt;
    if cutoff_hz >= nyquist_hz {
        return Err(FilterError::CutoffAboveNyquist { cutoff_hz, nyquist_hz });
    }
    Ok(())
}
