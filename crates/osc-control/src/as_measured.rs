//! A tracking result's simulated motion and ground reactions as "measured" data, in the form
//! [`crate::track()`] reads: an OpenSim motion of the coordinates and ExternalLoads with their data
//! table. Tracking them again is the self-consistency check of `tests/track_self_consistency.rs`
//! (data the model itself produced should be reproduced), and a way to feed a simulation to any
//! tool that reads OpenSim files.

use crate::error::ControlError;
use crate::tracking_result::TrackingResult;
use osc_io::external_loads::{ExternalForce, ExternalLoads};
use osc_io::inverse_dynamics::AppliedLoads;
use osc_io::table::Table;

impl TrackingResult {
    /// The simulated coordinates at the result's samples as an OpenSim motion: one column per
    /// coordinate (named as in the model), `inDegrees=yes` (rotational coordinates in degrees,
    /// translations in m): `kinematics_q.sto` of [`TrackingResult::write`].
    pub fn simulated_motion(&self) -> Result<Table, ControlError> {
        self.table_named("kinematics_q.sto")
    }

    /// The simulated ground reactions as ExternalLoads: per foot one ExternalForce applied to the
    /// foot's body, force and point expressed in ground, identifiers `{body}_force_v`,
    /// `{body}_force_p` (the COP, on the ground plane) and `{body}_torque_` (the free moment);
    /// the data are `grf_simulated.sto` of [`TrackingResult::write`].
    pub fn simulated_loads(&self) -> Result<AppliedLoads, ControlError> {
        let data = self.table_named("grf_simulated.sto")?;
        let forces = self
            .feet
            .iter()
            .map(|foot| ExternalForce {
                name: format!("{}_simulated", foot.body),
                enabled: true,
                applied_to_body: foot.body.clone(),
                force_expressed_in_body: "ground".into(),
                point_expressed_in_body: "ground".into(),
                force_identifier: Some(format!("{}_force_v", foot.body)),
                point_identifier: Some(format!("{}_force_p", foot.body)),
                torque_identifier: Some(format!("{}_torque_", foot.body)),
                data_source_name: None,
            })
            .collect();
        let loads = ExternalLoads {
            name: format!("simulated ground reactions of {}", self.model_name),
            datafile: Some("grf_simulated.sto".into()),
            external_loads_model_kinematics_file: None,
            lowpass_cutoff_frequency_for_load_kinematics: None,
            forces,
        };
        Ok(AppliedLoads { loads, data })
    }

    fn table_named(&self, name: &str) -> Result<Table, ControlError> {
        self.tables()?
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| t)
            .ok_or_else(|| ControlError::BadInput(format!("the result has no table {name}")))
    }
}
