//! OpenSim ExternalLoads files (`*_grf.xml`): which columns of a ground-reaction storage file
//! act on which body, expressed in which frame.
//!
//! The OpenSim 4.x layout is read:
//! `<OpenSimDocument><ExternalLoads name=…><objects><ExternalForce name=…>…</ExternalForce>…
//! </objects><datafile>…</datafile>…</ExternalLoads></OpenSimDocument>` (a bare `<ExternalLoads>`
//! root is accepted too). The legacy `<defaults>` block and `<groups>` are ignored.
//!
//! Each [`ExternalForce`] names its force, point and torque columns by an identifier. OpenSim
//! (`Storage::getColumnIndicesForIdentifier`) takes every column whose label *starts with* the
//! identifier and requires exactly three, in file order. [`ExternalForce::columns`] first looks
//! for `identifier + "x"`, `"y"`, `"z"` (so `ground_force_v` → `ground_force_vx/vy/vz`,
//! `ground_torque_` → `ground_torque_x/y/z`, in x, y, z order whatever the file order), and falls
//! back to OpenSim's prefix rule when those labels are absent.
//!
//! The force and the torque are expressed in `force_expressed_in_body`, the point in
//! `point_expressed_in_body` (OpenSim's `ExternalForce::computeForce`); the torque is a free
//! moment added to the force applied at the point.

use crate::error::{ForceQuantity, IoError};
use crate::storage::read_storage;
use crate::table::Table;
use quick_xml::events::Event;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An ExternalLoads file: a set of external forces and the storage file holding their data.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalLoads {
    /// The `name` attribute of `<ExternalLoads>`.
    pub name: String,
    /// `<datafile>`: the storage file with the force, point and torque columns, relative to the
    /// XML file's folder unless absolute. `None` when absent or empty.
    pub datafile: Option<String>,
    /// `<external_loads_model_kinematics_file>` (kinematics used to move points expressed in
    /// bodies); `None` when absent or empty.
    pub external_loads_model_kinematics_file: Option<String>,
    /// `<lowpass_cutoff_frequency_for_load_kinematics>`, Hz; `None` when absent or negative
    /// (OpenSim's "no filtering").
    pub lowpass_cutoff_frequency_for_load_kinematics: Option<f64>,
    /// The `<ExternalForce>` objects, in file order.
    pub forces: Vec<ExternalForce>,
}

/// One `<ExternalForce>`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce {
    /// The `name` attribute.
    pub name: String,
    /// False when `<isDisabled>` is true (OpenSim 3.x) or `<appliesForce>` is false (4.x).
    pub enabled: bool,
    /// The body the force acts on.
    pub applied_to_body: String,
    /// The frame the force and torque vectors are expressed in (`ground` when absent).
    pub force_expressed_in_body: String,
    /// The frame the point of application is expressed in (`ground` when absent).
    pub point_expressed_in_body: String,
    /// Prefix of the three force columns; `None` when absent, empty or `Unassigned`.
    pub force_identifier: Option<String>,
    /// Prefix of the three point columns; `None`: the force acts at the body's origin.
    pub point_identifier: Option<String>,
    /// Prefix of the three torque columns; `None`: no torque.
    pub torque_identifier: Option<String>,
    /// `<data_source_name>`; `None` when absent, empty or `Unassigned`.
    pub data_source_name: Option<String>,
}

/// Indices of an [`ExternalForce`]'s data columns in a [`Table`] (0-based data-column indices,
/// time excluded, as [`Table::column_at`]), each triple in x, y, z order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForceColumns {
    pub force: Option<[usize; 3]>,
    pub point: Option<[usize; 3]>,
    pub torque: Option<[usize; 3]>,
}

impl ExternalLoads {
    /// The force named `name`.
    pub fn force(&self, name: &str) -> Option<&ExternalForce> {
        self.forces.iter().find(|f| f.name == name)
    }

    /// The data file's path: `datafile` resolved against the folder of `xml_path` (the file
    /// this was read from) unless it is absolute.
    pub fn data_path(&self, xml_path: impl AsRef<Path>) -> Result<PathBuf, IoError> {
        let xml_path = xml_path.as_ref();
        let Some(datafile) = &self.datafile else {
            return Err(IoError::NoDataFile { path: xml_path.display().to_string(), loads: self.name.clone() });
        };
        // Files written on Windows may separate folders by backslashes.
        let datafile = if cfg!(windows) { datafile.clone() } else { datafile.replace('\\', "/") };
        let p = Path::new(&datafile);
        if p.is_absolute() {
            return Ok(p.to_path_buf());
        }
        Ok(xml_path.parent().unwrap_or(Path::new("")).join(p))
    }

    /// Reads the data file (see [`data_path`](Self::data_path)) and checks that every enabled
    /// force finds its columns in it.
    pub fn read_data(&self, xml_path: impl AsRef<Path>) -> Result<Table, IoError> {
        let path = self.data_path(xml_path)?;
        let table = read_storage(&path)?;
        let shown = path.display().to_string();
        for f in self.forces.iter().filter(|f| f.enabled) {
            f.columns_in(&table, &shown)?;
        }
        Ok(table)
    }
}

impl ExternalForce {
    /// Whether a force vector is applied (a force identifier is given).
    pub fn applies_force(&self) -> bool {
        self.force_identifier.is_some()
    }

    /// Whether a point of application is given (else the force acts at the body origin).
    pub fn specifies_point(&self) -> bool {
        self.point_identifier.is_some()
    }

    /// Whether a torque is applied.
    pub fn applies_torque(&self) -> bool {
        self.torque_identifier.is_some()
    }

    /// The columns of this force's force, point and torque in `table`; an error names the
    /// missing labels (with the table's file, else its name, as the origin).
    pub fn columns(&self, table: &Table) -> Result<ForceColumns, IoError> {
        self.columns_in(table, &table.shown_as("<table>"))
    }

    fn columns_in(&self, table: &Table, origin: &str) -> Result<ForceColumns, IoError> {
        let find = |quantity: ForceQuantity, id: &Option<String>| -> Result<Option<[usize; 3]>, IoError> {
            let Some(id) = id else { return Ok(None) };
            find_triplet(table, id).map(Some).map_err(|(missing, prefix_matches)| IoError::MissingForceColumns {
                path: origin.into(),
                force: self.name.clone(),
                quantity,
                identifier: id.clone(),
                missing,
                prefix_matches,
            })
        };
        Ok(ForceColumns {
            force: find(ForceQuantity::Force, &self.force_identifier)?,
            point: find(ForceQuantity::Point, &self.point_identifier)?,
            torque: find(ForceQuantity::Torque, &self.torque_identifier)?,
        })
    }
}

/// The labels `id + x/y/z` that are absent, and the labels that start with `id`.
type NotFound = (Box<[String]>, Box<[String]>);

/// `id + x/y/z` if all three labels exist, else the exactly three labels starting with `id`;
/// on failure, the missing `id + x/y/z` labels and the labels starting with `id`.
fn find_triplet(table: &Table, id: &str) -> Result<[usize; 3], NotFound> {
    let wanted = ["x", "y", "z"].map(|c| format!("{id}{c}"));
    let idx = wanted.clone().map(|w| table.labels().iter().position(|l| *l == w));
    if let [Some(a), Some(b), Some(c)] = idx {
        return Ok([a, b, c]);
    }
    let prefixed: Vec<usize> = (0..table.ncols()).filter(|&j| table.labels()[j].starts_with(id)).collect();
    if let [a, b, c] = prefixed[..] {
        return Ok([a, b, c]);
    }
    let missing = wanted.iter().zip(idx).filter(|(_, i)| i.is_none()).map(|(w, _)| w.clone()).collect();
    Err((missing, prefixed.iter().map(|&j| table.labels()[j].clone()).collect()))
}

/// Reads an ExternalLoads XML file.
pub fn read_external_loads(path: impl AsRef<Path>) -> Result<ExternalLoads, IoError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Read { path: shown.clone(), source })?;
    parse_external_loads(&text, &shown)
}

/// Reads an ExternalLoads file and its data file (resolved against the XML's folder), checking
/// that every enabled force finds its columns.
pub fn load_data(xml_path: impl AsRef<Path>) -> Result<(ExternalLoads, Table), IoError> {
    let xml_path = xml_path.as_ref();
    let loads = read_external_loads(xml_path)?;
    let table = loads.read_data(xml_path)?;
    Ok((loads, table))
}

/// The properties of an `<ExternalForce>` being read: element name → (text, line).
struct OpenForce {
    name: String,
    line: usize,
    props: HashMap<String, (String, usize)>,
}

/// Parses ExternalLoads XML text; `origin` names it in errors (a path, or `<string>`).
pub fn parse_external_loads(text: &str, origin: &str) -> Result<ExternalLoads, IoError> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut lines = LineCounter::new(text);
    let xml_error = |line: usize, message: String| IoError::Xml { path: origin.into(), line, message };
    let invalid = |line: usize, element: String, message: String| IoError::InvalidElement {
        path: origin.into(),
        line,
        element,
        message,
    };

    // Open elements: name and line.
    let mut open: Vec<(String, usize)> = Vec::new();
    let mut text_buf = String::new();
    // Depth (index in `open`) of <ExternalLoads>, once seen.
    let mut loads_at: Option<usize> = None;
    let mut loads: Option<ExternalLoads> = None;
    let mut loads_done = false;
    let mut force: Option<OpenForce> = None;
    let mut root: Option<(String, usize)> = None;

    loop {
        let start_offset = reader.buffer_position();
        let event =
            reader.read_event().map_err(|e| xml_error(lines.line_of(reader.error_position()), e.to_string()))?;
        let line = lines.line_of(start_offset);
        // Self-closing elements are handled as a start immediately followed by an end.
        let element_start = |e: &quick_xml::events::BytesStart| {
            let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let name_attr = e
                .try_get_attribute("name")
                .ok()
                .flatten()
                .and_then(|a| a.unescape_value().ok().map(|v| v.trim().to_string()));
            (name, name_attr)
        };
        let (start, end): (Option<(String, Option<String>)>, bool) = match &event {
            Event::Start(e) => (Some(element_start(e)), false),
            Event::Empty(e) => (Some(element_start(e)), true),
            Event::End(_) => (None, true),
            Event::Text(t) => {
                let s = t.xml_content().map_err(|e| xml_error(line, e.to_string()))?;
                text_buf.push_str(&s);
                (None, false)
            }
            Event::CData(t) => {
                let s = t.decode().map_err(|e| xml_error(line, e.to_string()))?;
                text_buf.push_str(&s);
                (None, false)
            }
            Event::GeneralRef(r) => {
                let c = match r.resolve_char_ref().map_err(|e| xml_error(line, e.to_string()))? {
                    Some(c) => c,
                    None => match r.as_ref() {
                        b"lt" => '<',
                        b"gt" => '>',
                        b"amp" => '&',
                        b"apos" => '\'',
                        b"quot" => '"',
                        other => {
                            return Err(xml_error(
                                line,
                                format!("unknown entity '&{};'", String::from_utf8_lossy(other)),
                            ))
                        }
                    },
                };
                text_buf.push(c);
                (None, false)
            }
            Event::Eof => {
                if let Some((name, l)) = open.last() {
                    return Err(xml_error(*l, format!("<{name}> is not closed before the end of the file")));
                }
                break;
            }
            _ => (None, false),
        };

        if let Some((name, name_attr)) = start {
            text_buf.clear();
            let depth = open.len();
            let parent = open.last().map(|(n, _)| n.as_str());
            let in_defaults = open.iter().any(|(n, _)| n == "defaults");
            if depth == 0 {
                match name.as_str() {
                    "OpenSimDocument" => {}
                    "ExternalLoads" => {}
                    _ => return Err(invalid(
                        line,
                        format!("<{name}>"),
                        "is not an ExternalLoads file: the root element must be <OpenSimDocument> or <ExternalLoads>"
                            .into(),
                    )),
                }
                root = Some((name.clone(), line));
            }
            let is_loads = name == "ExternalLoads"
                && loads_at.is_none()
                && (depth == 0 || (depth == 1 && parent == Some("OpenSimDocument")));
            if is_loads {
                loads_at = Some(depth);
                loads = Some(ExternalLoads {
                    name: name_attr.clone().unwrap_or_default(),
                    datafile: None,
                    external_loads_model_kinematics_file: None,
                    lowpass_cutoff_frequency_for_load_kinematics: None,
                    forces: Vec::new(),
                });
            } else if !in_defaults
                && !loads_done
                && loads_at.is_some_and(|d| depth == d + 2)
                && parent == Some("objects")
            {
                if name != "ExternalForce" {
                    return Err(invalid(
                        line,
                        format!("<{name}>"),
                        "only <ExternalForce> objects belong in the <objects> of an <ExternalLoads>".into(),
                    ));
                }
                let Some(fname) = name_attr.filter(|n| !n.is_empty()) else {
                    return Err(invalid(line, "ExternalForce".into(), "has no name attribute".into()));
                };
                if loads.as_ref().is_some_and(|l| l.force(&fname).is_some()) {
                    return Err(invalid(line, format!("ExternalForce '{fname}'"), "is defined twice".into()));
                }
                force = Some(OpenForce { name: fname, line, props: HashMap::new() });
            }
            open.push((name, line));
        }

        if end {
            let Some((name, eline)) = open.pop() else { continue };
            let depth = open.len();
            let value = std::mem::take(&mut text_buf).trim().to_string();
            if open.iter().any(|(n, _)| n == "defaults") || loads_done {
                continue;
            }
            let Some(ld) = loads_at else { continue };
            if depth == ld {
                // </ExternalLoads>
                loads_done = true;
            } else if depth == ld + 1 {
                // A property of <ExternalLoads> (`loads` is set whenever `loads_at` is).
                let Some(l) = loads.as_mut() else { continue };
                let nonempty = || Some(value.clone()).filter(|v| !v.is_empty());
                match name.as_str() {
                    "datafile" => l.datafile = nonempty(),
                    "external_loads_model_kinematics_file" => l.external_loads_model_kinematics_file = nonempty(),
                    "lowpass_cutoff_frequency_for_load_kinematics" if !value.is_empty() => {
                        let f: f64 =
                            value.parse().ok().filter(|f: &f64| !f.is_nan()).ok_or_else(|| {
                                invalid(eline, format!("<{name}>"), format!("{value:?} is not a number"))
                            })?;
                        l.lowpass_cutoff_frequency_for_load_kinematics = (f >= 0.0).then_some(f);
                    }
                    _ => {}
                }
            } else if depth == ld + 2 && name == "ExternalForce" {
                if let (Some(f), Some(l)) = (force.take(), loads.as_mut()) {
                    l.forces.push(build_force(f, origin)?);
                }
            } else if depth == ld + 3 && open.last().is_some_and(|(n, _)| n == "ExternalForce") {
                if let Some(f) = force.as_mut() {
                    f.props.insert(name, (value, eline));
                }
            }
        }
    }

    match loads {
        Some(l) => Ok(l),
        None => {
            let (element, line) = root.unwrap_or_else(|| ("the document".into(), 1));
            Err(IoError::MissingElement {
                path: origin.into(),
                line,
                element: format!("<{element}>"),
                child: "ExternalLoads".into(),
            })
        }
    }
}

/// Checks an `<ExternalForce>`'s properties as OpenSim does when it connects the force.
fn build_force(f: OpenForce, origin: &str) -> Result<ExternalForce, IoError> {
    let element = format!("ExternalForce '{}'", f.name);
    let get = |key: &str| f.props.get(key).map(|(v, _)| v.as_str()).filter(|v| !v.is_empty());
    let identifier = |key: &str| get(key).filter(|v| *v != "Unassigned").map(str::to_string);
    let flag = |key: &str| -> Result<Option<bool>, IoError> {
        let Some((v, line)) = f.props.get(key) else { return Ok(None) };
        match v.to_ascii_lowercase().as_str() {
            "true" => Ok(Some(true)),
            "false" => Ok(Some(false)),
            _ => Err(IoError::InvalidElement {
                path: origin.into(),
                line: *line,
                element: format!("<{key}> of {element}"),
                message: format!("{v:?} is not true or false"),
            }),
        }
    };
    let enabled = !flag("isDisabled")?.unwrap_or(false) && flag("appliesForce")?.unwrap_or(true);
    let Some(applied_to_body) = get("applied_to_body") else {
        return Err(IoError::MissingElement {
            path: origin.into(),
            line: f.line,
            element,
            child: "applied_to_body".into(),
        });
    };
    let force = ExternalForce {
        name: f.name.clone(),
        enabled,
        applied_to_body: applied_to_body.to_string(),
        force_expressed_in_body: get("force_expressed_in_body").unwrap_or("ground").to_string(),
        point_expressed_in_body: get("point_expressed_in_body").unwrap_or("ground").to_string(),
        force_identifier: identifier("force_identifier"),
        point_identifier: identifier("point_identifier"),
        torque_identifier: identifier("torque_identifier"),
        data_source_name: identifier("data_source_name"),
    };
    let refuse = |message: &str| IoError::InvalidElement {
        path: origin.into(),
        line: f.line,
        element: element.clone(),
        message: message.into(),
    };
    if !force.applies_force() && !force.applies_torque() {
        return Err(refuse("identifies neither a force nor a torque (<force_identifier>, <torque_identifier>)"));
    }
    if !force.applies_force() && force.specifies_point() {
        return Err(refuse("has a <point_identifier> but no <force_identifier>: a point needs a force"));
    }
    Ok(force)
}

/// Line numbers of byte offsets, counted incrementally (offsets arrive in increasing order).
struct LineCounter<'a> {
    text: &'a [u8],
    offset: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        LineCounter { text: text.as_bytes(), offset: 0, line: 1 }
    }

    fn line_of(&mut self, offset: u64) -> usize {
        let offset = (offset as usize).min(self.text.len());
        if offset < self.offset {
            return 1 + self.text[..offset].iter().filter(|&&c| c == b'\n').count();
        }
        self.line += self.text[self.offset..offset].iter().filter(|&&c| c == b'\n').count();
        self.offset = offset;
        self.line
    }
}
