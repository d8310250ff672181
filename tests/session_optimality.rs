//! How close a noise-free session ends to the true optimum of the simple task (the Rx90-like
//! axis 1 from −2.26 to +2.26 rad and back), and in how many measured cycles (honest stops:
//! the BANG-zero-BANG result within 0.15 % of the best BANG-zero-BANG cycle, the spline result
//! within 0.1 % of the optimal cycle in at most 30 cycles).
//!
//! The truths are computed here, apart from the service's generators: the best BANG-zero-BANG
//! cycle from the closed-form integrals of a trapezoidal velocity profile, searched over
//! acceleration, velocity and deceleration within the joint limits; the optimal cycle from the
//! §4.1 analytic optimum of one motion at the budget that keeps it alone at the limit (the two
//! motions mirror each other, so the symmetric split of the budget is optimal).

use cycletune::demo::{rx90_cell, simple_task};
use cycletune::model::{rx90_axis1, rx90_axis1_thermal};
use cycletune::session::{Engine, SessionSpec, StopReason, Strategy};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};

const AMPLITUDE_RAD: f64 = 2.26;

/// Rx90 axis 1 (J, F_v, F_s), its thermal point (A, B, headroom) and limits.
struct Axis {
    j: f64,
    fv: f64,
    fs: f64,
    a: f64,
    b: f64,
    headroom: f64,
    v_max: f64,
    acc_max: f64,
    torque_max: f64,
}

fn axis() -> Axis {
    let robot = rx90_axis1();
    let m = &robot.axis_models()[0];
    let thermal = rx90_axis1_thermal();
    Axis {
        j: m.inertia,
        fv: m.viscous,
        fs: m.coulomb,
        a: thermal.torque_resistance()[(0, 0)],
        b: thermal.velocity_resistance()[(0, 0)],
        headroom: thermal.headroom()[0],
        v_max: m.limits.velocity,
        acc_max: m.limits.acceleration,
        torque_max: m.limits.torque,
    }
}

/// ∫₀ᵗ (c₀ + c₁ s)² ds.
fn square_integral(c0: f64, c1: f64, t: f64) -> f64 {
    c0 * c0 * t + c0 * c1 * t * t + c1 * c1 * t * t * t / 3.0
}

/// Duration [s], heating excess ∫(AΓ² + Bq̇²)dt − headroom·t_f [K·s] and peak torque [N·m] of a
/// trapezoidal (or triangular) move of length `d` with acceleration, velocity, deceleration.
fn trapezoid(x: &Axis, d: f64, acc: f64, v: f64, dec: f64) -> (f64, f64, f64) {
    let v = v.min((2.0 * d * acc * dec / (acc + dec)).sqrt());
    let (t1, t3) = (v / acc, v / dec);
    let tc = (d - v * v / (2.0 * acc) - v * v / (2.0 * dec)).max(0.0) / v;
    let torque = square_integral(x.j * acc + x.fs, x.fv * acc, t1)
        + (x.fv * v + x.fs).powi(2) * tc
        + square_integral(-x.j * dec + x.fs + x.fv * v, -x.fv * dec, t3);
    let velocity = acc * acc * t1.powi(3) / 3.0 + v * v * tc + v.powi(3) / (3.0 * dec);
    let tf = t1 + tc + t3;
    let peak = (x.j * acc + x.fs + x.fv * v).max((-x.j * dec + x.fs + x.fv * v).abs());
    (tf, x.a * torque + x.b * velocity - x.headroom * tf, peak)
}

/// The shortest trapezoidal move within the joint limits and the thermal budget 0, by a grid
/// over velocity and deceleration refined three times, the largest admissible acceleration found
/// by bisection (the excess grows with the acceleration) [s].
fn best_trapezoid(x: &Axis, d: f64) -> f64 {
    let admissible = |acc: f64, v: f64, dec: f64| {
        let (tf, excess, peak) = trapezoid(x, d, acc, v, dec);
        (excess <= 0.0 && peak <= x.torque_max).then_some(tf)
    };
    let fastest_at = |v: f64, dec: f64| -> Option<f64> {
        let low = 0.05 * x.acc_max;
        if let Some(tf) = admissible(x.acc_max, v, dec) {
            return Some(tf);
        }
        admissible(low, v, dec)?;
        let (mut lo, mut hi) = (low, x.acc_max);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if admissible(mid, v, dec).is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        admissible(lo, v, dec)
    };
    let (mut v_range, mut dec_range) = ((0.05 * x.v_max, x.v_max), (0.05 * x.acc_max, x.acc_max));
    let mut best = f64::INFINITY;
    for _ in 0..4 {
        let n = 120;
        let (mut best_v, mut best_dec) = (v_range.0, dec_range.0);
        for i in 0..=n {
            let v = v_range.0 + (v_range.1 - v_range.0) * i as f64 / n as f64;
            for k in 0..=n {
                let dec = dec_range.0 + (dec_range.1 - dec_range.0) * k as f64 / n as f64;
                if let Some(tf) = fastest_at(v, dec)
                    && tf < best
                {
                    (best, best_v, best_dec) = (tf, v, dec);
                }
            }
        }
        let (hv, hd) = (
            2.0 * (v_range.1 - v_range.0) / n as f64,
            2.0 * (dec_range.1 - dec_range.0) / n as f64,
        );
        v_range = (
            (best_v - hv).max(0.05 * x.v_max),
            (best_v + hv).min(x.v_max),
        );
        dec_range = (
            (best_dec - hd).max(0.05 * x.acc_max),
            (best_dec + hd).min(x.acc_max),
        );
    }
    best
}

fn exact_cell() -> SimulatedCell {
    SimulatedCell::new(
        &rx90_cell(),
        Perturbation::default(),
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        1,
    )
    .unwrap()
}

/// Runs a session to its end; the confirmed best cycle time after each measured cycle.
fn run(spec: SessionSpec) -> (Engine, Vec<f64>) {
    let mut engine = Engine::new(rx90_cell(), &simple_task(0.0), spec).unwrap();
    let mut cell = exact_cell();
    let mut best_after = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        engine.record(&cell.run(&request).unwrap()).unwrap();
        best_after.push(engine.status().best_cycle_time_s.unwrap_or(f64::INFINITY));
    }
    (engine, best_after)
}

fn cycles_within(best_after: &[f64], reference: f64, relative: f64) -> Option<usize> {
    best_after
        .iter()
        .position(|t| *t <= reference * (1.0 + relative))
        .map(|k| k + 1)
}

#[test]
fn the_closed_form_trapezoid_matches_a_known_case() {
    // Friction-free, inertia-only axis, symmetric triangle: t_f = 2√(d/a).
    let x = Axis {
        j: 2.0,
        fv: 0.0,
        fs: 0.0,
        a: 1.0,
        b: 0.0,
        headroom: 1e9,
        v_max: 1e9,
        acc_max: 4.0,
        torque_max: 1e9,
    };
    let (tf, excess, peak) = trapezoid(&x, 1.0, 4.0, 1e9, 4.0);
    assert!((tf - 1.0).abs() < 1e-12, "{tf}");
    // ∫Γ² = (J a)² t_f = 64.
    assert!((excess + 1e9 * tf - 64.0).abs() < 1e-6, "{excess}");
    assert_eq!(peak, 8.0);
}

/// Cycles to the first cycle screened within the limits within `relative` of `reference`.
fn screened_within(engine: &Engine, reference: f64, relative: f64) -> Option<usize> {
    let mut cycles = 0;
    for row in engine.history() {
        cycles += row.cycles.len();
        if row.feasible
            && row
                .cycle_time_s
                .is_some_and(|t| t <= reference * (1.0 + relative))
        {
            return Some(cycles);
        }
    }
    None
}

#[test]
fn the_model_strategy_lands_on_the_best_bang_zero_bang_cycle_in_a_few_cycles() {
    let x = axis();
    let best = 2.0 * best_trapezoid(&x, 2.0 * AMPLITUDE_RAD);
    let mut spec = SessionSpec::bang_zero_bang();
    spec.strategy = Some(Strategy::Model);
    let (engine, best_after) = run(spec);
    let result = engine.result().unwrap();
    let status = engine.status();
    println!(
        "bang-zero-bang, model strategy: best cycle {best:.6} s; session {:.6} s ({:+.4} %) \
         after {} cycles, {:?}/{:?}; first screened within 0.5 % at cycle {:?}; confirmed \
         within 0.15 % at {:?}",
        result.cycle_time_s,
        100.0 * (result.cycle_time_s / best - 1.0),
        engine.cycles_used(),
        status.state,
        status.stop_reason,
        screened_within(&engine, best, 5e-3),
        cycles_within(&best_after, best, 1.5e-3),
    );
    // Never faster than the optimum (that would mean a violated limit), at most 0.15 % slower.
    assert!(result.cycle_time_s >= best * (1.0 - 1e-6));
    assert!(result.cycle_time_s <= best * 1.0015);
    // The nominal's three cycles, then the model's optimum: within 0.5 % on cycle 4.
    assert!(screened_within(&engine, best, 5e-3).is_some_and(|k| k <= 5));
    assert!(
        engine.cycles_used() <= 12,
        "{} cycles",
        engine.cycles_used()
    );
    assert_eq!(status.strategy, Strategy::Model);
    assert_eq!(status.stop_reason, Some(StopReason::Converged));
}

#[test]
fn the_model_strategy_finds_the_best_cycle_of_a_cell_with_more_friction_than_modelled() {
    // The cell's viscous and Coulomb friction are 20 % above the model's: its own best
    // BANG-zero-BANG cycle, from the same closed form with its friction, is faster than what
    // the model's optimum corrected by a constant would reach (that ended at +0.24 % after 51
    // cycles): the measured torque heating scales the model's.
    let mut x = axis();
    x.fv *= 1.2;
    x.fs *= 1.2;
    let best = 2.0 * best_trapezoid(&x, 2.0 * AMPLITUDE_RAD);
    let mut spec = SessionSpec::bang_zero_bang();
    spec.strategy = Some(Strategy::Model);
    let mut engine = Engine::new(rx90_cell(), &simple_task(0.0), spec).unwrap();
    let perturbation = Perturbation {
        friction_factor: 1.2,
        ..Perturbation::default()
    };
    let output = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let mut cell = SimulatedCell::new(&rx90_cell(), perturbation, output, 1).unwrap();
    while let Some(request) = engine.pending().cloned() {
        engine.record(&cell.run(&request).unwrap()).unwrap();
    }
    let result = engine.result().unwrap();
    let status = engine.status();
    println!(
        "friction +20 %, model strategy: the cell's best cycle {best:.6} s; session {:.6} s \
         ({:+.4} %) after {} cycles, {:?}; first screened within 0.5 % at cycle {:?}",
        result.cycle_time_s,
        100.0 * (result.cycle_time_s / best - 1.0),
        engine.cycles_used(),
        status.stop_reason,
        screened_within(&engine, best, 5e-3),
    );
    assert!(result.cycle_time_s >= best * (1.0 - 1e-6));
    assert!(result.cycle_time_s <= best * 1.0015);
    assert!(screened_within(&engine, best, 5e-3).is_some_and(|k| k <= 8));
    assert!(
        engine.cycles_used() <= 15,
        "{} cycles",
        engine.cycles_used()
    );
    assert_eq!(status.strategy, Strategy::Model);
    assert_eq!(status.stop_reason, Some(StopReason::Converged));
}

#[test]
fn the_derivative_free_strategy_ends_within_0_15_percent_of_the_best_bang_zero_bang_cycle() {
    let x = axis();
    let best = 2.0 * best_trapezoid(&x, 2.0 * AMPLITUDE_RAD);
    let (engine, best_after) = run(SessionSpec::bang_zero_bang());
    let result = engine.result().unwrap();
    println!(
        "bang-zero-bang, derivative-free: {:.6} s ({:+.4} %) after {} cycles {:?}; within \
         0.5 % at {:?}, 0.15 % at {:?}",
        result.cycle_time_s,
        100.0 * (result.cycle_time_s / best - 1.0),
        engine.cycles_used(),
        engine.status().stop_reason,
        cycles_within(&best_after, best, 5e-3),
        cycles_within(&best_after, best, 1.5e-3),
    );
    assert_eq!(engine.status().strategy, Strategy::DerivativeFree);
    // Never faster than the optimum (a violated limit), and, once the cell's model has refined
    // the search's result near the limits, at most 0.15 % slower (issue: honest stops).
    assert!(result.cycle_time_s >= best * (1.0 - 1e-6));
    assert!(
        result.cycle_time_s <= best * 1.0015,
        "{:+.4} %",
        100.0 * (result.cycle_time_s / best - 1.0)
    );
    assert_eq!(engine.status().stop_reason, Some(StopReason::Converged));
    let message = engine.status().message.unwrap_or_default();
    println!("{message}");
    assert!(
        message.ends_with(&format!(
            "; the cell's model, corrected by the cycles measured near it, refined it to {:.4} s",
            result.cycle_time_s
        )),
        "{message}"
    );
}

#[test]
fn spline_session_ends_near_the_optimal_cycle() {
    budget_session_ends_near_the_optimal_cycle("spline", SessionSpec::spline());
}

#[test]
fn convex_session_ends_near_the_optimal_cycle() {
    budget_session_ends_near_the_optimal_cycle("convex", SessionSpec::convex());
}

/// A budget session on the exact cell: never faster than the §4.1 optimum (it would break the
/// thermal limit), within 0.1 % of it, in at most 30 cycles.
fn budget_session_ends_near_the_optimal_cycle(name: &str, spec: SessionSpec) {
    let (engine, best_after) = run(spec);
    let result = engine.result().unwrap();
    let status = engine.status();
    let optimum = optimal_cycle();
    println!(
        "{name}: optimal cycle {optimum:.6} s; session {:.6} s ({:+.4} %) after {} cycles, \
         {:?}/{:?}; within 0.5 % at {:?}, 0.1 % at {:?}",
        result.cycle_time_s,
        100.0 * (result.cycle_time_s / optimum - 1.0),
        engine.cycles_used(),
        status.state,
        status.stop_reason,
        cycles_within(&best_after, optimum, 5e-3),
        cycles_within(&best_after, optimum, 1e-3),
    );
    assert!(result.cycle_time_s >= optimum * (1.0 - 1e-6));
    assert!(result.cycle_time_s <= optimum * 1.001);
    assert!(
        engine.cycles_used() <= 30,
        "{} cycles",
        engine.cycles_used()
    );
}

/// Twice the §4.1 analytic optimum of one motion at budget 0 [s].
fn optimal_cycle() -> f64 {
    use cycletune::model::{IndependentAxes, LinearPath, ReducedPath};
    use nalgebra::DVector;
    let robot = IndependentAxes::new(rx90_axis1().axis_models().to_vec()).unwrap();
    let path = LinearPath::new(
        DVector::from_element(1, -AMPLITUDE_RAD),
        DVector::from_element(1, AMPLITUDE_RAD),
    )
    .unwrap();
    let dynamics = ReducedPath::new(robot, path).unwrap();
    let profile = cycletune::profile::analytic_optimum(
        &dynamics,
        &rx90_axis1_thermal(),
        0.0,
        &[rx90_axis1().axis_models()[0].limits.clone()],
    )
    .unwrap();
    2.0 * profile.duration()
}
