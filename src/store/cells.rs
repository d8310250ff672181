//! Repository of robot cells (table `cell`).

use super::db::{Conn, Sql, StoreRow, on};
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
fn stored(cell_id: i64, spec: CellSpec, row: &impl StoreRow) -> Result<CellRecord, StoreError> {
    let (created_at, updated_at) = timestamps(row)?;
    Ok(CellRecord {
        cell_id,
        spec,
        created_at,
        updated_at,
    })
}

fn record(row: &impl StoreRow) -> Result<CellRecord, StoreError> {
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
pub async fn list(conn: &mut impl Conn) -> Result<Vec<CellRecord>, StoreError> {
    page(conn, 0, u32::MAX).await
}

/// At most `limit` cells whose key is above `after`, in key order.
pub async fn page(
    conn: &mut impl Conn,
    after: i64,
    limit: u32,
) -> Result<Vec<CellRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from cell where cell_id > $1 order by cell_id limit $2"
        ))
        .bind(after)
        .bind(i64::from(limit));
        rows::all(c, query, record).await
    })
}

/// The cell `cell_id`, if it exists.
pub async fn get(conn: &mut impl Conn, cell_id: i64) -> Result<Option<CellRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from cell where cell_id = $1"
        ))
        .bind(cell_id);
        rows::optional(c, query, record).await
    })
}

/// Stores a new cell (validated by the caller) and returns it with its key.
pub async fn insert(conn: &mut impl Conn, spec: &CellSpec) -> Result<CellRecord, StoreError> {
    let (robot, thermal) = (to_column(&spec.robot)?, to_column(&spec.thermal)?);
    on!(conn, c => {
        let query = sqlx::query(
            "insert into cell (name, robot, thermal) values ($1, $2, $3) \
             returning cell_id, created_at, updated_at",
        )
        .bind(&spec.name)
        .bind(&robot)
        .bind(&thermal);
        rows::one(c, query, |row| {
            stored(row.try_get("cell_id")?, spec.clone(), row)
        })
        .await
    })
}

/// Replaces the cell `cell_id`; `None` if it does not exist.
pub async fn replace(
    conn: &mut impl Conn,
    cell_id: i64,
    spec: &CellSpec,
) -> Result<Option<CellRecord>, StoreError> {
    static REPLACE: Sql = Sql::new(
        "update cell set name = $1, robot = $2, thermal = $3, updated_at = {now} \
         where cell_id = $4 returning created_at, updated_at",
    );
    let (robot, thermal) = (to_column(&spec.robot)?, to_column(&spec.thermal)?);
    let sql = REPLACE.on(conn.backend());
    on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(&spec.name)
            .bind(&robot)
            .bind(&thermal)
            .bind(cell_id);
        rows::optional(c, query, |row| stored(cell_id, spec.clone(), row)).await
    })
}

/// Deletes the cell `cell_id`; false if it did not exist. Fails while the cell has tasks.
pub async fn delete(conn: &mut impl Conn, cell_id: i64) -> Result<bool, StoreError> {
    on!(conn, c => {
        let query = sqlx::query("delete from cell where cell_id = $1").bind(cell_id);
        rows::removed(c, query).await
    })
}
