//! Repository of cyclic tasks (table `task`), each belonging to one cell.

use sqlx::sqlite::SqliteRow;
use sqlx::{Row, SqliteConnection};

use super::rows::{self, timestamps};
use super::{StoreError, from_column, to_column};
use crate::cell::TaskSpec;

/// A stored task.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskRecord {
    /// Key of the task.
    pub task_id: i64,
    /// Key of the cell the task runs on.
    pub cell_id: i64,
    /// The task as its user described it.
    pub spec: TaskSpec,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last replacement, UTC, RFC 3339.
    pub updated_at: String,
}

/// The columns of a [`TaskRecord`], as a literal for `concat!`.
macro_rules! columns {
    () => {
        "task_id, cell_id, name, motions, created_at, updated_at"
    };
}

/// The record of `spec` stored as `task_id` of `cell_id`, with the timestamps of `row`.
fn stored(
    task_id: i64,
    cell_id: i64,
    spec: TaskSpec,
    row: &SqliteRow,
) -> Result<TaskRecord, StoreError> {
    let (created_at, updated_at) = timestamps(row)?;
    Ok(TaskRecord {
        task_id,
        cell_id,
        spec,
        created_at,
        updated_at,
    })
}

fn record(row: &SqliteRow) -> Result<TaskRecord, StoreError> {
    let task_id: i64 = row.try_get("task_id")?;
    let spec = TaskSpec {
        name: row.try_get("name")?,
        motions: from_column("task", task_id, "motions", row.try_get("motions")?)?,
    };
    stored(task_id, row.try_get("cell_id")?, spec, row)
}

/// The tasks of the cell `cell_id`, oldest first.
pub async fn list(
    conn: &mut SqliteConnection,
    cell_id: i64,
) -> Result<Vec<TaskRecord>, StoreError> {
    page(conn, cell_id, 0, u32::MAX).await
}

/// At most `limit` tasks of the cell `cell_id` whose key is above `after`, in key order.
pub async fn page(
    conn: &mut SqliteConnection,
    cell_id: i64,
    after: i64,
    limit: u32,
) -> Result<Vec<TaskRecord>, StoreError> {
    let query = sqlx::query(concat!(
        "select ",
        columns!(),
        " from task where cell_id = ? and task_id > ? order by task_id limit ?"
    ))
    .bind(cell_id)
    .bind(after)
    .bind(limit);
    rows::all(conn, query, record).await
}

/// The task `task_id` of the cell `cell_id`, if both exist and belong together.
pub async fn get(
    conn: &mut SqliteConnection,
    cell_id: i64,
    task_id: i64,
) -> Result<Option<TaskRecord>, StoreError> {
    let query = sqlx::query(concat!(
        "select ",
        columns!(),
        " from task where cell_id = ? and task_id = ?"
    ))
    .bind(cell_id)
    .bind(task_id);
    rows::optional(conn, query, record).await
}

/// Stores a new task of the cell `cell_id` (validated by the caller against that cell).
pub async fn insert(
    conn: &mut SqliteConnection,
    cell_id: i64,
    spec: &TaskSpec,
) -> Result<TaskRecord, StoreError> {
    let query = sqlx::query(
        "insert into task (cell_id, name, motions) values (?, ?, ?) \
         returning task_id, created_at, updated_at",
    )
    .bind(cell_id)
    .bind(&spec.name)
    .bind(to_column(&spec.motions)?);
    rows::one(conn, query, |row| {
        stored(row.try_get("task_id")?, cell_id, spec.clone(), row)
    })
    .await
}

/// Replaces the task `task_id` of the cell `cell_id`; `None` if there is no such task.
pub async fn replace(
    conn: &mut SqliteConnection,
    cell_id: i64,
    task_id: i64,
    spec: &TaskSpec,
) -> Result<Option<TaskRecord>, StoreError> {
    let query = sqlx::query(
        "update task set name = ?, motions = ?, \
         updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') \
         where cell_id = ? and task_id = ? returning created_at, updated_at",
    )
    .bind(&spec.name)
    .bind(to_column(&spec.motions)?)
    .bind(cell_id)
    .bind(task_id);
    rows::optional(conn, query, |row| {
        stored(task_id, cell_id, spec.clone(), row)
    })
    .await
}

/// Deletes the task `task_id` of the cell `cell_id`; false if there was no such task.
pub async fn delete(
    conn: &mut SqliteConnection,
    cell_id: i64,
    task_id: i64,
) -> Result<bool, StoreError> {
    let query = sqlx::query("delete from task where cell_id = ? and task_id = ?")
        .bind(cell_id)
        .bind(task_id);
    rows::removed(conn, query).await
}
