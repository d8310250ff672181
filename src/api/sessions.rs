//! `/v1/cells/{cell_id}/sessions` and `/v1/sessions/...`: optimization sessions, the loop between
//! cycletune and a cell's PLC gateway.
//!
//! The gateway asks `GET /v1/sessions/{id}/next` for the cycle to run (204 once the session has
//! ended; 409 while it is paused, after waiting up to `wait_s` for a resume), runs it, and posts
//! what it measured to `POST /v1/sessions/{id}/cycles`. Dashboards read the session, its
//! history, its result, and the velocity and torque profiles of its current and best cycles
//! (`GET /v1/sessions/{id}/profiles`). The work is done by the session's job ([`crate::jobs`]).

use std::collections::HashMap;
use std::convert::Infallible;
use std::sync::Arc;
use std::time::Duration;

use axum::Extension;
use axum::body::Bytes;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Deserializer, Serialize};

use super::auth::Caller;
use super::{ApiError, AppState, Json, parse_id};
use crate::jobs::{Control, JobError, NextCycle, SessionFeed, SessionProfiles, SessionView};
use crate::session::{
    CycleRequest, DEFAULT_TRACE_SAMPLES, HistoryRow, MAX_TRACE_SAMPLES, MIN_SAMPLE_PERIOD_S,
    MIN_TRACE_SAMPLES, Measurement, PenaltySpec, RecordOutcome, SafetySpec, SessionKind,
    SessionResult, SessionSpec, SessionStatus, StopReason, StopRule, Strategy,
};
use crate::store::StoreError;
use crate::store::sessions::{self, MeasurementOrigin, SessionLifecycle, SessionRecord};

/// The long-poll of `next` ends this long before the request timeout, so that its answer
/// arrives before the timeout's 503.
pub const LONG_POLL_MARGIN: Duration = Duration::from_secs(2);

/// A session as the API returns it.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionBody {
    /// Key of the session.
    pub session_id: i64,
    /// Key of the cell it runs on.
    pub cell_id: i64,
    /// Key of the task it optimizes.
    pub task_id: i64,
    /// Where the session is: the optimizer's state, or paused or cancelled by an operator.
    pub state: SessionLifecycle,
    /// Why the optimizer ended, once it has.
    pub stop_reason: Option<StopReason>,
    /// Its settings, defaults filled in.
    pub spec: SessionSpec,
    /// The optimizer's status: cycles used, cycle times, constraints and predicted
    /// temperatures per point, multipliers and penalties.
    pub progress: SessionStatus,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last measurement or change of state, UTC, RFC 3339.
    pub updated_at: String,
}

/// A [`SessionBody`] borrowed from where its parts are kept, to be written as JSON without
/// copying them: the one definition of a session's JSON, that of [`SessionBody`] too.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct SessionBodyRef<'a> {
    session_id: i64,
    cell_id: i64,
    task_id: i64,
    state: SessionLifecycle,
    stop_reason: Option<StopReason>,
    spec: &'a SessionSpec,
    progress: &'a SessionStatus,
    created_at: &'a str,
    updated_at: &'a str,
}

impl<'a> From<&'a SessionView> for SessionBodyRef<'a> {
    fn from(view: &'a SessionView) -> Self {
        let record = &view.record;
        Self {
            session_id: record.session_id,
            cell_id: record.cell_id,
            task_id: record.task_id,
            state: record.state,
            stop_reason: record.stop_reason,
            spec: &record.spec,
            progress: &view.progress.status,
            created_at: &record.created_at,
            updated_at: &record.updated_at,
        }
    }
}

impl<'a> From<&'a SessionBody> for SessionBodyRef<'a> {
    fn from(body: &'a SessionBody) -> Self {
        Self {
            session_id: body.session_id,
            cell_id: body.cell_id,
            task_id: body.task_id,
            state: body.state,
            stop_reason: body.stop_reason,
            spec: &body.spec,
            progress: &body.progress,
            created_at: &body.created_at,
            updated_at: &body.updated_at,
        }
    }
}

impl Serialize for SessionBody {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SessionBodyRef::from(self).serialize(serializer)
    }
}

impl From<SessionBodyRef<'_>> for SessionBody {
    fn from(body: SessionBodyRef<'_>) -> Self {
        Self {
            session_id: body.session_id,
            cell_id: body.cell_id,
            task_id: body.task_id,
            state: body.state,
            stop_reason: body.stop_reason,
            spec: body.spec.clone(),
            progress: body.progress.clone(),
            created_at: body.created_at.to_owned(),
            updated_at: body.updated_at.to_owned(),
        }
    }
}

impl From<&SessionView> for SessionBody {
    fn from(view: &SessionView) -> Self {
        SessionBodyRef::from(view).into()
    }
}

/// One session of a listing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SessionSummary {
    /// Key of the session.
    pub session_id: i64,
    /// Key of the cell it runs on.
    pub cell_id: i64,
    /// Key of the task it optimizes.
    pub task_id: i64,
    /// Generator of the motions: `bang_zero_bang` or `spline`.
    pub generator: &'static str,
    /// Where the session is.
    pub state: SessionLifecycle,
    /// Why the optimizer ended, once it has.
    pub stop_reason: Option<StopReason>,
    /// Cycles measured, aborted ones included.
    pub cycles_used: u64,
    /// Measured cycle time of the nominal settings [s].
    pub nominal_cycle_time_s: Option<f64>,
    /// Best cycle time measured within the temperature limits [s].
    pub best_cycle_time_s: Option<f64>,
    /// 1 − best/nominal [-].
    pub gain: Option<f64>,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last measurement or change of state, UTC, RFC 3339.
    pub updated_at: String,
}

impl From<SessionRecord> for SessionSummary {
    fn from(record: SessionRecord) -> Self {
        Self {
            session_id: record.session_id,
            cell_id: record.cell_id,
            task_id: record.task_id,
            generator: match record.spec.generator {
                SessionKind::BangZeroBang { .. } => "bang_zero_bang",
                SessionKind::Spline { .. } => "spline",
            },
            state: record.state,
            stop_reason: record.stop_reason,
            cycles_used: record.cycles_used,
            nominal_cycle_time_s: record.nominal_cycle_time_s,
            best_cycle_time_s: record.best_cycle_time_s,
            gain: match (record.best_cycle_time_s, record.nominal_cycle_time_s) {
                (Some(best), Some(nominal)) => Some(1.0 - best / nominal),
                _ => None,
            },
            created_at: record.created_at,
            updated_at: record.updated_at,
        }
    }
}

/// Sessions, oldest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SessionList {
    /// The sessions.
    pub sessions: Vec<SessionSummary>,
}

/// The evaluations of a session, for plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HistoryBody {
    /// Key of the session.
    pub session_id: i64,
    /// One row per evaluation, in order.
    pub history: Vec<HistoryRow>,
    /// Who posted each measured cycle, and when, in cycle order.
    pub measurements: Vec<MeasurementOrigin>,
}

/// The body of a session start: the task to optimize and the session's settings.
#[derive(Debug)]
pub(super) struct StartInput {
    task_id: i64,
    spec: SessionSpec,
}

impl<'de> Deserialize<'de> for StartInput {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        // The members of SessionSpec beside task_id, spelled out rather than flattened, so that
        // an error names its path (`stop.max_cycles`) and unknown members are refused.
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Members {
            task_id: i64,
            generator: SessionKind,
            #[serde(default)]
            penalty: PenaltySpec,
            #[serde(default)]
            stop: StopRule,
            rho_begin: Option<f64>,
            cycles_per_evaluation: Option<u32>,
            sample_period_s: Option<f64>,
            #[serde(default)]
            safety: SafetySpec,
            #[serde(default)]
            strategy: Option<Strategy>,
        }
        let members = Members::deserialize(deserializer)?;
        let defaults = SessionSpec::bang_zero_bang();
        Ok(Self {
            task_id: members.task_id,
            spec: SessionSpec {
                generator: members.generator,
                penalty: members.penalty,
                stop: members.stop,
                rho_begin: members.rho_begin.unwrap_or(defaults.rho_begin),
                cycles_per_evaluation: members
                    .cycles_per_evaluation
                    .unwrap_or(defaults.cycles_per_evaluation),
                sample_period_s: members.sample_period_s.unwrap_or(defaults.sample_period_s),
                safety: members.safety,
                strategy: members.strategy,
            },
        })
    }
}

impl From<JobError> for ApiError {
    fn from(err: JobError) -> Self {
        match err {
            JobError::SessionNotFound(id) => ApiError::not_found("session", id),
            JobError::CellNotFound(id) => ApiError::not_found("cell", id),
            JobError::Invalid { field, detail } => ApiError::Validation { field, detail },
            JobError::Conflict {
                detail,
                field,
                pending_cycle,
            } => {
                let error = ApiError::Conflict { detail, field };
                match pending_cycle {
                    Some(cycle) => error.with_member("pending_cycle", cycle),
                    None => error,
                }
            }
            JobError::NoResult(_) => ApiError::NotFound {
                detail: err.to_string(),
            },
            JobError::Store(StoreError::Stale { session_id, .. }) => ApiError::Status {
                status: StatusCode::SERVICE_UNAVAILABLE,
                detail: format!(
                    "session {session_id} was written by other replicas at the same time, \
                     again and again; nothing was stored: send the request again"
                ),
            },
            JobError::Store(err) => err.into(),
            other => ApiError::internal(other.to_string()),
        }
    }
}

/// Serializes a shared value without copying it.
struct Shared<T>(std::sync::Arc<T>);

impl<T: Serialize> Serialize for Shared<T> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(serializer)
    }
}

pub(super) async fn start(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    Json(input): Json<StartInput>,
) -> Result<impl IntoResponse, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    if input.task_id <= 0 {
        return Err(ApiError::Validation {
            field: "task_id".to_owned(),
            detail: format!("task_id: {} must be a task key (>= 1)", input.task_id),
        });
    }
    let view = state
        .sessions
        .start(cell_id, input.task_id, input.spec)
        .await?;
    let location = format!("/v1/sessions/{}", view.record.session_id);
    Ok((
        StatusCode::CREATED,
        [(header::LOCATION, location)],
        Json(SessionBody::from(&*view)),
    ))
}

/// A session state given as a query parameter.
pub(super) fn parse_state(value: &str) -> Result<SessionLifecycle, ApiError> {
    SessionLifecycle::parse(value).ok_or_else(|| {
        let names: Vec<&str> = SessionLifecycle::ALL.iter().map(|s| s.as_str()).collect();
        ApiError::Validation {
            field: "state".to_owned(),
            detail: format!("state: {value:?} is not one of {}", names.join(", ")),
        }
    })
}

pub(super) async fn list(
    State(state): State<AppState>,
    uri: axum::http::Uri,
    headers: HeaderMap,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Response, ApiError> {
    let mut filter = sessions::SessionFilter::default();
    let mut page = super::Page::default();
    for (name, value) in &query {
        if page.take(name, value)? {
            continue;
        }
        match name.as_str() {
            "cell" => filter.cell_id = Some(super::fleet::parse_cell(value)?),
            "state" => filter.state = Some(parse_state(value)?),
            "q" => filter.cell_name_contains = super::fleet::parse_search(value)?,
            other => return Err(unknown_parameter(other, "cell, state, q, after, limit")),
        }
    }
    let key = format!("sessions?{}", uri.query().unwrap_or_default());
    let build = async {
        let mut conn = state.store.read().await?;
        let records = sessions::list(&mut conn, &filter, page.after, page.limit).await?;
        Ok(SessionList {
            sessions: records.into_iter().map(SessionSummary::from).collect(),
        })
    };
    super::fleet::conditional_list(&state, key, &headers, build).await
}

pub(super) async fn get(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<SessionBody>, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let view = state.sessions.view(session_id).await?;
    Ok(Json(SessionBody::from(&*view)))
}

pub(super) async fn next(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Response, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let longest = state
        .settings
        .request_timeout
        .saturating_sub(LONG_POLL_MARGIN);
    let mut wait = Duration::ZERO;
    let mut sample_period = None;
    for (name, value) in &query {
        match name.as_str() {
            "wait_s" => {
                let seconds = value
                    .parse::<f64>()
                    .ok()
                    .filter(|s| s.is_finite() && *s >= 0.0);
                wait = match seconds {
                    Some(seconds) if seconds <= longest.as_secs_f64() => {
                        Duration::from_secs_f64(seconds)
                    }
                    _ => {
                        return Err(ApiError::Validation {
                            field: "wait_s".to_owned(),
                            detail: format!(
                                "wait_s: {value:?} must be a number of seconds in [0, {}] \
                                 (the request timeout less {} s)",
                                longest.as_secs_f64(),
                                LONG_POLL_MARGIN.as_secs()
                            ),
                        });
                    }
                };
            }
            "sample_period_s" => {
                let seconds = value.parse::<f64>().ok().filter(|s| {
                    s.is_finite() && (MIN_SAMPLE_PERIOD_S..=MAX_NEXT_SAMPLE_PERIOD_S).contains(s)
                });
                sample_period = Some(seconds.ok_or_else(|| ApiError::Validation {
                    field: "sample_period_s".to_owned(),
                    detail: format!(
                        "sample_period_s: {value:?} must be a number of seconds in \
                         [{MIN_SAMPLE_PERIOD_S}, {MAX_NEXT_SAMPLE_PERIOD_S}]"
                    ),
                })?);
            }
            other => return Err(unknown_parameter(other, "wait_s, sample_period_s")),
        }
    }
    match state.sessions.next(session_id, wait).await? {
        NextCycle::Run(request) => match sample_period {
            None => Ok(Json(Shared::<CycleRequest>(request)).into_response()),
            Some(period) => Ok(Json(with_joint_samples(&request, period)?).into_response()),
        },
        NextCycle::Ended(_) => Ok(StatusCode::NO_CONTENT.into_response()),
        NextCycle::Paused => Err(ApiError::Conflict {
            detail: format!(
                "session {session_id} is paused: it hands out no cycle until \
                 POST /v1/sessions/{session_id}/resume"
            ),
            field: None,
        }
        .with_member("state", SessionLifecycle::Paused.as_str())),
    }
}

/// Longest sample period `next` takes [s].
const MAX_NEXT_SAMPLE_PERIOD_S: f64 = 1.0;

/// Most joint-sample instants in one answer of `next`, over all its motions: a 4 ms gateway
/// gets 400 s of motion.
const MAX_NEXT_JOINT_SAMPLES: usize = 100_000;

/// The cycle with every motion's joint positions and velocities at `period` [s].
fn with_joint_samples(request: &CycleRequest, period: f64) -> Result<CycleRequest, ApiError> {
    let instants: f64 = request
        .motions
        .iter()
        .map(|m| (m.duration_s / period).floor() + 2.0)
        .sum();
    if instants > MAX_NEXT_JOINT_SAMPLES as f64 {
        return Err(ApiError::Validation {
            field: "sample_period_s".to_owned(),
            detail: format!(
                "sample_period_s: {period} s gives {instants:.0} samples over the cycle's \
                 motions, more than the {MAX_NEXT_JOINT_SAMPLES} one answer carries; ask for a \
                 longer period"
            ),
        });
    }
    let mut cycle = request.clone();
    for motion in &mut cycle.motions {
        let samples = motion
            .joint_samples(period)
            .map_err(|e| ApiError::Validation {
                field: "sample_period_s".to_owned(),
                detail: format!("sample_period_s: motion {}: {e}", motion.motion),
            })?;
        motion.samples = Some(samples);
    }
    Ok(cycle)
}

pub(super) async fn record(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
    Extension(caller): Extension<Caller>,
    headers: HeaderMap,
    body: Bytes,
) -> Result<Json<RecordOutcome>, ApiError> {
    let outcome = take_measurement(&state, &session_id, &caller, &headers, body).await;
    state.metrics.measurement(&outcome);
    outcome
}

async fn take_measurement(
    state: &AppState,
    session_id: &str,
    caller: &Caller,
    headers: &HeaderMap,
    body: Bytes,
) -> Result<Json<RecordOutcome>, ApiError> {
    let session_id = parse_id("session", session_id)?;
    super::json::check_content_type(headers)?;
    // JSON text is UTF-8 (RFC 8259 §8.1); a bad byte anywhere is a 400, as for every body.
    if let Err(err) = std::str::from_utf8(&body) {
        return Err(ApiError::MalformedJson {
            detail: format!(
                "the request body is not valid UTF-8: invalid byte at offset {}",
                err.valid_up_to()
            ),
        });
    }
    // One pass from the bytes to the typed measurement, which is what is stored.
    let measurement = Measurement::from_json(&body).map_err(|err| {
        if err.malformed {
            ApiError::MalformedJson { detail: err.detail }
        } else {
            ApiError::Validation {
                field: err.field,
                detail: err.detail,
            }
        }
    })?;
    drop(body);
    let outcome = state
        .sessions
        .record(session_id, measurement, &caller.name)
        .await?;
    Ok(Json(outcome))
}

pub(super) async fn history(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<HistoryBody>, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let history = state.sessions.history(session_id).await?;
    let mut conn = state.store.read().await?;
    let measurements = sessions::measurement_origins(&mut conn, session_id).await?;
    Ok(Json(HistoryBody {
        session_id,
        history,
        measurements,
    }))
}

pub(super) async fn result(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<SessionResult>, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let view = state.sessions.view(session_id).await?;
    let result = view
        .progress
        .result
        .clone()
        .ok_or(JobError::NoResult(session_id))?;
    Ok(Json(result))
}

pub(super) async fn profiles(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Json<SessionProfiles>, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let mut samples = DEFAULT_TRACE_SAMPLES;
    for (name, value) in &query {
        match name.as_str() {
            "samples" => {
                samples = value
                    .parse::<usize>()
                    .ok()
                    .filter(|n| (MIN_TRACE_SAMPLES..=MAX_TRACE_SAMPLES).contains(n))
                    .ok_or_else(|| ApiError::Validation {
                        field: "samples".to_owned(),
                        detail: format!(
                            "samples: {value:?} must be a whole number of samples per motion in \
                             [{MIN_TRACE_SAMPLES}, {MAX_TRACE_SAMPLES}]"
                        ),
                    })?;
            }
            other => return Err(unknown_parameter(other, "samples")),
        }
    }
    Ok(Json(state.sessions.profiles(session_id, samples).await?))
}

/// Keep-alive comments of an event stream, so that proxies keep an idle stream open.
pub const EVENTS_KEEP_ALIVE: Duration = Duration::from_secs(15);

/// Where an event stream is.
enum EventsState {
    /// Nothing sent yet.
    Start(SessionFeed),
    /// The current view was sent; the next event comes with the next change.
    Following(tokio::sync::watch::Receiver<Arc<SessionView>>),
    /// The session has ended and its last view was sent.
    Done,
}

/// One `session` event: the session as `GET /v1/sessions/{id}` returns it.
fn session_event(view: &SessionView) -> Event {
    let body = SessionBody::from(view);
    Event::default()
        .event("session")
        .id(format!(
            "{}:{}",
            body.progress.cycles_used,
            body.state.as_str()
        ))
        .data(serde_json::to_string(&body).unwrap_or_default())
}

pub(super) async fn events(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
    Extension(caller): Extension<Caller>,
) -> Result<Response, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let feed = state.sessions.feed(session_id).await?;
    let shutdown = state.shutting_down();
    let watched = caller
        .token_id
        .map(|token_id| (state.store.clone(), token_id));
    let stream = futures_util::stream::unfold(EventsState::Start(feed), move |events| {
        let watched = watched.clone();
        async move {
            let (view, receiver) = match events {
                EventsState::Done => return None,
                EventsState::Start(SessionFeed::Ended(view)) => (view, None),
                EventsState::Start(SessionFeed::Live(mut receiver)) => {
                    let view = receiver.borrow_and_update().clone();
                    (view, Some(receiver))
                }
                EventsState::Following(mut receiver) => {
                    // A closed channel: the session's job stopped, so this stream ends too; the
                    // client reconnects and follows the session again.
                    receiver.changed().await.ok()?;
                    // Each event is an answer like any other: a token revoked or expired since
                    // the stream opened gets no more of them.
                    if let Some((store, token_id)) = &watched
                        && !still_valid(store, *token_id).await
                    {
                        return None;
                    }
                    let view = receiver.borrow_and_update().clone();
                    (view, Some(receiver))
                }
            };
            let next = match receiver {
                Some(receiver) if view.record.state.is_active() => EventsState::Following(receiver),
                _ => EventsState::Done,
            };
            Some((Ok::<_, Infallible>(session_event(&view)), next))
        }
    });
    let stream = futures_util::stream::StreamExt::take_until(stream, shutdown);
    Ok(Sse::new(stream)
        .keep_alive(KeepAlive::new().interval(EVENTS_KEEP_ALIVE))
        .into_response())
}

/// Whether the token `token_id` is still neither revoked nor expired; a database that does not
/// answer counts as no.
async fn still_valid(store: &crate::store::Store, token_id: i64) -> bool {
    match store.read().await {
        Ok(mut conn) => crate::store::tokens::is_valid(&mut conn, token_id)
            .await
            .unwrap_or(false),
        Err(_) => false,
    }
}

async fn control(
    state: AppState,
    session_id: String,
    action: Control,
) -> Result<Json<SessionBody>, ApiError> {
    let session_id = parse_id("session", &session_id)?;
    let view = state.sessions.control(session_id, action).await?;
    Ok(Json(SessionBody::from(&*view)))
}

pub(super) async fn pause(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<SessionBody>, ApiError> {
    control(state, session_id, Control::Pause).await
}

pub(super) async fn resume(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<SessionBody>, ApiError> {
    control(state, session_id, Control::Resume).await
}

pub(super) async fn cancel(
    State(state): State<AppState>,
    Path(session_id): Path<String>,
) -> Result<Json<SessionBody>, ApiError> {
    control(state, session_id, Control::Cancel).await
}

pub(super) fn unknown_parameter(name: &str, known: &str) -> ApiError {
    ApiError::Validation {
        field: name.to_owned(),
        detail: format!("{name}: unknown query parameter; this route takes {known}"),
    }
}
