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
//! The fleet is read in one query that touches no session's row (the cells, and the keys of
//! their latest and active sessions from the indexes); the active sessions come from memory,
//! the ended ones from [`EndedSessions`], which reads each ended session's row (the status of
//! its final view cut out by the database) once. Every cell is sorted and counted from a few
//! numbers of its session; only the cells of the page are written out, from where their
//! sessions are kept, without copying them.
//!
//! The answer carries an `ETag` (a digest of its bytes); a request whose `If-None-Match` names
//! it is answered `304 Not Modified` without a body, so that a dashboard that polls an unchanged
//! fleet moves no data. While nothing changed since the same list was last answered, that 304
//! is given without reading the database or the sessions ([`ListTags`]), until a running
//! session of the list would be counted as stalled.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::future::Future;
use std::sync::atomic::{AtomicU64, Ordering as AtomicOrdering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use axum::extract::{Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::sessions::{SessionBody, SessionBodyRef, parse_state, unknown_parameter};
use super::{ApiError, AppState};
use crate::jobs::{JobError, SessionView};
use crate::session::SessionStatus;
use crate::store::audit::utc_millis;
use crate::store::sessions::{self, FleetFilter, FleetRow, SessionLifecycle, SessionRecord};

/// One cell of the fleet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetCell {
    /// Key of the cell.
    pub cell_id: i64,
    /// Its name.
    pub name: String,
    /// Its latest session (the active one if it has one), `None` before any.
    pub session: Option<FleetSession>,
}

/// A cell's latest session as the fleet shows it ([`SessionBody`]'s JSON), shared with where
/// it is kept instead of copied for each answer.
#[derive(Debug, Clone, PartialEq)]
pub enum FleetSession {
    /// The view of a session as its actor published it (an active one, or one that ended
    /// while the fleet was read).
    View(Arc<SessionView>),
    /// An ended session, from its row and the status of its final view.
    Ended(Arc<SessionBody>),
}

impl FleetSession {
    fn body(&self) -> SessionBodyRef<'_> {
        match self {
            Self::View(view) => SessionBodyRef::from(&**view),
            Self::Ended(body) => SessionBodyRef::from(&**body),
        }
    }

    /// Where the session is.
    pub fn state(&self) -> SessionLifecycle {
        match self {
            Self::View(view) => view.record.state,
            Self::Ended(body) => body.state,
        }
    }

    /// The optimizer's status.
    pub fn status(&self) -> &SessionStatus {
        match self {
            Self::View(view) => &view.progress.status,
            Self::Ended(body) => &body.progress,
        }
    }

    /// Time of its last measurement or change of state, UTC, RFC 3339.
    pub fn updated_at(&self) -> &str {
        match self {
            Self::View(view) => &view.record.updated_at,
            Self::Ended(body) => &body.updated_at,
        }
    }
}

impl Serialize for FleetSession {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.body().serialize(serializer)
    }
}

/// Filters of the fleet whose rows are kept, at most; past it all are forgotten.
const MAX_KEPT_FILTERS: usize = 64;

/// The rows of the fleet (cells, their names, the keys of their latest sessions) as last read
/// for each filter, with the count of the writes that may have changed them. A session's
/// measurements and commands cannot (the fleet reads the sessions themselves from memory), so
/// that while gateways post, a page reads nothing from the database.
#[derive(Debug, Default)]
pub struct FleetRows {
    changes: AtomicU64,
    kept: Mutex<HashMap<RowsFilter, KeptRows>>,
}

/// Rows of the fleet and the count of changes read before they were.
type KeptRows = (u64, Arc<Vec<FleetRow>>);

/// The parts of a [`FleetFilter`] the fleet's rows depend on: the cell and the name search.
type RowsFilter = (Option<i64>, Option<String>);

impl FleetRows {
    /// Counts a write that may have changed a cell or created a session; call it after the
    /// write committed, never before.
    pub(super) fn note_change(&self) {
        self.changes.fetch_add(1, AtomicOrdering::Release);
    }

    /// The rows of the fleet that pass `filter`'s cell and name, read again only if a write
    /// may have changed them since they were last read.
    async fn read(
        &self,
        state: &AppState,
        filter: &FleetFilter,
    ) -> Result<(Arc<Vec<FleetRow>>, bool), ApiError> {
        let key = (filter.cell_id, filter.name_contains.clone());
        // Read before the rows: a write counted after this read makes the next page read again.
        // Other replicas' writes count too (PostgreSQL); both counts only grow.
        let changes = self
            .changes
            .load(AtomicOrdering::Acquire)
            .wrapping_add(state.store.foreign_changes());
        if let Ok(kept) = self.kept.lock()
            && let Some((read_at, rows)) = kept.get(&key)
            && *read_at == changes
        {
            return Ok((rows.clone(), false));
        }
        let rows = {
            let mut conn = state.store.read().await?;
            Arc::new(sessions::fleet(&mut conn, filter).await?)
        };
        if let Ok(mut kept) = self.kept.lock() {
            if kept.len() >= MAX_KEPT_FILTERS {
                kept.clear();
            }
            kept.insert(key, (changes, rows.clone()));
        }
        Ok((rows, true))
    }
}

/// Whether the write `method` `path` leaves every cell's name and latest session as they
/// are: a measurement, a pause, a resume or a cancel of a session change only that session.
pub(super) fn keeps_fleet_rows(method: &axum::http::Method, path: &str) -> bool {
    *method == axum::http::Method::POST
        && path
            .strip_prefix("/v1/sessions/")
            .and_then(|rest| rest.split_once('/'))
            .is_some_and(|(id, action)| {
                !id.is_empty()
                    && id.bytes().all(|b| b.is_ascii_digit())
                    && matches!(action, "cycles" | "pause" | "resume" | "cancel")
            })
}

/// The ended sessions the fleet has shown, by cell. An ended session's row never changes
/// again (only its actor writes it, and the actor stops at the end), so that it is read and
/// decoded once instead of on every page; a cell's entry is replaced when the cell has a newer
/// session.
#[derive(Debug, Default)]
pub struct EndedSessions {
    by_cell: Mutex<HashMap<i64, Arc<SessionBody>>>,
}

impl EndedSessions {
    /// The ended session `session_id` of the cell `cell_id`, if it is kept.
    fn get(&self, cell_id: i64, session_id: i64) -> Option<Arc<SessionBody>> {
        let kept = self.by_cell.lock().ok()?;
        kept.get(&cell_id)
            .filter(|body| body.session_id == session_id)
            .cloned()
    }

    /// Keeps `body`, an ended session, as its cell's latest.
    fn keep(&self, body: Arc<SessionBody>) {
        if let Ok(mut kept) = self.by_cell.lock() {
            kept.insert(body.cell_id, body);
        }
    }

    /// Forgets the cells that are not in `cells` (the whole fleet): they were deleted.
    fn retain(&self, cells: &[i64]) {
        if let Ok(mut kept) = self.by_cell.lock()
            && kept.len() > cells.len()
        {
            let cells: std::collections::HashSet<i64> = cells.iter().copied().collect();
            kept.retain(|cell_id, _| cells.contains(cell_id));
        }
    }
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
    // Both encodings agree on a common prefix: compare in UTF-16 from the first character
    // that differs, which settles it (names mostly differ only in their last digits).
    let same = a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count();
    let mut at = same;
    while !a.is_char_boundary(at) {
        at -= 1;
    }
    a[at..].encode_utf16().cmp(b[at..].encode_utf16())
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

/// The alerts of a cell, as a set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct Alerts(u8);

impl Alerts {
    /// The alerts' names, most urgent first.
    const NAMES: [&'static str; 3] = ["over_limit", "failed", "stalled"];
    const OVER_LIMIT: u8 = 1;
    const FAILED: u8 = 2;
    const STALLED: u8 = 4;

    fn has(self, alert: u8) -> bool {
        self.0 & alert != 0
    }

    fn count(self) -> u8 {
        // Three flags at most.
        u8::try_from(self.0.count_ones()).unwrap_or(u8::MAX)
    }

    fn names(self) -> Vec<&'static str> {
        Self::NAMES
            .into_iter()
            .enumerate()
            .filter(|(bit, _)| self.0 & (1 << bit) != 0)
            .map(|(_, name)| name)
            .collect()
    }
}

/// A cell of the fleet with what its order and its alerts need.
struct Entry {
    cell: FleetCell,
    alerts: Alerts,
    safety: u8,
}

impl Entry {
    fn key(&self, sort: FleetSort) -> SortKey {
        let status = self.cell.session.as_ref().map(FleetSession::status);
        let margins = || {
            status
                .into_iter()
                .flat_map(|s| s.constraints.iter())
                .filter(|c| c.is_finite())
                .map(|c| -c)
        };
        match sort {
            FleetSort::Alerts => {
                SortKey::Alerts(self.alerts.count(), self.safety, self.cell.name.clone())
            }
            FleetSort::Name => SortKey::Text(self.cell.name.to_lowercase()),
            FleetSort::State => SortKey::Text(
                self.cell
                    .session
                    .as_ref()
                    .map_or("~", |s| s.state().as_str())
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
fn alerts_of(session: &FleetSession, now_ms: i64) -> (Alerts, u8, Option<i64>) {
    let margins = session
        .status()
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
    let mut alerts = Alerts::default();
    if safety == 2 {
        alerts.0 |= Alerts::OVER_LIMIT;
    }
    if session.state() == SessionLifecycle::Failed {
        alerts.0 |= Alerts::FAILED;
    }
    let mut stalls_at = None;
    if session.state() == SessionLifecycle::Running
        && let Some(updated) = utc_millis(session.updated_at())
    {
        let stall_ms = i64::try_from(STALLED_AFTER.as_millis()).unwrap_or(i64::MAX);
        if now_ms - updated > stall_ms {
            alerts.0 |= Alerts::STALLED;
        } else {
            stalls_at = Some(updated + stall_ms + 1);
        }
    }
    (alerts, safety, stalls_at)
}

/// The session `session_id` as `GET /v1/sessions/{id}` answers it, from its view (loaded if
/// need be); `None` if there is no such session.
async fn view_of(state: &AppState, session_id: i64) -> Result<Option<FleetSession>, ApiError> {
    match state.sessions.view(session_id).await {
        Ok(view) => Ok(Some(FleetSession::View(view))),
        Err(JobError::SessionNotFound(_)) => Ok(None),
        Err(err) => Err(err.into()),
    }
}

/// The ended session `record` with the status part of its final view (JSON), if stored and
/// readable; else its view (replayed if need be). Kept in [`EndedSessions`].
async fn ended_of(
    state: &AppState,
    record: SessionRecord,
    status: Option<String>,
) -> Result<Option<Arc<SessionBody>>, ApiError> {
    let body = match status.and_then(|text| serde_json::from_str::<SessionStatus>(&text).ok()) {
        Some(status) => SessionBody {
            session_id: record.session_id,
            cell_id: record.cell_id,
            task_id: record.task_id,
            state: record.state,
            stop_reason: record.stop_reason,
            spec: record.spec,
            progress: status,
            created_at: record.created_at,
            updated_at: record.updated_at,
        },
        None => match state.sessions.view(record.session_id).await {
            Ok(view) => SessionBody::from(&*view),
            Err(JobError::SessionNotFound(_)) => return Ok(None),
            Err(err) => return Err(err.into()),
        },
    };
    let body = Arc::new(body);
    state.ended.keep(body.clone());
    Ok(Some(body))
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
    let (rows, fresh) = state.fleet_rows.read(state, &filter).await?;
    if fresh && filter.cell_id.is_none() && filter.name_contains.is_none() {
        let cells: Vec<i64> = rows.iter().map(|row| row.cell_id).collect();
        state.ended.retain(&cells);
    }
    // The latest session of each cell: the view of an active one from memory (a running or
    // paused session always has an actor once recovered), an ended one kept from an earlier
    // page; the others are read in one query, ended ones kept for the next pages.
    let ids: Vec<Option<i64>> = rows.iter().map(|row| row.session_id).collect();
    let mut latest: Vec<Option<FleetSession>> = state
        .sessions
        .loaded_views(&ids)
        .into_iter()
        .zip(rows.iter())
        .map(|(view, row)| match (view, row.session_id) {
            (Some(view), _) => Some(FleetSession::View(view)),
            (None, Some(id)) => state.ended.get(row.cell_id, id).map(FleetSession::Ended),
            (None, None) => None,
        })
        .collect();
    let unread: Vec<(usize, i64)> = latest
        .iter()
        .zip(&ids)
        .enumerate()
        .filter_map(|(at, (session, id))| match (session, id) {
            (None, Some(id)) => Some((at, *id)),
            _ => None,
        })
        .collect();
    let mut ended: HashMap<i64, (SessionRecord, Option<String>)> = if unread.is_empty() {
        HashMap::new()
    } else {
        let unread_ids: Vec<i64> = unread.iter().map(|(_, id)| *id).collect();
        let mut conn = state.store.read().await?;
        sessions::ended_in_fleet(&mut conn, &unread_ids)
            .await?
            .into_iter()
            .map(|(record, status)| (record.session_id, (record, status)))
            .collect()
    };
    for (at, id) in unread {
        latest[at] = match ended.remove(&id) {
            Some((record, status)) => ended_of(state, record, status)
                .await?
                .map(FleetSession::Ended),
            // An active session without a loaded actor, or one that changed meanwhile.
            None => view_of(state, id).await?,
        };
    }
    let now_ms = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_millis()).unwrap_or(i64::MAX));
    let mut stalls_at: Option<i64> = None;
    let mut entries = Vec::with_capacity(rows.len());
    for (row, session) in rows.iter().zip(latest) {
        let (cell_id, name) = (row.cell_id, row.name.clone());
        // The state is that of the session shown: the filter holds for the answer.
        if let Some(wanted) = filter.state
            && session.as_ref().map(FleetSession::state) != Some(wanted)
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
            None => (Alerts::default(), 0),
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
    // The first few cells of `sort=alerts` among those with an alert, without sorting them
    // all: most of a fleet may be alerted (stalled) at once.
    let order = |x: &Entry, y: &Entry| {
        y.alerts
            .count()
            .cmp(&x.alerts.count())
            .then_with(|| y.safety.cmp(&x.safety))
            .then_with(|| compare_text(&x.cell.name, &y.cell.name))
            .then(x.cell.cell_id.cmp(&y.cell.cell_id))
    };
    let mut first: Vec<&Entry> = Vec::with_capacity(FIRST_ATTENTION + 1);
    for entry in entries {
        let state = entry.cell.session.as_ref().map(FleetSession::state);
        summary.running += usize::from(state == Some(SessionLifecycle::Running));
        summary.over_limit += usize::from(entry.alerts.has(Alerts::OVER_LIMIT));
        summary.failed += usize::from(entry.alerts.has(Alerts::FAILED));
        summary.stalled += usize::from(entry.alerts.has(Alerts::STALLED));
        if entry.alerts.count() == 0 {
            continue;
        }
        summary.attention += 1;
        if first.len() < FIRST_ATTENTION
            || first
                .last()
                .is_some_and(|last| order(entry, last) == Ordering::Less)
        {
            let at = first.partition_point(|kept| order(kept, entry) == Ordering::Less);
            first.insert(at, entry);
            first.truncate(FIRST_ATTENTION);
        }
    }
    summary.first_attention = first
        .into_iter()
        .map(|e| AttentionCell {
            cell_id: e.cell.cell_id,
            name: e.cell.name.clone(),
            alerts: e.alerts.names(),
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

/// A strong entity tag of `body`: its length and a 64-bit digest, quoted. The digest is
/// FNV-1a over eight interleaved lanes of bytes (lane `i` takes the bytes at `i` modulo 8),
/// the lanes then folded by FNV-1a: eight independent chains instead of one, so that a fleet
/// of megabytes is digested several times faster, with each byte still mixed as FNV-1a mixes.
pub(crate) fn entity_tag(body: &[u8]) -> String {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut lanes = [OFFSET; 8];
    let chunks = body.chunks_exact(8);
    let tail = chunks.remainder();
    for chunk in chunks {
        for (lane, byte) in lanes.iter_mut().zip(chunk) {
            *lane = (*lane ^ u64::from(*byte)).wrapping_mul(PRIME);
        }
    }
    for (lane, byte) in lanes.iter_mut().zip(tail) {
        *lane = (*lane ^ u64::from(*byte)).wrapping_mul(PRIME);
    }
    let digest = lanes
        .iter()
        .flat_map(|lane| lane.to_le_bytes())
        .fold(OFFSET, |h, b| (h ^ u64::from(b)).wrapping_mul(PRIME));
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
    fn names_compare_in_utf16_order() {
        // U+FF21 is above the surrogates in code points and below them in UTF-16.
        let names = [
            "",
            "a",
            "ab",
            "b",
            "press-10",
            "press-9",
            "\u{e9}",
            "\u{ff21}",
            "\u{1f600}",
            "x\u{ff21}",
            "x\u{1f600}",
            "x\u{1f600}a",
            "\u{e9}t\u{e9}",
        ];
        for a in names {
            for b in names {
                assert_eq!(
                    compare_text(a, b),
                    a.encode_utf16().cmp(b.encode_utf16()),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn only_a_session_s_own_writes_keep_the_fleet_rows() {
        use axum::http::Method;
        for path in [
            "/v1/sessions/12/cycles",
            "/v1/sessions/12/pause",
            "/v1/sessions/3/resume",
            "/v1/sessions/3/cancel",
        ] {
            assert!(keeps_fleet_rows(&Method::POST, path), "{path}");
        }
        for (method, path) in [
            (Method::POST, "/v1/cells"),
            (Method::PUT, "/v1/cells/3"),
            (Method::DELETE, "/v1/cells/3"),
            (Method::POST, "/v1/cells/3/sessions"),
            (Method::POST, "/v1/sessions//cycles"),
            (Method::POST, "/v1/sessions/x/cycles"),
            (Method::POST, "/v1/sessions/12/cycles/"),
            (Method::PUT, "/v1/sessions/12/cycles"),
            (Method::POST, "/v1/tokens"),
        ] {
            assert!(!keeps_fleet_rows(&method, path), "{method} {path}");
        }
    }

    #[test]
    fn alerts_are_named_most_urgent_first() {
        let all = Alerts(Alerts::OVER_LIMIT | Alerts::FAILED | Alerts::STALLED);
        assert_eq!(all.names(), ["over_limit", "failed", "stalled"]);
        assert_eq!(all.count(), 3);
        assert_eq!(Alerts(Alerts::STALLED).names(), ["stalled"]);
        assert!(Alerts::default().names().is_empty());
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
        // A byte moved to another lane, or changed in a long body, changes the tag.
        assert_ne!(entity_tag(b"ab"), entity_tag(b"ba"));
        let mut long = vec![b'x'; 100_003];
        let before = entity_tag(&long);
        long[50_001] = b'y';
        assert_ne!(entity_tag(&long), before);
        long[50_001] = b'x';
        assert_eq!(entity_tag(&long), before);
    }
}
