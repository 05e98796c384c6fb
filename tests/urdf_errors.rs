//! The URDF importer's refusals, one test per error kind: each asserts the typed variant (with
//! the names it carries) and that the message names the offending link or joint and the origin.
//! Also a few positive checks: a minimal model, link frames, fixed-joint merging, `continuous`.

use osc::core::spatial::Vector3;
use osc::core::{Error, JointKind, Model, ModelError};
use osc::io::urdf::{load_urdf, parse_urdf, RootJoint, ROOT_JOINT_NAME};
use osc::io::IoError;
use std::path::PathBuf;

/// Origin name passed to `parse_urdf`; every message must carry it.
const ORIGIN: &str = "probe.urdf";

fn parse(text: &str) -> Result<Model, IoError> {
    parse_urdf(text, RootJoint::Fixed, ORIGIN)
}

fn parse_err(text: &str) -> IoError {
    match parse(text) {
        Ok(m) => panic!("expected an error, got a model with nq = {}", m.nq()),
        Err(e) => e,
    }
}

/// The message contains the origin and every needle.
fn assert_message(e: &IoError, needles: &[&str]) {
    let msg = e.to_string();
    assert!(msg.contains(ORIGIN), "message does not name the origin {ORIGIN:?}: {msg}");
    for n in needles {
        assert!(msg.contains(n), "message does not contain {n:?}: {msg}");
    }
}

/// A link with an `<inertial>` of mass `m` and principal moments `(ixx, iyy, izz)`.
fn link(name: &str, m: f64, ixx: f64, iyy: f64, izz: f64) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{m}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn robot(parts: &[String]) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"probe\">\n{}\n</robot>\n", parts.join("\n"))
}

/// A unique path under the system temp dir (nothing is created).
fn temp_path(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos();
    std::env::temp_dir().join(format!("osc_urdf_errors_{}_{}_{}", std::process::id(), nanos, tag))
}

/// Two links, one revolute joint.
const TWO_LINKS: &str = r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
"#;

fn expect_model(text: &str, root: RootJoint) -> Model {
    parse_urdf(text, root, ORIGIN).unwrap_or_else(|e| panic!("expected a model, got: {e}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

// ---------------------------------------------------------------------------------------------
// File-level and syntax errors
// ---------------------------------------------------------------------------------------------

#[test]
fn missing_file_is_a_read_error_naming_the_path() {
    let path = temp_path("missing.urdf");
    assert!(!path.exists());
    let shown = path.display().to_string();
    let e = load_urdf(&path, RootJoint::Fixed).unwrap_err();
    assert!(
        matches!(&e, IoError::Read { path: p, source } if *p == shown && source.kind() == std::io::ErrorKind::NotFound),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(msg.contains(&shown) && msg.contains("cannot read"), "{msg}");
}

#[test]
fn errors_from_a_file_name_the_file() {
    let path = temp_path("dup.urdf");
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("a", 1.0, 1.0, 1.0, 1.0)]);
    std::fs::write(&path, text).unwrap();
    let result = load_urdf(&path, RootJoint::Fixed);
    std::fs::remove_file(&path).unwrap();
    let shown = path.display().to_string();
    let e = result.unwrap_err();
    assert!(matches!(&e, IoError::DuplicateLink { path: p, link } if *p == shown && link == "a"), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains(&shown) && msg.contains("'a'"), "{msg}");
}

#[test]
fn xml_syntax_error_reports_the_line() {
    // The closing tag on line 6 does not match `<link name="arm">` opened on line 5.
    let text = r#"<?xml version="1.0"?>
<robot name="bad">
  <link name="base">
  </link>
  <link name="arm">
  </lnk>
</robot>
"#;
    let e = parse_err(text);
    assert!(matches!(&e, IoError::Xml { path, line: 6, .. } if path == ORIGIN), "{e:?}");
    assert_message(&e, &[&format!("{ORIGIN}:6:"), "lnk"]);
}

#[test]
fn joint_without_parent_names_the_joint_and_line() {
    // A <joint> without <parent>: well-formed XML, caught by the importer's own scan.
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        r#"<joint name="orphan" type="revolute"><child link="b"/><axis xyz="0 0 1"/></joint>"#.to_string(),
    ]);
    let line = 1 + text.lines().position(|l| l.contains("orphan")).unwrap();
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::InvalidElement { path, line: l, element, message }
            if path == ORIGIN && *l == line && element == "joint 'orphan'" && message.contains("<parent>")),
        "{e:?}"
    );
    assert_message(&e, &["orphan", "<parent>", &format!("{ORIGIN}:{line}:")]);
}

#[test]
fn unknown_joint_type_names_the_joint() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("b", 1.0, 1.0, 1.0, 1.0), joint("ballish", "ball", "a", "b")]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::InvalidElement { element, message, .. } if element == "joint 'ballish'" && message.contains("'ball'")), "{e:?}");
    assert_message(&e, &["ballish", "unknown type"]);
}

#[test]
fn well_formed_but_invalid_urdf_is_a_urdf_error() {
    // A link without a name: well-formed XML that urdf-rs refuses.
    let text = robot(&[r#"<link><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#.to_string()]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::Urdf { path, .. } if path == ORIGIN), "{e:?}");
    assert_message(&e, &["not a valid URDF"]);
}

#[test]
fn truncated_file_reports_the_unclosed_element() {
    let text = "<robot name=\"r\">\n<link name=\"a\">\n";
    let e = parse_err(text);
    assert!(matches!(&e, IoError::Xml { line: 2, message, .. } if message.contains("<link>")), "{e:?}");
    assert_message(&e, &[&format!("{ORIGIN}:2:"), "not closed"]);
}

#[test]
fn empty_robot_has_no_links() {
    for text in [r#"<robot name="r"/>"#, r#"<robot name="r"></robot>"#] {
        let e = parse_err(text);
        assert!(matches!(&e, IoError::NoLinks { path } if path == ORIGIN), "{e:?}");
        assert_message(&e, &["no links"]);
    }
}

#[test]
fn duplicate_joint_names_are_refused() {
    // Two fixed joints would otherwise merge away silently.
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        link("c", 1.0, 1.0, 1.0, 1.0),
        joint("j", "fixed", "a", "b"),
        joint("j", "fixed", "b", "c"),
    ]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::DuplicateJoint { joint, .. } if joint == "j"), "{e:?}");
    assert_message(&e, &["'j'", "twice"]);
    // The root joint's name is taken.
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("b", 1.0, 1.0, 1.0, 1.0), joint("root_joint", "revolute", "a", "b")]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::DuplicateJoint { joint, .. } if joint == "root_joint"), "{e:?}");
    assert_message(&e, &["reserved for the root joint"]);
}

// ---------------------------------------------------------------------------------------------
// Topology errors
// ---------------------------------------------------------------------------------------------

#[test]
fn duplicate_link() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("b", 1.0, 1.0, 1.0, 1.0), link("b", 2.0, 1.0, 1.0, 1.0)]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::DuplicateLink { path, link } if path == ORIGIN && link == "b"), "{e:?}");
    assert_message(&e, &["link 'b'", "twice"]);
}

#[test]
fn missing_parent_link() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("b", 1.0, 1.0, 1.0, 1.0), joint("elbow", "revolute", "ghost", "b")]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::MissingParentLink { path, joint, link } if path == ORIGIN && joint == "elbow" && link == "ghost"),
        "{e:?}"
    );
    assert_message(&e, &["joint 'elbow'", "parent link 'ghost'"]);
}

#[test]
fn missing_child_link() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), joint("elbow", "revolute", "a", "ghost")]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::MissingChildLink { path, joint, link } if path == ORIGIN && joint == "elbow" && link == "ghost"),
        "{e:?}"
    );
    assert_message(&e, &["joint 'elbow'", "child link 'ghost'"]);
}

#[test]
fn link_with_two_parent_joints() {
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        link("c", 1.0, 1.0, 1.0, 1.0),
        joint("j1", "revolute", "a", "c"),
        joint("j2", "revolute", "b", "c"),
    ]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::SeveralParents { path, link, first, second }
            if path == ORIGIN && link == "c" && first == "j1" && second == "j2"),
        "{e:?}"
    );
    assert_message(&e, &["link 'c'", "'j1'", "'j2'"]);
}

#[test]
fn cycle_without_root() {
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        joint("ab", "revolute", "a", "b"),
        joint("ba", "revolute", "b", "a"),
    ]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::Cycle { path, link } if path == ORIGIN && link == "a"), "{e:?}");
    assert_message(&e, &["cycle", "link 'a'"]);
}

#[test]
fn cycle_detached_from_a_valid_tree() {
    // root -> x is a valid tree; y <-> z is a loop that no path from the root reaches.
    let text = robot(&[
        link("root", 1.0, 1.0, 1.0, 1.0),
        link("x", 1.0, 1.0, 1.0, 1.0),
        link("y", 1.0, 1.0, 1.0, 1.0),
        link("z", 1.0, 1.0, 1.0, 1.0),
        joint("rx", "revolute", "root", "x"),
        joint("yz", "revolute", "y", "z"),
        joint("zy", "revolute", "z", "y"),
    ]);
    let e = parse_err(&text);
    // The first link (in file order) that the walk from the root did not reach.
    assert!(matches!(&e, IoError::Cycle { path, link } if path == ORIGIN && link == "y"), "{e:?}");
    assert_message(&e, &["cycle", "link 'y'"]);
}

#[test]
fn several_roots_are_all_listed() {
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        link("c", 1.0, 1.0, 1.0, 1.0),
        link("d", 1.0, 1.0, 1.0, 1.0),
        joint("ab", "revolute", "a", "b"),
        joint("cd", "revolute", "c", "d"),
    ]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::SeveralRoots { path, roots } if path == ORIGIN && *roots == ["a".to_string(), "c".to_string()]),
        "{e:?}"
    );
    assert_message(&e, &["several root links", "a, c"]);
}

// ---------------------------------------------------------------------------------------------
// Inertia errors
// ---------------------------------------------------------------------------------------------

#[test]
fn negative_mass() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("shin", -1.5, 1.0, 1.0, 1.0), joint("knee", "revolute", "a", "shin")]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::NonPositiveMass { path, link, mass } if path == ORIGIN && link == "shin" && *mass == -1.5), "{e:?}");
    assert_message(&e, &["link 'shin'", "-1.5", "not positive"]);
}

#[test]
fn zero_mass_with_nonzero_inertia() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("shin", 0.0, 0.1, 0.1, 0.1), joint("knee", "revolute", "a", "shin")]);
    let e = parse_err(&text);
    assert!(matches!(&e, IoError::NonPositiveMass { path, link, mass } if path == ORIGIN && link == "shin" && *mass == 0.0), "{e:?}");
    assert_message(&e, &["link 'shin'", "mass 0", "not positive"]);
}

#[test]
fn all_zero_inertial_is_a_massless_link() {
    let text = robot(&[
        link("base", 1.0, 0.1, 0.1, 0.1),
        link("arm", 2.0, 0.1, 0.1, 0.1),
        link("sensor", 0.0, 0.0, 0.0, 0.0),
        joint("shoulder", "revolute", "base", "arm"),
        joint("probe_joint", "revolute", "arm", "sensor"),
    ]);
    let model = expect_model(&text, RootJoint::Fixed);
    assert_eq!(model.nq(), 2);
    let j = model.joint_id("probe_joint").unwrap();
    assert_eq!(model.body_inertia(j).mass, 0.0);
    assert!(close(model.total_mass(), 2.0), "{}", model.total_mass());
    model.frame_id("sensor").unwrap();
}

#[test]
fn inertia_not_positive_definite() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("thigh", 1.0, -1.0, 1.0, 1.0), joint("hip", "revolute", "a", "thigh")]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::BadInertia { path, link, reason } if path == ORIGIN && link == "thigh" && reason.contains("positive definite")),
        "{e:?}"
    );
    assert_message(&e, &["link 'thigh'", "positive definite"]);
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("thigh", 1.0, 1.0, 1.0, 5.0), joint("hip", "revolute", "a", "thigh")]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::BadInertia { path, link, reason } if path == ORIGIN && link == "thigh" && reason.contains("triangle")),
        "{e:?}"
    );
    assert_message(&e, &["link 'thigh'", "triangle"]);
}

// ---------------------------------------------------------------------------------------------
// Unsupported joints and bad axes
// ---------------------------------------------------------------------------------------------

fn assert_unsupported(kind_or_tag: &str, joint_xml: String, what_contains: &str) {
    let text = robot(&[link("a", 1.0, 1.0, 1.0, 1.0), link("b", 1.0, 1.0, 1.0, 1.0), link("c", 1.0, 1.0, 1.0, 1.0), joint("ok", "revolute", "a", "b"), joint_xml]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::UnsupportedJoint { path, joint, what, .. } if path == ORIGIN && joint == "odd" && what.contains(what_contains)),
        "{kind_or_tag}: {e:?}"
    );
    assert_message(&e, &["joint 'odd'", what_contains, "not supported"]);
}

#[test]
fn planar_joint_is_unsupported() {
    assert_unsupported("planar", joint("odd", "planar", "b", "c"), "planar");
}

#[test]
fn spherical_joint_is_unsupported() {
    // urdf-rs 0.10 accepts the type name "spherical" (JointType::Spherical); the importer refuses it.
    assert_unsupported("spherical", joint("odd", "spherical", "b", "c"), "spherical");
}

#[test]
fn mimic_joint_is_unsupported() {
    let xml = r#"<joint name="odd" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="ok" multiplier="2" offset="0"/></joint>"#;
    assert_unsupported("mimic", xml.to_string(), "mimic");
}

#[test]
fn zero_axis_is_a_model_error() {
    let text = robot(&[
        link("a", 1.0, 1.0, 1.0, 1.0),
        link("b", 1.0, 1.0, 1.0, 1.0),
        r#"<joint name="wobbly" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
            .to_string(),
    ]);
    let e = parse_err(&text);
    assert!(
        matches!(&e, IoError::Model { path, source: Error::Model(ModelError::InvalidAxis { joint, axis }) }
            if path == ORIGIN && joint == "wobbly" && *axis == [0.0, 0.0, 0.0]),
        "{e:?}"
    );
    assert_message(&e, &["joint 'wobbly'", "axis"]);
}

// ---------------------------------------------------------------------------------------------
// Valid models
// ---------------------------------------------------------------------------------------------

#[test]
fn minimal_two_link_model_with_both_roots() {
    let path = temp_path("two.urdf");
    std::fs::write(&path, TWO_LINKS).unwrap();
    let fixed = load_urdf(&path, RootJoint::Fixed);
    let free = load_urdf(&path, RootJoint::FreeFlyer);
    std::fs::remove_file(&path).unwrap();
    let (fixed, free) = (fixed.unwrap(), free.unwrap());

    assert_eq!((fixed.nq(), fixed.nv()), (1, 1));
    assert_eq!((free.nq(), free.nv()), (8, 7));
    assert_eq!(fixed.name(), "two");
    for m in [&fixed, &free] {
        for name in ["base", "arm"] {
            m.frame_id(name).unwrap_or_else(|e| panic!("link {name} is not a frame: {e}"));
        }
        let shoulder = m.joint_id("shoulder").unwrap();
        assert_eq!(m.joint(shoulder).kind, JointKind::Revolute { axis: Vector3::new(0.0, 1.0, 0.0) });
        assert!(close(m.joint_placement(shoulder).trans.z, 0.1));
        // The arm frame sits at the shoulder body's origin.
        let arm = m.frame(m.frame_id("arm").unwrap()).unwrap();
        assert_eq!(arm.joint, shoulder);
        assert!(close(arm.placement.trans.norm(), 0.0));
    }
    // Fixed base: the root link is welded to the world and its mass plays no part.
    assert!(fixed.joint_id(ROOT_JOINT_NAME).is_err());
    assert_eq!(fixed.frame(fixed.frame_id("base").unwrap()).unwrap().joint, 0);
    assert!(close(fixed.total_mass(), 2.0), "{}", fixed.total_mass());
    // Floating base: the root link rides the free flyer.
    let rj = free.joint_id(ROOT_JOINT_NAME).unwrap();
    assert_eq!(free.joint(rj).kind, JointKind::FreeFlyer);
    assert_eq!(free.frame(free.frame_id("base").unwrap()).unwrap().joint, rj);
    assert!(close(free.total_mass(), 3.0), "{}", free.total_mass());
}

#[test]
fn fixed_joint_children_are_merged() {
    let text = r#"<?xml version="1.0"?>
<robot name="merge">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="sensor"/>
  <joint name="elbow" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist_weld" type="fixed">
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
    <parent link="arm"/><child link="tool"/>
  </joint>
  <joint name="sensor_weld" type="fixed">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <parent link="tool"/><child link="sensor"/>
  </joint>
</robot>
"#;
    let fixed = expect_model(text, RootJoint::Fixed);
    let free = expect_model(text, RootJoint::FreeFlyer);
    assert_eq!((fixed.nq(), fixed.nv(), fixed.njoints()), (1, 1, 2));
    assert_eq!((free.nq(), free.nv(), free.njoints()), (8, 7, 3));
    // The welded tool's mass goes to the arm's body (the welded base's goes to the world when fixed).
    assert!(close(fixed.total_mass(), 2.5), "{}", fixed.total_mass());
    assert!(close(free.total_mass(), 3.5), "{}", free.total_mass());
    for m in [&fixed, &free] {
        assert!(m.joint_id("wrist_weld").is_err() && m.joint_id("sensor_weld").is_err());
        let elbow = m.joint_id("elbow").unwrap();
        let y = m.body_inertia(elbow);
        assert!(close(y.mass, 2.5), "{}", y.mass);
        // First mass moment: 2 kg at z = 0.25 plus 0.5 kg at z = 0.5.
        assert!((y.h - Vector3::new(0.0, 0.0, 0.75)).norm() < 1e-12, "{:?}", y.h);

        let tool = m.frame(m.frame_id("tool").unwrap()).unwrap();
        assert_eq!(tool.joint, elbow);
        assert!((tool.placement.trans - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-12);
        // Rotation of a quarter turn about z.
        assert!((tool.placement.rot * Vector3::x() - Vector3::y()).norm() < 1e-12);
        assert!((tool.placement.rot * Vector3::z() - Vector3::z()).norm() < 1e-12);

        // Placements compose through two welds: (0,0,0.5) + Rz(90°)·(0.1,0,0).
        let sensor = m.frame(m.frame_id("sensor").unwrap()).unwrap();
        assert_eq!(sensor.joint, elbow);
        assert!((sensor.placement.trans - Vector3::new(0.0, 0.1, 0.5)).norm() < 1e-12, "{:?}", sensor.placement.trans);
    }
}

#[test]
fn continuous_is_an_unbounded_revolute() {
    let text = robot(&[
        link("base", 1.0, 0.1, 0.1, 0.1),
        link("wheel", 1.0, 0.1, 0.1, 0.1),
        r#"<joint name="axle" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 0 2"/></joint>"#.to_string(),
    ]);
    let m = expect_model(&text, RootJoint::Fixed);
    assert_eq!((m.nq(), m.nv()), (1, 1));
    let axle = m.joint_id("axle").unwrap();
    // The axis is normalised, and q is the angle (one coordinate, not [cos, sin]).
    assert_eq!(m.joint(axle).kind, JointKind::Revolute { axis: Vector3::new(0.0, 0.0, 1.0) });
    assert_eq!(m.neutral(), vec![0.0]);
}
