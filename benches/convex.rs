//! The convex time-optimal generator by size (grid points 50/100/200), on one axis (eq. 8) and
//! on the six-axis Puma 560 with gravity: thermal budget alone, budget plus velocity,
//! acceleration and torque limits, and velocity and acceleration limits alone (the case
//! `benches/toppra_compare.py` runs TOPP-RA on); the §4.2 spline on the same problems beside it.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cycletune::model::{
    AxisModel, IndependentAxes, JointLimits, LinearPath, ReducedPath, SerialArm, ThermalModel,
    puma560, puma560_thermal,
};
use cycletune::profile::{ConvexSettings, SplineSettings, convex_optimum, optimal_spline};
use nalgebra::{DMatrix, DVector};

type Axis = ReducedPath<IndependentAxes, LinearPath>;
type Arm = ReducedPath<SerialArm, LinearPath>;

fn one_axis() -> (Axis, ThermalModel, Vec<JointLimits>) {
    let limits = JointLimits {
        position_min: -3.0,
        position_max: 3.0,
        velocity: 6.0,
        acceleration: 30.0,
        deceleration: None,
        torque: 300.0,
    };
    let robot = IndependentAxes::new(vec![AxisModel {
        inertia: 1.0,
        viscous: 0.5,
        coulomb: 2.0,
        limits: limits.clone(),
    }])
    .unwrap();
    let path = LinearPath::new(
        DVector::from_element(1, -2.26),
        DVector::from_element(1, 2.26),
    )
    .unwrap();
    let thermal = ThermalModel::new(
        DMatrix::from_element(1, 1, 1e-3),
        DMatrix::from_element(1, 1, 0.1),
        DVector::from_element(1, 2.0),
        25.0,
        DVector::from_element(1, 57.0),
        1,
    )
    .unwrap();
    (
        ReducedPath::new(robot, path).unwrap(),
        thermal,
        vec![limits],
    )
}

/// The path of `benches/profiles.rs` and of `benches/toppra_compare.py`.
fn six_axes() -> (Arm, ThermalModel, Vec<JointLimits>) {
    let arm = puma560();
    let limits = arm.limits().to_vec();
    let start = DVector::from_vec(vec![-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]);
    let end = DVector::from_vec(vec![1.2, 0.3, -0.5, 0.9, -0.4, 1.0]);
    let robot = ReducedPath::new(arm, LinearPath::new(start, end).unwrap()).unwrap();
    (robot, puma560_thermal(), limits)
}

fn settings(grid_points: usize, torque: bool) -> ConvexSettings {
    ConvexSettings {
        grid_points,
        enforce_torque: torque,
        ..ConvexSettings::default()
    }
}

fn benches(c: &mut Criterion) {
    let (axis, axis_thermal, axis_limits) = one_axis();
    let (arm, arm_thermal, arm_limits) = six_axes();

    let mut group = c.benchmark_group("convex puma 560 budget + all limits");
    for points in [50, 100, 200] {
        group.bench_with_input(BenchmarkId::from_parameter(points), &points, |b, &n| {
            b.iter(|| {
                convex_optimum(
                    black_box(&arm),
                    &arm_thermal,
                    0.0,
                    &arm_limits,
                    &settings(n, true),
                )
                .unwrap()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("convex puma 560 thermal only");
    group.bench_function("100", |b| {
        b.iter(|| {
            convex_optimum(
                black_box(&arm),
                &arm_thermal,
                0.0,
                &[],
                &settings(100, true),
            )
            .unwrap()
        })
    });
    group.finish();

    // TOPP-RA's problem: velocity and acceleration limits, no torque limit, no binding budget.
    let mut group = c.benchmark_group("convex puma 560 velocity + acceleration limits");
    group.bench_function("100", |b| {
        b.iter(|| {
            convex_optimum(
                black_box(&arm),
                &arm_thermal,
                1e9,
                &arm_limits,
                &settings(100, false),
            )
            .unwrap()
        })
    });
    group.finish();

    let mut group = c.benchmark_group("convex 1 axis");
    group.bench_function("thermal 100", |b| {
        b.iter(|| {
            convex_optimum(
                black_box(&axis),
                &axis_thermal,
                0.0,
                &[],
                &settings(100, true),
            )
            .unwrap()
        })
    });
    group.bench_function("thermal + torque limit 100", |b| {
        b.iter(|| {
            convex_optimum(
                black_box(&axis),
                &axis_thermal,
                0.0,
                &axis_limits,
                &settings(100, true),
            )
            .unwrap()
        })
    });
    group.finish();

    // The §4.2 spline on the same Puma problem, for the ratio.
    let mut group = c.benchmark_group("spline puma 560 budget + all limits");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.bench_function("32 knots", |b| {
        b.iter(|| {
            optimal_spline(
                black_box(&arm),
                &arm_thermal,
                0.0,
                &arm_limits,
                &SplineSettings {
                    knots: 32,
                    ..SplineSettings::default()
                },
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(convex, benches);
criterion_main!(convex);
