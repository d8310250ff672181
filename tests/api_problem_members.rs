//! Problem bodies carry, as RFC 9457 extension members, the values their detail names and that a
//! client acts on: the pending cycle of a refused measurement, the state of a paused session, the
//! body limit of a 413. (The smallest feasible budget of an infeasible profile is checked in
//! `api_profiles.rs`.)

mod common;

use common::*;
use cycletune::api::Settings;
use cycletune::session::CycleRequest;
use reqwest::Method;
use serde_json::{Value, json};

#[tokio::test]
async fn refused_measurements_name_the_pending_cycle() {
    let server = TestServer::start().await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let mut sim = exact_sim(&cell, 3);
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    let request: CycleRequest = serde_json::from_str(&next.text).unwrap();
    let measured = serde_json::to_value(sim.run(&request).unwrap()).unwrap();
    let cycles = format!("/v1/sessions/{session_id}/cycles");

    // A measurement of a future cycle: the session waits for cycle 1.
    let future = with(measured.clone(), "/cycle", json!(5));
    let reply = server.json(Method::POST, &cycles, &future).await;
    assert_problem(&reply, 409, Some("cycle"));
    assert_eq!(reply.json["pending_cycle"], 1, "{}", reply.text);

    let reply = server.json(Method::POST, &cycles, &measured).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    // Cycle 1 again with another cycle time: recorded differently, the session waits for 2.
    let time = measured["cycle_time_s"].as_f64().unwrap();
    let changed = with(measured.clone(), "/cycle_time_s", json!(time + 0.5));
    let reply = server.json(Method::POST, &cycles, &changed).await;
    assert_problem(&reply, 409, Some("cycle"));
    assert_eq!(reply.json["pending_cycle"], 2, "{}", reply.text);
    // The identical re-post is answered as before and carries no problem.
    let reply = server.json(Method::POST, &cycles, &measured).await;
    assert_eq!(reply.status, 200, "{}", reply.text);

    // Paused: `next` says so in `state`, and the detail tells how to resume.
    let pause = format!("/v1/sessions/{session_id}/pause");
    let reply = server.json(Method::POST, &pause, &json!({})).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let reply = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_problem(&reply, 409, None);
    assert_eq!(reply.json["state"], "paused", "{}", reply.text);
    assert!(reply.json.get("pending_cycle").is_none(), "{}", reply.text);

    // Cancelled: nothing is pending, so no member says a cycle is.
    let cancel = format!("/v1/sessions/{session_id}/cancel");
    let reply = server.json(Method::POST, &cancel, &json!({})).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let late = with(measured.clone(), "/cycle", json!(2));
    let reply = server.json(Method::POST, &cycles, &late).await;
    assert_problem(&reply, 409, Some("cycle"));
    assert!(reply.json.get("pending_cycle").is_none(), "{}", reply.text);
}

#[tokio::test]
async fn an_oversized_body_names_the_limit() {
    let limit = 16 * 1024;
    let server = TestServer::start_with(Settings {
        body_limit_bytes: limit,
        ..Settings::default()
    })
    .await;
    let mut oversized = cell_example();
    oversized["name"] = Value::from("x".repeat(limit));
    let body = serde_json::to_vec(&oversized).unwrap();
    let reply = server
        .send(
            Method::POST,
            "/v1/cells",
            Some("application/json"),
            Some(body),
        )
        .await;
    assert_problem(&reply, 413, None);
    assert_eq!(reply.json["limit_bytes"], limit, "{}", reply.text);
    assert!(
        reply.json["detail"]
            .as_str()
            .unwrap()
            .contains(&limit.to_string())
    );
}
