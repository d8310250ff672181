//! `GET /v1/sessions/{id}/events`: server-sent events that follow a session. The stream opens
//! with the session as it is, sends it again after every change (a measurement, an operator
//! command), and ends after the session has ended; it outlives the request timeout, and a
//! shutdown of the server ends it instead of waiting for it.

mod common;

use std::time::Duration;

use common::events::{EVENT_WAIT, Events};
use common::*;
use cycletune::api::Settings;
use reqwest::Method;
use serde_json::json;

#[tokio::test]
async fn the_stream_follows_measurements_and_commands_until_the_end() {
    let server = TestServer::start().await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let mut events = Events::open(&server, session_id).await;
    let (name, id, first) = events.next().await.expect("the current state");
    assert_eq!(name, "session");
    assert_eq!(id, "0:running");
    assert_eq!(
        first,
        server.get(&format!("/v1/sessions/{session_id}")).await.json
    );

    let mut sim = exact_sim(&cell, 9);
    for cycle in 1..=3u64 {
        drive_gateway(&server.client, &server.base, session_id, &mut sim, 1).await;
        let (_, id, body) = events.next().await.expect("an event per measurement");
        assert_eq!(body["progress"]["cycles_used"], cycle, "{body}");
        assert_eq!(id, format!("{cycle}:running"));
        assert_eq!(
            body,
            server.get(&format!("/v1/sessions/{session_id}")).await.json
        );
    }
    let pause = format!("/v1/sessions/{session_id}/pause");
    server.json(Method::POST, &pause, &json!({})).await;
    let (_, _, body) = events.next().await.expect("an event for the pause");
    assert_eq!(body["state"], "paused");
    let cancel = format!("/v1/sessions/{session_id}/cancel");
    server.json(Method::POST, &cancel, &json!({})).await;
    let (_, id, body) = events.next().await.expect("an event for the cancel");
    assert_eq!(body["state"], "cancelled");
    assert_eq!(id, "3:cancelled");
    assert!(
        events.next().await.is_none(),
        "the stream ends with the session"
    );

    // An ended session: its final state, then the end.
    let mut events = Events::open(&server, session_id).await;
    let (_, _, body) = events.next().await.expect("the final state");
    assert_eq!(body["state"], "cancelled");
    assert!(events.next().await.is_none());

    let reply = server.get("/v1/sessions/77/events").await;
    assert_problem(&reply, 404, None);
}

#[tokio::test]
async fn the_stream_outlives_the_request_timeout_and_ends_at_shutdown() {
    let server = TestServer::start_with(Settings {
        request_timeout: Duration::from_secs(1),
        ..Settings::default()
    })
    .await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let mut events = Events::open(&server, session_id).await;
    events.next().await.expect("the current state");
    // Longer than the request timeout: the stream is still open and still follows.
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let mut sim = exact_sim(&cell, 9);
    drive_gateway(&server.client, &server.base, session_id, &mut sim, 1).await;
    let (_, _, body) = events.next().await.expect("an event after the timeout");
    assert_eq!(body["progress"]["cycles_used"], 1);

    // A graceful shutdown ends the open stream rather than waiting for the session to end.
    tokio::time::timeout(EVENT_WAIT, server.stop())
        .await
        .expect("the server stops with a stream open");
    assert!(events.next().await.is_none(), "the stream ended");
}
