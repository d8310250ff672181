//! Profile generators: BANG-zero-BANG, analytic optimum, and the optimal spline at 16, 32 and 64
//! knots, on one axis (eq. 8) and on the six-axis Puma 560 with gravity; and the sampling of a
//! cycle's velocities and torques behind `GET /v1/sessions/{id}/profiles`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use cycletune::model::{
    AxisModel, IndependentAxes, JointLimits, LinearPath, ReducedPath, SerialArm, ThermalModel,
    puma560, puma560_thermal,
};
use cycletune::profile::{
    BangZeroBangLimits, SplineSettings, analytic_optimum, bang_zero_bang, optimal_spline,
};
use cycletune::session::{DEFAULT_TRACE_SAMPLES, Engine, SessionSpec, trace_motions};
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

fn six_axes() -> (Arm, ThermalModel, Vec<JointLimits>) {
    let arm = puma560();
    let limits = arm.limits().to_vec();
    let start = DVector::from_vec(vec![-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]);
    let end = DVector::from_vec(vec![1.2, 0.3, -0.5, 0.9, -0.4, 1.0]);
    let robot = ReducedPath::new(arm, LinearPath::new(start, end).unwrap()).unwrap();
    (robot, puma560_thermal(), limits)
}

fn benches(c: &mut Criterion) {
    let (axis, axis_thermal, axis_limits) = one_axis();
    let (arm, arm_thermal, arm_limits) = six_axes();
    let percent = BangZeroBangLimits::Percent {
        acceleration_pct: 80.0,
        velocity_pct: 90.0,
        deceleration_pct: 70.0,
    };
    let mut group = c.benchmark_group("bang_zero_bang");
    group.bench_function("1 axis", |b| {
        b.iter(|| bang_zero_bang(black_box(&axis), &axis_limits, &percent).unwrap())
    });
    group.bench_function("6 axes", |b| {
        b.iter(|| bang_zero_bang(black_box(&arm), &arm_limits, &percent).unwrap())
    });
    group.finish();

    let mut group = c.benchmark_group("analytic");
    group.bench_function("1 axis", |b| {
        b.iter(|| analytic_optimum(black_box(&axis), &axis_thermal, 0.0, &[]).unwrap())
    });
    group.finish();

    let mut group = c.benchmark_group("spline");
    group.sample_size(10);
    for knots in [16, 32, 64] {
        let settings = SplineSettings {
            knots,
            ..SplineSettings::default()
        };
        group.bench_with_input(BenchmarkId::new("1 axis", knots), &settings, |b, s| {
            b.iter(|| optimal_spline(black_box(&axis), &axis_thermal, 0.0, &[], s).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("6 axes", knots), &settings, |b, s| {
            b.iter(|| optimal_spline(black_box(&arm), &arm_thermal, 0.0, &[], s).unwrap())
        });
    }
    group.finish();
}

/// The nominal pick-and-place cycle of the Puma 560 (4 motions), sampled for the dashboard.
fn traces(c: &mut Criterion) {
    let cell = cycletune::demo::puma560_cell();
    let engine = Engine::new(
        cell.clone(),
        &cycletune::demo::pick_and_place(),
        SessionSpec::bang_zero_bang(),
    )
    .unwrap();
    let motions = engine.pending().unwrap().motions.clone();
    let mut group = c.benchmark_group("trace");
    for samples in [DEFAULT_TRACE_SAMPLES, 501] {
        group.bench_with_input(
            BenchmarkId::new("Puma 560, 4 motions", samples),
            &samples,
            |b, &n| b.iter(|| trace_motions(black_box(&cell), &motions, n).unwrap()),
        );
    }
    group.finish();
}

criterion_group!(profiles, benches, traces);
criterion_main!(profiles);
