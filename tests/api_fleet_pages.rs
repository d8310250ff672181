//! `GET /v1/fleet` and `GET /v1/sessions` a page at a time: filters by state, cell and name
//! return exactly the matching rows; an `ETag` sent back in `If-None-Match` is answered 304
//! while nothing changed, and 200 with a new `ETag` once something did.

mod common;

use common::*;
use reqwest::Method;
use serde_json::{Value, json};

async fn get_with(server: &TestServer, path: &str, etag: Option<&str>) -> Reply {
    let mut request = server.client.get(format!("{}{path}", server.base));
    if let Some(etag) = etag {
        request = request.header("if-none-match", etag);
    }
    read_reply(request.send().await.unwrap()).await
}

fn etag(reply: &Reply) -> String {
    reply
        .headers
        .get("etag")
        .expect("an ETag")
        .to_str()
        .unwrap()
        .to_owned()
}

fn cell_ids(reply: &Reply) -> Vec<i64> {
    reply.json["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["cell_id"].as_i64().unwrap())
        .collect()
}

fn session_ids(reply: &Reply) -> Vec<i64> {
    reply.json["sessions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["session_id"].as_i64().unwrap())
        .collect()
}

#[tokio::test]
async fn the_fleet_filters_pages_and_answers_304_while_unchanged() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    // Cells: Press-A (running), press-b (cancelled), Welder (running), idle (no session).
    let mut cells = Vec::new();
    let mut sessions = Vec::new();
    for name in ["Press-A", "press-b", "Welder"] {
        let cell = with(pick_and_place_cell(), "/name", json!(name));
        let (cell_id, _, session_id) =
            start_session(&server, &cell, &pick_and_place_task(), &start).await;
        cells.push(cell_id);
        sessions.push(session_id);
    }
    let cancel = format!("/v1/sessions/{}/cancel", sessions[1]);
    assert_eq!(
        server.json(Method::POST, &cancel, &json!({})).await.status,
        200
    );
    let idle = server
        .create("/v1/cells", &with(cell_example(), "/name", json!("idle")))
        .await["cell_id"]
        .as_i64()
        .unwrap();
    cells.push(idle);

    let all = server.get("/v1/fleet").await;
    assert_eq!(all.status, 200, "{}", all.text);
    assert_eq!(cell_ids(&all), cells);
    let cases: Vec<(String, Vec<i64>)> = vec![
        ("state=running".into(), vec![cells[0], cells[2]]),
        ("state=cancelled".into(), vec![cells[1]]),
        ("state=paused".into(), vec![]),
        ("q=press".into(), vec![cells[0], cells[1]]),
        ("q=PRESS-&state=running".into(), vec![cells[0]]),
        ("q=zz".into(), vec![]),
        (format!("cell={}", cells[2]), vec![cells[2]]),
        ("limit=2".into(), vec![cells[0], cells[1]]),
        (
            format!("after={}&limit=2", cells[1]),
            vec![cells[2], cells[3]],
        ),
        (format!("after={}", cells[3]), vec![]),
    ];
    for (query, expected) in &cases {
        let reply = server.get(&format!("/v1/fleet?{query}")).await;
        assert_eq!(reply.status, 200, "{query}: {}", reply.text);
        assert_eq!(&cell_ids(&reply), expected, "{query}");
    }
    for bad in ["state=sleeping", "cell=0", "limit=0", "colour=red"] {
        let reply = server.get(&format!("/v1/fleet?{bad}")).await;
        let field = bad.split('=').next().unwrap();
        assert_problem(&reply, 422, Some(field));
    }

    // Unchanged: 304 without a body, the same ETag.
    let first = etag(&all);
    let again = get_with(&server, "/v1/fleet", Some(&first)).await;
    assert_eq!(again.status, 304);
    assert!(again.text.is_empty());
    assert_eq!(etag(&again), first);
    let listed = get_with(&server, "/v1/fleet", Some(&format!("\"x\", W/{first}"))).await;
    assert_eq!(listed.status, 304, "a list of tags, compared weakly");
    // Another page has another tag.
    let page = server.get("/v1/fleet?limit=1").await;
    assert_ne!(etag(&page), first);
    assert_eq!(
        get_with(&server, "/v1/fleet?limit=1", Some(&first))
            .await
            .status,
        200
    );

    // A measurement changes the fleet: 200 with a new ETag, then 304 for that one.
    let mut sim = exact_sim(&pick_and_place_cell(), 3);
    drive_gateway(&server.client, &server.base, sessions[0], &mut sim, 1).await;
    let changed = get_with(&server, "/v1/fleet", Some(&first)).await;
    assert_eq!(changed.status, 200);
    let second = etag(&changed);
    assert_ne!(second, first);
    assert_eq!(
        changed.json["cells"][0]["session"]["progress"]["cycles_used"],
        1
    );
    assert_eq!(
        get_with(&server, "/v1/fleet", Some(&second)).await.status,
        304
    );
    // So does renaming a cell.
    let renamed = with(cell_example(), "/name", json!("idle-2"));
    assert_eq!(
        server
            .json(Method::PUT, &format!("/v1/cells/{idle}"), &renamed)
            .await
            .status,
        200
    );
    let third = etag(&get_with(&server, "/v1/fleet", None).await);
    assert_eq!(
        get_with(&server, "/v1/fleet", Some(&third)).await.status,
        304
    );
    // An operator's command, which goes through the session's engine: the old tag is stale
    // at once, for the fleet and for the session list alike.
    let listed = get_with(&server, "/v1/sessions", None).await;
    let paused = server
        .send(
            Method::POST,
            &format!("/v1/sessions/{}/pause", sessions[0]),
            None,
            None,
        )
        .await;
    assert_eq!(paused.status, 200, "{}", paused.text);
    let after = get_with(&server, "/v1/fleet", Some(&third)).await;
    assert_eq!(after.status, 200);
    assert_eq!(after.json["cells"][0]["session"]["state"], "paused");
    let after = get_with(&server, "/v1/sessions", Some(&etag(&listed))).await;
    assert_eq!(after.status, 200);
    assert_eq!(after.json["sessions"][0]["state"], "paused");
    server.stop().await;
}

#[tokio::test]
async fn the_session_list_filters_by_cell_name_and_answers_304_while_unchanged() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let mut sessions = Vec::new();
    let mut cells = Vec::new();
    for name in ["Line-1 robot", "line-2 robot", "Paint"] {
        let cell = with(pick_and_place_cell(), "/name", json!(name));
        let (cell_id, _, session_id) =
            start_session(&server, &cell, &pick_and_place_task(), &start).await;
        cells.push(cell_id);
        sessions.push(session_id);
    }
    let cancel = format!("/v1/sessions/{}/cancel", sessions[0]);
    assert_eq!(
        server.json(Method::POST, &cancel, &json!({})).await.status,
        200
    );
    let cases: Vec<(String, Vec<i64>)> = vec![
        ("q=line".into(), vec![sessions[0], sessions[1]]),
        ("q=LINE&state=running".into(), vec![sessions[1]]),
        ("q=paint".into(), vec![sessions[2]]),
        ("q=robot&limit=1".into(), vec![sessions[0]]),
        (format!("q=robot&after={}", sessions[0]), vec![sessions[1]]),
        (format!("cell={}&q=line", cells[2]), vec![]),
        ("state=cancelled".into(), vec![sessions[0]]),
    ];
    for (query, expected) in &cases {
        let reply = server.get(&format!("/v1/sessions?{query}")).await;
        assert_eq!(reply.status, 200, "{query}: {}", reply.text);
        assert_eq!(&session_ids(&reply), expected, "{query}");
    }
    let long = "x".repeat(201);
    assert_problem(
        &server.get(&format!("/v1/sessions?q={long}")).await,
        422,
        Some("q"),
    );

    let all = server.get("/v1/sessions").await;
    let tag = etag(&all);
    assert_eq!(
        get_with(&server, "/v1/sessions", Some(&tag)).await.status,
        304
    );
    let mut sim = exact_sim(&pick_and_place_cell(), 4);
    drive_gateway(&server.client, &server.base, sessions[1], &mut sim, 1).await;
    let changed = get_with(&server, "/v1/sessions", Some(&tag)).await;
    assert_eq!(changed.status, 200);
    assert_ne!(etag(&changed), tag);
    let row: &Value = &changed.json["sessions"][1];
    assert_eq!(row["cycles_used"], 1);
    server.stop().await;
}

#[tokio::test]
async fn a_search_with_a_control_character_is_refused_on_every_list() {
    let server = TestServer::start().await;
    for (path, field) in [
        ("/v1/fleet?q=press%00", "q"),
        ("/v1/sessions?q=%0Aline", "q"),
        ("/v1/audit?actor=eng%00", "actor"),
        ("/v1/audit?path=/v1/cells%00", "path"),
    ] {
        let reply = server
            .send_as(Some(&server.tokens.admin), Method::GET, path, None, &[])
            .await;
        assert_problem(&reply, 422, Some(field));
    }
    server.stop().await;
}
