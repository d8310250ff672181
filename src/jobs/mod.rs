//! Optimization sessions as jobs: one tokio task per active session, owning its engine.
//!
//! The measurement log in the database is the source of truth (DESIGN.md, "State"): a session's
//! engine is [`Engine::new`] on the cell and task frozen at its start, followed by
//! [`Engine::record`] of its stored measurements in cycle order. The engine is deterministic, so
//! this replay reproduces every request bit for bit, and a restarted service offers the very
//! same pending cycle as before.
//!
//! - **Actors.** Each running or paused session has an actor (`actor.rs`): a tokio task that
//!   owns the engine and takes measurements and operator commands one at a time. A measurement
//!   goes through the engine on the blocking pool (generating the next motions is numerical
//!   work), and is stored only if the engine accepted it, with the session's row, in one
//!   transaction. Each change is published on a watch channel, from which status reads and the
//!   long-poll of `next` are served without waiting for the actor.
//! - **Registry.** [`Sessions`] maps session keys to actors. A session without an actor is
//!   loaded on first use: active ones by replay (and get an actor), ended ones from the view
//!   stored at their end. [`Sessions::recover`] loads every active session at start-up.
//! - **Rules.** At most one active session per cell (409 otherwise, backed by a unique index);
//!   measurements are idempotent per cycle number (the engine compares bodies); a paused session
//!   hands out no cycle but still takes the measurement of the cycle it had handed out.

mod actor;
mod error;
mod view;

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use tokio::sync::OnceCell;

use actor::{Actor, Command, Handle, control_target, record_without_moving};
pub use error::JobError;
pub use view::{Progress, SessionProfiles, SessionView};

use crate::cell::{CellSpec, TaskSpec};
use crate::session::{
    CellModel, CycleRequest, CycleTrace, Engine, HistoryRow, Measurement, MotionRequest,
    RecordOutcome, SessionSpec, trace_motions,
};
use crate::store::sessions::{self, SessionLifecycle, SessionRecord, StoredMeasurement};
use crate::store::{Backend, Store, StoreError, cells, tasks};

/// Times a request looks a session up again when its actor stopped under it (it just ended).
const LOOKUP_ATTEMPTS: usize = 3;

/// Wait before listening again to the other replicas after the connection failed.
const FOLLOW_RETRY: Duration = Duration::from_secs(1);

/// An operator's command on an active session.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Hand out no new cycle until resumed.
    Pause,
    /// Hand out cycles again.
    Resume,
    /// End the session; its best feasible cycle so far is its result.
    Cancel,
}

impl Control {
    /// The command's name (`pause`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pause => "pause",
            Self::Resume => "resume",
            Self::Cancel => "cancel",
        }
    }
}

/// What the cell should do next.
#[derive(Debug, Clone, PartialEq)]
pub enum NextCycle {
    /// Run this cycle and post its measurement.
    Run(Arc<CycleRequest>),
    /// The session is paused: no cycle until it is resumed.
    Paused,
    /// The session has ended in this state.
    Ended(SessionLifecycle),
}

/// Names the generator of a session in the metrics: `bang_zero_bang` or `spline`.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct GeneratorLabel {
    /// `bang_zero_bang` or `spline`.
    pub generator: &'static str,
}

impl GeneratorLabel {
    /// Every generator's name.
    pub const ALL: [&'static str; 2] = ["bang_zero_bang", "spline"];

    /// The label of sessions whose motions come from `generator`.
    pub fn of(generator: &crate::session::SessionKind) -> Self {
        use crate::session::SessionKind;
        Self {
            generator: match generator {
                SessionKind::BangZeroBang { .. } => Self::ALL[0],
                SessionKind::Spline { .. } => Self::ALL[1],
            },
        }
    }
}

/// Time the engines took on each measured cycle, per generator [s].
pub type EngineTime = Family<GeneratorLabel, Histogram, fn() -> Histogram>;

fn engine_time_histogram() -> Histogram {
    // 0.5 ms (BANG-zero-BANG) to about 30 s (the largest spline sessions).
    Histogram::new(exponential_buckets(5e-4, 2.5, 13))
}

/// The sessions of one service: their actors, loaded on demand. Cheap to clone.
#[derive(Clone)]
pub struct Sessions {
    inner: Arc<Inner>,
}

impl std::fmt::Debug for Sessions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let loaded = self.inner.slots.lock().map(|s| s.len()).unwrap_or(0);
        f.debug_struct("Sessions").field("loaded", &loaded).finish()
    }
}

/// One session's actor, created at most once however many requests ask for it at once.
type Slot = Arc<OnceCell<Handle>>;

pub(crate) struct Inner {
    store: Store,
    slots: Mutex<HashMap<i64, Slot>>,
    next_actor: AtomicU64,
    /// What each measured cycle cost the engines.
    engine_time: EngineTime,
}

impl Inner {
    fn slot(&self, session_id: i64) -> Slot {
        let mut slots = self.slots.lock().expect("session registry lock");
        slots.entry(session_id).or_default().clone()
    }

    /// Forgets the actor `actor` of `session_id`, if it is still the registered one.
    pub(crate) fn forget(&self, session_id: i64, actor: u64) {
        let mut slots = self.slots.lock().expect("session registry lock");
        if slots
            .get(&session_id)
            .and_then(|slot| slot.get())
            .is_some_and(|handle| handle.actor == actor)
        {
            slots.remove(&session_id);
        }
    }

    /// Drops `slot` if it is still registered and empty (its load failed or found no actor).
    fn drop_empty(&self, session_id: i64, slot: &Slot) {
        let mut slots = self.slots.lock().expect("session registry lock");
        if slots
            .get(&session_id)
            .is_some_and(|s| Arc::ptr_eq(s, slot) && s.get().is_none())
        {
            slots.remove(&session_id);
        }
    }

    fn register(&self, session_id: i64, handle: Handle) {
        let slot = Arc::new(OnceCell::new_with(Some(handle)));
        self.slots
            .lock()
            .expect("session registry lock")
            .insert(session_id, slot);
    }

    fn actor_number(&self) -> u64 {
        self.next_actor.fetch_add(1, Ordering::Relaxed)
    }
}

/// A session as stored: its row, the cell and task frozen at its start, and its log.
pub(crate) struct StoredSession {
    pub(crate) record: SessionRecord,
    cell: CellSpec,
    task: TaskSpec,
    log: Vec<StoredMeasurement>,
}

/// Reads everything a replay of `session_id` needs.
pub(crate) async fn load_parts(store: &Store, session_id: i64) -> Result<StoredSession, JobError> {
    let mut conn = store.read().await?;
    let record = sessions::get(&mut conn, session_id)
        .await?
        .ok_or(JobError::SessionNotFound(session_id))?;
    let (cell, task) = sessions::frozen(&mut conn, session_id)
        .await?
        .ok_or(JobError::SessionNotFound(session_id))?;
    // Up to the row's own count: a measurement committed after the row was read (by another
    // replica) belongs to a later revision.
    let log = sessions::measurements_after(&mut conn, session_id, 0, record.cycles_used).await?;
    Ok(StoredSession {
        record,
        cell,
        task,
        log,
    })
}

/// The engine of a stored session: its start, then its measurements in cycle order.
pub(crate) fn replay(stored: &StoredSession) -> Result<Engine, JobError> {
    let session_id = stored.record.session_id;
    let broken = |what: String| JobError::Internal(format!("session {session_id}: {what}"));
    let cell = CellModel::from_spec(&stored.cell)
        .map_err(|err| broken(format!("frozen cell refused: {err}")))?;
    let mut engine = Engine::new(cell, &stored.task, stored.record.spec.clone())
        .map_err(|err| broken(format!("engine refused its own start: {err}")))?;
    record_log(session_id, &mut engine, &stored.log)?;
    Ok(engine)
}

/// Records the stored measurements `log` of the session `session_id`, which must follow the
/// engine's last recorded cycle, in cycle order.
pub(crate) fn record_log(
    session_id: i64,
    engine: &mut Engine,
    log: &[StoredMeasurement],
) -> Result<(), JobError> {
    let broken = |what: String| JobError::Internal(format!("session {session_id}: {what}"));
    for entry in log {
        let position = engine.cycles_used() + 1;
        if entry.cycle != position {
            return Err(broken(format!(
                "the log holds cycle {} at position {position}",
                entry.cycle
            )));
        }
        let measurement = entry
            .body
            .measurement()
            .map_err(|err| broken(format!("stored cycle {} unreadable: {err}", entry.cycle)))?;
        engine.record(&measurement).map_err(|err| {
            broken(format!(
                "replay refused stored cycle {}: {err}",
                entry.cycle
            ))
        })?;
    }
    Ok(())
}

/// What a lookup found.
enum Found {
    /// An active session and its actor.
    Active(Handle),
    /// An ended session, read from the database.
    Ended(Box<SessionRecord>),
}

/// What a follower of a session gets: a live view while the session is active, or its final view.
pub enum SessionFeed {
    /// The view of an active session, updated on every measurement and operator command; it
    /// closes when the session's job stops.
    Live(tokio::sync::watch::Receiver<Arc<SessionView>>),
    /// The view of an ended session, which no longer changes.
    Ended(Arc<SessionView>),
}

/// Why a slot stays empty.
enum Miss {
    Ended(Box<SessionRecord>),
    Error(JobError),
}

impl Sessions {
    /// The sessions stored in `store`; none is loaded until asked for (or [`Self::recover`]).
    pub fn new(store: Store) -> Self {
        Self {
            inner: Arc::new(Inner {
                store,
                slots: Mutex::new(HashMap::new()),
                next_actor: AtomicU64::new(1),
                engine_time: {
                    let engine_time = EngineTime::new_with_constructor(
                        engine_time_histogram as fn() -> Histogram,
                    );
                    // Every generator from the start, empty, so that dashboards show them at once.
                    for generator in GeneratorLabel::ALL {
                        drop(engine_time.get_or_create(&GeneratorLabel { generator }));
                    }
                    engine_time
                },
            }),
        }
    }

    /// Time the engines took on each measurement of a live session (replays not included),
    /// per generator, as `/metrics` shows it.
    pub fn engine_time(&self) -> &EngineTime {
        &self.inner.engine_time
    }

    /// Starts a session of the task `task_id` on the cell `cell_id`, freezing both as they are
    /// now. 404 if the cell does not exist; invalid if the task or the spec is; a conflict if
    /// the cell already has an active session.
    pub async fn start(
        &self,
        cell_id: i64,
        task_id: i64,
        spec: SessionSpec,
    ) -> Result<Arc<SessionView>, JobError> {
        // Stored with its choices explicit, so that it replays as it ran.
        let spec = spec.with_current_defaults();
        // A spec error is the request's, whatever the cell's state.
        spec.validate()
            .map_err(|err| JobError::from_start(err, task_id))?;
        // The engine is set up from a read, outside the write lock: setting up a long task takes
        // a while, and other writers must not wait for it.
        let (cell, task) = {
            let mut conn = self.inner.store.read().await?;
            self.cell_and_task(&mut conn, cell_id, task_id).await?
        };
        self.no_active_session(&mut self.inner.store.read().await?, cell_id)
            .await?;
        let (cell_spec, task_spec) = (Arc::new(cell.spec), Arc::new(task.spec));
        let engine = {
            let (cell_spec, task_spec, spec) = (cell_spec.clone(), task_spec.clone(), spec.clone());
            tokio::task::spawn_blocking(move || {
                let model = CellModel::from_spec(&cell_spec)?;
                Engine::new(model, &task_spec, spec)
            })
            .await
            .map_err(|err| JobError::Internal(format!("engine start failed: {err}")))?
            .map_err(|err| JobError::from_start(err, task_id))?
        };
        // Registered (if it was not yet) before the write lock is taken: it writes too.
        let replica = self.inner.store.replica_id().await?;
        let mut tx = self.inner.store.write().await?;
        // Under the lock, what the engine was set up from must still be what is stored.
        let (cell_now, task_now) = self.cell_and_task(&mut tx, cell_id, task_id).await?;
        if cell_now.spec != *cell_spec || task_now.spec != *task_spec {
            return Err(JobError::Conflict {
                detail: format!(
                    "cell {cell_id} or its task {task_id} changed while the session was being set \
                     up; post the start again"
                ),
                field: None,
                pending_cycle: None,
            });
        }
        self.no_active_session(&mut tx, cell_id).await?;
        let record = sessions::insert(
            &mut tx,
            replica,
            cell_id,
            task_id,
            &spec,
            (&cell_spec, &task_spec),
        )
        .await?;
        let session_id = record.session_id;
        let handle = Actor::spawn(&self.inner, self.inner.actor_number(), engine, record);
        // Registered before the commit, so that no request can load a second actor from the
        // freshly committed row.
        self.inner.register(session_id, handle.clone());
        if let Err(err) = tx.commit().await {
            self.inner.forget(session_id, handle.actor);
            return Err(StoreError::from(err).into());
        }
        tracing::info!(session_id, cell_id, task_id, "session started");
        let view = handle.view.borrow().clone();
        Ok(view)
    }

    /// The cell `cell_id` and its task `task_id`: 404 for the cell, invalid for the task.
    async fn cell_and_task(
        &self,
        conn: &mut impl crate::store::Conn,
        cell_id: i64,
        task_id: i64,
    ) -> Result<(cells::CellRecord, tasks::TaskRecord), JobError> {
        let cell = cells::get(conn, cell_id)
            .await?
            .ok_or(JobError::CellNotFound(cell_id))?;
        let task = tasks::get(conn, cell_id, task_id)
            .await?
            .ok_or_else(|| JobError::Invalid {
                field: "task_id".to_owned(),
                detail: format!("task_id: no task {task_id} in cell {cell_id}"),
            })?;
        Ok((cell, task))
    }

    /// A conflict if the cell `cell_id` already has an active session.
    async fn no_active_session(
        &self,
        conn: &mut impl crate::store::Conn,
        cell_id: i64,
    ) -> Result<(), JobError> {
        match sessions::active_on_cell(conn, cell_id).await? {
            Some(active) => Err(JobError::Conflict {
                detail: format!(
                    "cell {cell_id} already has session {} ({}); a cell runs one session at a \
                     time: cancel it or let it end first",
                    active.session_id,
                    active.state.as_str()
                ),
                field: None,
                pending_cycle: None,
            }),
            None => Ok(()),
        }
    }

    /// The session `session_id` as it is now.
    pub async fn view(&self, session_id: i64) -> Result<Arc<SessionView>, JobError> {
        match self.find_current(session_id).await? {
            Found::Active(handle) => Ok(handle.view.borrow().clone()),
            Found::Ended(record) => self.ended_view(*record).await,
        }
    }

    /// The views of the sessions `session_ids` whose actors are loaded, without touching the
    /// database: the latest each published; `None` for a session without an actor (ended, or
    /// not loaded yet), for [`Self::view`] to find.
    pub fn loaded_views(&self, session_ids: &[Option<i64>]) -> Vec<Option<Arc<SessionView>>> {
        let slots = self.inner.slots.lock().expect("session registry lock");
        session_ids
            .iter()
            .map(|id| {
                let handle = slots.get(id.as_ref()?)?.get()?;
                Some(handle.view.borrow().clone())
            })
            .collect()
    }

    /// The session `session_id` as it is now and, while it is active, every later change of it.
    pub async fn feed(&self, session_id: i64) -> Result<SessionFeed, JobError> {
        match self.find_current(session_id).await? {
            Found::Active(handle) => Ok(SessionFeed::Live(handle.view)),
            Found::Ended(record) => Ok(SessionFeed::Ended(self.ended_view(*record).await?)),
        }
    }

    /// Joint velocities and torques of the pending cycle and of the best cycle of the session
    /// `session_id`, `samples` uniform instants per motion, through its frozen cell.
    pub async fn profiles(
        &self,
        session_id: i64,
        samples: usize,
    ) -> Result<SessionProfiles, JobError> {
        let view = self.view(session_id).await?;
        let (cell, _) = {
            let mut conn = self.inner.store.read().await?;
            sessions::frozen(&mut conn, session_id)
                .await?
                .ok_or(JobError::SessionNotFound(session_id))?
        };
        let pending = view.pending.clone();
        let best = view.progress.result.clone();
        tokio::task::spawn_blocking(move || {
            let invalid = |err: crate::session::SessionError| JobError::Invalid {
                field: err.field().to_owned(),
                detail: err.to_string(),
            };
            let model = CellModel::from_spec(&cell).map_err(|err| {
                JobError::Internal(format!("session {session_id}: frozen cell refused: {err}"))
            })?;
            let trace = |evaluation, cycle, motions: &[MotionRequest]| {
                Ok::<_, JobError>(CycleTrace {
                    evaluation,
                    cycle,
                    motions: trace_motions(&model, motions, samples).map_err(invalid)?,
                })
            };
            let current = pending
                .as_ref()
                .map(|request| trace(request.evaluation, Some(request.cycle), &request.motions))
                .transpose()?;
            let best = best
                .as_ref()
                .map(|result| trace(result.evaluation, None, &result.motions))
                .transpose()?;
            Ok(SessionProfiles {
                session_id,
                samples,
                velocity_limit: model.limits().iter().map(|l| l.velocity).collect(),
                torque_limit: model.limits().iter().map(|l| l.torque).collect(),
                current,
                best,
            })
        })
        .await
        .map_err(|err| JobError::Internal(format!("profile sampling failed: {err}")))?
    }

    /// The cycle the cell must run next. While the session is paused, waits up to `wait` for it
    /// to be resumed or cancelled.
    pub async fn next(&self, session_id: i64, wait: Duration) -> Result<NextCycle, JobError> {
        let mut view = match self.find_current(session_id).await? {
            Found::Active(handle) => handle.view,
            Found::Ended(record) => return Ok(NextCycle::Ended(record.state)),
        };
        let paused = view.borrow().record.state == SessionLifecycle::Paused;
        if paused && !wait.is_zero() {
            // Timing out, or the actor stopping, leaves the latest view to read below.
            let changed = tokio::time::timeout(
                wait,
                view.wait_for(|v| v.record.state != SessionLifecycle::Paused),
            )
            .await;
            drop(changed);
        }
        let current = view.borrow().clone();
        Ok(match (current.record.state, &current.pending) {
            (SessionLifecycle::Running, Some(request)) => NextCycle::Run(request.clone()),
            (SessionLifecycle::Paused, _) => NextCycle::Paused,
            (state, _) => NextCycle::Ended(state),
        })
    }

    /// Records the measurement of a cycle, `posted_by` being the name of the token that posted
    /// it; answers once it is stored. A re-post of a recorded cycle returns its outcome again.
    pub async fn record(
        &self,
        session_id: i64,
        measurement: Measurement,
        posted_by: &str,
    ) -> Result<RecordOutcome, JobError> {
        let measurement = Arc::new(measurement);
        for _ in 0..LOOKUP_ATTEMPTS {
            match self.find(session_id).await? {
                Found::Active(handle) => {
                    let (reply, answer) = tokio::sync::oneshot::channel();
                    let command = Command::Record {
                        measurement: measurement.clone(),
                        posted_by: posted_by.into(),
                        reply,
                    };
                    if handle.commands.send(command).await.is_err() {
                        continue;
                    }
                    match answer.await {
                        Ok(outcome) => return outcome,
                        Err(_) => continue,
                    }
                }
                Found::Ended(record) => {
                    let stored = load_parts(&self.inner.store, session_id).await?;
                    let mut engine = tokio::task::spawn_blocking(move || replay(&stored))
                        .await
                        .map_err(|err| JobError::Internal(format!("replay failed: {err}")))??;
                    return record_without_moving(
                        session_id,
                        &mut engine,
                        record.state,
                        &measurement,
                    );
                }
            }
        }
        Err(self.unavailable(session_id))
    }

    /// The history of the session `session_id`, one row per evaluation: from its engine while it
    /// is active, as stored at its end otherwise.
    pub async fn history(&self, session_id: i64) -> Result<Vec<HistoryRow>, JobError> {
        for _ in 0..LOOKUP_ATTEMPTS {
            match self.find_current(session_id).await? {
                Found::Active(handle) => {
                    let (reply, answer) = tokio::sync::oneshot::channel();
                    if handle
                        .commands
                        .send(Command::History { reply })
                        .await
                        .is_err()
                    {
                        continue;
                    }
                    match answer.await {
                        Ok(history) => return history,
                        Err(_) => continue,
                    }
                }
                Found::Ended(record) => {
                    let view = self.ended_view(*record).await?;
                    return Ok(view.progress.history.clone());
                }
            }
        }
        Err(self.unavailable(session_id))
    }

    /// Pauses, resumes or cancels the session `session_id`; its view afterwards. Pausing a
    /// paused session, resuming a running one or cancelling a cancelled one changes nothing.
    pub async fn control(
        &self,
        session_id: i64,
        action: Control,
    ) -> Result<Arc<SessionView>, JobError> {
        for _ in 0..LOOKUP_ATTEMPTS {
            match self.find(session_id).await? {
                Found::Active(handle) => {
                    let (reply, answer) = tokio::sync::oneshot::channel();
                    if handle
                        .commands
                        .send(Command::Control { action, reply })
                        .await
                        .is_err()
                    {
                        continue;
                    }
                    match answer.await {
                        Ok(outcome) => {
                            if let Ok(view) = &outcome {
                                tracing::info!(
                                    session_id,
                                    state = view.record.state.as_str(),
                                    "session {}",
                                    action.as_str()
                                );
                            }
                            return outcome;
                        }
                        Err(_) => continue,
                    }
                }
                Found::Ended(record) => {
                    control_target(session_id, action, record.state)?;
                    return self.ended_view(*record).await;
                }
            }
        }
        Err(self.unavailable(session_id))
    }

    /// Loads every running and paused session by replaying its log; returns how many were
    /// recovered. A session whose log cannot be replayed is logged and left as stored.
    pub async fn recover(&self) -> Result<usize, JobError> {
        let ids = {
            let mut conn = self.inner.store.read().await?;
            sessions::active_ids(&mut conn).await?
        };
        let mut recovered = 0;
        for session_id in ids {
            match self.find(session_id).await {
                Ok(Found::Active(handle)) => {
                    let view = handle.view.borrow().clone();
                    tracing::info!(
                        session_id,
                        cycles = view.record.cycles_used,
                        pending_cycle = view.pending.as_ref().map(|p| p.cycle),
                        state = view.record.state.as_str(),
                        "session recovered"
                    );
                    recovered += 1;
                }
                Ok(Found::Ended(_)) => {}
                Err(err) => {
                    tracing::error!(session_id, %err, "session cannot be recovered");
                }
            }
        }
        Ok(recovered)
    }

    /// Runs [`Self::recover`] in the background; requests for a session wait for its replay.
    pub fn recover_in_background(&self) -> tokio::task::JoinHandle<()> {
        let sessions = self.clone();
        tokio::spawn(async move {
            match sessions.recover().await {
                Ok(count) => tracing::info!(sessions = count, "active sessions recovered"),
                Err(err) => tracing::error!(%err, "recovery of the active sessions failed"),
            }
        })
    }

    /// As [`Self::find`], with the actor caught up with what other replicas wrote of the
    /// session (on PostgreSQL; on SQLite this process is the only writer).
    async fn find_current(&self, session_id: i64) -> Result<Found, JobError> {
        let found = self.find(session_id).await?;
        let Found::Active(handle) = &found else {
            return Ok(found);
        };
        if self.inner.store.backend() != Backend::Postgres {
            return Ok(found);
        }
        let stored = {
            let mut conn = self.inner.store.read().await?;
            sessions::revision_of(&mut conn, session_id).await?
        };
        if stored == Some(handle.view.borrow().record.revision) {
            return Ok(found);
        }
        let (reply, answer) = tokio::sync::oneshot::channel();
        let refresh = Command::Refresh { reply: Some(reply) };
        // An actor that stopped meanwhile left its last view, which a reload answers anew.
        if handle.commands.send(refresh).await.is_ok()
            && let Ok(outcome) = answer.await
        {
            outcome?;
        }
        Ok(found)
    }

    /// Tells this replica's actor of the session `session_id`, if it has one, that another
    /// replica wrote the session: it catches up, which wakes its followers.
    pub fn poke(&self, session_id: i64) {
        let handle = {
            let slots = self.inner.slots.lock().expect("session registry lock");
            slots.get(&session_id).and_then(|slot| slot.get().cloned())
        };
        if let Some(handle) = handle {
            tokio::spawn(async move {
                let _ = handle.commands.send(Command::Refresh { reply: None }).await;
            });
        }
    }

    /// [`Self::poke`] for every session this replica has an actor of.
    fn poke_all(&self) {
        let ids: Vec<i64> = {
            let slots = self.inner.slots.lock().expect("session registry lock");
            slots.keys().copied().collect()
        };
        for session_id in ids {
            self.poke(session_id);
        }
    }

    /// Follows the other replicas' writes on PostgreSQL (LISTEN/NOTIFY): a session's actor here
    /// catches up when another replica writes the session, and listings are read anew after
    /// any write. Nothing to follow on SQLite.
    pub fn follow_replicas(&self) -> tokio::task::JoinHandle<()> {
        let sessions = self.clone();
        tokio::spawn(async move {
            if sessions.inner.store.backend() != Backend::Postgres {
                return;
            }
            loop {
                match sessions.inner.store.listener().await {
                    Ok(Some(mut listener)) => loop {
                        match listener.try_recv().await {
                            Ok(Some(notice)) => {
                                sessions.announced(notice.channel(), notice.payload())
                            }
                            // Reconnected: what was announced meanwhile is lost, so everything
                            // may have changed.
                            Ok(None) => {
                                sessions.inner.store.note_foreign_change();
                                sessions.poke_all();
                            }
                            Err(err) => {
                                tracing::warn!(%err, "the replicas' announcements are not heard");
                                break;
                            }
                        }
                    },
                    Ok(None) => return,
                    Err(err) => tracing::warn!(%err, "cannot listen to the other replicas"),
                }
                tokio::time::sleep(FOLLOW_RETRY).await;
                sessions.inner.store.note_foreign_change();
                sessions.poke_all();
            }
        })
    }

    /// Takes another replica's announcement `payload` on `channel` (`REPLICA:SESSION` or
    /// `REPLICA`); this replica's own are ignored.
    fn announced(&self, channel: &str, payload: &str) {
        let (replica, session) = match payload.split_once(':') {
            Some((replica, session)) => (replica, session.parse::<i64>().ok()),
            None => (payload, None),
        };
        let own = self.inner.store.known_replica_id();
        if own.is_some() && replica.parse::<i64>().ok() == own {
            return;
        }
        match (channel, session) {
            (crate::store::SESSION_CHANNEL, Some(session_id)) => {
                self.inner.store.note_change();
                self.poke(session_id);
            }
            _ => self.inner.store.note_foreign_change(),
        }
    }

    /// The actor of an active session (loading it by replay if needed), or the row of an
    /// ended one.
    async fn find(&self, session_id: i64) -> Result<Found, JobError> {
        let slot = self.inner.slot(session_id);
        let loaded = slot
            .get_or_try_init(|| async {
                // An ended session is answered from its row: its frozen cell and its
                // measurement log are read only to replay an active one.
                let record = {
                    let mut conn = self
                        .inner
                        .store
                        .read()
                        .await
                        .map_err(|err| Miss::Error(err.into()))?;
                    sessions::get(&mut conn, session_id)
                        .await
                        .map_err(|err| Miss::Error(err.into()))?
                        .ok_or(Miss::Error(JobError::SessionNotFound(session_id)))?
                };
                if !record.state.is_active() {
                    return Err(Miss::Ended(Box::new(record)));
                }
                let stored = load_parts(&self.inner.store, session_id)
                    .await
                    .map_err(Miss::Error)?;
                let record = stored.record.clone();
                let engine = tokio::task::spawn_blocking(move || replay(&stored))
                    .await
                    .map_err(|err| {
                        Miss::Error(JobError::Internal(format!("replay failed: {err}")))
                    })?
                    .map_err(Miss::Error)?;
                Ok(Actor::spawn(
                    &self.inner,
                    self.inner.actor_number(),
                    engine,
                    record,
                ))
            })
            .await;
        match loaded {
            Ok(handle) => Ok(Found::Active(handle.clone())),
            Err(miss) => {
                self.inner.drop_empty(session_id, &slot);
                match miss {
                    Miss::Ended(record) => Ok(Found::Ended(record)),
                    Miss::Error(err) => Err(err),
                }
            }
        }
    }

    /// The view of an ended session: its row and the progress stored at its end.
    async fn ended_view(&self, record: SessionRecord) -> Result<Arc<SessionView>, JobError> {
        let session_id = record.session_id;
        let stored = {
            let mut conn = self.inner.store.read().await?;
            sessions::final_view(&mut conn, session_id).await?
        };
        let progress = match stored {
            Some(text) => serde_json::from_str::<Progress>(&text).map_err(|err| {
                JobError::Store(StoreError::Corrupt {
                    table: "session",
                    id: session_id,
                    reason: format!("column final_view: {err}"),
                })
            })?,
            // Not cached: the log still says everything.
            None => {
                let parts = load_parts(&self.inner.store, session_id).await?;
                let state = record.state;
                tokio::task::spawn_blocking(move || {
                    replay(&parts).map(|engine| Progress::of(&engine, state))
                })
                .await
                .map_err(|err| JobError::Internal(format!("replay failed: {err}")))??
            }
        };
        Ok(Arc::new(SessionView {
            record,
            progress: Arc::new(progress),
            pending: None,
        }))
    }

    fn unavailable(&self, session_id: i64) -> JobError {
        JobError::Internal(format!(
            "the actor of session {session_id} stopped {LOOKUP_ATTEMPTS} times in a row"
        ))
    }
}
