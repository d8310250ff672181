//! The contract `openapi.yaml` against the router: same routes, every request-body example
//! works on a fresh server when posted in the order of the spec, and every route declares its
//! security and the 401, 403 and 429 answers the access checks give.

mod common;

use std::collections::BTreeSet;

use common::{TestServer, spec};
use reqwest::Method;
use serde_json::Value;

const METHODS: [&str; 5] = ["get", "post", "put", "patch", "delete"];

#[test]
fn router_and_spec_have_the_same_routes() {
    let spec = spec();
    assert_eq!(spec["openapi"], "3.1.0");
    let mut in_spec = BTreeSet::new();
    for (path, item) in spec["paths"].as_object().expect("paths") {
        for method in METHODS {
            if item.get(method).is_some() {
                in_spec.insert((method.to_uppercase(), path.clone()));
            }
        }
    }
    let in_router: BTreeSet<(String, String)> = cycletune::api::routes()
        .into_iter()
        .map(|(method, path)| (method.to_string(), path.to_owned()))
        .collect();
    assert_eq!(in_router, in_spec);
}

#[test]
fn every_reference_resolves() {
    let spec = spec();
    let mut stack = vec![&spec];
    let mut count = 0;
    while let Some(value) = stack.pop() {
        match value {
            Value::Object(map) => {
                if let Some(Value::String(target)) = map.get("$ref") {
                    let pointer = target.strip_prefix('#').expect("local reference");
                    assert!(spec.pointer(pointer).is_some(), "dangling {target}");
                    count += 1;
                }
                stack.extend(map.values());
            }
            Value::Array(items) => stack.extend(items),
            _ => {}
        }
    }
    assert!(count > 10);
}

#[tokio::test]
async fn request_examples_work_in_spec_order() {
    let server = TestServer::start().await;
    let spec = spec();
    let mut ids: Vec<(String, String)> = Vec::new();
    let mut posted = 0;
    let mut secret: Option<String> = None;
    // In the order of the document (a JSON object forgets it): cells, tasks, then sessions.
    let document: serde_yaml_ng::Value =
        serde_yaml_ng::from_str(cycletune::api::OPENAPI_YAML).unwrap();
    let paths: Vec<String> = document["paths"]
        .as_mapping()
        .unwrap()
        .keys()
        .map(|key| key.as_str().unwrap().to_owned())
        .collect();
    for path in &paths {
        let item = &spec["paths"][path];
        for method in METHODS {
            let Some(example) = item
                .get(method)
                .and_then(|op| op.pointer("/requestBody/content/application~1json/example"))
            else {
                continue;
            };
            let mut url = path.clone();
            for (name, id) in &ids {
                url = url.replace(&format!("{{{name}}}"), id);
            }
            assert!(
                !url.contains('{'),
                "no earlier response gave a value for {url}"
            );
            let method = Method::from_bytes(method.to_uppercase().as_bytes()).unwrap();
            // The login takes the secret of the token the example before it created.
            let mut example = example.clone();
            if let (Some(slot), Some(secret)) = (example.get_mut("token"), &secret) {
                *slot = Value::from(secret.clone());
            }
            // As an admin, who may post every example (tokens included).
            let reply = server
                .send_as(
                    Some(&server.tokens.admin),
                    method.clone(),
                    &url,
                    Some(&example),
                    &[],
                )
                .await;
            assert!(
                (200..300).contains(&reply.status),
                "{method} {url} with the spec's example: {} {}",
                reply.status,
                reply.text
            );
            if let Some(created) = reply.json.get("secret").and_then(Value::as_str) {
                secret = Some(created.to_owned());
            }
            // Keys of created resources fill the path parameters of later paths.
            for key in ["cell_id", "task_id", "session_id"] {
                if let Some(id) = reply.json.get(key).and_then(Value::as_i64) {
                    ids.retain(|(name, _)| name != key);
                    ids.push((key.to_owned(), id.to_string()));
                }
            }
            posted += 1;
        }
    }
    assert_eq!(
        posted, 11,
        "token creation and login, POST and PUT of cells and tasks, thermal and profile \
         POSTs, session start and measurement carry examples"
    );
    server.stop().await;
}

#[test]
fn every_route_declares_its_security_and_refusals() {
    use cycletune::api::Access;
    let spec = spec();
    assert_eq!(
        spec["components"]["securitySchemes"]["bearerToken"]["scheme"],
        "bearer"
    );
    assert_eq!(
        spec["security"],
        serde_json::json!([{"bearerToken": []}, {"dashboardCookie": []}])
    );
    for endpoint in cycletune::api::endpoints() {
        let method = endpoint.method.as_str().to_lowercase();
        let operation = &spec["paths"][endpoint.path][&method];
        let what = format!("{} {}", endpoint.method, endpoint.path);
        let responses = operation["responses"].as_object().expect("responses");
        let refers = |code: &str, target: &str| {
            responses.get(code).and_then(|r| r.get("$ref")) == Some(&Value::from(target))
        };
        if endpoint.access == Access::Public {
            assert_eq!(
                operation["security"],
                serde_json::json!([]),
                "{what} is public"
            );
            assert!(
                !responses.contains_key("401") || endpoint.path == "/v1/login",
                "{what} is public"
            );
            continue;
        }
        assert!(operation.get("security").is_none(), "{what} needs a token");
        assert!(
            refers("401", "#/components/responses/Unauthenticated"),
            "{what}: 401"
        );
        assert!(
            refers("403", "#/components/responses/Forbidden"),
            "{what}: 403"
        );
        let writes = endpoint.method != Method::GET;
        assert_eq!(
            refers("429", "#/components/responses/RateLimited"),
            writes,
            "{what}: 429 on writes only"
        );
    }
}

#[tokio::test]
async fn the_contract_is_served() {
    let server = TestServer::start().await;
    let reply = server.get("/v1/openapi.yaml").await;
    assert_eq!(reply.status, 200);
    assert_eq!(reply.content_type(), "application/yaml");
    assert_eq!(reply.text, cycletune::api::OPENAPI_YAML);
    let health = server.get("/healthz").await;
    assert_eq!(health.status, 200);
    assert_eq!(health.json["status"], "ok");
    server.stop().await;
}

#[test]
fn the_readme_walkthrough_uses_the_spec_examples() {
    let readme = include_str!("../README.md");
    let bodies: Vec<Value> = readme
        .split(" -d '")
        .skip(1)
        .map(|rest| {
            serde_json::from_str(rest.split('\'').next().unwrap()).expect("README body is JSON")
        })
        .collect();
    let example = |path: &str, method: &str| common::example(path, method);
    assert_eq!(bodies[0], example("/v1/cells", "post"));
    assert_eq!(bodies[1], example("/v1/cells/{cell_id}/tasks", "post"));
    assert_eq!(
        bodies[2],
        example("/v1/cells/{cell_id}/tasks/{task_id}", "put")
    );
}
