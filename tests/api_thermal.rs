//! Thermal identification and prediction over HTTP (§2): fits against a known model, apply or
//! not, bad inputs that write nothing, and predictions checked against eq. (1) by hand.

mod common;

use common::{TestServer, assert_problem, with, without};
use reqwest::Method;
use serde_json::{Value, json};

/// The true model of the test cell: 2 points × 2 axes, values in the ranges of a real robot.
const A: [[f64; 2]; 2] = [[2.0e-3, 4.0e-4], [3.0e-4, 1.5e-3]];
const B: [[f64; 2]; 2] = [[0.6, 0.1], [0.05, 0.8]];
const GAMMA: [f64; 2] = [3.0, 1.5];
const MAX_C: [f64; 2] = [95.0, 85.0];

fn two_axis_cell() -> Value {
    let axis = |inertia: f64| {
        json!({"inertia": inertia, "viscous": 1.5, "coulomb": 5.0,
               "limits": {"position_min": -2.8, "position_max": 2.8, "velocity": 4.0,
                          "acceleration": 20.0, "torque": 200.0}})
    };
    json!({
        "name": "two-axis",
        "robot": {"kind": "independent_axes", "axes": [axis(6.0), axis(3.5)]},
        "thermal": {"a": [[1e-3, 1e-3], [1e-3, 1e-3]], "b": [[0.5, 0.5], [0.5, 0.5]],
                    "gamma": [2.0, 2.0], "ambient_temperature_c": 22.0,
                    "max_temperature_c": MAX_C},
    })
}

/// Deterministic values in [0, 1): a 64-bit LCG (Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Stabilized temperature of point j from eq. (1) with the true model [°C].
fn truth(j: usize, ambient: f64, torque: &[f64; 2], velocity: &[f64; 2]) -> f64 {
    ambient
        + (0..2)
            .map(|k| A[j][k] * torque[k] + B[j][k] * velocity[k])
            .sum::<f64>()
        + GAMMA[j]
}

/// `count` runs with spread-out mean squares, measured with noise of ±`noise` K.
fn runs(count: usize, noise: f64, seed: u64) -> Vec<Value> {
    let mut random = Lcg(seed);
    (0..count)
        .map(|_| {
            let torque = [
                200.0 + 2800.0 * random.next(),
                100.0 + 1900.0 * random.next(),
            ];
            let velocity = [1.0 + 9.0 * random.next(), 0.5 + 7.5 * random.next()];
            let ambient = 20.0 + 8.0 * random.next();
            let measured: Vec<f64> = (0..2)
                .map(|j| {
                    truth(j, ambient, &torque, &velocity) + noise * (2.0 * random.next() - 1.0)
                })
                .collect();
            json!({"mean_sq_torque": torque, "mean_sq_velocity": velocity,
                   "ambient_temperature_c": ambient, "stabilized_temperature_c": measured})
        })
        .collect()
}

fn estimates(fit: &Value) -> Vec<(String, Value, f64)> {
    let mut all = Vec::new();
    for j in 0..2 {
        for k in 0..2 {
            all.push((format!("a[{j}][{k}]"), fit["a"][j][k].clone(), A[j][k]));
            all.push((format!("b[{j}][{k}]"), fit["b"][j][k].clone(), B[j][k]));
        }
        all.push((format!("gamma[{j}]"), fit["gamma"][j].clone(), GAMMA[j]));
    }
    all
}

#[tokio::test]
async fn identification_recovers_a_known_model_and_applies_it_on_request() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &two_axis_cell()).await;
    let url = format!("/v1/cells/{}/thermal-identification", cell["cell_id"]);
    let body = json!({"runs": runs(40, 0.05, 7)});
    let before = server.snapshot().await;

    let fit = server.json(Method::POST, &url, &body).await;
    assert_eq!(fit.status, 200, "{}", fit.text);
    assert_eq!(fit.json["applied"], false);
    assert_eq!(
        server.snapshot().await,
        before,
        "apply=false writes nothing"
    );
    assert_eq!(fit.json["degrees_of_freedom"], 40 - 5);
    assert_eq!(fit.json["confidence"], 0.95);
    for (name, estimate, true_value) in estimates(&fit.json) {
        let (lower, upper) = (
            estimate["lower"].as_f64().unwrap(),
            estimate["upper"].as_f64().unwrap(),
        );
        assert!(
            lower <= true_value && true_value <= upper,
            "{name}: {true_value} not in [{lower}, {upper}]"
        );
        // An interval containing zero, and only such one, is warned about.
        let warned = fit.json["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|warning| warning["parameter"] == name.as_str());
        assert_eq!(warned, lower <= 0.0 && 0.0 <= upper, "{name}");
    }
    // Noise of ±0.05 K on rises of 5–50 K: predictions within a fraction of a percent.
    let error = fit.json["mean_relative_error"].as_f64().unwrap();
    assert!(error < 5e-3, "{error}");
    // The model the cell would get keeps its ambient and maximum temperatures.
    assert_eq!(fit.json["thermal"]["max_temperature_c"], json!(MAX_C));
    assert_eq!(fit.json["thermal"]["ambient_temperature_c"], 22.0);

    // A higher confidence widens every interval by the ratio of the Student quantiles.
    let wide = server
        .json(
            Method::POST,
            &url,
            &with(body.clone(), "/confidence", json!(0.99)),
        )
        .await;
    assert_eq!(wide.status, 200, "{}", wide.text);
    let ratio =
        wide.json["t_quantile"].as_f64().unwrap() / fit.json["t_quantile"].as_f64().unwrap();
    assert!(ratio > 1.0);
    for ((name, narrow, _), (_, broad, _)) in estimates(&fit.json).iter().zip(estimates(&wide.json))
    {
        let width = |e: &Value| e["upper"].as_f64().unwrap() - e["lower"].as_f64().unwrap();
        assert!(
            (width(&broad) / width(narrow) - ratio).abs() < 1e-9,
            "{name}"
        );
    }

    // Non-negative resistances: the unconstrained fit is already non-negative, so it is the
    // constrained optimum too (KKT) and no parameter sits at its bound.
    let bounded = server
        .json(
            Method::POST,
            &url,
            &with(body.clone(), "/non_negative_resistances", json!(true)),
        )
        .await;
    assert_eq!(bounded.status, 200, "{}", bounded.text);
    assert_eq!(bounded.json["at_bound"], json!([]));
    for ((name, free, _), (_, constrained, _)) in
        estimates(&fit.json).iter().zip(estimates(&bounded.json))
    {
        let (free, constrained) = (f64_of(&free["value"]), f64_of(&constrained["value"]));
        assert!(
            (free - constrained).abs() <= 1e-6 * free.abs().max(1e-3),
            "{name}: {free} vs {constrained}"
        );
    }

    let applied = server
        .json(Method::POST, &format!("{url}?apply=true"), &body)
        .await;
    assert_eq!(applied.status, 200, "{}", applied.text);
    assert_eq!(applied.json["applied"], true);
    let stored = server.get(&format!("/v1/cells/{}", cell["cell_id"])).await;
    assert_eq!(stored.json["thermal"], applied.json["thermal"]);
    assert_ne!(stored.json["thermal"], cell["thermal"]);
    assert_eq!(stored.json["robot"], cell["robot"]);
    for j in 0..2 {
        assert_eq!(
            stored.json["thermal"]["gamma"][j], applied.json["gamma"][j]["value"],
            "gamma[{j}] stored is the estimate"
        );
    }
    server.stop().await;
}

#[tokio::test]
async fn bad_calibration_runs_name_the_field_and_write_nothing() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &two_axis_cell()).await;
    let url = format!("/v1/cells/{}/thermal-identification", cell["cell_id"]);
    let good = json!({"runs": runs(12, 0.05, 11)});
    let before = server.snapshot().await;
    // Every run moves axis 1 exactly twice as hard as axis 0: I_1 = 2·I_0, V_1 = 2·V_0.
    let dependent: Vec<Value> = runs(12, 0.05, 13)
        .into_iter()
        .map(|run| {
            let torque = run["mean_sq_torque"][0].as_f64().unwrap();
            let velocity = run["mean_sq_velocity"][0].as_f64().unwrap();
            let run = with(run, "/mean_sq_torque/1", json!(2.0 * torque));
            with(run, "/mean_sq_velocity/1", json!(2.0 * velocity))
        })
        .collect();
    let cases: Vec<(&str, Value, &str, &str)> = vec![
        (
            "wrong axis count",
            with(good.clone(), "/runs/3/mean_sq_torque", json!([1000.0])),
            "runs[3].mean_sq_torque",
            "2 axes",
        ),
        (
            "wrong point count",
            with(
                good.clone(),
                "/runs/5/stabilized_temperature_c",
                json!([50.0]),
            ),
            "runs[5].stabilized_temperature_c",
            "2 thermal points",
        ),
        (
            "negative mean square",
            with(good.clone(), "/runs/1/mean_sq_velocity/0", json!(-1.0)),
            "runs[1].mean_sq_velocity[0]",
            "-1",
        ),
        (
            "too few runs",
            json!({"runs": runs(5, 0.05, 17)}),
            "runs",
            "at least 6 runs",
        ),
        (
            "dependent runs",
            json!({"runs": dependent}),
            "runs",
            "at least 6 runs",
        ),
        (
            "confidence out of (0, 1)",
            with(good.clone(), "/confidence", json!(1.5)),
            "confidence",
            "1.5",
        ),
        (
            "misspelt member",
            with(good.clone(), "/runs/2/ambient_temp_c", json!(20.0)),
            "runs[2].ambient_temp_c",
            "unknown field",
        ),
        ("no runs", json!({}), "runs", "missing field"),
    ];
    for (case, body, field, words) in cases {
        for query in ["", "?apply=true"] {
            let reply = server
                .json(Method::POST, &format!("{url}{query}"), &body)
                .await;
            assert_problem(&reply, 422, Some(field));
            let detail = reply.json["detail"].as_str().unwrap();
            assert!(detail.contains(words), "{case}: {detail}");
            assert_eq!(server.snapshot().await, before, "{case}");
        }
    }
    // A number too large for a double is not a number.
    let text = serde_json::to_string(&good).unwrap();
    let value = good["runs"][2]["stabilized_temperature_c"][0].to_string();
    let overflowing = text.replacen(&value, "1e999", 1);
    let reply = server
        .send(
            Method::POST,
            &format!("{url}?apply=true"),
            Some("application/json"),
            Some(overflowing.into_bytes()),
        )
        .await;
    assert_problem(&reply, 422, Some("runs[2].stabilized_temperature_c[0]"));
    let reply = server
        .json(Method::POST, &format!("{url}?apply=maybe"), &good)
        .await;
    assert_problem(&reply, 422, Some("apply"));
    let reply = server
        .json(
            Method::POST,
            "/v1/cells/99/thermal-identification?apply=true",
            &good,
        )
        .await;
    assert_problem(&reply, 404, None);
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

/// Non-uniform timestamps on [0, t_c]: steps of 1, 2 and 3 ms in turn, then t_c itself.
fn uneven_timestamps(cycle: f64) -> Vec<f64> {
    let mut times = vec![0.0];
    let mut step = 0;
    while *times.last().unwrap() + 0.004 < cycle {
        step = step % 3 + 1;
        times.push(times.last().unwrap() + 0.001 * step as f64);
    }
    times.push(cycle);
    times
}

#[tokio::test]
async fn prediction_follows_equation_one() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &two_axis_cell()).await;
    let url = format!("/v1/cells/{}/thermal-prediction", cell["cell_id"]);
    let thermal = &cell["thermal"];
    let entry = |name: &str, j: usize, k: usize| thermal[name][j][k].as_f64().unwrap();
    let cycle = 1.7;
    let times = uneven_timestamps(cycle);
    // Axis 0 at a constant 40 N·m and 2 rad/s; axis 1 with torque ramping 0 → 60 N·m, whose
    // mean square is 60²/3 (Simpson is exact on the squared ramp), and velocity −1 rad/s.
    let torque0 = vec![40.0; times.len()];
    let torque1: Vec<f64> = times.iter().map(|t| 60.0 * t / cycle).collect();
    let velocity0 = vec![2.0; times.len()];
    let velocity1 = vec![-1.0; times.len()];
    let mean_sq_torque = [1600.0, 3600.0 / 3.0];
    let mean_sq_velocity = [4.0, 1.0];
    let expected: Vec<f64> = (0..2)
        .map(|j| {
            thermal["ambient_temperature_c"].as_f64().unwrap()
                + (0..2)
                    .map(|k| {
                        entry("a", j, k) * mean_sq_torque[k]
                            + entry("b", j, k) * mean_sq_velocity[k]
                    })
                    .sum::<f64>()
                + thermal["gamma"][j].as_f64().unwrap()
        })
        .collect();
    let trace = json!({"trace": {"timestamps": times, "torque": [torque0, torque1],
                                 "velocity": [velocity0, velocity1]}});
    let squares = json!({"mean_squares": {"mean_sq_torque": mean_sq_torque,
                                          "mean_sq_velocity": mean_sq_velocity,
                                          "duration": cycle}});
    for body in [&trace, &squares] {
        let reply = server.json(Method::POST, &url, body).await;
        assert_eq!(reply.status, 200, "{}", reply.text);
        let prediction = &reply.json;
        let mut margins = Vec::new();
        for j in 0..2 {
            let temperature = prediction["stabilized_temperature_c"][j].as_f64().unwrap();
            assert!(
                (temperature - expected[j]).abs() < 1e-9,
                "point {j}: {temperature} vs {}",
                expected[j]
            );
            let margin = MAX_C[j] - expected[j];
            assert!((prediction["margin_k"][j].as_f64().unwrap() - margin).abs() < 1e-9);
            let constraint = prediction["constraint"][j].as_f64().unwrap();
            assert!(
                (constraint + margin * cycle).abs() < 1e-8,
                "eq. (7) at point {j}"
            );
            margins.push(margin);
        }
        let limiting = if margins[0] <= margins[1] { 0 } else { 1 };
        assert_eq!(prediction["limiting_point"], limiting);
        assert_eq!(
            prediction["within_limits"],
            margins.iter().all(|m| *m >= 0.0)
        );
        assert!((prediction["duration"].as_f64().unwrap() - cycle).abs() < 1e-12);
    }
    // Heavier duty: 300 N·m rms on axis 0 adds 1e-3 · 90000 = 90 K at both points; point 1,
    // with the lower limit, overheats most.
    let hot = with(
        squares.clone(),
        "/mean_squares/mean_sq_torque/0",
        json!(90000.0),
    );
    let reply = server.json(Method::POST, &url, &hot).await;
    assert_eq!(reply.json["within_limits"], false, "{}", reply.text);
    assert_eq!(reply.json["limiting_point"], 1);
    assert!(
        reply.json["margin_k"][1].as_f64().unwrap() < reply.json["margin_k"][0].as_f64().unwrap()
    );
    assert!(reply.json["margin_k"][0].as_f64().unwrap() < 0.0);
    // Mean squares without a cycle time: temperatures, no constraint.
    let reply = server
        .json(
            Method::POST,
            &url,
            &without(squares.clone(), "/mean_squares/duration"),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert!(reply.json["constraint"].is_null());

    // Invalid traces and duties, each naming its field.
    let mut decreasing = trace.clone();
    decreasing["trace"]["timestamps"][3] = json!(0.0005);
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "unequal lengths",
            with(trace.clone(), "/trace/torque/1", json!([1.0, 2.0, 3.0])),
            "trace.torque[1]",
        ),
        (
            "non-increasing timestamps",
            decreasing,
            "trace.timestamps[3]",
        ),
        (
            "wrong axis count",
            with(
                trace.clone(),
                "/trace/torque",
                json!([torque_of(&trace, 0)]),
            ),
            "trace.torque",
        ),
        (
            "velocity of the wrong axis count",
            with(
                trace.clone(),
                "/trace/velocity",
                json!([torque_of(&trace, 0)]),
            ),
            "trace.velocity",
        ),
        (
            "both trace and mean squares",
            with(
                trace.clone(),
                "/mean_squares",
                squares["mean_squares"].clone(),
            ),
            "mean_squares",
        ),
        ("neither", json!({}), "trace"),
        (
            "mean squares of the wrong axis count",
            with(
                squares.clone(),
                "/mean_squares/mean_sq_velocity",
                json!([1.0]),
            ),
            "mean_squares.mean_sq_velocity",
        ),
        (
            "negative cycle time",
            with(squares.clone(), "/mean_squares/duration", json!(-1.0)),
            "mean_squares.duration",
        ),
        (
            "unknown quadrature",
            with(trace.clone(), "/quadrature", json!("midpoint")),
            "quadrature",
        ),
    ];
    for (case, body, field) in cases {
        let reply = server.json(Method::POST, &url, &body).await;
        assert_problem(&reply, 422, Some(field));
        assert!(!reply.json["detail"].as_str().unwrap().is_empty(), "{case}");
    }
    let reply = server
        .json(Method::POST, "/v1/cells/42/thermal-prediction", &squares)
        .await;
    assert_problem(&reply, 404, None);
    server.stop().await;
}

fn torque_of(trace: &Value, axis: usize) -> Value {
    trace["trace"]["torque"][axis].clone()
}

fn f64_of(value: &Value) -> f64 {
    value.as_f64().unwrap()
}

#[tokio::test]
async fn uneven_traces_and_implausible_magnitudes() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &two_axis_cell()).await;
    let url = format!("/v1/cells/{}/thermal-prediction", cell["cell_id"]);
    let trace = |timestamps: Value, torque: Value| {
        let zeros = json!(vec![0.0; timestamps.as_array().unwrap().len()]);
        json!({"trace": {"timestamps": timestamps, "torque": [torque, zeros.clone()],
                         "velocity": [zeros.clone(), zeros]}})
    };
    // The spike: linear between samples, ∫x² = 100·0.001/3 over 0.021 s = 100/63.
    let spike = trace(
        json!([0.0, 0.001, 0.011, 0.021]),
        json!([10.0, 0.0, 0.0, 0.0]),
    );
    // The ramp: (1 + 5 + 25)/3 over the 1 s interval, the 1e-300 s one negligible.
    let ramp = trace(json!([0.0, 1e-300, 1.0]), json!([1.0, 5.0, 1.0]));
    for (body, exact) in [(&spike, 100.0 / 63.0), (&ramp, 31.0 / 3.0)] {
        let reply = server.json(Method::POST, &url, body).await;
        assert_eq!(reply.status, 200, "{}", reply.text);
        let got = f64_of(&reply.json["mean_sq_torque"][0]);
        assert!((got - exact).abs() < 1e-12, "{got} vs {exact}");
        let simpson = with(body.clone(), "/quadrature", json!("simpson"));
        let reply = server.json(Method::POST, &url, &simpson).await;
        assert_problem(&reply, 422, Some("quadrature"));
    }
    // Evenly spaced samples: Simpson is accepted and exact on a linear torque (x² quadratic).
    let even = trace(
        json!([0.0, 0.5, 1.0, 1.5, 2.0]),
        json!([0.0, 1.0, 2.0, 3.0, 4.0]),
    );
    let reply = server
        .json(
            Method::POST,
            &url,
            &with(even, "/quadrature", json!("simpson")),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    // x = 2t on [0, 2]: ∫x² = 32/3 over 2 s.
    assert!((f64_of(&reply.json["mean_sq_torque"][0]) - 16.0 / 3.0).abs() < 1e-12);

    let squares = json!({"mean_squares": {"mean_sq_torque": [100.0, 100.0],
                                          "mean_sq_velocity": [1.0, 1.0], "duration": 2.0}});
    let cases: Vec<(Value, &str)> = vec![
        (
            with(squares.clone(), "/mean_squares/duration", json!(1e308)),
            "mean_squares.duration",
        ),
        (
            with(squares.clone(), "/mean_squares/duration", json!(1.5e6)),
            "mean_squares.duration",
        ),
        (
            with(
                squares.clone(),
                "/mean_squares/mean_sq_torque/0",
                json!(1e308),
            ),
            "mean_squares.mean_sq_torque[0]",
        ),
        (
            with(
                squares.clone(),
                "/mean_squares/mean_sq_velocity/1",
                json!(2e12),
            ),
            "mean_squares.mean_sq_velocity[1]",
        ),
        (
            trace(json!([0.0, 1.0]), json!([1e200, 0.0])),
            "trace.torque[0][0]",
        ),
        (
            trace(json!([0.0, 1e308]), json!([1.0, 1.0])),
            "trace.timestamps[1]",
        ),
    ];
    for (body, field) in cases {
        let reply = server.json(Method::POST, &url, &body).await;
        assert_problem(&reply, 422, Some(field));
    }
    // The largest plausible values still answer with finite numbers only.
    let largest = json!({"mean_squares": {"mean_sq_torque": [1e12, 1e12],
                                          "mean_sq_velocity": [1e12, 1e12], "duration": 1e6}});
    let reply = server.json(Method::POST, &url, &largest).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    for key in ["stabilized_temperature_c", "margin_k", "constraint"] {
        for v in reply.json[key].as_array().unwrap() {
            assert!(v.as_f64().is_some_and(f64::is_finite), "{key}: {v}");
        }
    }
    server.stop().await;
}
