//! Grouped commits lose no acknowledged measurement: many gateways post at once to the
//! `cycletune` binary, so that their measurements share transactions, and the server is killed
//! (SIGKILL) while posts are in flight. After a restart on the same database every session holds
//! every measurement that was answered 200 (and at most the one in flight besides), and goes on
//! from there.

mod common;

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use common::process::ServerProcess;
use common::*;
use cycletune::sim::SimulatedCell;
use serde_json::{Value, json};

/// Sessions posting at once.
const SESSIONS: usize = 24;
/// Acknowledged measurements, over all sessions, before the kill.
const ACKNOWLEDGED_BEFORE_KILL: usize = 150;

fn cell(i: usize) -> Value {
    let cell = cell_example();
    let inertia = cell["robot"]["axes"][0]["inertia"].as_f64().unwrap() * (1.0 + 0.01 * i as f64);
    let cell = with(cell, "/robot/axes/0/inertia", json!(inertia));
    with(cell, "/name", json!(format!("cell-{i}")))
}

/// Posts `body` to `url` and reads the key `key` of what it created.
async fn created(client: &reqwest::Client, url: String, body: &Value, key: &str) -> i64 {
    let reply = client.post(url).json(body).send().await.unwrap();
    assert_eq!(reply.status(), 201);
    let body: Value = reply.json().await.unwrap();
    body[key].as_i64().unwrap()
}

/// Posts measurements of `session_id` until the server stops answering; the cycles answered 200.
async fn gateway(
    client: reqwest::Client,
    base: String,
    session_id: i64,
    mut sim: SimulatedCell,
    acknowledged: Arc<AtomicUsize>,
) -> Vec<u64> {
    let mut acked = Vec::new();
    loop {
        let Ok(next) = client
            .get(format!("{base}/v1/sessions/{session_id}/next"))
            .send()
            .await
        else {
            return acked;
        };
        if next.status() != 200 {
            return acked;
        }
        let Ok(text) = next.text().await else {
            return acked;
        };
        let request: cycletune::session::CycleRequest = serde_json::from_str(&text).unwrap();
        let measurement = sim.run(&request).unwrap();
        let Ok(posted) = client
            .post(format!("{base}/v1/sessions/{session_id}/cycles"))
            .json(&measurement)
            .send()
            .await
        else {
            return acked;
        };
        // An answer cut by the kill acknowledges nothing.
        if posted.status() == 200 && posted.bytes().await.is_ok() {
            acked.push(request.cycle);
            acknowledged.fetch_add(1, Ordering::SeqCst);
        } else {
            return acked;
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_kill_during_grouped_commits_loses_no_acknowledged_measurement() {
    let dir = TestDir::new();
    let database = dir.database_arg();
    let client = reqwest::Client::new();
    let server = ServerProcess::start(&database);
    let base = server.base.clone();
    let start = json!({"generator": {"kind": "bang_zero_bang"}, "stop": {"max_cycles": 10000}});
    let mut sessions = Vec::new();
    for i in 0..SESSIONS {
        let cell_json = cell(i);
        let cell_id = created(&client, format!("{base}/v1/cells"), &cell_json, "cell_id").await;
        let task_id = created(
            &client,
            format!("{base}/v1/cells/{cell_id}/tasks"),
            &task_example(),
            "task_id",
        )
        .await;
        let session_id = created(
            &client,
            format!("{base}/v1/cells/{cell_id}/sessions"),
            &with(start.clone(), "/task_id", json!(task_id)),
            "session_id",
        )
        .await;
        sessions.push((session_id, gateway_sim(&cell_json, i as u64)));
    }
    let acknowledged = Arc::new(AtomicUsize::new(0));
    let mut gateways = Vec::new();
    for (session_id, sim) in sessions {
        gateways.push((
            session_id,
            tokio::spawn(gateway(
                client.clone(),
                base.clone(),
                session_id,
                sim,
                acknowledged.clone(),
            )),
        ));
    }
    while acknowledged.load(Ordering::SeqCst) < ACKNOWLEDGED_BEFORE_KILL {
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    // SIGKILL with posts in flight: no graceful shutdown, no checkpoint.
    drop(server);
    let mut acked = Vec::new();
    for (session_id, handle) in gateways {
        acked.push((session_id, handle.await.unwrap()));
    }
    assert!(acked.iter().map(|(_, a)| a.len()).sum::<usize>() >= ACKNOWLEDGED_BEFORE_KILL);

    let server = ServerProcess::start(&database);
    for (session_id, cycles) in &acked {
        // Acknowledged cycles are 1, 2, ... in order.
        let expected: Vec<u64> = (1..=cycles.len() as u64).collect();
        assert_eq!(cycles, &expected);
        let reply = client
            .get(format!("{}/v1/sessions/{session_id}", server.base))
            .send()
            .await
            .unwrap();
        let body: Value = reply.json().await.unwrap();
        let used = body["progress"]["cycles_used"].as_u64().unwrap() as usize;
        assert!(
            used == cycles.len() || used == cycles.len() + 1,
            "session {session_id}: {used} cycles stored, {} acknowledged",
            cycles.len()
        );
        // It goes on from there.
        let next: Value = client
            .get(format!("{}/v1/sessions/{session_id}/next", server.base))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(next["cycle"].as_u64().unwrap() as usize, used + 1);
    }
}
