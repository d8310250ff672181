//! Accepting connections: a bounded number at once, each with a deadline for its request
//! headers and its body, and a shutdown that ends within its grace period.
//!
//! A connection that never finishes its headers is closed after the header timeout; beyond the
//! connection limit the server stops accepting until one closes, so that a flood of idle
//! connections cannot exhaust the process's file descriptors and stop `/healthz`.

use std::future::Future;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::extract::Request;
use axum::http::StatusCode;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body_util::BodyExt;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::server::graceful::GracefulShutdown;
use hyper_util::service::TowerToHyperService;
use tokio::net::TcpListener;
use tokio::sync::Semaphore;
use tower::ServiceExt;

use super::error::ApiError;

/// Default most connections served at once.
pub const DEFAULT_MAX_CONNECTIONS: usize = 512;
/// Default longest wait for a request's headers [s].
pub const DEFAULT_HEADER_TIMEOUT: Duration = Duration::from_secs(10);
/// Default longest wait for a request's whole body [s].
pub const DEFAULT_BODY_TIMEOUT: Duration = Duration::from_secs(20);
/// Default longest wait, after SIGTERM, for the requests in flight [s].
pub const DEFAULT_SHUTDOWN_GRACE: Duration = Duration::from_secs(10);

/// How connections are accepted and closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConnectionSettings {
    /// Most connections served at once; the next ones wait in the listen backlog.
    pub max_connections: usize,
    /// Longest wait for a request's headers; the connection is closed after it.
    pub header_timeout: Duration,
    /// Longest wait for a request's whole body; slower bodies are answered 408.
    pub body_timeout: Duration,
    /// Longest wait for the requests in flight once shutting down; then they are cut.
    pub shutdown_grace: Duration,
}

impl Default for ConnectionSettings {
    fn default() -> Self {
        Self {
            max_connections: DEFAULT_MAX_CONNECTIONS,
            header_timeout: DEFAULT_HEADER_TIMEOUT,
            body_timeout: DEFAULT_BODY_TIMEOUT,
            shutdown_grace: DEFAULT_SHUTDOWN_GRACE,
        }
    }
}

/// Reads the whole request body before the handler runs, answering 408 if it has not arrived
/// within `timeout`: a client that trickles its body would otherwise hold a request until the
/// request timeout, which answers 503 as if the server were at fault.
pub(crate) async fn read_body_within(timeout: Duration, request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    let collected = match tokio::time::timeout(timeout, body.collect()).await {
        Ok(Ok(collected)) => collected.to_bytes(),
        Ok(Err(err)) => {
            let too_large = std::error::Error::source(&err)
                .is_some_and(|source| source.is::<http_body_util::LengthLimitError>())
                || err.to_string().contains("length limit");
            // The answer outside turns a bare 413 into a problem naming the limit.
            return if too_large {
                StatusCode::PAYLOAD_TOO_LARGE.into_response()
            } else {
                ApiError::Status {
                    status: StatusCode::BAD_REQUEST,
                    detail: format!("the request body could not be read: {err}"),
                }
                .into_response()
            };
        }
        Err(_) => {
            return ApiError::Status {
                status: StatusCode::REQUEST_TIMEOUT,
                detail: format!(
                    "the request body did not arrive within {} s",
                    timeout.as_secs_f64()
                ),
            }
            .into_response();
        }
    };
    next.run(Request::from_parts(parts, Body::from(collected)))
        .await
}

/// Serves `app` on `listener` under `settings` until `shutdown` completes; then stops
/// accepting, calls `on_shutdown`, and waits at most the grace period for the connections in
/// flight.
pub(crate) async fn serve_connections(
    listener: TcpListener,
    app: Router,
    settings: ConnectionSettings,
    shutdown: impl Future<Output = ()> + Send + 'static,
    on_shutdown: impl FnOnce(),
) -> std::io::Result<()> {
    let slots = Arc::new(Semaphore::new(settings.max_connections.max(1)));
    let graceful = GracefulShutdown::new();
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let permit = tokio::select! {
            permit = slots.clone().acquire_owned() => permit.expect("the semaphore is never closed"),
            () = &mut shutdown => break,
        };
        let (stream, remote) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(accepted) => accepted,
                Err(err) => {
                    // Out of file descriptors, or a connection reset before it was accepted:
                    // wait a moment rather than spin, and go on serving the others.
                    tracing::warn!(%err, "cannot accept a connection");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut shutdown => break,
        };
        let service = TowerToHyperService::new(
            app.clone()
                .map_request(|request: Request<hyper::body::Incoming>| request.map(Body::new)),
        );
        let connection = hyper::server::conn::http1::Builder::new()
            .timer(TokioTimer::new())
            .header_read_timeout(settings.header_timeout)
            .serve_connection(TokioIo::new(stream), service);
        let connection = graceful.watch(connection);
        tokio::spawn(async move {
            if let Err(err) = connection.await {
                tracing::debug!(%err, %remote, "connection ended with an error");
            }
            drop(permit);
        });
    }
    drop(listener);
    on_shutdown();
    let open = graceful.count();
    tokio::select! {
        () = graceful.shutdown() => {}
        () = tokio::time::sleep(settings.shutdown_grace) => {
            tracing::warn!(
                open,
                grace_s = settings.shutdown_grace.as_secs_f64(),
                "grace period over: the requests still in flight are cut"
            );
        }
    }
    Ok(())
}
