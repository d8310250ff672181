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
//! kind in process (engine + simulator), which is the CPU cost per session.

#[path = "../tests/session_support/mod.rs"]
mod session_support;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use cycletune::session::{Engine, SessionKind, SessionSpec};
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
    // The result's true margin to the limit, from the simulated cell's own physics.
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
    let worst_margin = truth
        .iter()
        .zip(&result.max_temperature_c)
        .map(|(t, m)| m - t)
        .fold(f64::INFINITY, f64::min);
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

fn sessions(c: &mut Criterion) {
    report();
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

criterion_group!(benches, sessions);
criterion_main!(benches);
