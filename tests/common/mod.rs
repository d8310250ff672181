//! A real cycletune server for integration tests: random port, a fresh database, a reqwest
//! client, and a direct view of the database to check that failed requests wrote nothing.
//!
//! The database is a temporary SQLite file, or, with `CYCLETUNE_TEST_BACKEND=postgres`, a
//! PostgreSQL database of its own on the server `CYCLETUNE_TEST_POSTGRES` names
//! (`postgres://postgres@127.0.0.1:5432` by default), created for the test and dropped after
//! it: the same tests run on both engines (`.ci/run` runs the store-touching ones twice).
//!
//! The server needs a token for every request, as on a plant's network: an admin, an engineer
//! and a viewer token are created before it starts, and `client` sends the engineer's. Tests of
//! access control use `send_as` with any token, or none.
#![allow(dead_code)]

pub mod events;
pub mod process;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use cycletune::api::{self, AppState, AuthMode, AuthSettings, Settings};
use cycletune::store::tokens::{self, NewToken, Role};
use cycletune::store::{Backend, Connection, Location, Store};
use reqwest::Method;
use serde_json::Value;
use sqlx::{Connection as _, Row};
use tokio::sync::oneshot;
use tokio::task::JoinHandle;

/// The engine the tests run on: PostgreSQL with `CYCLETUNE_TEST_BACKEND=postgres`, SQLite
/// otherwise.
pub fn backend() -> Backend {
    match std::env::var("CYCLETUNE_TEST_BACKEND").as_deref() {
        Ok("postgres") => Backend::Postgres,
        Ok("sqlite" | "") | Err(_) => Backend::Sqlite,
        Ok(other) => panic!("CYCLETUNE_TEST_BACKEND={other:?}: sqlite or postgres"),
    }
}

/// The PostgreSQL server of the tests, without a database name.
pub fn postgres_server() -> String {
    std::env::var("CYCLETUNE_TEST_POSTGRES")
        .unwrap_or_else(|_| "postgres://postgres@127.0.0.1:5432".to_owned())
}

/// Runs `sql` on the PostgreSQL server's maintenance database `test`, from a thread of its own
/// (so that it can run where no runtime may block, in a drop).
fn on_postgres_server(sql: String) -> Result<(), String> {
    let url = format!("{}/test", postgres_server());
    std::thread::spawn(move || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("a runtime")
            .block_on(async {
                let mut conn = sqlx::PgConnection::connect(&url)
                    .await
                    .map_err(|err| format!("the PostgreSQL server at {url}: {err}"))?;
                let done = sqlx::raw_sql(sqlx::AssertSqlSafe(sql.clone()))
                    .execute(&mut conn)
                    .await
                    .map(drop)
                    .map_err(|err| format!("{sql}: {err}"));
                let _ = conn.close().await;
                done
            })
    })
    .join()
    .map_err(|_| "the PostgreSQL statement's thread panicked".to_owned())?
}

/// A test's directory and database: `cycletune.db` in a temporary directory, or a fresh
/// PostgreSQL database, dropped with it. Servers restarted on the same `TestDir` find the data
/// of the ones before.
pub struct TestDir {
    dir: tempfile::TempDir,
    database: Location,
    /// The PostgreSQL database to drop at the end.
    postgres: Option<String>,
}

impl TestDir {
    /// A fresh directory and database on the tests' engine.
    pub fn new() -> Self {
        Self::on(backend())
    }

    /// A fresh directory and database on `engine`, whatever the tests' engine.
    pub fn on(engine: Backend) -> Self {
        let dir = tempfile::tempdir().expect("temporary directory");
        match engine {
            Backend::Sqlite => Self {
                database: Location::Sqlite(dir.path().join("cycletune.db")),
                dir,
                postgres: None,
            },
            Backend::Postgres => {
                static CREATED: AtomicU64 = AtomicU64::new(0);
                let nanos = std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .unwrap()
                    .subsec_nanos();
                let name = format!(
                    "cycletune_test_{}_{}_{nanos}",
                    std::process::id(),
                    CREATED.fetch_add(1, Ordering::Relaxed)
                );
                on_postgres_server(format!("create database {name}"))
                    .unwrap_or_else(|err| panic!("{err}"));
                Self {
                    database: Location::Postgres(format!("{}/{name}", postgres_server())),
                    dir,
                    postgres: Some(name),
                }
            }
        }
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// The database.
    pub fn database(&self) -> &Location {
        &self.database
    }

    /// The database as `cycletune serve --database` takes it: a path or a URL.
    pub fn database_arg(&self) -> String {
        match &self.database {
            Location::Sqlite(path) => path.display().to_string(),
            Location::Postgres(url) => url.clone(),
        }
    }
}

impl Default for TestDir {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        if let Some(name) = self.postgres.take() {
            // Forced: a server killed by its test may have left connections behind.
            // A failure is told, not raised: a panic here, while a failed test unwinds, would
            // abort the whole test binary.
            if let Err(err) =
                on_postgres_server(format!("drop database if exists {name} with (force)"))
            {
                eprintln!("test database {name} left behind: {err}");
            }
        }
    }
}

/// The secrets of the tokens a test server starts with.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Tokens {
    /// An admin token.
    pub admin: String,
    /// An engineer token, the one `TestServer::client` sends.
    pub engineer: String,
    /// A viewer token.
    pub viewer: String,
}

/// A server running in the test's runtime until [`TestServer::stop`].
pub struct TestServer {
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    /// Client without compression, so bodies arrive as sent; it sends the engineer token.
    pub client: reqwest::Client,
    /// Client that sends no token.
    pub bare: reqwest::Client,
    /// The tokens created before the server started.
    pub tokens: Tokens,
    /// The server's store, for direct looks at the database.
    pub store: Store,
    dir: Arc<TestDir>,
    shutdown: Option<oneshot::Sender<()>>,
    handle: Option<JoinHandle<std::io::Result<()>>>,
}

/// A response, read completely.
#[derive(Debug)]
pub struct Reply {
    /// Status code.
    pub status: u16,
    /// Headers.
    pub headers: reqwest::header::HeaderMap,
    /// Body parsed as JSON, or `Value::Null` when empty or not JSON.
    pub json: Value,
    /// Raw body.
    pub text: String,
}

impl Reply {
    /// The Content-Type, or "".
    pub fn content_type(&self) -> &str {
        self.headers
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or_default()
    }
}

impl TestServer {
    /// A server on a fresh temporary database with the default limits.
    pub async fn start() -> Self {
        Self::start_in(Arc::new(TestDir::new()), Settings::default()).await
    }

    /// A server on a fresh temporary database with the given limits.
    pub async fn start_with(settings: Settings) -> Self {
        Self::start_in(Arc::new(TestDir::new()), settings).await
    }

    /// A server on the database of `dir`, which may already hold data, in the required mode
    /// and without write rate limits (tests post faster than any gateway).
    pub async fn start_in(dir: Arc<TestDir>, settings: Settings) -> Self {
        let settings = Settings {
            auth: AuthSettings {
                mode: AuthMode::Required,
                write_rate_per_s: 0,
                ..settings.auth.clone()
            },
            ..settings
        };
        Self::start_exact(dir, settings).await
    }

    /// A server on a fresh database, with the service's own defaults: on loopback, requests
    /// without a token are anonymous engineers.
    pub async fn start_anonymous() -> Self {
        Self::start_exact(Arc::new(TestDir::new()), Settings::default()).await
    }

    /// A server on the database of `dir` with exactly `settings`.
    pub async fn start_exact(dir: Arc<TestDir>, settings: Settings) -> Self {
        let store = Store::connect(dir.database())
            .await
            .expect("open the database");
        // A restart on the same database finds the tokens of the first start.
        let saved = dir.path().join("test-tokens.json");
        let tokens = match std::fs::read(&saved) {
            Ok(bytes) => serde_json::from_slice(&bytes).expect("saved test tokens"),
            Err(_) => {
                let tokens = Tokens {
                    admin: mint_in(&store, "test-admin", Role::Admin, None).await,
                    engineer: mint_in(&store, "test-engineer", Role::Engineer, None).await,
                    viewer: mint_in(&store, "test-viewer", Role::Viewer, None).await,
                };
                std::fs::write(&saved, serde_json::to_vec(&tokens).unwrap()).unwrap();
                tokens
            }
        };
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
            .await
            .expect("bind a random port");
        let base = format!("http://{}", listener.local_addr().unwrap());
        let (tx, rx) = oneshot::channel::<()>();
        let state = AppState::new(store.clone(), settings);
        let handle = tokio::spawn(api::serve(listener, state, async move {
            let _ = rx.await;
        }));
        let mut headers = reqwest::header::HeaderMap::new();
        headers.insert(
            reqwest::header::AUTHORIZATION,
            format!("Bearer {}", tokens.engineer).parse().unwrap(),
        );
        Self {
            base,
            client: reqwest::Client::builder()
                .default_headers(headers)
                .build()
                .expect("a client"),
            bare: reqwest::Client::new(),
            tokens,
            store,
            dir,
            shutdown: Some(tx),
            handle: Some(handle),
        }
    }

    /// Creates a token of `role` (bound to `cell_id` for a gateway) named `name`; its secret.
    pub async fn mint(&self, name: &str, role: Role, cell_id: Option<i64>) -> String {
        mint_in(&self.store, name, role, cell_id).await
    }

    /// Sends a request as `token` (none: no Authorization header) with an optional body and
    /// extra headers.
    pub async fn send_as(
        &self,
        token: Option<&str>,
        method: Method,
        path: &str,
        body: Option<&Value>,
        headers: &[(&str, &str)],
    ) -> Reply {
        let mut request = self.bare.request(method, format!("{}{path}", self.base));
        if let Some(token) = token {
            request = request.bearer_auth(token);
        }
        if let Some(body) = body {
            request = request
                .header("content-type", "application/json")
                .body(serde_json::to_vec(body).unwrap());
        }
        for (name, value) in headers {
            request = request.header(*name, *value);
        }
        read_reply(request.send().await.expect("request reaches the server")).await
    }

    /// Stops the server gracefully, closes the database, and returns its directory.
    pub async fn stop(mut self) -> Arc<TestDir> {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        if let Some(handle) = self.handle.take() {
            handle
                .await
                .expect("server task")
                .expect("server stops cleanly");
        }
        self.store.close().await;
        self.dir.clone()
    }

    /// The database file, on SQLite.
    pub fn database(&self) -> PathBuf {
        self.dir.path().join("cycletune.db")
    }

    /// Directory of the database.
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    /// Sends a request with an optional raw body and content type.
    pub async fn send(
        &self,
        method: Method,
        path: &str,
        content_type: Option<&str>,
        body: Option<Vec<u8>>,
    ) -> Reply {
        let mut request = self.client.request(method, format!("{}{path}", self.base));
        if let Some(content_type) = content_type {
            request = request.header("content-type", content_type);
        }
        if let Some(body) = body {
            request = request.body(body);
        }
        read_reply(request.send().await.expect("request reaches the server")).await
    }

    /// GET `path`.
    pub async fn get(&self, path: &str) -> Reply {
        self.send(Method::GET, path, None, None).await
    }

    /// DELETE `path`.
    pub async fn delete(&self, path: &str) -> Reply {
        self.send(Method::DELETE, path, None, None).await
    }

    /// `method` `path` with `body` as application/json.
    pub async fn json(&self, method: Method, path: &str, body: &Value) -> Reply {
        let bytes = serde_json::to_vec(body).unwrap();
        self.send(method, path, Some("application/json"), Some(bytes))
            .await
    }

    /// POST `body` as JSON to `path`, expecting 201; returns the created object.
    pub async fn create(&self, path: &str, body: &Value) -> Value {
        let reply = self.json(Method::POST, path, body).await;
        assert_eq!(reply.status, 201, "POST {path}: {}", reply.text);
        reply.json
    }

    /// Every row of every table, as text: equal snapshots mean an unchanged database.
    pub async fn snapshot(&self) -> String {
        let backend = self.store.backend();
        let mut text = String::new();
        let mut queries = vec![
            "select cell_id || '|' || name || '|' || robot || '|' || thermal || '|' \
             || created_at || '|' || updated_at as line from cell order by cell_id",
            "select task_id || '|' || cell_id || '|' || name || '|' || motions || '|' \
             || created_at || '|' || updated_at as line from task order by task_id",
            // Optimization sessions (issue 6).
            "select session_id || '|' || cell_id || '|' || task_id || '|' || spec || '|' \
             || cell_snapshot || '|' || task_snapshot || '|' || state || '|' \
             || coalesce(stop_reason, '-') || '|' || cycles_used || '|' \
             || coalesce(cast(nominal_cycle_time_s as text), '-') || '|' \
             || coalesce(cast(best_cycle_time_s as text), '-') \
             || '|' || coalesce(final_view, '-') || '|' || created_at || '|' || updated_at \
             as line from session order by session_id",
            "select measurement_id || '|' || session_id || '|' || cycle || '|' \
             || coalesce(body, {hex}) || '|' || coalesce(cast(digest as text), '-') || '|' \
             || coalesce(posted_by, '-') || '|' || created_at as line from measurement \
             order by measurement_id",
            // Access control (issue 14).
            "select token_id || '|' || name || '|' || role || '|' \
             || coalesce(cast(cell_id as text), '-') \
             || '|' || secret_sha256 || '|' || created_by || '|' || created_at || '|' \
             || coalesce(expires_at, '-') || '|' || coalesce(revoked_at, '-') as line \
             from api_token order by token_id",
            "select audit_event_id || '|' || actor || '|' || method || '|' || path || '|' \
             || status as line from audit_event order by audit_event_id",
        ];
        // PostgreSQL's identity sequences advance on rolled-back inserts too, by design: they
        // are no stored data, and only SQLite's keys tell of a failed write.
        if backend == Backend::Sqlite {
            queries.push("select name || '|' || seq as line from sqlite_sequence order by name");
        }
        let hex = match backend {
            Backend::Sqlite => "hex(data)",
            Backend::Postgres => "upper(encode(data, 'hex'))",
        };
        for sql in queries {
            let sql = sql.replace("{hex}", hex);
            let lines: Vec<String> = self.query_all(&sql).await;
            for line in lines {
                text.push_str(&line);
                text.push('\n');
            }
            text.push_str("--\n");
        }
        text
    }

    /// The first column of every row `sql` (plain SQL both engines read, no parameters)
    /// selects on the server's database.
    pub async fn query_all<T>(&self, sql: &str) -> Vec<T>
    where
        T: for<'r> sqlx::Decode<'r, sqlx::Sqlite>
            + sqlx::Type<sqlx::Sqlite>
            + for<'r> sqlx::Decode<'r, sqlx::Postgres>
            + sqlx::Type<sqlx::Postgres>,
    {
        let sql = sqlx::AssertSqlSafe(sql.to_owned());
        let conn = self.store.read().await.expect("a connection");
        match conn {
            Connection::Sqlite(mut conn) => sqlx::query(sql)
                .fetch_all(&mut *conn)
                .await
                .expect("query")
                .iter()
                .map(|row| row.get(0))
                .collect(),
            Connection::Postgres(mut conn) => sqlx::query(sql)
                .fetch_all(&mut *conn)
                .await
                .expect("query")
                .iter()
                .map(|row| row.get(0))
                .collect(),
        }
    }

    /// The first column of the one row `sql` selects; see [`TestServer::query_all`].
    pub async fn query_one<T>(&self, sql: &str) -> T
    where
        T: for<'r> sqlx::Decode<'r, sqlx::Sqlite>
            + sqlx::Type<sqlx::Sqlite>
            + for<'r> sqlx::Decode<'r, sqlx::Postgres>
            + sqlx::Type<sqlx::Postgres>,
    {
        let mut rows = self.query_all(sql).await;
        assert_eq!(rows.len(), 1, "{sql} selects one row");
        rows.remove(0)
    }

    /// Runs `sql` (statements both engines read) on the server's database in one write
    /// transaction, under the running server.
    pub async fn tamper(&self, sql: &str) {
        let sql = sqlx::AssertSqlSafe(sql.to_owned());
        match self.store.write().await.expect("a write transaction") {
            cycletune::store::Transaction::Sqlite(mut tx) => {
                sqlx::raw_sql(sql).execute(&mut *tx).await.expect("tamper");
                tx.commit().await.expect("commit");
            }
            cycletune::store::Transaction::Postgres(mut tx) => {
                sqlx::raw_sql(sql).execute(&mut *tx).await.expect("tamper");
                tx.commit().await.expect("commit");
            }
        }
    }
}

/// Reads a response completely.
pub async fn read_reply(response: reqwest::Response) -> Reply {
    let status = response.status().as_u16();
    let headers = response.headers().clone();
    let text = response.text().await.expect("response body");
    let json = serde_json::from_str(&text).unwrap_or(Value::Null);
    Reply {
        status,
        headers,
        json,
        text,
    }
}

/// Creates a token in `store`; its secret.
pub async fn mint_in(store: &Store, name: &str, role: Role, cell_id: Option<i64>) -> String {
    let mut tx = store.write().await.expect("a write transaction");
    let new = NewToken {
        name: name.to_owned(),
        role,
        cell_id,
        expires_in_s: None,
    };
    let (_, secret) = tokens::create(&mut tx, &new, "test")
        .await
        .expect("create a token")
        .expect("a new token name");
    tx.commit().await.expect("commit the token");
    secret
}

/// Asserts a problem+json reply with `status` and, if given, `field`.
#[track_caller]
pub fn assert_problem(reply: &Reply, status: u16, field: Option<&str>) {
    assert_eq!(
        reply.status, status,
        "unexpected status; body: {}",
        reply.text
    );
    assert!(
        reply.content_type().starts_with("application/problem+json"),
        "content type {:?}, body {}",
        reply.content_type(),
        reply.text
    );
    assert_eq!(reply.json["status"], status, "{}", reply.text);
    for key in ["type", "title", "detail"] {
        assert!(reply.json[key].is_string(), "no {key} in {}", reply.text);
    }
    match field {
        Some("") => assert!(reply.json.get("field").is_none(), "{}", reply.text),
        Some(field) => assert_eq!(reply.json["field"], field, "{}", reply.text),
        None => {}
    }
}

/// The OpenAPI contract, as JSON.
pub fn spec() -> Value {
    serde_yaml_ng::from_str(cycletune::api::OPENAPI_YAML).expect("openapi.yaml is YAML")
}

/// The request-body example of `method` on `path` in the contract.
pub fn example(path: &str, method: &str) -> Value {
    let spec = spec();
    let example =
        &spec["paths"][path][method]["requestBody"]["content"]["application/json"]["example"];
    assert!(!example.is_null(), "no example for {method} {path}");
    example.clone()
}

/// The contract's example cell (a horizontal Rx90-like axis, two thermal points).
pub fn cell_example() -> Value {
    example("/v1/cells", "post")
}

/// The contract's example task (axis 1 from -2.26 to +2.26 rad and back).
pub fn task_example() -> Value {
    example("/v1/cells/{cell_id}/tasks", "post")
}

/// Sets (or adds, in an object) the value at JSON pointer `pointer` (`/robot/axes/0/inertia`).
pub fn with(mut value: Value, pointer: &str, new: Value) -> Value {
    if let Some(slot) = value.pointer_mut(pointer) {
        *slot = new;
        return value;
    }
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    value
        .pointer_mut(parent)
        .and_then(Value::as_object_mut)
        .unwrap_or_else(|| panic!("no object at {parent}"))
        .insert(key.to_owned(), new);
    value
}

/// Removes the member at `pointer`.
pub fn without(mut value: Value, pointer: &str) -> Value {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    value
        .pointer_mut(parent)
        .and_then(Value::as_object_mut)
        .unwrap_or_else(|| panic!("no object at {parent}"))
        .remove(key);
    value
}

// ---------------------------------------------------------------------------------------------
// Optimization sessions (issue 6): a cell for them, and a PLC gateway simulated in the test.

/// A horizontal three-axis pick-and-place cell (base, shoulder, elbow in a flat configuration)
/// whose thermal limits (38 °C at two points) bind between the nominal settings and the joint
/// limits, as JSON for `POST /v1/cells`.
pub fn pick_and_place_cell() -> Value {
    let axis = |inertia: f64, viscous: f64, coulomb: f64, velocity: f64, acceleration: f64| {
        serde_json::json!({"inertia": inertia, "viscous": viscous, "coulomb": coulomb,
            "limits": {"position_min": -3.0, "position_max": 3.0, "velocity": velocity,
                       "acceleration": acceleration, "torque": 1000.0}})
    };
    serde_json::json!({
        "name": "pick-and-place-cell",
        "robot": {"kind": "independent_axes", "axes": [
            axis(8.0, 3.0, 6.0, 3.5, 12.0),
            axis(5.0, 2.0, 4.0, 3.5, 14.0),
            axis(2.0, 1.0, 2.0, 5.0, 20.0),
        ]},
        "thermal": {
            "a": [[4.0e-3, 5.0e-4, 0.0], [1.5e-3, 1.2e-2, 1.5e-2]],
            "b": [[1.0, 0.1, 0.0], [0.3, 2.4, 1.2]],
            "gamma": [3.0, 3.0],
            "ambient_temperature_c": 25.0,
            "max_temperature_c": [38.0, 38.0]
        }
    })
}

/// Pick on a conveyor, place on a pallet and come back: 4 motions, 12 BANG-zero-BANG
/// parameters, for [`pick_and_place_cell`].
pub fn pick_and_place_task() -> Value {
    let conveyor = [-1.6, 0.4, -0.6];
    let approach = [0.2, -0.4, 0.9];
    let pallet = [1.5, 0.6, -0.2];
    let clear = [0.4, 1.0, 0.5];
    let motion = |start: [f64; 3], end: [f64; 3], dwell_s: f64, pct: [f64; 3]| {
        serde_json::json!({"start": start, "end": end, "dwell_s": dwell_s,
            "nominal": {"acceleration_pct": pct[0], "velocity_pct": pct[1],
                        "deceleration_pct": pct[2]}})
    };
    serde_json::json!({
        "name": "pick-and-place",
        "motions": [
            motion(conveyor, approach, 0.1, [50.0, 60.0, 50.0]),
            motion(approach, pallet, 0.4, [40.0, 60.0, 40.0]),
            motion(pallet, clear, 0.1, [50.0, 60.0, 50.0]),
            motion(clear, conveyor, 0.4, [40.0, 50.0, 40.0]),
        ]
    })
}

/// The engine's model of a cell given as JSON.
pub fn cell_model(cell: &Value) -> cycletune::session::CellModel {
    let spec: cycletune::cell::CellSpec = serde_json::from_value(cell.clone()).expect("a cell");
    cycletune::session::CellModel::from_spec(&spec).expect("a usable cell")
}

/// A task given as JSON.
pub fn task_spec(task: &Value) -> cycletune::cell::TaskSpec {
    serde_json::from_value(task.clone()).expect("a task")
}

/// A session spec given as the JSON body of a session start (without `task_id`).
pub fn session_spec(body: &Value) -> cycletune::session::SessionSpec {
    let mut body = body.clone();
    body.as_object_mut().expect("an object").remove("task_id");
    serde_json::from_value(body).expect("a session spec")
}

/// What one turn of the gateway loop saw.
#[derive(Debug, Clone)]
pub struct GatewayTurn {
    /// The body of `GET next`, as received.
    pub request: String,
    /// The body posted to `cycles`.
    pub measurement: Value,
    /// The answer to the post.
    pub outcome: Value,
}

/// A PLC gateway talking to a server at `base`: asks for the next cycle, runs it on `sim`,
/// posts the measurement. `None` once `next` answers 204.
pub async fn gateway_turn(
    client: &reqwest::Client,
    base: &str,
    session_id: i64,
    sim: &mut cycletune::sim::SimulatedCell,
) -> Option<GatewayTurn> {
    let next = client
        .get(format!("{base}/v1/sessions/{session_id}/next"))
        .send()
        .await
        .expect("next reaches the server");
    let status = next.status().as_u16();
    let request = next.text().await.expect("next body");
    if status == 204 {
        return None;
    }
    assert_eq!(status, 200, "next: {request}");
    let cycle: cycletune::session::CycleRequest =
        serde_json::from_str(&request).expect("a cycle request");
    let measurement =
        serde_json::to_value(sim.run(&cycle).expect("the sim runs the cycle")).unwrap();
    let posted = client
        .post(format!("{base}/v1/sessions/{session_id}/cycles"))
        .json(&measurement)
        .send()
        .await
        .expect("cycles reaches the server");
    let status = posted.status().as_u16();
    let text = posted.text().await.expect("cycles body");
    assert_eq!(status, 200, "cycles: {text}");
    Some(GatewayTurn {
        request,
        measurement,
        outcome: serde_json::from_str(&text).expect("an outcome"),
    })
}

/// Runs the gateway loop until the session ends or `max_turns` cycles ran.
pub async fn drive_gateway(
    client: &reqwest::Client,
    base: &str,
    session_id: i64,
    sim: &mut cycletune::sim::SimulatedCell,
    max_turns: usize,
) -> Vec<GatewayTurn> {
    let mut turns = Vec::new();
    while turns.len() < max_turns {
        match gateway_turn(client, base, session_id, sim).await {
            Some(turn) => turns.push(turn),
            None => break,
        }
    }
    turns
}

/// The same session driven in process by the engine alone, with the same simulated cell: the
/// JSON of every request, and of the final result. The reference the service must reproduce.
pub fn engine_reference(
    cell: &Value,
    task: &Value,
    start: &Value,
    sim: &mut cycletune::sim::SimulatedCell,
) -> (Vec<String>, Option<String>) {
    let mut engine =
        cycletune::session::Engine::new(cell_model(cell), &task_spec(task), session_spec(start))
            .expect("the engine starts");
    let mut requests = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        requests.push(serde_json::to_string(&request).unwrap());
        let measurement = sim.run(&request).expect("the sim runs the cycle");
        engine
            .record(&measurement)
            .expect("the engine takes the measurement");
    }
    let result = engine.result().map(|r| serde_json::to_string(&r).unwrap());
    (requests, result)
}

/// Registers `cell` and `task` and starts a session with `start` (its `task_id` is filled in);
/// returns (cell_id, task_id, session_id).
pub async fn start_session(
    server: &TestServer,
    cell: &Value,
    task: &Value,
    start: &Value,
) -> (i64, i64, i64) {
    let cell_id = server.create("/v1/cells", cell).await["cell_id"]
        .as_i64()
        .unwrap();
    let task_id = server
        .create(&format!("/v1/cells/{cell_id}/tasks"), task)
        .await["task_id"]
        .as_i64()
        .unwrap();
    let body = with(start.clone(), "/task_id", Value::from(task_id));
    let session = server
        .create(&format!("/v1/cells/{cell_id}/sessions"), &body)
        .await;
    (cell_id, task_id, session["session_id"].as_i64().unwrap())
}

impl TestServer {
    /// `method` `path` with `body`, raw bytes sent as they are, declared as application/json.
    pub async fn raw_json(&self, method: Method, path: &str, body: impl Into<Vec<u8>>) -> Reply {
        self.send(method, path, Some("application/json"), Some(body.into()))
            .await
    }
}

/// Asserts that the `detail` of a problem+json reply contains `part`.
#[track_caller]
pub fn assert_detail_contains(reply: &Reply, part: &str) {
    let detail = reply.json["detail"]
        .as_str()
        .unwrap_or_else(|| panic!("no detail in {}", reply.text));
    assert!(
        detail.contains(part),
        "{part:?} not in the detail; body {}",
        reply.text
    );
}

/// A noise-free simulated cell for `cell` (JSON) whose gateway posts mean squares sampled every
/// 4 ms.
pub fn exact_sim(cell: &Value, seed: u64) -> cycletune::sim::SimulatedCell {
    cycletune::sim::SimulatedCell::new(
        &cell_model(cell),
        cycletune::sim::Perturbation::default(),
        cycletune::sim::SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        seed,
    )
    .expect("a simulated cell")
}

/// [`cycletune::sim::SimulatedCell::gateway`] on the cell `cell` (JSON).
pub fn gateway_sim(cell: &Value, seed: u64) -> cycletune::sim::SimulatedCell {
    cycletune::sim::SimulatedCell::gateway(&cell_model(cell), seed).expect("a simulated cell")
}

/// A BANG-zero-BANG session, default settings, of [`pick_and_place_task`] on
/// [`pick_and_place_cell`]: the cell as JSON and the session's key.
pub async fn pick_and_place_session(server: &TestServer) -> (Value, i64) {
    let cell = pick_and_place_cell();
    let start = serde_json::json!({"generator": {"kind": "bang_zero_bang"}});
    let (_, _, session_id) = start_session(server, &cell, &pick_and_place_task(), &start).await;
    (cell, session_id)
}

/// A session start with every setting given: BANG-zero-BANG scales in [0.1, 1.5], augmented
/// Lagrangian, at most 200 cycles, one cycle per evaluation (without `task_id`).
pub fn augmented_lagrangian_start() -> Value {
    serde_json::json!({
        "generator": {"kind": "bang_zero_bang", "min_scale": 0.1, "max_scale": 1.5},
        "penalty": {"method": "augmented_lagrangian"},
        "stop": {"max_cycles": 200, "rho_end": 0.01, "cycle_time_noise_s": 0.002},
        "cycles_per_evaluation": 1,
        "sample_period_s": 0.004
    })
}

/// The build's `target/` directory, where tests leave screenshots for people to look at.
pub fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("target directory")
        .to_path_buf()
}

/// A session of [`pick_and_place_task`] on [`pick_and_place_cell`] named `name`, both points
/// limited to `max_c` [°C], after its three nominal cycles (measured three times to learn the
/// noise before they count): the session's key and each point's margin, the share of its
/// headroom left by the last evaluation [-].
pub async fn nominal_session_with_limit(
    server: &TestServer,
    name: &str,
    max_c: f64,
) -> (i64, Vec<f64>) {
    let cell = with(
        with(pick_and_place_cell(), "/name", serde_json::json!(name)),
        "/thermal/max_temperature_c",
        serde_json::json!([max_c, max_c]),
    );
    let (_, _, session_id) = start_session(
        server,
        &cell,
        &pick_and_place_task(),
        &augmented_lagrangian_start(),
    )
    .await;
    let mut sim = exact_sim(&cell, 1);
    drive_gateway(&server.client, &server.base, session_id, &mut sim, 3).await;
    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    let margins = status.json["progress"]["constraints"]
        .as_array()
        .unwrap_or_else(|| panic!("constraints in {}", status.text))
        .iter()
        .map(|c| -c.as_f64().unwrap())
        .collect();
    (session_id, margins)
}
