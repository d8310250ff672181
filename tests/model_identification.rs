//! Thermal identification (§2.2) on synthetic runs drawn from a known model with Gaussian
//! noise: recovery of A, B, γ, coverage of the 95 % intervals at the nominal rate, the
//! non-negative fit against its KKT conditions, and clear errors for designs that cannot
//! identify the model.

#![allow(clippy::needless_range_loop)] // index loops mirror the per-point formulas

use cycletune::model::{
    CalibrationRun, CycleDuty, IdentificationOptions, identify_thermal_model, student_t_quantile,
};
use nalgebra::{DMatrix, DVector};

/// Seeded test inputs from cycletune's own SplitMix64, with Box–Muller normals.
struct Rng(cycletune::sim::SplitMix64);

impl Rng {
    fn new(seed: u64) -> Self {
        Self(cycletune::sim::SplitMix64::new(seed))
    }

    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn normal(&mut self) -> f64 {
        let u1 = self.uniform(f64::MIN_POSITIVE, 1.0);
        let u2 = self.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Ground truth: 2 points × 2 axes, in the ranges of a real robot.
struct Truth {
    a: [[f64; 2]; 2],
    b: [[f64; 2]; 2],
    gamma: [f64; 2],
}

const TRUTH: Truth = Truth {
    a: [[0.01, 0.002], [0.001, 0.02]],
    b: [[0.5, 0.1], [0.05, 0.4]],
    gamma: [3.0, 2.0],
};

fn synthetic_runs(rng: &mut Rng, count: usize, noise_k: f64, truth: &Truth) -> Vec<CalibrationRun> {
    (0..count)
        .map(|_| {
            let i = [rng.uniform(100.0, 2500.0), rng.uniform(50.0, 1500.0)];
            let v = [rng.uniform(0.5, 20.0), rng.uniform(0.5, 25.0)];
            let ambient = rng.uniform(18.0, 28.0);
            let temps = (0..2)
                .map(|j| {
                    ambient
                        + truth.a[j][0] * i[0]
                        + truth.a[j][1] * i[1]
                        + truth.b[j][0] * v[0]
                        + truth.b[j][1] * v[1]
                        + truth.gamma[j]
                        + noise_k * rng.normal()
                })
                .collect();
            CalibrationRun {
                mean_sq_torque: i.to_vec(),
                mean_sq_velocity: v.to_vec(),
                ambient_temperature_c: ambient,
                stabilized_temperature_c: temps,
            }
        })
        .collect()
}

/// (name, true value) of every parameter, in the fit's naming.
fn truth_table(truth: &Truth) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for j in 0..2 {
        for k in 0..2 {
            out.push((format!("a[{j}][{k}]"), truth.a[j][k]));
            out.push((format!("b[{j}][{k}]"), truth.b[j][k]));
        }
        out.push((format!("gamma[{j}]"), truth.gamma[j]));
    }
    out
}

fn estimate(fit: &cycletune::model::ThermalFit, name: &str) -> cycletune::model::Estimate {
    let index = |s: &str| s.parse::<usize>().unwrap();
    let inner = name.trim_end_matches(']');
    if let Some(rest) = inner.strip_prefix("gamma[") {
        return fit.gamma[index(rest)];
    }
    let (matrix, rest) = inner.split_at(1);
    let (j, k) = rest.trim_start_matches('[').split_once("][").unwrap();
    let rows = if matrix == "a" { &fit.a } else { &fit.b };
    rows[index(j)][index(k)]
}

#[test]
fn student_quantiles_match_published_tables() {
    // NIST/SEMATECH e-Handbook of Statistical Methods, §1.3.6.7.2, critical values of t.
    for (p, dof, expected) in [
        (0.975, 1, 12.706),
        (0.975, 3, 3.182),
        (0.975, 10, 2.228),
        (0.975, 30, 2.042),
        (0.975, 100, 1.984),
        (0.995, 4, 4.604),
        (0.95, 7, 1.895),
    ] {
        let got = student_t_quantile(p, dof);
        assert!(
            (got - expected).abs() < 6e-4,
            "t({p}, {dof}) = {got}, table {expected}"
        );
    }
}

#[test]
fn recovers_known_parameters_from_noisy_runs() {
    let mut rng = Rng::new(11);
    let runs = synthetic_runs(&mut rng, 100, 0.3, &TRUTH);
    let fit = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap();
    assert_eq!(fit.degrees_of_freedom, 95);
    for (name, value) in truth_table(&TRUTH) {
        let e = estimate(&fit, &name);
        assert!(
            (e.value - value).abs() < 4.0 * e.std_error,
            "{name}: {} ± {} vs {value}",
            e.value,
            e.std_error
        );
        // 100 runs pin every parameter to a few percent, as in the paper's Fig. 1.
        assert!(
            (e.value - value).abs() < 0.1 * value,
            "{name}: {} vs {value}",
            e.value
        );
    }
    for s in &fit.residual_std_k {
        assert!((s - 0.3).abs() < 0.1, "residual std {s} vs noise 0.3");
    }
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
    assert!(fit.mean_relative_error < 0.05);
    // The fitted model predicts a run it has seen within the noise.
    let model = fit
        .thermal_model(runs[0].ambient_temperature_c, &[90.0, 90.0])
        .unwrap();
    let prediction = model
        .predict(&CycleDuty::MeanSquares {
            mean_sq_torque: runs[0].mean_sq_torque.clone(),
            mean_sq_velocity: runs[0].mean_sq_velocity.clone(),
            duration: None,
        })
        .unwrap();
    for j in 0..2 {
        assert!(
            (prediction.stabilized_temperature_c[j] - runs[0].stabilized_temperature_c[j]).abs()
                < 1.5
        );
    }
}

#[test]
fn intervals_cover_the_truth_at_the_nominal_rate() {
    // Few runs (8 for 5 parameters: 3 degrees of freedom) make the Student quantile 3.18
    // instead of the normal 1.96: intervals built with the wrong quantile would cover ~86 %.
    let seeds: u64 = std::env::var("CYCLETUNE_COVERAGE_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200);
    let table = truth_table(&TRUTH);
    let mut covered = vec![0u64; table.len()];
    for seed in 0..seeds {
        let mut rng = Rng::new(1000 + seed);
        let runs = synthetic_runs(&mut rng, 8, 0.5, &TRUTH);
        let fit = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap();
        for (c, (name, value)) in table.iter().enumerate() {
            if estimate(&fit, name).contains(*value) {
                covered[c] += 1;
            }
        }
    }
    // Each count is Binomial(seeds, 0.95): mean 0.95 n, sd √(0.0475 n); allow 4.5 sd.
    let n = seeds as f64;
    let tolerance = 4.5 * (0.0475 * n).sqrt();
    for (c, (name, _)) in table.iter().enumerate() {
        let count = covered[c] as f64;
        assert!(
            (count - 0.95 * n).abs() <= tolerance,
            "{name}: covered {count} of {n}, expected {} ± {tolerance}",
            0.95 * n
        );
    }
    let pooled = covered.iter().sum::<u64>() as f64 / (n * table.len() as f64);
    assert!((pooled - 0.95).abs() < 0.02, "pooled coverage {pooled}");
}

#[test]
fn warnings_flag_exactly_the_intervals_that_contain_zero() {
    // Point 1 does not feel axis 0's velocity at all (B_10 = 0): its interval should straddle 0.
    let truth = Truth {
        b: [[0.5, 0.1], [0.0, 0.4]],
        ..TRUTH
    };
    let mut rng = Rng::new(21);
    let runs = synthetic_runs(&mut rng, 30, 0.5, &truth);
    let fit = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap();
    let flagged: Vec<&str> = fit.warnings.iter().map(|w| w.parameter.as_str()).collect();
    for (name, _) in truth_table(&truth) {
        assert_eq!(
            flagged.contains(&name.as_str()),
            estimate(&fit, &name).contains(0.0),
            "{name}"
        );
    }
    assert!(flagged.contains(&"b[1][0]"), "{flagged:?}");
}

#[test]
fn non_negative_fit_satisfies_the_kkt_conditions() {
    // With B_10 = 0 and noise, the free estimate is negative for some seeds; the constrained
    // one must then be the least squares with that term removed, and pushing the term up must
    // not lower the residual (gradient ≥ 0 at the bound).
    let truth = Truth {
        b: [[0.5, 0.1], [0.0, 0.4]],
        ..TRUTH
    };
    let mut checked = 0;
    for seed in 0..40 {
        let mut rng = Rng::new(500 + seed);
        let runs = synthetic_runs(&mut rng, 20, 0.5, &truth);
        let free = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap();
        let options = IdentificationOptions {
            non_negative_resistances: true,
            ..IdentificationOptions::default()
        };
        let bounded = identify_thermal_model(&runs, &options).unwrap();
        for row in bounded.a.iter().chain(&bounded.b) {
            assert!(row.iter().all(|e| e.value >= 0.0));
        }
        if free.b[1][0].value >= 0.0 {
            // Free optimum already feasible: both fits agree.
            assert!(
                (free.b[1][0].value - bounded.b[1][0].value).abs()
                    < 1e-6 * (1.0 + free.b[1][0].value.abs())
            );
            continue;
        }
        assert_eq!(bounded.b[1][0].value, 0.0);
        assert!(bounded.at_bound.contains(&"b[1][0]".to_string()));
        // Reference: least squares of point 1 without the V_0 column (columns I0, I1, V1, 1).
        let m = runs.len();
        let design = DMatrix::from_fn(m, 4, |r, c| match c {
            0 => runs[r].mean_sq_torque[0],
            1 => runs[r].mean_sq_torque[1],
            2 => runs[r].mean_sq_velocity[1],
            _ => 1.0,
        });
        let y = DVector::from_fn(m, |r, _| {
            runs[r].stabilized_temperature_c[1] - runs[r].ambient_temperature_c
        });
        let reference = (design.transpose() * &design)
            .lu()
            .solve(&(design.transpose() * &y))
            .unwrap();
        let got = [
            bounded.a[1][0].value,
            bounded.a[1][1].value,
            bounded.b[1][1].value,
            bounded.gamma[1].value,
        ];
        for c in 0..4 {
            assert!(
                (got[c] - reference[c]).abs() < 1e-5 * reference[c].abs().max(1e-2),
                "seed {seed} column {c}: {} vs {}",
                got[c],
                reference[c]
            );
        }
        // KKT: the residual's gradient along the bounded column points into the feasible side.
        let residual = &y - &design * &reference;
        let v0 = DVector::from_fn(m, |r, _| runs[r].mean_sq_velocity[0]);
        assert!(v0.dot(&residual) <= 0.0);
        checked += 1;
    }
    assert!(checked >= 3, "only {checked} seeds exercised the bound");
}

#[test]
fn too_few_or_dependent_runs_say_how_many_are_needed() {
    let mut rng = Rng::new(31);
    let runs = synthetic_runs(&mut rng, 5, 0.1, &TRUTH);
    let err = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap_err();
    assert_eq!(err.field(), "runs");
    assert!(err.to_string().contains("at least 6 runs"), "{err}");

    // Velocity always proportional to torque on each axis: B and A cannot be separated.
    let mut runs = synthetic_runs(&mut rng, 12, 0.1, &TRUTH);
    for run in &mut runs {
        run.mean_sq_velocity = run.mean_sq_torque.iter().map(|i| 0.01 * i).collect();
    }
    let err = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap_err();
    assert_eq!(err.field(), "runs");
    assert!(err.to_string().contains("span only 3 of the 5"), "{err}");

    let mut runs = synthetic_runs(&mut rng, 12, 0.1, &TRUTH);
    runs[4].stabilized_temperature_c.pop();
    let err = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap_err();
    assert_eq!(err.field(), "runs[4].stabilized_temperature_c");
    runs[4].stabilized_temperature_c.push(f64::NAN);
    let err = identify_thermal_model(&runs, &IdentificationOptions::default()).unwrap_err();
    assert_eq!(err.field(), "runs[4].stabilized_temperature_c[1]");
    let options = IdentificationOptions {
        confidence: 1.5,
        ..IdentificationOptions::default()
    };
    let runs = synthetic_runs(&mut rng, 12, 0.1, &TRUTH);
    assert_eq!(
        identify_thermal_model(&runs, &options).unwrap_err().field(),
        "confidence"
    );
}
