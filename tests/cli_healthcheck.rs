//! `cycletune healthcheck`, the container health check: exit 0 and one line when the server is
//! ready (or alive, with `--live`), exit 1 when it is not or when nothing answers.

mod common;

use std::process::{Command, Output};

use common::TestServer;

/// Runs `cycletune healthcheck` with `args`; its output.
async fn healthcheck(args: Vec<String>) -> Output {
    tokio::task::spawn_blocking(move || {
        Command::new(env!("CARGO_BIN_EXE_cycletune"))
            .arg("healthcheck")
            .args(&args)
            // The test's environment must not choose the address.
            .env_remove("CYCLETUNE_LISTEN")
            .output()
            .expect("the binary runs")
    })
    .await
    .unwrap()
}

/// The one line `output` printed.
fn line(output: &Output) -> String {
    let stdout = String::from_utf8(output.stdout.clone()).unwrap();
    assert_eq!(stdout.lines().count(), 1, "one line: {stdout:?}");
    stdout.trim_end().to_owned()
}

/// `host:port` of the server.
fn address(server: &TestServer) -> String {
    server.base.trim_start_matches("http://").to_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_ready_server_is_healthy_and_an_unready_one_is_alive_only() {
    let server = TestServer::start().await;
    let ready = healthcheck(vec!["--address".into(), address(&server)]).await;
    assert_eq!(ready.status.code(), Some(0), "{}", line(&ready));
    assert!(
        line(&ready).ends_with("/readyz: ready (200 OK)"),
        "{}",
        line(&ready)
    );

    // A migration this binary embeds is no longer recorded as applied.
    server
        .tamper("delete from _sqlx_migrations where version = 1")
        .await;
    let unready = healthcheck(vec!["--address".into(), address(&server)]).await;
    assert_eq!(unready.status.code(), Some(1), "{}", line(&unready));
    assert!(
        line(&unready).contains("not ready (503 Service Unavailable)")
            && line(&unready).contains("migration 1 (cell and task) is not applied"),
        "{}",
        line(&unready)
    );
    let alive = healthcheck(vec!["--address".into(), address(&server), "--live".into()]).await;
    assert_eq!(alive.status.code(), Some(0), "{}", line(&alive));
    assert!(
        line(&alive).ends_with("/healthz: alive (200 OK)"),
        "{}",
        line(&alive)
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn nothing_listening_is_unhealthy() {
    // A port that was free a moment ago: bound, then released.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let output = healthcheck(vec!["--address".into(), format!("127.0.0.1:{port}")]).await;
    assert_eq!(output.status.code(), Some(1), "{}", line(&output));
    assert!(
        line(&output).starts_with(&format!(
            "http://127.0.0.1:{port}/readyz: not ready: no answer"
        )),
        "{}",
        line(&output)
    );
    let live = healthcheck(vec![
        "--address".into(),
        format!("0.0.0.0:{port}"),
        "--live".into(),
    ])
    .await;
    assert_eq!(live.status.code(), Some(1), "{}", line(&live));
    assert!(
        line(&live).starts_with(&format!("http://127.0.0.1:{port}/healthz: not alive")),
        "{}",
        line(&live)
    );
}
