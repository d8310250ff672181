use std::path::PathBuf;

use thiserror::Error;

/// Why the database could not do what was asked.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StoreError {
    /// The database file could not be opened or created.
    #[error("cannot open the database {}: {source}", .path.display())]
    Open {
        /// The database file.
        path: PathBuf,
        /// The driver's error.
        source: sqlx::Error,
    },
    /// The database file cannot be opened or created where it is: most often a directory the
    /// service's user may not write to.
    #[error(
        "cannot open the database {}: {source}; the user running cycletune must be able to \
         write to its directory (in the container image: uid 10001, see the README's Docker \
         section)",
        .path.display()
    )]
    NotWritable {
        /// The database file.
        path: PathBuf,
        /// The driver's error.
        source: sqlx::Error,
    },
    /// The PostgreSQL server could not be reached, or refused the connection.
    #[error("cannot connect to the database {location}: {source}")]
    Connect {
        /// The database's URL, without its password.
        location: String,
        /// The driver's error.
        source: sqlx::Error,
    },
    /// A migration failed at start-up.
    #[error("cannot migrate the database: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    /// A query failed.
    #[error("database error: {0}")]
    Database(#[from] sqlx::Error),
    /// A stored row cannot be read back into its type.
    #[error("stored {table} {id} is unreadable: {reason}")]
    Corrupt {
        /// Table of the row.
        table: &'static str,
        /// Key of the row.
        id: i64,
        /// What failed.
        reason: String,
    },
    /// The group commit of session progress failed, or its writer has stopped.
    #[error("database write failed: {0}")]
    Writer(String),
    /// A write of a session's progress started from a revision the session no longer has:
    /// another replica wrote it in between.
    #[error("session {session_id} moved on to revision {revision} meanwhile")]
    Stale {
        /// Key of the session.
        session_id: i64,
        /// Its revision now.
        revision: i64,
    },
    /// A write of a session's progress found no session to write: it was deleted meanwhile.
    #[error("database write failed: session {session_id} vanished")]
    Vanished {
        /// Key of the session.
        session_id: i64,
    },
    /// A value could not be serialized for storage.
    #[error("cannot encode a value for storage: {0}")]
    Encode(String),
}

impl StoreError {
    /// Whether the database refused a write for a unique key or index; the same on both engines
    /// (SQLite's extended code 2067 or 1555, PostgreSQL's SQLSTATE 23505).
    pub fn is_unique_violation(&self) -> bool {
        match self {
            Self::Database(err) => err
                .as_database_error()
                .is_some_and(|err| err.is_unique_violation()),
            _ => false,
        }
    }
}
