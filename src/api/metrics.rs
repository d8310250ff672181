//! `GET /metrics`: what the service does, for Prometheus.
//!
//! Counters and histograms live in one [`Metrics`] per server (a `prometheus-client` registry);
//! gauges that describe the present (sessions per state, pool connections) are read at scrape
//! time. The answer is the Prometheus text format (0.0.4), or OpenMetrics text when the scraper
//! asks for it in `Accept` (as Prometheus does).
//!
//! | Metric | Type | Labels | What |
//! |---|---|---|---|
//! | `cycletune_http_requests_total` | counter | `method`, `route`, `status` | Requests answered |
//! | `cycletune_http_request_duration_seconds` | histogram | `method`, `route` | Time to the response's headers |
//! | `cycletune_measurements_accepted_total` | counter | | Measurements answered 200 |
//! | `cycletune_measurements_refused_total` | counter | `reason` | Measurements refused |
//! | `cycletune_sessions` | gauge | `state` | Sessions in the database per state |
//! | `cycletune_engine_cycle_duration_seconds` | histogram | `generator` | Engine time per measured cycle |
//! | `cycletune_db_pool_connections` | gauge | `pool`, `state` | Open connections, in use or idle |
//! | `cycletune_db_pool_max_connections` | gauge | `pool` | Most connections a pool opens |
//! | `cycletune_db_pool_acquire_duration_seconds` | histogram | `pool` | Waits for a connection |
//! | `cycletune_db_errors_total` | counter | | Requests failed by the database |
//! | `cycletune_lease_takeovers_total` | counter | | Session leases this replica took from another |
//!
//! `route` is the route's template (`/v1/sessions/{session_id}/cycles`), never the path a
//! client sent, so that the series stay few whatever clients send; a path that matches no route
//! is `unmatched`.

use std::sync::Arc;
use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::http::{HeaderMap, HeaderValue, Method, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use prometheus_client::registry::Registry;

use super::{ApiError, AppState};
use crate::jobs::Sessions;
use crate::store::Store;
use crate::store::sessions::count_by_state;

/// `route` of the requests whose path matches no route.
pub const UNMATCHED_ROUTE: &str = "unmatched";

/// Content type of the Prometheus text format.
const PROMETHEUS_TEXT: &str = prometheus_client::encoding::prometheus_text::CONTENT_TYPE;

/// Content type of the OpenMetrics text format.
const OPENMETRICS_TEXT: &str = "application/openmetrics-text; version=1.0.0; charset=utf-8";

/// Marks a response whose request failed on the database, for `cycletune_db_errors_total`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DatabaseFailed;

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RequestLabels {
    method: &'static str,
    route: String,
    status: u16,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RouteLabels {
    method: &'static str,
    route: String,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct ReasonLabel {
    reason: &'static str,
}

/// Why a measurement was refused, as `cycletune_measurements_refused_total` says.
const REFUSAL_REASONS: [&str; 6] = [
    "malformed",
    "media_type",
    "invalid",
    "conflict",
    "unknown_session",
    "error",
];

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct StateLabel {
    state: &'static str,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct PoolStateLabels {
    pool: &'static str,
    state: &'static str,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
struct PoolLabel {
    pool: &'static str,
}

fn latency_histogram() -> Histogram {
    // 1 ms to about 33 s, past the default request timeout (30 s).
    Histogram::new(exponential_buckets(1e-3, 2.0, 16))
}

/// The metrics of one server.
#[derive(Debug)]
pub struct Metrics {
    registry: Registry,
    requests: Family<RequestLabels, Counter>,
    latency: Family<RouteLabels, Histogram, fn() -> Histogram>,
    accepted: Counter,
    refused: Family<ReasonLabel, Counter>,
    sessions: Family<StateLabel, Gauge>,
    connections: Family<PoolStateLabels, Gauge>,
    max_connections: Family<PoolLabel, Gauge>,
    database_errors: Counter,
}

impl Metrics {
    /// The metrics of a server over `store` and `sessions`, all at zero.
    pub fn new(store: &Store, sessions: &Sessions) -> Self {
        let mut registry = Registry::with_prefix("cycletune");
        let requests = Family::<RequestLabels, Counter>::default();
        registry.register(
            "http_requests",
            "Requests answered, by method, route template and status code",
            requests.clone(),
        );
        let latency = Family::new_with_constructor(latency_histogram as fn() -> Histogram);
        registry.register(
            "http_request_duration_seconds",
            "Time from a request's arrival to its response's headers, by method and route \
             template (an event stream counts until it starts)",
            latency.clone(),
        );
        let accepted = Counter::default();
        registry.register(
            "measurements_accepted",
            "Measurements posted to a session's cycles and answered 200 (a re-post of a \
             recorded cycle counts again)",
            accepted.clone(),
        );
        let refused = Family::<ReasonLabel, Counter>::default();
        // Every reason from the start, at 0, so that a rate over them is defined at once.
        for reason in REFUSAL_REASONS {
            drop(refused.get_or_create(&ReasonLabel { reason }));
        }
        registry.register(
            "measurements_refused",
            "Measurements refused by the session: malformed, media_type, invalid, conflict, \
             unknown_session, error (refusals of access and of oversized bodies are in \
             cycletune_http_requests_total only)",
            refused.clone(),
        );
        let sessions_gauge = Family::<StateLabel, Gauge>::default();
        registry.register(
            "sessions",
            "Sessions in the database per state, read at scrape time",
            sessions_gauge.clone(),
        );
        registry.register(
            "engine_cycle_duration_seconds",
            "Time the session engine took on each measured cycle of a live session (replays \
             at start-up not included), by generator",
            sessions.engine_time().clone(),
        );
        let connections = Family::<PoolStateLabels, Gauge>::default();
        registry.register(
            "db_pool_connections",
            "Open database connections per pool (read, write), in_use or idle, at scrape time",
            connections.clone(),
        );
        let max_connections = Family::<PoolLabel, Gauge>::default();
        registry.register(
            "db_pool_max_connections",
            "Most connections each database pool opens",
            max_connections.clone(),
        );
        registry.register(
            "db_pool_acquire_duration_seconds",
            "Waits for a database connection per pool; the write pool's include waiting for \
             the write lock",
            store.pool_waits().clone(),
        );
        registry.register(
            "lease_takeovers",
            "Sessions whose lease (the right to run their engine) this replica took from \
             another replica, or from none, because it was asked to write them",
            store.lease_takeovers().clone(),
        );
        let database_errors = Counter::default();
        registry.register(
            "db_errors",
            "Requests that failed on the database (a connection, a query, a commit, a stored \
             row that cannot be read), and failed scrapes of the session counts",
            database_errors.clone(),
        );
        Self {
            registry,
            requests,
            latency,
            accepted,
            refused,
            sessions: sessions_gauge,
            connections,
            max_connections,
            database_errors,
        }
    }

    /// Counts the answer to a measurement: accepted, or refused for the error's reason.
    pub(crate) fn measurement<T>(&self, outcome: &Result<T, ApiError>) {
        let error = match outcome {
            Ok(_) => {
                self.accepted.inc();
                return;
            }
            Err(error) => error,
        };
        let mut inner = error;
        while let ApiError::WithMembers { error, .. } = inner {
            inner = error;
        }
        let reason = match inner {
            ApiError::MalformedJson { .. } => "malformed",
            ApiError::UnsupportedMediaType { .. } => "media_type",
            ApiError::Validation { .. } => "invalid",
            ApiError::Conflict { .. } => "conflict",
            ApiError::NotFound { .. } => "unknown_session",
            _ => "error",
        };
        self.refused.get_or_create(&ReasonLabel { reason }).inc();
    }

    /// The exposition in the format `headers` ask for, with the gauges read now.
    async fn render(&self, store: &Store, headers: &HeaderMap) -> Response {
        for usage in store.pool_usage() {
            let in_use = usage.open.saturating_sub(usage.idle);
            for (state, value) in [("in_use", in_use), ("idle", usage.idle)] {
                self.connections
                    .get_or_create(&PoolStateLabels {
                        pool: usage.pool,
                        state,
                    })
                    .set(i64::from(value));
            }
            self.max_connections
                .get_or_create(&PoolLabel { pool: usage.pool })
                .set(i64::from(usage.max));
        }
        let counts = async {
            let mut conn = store.read().await?;
            count_by_state(&mut conn).await
        }
        .await;
        match counts {
            Ok(counts) => {
                for (state, count) in counts {
                    self.sessions
                        .get_or_create(&StateLabel {
                            state: state.as_str(),
                        })
                        .set(count);
                }
            }
            Err(err) => {
                // The rest of the exposition is what an operator needs most when the database
                // fails, so it is answered without the session counts rather than not at all.
                tracing::error!(%err, "metrics: cannot count the sessions");
                self.sessions.clear();
                self.database_errors.inc();
            }
        }
        let openmetrics = headers
            .get_all(header::ACCEPT)
            .iter()
            .filter_map(|value| value.to_str().ok())
            .any(|accept| accept.contains("application/openmetrics-text"));
        let mut text = String::new();
        let encoded = if openmetrics {
            prometheus_client::encoding::text::encode(&mut text, &self.registry)
        } else {
            prometheus_client::encoding::prometheus_text::encode(&mut text, &self.registry)
        };
        if let Err(err) = encoded {
            return ApiError::internal(format!("metrics: cannot encode: {err}")).into_response();
        }
        let content_type = if openmetrics {
            OPENMETRICS_TEXT
        } else {
            PROMETHEUS_TEXT
        };
        (
            [(header::CONTENT_TYPE, HeaderValue::from_static(content_type))],
            text,
        )
            .into_response()
    }
}

/// `GET /metrics`.
pub(super) async fn metrics(State(state): State<AppState>, headers: HeaderMap) -> Response {
    state.metrics.render(&state.store, &headers).await
}

/// The method as a label: the standard ones by name, any other as `other`, so that clients
/// cannot add series.
fn method_label(method: &Method) -> &'static str {
    match *method {
        Method::GET => "GET",
        Method::POST => "POST",
        Method::PUT => "PUT",
        Method::DELETE => "DELETE",
        Method::HEAD => "HEAD",
        Method::OPTIONS => "OPTIONS",
        Method::PATCH => "PATCH",
        _ => "other",
    }
}

/// Counts every request by route template and status, and its time to the response's headers.
pub(super) async fn track(
    State(metrics): State<Arc<Metrics>>,
    request: Request,
    next: Next,
) -> Response {
    let route = request.extensions().get::<MatchedPath>().map_or_else(
        || UNMATCHED_ROUTE.to_owned(),
        |path| path.as_str().to_owned(),
    );
    let method = method_label(request.method());
    let start = Instant::now();
    let response = next.run(request).await;
    let elapsed = start.elapsed().as_secs_f64();
    metrics
        .latency
        .get_or_create(&RouteLabels {
            method,
            route: route.clone(),
        })
        .observe(elapsed);
    metrics
        .requests
        .get_or_create(&RequestLabels {
            method,
            route,
            status: response.status().as_u16(),
        })
        .inc();
    if response.extensions().get::<DatabaseFailed>().is_some() {
        metrics.database_errors.inc();
    }
    response
}
