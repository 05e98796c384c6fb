//! Once a contact model, its state and its outputs exist, no per-step contact call allocates: a
//! counting global allocator (counting only on the thread that switched it on) proves it.

#[path = "contact_support/mod.rs"]
mod support;
#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

use osc::contact::*;
use osc::core::spatial::{Motion, Vector3};
use osc::core::*;

/// Every per-step call of one contact model, on a configuration where the feet press in.
fn check(model: &Model, builder: ContactModelBuilder, q: &[f64], v: &[f64]) {
    let mut data = Data::new(model);
    forward_kinematics_velocity(model, &mut data, q, v).unwrap();
    let contact = builder.build(model).unwrap();
    let mut state = contact.new_state(model, &data).unwrap();
    let mut out = ContactOutput::new(&contact);
    let mut rigid = contact.rigid_foot(model, &data, FootId(0)).unwrap();
    let mut eval = FootEvaluation::new(&rigid);
    let frame = contact.feet()[0].frame;
    let k = PointKinematics {
        height: -0.01,
        normal_velocity: -0.1,
        tangential_position: Vector3::zeros(),
        slip: Vector3::new(0.1, 0.0, 0.0),
    };
    let n = allocations(|| {
        for _ in 0..3 {
            forward_kinematics_velocity(model, &mut data, q, v).unwrap();
            contact.evaluate(model, &data, &state, &mut out).unwrap();
            contact.advance_state(&mut state, &out, 1e-3).unwrap();
            let pose = get_frame_placement(model, &data, frame).unwrap();
            let twist = get_frame_velocity(model, &data, frame, ReferenceFrame::LocalWorldAligned).unwrap();
            rigid.update(&contact, model, &data).unwrap();
            rigid.evaluate(&contact, &pose, &twist, &state, WrenchPoint::FootOrigin, &mut eval).unwrap();
            rigid
                .evaluate(&contact, &pose, &Motion::zero(), &state, WrenchPoint::World(Vector3::new(0.1, 0.0, 0.2)), &mut eval)
                .unwrap();
            rigid.advance_state(&contact, &mut state, &eval, 1e-3).unwrap();
            rigid.reset_state(&contact, &pose, &mut state).unwrap();
            contact.reset_state(model, &data, &mut state).unwrap();
            let _ = contact.law().force_jacobian(&k, &state.points[0]);
            let _ = GroundReaction::from_wrench(contact.ground(), &out.feet[0].wrench, 1.0, &Vector3::zeros());
            let _ = out.body_wrench_about(1, &Vector3::new(0.3, 0.0, 0.0)).unwrap();
        }
    });
    assert_eq!(n, 0, "{} allocations in the per-step contact calls ({})", n, contact.law().name());
    assert!(out.feet[0].grf.normal_force > 1.0, "the foot pressed in");
}

#[test]
fn per_step_contact_calls_do_not_allocate() {
    // The counter sees allocations on this thread.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![0.0f64; 8]))), 1);
    let laws: [ContactLaw; 3] =
        [GerritsenLaw::default().into(), AndersonLaw::default().into(), HuntCrossleyLaw::default().into()];
    // A free body pressing 5 mm (spheres: 5 mm indentation) into a moving belt, sliding and spinning.
    let body = support::free_body(1.2, [0.05, 0.0, 0.0]);
    let q = support::free_q([0.0, 0.0, 0.0], [0.02, 0.3, -0.01]);
    let v = [0.2, -0.05, 0.1, 0.3, -0.5, 0.2];
    for law in &laws {
        let depth = 0.005 - law.sphere_radius();
        let pts: Vec<PointSpec> =
            [-0.05, 0.0, 0.1, 0.2].iter().flat_map(|&x| [-0.04, 0.04].map(|z| PointSpec::new("foot", [x, -depth, z]))).collect();
        let ground = Ground::new(Vector3::zeros(), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
        check(&body, ContactModel::builder().law(law.clone()).ground(ground).foot(FootSpec::explicit("f", "foot", pts)), &q, &v);
    }
    // subject01 (23 dof, spline knee) with both default feet under a ground through the right heel.
    let Some(model) = support::subject01() else { return };
    let q = model.neutral();
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.1 * ((k % 5) as f64 - 2.0)).collect();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let heel_y = get_frame_placement(&model, &data, model.frame_id("calcn_r").unwrap()).unwrap().trans.y;
    for law in &laws {
        let ground = Ground::new(Vector3::new(0.0, heel_y + 0.005, 0.0), Vector3::y(), Vector3::new(-1.13, 0.0, 0.0)).unwrap();
        check(&model, ContactModel::builder().law(law.clone()).ground(ground).opensim_feet(SoleLayout::default()), &q, &v);
    }
}
