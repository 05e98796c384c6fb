//! The contact model on whole models: the ground and its errors, the default sole layout, the
//! force-plate summary against hand calculations (and OpenSim's own GRF file), the generalized
//! forces against Jᵀ w and RNEA, the model path against the rigid-foot path, and the belt.

#[path = "contact_support/mod.rs"]
mod support;

use nalgebra::DMatrix;
use osc::contact::*;
use osc::core::spatial::{Force, Inertia, Matrix3, Se3, Vector3};
use osc::core::*;
use support::{free_body, free_q, rel_err, subject01, Rng};

fn y_up(point_y: f64) -> Ground {
    Ground::new(Vector3::new(0.0, point_y, 0.0), Vector3::y(), Vector3::zeros()).unwrap()
}

/// A rectangle of points under a free body, `depth` below its origin (in its frame).
fn rectangle(frame: &str, depth: f64) -> Vec<PointSpec> {
    let mut v = Vec::new();
    for x in [-0.08, -0.02, 0.04, 0.10] {
        for z in [-0.03, 0.03] {
            v.push(PointSpec::new(frame, [x, -depth, z]));
        }
    }
    v
}

#[test]
fn ground_and_model_settings_are_validated() {
    let n = |v: [f64; 3]| Vector3::from(v);
    let e = Ground::new(n([0.0; 3]), n([0.0, 2.0, 0.0]), n([0.0; 3])).unwrap_err();
    assert!(matches!(e, ContactError::NonUnitNormal { norm, .. } if norm == 2.0), "{e}");
    let e = Ground::new(n([0.0; 3]), n([0.0, 1.0, 0.0]), n([-1.13, 0.1, 0.0])).unwrap_err();
    assert!(matches!(e, ContactError::BeltNotTangential { .. }), "{e}");
    let e = Ground::new(n([0.0, f64::NAN, 0.0]), n([0.0, 1.0, 0.0]), n([0.0; 3])).unwrap_err();
    assert!(matches!(e, ContactError::NonFiniteGround { what: "point", .. }), "{e}");
    assert!(matches!(Ground::from_gravity(Vector3::zeros()), Err(ContactError::NoGravity(_))));
    // The default: the normal opposes gravity, through the origin, whatever the axis.
    let g = Ground::from_gravity(Vector3::new(0.0, 0.0, -9.81)).unwrap();
    assert_eq!((*g.normal(), *g.point(), *g.belt_velocity()), (Vector3::z(), Vector3::zeros(), Vector3::zeros()));
    // An oblique unit normal and a tangential belt are fine.
    let s = 0.5f64.sqrt();
    let g = Ground::new(n([0.0; 3]), n([s, s, 0.0]), n([-0.7, 0.7, 0.3])).unwrap();
    assert!((g.height(&n([1.0, 1.0, 5.0])) - 2.0 * s).abs() < 1e-15);

    let model = free_body(1.2, [0.05, 0.0, 0.0]);
    let pts = rectangle("foot", 0.01);
    let err = |b: ContactModelBuilder| b.build(&model).unwrap_err();
    let e = err(ContactModel::builder());
    assert!(matches!(e, ContactError::NoFeet), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::explicit("r", "calcn_r", pts.clone())));
    assert!(matches!(&e, ContactError::UnknownBody { name, .. } if name == "calcn_r"), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::explicit("r", "foot", vec![PointSpec::new("heel", [0.0; 3])])));
    assert!(matches!(&e, ContactError::UnknownBody { name, .. } if name == "heel"), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::explicit("r", "foot", pts.clone())).foot(FootSpec::explicit(
        "r",
        "foot",
        pts.clone(),
    )));
    assert!(matches!(&e, ContactError::DuplicateFoot(f) if f == "r"), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::explicit("r", "foot", vec![])));
    assert!(matches!(&e, ContactError::EmptyFoot(f) if f == "r"), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::explicit(
        "r",
        "foot",
        vec![PointSpec::new("foot", [0.0, f64::INFINITY, 0.0])],
    )));
    assert!(matches!(e, ContactError::NonFinitePoint { index: 0, .. }), "{e}");
    let e = err(ContactModel::builder().cop_threshold(-1.0).foot(FootSpec::explicit("r", "foot", pts.clone())));
    assert!(matches!(e, ContactError::InvalidParameter { .. }), "{e}");
    let e = err(ContactModel::builder().foot(FootSpec::default_layout("r", "foot", "foot")));
    assert!(matches!(e, ContactError::Layout { .. }), "{e}");
    println!("{e}");

    // Buffers and states of another model are refused, not indexed out of bounds.
    let contact = ContactModel::builder().foot(FootSpec::explicit("r", "foot", pts)).build(&model).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics_velocity(&model, &mut data, &model.neutral(), &[0.0; 6]).unwrap();
    let mut state = contact.new_state(&model, &data).unwrap();
    let mut out = ContactOutput::new(&contact);
    contact.evaluate(&model, &data, &state, &mut out).unwrap();
    let two = free_body(1.0, [0.0; 3]);
    let other =
        ContactModel::builder().foot(FootSpec::explicit("r", "foot", rectangle("foot", 0.0)[..3].to_vec())).build(&two).unwrap();
    let mut out_other = ContactOutput::new(&other);
    let state_other = other.new_state(&two, &data).unwrap();
    assert!(matches!(contact.evaluate(&model, &data, &state_other, &mut out), Err(ContactError::PointCountMismatch { .. })));
    assert!(matches!(contact.evaluate(&model, &data, &state, &mut out_other), Err(ContactError::PointCountMismatch { .. })));
    assert!(matches!(contact.advance_state(&mut state, &out, f64::NAN), Err(ContactError::InvalidTimeStep(_))));
    assert!(matches!(contact.foot_id("left"), Err(ContactError::UnknownFoot(_))));
    if let Some(s01) = subject01() {
        let d01 = Data::new(&s01);
        assert!(matches!(contact.evaluate(&s01, &d01, &state, &mut out), Err(ContactError::ModelMismatch { .. })));
        assert!(matches!(contact.evaluate(&model, &d01, &state, &mut out), Err(ContactError::ModelMismatch { .. })));
    }
}

#[test]
fn default_layout_on_subject01_spans_each_sole_with_eight_points() {
    let Some(model) = subject01() else { return };
    let contact = ContactModel::builder().opensim_feet(SoleLayout::default()).build(&model).unwrap();
    assert_eq!(contact.npoints(), 16);
    let right = contact.foot(contact.foot_id("right").unwrap()).unwrap();
    assert_eq!((right.frame_name.as_str(), right.points.clone()), ("calcn_r", 0..8));
    let pts = &contact.points()[0..8];
    for (k, p) in pts.iter().enumerate() {
        println!("right {k}: {} {:.4?}", p.frame, p.frame_position.as_slice());
        assert_eq!(p.frame, if k < 6 { "calcn_r" } else { "toes_r" });
    }
    // calcn_r: origin at the heel, x forward, y up; the MTP (toes origin) at m = (0.1836, −0.0021, 0.0011).
    let m: Vector3<f64> = Vector3::new(0.183643, -0.00205417, 0.00110925);
    let along: Vector3<f64> = Vector3::new(m.x, 0.0, m.z);
    let l = along.norm();
    let (fwd, lat) = (along / l, (along / l).cross(&Vector3::y()));
    for (k, p) in pts.iter().enumerate() {
        let pair = SoleLayout::default().pairs[k / 2];
        let side = if k % 2 == 0 { -1.0 } else { 1.0 };
        let in_calcn = fwd * (pair.forward * l) + lat * (side * pair.half_width * l);
        // The toes points are in toes_r, whose origin is the MTP (same axes at the neutral pose).
        let expect = if pair.on_toes { in_calcn - m } else { in_calcn };
        assert!((p.frame_position - expect).norm() < 1e-7, "point {k}: {:?} vs {expect:?}", p.frame_position);
    }
    assert!((pts[0].frame_position - Vector3::new(0.1 * l, 0.0, -0.12 * l)).norm() < 2e-4);
    // At the neutral pose every point of a foot lies on one plane normal to gravity, 0 below calcn.
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &model.neutral()).unwrap();
    for foot in contact.feet() {
        let heel_y = get_frame_placement(&model, &data, foot.frame).unwrap().trans.y;
        for p in &contact.points()[foot.points.clone()] {
            let y = data.o_m_i[p.joint].transform_point(&p.local).y;
            assert!((y - heel_y).abs() < 1e-12, "{}: {y} vs {heel_y}", foot.name);
        }
    }
    // A sole depth lowers them all; the sphere law lifts its centres by its radius.
    let deep = ContactModel::builder().opensim_feet(SoleLayout::default().with_sole_depth(0.05)).build(&model).unwrap();
    let spheres =
        ContactModel::builder().law(HuntCrossleyLaw::default()).opensim_feet(SoleLayout::default()).build(&model).unwrap();
    for ((a, b), c) in contact.points().iter().zip(deep.points()).zip(spheres.points()) {
        let ya = data.o_m_i[a.joint].transform_point(&a.local).y;
        assert!((data.o_m_i[b.joint].transform_point(&b.local).y - (ya - 0.05)).abs() < 1e-12);
        assert!((data.o_m_i[c.joint].transform_point(&c.local).y - (ya + 0.032)).abs() < 1e-12);
    }
}

#[test]
fn default_layout_assumes_no_axis() {
    // A z-up world, a heel body whose frame is rotated, toes 0.2 m ahead along the sole.
    let mut b = ModelBuilder::new("z-up foot");
    b.gravity(Vector3::new(0.0, 0.0, -9.81));
    let rot = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -1.1, 0.7)).into_inner();
    let i = Inertia::from_com(1.0, Vector3::zeros(), Matrix3::identity() * 1e-3);
    let heel =
        b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::new(rot, Vector3::new(0.1, 0.2, 0.3)), i).unwrap();
    b.add_frame("heel", heel, Se3::identity()).unwrap();
    // The toes joint sits 0.2 m along world x and 0.01 m up, expressed in the heel frame.
    let mtp = rot.transpose() * Vector3::new(0.2, 0.0, 0.01);
    let toes = b
        .add_joint(heel, "mtp", JointKind::Revolute { axis: rot.transpose() * Vector3::y() }, Se3::from_translation(mtp), i)
        .unwrap();
    b.add_frame("toes", toes, Se3::identity()).unwrap();
    let model = b.build().unwrap();
    let contact = ContactModel::builder()
        .foot(FootSpec::default_layout("f", "heel", "toes").layout(SoleLayout::default().with_sole_depth(0.02)))
        .build(&model)
        .unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &model.neutral()).unwrap();
    let world: Vec<Vector3<f64>> = contact.points().iter().map(|p| data.o_m_i[p.joint].transform_point(&p.local)).collect();
    let origin = Vector3::new(0.1, 0.2, 0.3);
    for (k, x) in world.iter().enumerate() {
        let d = x - origin;
        // On the plane 2 cm below the heel origin, normal to gravity; along world x; widths along y.
        assert!((d.z + 0.02).abs() < 1e-12, "point {k}: {d:?}");
        let pair = SoleLayout::default().pairs[k / 2];
        let side = if k % 2 == 0 { -1.0 } else { 1.0 };
        // lateral = forward × up = x × z = −y.
        let expect = Vector3::new(pair.forward * 0.2, -side * pair.half_width * 0.2, -0.02);
        assert!((d - expect).norm() < 1e-12, "point {k}: {d:?} vs {expect:?}");
    }
}

/// A lifted pair (a rounded heel, upturned toes) sits `lift · L` above the sole plane, on either
/// body, the other pairs on it; a lateral offset moves a pair's centre along `forward × up` on a
/// right foot and the other way on a left one; a non-finite lift is refused naming the pair.
#[test]
fn lifted_pairs_sit_above_the_sole_plane() {
    let mut b = ModelBuilder::new("flat foot"); // z up (the default gravity)
    let i = Inertia::from_com(1.0, Vector3::zeros(), Matrix3::identity() * 1e-3);
    let heel = b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::identity(), i).unwrap();
    b.add_frame("heel", heel, Se3::identity()).unwrap();
    let toes = b
        .add_joint(heel, "mtp", JointKind::Revolute { axis: Vector3::z() }, Se3::from_translation(Vector3::new(0.2, 0.0, 0.0)), i)
        .unwrap();
    b.add_frame("toes", toes, Se3::identity()).unwrap();
    let model = b.build().unwrap();
    let pairs = [
        SolePair { forward: -0.1, lateral: 0.0, half_width: 0.1, lift: 0.05, on_toes: false },
        SolePair::flat(0.1, 0.12, false),
        SolePair { forward: 0.9, lateral: 0.1, half_width: 0.2, lift: 0.0, on_toes: false },
        SolePair { forward: 1.4, lateral: 0.0, half_width: 0.1, lift: 0.02, on_toes: true },
    ];
    let layout = SoleLayout::default().with_sole_depth(0.05).with_pairs(pairs);
    let contact = ContactModel::builder().foot(FootSpec::default_layout("f", "heel", "toes").layout(layout)).build(&model).unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &model.neutral()).unwrap();
    for (k, p) in contact.points().iter().enumerate() {
        let x = data.o_m_i[p.joint].transform_point(&p.local);
        let pair = pairs[k / 2];
        let side = if k % 2 == 0 { -1.0 } else { 1.0 };
        // lateral = forward × up = x × z = −y.
        let expect = Vector3::new(pair.forward * 0.2, -(pair.lateral + side * pair.half_width) * 0.2, pair.lift * 0.2 - 0.05);
        assert!((x - expect).norm() < 1e-12, "point {k}: {x:?} vs {expect:?}");
        assert_eq!(p.frame, if pair.on_toes { "toes" } else { "heel" });
    }
    let left = ContactModel::builder().foot(FootSpec::default_layout("f", "heel", "toes").layout(layout.left())).build(&model).unwrap();
    for (k, (a, b)) in contact.points().iter().zip(left.points()).enumerate() {
        let (xa, xb) = (data.o_m_i[a.joint].transform_point(&a.local), data.o_m_i[b.joint].transform_point(&b.local));
        let shift = 2.0 * pairs[k / 2].lateral * 0.2; // the centre mirrored: y = −lateral L → +lateral L
        assert!((xb.y - xa.y - shift).abs() < 1e-12 && (xb.x - xa.x).abs() < 1e-12, "point {k}: {xa:?} {xb:?}");
    }
    let mut bad = pairs;
    bad[3].lift = f64::NAN;
    let err = ContactModel::builder()
        .foot(FootSpec::default_layout("f", "heel", "toes").layout(layout.with_pairs(bad)))
        .build(&model)
        .unwrap_err();
    assert!(matches!(&err, ContactError::Layout { reason, .. } if reason.contains("pair 3")), "{err}");
    let odd = SoleLayout { lateral_sign: 0.5, ..layout };
    let err = ContactModel::builder().foot(FootSpec::default_layout("f", "heel", "toes").layout(odd)).build(&model).unwrap_err();
    assert!(matches!(&err, ContactError::Layout { reason, .. } if reason.contains("lateral sign 0.5")), "{err}");
}

#[test]
fn ground_reaction_matches_hand_calculations() {
    // The OpenSim treadmill surface: y = −0.0075 m, normal +y.
    let ground = y_up(-0.0075);
    // Three point forces (two on the plane, one 2 cm above it):
    let pf = [
        ([0.1, -0.0075, 0.0], [0.0, 300.0, 0.0]),
        ([0.3, -0.0075, 0.1], [10.0, 100.0, -20.0]),
        ([0.2, 0.0125, 0.0], [5.0, 0.0, 0.0]),
    ];
    let mut w = Force::zero();
    for (x, f) in pf {
        let (x, f) = (Vector3::from(x), Vector3::from(f));
        w += Force::new(f, x.cross(&f));
    }
    let grf = GroundReaction::from_wrench(&ground, &w, 1.0, &Vector3::zeros());
    // By hand: moment about p = (0, −0.0075, 0): (−10, 7, 59.9); F = (15, 400, −20);
    // COP − p = (n × M_p)/F_n = (59.9, 0, 10)/400; free moment 7 − (s × F)_y = 7 − 3.37 = 3.63.
    assert!(grf.loaded);
    assert!(rel_err(grf.force.as_slice(), &[15.0, 400.0, -20.0], 1.0) < 1e-15);
    assert!(rel_err(grf.cop.as_slice(), &[0.14975, -0.0075, 0.025], 1.0) < 1e-15, "{:?}", grf.cop);
    assert!(rel_err(grf.free_moment.as_slice(), &[0.0, 3.63, 0.0], 1.0) < 1e-14, "{:?}", grf.free_moment);
    assert!((grf.normal_moment - 3.63).abs() < 1e-14 && grf.normal_force == 400.0);
    // The summary stands for the same wrench.
    let back = grf.wrench();
    assert!(rel_err(back.to_vector().as_slice(), w.to_vector().as_slice(), 1.0) < 1e-14);
    // Below the threshold: no COP (the centroid's projection), no free moment.
    let light = GroundReaction::from_wrench(&ground, &(w * 1e-3), 1.0, &Vector3::new(0.4, 0.3, 0.2));
    assert!(
        !light.loaded && (light.cop - Vector3::new(0.4, -0.0075, 0.2)).norm() < 1e-15 && light.free_moment == Vector3::zeros()
    );

    // OpenSim's GRF file (subject01, right foot): force, point on the plane and a torque with only
    // a y component: turned into a wrench and back, the summary gives the file's point and torque.
    let Some(dir) = support::shared_dir() else { return };
    let grf_file = osc::io::storage::read_storage(dir.join("data/opensim-gait2392/subject01_walk1_grf.mot")).unwrap();
    let col = |n: &str| grf_file.column(n).unwrap().to_vec();
    let (fx, fy, fz, px, py, pz, ty) = (
        col("ground_force_vx"),
        col("ground_force_vy"),
        col("ground_force_vz"),
        col("ground_force_px"),
        col("ground_force_py"),
        col("ground_force_pz"),
        col("ground_torque_y"),
    );
    let mut checked = 0;
    for r in (0..grf_file.nrows()).filter(|&r| fy[r] > 50.0).step_by(7) {
        let file = GroundReaction {
            force: Vector3::new(fx[r], fy[r], fz[r]),
            cop: Vector3::new(px[r], py[r], pz[r]),
            free_moment: Vector3::new(0.0, ty[r], 0.0),
            ..Default::default()
        };
        let ours = GroundReaction::from_wrench(&ground, &file.wrench(), 1.0, &Vector3::zeros());
        assert!((ours.cop - file.cop).norm() < 1e-12 && (ours.normal_moment - ty[r]).abs() < 1e-9, "row {r}: {ours:?}");
        checked += 1;
    }
    assert!(checked > 50);
}

/// A subject01 configuration with velocities, and a ground through the mean height of the
/// contact points, so that about half of them press in.
/// With `rigid_toes` the MTP joints do not move (v = 0 there), as the rigid-foot path assumes.
fn loaded_subject01(model: &Model, law: ContactLaw, rng: &mut Rng, rigid_toes: bool) -> (ContactModel, Data, Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    let mut v = vec![0.0; model.nv()];
    for k in 0..model.nq() {
        q[k] += rng.uniform(-0.3, 0.3);
        v[k] = rng.uniform(-1.0, 1.0);
    }
    if rigid_toes {
        for c in ["mtp_angle_r", "mtp_angle_l"] {
            v[model.dof_index(c).unwrap()] = 0.0;
        }
    }
    let mut data = Data::new(model);
    forward_kinematics_velocity(model, &mut data, &q, &v).unwrap();
    let probe = ContactModel::builder().law(law.clone()).opensim_feet(SoleLayout::default()).build(model).unwrap();
    let mean_y =
        probe.points().iter().map(|p| data.o_m_i[p.joint].transform_point(&p.local).y).sum::<f64>() / probe.npoints() as f64;
    let ground = Ground::new(Vector3::new(0.0, mean_y, 0.0), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
    let contact = ContactModel::builder().law(law).ground(ground).opensim_feet(SoleLayout::default()).build(model).unwrap();
    (contact, data, q, v)
}

#[test]
fn generalized_forces_are_jacobian_transposed_wrenches() {
    let Some(model) = subject01() else { return };
    let mut rng = Rng::new(5);
    let laws: [ContactLaw; 3] =
        [GerritsenLaw::default().into(), AndersonLaw::default().into(), HuntCrossleyLaw::default().into()];
    for law in laws {
        for _ in 0..3 {
            let (contact, mut data, q, v) = loaded_subject01(&model, law.clone(), &mut rng, false);
            let mut state = contact.new_state(&model, &data).unwrap();
            // Stretch the Anderson springs a little so that their shear forces are not zero.
            for s in &mut state.points {
                s.set_point += Vector3::new(rng.uniform(-1e-3, 1e-3), 0.0, rng.uniform(-1e-3, 1e-3));
            }
            let mut out = ContactOutput::new(&contact);
            contact.evaluate(&model, &data, &state, &mut out).unwrap();
            assert!(out.points.iter().filter(|p| p.force.normal > 1.0).count() >= 4, "some points press in");
            // Σ over loaded bodies of J(body frame)ᵀ (wrench about the frame origin).
            let mut tau = vec![0.0; model.nv()];
            let mut jac = DMatrix::zeros(6, model.nv());
            for body in ["calcn_r", "toes_r", "calcn_l", "toes_l"] {
                let f = model.frame_id(body).unwrap();
                let joint = model.frame(f).unwrap().joint;
                let o = get_frame_placement(&model, &data, f).unwrap().trans;
                let w = out.body_wrench_about(joint, &o).unwrap().to_vector();
                get_frame_jacobian(&model, &data, f, ReferenceFrame::LocalWorldAligned, &mut jac).unwrap();
                let jt_w = jac.transpose() * w;
                for k in 0..model.nv() {
                    tau[k] += jt_w[k];
                }
            }
            assert!(rel_err(out.tau.as_slice(), &tau, 1.0) < 1e-12, "{}: τ vs Σ Jᵀ w", law.name());
            // RNEA with the body wrenches as external forces: τ(f_ext) = τ(0) − τ_c.
            let a = vec![0.3; model.nv()];
            let t0 = rnea(&model, &mut data, &q, &v, &a, None).unwrap().clone();
            let t1 = rnea(&model, &mut data, &q, &v, &a, Some(&out.body_wrenches)).unwrap().clone();
            let diff: Vec<f64> = (0..model.nv()).map(|k| t0[k] - t1[k]).collect();
            assert!(rel_err(out.tau.as_slice(), &diff, 1.0) < 1e-10, "{}: τ vs RNEA", law.name());
            // The feet's wrenches sum their points', and the foot frame wrench is the same wrench.
            for (fo, foot) in out.feet.iter().zip(contact.feet()) {
                let mut w = Force::zero();
                for p in &out.points[foot.points.clone()] {
                    w += Force::new(p.force_world, p.position.cross(&p.force_world));
                }
                assert!(rel_err(fo.wrench.to_vector().as_slice(), w.to_vector().as_slice(), 1.0) < 1e-13);
                let at = fo.wrench_about(&fo.frame_origin);
                assert!(rel_err(fo.wrench_at_frame.to_vector().as_slice(), at.to_vector().as_slice(), 1.0) < 1e-13);
            }
        }
    }
}

#[test]
fn the_rigid_foot_path_matches_the_model_path() {
    let Some(model) = subject01() else { return };
    let mut rng = Rng::new(8);
    let laws: [ContactLaw; 3] =
        [GerritsenLaw::default().into(), AndersonLaw::default().into(), HuntCrossleyLaw::default().into()];
    for law in laws {
        let (contact, data, _, _) = loaded_subject01(&model, law, &mut rng, true);
        let mut state = contact.new_state(&model, &data).unwrap();
        for s in &mut state.points {
            s.set_point += Vector3::new(rng.uniform(-1e-3, 1e-3), 0.0, rng.uniform(-1e-3, 1e-3));
        }
        let mut out = ContactOutput::new(&contact);
        contact.evaluate(&model, &data, &state, &mut out).unwrap();
        for (k, foot) in contact.feet().iter().enumerate() {
            let rigid = contact.rigid_foot(&model, &data, FootId(k)).unwrap();
            let mut eval = FootEvaluation::new(&rigid);
            let pose = get_frame_placement(&model, &data, foot.frame).unwrap();
            let twist = get_frame_velocity(&model, &data, foot.frame, ReferenceFrame::LocalWorldAligned).unwrap();
            rigid.evaluate(&contact, &pose, &twist, &state, WrenchPoint::FootOrigin, &mut eval).unwrap();
            let fo = &out.feet[k];
            assert!(
                rel_err(eval.wrench.to_vector().as_slice(), fo.wrench_at_frame.to_vector().as_slice(), 1.0) < 1e-11,
                "{}",
                foot.name
            );
            assert!(rel_err(eval.wrench_at_world_origin.to_vector().as_slice(), fo.wrench.to_vector().as_slice(), 1.0) < 1e-11);
            assert_eq!(eval.grf.loaded, fo.grf.loaded);
            if fo.grf.loaded {
                assert!(
                    (eval.grf.cop - fo.grf.cop).norm() < 1e-9 && (eval.grf.normal_moment - fo.grf.normal_moment).abs() < 1e-9
                );
            }
            for (a, b) in eval.points.iter().zip(&out.points[foot.points.clone()]) {
                assert!((a.force_world - b.force_world).norm() < 1e-9 * (1.0 + b.force_world.norm()));
            }
            // A NaN or an infinity anywhere in the pose or the twist is refused, by name.
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for k in 0..18 {
                    let (mut p, mut v) = (pose, twist);
                    match k {
                        0..9 => p.rot[k] = bad,
                        9..12 => p.trans[k - 9] = bad,
                        12..15 => v.lin[k - 12] = bad,
                        _ => v.ang[k - 15] = bad,
                    }
                    let wrench = rigid.evaluate_wrench(&contact, &p, &v, &state, WrenchPoint::FootOrigin, &mut eval);
                    assert!(matches!(&wrench, Err(ContactError::NonFinitePose(n)) if *n == foot.name), "{bad} at {k}: {wrench:?}");
                    let d = rigid.evaluate_derivatives(&contact, &p, &v, &state, WrenchPoint::FootOrigin, &mut eval);
                    assert!(matches!(d, Err(ContactError::NonFinitePose(_))), "{bad} at {k}");
                }
            }
        }
    }
}

#[test]
fn feet_moving_with_the_belt_have_no_tangential_force() {
    // A free body pressed 1 cm into a belt moving at −1.13 m/s along x, riding with it.
    let belt = Vector3::new(-1.13, 0.0, 0.0);
    let laws: [ContactLaw; 3] =
        [GerritsenLaw::default().into(), AndersonLaw::default().into(), HuntCrossleyLaw::default().into()];
    for law in laws {
        let model = free_body(1.2, [0.01, 0.0, 0.0]);
        let ground = Ground::new(Vector3::new(0.0, -0.0075, 0.0), Vector3::y(), belt).unwrap();
        let depth = match &law {
            ContactLaw::HuntCrossley(l) => 0.01 - l.radius(), // sphere centres 1 cm less than a radius above the sole plane
            ContactLaw::Anderson(_) => 0.0,
            _ => 0.01,
        };
        let contact = ContactModel::builder()
            .law(law.clone())
            .ground(ground)
            .foot(FootSpec::explicit("f", "foot", rectangle("foot", depth)))
            .build(&model)
            .unwrap();
        let mut q = free_q([0.3, -0.0075, 0.1], [0.0, 0.4, 0.0]); // yawed: the belt is not along the foot
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let v_local = rot.inverse() * belt; // the free flyer's v is in its own frame
        let v = vec![v_local.x, v_local.y, v_local.z, 0.0, 0.0, 0.0];
        let mut data = Data::new(&model);
        forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
        let mut state = contact.new_state(&model, &data).unwrap();
        let mut out = ContactOutput::new(&contact);
        let dt = 1e-3;
        for _ in 0..200 {
            forward_kinematics_velocity(&model, &mut data, &q, &v).unwrap();
            contact.evaluate(&model, &data, &state, &mut out).unwrap();
            let grf = &out.feet[0].grf;
            assert!(grf.normal_force > 50.0, "{}: loaded ({grf:?})", law.name());
            let ft = grf.force - Vector3::y() * grf.normal_force;
            assert!(ft.norm() < 1e-9, "{}: tangential {ft:?}", law.name());
            for p in &out.points {
                assert!(p.kinematics.slip.norm() < 1e-12 && p.force.tangential.norm() < 1e-9);
            }
            contact.advance_state(&mut state, &out, dt).unwrap();
            for k in 0..3 {
                q[k] += belt[k] * dt;
            }
        }
        // A foot standing still on the moving belt is dragged along it.
        let still = vec![0.0; 6];
        forward_kinematics_velocity(&model, &mut data, &q, &still).unwrap();
        contact.reset_state(&model, &data, &mut state).unwrap();
        contact.evaluate(&model, &data, &state, &mut out).unwrap();
        let f = out.feet[0].grf.force;
        assert!(f.x < -1.0 && f.z.abs() < 1e-6 * f.x.abs(), "{}: drag {f:?}", law.name());
    }
}
