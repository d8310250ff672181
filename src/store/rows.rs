//! Running a bound query and reading its rows into records, shared by the repositories.
//!
//! A row that is not there is `None` (or `false` for a delete), never an error: the caller
//! decides what "not found" means. A row that is there but unreadable is [`StoreError::Corrupt`]
//! (from the record reader), a failing query [`StoreError::Database`].

use sqlx::query::Query;
use sqlx::sqlite::{SqliteArguments, SqliteRow};
use sqlx::{Row, Sqlite, SqliteConnection};

use super::StoreError;

/// A query with its arguments bound, ready to run.
pub(crate) type Bound<'q> = Query<'q, Sqlite, SqliteArguments>;

/// Every row `query` selects, each read by `read`.
pub(crate) async fn all<T>(
    conn: &mut SqliteConnection,
    query: Bound<'_>,
    read: impl Fn(&SqliteRow) -> Result<T, StoreError>,
) -> Result<Vec<T>, StoreError> {
    query
        .fetch_all(&mut *conn)
        .await?
        .iter()
        .map(read)
        .collect()
}

/// The row `query` selects or returns, read by `read`; `None` if there is none.
pub(crate) async fn optional<T>(
    conn: &mut SqliteConnection,
    query: Bound<'_>,
    read: impl Fn(&SqliteRow) -> Result<T, StoreError>,
) -> Result<Option<T>, StoreError> {
    query
        .fetch_optional(&mut *conn)
        .await?
        .as_ref()
        .map(read)
        .transpose()
}

/// The one row `query` returns (an insert's `returning`), read by `read`.
pub(crate) async fn one<T>(
    conn: &mut SqliteConnection,
    query: Bound<'_>,
    read: impl Fn(&SqliteRow) -> Result<T, StoreError>,
) -> Result<T, StoreError> {
    read(&query.fetch_one(&mut *conn).await?)
}

/// Whether `query`, a delete, removed any row.
pub(crate) async fn removed(
    conn: &mut SqliteConnection,
    query: Bound<'_>,
) -> Result<bool, StoreError> {
    Ok(query.execute(&mut *conn).await?.rows_affected() > 0)
}

/// The `created_at` and `updated_at` columns of `row`, UTC, RFC 3339, in that order.
pub(crate) fn timestamps(row: &SqliteRow) -> Result<(String, String), StoreError> {
    Ok((row.try_get("created_at")?, row.try_get("updated_at")?))
}
