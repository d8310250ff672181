//! The edges of the contract (issue 13): every status a route answers is in openapi.yaml, a
//! member the spec calls nullable is taken as absent, an integer written `864.0` is an integer,
//! invalid UTF-8 is a malformed body (400), and tagged unions are typed `oneOf` with a
//! discriminator. Each refusal names its `field` where one is to blame and leaves the database
//! as it was.

mod common;

use common::{
    TestServer, assert_problem, cell_example, exact_sim, example, pick_and_place_cell,
    pick_and_place_task, spec, start_session, with,
};
use reqwest::Method;
use serde_json::{Value, json};

const PREDICTION: &str = "/v1/cells/{cell_id}/thermal-prediction";

/// Registers the contract's example cell; its key.
async fn example_cell(server: &TestServer) -> i64 {
    server.create("/v1/cells", &cell_example()).await["cell_id"]
        .as_i64()
        .unwrap()
}

/// The JSON text of `value` with the placeholder string `MARK` replaced by raw `bytes`.
fn with_raw_bytes(value: &Value, bytes: &[u8]) -> Vec<u8> {
    let text = serde_json::to_vec(value).unwrap();
    let at = text
        .windows(4)
        .position(|window| window == b"MARK")
        .expect("a MARK in the body");
    [&text[..at], bytes, &text[at + 4..]].concat()
}

#[tokio::test]
async fn deleting_a_task_with_sessions_is_a_documented_409() {
    let responses = &spec()["paths"]["/v1/cells/{cell_id}/tasks/{task_id}"]["delete"]["responses"];
    assert_eq!(
        responses["409"]["$ref"], "#/components/responses/Conflict",
        "the spec lists the 409"
    );
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (cell_id, task_id, session_id) = start_session(
        &server,
        &pick_and_place_cell(),
        &pick_and_place_task(),
        &start,
    )
    .await;
    let before = server.snapshot().await;
    let reply = server
        .delete(&format!("/v1/cells/{cell_id}/tasks/{task_id}"))
        .await;
    assert_problem(&reply, 409, Some(""));
    assert!(
        reply.json["detail"]
            .as_str()
            .unwrap()
            .contains(&session_id.to_string()),
        "the detail names the session: {}",
        reply.text
    );
    assert_eq!(server.snapshot().await, before, "nothing deleted");
    let task = server
        .get(&format!("/v1/cells/{cell_id}/tasks/{task_id}"))
        .await;
    assert_eq!(task.status, 200, "{}", task.text);
    server.stop().await;
}

#[tokio::test]
async fn null_mean_squares_is_absent_as_the_spec_says() {
    let schema = &spec()["components"]["schemas"]["PredictionRequest"]["properties"];
    for member in ["trace", "mean_squares", "quadrature"] {
        assert!(
            schema[member]["type"]
                .as_array()
                .is_some_and(|types| types.contains(&json!("null"))),
            "the spec types {member} as nullable: {}",
            schema[member]
        );
    }
    let server = TestServer::start().await;
    let cell_id = example_cell(&server).await;
    let path = format!("/v1/cells/{cell_id}/thermal-prediction");
    let body = example(PREDICTION, "post");
    let plain = server.json(Method::POST, &path, &body).await;
    assert_eq!(plain.status, 200, "{}", plain.text);
    let before = server.snapshot().await;
    let with_null = server
        .json(
            Method::POST,
            &path,
            &with(body.clone(), "/mean_squares", Value::Null),
        )
        .await;
    assert_eq!(with_null.status, 200, "{}", with_null.text);
    assert_eq!(with_null.json, plain.json, "null is the same as absent");
    // Neither given: the trace is asked for.
    let neither = server
        .json(
            Method::POST,
            &path,
            &json!({"trace": null, "mean_squares": null}),
        )
        .await;
    assert_problem(&neither, 422, Some("trace"));
    // A value of the wrong type is named.
    let wrong = server
        .json(Method::POST, &path, &with(body, "/mean_squares", json!(3)))
        .await;
    assert_problem(&wrong, 422, Some("mean_squares"));
    assert_eq!(
        server.snapshot().await,
        before,
        "a prediction stores nothing"
    );
    server.stop().await;
}

#[tokio::test]
async fn null_cell_id_of_a_profile_is_absent_as_the_spec_says() {
    let properties = &spec()["components"]["schemas"]["ProfileRequest"]["properties"];
    assert_eq!(properties["cell_id"]["type"], json!(["integer", "null"]));
    for member in ["robot", "thermal"] {
        assert!(
            properties[member]["oneOf"]
                .as_array()
                .is_some_and(|alternatives| alternatives.contains(&json!({"type": "null"}))),
            "{member} is nullable: {}",
            properties[member]
        );
    }
    let server = TestServer::start().await;
    let cell_id = example_cell(&server).await;
    let body = with(
        example("/v1/profiles", "post"),
        "/generator",
        json!({"kind": "analytic"}),
    );
    let before = server.snapshot().await;
    let plain = server.json(Method::POST, "/v1/profiles", &body).await;
    assert_eq!(plain.status, 200, "{}", plain.text);
    let with_null = server
        .json(
            Method::POST,
            "/v1/profiles",
            &with(body.clone(), "/cell_id", Value::Null),
        )
        .await;
    assert_eq!(with_null.status, 200, "{}", with_null.text);
    assert_eq!(with_null.json, plain.json, "null is the same as absent");
    for (cell, status) in [(json!("1"), 422), (json!(1.5), 422), (json!(cell_id), 422)] {
        // A string, a fraction, and a cell together with an inline robot are refused.
        let reply = server
            .json(
                Method::POST,
                "/v1/profiles",
                &with(body.clone(), "/cell_id", cell),
            )
            .await;
        assert_problem(&reply, status, Some("cell_id"));
    }
    assert_eq!(server.snapshot().await, before, "a profile stores nothing");
    server.stop().await;
}

#[tokio::test]
async fn an_integer_may_be_written_with_a_zero_fraction() {
    let server = TestServer::start().await;
    let cell = pick_and_place_cell();
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (_, _, session_id) = start_session(&server, &cell, &pick_and_place_task(), &start).await;
    let next = server.get(&format!("/v1/sessions/{session_id}/next")).await;
    assert_eq!(next.status, 200, "{}", next.text);
    let request: cycletune::session::CycleRequest = serde_json::from_str(&next.text).unwrap();
    let measurement = serde_json::to_value(exact_sim(&cell, 7).run(&request).unwrap()).unwrap();
    let cycle = request.cycle as f64;
    let path = format!("/v1/sessions/{session_id}/cycles");

    let before = server.snapshot().await;
    let fraction = with(measurement.clone(), "/cycle", json!(cycle + 0.5));
    let reply = server.json(Method::POST, &path, &fraction).await;
    assert_problem(&reply, 422, Some("cycle"));
    let huge = with(measurement.clone(), "/cycle", json!(1e30));
    let reply = server.json(Method::POST, &path, &huge).await;
    assert_problem(&reply, 422, Some("cycle"));
    assert_eq!(
        server.snapshot().await,
        before,
        "refused measurements write nothing"
    );

    let integral = with(measurement, "/cycle", json!(cycle));
    let text = serde_json::to_string(&integral).unwrap();
    assert!(text.contains(&format!("\"cycle\":{cycle:.1}")), "{text}");
    let reply = server.raw_json(Method::POST, &path, text).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(reply.json["cycle"], request.cycle);
    assert_ne!(server.snapshot().await, before, "the measurement is stored");
    let stored: Vec<u8> = server
        .query_one(&format!(
            "select data from measurement where cycle = {}",
            request.cycle
        ))
        .await;
    let replayed =
        cycletune::store::encoding::decode(&stored).expect("the stored measurement replays");
    assert_eq!(
        serde_json::to_value(replayed).unwrap()["cycle"],
        request.cycle
    );

    // The same inside a generator's settings, which the profile route reads in a second pass.
    let body = with(
        example("/v1/profiles", "post"),
        "/generator/settings/knots",
        json!(8.0),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &body).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(reply.json["law"]["knots"].as_array().unwrap().len(), 8);
    // A fraction is refused; serde's tagged generator names only the union it failed in.
    let body = with(body, "/generator/settings/knots", json!(8.5));
    let reply = server.json(Method::POST, "/v1/profiles", &body).await;
    assert_problem(&reply, 422, Some("generator"));
    assert!(reply.text.contains("8.5"), "{}", reply.text);
    server.stop().await;
}

#[tokio::test]
async fn invalid_utf8_inside_a_string_is_a_malformed_body() {
    let server = TestServer::start().await;
    let cell_id = example_cell(&server).await;
    let task = server
        .create(
            &format!("/v1/cells/{cell_id}/tasks"),
            &example("/v1/cells/{cell_id}/tasks", "post"),
        )
        .await;
    let task_id = task["task_id"].as_i64().unwrap();
    let before = server.snapshot().await;
    let cases = [
        (
            Method::POST,
            "/v1/cells".to_owned(),
            with(cell_example(), "/name", json!("cell MARK")),
        ),
        (
            Method::PUT,
            format!("/v1/cells/{cell_id}/tasks/{task_id}"),
            with(
                example("/v1/cells/{cell_id}/tasks", "post"),
                "/name",
                json!("MARK"),
            ),
        ),
    ];
    for (method, path, body) in cases {
        for bytes in [&b"\xff"[..], b"\xc3", b"\xed\xa0\x80"] {
            let reply = server
                .raw_json(method.clone(), &path, with_raw_bytes(&body, bytes))
                .await;
            assert_problem(&reply, 400, Some(""));
            assert_eq!(
                reply.json["type"], "urn:cycletune:problem:malformed-json",
                "{method} {path}: {}",
                reply.text
            );
        }
    }
    assert_eq!(server.snapshot().await, before, "nothing written");
    server.stop().await;
}

/// Every schema of `components.schemas`, with its name.
fn schemas(spec: &Value) -> Vec<(String, Value)> {
    spec["components"]["schemas"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, schema)| (name.clone(), schema.clone()))
        .collect()
}

#[test]
fn tagged_unions_are_one_of_with_a_discriminator() {
    let spec = spec();
    // Each union the server reads or writes by `kind`, and where it appears.
    for (union, used_at) in [
        ("Robot", "/components/schemas/CellInput/properties/robot"),
        (
            "ProfileGenerator",
            "/components/schemas/ProfileRequest/properties/generator",
        ),
        (
            "BangZeroBangLimits",
            "/components/schemas/BangZeroBangProfileGenerator/properties/limits",
        ),
        ("TimeLaw", "/components/schemas/Profile/properties/law"),
        ("TimeLaw", "/components/schemas/CycleMotion/properties/law"),
        (
            "MotionSettings",
            "/components/schemas/CycleMotion/properties/settings",
        ),
        (
            "SessionGenerator",
            "/components/schemas/SessionStart/properties/generator",
        ),
        (
            "MeasuredDuty",
            "/components/schemas/CompletedMeasurement/properties/duty",
        ),
        (
            "Binding",
            "/components/schemas/MotionBinding/properties/binding",
        ),
    ] {
        let at = spec
            .pointer(used_at)
            .unwrap_or_else(|| panic!("no {used_at}"));
        assert_eq!(
            at["$ref"],
            format!("#/components/schemas/{union}"),
            "{used_at} refers to {union}"
        );
        let schema = &spec["components"]["schemas"][union];
        assert_eq!(schema["discriminator"]["propertyName"], "kind", "{union}");
        let mapping = schema["discriminator"]["mapping"].as_object().unwrap();
        let alternatives = schema["oneOf"].as_array().unwrap();
        assert_eq!(mapping.len(), alternatives.len(), "{union}");
        for (kind, target) in mapping {
            assert!(
                alternatives.contains(&json!({"$ref": target})),
                "{union}: {target} is one of the alternatives"
            );
            let pointer = target.as_str().unwrap().strip_prefix('#').unwrap();
            let variant = spec.pointer(pointer).unwrap();
            assert_eq!(
                variant["properties"]["kind"]["const"],
                kind.as_str(),
                "{target}"
            );
            assert!(
                variant["required"]
                    .as_array()
                    .is_some_and(|required| required.contains(&json!("kind"))),
                "{target} requires kind"
            );
        }
    }
    // No union is left as an object whose `kind` is one of several names, described in prose.
    for (name, schema) in schemas(&spec) {
        let mut stack = vec![(name.clone(), schema)];
        while let Some((at, value)) = stack.pop() {
            if let Some(kind) = value.pointer("/properties/kind/enum") {
                panic!("{at}: `kind` is an enum {kind}, not the discriminator of a oneOf");
            }
            match value {
                Value::Object(members) => stack.extend(
                    members
                        .into_iter()
                        .map(|(key, v)| (format!("{at}.{key}"), v)),
                ),
                Value::Array(items) => stack.extend(
                    items
                        .into_iter()
                        .enumerate()
                        .map(|(i, v)| (format!("{at}[{i}]"), v)),
                ),
                _ => {}
            }
        }
    }
}

#[test]
fn every_body_route_lists_the_refusals_of_a_body() {
    let spec = spec();
    for (path, item) in spec["paths"].as_object().unwrap() {
        for (method, operation) in item.as_object().unwrap() {
            if operation.get("requestBody").is_none() {
                continue;
            }
            let responses = &operation["responses"];
            for (code, target) in [
                ("400", "MalformedJson"),
                ("413", "PayloadTooLarge"),
                ("415", "UnsupportedMediaType"),
                ("422", "Invalid"),
            ] {
                assert_eq!(
                    responses[code]["$ref"],
                    format!("#/components/responses/{target}"),
                    "{method} {path} lists {code}"
                );
            }
            if path.starts_with("/v1/") && path != "/v1/login" {
                assert_eq!(
                    responses["503"]["$ref"], "#/components/responses/Timeout",
                    "{method} {path} lists the timeout"
                );
            }
        }
    }
}

#[tokio::test]
async fn schemathesis_findings_stay_fixed() {
    let server = TestServer::start().await;
    let cell_id = example_cell(&server).await;
    let before = server.snapshot().await;
    // The audit trail holds writes only: another method is a typo, not an empty filter.
    for (query, status) in [
        ("method=AAA", 422),
        ("method=GET", 422),
        ("method=post", 200),
        ("method=DELETE", 200),
    ] {
        let reply = server
            .send_as(
                Some(&server.tokens.admin),
                Method::GET,
                &format!("/v1/audit?{query}"),
                None,
                &[],
            )
            .await;
        if status == 200 {
            assert_eq!(reply.status, 200, "{query}: {}", reply.text);
        } else {
            assert_problem(&reply, status, Some("method"));
        }
    }
    // A confidence level whose Student quantile is infinite (null interval ends) is refused,
    // with `apply=true` as well.
    let path = format!("/v1/cells/{cell_id}/thermal-identification?apply=true");
    let body = example("/v1/cells/{cell_id}/thermal-identification", "post");
    for confidence in [0.9999999999999999, 0.9999991, 0.4999] {
        let reply = server
            .json(
                Method::POST,
                &path,
                &with(body.clone(), "/confidence", json!(confidence)),
            )
            .await;
        assert_problem(&reply, 422, Some("confidence"));
    }
    assert_eq!(server.snapshot().await, before, "nothing written");
    let reply = server
        .json(
            Method::POST,
            &path.replace("?apply=true", ""),
            &with(body, "/confidence", json!(0.999999)),
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert!(reply.json["t_quantile"].as_f64().unwrap().is_finite());
    server.stop().await;
}

#[tokio::test]
async fn null_settings_take_their_defaults_as_the_spec_says() {
    let schemas = &spec()["components"]["schemas"];
    for pointer in [
        "/SessionStart/properties/rho_begin",
        "/SessionStart/properties/cycles_per_evaluation",
        "/SessionStart/properties/sample_period_s",
        "/BangZeroBangGenerator/properties/max_scale",
        "/SafetySettings/properties/guard_c",
        "/TokenInput/properties/cell_id",
        "/TokenInput/properties/expires_in_s",
    ] {
        let types = &schemas.pointer(pointer).unwrap()["type"];
        assert!(
            types.as_array().is_some_and(|t| t.contains(&json!("null"))),
            "{pointer} is nullable: {types}"
        );
    }
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang", "max_scale": null},
        "rho_begin": null, "cycles_per_evaluation": null, "sample_period_s": null,
        "safety": {"guard_c": null}});
    let (_, _, session_id) = start_session(
        &server,
        &pick_and_place_cell(),
        &pick_and_place_task(),
        &start,
    )
    .await;
    let session = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(session.status, 200, "{}", session.text);
    let spec = &session.json["spec"];
    assert_eq!(
        (
            &spec["rho_begin"],
            &spec["cycles_per_evaluation"],
            &spec["sample_period_s"]
        ),
        (&json!(0.15), &json!(1), &json!(0.004)),
        "{spec}"
    );
    let token = json!({"name": "control-room", "role": "viewer", "cell_id": null,
        "expires_in_s": null});
    let reply = server
        .send_as(
            Some(&server.tokens.admin),
            Method::POST,
            "/v1/tokens",
            Some(&token),
            &[],
        )
        .await;
    assert_eq!(reply.status, 201, "{}", reply.text);
    server.stop().await;
}
