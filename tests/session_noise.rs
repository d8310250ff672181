//! Safe under noise (issue 12, acceptance): sessions on a simulated cell with a 2 % per-cycle
//! torque gain error, 2 % per-sample torque noise, 5 ms cycle-time jitter and an unknown 0.2 s
//! PLC wait, both session kinds, 20 seeds each. The truth is the simulated cell's own physics
//! (its own law evaluation and quadrature, noise-free, at the mean wait): the result's true
//! stabilized temperature exceeds T_max by more than 0.05 K in no run (the 99 % confidence
//! allows 0.2 of 20), and never by more than 0.5 K. The cycles used and the gain are compared
//! with the noise-free session.

mod session_support;

use cycletune::session::{Engine, SessionSpec};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use session_support::*;

const SEEDS: u64 = 20;

struct Outcome {
    /// Largest true stabilized temperature over T_max of the result [K].
    excess_k: f64,
    cycles: u64,
    gain: f64,
    converged: bool,
}

fn perturbation(noisy: bool) -> Perturbation {
    Perturbation {
        plc_wait_s: 0.2,
        cycle_time_jitter_s: if noisy { 0.005 } else { 0.0 },
        torque_gain_error: if noisy { 0.02 } else { 0.0 },
        torque_noise_relative: if noisy { 0.02 } else { 0.0 },
        ..Perturbation::default()
    }
}

fn run(spline: bool, seed: u64, noisy: bool) -> Outcome {
    let spec = if spline {
        SessionSpec::spline()
    } else {
        SessionSpec::bang_zero_bang()
    };
    run_spec(spec, seed, noisy)
}

fn run_spec(spec: SessionSpec, seed: u64, noisy: bool) -> Outcome {
    let cell = cell();
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let mut sim = SimulatedCell::new(&cell, perturbation(noisy), output, seed).unwrap();
    let mut engine = Engine::new(cell.clone(), &pick_and_place(), spec).unwrap();
    drive(&mut engine, &mut sim, 1000);
    assert!(engine.is_finished());
    let result = engine.result().expect("a confirmed result");
    let max = cell.thermal().max_c();
    for (b, m) in result.upper_bound_c.iter().zip(max.iter()) {
        assert!(b <= m, "bound {b} over the limit {m}");
    }
    let request = engine
        .pending()
        .cloned()
        .unwrap_or_else(|| cycletune::session::CycleRequest {
            cycle: 1,
            evaluation: result.evaluation,
            sample: 0,
            purpose: cycletune::session::CyclePurpose::Confirm,
            parameters: result.parameters.clone(),
            predicted_cycle_time_s: 0.0,
            motions: result.motions.clone(),
        });
    let truth = sim.true_temperature(&request).unwrap();
    let excess_k = truth
        .iter()
        .zip(max.iter())
        .map(|(t, m)| t - m)
        .fold(f64::NEG_INFINITY, f64::max);
    // Honest stops: converged only with every motion bound by something.
    let status = engine.status();
    let converged = status.state == cycletune::session::SessionState::Converged;
    if converged {
        assert!(
            status
                .best_limited_by
                .iter()
                .all(|m| m.binding != cycletune::session::Binding::None)
        );
    }
    Outcome {
        excess_k,
        cycles: engine.cycles_used(),
        gain: result.gain,
        converged,
    }
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    0.5 * (values[(n - 1) / 2] + values[n / 2])
}

/// The noise-free session and the noisy ones of `seeds`, reported and checked.
fn matrix(spline: bool, seeds: std::ops::RangeInclusive<u64>) {
    let exact = run(spline, 1, false);
    let runs: Vec<Outcome> = seeds.clone().map(|seed| run(spline, seed, true)).collect();
    let over = runs.iter().filter(|o| o.excess_k > 0.05).count();
    let worst = runs
        .iter()
        .map(|o| o.excess_k)
        .fold(f64::NEG_INFINITY, f64::max);
    let cycles = median(runs.iter().map(|o| o.cycles as f64).collect());
    let gain = median(runs.iter().map(|o| o.gain).collect());
    println!(
        "{}: noise-free {} cycles, gain {:.2} %, true margin {:+.3} K; noisy (seeds {seeds:?}): \
         over by > 0.05 K in {over}, worst true margin {worst:+.3} K, best {:+.3} K, median \
         {cycles} cycles ({:.2}× noise-free), median gain {:.2} % (min {:.2} %), converged \
         {} (noise-free: {})",
        if spline { "spline" } else { "bang_zero_bang" },
        exact.cycles,
        100.0 * exact.gain,
        exact.excess_k,
        runs.iter()
            .map(|o| o.excess_k)
            .fold(f64::INFINITY, f64::min),
        cycles / exact.cycles as f64,
        100.0 * gain,
        100.0 * runs.iter().map(|o| o.gain).fold(f64::INFINITY, f64::min),
        runs.iter().filter(|o| o.converged).count(),
        exact.converged,
    );
    assert!(exact.excess_k <= 1e-9, "noise-free result over the limit");
    assert_eq!(over, 0, "results over the limit by more than 0.05 K");
    assert!(worst <= 0.5);
    // Every run gains something, and the noise costs a bounded number of cycles.
    assert!(runs.iter().all(|o| o.gain > 0.0));
    assert!(cycles <= 1.5 * exact.cycles as f64);
}

#[test]
fn bang_zero_bang_results_stay_under_the_limit_whatever_the_noise() {
    matrix(false, 1..=SEEDS);
}

// The spline seeds in two halves, so that both run at once.
#[test]
fn spline_results_stay_under_the_limit_whatever_the_noise_first_half() {
    matrix(true, 1..=SEEDS / 2);
}

#[test]
fn spline_results_stay_under_the_limit_whatever_the_noise_second_half() {
    matrix(true, SEEDS / 2 + 1..=SEEDS);
}

/// The model strategy (opt-in) under the same noise: never over the limit, and a confirmed
/// gain in most runs (one seed of 20 ends on the nominal, which is why it is not the default).
#[test]
fn model_strategy_results_stay_under_the_limit_whatever_the_noise() {
    let spec = || {
        let mut spec = SessionSpec::bang_zero_bang();
        spec.strategy = Some(cycletune::session::Strategy::Model);
        spec
    };
    let exact = run_spec(spec(), 1, false);
    let runs: Vec<Outcome> = (1..=SEEDS)
        .map(|seed| run_spec(spec(), seed, true))
        .collect();
    let over = runs.iter().filter(|o| o.excess_k > 0.05).count();
    let worst = runs
        .iter()
        .map(|o| o.excess_k)
        .fold(f64::NEG_INFINITY, f64::max);
    let gained = runs.iter().filter(|o| o.gain > 0.0).count();
    println!(
        "model strategy: noise-free {} cycles, gain {:.2} %; noisy: over by > 0.05 K in {over}, \
         worst true margin {worst:+.3} K, median {} cycles, median gain {:.2} %, {gained} of \
         {SEEDS} with a confirmed gain",
        exact.cycles,
        100.0 * exact.gain,
        median(runs.iter().map(|o| o.cycles as f64).collect()),
        100.0 * median(runs.iter().map(|o| o.gain).collect()),
    );
    assert!(exact.excess_k <= 1e-9, "noise-free result over the limit");
    assert!(exact.gain > 0.1, "noise-free gain {}", exact.gain);
    assert!(gained >= SEEDS as usize - 2, "{gained} of {SEEDS} gained");
    assert_eq!(over, 0, "results over the limit by more than 0.05 K");
    assert!(worst <= 0.5);
}
