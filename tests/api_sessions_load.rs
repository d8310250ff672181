//! 100 sessions at once on one server, on 100 different cells, each driven by its own gateway
//! (a tokio task posting concurrently over loopback): each follows exactly the run of the
//! engine alone on its own cell, so none is disturbed by the others.

mod common;

use std::time::Instant;

use common::*;

use serde_json::{Value, json};

/// Concurrent sessions.
const SESSIONS: usize = 100;

/// Cell `i`: the contract's example cell with its own inertia and winding limit, so that every
/// session asks for different cycles.
fn cell(i: usize) -> Value {
    let cell = cell_example();
    let inertia = cell["robot"]["axes"][0]["inertia"].as_f64().unwrap() * (1.0 + 0.01 * i as f64);
    let cell = with(cell, "/robot/axes/0/inertia", json!(inertia));
    let cell = with(
        cell,
        "/thermal/max_temperature_c/0",
        json!(40.0 + 0.2 * i as f64),
    );
    with(cell, "/name", json!(format!("cell-{i}")))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_hundred_concurrent_sessions_progress_independently() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}, "stop": {"max_cycles": 16}});
    let task = task_example();
    let began = Instant::now();
    let mut gateways = Vec::new();
    for i in 0..SESSIONS {
        let (client, base) = (server.client.clone(), server.base.clone());
        let (cell, task, start) = (cell(i), task.clone(), start.clone());
        gateways.push(tokio::spawn(async move {
            let post = |url: String, body: Value| {
                let client = client.clone();
                async move {
                    let reply = client.post(url).json(&body).send().await.unwrap();
                    assert_eq!(reply.status(), 201);
                    reply.json::<Value>().await.unwrap()
                }
            };
            let cell_id = post(format!("{base}/v1/cells"), cell.clone()).await["cell_id"]
                .as_i64()
                .unwrap();
            let task_id = post(format!("{base}/v1/cells/{cell_id}/tasks"), task).await["task_id"]
                .as_i64()
                .unwrap();
            let body = with(start, "/task_id", json!(task_id));
            let session_id =
                post(format!("{base}/v1/cells/{cell_id}/sessions"), body).await["session_id"]
                    .as_i64()
                    .unwrap();
            let mut gateway = gateway_sim(&cell, i as u64);
            let turns = drive_gateway(&client, &base, session_id, &mut gateway, 1000).await;
            let result = client
                .get(format!("{base}/v1/sessions/{session_id}/result"))
                .send()
                .await
                .unwrap()
                .text()
                .await
                .unwrap();
            (
                i,
                session_id,
                turns.into_iter().map(|t| t.request).collect::<Vec<_>>(),
                result,
            )
        }));
    }
    let mut runs = Vec::new();
    for gateway in gateways {
        runs.push(gateway.await.expect("a gateway"));
    }
    let elapsed = began.elapsed();
    let cycles: usize = runs.iter().map(|r| r.2.len()).sum();
    eprintln!(
        "{SESSIONS} sessions, {cycles} cycles over HTTP in {:.2} s",
        elapsed.as_secs_f64()
    );

    // Each session is its own engine's run, whatever the others did meanwhile.
    for (i, session_id, requests, result) in &runs {
        let (expected, expected_result) = engine_reference(
            &cell(*i),
            &task,
            &start,
            &mut gateway_sim(&cell(*i), *i as u64),
        );
        assert_eq!(requests, &expected, "session {session_id} of cell {i}");
        assert_eq!(
            Some(result),
            expected_result.as_ref(),
            "session {session_id}"
        );
    }
    let listed = server.get("/v1/sessions?state=running").await;
    assert_eq!(listed.json["sessions"].as_array().unwrap().len(), 0);
    let all = server.get("/v1/sessions").await;
    let all = all.json["sessions"].as_array().unwrap().clone();
    assert_eq!(all.len(), SESSIONS);
    for summary in &all {
        let id = summary["session_id"].as_i64().unwrap();
        let run = runs.iter().find(|r| r.1 == id).unwrap();
        assert_eq!(summary["cycles_used"], run.2.len());
    }
    server.stop().await;
}
