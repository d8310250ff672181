//! Repository of optimization sessions (table `session`) and of the measurements their cells
//! posted (table `measurement`).
//!
//! The measurements are the source of truth: a session's optimizer state is the replay of its
//! measurements, in cycle order, through [`crate::session::Engine`], against the cell and task
//! frozen at the start. The other columns of `session` (state, counts, cycle times, the final
//! view) are written in the same transaction as the measurement they follow from, so that
//! listings need no replay.

use super::db::{Conn, Sql, StoreRow, on};
use super::{StoreError, from_column, rows, to_column};
use crate::cell::{CellSpec, TaskSpec};
use crate::session::{SessionSpec, StopReason};
use serde::{Deserialize, Serialize};

/// Where a session is, as operators and dashboards see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SessionLifecycle {
    /// Waiting for the measurement of the pending cycle.
    Running,
    /// Held by an operator: no new cycle is handed out until resumed.
    Paused,
    /// The optimizer converged; the result is final.
    Converged,
    /// The stop rule ended the session before convergence (cycle budget...).
    Stopped,
    /// The session could not go on (no feasible start, too many aborted cycles...).
    Failed,
    /// Ended by an operator; the result is the best feasible cycle measured until then.
    Cancelled,
}

impl SessionLifecycle {
    /// Every state, in the order of the lifecycle.
    pub const ALL: [Self; 6] = [
        Self::Running,
        Self::Paused,
        Self::Converged,
        Self::Stopped,
        Self::Failed,
        Self::Cancelled,
    ];

    /// The name stored and shown (`running`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Paused => "paused",
            Self::Converged => "converged",
            Self::Stopped => "stopped",
            Self::Failed => "failed",
            Self::Cancelled => "cancelled",
        }
    }

    /// The state named `name`, if any.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|state| state.as_str() == name)
    }

    /// Whether the session may still run cycles (running or paused).
    pub fn is_active(self) -> bool {
        matches!(self, Self::Running | Self::Paused)
    }
}

/// A stored session, without its frozen cell and task.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionRecord {
    /// Key of the session.
    pub session_id: i64,
    /// Key of the cell it runs on.
    pub cell_id: i64,
    /// Key of the task it optimizes.
    pub task_id: i64,
    /// Its settings.
    pub spec: SessionSpec,
    /// Where it is.
    pub state: SessionLifecycle,
    /// Why the optimizer ended, once it has.
    pub stop_reason: Option<StopReason>,
    /// Cycles measured, aborted ones included.
    pub cycles_used: u64,
    /// Measured cycle time of the nominal settings [s].
    pub nominal_cycle_time_s: Option<f64>,
    /// Best cycle time measured within the temperature limits [s].
    pub best_cycle_time_s: Option<f64>,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last measurement or change of state, UTC, RFC 3339.
    pub updated_at: String,
    /// Writes of its progress so far; a write commits only from the revision it started from.
    pub revision: i64,
    /// The replica holding its lease, if any replica has written it since replicas came.
    pub lease_replica: Option<i64>,
    /// Fencing token of that lease (0 before any).
    pub lease_token: i64,
}

/// What a measurement changed in a session's row, all from the replay.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionProgress {
    /// State after the measurement.
    pub state: SessionLifecycle,
    /// Why the optimizer ended, once it has.
    pub stop_reason: Option<StopReason>,
    /// Cycles measured, aborted ones included.
    pub cycles_used: u64,
    /// Measured cycle time of the nominal settings [s].
    pub nominal_cycle_time_s: Option<f64>,
    /// Best cycle time measured within the temperature limits [s].
    pub best_cycle_time_s: Option<f64>,
    /// Status, history and result as JSON once the session has ended, else `None`.
    pub final_view: Option<String>,
}

/// How a measurement is stored.
#[derive(Debug, Clone, PartialEq)]
pub enum StoredBody {
    /// Its JSON text as posted (measurements stored before the values were).
    Json(String),
    /// Its values, as [`super::encoding::encode`] writes them.
    Values(Vec<u8>),
}

impl StoredBody {
    /// The measurement it holds.
    pub fn measurement(&self) -> Result<crate::session::Measurement, String> {
        match self {
            Self::Json(text) => {
                crate::session::Measurement::from_json(text.as_bytes()).map_err(|err| err.detail)
            }
            Self::Values(bytes) => super::encoding::decode(bytes).map_err(|err| err.to_string()),
        }
    }
}

/// A stored measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredMeasurement {
    /// Cycle number k it answers.
    pub cycle: u64,
    /// The measurement.
    pub body: StoredBody,
    /// Time it was stored, UTC, RFC 3339.
    pub created_at: String,
}

/// The columns of a [`SessionRecord`], as a literal for `concat!`.
macro_rules! columns {
    () => {
        "session_id, cell_id, task_id, spec, state, stop_reason, cycles_used, \
         nominal_cycle_time_s, best_cycle_time_s, created_at, updated_at, revision, \
         lease_replica, lease_token"
    };
}

fn record(row: &impl StoreRow) -> Result<SessionRecord, StoreError> {
    let session_id: i64 = row.try_get("session_id")?;
    let corrupt = |reason: String| StoreError::Corrupt {
        table: "session",
        id: session_id,
        reason,
    };
    let state: String = row.try_get("state")?;
    let state = SessionLifecycle::parse(&state)
        .ok_or_else(|| corrupt(format!("column state: unknown state {state:?}")))?;
    let stop_reason: Option<String> = row.try_get("stop_reason")?;
    let stop_reason = stop_reason
        .map(|reason| {
            serde_json::from_value(serde_json::Value::String(reason))
                .map_err(|err| corrupt(format!("column stop_reason: {err}")))
        })
        .transpose()?;
    let cycles_used: i64 = row.try_get("cycles_used")?;
    Ok(SessionRecord {
        session_id,
        cell_id: row.try_get("cell_id")?,
        task_id: row.try_get("task_id")?,
        spec: from_column("session", session_id, "spec", row.try_get("spec")?)?,
        state,
        stop_reason,
        cycles_used: u64::try_from(cycles_used)
            .map_err(|_| corrupt(format!("column cycles_used: {cycles_used} < 0")))?,
        nominal_cycle_time_s: row.try_get("nominal_cycle_time_s")?,
        best_cycle_time_s: row.try_get("best_cycle_time_s")?,
        created_at: row.try_get("created_at")?,
        updated_at: row.try_get("updated_at")?,
        revision: row.try_get("revision")?,
        lease_replica: row.try_get("lease_replica")?,
        lease_token: row.try_get("lease_token")?,
    })
}

/// The `session_id` column of `row`.
fn session_id(row: &impl StoreRow) -> Result<i64, StoreError> {
    Ok(row.try_get("session_id")?)
}

fn stop_reason_column(reason: Option<StopReason>) -> Result<Option<String>, StoreError> {
    reason
        .map(|reason| match serde_json::to_value(reason) {
            Ok(serde_json::Value::String(name)) => Ok(name),
            other => Err(StoreError::Encode(format!(
                "stop reason {reason:?} is not a name: {other:?}"
            ))),
        })
        .transpose()
}

/// Stores a new running session of `task_id` on `cell_id`, with the cell and task as they are
/// now, its lease granted to `replica` (token 1); fails if the cell already has an active
/// session (unique index).
pub async fn insert(
    conn: &mut impl Conn,
    replica: i64,
    cell_id: i64,
    task_id: i64,
    spec: &SessionSpec,
    frozen: (&CellSpec, &TaskSpec),
) -> Result<SessionRecord, StoreError> {
    let (spec, cell, task) = (to_column(spec)?, to_column(frozen.0)?, to_column(frozen.1)?);
    let record = on!(conn, c => {
        let query = sqlx::query(concat!(
            "insert into session (cell_id, task_id, spec, cell_snapshot, task_snapshot, \
             lease_replica, lease_token) values ($1, $2, $3, $4, $5, $6, 1) returning ",
            columns!()
        ))
        .bind(cell_id)
        .bind(task_id)
        .bind(&spec)
        .bind(&cell)
        .bind(&task)
        .bind(replica);
        rows::one(c, query, record).await?
    });
    grant(conn, record.session_id, 1, replica).await?;
    Ok(record)
}

/// Logs that the lease token `token` of the session `session_id` went to `replica`.
pub async fn grant(
    conn: &mut impl Conn,
    session_id: i64,
    token: i64,
    replica: i64,
) -> Result<(), StoreError> {
    on!(conn, c => {
        sqlx::query("insert into session_lease (session_id, token, replica_id) values ($1, $2, $3)")
            .bind(session_id)
            .bind(token)
            .bind(replica)
            .execute(c)
            .await?;
    });
    Ok(())
}

/// A lease of a session granted to a replica.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LeaseGrant {
    /// Fencing token, from 1, one more for each grant.
    pub token: i64,
    /// The replica it went to.
    pub replica_id: i64,
    /// When, UTC, RFC 3339.
    pub granted_at: String,
}

/// Every lease of the session `session_id` granted so far, in token order.
pub async fn lease_log(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Vec<LeaseGrant>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(
            "select token, replica_id, granted_at from session_lease where session_id = $1 \
             order by token",
        )
        .bind(session_id);
        rows::all(c, query, |row| {
            Ok(LeaseGrant {
                token: row.try_get("token")?,
                replica_id: row.try_get("replica_id")?,
                granted_at: row.try_get("granted_at")?,
            })
        })
        .await
    })
}

/// The lease token each measurement of the session `session_id` was stored under, in cycle
/// order (`None` for measurements stored before replicas).
pub async fn measurement_leases(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Vec<(u64, Option<i64>)>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(
            "select cycle, lease_token from measurement where session_id = $1 order by cycle",
        )
        .bind(session_id);
        rows::all(c, query, |row| Ok((cycle_of(row, session_id)?, row.try_get("lease_token")?)))
            .await
    })
}

/// Registers a replica of the service, running on `host` as process `pid`; returns its key.
pub async fn register_replica(
    conn: &mut impl Conn,
    host: &str,
    pid: u32,
) -> Result<i64, StoreError> {
    Ok(on!(conn, c => {
        sqlx::query_scalar("insert into replica (host, pid) values ($1, $2) returning replica_id")
            .bind(host)
            .bind(i64::from(pid))
            .fetch_one(c)
            .await?
    }))
}

/// The revision of the session `session_id`, or `None` if there is no such session.
pub async fn revision_of(conn: &mut impl Conn, session_id: i64) -> Result<Option<i64>, StoreError> {
    Ok(on!(conn, c => {
        sqlx::query_scalar("select revision from session where session_id = $1")
            .bind(session_id)
            .fetch_optional(c)
            .await?
    }))
}

/// The session `session_id`, if it exists.
pub async fn get(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Option<SessionRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from session where session_id = $1"
        ))
        .bind(session_id);
        rows::optional(c, query, record).await
    })
}

/// Which sessions a listing shows.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SessionFilter {
    /// Only the sessions of this cell.
    pub cell_id: Option<i64>,
    /// Only the sessions in this state.
    pub state: Option<SessionLifecycle>,
    /// Only the sessions of cells whose name contains this, ignoring ASCII case.
    pub cell_name_contains: Option<String>,
}

/// At most `limit` sessions with a key above `after`, oldest first, that pass `filter`.
pub async fn list(
    conn: &mut impl Conn,
    filter: &SessionFilter,
    after: i64,
    limit: u32,
) -> Result<Vec<SessionRecord>, StoreError> {
    static LIST: Sql = Sql::new(concat!(
        "select ",
        columns!(),
        " from session where ($1 is null or cell_id = $1) and ($2 is null or state = $2) \
         and ($3 is null or cell_id in \
              (select cell_id from cell where {instr}({lower name}, {lower $3}) > 0)) \
         and session_id > $4 order by session_id limit $5"
    ));
    let sql = LIST.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(filter.cell_id)
            .bind(filter.state.map(SessionLifecycle::as_str))
            .bind(filter.cell_name_contains.as_deref())
            .bind(after)
            .bind(i64::from(limit));
        rows::all(c, query, record).await
    })
}

/// Which cells the fleet shows.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FleetFilter {
    /// Only this cell.
    pub cell_id: Option<i64>,
    /// Only the cells whose latest session is in this state.
    pub state: Option<SessionLifecycle>,
    /// Only the cells whose name contains this, ignoring ASCII case.
    pub name_contains: Option<String>,
}

/// A cell of the fleet and the key of its latest session, if any.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FleetRow {
    /// Key of the cell.
    pub cell_id: i64,
    /// Its name.
    pub name: String,
    /// Its latest session (its active one, when it has one).
    pub session_id: Option<i64>,
}

/// Every cell that passes `filter`'s cell and name, in key order, each with the key of its
/// latest session: one query, however many cells, so that the fleet can be sorted and counted
/// as a whole. The state of `filter` is the caller's to apply, to the sessions it shows.
///
/// Only the cell table and an index of the session table are read: an active session's row
/// is fresher in its view in memory, and an ended one never changes, so that its row is read
/// once ([`ended_in_fleet`]) and kept by the caller.
pub async fn fleet(
    conn: &mut impl Conn,
    filter: &FleetFilter,
) -> Result<Vec<FleetRow>, StoreError> {
    static FLEET: Sql = Sql::new(
        "select cell.cell_id, cell.name, \
         (select max(session_id) from session where session.cell_id = cell.cell_id) \
             as latest_id \
         from cell where ($1 is null or cell.cell_id = $1) \
         and ($2 is null or {instr}({lower cell.name}, {lower $2}) > 0) \
         order by cell.cell_id",
    );
    let sql = FLEET.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(filter.cell_id)
            .bind(filter.name_contains.as_deref());
        rows::all(c, query, |row| {
            Ok(FleetRow {
                cell_id: row.try_get("cell_id")?,
                name: row.try_get("name")?,
                session_id: row.try_get("latest_id")?,
            })
        })
        .await
    })
}

/// The sessions `session_ids` that have ended, each with the status part of its final view
/// (JSON) if stored: the fleet needs no more of the view, and its history can be long. Active
/// ones and unknown keys are left out.
pub async fn ended_in_fleet(
    conn: &mut impl Conn,
    session_ids: &[i64],
) -> Result<Vec<(SessionRecord, Option<String>)>, StoreError> {
    static ENDED: Sql = Sql::new(concat!(
        "select ",
        columns!(),
        ", {status_json final_view} as final_status from session \
         where session_id in {keys $1} and state not in ('running', 'paused')"
    ));
    let keys = serde_json::to_string(session_ids)
        .map_err(|err| StoreError::Encode(format!("session keys: {err}")))?;
    let sql = ENDED.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql).bind(keys.as_str());
        rows::all(c, query, |row| Ok((record(row)?, row.try_get("final_status")?))).await
    })
}

/// The latest session of every cell that has one, in cell order: its active session when it
/// has one (a cell runs one at a time, and it is always its latest).
pub async fn latest_per_cell(conn: &mut impl Conn) -> Result<Vec<SessionRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from session where session_id in \
             (select max(session_id) from session group by cell_id) order by cell_id"
        ));
        rows::all(c, query, record).await
    })
}

/// How many sessions are in each state, every state listed (0 for none).
pub async fn count_by_state(
    conn: &mut impl Conn,
) -> Result<Vec<(SessionLifecycle, i64)>, StoreError> {
    let counted: Vec<(String, i64)> = on!(conn, c => {
        sqlx::query_as("select state, count(*) from session group by state")
            .fetch_all(c)
            .await?
    });
    Ok(SessionLifecycle::ALL
        .into_iter()
        .map(|state| {
            let count = counted
                .iter()
                .find(|(name, _)| name == state.as_str())
                .map_or(0, |(_, count)| *count);
            (state, count)
        })
        .collect())
}

/// Keys of the running and paused sessions, oldest first: those to recover at start-up.
pub async fn active_ids(conn: &mut impl Conn) -> Result<Vec<i64>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(
            "select session_id from session where state in ('running', 'paused') \
             order by session_id",
        );
        rows::all(c, query, session_id).await
    })
}

/// The running or paused session of the cell `cell_id`, if it has one.
pub async fn active_on_cell(
    conn: &mut impl Conn,
    cell_id: i64,
) -> Result<Option<SessionRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from session where cell_id = $1 and state in ('running', 'paused')"
        ))
        .bind(cell_id);
        rows::optional(c, query, record).await
    })
}

/// Keys of the sessions of the task `task_id` of the cell `cell_id`, oldest first.
pub async fn ids_of_task(
    conn: &mut impl Conn,
    cell_id: i64,
    task_id: i64,
) -> Result<Vec<i64>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(
            "select session_id from session where cell_id = $1 and task_id = $2 \
             order by session_id",
        )
        .bind(cell_id)
        .bind(task_id);
        rows::all(c, query, session_id).await
    })
}

/// The cell and the task of the session `session_id` as they were at its start.
pub async fn frozen(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Option<(CellSpec, TaskSpec)>, StoreError> {
    on!(conn, c => {
        let query =
            sqlx::query("select cell_snapshot, task_snapshot from session where session_id = $1")
                .bind(session_id);
        rows::optional(c, query, |row| {
            Ok((
                from_column(
                    "session",
                    session_id,
                    "cell_snapshot",
                    row.try_get("cell_snapshot")?,
                )?,
                from_column(
                    "session",
                    session_id,
                    "task_snapshot",
                    row.try_get("task_snapshot")?,
                )?,
            ))
        })
        .await
    })
}

/// The status, history and result of an ended session as stored at its end, as JSON.
pub async fn final_view(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Option<String>, StoreError> {
    // No session and a session not ended (null column) both answer `None`.
    let view = on!(conn, c => {
        let query =
            sqlx::query("select final_view from session where session_id = $1").bind(session_id);
        rows::optional(c, query, |row| Ok(row.try_get::<Option<String>>("final_view")?)).await?
    });
    Ok(view.flatten())
}

/// The measurements of the session `session_id`, in cycle order.
pub async fn measurements(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Vec<StoredMeasurement>, StoreError> {
    measurements_after(conn, session_id, 0, u64::MAX).await
}

/// The measurements of the session `session_id` after its cycle `after`, up to its cycle
/// `through`, in cycle order.
pub async fn measurements_after(
    conn: &mut impl Conn,
    session_id: i64,
    after: u64,
    through: u64,
) -> Result<Vec<StoredMeasurement>, StoreError> {
    let after = i64::try_from(after).unwrap_or(i64::MAX);
    let through = i64::try_from(through).unwrap_or(i64::MAX);
    on!(conn, c => {
        let query = sqlx::query(
            "select cycle, body, data, created_at from measurement where session_id = $1 \
             and cycle > $2 and cycle <= $3 order by cycle",
        )
        .bind(session_id)
        .bind(after)
        .bind(through);
        rows::all(c, query, |row| measurement(row, session_id)).await
    })
}

/// A row of `measurements`, of the session `session_id`.
fn measurement(row: &impl StoreRow, session_id: i64) -> Result<StoredMeasurement, StoreError> {
    let cycle = cycle_of(row, session_id)?;
    let data: Option<Vec<u8>> = row.try_get("data")?;
    let body = match data {
        Some(bytes) => StoredBody::Values(bytes),
        None => StoredBody::Json(row.try_get::<Option<String>>("body")?.ok_or_else(|| {
            StoreError::Corrupt {
                table: "measurement",
                id: session_id,
                reason: format!("cycle {cycle} has neither values nor a body"),
            }
        })?),
    };
    Ok(StoredMeasurement {
        cycle,
        body,
        created_at: row.try_get("created_at")?,
    })
}

/// The cycle number of a measurement row of the session `session_id`.
fn cycle_of(row: &impl StoreRow, session_id: i64) -> Result<u64, StoreError> {
    let cycle: i64 = row.try_get("cycle")?;
    u64::try_from(cycle).map_err(|_| StoreError::Corrupt {
        table: "measurement",
        id: session_id,
        reason: format!("cycle {cycle} < 0"),
    })
}

/// Stores the measurement of cycle `cycle` of the session `session_id`: its values as
/// [`super::encoding::encode`] wrote them, their fingerprint, the name of the token that
/// posted it and the lease token it was written under.
pub async fn insert_measurement(
    conn: &mut impl Conn,
    session_id: i64,
    cycle: u64,
    values: &EncodedMeasurement,
    posted_by: &str,
    lease_token: i64,
) -> Result<(), StoreError> {
    let cycle = i64::try_from(cycle)
        .map_err(|_| StoreError::Encode(format!("cycle {cycle} exceeds the storable range")))?;
    on!(conn, c => {
        sqlx::query(
            "insert into measurement (session_id, cycle, data, digest, posted_by, lease_token) \
             values ($1, $2, $3, $4, $5, $6)",
        )
        .bind(session_id)
        .bind(cycle)
        .bind(&values.data[..])
        // The fingerprint's bits, as both engines' integers are signed.
        .bind(values.digest as i64)
        .bind(posted_by)
        .bind(lease_token)
        .execute(c)
        .await?;
    });
    Ok(())
}

/// A measurement ready to store.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EncodedMeasurement {
    /// Its values, as [`super::encoding::encode`] writes them.
    pub data: Vec<u8>,
    /// Their 64-bit fingerprint, as the engine compares re-posts.
    pub digest: u64,
}

impl EncodedMeasurement {
    /// The stored form of `measurement`.
    pub fn of(measurement: &crate::session::Measurement) -> Self {
        Self {
            data: super::encoding::encode(measurement),
            digest: crate::session::measurement::fingerprint(measurement),
        }
    }
}

/// Who posted a stored measurement, and when.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct MeasurementOrigin {
    /// Cycle number k it answers.
    pub cycle: u64,
    /// Name of the token that posted it, `anonymous` for a loopback post without a token;
    /// `None` for measurements stored before access control.
    pub posted_by: Option<String>,
    /// Time it was stored, UTC, RFC 3339.
    pub received_at: String,
}

/// Who posted each measurement of the session `session_id`, in cycle order.
pub async fn measurement_origins(
    conn: &mut impl Conn,
    session_id: i64,
) -> Result<Vec<MeasurementOrigin>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(
            "select cycle, posted_by, created_at from measurement where session_id = $1 \
             order by cycle",
        )
        .bind(session_id);
        rows::all(c, query, |row| {
            Ok(MeasurementOrigin {
                cycle: cycle_of(row, session_id)?,
                posted_by: row.try_get("posted_by")?,
                received_at: row.try_get("created_at")?,
            })
        })
        .await
    })
}

/// The cell of the session `session_id`, or `None` if there is no such session.
pub async fn cell_of(conn: &mut impl Conn, session_id: i64) -> Result<Option<i64>, StoreError> {
    Ok(on!(conn, c => {
        sqlx::query_scalar("select cell_id from session where session_id = $1")
            .bind(session_id)
            .fetch_optional(c)
            .await?
    }))
}

/// A committed write of a session's progress.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Advanced {
    /// The session's new `updated_at`.
    pub updated_at: String,
    /// Its revision after the write.
    pub revision: i64,
    /// The fencing token of the lease the writing replica now holds.
    pub lease_token: i64,
}

/// Writes what the last measurement or change of state made of the session, if it is still at
/// revision `revision`, and gives its lease to `replica` (with a new token if another replica,
/// or none, held it). `None` if there is no such session at that revision.
pub async fn advance(
    conn: &mut impl Conn,
    session_id: i64,
    progress: &SessionProgress,
    revision: i64,
    replica: i64,
) -> Result<Option<Advanced>, StoreError> {
    let cycles_used = i64::try_from(progress.cycles_used).map_err(|_| {
        StoreError::Encode(format!(
            "{} cycles exceed the storable range",
            progress.cycles_used
        ))
    })?;
    // Both engines evaluate every expression of `set` on the row as it was before the update.
    static UPDATE: Sql = Sql::new(
        "update session set state = $1, stop_reason = $2, cycles_used = $3, \
         nominal_cycle_time_s = $4, best_cycle_time_s = $5, final_view = $6, \
         updated_at = {now}, revision = revision + 1, \
         lease_token = case when lease_replica = $8 then lease_token else lease_token + 1 end, \
         lease_replica = $8 \
         where session_id = $7 and revision = $9 returning updated_at, revision, lease_token",
    );
    let stop_reason = stop_reason_column(progress.stop_reason)?;
    let sql = UPDATE.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(progress.state.as_str())
            .bind(stop_reason.as_deref())
            .bind(cycles_used)
            .bind(progress.nominal_cycle_time_s)
            .bind(progress.best_cycle_time_s)
            .bind(progress.final_view.as_deref())
            .bind(session_id)
            .bind(replica)
            .bind(revision);
        rows::optional(c, query, |row| {
            Ok(Advanced {
                updated_at: row.try_get("updated_at")?,
                revision: row.try_get("revision")?,
                lease_token: row.try_get("lease_token")?,
            })
        })
        .await
    })
}
