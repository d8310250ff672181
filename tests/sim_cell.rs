//! The simulated cell: with no perturbation its measurement is the model's prediction, computed
//! by the service's profile code and here independently in closed form; closed forms of single
//! axes (BANG-zero-BANG, a cubic spline law, a long analytic move); perturbations act as
//! documented, the truth is free of measurement error; everything is seeded.

mod session_support;

use std::sync::Arc;

use cycletune::model::{
    AxisModel, IndependentAxes, JointLimits, LinearPath, ReducedPath, RobotDynamics, ThermalModel,
};
use cycletune::profile::{AnalyticLaw, BangZeroBang, CubicSplineLaw, TimeLaw};
use cycletune::session::{
    CellModel, CyclePurpose, CycleRequest, Engine, MeasuredDuty, Measurement, MotionRequest,
    MotionSamples, MotionSettings,
};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell, SplitMix64};
use nalgebra::{DMatrix, DVector};
use session_support::*;

fn nominal_request() -> CycleRequest {
    let engine = Engine::new(cell(), &pick_and_place(), spec(false)).unwrap();
    engine.pending().unwrap().clone()
}

/// λ̇ and λ̈ of a BANG-zero-BANG law at t, from its phase data (§4.1, Fig. 4).
fn path_speed_accel(law: &cycletune::profile::BangZeroBang, t: f64) -> (f64, f64) {
    let t1 = law.accel_time;
    let t2 = t1 + law.cruise_time;
    if t < t1 {
        (law.acceleration * t, law.acceleration)
    } else if t < t2 {
        (law.peak_speed, 0.0)
    } else {
        (
            law.deceleration * (t1 + law.cruise_time + law.decel_time - t),
            -law.deceleration,
        )
    }
}

/// ∫Γ_k² dt and ∫q̇_k² dt of one motion of independent axes (eq. 8) along a straight line,
/// Γ = J Δq λ̈ + F_v Δq λ̇ + F_s sign(Δq), by composite Simpson per phase (exact: Γ is affine
/// in t on each phase).
fn closed_form_integrals(request: &cycletune::session::MotionRequest) -> (Vec<f64>, Vec<f64>) {
    let TimeLaw::BangZeroBang(law) = &request.law else {
        panic!("nominal motions are BANG-zero-BANG")
    };
    let axes = axes();
    let mut torque = vec![0.0; axes.len()];
    let mut velocity = vec![0.0; axes.len()];
    let phases = [
        (0.0, law.accel_time),
        (law.accel_time, law.accel_time + law.cruise_time),
        (
            law.accel_time + law.cruise_time,
            law.accel_time + law.cruise_time + law.decel_time,
        ),
    ];
    for (a, b) in phases {
        if b <= a {
            continue;
        }
        let steps = 200;
        let h = (b - a) / steps as f64;
        for i in 0..=steps {
            let w = if i == 0 || i == steps {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            // Nodes strictly inside the phase, so the phase's own formula applies at its ends.
            let t = (a + i as f64 * h).clamp(a + 1e-12 * (b - a), b - 1e-12 * (b - a));
            let (speed, accel) = path_speed_accel(law, t);
            for (k, axis) in axes.iter().enumerate() {
                let dq = request.end[k] - request.start[k];
                let gamma = axis.inertia * dq * accel
                    + axis.viscous * dq * speed
                    + axis.coulomb * dq.signum() * if dq != 0.0 { 1.0 } else { 0.0 };
                torque[k] += w * h / 3.0 * gamma * gamma;
                velocity[k] += w * h / 3.0 * (dq * speed).powi(2);
            }
        }
    }
    (torque, velocity)
}

fn mean_squares(m: &Measurement) -> (f64, Vec<f64>, Vec<f64>) {
    match m {
        Measurement::Completed {
            cycle_time_s,
            duty:
                MeasuredDuty::MeanSquares {
                    mean_sq_torque,
                    mean_sq_velocity,
                },
            ..
        } => (
            *cycle_time_s,
            mean_sq_torque.clone(),
            mean_sq_velocity.clone(),
        ),
        other => panic!("expected mean squares: {other:?}"),
    }
}

#[test]
fn unperturbed_measurement_equals_the_model_prediction() {
    let request = nominal_request();
    let cell = cell();
    let m = exact_sim(&cell).run(&request).unwrap();
    let (time, torque, velocity) = mean_squares(&m);
    let mut expected_time = 0.0;
    let mut expected_t = [0.0; 3];
    let mut expected_v = [0.0; 3];
    for motion in &request.motions {
        let TimeLaw::BangZeroBang(law) = &motion.law else {
            panic!()
        };
        expected_time += law.accel_time + law.cruise_time + law.decel_time + motion.dwell_s;
        let (t, v) = closed_form_integrals(motion);
        for k in 0..3 {
            expected_t[k] += t[k];
            expected_v[k] += v[k];
        }
    }
    assert!((time - expected_time).abs() < 1e-12 * expected_time);
    for k in 0..3 {
        let (t, v) = (expected_t[k] / expected_time, expected_v[k] / expected_time);
        assert!(
            (torque[k] - t).abs() < 1e-9 * t,
            "axis {k}: {} vs {t}",
            torque[k]
        );
        assert!(
            (velocity[k] - v).abs() < 1e-9 * v,
            "axis {k}: {} vs {v}",
            velocity[k]
        );
    }
}

#[test]
fn nominal_durations_follow_the_most_limiting_joint() {
    // Trapezoid along λ with v = min_k pct·v_k/|Δq_k| (same for a, d); t = 1/v + v/(2a) + v/(2d)
    // when it cruises (§4.1), √(2/a) + √(2/d)·… otherwise. The braking phase takes the joints'
    // deceleration limits: the acceleration limits, or 60 % of them on a cell that gives its own.
    let task = pick_and_place();
    let braking_at_60 = || {
        let axes: Vec<_> = axes()
            .into_iter()
            .map(|mut a| {
                a.limits.deceleration = Some(0.6 * a.limits.acceleration);
                a
            })
            .collect();
        let limits = axes.iter().map(|a| a.limits.clone()).collect();
        let robot = cycletune::model::IndependentAxes::new(axes.clone()).unwrap();
        let cell = CellModel::new(Arc::new(robot), limits, cell().thermal().clone()).unwrap();
        (axes, cell)
    };
    for (axes, cell) in [(axes(), cell()), braking_at_60()] {
        let engine = Engine::new(cell, &task, spec(false)).unwrap();
        let request = engine.pending().unwrap().clone();
        for (motion, spec) in request.motions.iter().zip(&task.motions) {
            let limit = |pct: f64, cap: &dyn Fn(&cycletune::model::AxisModel) -> f64| {
                axes.iter()
                    .enumerate()
                    .map(|(k, a)| pct / 100.0 * cap(a) / (spec.end[k] - spec.start[k]).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            let v = limit(spec.nominal.velocity_pct, &|a| a.limits.velocity);
            let acc = limit(spec.nominal.acceleration_pct, &|a| a.limits.acceleration);
            let dec = limit(spec.nominal.deceleration_pct, &|a| {
                a.limits.deceleration.unwrap_or(a.limits.acceleration)
            });
            let expected = if v * v * (0.5 / acc + 0.5 / dec) <= 1.0 {
                1.0 / v + v / (2.0 * acc) + v / (2.0 * dec)
            } else {
                let peak = (2.0 * acc * dec / (acc + dec)).sqrt();
                peak / acc + peak / dec
            };
            assert!(
                (motion.duration_s - expected).abs() < 1e-12 * expected,
                "{} vs {expected}",
                motion.duration_s
            );
        }
    }
}

#[test]
fn traces_converge_to_the_exact_mean_squares_as_the_period_shrinks() {
    let request = nominal_request();
    let cell = cell();
    let (_, exact, _) = mean_squares(&exact_sim(&cell).run(&request).unwrap());
    let mut errors = Vec::new();
    for period in [0.008, 0.004, 0.002, 0.001] {
        let mut sim = SimulatedCell::new(
            &cell,
            Perturbation::default(),
            SimOutput::Traces {
                sample_period_s: period,
            },
            1,
        )
        .unwrap();
        let m = sim.run(&request).unwrap();
        let Measurement::Completed {
            duty: MeasuredDuty::Traces(trace),
            cycle_time_s,
            ..
        } = &m
        else {
            panic!()
        };
        assert_eq!(*trace.timestamps.last().unwrap(), *cycle_time_s);
        let integrals = trace
            .integrals(cycletune::model::Quadrature::default())
            .unwrap();
        let got = integrals.mean_sq_torque();
        let error = (0..3)
            .map(|k| ((got[k] - exact[k]) / exact[k]).abs())
            .fold(0.0, f64::max);
        errors.push(error);
    }
    // Torque jumps at the phase boundaries limit the quadrature to first order in the period.
    assert!(errors[3] < 5e-3, "{errors:?}");
    assert!(errors[0] > 1.5 * errors[3], "{errors:?}");
}

#[test]
fn waits_lengthen_the_cycle_and_dilute_the_heating() {
    let request = nominal_request();
    let cell = cell();
    let (t0, i0, v0) = mean_squares(&exact_sim(&cell).run(&request).unwrap());
    let perturbation = Perturbation {
        extra_dwell_s: vec![0.1, 0.2, 0.0, 0.3],
        plc_wait_s: 0.4,
        ..Perturbation::default()
    };
    let mut sim = SimulatedCell::new(
        &cell,
        perturbation,
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        1,
    )
    .unwrap();
    let (t1, i1, v1) = mean_squares(&sim.run(&request).unwrap());
    assert!((t1 - t0 - 1.0).abs() < 1e-12);
    // Independent axes hold no torque at rest: the integrals are unchanged.
    for k in 0..3 {
        assert!((i1[k] * t1 - i0[k] * t0).abs() < 1e-9 * i0[k] * t0);
        assert!((v1[k] * t1 - v0[k] * t0).abs() < 1e-9 * v0[k] * t0);
    }
}

#[test]
fn a_payload_scales_the_inertial_torque() {
    // Without friction Γ = κ J Δq λ̈, so ∫Γ² scales by κ².
    let request = nominal_request();
    let cell = cell();
    let no_friction = |load: f64| Perturbation {
        load_factor: load,
        friction_factor: 0.0,
        ..Perturbation::default()
    };
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let (_, base, _) = mean_squares(
        &SimulatedCell::new(&cell, no_friction(1.0), output, 1)
            .unwrap()
            .run(&request)
            .unwrap(),
    );
    let (_, loaded, _) = mean_squares(
        &SimulatedCell::new(&cell, no_friction(1.6), output, 1)
            .unwrap()
            .run(&request)
            .unwrap(),
    );
    for k in 0..3 {
        assert!((loaded[k] - 2.56 * base[k]).abs() < 1e-9 * loaded[k]);
    }
}

#[test]
fn randomness_is_seeded() {
    let request = nominal_request();
    let cell = cell();
    let perturbation = Perturbation {
        cycle_time_jitter_s: 0.01,
        plc_wait_s: 0.1,
        torque_noise_std: 1.0,
        velocity_noise_std: 0.02,
        ..Perturbation::default()
    };
    let output = SimOutput::Traces {
        sample_period_s: 0.01,
    };
    let run = |seed| {
        let mut sim = SimulatedCell::new(&cell, perturbation.clone(), output, seed).unwrap();
        (sim.run(&request).unwrap(), sim.run(&request).unwrap())
    };
    assert_eq!(run(42), run(42));
    assert_ne!(run(42), run(43));
    let (first, second) = run(42);
    assert_ne!(first, second, "successive cycles draw new noise");
}

#[test]
fn sensor_noise_biases_mean_squares_by_its_variance() {
    // E[(x + e)²] = x² + σ²: averaged over many cycles the noisy mean squares exceed the exact
    // ones by σ², within a few standard errors.
    let request = nominal_request();
    let cell = cell();
    let (_, exact, _) = mean_squares(&exact_sim(&cell).run(&request).unwrap());
    let sigma = 2.0;
    let mut sim = SimulatedCell::new(
        &cell,
        Perturbation {
            torque_noise_std: sigma,
            ..Perturbation::default()
        },
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        9,
    )
    .unwrap();
    let cycles = 200;
    let mut mean = [0.0; 3];
    for _ in 0..cycles {
        let (_, i, _) = mean_squares(&sim.run(&request).unwrap());
        for k in 0..3 {
            mean[k] += i[k] / cycles as f64;
        }
    }
    for k in 0..3 {
        let bias = mean[k] - exact[k];
        // Standard error of the mean of (2/N)Σx e over 200 cycles of N ≈ 1400 samples.
        let n = 1400.0;
        let stderr = 2.0 * sigma * exact[k].sqrt() / (n * cycles as f64).sqrt();
        assert!(
            (bias - sigma * sigma).abs() < 5.0 * stderr + 0.05 * sigma * sigma,
            "axis {k}: bias {bias}"
        );
    }
}

#[test]
fn splitmix64_matches_its_reference_output() {
    // First outputs for seed 1234567 of the reference implementation (Vigna, splitmix64.c).
    let mut rng = SplitMix64::new(1234567);
    assert_eq!(rng.next_u64(), 6457827717110365317);
    assert_eq!(rng.next_u64(), 3203168211198807973);
    let u = rng.uniform();
    assert!((0.0..1.0).contains(&u));
}

#[test]
fn invalid_perturbations_name_the_field() {
    let cell = cell();
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let bad = Perturbation {
        extra_dwell_s: vec![0.0, -1.0],
        ..Perturbation::default()
    };
    let err = SimulatedCell::new(&cell, bad, output, 1).err().unwrap();
    assert!(err.to_string().starts_with("extra_dwell_s[1]"), "{err}");
    let bad = Perturbation {
        abort_probability: 1.0,
        ..Perturbation::default()
    };
    let err = SimulatedCell::new(&cell, bad, output, 1).err().unwrap();
    assert!(err.to_string().starts_with("abort_probability"), "{err}");
}

const MEAN_SQUARES: SimOutput = SimOutput::MeanSquares {
    sample_period_s: 0.004,
};

/// The first request of a spline session whose motions follow spline laws.
fn spline_request() -> CycleRequest {
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(true)).unwrap();
    let mut sim = exact_sim(&cell);
    for _ in 0..10 {
        let request = engine.pending().unwrap().clone();
        if request
            .motions
            .iter()
            .all(|m| matches!(m.law, TimeLaw::Spline(_)))
        {
            return request;
        }
        engine.record(&sim.run(&request).unwrap()).unwrap();
    }
    panic!("no spline request in the first cycles of a spline session");
}

/// Σ over motions of the model's `Profile::thermal_integrals` along each straight path, plus
/// the torque held during the rests, divided by the cycle time: the service's prediction.
fn model_mean_squares(
    cell: &CellModel,
    request: &CycleRequest,
    wait: f64,
) -> (f64, Vec<f64>, Vec<f64>) {
    let axes = cell.axes();
    let mut time = wait;
    let mut torque = DVector::zeros(axes);
    let mut velocity = DVector::zeros(axes);
    let robot = cell.robot();
    let hold = |q: &[f64]| {
        let zero = DVector::zeros(axes);
        robot.rigid_torque(&DVector::from_column_slice(q), &zero, &zero, true)
    };
    for motion in &request.motions {
        let path = ReducedPath::new(
            robot.clone(),
            LinearPath::new(
                DVector::from_column_slice(&motion.start),
                DVector::from_column_slice(&motion.end),
            )
            .unwrap(),
        )
        .unwrap();
        let profile = motion.profile();
        let (t, v) = profile.thermal_integrals(&path);
        torque += t;
        velocity += v;
        torque += hold(&motion.end).map(|x| x * x) * motion.dwell_s;
        time += profile.duration() + motion.dwell_s;
    }
    if let Some(last) = request.motions.last() {
        torque += hold(&last.end).map(|x| x * x) * wait;
    }
    (
        time,
        (torque / time).iter().copied().collect(),
        (velocity / time).iter().copied().collect(),
    )
}

fn largest_relative_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            if x == y {
                0.0
            } else {
                (x - y).abs() / x.abs().max(y.abs())
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn unperturbed_sim_agrees_with_the_profile_code_on_bang_zero_bang_and_spline_motions() {
    // Two independent computations: the service's Gauss rule through its path reduction, and
    // the sim's own law evaluation, inverse dynamics and adaptive quadrature.
    let cell = cell();
    for (kind, request) in [
        ("bang-zero-bang", nominal_request()),
        ("spline", spline_request()),
    ] {
        let (time, torque, velocity) = mean_squares(&exact_sim(&cell).run(&request).unwrap());
        let (model_time, model_torque, model_velocity) = model_mean_squares(&cell, &request, 0.0);
        let gap = largest_relative_gap(&torque, &model_torque)
            .max(largest_relative_gap(&velocity, &model_velocity));
        println!("{kind}: largest relative gap sim vs profile code {gap:.2e}");
        assert!(
            (time - model_time).abs() < 1e-12 * time,
            "{kind}: {time} vs {model_time}"
        );
        assert!(
            gap < 1e-9,
            "{kind}: {torque:?} {velocity:?} vs {model_torque:?} {model_velocity:?}"
        );
    }
}

#[test]
fn unperturbed_sim_agrees_with_the_profile_code_on_a_serial_arm_with_gravity() {
    // Puma 560: coupled inertia, Coriolis and gravity terms, torque held at rest. Neither
    // quadrature is exact here (both adapt), so the agreement measures both.
    let arm = cycletune::model::puma560();
    let limits = arm.limits().to_vec();
    let cell = CellModel::new(Arc::new(arm), limits, cycletune::model::puma560_thermal()).unwrap();
    let start = [0.1, -0.9, 0.4, 0.3, -0.5, 0.2];
    let end = [1.4, -0.2, -0.6, -0.8, 0.7, 1.9];
    let law = TimeLaw::BangZeroBang(BangZeroBang::new(1.2, 3.0, 2.0).unwrap());
    let request = request_of(vec![
        motion_request(&start, &end, 0.3, law.clone()),
        motion_request(&end, &start, 0.2, law),
    ]);
    let wait = 0.25;
    let sim = SimulatedCell::new(
        &cell,
        Perturbation {
            plc_wait_s: wait,
            ..Perturbation::default()
        },
        MEAN_SQUARES,
        1,
    )
    .unwrap();
    let truth = sim.true_mean_squares(&request).unwrap();
    let (time, torque, velocity) = model_mean_squares(&cell, &request, wait);
    let gap = largest_relative_gap(&truth.mean_sq_torque, &torque)
        .max(largest_relative_gap(&truth.mean_sq_velocity, &velocity));
    println!("puma 560: largest relative gap sim vs profile code {gap:.2e}");
    assert!((truth.cycle_time_s - time).abs() < 1e-12 * time);
    assert!(gap < 1e-7, "{gap}");
}

fn settings() -> MotionSettings {
    MotionSettings::Spline {
        budget_k_s: 0.0,
        knots: Vec::new(),
        knot_times_s: Vec::new(),
        samples: MotionSamples {
            period_s: 0.004,
            time_s: Vec::new(),
            position: Vec::new(),
            velocity: Vec::new(),
        },
    }
}

fn motion_request(start: &[f64], end: &[f64], dwell_s: f64, law: TimeLaw) -> MotionRequest {
    MotionRequest {
        motion: 0,
        start: start.to_vec(),
        end: end.to_vec(),
        dwell_s,
        duration_s: law.duration(),
        law,
        settings: settings(),
        samples: None,
    }
}

fn request_of(mut motions: Vec<MotionRequest>) -> CycleRequest {
    for (i, m) in motions.iter_mut().enumerate() {
        m.motion = i;
    }
    CycleRequest {
        cycle: 1,
        evaluation: 0,
        sample: 0,
        purpose: CyclePurpose::Nominal,
        parameters: Vec::new(),
        predicted_cycle_time_s: motions.iter().map(|m| m.duration_s + m.dwell_s).sum(),
        motions,
    }
}

/// One independent axis (eq. 8) with a one-point thermal model.
fn single_axis(inertia: f64, viscous: f64, coulomb: f64) -> CellModel {
    let limits = JointLimits {
        position_min: -1000.0,
        position_max: 1000.0,
        velocity: 1000.0,
        acceleration: 1000.0,
        deceleration: None,
        torque: 1e6,
    };
    let robot = IndependentAxes::new(vec![AxisModel {
        inertia,
        viscous,
        coulomb,
        limits: limits.clone(),
    }])
    .unwrap();
    let thermal = ThermalModel::new(
        DMatrix::from_element(1, 1, 0.04),
        DMatrix::from_element(1, 1, 0.3),
        DVector::from_element(1, 2.0),
        25.0,
        DVector::from_element(1, 70.0),
        1,
    )
    .unwrap();
    CellModel::new(Arc::new(robot), vec![limits], thermal).unwrap()
}

fn truth(cell: &CellModel, request: &CycleRequest, wait: f64) -> cycletune::sim::TrueDuty {
    SimulatedCell::new(
        cell,
        Perturbation {
            plc_wait_s: wait,
            ..Perturbation::default()
        },
        MEAN_SQUARES,
        1,
    )
    .unwrap()
    .true_mean_squares(request)
    .unwrap()
}

#[test]
fn an_inertia_only_axis_on_bang_zero_bang_matches_its_closed_form() {
    // Γ = JΔqλ̈: ∫Γ² = J²Δq²(a²t_a + d²t_d); q̇ = Δqλ̇: ∫q̇² = Δq²v²(t_a/3 + t_c + t_d/3).
    let (inertia, dq, dwell, wait) = (3.0, 2.2, 0.3, 0.2);
    let law = BangZeroBang::new(0.8, 2.5, 1.5).unwrap();
    assert!(law.cruise_time > 0.0);
    let cell = single_axis(inertia, 0.0, 0.0);
    let request = request_of(vec![motion_request(
        &[-0.7],
        &[-0.7 + dq],
        dwell,
        TimeLaw::BangZeroBang(law.clone()),
    )]);
    let duty = truth(&cell, &request, wait);
    let tc = law.accel_time + law.cruise_time + law.decel_time + dwell + wait;
    let torque = inertia.powi(2)
        * dq.powi(2)
        * (law.acceleration.powi(2) * law.accel_time + law.deceleration.powi(2) * law.decel_time);
    let velocity = dq.powi(2)
        * law.peak_speed.powi(2)
        * (law.accel_time / 3.0 + law.cruise_time + law.decel_time / 3.0);
    assert!((duty.cycle_time_s - tc).abs() < 1e-14 * tc);
    let gaps = [
        (duty.mean_sq_torque[0] - torque / tc).abs() / (torque / tc),
        (duty.mean_sq_velocity[0] - velocity / tc).abs() / (velocity / tc),
    ];
    println!(
        "inertia-only BANG-zero-BANG: relative gaps {:.1e} {:.1e}",
        gaps[0], gaps[1]
    );
    assert!(gaps.iter().all(|g| *g < 1e-12), "{gaps:?}");
}

/// λ = 3s² − 2s³, s = t/T, as a spline law on uneven knot times, written from its own data:
/// Λ_j = λ(t_j), A_j = λ̈(t_j) = 6(1 − 2s_j)/T².
fn cubic_spline_law(duration: f64) -> CubicSplineLaw {
    let fractions = [0.0, 0.13, 0.4, 0.52, 0.81, 1.0];
    let times: Vec<f64> = fractions.iter().map(|s| s * duration).collect();
    CubicSplineLaw {
        knots: fractions.iter().map(|s| s * s * (3.0 - 2.0 * s)).collect(),
        intervals: times.windows(2).map(|w| w[1] - w[0]).collect(),
        start_speed: 0.0,
        end_speed: 0.0,
        knot_accelerations: fractions
            .iter()
            .map(|s| 6.0 * (1.0 - 2.0 * s) / (duration * duration))
            .collect(),
        times,
    }
}

#[test]
fn a_spline_law_that_is_a_cubic_matches_its_closed_form() {
    // λ̇ = 6s(1−s)/T, λ̈ = 6(1−2s)/T²: ∫λ̇² = 6/(5T), ∫λ̈² = 12/T³, ∫λ̇ = 1, ∫λ̈ = ∫λ̇λ̈ = 0, so
    // with Γ = JΔqλ̈ + F_vΔqλ̇ + F_s sign(Δq):
    // ∫Γ² = J²Δq²·12/T³ + F_v²Δq²·6/(5T) + F_s²T + 2F_vF_s|Δq|, ∫q̇² = Δq²·6/(5T).
    let (j, fv, fs) = (2.5, 1.5, 4.0);
    let (duration, start, dq) = (1.3, 0.9, -2.4);
    let cell = single_axis(j, fv, fs);
    let law = TimeLaw::Spline(cubic_spline_law(duration));
    let request = request_of(vec![motion_request(&[start], &[start + dq], 0.0, law)]);
    let duty = truth(&cell, &request, 0.0);
    let torque = j * j * dq * dq * 12.0 / duration.powi(3)
        + fv * fv * dq * dq * 6.0 / (5.0 * duration)
        + fs * fs * duration
        + 2.0 * fv * fs * dq.abs();
    let velocity = dq * dq * 6.0 / (5.0 * duration);
    let gaps = [
        (duty.mean_sq_torque[0] * duration - torque).abs() / torque,
        (duty.mean_sq_velocity[0] * duration - velocity).abs() / velocity,
    ];
    println!(
        "cubic spline law: relative gaps {:.1e} {:.1e}",
        gaps[0], gaps[1]
    );
    assert!(gaps.iter().all(|g| *g < 1e-12), "{gaps:?}");

    // The traces sample the same state: q̇ = Δqλ̇ and Γ of eq. (8) at every sample.
    let mut sim = SimulatedCell::new(
        &cell,
        Perturbation::default(),
        SimOutput::Traces {
            sample_period_s: 0.01,
        },
        1,
    )
    .unwrap();
    let Measurement::Completed {
        duty: MeasuredDuty::Traces(trace),
        ..
    } = sim.run(&request).unwrap()
    else {
        panic!()
    };
    for (i, &t) in trace.timestamps.iter().enumerate() {
        let s = t / duration;
        let speed = 6.0 * s * (1.0 - s) / duration;
        let accel = 6.0 * (1.0 - 2.0 * s) / (duration * duration);
        let qd = dq * speed;
        let coulomb = if qd == 0.0 { 0.0 } else { fs * qd.signum() };
        let gamma = j * dq * accel + fv * qd + coulomb;
        assert!((trace.velocity[0][i] - qd).abs() < 1e-12, "t = {t}");
        assert!(
            (trace.torque[0][i] - gamma).abs() < 1e-11 * (1.0 + gamma.abs()),
            "t = {t}"
        );
    }
}

#[test]
fn an_analytic_move_with_thin_boundary_layers_is_integrated_to_its_closed_form() {
    // 24 turns in 2 s on the analytic law of eq. (21–22) with y = u t_f/2 = 60: the speed rises
    // and falls in boundary layers of width 1/u = t_f/120, where ∫λ̈² lives, so the quadrature
    // must adapt. With z = ut − y, λ̇ = u(cosh y − cosh z)/(2E₁), λ̈ = −u² sinh z/(2E₁),
    // E₁ = y cosh y − sinh y, integrating over z ∈ [−y, y]:
    // ∫λ̇² = u(2y cosh²y − 3 sinh y cosh y + y)/(4E₁²), ∫λ̈² = u³(sinh y cosh y − y)/(4E₁²),
    // and ∫λ̇ = 1, ∫λ̈ = ∫λ̇λ̈ = 0 as for the cubic above. Divided through by cosh²y here.
    let (j, fv, fs) = (3.5, 1.2, 6.0);
    let (duration, y) = (2.0, 60.0_f64);
    let rate = 2.0 * y / duration;
    let dq = 24.0 * std::f64::consts::TAU;
    let cell = single_axis(j, fv, fs);
    let law = TimeLaw::Analytic(AnalyticLaw { duration, rate });
    let request = request_of(vec![motion_request(&[-80.0], &[-80.0 + dq], 0.0, law)]);
    let duty = truth(&cell, &request, 0.0);
    let th = y.tanh();
    let e1 = y - th; // E₁/cosh y
    let speed_sq = rate * (2.0 * y - 3.0 * th + y * (1.0 - th * th)) / (4.0 * e1 * e1);
    let accel_sq = rate.powi(3) * (th - y * (1.0 - th * th)) / (4.0 * e1 * e1);
    let torque = j * j * dq * dq * accel_sq
        + fv * fv * dq * dq * speed_sq
        + fs * fs * duration
        + 2.0 * fv * fs * dq;
    let velocity = dq * dq * speed_sq;
    let gaps = [
        (duty.mean_sq_torque[0] * duration - torque).abs() / torque,
        (duty.mean_sq_velocity[0] * duration - velocity).abs() / velocity,
    ];
    println!(
        "long analytic move (24 turns, y = 60): relative gaps {:.1e} {:.1e}",
        gaps[0], gaps[1]
    );
    assert!(gaps.iter().all(|g| *g < 1e-9), "{gaps:?}");
}

/// One revolute link in a vertical plane (standard DH, a = `length`, point mass `mass` at the
/// link end, off the joint axis; gravity along −y), a continuous joint with viscous and Coulomb
/// friction and a one-point thermal model.
fn gravity_link(mass: f64, length: f64, viscous: f64, coulomb: f64) -> CellModel {
    let limits = JointLimits {
        position_min: -1000.0,
        position_max: 1000.0,
        velocity: 1000.0,
        acceleration: 1000.0,
        deceleration: None,
        torque: 1e6,
    };
    let spec: cycletune::model::SerialArmSpec = serde_json::from_value(serde_json::json!({
        "gravity": [0.0, -cycletune::model::STANDARD_GRAVITY, 0.0],
        "links": [{
            "a": length, "alpha": 0.0, "d": 0.0,
            "body": {
                "mass": mass,
                "center_of_mass": [0.0, 0.0, 0.0],
                "inertia": {"ixx": 0.01, "iyy": 0.01, "izz": 0.01}
            },
            "viscous": viscous,
            "coulomb": coulomb,
            "limits": serde_json::to_value(&limits).unwrap()
        }]
    }))
    .unwrap();
    let arm = cycletune::model::SerialArm::new(&spec).unwrap();
    let thermal = single_axis(1.0, 0.0, 0.0).thermal().clone();
    CellModel::new(Arc::new(arm), vec![limits], thermal).unwrap()
}

#[test]
fn a_long_move_of_a_gravity_loaded_link_is_integrated_to_its_closed_form() {
    // One revolute link in a vertical plane (standard DH, a = L, point mass m at the link end,
    // gravity along −y) turning 24 times at the constant speed ω = Δq/T of a spline law with zero
    // knot accelerations: Γ = mgL cos(q) + F_v ω + F_s, and over whole turns
    // ∫Γ² = (mgL)² T/2 + (F_v ω + F_s)² T, ∫q̇² = ω² T. Γ² oscillates 48 times.
    let (mass, length, viscous, coulomb) = (4.0, 0.5, 0.8, 2.0);
    let cell = gravity_link(mass, length, viscous, coulomb);
    let (duration, start) = (3.0, 0.4);
    let dq = 24.0 * std::f64::consts::TAU;
    let law = CubicSplineLaw {
        knots: vec![0.0, 0.5, 1.0],
        intervals: vec![0.5 * duration; 2],
        start_speed: 1.0 / duration,
        end_speed: 1.0 / duration,
        knot_accelerations: vec![0.0; 3],
        times: vec![0.0, 0.5 * duration, duration],
    };
    let request = request_of(vec![motion_request(
        &[start],
        &[start + dq],
        0.0,
        TimeLaw::Spline(law),
    )]);
    let duty = truth(&cell, &request, 0.0);
    let omega = dq / duration;
    let weight = mass * cycletune::model::STANDARD_GRAVITY * length;
    let friction = viscous * omega + coulomb;
    let torque = weight * weight * duration / 2.0 + friction * friction * duration;
    let velocity = omega * omega * duration;
    let gaps = [
        (duty.mean_sq_torque[0] * duration - torque).abs() / torque,
        (duty.mean_sq_velocity[0] * duration - velocity).abs() / velocity,
    ];
    // The profile module's rule (4 panels of 5 Gauss points per knot interval at first, missing
    // by 24 % here) refines until it follows the 48 oscillations.
    let (_, profile, _) = model_mean_squares(&cell, &request, 0.0);
    let profile_gap = (profile[0] * duration - torque).abs() / torque;
    println!(
        "long move (24 turns, gravity): relative gaps {:.1e} {:.1e}; profile rule {profile_gap:.1e}",
        gaps[0], gaps[1]
    );
    assert!(profile_gap < 1e-8, "{profile_gap}");
    assert!(gaps.iter().all(|g| *g < 1e-9), "{gaps:?}");
}

#[test]
fn long_bang_zero_bang_moves_of_an_off_axis_payload_agree_with_the_sim() {
    // A BANG-zero-BANG move turning the gravity-loaded link 1 to 40 times: Γ = J q̈ + mgL cos q
    // + F_v q̇ + F_s, so Γ² oscillates twice per turn on every phase. The sim's adaptive
    // Gauss–Kronrod on its own law evaluation and dynamics is the truth.
    let cell = gravity_link(4.0, 0.5, 0.8, 2.0);
    let law = TimeLaw::BangZeroBang(BangZeroBang::new(0.5, 2.0, 1.5).unwrap());
    for turns in [1.0, 5.0, 20.0, 40.0] {
        let start = 0.4;
        let end = start + turns * std::f64::consts::TAU;
        let request = request_of(vec![
            motion_request(&[start], &[end], 0.1, law.clone()),
            motion_request(&[end], &[start], 0.2, law.clone()),
        ]);
        let sim = truth(&cell, &request, 0.0);
        let (time, torque, velocity) = model_mean_squares(&cell, &request, 0.0);
        let gap = largest_relative_gap(&sim.mean_sq_torque, &torque)
            .max(largest_relative_gap(&sim.mean_sq_velocity, &velocity));
        println!("bang-zero-bang, {turns} turns, off-axis payload: relative gap {gap:.1e}");
        assert!((sim.cycle_time_s - time).abs() < 1e-12 * time);
        assert!(gap < 1e-8, "{turns} turns: {gap:e}");
    }
}

/// Seed of the statistical tests (`CYCLETUNE_TEST_SEED`, default 1).
fn seed() -> u64 {
    std::env::var("CYCLETUNE_TEST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1)
}

/// Cycles of a statistical test: `CYCLETUNE_SIM_CYCLES`, or the suite's default.
fn cycles(default: u64) -> u64 {
    std::env::var("CYCLETUNE_SIM_CYCLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Measured mean square torques of `cycles` successive nominal cycles of one seeded sim.
fn noisy_runs(perturbation: Perturbation, cycles: u64) -> Vec<Vec<f64>> {
    let request = nominal_request();
    let mut sim = SimulatedCell::new(&cell(), perturbation, MEAN_SQUARES, seed()).unwrap();
    (0..cycles)
        .map(|_| mean_squares(&sim.run(&request).unwrap()).1)
        .collect()
}

#[test]
fn a_torque_gain_error_scales_the_measured_mean_squares_but_not_the_truth() {
    // Measured I = (1 + g)²I_true, g ~ N(0, σ) per cycle: mean 1 + σ², standard deviation
    // √(4σ² + 2σ⁴), relative to the mean ≈ 2σ for small σ.
    let sigma = 0.2;
    let count = cycles(8000);
    let request = nominal_request();
    let cell = cell();
    let perturbation = Perturbation {
        torque_gain_error: sigma,
        ..Perturbation::default()
    };
    let exact = truth(&cell, &request, 0.0).mean_sq_torque;
    let gained = SimulatedCell::new(&cell, perturbation.clone(), MEAN_SQUARES, 5).unwrap();
    assert_eq!(
        gained.true_mean_squares(&request).unwrap().mean_sq_torque,
        exact
    );
    let runs = noisy_runs(perturbation, count);
    let ratios: Vec<f64> = runs.iter().map(|i| i[0] / exact[0]).collect();
    for i in &runs {
        // One gain per cycle, on every axis alike.
        for k in 1..3 {
            assert!((i[k] / exact[k] - i[0] / exact[0]).abs() < 1e-12);
        }
    }
    let n = count as f64;
    let mean = ratios.iter().sum::<f64>() / n;
    let std = (ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let expected_std = (4.0 * sigma.powi(2) + 2.0 * sigma.powi(4)).sqrt();
    let stderr = expected_std / n.sqrt();
    println!(
        "gain error σ = {sigma}, {count} cycles: mean ratio {mean:.5} (1 + σ² = {:.5}, ± {stderr:.5}), \
         std {std:.4} (√(4σ² + 2σ⁴) = {expected_std:.4}), relative std {:.4} (2σ = {:.4})",
        1.0 + sigma * sigma,
        std / mean,
        2.0 * sigma
    );
    assert!(
        (mean - (1.0 + sigma * sigma)).abs() < 4.0 * stderr,
        "{mean}"
    );
    assert!((std - expected_std).abs() < 0.05 * expected_std, "{std}");
    assert!(
        (std / mean - 2.0 * sigma).abs() < 0.1 * 2.0 * sigma,
        "{std}"
    );
    // The velocities are not affected.
    let velocity = truth(&cell, &request, 0.0).mean_sq_velocity;
    let mut sim = SimulatedCell::new(
        &cell,
        Perturbation {
            torque_gain_error: sigma,
            ..Perturbation::default()
        },
        MEAN_SQUARES,
        3,
    )
    .unwrap();
    let (_, first, v) = mean_squares(&sim.run(&request).unwrap());
    let (_, second, _) = mean_squares(&sim.run(&request).unwrap());
    assert_eq!(v, velocity);
    assert_ne!(first, second, "each cycle draws its own gain");
}

#[test]
fn a_torque_gain_error_scales_every_traced_torque_of_a_cycle_alike() {
    let request = nominal_request();
    let cell = cell();
    let traces = |gain_error: f64| {
        let mut sim = SimulatedCell::new(
            &cell,
            Perturbation {
                torque_gain_error: gain_error,
                ..Perturbation::default()
            },
            SimOutput::Traces {
                sample_period_s: 0.01,
            },
            7,
        )
        .unwrap();
        match sim.run(&request).unwrap() {
            Measurement::Completed {
                duty: MeasuredDuty::Traces(trace),
                ..
            } => trace,
            other => panic!("{other:?}"),
        }
    };
    let (exact, gained) = (traces(0.0), traces(0.05));
    assert_eq!(exact.velocity, gained.velocity);
    let mut factor = None;
    for k in 0..3 {
        for (x, y) in exact.torque[k].iter().zip(&gained.torque[k]) {
            if x.abs() > 1e-9 {
                let f = *factor.get_or_insert(y / x);
                assert!((y / x - f).abs() < 1e-12, "{x} {y} {f}");
            }
        }
    }
    assert!(factor.is_some_and(|f| f != 1.0));
}

#[test]
fn relative_torque_noise_biases_mean_squares_by_its_variance() {
    // σ_k² = σ_abs² + (ρ√I_k)²; E[measured I_k] = I_k + σ_k².
    let (absolute, relative) = (1.0, 0.05);
    let request = nominal_request();
    let cell = cell();
    let exact = truth(&cell, &request, 0.0).mean_sq_torque;
    let cycles = cycles(400);
    let runs = noisy_runs(
        Perturbation {
            torque_noise_std: absolute,
            torque_noise_relative: relative,
            ..Perturbation::default()
        },
        cycles,
    );
    let samples = (truth(&cell, &request, 0.0).cycle_time_s / 0.004).round();
    for k in 0..3 {
        let variance = absolute * absolute + relative * relative * exact[k];
        let mean = runs.iter().map(|i| i[k]).sum::<f64>() / cycles as f64;
        let bias = mean - exact[k];
        // Standard error of the cross term 2√I·(1/N)Σe' over the cycles.
        let stderr = 2.0 * exact[k].sqrt() * variance.sqrt() / (samples * cycles as f64).sqrt();
        println!("axis {k}: bias {bias:.4} vs variance {variance:.4} (± {stderr:.4})");
        assert!(
            (bias - variance).abs() < 5.0 * stderr + 0.02 * variance,
            "axis {k}"
        );
    }
}

#[test]
fn relative_torque_noise_on_traces_has_the_combined_variance() {
    let (absolute, relative) = (0.5, 0.08);
    let request = nominal_request();
    let cell = cell();
    let exact = truth(&cell, &request, 0.0).mean_sq_torque;
    let run = |perturbation: Perturbation| {
        let mut sim = SimulatedCell::new(
            &cell,
            perturbation,
            SimOutput::Traces {
                sample_period_s: 0.002,
            },
            11,
        )
        .unwrap();
        match sim.run(&request).unwrap() {
            Measurement::Completed {
                duty: MeasuredDuty::Traces(trace),
                ..
            } => trace,
            other => panic!("{other:?}"),
        }
    };
    let clean = run(Perturbation::default());
    let noisy = run(Perturbation {
        torque_noise_std: absolute,
        torque_noise_relative: relative,
        ..Perturbation::default()
    });
    for (k, mean_sq) in exact.iter().enumerate() {
        let n = clean.torque[k].len() as f64;
        let variance = clean.torque[k]
            .iter()
            .zip(&noisy.torque[k])
            .map(|(x, y)| (y - x).powi(2))
            .sum::<f64>()
            / n;
        let expected = absolute * absolute + relative * relative * mean_sq;
        // The sample variance of n normals has relative standard deviation √(2/n).
        assert!(
            (variance / expected - 1.0).abs() < 5.0 * (2.0 / n).sqrt(),
            "axis {k}: {variance} vs {expected}"
        );
    }
}

#[test]
fn the_true_temperature_is_the_noise_free_measurement_at_the_mean_wait() {
    let request = nominal_request();
    let cell = cell();
    let common = Perturbation {
        load_factor: 1.3,
        friction_factor: 0.8,
        extra_dwell_s: vec![0.1, 0.0, 0.2],
        plc_wait_s: 0.35,
        ..Perturbation::default()
    };
    let noisy = Perturbation {
        cycle_time_jitter_s: 0.05,
        torque_noise_std: 1.0,
        torque_noise_relative: 0.02,
        torque_gain_error: 0.05,
        velocity_noise_std: 0.01,
        abort_probability: 0.2,
        ..common.clone()
    };
    let mut clean = SimulatedCell::new(&cell, common, MEAN_SQUARES, 1).unwrap();
    let (time, torque, velocity) = mean_squares(&clean.run(&request).unwrap());
    let expected = cell.thermal().stabilized_temperature(
        &DVector::from_vec(torque.clone()),
        &DVector::from_vec(velocity.clone()),
    );
    let mut sim = SimulatedCell::new(&cell, noisy.clone(), MEAN_SQUARES, 21).unwrap();
    let temperature = sim.true_temperature(&request).unwrap();
    let duty = sim.true_mean_squares(&request).unwrap();
    assert_eq!(duty.cycle_time_s, time);
    assert!(largest_relative_gap(&duty.mean_sq_torque, &torque) < 1e-15);
    assert!(largest_relative_gap(&duty.mean_sq_velocity, &velocity) < 1e-15);
    for (j, t) in temperature.iter().enumerate() {
        assert!(
            (t - expected[j]).abs() < 1e-12 * t,
            "point {j}: {t} vs {}",
            expected[j]
        );
    }
    // The truth draws no randomness: the noisy runs are those of a sim never asked for it.
    let mut fresh = SimulatedCell::new(&cell, noisy, MEAN_SQUARES, 21).unwrap();
    for _ in 0..5 {
        assert_eq!(sim.run(&request).unwrap(), fresh.run(&request).unwrap());
        assert_eq!(sim.true_temperature(&request).unwrap(), temperature);
    }
}

#[test]
fn invalid_new_perturbations_name_the_field() {
    let cell = cell();
    for (field, bad) in [
        (
            "torque_gain_error",
            Perturbation {
                torque_gain_error: -0.1,
                ..Perturbation::default()
            },
        ),
        (
            "torque_noise_relative",
            Perturbation {
                torque_noise_relative: f64::NAN,
                ..Perturbation::default()
            },
        ),
    ] {
        let err = SimulatedCell::new(&cell, bad, MEAN_SQUARES, 1)
            .err()
            .unwrap();
        assert!(err.to_string().starts_with(field), "{err}");
    }
    let parsed: Perturbation =
        serde_json::from_str(r#"{"torque_gain_error": 0.02, "torque_noise_relative": 0.1}"#)
            .unwrap();
    assert_eq!(parsed.torque_gain_error, 0.02);
    assert_eq!(parsed.torque_noise_relative, 0.1);
    assert_eq!(parsed.load_factor, 1.0);
    let default: Perturbation = serde_json::from_str("{}").unwrap();
    assert_eq!(default, Perturbation::default());
}

#[test]
fn a_malformed_law_names_its_field() {
    let cell = cell();
    let mut law = cubic_spline_law(1.0);
    law.times.pop();
    let request = request_of(vec![motion_request(
        &[0.0, 0.0, 0.0],
        &[1.0, 0.5, -0.2],
        0.0,
        TimeLaw::Spline(law),
    )]);
    let err = exact_sim(&cell).run(&request).err().unwrap();
    assert!(err.to_string().starts_with("motions[0].law.times"), "{err}");
    let mut law = BangZeroBang::new(1.0, 2.0, 2.0).unwrap();
    law.cruise_time = -1.0;
    let request = request_of(vec![motion_request(
        &[0.0, 0.0, 0.0],
        &[1.0, 0.5, -0.2],
        0.0,
        TimeLaw::BangZeroBang(law),
    )]);
    let err = exact_sim(&cell).true_temperature(&request).err().unwrap();
    assert!(
        err.to_string().starts_with("motions[0].law.cruise_time"),
        "{err}"
    );
}

#[test]
fn motor_readings_follow_the_first_order_response_to_the_stabilized_temperature() {
    let request = nominal_request();
    let tau = 120.0;
    let start = vec![50.0, 20.0];
    let reading = Perturbation {
        plc_wait_s: 0.3,
        motor_time_constant_s: tau,
        motor_initial_c: start.clone(),
        ..Perturbation::default()
    };
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let mut sim = SimulatedCell::new(&cell(), reading.clone(), output, 3).unwrap();
    let mut plain = SimulatedCell::new(
        &cell(),
        Perturbation {
            motor_time_constant_s: 0.0,
            motor_initial_c: Vec::new(),
            ..reading
        },
        output,
        3,
    )
    .unwrap();
    let stabilized = sim.true_temperature(&request).unwrap();
    for n in 1..=40 {
        let m = sim.run(&request).unwrap();
        let Measurement::Completed {
            cycle_time_s,
            motor_temperature_c: Some(read),
            ..
        } = &m
        else {
            panic!("a completed measurement with readings: {m:?}")
        };
        // Closed form of n identical cycles: T_n = T_ss + (T_0 − T_ss)·exp(−n·t_c/τ).
        let decay = (-(n as f64) * cycle_time_s / tau).exp();
        for j in 0..2 {
            let expected = stabilized[j] + (start[j] - stabilized[j]) * decay;
            assert!((read[j] - expected).abs() < 1e-9, "cycle {n}, point {j}");
        }
        // Readings draw no randomness: the measured duty is the same as without them.
        let other = plain.run(&request).unwrap();
        let (Measurement::Completed { duty: a, .. }, Measurement::Completed { duty: b, .. }) =
            (&m, &other)
        else {
            panic!("both complete")
        };
        assert_eq!(a, b);
    }
    let bad = Perturbation {
        motor_time_constant_s: 60.0,
        motor_initial_c: vec![40.0],
        ..Perturbation::default()
    };
    let Err(err) = SimulatedCell::new(&cell(), bad, output, 1) else {
        panic!("one initial temperature for two points accepted")
    };
    assert!(err.to_string().starts_with("motor_initial_c"), "{err}");
}
