//! URDF import (urdf-rs for the elements, quick-xml for a first pass that locates XML errors
//! and tells which links declare an `<inertial>`).
//!
//! Every link becomes a frame of its own name. Fixed joints are merged by the builder (inertias
//! combined, frames kept). `continuous` joints are revolute with an unbounded angle (q is the
//! angle, not Pinocchio's `[cos, sin]`); `floating` joints are free flyers; `planar`,
//! `spherical` and `<mimic>` couplings are refused with an error that says so. Limits, damping
//! and friction play no part in the dynamics.

use crate::error::IoError;
use osc_core::builder::validate_inertia;
use osc_core::spatial::{Inertia, Matrix3, Se3, Vector3};
use osc_core::{BodyId, JointKind, Model, ModelBuilder};
use quick_xml::events::Event;
use std::collections::{HashMap, HashSet};
use std::path::Path;
use urdf_rs::JointType;

/// How the URDF's root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootJoint {
    /// Welded to the world (a fixed-base robot); the root link's mass then plays no part.
    Fixed,
    /// A free flyer named `root_joint` (a floating base, a human pelvis).
    FreeFlyer,
}

/// Name given to the root joint, as Pinocchio names it.
pub const ROOT_JOINT_NAME: &str = "root_joint";

/// Loads a URDF file.
pub fn load_urdf(path: impl AsRef<Path>, root: RootJoint) -> Result<Model, IoError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Read { path: shown.clone(), source })?;
    parse_urdf(&text, root, &shown)
}

/// Builds a model from URDF text; `origin` names it in errors (a path, or `<string>`).
pub fn parse_urdf(text: &str, root: RootJoint, origin: &str) -> Result<Model, IoError> {
    let path = || origin.to_string();
    let with_inertial = scan_xml(text, origin)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| IoError::Urdf { path: path(), message: e.to_string() })?;

    let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
    for l in &robot.links {
        if links.insert(l.name.as_str(), l).is_some() {
            return Err(IoError::DuplicateLink { path: path(), link: l.name.clone() });
        }
    }
    if robot.links.is_empty() {
        return Err(IoError::NoLinks { path: path() });
    }
    let mut joint_names: HashSet<&str> = HashSet::from([ROOT_JOINT_NAME]);
    let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
    for j in &robot.joints {
        if !joint_names.insert(j.name.as_str()) {
            return Err(IoError::DuplicateJoint { path: path(), joint: j.name.clone() });
        }
        if !links.contains_key(j.parent.link.as_str()) {
            return Err(IoError::MissingParentLink { path: path(), joint: j.name.clone(), link: j.parent.link.clone() });
        }
        if !links.contains_key(j.child.link.as_str()) {
            return Err(IoError::MissingChildLink { path: path(), joint: j.name.clone(), link: j.child.link.clone() });
        }
        if let Some(first) = parent_joint.insert(j.child.link.as_str(), j) {
            return Err(IoError::SeveralParents {
                path: path(),
                link: j.child.link.clone(),
                first: first.name.clone(),
                second: j.name.clone(),
            });
        }
        check_joint_supported(j, origin)?;
    }
    let roots: Vec<&str> =
        robot.links.iter().map(|l| l.name.as_str()).filter(|n| !parent_joint.contains_key(n)).collect();
    let root_link = match roots.as_slice() {
        [one] => *one,
        [] => return Err(IoError::Cycle { path: path(), link: robot.links[0].name.clone() }),
        many => return Err(IoError::SeveralRoots { path: path(), roots: many.iter().map(|s| s.to_string()).collect() }),
    };

    let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
    for j in &robot.joints {
        children.entry(j.parent.link.as_str()).or_default().push(j);
    }

    let mut b = ModelBuilder::new(&robot.name);
    let model_err = |source: osc_core::ModelError| IoError::Model { path: path(), source: source.into() };
    let root_kind = match root {
        RootJoint::Fixed => JointKind::Fixed,
        RootJoint::FreeFlyer => JointKind::FreeFlyer,
    };
    let root_inertia = link_inertia(links[root_link], &with_inertial, origin)?;
    let root_body = b.add_joint(ModelBuilder::WORLD, ROOT_JOINT_NAME, root_kind, Se3::identity(), root_inertia).map_err(model_err)?;
    b.add_frame(root_link, root_body, Se3::identity()).map_err(model_err)?;

    let mut visited: HashSet<&str> = HashSet::from([root_link]);
    let mut stack: Vec<(&str, BodyId)> = vec![(root_link, root_body)];
    while let Some((link, body)) = stack.pop() {
        // Reverse so that siblings come out in file order.
        for j in children.get(link).map(|v| v.as_slice()).unwrap_or(&[]).iter().rev() {
            let child = j.child.link.as_str();
            visited.insert(child);
            let placement = Se3::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
            let inertia = link_inertia(links[child], &with_inertial, origin)?;
            let child_body = b.add_joint(body, &j.name, joint_kind(j), placement, inertia).map_err(model_err)?;
            b.add_frame(child, child_body, Se3::identity()).map_err(model_err)?;
            stack.push((child, child_body));
        }
    }
    if let Some(l) = robot.links.iter().find(|l| !visited.contains(l.name.as_str())) {
        return Err(IoError::Cycle { path: path(), link: l.name.clone() });
    }
    b.build().map_err(|source| IoError::Model { path: path(), source })
}

fn check_joint_supported(j: &urdf_rs::Joint, origin: &str) -> Result<(), IoError> {
    let unsupported = |what: &str, why| IoError::UnsupportedJoint { path: origin.into(), joint: j.name.clone(), what: what.into(), why };
    if j.mimic.is_some() {
        return Err(unsupported("a <mimic> coupling", "a mimic joint is a constraint between dofs; remove the tag to make the joint independent or make it fixed"));
    }
    match j.joint_type {
        JointType::Planar => Err(unsupported("type 'planar'", "model it as two prismatic joints and a revolute joint")),
        JointType::Spherical => Err(unsupported("type 'spherical'", "model it as three revolute joints")),
        _ => Ok(()),
    }
}

fn joint_kind(j: &urdf_rs::Joint) -> JointKind {
    let axis = Vector3::from(j.axis.xyz.0);
    match j.joint_type {
        JointType::Revolute | JointType::Continuous => JointKind::Revolute { axis },
        JointType::Prismatic => JointKind::Prismatic { axis },
        JointType::Floating => JointKind::FreeFlyer,
        // Planar and spherical were refused by `check_joint_supported`.
        JointType::Fixed | JointType::Planar | JointType::Spherical => JointKind::Fixed,
    }
}

/// The link's inertia in the link frame; zero for a link without `<inertial>`.
fn link_inertia(link: &urdf_rs::Link, with_inertial: &HashSet<String>, origin: &str) -> Result<Inertia, IoError> {
    if !with_inertial.contains(&link.name) {
        return Ok(Inertia::zero());
    }
    let inl = &link.inertial;
    let mass = inl.mass.value;
    let t = &inl.inertia;
    let i_local = Matrix3::new(t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz);
    // An all-zero <inertial> is the usual placeholder of a massless link (sensor and tool frames):
    // treated as no inertial at all. Any other mass must be positive.
    if mass == 0.0 && i_local.amax() == 0.0 {
        return Ok(Inertia::zero());
    }
    if !(mass > 0.0) {
        return Err(IoError::NonPositiveMass { path: origin.into(), link: link.name.clone(), mass });
    }
    let frame = Se3::from_xyz_rpy(inl.origin.xyz.0, inl.origin.rpy.0);
    let y = frame.act_inertia(&Inertia::from_com(mass, Vector3::zeros(), i_local));
    validate_inertia(&y).map_err(|reason| IoError::BadInertia { path: origin.into(), link: link.name.clone(), reason })?;
    Ok(y)
}

/// Checks the text is well-formed XML (reporting the line of the first error, unclosed elements
/// included), that every `<joint>` has a name, a known type, a parent and a child (reported with
/// the joint's name and line, which urdf-rs's own messages lack), and returns the names of the
/// links that declare an `<inertial>` element.
fn scan_xml(text: &str, origin: &str) -> Result<HashSet<String>, IoError> {
    const JOINT_TYPES: [&str; 7] = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];
    let mut reader = quick_xml::Reader::from_str(text);
    let mut with_inertial = HashSet::new();
    let mut current_link: Option<String> = None;
    let mut joint: Option<OpenJoint> = None;
    let mut open: Vec<(String, usize)> = Vec::new();
    let line_of = |offset: u64| 1 + text.as_bytes()[..(offset as usize).min(text.len())].iter().filter(|&&c| c == b'\n').count();
    let xml_error = |line: usize, message: String| IoError::Xml { path: origin.into(), line, message };
    let attr = |e: &quick_xml::events::BytesStart, key: &str| {
        e.try_get_attribute(key).ok().flatten().and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
    };
    loop {
        let start_offset = reader.buffer_position();
        let event = reader.read_event().map_err(|e| xml_error(line_of(reader.error_position()), e.to_string()))?;
        // Whitespace between tags comes as its own text event, so a tag starts at `start_offset`.
        let line = line_of(start_offset);
        let (e, is_start) = match &event {
            Event::Start(e) => (Some(e), true),
            Event::Empty(e) => (Some(e), false),
            _ => (None, false),
        };
        if let Some(e) = e {
            let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            match name.as_str() {
                "link" if is_start => current_link = attr(e, "name"),
                "inertial" => {
                    if let Some(l) = &current_link {
                        with_inertial.insert(l.clone());
                    }
                }
                // <joint> elements inside <transmission> are references, not joints.
                "joint" if !open.iter().any(|(n, _)| n == "transmission") => {
                    let jname = attr(e, "name");
                    let element = || format!("joint '{}'", jname.clone().unwrap_or_default());
                    let invalid = |message: String| IoError::InvalidElement { path: origin.into(), line, element: element(), message };
                    if jname.is_none() {
                        return Err(invalid("has no name attribute".into()));
                    }
                    match attr(e, "type") {
                        None => return Err(invalid("has no type attribute".into())),
                        Some(t) if !JOINT_TYPES.contains(&t.as_str()) => {
                            return Err(invalid(format!("unknown type '{t}' (URDF joint types: {})", JOINT_TYPES.join(", "))))
                        }
                        _ => {}
                    }
                    let j = OpenJoint { name: jname, line, has_parent: false, has_child: false };
                    if is_start {
                        joint = Some(j);
                    } else {
                        return Err(missing_parent_or_child(&j, origin));
                    }
                }
                "parent" | "child" => {
                    if let (Some(j), Some("joint")) = (joint.as_mut(), open.last().map(|(n, _)| n.as_str())) {
                        if name == "parent" {
                            j.has_parent = true;
                        } else {
                            j.has_child = true;
                        }
                    }
                }
                _ => {}
            }
            if is_start {
                open.push((name, line));
            }
        }
        match &event {
            Event::End(e) => {
                let name = e.name();
                if name.as_ref() == b"link" {
                    current_link = None;
                }
                if name.as_ref() == b"joint" {
                    if let Some(j) = joint.take() {
                        if !(j.has_parent && j.has_child) {
                            return Err(missing_parent_or_child(&j, origin));
                        }
                    }
                }
                open.pop();
            }
            Event::Eof => {
                if let Some((name, line)) = open.last() {
                    return Err(xml_error(*line, format!("<{name}> is not closed before the end of the file")));
                }
                break;
            }
            _ => {}
        }
    }
    Ok(with_inertial)
}

/// A `<joint>` element being read by `scan_xml`.
struct OpenJoint {
    name: Option<String>,
    line: usize,
    has_parent: bool,
    has_child: bool,
}

fn missing_parent_or_child(j: &OpenJoint, origin: &str) -> IoError {
    let missing: Vec<&str> = [("<parent>", j.has_parent), ("<child>", j.has_child)]
        .iter()
        .filter(|(_, has)| !has)
        .map(|(n, _)| *n)
        .collect();
    IoError::InvalidElement {
        path: origin.into(),
        line: j.line,
        element: format!("joint '{}'", j.name.clone().unwrap_or_default()),
        message: format!("has no {}", missing.join(" and no ")),
    }
}
