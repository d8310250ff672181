//! The HTTP API of cycletune (axum): robot cells and their cyclic tasks under `/v1`, the
//! OpenAPI contract at `/v1/openapi.yaml`, `/healthz` (alive), `/readyz` (ready) and `/metrics`
//! (Prometheus).
//!
//! One table, [`endpoints`], lists every (method, path, handler); the router is built from it and
//! a test checks it against `openapi.yaml`. Every error is an [`ApiError`] answered as RFC 9457
//! problem+json; request bodies go through the [`Json`] extractor, whose rejections are
//! `ApiError`s too. Each route carries an [`Access`] class, checked before its handler
//! ([`auth`]). Around the routes: request ids, request tracing, gzip, a body size limit, a
//! timeout and, when origins are configured, CORS (tower-http); outermost, the request
//! metrics ([`metrics`]).

pub mod auth;
mod cells;
pub mod dashboard;
mod error;
mod fleet;
pub mod health;
mod json;
mod listen;
pub mod metrics;
mod sessions;
mod tasks;
mod tokens;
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
use tower_http::compression::predicate::{DefaultPredicate, Predicate, SizeAbove};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use tracing::Level;

use crate::jobs::Sessions;
use crate::store::Store;

pub use auth::{Access, AuthMode, AuthSettings, Caller};
pub use cells::{CellBody, CellList};
pub use error::{ApiError, PROBLEM_JSON, Problem};
pub use fleet::{FleetBody, FleetCell, FleetSession};
pub use json::{Json, parse};
pub use listen::{
    ConnectionSettings, DEFAULT_BODY_TIMEOUT, DEFAULT_HEADER_TIMEOUT, DEFAULT_MAX_CONNECTIONS,
    DEFAULT_SHUTDOWN_GRACE,
};
pub use sessions::{HistoryBody, LONG_POLL_MARGIN, SessionBody, SessionList, SessionSummary};
pub use tasks::{TaskBody, TaskList};
pub use tokens::{AuditList, CreatedToken, TokenList};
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
/// Responses shorter than this go out as they are, even to a client that accepts gzip [bytes]:
/// they fit one Ethernet frame anyway, and a compressor costs more to set up than a PLC
/// gateway's few hundred bytes of JSON take to send.
pub const MIN_COMPRESSED_BYTES: u64 = 1400;

/// Limits and access settings applied to every request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Settings {
    /// Largest request body [bytes]; larger bodies are answered 413.
    pub body_limit_bytes: usize,
    /// Longest time a request may take; slower ones are answered 503.
    pub request_timeout: Duration,
    /// When a token is needed, CORS origins, write rate limits.
    pub auth: AuthSettings,
    /// Connection limit, header and body timeouts, shutdown grace.
    pub connections: ConnectionSettings,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            body_limit_bytes: DEFAULT_BODY_LIMIT_BYTES,
            request_timeout: DEFAULT_REQUEST_TIMEOUT,
            auth: AuthSettings::default(),
            connections: ConnectionSettings::default(),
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
    /// The access checks; [`serve`] sets them for the address it listens on.
    guard: Arc<auth::Guard>,
    /// What `/metrics` answers.
    metrics: Arc<metrics::Metrics>,
    /// Turns true when the server starts shutting down, so that event streams end and let the
    /// graceful shutdown finish.
    shutdown: Arc<tokio::sync::watch::Sender<bool>>,
    /// The entity tags of the lists answered lately, to answer 304 without building a list.
    lists: Arc<fleet::ListTags>,
    /// The ended sessions the fleet has shown, read once.
    ended: Arc<fleet::EndedSessions>,
    /// The rows of the fleet, read again only after a write that may change them.
    fleet_rows: Arc<fleet::FleetRows>,
}

impl AppState {
    /// State over `store` with the given limits.
    pub fn new(store: Store, settings: Settings) -> Self {
        let sessions = Sessions::new(store.clone());
        // Until `serve` knows the address, nobody is anonymous.
        let guard = Arc::new(auth::Guard::new(&settings.auth, false));
        let metrics = Arc::new(metrics::Metrics::new(&store, &sessions));
        Self {
            store,
            settings,
            sessions,
            guard,
            metrics,
            shutdown: Arc::new(tokio::sync::watch::Sender::new(false)),
            lists: Arc::new(fleet::ListTags::default()),
            ended: Arc::new(fleet::EndedSessions::default()),
            fleet_rows: Arc::new(fleet::FleetRows::default()),
        }
    }

    /// The access checks of this server.
    pub(crate) fn guard(&self) -> &auth::Guard {
        &self.guard
    }

    /// This state for a server listening on a loopback address or not: callers without a
    /// token are anonymous engineers only on loopback, in the `auto` mode.
    pub fn listening_on(mut self, loopback: bool) -> Self {
        self.guard = Arc::new(auth::Guard::new(&self.settings.auth, loopback));
        self
    }

    /// Whether callers without a token are let in (auto mode, loopback address).
    pub fn anonymous_loopback(&self) -> bool {
        self.guard.anonymous_loopback()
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
    /// Who may call it.
    pub access: Access,
    handler: MethodRouter<AppState>,
}

fn endpoint<H, T>(method: Method, path: &'static str, access: Access, handler: H) -> Endpoint
where
    H: axum::handler::Handler<T, AppState>,
    T: 'static,
{
    let filter = MethodFilter::try_from(method.clone()).expect("a standard HTTP method");
    Endpoint {
        method,
        path,
        access,
        handler: on(filter, handler),
    }
}

/// Every route of the API, in the order of `openapi.yaml`, with who may call it.
pub fn endpoints() -> Vec<Endpoint> {
    use Access::{Admin, Anyone, Drive, Engineer, Public, Read};
    vec![
        endpoint(Method::GET, "/healthz", Public, health),
        // Readiness and metrics (issue 17): a scraper reads with a viewer token.
        endpoint(Method::GET, "/readyz", Public, health::ready),
        endpoint(Method::GET, "/metrics", Read, metrics::metrics),
        // The dashboard (issue 8): pages and their embedded assets.
        endpoint(Method::GET, "/", Public, dashboard::index),
        endpoint(
            Method::GET,
            "/sessions/{session_id}",
            Public,
            dashboard::session,
        ),
        endpoint(Method::GET, "/login", Public, dashboard::login),
        endpoint(
            Method::GET,
            "/dashboard/dashboard.css",
            Public,
            dashboard::css,
        ),
        endpoint(
            Method::GET,
            "/dashboard/dashboard.js",
            Public,
            dashboard::js,
        ),
        endpoint(
            Method::GET,
            dashboard::UPLOT_JS_PATH,
            Public,
            dashboard::uplot_js,
        ),
        endpoint(
            Method::GET,
            dashboard::UPLOT_CSS_PATH,
            Public,
            dashboard::uplot_css,
        ),
        endpoint(Method::GET, "/v1/openapi.yaml", Public, openapi),
        // Access control (issue 14): the dashboard's login, who am I, tokens, audit trail.
        endpoint(Method::GET, "/v1/tokens", Admin, tokens::list),
        endpoint(Method::POST, "/v1/tokens", Admin, tokens::create),
        endpoint(
            Method::DELETE,
            "/v1/tokens/{token_id}",
            Admin,
            tokens::revoke,
        ),
        endpoint(Method::POST, "/v1/login", Public, tokens::login),
        endpoint(Method::POST, "/v1/logout", Public, tokens::logout),
        endpoint(Method::GET, "/v1/me", Anyone, tokens::me),
        endpoint(Method::GET, "/v1/audit", Admin, tokens::audit),
        endpoint(Method::GET, "/v1/cells", Read, cells::list),
        endpoint(Method::POST, "/v1/cells", Engineer, cells::create),
        endpoint(Method::GET, "/v1/cells/{cell_id}", Read, cells::get),
        endpoint(Method::PUT, "/v1/cells/{cell_id}", Engineer, cells::replace),
        endpoint(
            Method::DELETE,
            "/v1/cells/{cell_id}",
            Engineer,
            cells::delete,
        ),
        endpoint(Method::GET, "/v1/cells/{cell_id}/tasks", Read, tasks::list),
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/tasks",
            Engineer,
            tasks::create,
        ),
        endpoint(
            Method::GET,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            Read,
            tasks::get,
        ),
        endpoint(
            Method::PUT,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            Engineer,
            tasks::replace,
        ),
        endpoint(
            Method::DELETE,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            Engineer,
            tasks::delete,
        ),
        // Thermal identification and prediction (issue 3), profiles (issue 4). A prediction
        // and a profile store nothing: whoever may read may compute them.
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-identification",
            Engineer,
            thermal::identify,
        ),
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-prediction",
            Read,
            thermal::predict,
        ),
        endpoint(Method::POST, "/v1/profiles", Read, profiles::generate),
        // Optimization sessions (issue 6).
        endpoint(
            Method::POST,
            "/v1/cells/{cell_id}/sessions",
            Engineer,
            sessions::start,
        ),
        endpoint(Method::GET, "/v1/sessions", Read, sessions::list),
        endpoint(Method::GET, "/v1/fleet", Read, fleet::fleet),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}",
            Read,
            sessions::get,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/next",
            Read,
            sessions::next,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/cycles",
            Drive,
            sessions::record,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/history",
            Read,
            sessions::history,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/result",
            Read,
            sessions::result,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/profiles",
            Read,
            sessions::profiles,
        ),
        endpoint(
            Method::GET,
            "/v1/sessions/{session_id}/events",
            Read,
            sessions::events,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/pause",
            Engineer,
            sessions::pause,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/resume",
            Engineer,
            sessions::resume,
        ),
        endpoint(
            Method::POST,
            "/v1/sessions/{session_id}/cancel",
            Engineer,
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

/// The handler of `endpoint` behind the access checks of its class.
fn guarded(endpoint: Endpoint, state: &AppState) -> MethodRouter<AppState> {
    let access = endpoint.access;
    endpoint
        .handler
        .route_layer(axum::middleware::from_fn_with_state(
            state.clone(),
            move |state, request, next| auth::authorize(state, access, request, next),
        ))
}

/// Counts every request that may write once it is over, after its transaction committed (or
/// when it is dropped: a timeout, a client gone), so that a list read afterwards is never
/// answered 304 with what was there before, nor built from the fleet's rows as they were
/// (unless the write was one that leaves them as they are).
async fn note_writes(
    store: Store,
    fleet_rows: Arc<fleet::FleetRows>,
    request: Request,
    next: axum::middleware::Next,
) -> Response {
    struct NoteOnDrop(Store, Option<Arc<fleet::FleetRows>>);
    impl Drop for NoteOnDrop {
        fn drop(&mut self) {
            self.0.note_change();
            if let Some(fleet_rows) = &self.1 {
                fleet_rows.note_change();
            }
        }
    }
    let writes = !matches!(
        *request.method(),
        Method::GET | Method::HEAD | Method::OPTIONS
    );
    let _note = writes.then(|| {
        let keeps = fleet::keeps_fleet_rows(request.method(), request.uri().path());
        NoteOnDrop(store, (!keeps).then_some(fleet_rows))
    });
    next.run(request).await
}

/// The complete application: routes, error mapping and middleware.
pub fn router(state: AppState) -> Router {
    let limit = state.settings.body_limit_bytes;
    let timeout = state.settings.request_timeout;
    let body_timeout = state.settings.connections.body_timeout;
    let cors = auth::cors_layer(&state.settings.auth);
    let store = state.store.clone();
    let fleet_rows = state.fleet_rows.clone();
    let metrics = state.metrics.clone();
    let routes = endpoints()
        .into_iter()
        .fold(Router::new(), |router, endpoint| {
            let path = endpoint.path;
            router.route(path, guarded(endpoint, &state))
        })
        .fallback(no_route)
        .with_state(state)
        .layer(axum::middleware::from_fn(move |request, next| {
            note_writes(store.clone(), fleet_rows.clone(), request, next)
        }));
    // Layers run outside in: the last one added sees the request first. CORS answers its
    // preflights before anything else looks at them; without allowed origins there is none.
    let routes = match cors {
        Some(cors) => routes.layer(cors),
        None => routes,
    };
    routes
        // The tower-http limit below is the only one; axum's own default would cap it at 2 MiB.
        .layer(DefaultBodyLimit::disable())
        .layer(axum::middleware::from_fn(move |request, next| {
            listen::read_body_within(body_timeout, request, next)
        }))
        .layer(RequestBodyLimitLayer::new(limit))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::SERVICE_UNAVAILABLE,
            timeout,
        ))
        .layer(axum::middleware::map_response(move |response: Response| {
            std::future::ready(error::problem_for_bare_error(response, limit))
        }))
        .layer(CompressionLayer::new().compress_when(
            DefaultPredicate::new().and(SizeAbove::new(MIN_COMPRESSED_BYTES)),
        ))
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
        // Outside every other layer, so that timeouts and refused bodies are counted too; a
        // layer of the router, so that it sees the matched route's template.
        .layer(axum::middleware::from_fn_with_state(metrics, metrics::track))
}

/// Serves the application on `listener` until `shutdown` completes, then lets the requests in
/// flight finish within the shutdown grace period. The active sessions are recovered in the background meanwhile. Refuses to
/// start where every request needs a token (a non-loopback address, or the required mode) and
/// the database has none.
pub async fn serve(
    listener: tokio::net::TcpListener,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let loopback = listener.local_addr()?.ip().is_loopback();
    let state = state.listening_on(loopback);
    auth::check_tokens_exist(&state.store, &state.settings.auth, loopback)
        .await
        .map_err(std::io::Error::other)?;
    state.sessions.recover_in_background();
    state.sessions.follow_replicas();
    let flag = state.shutdown.clone();
    let connections = state.settings.connections;
    listen::serve_connections(listener, router(state), connections, shutdown, move || {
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
    state.store.ping().await.map_err(|err| unavailable(&err))?;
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

/// Most rows a list answers when the caller does not say.
pub const DEFAULT_LIST_LIMIT: u32 = 100;
/// Most rows a list answers at once.
pub const MAX_LIST_LIMIT: u32 = 1000;

/// A page of a list, oldest first: the rows whose key is above `after`, at most `limit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Page {
    /// Rows with a key above this one; 0 from the start.
    pub after: i64,
    /// Most rows.
    pub limit: u32,
}

impl Default for Page {
    fn default() -> Self {
        Self {
            after: 0,
            limit: DEFAULT_LIST_LIMIT,
        }
    }
}

impl Page {
    /// Takes the query parameter `name` if it is `after` or `limit`; false for any other.
    pub(crate) fn take(&mut self, name: &str, value: &str) -> Result<bool, ApiError> {
        match name {
            "after" => {
                self.after = value
                    .parse::<i64>()
                    .ok()
                    .filter(|key| *key >= 0)
                    .ok_or_else(|| ApiError::Validation {
                        field: "after".to_owned(),
                        detail: format!("after: {value:?} must be a key, a whole number >= 0"),
                    })?;
                Ok(true)
            }
            "limit" => {
                self.limit = value
                    .parse::<u32>()
                    .ok()
                    .filter(|limit| (1..=MAX_LIST_LIMIT).contains(limit))
                    .ok_or_else(|| ApiError::Validation {
                        field: "limit".to_owned(),
                        detail: format!(
                            "limit: {value:?} must be a whole number in [1, {MAX_LIST_LIMIT}]"
                        ),
                    })?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }
}

/// Parses a key from a path; anything that is not a positive integer names nothing, so 404.
pub(crate) fn parse_id(what: &str, raw: &str) -> Result<i64, ApiError> {
    match raw.parse::<i64>() {
        Ok(id) if id > 0 => Ok(id),
        _ => Err(ApiError::not_found(what, format!("{raw:?}"))),
    }
}
