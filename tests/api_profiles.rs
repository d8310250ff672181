//! `POST /v1/profiles` (§4): BANG-zero-BANG against its closed form, the analytic optimum on the
//! built-in Rx90 axis against the thermal budget and eq. (8) recomputed from its samples, the
//! spline against the analytic optimum, infeasible budgets and bad inputs.

mod common;

use common::{TestServer, assert_problem, cell_example, with, without};
use reqwest::Method;
use serde_json::{Value, json};

/// One horizontal axis: J = 2 kg·m², F_v = 1 N·m·s/rad, F_s = 4 N·m; velocity limit 4 rad/s,
/// acceleration 20 rad/s².
fn axis_robot() -> Value {
    json!({"kind": "independent_axes", "axes": [{"inertia": 2.0, "viscous": 1.0, "coulomb": 4.0,
        "limits": {"position_min": -3.0, "position_max": 3.0, "velocity": 4.0,
                   "acceleration": 20.0, "torque": 300.0}}]})
}

fn axis_thermal(a: f64) -> Value {
    json!({"a": [[a]], "b": [[0.2]], "gamma": [2.0], "ambient_temperature_c": 25.0,
           "max_temperature_c": [70.0]})
}

fn bang_zero_bang_request() -> Value {
    json!({
        "robot": axis_robot(),
        "thermal": axis_thermal(0.01),
        "motion": {"start": [-2.0], "end": [2.0]},
        "generator": {"kind": "bang_zero_bang",
                      "limits": {"kind": "joint", "velocity": [2.0], "acceleration": [5.0],
                                 "deceleration": [5.0]}},
        "budget": 100.0,
        "sample_period": 0.01
    })
}

/// The built-in Rx90-like axis 1 and its documented thermal model (one point, A = 0.04,
/// B = 0.3, γ = 2 K, T_amb 25 °C, T_max 70 °C), on the paper's −2.26 → +2.26 rad motion.
fn rx90_request(generator: Value) -> Value {
    json!({
        "robot": {"kind": "builtin", "model": "rx90_axis1"},
        "thermal": {"a": [[0.04]], "b": [[0.3]], "gamma": [2.0], "ambient_temperature_c": 25.0,
                    "max_temperature_c": [70.0]},
        "motion": {"start": [-2.26], "end": [2.26]},
        "generator": generator,
        "budget": 0.0,
        "sample_period": 0.0005
    })
}

fn f(value: &Value) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{value} is not a number"))
}

#[tokio::test]
async fn bang_zero_bang_duration_is_the_trapezoid_closed_form() {
    let server = TestServer::start().await;
    // v = 2 rad/s, a = 5 rad/s², d = 4 rad: v²/a = 0.8 < d, a trapezoid of t = v/a + d/v.
    let expected = 2.0 / 5.0 + 4.0 / 2.0;
    let percent = with(
        bang_zero_bang_request(),
        "/generator/limits",
        json!({"kind": "percent", "velocity_pct": 50.0, "acceleration_pct": 25.0,
               "deceleration_pct": 25.0}),
    );
    for body in [bang_zero_bang_request(), percent] {
        let reply = server.json(Method::POST, "/v1/profiles", &body).await;
        assert_eq!(reply.status, 200, "{}", reply.text);
        let profile = &reply.json;
        assert!(
            (f(&profile["duration"]) - expected).abs() < 1e-9,
            "{}",
            profile["duration"]
        );
        assert_eq!(profile["active_limit"], "velocity");
        assert_eq!(profile["law"]["kind"], "bang_zero_bang");
        assert!((f(&profile["law"]["accel_time"]) - 0.4).abs() < 1e-9);
        assert!((f(&profile["law"]["cruise_time"]) - 1.6).abs() < 1e-9);
        let samples = profile["samples"].as_array().unwrap();
        assert!(
            samples.len() >= 240 && samples.len() <= 242,
            "{}",
            samples.len()
        );
        let first = &samples[0];
        let last = samples.last().unwrap();
        assert!((f(&first["position"][0]) + 2.0).abs() < 1e-9);
        assert!((f(&last["position"][0]) - 2.0).abs() < 1e-9);
        for sample in samples {
            assert!(f(&sample["velocity"][0]) <= 2.0 + 1e-9);
            assert!(f(&sample["acceleration"][0]).abs() <= 5.0 + 1e-9);
        }
        // Cruise at 2 rad/s: Γ = F_v·q̇ + F_s = 6 N·m (eq. 8 with q̈ = 0).
        let cruise = samples
            .iter()
            .find(|s| (f(&s["time"]) - 1.2).abs() < 1e-9)
            .unwrap();
        assert!((f(&cruise["torque"][0]) - 6.0).abs() < 1e-9, "{cruise}");
    }
    server.stop().await;
}

/// ∫x² over samples by the trapezoid rule, refined: the samples are dense (0.5 ms).
fn integral_of_square(times: &[f64], values: &[f64]) -> f64 {
    times
        .windows(2)
        .zip(values.windows(2))
        .map(|(t, x)| 0.5 * (t[1] - t[0]) * (x[0] * x[0] + x[1] * x[1]))
        .sum()
}

#[tokio::test]
async fn analytic_profile_on_the_rx90_axis_meets_its_budget_and_the_spline_matches_it() {
    let server = TestServer::start().await;
    let reply = server
        .json(
            Method::POST,
            "/v1/profiles",
            &rx90_request(json!({"kind": "analytic"})),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let analytic = &reply.json;
    let duration = f(&analytic["duration"]);
    assert_eq!(analytic["active_limit"], "thermal");
    let samples = analytic["samples"].as_array().unwrap();
    let times: Vec<f64> = samples.iter().map(|s| f(&s["time"])).collect();
    let torque: Vec<f64> = samples.iter().map(|s| f(&s["torque"][0])).collect();
    let velocity: Vec<f64> = samples.iter().map(|s| f(&s["velocity"][0])).collect();
    assert!(
        (times.last().unwrap() - duration).abs() < 1e-9,
        "samples end at t_f"
    );
    // Γ of eq. (8) with the built-in axis's J = 3.5, F_v = 1.2, F_s = 6, away from the ends
    // where q̇ changes sign.
    for sample in &samples[1..samples.len() - 1] {
        let (qd, qdd) = (f(&sample["velocity"][0]), f(&sample["acceleration"][0]));
        let expected = 3.5 * qdd + 1.2 * qd + 6.0 * qd.signum();
        assert!((f(&sample["torque"][0]) - expected).abs() < 1e-6 * (1.0 + expected.abs()));
    }
    // Problem (6) with p = 0 from the samples: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ 0,
    // within the trapezoid rule's error on 0.5 ms steps.
    let headroom = 70.0 - 2.0 - 25.0;
    let constraint = 0.04 * integral_of_square(&times, &torque)
        + 0.3 * integral_of_square(&times, &velocity)
        - headroom * duration;
    assert!(
        constraint <= 1e-4 * headroom * duration,
        "constraint {constraint}"
    );
    // At the optimum the budget is used: the motion alone, repeated, reaches T_max.
    assert!(
        constraint >= -1e-3 * headroom * duration,
        "constraint {constraint}"
    );
    assert!((f(&analytic["evaluation"]["stabilized_temperature_c"][0]) - 70.0).abs() < 1e-3);

    let spline = server
        .json(
            Method::POST,
            "/v1/profiles",
            &rx90_request(json!({"kind": "spline", "settings": {"knots": 24}})),
        )
        .await;
    assert_eq!(spline.status, 200, "{}", spline.text);
    let spline_duration = f(&spline.json["duration"]);
    assert!(
        spline_duration <= duration * 1.005,
        "spline {spline_duration} vs analytic {duration}"
    );
    assert!(
        spline_duration >= duration * (1.0 - 1e-6),
        "spline {spline_duration} beats the optimum {duration}"
    );
    assert_eq!(spline.json["law"]["kind"], "spline");
    assert!(f(&spline.json["budget_margin"]) >= -1e-6 * headroom * spline_duration);
    server.stop().await;
}

#[tokio::test]
async fn infeasible_budgets_name_the_constraint_and_the_smallest_budget() {
    let server = TestServer::start().await;
    // Coulomb friction heats faster than the headroom allows: A·F_s² = 3 · 36 = 108 K >
    // T_max − γ − T_amb = 43 K, so slow motions heat more and a budget far below zero cannot
    // be met; the smallest feasible budget is given, and a budget just above it succeeds.
    let mut tight = with(
        rx90_request(json!({"kind": "analytic"})),
        "/budget",
        json!(-1.0e6),
    );
    tight["thermal"]["a"] = json!([[3.0]]);
    tight["sample_period"] = Value::Null;
    let reply = server.json(Method::POST, "/v1/profiles", &tight).await;
    assert_problem(&reply, 422, Some("budget"));
    let detail = reply.json["detail"].as_str().unwrap();
    assert!(
        detail.contains("infeasible") && detail.contains("thermal point 0"),
        "{detail}"
    );
    let smallest: f64 = detail
        .split("smallest feasible budget is ")
        .nth(1)
        .unwrap_or_else(|| panic!("no smallest budget in {detail}"))
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(smallest > -1.0e6);
    // The same value, unrounded, for clients: a budget just below it is refused.
    let member = reply.json["smallest_budget"]
        .as_f64()
        .unwrap_or_else(|| panic!("no smallest_budget member: {}", reply.text));
    assert!(
        (member - smallest).abs() <= 1e-5 * smallest.abs().max(1.0),
        "{member} vs {smallest}"
    );
    let smallest = member;
    let below = with(
        tight.clone(),
        "/budget",
        json!(smallest - 1e-3 * smallest.abs()),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &below).await;
    assert_problem(&reply, 422, Some("budget"));
    let above = with(
        tight.clone(),
        "/budget",
        json!(smallest + 1e-3 * smallest.abs()),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &above).await;
    assert_eq!(
        reply.status, 200,
        "budget just above {smallest}: {}",
        reply.text
    );
    server.stop().await;
}

#[tokio::test]
async fn profiles_of_a_stored_cell_and_bad_inputs() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &cell_example()).await;
    let by_id = with(
        without(without(bang_zero_bang_request(), "/robot"), "/thermal"),
        "/cell_id",
        cell["cell_id"].clone(),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &by_id).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    // A spline path through waypoints, run at half the joint limits.
    let waypoints = with(
        with(
            bang_zero_bang_request(),
            "/motion",
            json!({"waypoints": [[-1.5], [0.3], [1.5]]}),
        ),
        "/generator/limits",
        json!({"kind": "percent", "velocity_pct": 50.0, "acceleration_pct": 50.0,
               "deceleration_pct": 50.0}),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &waypoints).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let samples = reply.json["samples"].as_array().unwrap();
    assert!((f(&samples[0]["position"][0]) + 1.5).abs() < 1e-9);
    assert!((f(&samples.last().unwrap()["position"][0]) - 1.5).abs() < 1e-9);
    for sample in samples {
        assert!(
            f(&sample["velocity"][0]).abs() <= 2.0 * (1.0 + 1e-6),
            "{sample}"
        );
    }
    let before = server.snapshot().await;
    let base = bang_zero_bang_request();
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "unknown cell",
            with(by_id.clone(), "/cell_id", json!(77)),
            "cell_id",
        ),
        (
            "cell and robot",
            with(base.clone(), "/cell_id", cell["cell_id"].clone()),
            "cell_id",
        ),
        (
            "thermal without robot",
            without(base.clone(), "/robot"),
            "robot",
        ),
        (
            "invalid inline robot",
            with(base.clone(), "/robot/axes/0/inertia", json!(-2.0)),
            "robot.axes[0].inertia",
        ),
        (
            "thermal for two axes",
            with(base.clone(), "/thermal/a", json!([[0.01, 0.01]])),
            "thermal.a[0]",
        ),
        (
            "wrong joint count",
            with(base.clone(), "/motion/start", json!([0.0, 1.0])),
            "motion.start",
        ),
        (
            "outside the range",
            with(base.clone(), "/motion/end", json!([3.5])),
            "motion.end[0]",
        ),
        (
            "start without end",
            without(base.clone(), "/motion/end"),
            "motion.end",
        ),
        (
            "too many knots",
            rx90_request(json!({"kind": "spline", "settings": {"knots": 1000}})),
            "generator.settings.knots",
        ),
        (
            "misspelt spline setting",
            rx90_request(json!({"kind": "spline", "settings": {"knot": 16}})),
            "generator.settings.knot",
        ),
        (
            "unknown generator",
            with(base.clone(), "/generator", json!({"kind": "fastest"})),
            "generator.kind",
        ),
        (
            "negative joint velocity",
            with(base.clone(), "/generator/limits/velocity", json!([-2.0])),
            "generator.limits.velocity[0]",
        ),
        (
            "zero sample period",
            with(base.clone(), "/sample_period", json!(0.0)),
            "sample_period",
        ),
        (
            "too many samples",
            with(base.clone(), "/sample_period", json!(1e-7)),
            "sample_period",
        ),
        (
            "misspelt member",
            with(base.clone(), "/budjet", json!(1.0)),
            "budjet",
        ),
    ];
    for (case, body, field) in cases {
        let reply = server.json(Method::POST, "/v1/profiles", &body).await;
        assert_problem(&reply, 422, Some(field));
        assert!(!reply.json["detail"].as_str().unwrap().is_empty(), "{case}");
    }
    // Analytic needs a single axis.
    let two_axes = json!({"kind": "builtin", "model": "puma560"});
    let mut body = with(base.clone(), "/robot", two_axes);
    body["thermal"] = serde_json::to_value(cycletune::model::ThermalModelSpec::from(
        &cycletune::model::puma560_thermal(),
    ))
    .unwrap();
    body["motion"] =
        json!({"start": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "end": [0.5, 0.2, -0.2, 0.0, 0.3, 0.0]});
    body["generator"] = json!({"kind": "analytic"});
    let reply = server.json(Method::POST, "/v1/profiles", &body).await;
    assert_eq!(reply.status, 422, "{}", reply.text);
    assert_eq!(server.snapshot().await, before, "profiles are stateless");
    server.stop().await;
}
