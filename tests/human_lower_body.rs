//! The built-in human lower-body model: masses, centres of mass and inertias against the
//! tables and their scaling laws, gait2392's names, order and sign conventions, the dynamics
//! identities, the default sole layout on the ground, and the refused arguments.

mod common;

use common::{random_configuration, rel_err, Rng};
use nalgebra::DVector;
use osc::contact::{ContactModel, SoleLayout};
use osc::core::spatial::{Inertia, Se3, Vector3};
use osc::core::*;
use osc::io::human_lower_body::{HEIGHT_RANGE, MASS_RANGE};
use osc::io::osim::OsimModel;
use osc::io::{human_lower_body, HumanLowerBody, IoError};

const BODIES: [&str; 11] =
    ["pelvis", "femur_r", "tibia_r", "talus_r", "calcn_r", "toes_r", "femur_l", "tibia_l", "talus_l", "calcn_l", "toes_l"];

fn inertia_of(m: &OsimModel, body: &str) -> Inertia {
    let f = m.model.frame(m.model.frame_id(body).unwrap()).unwrap();
    *m.model.body_inertia(f.joint)
}

/// World placement of frame `name` at `q`.
fn placement(m: &Model, q: &[f64], name: &str) -> Se3 {
    let mut d = Data::new(m);
    frame_placement(m, &mut d, q, m.frame_id(name).unwrap()).unwrap()
}

fn standing(m: &OsimModel) -> Vec<f64> {
    m.coordinates.iter().map(|c| c.default_value).collect()
}

#[test]
fn prints_the_default_figures() {
    let h = HumanLowerBody::default();
    let m = h.build().unwrap();
    let f = h.figures();
    println!("height {} m, mass {} kg", h.height(), h.mass());
    for b in BODIES {
        let y = inertia_of(&m, b);
        let c = y.com();
        let i = y.inertia_at_com();
        println!("{b:<8} {:7.3} kg  com ({:+.4} {:+.4} {:+.4})  I diag ({:.5} {:.5} {:.5})", y.mass, c.x, c.y, c.z, i[(0, 0)], i[(1, 1)], i[(2, 2)]);
    }
    println!(
        "thigh {:.4} shank {:.4} foot {:.4} heel-MTP {:.4} heel-ankle {:.4} ankle height {:.4} sole depth {:.4} hip height {:.4} hip separation {:.4}",
        f.thigh_length, f.shank_length, f.foot_length, f.heel_to_mtp, f.heel_to_ankle, f.ankle_height, f.sole_depth, f.hip_height, f.hip_separation
    );
}

#[test]
fn body_masses_sum_to_the_body_mass_and_follow_de_leva() {
    for (height, mass) in [(1.75, 75.0), (1.52, 48.3), (2.05, 131.0)] {
        let m = human_lower_body(height, mass).unwrap();
        assert!((m.model.total_mass() - mass).abs() <= 1e-12 * mass, "total {} vs {mass}", m.model.total_mass());
        for side in ["r", "l"] {
            let leg = |b: &str| inertia_of(&m, &format!("{b}_{side}")).mass;
            assert!((leg("femur") - 0.1416 * mass).abs() < 1e-12 * mass);
            assert!((leg("tibia") - 0.0433 * mass).abs() < 1e-12 * mass);
            let foot = leg("talus") + leg("calcn") + leg("toes");
            assert!((foot - 0.0137 * mass).abs() < 1e-12 * mass, "foot {foot}");
        }
        // The pelvis carries the head, arms and trunk: de Leva's 60.28 %.
        assert!((inertia_of(&m, "pelvis").mass - 0.6028 * mass).abs() < 1e-9 * mass);
    }
}

#[test]
fn segment_figures_match_the_tables() {
    let (height, mass) = (1.75, 75.0);
    let m = human_lower_body(height, mass).unwrap();
    let femur = inertia_of(&m, "femur_r");
    let thigh = 0.245 * height;
    assert!((femur.com() - Vector3::new(0.0, -0.4095 * thigh, 0.0)).norm() < 1e-12);
    let i = femur.inertia_at_com();
    let r = |k: f64| femur.mass * (k * thigh).powi(2);
    assert!((i[(0, 0)] - r(0.329)).abs() < 1e-12 && (i[(1, 1)] - r(0.149)).abs() < 1e-12 && (i[(2, 2)] - r(0.329)).abs() < 1e-12);
    let tibia = inertia_of(&m, "tibia_r");
    let shank = 0.246 * height;
    assert!((tibia.com().y + 0.4459 * shank).abs() < 1e-12);
    assert!((tibia.inertia_at_com()[(2, 2)] - tibia.mass * (0.249 * shank).powi(2)).abs() < 1e-12);
    // Joint centres: knee 0.245 H below the hip, ankle 0.246 H below the knee, hip 0.530 H up.
    let q = standing(&m);
    let p = |b: &str| placement(&m.model, &q, b).trans;
    assert!(((p("femur_r") - p("tibia_r")).y - thigh).abs() < 1e-12);
    assert!(((p("tibia_r") - p("talus_r")).y - shank).abs() < 1e-12);
    assert!((p("talus_r").y - 0.039 * height).abs() < 1e-12, "ankle height {}", p("talus_r").y);
    assert!((p("femur_r").y - 0.530 * height).abs() < 1e-12);
    assert!((p("femur_r").z - p("femur_l").z - 0.5 * 0.191 * height).abs() < 1e-12);
}

/// The talus, calcaneus and toes at the neutral pose are de Leva's whole foot: its mass, its
/// centre of mass 44.15 % of the foot length from the heel, its radii of gyration.
#[test]
fn the_three_foot_bodies_together_are_de_levas_foot() {
    let height = 1.75;
    let m = human_lower_body(height, 75.0).unwrap();
    let q = standing(&m);
    let heel = placement(&m.model, &q, "calcn_r");
    let mut foot = Inertia::zero();
    for b in ["talus_r", "calcn_r", "toes_r"] {
        let x = heel.inverse() * placement(&m.model, &q, b);
        foot += x.act_inertia(&inertia_of(&m, b));
    }
    let lf = 0.152 * height;
    assert!((foot.mass - 0.0137 * 75.0).abs() < 1e-12);
    assert!((foot.com().x - 0.4415 * lf).abs() < 1e-12, "foot com x {}", foot.com().x);
    let i = foot.inertia_at_com();
    let r = |k: f64| foot.mass * (k * lf).powi(2);
    for (a, k) in [(0, 0.124), (1, 0.257), (2, 0.245)] {
        assert!((i[(a, a)] - r(k)).abs() < 1e-12, "axis {a}: {} vs {}", i[(a, a)], r(k));
    }
}

#[test]
fn masses_scale_with_body_mass_lengths_with_height_inertias_with_m_l_squared() {
    let base = human_lower_body(1.75, 75.0).unwrap();
    let (kh, km) = (1.9 / 1.75, 90.0 / 75.0);
    let heavier = human_lower_body(1.75, 90.0).unwrap();
    let taller = human_lower_body(1.9, 75.0).unwrap();
    for b in BODIES {
        let (y0, ym, yh) = (inertia_of(&base, b), inertia_of(&heavier, b), inertia_of(&taller, b));
        assert!((ym.mass / y0.mass - km).abs() < 1e-12, "{b}: mass ratio {}", ym.mass / y0.mass);
        assert!((ym.com() - y0.com()).norm() < 1e-12, "{b}: the com moved with the mass");
        assert!((yh.mass - y0.mass).abs() < 1e-12, "{b}: the mass changed with the height");
        assert!((yh.com() - y0.com() * kh).norm() < 1e-12, "{b}: com not ∝ height");
        let (i0, im, ih) = (y0.inertia_at_com(), ym.inertia_at_com(), yh.inertia_at_com());
        assert!((im - i0 * km).amax() < 1e-12 * i0.amax(), "{b}: inertia not ∝ mass");
        assert!((ih - i0 * kh * kh).amax() < 1e-12 * i0.amax(), "{b}: inertia not ∝ L²");
    }
    let (q0, qh) = (standing(&base), standing(&taller));
    for b in BODIES {
        let (p0, ph) = (placement(&base.model, &q0, b).trans, placement(&taller.model, &qh, b).trans);
        assert!((ph - p0 * kh).norm() < 1e-12, "{b}: joint centre not ∝ height");
    }
    let sole = |h: f64| HumanLowerBody::new(h, 75.0).unwrap().sole_depth();
    assert!((sole(1.9) / sole(1.75) - kh).abs() < 1e-12);
}

#[test]
fn coordinates_are_gait2392s_without_the_lumbar_ones() {
    let m = human_lower_body(1.75, 75.0).unwrap();
    let mut expected: Vec<String> =
        ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz"].map(String::from).to_vec();
    for side in ["r", "l"] {
        for c in ["hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle", "subtalar_angle", "mtp_angle"] {
            expected.push(format!("{c}_{side}"));
        }
    }
    assert_eq!(m.model.nv(), 20);
    assert_eq!(m.model.nq(), 20);
    assert_eq!(m.model.dof_names(), expected.as_slice());
    let names: Vec<&str> = m.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, expected.iter().map(String::as_str).collect::<Vec<_>>());
    for b in BODIES.iter().chain(&["ground"]) {
        m.model.frame_id(b).unwrap_or_else(|e| panic!("{b}: {e}"));
    }
    assert_eq!(m.model.gravity(), Vector3::new(0.0, -9.80665, 0.0));
    for c in &m.coordinates {
        assert!(c.range[0] < c.default_value + 1e-12 && c.default_value < c.range[1], "{}: default outside its range", c.name);
    }
    assert_eq!(m.coordinate("pelvis_ty").unwrap().default_value, HumanLowerBody::default().hip_height());
}

/// gait2392's signs: the same positive angle moves both legs the same anatomical way.
#[test]
fn joint_angles_have_gait2392s_signs_on_both_sides() {
    let m = human_lower_body(1.75, 75.0).unwrap();
    let q0 = standing(&m);
    let moved = |coord: &str, angle: f64, frame: &str, point: [f64; 3]| -> Vector3<f64> {
        let mut q = q0.clone();
        q[m.model.dof_index(coord).unwrap()] = angle;
        let at = |q: &[f64]| placement(&m.model, q, frame).transform_point(&Vector3::from(point));
        at(&q) - at(&q0)
    };
    for (side, lateral) in [("r", 1.0), ("l", -1.0)] {
        let s = |n: &str| format!("{n}_{side}");
        // Hip flexion: the knee forward; adduction: the knee towards the midline.
        assert!(moved(&s("hip_flexion"), 0.3, &s("tibia"), [0.0; 3]).x > 0.05);
        assert!(moved(&s("hip_adduction"), 0.3, &s("tibia"), [0.0; 3]).z * lateral < -0.05);
        // Internal rotation: the toes turn towards the midline.
        assert!(moved(&s("hip_rotation"), 0.3, &s("toes"), [0.0; 3]).z * lateral < -0.01);
        // Knee: positive is extension (beyond straight), so flexion (negative) takes the ankle back.
        assert!(moved(&s("knee_angle"), -0.5, &s("talus"), [0.0; 3]).x < -0.1);
        // Ankle dorsiflexion and MTP extension lift the toes.
        assert!(moved(&s("ankle_angle"), 0.3, &s("toes"), [0.0; 3]).y > 0.02);
        assert!(moved(&s("mtp_angle"), 0.3, &s("toes"), [0.05, 0.0, 0.0]).y > 0.01);
        // Subtalar inversion: the medial border of the sole rises, the lateral one drops.
        let medial = moved(&s("subtalar_angle"), 0.3, &s("calcn"), [0.1, -0.02, -0.04 * lateral]);
        let lat = moved(&s("subtalar_angle"), 0.3, &s("calcn"), [0.1, -0.02, 0.04 * lateral]);
        assert!(medial.y - lat.y > 0.01, "{side}: medial {medial:?} lateral {lat:?}");
    }
}

#[test]
fn mass_matrix_is_positive_definite_and_rnea_is_m_a_plus_h() {
    for (height, mass) in [(1.75, 75.0), (1.6, 55.0)] {
        let m = human_lower_body(height, mass).unwrap().model;
        let mut data = Data::new(&m);
        let mut rng = Rng::new(11);
        for _ in 0..20 {
            let q = random_configuration(&m, &mut rng);
            let v = rng.vec(m.nv(), -2.0, 2.0);
            let a = rng.vec(m.nv(), -5.0, 5.0);
            let mm = crba(&m, &mut data, &q).unwrap().clone();
            assert_eq!(mm, mm.transpose(), "M not symmetric");
            assert!(mm.clone().cholesky().is_some(), "M not positive definite");
            let h = nonlinear_effects(&m, &mut data, &q, &v).unwrap().clone();
            let tau = rnea(&m, &mut data, &q, &v, &a, None).unwrap().clone();
            let expected = &mm * DVector::from_column_slice(&a) + h;
            let e = rel_err(tau.as_slice(), expected.as_slice());
            assert!(e < 1e-10, "rnea − (M a + h): relative {e:e}");
        }
    }
}

/// Standing at the neutral pose with the pelvis at its default height, the 16 points of the
/// default layout (with the model's sole depth) lie on the ground plane y = 0.
#[test]
fn the_default_sole_layout_lies_on_the_ground_when_standing() {
    for height in [1.75, 1.55, 2.0] {
        let h = HumanLowerBody::new(height, 70.0).unwrap();
        let m = h.build().unwrap();
        let layout = SoleLayout::default().with_sole_depth(h.sole_depth());
        let q = standing(&m);
        let mut n = 0;
        for (foot, heel, toes) in [("right", "calcn_r", "toes_r"), ("left", "calcn_l", "toes_l")] {
            for p in layout.points(&m.model, foot, heel, toes, 0.0).unwrap() {
                let w = placement(&m.model, &q, &p.frame).transform_point(&p.position);
                assert!(w.y.abs() < 1e-12, "{foot}: point {:?} on {} is at y = {}", p.position, p.frame, w.y);
                n += 1;
            }
        }
        assert_eq!(n, 16);
        // The contact model takes it as it takes gait2392's feet.
        let contact = ContactModel::builder().opensim_feet(layout).build(&m.model).unwrap();
        assert_eq!(contact.npoints(), 16);
        // And the model stands still there: a heel origin is one sole depth above the ground.
        assert!((placement(&m.model, &q, "calcn_r").trans.y - h.sole_depth()).abs() < 1e-12);
    }
}

/// A lateral offset moves each foot's pair to that foot's outside: +z (right) on the right foot,
/// −z on the left (gait2392's axes: x forward, y up, z right), by `lateral · L`.
#[test]
fn lateral_offsets_point_outwards_on_both_feet() {
    let h = HumanLowerBody::new(1.75, 75.0).unwrap();
    let m = h.build().unwrap();
    let q = standing(&m);
    let base = SoleLayout::default().with_sole_depth(h.sole_depth());
    let mut pairs = base.pairs;
    pairs[2].lateral = 0.1;
    let world = |layout: SoleLayout| -> Vec<Vector3<f64>> {
        let c = ContactModel::builder().opensim_feet(layout).build(&m.model).unwrap();
        let mut data = osc::core::Data::new(&m.model);
        osc::core::forward_kinematics(&m.model, &mut data, &q).unwrap();
        c.points().iter().map(|p| data.o_m_i[p.joint].transform_point(&p.local)).collect()
    };
    let (a, b) = (world(base), world(base.with_pairs(pairs)));
    // L: the heel-to-MTP length along the sole, from the default pairs at 0.10 and 1.22.
    let l = (a[6].x - a[0].x) / (1.22 - 0.10);
    for (k, (pa, pb)) in a.iter().zip(&b).enumerate() {
        let shift = pb - pa;
        let expect = match k {
            4 | 5 => 0.1 * l,    // right metatarsal pair
            12 | 13 => -0.1 * l, // left metatarsal pair
            _ => 0.0,
        };
        assert!((shift.z - expect).abs() < 1e-12 && shift.x.abs() < 1e-12 && shift.y.abs() < 1e-12, "point {k}: {shift:?}");
    }
}

#[test]
fn implausible_heights_and_masses_are_refused() {
    for (height, mass) in [(f64::NAN, 75.0), (0.0, 75.0), (-1.75, 75.0), (0.5, 75.0), (3.0, 75.0), (f64::INFINITY, 75.0)] {
        let e = human_lower_body(height, mass).unwrap_err();
        assert!(matches!(e, IoError::Anthropometry { quantity: "height", .. }), "{height}: {e}");
    }
    for mass in [f64::NAN, 0.0, -75.0, 5.0, 1000.0] {
        let e = HumanLowerBody::new(1.75, mass).unwrap_err();
        assert!(matches!(e, IoError::Anthropometry { quantity: "mass", .. }), "{mass}: {e}");
        assert!(e.to_string().contains("kg"), "{e}");
    }
    for (h, m) in [(HEIGHT_RANGE[0], MASS_RANGE[0]), (HEIGHT_RANGE[1], MASS_RANGE[1])] {
        human_lower_body(h, m).unwrap();
    }
}
