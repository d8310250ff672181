//! Group commit of session progress: one task takes the writes of every session's actor from a
//! queue and commits each group of them in one transaction on the write connection.
//!
//! While a transaction commits, the next writes queue up; the task then takes all of them, up to
//! [`MAX_GROUP`], into the next transaction. Each write runs inside a savepoint, so that one
//! refused write (its session vanished, a constraint) is rolled back alone and the others still
//! commit. Each requester is answered after the commit, never before: an acknowledged
//! measurement is in the database, whatever happens to the process afterwards.

use std::time::Instant;

use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::histogram::Histogram;
use tokio::sync::{mpsc, oneshot};

use super::Pools;
use super::StoreError;
use super::db::{Transaction, on};
use super::sessions::{self, Advanced, EncodedMeasurement, SessionProgress};

/// Most writes committed in one transaction.
pub const MAX_GROUP: usize = 256;

/// Writes waiting for the writer beyond this number make their senders wait.
const QUEUE: usize = 4096;

/// What a measurement or an operator's command made of a session.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgressWrite {
    /// Key of the session.
    pub session_id: i64,
    /// The measurement to append, if any: its cycle number, its stored form and the name of the
    /// token that posted it.
    pub measurement: Option<(u64, EncodedMeasurement, String)>,
    /// The session's row after it.
    pub progress: SessionProgress,
    /// The session's revision the write starts from: it commits only if the row still has it.
    pub revision: i64,
    /// The replica writing, which holds the session's lease afterwards.
    pub replica: i64,
    /// The lease token the writing replica holds now, 0 if none: a different token after the
    /// write is a lease granted, and logged.
    pub held_token: i64,
}

type Outcome = Result<Option<Advanced>, StoreError>;
type Reply = oneshot::Sender<Outcome>;

/// The sending side of the writer task's queue.
#[derive(Debug, Clone)]
pub(super) struct Queue {
    sender: mpsc::Sender<(ProgressWrite, Reply)>,
}

impl Queue {
    /// Starts the writer task on the write connection of `writer`; `waits` gets its waits for
    /// that connection [s], `takeovers` the leases it takes from other replicas.
    pub(super) fn spawn(writer: Pools, waits: Histogram, takeovers: Counter) -> Self {
        let (sender, receiver) = mpsc::channel(QUEUE);
        tokio::spawn(run(writer, receiver, waits, takeovers));
        Self { sender }
    }

    /// Queues `write` and waits for its transaction to commit: the session's new state, `None`
    /// if it vanished, [`StoreError::Stale`] if another replica wrote it since its revision.
    pub(super) async fn submit(&self, write: ProgressWrite) -> Outcome {
        let (reply, answer) = oneshot::channel();
        let closed = || StoreError::Writer("the database writer has stopped".to_owned());
        self.sender
            .send((write, reply))
            .await
            .map_err(|_| closed())?;
        answer.await.map_err(|_| closed())?
    }
}

async fn run(
    writer: Pools,
    mut receiver: mpsc::Receiver<(ProgressWrite, Reply)>,
    waits: Histogram,
    takeovers: Counter,
) {
    let mut group = Vec::with_capacity(MAX_GROUP);
    while receiver.recv_many(&mut group, MAX_GROUP).await > 0 {
        let outcomes = commit_group(&writer, &group, &waits).await;
        for ((write, reply), outcome) in group.drain(..).zip(outcomes) {
            if let Ok(Some(advanced)) = &outcome
                && advanced.lease_token != write.held_token
                && advanced.lease_token > 1
            {
                takeovers.inc();
            }
            let _ = reply.send(outcome);
        }
    }
}

/// Runs every write of `group` in one transaction; the outcome of each, in order. A failed
/// commit fails them all.
///
/// The writes first run one after the other without savepoints: a write that changes nothing
/// (a stale revision, a vanished session) needs none, and a savepoint and its release are two
/// more round trips to the database per write. Only if a statement fails halfway through a
/// write is that transaction rolled back and the group run again with a savepoint per write,
/// so that the failing write is rolled back alone.
async fn commit_group(
    writer: &Pools,
    group: &[(ProgressWrite, Reply)],
    waits: &Histogram,
) -> Vec<Outcome> {
    match run_group(writer, group, waits, Isolation::Plain).await {
        Some(outcomes) => outcomes,
        None => run_group(writer, group, waits, Isolation::Savepoint)
            .await
            .unwrap_or_else(|| {
                // With savepoints every write has its outcome: not reached.
                let lost = || StoreError::Writer("the group could not be written".to_owned());
                group.iter().map(|_| Err(lost())).collect()
            }),
    }
}

/// How the writes of a group are kept apart inside its transaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Isolation {
    /// One after the other; a write that fails halfway abandons the transaction.
    Plain,
    /// Each inside its own savepoint, rolled back alone when it fails.
    Savepoint,
}

/// The group's transaction with `isolation`: the outcome of each write, or `None` when a
/// write failed halfway through without a savepoint (the transaction is rolled back).
async fn run_group(
    writer: &Pools,
    group: &[(ProgressWrite, Reply)],
    waits: &Histogram,
    isolation: Isolation,
) -> Option<Vec<Outcome>> {
    let start = Instant::now();
    let begun = writer.begin_write().await;
    waits.observe(start.elapsed().as_secs_f64());
    let mut tx = match begun {
        Ok(tx) => tx,
        Err(err) => return Some(group.iter().map(|_| Err(shared(&err))).collect()),
    };
    let mut outcomes = Vec::with_capacity(group.len());
    for (write, _) in group {
        let outcome = match isolation {
            Isolation::Plain => {
                let outcome = apply(&mut tx, write).await;
                if !changes_nothing_or_all(&outcome) {
                    tracing::debug!(
                        session_id = write.session_id,
                        "group commit isolates its writes"
                    );
                    if let Err(err) = tx.rollback().await {
                        tracing::error!(%err, "group rollback failed");
                    }
                    return None;
                }
                outcome
            }
            Isolation::Savepoint => match one(&mut tx, write).await {
                Ok(outcome) => outcome,
                // A savepoint that cannot be set, released or rolled back to leaves the
                // transaction in doubt: on PostgreSQL it is aborted, and its commit would roll
                // back while answering success. Nothing of the group is acknowledged; the
                // transaction is dropped, which rolls it back.
                Err(err) => {
                    tracing::error!(%err, writes = group.len(), "group commit abandoned");
                    return Some(group.iter().map(|_| Err(shared(&err))).collect());
                }
            },
        };
        outcomes.push(outcome);
    }
    Some(match tx.commit().await {
        Ok(()) => outcomes,
        Err(err) => {
            tracing::error!(%err, writes = group.len(), "group commit failed");
            group.iter().map(|_| Err(shared(&err))).collect()
        }
    })
}

/// Whether a write's outcome leaves the transaction as the write found it or with all of the
/// write applied: a success, a stale revision or a vanished session (found before anything
/// is written), not a statement that failed halfway.
fn changes_nothing_or_all(outcome: &Outcome) -> bool {
    matches!(
        outcome,
        Ok(_) | Err(StoreError::Stale { .. }) | Err(StoreError::Vanished { .. })
    )
}

/// One write inside its savepoint, rolled back alone when it fails: its outcome, or the error
/// of the savepoint's own statements, which dooms the whole group.
async fn one(tx: &mut Transaction, write: &ProgressWrite) -> Result<Outcome, sqlx::Error> {
    // The same statements on both engines; on PostgreSQL a failed statement aborts the
    // transaction until the rollback to the savepoint, which this does before anything else.
    on!(tx, c => sqlx::query("savepoint progress").execute(c).await.map(drop))?;
    let outcome = apply(tx, write).await;
    let end = match outcome {
        Ok(_) => "release progress",
        Err(_) => "rollback to progress",
    };
    on!(tx, c => sqlx::query(end).execute(c).await.map(drop))?;
    if outcome.is_err() {
        on!(tx, c => sqlx::query("release progress").execute(c).await.map(drop))?;
    }
    Ok(outcome)
}

/// The statements of one write: the session's row advanced if its revision is still the
/// write's, the lease granted, the measurement appended.
async fn apply(tx: &mut Transaction, write: &ProgressWrite) -> Outcome {
    let session_id = write.session_id;
    let advanced = sessions::advance(
        tx,
        session_id,
        &write.progress,
        write.revision,
        write.replica,
    )
    .await?;
    let Some(advanced) = advanced else {
        return match sessions::revision_of(tx, session_id).await? {
            Some(revision) => Err(StoreError::Stale {
                session_id,
                revision,
            }),
            // No row to update: the measurement goes too.
            None if write.measurement.is_some() => Err(StoreError::Vanished { session_id }),
            None => Ok(None),
        };
    };
    if advanced.lease_token != write.held_token {
        sessions::grant(tx, session_id, advanced.lease_token, write.replica).await?;
    }
    if let Some((cycle, body, posted_by)) = &write.measurement {
        sessions::insert_measurement(
            tx,
            session_id,
            *cycle,
            body,
            posted_by,
            advanced.lease_token,
        )
        .await?;
    }
    if let Transaction::Postgres(tx) = tx {
        // Wakes the other replicas' followers of the session, at the commit.
        sqlx::query("select pg_notify($1, $2)")
            .bind(super::SESSION_CHANNEL)
            .bind(format!("{}:{session_id}", write.replica))
            .execute(&mut **tx)
            .await?;
    }
    Ok(Some(advanced))
}

/// A copy of an error that several requesters share.
fn shared(err: &sqlx::Error) -> StoreError {
    StoreError::Writer(err.to_string())
}
