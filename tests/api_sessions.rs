//! Optimization sessions over a real server: both kinds driven end to end by a simulated cell
//! acting as the PLC gateway, checked against the engine run alone and against an independent
//! re-measurement of the result; the measurement protocol (duplicate, stale, out-of-order and
//! malformed posts, nothing stored on error); one active session per cell; pause, resume and
//! cancel; sessions keep their task.

mod common;

use common::*;
use cycletune::session::{CyclePurpose, CycleRequest, MeasuredDuty, Measurement, SessionResult};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use nalgebra::DVector;
use reqwest::Method;
use serde_json::{Value, json};

/// Largest excess of the re-measured temperature over its limit [K]: the service evaluates
/// traces by Simpson's rule at a 4 ms period, the re-measurement integrates exactly.
const REMEASURE_TOLERANCE_K: f64 = 0.02;

/// Runs the result's motions on `sim` and returns the stabilized temperatures the thermal model
/// predicts from that measurement, and its cycle time.
fn remeasure(cell: &Value, sim: &mut SimulatedCell, result: &SessionResult) -> (Vec<f64>, f64) {
    let request = CycleRequest {
        cycle: 1,
        evaluation: 0,
        sample: 0,
        purpose: CyclePurpose::Optimize,
        parameters: result.parameters.clone(),
        motions: result.motions.clone(),
        predicted_cycle_time_s: 0.0,
    };
    let Measurement::Completed {
        cycle_time_s,
        duty:
            MeasuredDuty::MeanSquares {
                mean_sq_torque,
                mean_sq_velocity,
            },
        ..
    } = sim.run(&request).unwrap()
    else {
        panic!("the re-measurement posts mean squares");
    };
    let model = cell_model(cell);
    let temperatures = model.thermal().stabilized_temperature(
        &DVector::from_vec(mean_sq_torque),
        &DVector::from_vec(mean_sq_velocity),
    );
    (temperatures.iter().copied().collect(), cycle_time_s)
}

fn sim(cell: &Value, perturbation: Perturbation, output: SimOutput, seed: u64) -> SimulatedCell {
    SimulatedCell::new(&cell_model(cell), perturbation, output, seed).unwrap()
}

/// Drives a session of `start` on the pick-and-place cell over HTTP and checks it against the
/// engine alone and against a re-measurement of its result on the true cell.
async fn end_to_end(start: Value, perturbation: Perturbation, output: SimOutput) {
    let server = TestServer::start().await;
    let (cell, task) = (pick_and_place_cell(), pick_and_place_task());
    let (_, _, session_id) = start_session(&server, &cell, &task, &start).await;
    let mut gateway = sim(&cell, perturbation.clone(), output, 11);
    let turns = drive_gateway(&server.client, &server.base, session_id, &mut gateway, 1000).await;

    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(status.status, 200);
    let state = status.json["state"].as_str().unwrap();
    assert!(
        state == "converged" || (state == "stopped" && status.json["stop_reason"] == "max_cycles"),
        "{}",
        status.text
    );
    assert_eq!(status.json["progress"]["cycles_used"], turns.len());

    // The service adds nothing to the engine: the same requests, the same result.
    let mut reference_sim = sim(&cell, perturbation.clone(), output, 11);
    let (requests, reference) = engine_reference(&cell, &task, &start, &mut reference_sim);
    let served: Vec<&str> = turns.iter().map(|t| t.request.as_str()).collect();
    assert_eq!(served, requests);
    let result = server
        .get(&format!("/v1/sessions/{session_id}/result"))
        .await;
    assert_eq!(result.status, 200, "{}", result.text);
    assert_eq!(Some(result.text.clone()), reference);

    // Faster than nominal, within the limits as measured...
    let result: SessionResult = serde_json::from_str(&result.text).unwrap();
    assert!(result.is_final);
    assert!(result.gain > 0.0, "gain {}", result.gain);
    assert!(result.cycle_time_s < result.nominal_cycle_time_s);
    for (t, max) in result
        .predicted_temperature_c
        .iter()
        .zip(&result.max_temperature_c)
    {
        assert!(t <= max, "measured {t} °C over its limit {max} °C");
    }
    // ...and as re-measured on the true cell, exactly integrated.
    let exact = SimOutput::MeanSquares {
        sample_period_s: 0.004,
    };
    let (temperatures, cycle_time) =
        remeasure(&cell, &mut sim(&cell, perturbation, exact, 1), &result);
    assert!((cycle_time - result.cycle_time_s).abs() < 1e-9);
    for (t, max) in temperatures.iter().zip(&result.max_temperature_c) {
        assert!(
            *t <= max + REMEASURE_TOLERANCE_K,
            "re-measured {t} °C over its limit {max} °C"
        );
    }

    // One history row per evaluation, covering every cycle once.
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let mut cycles: Vec<u64> = history.json["history"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|row| row["cycles"].as_array().unwrap().clone())
        .map(|c| c.as_u64().unwrap())
        .collect();
    cycles.sort_unstable();
    assert_eq!(cycles, (1..=turns.len() as u64).collect::<Vec<_>>());
    // Ended: no more cycles.
    assert_eq!(
        server
            .get(&format!("/v1/sessions/{session_id}/next"))
            .await
            .status,
        204
    );
    server.stop().await;
}

#[tokio::test]
async fn bang_zero_bang_session_over_http_from_raw_traces_with_unmodelled_effects() {
    // The true cell carries a payload (5 % more rigid-body torque) and waits 0.15 s per cycle
    // for a conveyor: the model knows neither, the measurements show both.
    end_to_end(
        json!({"generator": {"kind": "bang_zero_bang"},
               "stop": {"max_cycles": 150, "cycle_time_noise_s": 0.001}}),
        Perturbation {
            load_factor: 1.05,
            plc_wait_s: 0.15,
            ..Perturbation::default()
        },
        SimOutput::Traces {
            sample_period_s: 0.004,
        },
    )
    .await;
}

#[tokio::test]
async fn spline_session_over_http_from_mean_squares() {
    end_to_end(
        json!({"generator": {"kind": "spline", "knots": 8},
               "stop": {"max_cycles": 60, "cycle_time_noise_s": 0.001}}),
        Perturbation {
            plc_wait_s: 0.1,
            ..Perturbation::default()
        },
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
    )
    .await;
}

/// A session on the contract's example cell and task, with the nominal cycle pending.
async fn example_session(server: &TestServer) -> (i64, i64, i64) {
    start_session(
        server,
        &cell_example(),
        &task_example(),
        &json!({"generator": {"kind": "bang_zero_bang"}, "stop": {"max_cycles": 30}}),
    )
    .await
}

fn mean_squares(cycle: u64, cycle_time_s: f64) -> Value {
    json!({"status": "completed", "cycle": cycle, "cycle_time_s": cycle_time_s,
           "duty": {"kind": "mean_squares", "mean_sq_torque": [420.0],
                    "mean_sq_velocity": [3.1]}})
}

#[tokio::test]
async fn duplicate_stale_out_of_order_and_malformed_posts() {
    let server = TestServer::start().await;
    let (_, _, id) = example_session(&server).await;
    let cycles = format!("/v1/sessions/{id}/cycles");
    let next = server.get(&format!("/v1/sessions/{id}/next")).await;
    assert_eq!(next.status, 200);
    assert_eq!(next.json["cycle"], 1);
    assert_eq!(next.json["purpose"], "nominal");

    // Nothing is stored by any refused post.
    let before = server.snapshot().await;
    let refused: Vec<(Value, u16, &str)> = vec![
        // Out of order: the session waits for cycle 1.
        (mean_squares(2, 3.1), 409, "cycle"),
        (
            with(mean_squares(1, 3.1), "/cycle_time_s", json!(-3.1)),
            422,
            "cycle_time_s",
        ),
        (
            with(mean_squares(1, 3.1), "/cycle_time_s", json!(0.0)),
            422,
            "cycle_time_s",
        ),
        (
            with(
                mean_squares(1, 3.1),
                "/duty/mean_sq_torque",
                json!([1.0, 2.0]),
            ),
            422,
            "duty.mean_sq_torque",
        ),
        (
            with(
                mean_squares(1, 3.1),
                "/duty/mean_sq_velocity/0",
                json!(-1.0),
            ),
            422,
            "duty.mean_sq_velocity[0]",
        ),
        (
            without(mean_squares(1, 3.1), "/cycle_time_s"),
            422,
            "cycle_time_s",
        ),
        (
            with(mean_squares(1, 3.1), "/operator", json!("x")),
            422,
            "operator",
        ),
        // Traces: unequal lengths, timestamps going back, not covering the cycle.
        (
            json!({"status": "completed", "cycle": 1, "cycle_time_s": 0.2,
                   "duty": {"kind": "traces", "timestamps": [0.0, 0.1, 0.2],
                            "torque": [[1.0, 2.0]], "velocity": [[0.0, 1.0, 0.0]]}}),
            422,
            "duty.torque[0]",
        ),
        (
            json!({"status": "completed", "cycle": 1, "cycle_time_s": 0.2,
                   "duty": {"kind": "traces", "timestamps": [0.0, 0.15, 0.1, 0.2],
                            "torque": [[1.0, 2.0, 2.0, 1.0]], "velocity": [[0.0, 1.0, 1.0, 0.0]]}}),
            422,
            "duty.timestamps[2]",
        ),
        (
            json!({"status": "completed", "cycle": 1, "cycle_time_s": 3.0,
                   "duty": {"kind": "traces", "timestamps": [0.0, 0.1, 0.2],
                            "torque": [[1.0, 2.0, 1.0]], "velocity": [[0.0, 1.0, 0.0]]}}),
            422,
            "duty.timestamps",
        ),
        (
            json!({"status": "completed", "cycle": 1, "cycle_time_s": 0.2,
                   "duty": {"kind": "traces", "timestamps": [0.0, 0.1, 0.2],
                            "torque": [[1.0, 2.0, 1.0], [1.0, 2.0, 1.0]],
                            "velocity": [[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]}}),
            422,
            "duty.torque",
        ),
    ];
    for (body, status, field) in &refused {
        let reply = server.json(Method::POST, &cycles, body).await;
        assert_problem(&reply, *status, Some(field));
        assert_eq!(server.snapshot().await, before, "{body}");
    }
    let out_of_order = server
        .json(Method::POST, &cycles, &mean_squares(2, 3.1))
        .await;
    assert_detail_contains(&out_of_order, "waits for cycle 1");
    // A number out of range of f64 (JSON has no NaN), malformed JSON, a wrong media type.
    let overflow = br#"{"status": "completed", "cycle": 1, "cycle_time_s": 1e999,
        "duty": {"kind": "mean_squares", "mean_sq_torque": [1.0], "mean_sq_velocity": [1.0]}}"#;
    let reply = server.raw_json(Method::POST, &cycles, overflow).await;
    assert_problem(&reply, 422, None);
    let reply = server
        .raw_json(Method::POST, &cycles, b"{\"cycle\": 1,")
        .await;
    assert_problem(&reply, 400, None);
    let body = serde_json::to_vec(&mean_squares(1, 3.1)).unwrap();
    let reply = server
        .send(
            Method::POST,
            &cycles,
            Some("text/plain"),
            Some(body.clone()),
        )
        .await;
    assert_problem(&reply, 415, None);
    assert_eq!(server.snapshot().await, before);

    // The pending cycle: stored as its values, bit for bit.
    let first = server.raw_json(Method::POST, &cycles, body.clone()).await;
    assert_eq!(first.status, 200, "{}", first.text);
    assert_eq!(first.json["cycle"], 1);
    assert_eq!(first.json["next_cycle"], 2);
    let stored: Vec<u8> = server
        .query_one("select data from measurement where cycle = 1")
        .await;
    let stored = cycletune::store::encoding::decode(&stored).expect("the stored values");
    let posted: cycletune::session::Measurement = serde_json::from_slice(&body).unwrap();
    assert_eq!(
        serde_json::to_string(&stored).unwrap(),
        serde_json::to_string(&posted).unwrap()
    );
    let after_first = server.snapshot().await;
    assert_ne!(after_first, before);

    // Duplicate: the same outcome, nothing stored; the same values spelled differently too.
    let again = server.raw_json(Method::POST, &cycles, body.clone()).await;
    assert_eq!((again.status, &again.text), (200, &first.text));
    let respelled = br#"{ "cycle": 1, "status": "completed", "cycle_time_s": 3.10,
        "duty": {"mean_sq_velocity": [3.1], "kind": "mean_squares", "mean_sq_torque": [4.2e2]} }"#;
    let again = server.raw_json(Method::POST, &cycles, respelled).await;
    assert_eq!((again.status, &again.text), (200, &first.text));
    // Stale with another body: refused, naming the pending cycle.
    let conflict = server
        .json(Method::POST, &cycles, &mean_squares(1, 3.2))
        .await;
    assert_problem(&conflict, 409, Some("cycle"));
    assert_detail_contains(&conflict, "cycle 2");
    // Ahead of the pending cycle 2.
    let ahead = server
        .json(Method::POST, &cycles, &mean_squares(3, 3.1))
        .await;
    assert_problem(&ahead, 409, Some("cycle"));
    assert_detail_contains(&ahead, "waits for cycle 2");
    // An aborted cycle is a valid measurement of the pending cycle.
    let pending = server.get(&format!("/v1/sessions/{id}/next")).await;
    assert_eq!(pending.json["cycle"], 2);
    assert_eq!(server.snapshot().await, after_first);
    let aborted = server
        .json(
            Method::POST,
            &cycles,
            &json!({"status": "aborted", "cycle": 2, "reason": "light curtain"}),
        )
        .await;
    assert_eq!(aborted.status, 200, "{}", aborted.text);
    assert_eq!(aborted.json["measured"], Value::Null);
    assert_eq!(aborted.json["next_cycle"], 3);
    // The aborted point is asked again.
    let retry = server.get(&format!("/v1/sessions/{id}/next")).await;
    assert_eq!(retry.json["cycle"], 3);
    assert_eq!(retry.json["motions"], pending.json["motions"]);

    let unknown = server
        .json(
            Method::POST,
            "/v1/sessions/99/cycles",
            &mean_squares(1, 3.1),
        )
        .await;
    assert_problem(&unknown, 404, None);
    server.stop().await;
}

#[tokio::test]
async fn starting_sessions_one_active_per_cell_and_invalid_starts() {
    let server = TestServer::start().await;
    let (cell_id, task_id, id) = example_session(&server).await;
    let start = |task_id: i64| json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"}});
    let path = format!("/v1/cells/{cell_id}/sessions");

    let session = server.get(&format!("/v1/sessions/{id}")).await;
    assert_eq!(session.status, 200);
    assert_eq!(session.json["state"], "running");
    assert_eq!(session.json["cell_id"], cell_id);
    assert_eq!(session.json["task_id"], task_id);
    // Defaults are filled in and shown.
    assert_eq!(
        session.json["spec"]["penalty"]["method"],
        "augmented_lagrangian"
    );
    assert_eq!(session.json["spec"]["stop"]["max_cycles"], 30);
    assert_eq!(session.json["spec"]["cycles_per_evaluation"], 1);
    assert_eq!(session.json["progress"]["pending_cycle"], 1);
    assert_eq!(session.json["progress"]["cycles_used"], 0);

    let before = server.snapshot().await;
    let second = server.json(Method::POST, &path, &start(task_id)).await;
    assert_problem(&second, 409, None);
    assert_detail_contains(&second, &format!("session {id}"));
    for (body, field) in [
        (
            with(start(task_id), "/stop", json!({"max_cycles": 1})),
            "stop.max_cycles",
        ),
        (
            with(start(task_id), "/stop", json!({"max_cycles": "many"})),
            "stop.max_cycles",
        ),
        (
            with(start(task_id), "/cycles_per_evaluation", json!(0)),
            "cycles_per_evaluation",
        ),
        (
            with(start(task_id), "/sample_period_s", json!(0.0)),
            "sample_period_s",
        ),
        (
            with(start(task_id), "/penalty", json!({"method": "barrier"})),
            "penalty.method",
        ),
        (
            with(start(task_id), "/rho_begin", json!(0.001)),
            "stop.rho_end",
        ),
        (with(start(task_id), "/budget", json!(3)), "budget"),
        (without(start(task_id), "/generator"), "generator"),
        (without(start(task_id), "/task_id"), "task_id"),
        (start(task_id + 40), "task_id"),
        (start(0), "task_id"),
    ] {
        // An invalid body is refused as such, before the one-session rule is looked at.
        let reply = server.json(Method::POST, &path, &body).await;
        assert_problem(&reply, 422, Some(field));
        assert_eq!(server.snapshot().await, before, "{body}");
    }
    let nowhere = server
        .json(Method::POST, "/v1/cells/77/sessions", &start(task_id))
        .await;
    assert_problem(&nowhere, 404, None);

    // Another cell runs its own session at the same time.
    let other_cell = server.create("/v1/cells", &cell_example()).await["cell_id"]
        .as_i64()
        .unwrap();
    let other_task = server
        .create(&format!("/v1/cells/{other_cell}/tasks"), &task_example())
        .await["task_id"]
        .as_i64()
        .unwrap();
    // The task of another cell is not this cell's.
    let foreign = server.json(Method::POST, &path, &start(other_task)).await;
    assert_problem(&foreign, 422, Some("task_id"));
    let started = server
        .json(
            Method::POST,
            &format!("/v1/cells/{other_cell}/sessions"),
            &start(other_task),
        )
        .await;
    assert_eq!(started.status, 201, "{}", started.text);
    let other_id = started.json["session_id"].as_i64().unwrap();
    assert_eq!(
        started.headers["location"].to_str().unwrap(),
        format!("/v1/sessions/{other_id}")
    );

    // Invalid starts on a cell without an active session name their field.
    server
        .json(
            Method::POST,
            &format!("/v1/sessions/{other_id}/cancel"),
            &json!({}),
        )
        .await;
    let other_path = format!("/v1/cells/{other_cell}/sessions");
    let before = server.snapshot().await;
    for (body, field) in [
        (
            with(start(other_task), "/stop", json!({"max_cycles": 1})),
            "stop.max_cycles",
        ),
        (
            with(start(other_task), "/rho_begin", json!(0.001)),
            "stop.rho_end",
        ),
        (
            with(
                start(other_task),
                "/generator",
                json!({"kind": "spline", "knots": 2}),
            ),
            "generator.knots",
        ),
        (start(task_id), "task_id"),
    ] {
        let reply = server.json(Method::POST, &other_path, &body).await;
        assert_problem(&reply, 422, Some(field));
        assert_eq!(server.snapshot().await, before, "{body}");
    }

    // Listing, filtered by cell and state.
    let all = server.get("/v1/sessions").await;
    assert_eq!(all.json["sessions"].as_array().unwrap().len(), 2);
    let mine = server.get(&format!("/v1/sessions?cell={cell_id}")).await;
    assert_eq!(mine.json["sessions"].as_array().unwrap().len(), 1);
    assert_eq!(mine.json["sessions"][0]["session_id"], id);
    assert_eq!(mine.json["sessions"][0]["generator"], "bang_zero_bang");
    let cancelled = server.get("/v1/sessions?state=cancelled").await;
    assert_eq!(cancelled.json["sessions"][0]["session_id"], other_id);
    let none = server
        .get(&format!("/v1/sessions?cell={cell_id}&state=cancelled"))
        .await;
    assert_eq!(none.json["sessions"].as_array().unwrap().len(), 0);
    assert_problem(
        &server.get("/v1/sessions?state=sleeping").await,
        422,
        Some("state"),
    );
    assert_problem(&server.get("/v1/sessions?cell=x").await, 422, Some("cell"));
    assert_problem(
        &server.get("/v1/sessions?owner=me").await,
        422,
        Some("owner"),
    );
    assert_problem(&server.get("/v1/sessions/99").await, 404, None);
    assert_problem(&server.get("/v1/sessions/abc/next").await, 404, None);
    server.stop().await;
}

#[tokio::test]
async fn pause_resume_cancel_and_sessions_keep_their_task() {
    let server = TestServer::start().await;
    let (cell_id, task_id, id) = example_session(&server).await;
    let session = |action: &str| {
        if action.is_empty() {
            format!("/v1/sessions/{id}")
        } else {
            format!("/v1/sessions/{id}/{action}")
        }
    };
    let post = |action: &'static str| {
        let path = session(action);
        let server = &server;
        async move { server.send(Method::POST, &path, None, None).await }
    };
    // Another session of the same task on the same cell.
    let start_again = || {
        let path = format!("/v1/cells/{cell_id}/sessions");
        let server = &server;
        async move {
            let body = json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"}});
            server.json(Method::POST, &path, &body).await
        }
    };

    // Pause: no cycle is handed out, the pending one's measurement is still taken.
    let paused = post("pause").await;
    assert_eq!(paused.status, 200, "{}", paused.text);
    assert_eq!(paused.json["state"], "paused");
    assert_eq!(post("pause").await.json["state"], "paused");
    assert_problem(&server.get(&session("next")).await, 409, None);
    assert_problem(&server.get(&session("next?wait_s=0.2")).await, 409, None);
    let measured = server
        .json(Method::POST, &session("cycles"), &mean_squares(1, 3.1))
        .await;
    assert_eq!(measured.status, 200, "{}", measured.text);
    let status = server.get(&session("")).await;
    assert_eq!(status.json["state"], "paused");
    assert_eq!(status.json["progress"]["cycles_used"], 1);
    let listed = server.get("/v1/sessions?state=paused").await;
    assert_eq!(listed.json["sessions"][0]["cycles_used"], 1);
    // A paused session is still the cell's active one.
    assert_problem(&start_again().await, 409, None);
    // A long poll waits for the resume and then hands out the pending cycle.
    let waiting = {
        let client = server.client.clone();
        let url = format!("{}{}", server.base, session("next?wait_s=20"));
        tokio::spawn(async move {
            let reply = client.get(url).send().await.unwrap();
            (reply.status().as_u16(), reply.text().await.unwrap())
        })
    };
    tokio::time::sleep(std::time::Duration::from_millis(200)).await;
    let resumed = post("resume").await;
    assert_eq!(resumed.json["state"], "running");
    let (status, text) = waiting.await.unwrap();
    assert_eq!(status, 200, "{text}");
    let cycle: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(cycle["cycle"], 2);
    assert_eq!(post("resume").await.json["state"], "running");
    // The long poll is bounded below the request timeout.
    assert_problem(
        &server.get(&session("next?wait_s=29")).await,
        422,
        Some("wait_s"),
    );
    assert_problem(
        &server.get(&session("next?wait_s=-1")).await,
        422,
        Some("wait_s"),
    );
    assert_problem(
        &server.get(&session("next?wait=1")).await,
        422,
        Some("wait"),
    );

    // Sessions keep their task and cell; edits of the cell do not reach the session.
    let before = server.snapshot().await;
    let task_path = format!("/v1/cells/{cell_id}/tasks/{task_id}");
    assert_problem(&server.delete(&task_path).await, 409, None);
    assert_problem(
        &server.delete(&format!("/v1/cells/{cell_id}")).await,
        409,
        None,
    );
    assert_eq!(server.snapshot().await, before);
    let hotter = with(
        cell_example(),
        "/thermal/max_temperature_c",
        json!([60.0, 50.0]),
    );
    let edited = server
        .json(Method::PUT, &format!("/v1/cells/{cell_id}"), &hotter)
        .await;
    assert_eq!(edited.status, 200);
    let status = server.get(&session("")).await;
    assert_eq!(
        status.json["progress"]["max_temperature_c"],
        json!([100.0, 80.0])
    );

    // Cancel: the session ends, its recorded cycles stay answerable, nothing new is taken.
    let cancelled = post("cancel").await;
    assert_eq!(cancelled.status, 200, "{}", cancelled.text);
    assert_eq!(cancelled.json["state"], "cancelled");
    assert_eq!(cancelled.json["progress"]["pending_cycle"], Value::Null);
    assert_eq!(post("cancel").await.json["state"], "cancelled");
    assert_problem(&post("pause").await, 409, None);
    assert_problem(&post("resume").await, 409, None);
    assert_eq!(server.get(&session("next")).await.status, 204);
    let ended = server.snapshot().await;
    let late = server
        .json(Method::POST, &session("cycles"), &mean_squares(2, 3.0))
        .await;
    assert_problem(&late, 409, Some("cycle"));
    let repost = server
        .json(Method::POST, &session("cycles"), &mean_squares(1, 3.1))
        .await;
    assert_eq!((repost.status, &repost.text), (200, &measured.text));
    assert_eq!(server.snapshot().await, ended);
    // One nominal cycle is not a confirmation (the nominal is measured three times to learn
    // the noise): the cancelled session has no result to deploy.
    let result = server.get(&session("result")).await;
    assert_problem(&result, 404, None);
    let history = server.get(&session("history")).await;
    assert_eq!(history.json["history"][0]["cycles"], json!([1]));

    // The cell is free for a new session.
    let again = start_again().await;
    assert_eq!(again.status, 201, "{}", again.text);
    let fresh = again.json["session_id"].as_i64().unwrap();
    assert_problem(
        &server.get(&format!("/v1/sessions/{fresh}/result")).await,
        404,
        None,
    );
    server.stop().await;
}
