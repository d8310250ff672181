//! The session side over HTTP: `GET /v1/sessions/{id}/next?wait_s=` (long-poll, 204 once the
//! session has ended), `POST /v1/sessions/{id}/cycles`, `GET /v1/sessions/{id}` and
//! `GET /v1/cells/{id}` for the cell the simulated gateway runs.
//!
//! Connection errors and 5xx answers are retried with exponential backoff (the service may be
//! restarting; measurement posts are idempotent per cycle), a 429 after its `Retry-After`;
//! other 4xx answers stop the gateway with the problem's `detail`. A token, if given, goes with
//! every request as `Authorization: Bearer`.

use std::time::Duration;

use reqwest::StatusCode;
use serde::de::DeserializeOwned;
use serde_json::Value;
use tokio::runtime::Handle;

use super::{GatewayError, SessionLink};
use crate::cell::CellSpec;
use crate::session::{CellModel, CycleRequest, Measurement, SessionStatus};

/// Long-poll wait asked of `next` [s].
pub const LONG_POLL_WAIT_S: f64 = 20.0;
/// First retry delay after a connection error [s]; doubled up to [`MAX_BACKOFF_S`].
pub const FIRST_BACKOFF_S: f64 = 0.2;
/// Longest retry delay [s].
pub const MAX_BACKOFF_S: f64 = 5.0;
/// Attempts per request before the gateway gives up.
pub const MAX_ATTEMPTS: u32 = 10;

/// Where a cycletune server is, and the token to show it.
#[derive(Clone, PartialEq, Eq)]
pub struct Server {
    /// Base URL, `http://host:port`.
    pub base: String,
    /// Token sent as `Authorization: Bearer`, if any.
    pub token: Option<String>,
}

impl std::fmt::Debug for Server {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // The secret stays out of every log line and panic message.
        f.debug_struct("Server")
            .field("base", &self.base)
            .field("token", &self.token.as_ref().map(|_| "…"))
            .finish()
    }
}

impl Server {
    /// The server at `base`, with an optional token.
    pub fn new(base: &str, token: Option<String>) -> Self {
        Self {
            base: base.trim_end_matches('/').to_owned(),
            token,
        }
    }
}

/// A session on a cycletune server, driven from a blocking thread inside a tokio runtime.
pub struct HttpSession {
    client: reqwest::Client,
    server: Server,
    session_id: i64,
    runtime: Handle,
}

impl HttpSession {
    /// A link to session `session_id` of `server`; call it from a blocking thread of the
    /// runtime `runtime` (`spawn_blocking`).
    pub fn new(server: &Server, session_id: i64, runtime: Handle) -> Self {
        Self {
            client: reqwest::Client::new(),
            server: server.clone(),
            session_id,
            runtime,
        }
    }

    /// The cell of the session, as the server describes it.
    pub fn cell(&mut self) -> Result<CellModel, GatewayError> {
        let session: Value = self.get_json(&format!("/v1/sessions/{}", self.session_id))?;
        let cell_id = session["cell_id"]
            .as_i64()
            .ok_or_else(|| GatewayError::Protocol("session without cell_id".into()))?;
        let cell: Value = self.get_json(&format!("/v1/cells/{cell_id}"))?;
        let spec: CellSpec = serde_json::from_value(strip_members(
            cell,
            &["cell_id", "created_at", "updated_at"],
        ))
        .map_err(|err| GatewayError::Protocol(format!("cell {cell_id}: {err}")))?;
        Ok(CellModel::from_spec(&spec)?)
    }

    /// The gateway sample period of the session's settings [s].
    pub fn sample_period_s(&mut self) -> Result<f64, GatewayError> {
        let session: Value = self.get_json(&format!("/v1/sessions/{}", self.session_id))?;
        session["spec"]["sample_period_s"]
            .as_f64()
            .ok_or_else(|| GatewayError::Protocol("session without spec.sample_period_s".into()))
    }

    fn get_json<T: DeserializeOwned>(&self, path: &str) -> Result<T, GatewayError> {
        let (status, body) = self.send(reqwest::Method::GET, path, None)?;
        if status != StatusCode::OK {
            return Err(GatewayError::Protocol(format!(
                "GET {path}: status {status}"
            )));
        }
        serde_json::from_str(&body)
            .map_err(|err| GatewayError::Protocol(format!("GET {path}: {err}")))
    }

    /// Sends with retries; returns the status and body of the first answer that is not a
    /// connection error or 5xx; 4xx answers become [`GatewayError::Refused`].
    fn send(
        &self,
        method: reqwest::Method,
        path: &str,
        body: Option<String>,
    ) -> Result<(StatusCode, String), GatewayError> {
        let url = format!("{}{path}", self.server.base);
        let mut delay = FIRST_BACKOFF_S;
        let mut attempt = 0;
        loop {
            attempt += 1;
            let mut request = self.client.request(method.clone(), &url);
            if let Some(token) = &self.server.token {
                request = request.bearer_auth(token);
            }
            if let Some(body) = &body {
                request = request
                    .header("content-type", "application/json")
                    .body(body.clone());
            }
            let answer = self.runtime.block_on(async {
                let response = request.send().await?;
                let status = response.status();
                let retry_after = response
                    .headers()
                    .get(reqwest::header::RETRY_AFTER)
                    .and_then(|value| value.to_str().ok())
                    .and_then(|value| value.parse::<f64>().ok());
                let text = response.text().await?;
                Ok::<_, reqwest::Error>((status, text, retry_after))
            });
            let answer = answer.map(|(status, text, retry_after)| {
                // A rate limit says when to come back: wait that long, then retry.
                if let Some(wait) = retry_after.filter(|_| status == StatusCode::TOO_MANY_REQUESTS)
                {
                    delay = wait.clamp(FIRST_BACKOFF_S, MAX_BACKOFF_S);
                }
                (status, text)
            });
            let retry_reason = match &answer {
                Ok((status, _)) if status.is_server_error() => format!("status {status}"),
                Ok((status, _)) if *status == StatusCode::TOO_MANY_REQUESTS => {
                    format!("status {status}")
                }
                Ok((status, text)) if status.is_client_error() => {
                    let detail = serde_json::from_str::<Value>(text)
                        .ok()
                        .and_then(|v| v["detail"].as_str().map(str::to_owned))
                        .unwrap_or_else(|| text.clone());
                    return Err(GatewayError::Refused {
                        request: format!("{method} {path}"),
                        status: status.as_u16(),
                        detail,
                    });
                }
                Ok((status, text)) => return Ok((*status, text.clone())),
                Err(err) => err.to_string(),
            };
            if attempt >= MAX_ATTEMPTS {
                return Err(GatewayError::Unreachable {
                    request: format!("{method} {url}"),
                    reason: retry_reason,
                });
            }
            tracing::warn!(%url, attempt, reason = %retry_reason, "retrying in {delay:.1} s");
            std::thread::sleep(Duration::from_secs_f64(delay));
            delay = (2.0 * delay).min(MAX_BACKOFF_S);
        }
    }
}

/// `value` without the members `names` (the server's own members around a spec).
fn strip_members(mut value: Value, names: &[&str]) -> Value {
    if let Value::Object(members) = &mut value {
        for name in names {
            members.remove(*name);
        }
    }
    value
}

impl SessionLink for HttpSession {
    fn next_cycle(&mut self) -> Result<Option<CycleRequest>, GatewayError> {
        let path = format!(
            "/v1/sessions/{}/next?wait_s={LONG_POLL_WAIT_S}",
            self.session_id
        );
        loop {
            let (status, body) = self.send(reqwest::Method::GET, &path, None)?;
            match status {
                StatusCode::NO_CONTENT => return Ok(None),
                StatusCode::OK => {
                    return serde_json::from_str(&body)
                        .map(Some)
                        .map_err(|err| GatewayError::Protocol(format!("GET {path}: {err}")));
                }
                // 202 or another success without a request: nothing pending yet, ask again.
                _ => continue,
            }
        }
    }

    fn post_cycle(&mut self, measurement: &Measurement) -> Result<(), GatewayError> {
        let path = format!("/v1/sessions/{}/cycles", self.session_id);
        let body = serde_json::to_string(measurement)
            .map_err(|err| GatewayError::Protocol(err.to_string()))?;
        self.send(reqwest::Method::POST, &path, Some(body))?;
        Ok(())
    }

    fn status(&mut self) -> Result<SessionStatus, GatewayError> {
        let session: Value = self.get_json(&format!("/v1/sessions/{}", self.session_id))?;
        serde_json::from_value(session["progress"].clone())
            .map_err(|err| GatewayError::Protocol(format!("session progress: {err}")))
    }
}
