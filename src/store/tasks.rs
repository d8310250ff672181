//! Repository of cyclic tasks (table `task`), each belonging to one cell.

use super::db::{Conn, Sql, StoreRow, on};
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
    row: &impl StoreRow,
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

fn record(row: &impl StoreRow) -> Result<TaskRecord, StoreError> {
    let task_id: i64 = row.try_get("task_id")?;
    let spec = TaskSpec {
        name: row.try_get("name")?,
        motions: from_column("task", task_id, "motions", row.try_get("motions")?)?,
    };
    stored(task_id, row.try_get("cell_id")?, spec, row)
}

/// The tasks of the cell `cell_id`, oldest first.
pub async fn list(conn: &mut impl Conn, cell_id: i64) -> Result<Vec<TaskRecord>, StoreError> {
    page(conn, cell_id, 0, u32::MAX).await
}

/// At most `limit` tasks of the cell `cell_id` whose key is above `after`, in key order.
pub async fn page(
    conn: &mut impl Conn,
    cell_id: i64,
    after: i64,
    limit: u32,
) -> Result<Vec<TaskRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from task where cell_id = $1 and task_id > $2 order by task_id limit $3"
        ))
        .bind(cell_id)
        .bind(after)
        .bind(i64::from(limit));
        rows::all(c, query, record).await
    })
}

/// The task `task_id` of the cell `cell_id`, if both exist and belong together.
pub async fn get(
    conn: &mut impl Conn,
    cell_id: i64,
    task_id: i64,
) -> Result<Option<TaskRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from task where cell_id = $1 and task_id = $2"
        ))
        .bind(cell_id)
        .bind(task_id);
        rows::optional(c, query, record).await
    })
}

/// Stores a new task of the cell `cell_id` (validated by the caller against that cell).
pub async fn insert(
    conn: &mut impl Conn,
    cell_id: i64,
    spec: &TaskSpec,
) -> Result<TaskRecord, StoreError> {
    let motions = to_column(&spec.motions)?;
    on!(conn, c => {
        let query = sqlx::query(
            "insert into task (cell_id, name, motions) values ($1, $2, $3) \
             returning task_id, created_at, updated_at",
        )
        .bind(cell_id)
        .bind(&spec.name)
        .bind(&motions);
        rows::one(c, query, |row| {
            stored(row.try_get("task_id")?, cell_id, spec.clone(), row)
        })
        .await
    })
}

/// Replaces the task `task_id` of the cell `cell_id`; `None` if there is no such task.
pub async fn replace(
    conn: &mut impl Conn,
    cell_id: i64,
    task_id: i64,
    spec: &TaskSpec,
) -> Result<Option<TaskRecord>, StoreError> {
    static REPLACE: Sql = Sql::new(
        "update task set name = $1, motions = $2, updated_at = {now} \
         where cell_id = $3 and task_id = $4 returning created_at, updated_at",
    );
    let motions = to_column(&spec.motions)?;
    let sql = REPLACE.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(&spec.name)
            .bind(&motions)
            .bind(cell_id)
            .bind(task_id);
        rows::optional(c, query, |row| {
            stored(task_id, cell_id, spec.clone(), row)
        })
        .await
    })
}

/// Deletes the task `task_id` of the cell `cell_id`; false if there was no such task.
pub async fn delete(conn: &mut impl Conn, cell_id: i64, task_id: i64) -> Result<bool, StoreError> {
    on!(conn, c => {
        let query = sqlx::query("delete from task where cell_id = $1 and task_id = $2")
            .bind(cell_id)
            .bind(task_id);
        rows::removed(c, query).await
    })
}
