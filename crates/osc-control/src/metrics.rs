//! The metrics of METHOD §8 over the analysed range, in the `metrics.json` schema (version 1):
//! per-foot values keyed by the foot body, per-coordinate values by coordinate name (rotational
//! coordinates in degrees; torques of every coordinate), residuals per ground axis.

use crate::error::ControlError;
use crate::track_settings::TrackSettings;
use crate::tracking_result::{PointSample, TrackingResult};
use osc_contact::{ContactLaw, PointKinematics, PointState};
use osc_core::spatial::{log3, Vector3};
use serde_json::{json, Map, Value};

/// Schema version of `metrics.json`; bumped when a key changes meaning or disappears.
pub const METRICS_SCHEMA_VERSION: u32 = 1;

fn rms(x: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut s, mut n) = (0.0, 0usize);
    for v in x {
        s += v * v;
        n += 1;
    }
    (n > 0).then(|| (s / n as f64).sqrt())
}

fn max_abs(x: impl Iterator<Item = f64>) -> Option<f64> {
    x.map(f64::abs).fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
}

/// Pearson correlation; `None` when either series is constant or empty.
fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 2 {
        return None;
    }
    let (ma, mb) = (a[..n].iter().sum::<f64>() / n as f64, b[..n].iter().sum::<f64>() / n as f64);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (x, y) = (a[k] - ma, b[k] - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

/// The height at which one point at rest carries `load` (bisection on the law; the laws'
/// normal force decreases with height).
pub fn static_height(law: &ContactLaw, load: f64) -> f64 {
    static_height_until(law, load, |_| false)
}

/// [`static_height`], stopped at the bisection's upper end `hi` as soon as `enough(hi)`: for a
/// caller that only needs to know the height is at most some value (every later iterate, and
/// the result, is at most `hi`).
fn static_height_until(law: &ContactLaw, load: f64, enough: impl Fn(f64) -> bool) -> f64 {
    let force = |h: f64| {
        let k = PointKinematics { height: h, normal_velocity: 0.0, tangential_position: Vector3::zeros(), slip: Vector3::zeros() };
        law.force(&k, &PointState::default()).normal
    };
    let (mut lo, mut hi) = (-0.2, 0.2);
    for _ in 0..80 {
        if enough(hi) {
            return hi;
        }
        let mid = 0.5 * (lo + hi);
        if force(mid) > load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn num(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => json!(v),
        _ => Value::Null,
    }
}

/// Stance intervals `[t_on, t_off]` of a boolean series.
fn intervals(time: &[f64], on: &[bool]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut start = None;
    for (k, &s) in on.iter().enumerate() {
        match (s, start) {
            (true, None) => start = Some(time[k]),
            (false, Some(t0)) => {
                out.push([t0, time[k - 1]]);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(t0) = start {
        out.push([t0, *time.last().unwrap_or(&t0)]);
    }
    out
}

/// The largest displacement of a contact point relative to the belt, accumulated while it is
/// loaded (normal force above `loaded`; from zero at each loading), over `points[k][i]` (sample
/// `k` every `h` seconds, point `i`); and of it, the largest that the point's shear set point
/// travelled relative to the belt: the sliding friction allowed, the rest being the spring's
/// stretch. Without a set point (`has_set_point` false) the law slides by all of it.
fn sliding(points: &[Vec<PointSample>], loaded: f64, h: f64, belt: &Vector3<f64>, has_set_point: bool) -> (f64, f64) {
    let npts = points.first().map_or(0, |p| p.len());
    let (mut slide, mut set_point_slide) = (0.0f64, 0.0f64);
    for i in 0..npts {
        let (mut d, mut d_set) = (Vector3::zeros(), Vector3::zeros());
        for k in 0..points.len() {
            let p = &points[k][i];
            if p.normal_force > loaded {
                d += p.slip * h;
                if k > 0 && points[k - 1][i].normal_force > loaded {
                    d_set += p.set_point - points[k - 1][i].set_point - belt * h;
                }
                slide = slide.max(d.norm());
                set_point_slide = set_point_slide.max(if has_set_point { d_set.norm() } else { d.norm() });
            } else {
                (d, d_set) = (Vector3::zeros(), Vector3::zeros());
            }
        }
    }
    (slide, set_point_slide)
}

pub fn compute_metrics(r: &TrackingResult, law: &ContactLaw, settings: &TrackSettings) -> Result<Value, ControlError> {
    let range = r.analysed();
    if range.is_empty() {
        return Err(ControlError::BadInput(format!("no sample in the analysed range {:?}", r.time_range)));
    }
    let h = settings.dt() * settings.substeps as f64;
    let g = 9.80665;
    let bw = r.body_mass * g;
    let loaded = settings.loaded_point_threshold;
    let belt = r.belt_velocity;
    let time = &r.time[range.clone()];

    let mut per_foot: Vec<(&str, Map<String, Value>)> = [
        "foot_position_rms_mm",
        "foot_position_max_mm",
        "foot_orientation_rms_deg",
        "foot_orientation_max_deg",
        "sliding_max_mm",
        "set_point_sliding_max_mm",
        "penetration_excess_max_mm",
        "penetration_max_mm",
        "grf_force_rms_n",
        "grf_force_rms_percent_bw",
        "reference_grf_force_rms_percent_bw",
        "cop_rms_mm",
        "deviation_from_measured_rms_mm",
        "deviation_from_measured_max_mm",
    ]
    .iter()
    .map(|k| (*k, Map::new()))
    .collect();
    let mut stance = Map::new();
    for foot in &r.feet {
        let pos: Vec<f64> = range.clone().map(|k| (foot.simulated[k].trans - foot.optimal[k].trans).norm() * 1e3).collect();
        let rot: Vec<f64> = range
            .clone()
            .map(|k| log3(&(foot.optimal[k].rot * foot.simulated[k].rot.transpose())).norm().to_degrees())
            .collect();
        let dev: Vec<f64> = range.clone().map(|k| (foot.optimal[k].trans - foot.measured[k].trans).norm() * 1e3).collect();
        let (slide, set_point_slide) = sliding(&foot.points[range.clone()], loaded, h, &belt, law.has_shear_set_point());
        // Penetration beyond what the law needs to carry the measured load on the loaded points.
        let (mut excess, mut deepest) = (0.0f64, 0.0f64);
        for k in range.clone().filter(|&k| foot.stance[k]) {
            let pts = &foot.points[k];
            let n_loaded = pts.iter().filter(|p| p.normal_force > loaded).count().max(1);
            let lowest = pts.iter().map(|p| p.height).fold(f64::INFINITY, f64::min);
            // Where the height cannot raise the maximum, its bisection stops early.
            let need = static_height_until(law, foot.grf_measured[k].normal_force / n_loaded as f64, |hi| hi - lowest <= excess);
            excess = excess.max(need - lowest);
            deepest = deepest.max(-lowest);
        }
        let force_err: Vec<f64> = range.clone().map(|k| (foot.grf_simulated[k].force - foot.grf_measured[k].force).norm()).collect();
        let cop_err = range
            .clone()
            .filter(|&k| foot.stance[k] && foot.grf_simulated[k].loaded && foot.grf_measured[k].loaded)
            .map(|k| (foot.grf_simulated[k].cop - foot.grf_measured[k].cop).norm() * 1e3);
        let f_rms = rms(force_err.iter().copied());
        let ref_rms = rms(
            range.clone().filter_map(|k| foot.grf_reference.get(k).map(|g| (g.force - foot.grf_measured[k].force).norm())),
        );
        let values = [
            rms(pos.iter().copied()),
            max_abs(pos.iter().copied()),
            rms(rot.iter().copied()),
            max_abs(rot.iter().copied()),
            Some(slide * 1e3),
            Some(set_point_slide * 1e3),
            Some(excess.max(0.0) * 1e3),
            Some(deepest * 1e3),
            f_rms,
            f_rms.map(|f| 100.0 * f / bw),
            ref_rms.map(|f| 100.0 * f / bw),
            rms(cop_err),
            rms(dev.iter().copied()),
            max_abs(dev.iter().copied()),
        ];
        for ((_, map), v) in per_foot.iter_mut().zip(values) {
            map.insert(foot.body.clone(), num(v));
        }
        stance.insert(foot.body.clone(), json!(intervals(time, &foot.stance[range.clone()])));
    }

    // Joint angles (rotational coordinates), split by the stance of the coordinate's own side.
    let side_stance = |name: &str, k: usize| -> bool {
        let side = if name.ends_with("_l") { "_l" } else { "_r" };
        r.feet.iter().find(|f| f.body.ends_with(side)).or(r.feet.first()).is_some_and(|f| f.stance[k])
    };
    let mut angle: Vec<(&str, Map<String, Value>)> = [
        "joint_angle_rms_deg",
        "joint_angle_max_deg",
        "joint_angle_rms_stance_deg",
        "joint_angle_max_stance_deg",
        "joint_angle_rms_swing_deg",
        "joint_angle_max_swing_deg",
    ]
    .iter()
    .map(|k| (*k, Map::new()))
    .collect();
    let mut translation_rms = Map::new();
    for (c, name) in r.coordinate_names.iter().enumerate() {
        let err = |k: usize| r.q[k][c] - r.q_reference[k][c];
        if !r.rotational[c] {
            translation_rms.insert(name.clone(), num(rms(range.clone().map(|k| err(k) * 1e3))));
            continue;
        }
        let all: Vec<(f64, bool)> = range.clone().map(|k| (err(k).to_degrees(), side_stance(name, k))).collect();
        let st = || all.iter().filter(|(_, s)| *s).map(|(e, _)| *e);
        let sw = || all.iter().filter(|(_, s)| !*s).map(|(e, _)| *e);
        let values = [
            rms(all.iter().map(|(e, _)| *e)),
            max_abs(all.iter().map(|(e, _)| *e)),
            rms(st()),
            max_abs(st()),
            rms(sw()),
            max_abs(sw()),
        ];
        for ((_, map), v) in angle.iter_mut().zip(values) {
            map.insert(name.clone(), num(v));
        }
    }

    // Torques against inverse dynamics, at the ID table's times (simulated torque linear between samples).
    let id = &r.inverse_dynamics;
    let interp = |c: usize, t: f64| -> f64 {
        let x = ((t - r.time[0]) / h).clamp(0.0, (r.time.len() - 1) as f64);
        let k = (x.floor() as usize).min(r.time.len().saturating_sub(2));
        let s = x - k as f64;
        r.tau[k][c] * (1.0 - s) + r.tau[(k + 1).min(r.time.len() - 1)][c] * s
    };
    let (mut corr, mut diff) = (Map::new(), Map::new());
    for (c, name) in r.coordinate_names.iter().enumerate() {
        let label = if r.rotational[c] { format!("{name}_moment") } else { format!("{name}_force") };
        let Ok(col) = id.column(&label) else { continue };
        let sim: Vec<f64> = id.time().iter().map(|&t| interp(c, t)).collect();
        corr.insert(name.clone(), num(correlation(&sim, col)));
        diff.insert(name.clone(), num(rms(sim.iter().zip(col).map(|(a, b)| a - b))));
    }

    // Residuals.
    let axis = |off: usize, f: &dyn Fn(&mut dyn Iterator<Item = f64>) -> Option<f64>| {
        let mut m = Map::new();
        for (a, name) in ["x", "y", "z"].iter().enumerate() {
            m.insert(name.to_string(), num(f(&mut range.clone().map(|k| r.residuals[k][off + a]))));
        }
        Value::Object(m)
    };
    let peak = |it: &mut dyn Iterator<Item = f64>| max_abs(it);
    let rmsf = |it: &mut dyn Iterator<Item = f64>| rms(it);

    let mut out = Map::new();
    out.insert("schema_version".into(), json!(METRICS_SCHEMA_VERSION));
    out.insert("model".into(), json!(r.model_name));
    out.insert("body_mass_kg".into(), json!(r.body_mass));
    out.insert("time_range_s".into(), json!([r.time_range.0, r.time_range.1]));
    out.insert("feet".into(), json!(r.feet.iter().map(|f| f.body.clone()).collect::<Vec<_>>()));
    out.insert("coordinates".into(), json!(r.coordinate_names));
    out.insert(
        "bodies".into(),
        json!(r
            .bodies
            .iter()
            .map(|(name, parent)| json!({"name": name, "parent": parent.map(|p| r.bodies[p].0.clone())}))
            .collect::<Vec<_>>()),
    );
    out.insert("stance".into(), Value::Object(stance));
    for (k, m) in per_foot.into_iter().chain(angle) {
        out.insert(k.into(), Value::Object(m));
    }
    out.insert("coordinate_translation_rms_mm".into(), Value::Object(translation_rms));
    out.insert("torque_correlation_vs_id".into(), Value::Object(corr));
    out.insert("torque_rms_diff_vs_id".into(), Value::Object(diff));
    out.insert("residual_force_peak_n".into(), axis(0, &peak));
    out.insert("residual_force_rms_n".into(), axis(0, &rmsf));
    out.insert("residual_moment_peak_nm".into(), axis(3, &peak));
    out.insert("residual_moment_rms_nm".into(), axis(3, &rmsf));
    let w = &r.wall_time;
    out.insert(
        "wall_time_s".into(),
        json!({"filter": w.filter, "measured_feet": w.measured_feet, "optimal_feet": w.optimal_feet,
               "simulate": w.simulate, "metrics": w.metrics, "total": w.total}),
    );
    out.insert(
        "optimal_feet_unconverged_samples".into(),
        json!(r.feet.iter().zip(&r.optimal_feet_unconverged).map(|(f, n)| (f.body.clone(), json!(n))).collect::<Map<_, _>>()),
    );
    out.insert("regularised_steps".into(), json!(r.regularised_steps));
    out.insert("halved_steps".into(), json!(r.halved_steps));
    out.insert("motion_repeated_instants_s".into(), json!(r.motion_repeated_instants));
    out.insert(
        "belt_velocity_estimate".into(),
        r.belt_estimate.map_or(Value::Null, |e| {
            json!({"velocity_m_s": [e.velocity.x, e.velocity.y, e.velocity.z], "samples": e.samples, "spread_m_s": e.spread})
        }),
    );
    let o = &settings.optimisation;
    let b = &r.belt_velocity;
    let spring_zero = match &o.law {
        ContactLaw::Anderson(l) => json!(format!("{:?}", l.spring_zero_update())),
        _ => Value::Null,
    };
    let refinement = o.refinement.map_or(Value::Null, |f| {
        json!({"force_scale": f.force_scale, "moment_scale": f.moment_scale, "acceleration_scale": f.acceleration_scale,
               "deviation_scale": f.deviation_scale, "margin": f.margin, "max_iterations": f.max_iterations})
    });
    out.insert(
        "settings".into(),
        json!({"contact_law": o.law.name(), "spring_zero_update": spring_zero, "optimal_feet_refinement": refinement,
               "weak_direction_stiffness": o.weak_direction_stiffness, "parallel": o.parallel, "sample_rate_hz": o.sample_rate, "substeps": settings.substeps,
               "dt_s": settings.dt(), "belt_velocity_m_s": [b.x, b.y, b.z], "belt_velocity_estimated": settings.estimate_belt,
               "sole_depth_m": o.sole_depth, "level_soles": settings.level_soles,
               "sole_pairs": o.sole_pairs.iter()
                   .map(|p| json!({"forward": p.forward, "lateral": p.lateral, "half_width": p.half_width, "lift": p.lift, "on_toes": p.on_toes}))
                   .collect::<Vec<_>>(),
               "stance_threshold_n": settings.stance_threshold, "lowpass_hz": settings.lowpass_hz,
               "foot_kp": settings.controller.foot_kp, "foot_kv": settings.controller.foot_kv,
               "joint_kp": settings.controller.joint_kp, "joint_kv": settings.controller.joint_kv,
               "joint_tracking": format!("{:?}", settings.controller.joint_tracking),
               "expected_wrench": format!("{:?}", settings.expected_wrench),
               "reference_load_weight": settings.reference_load_weight,
               "reference_transition_s_weight": [settings.reference_transition.0, settings.reference_transition.1],
               "distal_joint_kp": settings.distal_joint_kp,
               "coordinate_gains": settings.controller.coordinate_gains.iter()
                   .map(|g| json!({"coordinate": g.coordinate, "kp": g.kp, "kv": g.kv})).collect::<Vec<_>>()}),
    );
    Ok(Value::Object(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_and_rms_behave() {
        assert!((correlation(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]).unwrap() - 1.0).abs() < 1e-15);
        assert!((correlation(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]).unwrap() + 1.0).abs() < 1e-15);
        assert_eq!(correlation(&[1.0, 1.0], &[1.0, 2.0]), None);
        assert!((rms([3.0, 4.0].into_iter()).unwrap() - (12.5f64).sqrt()).abs() < 1e-15);
        assert_eq!(max_abs([-3.0, 2.0].into_iter()), Some(3.0));
        assert_eq!(intervals(&[0.0, 1.0, 2.0, 3.0], &[false, true, true, false]), vec![[1.0, 2.0]]);
    }

    /// A point loaded for four samples on a belt at −1 m/s: it rides with the belt while its
    /// spring stretches 2 mm (its set point rides too), then slides 3 mm with its set point.
    #[test]
    fn sliding_splits_into_stretch_and_set_point_travel() {
        let (h, belt) = (0.01, Vector3::new(-1.0, 0.0, 0.0));
        let sample = |k: usize, load: f64, slip: f64, set_point_shift: f64| PointSample {
            position: Vector3::zeros(),
            height: 0.0,
            normal_force: load,
            slip: Vector3::new(slip, 0.0, 0.0),
            set_point: belt * (h * k as f64) + Vector3::new(set_point_shift, 0.0, 0.0),
        };
        // Stretch: 2 mm over the first two steps (slip 0.1 m/s), the set point fixed on the belt;
        // then 3 mm of sliding (slip 0.3 m/s over one step) that the set point follows.
        let points: Vec<Vec<PointSample>> = vec![
            vec![sample(0, 0.0, 0.0, 0.0)],
            vec![sample(1, 100.0, 0.1, 0.0)],
            vec![sample(2, 100.0, 0.1, 0.0)],
            vec![sample(3, 100.0, 0.3, 0.003)],
            vec![sample(4, 0.0, 0.0, 0.003)],
        ];
        let (all, set_point) = sliding(&points, 10.0, h, &belt, true);
        assert!((all - 0.005).abs() < 1e-15 && (set_point - 0.003).abs() < 1e-15, "{all} {set_point}");
        // A law without a set point slides by all of it.
        assert_eq!(sliding(&points, 10.0, h, &belt, false), (all, all));
    }

    #[test]
    fn the_static_height_carries_the_load() {
        let law: ContactLaw = osc_contact::AndersonLaw::default().into();
        let h = static_height(&law, 100.0);
        if let ContactLaw::Anderson(a) = &law {
            assert!((h - a.static_height(100.0)).abs() < 1e-12, "{h} vs {}", a.static_height(100.0));
        }
    }
}
