//! Sessions driven by the simulated cell, in process: convergence of both kinds, feasibility of
//! the result checked against an independent evaluation, retreat from an infeasible nominal,
//! aborted cycles, re-use of measurements, spec validation.

mod session_support;

use cycletune::session::{
    BudgetSolver, CONSTRAINT_MARGIN, CyclePurpose, DEFAULT_CONFIRMATIONS, Engine,
    FEASIBILITY_TOLERANCE, PenaltyKind, SessionError, SessionKind, SessionSpec, SessionState,
};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use nalgebra::DVector;
use session_support::*;

/// Predicted stabilized temperatures of a list of motions run with their dwells, from the
/// model through the profile module's Gauss quadrature (independent of the sim and the engine's
/// measurement path), and the cycle time.
fn model_temperatures(
    cell: &cycletune::session::CellModel,
    result: &cycletune::session::SessionResult,
) -> (Vec<f64>, f64) {
    let axes = cell.axes();
    let mut torque = DVector::zeros(axes);
    let mut velocity = DVector::zeros(axes);
    let mut time = 0.0;
    for m in &result.motions {
        let path = cycletune::model::ReducedPath::new(
            cycletune::model::IndependentAxes::new(axes_of_cell()).unwrap(),
            cycletune::model::LinearPath::new(
                DVector::from_column_slice(&m.start),
                DVector::from_column_slice(&m.end),
            )
            .unwrap(),
        )
        .unwrap();
        let (t, v) = m.profile().thermal_integrals(&path);
        torque += t;
        velocity += v;
        // Independent axes hold no torque at rest.
        time += m.duration_s + m.dwell_s;
    }
    let temps = cell
        .thermal()
        .stabilized_temperature(&(torque / time), &(velocity / time));
    (temps.iter().copied().collect(), time)
}

fn axes_of_cell() -> Vec<cycletune::model::AxisModel> {
    session_support::axes()
}

fn check_converged_session(spline: bool) {
    let cell = cell();
    let mut spec = spec(spline);
    if let SessionKind::Spline { knots, .. } = &mut spec.generator {
        *knots = 8;
    }
    spec.stop.cycle_time_noise_s = 1e-3;
    spec.stop.max_cycles = 200;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let mut sim = exact_sim(&cell);
    drive(&mut engine, &mut sim, 1000);
    let status = engine.status();
    assert_eq!(status.state, SessionState::Converged, "{status:#?}");
    let result = engine.result().expect("a feasible result");
    assert!(result.is_final);
    // Faster than nominal by a clear margin (the thermal limit binds near 10–15 % here).
    assert!(result.gain > 0.05, "gain {}", result.gain);
    assert!(result.cycle_time_s < result.nominal_cycle_time_s);
    // The accepted solution is measured within the limits...
    for (t, max) in result
        .predicted_temperature_c
        .iter()
        .zip(&result.max_temperature_c)
    {
        assert!(t <= max, "{t} > {max}");
    }
    // ...and the model, evaluated independently on the result's motions, agrees: the cell is
    // unperturbed, so measurement and model must coincide.
    let (temps, time) = model_temperatures(&cell, &result);
    assert!((time - result.cycle_time_s).abs() < 1e-9 * time);
    for (j, (t, m)) in temps
        .iter()
        .zip(&result.predicted_temperature_c)
        .enumerate()
    {
        assert!((t - m).abs() < 1e-6, "point {j}: model {t} vs measured {m}");
    }
    // The thermal limit binds at the end: the best point is close to it (within the margin
    // the optimizer aims below the limit and the tolerance it accepts).
    let tightest = result
        .constraints
        .iter()
        .fold(f64::NEG_INFINITY, |a, c| a.max(*c));
    assert!(
        tightest > -(CONSTRAINT_MARGIN + 20.0 * FEASIBILITY_TOLERANCE),
        "the limit does not bind: {tightest}"
    );
    // No accepted (best-so-far) solution was ever over its limit.
    let mut best = f64::INFINITY;
    for row in engine.history() {
        if let Some(t) = row.cycle_time_s
            && row.feasible
            && t < best
        {
            best = t;
            assert!(row.constraints.iter().all(|c| *c <= 0.0));
        }
    }
    assert_eq!(best, result.cycle_time_s);
}

#[test]
fn bang_zero_bang_session_converges_feasible_and_faster_than_nominal() {
    check_converged_session(false);
}

#[test]
fn spline_session_converges_feasible_and_faster_than_nominal() {
    check_converged_session(true);
}

#[test]
fn spline_session_beats_the_bang_zero_bang_session() {
    // §6.4, Table 8: the complete algorithm is faster than optimized BANG-zero-BANG profiles.
    let cell = cell();
    let mut times = Vec::new();
    for spline in [false, true] {
        let mut spec = spec(spline);
        if let SessionKind::Spline { knots, .. } = &mut spec.generator {
            *knots = 8;
        }
        spec.stop.cycle_time_noise_s = 1e-3;
        spec.stop.max_cycles = 200;
        let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
        drive(&mut engine, &mut exact_sim(&cell), 1000);
        times.push(engine.result().unwrap().cycle_time_s);
    }
    assert!(
        times[1] < times[0],
        "spline {} vs bang-zero-bang {}",
        times[1],
        times[0]
    );
}

#[test]
fn infeasible_nominal_retreats_to_a_feasible_start() {
    // The same cell with a lower limit: the nominal settings overheat (§6.2).
    let cell = hot_cell(33.0);
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.cycle_time_noise_s = 1e-3;
    spec.stop.max_cycles = 150;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let mut sim = exact_sim(&cell);
    // The nominal settings are measured as often as a confirmation, to learn the noise.
    for _ in 0..DEFAULT_CONFIRMATIONS {
        let nominal = engine.pending().unwrap().clone();
        assert_eq!(nominal.purpose, CyclePurpose::Nominal);
        engine.record(&sim.run(&nominal).unwrap()).unwrap();
    }
    let status = engine.status();
    assert_eq!(status.nominal_feasible, Some(false));
    assert!(
        status
            .message
            .as_deref()
            .unwrap()
            .contains("over the temperature limit")
    );
    let next = engine.pending().unwrap();
    assert_eq!(next.purpose, CyclePurpose::Retreat);
    // Every retreat parameter is slower than nominal.
    assert!(next.parameters.iter().all(|p| *p < 1.0));
    drive(&mut engine, &mut sim, 1000);
    // The optimizer started from the first feasible retreat point.
    let history = engine.history();
    let start = history
        .iter()
        .find(|r| r.outer_iteration.is_some())
        .unwrap();
    assert_eq!(start.purpose, CyclePurpose::Retreat);
    assert!(start.feasible);
    assert!(history[..start.evaluation].iter().all(|r| !r.feasible));
    let result = engine.result().unwrap();
    assert!(result.constraints.iter().all(|c| *c <= 0.0));
    assert!(engine.status().retreats >= 1);
}

#[test]
fn a_cell_too_hot_to_move_fails_with_an_infeasible_start() {
    // Limit 0.05 K above the brake coils' constant rise: Coulomb friction alone overheats.
    let cell = hot_cell(28.05);
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.max_cycles = 100;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 1000);
    let status = engine.status();
    assert_eq!(status.state, SessionState::Failed);
    assert_eq!(
        status.stop_reason,
        Some(cycletune::session::StopReason::InfeasibleStart)
    );
    assert!(engine.result().is_none());
    assert!(engine.pending().is_none());
}

#[test]
fn aborted_cycles_count_and_the_session_still_converges() {
    let cell = cell();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.cycle_time_noise_s = 1e-3;
    spec.stop.max_cycles = 250;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let perturbation = Perturbation {
        abort_probability: 0.05,
        ..Perturbation::default()
    };
    let mut sim = SimulatedCell::new(
        &cell,
        perturbation,
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        7,
    )
    .unwrap();
    let log = drive(&mut engine, &mut sim, 1000);
    let aborted = log
        .iter()
        .filter(|m| matches!(m, cycletune::session::Measurement::Aborted { .. }))
        .count();
    assert!(aborted > 0, "the seed must abort a few cycles");
    assert_eq!(engine.cycles_used() as usize, log.len());
    let failed_rows = engine.history().iter().filter(|r| r.failed).count();
    assert!(failed_rows > 0);
    assert_ne!(engine.status().state, SessionState::Failed);
    assert!(engine.result().unwrap().gain > 0.05);
}

#[test]
fn measurements_are_reused_across_penalty_updates() {
    // Courant's σ sequence starts at 1 (Table 3): the first inner run ends over the limit and σ
    // grows; the new inner run starts from the stored evaluations, never re-measuring a point.
    let cell = cell();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.penalty.method = PenaltyKind::Courant;
    // A coarse rho_end ends each inner run early, so that several outer iterations happen.
    spec.stop.rho_end = 0.05;
    spec.stop.cycle_time_noise_s = 1e-3;
    spec.stop.patience = Some(400);
    spec.stop.max_cycles = 400;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    drive(&mut engine, &mut exact_sim(&cell), 1000);
    let rows = engine.history();
    let outer_max = rows.iter().filter_map(|r| r.outer_iteration).max().unwrap();
    assert!(outer_max >= 1, "no penalty update happened");
    // The nominal cycle is the optimizer's first point: it is not run twice.
    assert_eq!(rows[0].outer_iteration, Some(0));
    assert!(rows[1..].iter().all(|r| r.parameters != rows[0].parameters));
    // A new inner run does not re-measure its interpolation set: the first points of the
    // second outer iteration are trust-region steps, not 2n+1 coordinate steps around a point.
    let first_of_second = rows
        .iter()
        .position(|r| r.outer_iteration == Some(1))
        .unwrap();
    let measured_in_second = rows[first_of_second..]
        .iter()
        .filter(|r| r.outer_iteration == Some(1))
        .count();
    // Confirmation rows repeat a candidate on purpose; no other point is measured twice.
    let own: Vec<_> = rows
        .iter()
        .filter(|r| r.purpose != CyclePurpose::Confirm)
        .collect();
    for (i, a) in own.iter().enumerate() {
        for b in &own[i + 1..] {
            assert!(
                a.parameters != b.parameters || a.cycles.is_empty() || b.cycles.is_empty(),
                "point measured twice: evaluations {} and {}",
                a.evaluation,
                b.evaluation
            );
        }
    }
    assert!(measured_in_second >= 1);
    assert_eq!(engine.status().penalties[0], 10.0f64.powi(outer_max as i32));
}

#[test]
fn averaged_evaluations_run_each_point_several_times() {
    let cell = cell();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.cycles_per_evaluation = 3;
    spec.stop.max_cycles = 60;
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    let perturbation = Perturbation {
        cycle_time_jitter_s: 0.01,
        plc_wait_s: 0.05,
        ..Perturbation::default()
    };
    let mut sim = SimulatedCell::new(
        &cell,
        perturbation,
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        3,
    )
    .unwrap();
    let mut samples = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        samples.push((
            request.evaluation,
            request.sample,
            request.parameters.clone(),
        ));
        engine.record(&sim.run(&request).unwrap()).unwrap();
    }
    for row in engine.history().iter().filter(|r| r.cycle_time_s.is_some()) {
        assert_eq!(row.cycles.len(), 3, "evaluation {}", row.evaluation);
        let own: Vec<_> = samples.iter().filter(|s| s.0 == row.evaluation).collect();
        assert_eq!(own.iter().map(|s| s.1).collect::<Vec<_>>(), vec![0, 1, 2]);
        assert!(own.iter().all(|s| s.2 == row.parameters));
    }
}

#[test]
fn spec_errors_name_the_field() {
    let cell = cell();
    let task = pick_and_place();
    type Change = Box<dyn Fn(&mut SessionSpec)>;
    let cases: Vec<(Change, &str)> = vec![
        (Box::new(|s| s.stop.rho_end = 0.5), "stop.rho_end"),
        (Box::new(|s| s.rho_begin = -1.0), "rho_begin"),
        (Box::new(|s| s.stop.max_cycles = 1), "stop.max_cycles"),
        (
            Box::new(|s| s.cycles_per_evaluation = 0),
            "cycles_per_evaluation",
        ),
        (Box::new(|s| s.sample_period_s = 0.0), "sample_period_s"),
        (
            Box::new(|s| s.penalty.initial_penalty = Some(f64::NAN)),
            "penalty.initial_penalty",
        ),
        (
            Box::new(|s| {
                s.generator = SessionKind::BangZeroBang {
                    min_scale: 1.2,
                    max_scale: Some(1.5),
                }
            }),
            "generator.min_scale",
        ),
        (
            Box::new(|s| {
                s.generator = SessionKind::Spline {
                    solver: Some(BudgetSolver::Spline),
                    knots: 2,
                    grid_points: 100,
                    budget_span: 1.0,
                }
            }),
            "generator.knots",
        ),
        (
            Box::new(|s| {
                s.generator = SessionKind::Spline {
                    solver: Some(BudgetSolver::Convex),
                    knots: 16,
                    grid_points: 5,
                    budget_span: 1.0,
                }
            }),
            "generator.grid_points",
        ),
    ];
    for (change, field) in cases {
        let mut spec = SessionSpec::bang_zero_bang();
        change(&mut spec);
        let err = Engine::new(cell.clone(), &task, spec).err().unwrap();
        assert!(matches!(err, SessionError::InvalidSpec { .. }), "{err}");
        assert_eq!(err.field(), field, "{err}");
    }
    let mut bad = pick_and_place();
    bad.motions[2].start.pop();
    let err = Engine::new(cell.clone(), &bad, SessionSpec::bang_zero_bang())
        .err()
        .unwrap();
    assert_eq!(err.field(), "motions[2].start");
}

#[test]
fn session_spec_reads_its_wire_format_with_defaults() {
    let spec: SessionSpec = serde_json::from_str(
        r#"{"generator": {"kind": "spline", "knots": 12}, "penalty": {"method": "exponential"}}"#,
    )
    .unwrap();
    assert_eq!(
        spec.generator,
        SessionKind::Spline {
            solver: None,
            knots: 12,
            grid_points: 100,
            budget_span: 1.0
        }
    );
    // A stored session without the solver ran the §4.2 spline; a new one is given the
    // default explicitly, so that a later default does not change how it replays.
    assert_eq!(
        spec.clone().with_current_defaults().generator,
        SessionKind::Spline {
            solver: Some(BudgetSolver::Spline),
            knots: 12,
            grid_points: 100,
            budget_span: 1.0
        }
    );
    // Table 5: σ = 50 for the exponential penalty.
    assert_eq!(spec.initial_penalty(), 50.0);
    assert_eq!(SessionSpec::bang_zero_bang().initial_penalty(), 100.0);
    spec.validate().unwrap();
    let unknown = serde_json::from_str::<SessionSpec>(
        r#"{"generator": {"kind": "bang_zero_bang"}, "rho_start": 0.1}"#,
    );
    assert!(unknown.is_err());
}
