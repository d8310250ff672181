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
async fn a_search_with_a_control_character_or_an_overlong_cursor_is_refused() {
    let server = TestServer::start().await;
    let long_after = format!("/v1/fleet?after={}", "0".repeat(4001));
    for (path, field) in [
        (long_after.as_str(), "after"),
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

/// The dashboard's sort keys, computed here from the cells as the API shows them, apart from
/// the server's code: `(cell_id, key)` where keys compare as the page's `compareKeys` does.
#[derive(Debug, Clone, PartialEq, PartialOrd)]
enum Key {
    Alerts(i64, i64, Vec<u16>),
    Text(Vec<u16>),
    Number(f64),
}

/// What the page's `alertsOf` finds on a cell at `now_ms`: (over limit, failed, stalled), and
/// the worst thermal state (2 over, 1 near, 0 otherwise).
fn alerts(cell: &Value, now_ms: i64) -> ((bool, bool, bool), i64) {
    let session = &cell["session"];
    if session.is_null() {
        return ((false, false, false), 0);
    }
    let margins: Vec<f64> = session["progress"]["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_f64)
        .map(|c| -c)
        .collect();
    let rank = if margins.iter().any(|m| *m < 0.0) {
        2
    } else if margins.iter().any(|m| *m < 0.05) {
        1
    } else {
        0
    };
    let state = session["state"].as_str().unwrap();
    let updated = cycletune::store::audit::utc_millis(session["updated_at"].as_str().unwrap())
        .expect("updated_at is a time");
    let stalled = state == "running" && now_ms - updated > 5 * 60 * 1000;
    ((rank == 2, state == "failed", stalled), rank)
}

fn sort_key(sort: &str, cell: &Value, now_ms: i64) -> Key {
    let utf16 = |text: &str| text.encode_utf16().collect::<Vec<u16>>();
    let name = cell["name"].as_str().unwrap();
    let session = &cell["session"];
    match sort {
        "alerts" => {
            let ((over, failed, stalled), rank) = alerts(cell, now_ms);
            let count = i64::from(over) + i64::from(failed) + i64::from(stalled);
            Key::Alerts(-count, -rank, utf16(name))
        }
        "name" => Key::Text(utf16(&name.to_lowercase())),
        "state" => Key::Text(utf16(session["state"].as_str().unwrap_or("~"))),
        "gain" => Key::Number(
            session["progress"]["gain"]
                .as_f64()
                .map_or(f64::INFINITY, |g| -g),
        ),
        "margin" => Key::Number(
            session["progress"]["constraints"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(Value::as_f64)
                .map(|c| -c)
                .fold(f64::INFINITY, f64::min),
        ),
        other => panic!("no sort {other}"),
    }
}

fn now_ms() -> i64 {
    i64::try_from(
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_millis(),
    )
    .unwrap()
}

/// Every page of `query` under `limit`, following `next_after`: the cells in order, and the
/// summary of each page.
async fn walk(server: &TestServer, query: &str, limit: usize) -> (Vec<Value>, Vec<Value>) {
    let mut cells = Vec::new();
    let mut summaries = Vec::new();
    let mut after: Option<String> = None;
    for _ in 0..100 {
        let mut path = format!("/v1/fleet?{query}&limit={limit}");
        if let Some(after) = &after {
            path.push_str(&format!("&after={after}"));
        }
        let reply = server.get(&path).await;
        assert_eq!(reply.status, 200, "{path}: {}", reply.text);
        let page = reply.json["cells"].as_array().unwrap();
        assert!(page.len() <= limit, "{path}");
        cells.extend(page.iter().cloned());
        summaries.push(reply.json["summary"].clone());
        match reply.json["next_after"].as_str() {
            Some(next) => {
                assert_eq!(page.len(), limit, "{path}: only a full page has a next one");
                after = Some(next.to_owned());
            }
            None => return (cells, summaries),
        }
    }
    panic!("{query}: no last page");
}

#[tokio::test]
async fn the_fleet_sorts_and_counts_alerts_across_every_page() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    // Sessions after their nominal cycles: over its limit (34.3 °C), near it (34.6 °C), and
    // margins in between; one driven further for a gain.
    let mut measured = Vec::new();
    for (name, max_c) in [
        ("Paint-3", 34.3),
        ("press-1", 34.6),
        ("Press-2", 36.0),
        ("weld-9", 40.0),
        ("cut-4", 35.0),
        ("Glue-6", 38.0),
    ] {
        let (session_id, _) = nominal_session_with_limit(&server, name, max_c).await;
        measured.push(session_id);
    }
    let glue = with(
        with(pick_and_place_cell(), "/name", json!("Glue-6")),
        "/thermal/max_temperature_c",
        json!([38.0, 38.0]),
    );
    let mut sim = exact_sim(&glue, 1);
    for _ in 0..3 {
        gateway_turn(&server.client, &server.base, measured[5], &mut sim).await;
    }
    for ended in [measured[3], measured[4]] {
        let cancel = format!("/v1/sessions/{ended}/cancel");
        let reply = server.json(Method::POST, &cancel, &json!({})).await;
        assert_eq!(reply.status, 200, "{}", reply.text);
    }
    // Running sessions without an evaluation yet: no margin, no gain; one goes quiet.
    let mut quiet = Vec::new();
    for name in ["Älter", "bend-5"] {
        let cell = with(pick_and_place_cell(), "/name", json!(name));
        let (_, _, session_id) =
            start_session(&server, &cell, &pick_and_place_task(), &start).await;
        quiet.push(session_id);
    }
    for name in ["idle-a", "Idle-b", "zeta"] {
        server
            .create("/v1/cells", &with(cell_example(), "/name", json!(name)))
            .await;
    }
    // A failed session (weld-9's, ended) and a gateway silent for an hour (Älter's), as the
    // database says after a restart.
    server
        .tamper(&format!(
            "update session set state = 'failed' where session_id = {}; \
             update session set updated_at = '2026-01-01T00:00:00.000Z' where session_id = {}",
            measured[3], quiet[0]
        ))
        .await;
    let dir = server.stop().await;
    let server = TestServer::start_in(dir, cycletune::api::Settings::default()).await;

    let full = server.get("/v1/fleet?limit=1000").await;
    assert_eq!(full.status, 200, "{}", full.text);
    let everything = full.json["cells"].as_array().unwrap().clone();
    assert_eq!(everything.len(), 11);
    assert!(full.json["next_after"].is_null());
    // Each session exactly as its own route shows it, ended ones included.
    for cell in &everything {
        if let Some(session_id) = cell["session"]["session_id"].as_i64() {
            let shown = server.get(&format!("/v1/sessions/{session_id}")).await;
            assert_eq!(cell["session"], shown.json, "{}", cell["name"]);
        }
    }
    let now = now_ms();
    let summary = &full.json["summary"];
    let count = |pick: &dyn Fn(&Value) -> bool| everything.iter().filter(|c| pick(c)).count();
    let expected = json!({
        "cells": everything.len(),
        "running": count(&|c| c["session"]["state"] == "running"),
        "attention": count(&|c| alerts(c, now).0 != (false, false, false)),
        "over_limit": count(&|c| alerts(c, now).0.0),
        "failed": count(&|c| alerts(c, now).0.1),
        "stalled": count(&|c| alerts(c, now).0.2),
    });
    for field in [
        "cells",
        "running",
        "attention",
        "over_limit",
        "failed",
        "stalled",
    ] {
        assert_eq!(summary[field], expected[field], "{field}: {summary}");
    }
    // The setup holds one of each alert.
    assert_eq!(
        (
            &summary["over_limit"],
            &summary["failed"],
            &summary["stalled"]
        ),
        (&json!(1), &json!(1), &json!(1)),
        "{summary}"
    );
    let named: Vec<&str> = summary["first_attention"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(named.len(), 3, "{summary}");

    for sort in ["alerts", "name", "state", "gain", "margin"] {
        let mut expected: Vec<(Key, i64)> = everything
            .iter()
            .map(|c| (sort_key(sort, c, now), c["cell_id"].as_i64().unwrap()))
            .collect();
        expected.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let expected: Vec<i64> = expected.into_iter().map(|(_, id)| id).collect();
        for limit in [1, 3, 4, 11, 100] {
            let (walked, summaries) = walk(&server, &format!("sort={sort}"), limit).await;
            let ids: Vec<i64> = walked
                .iter()
                .map(|c| c["cell_id"].as_i64().unwrap())
                .collect();
            assert_eq!(ids, expected, "sort={sort}, limit={limit}");
            for page_summary in &summaries {
                assert_eq!(page_summary, summary, "every page counts the whole fleet");
            }
        }
        if sort == "alerts" {
            let first: Vec<&str> = walked_names(&everything, &expected[..3]);
            assert_eq!(
                first, named,
                "first_attention lists them as sort=alerts does"
            );
        }
    }
    // With a filter, sorted and counted within it.
    let (pressed, summaries) = walk(&server, "sort=name&q=press", 1).await;
    let names: Vec<&str> = pressed
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["press-1", "Press-2"]);
    assert_eq!(summaries[0]["cells"], 2);
    assert_eq!(summaries[0]["attention"], 0);
    let (running, summaries) = walk(&server, "sort=alerts&state=running", 2).await;
    assert_eq!(running.len(), summary["running"].as_u64().unwrap() as usize);
    assert_eq!(summaries[0]["failed"], 0);
    assert_eq!(summaries[0]["stalled"], 1);

    // Refused: an unknown sort, a cursor of another sort or none at all, a key under a sort.
    assert_problem(
        &server.get("/v1/fleet?sort=colour").await,
        422,
        Some("sort"),
    );
    let page = server.get("/v1/fleet?sort=name&limit=2").await;
    let cursor = page.json["next_after"].as_str().unwrap().to_owned();
    for bad in [
        format!("sort=gain&after={cursor}"),
        "sort=name&after=3".to_owned(),
        "sort=name&after=zz".to_owned(),
        format!("after={cursor}"),
    ] {
        assert_problem(
            &server.get(&format!("/v1/fleet?{bad}")).await,
            422,
            Some("after"),
        );
    }
    // The cursor holds the last cell's key: deleting that cell skips nothing.
    let page = server.get("/v1/fleet?sort=name&limit=4").await;
    let last = &page.json["cells"][3];
    assert_eq!(last["name"], "idle-a", "{}", page.text);
    let cursor = page.json["next_after"].as_str().unwrap().to_owned();
    let path = format!("/v1/cells/{}", last["cell_id"]);
    assert_eq!(server.delete(&path).await.status, 204);
    let rest = server
        .get(&format!("/v1/fleet?sort=name&limit=100&after={cursor}"))
        .await;
    assert_eq!(rest.status, 200, "{}", rest.text);
    let names: Vec<&str> = rest.json["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "Idle-b", "Paint-3", "press-1", "Press-2", "weld-9", "zeta", "Älter"
        ]
    );
    server.stop().await;
}

fn walked_names<'a>(cells: &'a [Value], ids: &[i64]) -> Vec<&'a str> {
    ids.iter()
        .map(|id| {
            cells.iter().find(|c| c["cell_id"] == *id).unwrap()["name"]
                .as_str()
                .unwrap()
        })
        .collect()
}
