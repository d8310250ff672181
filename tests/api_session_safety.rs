//! Over HTTP: a session's safety settings and a measurement's motor temperature readings are
//! validated by name (422 problem+json, nothing stored), the live guard shows in the status,
//! and the status and result carry the noise and the confirmation bound as `openapi.yaml`
//! documents them (issue 12, items 1–3).

mod common;

use common::*;
use reqwest::Method;
use serde_json::{Value, json};

/// Every member of `body` is a documented property of the schema `name`.
fn assert_documented(body: &Value, name: &str) {
    let spec = spec();
    let properties = &spec["components"]["schemas"][name]["properties"];
    for key in body.as_object().unwrap().keys() {
        assert!(
            properties.get(key).is_some(),
            "{name}.{key} is not in openapi.yaml"
        );
    }
}

#[tokio::test]
async fn bad_safety_settings_are_refused_by_name() {
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &pick_and_place_cell()).await["cell_id"]
        .as_i64()
        .unwrap();
    let task_id = server
        .create(
            &format!("/v1/cells/{cell_id}/tasks"),
            &pick_and_place_task(),
        )
        .await["task_id"]
        .as_i64()
        .unwrap();
    let before = server.snapshot().await;
    for (safety, field) in [
        (json!({"confidence": 1.5}), "safety.confidence"),
        (json!({"confidence": "high"}), "safety.confidence"),
        (json!({"confirmations": 0}), "safety.confirmations"),
        (json!({"confirmations": 50}), "safety.confirmations"),
        (
            json!({"temperature_noise_k": [0.5]}),
            "safety.temperature_noise_k",
        ),
        (
            json!({"temperature_noise_k": [0.5, 1e308]}),
            "safety.temperature_noise_k[1]",
        ),
        (json!({"guard_c": [-1000, 40]}), "safety.guard_c[0]"),
        (json!({"guard": [40, 40]}), "safety.guard"),
    ] {
        let body = json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"},
                          "safety": safety});
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/cells/{cell_id}/sessions"),
                &body,
            )
            .await;
        assert_problem(&reply, 422, Some(field));
    }
    assert_eq!(server.snapshot().await, before);
}

#[tokio::test]
async fn readings_are_checked_and_a_hot_one_engages_the_guard() {
    let server = TestServer::start().await;
    let cell = pick_and_place_cell();
    let start = json!({"generator": {"kind": "bang_zero_bang"},
                       "safety": {"confidence": 0.95, "guard_c": [60.0, 55.0]}});
    let (_, _, session_id) = start_session(&server, &cell, &pick_and_place_task(), &start).await;
    let path = |tail: &str| format!("/v1/sessions/{session_id}{tail}");
    let mut sim = exact_sim(&cell, 5);
    drive_gateway(&server.client, &server.base, session_id, &mut sim, 6).await;
    let next = server.get(&path("/next")).await;
    let request: cycletune::session::CycleRequest = serde_json::from_str(&next.text).unwrap();
    let mut measurement = serde_json::to_value(sim.run(&request).unwrap()).unwrap();
    let before = server.snapshot().await;
    for (readings, field) in [
        (json!([30.0]), "motor_temperature_c"),
        (json!([30.0, 1e308]), "motor_temperature_c[1]"),
        (json!([30.0, "hot"]), "motor_temperature_c[1]"),
        (json!([-400.0, 30.0]), "motor_temperature_c[0]"),
    ] {
        measurement["motor_temperature_c"] = readings;
        let reply = server
            .json(Method::POST, &path("/cycles"), &measurement)
            .await;
        assert_problem(&reply, 422, Some(field));
        assert_eq!(server.snapshot().await, before);
    }
    // Above the session's guard of 55 °C on point 1: the safest cycle comes next.
    measurement["motor_temperature_c"] = json!([40.0, 56.0]);
    let reply = server
        .json(Method::POST, &path("/cycles"), &measurement)
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let status = server.get(&path("")).await.json;
    let progress = &status["progress"];
    assert_eq!(progress["guard"]["guard_c"], json!([60.0, 55.0]));
    assert_eq!(progress["guard"]["since_cycle"], json!(request.cycle));
    assert_documented(progress, "SessionProgress");
    assert_documented(&progress["guard"], "GuardStatus");
    assert_documented(&progress["thermal_noise"], "ThermalNoise");
    let next = server.get(&path("/next")).await;
    assert_eq!(next.json["purpose"], "guard");
    // Cool again: the session goes on to its end, and its result says how it was confirmed.
    let guarded: cycletune::session::CycleRequest = serde_json::from_str(&next.text).unwrap();
    let mut cool = serde_json::to_value(sim.run(&guarded).unwrap()).unwrap();
    cool["motor_temperature_c"] = json!([35.0, 40.0]);
    let reply = server.json(Method::POST, &path("/cycles"), &cool).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    drive_gateway(&server.client, &server.base, session_id, &mut sim, 600).await;
    let result = server.get(&path("/result")).await;
    assert_eq!(result.status, 200, "{}", result.text);
    assert_documented(&result.json, "SessionResult");
    assert_eq!(result.json["confidence"], json!(0.95));
    assert_eq!(result.json["measurements"], json!(3));
    let bound = result.json["upper_bound_c"].as_array().unwrap();
    let max = result.json["max_temperature_c"].as_array().unwrap();
    for (b, m) in bound.iter().zip(max) {
        assert!(b.as_f64().unwrap() <= m.as_f64().unwrap());
    }
    let history = server.get(&path("/history")).await.json;
    for row in history["history"].as_array().unwrap() {
        assert_documented(row, "HistoryRow");
    }
}
