//! Storage of cycletune, through sqlx: one SQLite file (the default), or a PostgreSQL database.
//!
//! A SQLite database is created if missing, runs in WAL mode with foreign keys on and a busy
//! timeout; a PostgreSQL database must exist. Either is migrated at start-up, from
//! `migrations/` (SQLite) or `migrations/postgres/` (the same steps, numbered alike, in
//! PostgreSQL's dialect). Each resource has its repository module ([`cells`], [`tasks`]): free
//! functions over a [`Conn`] (a connection or a transaction, of either engine: [`db`]), so that
//! one HTTP request reads and writes through one transaction and nothing is written when it
//! fails.
//!
//! **One writer, many readers.** SQLite lets one transaction write at a time; writers on a pool
//! of connections sleep on that lock in its busy handler. So every write of the service goes
//! through one connection ([`Store::write`] waits for it, in order, without sleeping), and reads
//! use a pool of their own ([`Store::read`]), which WAL lets run beside the writer. The
//! measurements of all sessions go through one writer task ([`Store::commit_progress`]) that
//! commits whatever has queued up while the previous commit ran in one transaction (group
//! commit), and answers each request only once its transaction has committed.
//!
//! PostgreSQL keeps the same design: one write connection, so that the writes of a process are
//! as serial as on SQLite, and a pool for reads, which see committed data only. Several
//! replicas may share one PostgreSQL database: every write transaction holds the advisory lock
//! [`WRITE_LOCK`], so that what it reads stays current until it commits whichever replica
//! writes, and announces itself to the other replicas (LISTEN/NOTIFY, [`Store::listener`]).
//!
//! Adding a resource (sessions, measurements): a new migration file `migrations/NNNN_<name>.sql`
//! and its PostgreSQL twin `migrations/postgres/NNNN_<name>.sql`, a module here with its record
//! type and functions, and a `pub mod` line below.

pub mod audit;
pub mod cells;
pub mod db;
pub mod encoding;
mod error;
mod rows;
pub mod sessions;
pub mod tasks;
pub mod tokens;
mod writer;

use std::path::Path;
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use sqlx::pool::PoolOptions;
use sqlx::postgres::{PgConnectOptions, PgPool};
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqliteSynchronous};
use sqlx::{Database, Pool, Postgres, Sqlite, SqlitePool};

pub use db::{Backend, Conn, Connection, Location, Transaction};
pub use error::StoreError;
pub use writer::{MAX_GROUP, ProgressWrite};

/// How long a connection waits for another writer before giving up.
pub const BUSY_TIMEOUT: Duration = Duration::from_secs(5);

/// How long a request waits for a connection of either pool, on either engine; writes queue for
/// the one write connection, a group commit at a time.
pub const POOL_TIMEOUT: Duration = Duration::from_secs(30);

/// Largest number of open connections for reads; WAL lets SQLite's run beside the writer.
pub const MAX_CONNECTIONS: u32 = 8;

/// The SQLite migrations under `migrations/`, embedded in the binary.
pub static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations");

/// The PostgreSQL migrations under `migrations/postgres/`, embedded in the binary.
pub static POSTGRES_MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations/postgres");

/// The one write connection of a store, on either engine: kept open for the process's life.
fn writer_options<DB: Database>() -> PoolOptions<DB> {
    PoolOptions::new()
        .max_connections(1)
        .min_connections(1)
        .idle_timeout(None)
        .max_lifetime(None)
        .acquire_timeout(POOL_TIMEOUT)
}

/// The read connections of a store, on either engine.
fn reader_options<DB: Database>() -> PoolOptions<DB> {
    PoolOptions::new()
        .max_connections(MAX_CONNECTIONS)
        .acquire_timeout(POOL_TIMEOUT)
}

/// Names a connection pool of the store in the metrics: `read` or `write`.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct PoolLabel {
    /// `read` (the readers' pool) or `write` (the one write connection).
    pub pool: &'static str,
}

/// Time spent waiting for a connection, per pool [s].
pub type PoolWaits = Family<PoolLabel, Histogram, fn() -> Histogram>;

fn pool_wait_histogram() -> Histogram {
    // 0.1 ms to about 6 s: beyond the busy timeout a wait has failed anyway.
    Histogram::new(exponential_buckets(1e-4, 3.0, 11))
}

/// How many connections a pool holds now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoolUsage {
    /// `read` or `write`.
    pub pool: &'static str,
    /// Open connections.
    pub open: u32,
    /// Open connections no request holds.
    pub idle: u32,
    /// Most connections the pool opens.
    pub max: u32,
}

/// The connections of a store, on either engine: a pool for reads and the one that writes.
#[derive(Debug, Clone)]
enum Pools {
    Sqlite { read: SqlitePool, write: SqlitePool },
    Postgres { read: PgPool, write: PgPool },
}

/// The PostgreSQL advisory lock every write transaction of every replica holds until it ends
/// ("cycletun" in ASCII): the writes of all replicas on one database are as serial as those of
/// one process on SQLite.
pub const WRITE_LOCK: i64 = 0x6379_636c_6574_756e;

/// The PostgreSQL channel on which a replica announces a write of a session's progress
/// (payload `REPLICA:SESSION`).
pub const SESSION_CHANNEL: &str = "cycletune_session";

/// The PostgreSQL channel on which a replica announces any other write (payload `REPLICA`).
pub const CHANGE_CHANNEL: &str = "cycletune_change";

impl Pools {
    /// A transaction on the write connection, once the writes before it are done. On SQLite it
    /// takes the write lock at once (`begin immediate`); on PostgreSQL the one connection makes
    /// the writes of this process serial, and the advisory lock [`WRITE_LOCK`] those of all
    /// replicas of the database.
    async fn begin_write(&self) -> Result<Transaction, sqlx::Error> {
        Ok(match self {
            Self::Sqlite { write, .. } => {
                Transaction::Sqlite(write.begin_with("begin immediate").await?)
            }
            Self::Postgres { write, .. } => {
                let mut tx = write.begin().await?;
                // Held to the commit or rollback: what this transaction reads stays what every
                // replica sees until then.
                sqlx::query("select pg_advisory_xact_lock($1)")
                    .bind(WRITE_LOCK)
                    .execute(&mut *tx)
                    .await?;
                Transaction::Postgres(tx)
            }
        })
    }
}

/// Handle to the database; cheap to clone.
#[derive(Debug, Clone)]
pub struct Store {
    pools: Pools,
    /// The group-commit queue of session progress.
    progress: writer::Queue,
    /// Waits for a connection, for `/metrics`.
    waits: PoolWaits,
    location: Location,
    /// Changes made through this process, counted to answer unchanged lists cheaply.
    changes: Arc<AtomicU64>,
    /// Writes other replicas announced, other than of a session's progress.
    foreign: Arc<AtomicU64>,
    /// This process's key in the `replica` table, once it has registered.
    replica: Arc<tokio::sync::OnceCell<i64>>,
    /// Leases of sessions this replica took from another replica, or from none.
    takeovers: Counter,
}

const READ: PoolLabel = PoolLabel { pool: "read" };
const WRITE: PoolLabel = PoolLabel { pool: "write" };

impl Store {
    /// Opens and migrates the database at `location`: a SQLite file (created if missing) or a
    /// PostgreSQL database (which must exist).
    pub async fn connect(location: &Location) -> Result<Self, StoreError> {
        match location {
            Location::Sqlite(path) => Self::open(path).await,
            Location::Postgres(url) => Self::open_postgres(url).await,
        }
    }

    /// Opens (creating it if missing) and migrates the SQLite database file at `path`.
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
        let open_error = |source: sqlx::Error| {
            // SQLITE_CANTOPEN: most often a directory this user may not write to (a host folder
            // mounted into the container, owned by another user).
            let cannot_open = source
                .as_database_error()
                .and_then(|err| err.code())
                .is_some_and(|code| code == "14");
            if cannot_open {
                StoreError::NotWritable {
                    path: path.to_owned(),
                    source,
                }
            } else {
                StoreError::Open {
                    path: path.to_owned(),
                    source,
                }
            }
        };
        // The writer first: it creates the file, and migrates it before any reader opens.
        let writer = writer_options::<Sqlite>()
            .connect_with(options.clone())
            .await
            .map_err(open_error)?;
        MIGRATOR.run(&writer).await?;
        let pool = reader_options::<Sqlite>()
            .connect_with(options)
            .await
            .map_err(open_error)?;
        Ok(Self::with(
            Pools::Sqlite {
                read: pool,
                write: writer,
            },
            Location::Sqlite(path.to_owned()),
        ))
    }

    /// Connects to and migrates the PostgreSQL database at `url` (`postgres://user@host/db`).
    pub async fn open_postgres(url: &str) -> Result<Self, StoreError> {
        let location = Location::Postgres(url.to_owned());
        let connect_error = |source: sqlx::Error| StoreError::Connect {
            location: location.to_string(),
            source,
        };
        let options = PgConnectOptions::from_str(url)
            .map_err(connect_error)?
            .application_name("cycletune");
        let writer = writer_options::<Postgres>()
            .connect_with(options.clone())
            .await
            .map_err(connect_error)?;
        POSTGRES_MIGRATOR.run(&writer).await?;
        let pool = reader_options::<Postgres>()
            .connect_with(options)
            .await
            .map_err(connect_error)?;
        Ok(Self::with(
            Pools::Postgres {
                read: pool,
                write: writer,
            },
            location,
        ))
    }

    /// The store on `pools`, with its group-commit writer started.
    fn with(pools: Pools, location: Location) -> Self {
        let waits = PoolWaits::new_with_constructor(pool_wait_histogram as fn() -> Histogram);
        let takeovers = Counter::default();
        Self {
            progress: writer::Queue::spawn(
                pools.clone(),
                waits.get_or_create_owned(&WRITE),
                takeovers.clone(),
            ),
            pools,
            waits,
            location,
            changes: Arc::new(AtomicU64::new(0)),
            foreign: Arc::new(AtomicU64::new(0)),
            replica: Arc::new(tokio::sync::OnceCell::new()),
            takeovers,
        }
    }

    /// Counts a write another replica announced (a cell, a task, a session started...), other
    /// than of a session's progress; also a change, as [`Self::note_change`].
    pub fn note_foreign_change(&self) {
        self.foreign.fetch_add(1, Ordering::Release);
        self.note_change();
    }

    /// Writes other replicas announced so far, other than of a session's progress.
    pub fn foreign_changes(&self) -> u64 {
        self.foreign.load(Ordering::Acquire)
    }

    /// This process's key among the replicas of the database, registering it on first use.
    pub async fn replica_id(&self) -> Result<i64, StoreError> {
        self.replica
            .get_or_try_init(|| async {
                let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
                    .map(|name| name.trim().to_owned())
                    .unwrap_or_else(|_| "unknown".to_owned());
                let mut tx = self.pools.begin_write().await?;
                let id = sessions::register_replica(&mut tx, &host, std::process::id()).await?;
                tx.commit().await?;
                tracing::info!(replica_id = id, host, "replica registered");
                Ok(id)
            })
            .await
            .copied()
    }

    /// This process's replica key if it has registered (it has written a session), else `None`.
    pub fn known_replica_id(&self) -> Option<i64> {
        self.replica.get().copied()
    }

    /// Leases of sessions this replica took from another replica (or from none, for sessions
    /// stored before replicas), as `/metrics` shows them.
    pub fn lease_takeovers(&self) -> &Counter {
        &self.takeovers
    }

    /// A connection that receives the other replicas' announcements of their writes, on
    /// PostgreSQL; `None` on SQLite, where this process is the only one.
    pub async fn listener(&self) -> Result<Option<sqlx::postgres::PgListener>, StoreError> {
        let Pools::Postgres { read, .. } = &self.pools else {
            return Ok(None);
        };
        let mut listener = sqlx::postgres::PgListener::connect_with(read).await?;
        listener
            .listen_all([SESSION_CHANNEL, CHANGE_CHANNEL])
            .await?;
        Ok(Some(listener))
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

    /// Where the database is.
    pub fn location(&self) -> &Location {
        &self.location
    }

    /// The engine the database runs on.
    pub fn backend(&self) -> Backend {
        self.location.backend()
    }

    /// The migrations this binary applies to its engine.
    pub fn migrator(&self) -> &'static sqlx::migrate::Migrator {
        match self.backend() {
            Backend::Sqlite => &MIGRATOR,
            Backend::Postgres => &POSTGRES_MIGRATOR,
        }
    }

    /// A connection for reads.
    pub async fn read(&self) -> Result<Connection, StoreError> {
        let start = Instant::now();
        let conn = match &self.pools {
            Pools::Sqlite { read, .. } => read.acquire().await.map(Connection::Sqlite),
            Pools::Postgres { read, .. } => read.acquire().await.map(Connection::Postgres),
        };
        self.waits
            .get_or_create(&READ)
            .observe(start.elapsed().as_secs_f64());
        Ok(conn?)
    }

    /// A write transaction on the one write connection, once the writes before it are done,
    /// so that what it reads stays current until it commits. Dropped without `commit`, it
    /// rolls back.
    ///
    /// On PostgreSQL its commit also tells the other replicas that something changed (their
    /// fleet views and listings are then read anew).
    pub async fn write(&self) -> Result<Transaction, StoreError> {
        let start = Instant::now();
        let tx = self.pools.begin_write().await;
        self.waits
            .get_or_create(&WRITE)
            .observe(start.elapsed().as_secs_f64());
        let mut tx = tx?;
        if let Transaction::Postgres(tx) = &mut tx {
            // Delivered at the commit only, and not at all on a rollback.
            let replica = self.known_replica_id().unwrap_or(0).to_string();
            sqlx::query("select pg_notify($1, $2)")
                .bind(CHANGE_CHANNEL)
                .bind(replica)
                .execute(&mut **tx)
                .await?;
        }
        Ok(tx)
    }

    /// Whether the database answers a query.
    pub async fn ping(&self) -> Result<(), StoreError> {
        let mut conn = self.read().await?;
        db::on!(&mut conn, c => sqlx::query("select 1").execute(c).await.map(drop))?;
        Ok(())
    }

    /// Waits for a connection so far, per pool, as `/metrics` shows them.
    pub fn pool_waits(&self) -> &PoolWaits {
        &self.waits
    }

    /// Open, idle and most connections of the read pool and of the write connection.
    pub fn pool_usage(&self) -> [PoolUsage; 2] {
        fn usage<DB: Database>(pool: &'static str, of: &Pool<DB>) -> PoolUsage {
            PoolUsage {
                pool,
                open: of.size(),
                idle: u32::try_from(of.num_idle()).unwrap_or(u32::MAX),
                max: of.options().get_max_connections(),
            }
        }
        match &self.pools {
            Pools::Sqlite { read, write } => [usage(READ.pool, read), usage(WRITE.pool, write)],
            Pools::Postgres { read, write } => [usage(READ.pool, read), usage(WRITE.pool, write)],
        }
    }

    /// What keeps the database's schema from being the one this binary expects, one line per
    /// migration: not applied, applied with other contents, failed half-way, or unknown to this
    /// binary (a newer cycletune migrated the database). Empty when the schema is the expected one.
    pub async fn schema_mismatches(&self) -> Result<Vec<String>, StoreError> {
        let mut conn = self.read().await?;
        // The migrator's table (`_sqlx_migrations`, the default this store never changes), in
        // the schema the connection works in.
        let has_table = match conn.backend() {
            Backend::Sqlite => {
                "select exists (select 1 from sqlite_master where type = 'table' \
                 and name = '_sqlx_migrations')"
            }
            Backend::Postgres => "select to_regclass('_sqlx_migrations') is not null",
        };
        let has_table: bool =
            db::on!(&mut conn, c => sqlx::query_scalar(has_table).fetch_one(c).await?);
        let applied: Vec<(i64, Vec<u8>, bool)> = if has_table {
            db::on!(&mut conn, c => {
                sqlx::query_as(
                    "select version, checksum, success from _sqlx_migrations order by version",
                )
                .fetch_all(c)
                .await?
            })
        } else {
            Vec::new()
        };
        let expected: Vec<&sqlx::migrate::Migration> = self
            .migrator()
            .iter()
            .filter(|migration| !migration.migration_type.is_down_migration())
            .collect();
        let mut mismatches = Vec::new();
        for migration in &expected {
            let name = format!(
                "migration {} ({})",
                migration.version, migration.description
            );
            match applied
                .iter()
                .find(|(version, ..)| *version == migration.version)
            {
                None => mismatches.push(format!("{name} is not applied")),
                Some((_, _, false)) => mismatches.push(format!("{name} failed half-way")),
                Some((_, checksum, true)) if *checksum != *migration.checksum => {
                    mismatches.push(format!("{name} was applied with other contents"))
                }
                Some(_) => {}
            }
        }
        for (version, ..) in &applied {
            if !expected
                .iter()
                .any(|migration| migration.version == *version)
            {
                mismatches.push(format!(
                    "migration {version} is applied but unknown to this cycletune (a newer \
                     version migrated the database)"
                ));
            }
        }
        Ok(mismatches)
    }

    /// Stores what a measurement or an operator's command made of a session (the measurement,
    /// if any, and the session's row), grouped with the other sessions' writes queued meanwhile
    /// in one transaction; returns the row's new `updated_at`, revision and lease token once
    /// that transaction has committed, `None` if there is no such session, and
    /// [`StoreError::Stale`] if another replica wrote the session since `write.revision`.
    /// Nothing of it is stored on an error.
    pub async fn commit_progress(
        &self,
        write: ProgressWrite,
    ) -> Result<Option<sessions::Advanced>, StoreError> {
        self.progress.submit(write).await
    }

    /// Closes every connection, checkpointing SQLite's WAL.
    pub async fn close(&self) {
        match &self.pools {
            Pools::Sqlite { read, write } => {
                read.close().await;
                write.close().await;
            }
            Pools::Postgres { read, write } => {
                read.close().await;
                write.close().await;
            }
        }
    }
}

/// Parses a JSON column of a stored row.
pub(crate) fn from_column<T: serde::de::DeserializeOwned>(
    table: &'static str,
    id: i64,
    column: &'static str,
    text: String,
) -> Result<T, StoreError> {
    serde_json::from_str(&text).map_err(|err| StoreError::Corrupt {
        table,
        id,
        reason: format!("column {column}: {err}"),
    })
}

/// Serializes a value for a JSON column.
pub(crate) fn to_column(value: &impl serde::Serialize) -> Result<String, StoreError> {
    serde_json::to_string(value).map_err(|err| StoreError::Encode(err.to_string()))
}
