//! `POST /v1/profiles` enforces the cell's joint limits unless the request opts out
//! (`"joint_limits": "ignore"`), and then names every limit exceeded with its exact peak. The
//! built-in Rx90 axis 1 (J = 3.5 kg·m², F_v = 1.2 N·m·s/rad, F_s = 6 N·m, 6 rad/s, 30 rad/s²,
//! 300 N·m) with a thermal budget of 200 K·s is fast enough to pass its velocity and
//! acceleration limits; checked against the closed form of the analytic law (eq. 21–22) and
//! the time-optimal BANG-zero-BANG of those two limits (§4.1, Fig. 4).

mod common;

use common::{TestServer, assert_problem, with};
use reqwest::Method;
use serde_json::{Value, json};

const VELOCITY_LIMIT: f64 = 6.0;
const ACCELERATION_LIMIT: f64 = 30.0;
/// Relative slack of the service's limit checks (`LIMIT_TOLERANCE`).
const SLACK: f64 = 1e-6;
/// A torque limit the analytic optimum passes only through the Coulomb torque at t = 0⁺ [N·m].
const TORQUE_LIMIT: f64 = 58.3;

fn rx90(generator: Value, budget: f64) -> Value {
    json!({
        "robot": {"kind": "builtin", "model": "rx90_axis1"},
        "thermal": {"a": [[0.04]], "b": [[0.3]], "gamma": [2.0], "ambient_temperature_c": 25.0,
                    "max_temperature_c": [70.0]},
        "motion": {"start": [-2.26], "end": [2.26]},
        "generator": generator,
        "budget": budget,
        "sample_period": 0.001
    })
}

/// `POST /v1/profiles` with `request` and `"joint_limits": "ignore"`.
async fn ignoring_limits(server: &TestServer, request: Value) -> common::Reply {
    server
        .json(
            Method::POST,
            "/v1/profiles",
            &with(request, "/joint_limits", json!("ignore")),
        )
        .await
}

fn f(value: &Value) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{value} is not a number"))
}

fn largest(samples: &[Value], member: &str) -> f64 {
    samples
        .iter()
        .map(|s| f(&s[member][0]).abs())
        .fold(0.0, f64::max)
}

#[tokio::test]
async fn analytic_optimum_over_a_limit_is_a_422_naming_it_or_reported_when_ignored() {
    let server = TestServer::start().await;
    let request = rx90(json!({"kind": "analytic"}), 200.0);
    let reply = server.json(Method::POST, "/v1/profiles", &request).await;
    assert_problem(&reply, 422, Some("joint_limits"));
    let limit = &reply.json["limit"];
    assert_eq!(limit["joint"], 0);
    assert_eq!(limit["quantity"], "velocity", "{}", reply.text);
    assert_eq!(f(&limit["limit"]), VELOCITY_LIMIT);
    assert!(f(&limit["peak"]) > VELOCITY_LIMIT);

    let reply = ignoring_limits(&server, request).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let body = &reply.json;
    assert_eq!(body["joint_limits"]["mode"], "ignore");
    // Closed form of the law's peaks: with y = u t_f/2 and Ψ = ½(t_f cosh y − 2 sinh y/u),
    // λ̇ peaks at t_f/2 with sinh²(y/2)/Ψ and λ̈ at the ends with (u/2) sinh y/Ψ; q = Δq·λ.
    let (tf, u) = (f(&body["law"]["duration"]), f(&body["law"]["rate"]));
    let y = 0.5 * u * tf;
    let psi = 0.5 * (tf * y.cosh() - 2.0 * y.sinh() / u);
    let velocity = 4.52 * (0.5 * y).sinh().powi(2) / psi;
    let acceleration = 4.52 * 0.5 * u * y.sinh() / psi;
    let exceeded = body["joint_limits"]["exceeded"].as_array().unwrap();
    let find = |quantity: &str| {
        exceeded
            .iter()
            .find(|e| e["quantity"] == quantity)
            .unwrap_or_else(|| panic!("{quantity} not reported: {exceeded:?}"))
    };
    let v = find("velocity");
    assert!(
        (f(&v["peak"]) - velocity).abs() <= 1e-9 * velocity,
        "{v} vs {velocity}"
    );
    assert_eq!(f(&v["limit"]), VELOCITY_LIMIT);
    assert!((f(&v["time"]) - 0.5 * tf).abs() < 1e-6);
    let a = find("acceleration");
    assert!((f(&a["peak"]) - acceleration).abs() <= 1e-9 * acceleration);
    assert!(exceeded.iter().all(|e| e["quantity"] != "torque"));
    assert!((f(&body["evaluation"]["peak_velocity"][0]) - velocity).abs() <= 1e-9 * velocity);
    // The reported peak is never below a sample.
    let samples = body["samples"].as_array().unwrap();
    assert!(largest(samples, "velocity") <= f(&body["evaluation"]["peak_velocity"][0]));
    server.stop().await;
}

#[tokio::test]
async fn spline_meets_the_joint_limits_by_default_and_reports_them_when_ignored() {
    let server = TestServer::start().await;
    let request = rx90(json!({"kind": "spline", "settings": {"knots": 16}}), 200.0);
    let reply = server.json(Method::POST, "/v1/profiles", &request).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let body = &reply.json;
    assert_eq!(body["joint_limits"]["mode"], "enforce");
    assert_eq!(body["joint_limits"]["exceeded"], json!([]));
    let active = body["active_limit"].as_str().unwrap();
    assert!(
        ["velocity", "acceleration", "torque"].contains(&active),
        "{active}"
    );
    let evaluation = &body["evaluation"];
    assert!(f(&evaluation["peak_velocity"][0]) <= VELOCITY_LIMIT * (1.0 + SLACK));
    assert!(f(&evaluation["peak_acceleration"][0]) <= ACCELERATION_LIMIT * (1.0 + SLACK));
    let samples = body["samples"].as_array().unwrap();
    assert!(largest(samples, "velocity") <= VELOCITY_LIMIT * (1.0 + SLACK));
    assert!(largest(samples, "acceleration") <= ACCELERATION_LIMIT * (1.0 + SLACK));
    // No motion under |q̇| ≤ 6, |q̈| ≤ 30 beats the BANG-zero-BANG at those limits:
    // t = v/a + Δq/v = 0.2 + 4.52/6 s.
    let fastest = VELOCITY_LIMIT / ACCELERATION_LIMIT + 4.52 / VELOCITY_LIMIT;
    assert!(f(&body["duration"]) >= fastest, "{}", body["duration"]);

    let reply = ignoring_limits(&server, request).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let body = &reply.json;
    let exceeded = body["joint_limits"]["exceeded"].as_array().unwrap();
    let v = exceeded
        .iter()
        .find(|e| e["quantity"] == "velocity")
        .unwrap_or_else(|| panic!("velocity not reported: {exceeded:?}"));
    assert!(f(&v["peak"]) > VELOCITY_LIMIT);
    assert_eq!(f(&v["peak"]), f(&body["evaluation"]["peak_velocity"][0]));
    let samples = body["samples"].as_array().unwrap();
    assert!(largest(samples, "velocity") <= f(&v["peak"]));
    server.stop().await;
}

/// A torque limit of 58.3 N·m on the Rx90 axis: the analytic thermal optimum at budget 0
/// needs J·Δq·λ̈(0) + F_s ≈ 58.33 N·m just after the start (at t = 0 exactly, at rest, only
/// J·Δq·λ̈(0) ≈ 52.3 N·m; 1 ms later 58.26 N·m), over the limit; the spline stays under it.
#[tokio::test]
async fn torque_limit_counts_the_coulomb_torque_just_after_the_start() {
    let server = TestServer::start().await;
    let robot = json!({"kind": "independent_axes", "axes": [{"inertia": 3.5, "viscous": 1.2,
        "coulomb": 6.0, "limits": {"position_min": -2.79, "position_max": 2.79,
        "velocity": 6.0, "acceleration": 30.0, "torque": TORQUE_LIMIT}}]});
    let analytic = with(
        rx90(json!({"kind": "analytic"}), 0.0),
        "/robot",
        robot.clone(),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &analytic).await;
    assert_problem(&reply, 422, Some("joint_limits"));
    let limit = &reply.json["limit"];
    assert_eq!(limit["quantity"], "torque", "{}", reply.text);
    assert!(f(&limit["peak"]) > TORQUE_LIMIT);
    assert!(f(&limit["time"]) < 1e-6, "{limit}");

    let ignored = with(analytic, "/joint_limits", json!("ignore"));
    let reply = server.json(Method::POST, "/v1/profiles", &ignored).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    // Closed form: Γ(0⁺) = J·Δq·λ̈(0) + F_s, λ̈(0) = (u/2) sinh y/Ψ.
    let body = &reply.json;
    let (tf, u) = (f(&body["law"]["duration"]), f(&body["law"]["rate"]));
    let y = 0.5 * u * tf;
    let psi = 0.5 * (tf * y.cosh() - 2.0 * y.sinh() / u);
    let start_torque = 3.5 * 4.52 * 0.5 * u * y.sinh() / psi + 6.0;
    let peak = f(&body["evaluation"]["peak_torque"][0]);
    assert!(
        peak >= start_torque * (1.0 - 1e-12),
        "{peak} vs {start_torque}"
    );

    let spline = with(
        with(ignored, "/joint_limits", json!("enforce")),
        "/generator",
        json!({"kind": "spline", "settings": {"knots": 16}}),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &spline).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert!(f(&reply.json["evaluation"]["peak_torque"][0]) <= TORQUE_LIMIT * (1.0 + SLACK));
    server.stop().await;
}

#[tokio::test]
async fn bang_zero_bang_over_a_cell_limit_is_a_422_and_ignore_reports_it() {
    let server = TestServer::start().await;
    let request = rx90(
        json!({"kind": "bang_zero_bang", "limits": {"kind": "joint", "velocity": [8.0],
               "acceleration": [20.0], "deceleration": [20.0]}}),
        1e4,
    );
    let reply = server.json(Method::POST, "/v1/profiles", &request).await;
    assert_problem(&reply, 422, Some("joint_limits"));
    assert_eq!(reply.json["limit"]["quantity"], "velocity");
    assert_eq!(f(&reply.json["limit"]["peak"]), 8.0);

    let reply = ignoring_limits(&server, request).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let exceeded = &reply.json["joint_limits"]["exceeded"];
    assert_eq!(exceeded.as_array().unwrap().len(), 1, "{exceeded}");
    assert_eq!(exceeded[0]["quantity"], "velocity");
    // Cruise at 8 rad/s: exactly the BANG-zero-BANG's speed.
    assert!((f(&exceeded[0]["peak"]) - 8.0).abs() < 1e-12);

    let reply = server
        .json(
            Method::POST,
            "/v1/profiles",
            &with(
                rx90(json!({"kind": "analytic"}), 0.0),
                "/joint_limits",
                json!("sometimes"),
            ),
        )
        .await;
    assert_problem(&reply, 422, None);
    server.stop().await;
}
