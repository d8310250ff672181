//! `GET /v1/fleet`: the cells with their latest session, a page at a time, so that a fleet
//! dashboard asks once per refresh instead of twice per cell.
//!
//! Filters: `state` (of the latest session), `cell` (one cell), `q` (cells whose name contains
//! it, ignoring ASCII case); pages: `after` (the last cell key of the previous page) and `limit`.
//! The answer carries an `ETag` (a digest of its bytes); a request whose `If-None-Match` names
//! it is answered `304 Not Modified` without a body, so that a dashboard that polls an unchanged
//! fleet moves no data. While nothing changed since the same list was last answered, that 304
//! is given without reading the database or the sessions ([`ListTags`]).

use std::collections::HashMap;
use std::future::Future;

use axum::extract::{Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use super::sessions::{SessionBody, parse_state, unknown_parameter};
use super::{ApiError, AppState};
use crate::jobs::JobError;
use crate::store::sessions::{self, FleetFilter};

/// One cell of the fleet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetCell {
    /// Key of the cell.
    pub cell_id: i64,
    /// Its name.
    pub name: String,
    /// Its latest session (the active one if it has one), `None` before any.
    pub session: Option<SessionBody>,
}

/// A page of cells, in key order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetBody {
    /// The cells.
    pub cells: Vec<FleetCell>,
}

/// Longest name search `q` [characters].
pub const MAX_SEARCH_CHARS: usize = 200;

/// The name search `q`: refused when longer than [`MAX_SEARCH_CHARS`].
pub(super) fn parse_search(value: &str) -> Result<Option<String>, ApiError> {
    let chars = value.chars().count();
    if chars > MAX_SEARCH_CHARS {
        return Err(ApiError::Validation {
            field: "q".to_owned(),
            detail: format!("q: {chars} characters, at most {MAX_SEARCH_CHARS}"),
        });
    }
    plain_text("q", value)?;
    Ok((!value.is_empty()).then(|| value.to_owned()))
}

/// Refuses a text query parameter with control characters: no name holds one, and PostgreSQL
/// cannot even compare text with a NUL.
pub(super) fn plain_text(field: &str, value: &str) -> Result<(), ApiError> {
    if value.chars().any(char::is_control) {
        return Err(ApiError::Validation {
            field: field.to_owned(),
            detail: format!("{field}: {value:?} must not contain control characters"),
        });
    }
    Ok(())
}

/// A cell key given as a query parameter.
pub(super) fn parse_cell(value: &str) -> Result<i64, ApiError> {
    value
        .parse::<i64>()
        .ok()
        .filter(|id| *id > 0)
        .ok_or_else(|| ApiError::Validation {
            field: "cell".to_owned(),
            detail: format!("cell: {value:?} is not a cell key"),
        })
}

pub(super) async fn fleet(
    State(state): State<AppState>,
    uri: Uri,
    headers: HeaderMap,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Response, ApiError> {
    let mut filter = FleetFilter::default();
    let mut page = super::Page::default();
    for (name, value) in &query {
        if page.take(name, value)? {
            continue;
        }
        match name.as_str() {
            "cell" => filter.cell_id = Some(parse_cell(value)?),
            "state" => filter.state = Some(parse_state(value)?),
            "q" => filter.name_contains = parse_search(value)?,
            other => return Err(unknown_parameter(other, "state, cell, q, after, limit")),
        }
    }
    let key = format!("fleet?{}", uri.query().unwrap_or_default());
    conditional_list(&state, key, &headers, fleet_page(&state, filter, page)).await
}

/// One page of the fleet.
async fn fleet_page(
    state: &AppState,
    filter: FleetFilter,
    page: super::Page,
) -> Result<FleetBody, ApiError> {
    let rows = {
        let mut conn = state.store.read().await?;
        sessions::fleet(&mut conn, &filter, page.after, page.limit).await?
    };
    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let session = match row.session_id {
            Some(session_id) => match state.sessions.view(session_id).await {
                Ok(view) => Some(SessionBody::from(&*view)),
                // Deleted since the list was read.
                Err(JobError::SessionNotFound(_)) => None,
                Err(err) => return Err(err.into()),
            },
            None => None,
        };
        // The state may have changed since the page was read: the filter holds for the answer.
        if let Some(wanted) = filter.state
            && session.as_ref().map(|s| s.state) != Some(wanted)
        {
            continue;
        }
        out.push(FleetCell {
            cell_id: row.cell_id,
            name: row.name,
            session,
        });
    }
    Ok(FleetBody { cells: out })
}

/// Most lists whose tags are kept; past it the oldest half is forgotten.
const MAX_LIST_TAGS: usize = 4096;

/// The entity tag of each list answered lately (by route and query), with the count of
/// changes read before it was built: while that count stands, the list is still the same, and
/// a poll that names its tag is answered 304 without reading the database or the sessions.
#[derive(Debug, Default)]
pub struct ListTags {
    tags: std::sync::Mutex<HashMap<String, (u64, String)>>,
}

impl ListTags {
    /// The tag of the list `key` if nothing changed since it was built at `changes`.
    fn unchanged(&self, key: &str, changes: u64) -> Option<String> {
        let tags = self.tags.lock().ok()?;
        tags.get(key)
            .filter(|(built_at, _)| *built_at == changes)
            .map(|(_, tag)| tag.clone())
    }

    /// Keeps the tag of the list `key` built after `changes` were counted.
    fn remember(&self, key: String, changes: u64, tag: String) {
        if let Ok(mut tags) = self.tags.lock() {
            if tags.len() >= MAX_LIST_TAGS && !tags.contains_key(&key) {
                // Forget the lists built longest ago: their counts are the lowest.
                let mut counts: Vec<u64> = tags.values().map(|(c, _)| *c).collect();
                counts.sort_unstable();
                let median = counts[counts.len() / 2];
                tags.retain(|_, (c, _)| *c > median);
            }
            tags.insert(key, (changes, tag));
        }
    }
}

/// Answers the list `key` (route and query) with [`conditional_json`], building it with
/// `build` only when something changed since it was last answered or the poll names another
/// tag.
pub(super) async fn conditional_list<T: Serialize>(
    state: &AppState,
    key: String,
    headers: &HeaderMap,
    build: impl Future<Output = Result<T, ApiError>>,
) -> Result<Response, ApiError> {
    // Read before building: a change counted after this read makes the next poll rebuild.
    let changes = state.store.changes();
    if let Some(tag) = state.lists.unchanged(&key, changes)
        && matches_if_none_match(headers, &tag)
    {
        return not_modified(tag);
    }
    let (response, tag) = conditional_json(headers, &build.await?)?;
    state.lists.remember(key, changes, tag);
    Ok(response)
}

fn not_modified(tag: String) -> Result<Response, ApiError> {
    let tag_value =
        HeaderValue::from_str(&tag).map_err(|err| ApiError::internal(err.to_string()))?;
    let mut response = StatusCode::NOT_MODIFIED.into_response();
    response.headers_mut().insert(header::ETAG, tag_value);
    response
        .headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    Ok(response)
}

/// `value` as a JSON answer with an `ETag` (a digest of its bytes) and `Cache-Control:
/// no-cache` (keep it, but ask again), or `304 Not Modified` when `If-None-Match` names it;
/// with the tag.
pub(super) fn conditional_json(
    headers: &HeaderMap,
    value: &impl Serialize,
) -> Result<(Response, String), ApiError> {
    let body = serde_json::to_vec(value).map_err(|err| ApiError::internal(err.to_string()))?;
    let tag = entity_tag(&body);
    if matches_if_none_match(headers, &tag) {
        return Ok((not_modified(tag.clone())?, tag));
    }
    let tag_value =
        HeaderValue::from_str(&tag).map_err(|err| ApiError::internal(err.to_string()))?;
    let cache = HeaderValue::from_static("no-cache");
    let mut response = (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        body,
    )
        .into_response();
    response.headers_mut().insert(header::ETAG, tag_value);
    response.headers_mut().insert(header::CACHE_CONTROL, cache);
    Ok((response, tag))
}

/// A strong entity tag of `body`: its length and a 64-bit FNV-1a digest, quoted.
pub(crate) fn entity_tag(body: &[u8]) -> String {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let digest = body
        .iter()
        .fold(OFFSET, |h, b| (h ^ u64::from(*b)).wrapping_mul(PRIME));
    format!("\"{:x}-{digest:016x}\"", body.len())
}

/// Whether `If-None-Match` lists `tag` (compared weakly, as RFC 9110 §13.1.2 says) or is `*`.
fn matches_if_none_match(headers: &HeaderMap, tag: &str) -> bool {
    headers
        .get_all(header::IF_NONE_MATCH)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(','))
        .map(|candidate| candidate.trim())
        .any(|candidate| candidate == "*" || candidate.trim_start_matches("W/") == tag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn if_none_match_compares_weakly_and_takes_lists() {
        let tag = entity_tag(b"{}");
        let mut headers = HeaderMap::new();
        assert!(!matches_if_none_match(&headers, &tag));
        headers.insert(
            header::IF_NONE_MATCH,
            HeaderValue::from_str(&format!("\"other\", W/{tag}")).unwrap(),
        );
        assert!(matches_if_none_match(&headers, &tag));
        headers.insert(header::IF_NONE_MATCH, HeaderValue::from_static("\"x\""));
        assert!(!matches_if_none_match(&headers, &tag));
        assert_ne!(entity_tag(b"{}"), entity_tag(b"[]"));
    }
}
