//! `GET /v1/fleet`: every cell in key order with its latest session exactly as
//! `GET /v1/sessions/{id}` shows it, or null before its first session.

mod common;

use common::*;
use reqwest::Method;
use serde_json::{Value, json};

#[tokio::test]
async fn every_cell_comes_with_its_latest_session() {
    let server = TestServer::start().await;
    let reply = server.get("/v1/fleet").await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(
        reply.json,
        json!({
            "cells": [],
            "next_after": null,
            "summary": {
                "cells": 0, "running": 0, "attention": 0, "over_limit": 0, "failed": 0,
                "stalled": 0, "first_attention": []
            }
        })
    );

    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let idle = server
        .create("/v1/cells", &with(cell_example(), "/name", json!("idle")))
        .await["cell_id"]
        .as_i64()
        .unwrap();
    // A cell whose first session was cancelled and a second one started.
    let cell = with(pick_and_place_cell(), "/name", json!("restarted"));
    let (restarted, task_id, first) =
        start_session(&server, &cell, &pick_and_place_task(), &start).await;
    let cancel = format!("/v1/sessions/{first}/cancel");
    assert_eq!(
        server.json(Method::POST, &cancel, &json!({})).await.status,
        200
    );
    let second = server
        .create(
            &format!("/v1/cells/{restarted}/sessions"),
            &with(start.clone(), "/task_id", json!(task_id)),
        )
        .await["session_id"]
        .as_i64()
        .unwrap();
    // A cell with one running session a gateway has moved on.
    let (running, _, third) = start_session(
        &server,
        &with(pick_and_place_cell(), "/name", json!("running")),
        &pick_and_place_task(),
        &start,
    )
    .await;
    let mut sim = exact_sim(&pick_and_place_cell(), 2);
    drive_gateway(&server.client, &server.base, third, &mut sim, 2).await;

    let before = server.snapshot().await;
    let reply = server.get("/v1/fleet").await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let cells = reply.json["cells"].as_array().unwrap();
    let ids: Vec<i64> = cells
        .iter()
        .map(|c| c["cell_id"].as_i64().unwrap())
        .collect();
    assert_eq!(ids, vec![idle, restarted, running]);
    let names: Vec<&str> = cells.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, vec!["idle", "restarted", "running"]);
    assert_eq!(cells[0]["session"], Value::Null);
    for (cell, session_id) in [(&cells[1], second), (&cells[2], third)] {
        let shown = server.get(&format!("/v1/sessions/{session_id}")).await;
        assert_eq!(cell["session"], shown.json, "cell {}", cell["cell_id"]);
    }
    assert_eq!(cells[2]["session"]["progress"]["cycles_used"], 2);
    assert_eq!(server.snapshot().await, before, "reading changes nothing");

    let reply = server.get("/v1/fleet?colour=red").await;
    assert_problem(&reply, 422, Some("colour"));
}
