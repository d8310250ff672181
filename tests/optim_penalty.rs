//! Penalty and augmented-Lagrangian runs on constrained problems with known optima, the box
//! transformation, averaging of noisy cycles and replay of a constrained run.
//!
//! Problems: HS21, HS22, HS35, HS43 (Rosen–Suzuki) from W. Hock and K. Schittkowski, "Test
//! Examples for Nonlinear Programming Codes", Lecture Notes in Economics and Mathematical
//! Systems 187, Springer 1981, with their published solutions and, for HS22 and HS43, the KKT
//! multipliers computed by hand from ∇f + Σ λ_i ∇c_i = 0 at the published solution.

use cycletune::optim::{
    BoxTransform, ConstrainedAsk, ConstrainedOptimizer, ConstrainedOutcome, ConstrainedSettings,
    ConstrainedStatus, Evaluation, NewuoaSettings, PenaltyMethod,
};

fn solve(
    p0: &[f64],
    settings: ConstrainedSettings,
    mut f: impl FnMut(&[f64]) -> Evaluation,
) -> ConstrainedOutcome {
    let mut run = ConstrainedOptimizer::new(p0, settings.clone()).unwrap();
    loop {
        match run.ask() {
            ConstrainedAsk::Evaluate(q) => {
                if let Some(b) = &settings.bounds {
                    for (i, x) in q.point.iter().enumerate() {
                        assert!(
                            *x >= b.lower()[i] && *x <= b.upper()[i],
                            "point {:?} leaves the box",
                            q.point
                        );
                    }
                }
                run.tell(q.seq, f(&q.point)).unwrap()
            }
            ConstrainedAsk::Done(o) => return o,
        }
    }
}

fn al_settings(constraints: usize, rho_begin: f64) -> ConstrainedSettings {
    ConstrainedSettings {
        method: PenaltyMethod::AugmentedLagrangian,
        constraints,
        newuoa: NewuoaSettings {
            rho_begin,
            rho_end: 1e-8,
            max_evaluations: 5000,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// HS22: min (x1−2)² + (x2−1)² s.t. x1 + x2 ≤ 2, x1² ≤ x2; x* = (1, 1), f* = 1, λ* = (2/3, 2/3).
fn hs22(x: &[f64]) -> Evaluation {
    Evaluation {
        objective: (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
        constraints: vec![x[0] + x[1] - 2.0, x[0] * x[0] - x[1]],
    }
}

/// HS43 (Rosen–Suzuki): x* = (0, 1, 2, −1), f* = −44, λ* = (1, 0, 2).
fn hs43(x: &[f64]) -> Evaluation {
    let (x1, x2, x3, x4) = (x[0], x[1], x[2], x[3]);
    Evaluation {
        objective: x1 * x1 + x2 * x2 + 2.0 * x3 * x3 + x4 * x4 - 5.0 * x1 - 5.0 * x2 - 21.0 * x3
            + 7.0 * x4,
        constraints: vec![
            x1 * x1 + x2 * x2 + x3 * x3 + x4 * x4 + x1 - x2 + x3 - x4 - 8.0,
            x1 * x1 + 2.0 * x2 * x2 + x3 * x3 + 2.0 * x4 * x4 - x1 - x4 - 10.0,
            2.0 * x1 * x1 + x2 * x2 + x3 * x3 + 2.0 * x1 - x2 - x4 - 5.0,
        ],
    }
}

/// HS35: min 9 − 8x1 − 6x2 − 4x3 + 2x1² + 2x2² + x3² + 2x1x2 + 2x1x3 s.t. x1 + x2 + 2x3 ≤ 3,
/// x ≥ 0; x* = (4/3, 7/9, 4/9), f* = 1/9.
fn hs35(x: &[f64]) -> Evaluation {
    let (x1, x2, x3) = (x[0], x[1], x[2]);
    Evaluation {
        objective: 9.0 - 8.0 * x1 - 6.0 * x2 - 4.0 * x3
            + 2.0 * x1 * x1
            + 2.0 * x2 * x2
            + x3 * x3
            + 2.0 * x1 * x2
            + 2.0 * x1 * x3,
        constraints: vec![x1 + x2 + 2.0 * x3 - 3.0],
    }
}

/// HS21: min 0.01x1² + x2² − 100 s.t. 10x1 − x2 ≥ 10, 2 ≤ x1 ≤ 50, −50 ≤ x2 ≤ 50;
/// x* = (2, 0) on the bound x1 = 2, f* = −99.96, the general constraint inactive.
fn hs21(x: &[f64]) -> Evaluation {
    Evaluation {
        objective: 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0,
        constraints: vec![10.0 - 10.0 * x[0] + x[1]],
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

fn report(name: &str, out: &ConstrainedOutcome) {
    eprintln!(
        "{name}: {:?}, {} cycles, {} outer iterations, violation {:.1e}, objective {:.10}, λ {:?}",
        out.status,
        out.cycles,
        out.outer_iterations,
        out.max_violation,
        out.objective.unwrap_or(f64::NAN),
        out.multipliers
    );
}

#[test]
fn augmented_lagrangian_solves_hs22_with_its_multipliers() {
    let out = solve(&[2.0, 2.0], al_settings(2, 0.1), hs22);
    report("HS22", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged);
    assert!(out.max_violation <= 1e-6);
    assert!(max_abs_diff(&out.point, &[1.0, 1.0]) < 1e-5);
    assert!((out.objective.unwrap() - 1.0).abs() < 1e-5);
    // Textbook signs: λ ≥ 0 for c ≤ 0, converging to the KKT multipliers.
    assert!(max_abs_diff(&out.multipliers, &[2.0 / 3.0, 2.0 / 3.0]) < 1e-3);
}

#[test]
fn augmented_lagrangian_solves_rosen_suzuki_hs43() {
    let out = solve(&[0.0; 4], al_settings(3, 0.5), hs43);
    report("HS43", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged);
    assert!(out.max_violation <= 1e-6);
    assert!(max_abs_diff(&out.point, &[0.0, 1.0, 2.0, -1.0]) < 1e-4);
    assert!((out.objective.unwrap() + 44.0).abs() < 1e-4);
    assert!(max_abs_diff(&out.multipliers, &[1.0, 0.0, 2.0]) < 1e-2);
}

#[test]
fn augmented_lagrangian_with_bounds_solves_hs35_and_hs21() {
    let mut s = al_settings(1, 0.1);
    s.bounds = Some(BoxTransform::new(vec![0.0; 3], vec![10.0; 3]).unwrap());
    let out = solve(&[0.5; 3], s, hs35);
    report("HS35", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged);
    assert!(out.max_violation <= 1e-6);
    assert!(max_abs_diff(&out.point, &[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0]) < 1e-4);
    assert!((out.objective.unwrap() - 1.0 / 9.0).abs() < 1e-6);

    let mut s = al_settings(1, 0.1);
    s.bounds = Some(BoxTransform::new(vec![2.0, -50.0], vec![50.0, 50.0]).unwrap());
    let out = solve(&[10.0, 5.0], s, hs21);
    report("HS21", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged);
    assert!(max_abs_diff(&out.point, &[2.0, 0.0]) < 1e-4);
    assert!((out.objective.unwrap() + 99.96).abs() < 1e-6);
}

#[test]
fn courant_sequence_reaches_the_tolerance() {
    let settings = ConstrainedSettings {
        method: PenaltyMethod::Courant,
        default_penalty: 1.0,
        feasibility_tolerance: 1e-4,
        ..al_settings(2, 0.1)
    };
    let out = solve(&[2.0, 2.0], settings, hs22);
    report("HS22 Courant", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged);
    assert!(out.max_violation <= 1e-4);
    // Courant's minimizer violates by about λ*/(2σ): σ had to grow to at least 10³.
    assert!(out.penalties[0] >= 1e3);
    assert!(max_abs_diff(&out.point, &[1.0, 1.0]) < 1e-3);
}

/// Exponential penalty (43) with the multiplier updates σ ← σ exp(c̃): min x1 + x2² s.t.
/// x1 ≥ 1 has x* = (1, 0), λ* = 1 (in units of c/s: s·λ*). With fixed σ the minimizer of (43)
/// would be x1 = 1 + s ln(σ/s), feasible but conservative, as §6.3 observes.
#[test]
fn exponential_multiplier_method_reaches_the_constrained_optimum() {
    let (sigma, scale) = (50.0, 0.01);
    let settings = ConstrainedSettings {
        method: PenaltyMethod::Exponential,
        constraint_scale: vec![scale],
        penalty_initial: vec![sigma],
        ..al_settings(1, 0.1)
    };
    let out = solve(&[2.0, 0.5], settings, |x| Evaluation {
        objective: x[0] + x[1] * x[1],
        constraints: vec![1.0 - x[0]],
    });
    report("exponential", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged, "{:?}", out.kkt);
    assert!(
        max_abs_diff(&out.point, &[1.0, 0.0]) < 1e-4,
        "{:?}",
        out.point
    );
    let kkt = out.kkt.unwrap();
    assert!(kkt.certified);
    // Multiplier of c̃ = c/s: s·λ* = 0.01.
    assert!(
        (kkt.multipliers[0] - scale).abs() < 1e-3 * scale + 1e-6,
        "{kkt:?}"
    );
}

/// The textbook problem min x1 + x2 s.t. x1² + x2² ≤ 2: x* = (−1, −1), λ* = 1/2
/// (∇f = (1, 1) = −λ*·2x*). A method reports `Converged` only where it is: within 1e-3 of x*.
fn circle(x: &[f64]) -> Evaluation {
    Evaluation {
        objective: x[0] + x[1],
        constraints: vec![x[0] * x[0] + x[1] * x[1] - 2.0],
    }
}

fn distance_to_circle_optimum(point: &[f64]) -> f64 {
    ((point[0] + 1.0).powi(2) + (point[1] + 1.0).powi(2)).sqrt()
}

#[test]
fn no_penalty_method_claims_convergence_away_from_the_optimum() {
    for (method, sigma) in [
        (PenaltyMethod::ExactL1, 2.0),
        (PenaltyMethod::ExactL1, 5.0),
        (PenaltyMethod::ExactL1, 50.0),
        (PenaltyMethod::Exponential, 50.0),
        (PenaltyMethod::Exponential, 5.0),
        (PenaltyMethod::Courant, 1.0),
        (PenaltyMethod::Courant, 50.0),
        (PenaltyMethod::AugmentedLagrangian, 1.0),
        (PenaltyMethod::AugmentedLagrangian, 100.0),
    ] {
        for start in [[0.0, 0.0], [0.5, -0.3], [-2.0, 1.0]] {
            let settings = ConstrainedSettings {
                method,
                default_penalty: sigma,
                feasibility_tolerance: 1e-6,
                ..al_settings(1, 0.1)
            };
            let out = solve(&start, settings, circle);
            let distance = distance_to_circle_optimum(&out.point);
            eprintln!(
                "{method:?} σ {sigma} from {start:?}: {:?}, {} cycles, {:.3e} from x*, kkt {:?}",
                out.status, out.cycles, distance, out.kkt
            );
            match out.status {
                ConstrainedStatus::Converged => {
                    assert!(distance < 1e-3, "{method:?} claims {:?}", out.point);
                    assert!(out.max_violation <= 1e-6);
                    // Courant and the augmented Lagrangian certify by their outer sequence
                    // (σ → ∞, or multipliers settled), the others by a KKT estimate.
                    if let Some(kkt) = &out.kkt {
                        assert!((kkt.multipliers[0] - 0.5).abs() < 1e-2, "{kkt:?}");
                    }
                    if method == PenaltyMethod::AugmentedLagrangian {
                        assert!(
                            (out.multipliers[0] - 0.5).abs() < 1e-2,
                            "{:?}",
                            out.multipliers
                        );
                    }
                }
                ConstrainedStatus::NotCertified(_)
                | ConstrainedStatus::Infeasible
                | ConstrainedStatus::OuterIterationsExhausted
                | ConstrainedStatus::BudgetExhausted => {}
                other => panic!("{method:?}: unexpected {other:?}"),
            }
        }
    }
}

/// The exponential multiplier method solves the textbook problem and comes within 1e-4 of
/// HS22's x* = (1, 1).
#[test]
fn exponential_multiplier_method_solves_the_circle_and_hs22() {
    let settings = ConstrainedSettings {
        method: PenaltyMethod::Exponential,
        default_penalty: 50.0,
        ..al_settings(1, 0.1)
    };
    let out = solve(&[0.0, 0.0], settings, circle);
    report("circle exponential", &out);
    assert_eq!(out.status, ConstrainedStatus::Converged, "{:?}", out.kkt);
    assert!(
        distance_to_circle_optimum(&out.point) < 1e-4,
        "{:?}",
        out.point
    );
    let settings = ConstrainedSettings {
        method: PenaltyMethod::Exponential,
        default_penalty: 50.0,
        ..al_settings(2, 0.1)
    };
    let out = solve(&[2.0, 2.0], settings, hs22);
    report("HS22 exponential", &out);
    // Two active constraints: the multiplier method converges linearly and may use up its 30
    // outer iterations just short of the certificate; it must then say so.
    assert!(
        matches!(
            out.status,
            ConstrainedStatus::Converged | ConstrainedStatus::OuterIterationsExhausted
        ),
        "{:?}",
        out.status
    );
    assert!(
        max_abs_diff(&out.point, &[1.0, 1.0]) < 1e-4,
        "{:?}",
        out.point
    );
}

/// Exact L1 penalty (44): with σ above the largest multiplier the penalty minimizer is the
/// constrained optimum itself.
#[test]
fn exact_l1_penalty_is_exact_for_large_sigma() {
    let settings = ConstrainedSettings {
        method: PenaltyMethod::ExactL1,
        default_penalty: 5.0,
        feasibility_tolerance: 1e-4,
        ..al_settings(2, 0.1)
    };
    let out = solve(&[2.0, 2.0], settings, hs22);
    report("HS22 L1", &out);
    assert!(
        max_abs_diff(&out.point, &[1.0, 1.0]) < 1e-3,
        "{:?}",
        out.point
    );
    assert!(out.max_violation <= 1e-4);
}

/// Seeded random boxes and linear objectives pushing out of them: no asked point leaves the
/// box and the minimizer is the vertex the objective points at.
#[test]
fn no_asked_point_leaves_the_box() {
    let cases: usize = std::env::var("CYCLETUNE_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8);
    let mut state = 12345u64;
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..cases {
        let n = 2 + (unit() * 4.0) as usize;
        // An acceleration-like parameter: 10 % to 150 % of a nominal value.
        let nominal: Vec<f64> = (0..n).map(|_| 0.5 + 10.0 * unit()).collect();
        let lower: Vec<f64> = nominal.iter().map(|v| 0.1 * v).collect();
        let upper: Vec<f64> = nominal.iter().map(|v| 1.5 * v).collect();
        let weights: Vec<f64> = (0..n).map(|_| unit() * 2.0 - 1.0).collect();
        let settings = ConstrainedSettings {
            constraints: 0,
            bounds: Some(BoxTransform::new(lower.clone(), upper.clone()).unwrap()),
            newuoa: NewuoaSettings {
                rho_begin: 0.3,
                rho_end: 1e-7,
                max_evaluations: 3000,
                ..Default::default()
            },
            ..Default::default()
        };
        let w = weights.clone();
        let out = solve(&nominal, settings, move |x| Evaluation {
            objective: x.iter().zip(&w).map(|(a, b)| a * b).sum(),
            constraints: vec![],
        });
        for i in 0..n {
            let vertex = if weights[i] > 0.0 { lower[i] } else { upper[i] };
            assert!(
                (out.point[i] - vertex).abs() <= 1e-6 * nominal[i],
                "{:?} vs vertex {i} {vertex}",
                out.point
            );
        }
    }
}

/// Noisy cycle times averaged over k = 4 cycles: the pooled noise estimate finds the noise,
/// the run stops on it and lands near the optimum.
#[test]
fn averaging_and_noise_estimate() {
    let noise = 1e-3;
    let mut state = 777u64;
    let mut unit = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut settings = al_settings(2, 0.1);
    settings.samples_per_point = 4;
    settings.feasibility_tolerance = 1e-2;
    let mut run = ConstrainedOptimizer::new(&[2.0, 2.0], settings).unwrap();
    let out = loop {
        match run.ask() {
            ConstrainedAsk::Evaluate(q) => {
                let mut e = hs22(&q.point);
                e.objective += (unit() - 0.5) * noise * 12f64.sqrt();
                run.tell(q.seq, e).unwrap();
            }
            ConstrainedAsk::Done(o) => break o,
        }
    };
    report("HS22 noisy", &out);
    assert_eq!(out.cycles, 4 * out.points);
    let estimate = run.noise_std();
    let expected = noise / 2.0;
    assert!(
        estimate > 0.5 * expected && estimate < 2.0 * expected,
        "estimate {estimate} vs {expected}"
    );
    assert!(
        max_abs_diff(&out.point, &[1.0, 1.0]) < 0.05,
        "{:?}",
        out.point
    );
    assert!(out.cycles < 4000, "{} cycles", out.cycles);
}

/// A constrained run replayed from its log, with a serde round trip mid-run and an aborted
/// cycle, asks for the very same cycles bit for bit.
#[test]
fn constrained_replay_is_bit_for_bit_across_serde() {
    let settings = al_settings(3, 0.5);
    let mut run = ConstrainedOptimizer::new(&[0.0; 4], settings.clone()).unwrap();
    let mut log: Vec<(u64, Vec<f64>, Option<Evaluation>)> = Vec::new();
    while let ConstrainedAsk::Evaluate(q) = run.ask() {
        if log.len() == 40 {
            run.tell_failed(q.seq).unwrap();
            log.push((q.seq, q.point, None));
        } else {
            let e = hs43(&q.point);
            run.tell(q.seq, e.clone()).unwrap();
            log.push((q.seq, q.point, Some(e)));
        }
    }
    let final_outcome = run.ask();
    for split in [1usize, 41, log.len() / 2, log.len() - 2] {
        let mut replay = ConstrainedOptimizer::new(&[0.0; 4], settings.clone()).unwrap();
        for (i, (seq, point, e)) in log.iter().enumerate() {
            if i == split {
                let json = serde_json::to_string(&replay).unwrap();
                replay = serde_json::from_str(&json).unwrap();
            }
            let ConstrainedAsk::Evaluate(q) = replay.ask() else {
                panic!("ended early at {i}")
            };
            assert_eq!(q.seq, *seq);
            assert!(
                q.point
                    .iter()
                    .zip(point)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            );
            match e {
                Some(e) => replay.tell(q.seq, e.clone()).unwrap(),
                None => replay.tell_failed(q.seq).unwrap(),
            }
        }
        assert_eq!(replay.ask(), final_outcome);
    }
    // Stale and repeated numbers are rejected.
    let mut fresh = ConstrainedOptimizer::new(&[0.0; 4], settings).unwrap();
    let ConstrainedAsk::Evaluate(q) = fresh.ask() else {
        panic!()
    };
    assert!(fresh.tell(q.seq + 1, hs43(&q.point)).is_err());
    fresh.tell(q.seq, hs43(&q.point)).unwrap();
    assert!(fresh.tell(q.seq, hs43(&q.point)).is_err());
    assert!(
        fresh
            .tell(
                q.seq + 1,
                Evaluation {
                    objective: 1.0,
                    constraints: vec![0.0]
                }
            )
            .is_err(),
        "wrong constraint count"
    );
}

/// The first cycle runs the start point (the nominal settings) exactly, box or no box.
#[test]
fn first_cycle_is_the_start_point_bit_for_bit() {
    let p0 = [0.3, 1.0, 1.1];
    let settings = ConstrainedSettings {
        constraints: 1,
        bounds: Some(BoxTransform::new(vec![0.1; 3], vec![1.5; 3]).unwrap()),
        ..Default::default()
    };
    let run = ConstrainedOptimizer::new(&p0, settings).unwrap();
    let ConstrainedAsk::Evaluate(q) = run.ask() else {
        panic!()
    };
    assert_eq!(q.point, p0);
    assert_eq!(q.sample, 0);
}

#[test]
fn invalid_settings_are_errors_naming_the_field() {
    let bad = |s: ConstrainedSettings| ConstrainedOptimizer::new(&[1.0, 1.0], s).unwrap_err();
    let base = ConstrainedSettings {
        constraints: 2,
        ..Default::default()
    };
    let e = bad(ConstrainedSettings {
        penalty_initial: vec![1.0],
        ..base.clone()
    });
    assert!(e.to_string().contains("penalty_initial"), "{e}");
    let e = bad(ConstrainedSettings {
        constraint_scale: vec![1.0, 0.0],
        ..base.clone()
    });
    assert!(e.to_string().contains("constraint_scale"), "{e}");
    let e = bad(ConstrainedSettings {
        samples_per_point: 0,
        ..base.clone()
    });
    assert!(e.to_string().contains("samples_per_point"), "{e}");
    let mut s = base.clone();
    s.newuoa.rho_end = 1.0;
    assert!(bad(s).to_string().contains("rho_end"));
    let mut s = base;
    s.newuoa.interpolation_points = Some(3);
    assert!(bad(s).to_string().contains("interpolation_points"));
}
