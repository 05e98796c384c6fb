//! The optimal foot trajectories of subject01's right stride (0.618–1.852 s; 20-dof model with
//! the lumbar coordinates locked at 0; treadmill belt −1.13 m/s): GRF residuals in stance, COP,
//! free moment, sliding of the loaded contact points relative to the belt, deviations from the
//! measured feet, SQP statuses and wall time.
//!
//! `subject01_optimal_feet_figures` runs the default settings (Anderson law, exact wrench
//! equality, force first, 600 Hz, sole depth 0.055 m, soles levelled at foot-flat), prints the
//! figures and the no-slip COP bound of the sole, and checks what is met (force, free moment,
//! penetration, swing, foot-flat convergence); the issue's thresholds are in the ignored
//! `subject01_meets_the_issue_thresholds` (COP and sliding are out of reach of the 8-point sole,
//! see the crate docs). `subject01_refined_optimal_feet_are_smooth_and_keep_the_wrench` checks
//! the refinement (Simbody's set-point rule). For exploring, `OSC_LAW=gerritsen|hunt|elastic`
//! (elastic: Anderson with Simbody's set-point rule), `OSC_REFINE=1|<acceleration scale>,<moment
//! scale>,<deviation scale>,<iterations>`, `OSC_BELT=<vx m/s>`, `OSC_DEPTH=<m>`,
//! `OSC_PENALTY=<N>,<N·m>`, `OSC_RATE=<m/s>,<rad/s>|none`, `OSC_SOLE=<16 numbers>` (the sole's
//! pairs, see [`sole_pairs`]) and `OSC_LEVEL=0` (default layout) change the settings, `OSC_TRACE=1` prints every sixth stance sample, `OSC_DUMP=<path>` writes
//! every sample of the stride to `<path>.right` and `<path>.left` (time, stance, status,
//! iterations, Clarabel calls, |force residual| N, free moment error N·m, COP error mm, position
//! deviation mm), for comparing two versions sample by sample.

#[path = "contact_support/mod.rs"]
mod support;

use osc::contact::*;
use osc::core::spatial::Vector3;
use osc::opt::*;
use support::{shared_dir, G};

const STRIDE: (f64, f64) = (0.618, 1.852);
const MASS: f64 = 72.6;

struct Figures {
    force_rms: f64,
    cop_rms: f64,
    cop_max: f64,
    free_moment_rms: f64,
    free_moment_max: f64,
    slide_max: f64,
    /// Deepest contact point below the plane in stance \[m\].
    penetration_max: f64,
    /// No-slip lower bound of the COP RMS error \[m\] (see [`cop_bound`]).
    cop_bound: f64,
    /// RMS second difference of the foot over its stance samples \[m/s², rad/s²\]: how much the
    /// solution shakes (the controller's reference differentiates it).
    shake: (f64, f64),
}

/// A contact point that does not slide keeps its position on the belt, so a rigid foot's COP
/// (a load-weighted mean of its points, up to their mm heights) stays within the belt interval
/// its loaded points cover, of length at most the sole's extent `len` along the walking
/// direction. Lower bound of the COP RMS error over `cops` (belt coordinates, one stance): the
/// RMS distance to the best-placed interval of length `len`.
fn cop_bound(cops: &[f64], len: f64) -> f64 {
    let lo = cops.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = cops.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let rms = |a: f64| (cops.iter().map(|c| (a - c).max(c - a - len).max(0.0).powi(2)).sum::<f64>() / cops.len() as f64).sqrt();
    (0..=2000).map(|i| rms(lo - len + (hi - lo + len) * i as f64 / 2000.0)).fold(f64::INFINITY, f64::min)
}

/// `OSC_SOLE`'s pairs: 16 numbers, (forward, lateral, half width, lift) of the heel, midfoot,
/// metatarsal and toes pairs (fractions of the heel-to-MTP length; the last pair on the toes).
fn sole_pairs(spec: &str) -> [SolePair; 4] {
    let v: Vec<f64> = spec.split(',').map(|x| x.trim().parse().expect("OSC_SOLE: 16 numbers")).collect();
    assert_eq!(v.len(), 16, "OSC_SOLE: 16 numbers");
    std::array::from_fn(|k| SolePair {
        forward: v[4 * k],
        lateral: v[4 * k + 1],
        half_width: v[4 * k + 2],
        lift: v[4 * k + 3],
        on_toes: k == 3,
    })
}

/// `OSC_REFINE`: `1` (the defaults) or `<acceleration scale>,<moment scale>,<deviation scale>,<iterations>`.
fn refinement(spec: &str) -> Refinement {
    let v: Vec<f64> = spec.split(',').map(|x| x.trim().parse().expect("OSC_REFINE: numbers")).collect();
    let d = Refinement::default();
    if v.len() < 4 {
        return d;
    }
    Refinement {
        acceleration_scale: v[0],
        moment_scale: v[1],
        deviation_scale: v[2],
        max_iterations: v[3] as usize,
        ..d
    }
}

fn run() -> Option<(Solution, Vec<Figures>)> {
    run_with(false)
}

/// The stride's optimal feet; `refined`: with Simbody's set-point rule and the default
/// refinement (else the `OSC_*` settings).
fn run_with(refined: bool) -> Option<(Solution, Vec<Figures>)> {
    let dir = shared_dir()?.join("data/opensim-gait2392");
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = osc::io::osim::load_osim(dir.join("subject01_simbody.osim"), &locks).unwrap();
    assert_eq!(osim.model.nv(), 20);
    let ik = osc::io::storage::read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let grf = osc::io::storage::read_storage(dir.join("subject01_walk1_grf.mot")).unwrap();
    let elastic = AndersonLaw::builder().spring_zero_update(SpringZeroUpdate::Elastic).build().unwrap();
    let law: ContactLaw = match std::env::var("OSC_LAW").as_deref() {
        _ if refined => elastic.into(),
        Ok("gerritsen") => GerritsenLaw::default().into(),
        Ok("hunt") => HuntCrossleyLaw::default().into(),
        Ok("elastic") => elastic.into(),
        _ => AndersonLaw::default().into(),
    };
    let depth: f64 = std::env::var("OSC_DEPTH").ok().and_then(|s| s.parse().ok()).unwrap_or(0.055);
    let settings = Settings::builder()
        .law(law)
        .sole_depth(depth)
        .wrench_penalty(std::env::var("OSC_PENALTY").ok().map(|p| {
            let v: Vec<f64> = p.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[1])
        }))
        .max_deviation_rate(match std::env::var("OSC_RATE").as_deref() {
            Ok("none") => None,
            Ok(p) => {
                let v: Vec<f64> = p.split(',').map(|x| x.parse().unwrap()).collect();
                Some((v[0], v[1]))
            }
            Err(_) => Settings::default().max_deviation_rate,
        })
        .belt_velocity(Vector3::new(-1.13, 0.0, 0.0))
        .sole_pairs(std::env::var("OSC_SOLE").ok().map_or(Settings::default().sole_pairs, |p| sole_pairs(&p)))
        .refinement(if refined { Some(Refinement::default()) } else { std::env::var("OSC_REFINE").ok().map(|v| refinement(&v)) })
        .build()
        .unwrap();
    let ground = Ground::new(Vector3::new(0.0, -0.0075, 0.0), Vector3::y(), Vector3::zeros()).unwrap();
    // Start at the first IK sample so that the contact state has settled by the stride.
    let t_start = 0.5;
    let m = opensim_measurement(&osim, &ik, &grf, &OpenSimFoot::gait2392(), (t_start, STRIDE.1), &settings, Some(6.0))
        .unwrap();
    // The soles levelled at a foot-flat instant of each foot (right 0.85 s, left 1.45 s): the IK
    // holds subtalar_l at 15°, which rolls the default layout ≈12° against the belt. With
    // OSC_LEVEL=0 the default layout (its sole plane parallel to the ground at the neutral pose).
    let at = |t: f64| ((t - t_start) * settings.sample_rate).round() as usize;
    let (contact, feet) = if std::env::var("OSC_LEVEL").as_deref() == Ok("0") {
        opensim_contact(&osim.model, &settings, ground).unwrap()
    } else {
        let flat = [m.feet[0].poses[at(0.85)], m.feet[1].poses[at(1.45)]];
        opensim_contact_levelled(&osim.model, &settings, ground, &flat).unwrap()
    };
    let feet_local: Vec<Vec<Vector3<f64>>> = feet.iter().map(|f| f.points().to_vec()).collect();
    let mut solver = FootTrajectorySolver::new(settings.clone(), &contact, feet).unwrap();
    let sol = solver.solve(&m).unwrap();
    println!(
        "subject01 {t_start}–{} s: {} samples × 2 feet at {} Hz in {:.1} ms (law {}, sole depth {} m, clearance {:.2} mm)",
        STRIDE.1,
        sol.time.len(),
        settings.sample_rate,
        sol.wall_time * 1e3,
        settings.law.name(),
        settings.sole_depth,
        settings.swing_clearance * 1e3
    );
    let dt = 1.0 / settings.sample_rate;
    let bw = MASS * G;
    let mut figures = Vec::new();
    for (f, name) in ["right", "left"].iter().enumerate() {
        let samples: Vec<&FootSample> =
            sol.time.iter().zip(&sol.feet[f]).filter(|(t, _)| **t >= STRIDE.0 - 1e-9).map(|(_, s)| s).collect();
        let stance: Vec<&&FootSample> = samples.iter().filter(|s| s.stance).collect();
        let ns = stance.len().max(1) as f64;
        let rms = |x: &dyn Fn(&FootSample) -> f64| (stance.iter().map(|s| x(s).powi(2)).sum::<f64>() / ns).sqrt();
        let max = |x: &dyn Fn(&FootSample) -> f64| stance.iter().map(|s| x(s)).fold(0.0f64, f64::max);
        let force_rms = rms(&|s| s.force_residual.norm());
        let cop_err = |s: &FootSample| (s.grf.cop - s.measured_grf.cop).norm();
        let fm_err = |s: &FootSample| (s.grf.normal_moment - s.measured_grf.normal_moment).abs();
        let (cop_rms, cop_max) = (rms(&cop_err), max(&cop_err));
        let (free_moment_rms, free_moment_max) = (rms(&fm_err), max(&fm_err));
        // Sliding: per point, the displacement relative to the belt accumulated while loaded (> 10 N).
        let npts = samples[0].points.len();
        let mut slide_max = 0.0f64;
        let (kt, ct) = match &settings.law {
            ContactLaw::Anderson(l) => (l.shear_stiffness(), l.shear_viscosity()),
            _ => (f64::INFINITY, 0.0),
        };
        let stretch = |p: &PointContact| if p.force.saturated { -p.force.tangential / kt } else { -(p.force.tangential + p.kinematics.slip * ct) / kt };
        let (mut setpoint_max, mut elastic_max) = (0.0f64, 0.0f64);
        for i in 0..npts {
            let mut d = Vector3::zeros();
            let mut s0 = None;
            for s in &samples {
                let p = &s.points[i];
                if p.force.normal > 10.0 {
                    d += p.kinematics.slip * dt;
                    slide_max = slide_max.max(d.norm());
                    let s_now = stretch(p);
                    let e = s_now - *s0.get_or_insert(s_now);
                    elastic_max = elastic_max.max(e.norm());
                    setpoint_max = setpoint_max.max((d - e).norm());
                } else {
                    d = Vector3::zeros();
                    s0 = None;
                }
            }
        }
        println!("{name}: of the slide (estimated from the point forces): shear-spring stretch change max {:.2} mm, set-point travel max {:.2} mm", elastic_max * 1e3, setpoint_max * 1e3);
        if std::env::var("OSC_TRACE").is_ok() {
            for (k, s) in samples.iter().enumerate().filter(|(k, s)| s.stance && (k % 6 == 0 || *k < 30)) {
                println!(
                    "  {name} t={:.3} {:?} it={} qp={} |rF|={:.2} N COPerr={:.1} mm dFree={:.2} dev={:.1} mm {:.1}° Fn={:.0} sat={}",
                    STRIDE.0 + k as f64 / 600.0, s.status, s.iterations, s.qp_solves, s.force_residual.norm(),
                    (s.grf.cop - s.measured_grf.cop).norm() * 1e3, s.grf.normal_moment - s.measured_grf.normal_moment,
                    s.position_deviation * 1e3, s.rotation_deviation.to_degrees(), s.measured_grf.normal_force,
                    s.points.iter().filter(|p| p.force.saturated && p.force.normal > 1.0).count()
                );
            }
        }
        if let Ok(path) = std::env::var("OSC_DUMP") {
            use std::io::Write;
            let mut fh = std::fs::File::create(format!("{path}.{name}")).unwrap();
            for (k, s) in samples.iter().enumerate() {
                let r = osc::core::spatial::log3(&s.pose.rot);
                let sat = s.points.iter().filter(|p| p.force.saturated && p.force.normal > 1.0).count();
                writeln!(fh, "{:.4} {} {:?} {} {} {:.6} {:.6} {:.6} {:.6} {:.7} {:.7} {:.7} {:.7} {:.7} {:.7} {}", STRIDE.0 + k as f64 / 600.0, s.stance, s.status, s.iterations, s.qp_solves,
                    s.force_residual.norm(), (s.grf.normal_moment - s.measured_grf.normal_moment).abs(), (s.grf.cop - s.measured_grf.cop).norm()*1e3, s.position_deviation*1e3,
                    s.pose.trans.x, s.pose.trans.y, s.pose.trans.z, r.x, r.y, r.z, sat).unwrap();
            }
        }
        let mut counts = std::collections::BTreeMap::new();
        for s in &samples {
            *counts.entry(format!("{:?}{}", s.status, if s.stance { " (stance)" } else { " (swing)" })).or_insert(0) +=
                1;
        }
        let dev_p = |s: &&FootSample| s.position_deviation;
        let dev_r = |s: &&FootSample| s.rotation_deviation;
        let n = samples.len() as f64;
        println!(
            "{name}: {} stance samples; force residual RMS {:.3} N ({:.3} % BW), max {:.3} N; COP RMS {:.2} mm, max {:.2} mm; \
             free moment RMS {:.3} N·m, max {:.3} N·m; max slide of a loaded point {:.2} mm",
            stance.len(),
            force_rms,
            100.0 * force_rms / bw,
            max(&|s| s.force_residual.norm()),
            cop_rms * 1e3,
            cop_max * 1e3,
            free_moment_rms,
            free_moment_max,
            slide_max * 1e3
        );
        println!(
            "{name}: deviation from the measured foot: position RMS {:.1} mm, max {:.1} mm; rotation RMS {:.2}°, max {:.2}°; \
             max SQP iterations {} (total {}, {} with Clarabel); statuses {counts:?}",
            (samples.iter().map(|s| dev_p(s).powi(2)).sum::<f64>() / n).sqrt() * 1e3,
            samples.iter().map(dev_p).fold(0.0, f64::max) * 1e3,
            (samples.iter().map(|s| dev_r(s).powi(2)).sum::<f64>() / n).sqrt().to_degrees(),
            samples.iter().map(dev_r).fold(0.0, f64::max).to_degrees(),
            samples.iter().map(|s| s.iterations).max().unwrap_or(0),
            samples.iter().map(|s| s.iterations).sum::<usize>(),
            samples.iter().map(|s| s.qp_solves).sum::<usize>(),
        );
        let penetration_max =
            stance.iter().flat_map(|s| s.points.iter()).map(|p| -p.kinematics.height).fold(0.0f64, f64::max);
        // The COP bound, per contiguous stance: belt coordinates x + |v_belt| t.
        let (mut sum, mut count, mut run) = (0.0, 0usize, Vec::new());
        let extent = {
            let xs: Vec<f64> = feet_local[f].iter().map(|p| p.x).collect();
            xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min)
        };
        for (k, s) in samples.iter().enumerate() {
            if s.stance {
                run.push(s.measured_grf.cop.x - settings.belt_velocity.x * (STRIDE.0 + k as f64 * dt));
            }
            if (!s.stance || k + 1 == samples.len()) && !run.is_empty() {
                sum += cop_bound(&run, extent).powi(2) * run.len() as f64;
                count += run.len();
                run.clear();
            }
        }
        let cop_bound = (sum / count.max(1) as f64).sqrt();
        println!(
            "{name}: deepest point {:.2} mm below the plane; sole extent {:.0} mm; no-slip COP RMS lower bound {:.1} mm",
            penetration_max * 1e3,
            extent * 1e3,
            cop_bound * 1e3
        );
        figures.push(Figures {
            force_rms,
            cop_rms,
            cop_max,
            free_moment_rms,
            free_moment_max,
            slide_max,
            penetration_max,
            cop_bound,
            shake: (0.0, 0.0),
        });
    }
    for (f, name) in ["right", "left"].iter().enumerate() {
        let x = &sol.feet[f];
        let (mut sp, mut sr, mut n) = (0.0, 0.0, 0);
        for k in (1..x.len() - 1).filter(|&k| x[k].stance && sol.time[k] >= STRIDE.0) {
            let a = (pose_difference(&x[k + 1].pose, &x[k].pose) - pose_difference(&x[k].pose, &x[k - 1].pose)) / (dt * dt);
            sp += a.fixed_rows::<3>(0).norm_squared();
            sr += a.fixed_rows::<3>(3).norm_squared();
            n += 1;
        }
        figures[f].shake = ((sp / n.max(1) as f64).sqrt(), (sr / n.max(1) as f64).sqrt());
        println!(
            "{name}: second difference in stance RMS {:.1} m/s², {:.1} rad/s²; refinement {:?}",
            figures[f].shake.0,
            figures[f].shake.1,
            sol.refinement.get(f)
        );
    }
    // The controller's reference: smooth rates of the right foot.
    let poses: Vec<_> = sol.feet[0].iter().map(|s| s.pose).collect();
    let motion = differentiate(&sol.time, &poses, settings.differentiation_cutoff).unwrap();
    let vmax = motion.iter().map(|m| m.velocity.lin.norm()).fold(0.0, f64::max);
    let wmax = motion.iter().map(|m| m.velocity.ang.norm()).fold(0.0, f64::max);
    println!(
        "right foot X_opt smoothed at {:?} Hz: max speed {vmax:.2} m/s, max angular speed {wmax:.2} rad/s",
        settings.differentiation_cutoff
    );
    assert!(motion.iter().all(|m| m.velocity.lin.iter().chain(m.acceleration.ang.iter()).all(|x| x.is_finite())));
    Some((sol, figures))
}

#[test]
fn subject01_optimal_feet_figures() {
    let Some((sol, figures)) = run() else { return };
    // The COP threshold is out of reach of the 8-point sole without sliding: the right stance's
    // measured COP travels 368 mm along the belt (20 N threshold), the sole spans 206 mm.
    assert!(figures[0].cop_bound > 5e-3, "right no-slip COP bound {} m", figures[0].cop_bound);
    let bw = MASS * G;
    for (f, fig) in figures.iter().enumerate() {
        // Met on both feet: force first, moments least-squares where they cannot be matched.
        assert!(fig.force_rms <= 0.01 * bw, "foot {f}: force residual RMS {} N", fig.force_rms);
        assert!(fig.free_moment_rms <= 1.0, "foot {f}: free moment RMS {} N·m", fig.free_moment_rms);
        assert!(fig.penetration_max < 1e-3, "foot {f}: {} m below the plane", fig.penetration_max);
    }
    assert!(sol.feet.iter().flatten().all(|s| s
        .pose
        .trans
        .iter()
        .chain(s.force_residual.iter())
        .all(|x| x.is_finite())));
    for (f, foot) in sol.feet.iter().enumerate() {
        let swing: Vec<_> = foot.iter().filter(|s| !s.stance).collect();
        let ok = swing.iter().filter(|s| s.status == SampleStatus::Converged).count();
        assert!(ok as f64 >= 0.99 * swing.len() as f64, "foot {f}: {ok} of {} swing samples converged", swing.len());
        // Swing: no point below the clearance, (almost) no force.
        for s in &swing {
            assert!(s.grf.force.norm() < 5.0, "foot {f}: swing force {:?}", s.grf.force);
        }
    }
    // Right foot flat (0.74–1.13 s) converges to the measured wrench. Before ≈0.72 s the measured
    // COP lies behind the heel points (at 0.70 s it is 6 mm ahead of where the measured heel pair
    // meets the belt, at 0.62 s 71 mm behind), after ≈1.15 s ahead of the toe points.
    for (t, s) in sol.time.iter().zip(&sol.feet[0]).filter(|(t, _)| (0.74..=1.13).contains(*t)) {
        assert_eq!(s.status, SampleStatus::Converged, "t = {t}");
        assert!(s.force_residual.amax() < 1e-2 && s.moment_residual.amax() < 1e-3, "t = {t}: {s:?}");
    }
}

#[test]
#[ignore = "not met (default settings, levelled soles, 0.618–1.852 s): force RMS 0.03 N / 0.03 N and free moment \
            RMS 0.66 / 0.94 N·m are met; COP RMS 20.6 / 13.2 mm and max slide 13.0 / 7.3 mm are not: the right \
            stance's COP travels 368 mm along the belt, the 8-point sole spans 206 mm (no-slip COP bound 17.1 mm)"]
fn subject01_meets_the_issue_thresholds() {
    let Some((_, figures)) = run() else { return };
    let bw = MASS * G;
    for (f, fig) in figures.iter().enumerate() {
        assert!(fig.force_rms <= 0.01 * bw, "foot {f}: force residual RMS {} N", fig.force_rms);
        assert!(fig.cop_rms <= 5e-3, "foot {f}: COP RMS {} m", fig.cop_rms);
        assert!(fig.free_moment_rms <= 1.0, "foot {f}: free moment RMS {} N·m", fig.free_moment_rms);
        assert!(fig.slide_max <= 2e-3, "foot {f}: slide {} m", fig.slide_max);
        let _ = (fig.cop_max, fig.free_moment_max);
    }
}

/// Levelling a sole keeps its pairs' lifts and bodies: at the foot-flat pose each point of a
/// layout with a lifted heel-back pair and toe pair sits its lift above where the flat layout's
/// point sits, and the toes pair is still on the toes.
/// The refinement ([`Refinement`], with Simbody's set-point rule so that the contact state moves
/// continuously): the optimal feet stop shaking while the wrench stays within the issue's force
/// and free-moment thresholds (COP and sliding are the sole's, as above).
#[test]
fn subject01_refined_optimal_feet_are_smooth_and_keep_the_wrench() {
    let Some((sol, refined)) = run_with(true) else { return };
    let (_, per_sample) = run().unwrap();
    let bw = MASS * G;
    for f in 0..2 {
        let (a, b) = (&per_sample[f], &refined[f]);
        println!("foot {f}: shake {:.0} m/s², {:.0} rad/s² → {:.0}, {:.0}; force RMS {:.2} → {:.2} N", a.shake.0, a.shake.1, b.shake.0, b.shake.1, a.force_rms, b.force_rms);
        assert!(b.shake.0 < 0.1 * a.shake.0 && b.shake.1 < 0.1 * a.shake.1, "foot {f}: {:?} → {:?}", a.shake, b.shake);
        assert!(b.force_rms <= 0.01 * bw, "foot {f}: force residual RMS {} N", b.force_rms);
        assert!(b.free_moment_rms <= 1.0, "foot {f}: free moment RMS {} N·m", b.free_moment_rms);
        assert!(b.penetration_max < 1e-3, "foot {f}: {} m below the plane", b.penetration_max);
        let r = &sol.refinement[f];
        assert!(r.objective_after < 0.05 * r.objective_before && r.iterations > 0, "{r:?}");
    }
}

#[test]
fn levelled_soles_keep_the_lift_of_their_pairs() {
    let Some(dir) = shared_dir().map(|d| d.join("data/opensim-gait2392")) else { return };
    let locks: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = osc::io::osim::load_osim(dir.join("subject01_simbody.osim"), &locks).unwrap();
    let model = &osim.model;
    let lifted = sole_pairs("-0.05,0,0.1,0.06, 0.1,0,0.12,0, 0.9,0.1,0.29,0, 1.42,0,0.12,0.02");
    let flat = lifted.map(|p| SolePair { lift: 0.0, ..p });
    let ground = Ground::new(Vector3::new(0.0, -0.0075, 0.0), Vector3::y(), Vector3::zeros()).unwrap();
    let pose = |roll: f64| osc::core::spatial::Se3 {
        rot: osc::core::spatial::exp3(&Vector3::new(roll, 0.05, -0.1)),
        trans: Vector3::new(0.3, 0.05, 0.1),
    };
    let flat_poses = [pose(0.02), pose(-0.2)];
    let l = 0.183643f64.hypot(0.00110925); // subject01's heel-to-MTP length along the sole
    let feet = |pairs| {
        let settings = Settings::builder().sole_pairs(pairs).build().unwrap();
        let (contact, feet) = opensim_contact_levelled(model, &settings, ground, &flat_poses).unwrap();
        // The toes pair stays on the toes, so that the MTP carries its load in a simulation.
        let frames: Vec<&str> = contact.points().iter().map(|p| p.frame.as_str()).collect();
        assert_eq!(&frames[..8], [["calcn_r"; 6].as_slice(), &["toes_r"; 2]].concat().as_slice());
        assert_eq!(&frames[8..], [["calcn_l"; 6].as_slice(), &["toes_l"; 2]].concat().as_slice());
        feet
    };
    for (f, (a, b)) in feet(lifted).iter().zip(&feet(flat)).enumerate() {
        for (k, (pa, pb)) in a.points().iter().zip(b.points()).enumerate() {
            let (ha, hb) = (flat_poses[f].transform_point(pa).y, flat_poses[f].transform_point(pb).y);
            let lift = lifted[k / 2].lift * l;
            assert!((ha - hb - lift).abs() < 1e-12, "foot {f} point {k}: {} mm above the flat layout's, lift {} mm", (ha - hb) * 1e3, lift * 1e3);
        }
    }
}
