//! Experiment files: OpenSim storage files (.mot/.sto) read into tables and written back, the
//! table operations (selection, slicing, resampling, unit conversion), ExternalLoads files, and
//! one test per error kind with inline text.
//!
//! The data-driven tests read `$OSC_SHARED/data/opensim-gait2392/` and print `SKIPPED` when the
//! shared folder is absent.

mod common;

use osc::io::error::{ForceQuantity, TableError};
use osc::io::external_loads::{load_data, parse_external_loads, read_external_loads, ExternalForce};
use osc::io::storage::{format_storage, parse_storage, read_storage, write_storage};
use osc::io::table::{SplineEnd, Table};
use osc::io::IoError;
use std::path::{Path, PathBuf};

const ORIGIN: &str = "probe.sto";

/// The gait2392 folder of the shared data, or `None` (printed) when absent.
fn gait_dir() -> Option<PathBuf> {
    let dir = common::shared_dir()?.join("data").join("opensim-gait2392");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: {} not found", dir.display());
        None
    }
}

/// Every .sto and .mot under `dir`, sorted.
fn storage_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().path()) {
            if e.is_dir() {
                stack.push(e);
            } else if e.extension().is_some_and(|x| x == "sto" || x == "mot") {
                out.push(e);
            }
        }
    }
    out.sort();
    out
}

/// A unique path under the system temp dir (nothing is created).
fn temp_path(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos();
    std::env::temp_dir().join(format!("osc_storage_{}_{}_{}", std::process::id(), nanos, tag))
}

fn parse(text: &str) -> Result<Table, IoError> {
    parse_storage(text, ORIGIN)
}

fn parse_err(text: &str) -> IoError {
    match parse(text) {
        Ok(t) => panic!("expected an error, got a table with {} rows", t.nrows()),
        Err(e) => e,
    }
}

/// The message contains every needle.
fn assert_message(e: &dyn std::error::Error, needles: &[&str]) {
    let msg = e.to_string();
    for n in needles {
        assert!(msg.contains(n), "message does not contain {n:?}: {msg}");
    }
}

/// Same times, labels, values (bit for bit) and metadata.
fn assert_identical(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.name(), b.name(), "{what}: name");
    assert_eq!(a.labels(), b.labels(), "{what}: labels");
    assert_eq!(a.in_degrees(), b.in_degrees(), "{what}: inDegrees");
    assert_eq!(a.header(), b.header(), "{what}: header entries");
    assert_eq!(a.description(), b.description(), "{what}: description");
    assert_eq!(a.nrows(), b.nrows(), "{what}: rows");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a.time()), bits(b.time()), "{what}: time");
    assert_eq!(bits(a.data()), bits(b.data()), "{what}: data");
}

const IK_LABELS: [&str; 23] = [
    "pelvis_tilt",
    "pelvis_list",
    "pelvis_rotation",
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tz",
    "hip_flexion_r",
    "hip_adduction_r",
    "hip_rotation_r",
    "knee_angle_r",
    "ankle_angle_r",
    "subtalar_angle_r",
    "mtp_angle_r",
    "hip_flexion_l",
    "hip_adduction_l",
    "hip_rotation_l",
    "knee_angle_l",
    "ankle_angle_l",
    "subtalar_angle_l",
    "mtp_angle_l",
    "lumbar_extension",
    "lumbar_bending",
    "lumbar_rotation",
];

// --- the shared files --------------------------------------------------------------------------

#[test]
fn reads_the_ik_motion() {
    let Some(dir) = gait_dir() else { return };
    let t = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    assert_eq!(t.name(), "Coordinates");
    assert_eq!((t.nrows(), t.ncols()), (211, 23));
    assert!(t.in_degrees());
    assert_eq!(t.labels(), IK_LABELS);
    assert_eq!(t.time()[0], 0.5);
    assert!((t.time()[210] - 4.0).abs() < 1e-6, "last time {}", t.time()[210]);
    // 60 Hz, to the file's 8 decimals.
    assert!(t.time().windows(2).all(|w| (w[1] - w[0] - 1.0 / 60.0).abs() < 1e-7));
    // First row values, as printed in the file.
    assert_eq!(t.value(0, 0).unwrap(), 4.76281529);
    assert_eq!(t.column("pelvis_tx").unwrap()[0], 0.58952689);
    assert_eq!(t.column("subtalar_angle_r").unwrap()[0], 5.04338320);
    // The free-text header lines are kept; nRows etc. are not (they are derived when written).
    assert_eq!(t.description(), ["Units are S.I. units (second, meters, Newtons, ...)", "Angles are in degrees."]);
    assert!(t.header().is_empty(), "{:?}", t.header());
}

#[test]
fn reads_the_ground_reactions() {
    let Some(dir) = gait_dir() else { return };
    let t = read_storage(dir.join("subject01_walk1_grf.mot")).unwrap();
    assert_eq!(t.name(), "subject01_walk1_grf.mot");
    assert_eq!((t.nrows(), t.ncols()), (1501, 18));
    assert_eq!(t.time_range(), Some((0.0, 2.5)));
    assert_eq!(&t.labels()[..3], ["ground_force_vx", "ground_force_vy", "ground_force_vz"]);
    assert_eq!(t.labels()[17], "1_ground_torque_z");
    assert_eq!(t.column("ground_force_vy").unwrap()[0], 745.4661142);
    assert!(t.column("ground_force_py").unwrap().iter().all(|&y| y == -0.0075));
}

#[test]
fn every_reference_storage_file_parses() {
    let Some(dir) = gait_dir() else { return };
    let mut files = storage_files(&dir.join("reference"));
    files.extend(storage_files(&dir.join("upstream_reference")));
    assert!(files.len() >= 23, "found only {} files", files.len());
    for f in &files {
        let t = read_storage(f).unwrap_or_else(|e| panic!("{e}"));
        assert!(t.nrows() > 0 && t.ncols() > 0, "{}", f.display());
        println!("{:>5} rows {:>4} columns  inDegrees={:<5}  {}", t.nrows(), t.ncols(), t.in_degrees(), f.display());
    }
}

#[test]
fn round_trip_is_bit_for_bit() {
    let Some(dir) = gait_dir() else { return };
    let mut files = vec![dir.join("subject01_walk1_ik.mot"), dir.join("subject01_walk1_grf.mot")];
    files.extend(storage_files(&dir.join("reference")));
    files.extend(storage_files(&dir.join("upstream_reference")));
    for f in &files {
        let a = read_storage(f).unwrap();
        let b = parse_storage(&format_storage(&a), "<written>").unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_identical(&a, &b, &f.display().to_string());
    }
    // Through a file, and the written header.
    let a = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let p = temp_path("ik.mot");
    write_storage(&p, &a).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.starts_with("Coordinates\nversion=1\nnRows=211\nnColumns=24\ninDegrees=yes\n"), "{}", &text[..120]);
    assert!(text.contains("endheader\ntime\tpelvis_tilt\tpelvis_list\t"));
    assert!(text.contains("\n0.5\t4.76281529\t"));
    let b = read_storage(&p).unwrap();
    std::fs::remove_file(&p).unwrap();
    assert_identical(&a, &b, "ik via file");
}

#[test]
fn round_trip_of_awkward_numbers() {
    let vals =
        vec![0.0, -0.0, 1e-300, -2.5e300, 5e-324, f64::MAX, 0.1, 1.0 / 3.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let n = vals.len();
    let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    let t = Table::new("awkward", time, vec!["x".into()], vec![vals]).unwrap();
    let back = parse(&format_storage(&t)).unwrap();
    assert_identical(&t, &back, "awkward");
}

#[test]
fn slicing_one_right_stride() {
    let Some(dir) = gait_dir() else { return };
    let t = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let s = t.slice_time(0.618, 1.852).unwrap();
    let expect: Vec<usize> = (0..t.nrows()).filter(|&i| t.time()[i] >= 0.618 && t.time()[i] <= 1.852).collect();
    assert_eq!(s.nrows(), expect.len());
    assert_eq!(s.nrows(), 74); // 0.6333 … 1.85 s at 60 Hz
    assert!(s.time()[0] >= 0.618 && *s.time().last().unwrap() <= 1.852);
    let i0 = expect[0];
    for (k, &i) in expect.iter().enumerate() {
        assert_eq!(s.time()[k], t.time()[i]);
        assert_eq!(s.column("knee_angle_r").unwrap()[k], t.column("knee_angle_r").unwrap()[i]);
    }
    assert_eq!(s.value(0, 22).unwrap(), t.value(i0, 22).unwrap());
    assert_eq!((s.name(), s.in_degrees(), s.labels()), (t.name(), t.in_degrees(), t.labels()));
    // Inclusive bounds at sample times.
    let (a, b) = (t.time()[10], t.time()[20]);
    assert_eq!(t.slice_time(a, b).unwrap().nrows(), 11);
    assert_eq!(t.slice_time(a, a).unwrap().nrows(), 1);
    // Refusals.
    assert!(matches!(t.slice_time(0.4, 1.0), Err(TableError::OutsideTimeRange { time, .. }) if time == 0.4));
    assert!(matches!(t.slice_time(1.0, 4.5), Err(TableError::OutsideTimeRange { .. })));
    assert!(matches!(t.slice_time(1.0, 0.9), Err(TableError::InvalidInterval { .. })));
    assert!(matches!(t.slice_time(f64::NAN, 0.9), Err(TableError::InvalidInterval { .. })));
    assert!(matches!(t.slice_time(a + 1e-4, a + 2e-4), Err(TableError::EmptySlice { .. })));
}

// --- table operations on synthetic data --------------------------------------------------------

/// A table of `f` and `g` sampled at non-uniform times in [0, 2].
fn sampled(f: impl Fn(f64) -> f64, g: impl Fn(f64) -> f64) -> Table {
    let time: Vec<f64> = (0..=20).map(|i| 2.0 * (i as f64 / 20.0).powf(1.3)).collect();
    let cf = time.iter().map(|&t| f(t)).collect();
    let cg = time.iter().map(|&t| g(t)).collect();
    Table::new("synthetic", time, vec!["f".into(), "g".into()], vec![cf, cg]).unwrap()
}

fn targets() -> Vec<f64> {
    (0..=199).map(|i| 2.0 * i as f64 / 199.0).collect()
}

#[test]
fn linear_resampling_is_exact_on_lines() {
    let line = |t: f64| 3.0 * t - 1.25;
    let t = sampled(line, |t| -0.5 * t + 7.0);
    let times = targets();
    let r = t.resample_linear(&times).unwrap();
    assert_eq!(r.time(), &times[..]);
    for (k, &x) in times.iter().enumerate() {
        assert!((r.column("f").unwrap()[k] - line(x)).abs() <= 1e-14, "t={x}");
        assert!((r.column("g").unwrap()[k] - (-0.5 * x + 7.0)).abs() <= 1e-14, "t={x}");
    }
    // At the samples themselves the values are the stored ones, bit for bit.
    let at = t.resample_linear(t.time()).unwrap();
    assert_eq!(at.data(), t.data());
    // Outside the range.
    assert!(matches!(t.resample_linear(&[-0.1, 1.0]), Err(TableError::OutsideTimeRange { .. })));
    assert!(matches!(t.resample_linear(&[0.0, 2.1]), Err(TableError::OutsideTimeRange { .. })));
    assert!(matches!(t.resample_linear(&[1.0, 0.5]), Err(TableError::TimeNotIncreasing { .. })));
}

#[test]
fn cubic_resampling() {
    let cubic = |t: f64| 2.0 * t * t * t - 3.0 * t * t + 0.5 * t + 1.0;
    let t = sampled(cubic, |t| 4.0 * t - 2.0);
    let times = targets();
    // Not-a-knot splines reproduce cubics.
    let r = t.resample_spline(&times, SplineEnd::NotAKnot).unwrap();
    let f = r.column("f").unwrap();
    for (k, &x) in times.iter().enumerate() {
        assert!((f[k] - cubic(x)).abs() <= 1e-12, "t={x}: {} vs {}", f[k], cubic(x));
    }
    // Natural splines reproduce lines, pass through the samples, and are close to the cubic inside.
    let r = t.resample_cubic(&times).unwrap();
    for (k, &x) in times.iter().enumerate() {
        assert!((r.column("g").unwrap()[k] - (4.0 * x - 2.0)).abs() <= 1e-12, "t={x}");
        if (0.3..1.7).contains(&x) {
            assert!((r.column("f").unwrap()[k] - cubic(x)).abs() < 2e-3, "t={x}");
        }
    }
    assert_eq!(t.resample_cubic(t.time()).unwrap().data(), t.data());
    // Natural spline through (0,0), (1,1), (2,0): M1 = -3, S(0.5) = 0.6875 by hand.
    let small = Table::new("", vec![0.0, 1.0, 2.0], vec!["y".into()], vec![vec![0.0, 1.0, 0.0]]).unwrap();
    let v = small.resample_cubic(&[0.5, 1.5]).unwrap();
    assert!((v.value(0, 0).unwrap() - 0.6875).abs() < 1e-15 && (v.value(1, 0).unwrap() - 0.6875).abs() < 1e-15);
    // Not-a-knot with three samples is the parabola 2t - t^2.
    let v = small.resample_spline(&[0.5], SplineEnd::NotAKnot).unwrap();
    assert!((v.value(0, 0).unwrap() - 0.75).abs() < 1e-15);
    // Four samples: not-a-knot is the cubic through them.
    let four =
        Table::new("", vec![0.0, 0.5, 1.25, 2.0], vec!["y".into()], vec![[0.0, 0.5, 1.25, 2.0].map(cubic).to_vec()])
            .unwrap();
    let v = four.resample_spline(&[0.3, 1.7], SplineEnd::NotAKnot).unwrap();
    assert!((v.value(0, 0).unwrap() - cubic(0.3)).abs() < 1e-12 && (v.value(1, 0).unwrap() - cubic(1.7)).abs() < 1e-12);
    // Two samples: a line.
    let two = Table::new("", vec![0.0, 2.0], vec!["y".into()], vec![vec![1.0, 5.0]]).unwrap();
    assert_eq!(two.resample_cubic(&[1.0]).unwrap().value(0, 0).unwrap(), 3.0);
    assert!(matches!(t.resample_cubic(&[2.5]), Err(TableError::OutsideTimeRange { .. })));
}

#[test]
fn select_columns_and_units() {
    let Some(dir) = gait_dir() else { return };
    let ik = read_storage(dir.join("subject01_walk1_ik.mot")).unwrap();
    let s = ik.select(&["knee_angle_r", "pelvis_tx"]).unwrap();
    assert_eq!(s.labels(), ["knee_angle_r", "pelvis_tx"]);
    assert_eq!(s.column("knee_angle_r").unwrap(), ik.column("knee_angle_r").unwrap());
    assert!(s.in_degrees());

    // Degrees to radians for the rotational columns only: the caller knows which they are.
    let rotational: Vec<&str> =
        IK_LABELS.iter().copied().filter(|l| !matches!(*l, "pelvis_tx" | "pelvis_ty" | "pelvis_tz")).collect();
    let mut rad = ik.clone();
    rad.degrees_to_radians(&rotational).unwrap();
    assert!(rad.in_degrees(), "the flag changes only when told");
    rad.set_in_degrees(false);
    let k = ik.column("knee_angle_r").unwrap()[5];
    assert!((rad.column("knee_angle_r").unwrap()[5] - k.to_radians()).abs() < 1e-15);
    assert_eq!(rad.column("pelvis_tx").unwrap(), ik.column("pelvis_tx").unwrap());
    let mut back = rad.clone();
    back.radians_to_degrees(&rotational).unwrap();
    assert!((back.column("knee_angle_r").unwrap()[5] - k).abs() < 1e-12);
    // An unknown name changes nothing.
    let mut bad = ik.clone();
    assert!(matches!(bad.degrees_to_radians(&["knee_angle_r", "knee_angel_l"]), Err(TableError::UnknownColumn { .. })));
    assert_eq!(bad, ik);
    // Written and read back, the radians table says inDegrees=no.
    let again = parse(&format_storage(&rad)).unwrap();
    assert!(!again.in_degrees());

    // Adding columns.
    let extra: Vec<f64> = ik.time().iter().map(|t| 2.0 * t).collect();
    let wide = ik.clone().with_column("twice_time", extra.clone()).unwrap();
    assert_eq!(wide.ncols(), 24);
    assert_eq!(wide.column("twice_time").unwrap(), &extra[..]);
    assert!(matches!(wide.clone().with_column("twice_time", extra.clone()), Err(TableError::DuplicateLabel { .. })));
    assert!(matches!(ik.clone().with_column("short", vec![1.0]), Err(TableError::LengthMismatch { .. })));
    assert!(matches!(ik.clone().with_column("time", extra), Err(TableError::InvalidLabel { .. })));
}

#[test]
fn table_construction_is_validated() {
    let l = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(matches!(
        Table::new("", vec![0.0, 1.0], l(&["a"]), vec![vec![1.0]]),
        Err(TableError::LengthMismatch { expected: 2, found: 1, .. })
    ));
    assert!(matches!(
        Table::new("", vec![0.0, 1.0], l(&["a", "b"]), vec![vec![1.0, 2.0]]),
        Err(TableError::LengthMismatch { .. })
    ));
    assert!(matches!(
        Table::new("", vec![0.0, 0.0], l(&["a"]), vec![vec![1.0, 2.0]]),
        Err(TableError::TimeNotIncreasing { row: 1, .. })
    ));
    assert!(matches!(
        Table::new("", vec![0.0, f64::NAN], l(&["a"]), vec![vec![1.0, 2.0]]),
        Err(TableError::NonFiniteTime { row: 1, .. })
    ));
    let e = Table::new("", vec![0.0], l(&["a", "b", "a"]), vec![vec![1.0], vec![2.0], vec![3.0]]).unwrap_err();
    assert_eq!(e, TableError::DuplicateLabel { label: "a".into(), first: 1, second: 3 });
    assert!(matches!(Table::new("", vec![0.0], l(&["a b"]), vec![vec![1.0]]), Err(TableError::InvalidLabel { .. })));
    assert!(matches!(
        Table::new("nRows=3", vec![0.0], l(&["a"]), vec![vec![1.0]]),
        Err(TableError::InvalidHeaderText { .. })
    ));
    let t = Table::new("", vec![0.0], l(&["a"]), vec![vec![1.0]]).unwrap();
    assert!(matches!(t.value(1, 0), Err(TableError::RowOutOfRange { row: 1, nrows: 1 })));
    assert!(matches!(t.value(0, 1), Err(TableError::ColumnOutOfRange { col: 1, ncols: 1 })));
    let mut t = t;
    assert!(t.set_header_value("nRows", "3").is_err());
    t.set_header_value("trial", "walk 1").unwrap();
    t.set_description(vec!["Recorded on a treadmill.".into()]).unwrap();
    assert!(t.set_description(vec!["endheader".into()]).is_err());
    let back = parse(&format_storage(&t)).unwrap();
    assert_eq!(back.header_value("trial"), Some("walk 1"));
    assert_eq!(back.description(), ["Recorded on a treadmill."]);
}

// --- ExternalLoads -------------------------------------------------------------------------------

#[test]
fn reads_the_external_loads() {
    let Some(dir) = gait_dir() else { return };
    let xml = dir.join("subject01_walk1_grf.xml");
    let loads = read_external_loads(&xml).unwrap();
    assert_eq!(loads.name, "Ex2");
    assert_eq!(loads.datafile.as_deref(), Some("subject01_walk1_grf.mot"));
    assert_eq!(loads.external_loads_model_kinematics_file, None);
    assert_eq!(loads.lowpass_cutoff_frequency_for_load_kinematics, None);
    assert_eq!(loads.forces.len(), 2, "the <defaults> block is ignored");
    let expect = |f: &ExternalForce, name: &str, body: &str, prefix: &str| {
        assert_eq!(f.name, name);
        assert!(f.enabled);
        assert_eq!(f.applied_to_body, body);
        assert_eq!((f.force_expressed_in_body.as_str(), f.point_expressed_in_body.as_str()), ("ground", "ground"));
        assert_eq!(f.force_identifier.as_deref(), Some(format!("{prefix}ground_force_v").as_str()));
        assert_eq!(f.point_identifier.as_deref(), Some(format!("{prefix}ground_force_p").as_str()));
        assert_eq!(f.torque_identifier.as_deref(), Some(format!("{prefix}ground_torque_").as_str()));
        assert_eq!(f.data_source_name, None, "'Unassigned' means none");
    };
    expect(&loads.forces[0], "ExternalForce_1", "calcn_r", "");
    expect(&loads.forces[1], "ExternalForce_2", "calcn_l", "1_");

    assert_eq!(loads.data_path(&xml).unwrap(), dir.join("subject01_walk1_grf.mot"));
    let (loads2, table) = load_data(&xml).unwrap();
    assert_eq!(loads2, loads);
    assert_eq!((table.nrows(), table.ncols()), (1501, 18));
    let label = |j: usize| table.labels()[j].as_str();
    let c = loads.forces[0].columns(&table).unwrap();
    assert_eq!(c.force.unwrap().map(label), ["ground_force_vx", "ground_force_vy", "ground_force_vz"]);
    assert_eq!(c.point.unwrap().map(label), ["ground_force_px", "ground_force_py", "ground_force_pz"]);
    assert_eq!(c.torque.unwrap().map(label), ["ground_torque_x", "ground_torque_y", "ground_torque_z"]);
    let c = loads.force("ExternalForce_2").unwrap().columns(&table).unwrap();
    assert_eq!(c.force.unwrap().map(label), ["1_ground_force_vx", "1_ground_force_vy", "1_ground_force_vz"]);
    assert_eq!(c.point.unwrap().map(label), ["1_ground_force_px", "1_ground_force_py", "1_ground_force_pz"]);
    assert_eq!(c.torque.unwrap().map(label), ["1_ground_torque_x", "1_ground_torque_y", "1_ground_torque_z"]);
    // The right heel strikes at 0.6182 s (README): vertical force crosses 20 N there.
    let fy = table.column_at(c.force.unwrap()[1]).unwrap();
    assert!(fy[0] > 20.0);
}

/// An ExternalLoads document with the given forces and extra ExternalLoads properties.
fn loads_xml(forces: &str, extra: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<OpenSimDocument Version=\"40000\">\n<ExternalLoads name=\"probe\">\n<objects>\n{forces}</objects>\n<groups/>\n{extra}</ExternalLoads>\n</OpenSimDocument>\n"
    )
}

const FORCE_R: &str = "<ExternalForce name=\"right\">\n<applied_to_body>calcn_r</applied_to_body>\n<force_expressed_in_body>ground</force_expressed_in_body>\n<point_expressed_in_body>ground</point_expressed_in_body>\n<force_identifier>ground_force_v</force_identifier>\n<point_identifier>ground_force_p</point_identifier>\n<torque_identifier>ground_torque_</torque_identifier>\n</ExternalForce>\n";

#[test]
fn external_loads_inline() {
    let l = parse_external_loads(
        &loads_xml(FORCE_R, "<datafile> grf.mot </datafile>\n<lowpass_cutoff_frequency_for_load_kinematics>6</lowpass_cutoff_frequency_for_load_kinematics>\n<external_loads_model_kinematics_file>ik.mot</external_loads_model_kinematics_file>\n<defaults><ExternalForce name=\"default\"/></defaults>\n"),
        "probe.xml",
    )
    .unwrap();
    assert_eq!(l.datafile.as_deref(), Some("grf.mot"));
    assert_eq!(l.lowpass_cutoff_frequency_for_load_kinematics, Some(6.0));
    assert_eq!(l.external_loads_model_kinematics_file.as_deref(), Some("ik.mot"));
    assert_eq!(l.forces.len(), 1);
    assert_eq!(l.data_path("/data/trial/probe.xml").unwrap(), Path::new("/data/trial/grf.mot"));
    // Negative cut-off: no filtering.
    let l = parse_external_loads(
        &loads_xml(
            FORCE_R,
            "<lowpass_cutoff_frequency_for_load_kinematics>-1</lowpass_cutoff_frequency_for_load_kinematics>",
        ),
        "x",
    )
    .unwrap();
    assert_eq!(l.lowpass_cutoff_frequency_for_load_kinematics, None);

    // OpenSim's prefix rule when identifier + x/y/z is absent: the three columns starting with it.
    let time = vec![0.0, 1.0];
    let cols = |n: usize| (0..n).map(|_| vec![0.0, 0.0]).collect::<Vec<_>>();
    let labels =
        ["F_1", "F_2", "F_3", "ground_force_vx", "ground_force_vy", "ground_force_vz"].map(String::from).to_vec();
    let t = Table::new("grf", time.clone(), labels, cols(6)).unwrap();
    let mut f = l.forces[0].clone();
    f.point_identifier = None;
    f.torque_identifier = Some("F_".into());
    let c = f.columns(&t).unwrap();
    assert_eq!(c.torque, Some([0, 1, 2]));
    assert_eq!(c.force, Some([3, 4, 5]));
    assert_eq!(c.point, None);

    // Missing columns are named.
    let e = l.forces[0].columns(&t).unwrap_err();
    match &e {
        IoError::MissingForceColumns { path, force, quantity, missing, prefix_matches, .. } => {
            assert_eq!((path.as_str(), force.as_str(), *quantity), ("grf", "right", ForceQuantity::Point));
            assert_eq!(missing[..], ["ground_force_px", "ground_force_py", "ground_force_pz"]);
            assert!(prefix_matches.is_empty());
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_message(&e, &["ExternalForce 'right'", "point identifier 'ground_force_p'", "ground_force_px"]);
}

// --- one test per error kind -------------------------------------------------------------------

const GOOD: &str = "Coordinates\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\ntime\ta\tb\n0.0\t1\t2\n0.1\t3\t4\n0.2\t5\t6\n";

#[test]
fn header_styles_and_tolerance() {
    let t = parse(GOOD).unwrap();
    assert_eq!((t.name(), t.nrows(), t.ncols(), t.in_degrees()), ("Coordinates", 3, 2, true));
    // CRLF, trailing tabs and blanks, runs of spaces, blank trailing lines, 'Time'.
    let crlf = "Coordinates\t\t\r\nversion=1\t\r\nnRows=3\r\nnColumns=3\r\ninDegrees=no\r\nendheader\t\t\r\n\r\nTime   a  \t b\r\n 0.0   1 2\r\n0.1\t3\t4\r\n0.2 5\t\t6\r\n\r\n\r\n";
    let u = parse(crlf).unwrap();
    assert_eq!(
        (u.name(), u.nrows(), u.labels(), u.in_degrees()),
        ("Coordinates", 3, &["a".to_string(), "b".to_string()][..], false)
    );
    assert_eq!(u.data(), t.data());
    // SIMM motion style.
    let simm =
        "name walk.mot\ndatacolumns 3\ndatarows 3\nrange 0.0 0.2\nwrap\nendheader\ntime a b\n0 1 2\n0.1 3 4\n0.2 5 6\n";
    let s = parse(simm).unwrap();
    assert_eq!((s.name(), s.nrows(), s.ncols(), s.in_degrees()), ("walk.mot", 3, 2, false));
    assert_eq!(s.header(), [("wrap".to_string(), String::new())]);
    // No counts at all; other entries kept in order; 'Angles are in degrees.' decides without inDegrees.
    let bare =
        "Results\nDataType=double\nOpenSimVersion=4.6\ntrial=1\nAngles are in degrees.\nendheader\ntime a\n0 1\n";
    let b = parse(bare).unwrap();
    assert!(b.in_degrees());
    assert_eq!(b.header_value("OpenSimVersion"), Some("4.6"));
    assert_eq!(b.header().iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>(), ["OpenSimVersion", "trial"]);
    // A header with a non-double DataType is refused.
    let e = parse_err("x\nDataType=Vec3\nendheader\ntime a\n0 1,2,3\n");
    assert!(matches!(&e, IoError::HeaderValue { line: 2, key, .. } if key == "DataType"));
    // inDegrees must be yes or no.
    let e = parse_err("x\ninDegrees=maybe\nendheader\ntime a\n0 1\n");
    assert!(matches!(&e, IoError::HeaderValue { line: 2, key, value, .. } if key == "inDegrees" && value == "maybe"));
    assert_message(&e, &[ORIGIN, ":2:", "inDegrees", "maybe"]);
    // An empty data section is an empty table.
    let e = parse("x\nendheader\ntime a\n").unwrap();
    assert_eq!((e.nrows(), e.ncols()), (0, 1));
}

#[test]
fn error_missing_endheader() {
    let e = parse_err("Coordinates\nversion=1\nnRows=1\ntime\ta\n0\t1\n");
    assert!(matches!(&e, IoError::MissingEndHeader { path, lines: 5 } if path == ORIGIN), "{e:?}");
    assert_message(&e, &[ORIGIN, "endheader"]);
}

#[test]
fn error_nrows_mismatch() {
    let e = parse_err(&GOOD.replace("nRows=3", "nRows=4"));
    assert!(
        matches!(&e, IoError::HeaderMismatch { line: 3, key, declared: 4, found: 3, .. } if key == "nRows"),
        "{e:?}"
    );
    assert_message(&e, &[ORIGIN, ":3:", "nRows=4", "3 data rows"]);
    let e = parse_err(&GOOD.replace("nColumns=3", "nColumns=24"));
    assert!(
        matches!(&e, IoError::HeaderMismatch { line: 4, key, declared: 24, found: 3, .. } if key == "nColumns"),
        "{e:?}"
    );
    let e = parse_err("name x\ndatarows 2\nendheader\ntime a\n0 1\n");
    assert!(
        matches!(&e, IoError::HeaderMismatch { line: 2, key, declared: 2, found: 1, .. } if key == "datarows"),
        "{e:?}"
    );
    let e = parse_err(&GOOD.replace("nRows=3", "nRows=three"));
    assert!(matches!(&e, IoError::HeaderValue { line: 3, key, .. } if key == "nRows"), "{e:?}");
}

#[test]
fn error_wrong_value_count() {
    // Line 9 (the second data row) lacks column 'b'.
    let e = parse_err(&GOOD.replace("0.1\t3\t4\n", "0.1\t3\n"));
    match &e {
        IoError::WrongValueCount { path, line, expected, found, column } => {
            assert_eq!((path.as_str(), *line, *expected, *found, column.as_str()), (ORIGIN, 9, 3, 2, "b"));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_message(&e, &[ORIGIN, ":9:", "'b'"]);
    let e = parse_err(&GOOD.replace("0.2\t5\t6\n", "0.2\t5\t6\t7\n"));
    assert!(matches!(&e, IoError::WrongValueCount { line: 10, expected: 3, found: 4, .. }), "{e:?}");
    assert_message(&e, &["extra value", "'b'"]);
}

#[test]
fn error_non_numeric_token() {
    let e = parse_err(&GOOD.replace("0.1\t3\t4", "0.1\tabc\t4"));
    assert!(
        matches!(&e, IoError::BadNumber { line: 9, column, token, .. } if column == "a" && token == "abc"),
        "{e:?}"
    );
    assert_message(&e, &[ORIGIN, ":9:", "column 'a'", "abc"]);
    let e = parse_err(&GOOD.replace("0.1\t3\t4", "0.1x\t3\t4"));
    assert!(matches!(&e, IoError::BadNumber { line: 9, column, .. } if column == "time"), "{e:?}");
    let e = parse_err(&GOOD.replace("0.1\t3\t4", "nan\t3\t4"));
    assert!(matches!(&e, IoError::NonFiniteTime { line: 9, .. }), "{e:?}");
}

#[test]
fn error_duplicate_label() {
    let e = parse_err(&GOOD.replace("time\ta\tb", "time\ta\ta"));
    assert!(matches!(&e, IoError::DuplicateLabel { line: 7, label, first: 2, second: 3, .. } if label == "a"), "{e:?}");
    assert_message(&e, &[ORIGIN, ":7:", "'a'"]);
    let e = parse_err(&GOOD.replace("time\ta\tb", "time\ta\tTime"));
    assert!(matches!(&e, IoError::DuplicateLabel { label, first: 1, second: 3, .. } if label == "Time"), "{e:?}");
}

#[test]
fn error_first_column_not_time() {
    let e = parse_err(&GOOD.replace("time\ta\tb", "frame\ta\tb"));
    assert!(matches!(&e, IoError::NoTimeColumn { line: 7, found, .. } if found == "frame"), "{e:?}");
    assert_message(&e, &[ORIGIN, "'frame'", "time"]);
    let e = parse_err("x\nendheader\n\n\n");
    assert!(matches!(&e, IoError::NoLabels { line: 3, .. }), "{e:?}");
}

#[test]
fn error_non_increasing_time() {
    let e = parse_err(&GOOD.replace("0.2\t5\t6", "0.1\t5\t6"));
    assert!(
        matches!(&e, IoError::TimeNotIncreasing { line: 10, previous, time, .. } if *previous == 0.1 && *time == 0.1),
        "{e:?}"
    );
    assert_message(&e, &[ORIGIN, ":10:", "0.1"]);
}

#[test]
fn error_unknown_column_name() {
    let t = parse(&GOOD.replace("time\ta\tb", "time\thip_flexion_r\thip_flexion_l")).unwrap();
    let e = t.column("hip_flexion").unwrap_err();
    match &e {
        TableError::UnknownColumn { table, name, suggestions, close, ncols } => {
            assert_eq!((table.as_str(), name.as_str(), *close, *ncols), ("Coordinates", "hip_flexion", true, 2));
            assert_eq!(suggestions, &["hip_flexion_r", "hip_flexion_l"]);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_message(&e, &["'hip_flexion'", "did you mean", "'hip_flexion_r'"]);
    let e = t.column("zzz").unwrap_err();
    assert!(matches!(&e, TableError::UnknownColumn { close: false, .. }));
    assert_message(&e, &["'zzz'", "hip_flexion_r, hip_flexion_l"]);
    assert!(matches!(t.column_index("Hip_Flexion_R"), Err(TableError::UnknownColumn { close: true, .. })));
    assert!(matches!(t.select(&["hip_flexion_r", "nope"]), Err(TableError::UnknownColumn { .. })));
}

#[test]
fn error_external_force_missing_applied_to_body() {
    let force = FORCE_R.replace("<applied_to_body>calcn_r</applied_to_body>\n", "");
    let e = parse_external_loads(&loads_xml(&force, ""), "probe.xml").unwrap_err();
    match &e {
        IoError::MissingElement { path, line, element, child } => {
            assert_eq!(
                (path.as_str(), *line, element.as_str(), child.as_str()),
                ("probe.xml", 5, "ExternalForce 'right'", "applied_to_body")
            );
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_message(&e, &["probe.xml:5:", "ExternalForce 'right'", "<applied_to_body>"]);
    // Neither force nor torque; a point without a force.
    let none = FORCE_R.replace("ground_force_v<", "<").replace("ground_torque_<", "Unassigned<");
    let e = parse_external_loads(&loads_xml(&none, ""), "probe.xml").unwrap_err();
    assert!(
        matches!(&e, IoError::InvalidElement { line: 5, element, .. } if element == "ExternalForce 'right'"),
        "{e:?}"
    );
    // Something other than an ExternalForce in <objects>; a document that is not ExternalLoads.
    let e = parse_external_loads(&loads_xml("<PointActuator name=\"p\"/>\n", ""), "probe.xml").unwrap_err();
    assert!(matches!(&e, IoError::InvalidElement { line: 5, .. }), "{e:?}");
    let e = parse_external_loads("<OpenSimDocument><Model name=\"m\"/></OpenSimDocument>", "probe.xml").unwrap_err();
    assert!(matches!(&e, IoError::MissingElement { child, .. } if child == "ExternalLoads"), "{e:?}");
}

#[test]
fn error_xml_syntax() {
    let broken = loads_xml(FORCE_R, "").replace("</point_identifier>", "</point_identifer>");
    let e = parse_external_loads(&broken, "probe.xml").unwrap_err();
    assert!(matches!(&e, IoError::Xml { line: 10, .. }), "{e:?}");
    assert_message(&e, &["probe.xml:10:"]);
    let unclosed = "<OpenSimDocument>\n<ExternalLoads name=\"x\">\n<objects>\n";
    let e = parse_external_loads(unclosed, "probe.xml").unwrap_err();
    assert!(matches!(&e, IoError::Xml { line: 3, .. }), "{e:?}");
}

#[test]
fn error_missing_datafile() {
    // No <datafile> at all.
    let l = parse_external_loads(&loads_xml(FORCE_R, ""), "probe.xml").unwrap();
    let e = l.data_path("probe.xml").unwrap_err();
    assert!(matches!(&e, IoError::NoDataFile { loads, .. } if loads == "probe"), "{e:?}");
    assert_message(&e, &["probe.xml", "ExternalLoads 'probe'", "<datafile>"]);
    // A <datafile> that does not exist: a Read error naming the resolved path.
    let dir = temp_path("loads");
    std::fs::create_dir_all(&dir).unwrap();
    let xml = dir.join("grf.xml");
    std::fs::write(&xml, loads_xml(FORCE_R, "<datafile>absent_grf.mot</datafile>\n")).unwrap();
    let e = load_data(&xml).unwrap_err();
    assert!(
        matches!(&e, IoError::Read { path, source } if path.ends_with("absent_grf.mot") && source.kind() == std::io::ErrorKind::NotFound),
        "{e:?}"
    );
    // Present but without the columns: the data file's path and the missing labels.
    std::fs::write(dir.join("absent_grf.mot"), "grf\nendheader\ntime\tground_force_vx\n0\t1\n").unwrap();
    let e = load_data(&xml).unwrap_err();
    assert!(
        matches!(&e, IoError::MissingForceColumns { quantity: ForceQuantity::Force, missing, .. } if missing[..] == ["ground_force_vy", "ground_force_vz"]),
        "{e:?}"
    );
    assert_message(&e, &["absent_grf.mot", "ground_force_vy"]);
    std::fs::remove_dir_all(&dir).unwrap();
    // A missing XML file.
    assert!(matches!(read_external_loads(dir.join("none.xml")), Err(IoError::Read { .. })));
    assert!(matches!(read_storage(dir.join("none.sto")), Err(IoError::Read { .. })));
}

/// A motion "walk" of `osim`'s coordinates, 50 rows at 100 Hz, all zero but `column` at row `row`.
fn still_motion(osim: &osc::io::osim::OsimModel, column: &str, row: usize, value: f64) -> Table {
    let names = osim.model.dof_names().to_vec();
    let n = 50;
    let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let mut columns = vec![vec![0.0; n]; names.len()];
    columns[names.iter().position(|c| c == column).unwrap()][row] = value;
    Table::new("walk", time, names, columns).unwrap()
}

/// A table read from a file knows the file (derived tables keep it, equality ignores it), and
/// a NaN among its values is reported under the file's path, not the header's name.
#[test]
fn a_nan_in_a_motion_file_is_named_by_the_file() {
    let osim = osc::io::human_lower_body(1.75, 75.0).unwrap();
    let made = still_motion(&osim, "knee_angle_r", 20, f64::NAN);
    assert_eq!(made.source(), None);
    let p = temp_path("nan.mot");
    write_storage(&p, &made).unwrap();
    let read = read_storage(&p).unwrap();
    std::fs::remove_file(&p).unwrap();
    let shown = p.display().to_string();
    assert_eq!(read.source(), Some(shown.as_str()));
    assert_eq!(read.slice_time(0.1, 0.3).unwrap().source(), Some(shown.as_str()));
    assert_eq!(read.shown_as("<motion>"), shown);
    assert_eq!(made.shown_as("<motion>"), "walk");
    // Bit-identical contents, different sources: equal (NaN != NaN, so compare without it).
    let mut a = read.clone();
    let mut b = made.clone();
    a.column_mut("knee_angle_r").unwrap()[20] = 0.0;
    b.column_mut("knee_angle_r").unwrap()[20] = 0.0;
    assert_eq!(a, b);
    let err = |t: &Table| osc::io::coordinate_splines::CoordinateSplines::new(&osim, t, Some(6.0)).err().unwrap().to_string();
    assert_eq!(err(&read), format!("{shown}: column 'knee_angle_r' is NaN at t = 0.2 s"));
    assert_eq!(err(&made), "walk: column 'knee_angle_r' is NaN at t = 0.2 s");
}

/// A corrupt sample far beyond any motion (10³⁰⁰ m, 10⁶ degrees) is refused by name, value and
/// time before it reaches the dynamics (where 10³⁰⁰ m overflowed into a NaN mass matrix); the
/// limits themselves pass.
#[test]
fn an_implausible_coordinate_value_is_refused_by_name() {
    use osc::io::coordinate_splines::{CoordinateSplines, MAX_ROTATION, MAX_TRANSLATION};
    let osim = osc::io::human_lower_body(1.75, 75.0).unwrap();
    let with = |column: &str, value: f64, in_degrees: bool| {
        let mut t = still_motion(&osim, column, 30, value);
        t.set_in_degrees(in_degrees);
        CoordinateSplines::new(&osim, &t, Some(6.0)).err().map(|e| e.to_string())
    };
    assert_eq!(
        with("pelvis_tx", 1e300, false).as_deref(),
        Some("walk: column 'pelvis_tx' is 1e300 m at t = 0.3 s, beyond the ±1e4 m a coordinate may take")
    );
    assert_eq!(
        with("knee_angle_r", -1e6, true).unwrap(),
        "walk: column 'knee_angle_r' is -1e6 deg at t = 0.3 s, beyond the ±1e4 rad a coordinate may take"
    );
    assert_eq!(with("pelvis_tx", MAX_TRANSLATION, false), None);
    assert_eq!(with("knee_angle_r", MAX_ROTATION, false), None);
}

/// The filter in two halves of the coordinates (one on a second thread, as the tracker runs it
/// with `parallel`) gives the same splines, bit for bit, with and without the low-pass; an
/// error is the same as the sequential one.
#[test]
fn coordinate_splines_in_parallel_are_the_sequential_ones() {
    use osc::io::coordinate_splines::CoordinateSplines;
    let osim = osc::io::human_lower_body(1.75, 75.0).unwrap();
    let names = osim.model.dof_names().to_vec();
    let n = 120;
    let time: Vec<f64> = (0..n).map(|i| i as f64 / 120.0).collect();
    let columns: Vec<Vec<f64>> = (0..names.len())
        .map(|c| time.iter().map(|t| 0.1 * (1.0 + c as f64) * (std::f64::consts::TAU * (0.7 + 0.3 * c as f64) * t).sin()).collect())
        .collect();
    let motion = Table::new("walk", time, names, columns).unwrap();
    for lowpass in [Some(6.0), None] {
        let one = CoordinateSplines::new(&osim, &motion, lowpass).unwrap();
        let two = CoordinateSplines::new_in_parallel(&osim, &motion, lowpass, true).unwrap();
        assert_eq!(two.splines.len(), osim.model.nv());
        // Bit for bit through the public API (the fit info holds NaNs for an interpolant, so
        // the splines' own `==` is false even against themselves).
        let probe: Vec<f64> = (0..=200).map(|i| -0.2 + 1.4 * i as f64 / 200.0).collect();
        for (c, (a, b)) in one.splines.iter().zip(&two.splines).enumerate() {
            assert_eq!(a.knots(), b.knots(), "coordinate {c}, lowpass {lowpass:?}");
            assert_eq!(a.fitted_values(), b.fitted_values(), "coordinate {c}, lowpass {lowpass:?}");
            for d in 0..3 {
                let bits = |s: &osc::io::filter::SmoothingSpline| probe.iter().map(|&t| s.eval(t, d).to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(a), bits(b), "coordinate {c}, derivative {d}, lowpass {lowpass:?}");
            }
        }
        assert_eq!(one.processing.time(), two.processing.time());
    }
    let bad = still_motion(&osim, "mtp_angle_l", 10, f64::INFINITY);
    let err = |parallel| CoordinateSplines::new_in_parallel(&osim, &bad, Some(6.0), parallel).err().map(|e| e.to_string());
    assert_eq!(err(true), err(false));
    assert!(err(true).is_some_and(|e| e.contains("mtp_angle_l")));
}
