//! Over HTTP: a BANG-zero-BANG session goes up to the joint limits by default, and its status
//! (`progress.limited_by`, `progress.best_limited_by`) and result (`limited_by`) say per motion
//! which constraint binds, as `openapi.yaml` documents them (issue 12, item 5).

mod common;

use common::*;
use serde_json::{Value, json};

/// [`pick_and_place_cell`] with both thermal limits at 500 °C: only the joint limits bind.
fn cool_cell() -> Value {
    with(
        pick_and_place_cell(),
        "/thermal/max_temperature_c",
        json!([500.0, 500.0]),
    )
}

/// Runs a session started with `start` on `cell` to its end; returns (status, result) bodies.
async fn finished(server: &TestServer, cell: &Value, start: &Value) -> (Value, Value) {
    let (_, _, session_id) = start_session(server, cell, &pick_and_place_task(), start).await;
    let mut sim = exact_sim(cell, 3);
    let turns = drive_gateway(&server.client, &server.base, session_id, &mut sim, 600).await;
    assert!(!turns.is_empty());
    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(status.status, 200, "{}", status.text);
    assert_ne!(status.json["state"], "running", "{}", status.text);
    let result = server
        .get(&format!("/v1/sessions/{session_id}/result"))
        .await;
    assert_eq!(result.status, 200, "{}", result.text);
    (status.json, result.json)
}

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

/// The kinds a binding may have, from the discriminator of `Binding` in `openapi.yaml`.
fn binding_kinds() -> Vec<String> {
    spec()["components"]["schemas"]["Binding"]["discriminator"]["mapping"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect()
}

#[tokio::test]
async fn default_bounds_end_on_joint_limits_and_the_status_and_result_say_so() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (status, result) = finished(&server, &cool_cell(), &start).await;
    // No bound of the user's: none is echoed.
    assert!(status["spec"]["generator"].get("max_scale").is_none());
    assert_documented(&status["progress"], "SessionProgress");
    assert_documented(&result, "SessionResult");
    let kinds = binding_kinds();
    let limited = result["limited_by"].as_array().unwrap();
    assert_eq!(limited.len(), 4, "{result}");
    for (i, motion) in limited.iter().enumerate() {
        assert_eq!(motion["motion"], i);
        assert_eq!(motion["binding"]["kind"], "joint_limit", "{motion}");
        assert!(motion["binding"]["joint"].is_u64());
        for setting in ["acceleration", "velocity", "deceleration"] {
            let kind = motion["settings"][setting]["kind"].as_str().unwrap();
            assert!(kinds.iter().any(|k| k == kind), "{kind}");
        }
    }
    // No scale above 100 % of the joint limits: 100/nominal_pct per setting of the task.
    let task = pick_and_place_task();
    for (i, motion) in task["motions"].as_array().unwrap().iter().enumerate() {
        for (s, key) in ["acceleration_pct", "velocity_pct", "deceleration_pct"]
            .iter()
            .enumerate()
        {
            let pct = motion["nominal"][key].as_f64().unwrap();
            let scale = result["parameters"][3 * i + s].as_f64().unwrap();
            assert!(scale <= 100.0 / pct, "motion {i} {key}: {scale}");
        }
    }
    assert_eq!(status["progress"]["best_limited_by"], result["limited_by"]);
    assert_eq!(
        status["progress"]["limited_by"].as_array().unwrap().len(),
        4
    );
    server.stop().await;
}

#[tokio::test]
async fn a_user_max_scale_binds_as_a_user_bound() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang", "max_scale": 1.2}});
    let (status, result) = finished(&server, &cool_cell(), &start).await;
    assert_eq!(status["spec"]["generator"]["max_scale"], 1.2);
    let user = json!({"kind": "user_bound", "bound": "max_scale", "scale": 1.2});
    for motion in result["limited_by"].as_array().unwrap() {
        assert_eq!(motion["binding"], user, "{motion}");
        assert_eq!(motion["settings"]["velocity"], user, "{motion}");
    }
    server.stop().await;
}

#[tokio::test]
async fn a_binding_thermal_point_is_named() {
    let server = TestServer::start().await;
    let start =
        json!({"generator": {"kind": "bang_zero_bang"}, "stop": {"cycle_time_noise_s": 0.001}});
    let (_, result) = finished(&server, &pick_and_place_cell(), &start).await;
    let thermal = result["limited_by"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["binding"]["kind"] == "thermal_limit")
        .count();
    assert!(thermal >= 1, "{}", result["limited_by"]);
    server.stop().await;
}
