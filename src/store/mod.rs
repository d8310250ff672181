//! Storage of cycletune in one SQLite file, through sqlx.
//!
//! The database is created if missing, runs in WAL mode with foreign keys on and a busy timeout,
//! and is migrated at start-up from `migrations/`. Each resource has its repository module
//! ([`cells`], [`tasks`]): free functions over a `&mut SqliteConnection`, so that one HTTP
//! request reads and writes through one transaction and nothing is written when it fails.
//!
//! **One writer, many readers.** SQLite lets one transaction write at a time; writers on a pool
//! of connections sleep on that lock in its busy handler. So every write of the service goes
//! through one connection ([`Store::write`] waits for it, in order, without sleeping), and reads
//! use a pool of their own ([`Store::read`]), which WAL lets run beside the writer. The
//! measurements of all sessions go through one writer task ([`Store::commit_progress`]) that
//! commits whatever has queued up while the previous commit ran in one transaction (group
//! commit), and answers each request only once its transaction has committed.
//!
//! Adding a resource (sessions, measurements): a new migration file `migrations/NNNN_<name>.sql`,
//! a module here with its record type and functions, and a `pub mod` line below.

pub mod audit;
pub mod cells;
pub mod encoding;
mod error;
mod rows;
pub mod sessions;
pub mod tasks;
pub mod tokens;
mod writer;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use sqlx::pool::PoolConnection;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Sqlite, SqlitePool, Transaction};

pub use error::StoreError;
pub use writer::{MAX_GROUP, ProgressWrite};

/// How long a connection waits for another writer before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(5);

/// Largest number of open SQLite connections for reads; WAL lets them run beside the writer.
pub const MAX_CONNECTIONS: u32 = 8;

/// The migrations under `migrations/`, embedded in the binary.
pub static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations");

/// Handle to the database; cheap to clone.
#[derive(Debug, Clone)]
pub struct Store {
    /// Connections for reads.
    pool: SqlitePool,
    /// The one connection that writes.
    writer: SqlitePool,
    /// The group-commit queue of session progress.
    progress: writer::Queue,
    path: PathBuf,
    /// Changes made through this process, counted to answer unchanged lists cheaply.
    changes: Arc<AtomicU64>,
}

impl Store {
    /// Opens (creating it if missing) and migrates the database file at `path`.
    pub async fn open(path: &Path) -> Result<Self, StoreError> {
        let options = SqliteConnectOptions::new()
            .filename(path)
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            // NORMAL is durable across application crashes in WAL mode; only a power loss may
            // drop the last transactions.
            .synchronous(SqliteSynchronous::Normal)
            .foreign_keys(true)
            .busy_timeout(BUSY_TIMEOUT);
        let open_error = |source| StoreError::Open {
            path: path.to_owned(),
            source,
        };
        // The writer first: it creates the file, and migrates it before any reader opens.
        let writer = SqlitePoolOptions::new()
            .max_connections(1)
            .min_connections(1)
            .idle_timeout(None)
            .max_lifetime(None)
            .connect_with(options.clone())
            .await
            .map_err(open_error)?;
        MIGRATOR.run(&writer).await?;
        let pool = SqlitePoolOptions::new()
            .max_connections(MAX_CONNECTIONS)
            .connect_with(options)
            .await
            .map_err(open_error)?;
        Ok(Self {
            progress: writer::Queue::spawn(writer.clone()),
            pool,
            writer,
            path: path.to_owned(),
            changes: Arc::new(AtomicU64::new(0)),
        })
    }

    /// Counts a change that is now visible to readers (a committed write, a session's new
    /// view); call it after the change, never before.
    pub fn note_change(&self) {
        self.changes.fetch_add(1, Ordering::Release);
    }

    /// How many changes [`Store::note_change`] has counted: equal counts read before two
    /// answers mean nothing changed in between.
    pub fn changes(&self) -> u64 {
        self.changes.load(Ordering::Acquire)
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The pool of read connections, for repositories that need more than one connection.
    pub fn pool(&self) -> &SqlitePool {
        &self.pool
    }

    /// A connection for reads.
    pub async fn read(&self) -> Result<PoolConnection<Sqlite>, StoreError> {
        Ok(self.pool.acquire().await?)
    }

    /// A write transaction on the one write connection, once the writes before it are done;
    /// it takes the write lock at once, so that what it reads stays current until it commits.
    /// Dropped without `commit`, it rolls back.
    pub async fn write(&self) -> Result<Transaction<'static, Sqlite>, StoreError> {
        Ok(self.writer.begin_with("begin immediate").await?)
    }

    /// Stores what a measurement or an operator's command made of a session (the measurement,
    /// if any, and the session's row), grouped with the other sessions' writes queued meanwhile
    /// in one transaction; returns the row's new `updated_at` once that transaction has
    /// committed, `None` if there is no such session. Nothing of it is stored on an error.
    pub async fn commit_progress(
        &self,
        write: ProgressWrite,
    ) -> Result<Option<String>, StoreError> {
        self.progress.submit(write).await
    }

    /// Closes every connection, checkpointing the WAL.
    pub async fn close(&self) {
        self.pool.close().await;
        self.writer.close().await;
    }
}

/// Parses a JSON column of a stored row.
pub(crate) fn from_column<T: serde::de::DeserializeOwned>(
    table: &'static str,
    id: i64,
    column: &'static str,
    text: &str,
) -> Result<T, StoreError> {
    serde_json::from_str(text).map_err(|err| StoreError::Corrupt {
        table,
        id,
        reason: format!("column {column}: {err}"),
    })
}

/// Serializes a value for a JSON column.
pub(crate) fn to_column(value: &impl serde::Serialize) -> Result<String, StoreError> {
    serde_json::to_string(value).map_err(|err| StoreError::Encode(err.to_string()))
}
