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
//!    quintic *interpolating* spline to within ~10⁻¹⁵ relative. [`Smoothing::Interpolate`] with
//!    degree 5 reproduces that.
//! 5. The tool reports at the processed storage's times between the first index with time ≤ the
//!    requested start and the last with time ≤ the requested end (`Storage::findIndex`), clipped to
//!    the storage's (padded) time span: [`OpenSimIdProcessing::report_times`].
//!
//! Not reproduced: `Storage::resample` caps the number of samples at `MAX_RESAMPLE_SIZE`
//! (irrelevant at gait lengths); OpenSim's clamping of a cutoff ≥ Nyquist to 0.49·fs (an error
//! here).

use super::butterworth::{opensim_lowpass_iir, opensim_pad};
use super::spline::SmoothingSpline;
use super::{check_cutoff, check_finite, check_increasing, check_same_len, FilterError};

/// OpenSim's spline degree for coordinates in the ID tool (`GCVSplineSet(5, …)`).
pub const OPENSIM_SPLINE_DEGREE: usize = 5;

/// The time grid OpenSim's InverseDynamicsTool processes a coordinate file on, built once from
/// the time column and the cutoff; [`spline`](Self::spline) then processes each column.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimIdProcessing {
    /// The input time column (length N).
    input_time: Vec<f64>,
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
    /// Validate `time` (finite, strictly increasing, ≥ 6 samples) and `cutoff_hz` (`None` or in
    /// (0, Nyquist of the minimum step)) and build the grid.
    pub fn new(time: &[f64], cutoff_hz: Option<f64>) -> Result<Self, FilterError> {
        let n = time.len();
        let needed = 2 * OPENSIM_SPLINE_DEGREE.div_ceil(2);
        if n < needed {
            return Err(FilterError::TooFewSamples { what: "OpenSim ID coordinates", needed, got: n });
        }
        check_finite("time", time)?;
        check_increasing("time", time)?;
        let Some(fc) = cutoff_hz else {
            let dt = min_step(time);
            return Ok(Self {
                input_time: time.to_vec(),
                cutoff_hz,
                pad: 0,
                padded_time: time.to_vec(),
                dt,
                resampled: false,
                time: time.to_vec(),
            });
        };
        let pad = n / 2;
        let padded_time = opensim_pad(time, pad)?;
        check_increasing("padded time", &padded_time)?;
        let np = padded_time.len();
        let dt = min_step(&padded_time);
        check_cutoff(fc, dt)?;
        let (first, last) = (padded_time[0], padded_time[np - 1]);
        let avg = (last - first) / (np - 1) as f64;
        let resampled = avg - dt > f64::EPSILON;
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
        Ok(Self { input_time: time.to_vec(), cutoff_hz, pad, padded_time, dt, resampled, time: grid })
    }

    /// The input time column.
    pub fn input_time(&self) -> &[f64] {
        &self.input_time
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
        let Some(fc) = self.cutoff_hz else {
            return Ok(columns.iter().map(|x| x.to_vec()).collect());
        };
        let padded: Vec<Vec<f64>> = columns.iter().map(|x| opensim_pad(x, self.pad)).collect::<Result<_, _>>()?;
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

fn min_step(t: &[f64]) -> f64 {
    t.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min)
}
