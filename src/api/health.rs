//! Readiness (`GET /readyz`) beside liveness (`GET /healthz`), and the client of both that
//! `cycletune healthcheck` runs in containers that have no HTTP client of their own.
//!
//! Alive means the process answers and its database too; ready means, in addition, that the
//! database's schema is the one this binary was built for: every migration embedded in it is
//! applied with the same contents and none failed half-way, and the database holds none this
//! binary does not know. A load balancer sends requests to ready servers only.

use std::time::Duration;

use axum::extract::State;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};

use super::metrics::DatabaseFailed;
use super::{ApiError, AppState, Json};

/// `GET /readyz`: 200 when the database answers and its schema is this binary's, 503 otherwise.
pub(super) async fn ready(State(state): State<AppState>) -> Response {
    let mismatches = match state.store.schema_mismatches().await {
        Ok(mismatches) => mismatches,
        Err(err) => {
            tracing::error!(%err, "readiness check: the database does not answer");
            let mut response = ApiError::Status {
                status: StatusCode::SERVICE_UNAVAILABLE,
                detail: "the database does not answer".to_owned(),
            }
            .into_response();
            response.extensions_mut().insert(DatabaseFailed);
            return response;
        }
    };
    if !mismatches.is_empty() {
        tracing::warn!(
            mismatches = %mismatches.join("; "),
            "readiness check: the database schema is not this version's"
        );
        return ApiError::Status {
            status: StatusCode::SERVICE_UNAVAILABLE,
            detail: format!(
                "the database schema is not the one this cycletune expects: {}",
                mismatches.join("; ")
            ),
        }
        .into_response();
    }
    let migrations = state
        .store
        .migrator()
        .iter()
        .filter(|migration| !migration.migration_type.is_down_migration())
        .count();
    Json(serde_json::json!({"status": "ready", "migrations": migrations})).into_response()
}

/// What `cycletune healthcheck` found: whether the server is healthy, and one line saying so.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckOutcome {
    /// The server answered 2xx.
    pub healthy: bool,
    /// One line for a person or a container's health log.
    pub line: String,
}

/// The URL `cycletune healthcheck` asks: `address` is `host:port` (an address a server listens
/// on: an unspecified one, `0.0.0.0` or `[::]`, is asked on loopback) or a base URL.
pub fn check_url(address: &str, live: bool) -> String {
    let path = if live { "/healthz" } else { "/readyz" };
    if address.starts_with("http://") || address.starts_with("https://") {
        return format!("{}{path}", address.trim_end_matches('/'));
    }
    let address = match address.parse::<std::net::SocketAddr>() {
        Ok(socket) if socket.ip().is_unspecified() => {
            let loopback: std::net::IpAddr = if socket.is_ipv4() {
                std::net::Ipv4Addr::LOCALHOST.into()
            } else {
                std::net::Ipv6Addr::LOCALHOST.into()
            };
            std::net::SocketAddr::new(loopback, socket.port()).to_string()
        }
        _ => address.to_owned(),
    };
    format!("http://{address}{path}")
}

/// Asks the server at `address` whether it is ready (or, with `live`, alive), waiting at most
/// `timeout` for the whole answer.
pub async fn check(address: &str, live: bool, timeout: Duration) -> CheckOutcome {
    let url = check_url(address, live);
    let what = if live { "alive" } else { "ready" };
    // A proxy of the environment must not stand between a container and itself.
    let client = match reqwest::Client::builder()
        .timeout(timeout)
        .no_proxy()
        .build()
    {
        Ok(client) => client,
        Err(err) => {
            return CheckOutcome {
                healthy: false,
                line: format!("{url}: cannot make an HTTP client: {err}"),
            };
        }
    };
    let response = match client.get(&url).send().await {
        Ok(response) => response,
        Err(err) => {
            // The innermost cause says why (connection refused, timed out); the outer ones
            // only repeat the URL.
            let mut cause: &dyn std::error::Error = &err;
            while let Some(source) = cause.source() {
                cause = source;
            }
            let why = if err.is_timeout() {
                format!("no answer within {} s", timeout.as_secs_f64())
            } else {
                cause.to_string()
            };
            return CheckOutcome {
                healthy: false,
                line: format!("{url}: not {what}: no answer ({why})"),
            };
        }
    };
    let status = response.status();
    let body = response.text().await.unwrap_or_default();
    if status.is_success() {
        return CheckOutcome {
            healthy: true,
            line: format!("{url}: {what} ({status})"),
        };
    }
    let detail = serde_json::from_str::<serde_json::Value>(&body)
        .ok()
        .and_then(|problem| problem["detail"].as_str().map(str::to_owned))
        .unwrap_or_else(|| body.lines().next().unwrap_or_default().to_owned());
    CheckOutcome {
        healthy: false,
        line: format!("{url}: not {what} ({status}): {detail}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unspecified_addresses_are_asked_on_loopback() {
        assert_eq!(
            check_url("0.0.0.0:8080", false),
            "http://127.0.0.1:8080/readyz"
        );
        assert_eq!(check_url("[::]:9000", true), "http://[::1]:9000/healthz");
        assert_eq!(
            check_url("10.1.2.3:8080", false),
            "http://10.1.2.3:8080/readyz"
        );
        assert_eq!(
            check_url("cycletune:8080", false),
            "http://cycletune:8080/readyz"
        );
        assert_eq!(
            check_url("http://127.0.0.1:8080/", true),
            "http://127.0.0.1:8080/healthz"
        );
    }
}
