//! `GET /metrics` scraped and parsed as Prometheus text (and as OpenMetrics text when asked
//! for): every metric of issue 17 is there, and counters move with the requests that are made;
//! `GET /readyz` tells a database whose schema is not this binary's from a live one.

mod common;

use std::collections::HashMap;

use common::*;
use openmetrics_parser::{
    MetricNumber, MetricsExposition, PrometheusType, PrometheusValue, openmetrics, prometheus,
};
use reqwest::Method;
use serde_json::json;

/// Every family `/metrics` must have, by the name the Prometheus text format gives it.
const FAMILIES: [&str; 11] = [
    "cycletune_http_requests_total",
    "cycletune_http_request_duration_seconds",
    "cycletune_measurements_accepted_total",
    "cycletune_measurements_refused_total",
    "cycletune_sessions",
    "cycletune_engine_cycle_duration_seconds",
    "cycletune_db_pool_connections",
    "cycletune_db_pool_max_connections",
    "cycletune_db_pool_acquire_duration_seconds",
    "cycletune_db_errors_total",
    "cycletune_lease_takeovers_total",
];

type Exposition = MetricsExposition<PrometheusType, PrometheusValue>;

/// Scrapes `/metrics` with the viewer token (what a Prometheus scraper holds) and parses it.
async fn scrape(server: &TestServer) -> Exposition {
    let reply = server
        .send_as(
            Some(&server.tokens.viewer),
            Method::GET,
            "/metrics",
            None,
            &[],
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert_eq!(
        reply.content_type(),
        "text/plain; version=0.0.4; charset=utf-8"
    );
    prometheus::parse_prometheus(&reply.text)
        .unwrap_or_else(|err| panic!("not Prometheus text ({err:?}):\n{}", reply.text))
}

/// The sample of `family` whose labels are exactly `labels`, if any.
fn sample<'a>(
    exposition: &'a Exposition,
    family: &str,
    labels: &[(&str, &str)],
) -> Option<&'a PrometheusValue> {
    let family = exposition
        .families
        .get(family)
        .unwrap_or_else(|| panic!("no family {family}"));
    let names = family.get_label_names();
    family
        .iter_samples()
        .find(|sample| {
            let set = sample.get_labelset().expect("a label set");
            names.len() == labels.len()
                && labels
                    .iter()
                    .all(|(name, value)| set.get_label_value(name) == Some(*value))
        })
        .map(|sample| &sample.value)
}

fn number(value: &MetricNumber) -> f64 {
    value.as_f64()
}

/// A counter's value, 0 when its series does not exist yet.
fn counter(exposition: &Exposition, family: &str, labels: &[(&str, &str)]) -> f64 {
    match sample(exposition, family, labels) {
        Some(PrometheusValue::Counter(counter)) => number(&counter.value),
        Some(other) => panic!("{family} {labels:?} is not a counter: {other:?}"),
        None => 0.0,
    }
}

/// A gauge's value; the series must exist.
fn gauge(exposition: &Exposition, family: &str, labels: &[(&str, &str)]) -> f64 {
    match sample(exposition, family, labels) {
        Some(PrometheusValue::Gauge(gauge)) => number(gauge),
        other => panic!("{family} {labels:?} is not a gauge: {other:?}"),
    }
}

/// A histogram's observation count, 0 when its series does not exist yet.
fn observations(exposition: &Exposition, family: &str, labels: &[(&str, &str)]) -> u64 {
    match sample(exposition, family, labels) {
        Some(PrometheusValue::Histogram(histogram)) => {
            let count = histogram.count.expect("a _count");
            let infinite = histogram
                .buckets
                .iter()
                .find(|bucket| bucket.upper_bound.is_infinite())
                .expect("a +Inf bucket");
            assert_eq!(number(&infinite.count) as u64, count, "{family} {labels:?}");
            count
        }
        Some(other) => panic!("{family} {labels:?} is not a histogram: {other:?}"),
        None => 0,
    }
}

#[tokio::test]
async fn every_metric_is_exposed_and_counters_follow_the_requests() {
    let server = TestServer::start().await;
    // Request counters have a series once a route has answered.
    assert_eq!(server.get("/healthz").await.status, 200);
    let before = scrape(&server).await;
    for family in FAMILIES {
        assert!(
            before.families.contains_key(family),
            "{family} missing; families: {:?}",
            before.families.keys().collect::<Vec<_>>()
        );
    }
    assert_eq!(
        before.families["cycletune_http_requests_total"].family_type,
        PrometheusType::Counter
    );
    assert_eq!(
        before.families["cycletune_engine_cycle_duration_seconds"].family_type,
        PrometheusType::Histogram
    );
    assert_eq!(
        gauge(
            &before,
            "cycletune_db_pool_max_connections",
            &[("pool", "read")]
        ),
        f64::from(cycletune::store::MAX_CONNECTIONS)
    );
    assert_eq!(
        gauge(
            &before,
            "cycletune_db_pool_max_connections",
            &[("pool", "write")]
        ),
        1.0
    );
    for state in [
        "running",
        "paused",
        "converged",
        "stopped",
        "failed",
        "cancelled",
    ] {
        assert_eq!(
            gauge(&before, "cycletune_sessions", &[("state", state)]),
            0.0
        );
    }

    // A cell, an unknown cell by its raw key, and a path of no route.
    server.create("/v1/cells", &cell_example()).await;
    assert_eq!(server.get("/v1/cells/987654").await.status, 404);
    assert_eq!(server.get("/v1/no-such-route/42").await.status, 404);
    // A session, one refused measurement of each kind, then the gateway's good one.
    let (cell, session_id) = pick_and_place_session(&server).await;
    let cycles = format!("/v1/sessions/{session_id}/cycles");
    let invalid = server.json(Method::POST, &cycles, &json!({})).await;
    assert_problem(&invalid, 422, None);
    let malformed = server.raw_json(Method::POST, &cycles, "{").await;
    assert_problem(&malformed, 400, None);
    let mut sim = exact_sim(&cell, 1);
    let turn = gateway_turn(&server.client, &server.base, session_id, &mut sim)
        .await
        .expect("the session hands out its first cycle");
    // A good measurement for a session that does not exist.
    let unknown = server
        .json(
            Method::POST,
            "/v1/sessions/999999/cycles",
            &turn.measurement,
        )
        .await;
    assert_problem(&unknown, 404, None);

    let after = scrape(&server).await;
    let requests = |exposition: &Exposition, method, route, status| {
        counter(
            exposition,
            "cycletune_http_requests_total",
            &[("method", method), ("route", route), ("status", status)],
        )
    };
    let timed = |exposition: &Exposition, method, route| {
        observations(
            exposition,
            "cycletune_http_request_duration_seconds",
            &[("method", method), ("route", route)],
        )
    };
    // Two cells were posted (the example and the session's), each answered 201.
    assert_eq!(
        requests(&after, "POST", "/v1/cells", "201")
            - requests(&before, "POST", "/v1/cells", "201"),
        2.0
    );
    assert_eq!(
        timed(&after, "POST", "/v1/cells") - timed(&before, "POST", "/v1/cells"),
        2
    );
    assert_eq!(
        requests(&after, "GET", "/v1/cells/{cell_id}", "404"),
        1.0,
        "the unknown cell counts under its route's template"
    );
    assert_eq!(requests(&after, "GET", "unmatched", "404"), 1.0);
    let cycles_route = "/v1/sessions/{session_id}/cycles";
    assert_eq!(requests(&after, "POST", cycles_route, "200"), 1.0);
    assert_eq!(requests(&after, "POST", cycles_route, "422"), 1.0);
    assert_eq!(timed(&after, "POST", cycles_route), 4);
    assert_eq!(requests(&after, "GET", "/metrics", "200"), 1.0);
    // No series names a raw path: the label set stays bounded whatever clients send.
    for family in [
        "cycletune_http_requests_total",
        "cycletune_http_request_duration_seconds",
    ] {
        for sample in after.families[family].iter_samples() {
            let labels = sample.get_labelset().unwrap();
            let route = labels.get_label_value("route").unwrap();
            assert!(
                !route.contains("987654") && !route.contains("42") && !route.contains("999999"),
                "a raw path in {family}: {route}"
            );
        }
    }

    let measured = |exposition: &Exposition| {
        (
            counter(exposition, "cycletune_measurements_accepted_total", &[]),
            counter(
                exposition,
                "cycletune_measurements_refused_total",
                &[("reason", "invalid")],
            ),
            counter(
                exposition,
                "cycletune_measurements_refused_total",
                &[("reason", "malformed")],
            ),
            counter(
                exposition,
                "cycletune_measurements_refused_total",
                &[("reason", "unknown_session")],
            ),
        )
    };
    assert_eq!(measured(&before), (0.0, 0.0, 0.0, 0.0));
    assert_eq!(measured(&after), (1.0, 1.0, 1.0, 1.0));
    // One cycle went through the live engine of a BANG-zero-BANG session.
    let engine = |exposition: &Exposition| {
        observations(
            exposition,
            "cycletune_engine_cycle_duration_seconds",
            &[("generator", "bang_zero_bang")],
        )
    };
    assert_eq!(engine(&before), 0);
    assert_eq!(engine(&after), 1);
    assert_eq!(
        gauge(&after, "cycletune_sessions", &[("state", "running")]),
        1.0
    );
    let waits = |exposition: &Exposition, pool| {
        observations(
            exposition,
            "cycletune_db_pool_acquire_duration_seconds",
            &[("pool", pool)],
        )
    };
    assert!(waits(&after, "read") > waits(&before, "read"));
    assert!(waits(&after, "write") > waits(&before, "write"));
    let open = gauge(
        &after,
        "cycletune_db_pool_connections",
        &[("pool", "read"), ("state", "in_use")],
    ) + gauge(
        &after,
        "cycletune_db_pool_connections",
        &[("pool", "read"), ("state", "idle")],
    );
    assert!(
        (1.0..=f64::from(cycletune::store::MAX_CONNECTIONS)).contains(&open),
        "{open} read connections"
    );
    // Nothing failed on the database yet; one replica takes no lease from another.
    assert_eq!(counter(&after, "cycletune_db_errors_total", &[]), 0.0);
    assert_eq!(counter(&after, "cycletune_lease_takeovers_total", &[]), 0.0);
    server.stop().await;
}

#[tokio::test]
async fn a_request_that_fails_on_the_database_is_counted() {
    let server = TestServer::start().await;
    server.create("/v1/cells", &cell_example()).await;
    let before = scrape(&server).await;
    // The cells' table vanishes under the running server.
    server
        .tamper("alter table cell rename to cell_elsewhere")
        .await;
    let failed = server.get("/v1/cells").await;
    assert_problem(&failed, 500, None);
    let after = scrape(&server).await;
    assert_eq!(counter(&before, "cycletune_db_errors_total", &[]), 0.0);
    assert_eq!(counter(&after, "cycletune_db_errors_total", &[]), 1.0);
    assert_eq!(
        counter(
            &after,
            "cycletune_http_requests_total",
            &[("method", "GET"), ("route", "/v1/cells"), ("status", "500")]
        ),
        1.0
    );
    server.stop().await;
}

#[tokio::test]
async fn openmetrics_is_answered_when_asked_for() {
    let server = TestServer::start().await;
    assert_eq!(server.get("/healthz").await.status, 200);
    let reply = server
        .send_as(
            Some(&server.tokens.viewer),
            Method::GET,
            "/metrics",
            None,
            &[(
                "accept",
                "application/openmetrics-text;version=1.0.0,text/plain;version=0.0.4;q=0.5",
            )],
        )
        .await;
    assert_eq!(reply.status, 200, "{}", reply.text);
    assert!(reply.text.ends_with("# EOF\n"), "{}", reply.text);
    assert!(
        reply
            .content_type()
            .starts_with("application/openmetrics-text"),
        "{}",
        reply.content_type()
    );
    let exposition = openmetrics::parse_openmetrics(&reply.text)
        .unwrap_or_else(|err| panic!("not OpenMetrics text ({err:?}):\n{}", reply.text));
    // OpenMetrics names a counter's family without `_total`.
    for family in FAMILIES {
        let name = family.strip_suffix("_total").unwrap_or(family);
        assert!(exposition.families.contains_key(name), "{name} missing");
    }
    server.stop().await;
}

#[tokio::test]
async fn metrics_need_a_reading_token_except_on_loopback() {
    let server = TestServer::start().await;
    let nobody = server
        .send_as(None, Method::GET, "/metrics", None, &[])
        .await;
    assert_problem(&nobody, 401, None);
    let cell_id = server.create("/v1/cells", &cell_example()).await["cell_id"]
        .as_i64()
        .unwrap();
    let gateway = server
        .mint(
            "plc-1",
            cycletune::store::tokens::Role::Gateway,
            Some(cell_id),
        )
        .await;
    let refused = server
        .send_as(Some(&gateway), Method::GET, "/metrics", None, &[])
        .await;
    assert_problem(&refused, 403, None);
    server.stop().await;

    let open = TestServer::start_anonymous().await;
    let reply = open.bare.get(format!("{}/metrics", open.base)).send().await;
    assert_eq!(reply.unwrap().status(), 200);
    open.stop().await;
}

/// The migrations this build embeds, counted from the repository's `migrations/` folder.
fn migration_files() -> usize {
    std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/migrations"))
        .unwrap()
        .filter(|entry| {
            entry
                .as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".sql")
        })
        .count()
}

/// Runs `sql` on the server's database in one write transaction.
async fn tamper(server: &TestServer, sql: &'static str) {
    server.tamper(sql).await;
}

#[tokio::test]
async fn readiness_needs_every_migration_of_this_binary() {
    let server = TestServer::start().await;
    let ready = server
        .send_as(None, Method::GET, "/readyz", None, &[])
        .await;
    assert_eq!(ready.status, 200, "{}", ready.text);
    assert_eq!(
        ready.json,
        json!({"status": "ready", "migrations": migration_files()})
    );

    // The latest migration's record is gone: the schema may not be this version's.
    tamper(
        &server,
        "create table kept_migrations as select * from _sqlx_migrations",
    )
    .await;
    tamper(
        &server,
        "delete from _sqlx_migrations where version = (select max(version) from kept_migrations)",
    )
    .await;
    let missing = server
        .send_as(None, Method::GET, "/readyz", None, &[])
        .await;
    assert_problem(&missing, 503, None);
    assert_detail_contains(&missing, "is not applied");
    // Alive all the same: liveness does not look at the schema.
    let alive = server
        .send_as(None, Method::GET, "/healthz", None, &[])
        .await;
    assert_eq!(alive.status, 200, "{}", alive.text);
    tamper(
        &server,
        "insert into _sqlx_migrations select * from kept_migrations \
         where version = (select max(version) from kept_migrations)",
    )
    .await;
    assert_eq!(server.get("/readyz").await.status, 200);

    // Applied with other contents.
    tamper(
        &server,
        // The first byte of the checksum alone: other contents.
        "update _sqlx_migrations set checksum = substr(checksum, 1, 1) where version = 1",
    )
    .await;
    let changed = server.get("/readyz").await;
    assert_problem(&changed, 503, None);
    assert_detail_contains(
        &changed,
        "migration 1 (cell and task) was applied with other contents",
    );
    tamper(
        &server,
        "update _sqlx_migrations set checksum = \
         (select checksum from kept_migrations where version = 1) where version = 1",
    )
    .await;
    assert_eq!(server.get("/readyz").await.status, 200);

    // Failed half-way.
    tamper(
        &server,
        "update _sqlx_migrations set success = false where version = 2",
    )
    .await;
    let dirty = server.get("/readyz").await;
    assert_problem(&dirty, 503, None);
    assert_detail_contains(&dirty, "failed half-way");
    server.stop().await;

    // A migration unknown to this binary: a newer cycletune migrated the database.
    let server = TestServer::start().await;
    tamper(
        &server,
        "insert into _sqlx_migrations (version, description, success, checksum, execution_time) \
         values (9999, 'from the future', true, \
         (select checksum from _sqlx_migrations where version = 1), 0)",
    )
    .await;
    let newer = server.get("/readyz").await;
    assert_problem(&newer, 503, None);
    assert_detail_contains(&newer, "migration 9999 is applied but unknown");
    server.stop().await;
}

/// Metric names (without `_bucket`, `_sum`, `_count`) in the expressions of the Grafana
/// dashboard.
fn dashboard_metrics() -> HashMap<String, usize> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docker/grafana-dashboard.json"
    ))
    .unwrap();
    let dashboard: serde_json::Value = serde_json::from_str(&text).expect("the dashboard is JSON");
    let mut names = HashMap::new();
    let mut stack = vec![&dashboard];
    while let Some(value) = stack.pop() {
        match value {
            serde_json::Value::Object(map) => {
                for (key, item) in map {
                    if let (true, Some(expr)) = (key == "expr" || key == "query", item.as_str()) {
                        for (at, _) in expr.match_indices("cycletune_") {
                            let name: String = expr[at..]
                                .chars()
                                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                                .collect();
                            let name = ["_bucket", "_sum", "_count"]
                                .iter()
                                .find_map(|suffix| name.strip_suffix(suffix))
                                .map_or(name.clone(), str::to_owned);
                            *names.entry(name).or_default() += 1;
                        }
                    }
                    stack.push(item);
                }
            }
            serde_json::Value::Array(items) => stack.extend(items),
            _ => {}
        }
    }
    names
}

#[tokio::test]
async fn the_grafana_dashboard_shows_metrics_that_exist() {
    let names = dashboard_metrics();
    let server = TestServer::start().await;
    assert_eq!(server.get("/healthz").await.status, 200);
    let exposition = scrape(&server).await;
    for name in names.keys() {
        assert!(
            exposition.families.contains_key(name),
            "the dashboard queries {name}, which /metrics does not have"
        );
    }
    for family in FAMILIES {
        assert!(
            names.contains_key(family),
            "the dashboard does not show {family}"
        );
    }
    server.stop().await;
}
