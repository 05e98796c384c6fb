//! The coordinate processing of OpenSim's InverseDynamicsTool, reproduced step by step.
//!
//! Source facts (opensim-core master: `OpenSim/Tools/InverseDynamicsTool.cpp`,
//! `OpenSim/Common/Storage.cpp`, `Signal.cpp`, `GCVSplineSet.cpp`, `GCVSpline.cpp`; Simbody
//! `SimTKmath/Geometry/include/simmath/internal/SplineFitter.h`, `src/gcvspl.cpp`):
//!
//! 1. `InverseDynamicsTool::run`: if `lowpass_cutoff_frequency_for_coordinates ≥ 0`, then
//!    `_coordinateValues->pad(_coordinateValues->getSize()/2)` and
//!    `_coordinateValues->lowpassIIR(cutoff)`; then degrees → radians (linear, so it commutes);
//!    then `GCVSplineSet coordSplines(5, _coordinateValues)` on the padded, filtered storage; the
//!    generalized coordinates, speeds and accelerations are the splines' values and first and
//!    second derivatives. A negative cutoff skips padding and filtering (the splines are fitted
//!    to the raw samples).
//! 2. `Storage::pad(n)` pads the *time column* and every data column with `Signal::Pad`
//!    (odd reflection about the end samples, [`opensim_pad`]), n = ⌊N/2⌋ (integer division).
//! 3. `Storage::lowpassIIR(fc)`: `dtmin = getMinTimeStep()` (smallest difference of consecutive
//!    times), `avgDt = (t_last − t_first)/(size − 1)`; if `avgDt − dtmin > SimTK::Eps`
//!    (2.2·10⁻¹⁶) the storage is first resampled with `resample(dtmin, 5)`: a
//!    `GCVSplineSet(5, this)` (error variance 0) evaluated by `constructStorage(0, dtmin)` at
//!    t = t_first, t_first + dtmin, … (accumulated by repeated addition) while t ≤ t_last. Then each
//!    column goes through `Signal::LowpassIIR(dtmin, fc, …)` ([`opensim_lowpass_iir`]: 3rd-order
//!    Butterworth, forward then backward, first three samples of each pass copied).
//!    `Storage::resample` caps the grid at `MAX_RESAMPLE_SIZE` = 100 000 intervals: where
//!    `(t_last − t_first)/dtmin` exceeds it, it resamples (and filters) at `(t_last −
//!    t_first)/100 000` instead, with a warning ([`OPENSIM_MAX_RESAMPLE_SIZE`]). Without the
//!    cap, an integrator's output (RRA's and CMC's `Kinematics_q.sto`: report times with the
//!    steps in between) would ask for 10¹³ samples where a step ends 10⁻¹³ s from a report
//!    time (subject01's RRA). Such repeats of an instant are dropped first ([`SAME_INSTANT`],
//!    [`OpenSimIdProcessing::repeated_instants`]), so `lowpassIIR`'s `dtmin < SimTK::Eps`
//!    branch (log an error, leave the data unfiltered) cannot occur.
//!    Time printed with 8 decimals (as in `subject01_walk1_ik.mot`: 0.50000000, 0.51666667, …)
//!    is *not* uniform to 2.2·10⁻¹⁶, so the resampling does happen: dtmin = 0.01666666, and
//!    OpenSim's ID output times are t_first + k·dtmin (e.g. 0.39999934, 0.41666600, … for the
//!    example's 0.4–1.6 s range) rather than the input times.
//! 4. `GCVSplineSet(degree, storage, errorVariance = 0.0)` builds one `GCVSpline(5, …, 0.0)` per
//!    column; `GCVSpline::createSimTKFunction` calls
//!    `SimTK::SplineFitter::fitFromErrorVariance(5, x, y, 0.0)`, i.e. Woltring's GCVSPL with
//!    half order m = 3, unit weights, mode 3 ("known error variance"), VAL = 0. The mode-3
//!    criterion is `RSS/n − VAL·(2·tr(I−A)/n − 1)` = `RSS/n`, which decreases with p, so GCVSPL
//!    keeps halving p until its lower clamp p·el < 10⁻¹⁵ and fits with p = 10⁻¹⁵/el: the natural
//!    quintic *interpolating* spline to within ~10⁻¹⁵ relative. [`Smoothing::Interpolate`](crate::filter::Smoothing::Interpolate) with
//!    degree 5 reproduces that.
//! 5. The tool reports at the processed storage's times between the first index with time ≤ the
//!    requested start and the last with time ≤ the requested end (`Storage::findIndex`), clipped to
//!    the storage's (padded) time span: [`OpenSimIdProcessing::report_times`].
//!
//! Not reproduced: OpenSim's clamping of a cutoff ≥ Nyquist to 0.49·fs (an error here).

use super::butterworth::{opensim_lowpass_iir, opensim_pad};
use super::spline::SmoothingSpline;
use super::{check_cutoff, check_finite, check_increasing, check_same_len, FilterError};

/// OpenSim's spline degree for coordinates in the ID tool (`GCVSplineSet(5, …)`).
pub const OPENSIM_SPLINE_DEGREE: usize = 5;

/// `Storage::MAX_RESAMPLE_SIZE`: the most intervals `Storage::resample` spans the storage with.
pub const OPENSIM_MAX_RESAMPLE_SIZE: usize = 100_000;

/// The time grid OpenSim's InverseDynamicsTool processes a coordinate file on, built once from
/// the time column and the cutoff; [`spline`](Self::spline) then processes each column.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimIdProcessing {
    /// The input time column (length N).
    input_time: Vec<f64>,
    /// The input samples processed: all but those less than [`SAME_INSTANT`] after the
    /// previous one kept.
    kept: Vec<usize>,
    /// Low-pass cutoff (Hz); `None` = OpenSim's negative cutoff (no padding, no filtering).
    cutoff_hz: Option<f64>,
    /// Samples padded at each end: ⌊N/2⌋, or 0 without filtering.
    pad: usize,
    /// The padded time column (N + 2·pad), `Signal::Pad` applied to time.
    padded_time: Vec<f64>,
    /// Minimum time step of the padded column (the IIR filter's T).
    dt: f64,
    /// Whether `Storage::lowpassIIR` resamples (padded time not uniform to `f64::EPSILON`).
    resampled: bool,
    /// The processing grid: the resampled times, or the padded times when not resampled, or the
    /// input times without filtering. The final spline's knots.
    time: Vec<f64>,
}

impl OpenSimIdProcessing {
    /// Validate `time` (finite, strictly increasing, ≥ 6 distinct instants) and `cutoff_hz`
    /// (`None` or in (0, Nyquist of the grid's step)) and build the grid, on the samples left
    /// after dropping repeats of an instant ([`OpenSimIdProcessing::repeated_instants`]).
    pub fn new(time: &[f64], cutoff_hz: Option<f64>) -> Result<Self, FilterError> {
        check_finite("time", time)?;
        check_increasing("time", time)?;
        let kept = distinct_instants(time);
        let used: Vec<f64> = kept.iter().map(|&i| time[i]).collect();
        let n = used.len();
        let needed = 2 * OPENSIM_SPLINE_DEGREE.div_ceil(2);
        if n < needed {
            return Err(FilterError::TooFewSamples { what: "OpenSim ID coordinates", needed, got: n });
        }
        let Some(fc) = cutoff_hz else {
            let dt = min_step(&used);
            return Ok(Self {
                input_time: time.to_vec(),
                kept,
                cutoff_hz,
                pad: 0,
                padded_time: used.clone(),
                dt,
                resampled: false,
                time: used,
            });
        };
        let pad = n / 2;
        let padded_time = opensim_pad(&used, pad)?;
        check_increasing("padded time", &padded_time)?;
        let np = padded_time.len();
        let dt_min = min_step(&padded_time);
        let (first, last) = (padded_time[0], padded_time[np - 1]);
        let avg = (last - first) / (np - 1) as f64;
        let resampled = avg - dt_min > f64::EPSILON;
        let cap = OPENSIM_MAX_RESAMPLE_SIZE as f64;
        let dt = if resampled && (last - first) / dt_min > cap { (last - first) / cap } else { dt_min };
        check_cutoff(fc, dt)?;
        let grid = if resampled {
            // GCVSplineSet::constructStorage(0, dtmin): x = first; while x ≤ last { push; x += dt }
            let mut g = Vec::with_capacity(np + 1);
            let mut t = first;
            while t <= last {
                g.push(t);
                if t < last {
                    t += dt;
                } else {
                    break;
                }
            }
            g
        } else {
            padded_time.clone()
        };
        Ok(Self { input_time: time.to_vec(), kept, cutoff_hz, pad, padded_time, dt, resampled, time: grid })
    }

    /// The input time column.
    pub fn input_time(&self) -> &[f64] {
        &self.input_time
    }

    /// The input samples dropped as repeats of the instant before them (less than
    /// [`SAME_INSTANT`] later), ascending.
    pub fn repeated_instants(&self) -> Vec<usize> {
        (0..self.input_time.len()).filter(|i| self.kept.binary_search(i).is_err()).collect()
    }

    /// Samples padded at each end.
    pub fn pad(&self) -> usize {
        self.pad
    }

    /// The padded time column.
    pub fn padded_time(&self) -> &[f64] {
        &self.padded_time
    }

    /// Sample interval the IIR filter uses (minimum step of the padded time column).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether OpenSim would resample before filtering.
    pub fn resampled(&self) -> bool {
        self.resampled
    }

    /// The processing grid (the final spline's knots).
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// The filtered samples of `x` on [`time`](Self::time) (before the final spline):
    /// pad → (resample) → LowpassIIR. Without a cutoff, `x` itself.
    pub fn filtered(&self, x: &[f64]) -> Result<Vec<f64>, FilterError> {
        Ok(self.filtered_many(&[x])?.remove(0))
    }

    /// [`filtered`](Self::filtered) for several columns (one band elimination for all the
    /// resampling splines).
    fn filtered_many(&self, columns: &[&[f64]]) -> Result<Vec<Vec<f64>>, FilterError> {
        for x in columns {
            check_same_len("time and x", &self.input_time, x)?;
            check_finite("x", x)?;
        }
        let used: Vec<Vec<f64>> = columns.iter().map(|x| self.kept.iter().map(|&i| x[i]).collect()).collect();
        let Some(fc) = self.cutoff_hz else {
            return Ok(used);
        };
        let padded: Vec<Vec<f64>> = used.iter().map(|x| opensim_pad(x, self.pad)).collect::<Result<_, _>>()?;
        let resampled = if self.resampled {
            let refs: Vec<&[f64]> = padded.iter().map(|x| x.as_slice()).collect();
            SmoothingSpline::interpolate_many(&self.padded_time, &refs, OPENSIM_SPLINE_DEGREE)?
                .iter()
                .map(|s| s.eval_many(&self.time, 0))
                .collect()
        } else {
            padded
        };
        resampled.iter().map(|x| opensim_lowpass_iir(self.dt, fc, x)).collect()
    }

    /// The coordinate function OpenSim's ID differentiates: the natural quintic interpolating
    /// spline through [`filtered`](Self::filtered) on [`time`](Self::time). Evaluate with
    /// derivative order 0, 1, 2 for q, q̇, q̈.
    pub fn spline(&self, x: &[f64]) -> Result<SmoothingSpline, FilterError> {
        Ok(self.splines(&[x])?.remove(0))
    }

    /// [`spline`](Self::spline) for several columns at once (one band elimination for all).
    pub fn splines(&self, columns: &[&[f64]]) -> Result<Vec<SmoothingSpline>, FilterError> {
        let filtered = self.filtered_many(columns)?;
        let refs: Vec<&[f64]> = filtered.iter().map(|v| v.as_slice()).collect();
        SmoothingSpline::interpolate_many(&self.time, &refs, OPENSIM_SPLINE_DEGREE)
    }

    /// The times at which OpenSim's ID reports for a requested `[t_start, t_end]`: the grid
    /// points from `findIndex(max(t_start, t₀))` to `findIndex(min(t_end, t_last))`, where
    /// `findIndex(t)` is the last grid index with time ≤ t (0 if none).
    pub fn report_times(&self, t_start: f64, t_end: f64) -> Vec<f64> {
        let g = &self.time;
        let (first, last) = (g[0], g[g.len() - 1]);
        let find = |t: f64| g.partition_point(|&gi| gi <= t).saturating_sub(1);
        let i0 = find(t_start.max(first));
        let i1 = find(t_end.min(last));
        if i1 < i0 {
            return Vec::new();
        }
        g[i0..=i1].to_vec()
    }
}

/// Samples closer than this to the previous one are the same instant \[s\]: an integrator's output
/// (OpenSim's RRA and CMC `Kinematics_q.sto`) writes its report times and its own steps, and a step
/// can end 10⁻¹³ s from a report time. OpenSim splines through both (its GCVSPL fit is not
/// exactly interpolating); an interpolating quintic through knots 10⁻¹³ s apart is singular.
/// Motion capture and simulations sample at well under 1 GHz.
pub const SAME_INSTANT: f64 = 1e-9;

/// The indices of `t` (increasing) that start a new instant: the first sample, then each one at
/// least [`SAME_INSTANT`] after the last index kept.
fn distinct_instants(t: &[f64]) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::with_capacity(t.len());
    for (i, &ti) in t.iter().enumerate() {
        if kept.last().is_none_or(|&k| ti - t[k] >= SAME_INSTANT) {
            kept.push(i);
        }
    }
    kept
}

fn min_step(t: &[f64]) -> f64 {
    t.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min)
}
