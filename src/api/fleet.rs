//! `GET /v1/fleet`: the cells with their latest session, a page at a time, so that a fleet
//! dashboard asks once per refresh instead of twice per cell.
//!
//! Filters: `state` (of the latest session), `cell` (one cell), `q` (cells whose name contains
//! it, ignoring ASCII case). Order: by cell key, or by `sort` over the whole filtered fleet
//! ([`FleetSort`]: the keys and meanings of the dashboard's sort, computed here from the same
//! session views), ties broken by cell key. Pages: `limit`, and `after`, which is the last
//! cell key of the previous page in key order and, under a `sort`, the cursor `next_after`
//! the previous page gave: the sort key of its last cell and that cell's key, so that a walk
//! through the pages neither skips nor repeats a cell while nothing changes (not even when
//! that last cell is deleted meanwhile). Every answer carries the alert counts of the whole
//! filtered fleet ([`FleetSummary`]), not only of its page.
//!
//! The fleet is read in one query (the status of an ended session from its stored final
//! view, cut out by the database), the active sessions from memory.
//!
//! The answer carries an `ETag` (a digest of its bytes); a request whose `If-None-Match` names
//! it is answered `304 Not Modified` without a body, so that a dashboard that polls an unchanged
//! fleet moves no data. While nothing changed since the same list was last answered, that 304
//! is given without reading the database or the sessions ([`ListTags`]), until a running
//! session of the list would be counted as stalled.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::future::Future;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use axum::extract::{Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::sessions::{SessionBody, parse_state, unknown_parameter};
use super::{ApiError, AppState};
use crate::jobs::JobError;
use crate::session::SessionStatus;
use crate::store::audit::utc_millis;
use crate::store::sessions::{self, FleetFilter, FleetRow, SessionLifecycle};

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

/// A page of cells, with the counts of the whole filtered fleet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetBody {
    /// The cells, in key order or in the order of `sort`.
    pub cells: Vec<FleetCell>,
    /// The `after` of the next page; `None` on the last one.
    pub next_after: Option<String>,
    /// Counts over every cell that passes the filters, on any page.
    pub summary: FleetSummary,
}

/// What needs attention across the fleet (every cell that passes the filters): the alerts of
/// the dashboard, counted here.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct FleetSummary {
    /// Cells.
    pub cells: usize,
    /// Cells whose latest session is running.
    pub running: usize,
    /// Cells with at least one alert.
    pub attention: usize,
    /// Cells whose last evaluation put a thermal point over its limit.
    pub over_limit: usize,
    /// Cells whose latest session failed.
    pub failed: usize,
    /// Cells whose running session got no measurement for [`STALLED_AFTER`].
    pub stalled: usize,
    /// The first [`FIRST_ATTENTION`] cells with an alert, as `sort=alerts` lists them.
    pub first_attention: Vec<AttentionCell>,
}

/// A cell with an alert.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttentionCell {
    /// Key of the cell.
    pub cell_id: i64,
    /// Its name.
    pub name: String,
    /// Its alerts, most urgent first: `over_limit`, `failed`, `stalled`.
    pub alerts: Vec<&'static str>,
}

/// Cells with an alert named in [`FleetSummary::first_attention`].
pub const FIRST_ATTENTION: usize = 5;

/// A running session whose gateway posted nothing for longer is stalled (the dashboard's
/// `STALLED_AFTER_MS`).
pub const STALLED_AFTER: Duration = Duration::from_secs(5 * 60);

/// Share of a point's headroom under which it is near its limit (the dashboard's
/// `NEAR_LIMIT`).
pub const NEAR_LIMIT: f64 = 0.05;

/// The orders of the fleet beside the cell key's, the dashboard's sort keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FleetSort {
    /// Most alerts first, then the worst thermal state (over, near, ok), then name.
    Alerts,
    /// Name, ignoring case.
    Name,
    /// State of the latest session by name, cells without one last.
    State,
    /// Gain, highest first, cells without one last.
    Gain,
    /// Smallest temperature margin first, cells without one last.
    Margin,
}

impl FleetSort {
    const ALL: [Self; 5] = [
        Self::Alerts,
        Self::Name,
        Self::State,
        Self::Gain,
        Self::Margin,
    ];

    fn as_str(self) -> &'static str {
        match self {
            Self::Alerts => "alerts",
            Self::Name => "name",
            Self::State => "state",
            Self::Gain => "gain",
            Self::Margin => "margin",
        }
    }

    fn parse(value: &str) -> Result<Self, ApiError> {
        Self::ALL
            .into_iter()
            .find(|sort| sort.as_str() == value)
            .ok_or_else(|| ApiError::Validation {
                field: "sort".to_owned(),
                detail: format!(
                    "sort: {value:?} is none of {}",
                    Self::ALL.map(Self::as_str).join(", ")
                ),
            })
    }
}

/// The sort key of a cell, compared as the dashboard compares its keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum SortKey {
    /// Alerts (more first), thermal state (2 over, 1 near, 0 otherwise; higher first), name.
    Alerts(u8, u8, String),
    /// A text, in the order of its UTF-16 code units as JavaScript compares strings.
    Text(String),
    /// A number, lower first; `None` (the dashboard's `Infinity`) after every number.
    Number(Option<f64>),
}

fn compare_text(a: &str, b: &str) -> Ordering {
    a.encode_utf16().cmp(b.encode_utf16())
}

impl SortKey {
    fn compare(&self, other: &Self) -> Ordering {
        match (self, other) {
            (Self::Alerts(a, s, n), Self::Alerts(b, t, m)) => b
                .cmp(a)
                .then_with(|| t.cmp(s))
                .then_with(|| compare_text(n, m)),
            (Self::Text(a), Self::Text(b)) => compare_text(a, b),
            (Self::Number(a), Self::Number(b)) => match (a, b) {
                (Some(a), Some(b)) => a.partial_cmp(b).unwrap_or(Ordering::Equal),
                (Some(_), None) => Ordering::Less,
                (None, Some(_)) => Ordering::Greater,
                (None, None) => Ordering::Equal,
            },
            // Keys of two sorts are never compared: a cursor names its sort.
            _ => Ordering::Equal,
        }
    }
}

/// Where a page under a sort starts: after this sort key and cell key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Cursor(String, SortKey, i64);

impl Cursor {
    /// The cursor as `after`: hexadecimal digits of its JSON, opaque and safe in an address.
    fn encode(&self) -> String {
        let json = serde_json::to_vec(self).unwrap_or_default();
        json.iter().map(|byte| format!("{byte:02x}")).collect()
    }

    fn decode(value: &str, sort: FleetSort) -> Result<Self, ApiError> {
        let refused = || ApiError::Validation {
            field: "after".to_owned(),
            detail: format!(
                "after: {value:?} is no cursor of sort={}; give the next_after of the page before",
                sort.as_str()
            ),
        };
        if !value.len().is_multiple_of(2) || !value.is_ascii() {
            return Err(refused());
        }
        let bytes = (0..value.len())
            .step_by(2)
            .map(|at| u8::from_str_radix(&value[at..at + 2], 16))
            .collect::<Result<Vec<u8>, _>>()
            .map_err(|_| refused())?;
        let cursor: Self = serde_json::from_slice(&bytes).map_err(|_| refused())?;
        let fits = matches!(
            (sort, &cursor.1),
            (FleetSort::Alerts, SortKey::Alerts(..))
                | (FleetSort::Name | FleetSort::State, SortKey::Text(_))
                | (FleetSort::Gain | FleetSort::Margin, SortKey::Number(_))
        );
        if cursor.0 != sort.as_str() || !fits {
            return Err(refused());
        }
        Ok(cursor)
    }
}

/// Where a page starts.
#[derive(Debug, Clone, PartialEq)]
enum After {
    /// After this cell key, in key order.
    Key(i64),
    /// After this cursor, under its sort.
    Cursor(Cursor),
}

/// Longest `after` [characters]: the cursor of the longest cell name fits well under it.
pub const MAX_AFTER_CHARS: usize = 4000;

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
    let mut sort = None;
    let mut after = None;
    for (name, value) in &query {
        if name != "after" && page.take(name, value)? {
            continue;
        }
        match name.as_str() {
            "after" => {
                // The spec's bound: a cursor holds at most a cell name and two numbers.
                if value.chars().count() > MAX_AFTER_CHARS {
                    return Err(ApiError::Validation {
                        field: "after".to_owned(),
                        detail: format!(
                            "after: {} characters, at most {MAX_AFTER_CHARS}",
                            value.chars().count()
                        ),
                    });
                }
                after = Some(value);
            }
            "sort" => sort = Some(FleetSort::parse(value)?),
            "cell" => filter.cell_id = Some(parse_cell(value)?),
            "state" => filter.state = Some(parse_state(value)?),
            "q" => filter.name_contains = parse_search(value)?,
            other => {
                return Err(unknown_parameter(
                    other,
                    "state, cell, q, sort, after, limit",
                ));
            }
        }
    }
    let after = match (sort, after) {
        (Some(sort), Some(value)) => After::Cursor(Cursor::decode(value, sort)?),
        (None, Some(value)) => {
            page.take("after", value)?;
            After::Key(page.after)
        }
        (_, None) => After::Key(0),
    };
    let key = format!("fleet?{}", uri.query().unwrap_or_default());
    let build = fleet_page(&state, filter, sort, after, page.limit);
    conditional_list_until(&state, key, &headers, build).await
}

/// A cell of the fleet with what its order and its alerts need.
struct Entry {
    cell: FleetCell,
    alerts: Vec<&'static str>,
    safety: u8,
}

impl Entry {
    fn key(&self, sort: FleetSort) -> SortKey {
        let status = self.cell.session.as_ref().map(|s| &s.progress);
        let margins = || {
            status
                .into_iter()
                .flat_map(|s| s.constraints.iter())
                .filter(|c| c.is_finite())
                .map(|c| -c)
        };
        match sort {
            FleetSort::Alerts => SortKey::Alerts(
                u8::try_from(self.alerts.len()).unwrap_or(u8::MAX),
                self.safety,
                self.cell.name.clone(),
            ),
            FleetSort::Name => SortKey::Text(self.cell.name.to_lowercase()),
            FleetSort::State => SortKey::Text(
                self.cell
                    .session
                    .as_ref()
                    .map_or("~", |s| s.state.as_str())
                    .to_owned(),
            ),
            FleetSort::Gain => SortKey::Number(
                status
                    .and_then(|s| s.gain)
                    .filter(|g| g.is_finite())
                    .map(|g| -g),
            ),
            FleetSort::Margin => SortKey::Number(margins().reduce(f64::min)),
        }
    }
}

/// The alerts of a session at `now_ms` (most urgent first), its thermal state (2 over its
/// limit, 1 near it, 0 otherwise), and when it would stall if nothing comes [ms since 1970].
fn alerts_of(session: &SessionBody, now_ms: i64) -> (Vec<&'static str>, u8, Option<i64>) {
    let margins = session
        .progress
        .constraints
        .iter()
        .filter(|c| c.is_finite())
        .map(|c| -c);
    let safety = margins.fold(0, |worst, margin| {
        worst.max(if margin < 0.0 {
            2
        } else if margin < NEAR_LIMIT {
            1
        } else {
            0
        })
    });
    let mut alerts = Vec::new();
    if safety == 2 {
        alerts.push("over_limit");
    }
    if session.state == SessionLifecycle::Failed {
        alerts.push("failed");
    }
    let mut stalls_at = None;
    if session.state == SessionLifecycle::Running
        && let Some(updated) = utc_millis(&session.updated_at)
    {
        let stall_ms = i64::try_from(STALLED_AFTER.as_millis()).unwrap_or(i64::MAX);
        if now_ms - updated > stall_ms {
            alerts.push("stalled");
        } else {
            stalls_at = Some(updated + stall_ms + 1);
        }
    }
    (alerts, safety, stalls_at)
}

/// The latest session of a fleet row as `GET /v1/sessions/{id}` answers it: an active one from
/// memory, an ended one from the status of its final view; `None` if it was deleted since.
async fn session_of(state: &AppState, row: FleetRow) -> Result<Option<SessionBody>, ApiError> {
    let Some(session_id) = row.session_id else {
        return Ok(None);
    };
    if let Some((record, Some(text))) = row.ended
        && let Ok(status) = serde_json::from_str::<SessionStatus>(&text)
    {
        return Ok(Some(SessionBody {
            session_id: record.session_id,
            cell_id: record.cell_id,
            task_id: record.task_id,
            state: record.state,
            stop_reason: record.stop_reason,
            spec: record.spec,
            progress: status,
            created_at: record.created_at,
            updated_at: record.updated_at,
        }));
    }
    match state.sessions.view(session_id).await {
        Ok(view) => Ok(Some(SessionBody::from(&*view))),
        Err(JobError::SessionNotFound(_)) => Ok(None),
        Err(err) => Err(err.into()),
    }
}

/// One page of the fleet, and until when its answer holds if nothing is written (the moment
/// its first running session would stall).
async fn fleet_page(
    state: &AppState,
    filter: FleetFilter,
    sort: Option<FleetSort>,
    after: After,
    limit: u32,
) -> Result<(FleetBody, Option<Instant>), ApiError> {
    let rows = {
        let mut conn = state.store.read().await?;
        sessions::fleet(&mut conn, &filter).await?
    };
    let now_ms = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_millis()).unwrap_or(i64::MAX));
    let mut stalls_at: Option<i64> = None;
    let mut entries = Vec::with_capacity(rows.len());
    for row in rows {
        let (cell_id, name) = (row.cell_id, row.name.clone());
        let session = session_of(state, row).await?;
        // The state may have changed since the fleet was read: the filter holds for the answer.
        if let Some(wanted) = filter.state
            && session.as_ref().map(|s| s.state) != Some(wanted)
        {
            continue;
        }
        let (alerts, safety) = match &session {
            Some(session) => {
                let (alerts, safety, stalls) = alerts_of(session, now_ms);
                if let Some(at) = stalls {
                    stalls_at = Some(stalls_at.map_or(at, |first| first.min(at)));
                }
                (alerts, safety)
            }
            None => (Vec::new(), 0),
        };
        entries.push(Entry {
            cell: FleetCell {
                cell_id,
                name,
                session,
            },
            alerts,
            safety,
        });
    }
    let summary = summarize(&entries);

    // In key order from the store; under a sort, by its key and then the cell key.
    let mut keys = None;
    let start = match sort {
        Some(sort) => {
            let mut keyed: Vec<(SortKey, Entry)> =
                entries.into_iter().map(|e| (e.key(sort), e)).collect();
            keyed.sort_by(|(a, x), (b, y)| a.compare(b).then(x.cell.cell_id.cmp(&y.cell.cell_id)));
            let start = match &after {
                After::Cursor(cursor) => keyed.partition_point(|(key, e)| {
                    key.compare(&cursor.1)
                        .then(e.cell.cell_id.cmp(&cursor.2))
                        .is_le()
                }),
                After::Key(_) => 0,
            };
            let (sorted_keys, sorted): (Vec<_>, Vec<_>) = keyed.into_iter().unzip();
            entries = sorted;
            keys = Some(sorted_keys);
            start
        }
        None => match after {
            After::Key(key) => entries.partition_point(|e| e.cell.cell_id <= key),
            After::Cursor(_) => 0,
        },
    };
    let end = entries.len().min(start.saturating_add(limit as usize));
    let next_after = (end < entries.len() && end > start).then(|| {
        let last = &entries[end - 1];
        match (sort, &keys) {
            (Some(sort), Some(keys)) => Cursor(
                sort.as_str().to_owned(),
                keys[end - 1].clone(),
                last.cell.cell_id,
            )
            .encode(),
            _ => last.cell.cell_id.to_string(),
        }
    });
    let cells = entries
        .into_iter()
        .skip(start)
        .take(end - start)
        .map(|e| e.cell)
        .collect();
    let until = stalls_at
        .map(|at| Instant::now() + Duration::from_millis(u64::try_from(at - now_ms).unwrap_or(0)));
    Ok((
        FleetBody {
            cells,
            next_after,
            summary,
        },
        until,
    ))
}

/// The counts of the whole filtered fleet.
fn summarize(entries: &[Entry]) -> FleetSummary {
    let mut summary = FleetSummary {
        cells: entries.len(),
        ..FleetSummary::default()
    };
    let mut attention: Vec<(SortKey, &Entry)> = Vec::new();
    for entry in entries {
        let state = entry.cell.session.as_ref().map(|s| s.state);
        summary.running += usize::from(state == Some(SessionLifecycle::Running));
        summary.over_limit += usize::from(entry.alerts.contains(&"over_limit"));
        summary.failed += usize::from(entry.alerts.contains(&"failed"));
        summary.stalled += usize::from(entry.alerts.contains(&"stalled"));
        if !entry.alerts.is_empty() {
            attention.push((entry.key(FleetSort::Alerts), entry));
        }
    }
    summary.attention = attention.len();
    attention.sort_by(|(a, x), (b, y)| a.compare(b).then(x.cell.cell_id.cmp(&y.cell.cell_id)));
    summary.first_attention = attention
        .into_iter()
        .take(FIRST_ATTENTION)
        .map(|(_, e)| AttentionCell {
            cell_id: e.cell.cell_id,
            name: e.cell.name.clone(),
            alerts: e.alerts.clone(),
        })
        .collect();
    summary
}

/// Most lists whose tags are kept; past it the oldest half is forgotten.
const MAX_LIST_TAGS: usize = 4096;

/// The entity tag of each list answered lately (by route and query), with the count of
/// changes read before it was built: while that count stands, the list is still the same, and
/// a poll that names its tag is answered 304 without reading the database or the sessions.
#[derive(Debug, Default)]
pub struct ListTags {
    tags: std::sync::Mutex<HashMap<String, Remembered>>,
}

/// A list's tag, the count of changes it was built after, and until when it holds without a
/// change (`None`: as long as nothing changes).
type Remembered = (u64, String, Option<Instant>);

impl ListTags {
    /// The tag of the list `key` if nothing changed since it was built at `changes`.
    fn unchanged(&self, key: &str, changes: u64) -> Option<String> {
        let tags = self.tags.lock().ok()?;
        tags.get(key)
            .filter(|(built_at, _, until)| {
                *built_at == changes && until.is_none_or(|until| Instant::now() < until)
            })
            .map(|(_, tag, _)| tag.clone())
    }

    /// Keeps the tag of the list `key` built after `changes` were counted.
    fn remember(&self, key: String, changes: u64, tag: String, until: Option<Instant>) {
        if let Ok(mut tags) = self.tags.lock() {
            if tags.len() >= MAX_LIST_TAGS && !tags.contains_key(&key) {
                // Forget the lists built longest ago: their counts are the lowest.
                let mut counts: Vec<u64> = tags.values().map(|(c, _, _)| *c).collect();
                counts.sort_unstable();
                let median = counts[counts.len() / 2];
                tags.retain(|_, (c, _, _)| *c > median);
            }
            tags.insert(key, (changes, tag, until));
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
    let build = async { Ok((build.await?, None)) };
    conditional_list_until(state, key, headers, build).await
}

/// [`conditional_list`] for a list that `build` says holds, if nothing is written, only until
/// a given instant (a count that grows with time).
pub(super) async fn conditional_list_until<T: Serialize>(
    state: &AppState,
    key: String,
    headers: &HeaderMap,
    build: impl Future<Output = Result<(T, Option<Instant>), ApiError>>,
) -> Result<Response, ApiError> {
    // Read before building: a change counted after this read makes the next poll rebuild.
    let changes = state.store.changes();
    if let Some(tag) = state.lists.unchanged(&key, changes)
        && matches_if_none_match(headers, &tag)
    {
        return not_modified(tag);
    }
    let (value, until) = build.await?;
    let (response, tag) = conditional_json(headers, &value)?;
    state.lists.remember(key, changes, tag, until);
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
    fn a_remembered_tag_holds_until_its_instant_or_a_change() {
        let tags = ListTags::default();
        let now = Instant::now();
        tags.remember("a".into(), 7, "\"a\"".into(), None);
        tags.remember("b".into(), 7, "\"b\"".into(), Some(now + STALLED_AFTER));
        tags.remember("c".into(), 7, "\"c\"".into(), Some(now));
        assert_eq!(tags.unchanged("a", 7).as_deref(), Some("\"a\""));
        assert_eq!(tags.unchanged("b", 7).as_deref(), Some("\"b\""));
        assert_eq!(
            tags.unchanged("c", 7),
            None,
            "a running session has stalled since"
        );
        assert_eq!(tags.unchanged("a", 8), None, "something was written since");
    }

    #[test]
    fn a_cursor_names_its_sort() {
        let cursor = Cursor("name".into(), SortKey::Text("press-1".into()), 12);
        let text = cursor.encode();
        assert!(text.bytes().all(|b| b.is_ascii_hexdigit()), "{text}");
        assert_eq!(Cursor::decode(&text, FleetSort::Name).unwrap(), cursor);
        for sort in [FleetSort::State, FleetSort::Gain, FleetSort::Alerts] {
            assert!(Cursor::decode(&text, sort).is_err(), "{sort:?}");
        }
        assert!(Cursor::decode("7b", FleetSort::Name).is_err());
        assert!(Cursor::decode("12", FleetSort::Name).is_err());
    }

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
