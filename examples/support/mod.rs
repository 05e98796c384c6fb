//! What the examples share (included with `#[path = "support/mod.rs"] mod support;`; not an
//! example itself): the shared folder and subject01's walking trial as the tracker reads it.
#![allow(dead_code)]

use osc::io::external_loads::load_data;
use osc::io::inverse_dynamics::AppliedLoads;
use osc::io::osim::{load_osim, OsimModel};
use osc::io::storage::read_storage;
use osc::io::table::Table;
use std::path::PathBuf;

pub type Failure = Box<dyn std::error::Error>;

/// `$OSC_SHARED/<relative>` (OSC_SHARED defaulting to `../shared` beside the checkout), or an
/// error that says what is missing and how to point at it.
pub fn shared_path(relative: &str) -> Result<PathBuf, Failure> {
    let shared = std::env::var_os("OSC_SHARED")
        .filter(|s| !s.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("shared"));
    let path = shared.join(relative);
    if !path.exists() {
        return Err(format!("{} not found: set OSC_SHARED to the folder holding {relative}", path.display()).into());
    }
    Ok(path)
}

/// subject01 walk1: the 20-dof model (gait2392 with the lumbar locked at 0), the IK motion and
/// the ExternalLoads with their data.
pub struct Subject01 {
    pub osim: OsimModel,
    pub motion: Table,
    pub loads: AppliedLoads,
}

pub fn subject01() -> Result<Subject01, Failure> {
    let trial = shared_path("data/opensim-gait2392")?;
    let lock: Vec<(String, Option<f64>)> =
        ["lumbar_extension", "lumbar_bending", "lumbar_rotation"].iter().map(|c| (c.to_string(), Some(0.0))).collect();
    let osim = load_osim(trial.join("subject01_simbody.osim"), &lock)?;
    let motion = read_storage(trial.join("subject01_walk1_ik.mot"))?;
    let (loads, data) = load_data(trial.join("subject01_walk1_grf.xml"))?;
    Ok(Subject01 { osim, motion, loads: AppliedLoads { loads, data } })
}
