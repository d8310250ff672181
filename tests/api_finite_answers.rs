//! Property (issue 13): no answer of the numerical routes holds a number that is not finite,
//! whatever accepted input produced it. JSON has no NaN or infinity: serde writes them as
//! `null`, so an accepted answer must have no `null` where the contract types a number, and a
//! refused one must be a 4xx problem naming a field, never a 5xx.

mod common;

use common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use reqwest::Method;
use serde_json::{Value, json};

/// Members that the contract documents as nullable in these answers.
const NULLABLE: &[&str] = &["constraint", "duration", "limiting_point", "solver"];

/// The JSON pointers of every `null` in `value` whose member is not documented as nullable.
fn unexpected_nulls(value: &Value, at: &str, found: &mut Vec<String>) {
    match value {
        Value::Null => {
            let key = at.rsplit('/').next().unwrap_or_default();
            if !NULLABLE.contains(&key) {
                found.push(at.to_owned());
            }
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                unexpected_nulls(item, &format!("{at}/{i}"), found);
            }
        }
        Value::Object(members) => {
            for (key, member) in members {
                unexpected_nulls(member, &format!("{at}/{key}"), found);
            }
        }
        _ => {}
    }
}

/// Asserts the reply is either an accepted answer with only finite numbers, or a 4xx problem
/// naming a field.
fn assert_finite_or_refused(reply: &Reply, body: &Value) {
    assert!(
        reply.status == 200 || (400..500).contains(&reply.status),
        "status {} for {body}: {}",
        reply.status,
        reply.text
    );
    if reply.status == 200 {
        let mut found = Vec::new();
        unexpected_nulls(&reply.json, "", &mut found);
        let head: String = reply.text.chars().take(400).collect();
        assert!(found.is_empty(), "nulls at {found:?} for {body}: {head}");
    } else {
        assert_eq!(
            reply.content_type(),
            "application/problem+json",
            "{}",
            reply.text
        );
    }
}

/// Magnitudes from the tiniest to beyond the accepted ranges, both signs, and zero.
fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(1e-300),
        Just(1e12),
        Just(1e13),
        Just(1e308),
        Just(f64::MAX),
        -1e6..1e6f64,
        (-308i32..308).prop_map(|e| 10f64.powi(e)),
        (-308i32..308).prop_map(|e| -(10f64.powi(e))),
    ]
}

/// Mostly values inside the accepted ranges of samples and spans, sometimes any magnitude.
fn mostly(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![4 => range, 1 => magnitude()]
}

/// Runs `cases` proptest cases of `strategy`, each posted by `post` on a shared server; at
/// least a tenth of them must be accepted, so that the property is not only about refusals.
fn check<S: Strategy>(cases: u32, strategy: S, post: impl Fn(S::Value) -> (Reply, Value))
where
    S::Value: std::fmt::Debug,
{
    let accepted = std::cell::Cell::new(0u32);
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&strategy, |value| {
            let (reply, body) = post(value);
            assert_finite_or_refused(&reply, &body);
            accepted.set(accepted.get() + u32::from(reply.status == 200));
            Ok(())
        })
        .unwrap();
    assert!(
        accepted.get() * 10 >= cases,
        "{} of {cases} cases accepted",
        accepted.get()
    );
}

#[test]
fn thermal_predictions_are_finite_or_refused() {
    let runtime = tokio::runtime::Runtime::new().unwrap();
    let server = runtime.block_on(TestServer::start());
    let cell_id = runtime.block_on(server.create("/v1/cells", &cell_example()))["cell_id"]
        .as_i64()
        .unwrap();
    let path = format!("/v1/cells/{cell_id}/thermal-prediction");
    check(
        200,
        (magnitude(), magnitude(), proptest::option::of(magnitude())),
        |(torque, velocity, duration)| {
            let mut squares = json!({"mean_sq_torque": [torque], "mean_sq_velocity": [velocity]});
            if let Some(duration) = duration {
                squares["duration"] = json!(duration);
            }
            let body = json!({"mean_squares": squares});
            (
                runtime.block_on(server.json(Method::POST, &path, &body)),
                body,
            )
        },
    );
    check(
        200,
        (
            proptest::collection::vec(mostly(-1e6..1e6), 3),
            proptest::collection::vec(mostly(-1e6..1e6), 3),
            mostly(1e-6..1e6),
        ),
        |(torque, velocity, span)| {
            let timestamps = json!([0.0, span.abs() / 2.0, span.abs()]);
            let body = json!({"trace": {"timestamps": timestamps, "torque": [torque],
                                        "velocity": [velocity]}});
            (
                runtime.block_on(server.json(Method::POST, &path, &body)),
                body,
            )
        },
    );
    runtime.block_on(server.stop());
}

#[test]
fn thermal_identifications_are_finite_or_refused() {
    let runtime = tokio::runtime::Runtime::new().unwrap();
    let server = runtime.block_on(TestServer::start());
    let cell_id = runtime.block_on(server.create("/v1/cells", &cell_example()))["cell_id"]
        .as_i64()
        .unwrap();
    let path = format!("/v1/cells/{cell_id}/thermal-identification");
    let example = example("/v1/cells/{cell_id}/thermal-identification", "post");
    let runs = example["runs"].as_array().unwrap().len();
    check(
        300,
        (
            0..runs,
            prop_oneof![
                Just("/mean_sq_torque/0"),
                Just("/mean_sq_velocity/0"),
                Just("/ambient_temperature_c"),
                Just("/stabilized_temperature_c/0"),
                Just("/stabilized_temperature_c/1"),
            ],
            magnitude(),
            prop_oneof![Just(0.5), Just(0.95), Just(0.999_999), 0.0..1.0f64],
        ),
        |(run, member, value, confidence)| {
            let body = with(
                with(
                    example.clone(),
                    &format!("/runs/{run}{member}"),
                    json!(value),
                ),
                "/confidence",
                json!(confidence),
            );
            (
                runtime.block_on(server.json(Method::POST, &path, &body)),
                body,
            )
        },
    );
    runtime.block_on(server.stop());
}

#[test]
fn profiles_are_finite_or_refused() {
    let runtime = tokio::runtime::Runtime::new().unwrap();
    let server = runtime.block_on(TestServer::start());
    let example = example("/v1/profiles", "post");
    // The analytic generator is exact and quick: the property is about the numbers around it.
    let analytic = with(example.clone(), "/generator", json!({"kind": "analytic"}));
    check(
        120,
        (
            prop_oneof![
                Just("/budget"),
                Just("/sample_period"),
                Just("/motion/end/0")
            ],
            magnitude(),
        ),
        |(member, value)| {
            let body = with(analytic.clone(), member, json!(value));
            (
                runtime.block_on(server.json(Method::POST, "/v1/profiles", &body)),
                body,
            )
        },
    );
    runtime.block_on(server.stop());
}
