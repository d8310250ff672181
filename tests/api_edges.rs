//! Over HTTP, the edges of issue 13: numbers beyond their plausible ranges, costs beyond what a
//! request may take, and connections that never finish are refused or closed by name, and
//! change nothing.

mod common;

use std::time::Duration;

use common::*;
use reqwest::Method;
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

/// The pending cycle number of a session.
async fn pending_cycle(server: &TestServer, session_id: i64) -> u64 {
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_eq!(next.status, 200, "{}", next.text);
    next.json["cycle"].as_u64().unwrap()
}

#[tokio::test]
async fn measurements_beyond_plausible_magnitudes_are_refused_by_name() {
    let server = TestServer::start().await;
    let (_, session_id) = pick_and_place_session(&server).await;
    let cycle = pending_cycle(&server, session_id).await;
    let before = server.snapshot().await;
    let status_before = server.get(&format!("/v1/sessions/{session_id}")).await.json;
    let completed = |cycle_time_s: f64, torque: Value| {
        json!({"status": "completed", "cycle": cycle, "cycle_time_s": cycle_time_s,
               "duty": {"kind": "mean_squares", "mean_sq_torque": torque,
                        "mean_sq_velocity": [1.0, 1.0, 1.0]}})
    };
    for (body, field) in [
        // 1e308 s used to start the session on a nominal of 1e308 s with null constraints.
        (completed(1e308, json!([10.0, 10.0, 10.0])), "cycle_time_s"),
        (completed(2e6, json!([10.0, 10.0, 10.0])), "cycle_time_s"),
        (
            completed(4.0, json!([10.0, 1e13, 10.0])),
            "duty.mean_sq_torque[1]",
        ),
        (
            json!({"status": "aborted", "cycle": cycle, "reason": "x".repeat(1001)}),
            "reason",
        ),
    ] {
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/sessions/{session_id}/cycles"),
                &body,
            )
            .await;
        assert_problem(&reply, 422, Some(field));
    }
    assert_eq!(server.snapshot().await, before);
    let status_after = server.get(&format!("/v1/sessions/{session_id}")).await.json;
    assert_eq!(status_after, status_before);
    // At the bounds themselves, an abort reason is kept whole.
    let reason = "é".repeat(1000);
    let reply = server
        .json(
            Method::POST,
            &format!("/v1/sessions/{session_id}/cycles"),
            &json!({"status": "aborted", "cycle": cycle, "reason": reason}),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
}

#[tokio::test]
async fn identification_beyond_plausible_ranges_is_refused_by_name() {
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &cell_example()).await["cell_id"]
        .as_i64()
        .unwrap();
    let path = format!("/v1/cells/{cell_id}/thermal-identification");
    let runs = example("/v1/cells/{cell_id}/thermal-identification", "post");
    let before = server.snapshot().await;
    for (body, field) in [
        // The t quantile of 0.9999999999999999 overflowed the interval ends to null.
        (
            with(runs.clone(), "/confidence", json!(0.9999999999999999)),
            "confidence",
        ),
        (with(runs.clone(), "/confidence", json!(0.3)), "confidence"),
        (
            with(
                runs.clone(),
                "/runs/0/stabilized_temperature_c/0",
                json!(1e308),
            ),
            "runs[0].stabilized_temperature_c[0]",
        ),
        (
            with(
                runs.clone(),
                "/runs/2/stabilized_temperature_c/1",
                json!(-1e308),
            ),
            "runs[2].stabilized_temperature_c[1]",
        ),
        (
            with(runs.clone(), "/runs/1/ambient_temperature_c", json!(500.0)),
            "runs[1].ambient_temperature_c",
        ),
        (
            with(runs.clone(), "/runs/3/mean_sq_torque/0", json!(1e308)),
            "runs[3].mean_sq_torque[0]",
        ),
    ] {
        let reply = server.json(Method::POST, &path, &body).await;
        assert_problem(&reply, 422, Some(field));
    }
    assert_eq!(server.snapshot().await, before);
    // The bounds of the confidence range are served, with finite intervals.
    for confidence in [0.5, 0.999_999] {
        let body = with(runs.clone(), "/confidence", json!(confidence));
        let reply = server.json(Method::POST, &path, &body).await;
        assert_eq!(reply.status, 200, "{}", reply.text);
        assert!(!reply.text.contains("null"), "{}", reply.text);
    }
}

/// A closed task of `motions` motions for the pick-and-place cell, back and forth between two
/// poses.
fn long_task(motions: usize) -> Value {
    let (a, b) = ([-1.2, 0.3, -0.5], [1.1, -0.2, 0.6]);
    let motion = |k: usize| {
        let (start, end) = if k.is_multiple_of(2) { (a, b) } else { (b, a) };
        json!({"start": start, "end": end, "dwell_s": 0.1,
               "nominal": {"acceleration_pct": 40.0, "velocity_pct": 50.0,
                           "deceleration_pct": 40.0}})
    };
    json!({"name": format!("shuttle-{motions}"), "motions": (0..motions).map(motion).collect::<Vec<_>>()})
}

#[tokio::test]
async fn costs_beyond_the_documented_limits_are_refused_by_name() {
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &pick_and_place_cell()).await["cell_id"]
        .as_i64()
        .unwrap();
    let before = server.snapshot().await;
    let reply = server
        .json(
            Method::POST,
            &format!("/v1/cells/{cell_id}/tasks"),
            &long_task(cycletune::cell::MAX_TASK_MOTIONS + 2),
        )
        .await;
    assert_problem(&reply, 422, Some("motions"));
    assert_eq!(server.snapshot().await, before);

    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(100))
        .await["task_id"]
        .as_i64()
        .unwrap();
    // A history of 100 motions' settings for every cycle is bounded too: 2 500 cycles.
    let before = server.snapshot().await;
    let start = json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"},
                       "stop": {"max_cycles": 2501}});
    let reply = server
        .json(
            Method::POST,
            &format!("/v1/cells/{cell_id}/sessions"),
            &start,
        )
        .await;
    assert_problem(&reply, 422, Some("stop.max_cycles"));
    assert_detail_contains(&reply, "at most 2500 for this task");
    assert_eq!(server.snapshot().await, before);

    // 100 motions × 2001 samples would answer hundreds of megabytes; 500 per motion is the most.
    let session = server
        .create(
            &format!("/v1/cells/{cell_id}/sessions"),
            &json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"}}),
        )
        .await;
    let session_id = session["session_id"].as_i64().unwrap();
    let profiles = |samples: usize| format!("/v1/sessions/{session_id}/profiles?samples={samples}");
    let reply = server.get(&profiles(2001)).await;
    assert_problem(&reply, 422, Some("samples"));
    assert_detail_contains(&reply, "at most 500 per motion");
    let reply = server.get(&profiles(500)).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(
        reply.json["current"]["motions"].as_array().unwrap().len(),
        100
    );
    assert!(reply.text.len() < 40 << 20, "{} bytes", reply.text.len());
}

#[tokio::test]
async fn a_spline_session_is_bounded_by_motions_times_knots_squared() {
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &pick_and_place_cell()).await["cell_id"]
        .as_i64()
        .unwrap();
    for (motions, most) in [(2, 64), (10, 32), (40, 16), (100, 10)] {
        assert_eq!(cycletune::session::max_session_knots(motions), most);
        let task_id = server
            .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(motions))
            .await["task_id"]
            .as_i64()
            .unwrap();
        let before = server.snapshot().await;
        let start = json!({"task_id": task_id, "generator": {"kind": "spline", "knots": most + 1}});
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/cells/{cell_id}/sessions"),
                &start,
            )
            .await;
        assert_problem(&reply, 422, Some("generator.knots"));
        if most < cycletune::session::MAX_SESSION_KNOTS {
            assert_detail_contains(&reply, &format!("at most {most} for this task"));
        } else {
            assert_detail_contains(&reply, &format!("must be in [4, {most}]"));
        }
        assert_eq!(server.snapshot().await, before);
    }
    // A convex session does not use its knots, but they stay within the contract's range.
    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(2))
        .await["task_id"]
        .as_i64()
        .unwrap();
    let before = server.snapshot().await;
    for knots in [3, 65] {
        let generator = json!({"kind": "spline", "solver": "convex", "knots": knots});
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/cells/{cell_id}/sessions"),
                &json!({"task_id": task_id, "generator": generator}),
            )
            .await;
        assert_problem(&reply, 422, Some("generator.knots"));
        assert_eq!(server.snapshot().await, before);
    }
}

#[tokio::test]
async fn a_convex_session_is_bounded_by_motions_times_grid_points() {
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &pick_and_place_cell()).await["cell_id"]
        .as_i64()
        .unwrap();
    for (motions, most) in [(4, 125), (10, 50), (18, 27)] {
        assert_eq!(cycletune::session::max_session_grid_points(motions), most);
        let task_id = server
            .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(motions))
            .await["task_id"]
            .as_i64()
            .unwrap();
        let before = server.snapshot().await;
        let generator = json!({"kind": "spline", "solver": "convex", "grid_points": most + 1});
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/cells/{cell_id}/sessions"),
                &json!({"task_id": task_id, "generator": generator}),
            )
            .await;
        assert_problem(&reply, 422, Some("generator.grid_points"));
        assert_detail_contains(&reply, &format!("at most {most} for this task"));
        assert_eq!(server.snapshot().await, before);
    }
    // No convex motions at all where even the smallest grid costs too much per cycle.
    assert_eq!(cycletune::session::max_session_grid_points(64), 7);
    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(64))
        .await["task_id"]
        .as_i64()
        .unwrap();
    let before = server.snapshot().await;
    let reply = server
        .json(
            Method::POST,
            &format!("/v1/cells/{cell_id}/sessions"),
            &json!({"task_id": task_id, "generator": {"kind": "spline", "solver": "convex", "grid_points": 8}}),
        )
        .await;
    assert_problem(&reply, 422, Some("generator.solver"));
    assert_detail_contains(&reply, "at most 62 motions");
    assert_eq!(server.snapshot().await, before);
    // Outside [8, 400] whatever the task.
    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(2))
        .await["task_id"]
        .as_i64()
        .unwrap();
    for grid_points in [json!(7), json!(401), json!(-1), json!(1.5), json!("100")] {
        let before = server.snapshot().await;
        let generator = json!({"kind": "spline", "solver": "convex", "grid_points": grid_points});
        let reply = server
            .json(
                Method::POST,
                &format!("/v1/cells/{cell_id}/sessions"),
                &json!({"task_id": task_id, "generator": generator}),
            )
            .await;
        assert_eq!(reply.status, 422, "{grid_points}: {}", reply.text);
        assert_eq!(server.snapshot().await, before);
    }
    let generator = json!({"kind": "spline", "solver": "simplex"});
    let reply = server
        .json(
            Method::POST,
            &format!("/v1/cells/{cell_id}/sessions"),
            &json!({"task_id": task_id, "generator": generator}),
        )
        .await;
    assert_eq!(reply.status, 422, "{}", reply.text);
}

#[tokio::test]
async fn a_session_at_the_largest_allowed_settings_answers_its_cycles_within_the_timeout() {
    // The default request timeout, 30 s, and the costliest spline work a session may ask for:
    // 10 motions of 32 knots (motions × knots² = 10 240).
    let server = TestServer::start().await;
    let cell = pick_and_place_cell();
    let start = json!({"generator": {"kind": "spline", "knots": 32}});
    let (_, _, session_id) = start_session(&server, &cell, &long_task(10), &start).await;
    let mut sim = exact_sim(&cell, 2);
    // Every post is answered 200 (the helper asserts it): the nominal's repeats, then the
    // first spline cycles, each computed when the measurement before it is posted.
    let turns = drive_gateway(&server.client, &server.base, session_id, &mut sim, 5).await;
    assert_eq!(turns.len(), 5);
    let last: cycletune::session::CycleRequest = serde_json::from_str(&turns[4].request).unwrap();
    assert_ne!(last.purpose, cycletune::session::CyclePurpose::Nominal);
}

/// A server with the given connection settings, and its `host:port`.
async fn server_with(connections: cycletune::api::ConnectionSettings) -> (TestServer, String) {
    let server = TestServer::start_with(cycletune::api::Settings {
        connections,
        ..Default::default()
    })
    .await;
    let address = server.base.trim_start_matches("http://").to_owned();
    (server, address)
}

#[tokio::test]
async fn a_slow_body_is_answered_408_and_changes_nothing() {
    let (server, address) = server_with(cycletune::api::ConnectionSettings {
        body_timeout: Duration::from_secs(1),
        ..Default::default()
    })
    .await;
    let before = server.snapshot().await;
    let mut stream = TcpStream::connect(&address).await.unwrap();
    let head = format!(
        "POST /v1/cells HTTP/1.1\r\nhost: {address}\r\nauthorization: Bearer {}\r\n\
         content-type: application/json\r\ncontent-length: 4096\r\n\r\n{{\"name\":",
        server.tokens.engineer
    );
    stream.write_all(head.as_bytes()).await.unwrap();
    // The rest of the body never comes.
    let mut answer = Vec::new();
    tokio::time::timeout(Duration::from_secs(60), stream.read_to_end(&mut answer))
        .await
        .expect("the server answers a stalled body")
        .unwrap();
    let answer = String::from_utf8_lossy(&answer);
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(answer.contains("application/problem+json"), "{answer}");
    assert_eq!(server.snapshot().await, before);
}

#[tokio::test]
async fn unfinished_headers_are_closed_after_the_header_timeout() {
    let (server, address) = server_with(cycletune::api::ConnectionSettings {
        header_timeout: Duration::from_secs(1),
        ..Default::default()
    })
    .await;
    let mut stream = TcpStream::connect(&address).await.unwrap();
    stream
        .write_all(b"GET /healthz HTTP/1.1\r\nhost: x\r\n")
        .await
        .unwrap();
    let mut rest = Vec::new();
    let closed = tokio::time::timeout(Duration::from_secs(60), stream.read_to_end(&mut rest)).await;
    assert!(
        closed.is_ok(),
        "a connection whose headers never end stays open"
    );
    let health = server.get("/healthz").await;
    assert_eq!(health.status, 200, "{}", health.text);
}

#[tokio::test]
async fn connections_beyond_the_limit_wait_for_a_free_slot() {
    let (server, address) = server_with(cycletune::api::ConnectionSettings {
        max_connections: 3,
        header_timeout: Duration::from_secs(300),
        ..Default::default()
    })
    .await;
    // Three connections that have not finished their headers take every slot.
    let mut idle = Vec::new();
    for _ in 0..3 {
        let mut stream = TcpStream::connect(&address).await.unwrap();
        stream
            .write_all(b"GET /healthz HTTP/1.1\r\nhost: x\r\n")
            .await
            .unwrap();
        idle.push(stream);
    }
    let client = server.client.clone();
    let url = format!("{}/healthz", server.base);
    let waiting = tokio::spawn(async move { client.get(url).send().await.map(|r| r.status()) });
    tokio::time::sleep(Duration::from_millis(1500)).await;
    assert!(!waiting.is_finished(), "a fourth connection was served");
    // One idle client finishes its request: its slot serves the waiting one.
    let mut first = idle.remove(0);
    first.write_all(b"connection: close\r\n\r\n").await.unwrap();
    let mut answer = Vec::new();
    first.read_to_end(&mut answer).await.unwrap();
    assert!(String::from_utf8_lossy(&answer).starts_with("HTTP/1.1 200"));
    let status = tokio::time::timeout(Duration::from_secs(60), waiting)
        .await
        .expect("the waiting connection is served once a slot is free")
        .unwrap()
        .unwrap();
    assert_eq!(status, 200);
}

#[tokio::test]
async fn a_session_start_sets_up_its_engine_before_it_takes_the_write_lock() {
    // Another writer holds the database's write lock. A start whose engine set-up refuses the
    // spec is answered from the set-up alone: it never waited for the lock, so neither does a
    // start that succeeds while it sets up its engine.
    let server = TestServer::start().await;
    let cell_id = server.create("/v1/cells", &pick_and_place_cell()).await["cell_id"]
        .as_i64()
        .unwrap();
    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), &long_task(100))
        .await["task_id"]
        .as_i64()
        .unwrap();
    let before = server.snapshot().await;
    let writer = server.store.write().await.unwrap();
    let start = json!({"task_id": task_id, "generator": {"kind": "spline", "knots": 11}});
    let reply = tokio::time::timeout(
        Duration::from_secs(60),
        server.json(
            Method::POST,
            &format!("/v1/cells/{cell_id}/sessions"),
            &start,
        ),
    )
    .await
    .expect("the start answers while another writer holds the lock");
    assert_problem(&reply, 422, Some("generator.knots"));
    drop(writer);
    assert_eq!(server.snapshot().await, before);
}

#[tokio::test]
async fn lists_answer_a_page_at_a_time() {
    let server = TestServer::start().await;
    let mut cells = Vec::new();
    for k in 0..5 {
        let cell = with(pick_and_place_cell(), "/name", json!(format!("cell-{k}")));
        cells.push(
            server.create("/v1/cells", &cell).await["cell_id"]
                .as_i64()
                .unwrap(),
        );
    }
    let keys = |reply: &Reply, list: &str, key: &str| -> Vec<i64> {
        assert_eq!(reply.status, 200, "{}", reply.text);
        reply.json[list]
            .as_array()
            .unwrap()
            .iter()
            .map(|row| row[key].as_i64().unwrap())
            .collect()
    };
    // Two pages of two and a last one of one, in key order, none missed or repeated.
    let mut seen = Vec::new();
    let mut after = 0;
    loop {
        let page = server
            .get(&format!("/v1/cells?limit=2&after={after}"))
            .await;
        let page = keys(&page, "cells", "cell_id");
        assert!(page.len() <= 2);
        let Some(last) = page.last().copied() else {
            break;
        };
        seen.extend(page);
        after = last;
    }
    assert_eq!(seen, cells);
    // The default page holds them all; the tasks and sessions lists page alike.
    assert_eq!(
        keys(&server.get("/v1/cells").await, "cells", "cell_id"),
        cells
    );
    let task_path = format!("/v1/cells/{}/tasks", cells[0]);
    let mut tasks = Vec::new();
    for k in 0..3 {
        let task = with(pick_and_place_task(), "/name", json!(format!("task-{k}")));
        tasks.push(
            server.create(&task_path, &task).await["task_id"]
                .as_i64()
                .unwrap(),
        );
    }
    let page = server
        .get(&format!("{task_path}?after={}&limit=5", tasks[0]))
        .await;
    assert_eq!(keys(&page, "tasks", "task_id"), tasks[1..]);
    let page = server.get("/v1/sessions?limit=1000&after=0").await;
    assert_eq!(keys(&page, "sessions", "session_id"), Vec::<i64>::new());
    for (query, field) in [
        ("/v1/cells?limit=0", "limit"),
        ("/v1/cells?limit=1001", "limit"),
        ("/v1/cells?after=-1", "after"),
        ("/v1/cells?page=2", "page"),
        ("/v1/sessions?limit=x", "limit"),
    ] {
        assert_problem(&server.get(query).await, 422, Some(field));
    }
    let reply = server.get(&format!("{task_path}?after=1.5")).await;
    assert_problem(&reply, 422, Some("after"));
}
