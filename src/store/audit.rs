//! The audit trail (table `audit_event`): one row per successful write through the API, naming
//! the token that made it. Measurements are not repeated here: each measurement row names the
//! token that posted it ([`super::sessions::measurement_origins`]).

use sqlx::QueryBuilder;

use super::StoreError;
use super::db::{Conn, StoreRow, on};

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
    /// Only events at or after this time (RFC 3339, any offset; see [`utc_text`]).
    pub since: Option<String>,
    /// Only events before this time (RFC 3339, any offset; see [`utc_text`]).
    pub until: Option<String>,
    /// Only events older than this key (the `audit_event_id` of the last event of a page).
    pub before: Option<i64>,
    /// At most this many events.
    pub limit: u32,
}

/// Records one write.
pub async fn insert(conn: &mut impl Conn, event: &NewAuditEvent<'_>) -> Result<(), StoreError> {
    on!(conn, c => {
        sqlx::query(
            "insert into audit_event (actor, token_id, role, method, path, status, request_id) \
             values ($1, $2, $3, $4, $5, $6, $7)",
        )
        .bind(event.actor)
        .bind(event.token_id)
        .bind(event.role)
        .bind(event.method)
        .bind(event.path)
        .bind(i64::from(event.status))
        .bind(event.request_id)
        .execute(c)
        .await?;
    });
    Ok(())
}

fn event(row: &impl StoreRow) -> Result<AuditEvent, StoreError> {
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
    conn: &mut impl Conn,
    filter: &AuditFilter,
) -> Result<Vec<AuditEvent>, StoreError> {
    // A time that names no instant (month 13) selects nothing, as no event is stamped then.
    let since = filter.since.as_deref().map(utc_text);
    let until = filter.until.as_deref().map(utc_text);
    if matches!(since, Some(None)) || matches!(until, Some(None)) {
        return Ok(Vec::new());
    }
    on!(conn, c => {
        let mut query = QueryBuilder::new(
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
        if let Some(Some(since)) = &since {
            query.push(" and created_at >= ").push_bind(since);
        }
        if let Some(Some(until)) = &until {
            query.push(" and created_at < ").push_bind(until);
        }
        if let Some(before) = filter.before {
            query.push(" and audit_event_id < ").push_bind(before);
        }
        query
            .push(" order by audit_event_id desc limit ")
            .push_bind(i64::from(filter.limit));
        query.build().fetch_all(c).await?.iter().map(event).collect()
    })
}

/// `time`, an RFC 3339 date-time with any offset (`2026-12-15T09:00:00.5+01:00`, a space for
/// the `T` and no offset allowed), as the timestamp columns store that instant: UTC, with
/// milliseconds (`2026-12-15T08:00:00.500Z`), so that comparing the texts compares the times.
/// `None` if it names no time. A day past its month's end runs into the next month, as in
/// SQLite's date functions.
pub fn utc_text(time: &str) -> Option<String> {
    let epoch_millis = utc_millis(time)?;
    let days = epoch_millis.div_euclid(86_400_000);
    let of_day = epoch_millis.rem_euclid(86_400_000);
    let (year, month, day) = civil_from_days(days);
    if !(0..=9999).contains(&year) {
        return None;
    }
    Some(format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}.{:03}Z",
        of_day / 3_600_000,
        of_day / 60_000 % 60,
        of_day / 1000 % 60,
        of_day % 1000
    ))
}

/// `time`, read as [`utc_text`] reads it, in milliseconds since 1970-01-01T00:00:00Z.
pub fn utc_millis(time: &str) -> Option<i64> {
    let bytes = time.as_bytes();
    let number = |range: std::ops::Range<usize>| -> Option<i64> {
        let part = bytes.get(range)?;
        part.iter().all(u8::is_ascii_digit).then(|| {
            part.iter()
                .fold(0, |value, digit| value * 10 + i64::from(digit - b'0'))
        })
    };
    let separators = bytes.get(4) == Some(&b'-')
        && bytes.get(7) == Some(&b'-')
        && matches!(bytes.get(10), Some(b'T' | b't' | b' '))
        && bytes.get(13) == Some(&b':')
        && bytes.get(16) == Some(&b':');
    if !separators {
        return None;
    }
    let (year, month, day) = (number(0..4)?, number(5..7)?, number(8..10)?);
    let (hour, minute, second) = (number(11..13)?, number(14..16)?, number(17..19)?);
    if !(1..=12).contains(&month)
        || !(1..=31).contains(&day)
        || hour > 23
        || minute > 59
        || second > 59
    {
        return None;
    }
    let mut rest = &time[19..];
    let mut millis = 0;
    if let Some(fraction) = rest.strip_prefix('.') {
        let digits = fraction.bytes().take_while(u8::is_ascii_digit).count();
        if digits == 0 {
            return None;
        }
        // Rounded to the millisecond from the first four digits; SQLite rounds alike.
        let first: String = fraction[..digits]
            .chars()
            .chain("0000".chars())
            .take(4)
            .collect();
        millis = (first.parse::<i64>().ok()? + 5) / 10;
        rest = &fraction[digits..];
    }
    let offset_minutes = match rest {
        "" | "Z" | "z" => 0,
        offset => {
            let sign = match offset.as_bytes().first() {
                Some(b'+') => 1,
                Some(b'-') => -1,
                _ => return None,
            };
            let offset = offset.as_bytes();
            if offset.len() != 6 || offset[3] != b':' {
                return None;
            }
            let digits = |part: &[u8]| -> Option<i64> {
                part.iter().all(u8::is_ascii_digit).then(|| {
                    part.iter()
                        .fold(0, |value, digit| value * 10 + i64::from(digit - b'0'))
                })
            };
            sign * (digits(&offset[1..3])? * 60 + digits(&offset[4..6])?)
        }
    };
    Some(
        ((days_from_civil(year, month, day) * 24 + hour) * 60 + minute - offset_minutes) * 60_000
            + second * 1000
            + millis,
    )
}

/// Days from 1970-01-01 to the proleptic Gregorian `year-month-day` (H. Hinnant,
/// "chrono-Compatible Low-Level Date Algorithms", days_from_civil).
fn days_from_civil(year: i64, month: i64, day: i64) -> i64 {
    let year = if month <= 2 { year - 1 } else { year };
    let era = year.div_euclid(400);
    let year_of_era = year - era * 400;
    let day_of_year = (153 * (month + if month > 2 { -3 } else { 9 }) + 2) / 5 + day - 1;
    let day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
    era * 146_097 + day_of_era - 719_468
}

/// The date `days` after 1970-01-01 (the same paper, civil_from_days).
fn civil_from_days(days: i64) -> (i64, i64, i64) {
    let days = days + 719_468;
    let era = days.div_euclid(146_097);
    let day_of_era = days - era * 146_097;
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let shifted_month = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * shifted_month + 2) / 5 + 1;
    let month = if shifted_month < 10 {
        shifted_month + 3
    } else {
        shifted_month - 9
    };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::utc_text;

    #[test]
    fn times_are_stored_as_utc_text_with_milliseconds() {
        for (given, stored) in [
            ("2026-12-15T08:00:00Z", Some("2026-12-15T08:00:00.000Z")),
            ("2026-12-15 08:00:00", Some("2026-12-15T08:00:00.000Z")),
            ("2026-12-15T08:00:00.5Z", Some("2026-12-15T08:00:00.500Z")),
            (
                "2026-12-15T08:00:00.12345z",
                Some("2026-12-15T08:00:00.123Z"),
            ),
            (
                "2026-12-15T08:00:00.9996Z",
                Some("2026-12-15T08:00:01.000Z"),
            ),
            (
                "2026-12-15T00:30:00+01:00",
                Some("2026-12-14T23:30:00.000Z"),
            ),
            (
                "2026-12-31T23:30:00-01:00",
                Some("2027-01-01T00:30:00.000Z"),
            ),
            ("2024-02-29T12:00:00Z", Some("2024-02-29T12:00:00.000Z")),
            ("2026-02-30T12:00:00Z", Some("2026-03-02T12:00:00.000Z")),
            ("1970-01-01T00:00:00Z", Some("1970-01-01T00:00:00.000Z")),
            ("2026-13-01T00:00:00Z", None),
            ("2026-12-15T24:00:00Z", None),
            ("2026-12-15T08:00:00+0100", None),
            ("yesterday", None),
        ] {
            assert_eq!(utc_text(given).as_deref(), stored, "{given}");
        }
    }
}
