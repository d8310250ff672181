//! Errors of the HTTP API as RFC 9457 problem details (`application/problem+json`):
//! `{"type", "title", "status", "detail", "field"?}`, where `field` is the path of the offending
//! value in the request body (`thermal.max_temperature_c[0]`, `motions[2].start[1]`). Where the
//! detail names a value a client acts on, an extension member carries it too (RFC 9457 §3.2):
//! `pending_cycle` (409 on a measurement), `state` (409 from `next` while paused), `limit_bytes`
//! (413), `smallest_budget` (422 on an infeasible budget). A 401 carries `WWW-Authenticate`, a
//! 429 `Retry-After`.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::cell::SpecError;
use crate::store::StoreError;

/// Media type of every error body.
pub const PROBLEM_JSON: &str = "application/problem+json";

/// Every way a request can fail, each with its status code and problem type.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ApiError {
    /// The body is not syntactically valid JSON (400).
    MalformedJson {
        /// What the parser said, with line and column.
        detail: String,
    },
    /// The request needs a token, or its token is unknown, revoked or expired (401).
    Unauthenticated {
        /// What is missing or wrong, never the token itself.
        detail: String,
    },
    /// The caller may not do this, or the request comes from another origin (403).
    Forbidden {
        /// What the caller may not do.
        detail: String,
    },
    /// The caller's token made too many writes; retry after `retry_after_s` (429).
    RateLimited {
        /// The limit that was reached.
        detail: String,
        /// Seconds until the next write is accepted, also in `Retry-After`.
        retry_after_s: u64,
    },
    /// A path names a cell, task or route that does not exist (404).
    NotFound {
        /// What was not found (`no cell 42`).
        detail: String,
    },
    /// The request conflicts with what is stored (409).
    Conflict {
        /// What conflicts and how to resolve it.
        detail: String,
        /// The body field at the root of the conflict, if one is.
        field: Option<String>,
    },
    /// The body exceeds the configured size limit (413).
    PayloadTooLarge {
        /// The limit [bytes], when known where the body was refused.
        limit_bytes: Option<usize>,
    },
    /// The body is not declared as JSON (415).
    UnsupportedMediaType {
        /// The content type that was sent, if any.
        detail: String,
    },
    /// The body is JSON but a value is missing, of the wrong type or invalid (422).
    Validation {
        /// Path of the offending value (`robot.axes[1].inertia`); empty for the whole body.
        field: String,
        /// What is wrong, naming the value.
        detail: String,
    },
    /// A status produced outside the handlers (405, 408, 503 on timeout...), with an explanation.
    Status {
        /// The status code.
        status: StatusCode,
        /// What happened.
        detail: String,
    },
    /// Something failed inside cycletune; logged with `context`, never shown to the client (500).
    Internal {
        /// What was being done, for the log.
        context: String,
    },
    /// Another error whose problem body carries extension members for clients to read.
    WithMembers {
        /// The error.
        error: Box<ApiError>,
        /// Extension members of its problem body (`pending_cycle`, `smallest_budget`).
        members: Map<String, Value>,
    },
}

/// The body of an error response (RFC 9457).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// URI naming the kind of problem (`urn:cycletune:problem:validation`).
    #[serde(rename = "type")]
    pub problem_type: String,
    /// Short summary of the kind of problem, the same for every occurrence.
    pub title: String,
    /// HTTP status code.
    pub status: u16,
    /// What went wrong in this request.
    pub detail: String,
    /// Path of the offending field of the request body, when one is to blame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// Extension members: values of the detail that a client acts on (`pending_cycle`).
    #[serde(flatten, default, skip_serializing_if = "Map::is_empty")]
    pub members: Map<String, Value>,
}

impl ApiError {
    /// HTTP status code of the error.
    pub fn status_code(&self) -> StatusCode {
        match self {
            Self::MalformedJson { .. } => StatusCode::BAD_REQUEST,
            Self::Unauthenticated { .. } => StatusCode::UNAUTHORIZED,
            Self::Forbidden { .. } => StatusCode::FORBIDDEN,
            Self::RateLimited { .. } => StatusCode::TOO_MANY_REQUESTS,
            Self::NotFound { .. } => StatusCode::NOT_FOUND,
            Self::Conflict { .. } => StatusCode::CONFLICT,
            Self::PayloadTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            Self::UnsupportedMediaType { .. } => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Self::Validation { .. } => StatusCode::UNPROCESSABLE_ENTITY,
            Self::Status { status, .. } => *status,
            Self::Internal { .. } => StatusCode::INTERNAL_SERVER_ERROR,
            Self::WithMembers { error, .. } => error.status_code(),
        }
    }

    /// Problem type URI of the error.
    pub fn problem_type(&self) -> &'static str {
        match self {
            Self::MalformedJson { .. } => "urn:cycletune:problem:malformed-json",
            Self::Unauthenticated { .. } => "urn:cycletune:problem:unauthenticated",
            Self::Forbidden { .. } => "urn:cycletune:problem:forbidden",
            Self::RateLimited { .. } => "urn:cycletune:problem:rate-limited",
            Self::NotFound { .. } => "urn:cycletune:problem:not-found",
            Self::Conflict { .. } => "urn:cycletune:problem:conflict",
            Self::PayloadTooLarge { .. } => "urn:cycletune:problem:payload-too-large",
            Self::UnsupportedMediaType { .. } => "urn:cycletune:problem:unsupported-media-type",
            Self::Validation { .. } => "urn:cycletune:problem:validation",
            Self::Status { .. } => "about:blank",
            Self::Internal { .. } => "urn:cycletune:problem:internal",
            Self::WithMembers { error, .. } => error.problem_type(),
        }
    }

    /// This error with the extension member `name` = `value` in its problem body.
    pub fn with_member(self, name: &str, value: impl Into<Value>) -> Self {
        let (error, mut members) = match self {
            Self::WithMembers { error, members } => (error, members),
            other => (Box::new(other), Map::new()),
        };
        members.insert(name.to_owned(), value.into());
        Self::WithMembers { error, members }
    }

    /// A 404 for the resource `what` (`cell`) with the key `id` as given in the path.
    pub fn not_found(what: &str, id: impl std::fmt::Display) -> Self {
        Self::NotFound {
            detail: format!("no {what} {id}"),
        }
    }

    /// A 500 whose `context` goes to the log only.
    pub fn internal(context: impl Into<String>) -> Self {
        Self::Internal {
            context: context.into(),
        }
    }

    /// The problem body of the error.
    pub fn problem(&self) -> Problem {
        if let Self::WithMembers { error, members } = self {
            let mut problem = error.problem();
            problem.members.extend(members.clone());
            return problem;
        }
        let status = self.status_code();
        let title = match self {
            Self::Validation { .. } => "Invalid request body",
            Self::MalformedJson { .. } => "Malformed JSON",
            _ => status.canonical_reason().unwrap_or("Error"),
        };
        let (detail, field) = match self {
            Self::MalformedJson { detail }
            | Self::Unauthenticated { detail }
            | Self::Forbidden { detail }
            | Self::RateLimited { detail, .. }
            | Self::NotFound { detail }
            | Self::UnsupportedMediaType { detail }
            | Self::Status { detail, .. } => (detail.clone(), None),
            Self::Conflict { detail, field } => (detail.clone(), field.clone()),
            Self::PayloadTooLarge { limit_bytes } => (
                match limit_bytes {
                    Some(limit) => format!("the request body exceeds the limit of {limit} bytes"),
                    None => "the request body exceeds the configured size limit".to_owned(),
                },
                None,
            ),
            Self::Validation { field, detail } => (
                detail.clone(),
                Some(field.clone()).filter(|f| !f.is_empty()),
            ),
            Self::Internal { .. } => (
                "cycletune failed to handle the request; the details are in its log".to_owned(),
                None,
            ),
            Self::WithMembers { .. } => unreachable!("answered above"),
        };
        Problem {
            problem_type: self.problem_type().to_owned(),
            title: title.to_owned(),
            status: status.as_u16(),
            detail,
            field,
            members: Map::new(),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut inner = &self;
        while let Self::WithMembers { error, .. } = inner {
            inner = error;
        }
        if let Self::Internal { context } = inner {
            // Inside the request's trace span, so the log line carries method, path and id.
            tracing::error!(%context, "internal error");
        }
        let body = serde_json::to_vec(&self.problem()).unwrap_or_default();
        let mut response = (self.status_code(), body).into_response();
        if let Self::Internal { context } = inner
            && context.starts_with(STORAGE_CONTEXT)
        {
            response
                .extensions_mut()
                .insert(super::metrics::DatabaseFailed);
        }
        let headers = response.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        match inner {
            Self::Unauthenticated { .. } => {
                headers.insert(
                    header::WWW_AUTHENTICATE,
                    HeaderValue::from_static("Bearer realm=\"cycletune\""),
                );
            }
            Self::RateLimited { retry_after_s, .. } => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(*retry_after_s));
            }
            _ => {}
        }
        response
    }
}

impl From<SpecError> for ApiError {
    fn from(err: SpecError) -> Self {
        Self::Validation {
            field: err.field().to_owned(),
            detail: err.to_string(),
        }
    }
}

/// How the context of an internal error from the database begins; such errors are counted in
/// `cycletune_db_errors_total`.
const STORAGE_CONTEXT: &str = "storage: ";

impl From<StoreError> for ApiError {
    fn from(err: StoreError) -> Self {
        Self::internal(format!("{STORAGE_CONTEXT}{err}"))
    }
}

/// Turns an error response without a problem body (from axum or a tower-http layer: unknown
/// route, wrong method, body over the limit, timeout) into one, keeping its status and headers.
pub(crate) fn problem_for_bare_error(response: Response, limit_bytes: usize) -> Response {
    let status = response.status();
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|value| value.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if is_problem || !(status.is_client_error() || status.is_server_error()) {
        return response;
    }
    let error = match status {
        StatusCode::PAYLOAD_TOO_LARGE => ApiError::PayloadTooLarge {
            limit_bytes: Some(limit_bytes),
        }
        .with_member("limit_bytes", limit_bytes),
        StatusCode::NOT_FOUND => ApiError::NotFound {
            detail: "no route for this path".to_owned(),
        },
        StatusCode::METHOD_NOT_ALLOWED => ApiError::Status {
            status,
            detail:
                "this method is not allowed on this path; the Allow header lists those that are"
                    .to_owned(),
        },
        StatusCode::SERVICE_UNAVAILABLE => ApiError::Status {
            status,
            detail: "the request took longer than the configured timeout".to_owned(),
        },
        _ => ApiError::Status {
            status,
            detail: status
                .canonical_reason()
                .unwrap_or("request failed")
                .to_owned(),
        },
    };
    let (mut parts, _) = response.into_parts();
    let (problem_parts, body) = error.into_response().into_parts();
    parts.headers.remove(header::CONTENT_LENGTH);
    parts.headers.remove(header::CONTENT_ENCODING);
    parts.headers.extend(problem_parts.headers);
    Response::from_parts(parts, body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_errors_do_not_leak_their_context() {
        let error = ApiError::internal("storage: disk I/O error at /var/lib/secret.db");
        let problem = error.problem();
        assert_eq!(problem.status, 500);
        assert!(!problem.detail.contains("secret"), "{}", problem.detail);
    }

    #[test]
    fn bare_errors_become_problems_and_keep_their_headers() {
        let bare = (
            StatusCode::PAYLOAD_TOO_LARGE,
            [(header::CONNECTION, "close")],
            "length limit exceeded",
        )
            .into_response();
        let response = problem_for_bare_error(bare, 4096);
        assert_eq!(response.status(), StatusCode::PAYLOAD_TOO_LARGE);
        assert_eq!(response.headers()[header::CONTENT_TYPE], PROBLEM_JSON);
        assert_eq!(response.headers()[header::CONNECTION], "close");
        let ok = problem_for_bare_error(StatusCode::NO_CONTENT.into_response(), 4096);
        assert_eq!(ok.status(), StatusCode::NO_CONTENT);
        assert!(ok.headers().get(header::CONTENT_TYPE).is_none());
    }

    #[test]
    fn members_extend_the_problem_and_keep_its_status() {
        let error = ApiError::Conflict {
            detail: "cycle 3 is not the pending cycle".into(),
            field: Some("cycle".into()),
        }
        .with_member("pending_cycle", 7)
        .with_member("state", "running");
        assert_eq!(error.status_code(), StatusCode::CONFLICT);
        let body = serde_json::to_value(error.problem()).unwrap();
        assert_eq!(body["pending_cycle"], 7);
        assert_eq!(body["state"], "running");
        assert_eq!(body["field"], "cycle");
        assert_eq!(body["type"], "urn:cycletune:problem:conflict");
        let plain = serde_json::to_value(ApiError::not_found("cell", 4).problem()).unwrap();
        assert_eq!(plain.as_object().unwrap().len(), 4, "{plain}");
    }

    #[test]
    fn validation_of_the_whole_body_has_no_field() {
        let problem = ApiError::Validation {
            field: String::new(),
            detail: "the request body must be a JSON object".into(),
        }
        .problem();
        assert_eq!(problem.field, None);
        assert_eq!(problem.problem_type, "urn:cycletune:problem:validation");
    }
}
