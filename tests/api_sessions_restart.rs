//! Sessions survive the death of the service: the `cycletune` binary is killed (SIGKILL) in the
//! middle of a session, restarted on the same database, and the session finished. The sequence
//! of cycle requests and the final result are identical, byte for byte, to an uninterrupted
//! run; the pending cycle offered after a restart is the very one offered before.

mod common;

use common::process::ServerProcess;
use common::*;
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use serde_json::{Value, json};

async fn post(client: &reqwest::Client, url: String, body: &Value) -> Value {
    let reply = client.post(url).json(body).send().await.unwrap();
    assert!(reply.status().is_success(), "{}", reply.status());
    reply.json().await.unwrap()
}

async fn get_text(client: &reqwest::Client, url: String) -> (u16, String) {
    let reply = client.get(url).send().await.unwrap();
    (reply.status().as_u16(), reply.text().await.unwrap())
}

fn noisy_sim(cell: &Value) -> SimulatedCell {
    SimulatedCell::new(
        &cell_model(cell),
        Perturbation {
            plc_wait_s: 0.12,
            cycle_time_jitter_s: 0.002,
            torque_noise_std: 0.5,
            velocity_noise_std: 0.01,
            ..Perturbation::default()
        },
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        2024,
    )
    .unwrap()
}

async fn kill_and_restart(start: Value, kill_after: [usize; 2]) {
    let (cell, task) = (pick_and_place_cell(), pick_and_place_task());

    // The uninterrupted run.
    let reference = TestServer::start().await;
    let (_, _, id) = start_session(&reference, &cell, &task, &start).await;
    let turns = drive_gateway(
        &reference.client,
        &reference.base,
        id,
        &mut noisy_sim(&cell),
        10_000,
    )
    .await;
    let expected: Vec<String> = turns.into_iter().map(|t| t.request).collect();
    let expected_result = reference
        .get(&format!("/v1/sessions/{id}/result"))
        .await
        .text;
    reference.stop().await;
    assert!(
        expected.len() > kill_after[1] + 2,
        "the session must outlast the kills: {} cycles",
        expected.len()
    );
    // ...which is the engine's own run.
    let (engine_requests, engine_result) =
        engine_reference(&cell, &task, &start, &mut noisy_sim(&cell));
    assert_eq!(expected, engine_requests);
    assert_eq!(Some(expected_result.clone()), engine_result);

    // The same session, killed twice.
    let dir = TestDir::new();
    let database = dir.database_arg();
    let client = reqwest::Client::new();
    let mut sim = noisy_sim(&cell);
    let mut seen: Vec<String> = Vec::new();

    let server = ServerProcess::start(&database);
    let cell_id = post(&client, format!("{}/v1/cells", server.base), &cell).await["cell_id"]
        .as_i64()
        .unwrap();
    let task_id = post(
        &client,
        format!("{}/v1/cells/{cell_id}/tasks", server.base),
        &task,
    )
    .await["task_id"]
        .as_i64()
        .unwrap();
    let body = with(start.clone(), "/task_id", json!(task_id));
    let id = post(
        &client,
        format!("{}/v1/cells/{cell_id}/sessions", server.base),
        &body,
    )
    .await["session_id"]
        .as_i64()
        .unwrap();
    let first = drive_gateway(&client, &server.base, id, &mut sim, kill_after[0]).await;
    seen.extend(first.into_iter().map(|t| t.request));
    // Killed between handing out a cycle and receiving its measurement.
    let (status, handed_out) =
        get_text(&client, format!("{}/v1/sessions/{id}/next", server.base)).await;
    assert_eq!(status, 200);
    server.kill();

    let server = ServerProcess::start(&database);
    let (status, offered) =
        get_text(&client, format!("{}/v1/sessions/{id}/next", server.base)).await;
    assert_eq!(status, 200);
    assert_eq!(
        offered, handed_out,
        "the very same pending cycle after a restart"
    );
    let more = drive_gateway(
        &client,
        &server.base,
        id,
        &mut sim,
        kill_after[1] - kill_after[0],
    )
    .await;
    seen.extend(more.into_iter().map(|t| t.request));
    // Killed right after a measurement was answered.
    server.kill();

    let server = ServerProcess::start(&database);
    let rest = drive_gateway(&client, &server.base, id, &mut sim, 10_000).await;
    seen.extend(rest.into_iter().map(|t| t.request));
    assert_eq!(seen.len(), expected.len());
    for (k, (got, want)) in seen.iter().zip(&expected).enumerate() {
        assert_eq!(got, want, "request of cycle {}", k + 1);
    }
    let (status, result) =
        get_text(&client, format!("{}/v1/sessions/{id}/result", server.base)).await;
    assert_eq!(status, 200);
    assert_eq!(result, expected_result);
    let (status, _) = get_text(&client, format!("{}/v1/sessions/{id}/next", server.base)).await;
    assert_eq!(status, 204);
    server.kill();

    // Ended sessions read the same after yet another restart (from the stored final view).
    let server = ServerProcess::start(&database);
    let (_, again) = get_text(&client, format!("{}/v1/sessions/{id}/result", server.base)).await;
    assert_eq!(again, expected_result);
}

#[tokio::test]
async fn bang_zero_bang_session_survives_sigkill() {
    kill_and_restart(
        json!({"generator": {"kind": "bang_zero_bang"},
               "stop": {"max_cycles": 60, "cycle_time_noise_s": 0.002}}),
        [9, 31],
    )
    .await;
}

#[tokio::test]
async fn spline_session_survives_sigkill() {
    kill_and_restart(
        json!({"generator": {"kind": "spline", "knots": 8},
               "stop": {"max_cycles": 24, "cycle_time_noise_s": 0.002}}),
        [4, 13],
    )
    .await;
}
