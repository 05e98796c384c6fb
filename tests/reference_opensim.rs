//! Data-driven comparison with OpenSim 4.6 / Simbody: every JSON in `$OSC_SHARED/reference/opensim/`
//! (schema in that folder's README). The model is imported from the .osim the file names and
//! coordinates are mapped by name, so another model and folder of the same schema need no change.

mod common;

use osc::core::spatial::Force;
use osc::core::{
    center_of_mass, compute_all_terms, crba, get_frame_bias_acceleration, get_frame_jacobian, get_frame_placement,
    get_frame_velocity, gravity_torques, kinetic_energy, nonlinear_effects, potential_energy, rnea, Data, Model,
    ReferenceFrame,
};
use osc::io::osim::load_osim;
use serde_json::Value;
use std::path::Path;

const TOLERANCE: f64 = 1e-8;

fn nums(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(nums).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("expected numbers, got {other}"),
    }
}

fn check_file(shared: &Path, file: &Path) -> Result<common::Errors, String> {
    let r: Value = serde_json::from_str(&std::fs::read_to_string(file).map_err(|e| e.to_string())?).map_err(|e| e.to_string())?;
    let model_file = shared.join(r["model_file"].as_str().ok_or("no model_file")?);
    let locks: Vec<(String, Option<f64>)> = r["locked_coordinates"]
        .as_array()
        .map(|a| a.iter().filter_map(|v| v.as_str().map(|s| (s.to_string(), None))).collect())
        .unwrap_or_default();
    let imported = load_osim(&model_file, &locks).map_err(|e| e.to_string())?;
    let model: &Model = &imported.model;
    let g = nums(&r["gravity"]);
    if (model.gravity() - nalgebra::Vector3::new(g[0], g[1], g[2])).amax() > 1e-12 {
        return Err(format!("gravity {g:?} in the reference, {:?} here", model.gravity()));
    }
    // Their u index k → our dof.
    let names: Vec<&str> = r["coordinates"].as_array().ok_or("no coordinates")?.iter().filter_map(|v| v.as_str()).collect();
    let map: Vec<usize> = names.iter().map(|n| model.dof_index(n).map_err(|e| e.to_string())).collect::<Result<_, _>>()?;
    if map.len() != model.nv() {
        return Err(format!("{} coordinates in the reference, {} dofs here", map.len(), model.nv()));
    }
    let ours_from = |theirs: &[f64]| {
        let mut v = vec![0.0; theirs.len()];
        for (k, &o) in map.iter().enumerate() {
            v[o] = theirs[k];
        }
        v
    };
    let back = |ours: &[f64]| map.iter().map(|&o| ours[o]).collect::<Vec<f64>>();
    let err = |e: osc::core::Error| e.to_string();
    let mut data = Data::new(model);
    let nv = model.nv();
    let mut errs = common::Errors::default();
    let mut jac = nalgebra::DMatrix::zeros(6, nv);
    for s in r["samples"].as_array().ok_or("no samples")? {
        // For coupled joints q and v are the coordinates in dof order.
        let q = ours_from(&nums(&s["q"]));
        let v = ours_from(&nums(&s["u"]));
        let a = ours_from(&nums(&s["udot"]));
        let m = crba(model, &mut data, &q).map_err(err)?.clone();
        let ours_m: Vec<f64> = (0..nv * nv).map(|k| m[(map[k / nv], map[k % nv])]).collect();
        errs.add("mass_matrix", &ours_m, &nums(&s["mass_matrix"]));
        errs.add("tau", &back(rnea(model, &mut data, &q, &v, &a, None).map_err(err)?.as_slice()), &nums(&s["tau"]));
        errs.add("tau_gravity", &back(gravity_torques(model, &mut data, &q).map_err(err)?.as_slice()), &nums(&s["tau_gravity"]));
        errs.add("tau_bias", &back(nonlinear_effects(model, &mut data, &q, &v).map_err(err)?.as_slice()), &nums(&s["tau_bias"]));
        errs.add("kinetic_energy", &[kinetic_energy(model, &mut data, &q, &v).map_err(err)?], &[s["kinetic_energy"].as_f64().unwrap()]);
        errs.add("potential_energy", &[potential_energy(model, &mut data, &q).map_err(err)?], &[s["potential_energy"].as_f64().unwrap()]);
        errs.add("center_of_mass", center_of_mass(model, &mut data, &q).map_err(err)?.as_slice(), &nums(&s["center_of_mass"]));

        compute_all_terms(model, &mut data, &q, &v).map_err(err)?;
        for (body, bk) in s["body_kinematics"].as_object().ok_or("no body_kinematics")? {
            let f = model.frame_id(body).map_err(err)?;
            let x = get_frame_placement(model, &data, f).map_err(err)?;
            errs.add("body origin", x.trans.as_slice(), &nums(&bk["origin"]));
            let rows: Vec<f64> = (0..9).map(|k| x.rot[(k / 3, k % 3)]).collect();
            errs.add("body rotation", &rows, &nums(&bk["rotation"]));
            let vel = get_frame_velocity(model, &data, f, ReferenceFrame::LocalWorldAligned).map_err(err)?;
            errs.add("body velocity", vel.to_vector().as_slice(), &nums(&bk["velocity"]));
            get_frame_jacobian(model, &data, f, ReferenceFrame::LocalWorldAligned, &mut jac).map_err(err)?;
            let ours_j: Vec<f64> = (0..6 * nv).map(|k| jac[(k / nv, map[k % nv])]).collect();
            errs.add("body jacobian", &ours_j, &nums(&bk["jacobian"]));
            let bias = get_frame_bias_acceleration(model, &data, f, ReferenceFrame::LocalWorldAligned).map_err(err)?;
            errs.add("body bias (J̇u)", bias.to_vector().as_slice(), &nums(&bk["bias"]));
        }

        // The external load: force at a ground point plus a free torque, both in ground axes.
        let load = &s["external_load"];
        let body = model.frame_id(load["body"].as_str().ok_or("no load body")?).map_err(err)?;
        let p = nums(&load["point_in_ground"]);
        let f = nums(&load["force_in_ground"]);
        let t = nums(&load["torque_in_ground"]);
        let w = Force::new(nalgebra::Vector3::new(f[0], f[1], f[2]), nalgebra::Vector3::new(t[0], t[1], t[2]))
            .about_origin_from_point(&nalgebra::Vector3::new(p[0], p[1], p[2]));
        let mut fext = vec![Force::zero(); model.njoints()];
        fext[model.frame(body).map_err(err)?.joint] = w;
        errs.add(
            "tau_with_external_load",
            &back(rnea(model, &mut data, &q, &v, &a, Some(&fext)).map_err(err)?.as_slice()),
            &nums(&s["tau_with_external_load"]),
        );
    }
    Ok(errs)
}

#[test]
fn opensim_reference_values() {
    common::check_reference_folder("reference/opensim", TOLERANCE, check_file);
}
