//! `/v1/cells` end to end on a real server: the life of a cell, and every bad request answered
//! with problem+json naming the field, the database left untouched.

mod common;

use common::{
    TestServer, assert_detail_contains, assert_problem, cell_example, task_example, with, without,
};
use cycletune::api::Settings;
use reqwest::Method;
use serde_json::{Value, json};

#[tokio::test]
async fn a_cell_is_created_read_listed_replaced_and_deleted() {
    let server = TestServer::start().await;
    let example = cell_example();
    let reply = server.json(Method::POST, "/v1/cells", &example).await;
    assert_eq!(reply.status, 201, "{}", reply.text);
    let id = reply.json["cell_id"].as_i64().unwrap();
    assert_eq!(
        reply.headers["location"],
        format!("/v1/cells/{id}").as_str()
    );
    for key in ["name", "robot", "thermal"] {
        assert_eq!(reply.json[key], example[key], "{key} comes back as sent");
    }
    assert_eq!(reply.json["created_at"], reply.json["updated_at"]);

    let read = server.get(&format!("/v1/cells/{id}")).await;
    assert_eq!(read.status, 200);
    assert_eq!(read.json, reply.json);

    let second = server
        .create(
            "/v1/cells",
            &with(example.clone(), "/name", json!("rx90-cell-4")),
        )
        .await;
    let list = server.get("/v1/cells").await;
    assert_eq!(list.status, 200);
    assert_eq!(list.json["cells"], json!([reply.json, second]));

    let replacement = with(
        example.clone(),
        "/thermal/ambient_temperature_c",
        json!(31.5),
    );
    let replaced = server
        .json(Method::PUT, &format!("/v1/cells/{id}"), &replacement)
        .await;
    assert_eq!(replaced.status, 200, "{}", replaced.text);
    assert_eq!(replaced.json["thermal"]["ambient_temperature_c"], 31.5);
    assert_eq!(replaced.json["created_at"], reply.json["created_at"]);
    let read = server.get(&format!("/v1/cells/{id}")).await;
    assert_eq!(read.json, replaced.json);

    // What GET returns, edited, can be sent back: the read-only members are ignored.
    let edited = with(read.json.clone(), "/robot/axes/0/inertia", json!(7.1));
    let edited = with(edited, "/created_at", json!("1970-01-01T00:00:00.000Z"));
    let replaced = server
        .json(Method::PUT, &format!("/v1/cells/{id}"), &edited)
        .await;
    assert_eq!(replaced.status, 200, "{}", replaced.text);
    assert_eq!(replaced.json["robot"]["axes"][0]["inertia"], 7.1);
    assert_eq!(replaced.json["created_at"], reply.json["created_at"]);

    let deleted = server.delete(&format!("/v1/cells/{id}")).await;
    assert_eq!(deleted.status, 204);
    assert_problem(&server.get(&format!("/v1/cells/{id}")).await, 404, None);
    assert_eq!(server.get("/v1/cells").await.json["cells"], json!([second]));
    server.stop().await;
}

/// Bad cells and the field each one must be reported on.
fn invalid_cells() -> Vec<(&'static str, Value, &'static str)> {
    let cell = cell_example();
    let at = |pointer: &str, value: Value| with(cell.clone(), pointer, value);
    vec![
        (
            "zero inertia",
            at("/robot/axes/0/inertia", json!(0.0)),
            "robot.axes[0].inertia",
        ),
        (
            "negative inertia",
            at("/robot/axes/0/inertia", json!(-6.2)),
            "robot.axes[0].inertia",
        ),
        (
            "huge inertia",
            at("/robot/axes/0/inertia", json!(1e300)),
            "robot.axes[0].inertia",
        ),
        (
            "negative viscous friction",
            at("/robot/axes/0/viscous", json!(-0.1)),
            "robot.axes[0].viscous",
        ),
        (
            "negative Coulomb friction",
            at("/robot/axes/0/coulomb", json!(-8.5)),
            "robot.axes[0].coulomb",
        ),
        (
            "zero velocity limit",
            at("/robot/axes/0/limits/velocity", json!(0.0)),
            "robot.axes[0].limits.velocity",
        ),
        (
            "negative acceleration limit",
            at("/robot/axes/0/limits/acceleration", json!(-18.0)),
            "robot.axes[0].limits.acceleration",
        ),
        (
            "zero deceleration limit",
            at("/robot/axes/0/limits/deceleration", json!(0.0)),
            "robot.axes[0].limits.deceleration",
        ),
        (
            "zero torque limit",
            at("/robot/axes/0/limits/torque", json!(0.0)),
            "robot.axes[0].limits.torque",
        ),
        (
            "huge torque limit",
            at("/robot/axes/0/limits/torque", json!(1e200)),
            "robot.axes[0].limits.torque",
        ),
        (
            "inverted position range",
            at("/robot/axes/0/limits/position_max", json!(-3.0)),
            "robot.axes[0].limits.position_max",
        ),
        ("no axes", at("/robot/axes", json!([])), "robot.axes"),
        (
            "more rows in A than points",
            at("/thermal/a", json!([[0.003], [0.0006], [0.001]])),
            "thermal.a",
        ),
        (
            "a row of A per axis missing",
            at("/thermal/a", json!([[0.003, 0.001], [0.0006, 0.0]])),
            "thermal.a[0]",
        ),
        (
            "a ragged row of B",
            at("/thermal/b", json!([[0.12], []])),
            "thermal.b[1]",
        ),
        (
            "one maximum temperature for two points",
            at("/thermal/max_temperature_c", json!([100.0])),
            "thermal.max_temperature_c",
        ),
        (
            "empty thermal budget",
            at("/thermal/max_temperature_c/1", json!(26.5)),
            "thermal.max_temperature_c[1]",
        ),
        (
            "huge thermal resistance",
            at("/thermal/b/0/0", json!(-4e15)),
            "thermal.b[0][0]",
        ),
        (
            "no thermal points",
            ["a", "b", "gamma", "max_temperature_c"]
                .into_iter()
                .fold(cell.clone(), |cell, member| {
                    with(cell, &format!("/thermal/{member}"), json!([]))
                }),
            "thermal.gamma",
        ),
        ("blank name", at("/name", json!("")), "name"),
        (
            "missing thermal model",
            without(cell.clone(), "/thermal"),
            "thermal",
        ),
        (
            "unknown field",
            at("/thermal/ambient_temperature", json!(25.0)),
            "thermal.ambient_temperature",
        ),
        ("a list instead of a cell", json!([cell.clone()]), ""),
    ]
}

/// JSON text with a number too large for a double (JSON has no NaN or infinity).
fn overflowing(replace: &str, by: &str) -> Vec<u8> {
    let text = serde_json::to_string(&cell_example()).unwrap();
    assert!(text.contains(replace), "{replace} not in {text}");
    text.replacen(replace, by, 1).into_bytes()
}

#[tokio::test]
async fn invalid_cells_are_422_naming_the_field_and_write_nothing() {
    let server = TestServer::start().await;
    let stored = server.create("/v1/cells", &cell_example()).await;
    let path = format!("/v1/cells/{}", stored["cell_id"]);
    let before = server.snapshot().await;
    for (case, body, field) in invalid_cells() {
        for (method, url) in [(Method::POST, "/v1/cells"), (Method::PUT, path.as_str())] {
            let reply = server.json(method.clone(), url, &body).await;
            assert_problem(&reply, 422, Some(field));
            assert!(
                reply.json["detail"].as_str().unwrap().len() > 10,
                "{case}: {}",
                reply.text
            );
            assert_eq!(
                server.snapshot().await,
                before,
                "{case}: {method} wrote to the database"
            );
        }
    }
    let budget = server
        .json(
            Method::POST,
            "/v1/cells",
            &invalid_cells()
                .into_iter()
                .find(|(case, ..)| *case == "empty thermal budget")
                .unwrap()
                .1,
        )
        .await;
    assert_detail_contains(&budget, "empty thermal budget");
    for (body, field) in [
        (overflowing("6.2", "6.2e999"), "robot.axes[0].inertia"),
        (overflowing("[4.0,1.5]", "[4.0,-1e999]"), "thermal.gamma[1]"),
        (
            overflowing("25.0", "2.5e400"),
            "thermal.ambient_temperature_c",
        ),
    ] {
        for (method, url) in [(Method::POST, "/v1/cells"), (Method::PUT, path.as_str())] {
            let reply = server.raw_json(method, url, body.clone()).await;
            assert_problem(&reply, 422, Some(field));
            assert_eq!(server.snapshot().await, before);
        }
    }
    server.stop().await;
}

#[tokio::test]
async fn robot_type_errors_name_the_member() {
    let server = TestServer::start().await;
    let before = server.snapshot().await;
    let axis = r#"{"inertia": "heavy", "viscous": 2.4, "coulomb": 8.5, "limits": {
        "position_min": -2.79, "position_max": 2.79, "velocity": 4.1, "acceleration": 18.0,
        "torque": 260.0}}"#;
    let thermal = r#"{"a": [[0.0032]], "b": [[0.12]], "gamma": [4.0],
        "ambient_temperature_c": 25.0, "max_temperature_c": [100.0]}"#;
    let body =
        |robot: String| format!(r#"{{"name": "c", "robot": {robot}, "thermal": {thermal}}}"#);
    // `kind` first, as written by hand and in every example: the exact path.
    for (robot, field) in [
        (
            format!(r#"{{"kind": "independent_axes", "axes": [{axis}]}}"#),
            "robot.axes[0].inertia",
        ),
        (r#"{"kind": "delta", "links": []}"#.to_owned(), "robot.kind"),
        (
            r#"{"kind": "independent_axes", "axes": [], "links": []}"#.to_owned(),
            "robot.links",
        ),
    ] {
        let reply = server
            .raw_json(Method::POST, "/v1/cells", body(robot))
            .await;
        assert_problem(&reply, 422, Some(field));
    }
    // `kind` later (keys sorted by a client library): the same exact path.
    let robot = format!(r#"{{"axes": [{axis}], "kind": "independent_axes"}}"#);
    let reply = server
        .raw_json(Method::POST, "/v1/cells", body(robot))
        .await;
    assert_problem(&reply, 422, Some("robot.axes[0].inertia"));
    assert_detail_contains(&reply, "axes[0].inertia");
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

#[tokio::test]
async fn bad_bodies_are_400_413_415_and_write_nothing() {
    let limit = 64 * 1024;
    let server = TestServer::start_with(Settings {
        body_limit_bytes: limit,
        ..Settings::default()
    })
    .await;
    let stored = server.create("/v1/cells", &cell_example()).await;
    let path = format!("/v1/cells/{}", stored["cell_id"]);
    let before = server.snapshot().await;
    let good = serde_json::to_vec(&cell_example()).unwrap();
    let mut oversized = cell_example();
    oversized["name"] = json!("x".repeat(limit));
    let oversized = serde_json::to_vec(&oversized).unwrap();
    for (method, url) in [(Method::POST, "/v1/cells"), (Method::PUT, path.as_str())] {
        let cases: [(Option<&str>, Vec<u8>, u16); 6] = [
            (
                Some("application/json"),
                br#"{"name": "rx90", "robot": "#.to_vec(),
                400,
            ),
            (Some("application/json"), b"name=rx90".to_vec(), 400),
            (Some("application/json"), Vec::new(), 400),
            (Some("text/plain"), good.clone(), 415),
            (None, good.clone(), 415),
            (Some("application/json"), oversized.clone(), 413),
        ];
        for (content_type, body, status) in cases {
            let reply = server
                .send(method.clone(), url, content_type, Some(body))
                .await;
            assert_problem(&reply, status, None);
            assert_eq!(server.snapshot().await, before, "{method} {url} {status}");
        }
    }
    // A charset parameter and a +json media type are still JSON.
    let reply = server
        .send(
            Method::PUT,
            &path,
            Some("application/json; charset=utf-8"),
            Some(good.clone()),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let reply = server
        .send(
            Method::POST,
            "/v1/cells",
            Some("application/merge-patch+json"),
            Some(good),
        )
        .await;
    assert_eq!(reply.status, 201, "{}", reply.text);
    server.stop().await;
}

#[tokio::test]
async fn unknown_cells_routes_and_methods_are_problems() {
    let server = TestServer::start().await;
    server.create("/v1/cells", &cell_example()).await;
    let before = server.snapshot().await;
    for id in ["999", "0", "-1", "abc", "1.5"] {
        let path = format!("/v1/cells/{id}");
        assert_problem(&server.get(&path).await, 404, None);
        assert_problem(
            &server.json(Method::PUT, &path, &cell_example()).await,
            404,
            None,
        );
        assert_problem(&server.delete(&path).await, 404, None);
    }
    assert_problem(&server.get("/v1/robots").await, 404, None);
    let wrong_method = server.json(Method::PATCH, "/v1/cells/1", &json!({})).await;
    assert_problem(&wrong_method, 405, None);
    assert!(wrong_method.headers.contains_key("allow"));
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

#[tokio::test]
async fn a_cell_with_tasks_keeps_its_axes_and_is_not_deleted() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &cell_example()).await;
    let path = format!("/v1/cells/{}", cell["cell_id"]);
    let task = server
        .create(&format!("{path}/tasks"), &task_example())
        .await;
    let before = server.snapshot().await;

    let mut two_axes = cell_example();
    let axis = two_axes["robot"]["axes"][0].clone();
    two_axes["robot"]["axes"] = json!([axis.clone(), axis]);
    two_axes["thermal"]["a"] = json!([[0.0032, 0.001], [0.0006, 0.0]]);
    two_axes["thermal"]["b"] = json!([[0.12, 0.02], [0.9, 0.0]]);
    let reply = server.json(Method::PUT, &path, &two_axes).await;
    assert_problem(&reply, 409, Some("robot.axes"));
    assert_detail_contains(&reply, "axes");

    // Narrowing the range below the task's ±2.26 rad would strand the task.
    let narrow = with(
        cell_example(),
        "/robot/axes/0/limits/position_max",
        json!(2.0),
    );
    let reply = server.json(Method::PUT, &path, &narrow).await;
    assert_problem(&reply, 409, None);
    assert_detail_contains(&reply, "motions[0].end[0]");

    let reply = server.delete(&path).await;
    assert_problem(&reply, 409, None);
    assert_eq!(server.snapshot().await, before);

    // Once its task is gone the cell can change shape and be deleted.
    let task_path = format!("{path}/tasks/{}", task["task_id"]);
    assert_eq!(server.delete(&task_path).await.status, 204);
    assert_eq!(server.json(Method::PUT, &path, &two_axes).await.status, 200);
    assert_eq!(server.delete(&path).await.status, 204);
    server.stop().await;
}

#[tokio::test]
async fn responses_are_gzipped_on_request() {
    let server = TestServer::start().await;
    // Enough cells for a list worth compressing.
    for k in 0..4 {
        let mut cell = cell_example();
        cell["name"] = json!(format!("cell {k}"));
        server.create("/v1/cells", &cell).await;
    }
    // As a client that accepts gzip asks.
    let get_gzip = |path: &str| {
        server
            .client
            .get(format!("{}{path}", server.base))
            .header("accept-encoding", "gzip")
            .send()
    };
    let reply = get_gzip("/v1/cells").await.unwrap();
    assert_eq!(reply.status(), 200);
    assert_eq!(reply.headers()["content-encoding"], "gzip");
    assert!(reply.headers().contains_key("x-request-id"));
    let plain = server.get("/v1/cells").await;
    assert!(
        plain.text.len() > cycletune::api::MIN_COMPRESSED_BYTES as usize,
        "{} bytes",
        plain.text.len()
    );
    // A short answer, such as a gateway's `next` or the health check, goes out as it is.
    let short = get_gzip("/healthz").await.unwrap();
    assert_eq!(short.status(), 200);
    assert!(!short.headers().contains_key("content-encoding"));
    let text = short.text().await.unwrap();
    assert!(
        text.len() < cycletune::api::MIN_COMPRESSED_BYTES as usize,
        "{text}"
    );
    assert!(text.contains("status"), "{text}");
    server.stop().await;
}

#[tokio::test]
async fn a_streamed_body_over_the_limit_is_413() {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let server = TestServer::start_with(Settings {
        body_limit_bytes: 4096,
        ..Settings::default()
    })
    .await;
    let before = server.snapshot().await;
    // Chunked, without Content-Length: the limit can only be found while reading the body.
    let mut stream = tokio::net::TcpStream::connect(server.base.trim_start_matches("http://"))
        .await
        .unwrap();
    let chunk = format!("{{\"name\": \"{}\"}}", "z".repeat(8000));
    let request = format!(
        "POST /v1/cells HTTP/1.1\r\nhost: localhost\r\ncontent-type: application/json\r\n\
         authorization: Bearer {}\r\ntransfer-encoding: chunked\r\nconnection: close\r\n\r\n\
         {:x}\r\n{chunk}\r\n0\r\n\r\n",
        server.tokens.engineer,
        chunk.len()
    );
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut response = String::new();
    stream.read_to_string(&mut response).await.unwrap();
    assert!(response.starts_with("HTTP/1.1 413"), "{response}");
    assert!(
        response
            .to_ascii_lowercase()
            .contains("content-type: application/problem+json"),
        "{response}"
    );
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}
