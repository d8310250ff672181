//! The audit trail (table `audit_event`): one row per successful write through the API, naming
//! the token that made it. Measurements are not repeated here: each measurement row names the
//! token that posted it ([`super::sessions::measurement_origins`]).

use sqlx::sqlite::SqliteRow;
use sqlx::{QueryBuilder, Row, Sqlite, SqliteConnection};

use super::StoreError;

/// One recorded write.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct AuditEvent {
    /// Key of the event; newer events have larger keys.
    pub audit_event_id: i64,
    /// Name of the token that made the request, or `anonymous`.
    pub actor: String,
    /// Key of that token; `None` for anonymous requests.
    pub token_id: Option<i64>,
    /// Role the request was made with.
    pub role: String,
    /// HTTP method.
    pub method: String,
    /// Path of the request, without its query string.
    pub path: String,
    /// Status code of the answer.
    pub status: u16,
    /// The `x-request-id` of the request, as in the log.
    pub request_id: Option<String>,
    /// Time of the request, UTC, RFC 3339.
    pub created_at: String,
}

/// A write to record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NewAuditEvent<'a> {
    /// Name of the token, or `anonymous`.
    pub actor: &'a str,
    /// Key of the token, if any.
    pub token_id: Option<i64>,
    /// Role the request was made with.
    pub role: &'a str,
    /// HTTP method.
    pub method: &'a str,
    /// Path, without the query string.
    pub path: &'a str,
    /// Status code of the answer.
    pub status: u16,
    /// The `x-request-id` of the request.
    pub request_id: Option<&'a str>,
}

/// Which events to list, newest first.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct AuditFilter {
    /// Only this actor.
    pub actor: Option<String>,
    /// Only this method.
    pub method: Option<String>,
    /// Only paths that start with this.
    pub path_prefix: Option<String>,
    /// Only events at or after this time (RFC 3339; SQLite normalizes it to UTC).
    pub since: Option<String>,
    /// Only events before this time (RFC 3339; SQLite normalizes it to UTC).
    pub until: Option<String>,
    /// Only events older than this key (the `audit_event_id` of the last event of a page).
    pub before: Option<i64>,
    /// At most this many events.
    pub limit: u32,
}

/// Records one write.
pub async fn insert(
    conn: &mut SqliteConnection,
    event: &NewAuditEvent<'_>,
) -> Result<(), StoreError> {
    sqlx::query(
        "insert into audit_event (actor, token_id, role, method, path, status, request_id) \
         values (?, ?, ?, ?, ?, ?, ?)",
    )
    .bind(event.actor)
    .bind(event.token_id)
    .bind(event.role)
    .bind(event.method)
    .bind(event.path)
    .bind(i64::from(event.status))
    .bind(event.request_id)
    .execute(&mut *conn)
    .await?;
    Ok(())
}

fn event(row: &SqliteRow) -> Result<AuditEvent, StoreError> {
    let audit_event_id: i64 = row.try_get("audit_event_id")?;
    let status: i64 = row.try_get("status")?;
    Ok(AuditEvent {
        audit_event_id,
        actor: row.try_get("actor")?,
        token_id: row.try_get("token_id")?,
        role: row.try_get("role")?,
        method: row.try_get("method")?,
        path: row.try_get("path")?,
        status: u16::try_from(status).map_err(|_| StoreError::Corrupt {
            table: "audit_event",
            id: audit_event_id,
            reason: format!("status {status}"),
        })?,
        request_id: row.try_get("request_id")?,
        created_at: row.try_get("created_at")?,
    })
}

/// The events `filter` selects, newest first.
pub async fn list(
    conn: &mut SqliteConnection,
    filter: &AuditFilter,
) -> Result<Vec<AuditEvent>, StoreError> {
    let mut query: QueryBuilder<Sqlite> = QueryBuilder::new(
        "select audit_event_id, actor, token_id, role, method, path, status, request_id, \
         created_at from audit_event where 1 = 1",
    );
    if let Some(actor) = &filter.actor {
        query.push(" and actor = ").push_bind(actor);
    }
    if let Some(method) = &filter.method {
        query.push(" and method = ").push_bind(method);
    }
    if let Some(prefix) = &filter.path_prefix {
        // substr rather than like: a prefix is matched literally, `%` and `_` included.
        query
            .push(" and substr(path, 1, length(")
            .push_bind(prefix)
            .push(")) = ")
            .push_bind(prefix);
    }
    if let Some(since) = &filter.since {
        query
            .push(" and created_at >= strftime('%Y-%m-%dT%H:%M:%fZ', ")
            .push_bind(since)
            .push(")");
    }
    if let Some(until) = &filter.until {
        query
            .push(" and created_at < strftime('%Y-%m-%dT%H:%M:%fZ', ")
            .push_bind(until)
            .push(")");
    }
    if let Some(before) = filter.before {
        query.push(" and audit_event_id < ").push_bind(before);
    }
    query
        .push(" order by audit_event_id desc limit ")
        .push_bind(i64::from(filter.limit));
    query
        .build()
        .fetch_all(&mut *conn)
        .await?
        .iter()
        .map(event)
        .collect()
}
