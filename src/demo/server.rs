//! An in-process cycletune server for the demo: `api::serve` on 127.0.0.1:0 with a temporary
//! SQLite file, its own tokio runtime, and the few calls the demo makes to register a cell, a
//! task and a session and to read a session's history and result.
//!
//! The server runs as a plant's would, with every request authenticated: the demo registers
//! with an engineer token and each session's gateway drives it with a gateway token of its
//! cell, both created in the database before the server starts taking requests.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;

use serde::de::DeserializeOwned;
use serde_json::Value;
use tokio::runtime::Runtime;
use tokio::sync::oneshot;

use super::DemoError;
use crate::api::{self, AppState, AuthMode, AuthSettings, Settings};
use crate::cell::{CellSpec, TaskSpec};
use crate::gateway::{GatewayError, HttpSession, Server};
use crate::session::{HistoryRow, SessionResult, SessionSpec, SessionStatus};
use crate::store::Store;
use crate::store::tokens::{self, NewToken, Role};

/// The body of `GET /v1/sessions/{id}/history`, as far as the demo reads it.
#[derive(serde::Deserialize)]
struct History {
    history: Vec<HistoryRow>,
}

/// The demo's server; stopped and its database removed on drop.
pub(super) struct DemoServer {
    runtime: Runtime,
    client: reqwest::Client,
    /// `http://127.0.0.1:PORT`.
    pub base: String,
    database: PathBuf,
    shutdown: Option<oneshot::Sender<()>>,
    served: Option<tokio::task::JoinHandle<std::io::Result<()>>>,
    store: Store,
    /// Secret of the engineer token that registers cells, tasks and sessions.
    engineer: String,
    /// Secret of the gateway token of each session's cell, by session.
    gateways: Mutex<HashMap<i64, String>>,
}

/// Creates a token of `role` named `name` in `store`; returns its secret.
async fn mint(
    store: &Store,
    name: String,
    role: Role,
    cell_id: Option<i64>,
) -> Result<String, DemoError> {
    let mut tx = store.write().await.map_err(server_error)?;
    let new = NewToken {
        name,
        role,
        cell_id,
        expires_in_s: None,
    };
    let (_, secret) = tokens::create(&mut tx, &new, "demo")
        .await
        .map_err(server_error)?
        .ok_or_else(|| server_error(format!("token {:?} exists already", new.name)))?;
    tx.commit().await.map_err(server_error)?;
    Ok(secret)
}

fn server_error(what: impl std::fmt::Display) -> DemoError {
    DemoError::Server(what.to_string())
}

impl DemoServer {
    /// Starts a server on a fresh database under the system's temporary directory.
    pub fn start() -> Result<Self, DemoError> {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .map_err(server_error)?;
        let database = std::env::temp_dir().join(format!(
            "cycletune-demo-{}-{:p}.db",
            std::process::id(),
            &runtime
        ));
        let (tx, rx) = oneshot::channel::<()>();
        let (store, base, served, engineer) = runtime.block_on(async {
            let store = Store::open(&database).await.map_err(server_error)?;
            let engineer = mint(&store, "demo-engineer".into(), Role::Engineer, None).await?;
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
                .await
                .map_err(server_error)?;
            let base = format!("http://{}", listener.local_addr().map_err(server_error)?);
            let settings = Settings {
                auth: AuthSettings {
                    mode: AuthMode::Required,
                    // Simulated cells run cycles far faster than real ones.
                    write_rate_per_s: 0,
                    ..AuthSettings::default()
                },
                ..Settings::default()
            };
            let state = AppState::new(store.clone(), settings);
            let served = tokio::spawn(api::serve(listener, state, async move {
                let _ = rx.await;
            }));
            Ok::<_, DemoError>((store, base, served, engineer))
        })?;
        Ok(Self {
            runtime,
            client: reqwest::Client::new(),
            base,
            database,
            shutdown: Some(tx),
            served: Some(served),
            store,
            engineer,
            gateways: Mutex::new(HashMap::new()),
        })
    }

    fn call<T: DeserializeOwned>(
        &self,
        method: reqwest::Method,
        path: &str,
        body: Option<&Value>,
    ) -> Result<T, DemoError> {
        let url = format!("{}{path}", self.base);
        self.runtime.block_on(async {
            let mut request = self
                .client
                .request(method.clone(), &url)
                .bearer_auth(&self.engineer);
            if let Some(body) = body {
                request = request.json(body);
            }
            let response = request.send().await.map_err(server_error)?;
            let status = response.status();
            let text = response.text().await.map_err(server_error)?;
            if !status.is_success() {
                return Err(server_error(format!("{method} {path}: {status} {text}")));
            }
            serde_json::from_str(&text).map_err(|err| server_error(format!("{path}: {err}")))
        })
    }

    /// Registers `cell` and `task` and starts a session; returns the session's key.
    pub fn start_session(
        &self,
        cell: &CellSpec,
        task: &TaskSpec,
        spec: &SessionSpec,
    ) -> Result<i64, DemoError> {
        let to_value = |v: serde_json::Result<Value>| v.map_err(server_error);
        let cell: Value = self.call(
            reqwest::Method::POST,
            "/v1/cells",
            Some(&to_value(serde_json::to_value(cell))?),
        )?;
        let cell_id = cell["cell_id"]
            .as_i64()
            .ok_or_else(|| server_error("cell_id"))?;
        let task: Value = self.call(
            reqwest::Method::POST,
            &format!("/v1/cells/{cell_id}/tasks"),
            Some(&to_value(serde_json::to_value(task))?),
        )?;
        let mut start = to_value(serde_json::to_value(spec))?;
        start["task_id"] = task["task_id"].clone();
        let session: Value = self.call(
            reqwest::Method::POST,
            &format!("/v1/cells/{cell_id}/sessions"),
            Some(&start),
        )?;
        let session_id = session["session_id"]
            .as_i64()
            .ok_or_else(|| server_error("session_id"))?;
        let gateway = self.runtime.block_on(mint(
            &self.store,
            format!("demo-gateway-cell-{cell_id}"),
            Role::Gateway,
            Some(cell_id),
        ))?;
        self.gateways
            .lock()
            .map_err(|_| server_error("the gateway tokens are poisoned"))?
            .insert(session_id, gateway);
        Ok(session_id)
    }

    /// The gateway's link to session `session_id`, with the gateway token of its cell; use it
    /// from this thread only.
    pub fn link(&self, session_id: i64) -> HttpSession {
        let token = self
            .gateways
            .lock()
            .ok()
            .and_then(|gateways| gateways.get(&session_id).cloned());
        HttpSession::new(
            &Server::new(&self.base, token),
            session_id,
            self.runtime.handle().clone(),
        )
    }

    /// History, result (if any) and status of a session.
    pub fn outcome(
        &self,
        session_id: i64,
    ) -> Result<(Vec<HistoryRow>, Option<SessionResult>, SessionStatus), DemoError> {
        let history: History = self.call(
            reqwest::Method::GET,
            &format!("/v1/sessions/{session_id}/history"),
            None,
        )?;
        let result: Option<SessionResult> = self
            .call(
                reqwest::Method::GET,
                &format!("/v1/sessions/{session_id}/result"),
                None,
            )
            .ok();
        let mut link = self.link(session_id);
        let status = crate::gateway::SessionLink::status(&mut link)
            .map_err(|err: GatewayError| server_error(err))?;
        Ok((history.history, result, status))
    }
}

impl Drop for DemoServer {
    fn drop(&mut self) {
        if let Some(tx) = self.shutdown.take() {
            let _ = tx.send(());
        }
        if let Some(served) = self.served.take() {
            let store = self.store.clone();
            self.runtime.block_on(async move {
                let _ = served.await;
                store.close().await;
            });
        }
        for suffix in ["", "-wal", "-shm"] {
            let mut path = self.database.clone().into_os_string();
            path.push(suffix);
            let _ = std::fs::remove_file(path);
        }
    }
}
