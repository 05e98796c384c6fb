//! A rigid foot (a free-floating 1.2 kg body on eight sole points) under a known vertical load,
//! simulated with osc-core's forward dynamics and a semi-implicit Euler step, settles at the
//! height each law predicts analytically from `F_n(h) = load / 8`.

#[path = "contact_support/mod.rs"]
mod support;

use osc::contact::*;
use osc::core::spatial::{Force, Vector3};
use osc::core::*;
use support::{free_body, free_q, G};

const MASS: f64 = 1.2;
const LOAD: f64 = 600.0; // N, pressing straight down through the centre of mass
const GROUND_Y: f64 = -0.0075;

/// Eight points symmetric about the centre of mass (x = 0.01, z = 0) `depth` below the origin.
fn sole(depth: f64) -> Vec<PointSpec> {
    [-0.08, -0.02, 0.04, 0.10].iter().flat_map(|&x| [-0.035, 0.035].map(|z| PointSpec::new("foot", [x, -depth, z]))).collect()
}

/// Gerritsen at rest: `k d³ + d = F` (Cardano; the `+d` is the 1 N/m term `−y`).
fn gerritsen_depth(k: f64, f: f64) -> f64 {
    let (p, q) = (1.0 / k, -f / k);
    let r = (q * q / 4.0 + p * p * p / 27.0).sqrt();
    (-q / 2.0 + r).cbrt() + (-q / 2.0 - r).cbrt()
}

/// Hunt–Crossley at rest: the indentation δ with `A (δ² + c_f)^(3/4) (½ + ½ tanh(b_d δ)) σ_v = F`,
/// by bisection on the published formula.
fn hunt_crossley_indentation(f: f64) -> f64 {
    let (r, e, c, cf, bd, bv): (f64, f64, f64, f64, f64, f64) = (0.032, 1e6, 2.0, 1e-5, 300.0, 50.0);
    let k = 0.5 * e.powf(2.0 / 3.0);
    let a = 4.0 / 3.0 * k * (r * k).sqrt();
    let sv = 0.5 + 0.5 * (bv * 2.0 / (3.0 * c)).tanh();
    let force = |d: f64| a * (d * d + cf).powf(0.75) * (0.5 + 0.5 * (bd * d).tanh()) * sv;
    let (mut lo, mut hi) = (0.0, 0.1);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if force(mid) < f {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// Simulates `t_end` seconds from rest with the body points `start` above the ground; returns
/// the final point heights, the configuration, the velocities and the contact output.
fn settle(law: ContactLaw, depth: f64, start: f64, t_end: f64, dt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, ContactOutput) {
    let model = free_body(MASS, [0.01, 0.0, 0.0]);
    let ground = Ground::new(Vector3::new(0.0, GROUND_Y, 0.0), Vector3::y(), Vector3::zeros()).unwrap();
    let contact = ContactModel::builder()
        .law(law)
        .ground(ground)
        .foot(FootSpec::explicit("foot", "foot", sole(depth)))
        .build(&model)
        .unwrap();
    let mut data = Data::new(&model);
    let mut q = free_q([0.0, GROUND_Y + depth + start, 0.0], [0.0, 0.3, 0.0]);
    let mut v = vec![0.0; 6];
    let tau = vec![0.0; 6];
    let mut q_next = q.clone();
    let mut dq = vec![0.0; 6];
    forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
    let mut state = contact.new_state(&model, &data).unwrap();
    let mut out = ContactOutput::new(&contact);
    let mut fext = vec![Force::zero(); model.njoints()];
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
        contact.evaluate(&model, &data, &state, &mut out).unwrap();
        // The load, straight down through the centre of mass, about the world origin.
        let com = data.o_m_i[1].transform_point(&Vector3::new(0.01, 0.0, 0.0));
        let load = Vector3::new(0.0, -LOAD, 0.0);
        fext[1] = out.body_wrenches[1] + Force::new(load, com.cross(&load));
        let a = forward_dynamics(&model, &mut data, &q, &v, &tau, Some(&fext)).unwrap();
        for k in 0..6 {
            v[k] += dt * a[k];
            dq[k] = dt * v[k];
        }
        integrate(&model, &q, &dq, &mut q_next).unwrap();
        q.copy_from_slice(&q_next);
        contact.advance_state(&mut state, &out, dt).unwrap();
    }
    forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
    contact.evaluate(&model, &data, &state, &mut out).unwrap();
    let heights = out.points.iter().map(|p| p.kinematics.height).collect();
    (heights, q, v, out)
}

#[test]
fn a_loaded_foot_settles_at_the_penetration_the_law_predicts() {
    let per_point = (MASS * G + LOAD) / 8.0;
    let hc = HuntCrossleyLaw::default();
    let cases: Vec<(ContactLaw, f64, f64, &str)> = vec![
        // (law, depth of the points below the body origin, predicted rest height of the points, name)
        (GerritsenLaw::default().into(), 0.01, -gerritsen_depth(5e7, per_point), "Gerritsen: h = −d, 5·10⁷ d³ + d = F"),
        (AndersonLaw::default().into(), 0.01, 0.0065905 - (per_point / 0.5336).ln() / 1150.0, "Anderson: h = d0 − ln(F/d1)/d2"),
        (hc.clone().into(), 0.01 - hc.radius(), hc.radius() - hunt_crossley_indentation(per_point), "Hunt–Crossley: h = R − δ"),
    ];
    for (law, depth, h_star, what) in cases {
        let name = law.name();
        // Released from rest 4 mm above contact (the sphere bottoms, for the sphere law).
        let start = 0.004 + if let ContactLaw::HuntCrossley(l) = &law { l.radius() } else { 0.0 };
        // The friction laws are stiff in slip (Gerritsen: μ F_n/(2 v0) ≈ 3800 N·s/m per point), so
        // the explicit step must stay well below 2 I/c for the yaw mode.
        let (heights, q, v, out) = settle(law, depth, start, 0.5, 1e-5);
        let grf = &out.feet[0].grf;
        println!(
            "{what}: F = {per_point:.3} N per point, predicted h = {:.6} mm, simulated {:.6} … {:.6} mm; total normal force {:.3} N (load {:.3} N)",
            h_star * 1e3,
            heights.iter().cloned().fold(f64::INFINITY, f64::min) * 1e3,
            heights.iter().cloned().fold(f64::NEG_INFINITY, f64::max) * 1e3,
            grf.normal_force,
            MASS * G + LOAD
        );
        for (k, h) in heights.iter().enumerate() {
            assert!((h - h_star).abs() < 1e-6, "{name}: point {k} at {h} m, predicted {h_star} m");
        }
        assert!(v.iter().all(|x| x.abs() < 1e-5), "{name}: still moving {v:?}");
        assert!((grf.normal_force - (MASS * G + LOAD)).abs() < 1e-3, "{name}: {grf:?}");
        // The centre of pressure lies under the centre of mass, no free moment, no shear.
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let com = rot * Vector3::new(0.01, 0.0, 0.0) + Vector3::new(q[0], q[1], q[2]);
        assert!(grf.loaded && (grf.cop.y - GROUND_Y).abs() < 1e-12);
        assert!((grf.cop.x - com.x).abs() < 1e-6 && (grf.cop.z - com.z).abs() < 1e-6, "{name}: COP {:?} vs COM {com:?}", grf.cop);
        assert!((grf.force - Vector3::y() * grf.normal_force).norm() < 1e-3, "{name}: shear {:?}", grf.force);
        assert!(grf.normal_moment.abs() < 1e-4, "{name}: {grf:?}");
    }
}
