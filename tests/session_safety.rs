//! Safety of a session's result under measurement noise (issue 12, items 1–3): a told noise is
//! used and reported, the result is confirmed by fresh cycles with an upper bound under T_max,
//! the live guard holds the safest known cycle while a motor reads hot, and bad settings or
//! readings are refused by name without changing anything.

mod session_support;

use cycletune::session::{
    CyclePurpose, DEFAULT_CONFIRMATIONS, Engine, MeasuredDuty, Measurement, NoiseSource,
    SessionError, SessionPhase, SessionSpec,
};
use session_support::*;

/// Φ⁻¹(0.99), from a table of the standard normal distribution.
const Z_99: f64 = 2.326_347_874;

/// `m` with motor temperature readings `readings`.
fn with_readings(m: Measurement, readings: Option<Vec<f64>>) -> Measurement {
    match m {
        Measurement::Completed {
            cycle,
            cycle_time_s,
            duty,
            ..
        } => Measurement::Completed {
            cycle,
            cycle_time_s,
            duty,
            motor_temperature_c: readings,
        },
        Measurement::Aborted { cycle, reason, .. } => Measurement::Aborted {
            cycle,
            reason,
            motor_temperature_c: readings,
        },
    }
}

#[test]
fn a_told_noise_confirms_the_result_a_normal_bound_below_the_limit() {
    let cell = cell();
    let mut spec = SessionSpec::bang_zero_bang();
    let sigma = [0.4, 0.3];
    spec.safety.temperature_noise_k = Some(sigma.to_vec());
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 400);
    let status = engine.status();
    assert_eq!(status.thermal_noise.source, NoiseSource::Told);
    let result = engine.result().unwrap();
    assert!(result.is_final && result.gain > 0.05, "{result:?}");
    assert_eq!(result.measurements, DEFAULT_CONFIRMATIONS as usize);
    assert_eq!(result.temperature_std_k, sigma.to_vec());
    assert_eq!(result.confidence, 0.99);
    // The bound is the mean plus z·σ/√n with the normal quantile of a known σ; the exact cell
    // measures the truth, so the true temperature lies that far under T_max.
    let max = cell.thermal().max_c();
    let root = (DEFAULT_CONFIRMATIONS as f64).sqrt();
    for j in 0..2 {
        let bound = result.predicted_temperature_c[j] + Z_99 * sigma[j] / root;
        assert!((result.upper_bound_c[j] - bound).abs() < 1e-6, "point {j}");
        assert!(result.upper_bound_c[j] <= max[j] + 1e-12, "point {j}");
    }
    // The result is a confirmation row of fresh cycles repeating an optimizer point.
    let row = &engine.history()[result.evaluation];
    assert_eq!(row.purpose, CyclePurpose::Confirm);
    assert_eq!(row.cycles.len(), DEFAULT_CONFIRMATIONS as usize);
    let candidate = &engine.history()[row.confirms.unwrap()];
    assert_eq!(candidate.parameters, row.parameters);
    assert_eq!(candidate.confirmed, Some(true));
    // Without the told noise the same exact cell learns σ = 0 and gets closer to the limit.
    let mut plain = Engine::new(
        cell.clone(),
        &pick_and_place(),
        SessionSpec::bang_zero_bang(),
    )
    .unwrap();
    drive(&mut plain, &mut exact_sim(&cell), 400);
    let noise = plain.status().thermal_noise;
    assert_eq!(noise.source, NoiseSource::Learnt);
    assert!(noise.relative.iter().all(|r| *r == 0.0));
    assert!(plain.result().unwrap().gain > result.gain);
}

#[test]
fn the_nominal_is_measured_as_often_as_a_confirmation_and_learns_the_noise() {
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(false)).unwrap();
    let mut sim = exact_sim(&cell);
    let mut gain = cycletune::sim::SplitMix64::new(7);
    let mut ratios = Vec::new();
    for k in 0..DEFAULT_CONFIRMATIONS {
        let request = engine.pending().unwrap().clone();
        assert_eq!(request.purpose, CyclePurpose::Nominal);
        assert_eq!(request.sample, k);
        // A gain error on every mean square scales the duty part of the rise by (1 + g)².
        let g = 1.0 + 0.05 * gain.normal();
        ratios.push(g * g);
        let m = match sim.run(&request).unwrap() {
            Measurement::Completed {
                cycle,
                cycle_time_s,
                duty:
                    MeasuredDuty::MeanSquares {
                        mean_sq_torque,
                        mean_sq_velocity,
                    },
                ..
            } => Measurement::Completed {
                cycle,
                cycle_time_s,
                duty: MeasuredDuty::MeanSquares {
                    mean_sq_torque: mean_sq_torque.iter().map(|v| v * g * g).collect(),
                    mean_sq_velocity: mean_sq_velocity.iter().map(|v| v * g * g).collect(),
                },
                motor_temperature_c: None,
            },
            other => panic!("{other:?}"),
        };
        engine.record(&m).unwrap();
    }
    let noise = engine.status().thermal_noise;
    assert_eq!(noise.source, NoiseSource::Learnt);
    assert_eq!(noise.degrees_of_freedom, DEFAULT_CONFIRMATIONS as usize - 1);
    // ρ is the sample standard deviation of the ratios over their mean, at every point.
    let n = ratios.len() as f64;
    let mean = ratios.iter().sum::<f64>() / n;
    let rho = (ratios.iter().map(|r| (r / mean - 1.0).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    for r in &noise.relative {
        assert!((r - rho).abs() < 1e-9 * rho, "{r} vs {rho}");
    }
    assert_ne!(engine.pending().unwrap().purpose, CyclePurpose::Nominal);
}

#[test]
fn the_live_guard_holds_the_safest_cycle_until_the_motors_read_cool() {
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(false)).unwrap();
    let mut sim = exact_sim(&cell);
    let mut log = drive(&mut engine, &mut sim, 20);
    assert_eq!(engine.status().phase, SessionPhase::Optimize);
    let held = engine.pending().unwrap().clone();
    // A hot reading on P2 (index 1, T_max 38 °C): the next cycle is the safest known one.
    let hot = with_readings(sim.run(&held).unwrap(), Some(vec![30.0, 38.5]));
    engine.record(&hot).unwrap();
    log.push(hot);
    let status = engine.status();
    let guard = status.guard.clone().expect("the guard holds");
    assert_eq!(guard.since_cycle, held.cycle);
    assert_eq!(guard.guard_c, vec![38.0, 38.0]);
    assert!(status.message.unwrap().contains("P2: 38.5 °C"));
    let safest = engine.history()[guard.safe_evaluation].clone();
    let worst = |c: &[f64]| c.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b));
    for row in engine.history().iter().filter(|r| r.cycle_time_s.is_some()) {
        assert!(worst(&safest.constraints) <= worst(&row.constraints));
    }
    // Still hot, then no reading at all: the guard keeps handing out the safe cycle.
    for readings in [Some(vec![30.0, 38.2]), None] {
        let request = engine.pending().unwrap().clone();
        assert_eq!(request.purpose, CyclePurpose::Guard);
        assert_eq!(request.parameters, safest.parameters);
        let m = with_readings(sim.run(&request).unwrap(), readings);
        engine.record(&m).unwrap();
        log.push(m);
        assert!(engine.status().guard.is_some());
    }
    // Back under the guard: the held-back cycle comes next, renumbered.
    let request = engine.pending().unwrap().clone();
    let m = with_readings(sim.run(&request).unwrap(), Some(vec![30.0, 37.0]));
    engine.record(&m).unwrap();
    log.push(m);
    let status = engine.status();
    assert!(status.guard.is_none());
    assert_eq!(status.guard_cycles, 3);
    let next = engine.pending().unwrap();
    assert_ne!(next.purpose, CyclePurpose::Guard);
    assert_eq!(next.cycle, request.cycle + 1);
    assert_eq!(next.evaluation, held.evaluation + 1);
    // Guard cycles never reach the optimizer: the session still replays to the same state.
    log.extend(drive(&mut engine, &mut sim, 400));
    let replayed = Engine::replay(cell, &pick_and_place(), spec(false), &log).unwrap();
    assert_eq!(replayed.status(), engine.status());
    assert_eq!(replayed.result(), engine.result());
}

/// A change to a session's settings.
type Edit = fn(&mut SessionSpec);

#[test]
fn bad_safety_settings_and_readings_name_the_field_and_change_nothing() {
    let cell = cell();
    let cases: Vec<(Edit, &str)> = vec![
        (|s| s.safety.confidence = 1.0, "safety.confidence"),
        (|s| s.safety.confidence = f64::NAN, "safety.confidence"),
        (|s| s.safety.confirmations = 1, "safety.confirmations"),
        (
            |s| s.safety.temperature_noise_k = Some(vec![0.5]),
            "safety.temperature_noise_k",
        ),
        (
            |s| s.safety.temperature_noise_k = Some(vec![-0.5, 0.5]),
            "safety.temperature_noise_k[0]",
        ),
        (
            |s| s.safety.guard_c = Some(vec![40.0, 1e308]),
            "safety.guard_c[1]",
        ),
    ];
    for (edit, field) in cases {
        let mut spec = SessionSpec::bang_zero_bang();
        edit(&mut spec);
        let Err(err) = Engine::new(cell.clone(), &pick_and_place(), spec) else {
            panic!("{field} accepted")
        };
        assert!(matches!(err, SessionError::InvalidSpec { .. }), "{err}");
        assert_eq!(err.field(), field, "{err}");
    }
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(false)).unwrap();
    let mut sim = exact_sim(&cell);
    drive(&mut engine, &mut sim, 5);
    let before = (engine.status(), engine.history().to_vec());
    let request = engine.pending().unwrap().clone();
    let good = sim.run(&request).unwrap();
    for (readings, field) in [
        (vec![30.0], "motor_temperature_c"),
        (vec![30.0, 1e308], "motor_temperature_c[1]"),
        (vec![-300.0, 30.0], "motor_temperature_c[0]"),
    ] {
        let err = engine
            .record(&with_readings(good.clone(), Some(readings)))
            .unwrap_err();
        assert_eq!(err.field(), field, "{err}");
        assert_eq!((engine.status(), engine.history().to_vec()), before);
    }
    engine.record(&good).unwrap();
}

#[test]
fn a_session_without_evidence_of_no_more_gain_stops_instead_of_converging() {
    // A small first trust region and no patience: the search stops near the nominal settings,
    // far from every limit. A spline session has nothing after its search, so it says stopped.
    let cell = cell();
    let short = |mut spec: SessionSpec| {
        spec.rho_begin = 0.02;
        spec.stop.rho_end = 0.02;
        spec.stop.patience = Some(1);
        spec
    };
    let mut engine = Engine::new(
        cell.clone(),
        &pick_and_place(),
        short(SessionSpec::spline()),
    )
    .unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 1000);
    let status = engine.status();
    let free = status
        .best_limited_by
        .iter()
        .filter(|m| m.binding == cycletune::session::Binding::None)
        .count();
    assert!(free > 0, "{:?}", status.best_limited_by);
    assert_eq!(status.state, cycletune::session::SessionState::Stopped);
    assert!(matches!(
        status.stop_reason,
        Some(
            cycletune::session::StopReason::TrustRegionExhausted
                | cycletune::session::StopReason::NoImprovement
        )
    ));
    assert!(
        status
            .message
            .unwrap()
            .contains("without evidence that no more gain is available")
    );
    // The same short search of a BANG-zero-BANG session is refined by the cell's model from
    // the cycles it measured: it ends with every motion bound, and says converged.
    let mut engine = Engine::new(
        cell.clone(),
        &pick_and_place(),
        short(SessionSpec::bang_zero_bang()),
    )
    .unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 1000);
    let status = engine.status();
    assert_eq!(status.state, cycletune::session::SessionState::Converged);
    assert!(
        status
            .best_limited_by
            .iter()
            .all(|m| m.binding != cycletune::session::Binding::None),
        "{:?}",
        status.best_limited_by
    );
    // The default session on the same cell ends with every motion bound, and says converged.
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec_default()).unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 1000);
    let status = engine.status();
    assert_eq!(status.state, cycletune::session::SessionState::Converged);
    assert!(
        status
            .best_limited_by
            .iter()
            .all(|m| m.binding != cycletune::session::Binding::None)
    );
}

fn spec_default() -> SessionSpec {
    SessionSpec::bang_zero_bang()
}

#[test]
fn a_cell_that_starts_hot_is_held_on_its_safest_cycle_until_it_cools() {
    // The motors start at 45 °C, over the 38 °C limits; they cool toward the nominal cycle's
    // stabilized temperature with a time constant of 60 s.
    let cell = cell();
    let perturbation = cycletune::sim::Perturbation {
        motor_time_constant_s: 60.0,
        motor_initial_c: vec![45.0, 45.0],
        ..cycletune::sim::Perturbation::default()
    };
    let output = cycletune::sim::SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let mut sim = cycletune::sim::SimulatedCell::new(&cell, perturbation, output, 1).unwrap();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(false)).unwrap();
    let first = engine.pending().unwrap().clone();
    let m = sim.run(&first).unwrap();
    engine.record(&m).unwrap();
    let mut log = vec![m];
    assert!(engine.status().guard.is_some());
    // While held, every cycle is a guard cycle of the nominal settings, until a reading is
    // under the guard.
    while engine.status().guard.is_some() {
        let request = engine.pending().unwrap().clone();
        assert_eq!(request.purpose, CyclePurpose::Guard);
        assert_eq!(request.motions, first.motions);
        let m = sim.run(&request).unwrap();
        engine.record(&m).unwrap();
        log.push(m);
        assert!(log.len() < 100, "the motors never cooled");
    }
    let readings = sim.motor_temperatures().unwrap().to_vec();
    assert!(readings.iter().all(|t| *t <= 38.0), "{readings:?}");
    let held = engine.status().guard_cycles;
    assert!(held >= 5, "{held} guard cycles");
    // The nominal's second cycle comes next, then the session runs to a confirmed result.
    let next = engine.pending().unwrap();
    assert_eq!((next.purpose, next.sample), (CyclePurpose::Nominal, 1));
    log.extend(drive(&mut engine, &mut sim, 1000));
    assert!(engine.is_finished());
    let result = engine.result().unwrap();
    assert!(result.gain > 0.05, "{result:?}");
    let replayed = Engine::replay(cell, &pick_and_place(), spec(false), &log).unwrap();
    assert_eq!(replayed.status(), engine.status());
}
