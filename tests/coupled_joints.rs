//! Function-coupled joints: the coordinate functions and their derivatives, and a coupled joint
//! that reduces to a revolute one giving the same dynamics, through the general path and the
//! revolute path the kinematics takes for it.

mod common;

use common::{random_configuration, rel_err, Rng};
use nalgebra::{DMatrix, Vector3};
use osc::core::spatial::{Inertia, Matrix3, Se3};
use osc::core::{
    compute_all_terms, get_frame_bias_acceleration, get_frame_jacobian, CoordinateFunction, CoupledJoint, CubicSpline,
    Data, JointKind, Model, ModelBuilder, ReferenceFrame, SplineEnds, TransformAxis,
};

fn check_derivatives(name: &str, f: &CoordinateFunction, xs: &[f64]) {
    let h = 1e-6;
    for &x in xs {
        let (v, vp, vm) = (f.eval(x), f.eval(x + h), f.eval(x - h));
        let d1 = (vp.f - vm.f) / (2.0 * h);
        let d2 = (vp.df - vm.df) / (2.0 * h);
        assert!((v.df - d1).abs() < 1e-7 * (1.0 + d1.abs()), "{name} at {x}: f' {} vs FD {d1}", v.df);
        assert!((v.ddf - d2).abs() < 1e-6 * (1.0 + d2.abs()), "{name} at {x}: f'' {} vs FD {d2}", v.ddf);
    }
}

#[test]
fn function_derivatives_match_finite_differences() {
    let x = [-1.0, -0.2, 0.0, 0.37, 1.1, 1.9];
    let y = [0.3, -0.1, 0.05, 0.2, 0.1, -0.4];
    let interior: Vec<f64> = (0..40).map(|k| -0.97 + 0.0713 * k as f64).filter(|v| !x.contains(v)).collect();
    for ends in [SplineEnds::Fmm, SplineEnds::Natural] {
        let s = CoordinateFunction::Spline(CubicSpline::new(&x, &y, ends).unwrap());
        check_derivatives(&format!("{ends:?} spline"), &s, &interior);
        // The spline interpolates its knots.
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.eval(*xi).f - yi).abs() < 1e-14, "{ends:?} spline misses knot {xi}");
        }
        let m = CoordinateFunction::Multiplier { scale: -2.5, inner: Box::new(s) };
        check_derivatives("multiplier", &m, &interior);
    }
    let p = CoordinateFunction::Polynomial(vec![0.5, -1.0, 2.0, 3.0]); // 0.5x³ − x² + 2x + 3
    check_derivatives("polynomial", &p, &interior);
    let v = p.eval(2.0);
    assert_eq!((v.f, v.df, v.ddf), (4.0 - 4.0 + 4.0 + 3.0, 6.0 - 4.0 + 2.0, 6.0 - 2.0));
    let l = CoordinateFunction::Linear { slope: 2.0, intercept: -1.0 };
    assert_eq!(l.eval(3.0).f, 5.0);
}

#[test]
fn fmm_spline_reproduces_a_cubic_and_natural_ends_have_zero_curvature() {
    // FMM's end conditions match the third derivative of the end cubics, so a cubic is exact.
    let x: Vec<f64> = vec![-1.0, -0.4, 0.1, 0.5, 1.2, 2.0];
    let cubic = |t: f64| 0.3 * t * t * t - 0.5 * t * t + t - 2.0;
    let y: Vec<f64> = x.iter().map(|&t| cubic(t)).collect();
    let s = CubicSpline::new(&x, &y, SplineEnds::Fmm).unwrap();
    for k in 0..50 {
        let t = -1.0 + 3.0 * k as f64 / 49.0;
        assert!((s.eval(t).f - cubic(t)).abs() < 1e-12, "FMM spline not exact on a cubic at {t}");
    }
    let n = CubicSpline::new(&x, &y, SplineEnds::Natural).unwrap();
    assert!(n.eval(-1.0 + 1e-12).ddf.abs() < 1e-9 && n.eval(2.0 - 1e-12).ddf.abs() < 1e-9);
    // Outside the knots: the end tangent line.
    let v = s.eval(3.0);
    let end = s.eval(2.0);
    assert!((v.f - (end.f + end.df)).abs() < 1e-12 && v.ddf == 0.0);
}

#[test]
fn bad_functions_and_coupled_joints_are_refused() {
    assert!(CubicSpline::new(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0], SplineEnds::Fmm).is_err());
    assert!(CubicSpline::new(&[0.0], &[0.0], SplineEnds::Natural).is_err());
    assert!(CubicSpline::new(&[0.0, f64::NAN], &[0.0, 1.0], SplineEnds::Natural).is_err());
    let zero = || [TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y()), TransformAxis::zero(Vector3::z())];
    // A coordinate that drives nothing.
    let e = CoupledJoint::new("j", vec!["c".into()], zero(), zero(), Se3::identity()).unwrap_err();
    assert!(e.to_string().contains("'c' drives no axis"), "{e}");
    // An axis naming a coordinate the joint does not have.
    let mut r = zero();
    r[0] = TransformAxis::identity(Vector3::z(), 3);
    let e = CoupledJoint::new("j", vec!["c".into()], r, zero(), Se3::identity()).unwrap_err();
    assert!(e.to_string().contains("coordinate 3"), "{e}");
}

fn leg(kind: JointKind) -> Model {
    let mut b = ModelBuilder::new("leg");
    let inertia = Inertia::from_com(4.0, Vector3::new(0.02, -0.2, 0.01), Matrix3::from_diagonal(&Vector3::new(0.05, 0.01, 0.04)));
    let base = b.add_joint(ModelBuilder::WORLD, "root", JointKind::FreeFlyer, Se3::identity(), inertia).unwrap();
    let placement = Se3::from_xyz_rpy([0.1, -0.1, 0.05], [0.2, -0.1, 0.3]);
    let shank = b.add_joint(base, "knee", kind, placement, inertia).unwrap();
    b.add_frame("tip", shank, Se3::from_xyz_rpy([0.0, -0.4, 0.02], [0.0, 0.0, 0.0])).unwrap();
    b.build().unwrap()
}

/// A one-coordinate joint about `axis` (the second rotation slot), with the angle given by `f`.
fn one_rotation(axis: Vector3<f64>, f: CoordinateFunction, child_offset: Se3) -> CoupledJoint {
    let rotation = TransformAxis { axis, coordinate: Some(0), function: f };
    CoupledJoint::new(
        "knee",
        vec!["knee".into()],
        [TransformAxis::zero(Vector3::x()), rotation, TransformAxis::zero(Vector3::y())],
        [TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y()), TransformAxis::zero(Vector3::z())],
        child_offset,
    )
    .unwrap()
}

/// A coupled joint with one linear rotation has a revolute joint's dynamics to rounding; the
/// kinematics' shortcut for `1·q + 0` (OpenSim's ankle, subtalar and MTP joints) gives the
/// general path's numbers to the bit (the general path forced by writing the function as
/// `1 · (1·q + 0)`, which the shortcut does not recognise).
#[test]
fn coupled_joint_with_one_linear_rotation_equals_a_revolute_joint() {
    let axis = Vector3::new(0.2, -0.3, 0.9).normalize();
    let identity = CoordinateFunction::Linear { slope: 1.0, intercept: 0.0 };
    let revolute = leg(JointKind::Revolute { axis });
    let fast = one_rotation(axis, identity.clone(), Se3::identity());
    let general = one_rotation(axis, CoordinateFunction::Multiplier { scale: 1.0, inner: Box::new(identity) }, Se3::identity());
    assert_eq!(fast.as_revolute(), Some(axis));
    assert_eq!(general.as_revolute(), None);
    let models = [revolute, leg(JointKind::Coupled(Box::new(fast))), leg(JointKind::Coupled(Box::new(general)))];
    assert_eq!(models[1].dof_names()[6], "knee");
    let mut data: Vec<Data> = models.iter().map(Data::new).collect();
    let tip = models[0].frame_id("tip").unwrap();
    let mut rng = Rng::new(9);
    for _ in 0..5 {
        let q = random_configuration(&models[0], &mut rng);
        let v = rng.vec(7, -1.0, 1.0);
        let mut terms = Vec::new();
        for (m, d) in models.iter().zip(data.iter_mut()) {
            compute_all_terms(m, d, &q, &v).unwrap();
            let mut j = DMatrix::zeros(6, 7);
            get_frame_jacobian(m, d, tip, ReferenceFrame::LocalWorldAligned, &mut j).unwrap();
            let b = get_frame_bias_acceleration(m, d, tip, ReferenceFrame::LocalWorldAligned).unwrap();
            terms.push([d.mass_matrix.as_slice().to_vec(), d.nle.as_slice().to_vec(), j.as_slice().to_vec(), b.to_vector().as_slice().to_vec()]);
        }
        for (k, what) in ["mass matrix", "nonlinear effects", "tip Jacobian", "tip J̇v"].iter().enumerate() {
            let general = rel_err(&terms[2][k], &terms[0][k]);
            assert!(general < 1e-13, "{what}: general path against the revolute joint {general:e}");
            assert_eq!(terms[1][k], terms[2][k], "{what}: the shortcut against the general path");
        }
    }
}

/// The revolute path is taken only where the joint is exactly a revolute one.
#[test]
fn only_exact_revolute_coupled_joints_take_the_revolute_path() {
    let axis = Vector3::new(0.0, 0.0, 1.0);
    let identity = CoordinateFunction::Linear { slope: 1.0, intercept: 0.0 };
    assert_eq!(one_rotation(axis, identity.clone(), Se3::identity()).as_revolute(), Some(axis));
    for (what, f, offset) in [
        ("slope 2", CoordinateFunction::Linear { slope: 2.0, intercept: 0.0 }, Se3::identity()),
        ("intercept 0.1", CoordinateFunction::Linear { slope: 1.0, intercept: 0.1 }, Se3::identity()),
        ("a child offset", identity.clone(), Se3::from_xyz_rpy([0.0, 0.01, 0.0], [0.0, 0.0, 0.0])),
    ] {
        assert_eq!(one_rotation(axis, f, offset).as_revolute(), None, "{what}");
    }
    let translated = CoupledJoint::new(
        "knee",
        vec!["knee".into()],
        [TransformAxis::identity(axis, 0), TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y())],
        [
            TransformAxis { axis: Vector3::x(), coordinate: Some(0), function: CoordinateFunction::Linear { slope: 0.01, intercept: 0.0 } },
            TransformAxis::zero(Vector3::y()),
            TransformAxis::zero(Vector3::z()),
        ],
        Se3::identity(),
    )
    .unwrap();
    assert_eq!(translated.as_revolute(), None, "a translation driven by the coordinate");
    let two = CoupledJoint::new(
        "hip",
        vec!["flexion".into(), "adduction".into()],
        [TransformAxis::identity(axis, 0), TransformAxis::identity(Vector3::x(), 1), TransformAxis::zero(Vector3::y())],
        [TransformAxis::zero(Vector3::x()), TransformAxis::zero(Vector3::y()), TransformAxis::zero(Vector3::z())],
        Se3::identity(),
    )
    .unwrap();
    assert_eq!(two.as_revolute(), None, "two coordinates");
}
