//! `cycletune serve` ends within its shutdown grace period when SIGTERM arrives while a long
//! computation runs (issue 13): the process does not wait for the computation to finish.

mod common;

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use common::*;
use serde_json::json;

/// A free loopback port (bound and released; the server binds it right after).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Kills the server if the test fails before it ends.
struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_during_a_long_computation_ends_the_process_within_the_grace_period() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let base = format!("http://127.0.0.1:{port}");
    let mut server = Server(
        Command::new(env!("CARGO_BIN_EXE_cycletune"))
            .args(["serve", "--listen", &format!("127.0.0.1:{port}")])
            .arg("--database")
            .arg(dir.path().join("cycletune.db"))
            .args(["--shutdown-grace", "1"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the binary starts"),
    );
    let client = reqwest::Client::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    while client.get(format!("{base}/healthz")).send().await.is_err() {
        assert!(Instant::now() < deadline, "the server never listened");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // The costliest spline session a task of two motions may start: each cycle after the
    // nominal takes seconds to compute.
    let cell = pick_and_place_cell();
    let post = |path: String, body: serde_json::Value| {
        let client = client.clone();
        async move {
            let reply = client.post(path).json(&body).send().await.unwrap();
            assert!(
                reply.status().is_success(),
                "{}",
                reply.text().await.unwrap()
            );
            reply.json::<serde_json::Value>().await.unwrap()
        }
    };
    let cell_id = post(format!("{base}/v1/cells"), cell.clone()).await["cell_id"]
        .as_i64()
        .unwrap();
    let task = json!({"name": "out-and-back", "motions": [
        {"start": [-1.2, 0.3, -0.5], "end": [1.1, -0.2, 0.6], "dwell_s": 0.1,
         "nominal": {"acceleration_pct": 40.0, "velocity_pct": 50.0, "deceleration_pct": 40.0}},
        {"start": [1.1, -0.2, 0.6], "end": [-1.2, 0.3, -0.5], "dwell_s": 0.1,
         "nominal": {"acceleration_pct": 40.0, "velocity_pct": 50.0, "deceleration_pct": 40.0}}]});
    let task_id = post(format!("{base}/v1/cells/{cell_id}/tasks"), task).await["task_id"]
        .as_i64()
        .unwrap();
    let session = post(
        format!("{base}/v1/cells/{cell_id}/sessions"),
        json!({"task_id": task_id, "generator": {"kind": "spline", "knots": 64}}),
    )
    .await;
    let session_id = session["session_id"].as_i64().unwrap();
    let mut sim = exact_sim(&cell, 1);
    // The nominal's repeats are quick; the post that completes them starts the long part.
    let mut posting = None;
    for _ in 0..3 {
        let next: cycletune::session::CycleRequest = client
            .get(format!("{base}/v1/sessions/{session_id}/next"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        let measurement = sim.run(&next).unwrap();
        let request = client
            .post(format!("{base}/v1/sessions/{session_id}/cycles"))
            .json(&measurement)
            .send();
        if next.sample + 1 < 3 {
            assert!(request.await.unwrap().status().is_success());
        } else {
            posting = Some(tokio::spawn(request));
        }
    }
    let posting = posting.expect("the nominal has three samples");
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert!(
        !posting.is_finished(),
        "the computation ended before the signal"
    );
    let signalled = Instant::now();
    let status = Command::new("kill")
        .args(["-TERM", &server.0.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let deadline = signalled + Duration::from_secs(30);
    let exit = loop {
        if let Some(exit) = server.0.try_wait().unwrap() {
            break exit;
        }
        assert!(Instant::now() < deadline, "the process is still running");
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    let took = signalled.elapsed();
    assert!(exit.success(), "{exit:?}");
    // The grace period is 1 s; the computation alone takes several.
    assert!(
        took < Duration::from_secs(5),
        "ended {took:?} after SIGTERM"
    );
}
