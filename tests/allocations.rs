//! After `Data::new`, no per-step algorithm allocates: a counting global allocator proves it.
//! The counter only counts on the thread that switched it on, so the test harness's own
//! allocations on other threads do not interfere.

mod common;
#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations;

use osc::core::spatial::Force;
use osc::core::*;

#[test]
fn per_step_algorithms_do_not_allocate() {
    let models = common::shared_models();
    if models.is_empty() {
        return;
    }
    for (name, model) in models {
        let mut data = Data::new(&model);
        let mut rng = common::Rng::new(3);
        let q = common::random_configuration(&model, &mut rng);
        let v = rng.vec(model.nv(), -1.0, 1.0);
        let a = rng.vec(model.nv(), -1.0, 1.0);
        let tau = rng.vec(model.nv(), -1.0, 1.0);
        let fext = vec![Force::new([1.0, 2.0, 3.0].into(), [0.1, 0.2, 0.3].into()); model.njoints()];
        let frames = [FrameId(model.nframes() - 1)];
        let mut task = TaskSpace::new(&model, &frames).unwrap();
        let mut jac = nalgebra::DMatrix::zeros(6, model.nv());
        let mut q_out = vec![0.0; model.nq()];
        let mut v_out = vec![0.0; model.nv()];
        let (mut qs, mut vs) = (q.clone(), v.clone());
        let mut rk4 = Rk4::new(&model);
        let f0 = frames[0];

        let n = allocations(|| {
            forward_kinematics(&model, &mut data, &q).unwrap();
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &a).unwrap();
            crba(&model, &mut data, &q).unwrap();
            rnea(&model, &mut data, &q, &v, &a, None).unwrap();
            rnea(&model, &mut data, &q, &v, &a, Some(&fext)).unwrap();
            nonlinear_effects(&model, &mut data, &q, &v).unwrap();
            gravity_torques(&model, &mut data, &q).unwrap();
            forward_dynamics(&model, &mut data, &q, &v, &tau, Some(&fext)).unwrap();
            frame_placement(&model, &mut data, &q, f0).unwrap();
            frame_jacobian(&model, &mut data, &q, f0, ReferenceFrame::LocalWorldAligned, &mut jac).unwrap();
            frame_jacobian(&model, &mut data, &q, f0, ReferenceFrame::Local, &mut jac).unwrap();
            frame_bias_acceleration(&model, &mut data, &q, &v, f0, ReferenceFrame::LocalWorldAligned).unwrap();
            center_of_mass(&model, &mut data, &q).unwrap();
            kinetic_energy(&model, &mut data, &q, &v).unwrap();
            potential_energy(&model, &mut data, &q).unwrap();
            integrate(&model, &q, &v, &mut q_out).unwrap();
            difference(&model, &q, &q_out, &mut v_out).unwrap();
            compute_all_terms(&model, &mut data, &q, &v).unwrap();
            update_frame_placements(&model, &mut data).unwrap();
            task.update(&model, &data).unwrap();
            rk4.step(&model, &mut data, &mut qs, &mut vs, &tau, 1e-3).unwrap();
        });
        assert_eq!(n, 0, "{name}: {n} allocations in the per-step algorithms");
        // The counter itself works: an allocation is seen.
        assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))) > 0);
    }
}
