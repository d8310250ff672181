//! The two database engines behind one set of repository functions: SQLite, embedded and the
//! default, and PostgreSQL, the engine a plant group grows into.
//!
//! A repository function is written once, over [`Conn`] (a pool connection or a transaction of
//! either engine): [`on!`] expands its query code once per engine, so that sqlx's types stay the
//! engines' own (no conversion layer between the rows and the records). The SQL is shared too:
//! placeholders are numbered (`$1`), which both engines read; the few places where the dialects
//! differ are named fragments of a [`Sql`] template, expanded once per engine:
//!
//! - `{now}`: the current time as every timestamp column stores it, UTC, RFC 3339 with
//!   milliseconds (`2026-12-15T08:00:00.123Z`), text on both engines so that both answer the
//!   very same strings and compare them as such;
//! - `{later $N}`: that time plus `$N` seconds;
//! - `{instr}`: the function that finds a string in another (`instr`, `strpos`);
//! - `{lower X}`: `X` with its ASCII letters, and only those, in lower case, as SQLite's
//!   `lower` does (PostgreSQL's folds whatever its locale knows);
//! - `{status_json X}`: the member `status` of the JSON object in the text `X`, as JSON text
//!   (`null` when `X` is);
//! - `{keys X}`: the integers of the JSON array in the text `X`, as a subquery for `in`, so
//!   that one statement takes any number of keys.

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;
use std::sync::OnceLock;

use sqlx::pool::PoolConnection;
use sqlx::postgres::{PgConnection, PgRow};
use sqlx::sqlite::{SqliteConnection, SqliteRow};
use sqlx::{Postgres, Sqlite};

/// Which engine a store runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Backend {
    /// One SQLite file, embedded in the process.
    Sqlite,
    /// A PostgreSQL server.
    Postgres,
}

impl Backend {
    /// The engine's name, as logs and `/readyz` show it.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Sqlite => "sqlite",
            Self::Postgres => "postgres",
        }
    }

    /// The SQL of the fragment `name` (with its argument `arg`) of a [`Sql`] template.
    fn fragment(self, name: &str, arg: &str) -> String {
        // SQLite's `%f` is seconds with milliseconds; PostgreSQL's `now` is the transaction's
        // start, its statement's start is what SQLite's 'now' means.
        const PG_FORMAT: &str = "'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"'";
        match (self, name) {
            (Self::Sqlite, "now") => "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')".to_owned(),
            (Self::Postgres, "now") => {
                format!("to_char(statement_timestamp() at time zone 'utc', {PG_FORMAT})")
            }
            (Self::Sqlite, "later") => {
                format!("strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '+' || {arg} || ' seconds')")
            }
            (Self::Postgres, "later") => format!(
                "to_char((statement_timestamp() + {arg} * interval '1 second') at time zone \
                 'utc', {PG_FORMAT})"
            ),
            // SQLite's `lower` folds ASCII only; PostgreSQL's follows the database's locale.
            (Self::Sqlite, "lower") => format!("lower({arg})"),
            (Self::Postgres, "lower") => format!(
                "translate({arg}, 'ABCDEFGHIJKLMNOPQRSTUVWXYZ', 'abcdefghijklmnopqrstuvwxyz')"
            ),
            (Self::Sqlite, "status_json") => format!("json_extract({arg}, '$.status')"),
            (Self::Postgres, "status_json") => format!("(({arg})::json -> 'status')::text"),
            (Self::Sqlite, "keys") => format!("(select value from json_each({arg}))"),
            (Self::Postgres, "keys") => {
                format!("(select value::bigint from json_array_elements_text(({arg})::json))")
            }
            (Self::Sqlite, "instr") => "instr".to_owned(),
            (Self::Postgres, "instr") => "strpos".to_owned(),
            _ => panic!("no SQL fragment {{{name}}}"),
        }
    }
}

/// Where the database is: a SQLite file (a path, or a `sqlite:` URL) or a PostgreSQL server (a
/// `postgres://` or `postgresql://` URL).
#[derive(Clone, PartialEq, Eq)]
pub enum Location {
    /// A SQLite file, created if missing.
    Sqlite(PathBuf),
    /// The URL of a PostgreSQL database, which must exist.
    Postgres(String),
}

impl Location {
    /// The engine it names.
    pub fn backend(&self) -> Backend {
        match self {
            Self::Sqlite(_) => Backend::Sqlite,
            Self::Postgres(_) => Backend::Postgres,
        }
    }
}

impl FromStr for Location {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let scheme = text.split_once("://").map(|(scheme, _)| scheme);
        if scheme.is_some_and(|s| {
            s.eq_ignore_ascii_case("postgres") || s.eq_ignore_ascii_case("postgresql")
        }) {
            return Ok(Self::Postgres(text.to_owned()));
        }
        let path = text
            .strip_prefix("sqlite://")
            .or_else(|| text.strip_prefix("sqlite:"))
            .unwrap_or(text);
        if path.is_empty() {
            return Err(format!("{text:?} names no database file"));
        }
        if path.contains('?') && path.len() != text.len() {
            return Err(format!(
                "{text:?}: options in a sqlite: URL are not read; cycletune sets its own"
            ));
        }
        Ok(Self::Sqlite(PathBuf::from(path)))
    }
}

impl fmt::Display for Location {
    /// The path, or the URL without its password (in the user part or as a `password` option):
    /// fit for a log.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sqlite(path) => write!(f, "{}", path.display()),
            Self::Postgres(url) => f.write_str(&redacted(url)),
        }
    }
}

impl fmt::Debug for Location {
    /// As [`Display`](fmt::Display): a password never reaches a debug print either.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sqlite(path) => f.debug_tuple("Sqlite").field(path).finish(),
            Self::Postgres(url) => f.debug_tuple("Postgres").field(&redacted(url)).finish(),
        }
    }
}

/// `url` with every password it carries replaced by `***`; a URL that does not parse is not
/// shown at all, since where its password ends cannot be told.
fn redacted(url: &str) -> String {
    let Ok(mut parsed) = url::Url::parse(url) else {
        return "(a PostgreSQL URL that does not parse)".to_owned();
    };
    if parsed.password().is_some() {
        // Only fails for URLs that cannot have a user part, which a parsed postgres URL has.
        let _ = parsed.set_password(Some("***"));
    }
    if parsed.query_pairs().any(|(key, _)| key == "password") {
        let pairs: Vec<(String, String)> = parsed
            .query_pairs()
            .map(|(key, value)| {
                let value = if key == "password" {
                    "***".to_owned()
                } else {
                    value.into_owned()
                };
                (key.into_owned(), value)
            })
            .collect();
        parsed.query_pairs_mut().clear().extend_pairs(pairs);
    }
    parsed.to_string()
}

/// A connection of either engine, borrowed for one repository call.
#[derive(Debug)]
pub enum DbRef<'c> {
    /// On SQLite.
    Sqlite(&'c mut SqliteConnection),
    /// On PostgreSQL.
    Postgres(&'c mut PgConnection),
}

/// What repository functions run on: a connection from [`super::Store::read`] or a transaction
/// from [`super::Store::write`], of either engine.
pub trait Conn: Send {
    /// The underlying connection, for one call.
    fn db(&mut self) -> DbRef<'_>;

    /// The engine it runs on.
    fn backend(&mut self) -> Backend {
        match self.db() {
            DbRef::Sqlite(_) => Backend::Sqlite,
            DbRef::Postgres(_) => Backend::Postgres,
        }
    }
}

/// A pooled connection for reads.
#[derive(Debug)]
pub enum Connection {
    /// On SQLite.
    Sqlite(PoolConnection<Sqlite>),
    /// On PostgreSQL.
    Postgres(PoolConnection<Postgres>),
}

impl Conn for Connection {
    fn db(&mut self) -> DbRef<'_> {
        match self {
            Self::Sqlite(conn) => DbRef::Sqlite(&mut *conn),
            Self::Postgres(conn) => DbRef::Postgres(&mut *conn),
        }
    }
}

/// A write transaction; dropped without [`Transaction::commit`], it rolls back.
#[derive(Debug)]
pub enum Transaction {
    /// On SQLite.
    Sqlite(sqlx::Transaction<'static, Sqlite>),
    /// On PostgreSQL.
    Postgres(sqlx::Transaction<'static, Postgres>),
}

impl Transaction {
    /// Commits everything written through it.
    pub async fn commit(self) -> Result<(), sqlx::Error> {
        match self {
            Self::Sqlite(tx) => tx.commit().await,
            Self::Postgres(tx) => tx.commit().await,
        }
    }

    /// Rolls back everything written through it.
    pub async fn rollback(self) -> Result<(), sqlx::Error> {
        match self {
            Self::Sqlite(tx) => tx.rollback().await,
            Self::Postgres(tx) => tx.rollback().await,
        }
    }
}

impl Conn for Transaction {
    fn db(&mut self) -> DbRef<'_> {
        match self {
            Self::Sqlite(tx) => DbRef::Sqlite(&mut *tx),
            Self::Postgres(tx) => DbRef::Postgres(&mut *tx),
        }
    }
}

impl Conn for DbRef<'_> {
    fn db(&mut self) -> DbRef<'_> {
        match self {
            Self::Sqlite(conn) => DbRef::Sqlite(conn),
            Self::Postgres(conn) => DbRef::Postgres(conn),
        }
    }
}

/// Runs `$body` with `$c` bound to the engine's own connection (`&mut SqliteConnection` or
/// `&mut PgConnection`), expanded once per engine.
macro_rules! on {
    ($conn:expr, $c:ident => $body:expr) => {
        match $crate::store::db::Conn::db(&mut *$conn) {
            $crate::store::db::DbRef::Sqlite($c) => $body,
            $crate::store::db::DbRef::Postgres($c) => $body,
        }
    };
}
pub(crate) use on;

/// A statement written once for both engines, with `{fragments}` where the dialects differ
/// (see the module's documentation); each engine's text is made once, on first use.
#[derive(Debug)]
pub(crate) struct Sql {
    template: &'static str,
    expanded: [OnceLock<String>; 2],
}

impl Sql {
    /// The statement `template`.
    pub(crate) const fn new(template: &'static str) -> Self {
        Self {
            template,
            expanded: [OnceLock::new(), OnceLock::new()],
        }
    }

    /// Its text for `backend`.
    pub(crate) fn on(&'static self, backend: Backend) -> &'static str {
        let slot = match backend {
            Backend::Sqlite => &self.expanded[0],
            Backend::Postgres => &self.expanded[1],
        };
        slot.get_or_init(|| expand(self.template, backend))
    }
}

/// `template` with each `{name arg}` replaced by the fragment of `backend`.
fn expand(template: &str, backend: Backend) -> String {
    let mut out = String::with_capacity(template.len() + 64);
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let close = rest[open..]
            .find('}')
            .map(|at| open + at)
            .unwrap_or_else(|| panic!("unclosed fragment in {template:?}"));
        let inner = &rest[open + 1..close];
        let (name, arg) = inner.split_once(' ').unwrap_or((inner, ""));
        out.push_str(&backend.fragment(name, arg));
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// A column type both engines decode (text, 64-bit integers, doubles, bytes, booleans and
/// their `Option`s).
pub(crate) trait Value:
    for<'r> sqlx::Decode<'r, Sqlite>
    + sqlx::Type<Sqlite>
    + for<'r> sqlx::Decode<'r, Postgres>
    + sqlx::Type<Postgres>
{
}

impl<T> Value for T where
    T: for<'r> sqlx::Decode<'r, Sqlite>
        + sqlx::Type<Sqlite>
        + for<'r> sqlx::Decode<'r, Postgres>
        + sqlx::Type<Postgres>
{
}

/// A row of either engine, read by column name.
pub(crate) trait StoreRow {
    /// The value of `column`.
    fn try_get<T: Value>(&self, column: &str) -> Result<T, sqlx::Error>;
}

impl StoreRow for SqliteRow {
    fn try_get<T: Value>(&self, column: &str) -> Result<T, sqlx::Error> {
        sqlx::Row::try_get(self, column)
    }
}

impl StoreRow for PgRow {
    fn try_get<T: Value>(&self, column: &str) -> Result<T, sqlx::Error> {
        sqlx::Row::try_get(self, column)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_name_their_engine() {
        let sqlite = |text: &str| Location::from_str(text).unwrap();
        assert_eq!(
            sqlite("cycletune.db"),
            Location::Sqlite("cycletune.db".into())
        );
        assert_eq!(
            sqlite("sqlite:data/c.db"),
            Location::Sqlite("data/c.db".into())
        );
        assert_eq!(
            sqlite("sqlite:///var/c.db"),
            Location::Sqlite("/var/c.db".into())
        );
        let url = "postgres://cycletune:secret@db:5432/plant";
        assert_eq!(sqlite(url), Location::Postgres(url.to_owned()));
        assert_eq!(
            sqlite(url).to_string(),
            "postgres://cycletune:***@db:5432/plant"
        );
        assert_eq!(sqlite("postgresql://db/plant").backend(), Backend::Postgres);
        assert!(Location::from_str("sqlite:").is_err());
        assert!(Location::from_str("sqlite:c.db?mode=ro").is_err());
        assert_eq!(
            sqlite("POSTGRES://db/plant"),
            Location::Postgres("POSTGRES://db/plant".to_owned())
        );
    }

    #[test]
    fn no_password_reaches_a_log() {
        let shown = |url: &str| {
            let location = Location::Postgres(url.to_owned());
            let (display, debug) = (location.to_string(), format!("{location:?}"));
            for text in [&display, &debug] {
                assert!(!text.contains("s3cret") && !text.contains("ss@"), "{text}");
            }
            display
        };
        // A password with an `@`: the user part ends at the last one.
        assert_eq!(
            shown("postgres://u:p%40ss@db/plant"),
            "postgres://u:***@db/plant"
        );
        assert!(shown("postgres://u:p@ss@db/plant").ends_with("@db/plant"));
        assert_eq!(
            shown("postgres://u@db/plant?password=s3cret&sslmode=require"),
            "postgres://u@db/plant?password=***&sslmode=require"
        );
        assert_eq!(shown("postgres://db/plant"), "postgres://db/plant");
        assert!(!shown("postgres://u:s3cret@[db/plant").contains("db"));
    }

    #[test]
    fn templates_expand_per_engine() {
        let template = "update t set at = {now}, until = {later $2} where {instr}(a, $1) > 0";
        assert_eq!(
            expand("{lower name}", Backend::Postgres),
            "translate(name, 'ABCDEFGHIJKLMNOPQRSTUVWXYZ', 'abcdefghijklmnopqrstuvwxyz')"
        );
        assert_eq!(expand("{lower $3}", Backend::Sqlite), "lower($3)");
        assert_eq!(
            expand("id in {keys $1}", Backend::Sqlite),
            "id in (select value from json_each($1))"
        );
        let sqlite = expand(template, Backend::Sqlite);
        assert_eq!(
            sqlite,
            "update t set at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), until = \
             strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '+' || $2 || ' seconds') where instr(a, $1) > 0"
        );
        let postgres = expand(template, Backend::Postgres);
        assert!(postgres.contains("strpos(a, $1)"), "{postgres}");
        assert!(
            postgres.contains("+ $2 * interval '1 second'"),
            "{postgres}"
        );
    }
}
