//! Repository of robot cells (table `cell`).

use sqlx::sqlite::SqliteRow;
use sqlx::{Row, SqliteConnection};

use super::rows::{self, timestamps};
use super::{StoreError, from_column, to_column};
use crate::cell::{CellSpec, RobotSpec, ThermalSpec};

/// A stored cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellRecord {
    /// Key of the cell.
    pub cell_id: i64,
    /// The cell as its user described it.
    pub spec: CellSpec,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last replacement, UTC, RFC 3339.
    pub updated_at: String,
}

/// The columns of a [`CellRecord`], as a literal for `concat!`.
macro_rules! columns {
    () => {
        "cell_id, name, robot, thermal, created_at, updated_at"
    };
}

/// The record of `spec` stored as `cell_id`, with the timestamps of `row`.
fn stored(cell_id: i64, spec: CellSpec, row: &SqliteRow) -> Result<CellRecord, StoreError> {
    let (created_at, updated_at) = timestamps(row)?;
    Ok(CellRecord {
        cell_id,
        spec,
        created_at,
        updated_at,
    })
}

fn record(row: &SqliteRow) -> Result<CellRecord, StoreError> {
    let cell_id: i64 = row.try_get("cell_id")?;
    let robot: RobotSpec = from_column("cell", cell_id, "robot", row.try_get("robot")?)?;
    let thermal: ThermalSpec = from_column("cell", cell_id, "thermal", row.try_get("thermal")?)?;
    let spec = CellSpec {
        name: row.try_get("name")?,
        robot,
        thermal,
    };
    stored(cell_id, spec, row)
}

/// Every cell, oldest first.
pub async fn list(conn: &mut SqliteConnection) -> Result<Vec<CellRecord>, StoreError> {
    page(conn, 0, u32::MAX).await
}

/// At most `limit` cells whose key is above `after`, in key order.
pub async fn page(
    conn: &mut SqliteConnection,
    after: i64,
    limit: u32,
) -> Result<Vec<CellRecord>, StoreError> {
    let query = sqlx::query(concat!(
        "select ",
        columns!(),
        " from cell where cell_id > ? order by cell_id limit ?"
    ))
    .bind(after)
    .bind(limit);
    rows::all(conn, query, record).await
}

/// The cell `cell_id`, if it exists.
pub async fn get(
    conn: &mut SqliteConnection,
    cell_id: i64,
) -> Result<Option<CellRecord>, StoreError> {
    let query = sqlx::query(concat!(
        "select ",
        columns!(),
        " from cell where cell_id = ?"
    ))
    .bind(cell_id);
    rows::optional(conn, query, record).await
}

/// Stores a new cell (validated by the caller) and returns it with its key.
pub async fn insert(
    conn: &mut SqliteConnection,
    spec: &CellSpec,
) -> Result<CellRecord, StoreError> {
    let query = sqlx::query(
        "insert into cell (name, robot, thermal) values (?, ?, ?) \
         returning cell_id, created_at, updated_at",
    )
    .bind(&spec.name)
    .bind(to_column(&spec.robot)?)
    .bind(to_column(&spec.thermal)?);
    rows::one(conn, query, |row| {
        stored(row.try_get("cell_id")?, spec.clone(), row)
    })
    .await
}

/// Replaces the cell `cell_id`; `None` if it does not exist.
pub async fn replace(
    conn: &mut SqliteConnection,
    cell_id: i64,
    spec: &CellSpec,
) -> Result<Option<CellRecord>, StoreError> {
    let query = sqlx::query(
        "update cell set name = ?, robot = ?, thermal = ?, \
         updated_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') \
         where cell_id = ? returning created_at, updated_at",
    )
    .bind(&spec.name)
    .bind(to_column(&spec.robot)?)
    .bind(to_column(&spec.thermal)?)
    .bind(cell_id);
    rows::optional(conn, query, |row| stored(cell_id, spec.clone(), row)).await
}

/// Deletes the cell `cell_id`; false if it did not exist. Fails while the cell has tasks.
pub async fn delete(conn: &mut SqliteConnection, cell_id: i64) -> Result<bool, StoreError> {
    let query = sqlx::query("delete from cell where cell_id = ?").bind(cell_id);
    rows::removed(conn, query).await
}
