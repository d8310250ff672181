//! Access control over HTTP: the dashboard's login (`/v1/login`, `/v1/logout`), who the caller
//! is (`/v1/me`), token management (`/v1/tokens`) and the audit trail (`/v1/audit`) for admins.
//!
//! A token's secret is in the answer of its creation only; listings show everything else.
//! Revoking keeps the token's row, so that the audit trail keeps naming it.

use std::collections::HashMap;

use axum::Extension;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::auth::{Caller, caller_of, token_cookie};
use super::sessions::unknown_parameter;
use super::{ApiError, AppState, Json, parse_id};
use crate::store::audit::{self, AuditEvent, AuditFilter};
use crate::store::cells;
use crate::store::tokens::{self, NewToken, Role, TokenRecord};

/// Default number of audit events per page.
pub const DEFAULT_AUDIT_LIMIT: u32 = 100;

/// Largest number of audit events per page.
pub const MAX_AUDIT_LIMIT: u32 = 1000;

/// Every token, without secrets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TokenList {
    /// Oldest first, revoked ones included.
    pub tokens: Vec<TokenRecord>,
}

/// A created token and its secret, shown this once.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CreatedToken {
    /// The token.
    pub token: TokenRecord,
    /// The secret to send as `Authorization: Bearer <secret>`; it is not stored and cannot be
    /// shown again.
    pub secret: String,
}

/// A page of the audit trail, newest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AuditList {
    /// The events.
    pub events: Vec<AuditEvent>,
}

/// The caller, as `GET /v1/me` answers it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeBody {
    /// Name of the token, or `anonymous`.
    pub name: String,
    /// Its role.
    pub role: Role,
    /// The cell of a gateway token.
    pub cell_id: Option<i64>,
    /// Key of the token; null for an anonymous loopback caller.
    pub token_id: Option<i64>,
}

/// A token to create, as posted.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TokenInput {
    name: String,
    role: Role,
    #[serde(default)]
    cell_id: Option<i64>,
    #[serde(default)]
    expires_in_s: Option<u64>,
}

/// The dashboard's login, as posted.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LoginInput {
    token: String,
}

fn caller(extension: Option<Extension<Caller>>) -> Result<Caller, ApiError> {
    extension
        .map(|Extension(caller)| caller)
        .ok_or_else(|| ApiError::internal("a guarded route without its caller"))
}

pub(super) async fn me(caller_ext: Option<Extension<Caller>>) -> Result<Json<MeBody>, ApiError> {
    let caller = caller(caller_ext)?;
    Ok(Json(MeBody {
        name: caller.name,
        role: caller.role,
        cell_id: caller.cell_id,
        token_id: caller.token_id,
    }))
}

pub(super) async fn login(
    State(state): State<AppState>,
    headers: HeaderMap,
    Json(input): Json<LoginInput>,
) -> Result<Response, ApiError> {
    let caller = caller_of(&state.store, input.token.trim(), true).await?;
    if caller.role == Role::Gateway {
        return Err(ApiError::Forbidden {
            detail: format!(
                "the gateway token {:?} drives a cell; the dashboard takes a viewer, engineer \
                 or admin token",
                caller.name
            ),
        });
    }
    tracing::info!(actor = %caller.name, "dashboard login");
    let cookie = token_cookie(Some(input.token.trim()), &headers);
    Ok((
        [(header::SET_COOKIE, cookie)],
        Json(MeBody {
            name: caller.name,
            role: caller.role,
            cell_id: caller.cell_id,
            token_id: caller.token_id,
        }),
    )
        .into_response())
}

pub(super) async fn logout(headers: HeaderMap) -> Response {
    (
        StatusCode::NO_CONTENT,
        [(header::SET_COOKIE, token_cookie(None, &headers))],
    )
        .into_response()
}

pub(super) async fn list(State(state): State<AppState>) -> Result<Json<TokenList>, ApiError> {
    let mut conn = state.store.read().await?;
    Ok(Json(TokenList {
        tokens: tokens::list(&mut conn).await?,
    }))
}

pub(super) async fn create(
    State(state): State<AppState>,
    caller_ext: Option<Extension<Caller>>,
    Json(input): Json<TokenInput>,
) -> Result<impl IntoResponse, ApiError> {
    let caller = caller(caller_ext)?;
    let new = NewToken {
        name: input.name,
        role: input.role,
        cell_id: input.cell_id,
        expires_in_s: input.expires_in_s,
    };
    new.validate().map_err(|err| ApiError::Validation {
        field: err.field.to_owned(),
        detail: err.detail,
    })?;
    let mut tx = state.store.write().await?;
    if let Some(cell_id) = new.cell_id
        && cells::get(&mut tx, cell_id).await?.is_none()
    {
        return Err(ApiError::Validation {
            field: "cell_id".to_owned(),
            detail: format!("cell_id: there is no cell {cell_id}"),
        });
    }
    let Some((token, secret)) = tokens::create(&mut tx, &new, &caller.name).await? else {
        return Err(ApiError::Conflict {
            detail: format!(
                "a valid token is already named {:?}: revoke it or choose another name",
                new.name
            ),
            field: Some("name".to_owned()),
        });
    };
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    let location = format!("/v1/tokens/{}", token.token_id);
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, location)],
        Json(CreatedToken { token, secret }),
    ))
}

pub(super) async fn revoke(
    State(state): State<AppState>,
    Path(token_id): Path<String>,
) -> Result<Json<TokenRecord>, ApiError> {
    let token_id = parse_id("token", &token_id)?;
    let mut tx = state.store.write().await?;
    let token = tokens::revoke(&mut tx, token_id)
        .await?
        .ok_or_else(|| ApiError::not_found("token", token_id))?;
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    Ok(Json(token))
}

/// Whether `text` is an RFC 3339 date-time (`2026-12-15T08:00:00Z`, fraction and offset
/// optional), the form SQLite reads.
fn is_rfc3339(text: &str) -> bool {
    let bytes = text.as_bytes();
    let digits = |range: std::ops::Range<usize>| {
        bytes
            .get(range)
            .is_some_and(|part| part.iter().all(u8::is_ascii_digit))
    };
    let head = bytes.len() >= 19
        && digits(0..4)
        && bytes[4] == b'-'
        && digits(5..7)
        && bytes[7] == b'-'
        && digits(8..10)
        && matches!(bytes[10], b'T' | b't' | b' ')
        && digits(11..13)
        && bytes[13] == b':'
        && digits(14..16)
        && bytes[16] == b':'
        && digits(17..19);
    if !head {
        return false;
    }
    let mut rest = &text[19..];
    if let Some(fraction) = rest.strip_prefix('.') {
        let count = fraction.bytes().take_while(u8::is_ascii_digit).count();
        if count == 0 {
            return false;
        }
        rest = &fraction[count..];
    }
    match rest {
        "" | "Z" | "z" => true,
        offset => {
            let offset = offset.as_bytes();
            offset.len() == 6
                && matches!(offset[0], b'+' | b'-')
                && offset[1..3].iter().all(u8::is_ascii_digit)
                && offset[3] == b':'
                && offset[4..6].iter().all(u8::is_ascii_digit)
        }
    }
}

pub(super) async fn audit(
    State(state): State<AppState>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Json<AuditList>, ApiError> {
    let mut filter = AuditFilter {
        limit: DEFAULT_AUDIT_LIMIT,
        ..AuditFilter::default()
    };
    for (name, value) in &query {
        let time = |field: &str| {
            if is_rfc3339(value) {
                Ok(value.clone())
            } else {
                Err(ApiError::Validation {
                    field: field.to_owned(),
                    detail: format!(
                        "{field}: {value:?} must be an RFC 3339 date-time (2026-12-15T08:00:00Z)"
                    ),
                })
            }
        };
        match name.as_str() {
            "actor" => {
                super::fleet::plain_text("actor", value)?;
                filter.actor = Some(value.clone());
            }
            "method" => {
                // Only writes are audited: another method would select nothing, silently.
                let method = value.to_ascii_uppercase();
                if !["POST", "PUT", "DELETE"].contains(&method.as_str()) {
                    return Err(ApiError::Validation {
                        field: "method".to_owned(),
                        detail: format!("method: {value:?} must be POST, PUT or DELETE"),
                    });
                }
                filter.method = Some(method);
            }
            "path" => {
                super::fleet::plain_text("path", value)?;
                filter.path_prefix = Some(value.clone());
            }
            "since" => filter.since = Some(time("since")?),
            "until" => filter.until = Some(time("until")?),
            "before" => {
                filter.before = Some(value.parse::<i64>().ok().filter(|id| *id > 0).ok_or_else(
                    || ApiError::Validation {
                        field: "before".to_owned(),
                        detail: format!("before: {value:?} is not an audit event key"),
                    },
                )?);
            }
            "limit" => {
                filter.limit = value
                    .parse::<u32>()
                    .ok()
                    .filter(|limit| (1..=MAX_AUDIT_LIMIT).contains(limit))
                    .ok_or_else(|| ApiError::Validation {
                        field: "limit".to_owned(),
                        detail: format!(
                            "limit: {value:?} must be a whole number in [1, {MAX_AUDIT_LIMIT}]"
                        ),
                    })?;
            }
            other => {
                return Err(unknown_parameter(
                    other,
                    "actor, method, path, since, until, before, limit",
                ));
            }
        }
    }
    let mut conn = state.store.read().await?;
    Ok(Json(AuditList {
        events: audit::list(&mut conn, &filter).await?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc3339_times_are_told_apart() {
        for good in [
            "2026-12-15T08:00:00Z",
            "2026-12-15T08:00:00.123Z",
            "2026-12-15T08:00:00+01:00",
            "2026-12-15 08:00:00",
        ] {
            assert!(is_rfc3339(good), "{good}");
        }
        for bad in [
            "yesterday",
            "2026-12-15",
            "2026-12-15T08:00Z",
            "2026-12-15T08:00:00.Z",
            "2026-12-15T08:00:00+0100",
            "2026-12-15T08:00:00Z; drop table",
        ] {
            assert!(!is_rfc3339(bad), "{bad}");
        }
    }
}
