//! The measurement log is the source of truth: replaying it reproduces every request bit for
//! bit (also after a JSON round trip), and refused measurements change nothing.

mod session_support;

use cycletune::model::SampledTrace;
use cycletune::session::{
    Engine, MeasuredDuty, Measurement, SessionError, SessionKind, SessionSpec, Strategy,
};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use session_support::*;

fn noisy_sim(cell: &cycletune::session::CellModel, traces: bool, seed: u64) -> SimulatedCell {
    let perturbation = Perturbation {
        load_factor: 1.1,
        friction_factor: 0.9,
        extra_dwell_s: vec![0.05, 0.0, 0.1, 0.0],
        plc_wait_s: 0.2,
        cycle_time_jitter_s: 0.005,
        torque_noise_std: 0.5,
        torque_noise_relative: 0.01,
        torque_gain_error: 0.01,
        velocity_noise_std: 0.01,
        abort_probability: 0.02,
        ..Perturbation::default()
    };
    let output = if traces {
        SimOutput::Traces {
            sample_period_s: 0.008,
        }
    } else {
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        }
    };
    SimulatedCell::new(cell, perturbation, output, seed).unwrap()
}

/// The session of a replay test: `strategy` `None` is the default.
fn replay_spec(spline: bool, strategy: Option<Strategy>, cycles: u64) -> SessionSpec {
    let mut spec = spec(spline);
    if let SessionKind::Spline { knots, .. } = &mut spec.generator {
        *knots = 8;
    }
    spec.strategy = strategy;
    spec.stop.max_cycles = cycles;
    spec.stop.cycle_time_noise_s = 0.005;
    spec
}

/// Runs a session, returning every pending request as JSON, the measurements, and the final
/// status and result as JSON.
fn run(spec: SessionSpec, traces: bool) -> (Vec<String>, Vec<Measurement>, String) {
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let mut sim = noisy_sim(&cell, traces, 11);
    let mut requests = Vec::new();
    let mut log = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        requests.push(serde_json::to_string(&request).unwrap());
        let m = sim.run(&request).unwrap();
        engine.record(&m).unwrap();
        log.push(m);
    }
    let end = serde_json::to_string(&(engine.status(), engine.result(), engine.history())).unwrap();
    (requests, log, end)
}

fn check_replay(spline: bool, traces: bool, cycles: u64) {
    check_replay_of(replay_spec(spline, None, cycles), traces, 10);
}

/// Checks the replay of a session of at least `least` cycles.
fn check_replay_of(spec: SessionSpec, traces: bool, least: usize) {
    let (requests, log, end) = run(spec.clone(), traces);
    assert!(log.len() >= least, "{} cycles", log.len());
    // The stored log, as the service keeps it: JSON text.
    let stored = serde_json::to_string(&log).unwrap();
    let restored: Vec<Measurement> = serde_json::from_str(&stored).unwrap();
    assert_eq!(
        restored, log,
        "the JSON round trip must keep every float bit for bit"
    );
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec.clone()).unwrap();
    for (k, m) in restored.iter().enumerate() {
        let pending = serde_json::to_string(engine.pending().unwrap()).unwrap();
        assert_eq!(pending, requests[k], "request of cycle {} differs", k + 1);
        engine.record(m).unwrap();
    }
    assert!(engine.pending().is_none());
    let replayed =
        serde_json::to_string(&(engine.status(), engine.result(), engine.history())).unwrap();
    assert_eq!(replayed, end);
    // Replaying a prefix resumes the very same pending request (a restart mid-session).
    let half = restored.len() / 2;
    let resumed = Engine::replay(cell, &pick_and_place(), spec, &restored[..half]).unwrap();
    assert_eq!(
        serde_json::to_string(resumed.pending().unwrap()).unwrap(),
        requests[half]
    );
}

#[test]
fn bang_zero_bang_replay_reproduces_every_request_from_traces() {
    check_replay(false, true, 80);
}

#[test]
fn bang_zero_bang_replay_reproduces_every_request_from_mean_squares() {
    check_replay(false, false, 120);
}

#[test]
fn spline_replay_reproduces_every_request() {
    check_replay(true, true, 24);
}

#[test]
fn model_strategy_replay_reproduces_every_request() {
    // The simulated cell carries 10 % more load and 10 % less friction than the model, so the
    // model's torque heating is scaled by what was measured.
    check_replay_of(replay_spec(false, Some(Strategy::Model), 80), false, 6);
}

/// The observable state of an engine.
fn snapshot(engine: &Engine) -> String {
    serde_json::to_string(&(
        engine.pending(),
        engine.status(),
        engine.history(),
        engine.result(),
    ))
    .unwrap()
}

fn traces_of(m: &Measurement) -> (u64, f64, SampledTrace) {
    match m {
        Measurement::Completed {
            cycle,
            cycle_time_s,
            duty: MeasuredDuty::Traces(t),
            ..
        } => (*cycle, *cycle_time_s, t.clone()),
        other => panic!("expected traces, got {other:?}"),
    }
}

fn completed(cycle: u64, cycle_time_s: f64, trace: SampledTrace) -> Measurement {
    Measurement::Completed {
        cycle,
        cycle_time_s,
        duty: MeasuredDuty::Traces(trace),
        motor_temperature_c: None,
    }
}

#[test]
fn stale_out_of_order_and_malformed_measurements_change_nothing() {
    let cell = cell();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec(false)).unwrap();
    let mut sim = SimulatedCell::new(
        &cell,
        Perturbation::default(),
        SimOutput::Traces {
            sample_period_s: 0.01,
        },
        5,
    )
    .unwrap();
    let mut log = Vec::new();
    for _ in 0..5 {
        let request = engine.pending().unwrap().clone();
        let m = sim.run(&request).unwrap();
        log.push((engine.record(&m).unwrap(), m));
    }
    let pending = engine.pending().unwrap().clone();
    assert_eq!(pending.cycle, 6);
    let good = sim.run(&pending).unwrap();
    let (cycle, time, trace) = traces_of(&good);
    let before = snapshot(&engine);
    let refuse = |engine: &mut Engine, m: &Measurement| -> SessionError {
        let err = engine.record(m).unwrap_err();
        assert_eq!(snapshot(engine), before, "state changed after: {err}");
        err
    };

    // Out of order: a future cycle names the pending one.
    let err = refuse(&mut engine, &completed(8, time, trace.clone()));
    assert_eq!(
        err,
        SessionError::WrongCycle {
            cycle: 8,
            pending: 6
        }
    );
    assert!(err.to_string().contains("waits for cycle 6"), "{err}");
    let err = refuse(&mut engine, &completed(0, time, trace.clone()));
    assert!(matches!(err, SessionError::WrongCycle { pending: 6, .. }));
    // Stale: an earlier cycle with another body.
    let (old_cycle, old_time, old_trace) = traces_of(&log[2].1);
    let err = refuse(
        &mut engine,
        &completed(old_cycle, old_time + 0.1, old_trace),
    );
    assert_eq!(
        err,
        SessionError::ConflictingRepost {
            cycle: 3,
            pending: 6
        }
    );
    // Duplicate: the same body returns the recorded outcome and changes nothing.
    let again = engine.record(&log[2].1).unwrap();
    assert_eq!(again, log[2].0);
    assert_eq!(snapshot(&engine), before);

    // Malformed: each names its field.
    let mut cases: Vec<(Measurement, &str)> = Vec::new();
    cases.push((completed(cycle, f64::NAN, trace.clone()), "cycle_time_s"));
    cases.push((completed(cycle, -time, trace.clone()), "cycle_time_s"));
    let mut t = trace.clone();
    t.torque[1][7] = f64::INFINITY;
    cases.push((completed(cycle, time, t), "duty.torque[1][7]"));
    let mut t = trace.clone();
    t.velocity[2].pop();
    cases.push((completed(cycle, time, t), "duty.velocity[2]"));
    let mut t = trace.clone();
    t.timestamps[4] = t.timestamps[3];
    cases.push((completed(cycle, time, t), "duty.timestamps[4]"));
    let mut t = trace.clone();
    t.torque.pop();
    cases.push((completed(cycle, time, t), "duty.torque"));
    cases.push((
        completed(cycle, 2.0 * time, trace.clone()),
        "duty.timestamps",
    ));
    cases.push((
        Measurement::Completed {
            cycle,
            cycle_time_s: time,
            duty: MeasuredDuty::MeanSquares {
                mean_sq_torque: vec![1.0, 2.0],
                mean_sq_velocity: vec![1.0, 2.0, 3.0],
            },
            motor_temperature_c: None,
        },
        "duty.mean_sq_torque",
    ));
    cases.push((
        Measurement::Completed {
            cycle,
            cycle_time_s: time,
            duty: MeasuredDuty::MeanSquares {
                mean_sq_torque: vec![1.0, 2.0, 3.0],
                mean_sq_velocity: vec![1.0, -2.0, 3.0],
            },
            motor_temperature_c: None,
        },
        "duty.mean_sq_velocity[1]",
    ));
    for (m, field) in cases {
        let err = refuse(&mut engine, &m);
        assert!(
            matches!(err, SessionError::InvalidMeasurement { .. }),
            "{field}: {err}"
        );
        assert_eq!(err.field(), field, "{err}");
    }
    // Malformed JSON bodies are the caller's to reject, but unknown fields do not parse.
    assert!(
        serde_json::from_str::<Measurement>(
            r#"{"status": "completed", "cycle": 6, "cycle_time_s": 1.0, "duty": {"kind": "mean_squares", "mean_sq_torque": [], "mean_sq_velocity": []}, "extra": 1}"#
        )
        .is_err()
    );
    // The good measurement is still accepted afterwards.
    let outcome = engine.record(&good).unwrap();
    assert_eq!(outcome.cycle, 6);
    assert_eq!(outcome.next_cycle, Some(7));
}

#[test]
fn measurements_after_the_end_are_refused() {
    let cell = cell();
    let mut spec = spec(false);
    spec.stop.max_cycles = 3;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let log = drive(&mut engine, &mut exact_sim(&cell), 10);
    assert_eq!(log.len(), 3);
    assert!(engine.is_finished());
    let mut late = log[2].clone();
    if let Measurement::Completed { cycle, .. } = &mut late {
        *cycle = 4;
    }
    assert_eq!(
        engine.record(&late).unwrap_err(),
        SessionError::Ended {
            cycle: 4,
            cycles_used: 3
        }
    );
    // A duplicate of the last cycle is still answered.
    assert_eq!(engine.record(&log[2]).unwrap().next_cycle, None);
}

/// A re-post of any recorded cycle, however long ago, answers the outcome the engine gave when
/// it recorded the cycle; the history's rows hold each cycle once, in the row the outcome named,
/// and a complete row's cycle time is the mean of its completed cycles' measured times.
#[test]
fn reposts_and_history_rows_match_what_each_cycle_answered() {
    let cell = cell();
    let mut spec = spec(false);
    spec.stop.max_cycles = 90;
    spec.stop.cycle_time_noise_s = 0.005;
    spec.cycles_per_evaluation = 2;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let mut sim = noisy_sim(&cell, false, 5);
    let mut answered = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        let m = sim.run(&request).unwrap();
        let outcome = engine.record(&m).unwrap();
        answered.push((m, outcome));
    }
    assert!(answered.iter().any(|(_, o)| o.measured.is_none()));
    let before = snapshot(&engine);
    for (m, outcome) in &answered {
        assert_eq!(&engine.record(m).unwrap(), outcome);
    }
    assert_eq!(snapshot(&engine), before, "re-posts change nothing");
    let history = engine.history();
    let mut cycles: Vec<u64> = history.iter().flat_map(|r| r.cycles.clone()).collect();
    cycles.sort_unstable();
    assert_eq!(cycles, (1..=answered.len() as u64).collect::<Vec<_>>());
    for row in &history {
        for &cycle in &row.cycles {
            assert_eq!(answered[cycle as usize - 1].1.evaluation, row.evaluation);
        }
        let Some(cycle_time) = row.cycle_time_s else {
            continue;
        };
        let times: Vec<f64> = row
            .cycles
            .iter()
            .filter_map(|&c| answered[c as usize - 1].1.measured.as_ref())
            .map(|e| e.cycle_time_s)
            .collect();
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        assert_eq!(cycle_time, mean, "evaluation {}", row.evaluation);
    }
}
