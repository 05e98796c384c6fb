//! The contact laws point by point: values against hand calculations with the published
//! constants, smoothness at contact onset, the analytic point Jacobians against central finite
//! differences, the Anderson set point and sliding state, the belt, and settings validation.

#[path = "contact_support/mod.rs"]
mod support;

use osc::contact::*;
use osc::core::spatial::Vector3;
use support::{rel_err, Rng};

fn kin(h: f64, hdot: f64, pos: [f64; 3], slip: [f64; 3]) -> PointKinematics {
    PointKinematics { height: h, normal_velocity: hdot, tangential_position: pos.into(), slip: slip.into() }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

const STILL: PointState = PointState { set_point: Vector3::new(0.0, 0.0, 0.0), sliding: 0.0 };

#[test]
fn gerritsen_values_match_hand_calculations() {
    let law = ContactLaw::from(GerritsenLaw::default());
    // 1 cm deep, at rest: F_n = k d³ − y = 5e7 · 1e-6 + 0.01 = 50.01 N, no friction.
    let f = law.force(&kin(-0.01, 0.0, [0.0; 3], [0.0; 3]), &STILL);
    assert!(close(f.normal, 50.01, 1e-14), "{f:?}");
    assert_eq!(f.tangential, Vector3::zeros());
    // Pressing in at 0.1 m/s: × (1 − b ẏ) = 1.085.
    let f = law.force(&kin(-0.01, -0.1, [0.0; 3], [0.0; 3]), &STILL);
    assert!(close(f.normal, 50.01 * 1.085, 1e-14), "{f:?}");
    // Sliding at v0 along x: F_x = −μ F_y (2/(1 + e⁻¹) − 1) = −50.01 · 0.46211715726.
    let f = law.force(&kin(-0.01, 0.0, [0.0; 3], [0.01, 0.0, 0.0]), &STILL);
    let expect = -50.01 * (2.0 / (1.0 + (-1.0f64).exp()) - 1.0);
    assert!(close(f.tangential.x, expect, 1e-13) && close(expect, -23.1104790, 1e-8), "{f:?} vs {expect}");
    assert_eq!((f.tangential.y, f.tangential.z), (0.0, 0.0));
    // Isotropic in the plane: a slip of 0.03 m/s along (0.6, 0, 0.8) gets the 2-D law along it.
    let f = law.force(&kin(-0.005, 0.0, [0.0; 3], [0.018, 0.0, 0.024]), &STILL);
    let fy = 5e7 * 0.005f64.powi(3) + 0.005;
    let mag = fy * (2.0 / (1.0 + (-3.0f64).exp()) - 1.0);
    assert!(close(f.normal, fy, 1e-14));
    assert!(rel_err(f.tangential.as_slice(), &[-0.6 * mag, 0.0, -0.8 * mag], 1e-12) < 1e-13, "{f:?}");
    // 2 cm above the ground: only the 1 N/m regularising pull, F_n = −y = −0.02 N.
    let f = law.force(&kin(0.02, 0.0, [0.0; 3], [0.0; 3]), &STILL);
    assert!(close(f.normal, -0.02, 1e-14), "{f:?}");
}

#[test]
fn anderson_values_match_hand_calculations() {
    let a = AndersonLaw::default();
    assert_eq!(a.shape(), (0.0065905, 0.5336, 1150.0));
    assert!(close(a.shear_viscosity(), 282.842712474619, 1e-12));
    let law = ContactLaw::from(a.clone());
    // At h = d0 the elastic part is d1.
    let f = law.force(&kin(0.0065905, 0.0, [0.0; 3], [0.0; 3]), &STILL);
    assert!(close(f.normal, 0.5336, 1e-14), "{f:?}");
    // At the plane: d1 exp(d2 d0) = 0.5336 · exp(7.579075) ≈ 1044.16 N; pressing in at 0.2 m/s: × 1.1.
    let e0 = 0.5336 * (1150.0f64 * 0.0065905).exp();
    assert!(close(e0, 1044.158, 1e-6), "{e0}");
    assert!(close(law.force(&kin(0.0, 0.0, [0.0; 3], [0.0; 3]), &STILL).normal, e0, 1e-14));
    assert!(close(law.force(&kin(0.0, -0.2, [0.0; 3], [0.0; 3]), &STILL).normal, e0 * 1.1, 1e-14));
    // Lifting off faster than 1/c_n = 2 m/s: clamped at zero, so no friction either.
    let f = law.force(&kin(0.0, 3.0, [1.0, 0.0, 0.0], [0.1, 0.0, 0.0]), &STILL);
    assert_eq!((f.normal, f.tangential), (0.0, Vector3::zeros()));
    // Static height for a load: h = d0 − ln(F/d1)/d2.
    assert!(close(a.static_normal_force(a.static_height(90.0)), 90.0, 1e-12));

    // Shear at h = d0 (F_n = 0.5336 N, cap μ_s F_n = 0.37352 N), set point at the origin.
    let cap = 0.7 * 0.5336;
    // Stretch 10 µm along x and slip 1 mm/s along z: −k r − c w = (−0.2, 0, −0.28284), |.| < cap.
    let f = law.force(&kin(0.0065905, 0.0, [1e-5, 0.0, 0.0], [0.0, 0.0, 1e-3]), &STILL);
    assert!(!f.saturated);
    assert!(rel_err(f.tangential.as_slice(), &[-0.2, 0.0, -0.282842712474619], 1.0) < 1e-14, "{f:?}");
    // Stretch 0.1 mm: −2 N exceeds the cap: scaled back to it, saturated.
    let k = kin(0.0065905, 0.0, [1e-4, 0.0, 0.0], [0.0; 3]);
    let f = law.force(&k, &STILL);
    assert!(f.saturated && close(f.tangential.x, -cap, 1e-14) && f.tangential.y == 0.0 && f.tangential.z == 0.0, "{f:?}");
    // advance: the set point jumps to p_t + F_t/k_t so that the spring alone gives the capped
    // force; the sliding fraction relaxes towards 1 (dt = τ: 1 − e⁻¹).
    let mut s = STILL;
    law.advance(&mut s, &k, &f, &Vector3::zeros(), 0.01);
    assert!(close(s.set_point.x, 1e-4 - cap / 20000.0, 1e-13), "{s:?}");
    assert!(close(s.sliding, 1.0 - (-1.0f64).exp(), 1e-14), "{s:?}");
    let f2 = law.force(&k, &s);
    // μ is now μ_s − s (μ_s − μ_k) < μ_s: the spring force equals the old cap and exceeds the new.
    let mu = 0.7 - s.sliding * 0.2;
    assert!(f2.saturated && close(f2.tangential.x, -mu * 0.5336, 1e-13), "{f2:?}");
    // Once still (|w| < v_settle) and inside the cap, the sliding fraction decays back to 0.
    let inside = kin(0.0065905, 0.0, [s.set_point.x, 0.0, 0.0], [0.0; 3]);
    let f3 = law.force(&inside, &s);
    assert!(!f3.saturated && f3.tangential.norm() < 1e-12);
    let before = s.sliding;
    law.advance(&mut s, &inside, &f3, &Vector3::zeros(), 0.01);
    assert!(close(s.sliding, before * (-1.0f64).exp(), 1e-14));
}

/// Simbody's set-point rule (`SpringZeroUpdate::Elastic`): the damper alone saturating the
/// force leaves the set point where it is (METHOD's rule moves it by the damper's share); the
/// spring alone beyond the cap moves it to where the spring gives the cap along its own
/// direction; and the rule is continuous where the spring reaches the cap.
#[test]
fn the_elastic_spring_zero_update_is_simbodys() {
    let elastic = ContactLaw::from(AndersonLaw::builder().spring_zero_update(SpringZeroUpdate::Elastic).build().unwrap());
    let total = ContactLaw::from(AndersonLaw::default());
    assert_eq!(AndersonLaw::default().spring_zero_update(), SpringZeroUpdate::Total);
    let (h, cap, kt) = (0.0065905, 0.7 * 0.5336, 20000.0);
    // Stretched 10 µm (spring 0.2 N < cap) but slipping at 2 mm/s (damper 0.57 N): saturated.
    let k = kin(h, 0.0, [1e-5, 0.0, 0.0], [2e-3, 0.0, 0.0]);
    let f = elastic.force(&k, &STILL);
    assert!(f.saturated);
    let (mut se, mut st) = (STILL, STILL);
    elastic.advance(&mut se, &k, &f, &Vector3::zeros(), 1e-3);
    total.advance(&mut st, &k, &total.force(&k, &STILL), &Vector3::zeros(), 1e-3);
    assert_eq!(se.set_point, Vector3::zeros(), "the damper alone does not move Simbody's set point");
    assert!(close(st.set_point.x, 1e-5 - cap / kt, 1e-15), "METHOD's rule counts the damper: {st:?}");
    // Stretched 0.1 mm along (3, 0, 4)/5 (spring 2 N > cap), slipping across: the set point goes
    // to where the spring gives the cap along the stretch.
    let d = Vector3::new(0.6, 0.0, 0.8);
    let k = kin(h, 0.0, (d * 1e-4).into(), [0.0, 0.0, -5e-3]);
    let mut s = STILL;
    elastic.advance(&mut s, &k, &elastic.force(&k, &STILL), &Vector3::zeros(), 1e-3);
    assert!((s.set_point - (d * 1e-4 - d * (cap / kt))).norm() < 1e-15, "{s:?}");
    // Continuity: just inside and just beyond the spring's cap the set points agree to the
    // excess; METHOD's rule jumps at its boundary by the damper's share c_t w/k_t (0.14 µm at
    // w = 10 µm/s).
    let at = |stretch: f64, law: &ContactLaw| {
        let k = kin(h, 0.0, [stretch, 0.0, 0.0], [1e-5, 0.0, 0.0]);
        let mut s = STILL;
        law.advance(&mut s, &k, &law.force(&k, &STILL), &Vector3::zeros(), 1e-3);
        s.set_point.x
    };
    let edge = cap / kt; // the spring alone at the cap: Simbody's boundary
    assert!((at(edge * (1.0 - 1e-9), &elastic) - at(edge * (1.0 + 1e-9), &elastic)).abs() < 1e-12);
    let edge = (cap - 2.0 * kt.sqrt() * 1e-5) / kt; // spring and damper at the cap: METHOD's
    let jump = (at(edge * (1.0 - 1e-9), &total) - at(edge * (1.0 + 1e-9), &total)).abs();
    assert!(close(jump, 2.0 * kt.sqrt() * 1e-5 / kt, 1e-6), "{jump}");
}

#[test]
fn hunt_crossley_values_match_hand_calculations() {
    let l = HuntCrossleyLaw::default();
    let law = ContactLaw::from(l.clone());
    let r = 0.032;
    // k = ½ E^(2/3) = 5000, A = (4/3) k √(R k) = 84327.4 N/m^1.5.
    let a = 4.0 / 3.0 * 5000.0 * (r * 5000.0f64).sqrt();
    assert!(close(a, 84327.404271, 1e-10));
    // Centre 1 cm too low (δ = 0.01), at rest: F = A (δ² + c_f)^(3/4) (½ + ½ tanh(300 δ)) (½ + ½ tanh(50 · 2/(3·2))).
    let delta = 0.01;
    let fh = a * (delta * delta + 1e-5f64).powf(0.75) * (0.5 + 0.5 * (300.0 * delta).tanh());
    let fn_ = fh * (0.5 + 0.5 * (50.0f64 / 3.0).tanh());
    assert!(close(fn_, 90.40, 1e-3), "{fn_}");
    let f = law.force(&kin(r - delta, 0.0, [0.0; 3], [0.0; 3]), &STILL);
    assert!(close(f.normal, fn_, 1e-13), "{f:?} vs {fn_}");
    assert!(close(l.static_normal_force(r - delta), fn_, 1e-13));
    // Pressing in at 0.1 m/s (δ̇ = 0.1): × (1 + 1.5 · 2 · 0.1) and the smooth factor at δ̇ + 1/3.
    let f = law.force(&kin(r - delta, -0.1, [0.0; 3], [0.0; 3]), &STILL);
    let expect = fh * 1.3 * (0.5 + 0.5 * (50.0 * (0.1 + 1.0 / 3.0f64)).tanh());
    assert!(close(f.normal, expect, 1e-13), "{f:?} vs {expect}");
    // Slip 0.1 m/s along x (below v_t): v_s = √(0.01 + 1e-5), v_r = v_s/0.2,
    // F_t = −F_n (v_r · 0.8 + 0.5 v_s) w/v_s (μ_s = μ_d removes the Stribeck term).
    let f = law.force(&kin(r - delta, 0.0, [0.0; 3], [0.1, 0.0, 0.0]), &STILL);
    let vs = (0.01f64 + 1e-5).sqrt();
    let ft = -fn_ * (vs / 0.2 * 0.8 + 0.5 * vs) * 0.1 / vs;
    assert!(close(f.tangential.x, ft, 1e-13) && f.tangential.y == 0.0 && f.tangential.z == 0.0, "{f:?} vs {ft}");
    // Slip 1 m/s along z (above v_t): μ_d + μ_v v_s.
    let f = law.force(&kin(r - delta, 0.0, [0.0; 3], [0.0, 0.0, 1.0]), &STILL);
    let vs = (1.0f64 + 1e-5).sqrt();
    assert!(close(f.tangential.z, -fn_ * (0.8 + 0.5 * vs) / vs, 1e-13), "{f:?}");
    // A Stribeck law (μ_s = 1, μ_d = 0.6) at v_r = 0.5: v_r (μ_d + 2(μ_s − μ_d)/(1 + v_r²)).
    let strib = ContactLaw::from(HuntCrossleyLaw::builder().friction(1.0, 0.6, 0.0).build().unwrap());
    let vs = (0.01f64 + 1e-5).sqrt();
    let vr = vs / 0.2;
    let f = strib.force(&kin(r - delta, 0.0, [0.0; 3], [0.1, 0.0, 0.0]), &STILL);
    assert!(close(f.tangential.x, -fn_ * vr * (0.6 + 0.8 / (1.0 + vr * vr)) * 0.1 / vs, 1e-13), "{f:?}");
    // Far above the ground (5 cm gap) the smoothed force is negligible.
    assert!(law.force(&kin(r + 0.05, 0.0, [0.0; 3], [0.0; 3]), &STILL).normal.abs() < 1e-9);
}

/// Finite-difference steps and a sample of kinematics per law, away from its kinks.
fn samples(law: &ContactLaw, rng: &mut Rng) -> (PointKinematics, PointState) {
    let slip = rng.vec3(-0.3, 0.3);
    let slip = Vector3::new(slip.x, 0.0, slip.z);
    match law {
        ContactLaw::Gerritsen(_) => (kin(rng.uniform(-0.015, 0.005), rng.uniform(-0.5, 0.5), [0.0; 3], slip.into()), STILL),
        ContactLaw::Anderson(_) => {
            let p = Vector3::new(rng.uniform(-1e-3, 1e-3), 0.0, rng.uniform(-1e-3, 1e-3));
            let s = PointState {
                set_point: Vector3::new(rng.uniform(-1e-3, 1e-3), 0.0, rng.uniform(-1e-3, 1e-3)),
                sliding: rng.uniform(0.0, 1.0),
            };
            (kin(rng.uniform(-0.002, 0.006), rng.uniform(-0.5, 0.5), p.into(), (slip * 0.01).into()), s)
        }
        ContactLaw::HuntCrossley(l) => {
            let mut slip = slip;
            if (slip.norm() - l.transition_velocity()).abs() < 0.02 {
                slip *= 0.5;
            }
            (kin(l.radius() + rng.uniform(-0.015, 0.003), rng.uniform(-0.3, 0.3), [0.0; 3], slip.into()), STILL)
        }
    }
}

fn laws() -> Vec<ContactLaw> {
    vec![
        GerritsenLaw::default().into(),
        AndersonLaw::default().into(),
        HuntCrossleyLaw::default().into(),
        HuntCrossleyLaw::builder().friction(1.0, 0.6, 0.2).build().unwrap().into(),
    ]
}

/// `[F_n, F_t]` as a 4-vector.
fn f4(law: &ContactLaw, k: &PointKinematics, s: &PointState) -> [f64; 4] {
    let f = law.force(k, s);
    [f.normal, f.tangential.x, f.tangential.y, f.tangential.z]
}

#[test]
fn point_jacobians_match_central_differences() {
    let mut rng = Rng::new(11);
    for law in laws() {
        let (mut n_sat, mut n_free) = (0, 0);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let (k, s) = samples(&law, &mut rng);
            let (f, j) = law.force_jacobian(&k, &s);
            assert_eq!(f, law.force(&k, &s));
            if f.saturated {
                n_sat += 1;
            } else {
                n_free += 1;
            }
            // Columns of the Jacobian: h, ḣ, pos (3), slip (3).
            let analytic: Vec<[f64; 4]> = {
                let mut cols =
                    vec![[j.dn_dh, j.dt_dh.x, j.dt_dh.y, j.dt_dh.z], [j.dn_dhdot, j.dt_dhdot.x, j.dt_dhdot.y, j.dt_dhdot.z]];
                for m in [&j.dt_dpos, &j.dt_dslip] {
                    for c in 0..3 {
                        cols.push([0.0, m[(0, c)], m[(1, c)], m[(2, c)]]);
                    }
                }
                cols
            };
            for (col, an) in analytic.iter().enumerate() {
                let eps = match col {
                    0 | 2..=4 => 1e-8,
                    _ => 1e-7,
                };
                let perturbed = |e: f64| {
                    let mut kk = k;
                    match col {
                        0 => kk.height += e,
                        1 => kk.normal_velocity += e,
                        2..=4 => kk.tangential_position[col - 2] += e,
                        _ => kk.slip[col - 5] += e,
                    }
                    f4(&law, &kk, &s)
                };
                let (p, m) = (perturbed(eps), perturbed(-eps));
                let fd: Vec<f64> = (0..4).map(|r| (p[r] - m[r]) / (2.0 * eps)).collect();
                let scale = 1.0 + f.normal.abs();
                let e = rel_err(an, &fd, scale);
                worst = worst.max(e);
                assert!(e < 1e-7, "{} column {col}: analytic {an:?} vs FD {fd:?} at {k:?}, {s:?}", law.name());
            }
        }
        println!("{}: worst relative Jacobian error {worst:.2e} ({n_sat} saturated, {n_free} not)", law.name());
        if matches!(law, ContactLaw::Anderson(_)) {
            assert!(n_sat > 10 && n_free > 10, "both branches of the cap exercised: {n_sat} / {n_free}");
        }
    }
}

#[test]
fn forces_are_continuous_and_smooth_at_contact_onset() {
    let hc = HuntCrossleyLaw::default();
    let cases: Vec<(ContactLaw, f64)> =
        vec![(GerritsenLaw::default().into(), 0.0), (AndersonLaw::default().into(), 0.0), (hc.clone().into(), hc.radius())];
    for (law, onset) in cases {
        for (hdot, slip) in [(0.0, [0.0; 3]), (-0.3, [0.05, 0.0, -0.02])] {
            // Across ±2 mm of the onset in 1 µm steps: no jumps in the force or its slope.
            let e = 1e-6;
            let mut prev: Option<(f64, f64)> = None;
            let mut max_slope_jump = 0.0f64;
            let mut max_slope = 0.0f64;
            for i in -2000..=2000 {
                let h = onset + i as f64 * e;
                let k = kin(h, hdot, [0.0; 3], slip);
                let (f, j) = law.force_jacobian(&k, &STILL);
                let fh = f4(&law, &kin(h + e, hdot, [0.0; 3], slip), &STILL)[0];
                // Continuity: the step to the next sample is the slope times the step.
                assert!(
                    (fh - f.normal).abs() <= 1.01 * e * j.dn_dh.abs().max(1e-9) + 1e-9 * f.normal.abs() + 1e-12,
                    "{} jumps at h = {h}",
                    law.name()
                );
                if let Some((_, s0)) = prev {
                    max_slope_jump = max_slope_jump.max((j.dn_dh - s0).abs());
                }
                max_slope = max_slope.max(j.dn_dh.abs());
                prev = Some((f.normal, j.dn_dh));
            }
            // C¹: the slope changes by at most a small fraction of its range per micron.
            assert!(
                max_slope_jump <= 0.01 * max_slope + 1e-9,
                "{}: slope jumps by {max_slope_jump} (max slope {max_slope})",
                law.name()
            );
            println!(
                "{} at onset (ḣ = {hdot}): max slope {max_slope:.3e} N/m, max change per µm {max_slope_jump:.3e}",
                law.name()
            );
        }
    }
    // Gerritsen is C² at h = 0: k d³ − h has slope −1 and curvature 0 from both sides.
    let g = ContactLaw::from(GerritsenLaw::default());
    let slope = |h: f64| g.force_jacobian(&kin(h, 0.0, [0.0; 3], [0.0; 3]), &STILL).1.dn_dh;
    assert!((slope(-1e-9) + 1.0).abs() < 1e-9 && (slope(1e-9) + 1.0).abs() < 1e-15);
    // Friction through zero slip is smooth for the two slip-velocity laws (linear near 0).
    for law in [ContactLaw::from(GerritsenLaw::default()), HuntCrossleyLaw::default().into()] {
        let h = if let ContactLaw::HuntCrossley(l) = &law { l.radius() - 0.01 } else { -0.01 };
        let f = |w: f64| law.force(&kin(h, 0.0, [0.0; 3], [w, 0.0, 0.0]), &STILL).tangential.x;
        let (a, b, c) = (f(-1e-6), f(0.0), f(1e-6));
        assert!(b == 0.0 && (a + c).abs() < 1e-9 * a.abs() && a > 0.0 && c < 0.0, "{}: {a} {b} {c}", law.name());
    }
}

#[test]
fn a_point_moving_with_the_belt_has_no_tangential_force() {
    // The law sees the slip relative to the belt: zero slip, zero friction, whatever the belt speed.
    for law in laws() {
        let h = match &law {
            ContactLaw::HuntCrossley(l) => l.radius() - 0.01,
            ContactLaw::Anderson(_) => 0.0,
            _ => -0.01,
        };
        let mut s = PointState { set_point: Vector3::new(0.3, 0.0, 0.1), sliding: 0.0 };
        let mut k = kin(h, 0.0, [0.3, 0.0, 0.1], [0.0; 3]);
        let belt = Vector3::new(-1.13, 0.0, 0.0);
        for _ in 0..100 {
            let f = law.force(&k, &s);
            assert!(f.normal > 10.0 && f.tangential.norm() < 1e-12, "{}: {f:?}", law.name());
            law.advance(&mut s, &k, &f, &belt, 1e-3);
            k.tangential_position += belt * 1e-3; // the point rides on the belt
        }
        // The set point travelled with the belt.
        assert!((s.set_point - Vector3::new(0.3 - 0.113, 0.0, 0.1)).norm() < 1e-12, "{s:?}");
    }
}

#[test]
fn bad_settings_are_typed_errors() {
    use ContactError::InvalidParameter;
    let bad = [
        GerritsenLaw::builder().stiffness(-1.0).build().err(),
        GerritsenLaw::builder().damping(f64::NAN).build().err(),
        GerritsenLaw::builder().transition_velocity(0.0).build().err(),
        AndersonLaw::builder().shape(0.0, -0.5, 1150.0).build().err(),
        AndersonLaw::builder().friction(0.5, 0.7).build().err(),
        AndersonLaw::builder().shear_stiffness(-20000.0).build().err(),
        HuntCrossleyLaw::builder().radius(0.0).build().err(),
        HuntCrossleyLaw::builder().stiffness(-1e6).build().err(),
        HuntCrossleyLaw::builder().smoothing(0.0, 300.0, 50.0).build().err(),
    ];
    for e in bad {
        let e = e.expect("refused");
        assert!(matches!(e, InvalidParameter { .. }), "{e}");
        println!("{e}");
    }
    let e = GerritsenLaw::builder().stiffness(-1.0).build().unwrap_err();
    assert_eq!(e.to_string(), "Gerritsen contact law: parameter 'stiffness k' must be > 0, got -1");
    // Valid settings round-trip.
    let l = AndersonLaw::builder().shear_stiffness(1e4).friction(0.9, 0.6).build().unwrap();
    assert_eq!((l.shear_stiffness(), l.friction()), (1e4, (0.9, 0.6)));
    assert!(close(l.shear_viscosity(), 200.0, 1e-14));
}
