//! OpenSim model import: the subject01 model and its summary, locking coordinates, the knee's
//! spline-coupled translation against OpenSim's own values, every joint type, one test per error.

mod common;

use common::{random_configuration, rel_err, Rng};
use osc::core::{crba, frame_placement, rnea, Data, JointKind};
use osc::io::osim::{load_osim, parse_osim, MotionType};
use osc::io::IoError;
use std::path::PathBuf;

fn data_dir() -> Option<PathBuf> {
    common::shared_dir().map(|s| s.join("data").join("opensim-gait2392"))
}

const LUMBAR: [&str; 3] = ["lumbar_extension", "lumbar_bending", "lumbar_rotation"];

#[test]
fn subject01_imports_with_its_coordinates_and_a_summary_of_what_was_skipped() {
    let Some(dir) = data_dir() else { return };
    let m = load_osim(dir.join("subject01_simbody.osim"), &[]).unwrap();
    assert_eq!(m.model.nv(), 23);
    assert_eq!(m.summary.bodies, 12);
    assert_eq!(m.summary.markers, 39);
    assert!((m.model.total_mass() - 72.6).abs() < 1e-9, "mass {}", m.model.total_mass());
    let forces = m.summary.skipped.iter().find(|s| s.starts_with("ForceSet")).expect("ForceSet listed");
    assert!(forces.contains("92 × Thelen2003Muscle"), "{forces}");
    println!("import summary of subject01_simbody.osim:\n  {}", m.summary.skipped.join("\n  "));
    // Coordinates keep OpenSim's names; every one is a dof.
    for c in &m.coordinates {
        m.model.dof_index(&c.name).unwrap();
    }
    assert_eq!(m.coordinate("knee_angle_r").unwrap().motion, MotionType::Rotational);
    assert_eq!(m.coordinate("pelvis_tx").unwrap().motion, MotionType::Coupled, "OpenSim 4.6 reports it Coupled (MultiplierFunction)");
    assert_eq!(m.coordinate("pelvis_ty").unwrap().default_value, 1.015);
    for f in ["ground", "pelvis", "calcn_r", "toes_l", "torso", "R.Acromium"] {
        m.model.frame_id(f).unwrap();
    }
}

#[test]
fn locking_the_lumbar_gives_the_papers_20_dof_model() {
    let Some(dir) = data_dir() else { return };
    let locks: Vec<(String, Option<f64>)> = LUMBAR.iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let locked = load_osim(dir.join("subject01_simbody.osim"), &locks).unwrap();
    assert_eq!(locked.model.nv(), 20);
    assert_eq!(locked.summary.locked.len(), 3);
    // Same dynamics as OpenSim's own 20-dof model, where the back is a WeldJoint.
    let welded = load_osim(dir.join("reference/models/subject01_simbody_20dof.osim"), &[]).unwrap();
    let (a, b) = (&locked.model, &welded.model);
    assert_eq!(a.nv(), b.nv());
    let map: Vec<usize> = a.dof_names().iter().map(|n| b.dof_index(n).unwrap()).collect();
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let mut rng = Rng::new(1);
    for _ in 0..4 {
        let qa = random_configuration(a, &mut rng);
        let va = rng.vec(a.nv(), -1.0, 1.0);
        let mut qb = vec![0.0; b.nq()];
        let mut vb = vec![0.0; b.nv()];
        for (k, &o) in map.iter().enumerate() {
            qb[o] = qa[k];
            vb[o] = va[k];
        }
        let ma = crba(a, &mut da, &qa).unwrap().clone();
        let mb = crba(b, &mut db, &qb).unwrap().clone();
        let mb_in_a: Vec<f64> = (0..20 * 20).map(|k| mb[(map[k % 20], map[k / 20])]).collect();
        assert!(rel_err(ma.as_slice(), &mb_in_a) < 1e-13);
        let ta = rnea(a, &mut da, &qa, &va, &va, None).unwrap().clone();
        let tb = rnea(b, &mut db, &qb, &vb, &vb, None).unwrap().clone();
        let tb_in_a: Vec<f64> = map.iter().map(|&o| tb[o]).collect();
        assert!(rel_err(ta.as_slice(), &tb_in_a) < 1e-12);
    }
    // Unknown names are refused, naming the model's coordinates.
    let e = load_osim(dir.join("subject01_simbody.osim"), &[("lumbar_twist".into(), None)]).unwrap_err();
    assert!(matches!(&e, IoError::UnknownLock { name, .. } if name == "lumbar_twist"), "{e}");
    assert!(e.to_string().contains("lumbar_extension"), "{e}");
}

/// gait2392's one-axis joints (ankle, subtalar, MTP: `1·q + 0` about one axis, the child frame
/// at the joint frame) are plain revolute joints, which the kinematics evaluates by its revolute
/// path; the pelvis, hips and knees (splines) are not.
#[test]
fn gait2392s_one_axis_joints_are_revolute() {
    let Some(dir) = data_dir() else { return };
    let osim = load_osim(dir.join("subject01_simbody.osim"), &[]).unwrap();
    let m = &osim.model;
    let mut revolute: Vec<&str> = m
        .joints()
        .iter()
        .zip(m.joint_names())
        .filter(|(j, _)| matches!(&j.kind, JointKind::Coupled(c) if c.as_revolute().is_some()))
        .map(|(_, n)| n.as_str())
        .collect();
    revolute.sort_unstable();
    assert_eq!(revolute, ["ankle_l", "ankle_r", "mtp_l", "mtp_r", "subtalar_l", "subtalar_r"]);
}

#[test]
fn knee_translation_follows_opensims_splines() {
    let Some(dir) = data_dir() else { return };
    let m = load_osim(dir.join("subject01_simbody.osim"), &[]).unwrap();
    let model = &m.model;
    let knee = model.joint(model.joint_id("knee_r").unwrap());
    let JointKind::Coupled(cj) = &knee.kind else { panic!("knee_r is not a coupled joint") };
    let csv = std::fs::read_to_string(dir.join("reference/models/knee_spline_subject01_simbody.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let mut data = Data::new(model);
    let (femur, tibia) = (model.frame_id("femur_r").unwrap(), model.frame_id("tibia_r").unwrap());
    let k = model.dof_index("knee_angle_r").unwrap();
    let (mut worst_f, mut worst_origin) = (0.0f64, 0.0f64);
    let mut rows = 0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let qk = v[col("knee_angle_r_rad")];
        let tx = cj.translations[0].function.eval(qk);
        let ty = cj.translations[1].function.eval(qk);
        for (ours, theirs) in [
            (tx.f, v[col("tx_m")]),
            (ty.f, v[col("ty_m")]),
            (tx.df, v[col("dtx_dq")]),
            (ty.df, v[col("dty_dq")]),
            (tx.ddf, v[col("d2tx_dq2")]),
            (ty.ddf, v[col("d2ty_dq2")]),
        ] {
            worst_f = worst_f.max((ours - theirs).abs());
        }
        let mut q = model.neutral();
        q[model.joint(model.joint_id("knee_r").unwrap()).idx_q] = qk;
        assert_eq!(model.joint(model.joint_id("knee_r").unwrap()).idx_v, k);
        let xf = frame_placement(model, &mut data, &q, femur).unwrap();
        let xt = frame_placement(model, &mut data, &q, tibia).unwrap();
        let origin = xf.rot.transpose() * (xt.trans - xf.trans);
        for (i, c) in ["tibia_origin_in_femur_x", "tibia_origin_in_femur_y", "tibia_origin_in_femur_z"].iter().enumerate() {
            worst_origin = worst_origin.max((origin[i] - v[col(c)]).abs());
        }
        rows += 1;
    }
    println!("knee_r over {rows} angles: spline values and derivatives {worst_f:.1e}, tibia origin {worst_origin:.1e} m");
    assert!(rows > 100);
    assert!(worst_f < 1e-10, "spline error {worst_f:e}");
    assert!(worst_origin < 1e-12, "tibia origin error {worst_origin:e} m");
}

/// A one-body model with the joint element `joint` (between ground and `b`).
fn one_joint(joint: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="probe">
    <gravity>0 -9.80665 0</gravity>
    <BodySet name="bodyset"><objects>
      <Body name="b"><mass>2</mass><mass_center>0.1 -0.2 0.05</mass_center><inertia>0.03 0.02 0.04 0.001 0 0.002</inertia></Body>
    </objects></BodySet>
    <JointSet name="jointset"><objects>
{joint}
    </objects></JointSet>
  </Model>
</OpenSimDocument>
"#
    )
}

fn coords(names: &[&str]) -> String {
    let cs: Vec<String> = names.iter().map(|n| format!(r#"<Coordinate name="{n}"><default_value>0</default_value><range>-1 1</range></Coordinate>"#)).collect();
    format!("<coordinates>{}</coordinates>", cs.join(""))
}

const FRAMES: &str = r#"<socket_parent_frame>g_off</socket_parent_frame><socket_child_frame>b_off</socket_child_frame>
<frames>
  <PhysicalOffsetFrame name="g_off"><socket_parent>/ground</socket_parent><translation>0.1 0.9 0</translation><orientation>0.1 0.2 0.3</orientation></PhysicalOffsetFrame>
  <PhysicalOffsetFrame name="b_off"><socket_parent>/bodyset/b</socket_parent><translation>0 0.2 0</translation><orientation>0 0 0.4</orientation></PhysicalOffsetFrame>
</frames>"#;

#[test]
fn every_joint_type_imports_with_its_coordinates() {
    for (kind, names) in [
        ("PinJoint", vec!["a"]),
        ("SliderJoint", vec!["a"]),
        ("BallJoint", vec!["a", "b", "c"]),
        ("GimbalJoint", vec!["a", "b", "c"]),
        ("UniversalJoint", vec!["a", "b"]),
        ("PlanarJoint", vec!["a", "b", "c"]),
        ("FreeJoint", vec!["a", "b", "c", "d", "e", "f"]),
        ("WeldJoint", vec![]),
    ] {
        let text = one_joint(&format!(r#"<{kind} name="j">{FRAMES}{}</{kind}>"#, coords(&names)));
        let m = parse_osim(&text, &[], "probe.osim").unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(m.model.nv(), names.len(), "{kind}");
        assert_eq!(m.model.dof_names(), names.iter().map(|s| s.to_string()).collect::<Vec<_>>().as_slice(), "{kind}");
    }
}

#[test]
fn a_pin_joint_equals_the_custom_joint_that_rotates_about_z() {
    let pin = parse_osim(&one_joint(&format!(r#"<PinJoint name="j">{FRAMES}{}</PinJoint>"#, coords(&["a"]))), &[], "pin").unwrap();
    let axes = r#"<SpatialTransform>
      <TransformAxis name="rotation1"><coordinates>a</coordinates><axis>0 0 1</axis><LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
      <TransformAxis name="rotation2"><coordinates></coordinates><axis>0 1 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
      <TransformAxis name="rotation3"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
      <TransformAxis name="translation1"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
      <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
      <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
    </SpatialTransform>"#;
    let custom = parse_osim(&one_joint(&format!(r#"<CustomJoint name="j">{FRAMES}{}{axes}</CustomJoint>"#, coords(&["a"]))), &[], "custom").unwrap();
    let (mut d1, mut d2) = (Data::new(&pin.model), Data::new(&custom.model));
    for q in [-0.7, 0.0, 0.4] {
        let m1 = crba(&pin.model, &mut d1, &[q]).unwrap()[(0, 0)];
        let m2 = crba(&custom.model, &mut d2, &[q]).unwrap()[(0, 0)];
        let t1 = rnea(&pin.model, &mut d1, &[q], &[0.3], &[0.1], None).unwrap()[0];
        let t2 = rnea(&custom.model, &mut d2, &[q], &[0.3], &[0.1], None).unwrap()[0];
        assert!((m1 - m2).abs() < 1e-15 && (t1 - t2).abs() < 1e-13, "pin {m1} {t1} vs custom {m2} {t2}");
    }
}

fn err_of(text: &str) -> IoError {
    parse_osim(text, &[], "probe.osim").unwrap_err()
}

#[test]
fn malformed_xml_names_the_line() {
    let text = one_joint(&format!(r#"<PinJoint name="j">{FRAMES}{}</PinJnt>"#, coords(&["a"])));
    let e = err_of(&text);
    let line = 1 + text.lines().position(|l| l.contains("</PinJnt>")).unwrap();
    assert!(matches!(&e, IoError::Xml { line: l, .. } if *l == line), "{e}");
    assert!(e.to_string().contains(&format!("probe.osim:{line}:")), "{e}");
}

#[test]
fn unknown_joint_and_function_types_are_named() {
    let e = err_of(&one_joint(&format!(r#"<ZigzagJoint name="zz">{FRAMES}</ZigzagJoint>"#)));
    assert!(matches!(&e, IoError::UnsupportedElement { name, .. } if name == "zz") && e.to_string().contains("ZigzagJoint"), "{e}");
    let axes = r#"<SpatialTransform><TransformAxis name="rotation1"><coordinates>a</coordinates><axis>0 0 1</axis><StepFunction name="function"/></TransformAxis></SpatialTransform>"#;
    let e = err_of(&one_joint(&format!(r#"<CustomJoint name="j">{FRAMES}{}{axes}</CustomJoint>"#, coords(&["a"]))));
    assert!(e.to_string().contains("StepFunction"), "{e}");
}

#[test]
fn missing_bodies_and_frames_are_named() {
    let text = one_joint(&format!(r#"<PinJoint name="j">{}{}</PinJoint>"#, FRAMES.replace("/bodyset/b", "/bodyset/nobody"), coords(&["a"])));
    let e = err_of(&text);
    assert!(e.to_string().contains("'nobody'") && e.to_string().contains("'j'"), "{e}");
    let text = one_joint(&format!(r#"<PinJoint name="j"><frames/>{}</PinJoint>"#, coords(&["a"])));
    let e = err_of(&text);
    assert!(e.to_string().contains("socket_parent_frame"), "{e}");
}

#[test]
fn bad_inertia_and_mass_are_refused() {
    let e = err_of(&one_joint(&format!(r#"<PinJoint name="j">{FRAMES}{}</PinJoint>"#, coords(&["a"]))).replace("<mass>2</mass>", "<mass>-2</mass>"));
    assert!(e.to_string().contains("negative"), "{e}");
    let e = err_of(&one_joint(&format!(r#"<PinJoint name="j">{FRAMES}{}</PinJoint>"#, coords(&["a"]))).replace("0.03 0.02 0.04", "0.01 0.01 0.04"));
    assert!(matches!(&e, IoError::InvalidElement { .. }) && e.to_string().contains("triangle"), "{e}");
}

#[test]
fn coordinate_coupler_constraints_are_refused() {
    let text = one_joint(&format!(r#"<PinJoint name="j">{FRAMES}{}</PinJoint>"#, coords(&["a"]))).replace(
        "</JointSet>",
        r#"</JointSet><ConstraintSet name="constraintset"><objects><CoordinateCouplerConstraint name="cc"/></objects></ConstraintSet>"#,
    );
    let e = err_of(&text);
    assert!(matches!(&e, IoError::UnsupportedElement { name, .. } if name == "cc") && e.to_string().contains("CoordinateCouplerConstraint"), "{e}");
}

#[test]
fn an_axis_of_several_coordinates_is_refused() {
    let axes = r#"<SpatialTransform><TransformAxis name="rotation1"><coordinates>a b</coordinates><axis>0 0 1</axis><LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis></SpatialTransform>"#;
    let e = err_of(&one_joint(&format!(r#"<CustomJoint name="j">{FRAMES}{}{axes}</CustomJoint>"#, coords(&["a", "b"]))));
    assert!(e.to_string().contains("several coordinates"), "{e}");
}

#[test]
fn a_joint_with_the_ground_as_child_is_refused() {
    let frames = FRAMES.replace("<socket_parent>/ground</socket_parent>", "<socket_parent>/bodyset/b</socket_parent>").replace(
        "<socket_parent>/bodyset/b</socket_parent><translation>0 0.2 0</translation>",
        "<socket_parent>/ground</socket_parent><translation>0 0.2 0</translation>",
    );
    let e = err_of(&one_joint(&format!(r#"<PinJoint name="j">{frames}{}</PinJoint>"#, coords(&["a"]))));
    assert!(matches!(&e, IoError::UnsupportedElement { name, .. } if name == "j") && e.to_string().contains("reversed"), "{e}");
}
