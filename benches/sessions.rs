//! Sessions on the simulated pick-and-place (4 motions; 12 BANG-zero-BANG parameters or 4
//! thermal budgets), a horizontal three-axis cell whose thermal limits bind.
//!
//! The figure of merit is robot time: the number of measured cycles before the best feasible
//! cycle time comes within 1 % of the session's final one (the paper's Table 6: 600 cycles for
//! the 12-parameter pick-and-place, 400 with a load), printed per session kind over several
//! seeds of a noisy cell (median and worst), with the result's true margin to T_max (the
//! simulated cell's own noise-free physics at the mean wait), per noise setting: the sensor
//! noise of the earlier benches, and a plant's (2 % per-cycle torque gain error, 2 % per-sample
//! torque noise, 5 ms jitter, 0.2 s PLC wait). Criterion then times one whole session of each
//! kind in process (engine + simulator), which is the CPU cost per session, and one
//! BANG-zero-BANG `Engine::record` that completes an evaluation and plans the optimizer's next
//! point, the server's cost of an accepted measurement. `CYCLETUNE_BENCH_TABLES=0` skips the
//! tables (`CYCLETUNE_BENCH_TABLES=0 cargo bench --bench sessions -- record_step`),
//! `CYCLETUNE_BENCH_TABLES=strategies` prints only the strategy table.

#[path = "../tests/session_support/mod.rs"]
mod session_support;

use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use cycletune::cell::{CellSpec, TaskSpec};
use cycletune::demo::{
    pick_and_place as demo_pick_and_place, puma560_cell, puma560_cell_with_payload, rx90_cell,
    simple_task,
};
use cycletune::session::{
    CellModel, Engine, Measurement, SessionKind, SessionPhase, SessionSpec, Strategy,
};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use session_support::{cell, pick_and_place};

const SEEDS: u64 = 5;

fn spec(spline: bool) -> SessionSpec {
    let mut spec = if spline {
        SessionSpec::spline()
    } else {
        SessionSpec::bang_zero_bang()
    };
    spec.stop.cycle_time_noise_s = 2e-3;
    spec.stop.max_cycles = 400;
    spec
}

fn noisy(load_factor: f64, seed: u64, plant: bool) -> SimulatedCell {
    let perturbation = if plant {
        Perturbation {
            load_factor,
            plc_wait_s: 0.2,
            cycle_time_jitter_s: 5e-3,
            torque_gain_error: 0.02,
            torque_noise_relative: 0.02,
            ..Perturbation::default()
        }
    } else {
        Perturbation {
            load_factor,
            extra_dwell_s: vec![0.05, 0.0, 0.05, 0.0],
            plc_wait_s: 0.1,
            cycle_time_jitter_s: 2e-3,
            torque_noise_std: 0.5,
            velocity_noise_std: 0.005,
            ..Perturbation::default()
        }
    };
    SimulatedCell::new(
        &cell(),
        perturbation,
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        seed,
    )
    .unwrap()
}

struct Run {
    cycles_to_one_percent: u64,
    cycles: u64,
    nominal: f64,
    final_time: f64,
    worst_margin_k: f64,
}

fn run(spline: bool, load_factor: f64, seed: u64, plant: bool) -> Run {
    run_with(spec(spline), load_factor, seed, plant)
}

fn run_with(spec: SessionSpec, load_factor: f64, seed: u64, plant: bool) -> Run {
    let mut engine = Engine::new(cell(), &pick_and_place(), spec).unwrap();
    let mut sim = noisy(load_factor, seed, plant);
    // Fastest screened (or confirmed) cycle time after each cycle.
    let mut best_after = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        let m = sim.run(&request).unwrap();
        engine.record(&m).unwrap();
        let status = engine.status();
        let best = status.candidate_cycle_time_s.or(status.best_cycle_time_s);
        best_after.push(best.unwrap_or(f64::INFINITY));
    }
    let result = engine.result().expect("a confirmed result");
    let target = 1.01 * result.cycle_time_s;
    let reached = best_after
        .iter()
        .position(|t| *t <= target)
        .map_or(engine.cycles_used(), |k| k as u64 + 1);
    let worst_margin = true_margin(&sim, &result);
    Run {
        cycles_to_one_percent: reached,
        cycles: engine.cycles_used(),
        nominal: result.nominal_cycle_time_s,
        final_time: result.cycle_time_s,
        worst_margin_k: worst_margin,
    }
}

fn report() {
    println!(
        "\nsimulated pick-and-place, {SEEDS} seeds; paper Table 6: 600 cycles (12 parameters), 400 with load"
    );
    println!(
        "{:<34} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>12}",
        "session", "to 1% med", "to 1% max", "cycles", "nominal", "final", "gain", "true margin K"
    );
    for (name, spline, load, plant) in [
        ("bang_zero_bang (12 p)", false, 1.0, false),
        ("bang_zero_bang, load 1.3", false, 1.3, false),
        ("bang_zero_bang, plant noise", false, 1.0, true),
        ("spline (4 budgets)", true, 1.0, false),
        ("spline, load 1.3", true, 1.3, false),
        ("spline, plant noise", true, 1.0, true),
    ] {
        let mut runs: Vec<Run> = (0..SEEDS)
            .map(|s| run(spline, load, 100 + s, plant))
            .collect();
        runs.sort_by_key(|r| r.cycles_to_one_percent);
        let median = &runs[runs.len() / 2];
        let worst = runs.last().unwrap();
        let cycles = runs.iter().map(|r| r.cycles).max().unwrap();
        let margin = runs
            .iter()
            .map(|r| r.worst_margin_k)
            .fold(f64::INFINITY, f64::min);
        println!(
            "{:<34} {:>9} {:>9} {:>9} {:>8.3}s {:>8.3}s {:>7.1}% {:>12.3}",
            name,
            median.cycles_to_one_percent,
            worst.cycles_to_one_percent,
            cycles,
            median.nominal,
            median.final_time,
            100.0 * (1.0 - median.final_time / median.nominal),
            margin
        );
    }
    // Reference: the same cell without sensor noise or jitter, a fine rho_end and a long cycle
    // budget, to show how far the sessions' own stop (no improvement beyond the noise) is from
    // the optimum more cycles give.
    for (name, spline, budget) in [("bang_zero_bang", false, 1500), ("spline", true, 250)] {
        let mut long = spec(spline);
        long.stop.max_cycles = budget;
        long.stop.patience = Some(budget as usize);
        long.stop.rho_end = 1e-3;
        long.stop.cycle_time_noise_s = 0.0;
        let mut engine = Engine::new(cell(), &pick_and_place(), long).unwrap();
        let mut sim = SimulatedCell::new(
            &cell(),
            Perturbation {
                extra_dwell_s: vec![0.05, 0.0, 0.05, 0.0],
                plc_wait_s: 0.1,
                ..Perturbation::default()
            },
            SimOutput::MeanSquares {
                sample_period_s: 0.004,
            },
            1,
        )
        .unwrap();
        while let Some(request) = engine.pending().cloned() {
            engine.record(&sim.run(&request).unwrap()).unwrap();
        }
        let reference = engine.result().unwrap().cycle_time_s;
        let sessions: Vec<Run> = (0..SEEDS)
            .map(|s| run(spline, 1.0, 100 + s, false))
            .collect();
        let worst = sessions
            .iter()
            .map(|r| r.final_time)
            .fold(f64::NEG_INFINITY, f64::max);
        println!(
            "{name}: noise-free reference after {} cycles {reference:.4} s; noisy sessions end at most {:+.2} % above it",
            engine.cycles_used(),
            100.0 * (worst / reference - 1.0)
        );
    }
    println!();
}

/// One scenario of the strategy table: a task, the model the session is given, and the cell
/// that really runs (the truth), with its perturbation.
struct Scenario {
    name: &'static str,
    task: TaskSpec,
    model: CellModel,
    truth: CellModel,
    perturbation: Perturbation,
}

fn scenarios() -> Vec<Scenario> {
    let wrong = Perturbation {
        friction_factor: 1.2,
        ..Perturbation::default()
    };
    vec![
        Scenario {
            name: "simple task, model exact",
            task: simple_task(0.0),
            model: rx90_cell(),
            truth: rx90_cell(),
            perturbation: Perturbation::default(),
        },
        Scenario {
            name: "simple task, friction +20 %",
            task: simple_task(0.0),
            model: rx90_cell(),
            truth: rx90_cell(),
            perturbation: wrong.clone(),
        },
        Scenario {
            name: "pick-and-place, model exact",
            task: demo_pick_and_place(),
            model: puma560_cell(),
            truth: puma560_cell(),
            perturbation: Perturbation::default(),
        },
        Scenario {
            name: "pick-and-place, 6 kg + friction +20 %",
            task: demo_pick_and_place(),
            model: puma560_cell(),
            truth: puma560_cell_with_payload(6.0),
            perturbation: wrong,
        },
    ]
}

/// Noise of the safe-cycles issue: 2 % per-cycle torque gain error, 5 ms jitter.
fn with_noise(p: &Perturbation) -> Perturbation {
    Perturbation {
        torque_gain_error: 0.02,
        cycle_time_jitter_s: 5e-3,
        ..p.clone()
    }
}

/// Runs one session; per measured cycle the fastest cycle time screened within the limits so
/// far, the result's cycle time and true margin [K], the cycles used.
fn strategy_run(
    s: &Scenario,
    strategy: Strategy,
    perturbation: &Perturbation,
    seed: u64,
    long: bool,
) -> (Vec<f64>, f64, f64, u64) {
    let mut spec = SessionSpec::bang_zero_bang();
    spec.strategy = Some(strategy);
    spec.stop.cycle_time_noise_s = perturbation.cycle_time_jitter_s;
    if long {
        spec.stop.max_cycles = 1500;
        spec.stop.patience = Some(1500);
        spec.stop.rho_end = 1e-4;
    }
    let mut engine = Engine::new(s.model.clone(), &s.task, spec).unwrap();
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let mut sim = SimulatedCell::new(&s.truth, perturbation.clone(), output, seed).unwrap();
    let mut screened = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        engine.record(&sim.run(&request).unwrap()).unwrap();
        let status = engine.status();
        screened.push(status.candidate_cycle_time_s.unwrap_or(f64::INFINITY));
    }
    // A cell whose nominal is over its limit may end with nothing confirmed.
    let Some(result) = engine.result() else {
        return (screened, f64::INFINITY, f64::NAN, engine.cycles_used());
    };
    let margin = true_margin(&sim, &result);
    (screened, result.cycle_time_s, margin, engine.cycles_used())
}

/// The result's smallest true margin to the limit over the points, from the simulated cell's
/// own physics [K].
fn true_margin(sim: &SimulatedCell, result: &cycletune::session::SessionResult) -> f64 {
    let request = cycletune::session::CycleRequest {
        cycle: 1,
        evaluation: result.evaluation,
        sample: 0,
        purpose: cycletune::session::CyclePurpose::Confirm,
        parameters: result.parameters.clone(),
        predicted_cycle_time_s: result.cycle_time_s,
        motions: result.motions.clone(),
    };
    let truth = sim.true_temperature(&request).unwrap();
    truth
        .iter()
        .zip(&result.max_temperature_c)
        .map(|(t, m)| m - t)
        .fold(f64::INFINITY, f64::min)
}

/// Cycles to the first cycle screened within the limits and within `relative` of `optimum`.
fn cycles_to(screened: &[f64], optimum: f64, relative: f64) -> Option<usize> {
    screened
        .iter()
        .position(|t| *t <= optimum * (1.0 + relative))
        .map(|k| k + 1)
}

fn show(counts: &[Option<usize>]) -> String {
    let mut known: Vec<usize> = counts.iter().flatten().copied().collect();
    known.sort_unstable();
    if known.len() < counts.len() {
        return match known.get(known.len() / 2) {
            Some(m) if known.len() * 2 > counts.len() => format!("{m} / never"),
            _ => "never".into(),
        };
    }
    format!("{} / {}", known[known.len() / 2], known[known.len() - 1])
}

/// The strategy table of the fewer-cycles issue: cycles to the first cycle screened within
/// the limits within 0.5 % and 0.15 % of the cell's own optimum (the fastest result of long
/// noise-free runs of both strategies), median / worst over seeds, on the demo's simple task
/// and pick-and-place (12 BANG-zero-BANG parameters).
fn strategy_table() {
    println!(
        "\nstrategies (BANG-zero-BANG): cycles to the first cycle within 0.5 % / 0.15 % of the cell's optimum, median / worst"
    );
    println!(
        "{:<40} {:<16} {:>14} {:>14} {:>8} {:>10} {:>9}",
        "scenario", "strategy", "to 0.5 %", "to 0.15 %", "cycles", "result", "margin K"
    );
    for s in scenarios() {
        let optimum = [Strategy::Model, Strategy::DerivativeFree]
            .into_iter()
            .map(|st| strategy_run(&s, st, &s.perturbation, 1, true).1)
            .fold(f64::INFINITY, f64::min);
        for (noise, seeds) in [(false, 1u64), (true, SEEDS)] {
            let perturbation = if noise {
                with_noise(&s.perturbation)
            } else {
                s.perturbation.clone()
            };
            for st in [Strategy::Model, Strategy::DerivativeFree] {
                let runs: Vec<_> = (0..seeds)
                    .map(|k| strategy_run(&s, st, &perturbation, 100 + k, false))
                    .collect();
                let to = |r: f64| -> Vec<Option<usize>> {
                    runs.iter()
                        .map(|run| cycles_to(&run.0, optimum, r))
                        .collect()
                };
                let cycles = runs.iter().map(|r| r.3).max().unwrap();
                let worst_result = runs.iter().map(|r| r.1).fold(0.0, f64::max);
                let margin = runs.iter().map(|r| r.2).fold(f64::INFINITY, f64::min);
                println!(
                    "{:<40} {:<16} {:>14} {:>14} {:>8} {:>+9.3}% {:>9.3}",
                    format!("{}{}", s.name, if noise { ", noisy" } else { "" }),
                    format!("{st:?}"),
                    show(&to(5e-3)),
                    show(&to(1.5e-3)),
                    cycles,
                    100.0 * (worst_result / optimum - 1.0),
                    margin
                );
            }
        }
    }
    println!();
}

fn sessions(c: &mut Criterion) {
    match std::env::var("CYCLETUNE_BENCH_TABLES").as_deref() {
        Ok("0") => {}
        Ok("strategies") => strategy_table(),
        _ => {
            report();
            strategy_table();
        }
    }
    let mut group = c.benchmark_group("session_to_end");
    group.sample_size(10);
    for (name, spline) in [("bang_zero_bang_12", false), ("spline_4", true)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut spec = spec(spline);
                if let SessionKind::Spline { knots, .. } = &mut spec.generator {
                    *knots = 16;
                }
                let mut engine = Engine::new(cell(), &pick_and_place(), spec).unwrap();
                let mut sim = noisy(1.0, 7, false);
                while let Some(request) = engine.pending().cloned() {
                    engine.record(&sim.run(&request).unwrap()).unwrap();
                }
                black_box(engine.result())
            })
        });
    }
    group.finish();
}

/// The cell of `cycletune loadtest`: six independent axes, two thermal points.
fn loadtest_cell() -> CellModel {
    let axes: Vec<serde_json::Value> = (0..6)
        .map(|k| {
            serde_json::json!({"inertia": 2.0 + k as f64, "viscous": 1.0 + 0.2 * k as f64,
                "coulomb": 2.0, "limits": {"position_min": -3.0, "position_max": 3.0,
                "velocity": 4.0, "acceleration": 15.0, "torque": 1000.0}})
        })
        .collect();
    let row = |scale: f64| -> Vec<f64> { (0..6).map(|k| scale / (1.0 + k as f64)).collect() };
    let spec: CellSpec = serde_json::from_value(serde_json::json!({
        "name": "loadtest",
        "robot": {"kind": "independent_axes", "axes": axes},
        "thermal": {"a": [row(2.0e-3), row(1.0e-3)], "b": [row(0.5), row(1.0)],
            "gamma": [3.0, 3.0], "ambient_temperature_c": 25.0,
            "max_temperature_c": [45.0, 45.0]}
    }))
    .unwrap();
    CellModel::from_spec(&spec).unwrap()
}

/// The task of `cycletune loadtest`: out to a pose and back, with dwells.
fn loadtest_task() -> TaskSpec {
    let there: Vec<f64> = (0..6).map(|k| 1.2 - 0.3 * k as f64).collect();
    let home = vec![0.0; 6];
    let nominal = serde_json::json!(
        {"acceleration_pct": 50.0, "velocity_pct": 60.0, "deceleration_pct": 50.0});
    serde_json::from_value(serde_json::json!({
        "name": "loadtest",
        "motions": [
            {"start": home, "end": there, "dwell_s": 0.2, "nominal": nominal},
            {"start": there, "end": home, "dwell_s": 0.2, "nominal": nominal}
        ]
    }))
    .unwrap()
}

/// A session's log up to its `skip`-th measurement in the optimize phase that completes an
/// evaluation and asks for a new point: the log before it, and that measurement.
fn record_step_log(
    cell: &CellModel,
    task: &TaskSpec,
    spec: &SessionSpec,
    skip: usize,
) -> (Vec<Measurement>, Measurement) {
    let mut engine = Engine::new(cell.clone(), task, spec.clone()).unwrap();
    let mut sim = SimulatedCell::gateway(cell, 3).unwrap();
    let mut log = Vec::new();
    let mut seen = 0;
    while let Some(request) = engine.pending().cloned() {
        let m = sim.run(&request).unwrap();
        let optimizing = engine.status().phase == SessionPhase::Optimize;
        let outcome = engine.record(&m).unwrap();
        let next = engine.pending().map(|p| p.evaluation);
        if optimizing && outcome.evaluation_complete && next > Some(outcome.evaluation) {
            if seen == skip {
                return (log, m);
            }
            seen += 1;
        }
        log.push(m);
    }
    panic!("the session ended before {skip} optimizer steps");
}

/// One `Engine::record` of a BANG-zero-BANG session that completes an evaluation and plans the
/// next point (the engine replayed to just before it, untimed).
fn record_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("record_step");
    let cases = [
        (
            "loadtest cell, 6 axes, 2 motions",
            loadtest_cell(),
            loadtest_task(),
        ),
        (
            "pick-and-place, 3 axes, 4 motions",
            cell(),
            pick_and_place(),
        ),
        (
            "Puma 560 pick-and-place, 6 axes, 4 motions",
            puma560_cell(),
            demo_pick_and_place(),
        ),
    ];
    for (name, model, task) in cases {
        // Long sessions, as `cycletune loadtest` starts them (within the history bound).
        let mut spec = SessionSpec::bang_zero_bang();
        spec.stop.max_cycles = 20_000;
        spec.stop.rho_end = 1e-6;
        let (log, step) = record_step_log(&model, &task, &spec, 5);
        group.bench_function(BenchmarkId::new("bang_zero_bang", name), |b| {
            b.iter_batched(
                || Engine::replay(model.clone(), &task, spec.clone(), &log).unwrap(),
                |mut engine| {
                    black_box(engine.record(black_box(&step)).unwrap());
                    engine
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, sessions, record_step);
criterion_main!(benches);
