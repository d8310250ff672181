//! Running a bound query and reading its rows into records, shared by the repositories and
//! generic over the engine (each call site is one engine's, through [`super::db::on!`]).
//!
//! A row that is not there is `None` (or `false` for a delete), never an error: the caller
//! decides what "not found" means. A row that is there but unreadable is [`StoreError::Corrupt`]
//! (from the record reader), a failing query [`StoreError::Database`].

use sqlx::query::Query;
use sqlx::{Database, Executor, IntoArguments};

use super::StoreError;
use super::db::StoreRow;

/// Every row `query` selects, each read by `read`.
pub(crate) async fn all<'c, DB, E, T>(
    conn: E,
    query: Query<'_, DB, DB::Arguments>,
    read: impl Fn(&DB::Row) -> Result<T, StoreError>,
) -> Result<Vec<T>, StoreError>
where
    DB: Database,
    E: Executor<'c, Database = DB>,
    DB::Arguments: IntoArguments<DB>,
{
    query.fetch_all(conn).await?.iter().map(read).collect()
}

/// The row `query` selects or returns, read by `read`; `None` if there is none.
pub(crate) async fn optional<'c, DB, E, T>(
    conn: E,
    query: Query<'_, DB, DB::Arguments>,
    read: impl Fn(&DB::Row) -> Result<T, StoreError>,
) -> Result<Option<T>, StoreError>
where
    DB: Database,
    E: Executor<'c, Database = DB>,
    DB::Arguments: IntoArguments<DB>,
{
    query
        .fetch_optional(conn)
        .await?
        .as_ref()
        .map(read)
        .transpose()
}

/// The one row `query` returns (an insert's `returning`), read by `read`.
pub(crate) async fn one<'c, DB, E, T>(
    conn: E,
    query: Query<'_, DB, DB::Arguments>,
    read: impl Fn(&DB::Row) -> Result<T, StoreError>,
) -> Result<T, StoreError>
where
    DB: Database,
    E: Executor<'c, Database = DB>,
    DB::Arguments: IntoArguments<DB>,
{
    read(&query.fetch_one(conn).await?)
}

/// Whether `query`, a delete, removed any row.
pub(crate) async fn removed<'c, DB, E>(
    conn: E,
    query: Query<'_, DB, DB::Arguments>,
) -> Result<bool, StoreError>
where
    DB: Database<QueryResult: Affected>,
    E: Executor<'c, Database = DB>,
    DB::Arguments: IntoArguments<DB>,
{
    Ok(query.execute(conn).await?.rows() > 0)
}

/// The number of rows a statement changed, on either engine.
pub(crate) trait Affected {
    /// Rows changed.
    fn rows(&self) -> u64;
}

impl Affected for sqlx::sqlite::SqliteQueryResult {
    fn rows(&self) -> u64 {
        self.rows_affected()
    }
}

impl Affected for sqlx::postgres::PgQueryResult {
    fn rows(&self) -> u64 {
        self.rows_affected()
    }
}

/// The `created_at` and `updated_at` columns of `row`, UTC, RFC 3339, in that order.
pub(crate) fn timestamps(row: &impl StoreRow) -> Result<(String, String), StoreError> {
    Ok((row.try_get("created_at")?, row.try_get("updated_at")?))
}
