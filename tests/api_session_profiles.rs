//! `GET /v1/sessions/{id}/profiles`: the joint velocities and torques of the current and the best
//! cycle, checked against torques computed here by hand.
//!
//! - On independent axes (eq. 8, no gravity) a BANG-zero-BANG motion has piecewise-constant path
//!   acceleration, so every sample has a closed form, Γ = J·q̈ + F_v·q̇ + F_s·sign(q̇), and so has
//!   ∫Γ²dt (Γ is linear in t on each phase: ∫ = h(Γ_a² + Γ_aΓ_b + Γ_b²)/3).
//! - On the Puma 560 (gravity, coupling, friction) each sample equals the full inverse dynamics of
//!   eq. (23) at q, q̇, q̈ of the straight path, computed here from the law by hand.
//! - The best cycle is the result's; cancelling leaves the best and drops the current one.
//! - Bad query values are refused naming `samples`; unknown sessions are 404.

mod common;

use common::*;
use cycletune::model::RobotDynamics;
use nalgebra::DVector;
use reqwest::Method;
use serde_json::{Value, json};

/// λ, λ̇, λ̈ of a BANG-zero-BANG law at `t`, at rest outside (0, t_f), from its JSON.
fn bang_zero_bang_state(law: &Value, t: f64) -> (f64, f64, f64) {
    let f = |name: &str| law[name].as_f64().unwrap();
    let (a, d, v) = (f("acceleration"), f("deceleration"), f("peak_speed"));
    let (t1, t2) = (f("accel_time"), f("accel_time") + f("cruise_time"));
    let tf = t2 + f("decel_time");
    if t <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if t >= tf {
        (1.0, 0.0, 0.0)
    } else if t < t1 {
        (a * t * t / 2.0, a * t, a)
    } else if t < t2 {
        (a * t1 * t1 / 2.0 + v * (t - t1), v, 0.0)
    } else {
        let tau = t - t2;
        (
            a * t1 * t1 / 2.0 + v * (t2 - t1) + v * tau - d * tau * tau / 2.0,
            v - d * tau,
            -d,
        )
    }
}

fn floats(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn axes_of(cell: &Value) -> Vec<(f64, f64, f64)> {
    cell["robot"]["axes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            let f = |name: &str| a[name].as_f64().unwrap();
            (f("inertia"), f("viscous"), f("coulomb"))
        })
        .collect()
}

fn close(actual: f64, expected: f64, scale: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= 1e-9 * scale.max(1.0),
        "{what}: {actual} vs {expected}"
    );
}

#[tokio::test]
async fn bang_zero_bang_torques_are_those_of_eq_8() {
    let server = TestServer::start().await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_eq!(next.status, 200, "{}", next.text);

    let reply = server
        .get(&format!("/v1/sessions/{session_id}/profiles?samples=41"))
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    let body = &reply.json;
    assert_eq!(body["session_id"], session_id);
    assert_eq!(body["samples"], 41);
    assert_eq!(floats(&body["velocity_limit"]), vec![3.5, 3.5, 5.0]);
    assert_eq!(floats(&body["torque_limit"]), vec![1000.0; 3]);
    assert!(
        body["best"].is_null(),
        "no cycle measured yet: {}",
        body["best"]
    );
    let current = &body["current"];
    assert_eq!(current["cycle"], 1);
    assert_eq!(current["evaluation"], 0);
    let motions = current["motions"].as_array().unwrap();
    assert_eq!(motions.len(), 4);

    let axes = axes_of(&cell);
    for (index, trace) in motions.iter().enumerate() {
        let requested = &next.json["motions"][index];
        let law = &requested["law"];
        let span: Vec<f64> = (0..3)
            .map(|k| {
                requested["end"][k].as_f64().unwrap() - requested["start"][k].as_f64().unwrap()
            })
            .collect();
        let times = floats(&trace["time_s"]);
        let duration = trace["duration_s"].as_f64().unwrap();
        close(
            duration,
            requested["duration_s"].as_f64().unwrap(),
            1.0,
            "duration",
        );
        // The 41 even instants, both sides of each inner breakpoint, the inner side of each end.
        let f = |name: &str| law[name].as_f64().unwrap();
        let inner = [f("accel_time"), f("accel_time") + f("cruise_time")]
            .iter()
            .filter(|b| **b > 0.0 && **b < duration)
            .count()
            - usize::from(f("cruise_time") == 0.0);
        assert_eq!(times.len(), 41 + 2 * inner + 2, "motion {index}");
        assert_eq!((times[0], *times.last().unwrap()), (0.0, duration));
        assert!(times.windows(2).all(|w| w[0] < w[1]));

        let mut hand_peak = [0.0f64; 3];
        let mut hand_integral = [0.0f64; 3];
        for k in 0..3 {
            let (inertia, viscous, coulomb) = axes[k];
            let torque_at = |t: f64| {
                let (_, speed, accel) = bang_zero_bang_state(law, t);
                let qd = span[k] * speed;
                let coulomb_term = if speed > 0.0 {
                    coulomb * qd.signum()
                } else {
                    0.0
                };
                inertia * span[k] * accel + viscous * qd + coulomb_term
            };
            let velocity = floats(&trace["velocity"][k]);
            let torque = floats(&trace["torque"][k]);
            for (i, &t) in times.iter().enumerate() {
                let (_, speed, _) = bang_zero_bang_state(law, t);
                close(velocity[i], span[k] * speed, 1.0, "velocity");
                close(torque[i], torque_at(t), 1000.0, "torque");
            }
            // Γ is linear in t on each phase, so its square integrates exactly from the ends.
            let t1 = f("accel_time");
            let t2 = t1 + f("cruise_time");
            for (a, b) in [(0.0, t1), (t1, t2), (t2, duration)] {
                if b <= a {
                    continue;
                }
                let eps = 1e-12 * duration;
                let (ga, gb) = (torque_at(a + eps), torque_at(b - eps));
                hand_integral[k] += (b - a) * (ga * ga + ga * gb + gb * gb) / 3.0;
                hand_peak[k] = hand_peak[k].max(ga.abs()).max(gb.abs());
            }
        }
        let peak_velocity = floats(&trace["peak_velocity"]);
        let peak_torque = floats(&trace["peak_torque"]);
        let rms_torque = floats(&trace["rms_torque"]);
        let peak_speed = law["peak_speed"].as_f64().unwrap();
        for k in 0..3 {
            close(
                peak_velocity[k],
                span[k].abs() * peak_speed,
                1.0,
                "peak velocity",
            );
            assert!(
                (peak_torque[k] - hand_peak[k]).abs() <= 1e-6 * hand_peak[k],
                "motion {index} axis {k}: peak {} vs {}",
                peak_torque[k],
                hand_peak[k]
            );
            let rms = (hand_integral[k] / duration).sqrt();
            assert!(
                (rms_torque[k] - rms).abs() <= 1e-9 * rms,
                "motion {index} axis {k}: rms {} vs {rms}",
                rms_torque[k]
            );
        }
    }
}

#[tokio::test]
async fn puma_torques_are_the_full_inverse_dynamics() {
    let server = TestServer::start().await;
    let cell = serde_json::to_value(cycletune::demo::puma560_cell_spec()).unwrap();
    let task = serde_json::to_value(cycletune::demo::pick_and_place()).unwrap();
    let (_, _, session_id) = start_session(
        &server,
        &cell,
        &task,
        &json!({"generator": {"kind": "bang_zero_bang"}}),
    )
    .await;
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_eq!(next.status, 200, "{}", next.text);
    let reply = server
        .get(&format!("/v1/sessions/{session_id}/profiles?samples=25"))
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);

    let robot = cycletune::model::puma560();
    let motions = reply.json["current"]["motions"].as_array().unwrap();
    assert_eq!(
        motions.len(),
        next.json["motions"].as_array().unwrap().len()
    );
    let mut gravity_seen = false;
    for (index, trace) in motions.iter().enumerate() {
        let requested = &next.json["motions"][index];
        let (start, end) = (floats(&requested["start"]), floats(&requested["end"]));
        let times = floats(&trace["time_s"]);
        for (i, &t) in times.iter().enumerate() {
            let (s, speed, accel) = bang_zero_bang_state(&requested["law"], t);
            let q = DVector::from_fn(6, |k, _| start[k] + s * (end[k] - start[k]));
            let qd = DVector::from_fn(6, |k, _| speed * (end[k] - start[k]));
            let qdd = DVector::from_fn(6, |k, _| accel * (end[k] - start[k]));
            let expected = robot.torque(&q, &qd, &qdd);
            for k in 0..6 {
                let torque = trace["torque"][k][i].as_f64().unwrap();
                assert!(
                    (torque - expected[k]).abs() <= 1e-9 * expected.amax().max(1.0),
                    "motion {index} axis {k} t = {t}: {torque} vs {}",
                    expected[k]
                );
                gravity_seen |= speed == 0.0 && torque.abs() > 1.0;
            }
        }
    }
    assert!(
        gravity_seen,
        "at rest the shoulder holds the arm against gravity"
    );
}

#[tokio::test]
async fn the_best_cycle_is_the_result_and_outlives_the_session() {
    let server = TestServer::start().await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let mut gateway = exact_sim(&cell, 5);
    let turns = drive_gateway(&server.client, &server.base, session_id, &mut gateway, 20).await;
    assert_eq!(turns.len(), 20);

    let path = format!("/v1/sessions/{session_id}/profiles");
    let profiles = server.get(&path).await;
    assert_eq!(profiles.status, 200, "{}", profiles.text);
    assert_eq!(profiles.json["samples"], 101);
    let result = server
        .get(&format!("/v1/sessions/{session_id}/result"))
        .await;
    assert_eq!(result.status, 200, "{}", result.text);
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    let best = &profiles.json["best"];
    assert_eq!(best["evaluation"], result.json["evaluation"]);
    assert!(best["cycle"].is_null());
    for (trace, motion) in best["motions"]
        .as_array()
        .unwrap()
        .iter()
        .zip(result.json["motions"].as_array().unwrap())
    {
        assert_eq!(trace["motion"], motion["motion"]);
        close(
            trace["duration_s"].as_f64().unwrap(),
            motion["duration_s"].as_f64().unwrap(),
            1.0,
            "best duration",
        );
    }
    assert_eq!(profiles.json["current"]["cycle"], next.json["cycle"]);
    assert_eq!(profiles.json["current"]["cycle"], 21);

    let cancelled = server
        .json(
            Method::POST,
            &format!("/v1/sessions/{session_id}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(cancelled.status, 200, "{}", cancelled.text);
    let after = server.get(&path).await;
    assert_eq!(after.status, 200, "{}", after.text);
    assert!(after.json["current"].is_null(), "{}", after.json["current"]);
    assert_eq!(after.json["best"], *best);
}

#[tokio::test]
async fn bad_queries_are_refused_naming_samples() {
    let server = TestServer::start().await;
    let (_, session_id) = pick_and_place_session(&server).await;
    let before = server.snapshot().await;
    for value in ["0", "1", "2002", "abc", "-3", "2.5", "1e3", ""] {
        let reply = server
            .get(&format!(
                "/v1/sessions/{session_id}/profiles?samples={value}"
            ))
            .await;
        assert_problem(&reply, 422, Some("samples"));
        assert!(reply.json["detail"].as_str().unwrap().contains("[2, 2001]"));
    }
    let reply = server
        .get(&format!("/v1/sessions/{session_id}/profiles?sample=10"))
        .await;
    assert_eq!(reply.status, 422, "{}", reply.text);
    assert!(reply.json["detail"].as_str().unwrap().contains("samples"));
    let reply = server.get("/v1/sessions/999/profiles").await;
    assert_problem(&reply, 404, None);
    let reply = server.get("/v1/sessions/x/profiles").await;
    assert!(
        (400..500).contains(&reply.status),
        "{}: {}",
        reply.status,
        reply.text
    );
    assert_eq!(server.snapshot().await, before);
    // The edges of the range are accepted.
    for value in ["2", "2001"] {
        let reply = server
            .get(&format!(
                "/v1/sessions/{session_id}/profiles?samples={value}"
            ))
            .await;
        assert_eq!(reply.status, 200, "{value}: {}", reply.text);
    }
}

#[test]
fn the_last_sample_of_a_motion_is_its_end() {
    // t_f = 1.7362637362637363 s, for which t_f·10/10 rounds to 1.7362637362637365 > t_f: the
    // 11th uniform sample is t_f itself, and the robot is at rest there (λ = 1, λ̇ = 0). A
    // symmetric BANG-zero-BANG law with 0.5 s ramps and cruise speed v = 1/(t_f − 0.5).
    use cycletune::model::{AxisModel, IndependentAxes, JointLimits, ThermalModel};
    use cycletune::profile::{BangZeroBang, TimeLaw};
    use cycletune::session::{CellModel, MotionRequest, MotionSamples, MotionSettings};
    use nalgebra::{DMatrix, DVector};
    use std::sync::Arc;

    let duration = 1.7362637362637363_f64;
    assert!(duration * 10.0 / 10.0 > duration);
    let cruise_time = duration - 1.0;
    let peak_speed = 1.0 / (cruise_time + 0.5);
    let law = BangZeroBang {
        acceleration: 2.0 * peak_speed,
        deceleration: 2.0 * peak_speed,
        peak_speed,
        accel_time: 0.5,
        cruise_time,
        decel_time: 0.5,
    };
    assert_eq!(law.duration(), duration);
    let limits = JointLimits {
        position_min: -3.0,
        position_max: 3.0,
        velocity: 10.0,
        acceleration: 50.0,
        deceleration: None,
        torque: 1000.0,
    };
    let (inertia, viscous, coulomb) = (3.5, 1.2, 6.0);
    let robot = IndependentAxes::new(vec![AxisModel {
        inertia,
        viscous,
        coulomb,
        limits: limits.clone(),
    }])
    .unwrap();
    let thermal = ThermalModel::new(
        DMatrix::from_element(1, 1, 0.01),
        DMatrix::from_element(1, 1, 0.1),
        DVector::from_element(1, 2.0),
        25.0,
        DVector::from_element(1, 90.0),
        1,
    )
    .unwrap();
    let cell = CellModel::new(Arc::new(robot), vec![limits], thermal).unwrap();
    let motion = MotionRequest {
        motion: 0,
        start: vec![-1.0],
        end: vec![1.0],
        dwell_s: 0.0,
        duration_s: duration,
        law: TimeLaw::BangZeroBang(law),
        settings: MotionSettings::Spline {
            budget_k_s: 0.0,
            knots: Vec::new(),
            knot_times_s: Vec::new(),
            samples: MotionSamples {
                period_s: 0.004,
                time_s: Vec::new(),
                position: Vec::new(),
                velocity: Vec::new(),
            },
        },
        samples: None,
    };
    let traces = cycletune::session::trace_motions(&cell, &[motion], 11).unwrap();
    let trace = &traces[0];
    assert_eq!(trace.time_s.last(), Some(&duration));
    assert!(trace.time_s.iter().all(|t| (0.0..=duration).contains(t)));
    // Uniform instants t_f·i/10, plus both sides of the two inner breakpoints and the inner side
    // of each end.
    assert_eq!(trace.time_s.len(), 11 + 2 * 2 + 2);
    // At rest at t_f: no velocity, and the torque that holds the axis still is zero here.
    assert_eq!(trace.velocity[0].last(), Some(&0.0));
    assert_eq!(trace.torque[0].last(), Some(&0.0));
}
