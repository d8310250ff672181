//! `/v1/cells/{cell_id}/tasks` end to end on a real server, and a restart on the same database.

mod common;

use common::{TestServer, assert_problem, cell_example, task_example, with, without};
use cycletune::api::Settings;
use reqwest::Method;
use serde_json::{Value, json};

#[tokio::test]
async fn a_task_is_created_read_listed_replaced_and_deleted() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &cell_example()).await;
    let tasks = format!("/v1/cells/{}/tasks", cell["cell_id"]);
    assert_eq!(server.get(&tasks).await.json, json!({"tasks": []}));

    let example = task_example();
    let reply = server.json(Method::POST, &tasks, &example).await;
    assert_eq!(reply.status, 201, "{}", reply.text);
    let path = format!("{tasks}/{}", reply.json["task_id"]);
    assert_eq!(reply.headers["location"], path.as_str());
    assert_eq!(reply.json["cell_id"], cell["cell_id"]);
    assert_eq!(reply.json["name"], example["name"]);
    assert_eq!(reply.json["motions"], example["motions"]);

    assert_eq!(server.get(&path).await.json, reply.json);
    let second = server
        .create(
            &tasks,
            &with(example.clone(), "/name", json!("axis-1-sweep-slow")),
        )
        .await;
    assert_eq!(
        server.get(&tasks).await.json["tasks"],
        json!([reply.json, second])
    );

    let faster = with(
        example.clone(),
        "/motions/1/nominal/velocity_pct",
        json!(100.0),
    );
    let faster = with(faster, "/motions/1/dwell_s", json!(0.0));
    let replaced = server.json(Method::PUT, &path, &faster).await;
    assert_eq!(replaced.status, 200, "{}", replaced.text);
    assert_eq!(replaced.json["motions"], faster["motions"]);
    assert_eq!(replaced.json["created_at"], reply.json["created_at"]);
    assert_eq!(server.get(&path).await.json, replaced.json);

    // What GET returns, edited, can be sent back: the read-only members are ignored.
    let edited = with(replaced.json.clone(), "/motions/0/dwell_s", json!(1.25));
    let edited = with(edited, "/task_id", json!(12345));
    let again = server.json(Method::PUT, &path, &edited).await;
    assert_eq!(again.status, 200, "{}", again.text);
    assert_eq!(again.json["motions"][0]["dwell_s"], 1.25);
    assert_eq!(again.json["task_id"], reply.json["task_id"]);

    assert_eq!(server.delete(&path).await.status, 204);
    assert_problem(&server.get(&path).await, 404, None);
    assert_eq!(server.get(&tasks).await.json["tasks"], json!([second]));
    server.stop().await;
}

/// Bad tasks for the one-axis example cell and the field each one must be reported on.
fn invalid_tasks() -> Vec<(&'static str, Value, &'static str)> {
    let task = task_example();
    let motion = task["motions"][0].clone();
    vec![
        (
            "two joints for a one-axis cell",
            with(task.clone(), "/motions/0/start", json!([-2.26, 0.0])),
            "motions[0].start",
        ),
        (
            "no joint at all",
            with(task.clone(), "/motions/1/end", json!([])),
            "motions[1].end",
        ),
        (
            "end beyond position_max",
            with(
                with(task.clone(), "/motions/0/end/0", json!(2.9)),
                "/motions/1/start/0",
                json!(2.9),
            ),
            "motions[0].end[0]",
        ),
        (
            "start below position_min",
            with(
                with(task.clone(), "/motions/0/start/0", json!(-3.5)),
                "/motions/1/end/0",
                json!(-3.5),
            ),
            "motions[0].start[0]",
        ),
        (
            "huge position",
            with(task.clone(), "/motions/1/start/0", json!(1e300)),
            "motions[1].start[0]",
        ),
        (
            "a gap between motions",
            with(task.clone(), "/motions/1/start/0", json!(2.2)),
            "motions[1].start[0]",
        ),
        (
            "a cycle that does not close",
            with(
                with(task.clone(), "/motions/1/end/0", json!(-2.0)),
                "/motions/1/start/0",
                json!(2.26),
            ),
            "motions[1].end[0]",
        ),
        (
            "a motion that does not move",
            json!({"name": "idle", "motions": [
            with(with(motion.clone(), "/end/0", json!(-2.26)), "/start/0", json!(-2.26)),
            with(with(motion.clone(), "/end/0", json!(-2.26)), "/start/0", json!(-2.26))]}),
            "motions[0].end",
        ),
        (
            "negative dwell",
            with(task.clone(), "/motions/0/dwell_s", json!(-0.5)),
            "motions[0].dwell_s",
        ),
        (
            "huge dwell",
            with(task.clone(), "/motions/0/dwell_s", json!(1e12)),
            "motions[0].dwell_s",
        ),
        (
            "zero velocity percentage",
            with(task.clone(), "/motions/1/nominal/velocity_pct", json!(0.0)),
            "motions[1].nominal.velocity_pct",
        ),
        (
            "negative acceleration percentage",
            with(
                task.clone(),
                "/motions/0/nominal/acceleration_pct",
                json!(-10.0),
            ),
            "motions[0].nominal.acceleration_pct",
        ),
        (
            "deceleration over 100 %",
            with(
                task.clone(),
                "/motions/0/nominal/deceleration_pct",
                json!(120.0),
            ),
            "motions[0].nominal.deceleration_pct",
        ),
        (
            "a single motion",
            json!({"name": "one-way", "motions": [motion.clone()]}),
            "motions",
        ),
        (
            "no motion",
            with(task.clone(), "/motions", json!([])),
            "motions",
        ),
        (
            "missing nominal settings",
            without(task.clone(), "/motions/0/nominal"),
            "motions[0].nominal",
        ),
        (
            "position as text",
            with(task.clone(), "/motions/0/start/0", json!("home")),
            "motions[0].start[0]",
        ),
        (
            "blank name",
            with(task.clone(), "/name", json!(" ")),
            "name",
        ),
        (
            "unknown field",
            with(task.clone(), "/motions/0/payload_kg", json!(6.0)),
            "motions[0].payload_kg",
        ),
    ]
}

#[tokio::test]
async fn invalid_tasks_are_422_naming_the_field_and_write_nothing() {
    let server = TestServer::start().await;
    let cell = server.create("/v1/cells", &cell_example()).await;
    let tasks = format!("/v1/cells/{}/tasks", cell["cell_id"]);
    let task = server.create(&tasks, &task_example()).await;
    let path = format!("{tasks}/{}", task["task_id"]);
    let before = server.snapshot().await;
    for (case, body, field) in invalid_tasks() {
        for (method, url) in [(Method::POST, tasks.as_str()), (Method::PUT, path.as_str())] {
            let reply = server.json(method.clone(), url, &body).await;
            assert_problem(&reply, 422, Some(field));
            assert_eq!(
                server.snapshot().await,
                before,
                "{case}: {method} wrote to the database"
            );
        }
    }
    // 1e999 overflows a double: JSON's way of sending a non-finite number.
    let text = serde_json::to_string(&task_example()).unwrap();
    let overflow = text.replacen("0.5", "5e999", 1).into_bytes();
    for (method, url) in [(Method::POST, tasks.as_str()), (Method::PUT, path.as_str())] {
        let reply = server.raw_json(method, url, overflow.clone()).await;
        assert_problem(&reply, 422, Some("motions[0].dwell_s"));
    }
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

#[tokio::test]
async fn bad_task_bodies_are_400_413_415_and_write_nothing() {
    let server = TestServer::start_with(Settings {
        body_limit_bytes: 8 * 1024,
        ..Settings::default()
    })
    .await;
    let cell = server.create("/v1/cells", &cell_example()).await;
    let tasks = format!("/v1/cells/{}/tasks", cell["cell_id"]);
    let task = server.create(&tasks, &task_example()).await;
    let path = format!("{tasks}/{}", task["task_id"]);
    let before = server.snapshot().await;
    let good = serde_json::to_vec(&task_example()).unwrap();
    let oversized =
        serde_json::to_vec(&with(task_example(), "/name", json!("y".repeat(9000)))).unwrap();
    for (method, url) in [(Method::POST, tasks.as_str()), (Method::PUT, path.as_str())] {
        let cases: [(Option<&str>, Vec<u8>, u16); 4] = [
            (
                Some("application/json"),
                b"{\"name\": \"sweep\", \"motions\": [}".to_vec(),
                400,
            ),
            (Some("application/x-www-form-urlencoded"), good.clone(), 415),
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
    server.stop().await;
}

#[tokio::test]
async fn unknown_cells_and_tasks_are_404() {
    let server = TestServer::start().await;
    let first = server.create("/v1/cells", &cell_example()).await;
    let other = server
        .create(
            "/v1/cells",
            &with(cell_example(), "/name", json!("rx90-cell-4")),
        )
        .await;
    let tasks = format!("/v1/cells/{}/tasks", first["cell_id"]);
    let task = server.create(&tasks, &task_example()).await;
    let before = server.snapshot().await;
    let example = task_example();

    for cell in ["999", "abc"] {
        let tasks = format!("/v1/cells/{cell}/tasks");
        assert_problem(&server.get(&tasks).await, 404, None);
        assert_problem(
            &server.json(Method::POST, &tasks, &example).await,
            404,
            None,
        );
        let path = format!("{tasks}/{}", task["task_id"]);
        assert_problem(&server.get(&path).await, 404, None);
        assert_problem(&server.json(Method::PUT, &path, &example).await, 404, None);
        assert_problem(&server.delete(&path).await, 404, None);
    }
    // A task exists only under its own cell.
    let elsewhere = format!("/v1/cells/{}/tasks/{}", other["cell_id"], task["task_id"]);
    for path in [elsewhere, format!("{tasks}/999"), format!("{tasks}/x")] {
        assert_problem(&server.get(&path).await, 404, None);
        assert_problem(&server.json(Method::PUT, &path, &example).await, 404, None);
        assert_problem(&server.delete(&path).await, 404, None);
    }
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

#[tokio::test]
async fn a_restart_keeps_every_cell_and_task() {
    let server = TestServer::start().await;
    let mut cells = Vec::new();
    for name in ["rx90-cell-3", "rx90-cell-4"] {
        let cell = server
            .create("/v1/cells", &with(cell_example(), "/name", json!(name)))
            .await;
        let tasks = format!("/v1/cells/{}/tasks", cell["cell_id"]);
        server.create(&tasks, &task_example()).await;
        let slow = with(
            task_example(),
            "/motions/0/nominal/velocity_pct",
            json!(35.5),
        );
        server.create(&tasks, &slow).await;
        cells.push(cell);
    }
    let listed = server.get("/v1/cells").await.json;
    let mut task_lists = Vec::new();
    for cell in &cells {
        task_lists.push(
            server
                .get(&format!("/v1/cells/{}/tasks", cell["cell_id"]))
                .await
                .json,
        );
    }
    let dir = server.stop().await;

    let server = TestServer::start_in(dir, Settings::default()).await;
    assert_eq!(server.get("/v1/cells").await.json, listed);
    for (cell, tasks) in cells.iter().zip(&task_lists) {
        let path = format!("/v1/cells/{}/tasks", cell["cell_id"]);
        assert_eq!(&server.get(&path).await.json, tasks);
        assert_eq!(tasks["tasks"].as_array().unwrap().len(), 2);
    }
    // New keys continue after the old ones.
    let next = server.create("/v1/cells", &cell_example()).await;
    assert!(next["cell_id"].as_i64() > cells[1]["cell_id"].as_i64());
    server.stop().await;
}

#[test]
fn every_migration_file_is_embedded() {
    let mut files: Vec<i64> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/migrations"))
        .unwrap()
        .map(|entry| entry.unwrap().file_name().into_string().unwrap())
        .filter(|name| name.ends_with(".sql"))
        .map(|name| name.split('_').next().unwrap().parse().unwrap())
        .collect();
    files.sort_unstable();
    let embedded: Vec<i64> = cycletune::store::MIGRATOR
        .iter()
        .map(|m| m.version)
        .collect();
    assert_eq!(
        embedded, files,
        "rebuild: the binary embeds other migrations than migrations/ holds"
    );
}
