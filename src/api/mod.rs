//! The HTTP API of cycletune (axum): robot cells and their cyclic tasks under `/v1`, the
//! OpenAPI contract at `/v1/openapi.yaml`, and `/healthz`.
//!
//! One table, [`endpoints`], lists every (method, path, handler); the router is built from it and
//! a test checks it against `openapi.yaml`. Every error is an [`ApiError`] answered as RFC 9457
//! problem+json; request bodies go through the [`Json`] extractor, whose rejections are
//! `ApiError`s too. Around the routes: request ids, request tracing, gzip, a body size limit and
//! a timeout (tower-http).

mod cells;
pub mod dashboard;
mod error;
mod fleet;
mod json;
mod sessions;
mod tasks;
// Thermal identification and prediction (issue 3), profiles (issue 4).
mod profiles;
mod thermal;

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::{HeaderValue, Method, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{MethodFilter, MethodRouter, on};
use tower_http::compression::CompressionLayer;
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use tracing::Level;

use crate::jobs::Sessions;
use crate::store::Store;

pub use cells::{CellBody, CellList};
pub use error::{ApiError, PROBLEM_JSON, Problem};
pub use fleet::{FleetBody, FleetCell};
pub use json::{Json, parse};
pub use sessions::{HistoryBody, LONG_POLL_MARGIN, SessionBody, SessionList, SessionSummary};
pub use tasks::{TaskBody, TaskList};
// Thermal identification and prediction (issue 3), profiles (issue 4).
pub use profiles::{MAX_PROFILE_KNOTS, MAX_PROFILE_SAMPLES, ProfileBody, ProfileInput};
pub use thermal::{
    IdentificationBody, IdentificationRequest, MAX_CALIBRATION_RUNS, MAX_TRACE_SAMPLES,
    PredictionBody, PredictionRequest,
};

/// The OpenAPI 3.1 contract of this API, as served at `/v1/openapi.yaml`.
pub const OPENAPI_YAML: &str = include_str!("../../openapi.yaml");

/// Default largest request body [bytes].
pub const DEFAULT_BODY_LIMIT_BYTES: usize = 1024 * 1024;

/// Default longest time a request may take before it is answered 503 [s].
pub const DEFAULT_REQUEST_TIMEOUT: Duration = Duration::from_secs(30);

/// Limits applied to every request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Settings {
    /// Largest request body [bytes]; larger bodies are answered 413.
    pub body_limit_bytes: usize,
    /// Longest time a request may take; slower ones are answered 503.
    pub request_timeout: Duration,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            body_limit_bytes: DEFAULT_BODY_LIMIT_BYTES,
            request_timeout: DEFAULT_REQUEST_TIMEOUT,
        }
    }
}

/// What every handler can reach.
#[derive(Debug, Clone)]
pub struct AppState {
    /// The database.
    pub store: Store,
    /// Limits applied to every request.
    pub settings: Settings,
    /// The optimization sessions and their jobs.
    pub sessions: Sessions,
    /// Turns true when the server starts shutting down, so that event streams end and let the
    /// graceful shutdown finish.
    shutdown: Arc<tokio::sync::watch::Sender<bool>>,
}

impl AppState {
    /// State over `store` with the given limits.
    pub fn new(store: Store, settings: Settings) -> Self {
        let sessions = Sessions::new(store.clone());
        Self {
            store,
            settings,
            sessions,
            shutdown: Arc::new(tokio::sync::watch::Sender::new(false)),
        }
    }

    /// Resolves once the server has started shutting down.
    pub(crate) fn shutting_down(&self) -> impl Future<Output = ()> + Send + 'static {
        let mut flag = self.shutdown.subscribe();
        async move {
            // An error means the state is gone, which is a shutdown too.
            let _ = flag.wait_for(|down| *down).await;
        }
    }
}

/// One route of the API.
pub struct Endpoint {
    /// HTTP method.
    pub method: Method,
    /// Path template, with parameters in braces (`/v1/cells/{cell_id}`).
    pub path: &'static str,
    handler: MethodRouter<AppState>,
}

fn endpoint<H, T>(method: Method, path: &'static str, handler: H) -> Endpoint
where
    H: axum::handler::Handler<T, AppState>,
    T: 'static,
{
    let filter = MethodFilter::try_from(method.clone()).expect("a standard HTTP method");
    Endpoint {
        method,
        path,
        handler: on(filter, handler),
    }
}

/// Every route of the API, in the order of `openapi.yaml`.
pub fn endpoints() -> Vec<Endpoint> {
    vec![
        endpoint(Method::GET, "/healthz", health),
        // The dashboard (issue 8): pages and their embedded assets.
        endpoint(Method::GET, "/", dashboard::index),
        endpoint(Method::GET, "/sessions/{session_id}", dashboard::session),
        endpoint(Method::GET, "/dashboard/dashboard.css", dashboard::css),
        endpoint(Method::GET, "/dashboard/dashboard.js", dashboard::js),
        endpoint(Method::GET, "/v1/openapi.yaml", openapi),
        endpoint(Method::GET, "/v1/cells", cells::list),
        endpoint(Method::POST, "/v1/cells", cells::create),
        endpoint(Method::GET, "/v1/cells/{cell_id}", cells::get),
        endpoint(Method::PUT, "/v1/cells/{cell_id}", cells::replace),
        endpoint(Method::DELETE, "/v1/cells/{cell_id}", cells::delete),
        endpoint(Method::GET, "/v1/cells/{cell_id}/tasks", tasks::list),
        endpoint(Method::POST, "/v1/cells/{cell_id}/tasks", tasks::create),
        endpoint(
            Method::GET,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            tasks::get,
        ),
        endpoint(
            Method::PUT,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            tasks::replace,
        ),
        endpoint(
            Method::DELETE,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            tasks::delete,
        ),
        // Thermal identification and prediction (issue 3), profiles (issue 4).
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-identification",
            thermal::identify,
        ),
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-prediction",
            thermal::predict,
        ),
        endpoint(Method::POST, "/v1/profiles", profiles::generate),
        // Optimization sessions (issue 6).
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/sessions",
            sessions::start,
        ),
        endpoint(Method::GET, "/v1/sessions", sessions::list),
        endpoint(Method::GET, "/v1/fleet", fleet::fleet),
        endpoint(Method::GET, "/v1/sessions/{session_id}", sessions::get),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/next",
            sessions::next,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/cycles",
            sessions::record,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/history",
            sessions::history,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/result",
            sessions::result,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/profiles",
            sessions::profiles,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/events",
            sessions::events,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/pause",
            sessions::pause,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/resume",
            sessions::resume,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/cancel",
            sessions::cancel,
        ),
    ]
}

/// The (method, path template) of every route, as the router serves them.
pub fn routes() -> Vec<(Method, &'static str)> {
    endpoints()
        .into_iter()
        .map(|endpoint| (endpoint.method, endpoint.path))
        .collect()
}

/// The complete application: routes, error mapping and middleware.
pub fn router(state: AppState) -> Router {
    let limit = state.settings.body_limit_bytes;
    let timeout = state.settings.request_timeout;
    let routes = endpoints()
        .into_iter()
        .fold(Router::new(), |router, endpoint| {
            router.route(endpoint.path, endpoint.handler)
        })
        .fallback(no_route)
        .with_state(state);
    // Layers run outside in: the last one added sees the request first.
    routes
        // The tower-http limit below is the only one; axum's own default would cap it at 2 MiB.
        .layer(DefaultBodyLimit::disable())
        .layer(RequestBodyLimitLayer::new(limit))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::SERVICE_UNAVAILABLE,
            timeout,
        ))
        .layer(axum::middleware::map_response(move |response: Response| {
            std::future::ready(error::problem_for_bare_error(response, limit))
        }))
        .layer(CompressionLayer::new())
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(
            TraceLayer::new_for_http().make_span_with(|request: &Request| {
                let id = request
                    .headers()
                    .get("x-request-id")
                    .and_then(|value| value.to_str().ok())
                    .unwrap_or_default();
                tracing::info_span!("request", method = %request.method(), uri = %request.uri(), id)
            })
            // One line per answered request at the default level; 5xx are errors anyway.
            .on_response(DefaultOnResponse::new().level(Level::INFO)),
        )
        .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
}

/// Serves the application on `listener` until `shutdown` completes, then lets the requests in
/// flight finish. The active sessions are recovered in the background meanwhile.
pub async fn serve(
    listener: tokio::net::TcpListener,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    state.sessions.recover_in_background();
    let flag = state.shutdown.clone();
    axum::serve(listener, router(state))
        .with_graceful_shutdown(async move {
            shutdown.await;
            flag.send_replace(true);
        })
        .await
}

/// Completes on SIGINT (Ctrl-C) or SIGTERM (the way containers are stopped).
pub async fn shutdown_signal() {
    let interrupt = async {
        if let Err(err) = tokio::signal::ctrl_c().await {
            tracing::error!(%err, "cannot listen for SIGINT");
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(err) => {
                tracing::error!(%err, "cannot listen for SIGTERM");
                std::future::pending::<()>().await;
            }
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = interrupt => tracing::info!("SIGINT received, shutting down"),
        () = terminate => tracing::info!("SIGTERM received, shutting down"),
    }
}

/// Liveness and database reachability.
async fn health(State(state): State<AppState>) -> Result<Json<serde_json::Value>, ApiError> {
    let unavailable = |err: &dyn std::fmt::Display| {
        tracing::error!(%err, "health check: the database does not answer");
        ApiError::Status {
            status: StatusCode::SERVICE_UNAVAILABLE,
            detail: "the database does not answer".to_owned(),
        }
    };
    let mut conn = state.store.read().await.map_err(|err| unavailable(&err))?;
    sqlx::query("select 1")
        .execute(&mut *conn)
        .await
        .map_err(|err| unavailable(&err))?;
    Ok(Json(serde_json::json!({"status": "ok"})))
}

/// The contract, as YAML (RFC 9512 media type).
async fn openapi() -> impl IntoResponse {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/yaml"),
        )],
        OPENAPI_YAML,
    )
}

async fn no_route(method: Method, uri: axum::http::Uri) -> ApiError {
    ApiError::NotFound {
        detail: format!("no route for {method} {}", uri.path()),
    }
}

/// Parses a key from a path; anything that is not a positive integer names nothing, so 404.
pub(crate) fn parse_id(what: &str, raw: &str) -> Result<i64, ApiError> {
    match raw.parse::<i64>() {
        Ok(id) if id > 0 => Ok(id),
        _ => Err(ApiError::not_found(what, format!("{raw:?}"))),
    }
}
