//! Data-driven comparison with Pinocchio: every JSON in `$OSC_SHARED/reference/pinocchio/`
//! (schema in that folder's README). Joints are mapped by name, so any model of the same schema
//! is checked with no code change.

mod common;

use osc::core::spatial::Force;
use osc::core::{
    center_of_mass, compute_all_terms, crba, forward_dynamics, get_frame_bias_acceleration, get_frame_jacobian,
    get_frame_placement, get_frame_velocity, gravity_torques, kinetic_energy, nonlinear_effects, potential_energy, rnea,
    Data, JointIndex, Model, ReferenceFrame,
};
use osc::io::urdf::{load_urdf, RootJoint};
use serde_json::Value;
use std::path::Path;

const TOLERANCE: f64 = 1e-9;

fn nums(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(nums).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("expected numbers, got {other}"),
    }
}

/// How Pinocchio's q and v map onto ours.
struct DofMap {
    /// (our joint, their idx_q, their nq)
    joints: Vec<(JointIndex, usize, usize)>,
    /// v_ours[v_map[k]] = v_theirs[k]
    v_map: Vec<usize>,
}

impl DofMap {
    fn new(model: &Model, reference: &Value) -> Result<Self, String> {
        let mut joints = Vec::new();
        let mut v_map = vec![usize::MAX; model.nv()];
        for j in reference["joints"].as_array().ok_or("no 'joints'")? {
            let name = j["name"].as_str().ok_or("joint without name")?;
            let ours = model.joint_id(name).map_err(|e| e.to_string())?;
            let jm = model.joint(ours);
            let (iq, nq, iv, nv) = (
                j["idx_q"].as_u64().unwrap() as usize,
                j["nq"].as_u64().unwrap() as usize,
                j["idx_v"].as_u64().unwrap() as usize,
                j["nv"].as_u64().unwrap() as usize,
            );
            if nv != jm.nv {
                return Err(format!("joint {name}: nv {nv} in the reference, {} here", jm.nv));
            }
            for k in 0..nv {
                v_map[iv + k] = jm.idx_v + k;
            }
            joints.push((ours, iq, nq));
        }
        if v_map.contains(&usize::MAX) {
            return Err("the reference does not cover every dof of the model".into());
        }
        Ok(Self { joints, v_map })
    }

    fn q(&self, model: &Model, theirs: &[f64]) -> Vec<f64> {
        let mut q = model.neutral();
        for &(j, iq, nq) in &self.joints {
            let jm = model.joint(j);
            if nq == 2 && jm.nq == 1 {
                // Pinocchio's continuous joint: [cos θ, sin θ].
                q[jm.idx_q] = theirs[iq + 1].atan2(theirs[iq]);
            } else {
                q[jm.idx_q..jm.idx_q + nq].copy_from_slice(&theirs[iq..iq + nq]);
            }
        }
        q
    }

    /// A v-indexed vector of theirs into our order.
    fn v(&self, theirs: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; theirs.len()];
        for (k, &o) in self.v_map.iter().enumerate() {
            v[o] = theirs[k];
        }
        v
    }

    /// Ours (v-indexed) into their order.
    fn back(&self, ours: &[f64]) -> Vec<f64> {
        self.v_map.iter().map(|&o| ours[o]).collect()
    }
}

fn check_file(shared: &Path, file: &Path) -> Result<common::Errors, String> {
    let text = std::fs::read_to_string(file).map_err(|e| e.to_string())?;
    let r: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let model_file = shared.join(r["model_file"].as_str().ok_or("no model_file")?);
    let root = match r["root_joint"].as_str() {
        Some("free_flyer") => RootJoint::FreeFlyer,
        Some("fixed") => RootJoint::Fixed,
        other => return Err(format!("unknown root_joint {other:?}")),
    };
    let model = load_urdf(&model_file, root).map_err(|e| e.to_string())?;
    let g = nums(&r["gravity"]);
    if (model.gravity() - nalgebra::Vector3::new(g[0], g[1], g[2])).amax() > 0.0 {
        return Err(format!("gravity {g:?} in the reference, {:?} here", model.gravity()));
    }
    let map = DofMap::new(&model, &r)?;
    let mut data = Data::new(&model);
    let nv = model.nv();
    let mut errs = common::Errors::default();
    let err = |e: osc::core::Error| e.to_string();
    let mut jac = nalgebra::DMatrix::zeros(6, nv);
    for s in r["samples"].as_array().ok_or("no samples")? {
        let q = map.q(&model, &nums(&s["q"]));
        let v = map.v(&nums(&s["v"]));
        let a = map.v(&nums(&s["a"]));

        let m = crba(&model, &mut data, &q).map_err(err)?.clone();
        let their_m = nums(&s["mass_matrix"]);
        let ours_m: Vec<f64> = (0..nv * nv).map(|k| m[(map.v_map[k / nv], map.v_map[k % nv])]).collect();
        errs.add("mass_matrix", &ours_m, &their_m);
        errs.add("nle", &map.back(nonlinear_effects(&model, &mut data, &q, &v).map_err(err)?.as_slice()), &nums(&s["nle"]));
        errs.add(
            "gravity_torque",
            &map.back(gravity_torques(&model, &mut data, &q).map_err(err)?.as_slice()),
            &nums(&s["gravity_torque"]),
        );
        errs.add("tau", &map.back(rnea(&model, &mut data, &q, &v, &a, None).map_err(err)?.as_slice()), &nums(&s["tau"]));
        let tau_in = map.v(&nums(&s["tau_in"]));
        errs.add(
            "aba_acceleration",
            &map.back(forward_dynamics(&model, &mut data, &q, &v, &tau_in, None).map_err(err)?.as_slice()),
            &nums(&s["aba_acceleration"]),
        );
        errs.add("com", center_of_mass(&model, &mut data, &q).map_err(err)?.as_slice(), &nums(&s["com"]));
        errs.add("kinetic_energy", &[kinetic_energy(&model, &mut data, &q, &v).map_err(err)?], &nums(&s["kinetic_energy"]));
        errs.add("potential_energy", &[potential_energy(&model, &mut data, &q).map_err(err)?], &nums(&s["potential_energy"]));

        compute_all_terms(&model, &mut data, &q, &v).map_err(err)?;
        for (name, fk) in s["frame_kinematics"].as_object().ok_or("no frame_kinematics")? {
            let f = model.frame_id(name).map_err(err)?;
            let o_m_f = get_frame_placement(&model, &data, f).map_err(err)?;
            errs.add("frame translation", o_m_f.trans.as_slice(), &nums(&fk["translation"]));
            let their_r = nums(&fk["rotation"]);
            let rows: Vec<f64> = (0..9).map(|k| o_m_f.rot[(k / 3, k % 3)]).collect();
            errs.add("frame rotation", &rows, &their_r);
            let vel = get_frame_velocity(&model, &data, f, ReferenceFrame::LocalWorldAligned).map_err(err)?;
            errs.add("frame velocity", vel.to_vector().as_slice(), &nums(&fk["velocity"]));
            get_frame_jacobian(&model, &data, f, ReferenceFrame::LocalWorldAligned, &mut jac).map_err(err)?;
            let ours_j: Vec<f64> = (0..6 * nv).map(|k| jac[(k / nv, map.v_map[k % nv])]).collect();
            errs.add("frame jacobian", &ours_j, &nums(&fk["jacobian"]));
            let bias = get_frame_bias_acceleration(&model, &data, f, ReferenceFrame::LocalWorldAligned).map_err(err)?;
            errs.add("frame bias (J̇v)", bias.to_vector().as_slice(), &nums(&fk["bias"]));
        }

        let w = &s["external_wrench"];
        let f = model.frame_id(w["frame"].as_str().ok_or("no wrench frame")?).map_err(err)?;
        let p = get_frame_placement(&model, &data, f).map_err(err)?.trans;
        let mut fext = vec![Force::zero(); model.njoints()];
        fext[model.frame(f).map_err(err)?.joint] = Force::from_slice(&nums(&w["wrench_world_at_frame_origin"])).about_origin_from_point(&p);
        errs.add(
            "tau_with_external_wrench",
            &map.back(rnea(&model, &mut data, &q, &v, &a, Some(&fext)).map_err(err)?.as_slice()),
            &nums(&s["tau_with_external_wrench"]),
        );
    }
    Ok(errs)
}

#[test]
fn pinocchio_reference_values() {
    common::check_reference_folder("reference/pinocchio", TOLERANCE, check_file);
}
