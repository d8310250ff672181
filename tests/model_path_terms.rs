//! The path terms of eq. (37) from one shared forward kinematics are those of three separate
//! inverse-dynamics calls, to the bit: `ReducedPath::terms` relies on it, and every generator's
//! verification calls it thousands of times per profile.

use cycletune::model::{
    AxisModel, Friction, IndependentAxes, JointLimits, KnotSpacing, LinearPath, PathDynamics,
    ReducedPath, RobotDynamics, SerialArm, SplineEnds, SplinePath, puma560,
};
use nalgebra::DVector;

/// A robot that only knows its inverse dynamics: `path_torques` is the trait's default, three
/// `rigid_torque` calls.
struct ThreeCalls<R>(R);

impl<R: RobotDynamics> RobotDynamics for ThreeCalls<R> {
    fn axes(&self) -> usize {
        self.0.axes()
    }
    fn rigid_torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        with_gravity: bool,
    ) -> DVector<f64> {
        self.0.rigid_torque(q, qd, qdd, with_gravity)
    }
    fn friction(&self) -> &Friction {
        self.0.friction()
    }
}

fn bits(v: &DVector<f64>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_same_terms(fused: &dyn PathDynamics, reference: &dyn PathDynamics) {
    for i in 0..=40 {
        let s = i as f64 / 40.0 + if i % 3 == 1 { 1e-3 / 7.0 } else { 0.0 };
        let s = s.min(1.0);
        let (a, b) = (fused.terms(s), reference.terms(s));
        for (name, x, y) in [
            ("tangent", &a.tangent, &b.tangent),
            ("inertia", &a.inertia, &b.inertia),
            ("quadratic", &a.quadratic, &b.quadratic),
            ("viscous", &a.viscous, &b.viscous),
            ("coulomb", &a.coulomb, &b.coulomb),
            ("gravity", &a.gravity, &b.gravity),
        ] {
            assert_eq!(bits(x), bits(y), "{name} at s = {s}");
        }
    }
}

fn puma_path() -> (DVector<f64>, DVector<f64>) {
    (
        DVector::from_vec(vec![-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]),
        DVector::from_vec(vec![1.2, 0.3, -0.5, 0.9, -0.4, 1.0]),
    )
}

#[test]
fn a_serial_arm_shares_its_kinematics_without_changing_a_bit() {
    let (start, end) = puma_path();
    let line = LinearPath::new(start.clone(), end.clone()).unwrap();
    let fused: ReducedPath<SerialArm, LinearPath> =
        ReducedPath::new(puma560(), line.clone()).unwrap();
    let reference = ReducedPath::new(ThreeCalls(puma560()), line).unwrap();
    assert_same_terms(&fused, &reference);
    // A curved path: Q'' ≠ 0, so the quadratic term has both of its parts.
    let middle: Vec<f64> = (0..6).map(|k| 0.5 * (start[k] + end[k]) + 0.3).collect();
    let waypoints = vec![
        start.iter().copied().collect::<Vec<f64>>(),
        middle,
        end.iter().copied().collect(),
    ];
    let curve =
        SplinePath::new(&waypoints, KnotSpacing::default(), &SplineEnds::default()).unwrap();
    let fused = ReducedPath::new(puma560(), curve.clone()).unwrap();
    let reference = ReducedPath::new(ThreeCalls(puma560()), curve).unwrap();
    assert_same_terms(&fused, &reference);
}

#[test]
fn independent_axes_give_the_three_calls_values() {
    let limits = JointLimits {
        position_min: -3.0,
        position_max: 3.0,
        velocity: 6.0,
        acceleration: 30.0,
        deceleration: None,
        torque: 300.0,
    };
    let axes = || {
        IndependentAxes::new(vec![
            AxisModel {
                inertia: 1.3,
                viscous: 0.5,
                coulomb: 2.0,
                limits: limits.clone(),
            },
            AxisModel {
                inertia: 0.7,
                viscous: 0.0,
                coulomb: 0.4,
                limits: limits.clone(),
            },
        ])
        .unwrap()
    };
    let line = LinearPath::new(
        DVector::from_vec(vec![-2.26, 1.0]),
        DVector::from_vec(vec![2.26, 0.5]),
    )
    .unwrap();
    let fused = ReducedPath::new(axes(), line.clone()).unwrap();
    let reference = ReducedPath::new(ThreeCalls(axes()), line).unwrap();
    assert_same_terms(&fused, &reference);
}
