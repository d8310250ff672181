//! `GET /v1/sessions/{id}/next?sample_period_s=`: joint set points for every law kind, for a
//! gateway that streams positions instead of typing percentages into the controller.
//!
//! - A BANG-zero-BANG motion's samples equal the trapezoid computed here from the motion's own
//!   path limits alone (λ̈ = a, then λ̇ = v, then λ̈ = −d, from λ = 0 to 1 at rest), mapped on
//!   the straight path q = q_start + λ·(q_end − q_start).
//! - Every law starts at `start` and ends at `end` at rest, on the period's grid, within the
//!   joint speed limits; a spline motion's samples equal the ones its settings already carry.
//! - Without the parameter nothing changes; bad values are refused naming `sample_period_s`.

mod common;

use common::*;
use serde_json::{Value, json};

fn floats(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("an array: {value}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// λ and λ̇ at `t` of the fastest rest-to-rest trapezoid from 0 to 1 under path speed `v`,
/// acceleration `a` and deceleration `d`, and its duration.
fn trapezoid(v: f64, a: f64, d: f64, t: f64) -> (f64, f64, f64) {
    // The peak speed is v, or lower when the motion is too short to cruise: a triangle whose
    // two ramps cover the whole path, peak²/(2a) + peak²/(2d) = 1.
    let peak = v.min((2.0 * a * d / (a + d)).sqrt());
    let (t1, ramp_up) = (peak / a, peak * peak / (2.0 * a));
    let ramp_down = peak * peak / (2.0 * d);
    let cruise = (1.0 - ramp_up - ramp_down) / peak;
    let tf = t1 + cruise + peak / d;
    let state = if t <= 0.0 {
        (0.0, 0.0)
    } else if t >= tf {
        (1.0, 0.0)
    } else if t < t1 {
        (a * t * t / 2.0, a * t)
    } else if t < t1 + cruise {
        (ramp_up + peak * (t - t1), peak)
    } else {
        let left = tf - t;
        (1.0 - d * left * left / 2.0, d * left)
    };
    (state.0, state.1, tf)
}

/// Checks what every law's samples must satisfy; returns (time_s, position, velocity).
fn check_common(motion: &Value, period: f64) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let samples = &motion["samples"];
    assert_eq!(samples["period_s"].as_f64(), Some(period));
    let time = floats(&samples["time_s"]);
    let position: Vec<Vec<f64>> = samples["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    let velocity: Vec<Vec<f64>> = samples["velocity"]
        .as_array()
        .unwrap()
        .iter()
        .map(floats)
        .collect();
    let start = floats(&motion["start"]);
    let end = floats(&motion["end"]);
    let duration = motion["duration_s"].as_f64().unwrap();
    assert_eq!(position.len(), start.len());
    assert_eq!(velocity.len(), start.len());
    // The grid: 0, period, 2·period, … and t_f last.
    assert_eq!(time[0], 0.0);
    assert!((time.last().unwrap() - duration).abs() < 1e-12);
    for (i, pair) in time.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if i + 2 < time.len() {
            assert!((step - period).abs() < 1e-9, "step {step} at {i}");
        } else {
            assert!(step > 0.0 && step <= period + 1e-12, "last step {step}");
        }
    }
    for k in 0..start.len() {
        assert_eq!(position[k].len(), time.len());
        assert_eq!(velocity[k].len(), time.len());
        assert!((position[k][0] - start[k]).abs() < 1e-12, "axis {k} start");
        assert!(
            (position[k].last().unwrap() - end[k]).abs() < 1e-9,
            "axis {k} end"
        );
        assert!(velocity[k][0].abs() < 1e-12);
        assert!(velocity[k].last().unwrap().abs() < 1e-9);
    }
    (time, position, velocity)
}

#[tokio::test]
async fn bang_zero_bang_samples_are_the_trapezoid_of_the_motion_limits() {
    let server = TestServer::start().await;
    let (cell, session_id) = pick_and_place_session(&server).await;
    let plain = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_eq!(plain.status, 200, "{}", plain.text);
    assert!(
        plain.json["motions"]
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m.get("samples").is_none()),
        "samples are opt-in"
    );
    let period = 0.004;
    let sampled = server
        .get(&format!(
            "/v1/sessions/{session_id}/next?sample_period_s={period}"
        ))
        .await;
    assert_eq!(sampled.status, 200, "{}", sampled.text);
    // The very same cycle, with the samples added.
    let mut stripped = sampled.json.clone();
    for m in stripped["motions"].as_array_mut().unwrap() {
        m.as_object_mut().unwrap().remove("samples");
    }
    assert_eq!(stripped, plain.json);

    let speed_limits: Vec<f64> = cell["robot"]["axes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["limits"]["velocity"].as_f64().unwrap())
        .collect();
    for motion in sampled.json["motions"].as_array().unwrap() {
        let (time, position, velocity) = check_common(motion, period);
        let path = &motion["settings"]["path"];
        let f = |name: &str| path[name].as_f64().unwrap();
        let (v, a, d) = (f("velocity"), f("acceleration"), f("deceleration"));
        let (_, _, tf) = trapezoid(v, a, d, 0.0);
        let duration = motion["duration_s"].as_f64().unwrap();
        assert!(
            (tf - duration).abs() < 1e-9 * duration,
            "{tf} vs {duration}"
        );
        let start = floats(&motion["start"]);
        let end = floats(&motion["end"]);
        for (i, &t) in time.iter().enumerate() {
            let (lambda, speed, _) = trapezoid(v, a, d, t);
            for k in 0..start.len() {
                let travel = end[k] - start[k];
                let q = start[k] + lambda * travel;
                assert!(
                    (position[k][i] - q).abs() < 1e-9,
                    "axis {k} at {t}: {} vs {q}",
                    position[k][i]
                );
                assert!((velocity[k][i] - speed * travel).abs() < 1e-9);
                assert!(velocity[k][i].abs() <= speed_limits[k] * (1.0 + 1e-9));
            }
        }
    }
}

#[tokio::test]
async fn spline_samples_match_the_ones_the_settings_carry() {
    let generator = json!({"kind": "spline", "knots": 6});
    let motions = budget_samples_match_the_ones_the_settings_carry(generator, "spline").await;
    for motion in &motions {
        let settings = &motion["settings"];
        assert_eq!(floats(&settings["knots"]), floats(&motion["law"]["knots"]));
        assert_eq!(
            floats(&settings["knot_times_s"]),
            floats(&motion["law"]["times"])
        );
    }
}

#[tokio::test]
async fn convex_samples_match_the_ones_the_settings_carry() {
    let generator = json!({"kind": "spline", "solver": "convex", "grid_points": 24});
    let motions = budget_samples_match_the_ones_the_settings_carry(generator, "convex").await;
    for motion in &motions {
        let settings = &motion["settings"];
        let abscissae = floats(&settings["abscissae"]);
        let times = floats(&settings["times_s"]);
        assert_eq!(abscissae.len(), 24);
        assert_eq!(abscissae, floats(&motion["law"]["abscissae"]));
        assert_eq!(times, floats(&motion["law"]["times"]));
        assert_eq!((abscissae[0], abscissae[23]), (0.0, 1.0));
        assert_eq!(times[0], 0.0);
        let duration = motion["duration_s"].as_f64().unwrap();
        assert!((times[23] - duration).abs() <= 1e-12 * duration);
        assert!(times.windows(2).all(|w| w[1] > w[0]));
    }
}

/// Runs a budget session with `generator` to its first optimized cycle; checks that its
/// motions' settings are of `kind` and carry the samples `next` gives; returns the motions.
async fn budget_samples_match_the_ones_the_settings_carry(
    generator: Value,
    kind: &str,
) -> Vec<Value> {
    let server = TestServer::start().await;
    let start = json!({"generator": generator, "sample_period_s": 0.01});
    let cell = pick_and_place_cell();
    let (_, _, session_id) = start_session(&server, &cell, &pick_and_place_task(), &start).await;
    // The session echoes the generator it runs (`spline` unless asked).
    let session = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(
        session.json["spec"]["generator"]["solver"], kind,
        "{}",
        session.text
    );
    // The nominal cycles come first, as BANG-zero-BANG motions; run them to the first budget
    // motion.
    let mut sim = exact_sim(&cell, 7);
    let mut sampled = None;
    for _ in 0..20 {
        let reply = server
            .get(&format!(
                "/v1/sessions/{session_id}/next?sample_period_s=0.01"
            ))
            .await;
        assert_eq!(reply.status, 200, "{}", reply.text);
        if reply.json["motions"][0]["settings"]["kind"] != "bang_zero_bang" {
            sampled = Some(reply);
            break;
        }
        for motion in reply.json["motions"].as_array().unwrap() {
            check_common(motion, 0.01);
        }
        gateway_turn(&server.client, &server.base, session_id, &mut sim)
            .await
            .expect("the session runs");
    }
    let sampled = sampled.expect("a budget cycle within 20 cycles");
    let motions = sampled.json["motions"].as_array().unwrap().clone();
    for motion in &motions {
        assert_eq!(motion["settings"]["kind"], kind);
        let (time, position, velocity) = check_common(motion, 0.01);
        let own = &motion["settings"]["samples"];
        assert_eq!(floats(&own["time_s"]).len(), time.len());
        for k in 0..position.len() {
            let own_q = floats(&own["position"][k]);
            let own_v = floats(&own["velocity"][k]);
            for i in 0..time.len() {
                assert!(
                    (own_q[i] - position[k][i]).abs() < 1e-9,
                    "axis {k} sample {i}"
                );
                assert!(
                    (own_v[i] - velocity[k][i]).abs() < 1e-9,
                    "axis {k} sample {i}"
                );
            }
        }
    }
    motions
}

#[tokio::test]
async fn bad_sample_periods_are_refused_and_change_nothing() {
    let server = TestServer::start().await;
    let (_, session_id) = pick_and_place_session(&server).await;
    let before = server.get(&format!("/v1/sessions/{session_id}")).await;
    for bad in ["0", "-0.004", "nan", "inf", "2", "0.00001", "fast", ""] {
        let reply = server
            .get(&format!(
                "/v1/sessions/{session_id}/next?sample_period_s={bad}"
            ))
            .await;
        assert_problem(&reply, 422, Some("sample_period_s"));
    }
    let after = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(before.json, after.json);
    let unknown = server
        .get(&format!("/v1/sessions/{session_id}/next?period=0.004"))
        .await;
    assert_problem(&unknown, 422, Some("period"));
}

/// The six-axis cell body of the README (after its `six-axis-cell` marker).
fn readme_six_axis_cell() -> Value {
    let readme = include_str!("../README.md");
    let marked = readme
        .split("<!-- six-axis-cell -->")
        .nth(1)
        .expect("the README marks its six-axis cell");
    let body = marked
        .split("```json")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("a json block after the marker");
    serde_json::from_str(body).expect("the README's six-axis cell is JSON")
}

#[tokio::test]
async fn the_readme_six_axis_cell_heats_each_motor_by_its_own_axis() {
    let server = TestServer::start().await;
    let cell = readme_six_axis_cell();
    let created = server.json(reqwest::Method::POST, "/v1/cells", &cell).await;
    assert_eq!(created.status, 201, "{}", created.text);
    let cell_id = created.json["cell_id"].as_i64().unwrap();
    let thermal = &cell["thermal"];
    let (a, b, gamma) = (
        floats(&thermal["a"]),
        floats(&thermal["b"]),
        floats(&thermal["gamma"]),
    );
    assert_eq!(a.len(), 6);
    // Eq. (1) with diagonal A and B: T_j = T_amb + a_j·I_j + b_j·V_j + γ_j, axis j alone.
    let torque = [30.0, 400.0, 90.0, 2.0, 1.5, 0.5];
    let velocity = [0.5, 0.4, 0.9, 2.0, 2.5, 3.0];
    let prediction = server
        .json(
            reqwest::Method::POST,
            &format!("/v1/cells/{cell_id}/thermal-prediction"),
            &json!({"mean_squares": {"mean_sq_torque": torque, "mean_sq_velocity": velocity}}),
        )
        .await;
    assert_eq!(prediction.status, 200, "{}", prediction.text);
    let temperature = floats(&prediction.json["stabilized_temperature_c"]);
    for j in 0..6 {
        let expected = 25.0 + a[j] * torque[j] + b[j] * velocity[j] + gamma[j];
        assert!(
            (temperature[j] - expected).abs() < 1e-9,
            "point {j}: {} vs {expected}",
            temperature[j]
        );
    }
    // A flat list of the wrong length for this arm names the member.
    let short = with(cell, "/thermal/a", json!([0.004, 0.002, 0.006]));
    let refused = server
        .json(reqwest::Method::POST, "/v1/cells", &short)
        .await;
    assert_problem(&refused, 422, None);
    assert!(
        refused.json["field"]
            .as_str()
            .unwrap()
            .starts_with("thermal.a")
    );
}
