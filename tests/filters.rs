//! Signal processing (`osc::io::filter`): Butterworth design and zero-lag filtering, OpenSim's IIR
//! filter and padding, natural interpolating/smoothing splines (cubic, quintic, GCV), the
//! OpenSim-ID processing chain, and every error one by one. With the shared data present, also a
//! smoke test on `subject01_walk1_ik.mot` and a check of OpenSim's resampled ID time grid.

use osc::io::filter::opensim::OpenSimIdProcessing;
use osc::io::filter::{
    filtfilt, opensim_lowpass_iir, opensim_lowpass_iir_coefficients, opensim_pad, smooth_and_differentiate,
    smoothing_parameter_for_cutoff, uniform_interval, Butterworth, FilterError, Method, Padding, Smoothing,
    SmoothingSpline,
};
use std::f64::consts::PI;
use std::path::PathBuf;

fn grid(n: usize, dt: f64, t0: f64) -> Vec<f64> {
    (0..n).map(|i| t0 + i as f64 * dt).collect()
}

fn sine(t: &[f64], f_hz: f64, phase: f64) -> Vec<f64> {
    t.iter().map(|&ti| (2.0 * PI * f_hz * ti + phase).sin()).collect()
}

/// Amplitude of a sinusoid of known frequency over samples [lo, hi), by least squares on sin/cos.
fn amplitude(t: &[f64], y: &[f64], f_hz: f64, lo: usize, hi: usize) -> f64 {
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in lo..hi {
        let (s, c) = (2.0 * PI * f_hz * t[i]).sin_cos();
        ss += s * s;
        cc += c * c;
        sc += s * c;
        ys += y[i] * s;
        yc += y[i] * c;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    a.hypot(b)
}

/// Time of the maximum of y near sample i (parabola through three samples).
fn peak_time(t: &[f64], y: &[f64], lo: usize, hi: usize) -> f64 {
    let i = (lo..hi).max_by(|&a, &b| y[a].partial_cmp(&y[b]).unwrap()).unwrap();
    let (ym, y0, yp) = (y[i - 1], y[i], y[i + 1]);
    let off = 0.5 * (ym - yp) / (ym - 2.0 * y0 + yp);
    t[i] + off * (t[i + 1] - t[i])
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

// ------------------------------------------------------------------------------------------
// Butterworth design
// ------------------------------------------------------------------------------------------

#[test]
fn butterworth_is_minus_3db_at_cutoff_and_unity_at_dc() {
    for order in 1..=8 {
        for &(fc, dt) in &[(6.0, 1.0 / 60.0), (10.0, 1.0 / 1000.0), (20.0, 1.0 / 100.0), (0.3, 0.01)] {
            let f = Butterworth::lowpass(order, fc, dt).unwrap();
            let g = f.magnitude(fc);
            assert!((g - 0.5f64.sqrt()).abs() < 1e-12, "order {order} fc {fc}: |H(fc)| = {g}");
            // DC: 1 up to the rounding of 1 + a₁ + a₂ ~ Ω² (relative 1e-12 at fcΔt = 0.003).
            assert!((f.magnitude(0.0) - 1.0).abs() < 1e-10);
            for s in f.sections() {
                assert!((s.dc_gain() - 1.0).abs() < 1e-10);
            }
            // Monotone decreasing magnitude, and the analog-prototype shape after pre-warping:
            // |H(f)|² = 1/(1 + (tan(πfΔt)/tan(πf_cΔt))^(2n)).
            for k in 1..10 {
                let fk = 0.049 * k as f64 / dt;
                let r = (PI * fk * dt).tan() / (PI * fc * dt).tan();
                let want = 1.0 / (1.0 + r.powi(2 * order as i32)).sqrt();
                assert!((f.magnitude(fk) - want).abs() < 1e-10, "order {order}: shape at {fk} Hz");
            }
            let (b, a) = f.to_ba();
            assert_eq!((b.len(), a.len()), (order + 1, order + 1));
            // (b, a) lose precision at low fc·Δt and high order (Σa ~ Ω^n): why sections are kept.
            if order <= 4 && fc * dt > 0.05 {
                assert!((b.iter().sum::<f64>() / a.iter().sum::<f64>() - 1.0).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn opensim_iir_coefficients_are_the_third_order_butterworth() {
    for &(fc, dt) in &[(6.0, 1.0 / 60.0), (6.0, 0.01666666), (15.0, 1.0 / 600.0)] {
        let (num, den) = opensim_lowpass_iir_coefficients(dt, fc).unwrap();
        let (b, a) = Butterworth::lowpass(3, fc, dt).unwrap().to_ba();
        for k in 0..4 {
            assert!((num[k] - b[k]).abs() < 1e-13, "num[{k}] {} vs {}", num[k], b[k]);
            assert!((den[k] - a[k]).abs() < 1e-13, "den[{k}] {} vs {}", den[k], a[k]);
        }
    }
}

// ------------------------------------------------------------------------------------------
// Zero-lag filtering
// ------------------------------------------------------------------------------------------

#[test]
fn filtfilt_halves_the_amplitude_at_the_cutoff() {
    let dt = 1.0 / 200.0;
    let t = grid(4000, dt, 0.0);
    for order in [2, 3, 4] {
        let fc = 6.0;
        let y = filtfilt(&sine(&t, fc, 0.3), dt, fc, order, Padding::Default).unwrap();
        let a = amplitude(&t, &y, fc, 500, 3500);
        assert!((a - 0.5).abs() < 2e-3, "order {order}: amplitude {a} at the cutoff");
    }
    // OpenSim's IIR, forward and backward: also 0.5 at the cutoff.
    let y = opensim_lowpass_iir(dt, 6.0, &sine(&t, 6.0, 0.3)).unwrap();
    let a = amplitude(&t, &y, 6.0, 500, 3500);
    assert!((a - 0.5).abs() < 2e-3, "OpenSim IIR amplitude {a} at the cutoff");
}

#[test]
fn dc_gain_is_one() {
    let x = vec![3.25; 300];
    let dt = 0.01;
    for padding in [Padding::None, Padding::Default, Padding::Odd(50), Padding::Even(10)] {
        let y = filtfilt(&x, dt, 5.0, 4, padding).unwrap();
        assert!(max_abs_diff(&x, &y) < 1e-12, "{padding:?}");
    }
    let y = opensim_lowpass_iir(dt, 5.0, &x).unwrap();
    assert!(max_abs_diff(&x, &y) < 1e-12);
    let y = Butterworth::lowpass(2, 5.0, dt).unwrap().filter(&x).unwrap();
    assert!(max_abs_diff(&x, &y) < 1e-12, "steady-state initial conditions");
}

#[test]
fn zero_phase_lag_on_a_slow_sine() {
    let dt = 0.01;
    let t = grid(600, dt, 0.0);
    let x = sine(&t, 1.0, 0.0); // peaks at 0.25 + k s
    let want = 2.25;
    let (lo, hi) = (200, 260);
    let ff = filtfilt(&x, dt, 6.0, 4, Padding::Default).unwrap();
    let os = opensim_lowpass_iir(dt, 6.0, &x).unwrap();
    let causal = Butterworth::lowpass(4, 6.0, dt).unwrap().filter(&x).unwrap();
    assert!((peak_time(&t, &ff, lo, hi) - want).abs() < 2e-4, "filtfilt peak at {}", peak_time(&t, &ff, lo, hi));
    assert!((peak_time(&t, &os, lo, hi) - want).abs() < 2e-4, "OpenSim IIR peak at {}", peak_time(&t, &os, lo, hi));
    let lag = peak_time(&t, &causal, lo, hi) - want;
    assert!(lag > 0.02, "a single pass lags (group delay), got {lag}");
}

#[test]
fn high_frequency_component_is_attenuated() {
    let dt = 0.01;
    let t = grid(2000, dt, 0.0);
    let slow = sine(&t, 1.0, 0.0);
    let fast = sine(&t, 20.0, 0.7);
    let x: Vec<f64> = slow.iter().zip(&fast).map(|(a, b)| a + 0.5 * b).collect();
    let f = Butterworth::lowpass(2, 6.0, dt).unwrap();
    let y = f.filtfilt(&x, Padding::Default).unwrap();
    let a20 = amplitude(&t, &y, 20.0, 200, 1800);
    let want = 0.5 * f.magnitude(20.0).powi(2);
    assert!((a20 - want).abs() < 1e-4, "20 Hz amplitude {a20}, predicted {want}");
    assert!(a20 < 0.5 * 0.02);
    let a1 = amplitude(&t, &y, 1.0, 200, 1800);
    assert!((a1 - f.magnitude(1.0).powi(2)).abs() < 1e-4 && a1 > 0.999);
}

#[test]
fn padded_ends_do_not_ring_on_a_ramp() {
    let dt = 0.01;
    let t = grid(300, dt, 0.0);
    let x: Vec<f64> = t.iter().map(|&ti| 2.0 + 3.0 * ti).collect();
    let f = Butterworth::lowpass(4, 6.0, dt).unwrap();
    let padded = f.filtfilt(&x, Padding::Default).unwrap();
    let unpadded = f.filtfilt(&x, Padding::None).unwrap();
    let even = f.filtfilt(&x, Padding::Even(15)).unwrap();
    let e_pad = max_abs_diff(&x, &padded);
    let e_none = max_abs_diff(&x, &unpadded);
    let e_even = max_abs_diff(&x, &even);
    // An odd extension of a ramp is the same ramp, so only the start transient of the
    // constant-input initial state remains, decaying over the 15 padded samples; a longer odd
    // pad removes it.
    assert!(e_pad < 1e-2, "odd padding: max error {e_pad}");
    let long = f.filtfilt(&x, Padding::Odd(100)).unwrap();
    assert!(max_abs_diff(&x, &long) < 1e-6, "odd padding by 100: {}", max_abs_diff(&x, &long));
    assert!(e_none > 10.0 * e_pad, "no padding rings more: {e_none} vs {e_pad}");
    assert!(e_even > e_pad, "even padding bends a ramp at the ends: {e_even}");
    // OpenSim's own chain: pad by N/2 then the IIR; the ramp survives in the middle part.
    let xp = opensim_pad(&x, x.len() / 2).unwrap();
    let yp = opensim_lowpass_iir(dt, 6.0, &xp).unwrap();
    let y = &yp[x.len() / 2..x.len() / 2 + x.len()];
    assert!(max_abs_diff(&x, y) < 1e-9, "OpenSim pad + IIR on a ramp: {}", max_abs_diff(&x, y));
}

#[test]
fn opensim_pad_reflects_and_negates() {
    let x = [1.0, 2.0, 4.0, 7.0];
    assert_eq!(opensim_pad(&x, 2).unwrap(), vec![-2.0, 0.0, 1.0, 2.0, 4.0, 7.0, 10.0, 12.0]);
    assert_eq!(opensim_pad(&x, 3).unwrap(), vec![-5.0, -2.0, 0.0, 1.0, 2.0, 4.0, 7.0, 10.0, 12.0, 13.0]);
    assert_eq!(opensim_pad(&x, 0).unwrap(), x.to_vec());
    // Time columns extend uniformly.
    let t = grid(11, 0.1, 0.5);
    let tp = opensim_pad(&t, 5).unwrap();
    for (i, w) in tp.windows(2).enumerate() {
        assert!((w[1] - w[0] - 0.1).abs() < 1e-12, "step {i}");
    }
    assert!((tp[0] - 0.0).abs() < 1e-12 && (tp[20] - 2.0).abs() < 1e-12);
}

#[test]
fn opensim_iir_copies_the_first_three_samples_of_each_pass() {
    // The backward pass starts from the forward result's last three samples: the output's last
    // three samples are the forward pass's, and with a constant tail those equal the input.
    let x: Vec<f64> = (0..50).map(|i| if i < 25 { 0.0 } else { 1.0 }).collect();
    let y = opensim_lowpass_iir(0.01, 5.0, &x).unwrap();
    // Forward pass alone with the documented recurrence:
    let (num, den) = opensim_lowpass_iir_coefficients(0.01, 5.0).unwrap();
    let mut fwd = x.clone();
    for i in 3..x.len() {
        fwd[i] = (0..4).map(|k| num[k] * x[i - k]).sum::<f64>() - (1..4).map(|k| den[k] * fwd[i - k]).sum::<f64>();
    }
    for i in 47..50 {
        assert_eq!(y[i], fwd[i]);
    }
}

// ------------------------------------------------------------------------------------------
// Splines
// ------------------------------------------------------------------------------------------

/// Slightly non-uniform knots on [0, 3].
fn knots(n: usize) -> Vec<f64> {
    (0..n).map(|i| 3.0 * i as f64 / (n - 1) as f64 + 0.004 * (1.7 * i as f64).sin()).collect()
}

/// Tolerance for the d-th derivative of an O(1) function on knots h apart: the piecewise
/// polynomial recovers s⁽ᵈ⁾ from O(1) knot data, so rounding grows like C·ε·h⁻ᵈ, with C the size
/// of the Hermite basis's d-th derivative coefficients (≈10³ for the quintic's 4th, more for the
/// heptic).
fn tol(degree: usize, d: usize, h: f64, want: f64) -> f64 {
    let c = if degree == 7 { 3e-10 } else { 3e-13 };
    1e-9 * (1.0 + want.abs()) + c * h.powi(-(d as i32))
}

fn poly(c: &[f64], t: f64, d: usize) -> f64 {
    // d-th derivative of Σ c_k t^k
    let mut v = 0.0;
    for (k, ck) in c.iter().enumerate().skip(d) {
        let f: f64 = ((k - d + 1)..=k).map(|v| v as f64).product();
        v += ck * f * t.powi((k - d) as i32);
    }
    v
}

#[test]
fn natural_splines_reproduce_low_degree_polynomials_everywhere() {
    let x = knots(40);
    for degree in [1usize, 3, 5, 7] {
        let m = degree.div_ceil(2);
        let c: Vec<f64> = [0.7, -1.3, 0.4, 0.25][..m].to_vec();
        let y: Vec<f64> = x.iter().map(|&t| poly(&c, t, 0)).collect();
        let s = SmoothingSpline::interpolate(&x, &y, degree).unwrap();
        for k in 0..200 {
            let t = -0.2 + 3.4 * k as f64 / 199.0; // includes the natural extension outside
            for d in 0..=degree.min(4) {
                let (got, want) = (s.eval(t, d), poly(&c, t, d));
                assert!(
                    (got - want).abs() < tol(degree, d, 3.0 / 39.0, want),
                    "degree {degree} d {d} t {t}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn cubic_and_quintic_reproduce_their_degree_in_the_interior() {
    let x = knots(150);
    for (degree, c) in [(3usize, vec![0.5, -1.0, 0.3, 0.2]), (5, vec![0.5, -1.0, 0.3, 0.2, -0.15, 0.04])] {
        let y: Vec<f64> = x.iter().map(|&t| poly(&c, t, 0)).collect();
        let s = SmoothingSpline::interpolate(&x, &y, degree).unwrap();
        // At least 45 knots from either end the natural end conditions have died out.
        for i in 45..105 {
            for t in [x[i], 0.5 * (x[i] + x[i + 1]), 0.3 * x[i] + 0.7 * x[i + 1]] {
                for d in 0..=degree {
                    let (got, want) = (s.eval(t, d), poly(&c, t, d));
                    assert!(
                        (got - want).abs() < tol(degree, d, 3.0 / 149.0, want),
                        "degree {degree} d {d} at {t}: {got} vs {want}"
                    );
                }
            }
        }
        // Interpolation is exact at every knot.
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.eval(*xi, 0) - yi).abs() < 1e-12);
        }
    }
}

#[test]
fn quintic_derivatives_of_a_sine_at_60_hz() {
    let dt = 1.0 / 60.0;
    let t = grid(240, dt, 0.0);
    let w = 2.0 * PI * 1.0;
    let y: Vec<f64> = t.iter().map(|&ti| (w * ti).sin()).collect();
    let s = SmoothingSpline::quintic(&t, &y, Smoothing::Interpolate).unwrap();
    let mut worst = [0.0f64; 3];
    for &ti in &t[40..200] {
        for tt in [ti, ti + 0.5 * dt] {
            let want = [(w * tt).sin(), w * (w * tt).cos(), -w * w * (w * tt).sin()];
            let scale = [1.0, w, w * w];
            for d in 0..3 {
                worst[d] = worst[d].max((s.eval(tt, d) - want[d]).abs() / scale[d]);
            }
        }
    }
    assert!(worst.iter().all(|e| *e < 1e-6), "quintic relative errors (value, 1st, 2nd): {worst:?}");
    // The cubic is O(h²) in the second derivative: (ωh)²/12 ≈ 9e-4 here.
    let c = SmoothingSpline::cubic(&t, &y, Smoothing::Interpolate).unwrap();
    let mut e2 = 0.0f64;
    for &ti in &t[40..200] {
        e2 = e2.max((c.eval(ti, 2) + w * w * (w * ti).sin()).abs() / (w * w));
    }
    assert!(e2 < 1.2e-3 && e2 > 1e-5, "cubic 2nd-derivative relative error {e2}");
}

#[test]
fn smoothing_spline_satisfies_the_jump_condition() {
    // Euler–Lagrange of Σ(y−s)² + p∫(s^(m))²: p(−1)^m [s^(2m−1)](x_i) = y_i − s(x_i).
    let x = knots(60);
    let y: Vec<f64> = x.iter().enumerate().map(|(i, &t)| t.sin() + 0.05 * ((i * 7919) % 13) as f64 / 13.0).collect();
    for degree in [3usize, 5] {
        let m = degree.div_ceil(2) as i32;
        let p = 1e-4;
        let s = SmoothingSpline::fit(&x, &y, degree, Smoothing::Parameter(p)).unwrap();
        for i in 0..x.len() {
            let hl = if i > 0 { x[i] - x[i - 1] } else { 1.0 };
            let hr = if i + 1 < x.len() { x[i + 1] - x[i] } else { 1.0 };
            let right = if i + 1 < x.len() { s.eval(x[i] + 1e-3 * hr, degree) } else { 0.0 };
            let left = if i > 0 { s.eval(x[i] - 1e-3 * hl, degree) } else { 0.0 };
            let lhs = p * (-1f64).powi(m) * (right - left);
            let rhs = y[i] - s.fitted_values()[i];
            assert!((lhs - rhs).abs() < 1e-7 * (1.0 + rhs.abs()) + 1e-9, "degree {degree} knot {i}: {lhs} vs {rhs}");
        }
        // Natural end conditions: s^(j) = 0 at both ends for j = m..2m−2.
        for j in m as usize..=(2 * m - 2) as usize {
            let sc = s.eval(x[5], j).abs() + 1.0;
            assert!(s.eval(x[0], j).abs() < 1e-6 * sc && s.eval(x[x.len() - 1] - 1e-12, j).abs() < 1e-6 * sc);
        }
    }
}

#[test]
fn smoothing_parameter_from_cutoff_gives_half_amplitude() {
    // Woltring: the smoothing spline acts as 1/(1 + pΔtω^(2m)).
    let dt = 0.005;
    let t = grid(1200, dt, 0.0);
    let fc = 2.0;
    for degree in [3usize, 5] {
        let p = smoothing_parameter_for_cutoff(dt, fc, degree, 0.5).unwrap();
        let s = SmoothingSpline::fit(&t, &sine(&t, fc, 0.2), degree, Smoothing::Parameter(p)).unwrap();
        let a = amplitude(&t, s.fitted_values(), fc, 300, 900);
        assert!((a - 0.5).abs() < 0.02, "degree {degree}: amplitude {a} at the equivalent cutoff");
        assert_eq!(s.info().p, p);
    }
}

#[test]
fn gcv_reduces_the_error_of_noisy_data() {
    let dt = 1.0 / 60.0;
    let t = grid(360, dt, 0.0);
    let truth: Vec<f64> = t.iter().map(|&ti| (2.0 * PI * 0.8 * ti).sin() + 0.3 * (2.0 * PI * 1.7 * ti).cos()).collect();
    // Deterministic pseudo-random noise, σ ≈ 0.02.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut noise = || {
        let mut s = 0.0;
        for _ in 0..12 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            s += (state >> 11) as f64 / (1u64 << 53) as f64;
        }
        0.02 * (s - 6.0)
    };
    let y: Vec<f64> = truth.iter().map(|v| v + noise()).collect();
    let rms = |a: &[f64], b: &[f64], lo: usize, hi: usize| {
        ((lo..hi).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>() / (hi - lo) as f64).sqrt()
    };
    let raw = rms(&y, &truth, 0, t.len());
    for degree in [3usize, 5] {
        let s = SmoothingSpline::fit(&t, &y, degree, Smoothing::Gcv).unwrap();
        let info = *s.info();
        let fit = rms(s.fitted_values(), &truth, 0, t.len());
        assert!(fit < 0.5 * raw, "degree {degree}: GCV error {fit} vs raw {raw} ({info:?})");
        assert!(info.p > 0.0 && info.residual_dof > 1.0 && info.residual_dof < t.len() as f64);
        // The error-variance estimate recovers σ² = 4e-4 roughly.
        assert!((info.error_variance / 4e-4 - 1.0).abs() < 0.3, "σ̂² = {}", info.error_variance);
        // GCV is a minimum: nearby fixed p are not better by the GCV criterion.
        for f in [0.3, 3.0] {
            let o = SmoothingSpline::fit(&t, &y, degree, Smoothing::Parameter(info.p * f)).unwrap();
            assert!(o.info().gcv >= info.gcv * (1.0 - 1e-9), "p·{f} has lower GCV");
        }
        // First derivative: much closer to the truth than the interpolant's.
        let dtruth: Vec<f64> = t
            .iter()
            .map(|&ti| {
                2.0 * PI * 0.8 * (2.0 * PI * 0.8 * ti).cos() - 0.3 * 2.0 * PI * 1.7 * (2.0 * PI * 1.7 * ti).sin()
            })
            .collect();
        let interp = SmoothingSpline::fit(&t, &y, degree, Smoothing::Interpolate).unwrap();
        let d_gcv = rms(&s.eval_many(&t, 1), &dtruth, 30, 330);
        let d_int = rms(&interp.eval_many(&t, 1), &dtruth, 30, 330);
        assert!(d_gcv < 0.2 * d_int, "degree {degree}: derivative error {d_gcv} vs interpolant {d_int}");
        // Known variance picks a similar smoothing.
        let v = SmoothingSpline::fit(&t, &y, degree, Smoothing::ErrorVariance(4e-4)).unwrap();
        assert!(rms(v.fitted_values(), &truth, 0, t.len()) < 0.5 * raw);
    }
}

#[test]
fn large_spline_fits_are_fast() {
    // n = 1500 GCV search (~70 banded solves): well under a second even unoptimised.
    let t = grid(1500, 0.01, 0.0);
    let y: Vec<f64> = t.iter().enumerate().map(|(i, &ti)| ti.sin() + 1e-3 * ((i * 37) % 11) as f64).collect();
    let start = std::time::Instant::now();
    let s = SmoothingSpline::quintic(&t, &y, Smoothing::Gcv).unwrap();
    let el = start.elapsed();
    assert!(el.as_secs_f64() < 5.0, "GCV fit took {el:?}");
    assert!(s.eval(7.5, 2).is_finite());
}

// ------------------------------------------------------------------------------------------
// smooth_and_differentiate
// ------------------------------------------------------------------------------------------

#[test]
fn smooth_and_differentiate_recovers_a_slow_signal() {
    let dt = 1.0 / 60.0;
    let t = grid(211, dt, 0.5);
    let w = 2.0 * PI * 0.9;
    let x: Vec<f64> = t.iter().map(|&ti| (w * ti).sin()).collect();
    for method in [Method::OpenSimId, Method::ButterworthCubic { order: 2, padding: Padding::Default }] {
        let (xf, xd, xdd) = smooth_and_differentiate(&t, &x, 6.0, method).unwrap();
        let mut e = [0.0f64; 3];
        for i in 20..191 {
            let ti = t[i];
            e[0] = e[0].max((xf[i] - (w * ti).sin()).abs());
            e[1] = e[1].max((xd[i] - w * (w * ti).cos()).abs() / w);
            e[2] = e[2].max((xdd[i] + w * w * (w * ti).sin()).abs() / (w * w));
        }
        // Passband loss at 0.9 Hz with a 6 Hz cutoff is ~(0.9/6)^6 for a 3rd-order forward-backward.
        assert!(e.iter().all(|v| *v < 5e-3), "{method:?}: relative errors {e:?}");
    }
}

#[test]
fn opensim_processing_resamples_only_non_uniform_time() {
    let exact = grid(100, 0.01, 0.0);
    let p = OpenSimIdProcessing::new(&exact, Some(6.0)).unwrap();
    assert_eq!(p.pad(), 50);
    // 0.01·i is not exact in binary, so even this grid can differ from uniform by > ε …
    let dyadic = grid(100, 1.0 / 64.0, 0.0); // … but a dyadic step is exact.
    let q = OpenSimIdProcessing::new(&dyadic, Some(6.0)).unwrap();
    assert!(!q.resampled());
    assert_eq!(q.time(), q.padded_time());
    // Printed to 8 decimals, 60 Hz time is not uniform: resampled at the minimum step.
    let printed: Vec<f64> = grid(211, 1.0 / 60.0, 0.5).iter().map(|v| (v * 1e8).round() / 1e8).collect();
    let r = OpenSimIdProcessing::new(&printed, Some(6.0)).unwrap();
    assert!(r.resampled());
    assert!((r.dt() - 0.01666666).abs() < 1e-12, "dtmin {}", r.dt());
    assert_eq!(r.padded_time().len(), 211 + 2 * 105);
    assert_eq!(r.time().len(), 421);
    let x: Vec<f64> = printed.iter().map(|&ti| (2.0 * PI * ti).sin()).collect();
    let s = r.spline(&x).unwrap();
    assert_eq!(s.knots(), r.time());
    // Without a cutoff: the raw samples are splined.
    let raw = OpenSimIdProcessing::new(&printed, None).unwrap();
    let s = raw.spline(&x).unwrap();
    assert!((s.eval(printed[100], 0) - x[100]).abs() < 1e-12);
}

#[test]
fn opensim_processing_caps_the_resampling_grid_like_storage_resample() {
    use osc::io::filter::opensim::OPENSIM_MAX_RESAMPLE_SIZE;
    // 1200 s at 100 Hz with one 5 ms step: resampling at dtmin would take 480 000 samples of the
    // padded span; OpenSim's Storage::resample spans it with 100 000 intervals instead.
    let mut t = grid(120_000, 1e-2, 0.0);
    t.insert(501, t[500] + 5e-3);
    let p = OpenSimIdProcessing::new(&t, Some(1.0)).unwrap();
    let span = p.padded_time().last().unwrap() - p.padded_time()[0];
    assert!(p.resampled());
    assert!((p.dt() - span / OPENSIM_MAX_RESAMPLE_SIZE as f64).abs() < 1e-12, "dt {}", p.dt());
    let n = p.time().len();
    assert!((OPENSIM_MAX_RESAMPLE_SIZE..=OPENSIM_MAX_RESAMPLE_SIZE + 2).contains(&n), "{n} grid points");
}

#[test]
fn opensim_processing_drops_repeats_of_an_instant() {
    use osc::io::filter::opensim::SAME_INSTANT;
    // An integrator's output (RRA's Kinematics_q.sto): 1 ms report times with the steps in
    // between, one of them 1.1e-13 s after a report time (subject01's RRA run has one).
    let mut t = grid(1500, 1e-3, 0.5);
    t.insert(101, t[100] + 6.3e-4);
    t.insert(101, t[100] + 1.1e-13);
    let w = 2.0 * PI;
    let x: Vec<f64> = t.iter().map(|&ti| (w * ti).sin()).collect();
    for cutoff in [Some(6.0), None] {
        let p = OpenSimIdProcessing::new(&t, cutoff).unwrap();
        assert_eq!(p.repeated_instants(), vec![101], "{cutoff:?}");
        assert!(p.dt() > SAME_INSTANT && p.time().len() < 10 * t.len(), "{cutoff:?}: dt {}, {} grid points", p.dt(), p.time().len());
        let s = p.spline(&x).unwrap();
        let worst = t[10..t.len() - 10].iter().map(|&ti| (s.eval(ti, 0) - (w * ti).sin()).abs()).fold(0.0, f64::max);
        let slope = t[10..t.len() - 10].iter().map(|&ti| (s.eval(ti, 1) - w * (w * ti).cos()).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-3 && slope < 1e-2 * w, "{cutoff:?}: value off by {worst}, slope by {slope}");
    }
}

// ------------------------------------------------------------------------------------------
// Errors, one by one
// ------------------------------------------------------------------------------------------

#[test]
fn errors_are_typed_and_specific() {
    let t = grid(50, 0.01, 0.0);
    let x = sine(&t, 1.0, 0.0);
    use FilterError as E;
    assert!(matches!(Butterworth::lowpass(0, 5.0, 0.01), Err(E::BadOrder { order: 0, .. })));
    assert!(matches!(Butterworth::lowpass(21, 5.0, 0.01), Err(E::BadOrder { order: 21, .. })));
    assert!(matches!(Butterworth::lowpass(2, 50.0, 0.01), Err(E::CutoffAboveNyquist { .. })));
    assert!(matches!(Butterworth::lowpass(2, 60.0, 0.01), Err(E::CutoffAboveNyquist { .. })));
    assert!(matches!(Butterworth::lowpass(2, 0.0, 0.01), Err(E::CutoffNotPositive { .. })));
    assert!(matches!(Butterworth::lowpass(2, -1.0, 0.01), Err(E::CutoffNotPositive { .. })));
    assert!(matches!(Butterworth::lowpass(2, f64::NAN, 0.01), Err(E::CutoffNotPositive { .. })));
    assert!(matches!(Butterworth::lowpass(2, 5.0, 0.0), Err(E::BadSampleInterval { .. })));
    assert!(matches!(Butterworth::lowpass(2, 5.0, f64::INFINITY), Err(E::BadSampleInterval { .. })));
    let f = Butterworth::lowpass(2, 5.0, 0.01).unwrap();
    assert!(matches!(f.filtfilt(&x, Padding::Odd(50)), Err(E::PadTooLong { pad: 50, len: 50 })));
    assert!(matches!(f.filtfilt(&x, Padding::Even(60)), Err(E::PadTooLong { pad: 60, len: 50 })));
    assert!(matches!(f.filtfilt(&x[..5], Padding::Default), Err(E::PadTooLong { pad: 9, len: 5 })));
    assert!(matches!(f.filtfilt(&[], Padding::None), Err(E::TooFewSamples { .. })));
    let mut bad = x.clone();
    bad[7] = f64::NAN;
    assert!(matches!(f.filtfilt(&bad, Padding::Default), Err(E::NonFinite { index: 7, .. })));
    assert!(matches!(opensim_lowpass_iir(0.01, 5.0, &bad), Err(E::NonFinite { index: 7, .. })));
    assert!(matches!(opensim_lowpass_iir(0.01, 5.0, &x[..3]), Err(E::TooFewSamples { needed: 4, got: 3, .. })));
    assert!(matches!(opensim_lowpass_iir(0.01, 50.0, &x), Err(E::CutoffAboveNyquist { .. })));
    assert!(matches!(opensim_lowpass_iir(-0.01, 5.0, &x), Err(E::BadSampleInterval { .. })));
    assert!(matches!(opensim_pad(&x, 50), Err(E::PadTooLong { pad: 50, len: 50 })));
    assert!(matches!(opensim_pad(&[], 1), Err(E::PadTooLong { .. })));

    // Splines
    assert!(matches!(SmoothingSpline::fit(&t, &x, 4, Smoothing::Interpolate), Err(E::BadSplineDegree { degree: 4 })));
    assert!(matches!(SmoothingSpline::fit(&t, &x, 9, Smoothing::Interpolate), Err(E::BadSplineDegree { degree: 9 })));
    assert!(matches!(
        SmoothingSpline::fit(&t[..5], &x[..5], 5, Smoothing::Gcv),
        Err(E::TooFewSamples { needed: 6, got: 5, .. })
    ));
    assert!(matches!(SmoothingSpline::fit(&t, &x[..49], 5, Smoothing::Gcv), Err(E::LengthMismatch { .. })));
    let mut tt = t.clone();
    tt[10] = tt[9];
    assert!(matches!(SmoothingSpline::fit(&tt, &x, 3, Smoothing::Gcv), Err(E::NotIncreasing { index: 10, .. })));
    tt[10] = f64::INFINITY;
    assert!(matches!(SmoothingSpline::fit(&tt, &x, 3, Smoothing::Gcv), Err(E::NonFinite { index: 10, .. })));
    assert!(matches!(SmoothingSpline::fit(&t, &bad, 3, Smoothing::Gcv), Err(E::NonFinite { index: 7, .. })));
    assert!(matches!(SmoothingSpline::fit(&t, &x, 3, Smoothing::Parameter(-1.0)), Err(E::BadParameter { .. })));
    assert!(matches!(SmoothingSpline::fit(&t, &x, 3, Smoothing::ErrorVariance(f64::NAN)), Err(E::BadParameter { .. })));
    let mut w = vec![1.0; 50];
    w[3] = 0.0;
    assert!(matches!(
        SmoothingSpline::fit_weighted(&t, &x, Some(&w), 3, Smoothing::Gcv),
        Err(E::BadWeight { index: 3, .. })
    ));
    assert!(matches!(smoothing_parameter_for_cutoff(0.01, 5.0, 5, 1.0), Err(E::BadParameter { .. })));
    assert!(matches!(smoothing_parameter_for_cutoff(0.01, 0.0, 5, 0.5), Err(E::CutoffNotPositive { .. })));
    let s = SmoothingSpline::cubic(&t, &x, Smoothing::Interpolate).unwrap();
    let mut out = vec![0.0; 3];
    assert!(matches!(s.eval_into(&t, 0, &mut out), Err(E::LengthMismatch { .. })));
    assert!(s.eval(f64::NAN, 0).is_nan());

    // smooth_and_differentiate and the OpenSim chain
    let m = Method::ButterworthCubic { order: 2, padding: Padding::Default };
    assert!(matches!(smooth_and_differentiate(&t, &x[..40], 5.0, m), Err(E::LengthMismatch { .. })));
    let mut nonuni = t.clone();
    nonuni[20] += 0.003;
    assert!(matches!(smooth_and_differentiate(&nonuni, &x, 5.0, m), Err(E::NonUniformSampling { index: 19, .. })));
    assert!(smooth_and_differentiate(&nonuni, &x, 5.0, Method::OpenSimId).is_ok(), "OpenSim resamples instead");
    assert!(matches!(smooth_and_differentiate(&t, &x, 80.0, Method::OpenSimId), Err(E::CutoffAboveNyquist { .. })));
    assert!(matches!(smooth_and_differentiate(&t, &bad, 5.0, Method::OpenSimId), Err(E::NonFinite { index: 7, .. })));
    assert!(matches!(OpenSimIdProcessing::new(&t[..4], Some(5.0)), Err(E::TooFewSamples { .. })));
    assert!(matches!(uniform_interval(&t[..1], 1e-4), Err(E::TooFewSamples { .. })));
    let p = OpenSimIdProcessing::new(&t, Some(5.0)).unwrap();
    assert!(matches!(p.spline(&x[..10]), Err(E::LengthMismatch { .. })));
    // Messages name the problem.
    let msg = Butterworth::lowpass(2, 50.0, 0.01).unwrap_err().to_string();
    assert!(msg.contains("50") && msg.contains("Nyquist"), "{msg}");
}

// ------------------------------------------------------------------------------------------
// Shared data: subject01_walk1_ik.mot
// ------------------------------------------------------------------------------------------

fn shared_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("OSC_SHARED").filter(|s| !s.is_empty()) {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("shared"),
    };
    dir.is_dir().then_some(dir)
}

/// Column labels and numeric rows of a storage file (whitespace split after `endheader`).
fn read_storage(path: &PathBuf) -> Option<(Vec<String>, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines().skip_while(|l| l.trim() != "endheader").skip(1).filter(|l| !l.trim().is_empty());
    let labels: Vec<String> = lines.next()?.split_whitespace().map(str::to_string).collect();
    let rows = lines.map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect()).collect();
    Some((labels, rows))
}

fn ik_file() -> Option<(Vec<String>, Vec<Vec<f64>>)> {
    let path = shared_dir()?.join("data/opensim-gait2392/subject01_walk1_ik.mot");
    if !path.is_file() {
        eprintln!("SKIPPED: {} not found", path.display());
        return None;
    }
    read_storage(&path)
}

#[test]
fn smoke_opensim_processing_of_knee_angle() {
    let Some((labels, rows)) = ik_file() else { return };
    let col = labels.iter().position(|l| l == "knee_angle_r").expect("knee_angle_r column");
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let q: Vec<f64> = rows.iter().map(|r| r[col].to_radians()).collect();
    assert_eq!(t.len(), 211);
    let (qf, qd, qdd) = smooth_and_differentiate(&t, &q, 6.0, Method::OpenSimId).unwrap();
    assert!(qf.iter().chain(&qd).chain(&qdd).all(|v| v.is_finite()));
    // Filtered angle stays close to the data (6 Hz removes little of a gait knee angle) …
    let dev = max_abs_diff(&q, &qf);
    assert!(dev < 3f64.to_radians(), "max |q − q_f| = {dev} rad");
    // … and is smooth: its second differences are far smaller than the raw ones'.
    let d2 = |v: &[f64]| v.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).powi(2)).sum::<f64>();
    let d4 =
        |v: &[f64]| v.windows(5).map(|w| (w[0] - 4.0 * w[1] + 6.0 * w[2] - 4.0 * w[3] + w[4]).powi(2)).sum::<f64>();
    assert!(d4(&qf) < 0.2 * d4(&q), "fourth differences: filtered {} raw {}", d4(&qf), d4(&q));
    assert!(d2(&qdd) < d2(&q) * 1e6, "q̈ is not noisy");
    // Plausible walking magnitudes: knee speed < 20 rad/s, acceleration < 400 rad/s².
    assert!(qd.iter().all(|v| v.abs() < 20.0) && qdd.iter().all(|v| v.abs() < 400.0));
    // Derivatives agree with finite differences of the filtered angle.
    let dt = 1.0 / 60.0;
    let qd_max = qd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let qdd_max = qdd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 10..200 {
        // Fourth-order central differences (error (ωh)⁴/30 ≈ 0.5% at 6 Hz).
        let fd = (qf[i - 2] - 8.0 * qf[i - 1] + 8.0 * qf[i + 1] - qf[i + 2]) / (12.0 * dt);
        assert!((fd - qd[i]).abs() < 0.01 * qd_max, "q̇ at {i}: {} vs central difference {fd}", qd[i]);
        let fd2 = (-qf[i - 2] + 16.0 * qf[i - 1] - 30.0 * qf[i] + 16.0 * qf[i + 1] - qf[i + 2]) / (12.0 * dt * dt);
        assert!((fd2 - qdd[i]).abs() < 0.03 * qdd_max, "q̈ at {i}: {} vs central difference {fd2}", qdd[i]);
    }
    // Butterworth + cubic gives a similar angle.
    let (bf, ..) =
        smooth_and_differentiate(&t, &q, 6.0, Method::ButterworthCubic { order: 3, padding: Padding::Default })
            .unwrap();
    assert!(max_abs_diff(&bf[20..190], &qf[20..190]) < 0.5f64.to_radians());
}

#[test]
fn opensim_id_time_grid_matches_the_reference_output() {
    let Some((_, rows)) = ik_file() else { return };
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let p = OpenSimIdProcessing::new(&t, Some(6.0)).unwrap();
    assert!(p.resampled());
    let Some(dir) = shared_dir() else { return };
    for (file, t0, t1) in [
        ("opensim_id_subject01_simbody_0.4-1.6s.sto", 0.4, 1.6),
        ("opensim_id_subject01_simbody_0.5-2.0s.sto", 0.5, 2.0),
    ] {
        let path = dir.join("data/opensim-gait2392/reference/id").join(file);
        let Some((_, ref_rows)) = read_storage(&path) else {
            eprintln!("SKIPPED: {} not found", path.display());
            continue;
        };
        let want: Vec<f64> = ref_rows.iter().map(|r| r[0]).collect();
        let got = p.report_times(t0, t1);
        assert_eq!(got.len(), want.len(), "{file}: row count");
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 6e-9, "{file}: time {g} vs OpenSim's {w}");
        }
    }
}
