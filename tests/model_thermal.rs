//! Thermal prediction from traces sampled as a PLC records them (jittered timestamps), against
//! mean squares in closed form; the constraint of eq. (7); errors naming the field.

#![allow(clippy::needless_range_loop)] // index loops mirror the per-point formulas

use cycletune::model::{
    CycleDuty, CycleIntegrals, MAX_DURATION, MAX_MEAN_SQUARE, MAX_SAMPLE_MAGNITUDE, Quadrature,
    SampledTrace, ThermalModel, ThermalPrediction, rx90_axis1_thermal,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Timestamps over [0, duration] with a nominal period and a deterministic ±25 % jitter, the way
/// a PLC's bus cycle drifts.
fn plc_timestamps(duration: f64, period: f64) -> Vec<f64> {
    let n = (duration / period).round() as usize;
    let mut state = 0x2545_f491_4f6c_dd1du64;
    (0..=n)
        .map(|i| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let jitter = (state % 1000) as f64 / 1000.0 - 0.5;
            if i == 0 || i == n {
                i as f64 * duration / n as f64
            } else {
                (i as f64 + 0.5 * jitter) * duration / n as f64
            }
        })
        .collect()
}

fn two_axis_model() -> ThermalModel {
    ThermalModel::new(
        DMatrix::from_row_slice(2, 2, &[0.01, 0.002, 0.001, 0.02]),
        DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.05, 0.4]),
        DVector::from_vec(vec![3.0, 2.0]),
        25.0,
        DVector::from_vec(vec![80.0, 90.0]),
        2,
    )
    .unwrap()
}

/// Axis k moves q = a_k(1 − cos ωt) over one period T = 2π/ω with Γ = J q̈ + F_v q̇:
/// mean Γ² = ½(J a ω²)² + ½(F_v a ω)², mean q̇² = ½(a ω)².
struct Sinusoid {
    amplitude: f64,
    inertia: f64,
    viscous: f64,
}

const AXES: [Sinusoid; 2] = [
    Sinusoid {
        amplitude: 1.2,
        inertia: 3.5,
        viscous: 1.2,
    },
    Sinusoid {
        amplitude: 0.7,
        inertia: 8.0,
        viscous: 2.5,
    },
];

fn sinusoid_trace(period_s: f64, sample_s: f64) -> SampledTrace {
    sinusoid_trace_at(period_s, plc_timestamps(period_s, sample_s))
}

/// [`sinusoid_trace`] sampled at the given timestamps over one period.
fn sinusoid_trace_at(period_s: f64, timestamps: Vec<f64>) -> SampledTrace {
    let omega = 2.0 * std::f64::consts::PI / period_s;
    let torque = AXES
        .iter()
        .map(|a| {
            timestamps
                .iter()
                .map(|t| {
                    a.inertia * a.amplitude * omega * omega * (omega * t).cos()
                        + a.viscous * a.amplitude * omega * (omega * t).sin()
                })
                .collect()
        })
        .collect();
    let velocity = AXES
        .iter()
        .map(|a| {
            timestamps
                .iter()
                .map(|t| a.amplitude * omega * (omega * t).sin())
                .collect()
        })
        .collect();
    SampledTrace {
        timestamps,
        torque,
        velocity,
    }
}

#[test]
fn prediction_from_a_jittered_trace_matches_the_closed_form() {
    let period = 2.0;
    let omega = 2.0 * std::f64::consts::PI / period;
    let mean_i: Vec<f64> = AXES
        .iter()
        .map(|a| {
            0.5 * (a.inertia * a.amplitude * omega * omega).powi(2)
                + 0.5 * (a.viscous * a.amplitude * omega).powi(2)
        })
        .collect();
    let mean_v: Vec<f64> = AXES
        .iter()
        .map(|a| 0.5 * (a.amplitude * omega).powi(2))
        .collect();
    let model = two_axis_model();
    let exact = model.stabilized_temperature(
        &DVector::from_column_slice(&mean_i),
        &DVector::from_column_slice(&mean_v),
    );
    let jittered = sinusoid_trace(period, 0.004);
    let n = (period / 0.004).round() as usize;
    let even = sinusoid_trace_at(
        period,
        (0..=n).map(|i| period * i as f64 / n as f64).collect(),
    );
    let mut errors = Vec::new();
    for rule in [
        Quadrature::Trapezoid,
        Quadrature::LinearInterpolant,
        Quadrature::Simpson,
    ] {
        // Simpson applies to evenly spaced samples only.
        let trace = if rule == Quadrature::Simpson {
            even.clone()
        } else {
            jittered.clone()
        };
        let prediction = model
            .predict(&CycleDuty::Trace {
                trace: trace.clone(),
                quadrature: rule,
            })
            .unwrap();
        let error =
            (DVector::from_vec(prediction.stabilized_temperature_c.clone()) - &exact).amax();
        errors.push(error);
        assert_eq!(prediction.duration, Some(period));
        // Eq. (7): ∫(AΓ² + Bq̇²) − (T_max − γ − T_amb)·t_c = −margin·t_c.
        let constraint = prediction.constraint.clone().unwrap();
        for j in 0..2 {
            assert!((constraint[j] + prediction.margin_k[j] * period).abs() < 1e-9);
            assert!(
                (prediction.margin_k[j]
                    - (model.max_c()[j] - prediction.stabilized_temperature_c[j]))
                    .abs()
                    < 1e-12
            );
        }
        let integrals = trace.integrals(rule).unwrap();
        let direct = model.constraint(
            &DVector::from_vec(integrals.int_sq_torque.clone()),
            &DVector::from_vec(integrals.int_sq_velocity.clone()),
            integrals.duration,
        );
        for j in 0..2 {
            assert!((direct[j] - constraint[j]).abs() < 1e-9 * direct[j].abs().max(1.0));
        }
    }
    // 500 samples of a smooth cycle: second-order rules within 1e-3 K, Simpson far better.
    assert!(errors[0] < 1e-3 && errors[1] < 1e-3, "{errors:?}");
    assert!(errors[2] < 1e-6, "{errors:?}");
}

#[test]
fn mean_squares_and_integrals_give_the_same_prediction() {
    let model = two_axis_model();
    let integrals = CycleIntegrals {
        duration: 4.0,
        int_sq_torque: vec![4000.0, 800.0],
        int_sq_velocity: vec![20.0, 8.0],
    };
    let from_integrals = model.predict(&CycleDuty::Integrals(integrals)).unwrap();
    let from_means = model
        .predict(&CycleDuty::MeanSquares {
            mean_sq_torque: vec![1000.0, 200.0],
            mean_sq_velocity: vec![5.0, 2.0],
            duration: None,
        })
        .unwrap();
    assert_eq!(from_means.constraint, None);
    // By hand, eq. (1): point 0 = 25 + 0.01·1000 + 0.002·200 + 0.5·5 + 0.1·2 + 3 = 41.1 °C.
    assert!((from_means.stabilized_temperature_c[0] - 41.1).abs() < 1e-12);
    assert!(
        (from_means.stabilized_temperature_c[1] - (25.0 + 1.0 + 4.0 + 0.25 + 0.8 + 2.0)).abs()
            < 1e-12
    );
    assert_eq!(
        from_integrals.stabilized_temperature_c,
        from_means.stabilized_temperature_c
    );
    assert!(from_means.within_limits);
    // Point 0 has 38.9 K of margin, point 1 has 56.95 K: point 0 limits.
    assert_eq!(from_means.limiting_point, 0);
}

#[test]
fn rx90_axis_thermal_model_puts_the_papers_motion_near_its_limit() {
    // The documented tuning of the built-in axis: the −2.26 → 2.26 rad motion in 1.38 s with
    // a parabolic velocity q̇ = 6D t(T − t)/T³ has I = J²·12D²/T⁴ + F_v²·6D²/(5T²) + F_s²
    // + 2F_vF_s·D/T and V = 6D²/(5T²); repeated, it should sit within a few kelvin of T_max.
    let (j, fv, fs, d, t) = (3.5f64, 1.2f64, 6.0f64, 4.52f64, 1.38f64);
    let mean_v = 6.0 * d * d / (5.0 * t * t);
    let mean_i =
        j * j * 12.0 * d * d / t.powi(4) + fv * fv * mean_v + fs * fs + 2.0 * fv * fs * d / t;
    let prediction = rx90_axis1_thermal()
        .predict(&CycleDuty::MeanSquares {
            mean_sq_torque: vec![mean_i],
            mean_sq_velocity: vec![mean_v],
            duration: Some(t),
        })
        .unwrap();
    assert!(prediction.margin_k[0].abs() < 3.0, "{prediction:?}");
}

#[test]
fn bad_inputs_name_the_field() {
    let model = two_axis_model();
    let mut trace = sinusoid_trace(1.0, 0.01);
    trace.timestamps[3] = trace.timestamps[2];
    let err = model
        .predict(&CycleDuty::Trace {
            trace,
            quadrature: Quadrature::Simpson,
        })
        .unwrap_err();
    assert_eq!(err.field(), "trace.timestamps[3]");
    let mut trace = sinusoid_trace(1.0, 0.01);
    trace.torque.pop();
    trace.velocity.pop();
    let err = model
        .predict(&CycleDuty::Trace {
            trace,
            quadrature: Quadrature::Simpson,
        })
        .unwrap_err();
    assert_eq!(err.field(), "trace.torque");
    let mut trace = sinusoid_trace(1.0, 0.01);
    trace.velocity[1].truncate(10);
    let err = model
        .predict(&CycleDuty::Trace {
            trace,
            quadrature: Quadrature::Simpson,
        })
        .unwrap_err();
    assert_eq!(err.field(), "trace.velocity[1]");
    let err = model
        .predict(&CycleDuty::MeanSquares {
            mean_sq_torque: vec![1.0, -2.0],
            mean_sq_velocity: vec![1.0, 1.0],
            duration: None,
        })
        .unwrap_err();
    assert_eq!(err.field(), "mean_sq_torque[1]");
    let err = model
        .predict(&CycleDuty::Integrals(CycleIntegrals {
            duration: 0.0,
            int_sq_torque: vec![1.0, 1.0],
            int_sq_velocity: vec![1.0, 1.0],
        }))
        .unwrap_err();
    assert_eq!(err.field(), "duration");
}

#[test]
fn duty_json_uses_plain_arrays() {
    let duty: CycleDuty = serde_json::from_value(serde_json::json!({
        "kind": "trace",
        "trace": {
            "timestamps": [0.0, 0.004, 0.0081, 0.012],
            "torque": [[1.0, 2.0, 2.0, 1.0]],
            "velocity": [[0.0, 0.5, 0.5, 0.0]]
        }
    }))
    .unwrap();
    match duty {
        CycleDuty::Trace { quadrature, .. } => {
            assert_eq!(quadrature, Quadrature::LinearInterpolant)
        }
        other => panic!("{other:?}"),
    }
}

/// A one-axis trace with zero velocity.
fn torque_trace(timestamps: &[f64], torque: &[f64]) -> SampledTrace {
    SampledTrace {
        timestamps: timestamps.to_vec(),
        torque: vec![torque.to_vec()],
        velocity: vec![vec![0.0; timestamps.len()]],
    }
}

fn mean_sq_torque(trace: &SampledTrace, rule: Quadrature) -> f64 {
    trace.integrals(rule).unwrap().mean_sq_torque()[0]
}

#[test]
fn the_issue_examples_are_exact_and_simpson_refuses_them() {
    // A 10 N·m sample then zeros, steps 1, 10, 10 ms: the linear signal is 10(1 − t/1 ms) on
    // the first ms, so ∫x² = 100·0.001/3 and the mean square is (0.1/3)/0.021 = 100/63 N²·m².
    let spike = torque_trace(&[0.0, 0.001, 0.011, 0.021], &[10.0, 0.0, 0.0, 0.0]);
    let got = mean_sq_torque(&spike, Quadrature::default());
    assert!((got - 100.0 / 63.0).abs() < 1e-12, "{got}");
    assert_eq!(
        spike.integrals(Quadrature::Simpson).unwrap_err().field(),
        "quadrature"
    );
    // 1 → 5 in 1e-300 s then 5 → 1 in 1 s: ∫x² = (1 + 5 + 25)/3 over the second interval and
    // a negligible 1e-300·31/3 over the first, so the mean square is 31/3 N²·m².
    let ramp = torque_trace(&[0.0, 1e-300, 1.0], &[1.0, 5.0, 1.0]);
    let got = mean_sq_torque(&ramp, Quadrature::default());
    assert!((got - 31.0 / 3.0).abs() < 1e-12, "{got}");
    assert_eq!(
        ramp.integrals(Quadrature::Simpson).unwrap_err().field(),
        "quadrature"
    );
}

#[test]
fn piecewise_linear_signals_are_integrated_exactly_on_uneven_grids() {
    // x through (0, 2), (0.3, −1), (0.35, 4), (1.2, 4), (1.5, 0), sampled at its corners and at
    // uneven points in between (where it is linear, so the samples add nothing): per segment
    // ∫x² = h(a² + ab + b²)/3, so ∫₀^1.5 x² = 0.3·3/3 + 0.05·13/3 + 0.85·16 + 0.3·16/3.
    let exact = 0.3 + 0.05 * 13.0 / 3.0 + 0.85 * 16.0 + 1.6;
    let corners = [(0.0, 2.0), (0.3, -1.0), (0.35, 4.0), (1.2, 4.0), (1.5, 0.0)];
    let at = |t: f64| {
        let i = corners.windows(2).position(|w| t <= w[1].0).unwrap();
        let ((t0, x0), (t1, x1)) = (corners[i], corners[i + 1]);
        x0 + (x1 - x0) * (t - t0) / (t1 - t0)
    };
    let mut timestamps = vec![0.0, 0.01, 0.17, 0.3, 0.31, 0.35, 0.9, 1.2, 1.2001, 1.5];
    timestamps.sort_by(f64::total_cmp);
    let torque: Vec<f64> = timestamps.iter().map(|t| at(*t)).collect();
    let trace = torque_trace(&timestamps, &torque);
    let integrals = trace.integrals(Quadrature::default()).unwrap();
    assert!(
        (integrals.int_sq_torque[0] - exact).abs() < 1e-12 * exact,
        "{} vs {exact}",
        integrals.int_sq_torque[0]
    );
    assert_eq!(integrals.duration, 1.5);
}

#[test]
fn a_finely_sampled_sine_converges_to_its_mean_square() {
    // x = 3 sin(2πt/T) + 1 over one period: mean x² = 9/2 + 1. On jittered grids the default
    // rule is second order: 8× more samples, about 64× less error.
    let period = 0.8;
    let exact = 4.5 + 1.0;
    let error = |step: f64| {
        let t = plc_timestamps(period, step);
        let x: Vec<f64> = t
            .iter()
            .map(|t| 3.0 * (std::f64::consts::TAU * t / period).sin() + 1.0)
            .collect();
        (mean_sq_torque(&torque_trace(&t, &x), Quadrature::default()) - exact).abs()
    };
    let (coarse, fine) = (error(0.008), error(0.001));
    assert!(fine < 1e-3, "{fine}");
    assert!(coarse / fine > 30.0, "{coarse} {fine}");
}

#[test]
fn implausible_magnitudes_are_refused_by_name() {
    let model = two_axis_model();
    let squares = |torque: f64, velocity: f64, duration: Option<f64>| CycleDuty::MeanSquares {
        mean_sq_torque: vec![torque, 1.0],
        mean_sq_velocity: vec![velocity, 1.0],
        duration,
    };
    let field = |duty: CycleDuty| model.predict(&duty).unwrap_err().field().to_owned();
    assert_eq!(field(squares(1e308, 1.0, None)), "mean_sq_torque[0]");
    assert_eq!(field(squares(1.0, 1e13, None)), "mean_sq_velocity[0]");
    assert_eq!(field(squares(1.0, 1.0, Some(1e308))), "duration");
    assert_eq!(
        field(squares(1.0, 1.0, Some(2.0 * MAX_DURATION))),
        "duration"
    );
    assert!(
        model
            .predict(&squares(
                MAX_MEAN_SQUARE,
                MAX_MEAN_SQUARE,
                Some(MAX_DURATION)
            ))
            .is_ok()
    );
    let trace = |timestamps: Vec<f64>, torque: f64| CycleDuty::Trace {
        trace: SampledTrace {
            torque: vec![vec![torque; timestamps.len()], vec![0.0; timestamps.len()]],
            velocity: vec![vec![0.0; timestamps.len()]; 2],
            timestamps,
        },
        quadrature: Quadrature::default(),
    };
    assert_eq!(field(trace(vec![0.0, 1.0], 1e200)), "trace.torque[0][0]");
    assert_eq!(
        field(trace(vec![0.0, 1.0], -2.0 * MAX_SAMPLE_MAGNITUDE)),
        "trace.torque[0][0]"
    );
    assert_eq!(field(trace(vec![0.0, 1e308], 1.0)), "trace.timestamps[1]");
    assert_eq!(
        field(trace(vec![-1e308, 1e308], 1.0)),
        "trace.timestamps[1]"
    );
    // Absolute PLC clocks are fine as long as the span is plausible.
    assert!(model.predict(&trace(vec![1.7e9, 1.7e9 + 2.0], 1.0)).is_ok());
    assert_eq!(
        field(CycleDuty::Integrals(CycleIntegrals {
            duration: 2.0,
            int_sq_torque: vec![3.0 * MAX_MEAN_SQUARE, 1.0],
            int_sq_velocity: vec![1.0, 1.0],
        })),
        "int_sq_torque[0]"
    );
}

fn all_finite(prediction: &ThermalPrediction) -> bool {
    prediction
        .mean_sq_torque
        .iter()
        .chain(&prediction.mean_sq_velocity)
        .chain(&prediction.stabilized_temperature_c)
        .chain(&prediction.margin_k)
        .chain(prediction.constraint.iter().flatten())
        .chain(prediction.duration.iter())
        .all(|v| v.is_finite())
}

/// Strictly increasing timestamps from steps spread over 12 decades (1 ns to 1 ks).
fn uneven_timestamps() -> impl Strategy<Value = Vec<f64>> {
    (-9.0f64..3.0, prop::collection::vec(-9.0f64..3.0, 1..40)).prop_map(|(start, steps)| {
        let mut t = vec![start.signum() * 10f64.powf(start.abs() - 6.0)];
        for s in steps {
            let next = t[t.len() - 1] + 10f64.powf(s);
            // A 1 ns step lost in the rounding of a large time is no step.
            if next > t[t.len() - 1] {
                t.push(next);
            }
        }
        if t.len() < 2 {
            t.push(t[0] + 1.0);
        }
        t
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("CYCLETUNE_PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
    ))]

    /// On any uneven grid the mean square of the default rule (and of the trapezoid) is never
    /// negative and never above the largest squared sample; Simpson is refused or agrees.
    #[test]
    fn mean_squares_of_uneven_traces_are_never_negative(
        (timestamps, values) in uneven_timestamps().prop_flat_map(|t| {
            let n = t.len();
            (Just(t), prop::collection::vec(-1e6f64..1e6, n))
        })
    ) {
        let trace = torque_trace(&timestamps, &values);
        let largest = values.iter().map(|x| x * x).fold(0.0, f64::max);
        for rule in [Quadrature::LinearInterpolant, Quadrature::Trapezoid, Quadrature::Simpson] {
            match trace.integrals(rule) {
                Ok(integrals) => {
                    let mean = integrals.mean_sq_torque()[0];
                    prop_assert!(mean >= 0.0, "{rule:?}: {mean}");
                    prop_assert!(mean <= largest * (1.0 + 1e-9), "{rule:?}: {mean} > {largest}");
                }
                Err(err) => {
                    prop_assert_eq!(rule, Quadrature::Simpson);
                    prop_assert_eq!(err.field(), "quadrature");
                }
            }
        }
    }

    /// Every accepted duty gives an all-finite prediction.
    #[test]
    fn accepted_duties_give_finite_predictions(
        torque in prop::collection::vec(prop_oneof![Just(0.0), Just(MAX_MEAN_SQUARE), 0.0..1e12], 2),
        velocity in prop::collection::vec(prop_oneof![Just(0.0), Just(MAX_MEAN_SQUARE), 0.0..1e12], 2),
        duration in prop_oneof![Just(MAX_DURATION), Just(1e-300), 1e-6..1e6],
    ) {
        let prediction = two_axis_model()
            .predict(&CycleDuty::MeanSquares {
                mean_sq_torque: torque,
                mean_sq_velocity: velocity,
                duration: Some(duration),
            })
            .unwrap();
        prop_assert!(all_finite(&prediction), "{prediction:?}");
    }
}
