//! `POST /v1/profiles` with the convex generator: the contract's example of the generator on
//! the contract's profile request is served and its law is the grid law; settings beyond what
//! the service serves and an unreachable budget are refused naming their field.

mod common;

use common::{TestServer, assert_problem, example, spec, with};
use reqwest::Method;
use serde_json::json;

#[tokio::test]
async fn the_convex_generator_is_served_and_its_refusals_name_the_field() {
    let server = TestServer::start().await;
    let generator = spec()["components"]["schemas"]["ConvexProfileGenerator"]["example"].clone();
    assert_eq!(generator["kind"], "convex");
    let body = with(example("/v1/profiles", "post"), "/generator", generator);
    let reply = server.json(Method::POST, "/v1/profiles", &body).await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(reply.json["law"]["kind"], "piecewise_acceleration");
    assert_eq!(
        reply.json["law"]["abscissae"].as_array().unwrap().len(),
        100
    );
    assert_eq!(reply.json["active_limit"], "thermal");
    assert!(reply.json["budget_margin"].as_f64().unwrap() > -1e-6);
    assert!(reply.json["solver"]["iterations"].as_u64().unwrap() >= 1);

    let too_fine = with(
        body.clone(),
        "/generator/settings/grid_points",
        json!(100_000),
    );
    let reply = server.json(Method::POST, "/v1/profiles", &too_fine).await;
    assert_problem(&reply, 422, Some("generator.settings.grid_points"));

    // Coulomb friction alone heats by a·F_s² = 2·6² = 72 K over the headroom of 43 K: no
    // motion meets budget 0.
    let hopeless = with(body, "/thermal/a", json!([[2.0]]));
    let reply = server.json(Method::POST, "/v1/profiles", &hopeless).await;
    assert_problem(&reply, 422, Some("budget"));
    assert!(
        reply.json["smallest_budget"].as_f64().unwrap() > 0.0,
        "{}",
        reply.text
    );
    server.stop().await;
}
