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
async fn commit_group(
    writer: &Pools,
    group: &[(ProgressWrite, Reply)],
    waits: &Histogram,
) -> Vec<Outcome> {
    let start = Instant::now();
    let begun = writer.begin_write().await;
    waits.observe(start.elapsed().as_secs_f64());
    let mut tx = match begun {
        Ok(tx) => tx,
        Err(err) => return group.iter().map(|_| Err(shared(&err))).collect(),
    };
    let mut outcomes = Vec::with_capacity(group.len());
    for (write, _) in group {
        match one(&mut tx, write).await {
            Ok(outcome) => outcomes.push(outcome),
            // A savepoint that cannot be set, released or rolled back to leaves the transaction
            // in doubt: on PostgreSQL it is aborted, and its commit would roll back while
            // answering success. Nothing of the group is acknowledged; the transaction is
            // dropped, which rolls it back.
            Err(err) => {
                tracing::error!(%err, writes = group.len(), "group commit abandoned");
                return group.iter().map(|_| Err(shared(&err))).collect();
            }
        }
    }
    match tx.commit().await {
        Ok(()) => outcomes,
        Err(err) => {
            tracing::error!(%err, writes = group.len(), "group commit failed");
            group.iter().map(|_| Err(shared(&err))).collect()
        }
    }
}

/// One write inside its savepoint, rolled back alone when it fails: its outcome, or the error
/// of the savepoint's own statements, which dooms the whole group.
async fn one(tx: &mut Transaction, write: &ProgressWrite) -> Result<Outcome, sqlx::Error> {
    // The same statements on both engines; on PostgreSQL a failed statement aborts the
    // transaction until the rollback to the savepoint, which this does before anything else.
    on!(tx, c => sqlx::query("savepoint progress").execute(c).await.map(drop))?;
    let outcome = async {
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
                None if write.measurement.is_some() => {
                    Err(StoreError::Writer(format!("session {session_id} vanished")))
                }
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
    .await;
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

/// A copy of an error that several requesters share.
fn shared(err: &sqlx::Error) -> StoreError {
    StoreError::Writer(err.to_string())
}
