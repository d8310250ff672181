//! The actor of one active session: a tokio task that owns the session's engine, takes its
//! measurements and the operator's commands one at a time, stores what the engine accepted and
//! publishes the new view on a watch channel.

use std::sync::{Arc, Weak};
use std::time::Instant;

use prometheus_client::metrics::histogram::Histogram;

use tokio::sync::{mpsc, oneshot, watch};

use super::error::JobError;
use super::view::{Progress, SessionView, lifecycle};
use super::{Control, GeneratorLabel, Inner, load_parts, record_log, replay};
use crate::session::{Engine, HistoryRow, Measurement, RecordOutcome};
use crate::store::sessions::{
    self, Advanced, EncodedMeasurement, SessionLifecycle, SessionProgress, SessionRecord,
};
use crate::store::{ProgressWrite, Store, StoreError};

/// Commands waiting for an actor beyond this number make their senders wait.
const COMMAND_QUEUE: usize = 16;

/// Times a measurement or command is tried again when another replica wrote the session at the
/// same moment (each time from the session as that replica left it).
const STALE_RETRIES: usize = 3;

/// What the actor of a session is asked to do. Small (the measurement behind a pointer): a
/// session's command queue takes room for a block of them however few are sent.
pub(crate) enum Command {
    /// Record the measurement of a cycle; `posted_by` is the name of the token that posted it.
    Record {
        measurement: Arc<Measurement>,
        posted_by: Box<str>,
        reply: oneshot::Sender<Result<RecordOutcome, JobError>>,
    },
    /// The history of the session, one row per evaluation.
    History {
        reply: oneshot::Sender<Result<Vec<HistoryRow>, JobError>>,
    },
    /// Pause, resume or cancel.
    Control {
        action: Control,
        reply: oneshot::Sender<Result<Arc<SessionView>, JobError>>,
    },
    /// Catch up with what other replicas wrote of the session; `reply`, if any, once done.
    Refresh {
        reply: Option<oneshot::Sender<Result<(), JobError>>>,
    },
}

/// How requests reach the actor of a session.
#[derive(Clone)]
pub(crate) struct Handle {
    /// Number of the actor, unique within its registry.
    pub(crate) actor: u64,
    pub(crate) commands: mpsc::Sender<Command>,
    pub(crate) view: watch::Receiver<Arc<SessionView>>,
}

pub(crate) struct Actor {
    actor: u64,
    session_id: i64,
    store: Store,
    /// `None` only while the engine works on the blocking pool, or after a failed reload.
    engine: Option<Engine>,
    view: watch::Sender<Arc<SessionView>>,
    registry: Weak<Inner>,
    /// Where the engine's time on each measurement goes [s].
    engine_time: Histogram,
    /// Whether other replicas may write the session too (PostgreSQL): the engine then catches
    /// up with the database before each measurement and command.
    shared: bool,
}

impl Actor {
    /// Starts the actor of a session whose engine and row are given; returns its handle.
    pub(crate) fn spawn(
        registry: &Arc<Inner>,
        actor: u64,
        engine: Engine,
        record: SessionRecord,
    ) -> Handle {
        let session_id = record.session_id;
        let engine_time = registry
            .engine_time
            .get_or_create_owned(&GeneratorLabel::of(&record.spec.generator));
        let view = Arc::new(SessionView {
            progress: Arc::new(Progress::of(&engine, record.state)),
            pending: engine.pending().cloned().map(Arc::new),
            record,
        });
        let (view_tx, view_rx) = watch::channel(view);
        let (command_tx, command_rx) = mpsc::channel(COMMAND_QUEUE);
        let actor_state = Self {
            actor,
            session_id,
            store: registry.store.clone(),
            engine: Some(engine),
            view: view_tx,
            registry: Arc::downgrade(registry),
            engine_time,
            shared: registry.store.backend() == crate::store::Backend::Postgres,
        };
        tokio::spawn(actor_state.run(command_rx));
        Handle {
            actor,
            commands: command_tx,
            view: view_rx,
        }
    }

    async fn run(mut self, mut commands: mpsc::Receiver<Command>) {
        // Each command's work is a future of its own, on the heap while it runs: inline, the
        // largest of them (a measurement through the engine and the store, a catch-up with
        // another replica) would make every idle session's task that large.
        while let Some(command) = commands.recv().await {
            Box::pin(self.handle(command)).await;
            if !self.state().is_active() || self.engine.is_none() {
                break;
            }
        }
        // Ended (or broken): new requests go to the database from now on; those already queued
        // are answered by this engine, which no longer moves.
        if let Some(registry) = self.registry.upgrade() {
            registry.forget(self.session_id, self.actor);
        }
        commands.close();
        if self.engine.is_some() {
            while let Some(command) = commands.recv().await {
                Box::pin(self.handle(command)).await;
            }
        }
        tracing::debug!(session_id = self.session_id, "session actor stopped");
    }

    async fn handle(&mut self, command: Command) {
        match command {
            Command::Record {
                measurement,
                posted_by,
                reply,
            } => {
                let outcome = self.record(measurement, posted_by).await;
                let _ = reply.send(outcome);
            }
            Command::History { reply } => {
                let history = match &self.engine {
                    Some(engine) => Ok(engine.history()),
                    None => Err(JobError::Internal(format!(
                        "session {} has no engine",
                        self.session_id
                    ))),
                };
                let _ = reply.send(history);
            }
            Command::Control { action, reply } => {
                let outcome = self.control(action).await;
                let _ = reply.send(outcome);
            }
            Command::Refresh { reply } => {
                let outcome = self.refresh().await;
                if let Err(err) = &outcome {
                    tracing::warn!(session_id = self.session_id, %err, "session not caught up");
                }
                if let Some(reply) = reply {
                    let _ = reply.send(outcome);
                }
            }
        }
    }

    fn state(&self) -> SessionLifecycle {
        self.view.borrow().record.state
    }

    /// Records `measurement`, caught up with the other replicas' writes first, and again from
    /// their state when one of them wrote the session meanwhile.
    async fn record(
        &mut self,
        measurement: Arc<Measurement>,
        posted_by: Box<str>,
    ) -> Result<RecordOutcome, JobError> {
        let mut attempt = 0;
        loop {
            if self.shared {
                self.refresh().await?;
            }
            match self.record_once(measurement.clone(), &posted_by).await {
                Err(JobError::Store(StoreError::Stale { .. })) if attempt < STALE_RETRIES => {
                    attempt += 1;
                }
                outcome => return outcome,
            }
        }
    }

    async fn record_once(
        &mut self,
        measurement: Arc<Measurement>,
        posted_by: &str,
    ) -> Result<RecordOutcome, JobError> {
        let state = self.state();
        let Some(mut engine) = self.engine.take() else {
            return Err(JobError::Internal(format!(
                "session {} has no engine",
                self.session_id
            )));
        };
        if !state.is_active() || engine.is_recorded(measurement.cycle()) {
            let outcome = record_without_moving(self.session_id, &mut engine, state, &measurement);
            self.engine = Some(engine);
            return outcome;
        }
        // Generating the next motions (splines: one SQP per motion) is numerical work: off the
        // async threads.
        // The stored form is computed there too, once the engine has accepted the measurement.
        let engine_time = self.engine_time.clone();
        let joined = tokio::task::spawn_blocking(move || {
            let start = Instant::now();
            let outcome = engine.record(&measurement);
            engine_time.observe(start.elapsed().as_secs_f64());
            let outcome = outcome.map(|outcome| (outcome, EncodedMeasurement::of(&measurement)));
            (engine, outcome)
        })
        .await;
        let (engine, outcome) = match joined {
            Ok(pair) => pair,
            Err(err) => {
                let context = format!(
                    "the engine of session {} failed on a measurement: {err}",
                    self.session_id
                );
                tracing::error!(session_id = self.session_id, %err, "engine failed");
                self.reload().await;
                return Err(JobError::Internal(context));
            }
        };
        let outcome = outcome.map_err(JobError::from_measurement);
        let next_state = lifecycle(engine.status().state, state);
        self.engine = Some(engine);
        let (outcome, encoded) = outcome?;
        let engine = self.engine.as_ref().expect("just put back");
        let progress = Arc::new(Progress::of(engine, next_state));
        let pending = engine.pending().cloned().map(Arc::new);
        let row = progress.row(next_state).map_err(JobError::Internal)?;
        match self
            .persist(
                Some((outcome.cycle, encoded, posted_by.to_owned())),
                row.clone(),
            )
            .await
        {
            Ok(advanced) => {
                self.publish(&row, advanced, progress, pending);
                Ok(outcome)
            }
            Err(err) => {
                tracing::error!(session_id = self.session_id, %err, "measurement not stored");
                // The engine moved but the log did not: back to what the log says.
                self.reload().await;
                Err(err)
            }
        }
    }

    /// Pauses, resumes or cancels, as [`Self::record`] caught up with the other replicas.
    async fn control(&mut self, action: Control) -> Result<Arc<SessionView>, JobError> {
        let mut attempt = 0;
        loop {
            if self.shared {
                self.refresh().await?;
            }
            match self.control_once(action).await {
                Err(JobError::Store(StoreError::Stale { .. })) if attempt < STALE_RETRIES => {
                    attempt += 1;
                }
                outcome => return outcome,
            }
        }
    }

    async fn control_once(&mut self, action: Control) -> Result<Arc<SessionView>, JobError> {
        let current = self.view.borrow().clone();
        let state = current.record.state;
        let target = match control_target(self.session_id, action, state)? {
            Some(target) => target,
            None => return Ok(current),
        };
        let engine = self.engine.as_ref().ok_or_else(|| {
            JobError::Internal(format!("session {} has no engine", self.session_id))
        })?;
        let (progress, pending) = if target == SessionLifecycle::Cancelled {
            (Arc::new(Progress::of(engine, target)), None)
        } else {
            (current.progress.clone(), current.pending.clone())
        };
        let row = progress.row(target).map_err(JobError::Internal)?;
        let advanced = self.persist(None, row.clone()).await?;
        self.publish(&row, advanced, progress, pending);
        Ok(self.view.borrow().clone())
    }

    /// Stores the measurement `cycle` with its body and poster (if any) and the row, in one
    /// transaction (grouped with other sessions' writes), if no other replica wrote the session
    /// since this engine's revision; returns once it has committed.
    async fn persist(
        &self,
        measurement: Option<(u64, EncodedMeasurement, String)>,
        row: SessionProgress,
    ) -> Result<Advanced, JobError> {
        let replica = self.store.replica_id().await?;
        let (revision, held_token) = {
            let view = self.view.borrow();
            let record = &view.record;
            let held = record.lease_replica == Some(replica);
            (record.revision, if held { record.lease_token } else { 0 })
        };
        let write = ProgressWrite {
            session_id: self.session_id,
            measurement,
            progress: row,
            revision,
            replica,
            held_token,
        };
        self.store
            .commit_progress(write)
            .await?
            .ok_or_else(|| JobError::Internal(format!("session {} vanished", self.session_id)))
    }

    fn publish(
        &self,
        row: &SessionProgress,
        advanced: Advanced,
        progress: Arc<Progress>,
        pending: Option<Arc<crate::session::CycleRequest>>,
    ) {
        let mut record = self.view.borrow().record.clone();
        record.state = row.state;
        record.stop_reason = row.stop_reason;
        record.cycles_used = row.cycles_used;
        record.nominal_cycle_time_s = row.nominal_cycle_time_s;
        record.best_cycle_time_s = row.best_cycle_time_s;
        record.updated_at = advanced.updated_at;
        record.revision = advanced.revision;
        record.lease_replica = self.store.known_replica_id();
        record.lease_token = advanced.lease_token;
        self.view.send_replace(Arc::new(SessionView {
            record,
            progress,
            pending,
        }));
        self.store.note_change();
    }

    /// Brings the engine up to the session as stored, if another replica wrote it since this
    /// engine's revision: records the measurements it added, takes the state it set.
    async fn refresh(&mut self) -> Result<(), JobError> {
        let (revision, after) = {
            let view = self.view.borrow();
            let after = self.engine.as_ref().map_or(0, Engine::cycles_used);
            (view.record.revision, after)
        };
        let session_id = self.session_id;
        let (record, log) = {
            let mut conn = self.store.read().await?;
            // The revision alone first: most often no other replica wrote the session.
            if sessions::revision_of(&mut conn, session_id).await? == Some(revision) {
                return Ok(());
            }
            let record = sessions::get(&mut conn, session_id)
                .await?
                .ok_or(JobError::SessionNotFound(session_id))?;
            if record.revision == revision {
                return Ok(());
            }
            // Up to the row's own count: a measurement committed after the row was read
            // belongs to a later revision.
            let log =
                sessions::measurements_after(&mut conn, session_id, after, record.cycles_used)
                    .await?;
            (record, log)
        };
        let Some(mut engine) = self.engine.take() else {
            return Err(JobError::Internal(format!(
                "session {session_id} has no engine"
            )));
        };
        let joined = tokio::task::spawn_blocking(move || {
            let recorded = record_log(session_id, &mut engine, &log);
            (engine, recorded)
        })
        .await;
        match joined {
            Ok((engine, Ok(()))) if engine.cycles_used() == record.cycles_used => {
                self.engine = Some(engine);
            }
            _ => {
                // The engine is beyond repair: back to what the log says, from the start.
                self.reload().await;
                return match &self.engine {
                    Some(_) => Ok(()),
                    None => Err(JobError::Internal(format!(
                        "session {session_id} cannot be caught up"
                    ))),
                };
            }
        }
        let engine = self.engine.as_ref().expect("just put back");
        // A session another replica cancelled hands out nothing more, as one cancelled here.
        let pending = match record.state {
            SessionLifecycle::Cancelled => None,
            _ => engine.pending().cloned().map(Arc::new),
        };
        let view = SessionView {
            progress: Arc::new(Progress::of(engine, record.state)),
            pending,
            record,
        };
        self.view.send_replace(Arc::new(view));
        self.store.note_change();
        Ok(())
    }

    /// Rebuilds the engine from the stored log; on failure the actor stops, and the next
    /// request loads the session again.
    async fn reload(&mut self) {
        let loaded = async {
            let parts = load_parts(&self.store, self.session_id).await?;
            let record = parts.record.clone();
            let engine = tokio::task::spawn_blocking(move || replay(&parts))
                .await
                .map_err(|err| JobError::Internal(format!("replay failed: {err}")))??;
            Ok::<_, JobError>((engine, record))
        }
        .await;
        match loaded {
            Ok((engine, record)) => {
                let view = SessionView {
                    progress: Arc::new(Progress::of(&engine, record.state)),
                    pending: engine.pending().cloned().map(Arc::new),
                    record,
                };
                self.view.send_replace(Arc::new(view));
                self.store.note_change();
                self.engine = Some(engine);
            }
            Err(err) => {
                tracing::error!(session_id = self.session_id, %err, "session cannot be reloaded");
                self.engine = None;
            }
        }
    }
}

/// The state `action` takes a session in `state` to; `None` when it is already there.
pub(crate) fn control_target(
    session_id: i64,
    action: Control,
    state: SessionLifecycle,
) -> Result<Option<SessionLifecycle>, JobError> {
    use SessionLifecycle::{Cancelled, Paused, Running};
    match (action, state) {
        (Control::Pause, Running) => Ok(Some(Paused)),
        (Control::Resume, Paused) => Ok(Some(Running)),
        (Control::Cancel, Running | Paused) => Ok(Some(Cancelled)),
        (Control::Pause, Paused) | (Control::Resume, Running) | (Control::Cancel, Cancelled) => {
            Ok(None)
        }
        (action, state) => Err(JobError::Conflict {
            detail: format!(
                "session {session_id} has ended ({}); {} applies to running or paused sessions",
                state.as_str(),
                action.as_str()
            ),
            field: None,
            pending_cycle: None,
        }),
    }
}

/// A measurement for a session that does not move: a re-post of a recorded cycle (the same
/// outcome, or a conflict), or any post to an ended or cancelled session.
pub(crate) fn record_without_moving(
    session_id: i64,
    engine: &mut Engine,
    state: SessionLifecycle,
    measurement: &Measurement,
) -> Result<RecordOutcome, JobError> {
    let cycle = measurement.cycle();
    if state == SessionLifecycle::Cancelled && !engine.is_recorded(cycle) {
        return Err(JobError::Conflict {
            detail: format!(
                "cycle {cycle} refused: session {session_id} was cancelled after {} cycles",
                engine.cycles_used()
            ),
            field: Some("cycle".to_owned()),
            pending_cycle: None,
        });
    }
    // The engine answers a recorded cycle from its log and refuses any other once it has ended.
    engine
        .record(measurement)
        .map_err(JobError::from_measurement)
}
