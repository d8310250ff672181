//! `cycletune sim`'s gateway loop against a real server (in-process, temporary SQLite file):
//! it reads the session's cell, runs cycles over HTTP and the session advances by exactly those
//! cycles; an unknown session is a clear 4xx error; the binary refuses a missing `--session`.

mod common;

use common::*;
use cycletune::gateway::{GatewayError, Progress, Server, run_simulated_gateway};
use cycletune::sim::Perturbation;
use serde_json::json;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_simulated_gateway_advances_a_session_over_http() {
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}, "stop": {"max_cycles": 30}});
    let (cell_id, _, session_id) = start_session(
        &server,
        &pick_and_place_cell(),
        &pick_and_place_task(),
        &start,
    )
    .await;
    // The gateway drives its cell with a gateway token, as on a plant.
    let gateway = server
        .mint(
            "sim-gateway",
            cycletune::store::tokens::Role::Gateway,
            Some(cell_id),
        )
        .await;
    let link = Server::new(&server.base, Some(gateway.clone()));
    let runtime = tokio::runtime::Handle::current();
    let run = tokio::task::spawn_blocking(move || {
        run_simulated_gateway(
            &link,
            session_id,
            Perturbation {
                plc_wait_s: 0.1,
                torque_noise_std: 0.2,
                ..Perturbation::default()
            },
            3,
            Some(4),
            Progress::Silent,
            runtime,
        )
    })
    .await
    .unwrap()
    .unwrap();
    assert_eq!(run.cycles, 4);
    assert!(!run.session_ended);
    let session = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(
        session.json["progress"]["cycles_used"], 4,
        "{}",
        session.text
    );
    assert_eq!(
        session.json["progress"]["pending_cycle"], 5,
        "{}",
        session.text
    );
    // The measured nominal cycle includes the PLC wait the service was not told about.
    let nominal = session.json["progress"]["nominal_cycle_time_s"]
        .as_f64()
        .unwrap();
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let first = history.json["history"][0]["cycle_time_s"].as_f64().unwrap();
    assert_eq!(first, nominal);

    // An unknown session: refused with the server's status, no retries.
    let link = Server::new(&server.base, Some(gateway));
    let runtime = tokio::runtime::Handle::current();
    let err = tokio::task::spawn_blocking(move || {
        run_simulated_gateway(
            &link,
            session_id + 1000,
            Perturbation::default(),
            1,
            Some(1),
            Progress::Silent,
            runtime,
        )
    })
    .await
    .unwrap()
    .unwrap_err();
    assert!(
        matches!(err, GatewayError::Refused { status: 404, .. }),
        "{err}"
    );
    server.stop().await;
}

#[test]
fn sim_without_a_session_is_refused() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_cycletune"))
        .args(["sim", "--server", "http://127.0.0.1:9"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--session"));
}

#[test]
fn the_progress_line_shows_the_dashboards_measures_counted_from_one() {
    use cycletune::gateway::progress_line;
    let engine = cycletune::session::Engine::new(
        cycletune::demo::rx90_cell(),
        &cycletune::demo::simple_task(0.0),
        cycletune::session::SessionSpec::bang_zero_bang(),
    )
    .unwrap();
    let mut status = engine.status();
    status.cycles_used = 41;
    status.current_cycle_time_s = Some(3.3112);
    status.best_cycle_time_s = Some(3.229);
    status.gain = Some(0.0523);
    // Scaled constraints (T_pred − T_max)/headroom: a third left, near the limit, over it.
    status.constraints = vec![-0.33, -0.031, 0.008];
    // Temperatures in K would read otherwise: the line shows shares of headroom.
    status.predicted_temperature_c = vec![60.0, 79.0, 81.0];
    status.max_temperature_c = vec![100.0, 80.0, 80.0];
    assert_eq!(
        progress_line(&status),
        "cycle   41  last 3.3112 s  best 3.2290 s  gain 5.2 %  headroom left P1 33.0 %, \
         P2 3.1 % near the limit, P3 -0.8 % over the limit"
    );
    // A faster cycle screened within the limits, still to confirm, is shown beside the best.
    status.candidate_cycle_time_s = Some(3.2101);
    assert!(
        progress_line(&status).contains("best 3.2290 s (candidate 3.2101 s)  gain 5.2 %"),
        "{}",
        progress_line(&status)
    );
    status.candidate_cycle_time_s = None;
    status.constraints.clear();
    status.best_cycle_time_s = None;
    status.gain = None;
    assert!(
        progress_line(&status).ends_with("best -  gain -  headroom left -"),
        "{}",
        progress_line(&status)
    );
}
