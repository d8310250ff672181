//! `cycletune loadtest`: a fleet of simulated PLC gateways against a running cycletune server on
//! this machine, to size it.
//!
//! The load test registers `sessions` cells (six independent axes, two thermal points), one
//! two-motion task on each and one BANG-zero-BANG session per cell, then runs `gateways`
//! concurrent gateways for `duration`. Each gateway drives its share of the sessions in turn:
//! `GET next`, then `POST cycles` with the measurement of that cycle, either its mean squares
//! (from a simulated cell, per cycle) or raw traces of every axis (`samples` instants per axis,
//! values with three decimals, as a PLC writes them; built once per session and re-posted with
//! each cycle number). A session that ends is replaced by a new one on its cell.
//!
//! It reports accepted posts per second, their latency percentiles, the server's resident
//! memory (`--server-pid`: after start, per idle active session, per accepted measurement), the
//! server's CPU, the database growth per post (`--database`, read-only), and `GET /v1/fleet`
//! (size, latency, conditional requests).
//!
//! Only loopback servers are accepted, and counts and duration are bounded: it is a sizing tool,
//! not a way to load someone else's service.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::session::{CellModel, CycleRequest, Measurement};
use crate::sim::SimulatedCell;

/// Most sessions of one load test.
pub const MAX_SESSIONS: usize = 5000;
/// Most concurrent gateways of one load test.
pub const MAX_GATEWAYS: usize = 256;
/// Longest load test.
pub const MAX_DURATION: Duration = Duration::from_secs(600);
/// Most trace samples per axis.
pub const MAX_SAMPLES: usize = 20_000;
/// Axes of the load test's cells.
pub const AXES: usize = 6;
/// Time out of each request of the load test.
const REQUEST_TIMEOUT: Duration = Duration::from_secs(30);
/// Concurrent requests while setting up cells, tasks and sessions.
const SETUP_CONCURRENCY: usize = 8;

/// What the gateways post.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DutyForm {
    /// Mean squares per axis, a few hundred bytes.
    MeanSquares,
    /// Raw torque and velocity traces of every axis.
    Traces,
}

impl DutyForm {
    /// The form's name (`mean_squares`).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::MeanSquares => "mean_squares",
            Self::Traces => "traces",
        }
    }
}

/// Settings of one load test.
#[derive(Debug, Clone)]
pub struct LoadOptions {
    /// Base URL of the server, on a loopback address; several, separated by commas, for
    /// replicas of one database, which the gateways' requests then take in turn.
    pub server: String,
    /// Token sent as `Authorization: Bearer`, if any.
    pub token: Option<String>,
    /// Active sessions, one per cell.
    pub sessions: usize,
    /// Concurrent gateways, each with one request in flight.
    pub gateways: usize,
    /// How long the gateways post.
    pub duration: Duration,
    /// What they post.
    pub form: DutyForm,
    /// Trace samples per axis (traces only).
    pub samples: usize,
    /// Process id of the server, for its memory and CPU.
    pub server_pid: Option<u32>,
    /// The server's database file, opened read-only for its size.
    pub database: Option<PathBuf>,
    /// `GET /v1/fleet` requests after the run.
    pub fleet_requests: usize,
    /// The query of those requests (`limit=1000`), if any.
    pub fleet_query: Option<String>,
}

/// Latency percentiles of one kind of request [ms].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Latency {
    /// Requests measured.
    pub count: usize,
    /// Median [ms].
    pub p50_ms: f64,
    /// 90th percentile [ms].
    pub p90_ms: f64,
    /// 99th percentile [ms].
    pub p99_ms: f64,
    /// Slowest [ms].
    pub max_ms: f64,
}

impl Latency {
    fn of(mut micros: Vec<u32>) -> Self {
        if micros.is_empty() {
            return Self::default();
        }
        micros.sort_unstable();
        let at = |q: f64| {
            let index = ((micros.len() as f64 * q).ceil() as usize).clamp(1, micros.len()) - 1;
            f64::from(micros[index]) / 1000.0
        };
        Self {
            count: micros.len(),
            p50_ms: at(0.50),
            p90_ms: at(0.90),
            p99_ms: at(0.99),
            max_ms: f64::from(*micros.last().expect("not empty")) / 1000.0,
        }
    }
}

/// What a load test measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadReport {
    /// The form posted.
    pub form: &'static str,
    /// Sessions and gateways.
    pub sessions: usize,
    /// Concurrent gateways.
    pub gateways: usize,
    /// Length of the posting phase [s].
    pub elapsed_s: f64,
    /// Posts answered 200.
    pub accepted: usize,
    /// Posts answered otherwise (409 for a session ended meanwhile, 429, 5xx...).
    pub refused: usize,
    /// Status codes of the refused posts, with their counts.
    pub refused_statuses: Vec<(u16, usize)>,
    /// Sessions started again because theirs ended.
    pub restarted: usize,
    /// Average body posted [bytes].
    pub body_bytes: usize,
    /// Accepted posts per second.
    pub posts_per_s: f64,
    /// Latency of the accepted posts.
    pub post: Latency,
    /// Latency of `GET next`.
    pub next: Latency,
    /// The server's resident memory before the sessions were set up [kB].
    pub rss_start_kb: Option<u64>,
    /// ... once they were set up, idle [kB].
    pub rss_idle_kb: Option<u64>,
    /// ... at the end of the posting phase [kB].
    pub rss_end_kb: Option<u64>,
    /// Server CPU during the posting phase [cores].
    pub server_cores: Option<f64>,
    /// Logical database size before and after the posting phase [bytes].
    pub database_bytes: Option<(u64, u64)>,
    /// `GET /v1/fleet`: bytes of the answer.
    pub fleet_bytes: usize,
    /// `GET /v1/fleet` latency.
    pub fleet: Latency,
    /// `GET /v1/fleet` with `If-None-Match` of the last ETag: latency.
    pub fleet_conditional: Latency,
    /// How many of those answered 304.
    pub fleet_not_modified: usize,
    /// Load average of the machine at the end (1, 5, 15 min).
    pub load_average: String,
}

/// Why a load test could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A setting is out of its bounds.
    #[error("{0}")]
    Invalid(String),
    /// The server answered something unexpected while setting up.
    #[error("{0}")]
    Server(String),
}

impl LoadOptions {
    /// Checks the bounds and that the server is on a loopback address.
    pub fn validate(&self) -> Result<(), LoadError> {
        let invalid = |text: String| Err(LoadError::Invalid(text));
        if !(1..=MAX_SESSIONS).contains(&self.sessions) {
            return invalid(format!("--sessions must be in [1, {MAX_SESSIONS}]"));
        }
        if !(1..=MAX_GATEWAYS).contains(&self.gateways) {
            return invalid(format!("--gateways must be in [1, {MAX_GATEWAYS}]"));
        }
        if self.duration.is_zero() || self.duration > MAX_DURATION {
            return invalid(format!(
                "--duration must be in (0, {}] s",
                MAX_DURATION.as_secs()
            ));
        }
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return invalid(format!("--samples must be in [2, {MAX_SAMPLES}]"));
        }
        if self.fleet_requests > 10_000 {
            return invalid("--fleet-requests must be at most 10000".to_owned());
        }
        for server in self.servers() {
            let url = reqwest::Url::parse(server)
                .map_err(|err| LoadError::Invalid(format!("--server {server}: {err}")))?;
            let host = url.host_str().unwrap_or_default();
            let loopback = host == "localhost"
                || host
                    .trim_start_matches('[')
                    .trim_end_matches(']')
                    .parse::<std::net::IpAddr>()
                    .is_ok_and(|ip| ip.is_loopback());
            if !loopback || url.scheme() != "http" {
                return invalid(format!(
                    "--server {server}: the load test runs against a server on this machine \
                     only (http://127.0.0.1:PORT)"
                ));
            }
        }
        Ok(())
    }

    /// The servers' base URLs, without a trailing slash.
    fn servers(&self) -> impl Iterator<Item = &str> {
        self.server
            .split(',')
            .map(|server| server.trim().trim_end_matches('/'))
    }
}

/// One cell of the load test: six independent axes, two thermal points, the `index`-th
/// variation of inertias and limits.
fn cell_body(index: usize) -> Value {
    let axes: Vec<Value> = (0..AXES)
        .map(|k| {
            let inertia = (2.0 + k as f64) * (1.0 + 0.001 * index as f64);
            json!({"inertia": inertia, "viscous": 1.0 + 0.2 * k as f64, "coulomb": 2.0,
                "limits": {"position_min": -3.0, "position_max": 3.0, "velocity": 4.0,
                           "acceleration": 15.0, "torque": 1000.0}})
        })
        .collect();
    let row = |scale: f64| -> Vec<f64> { (0..AXES).map(|k| scale / (1.0 + k as f64)).collect() };
    json!({
        "name": format!("loadtest-{index:05}"),
        "robot": {"kind": "independent_axes", "axes": axes},
        "thermal": {
            "a": [row(2.0e-3), row(1.0e-3)],
            "b": [row(0.5), row(1.0)],
            "gamma": [3.0, 3.0],
            "ambient_temperature_c": 25.0,
            "max_temperature_c": [45.0, 45.0]
        }
    })
}

/// The task of every load-test cell: out to a pose and back, with dwells.
fn task_body() -> Value {
    let there: Vec<f64> = (0..AXES).map(|k| 1.2 - 0.3 * k as f64).collect();
    let home = vec![0.0; AXES];
    let nominal = json!({"acceleration_pct": 50.0, "velocity_pct": 60.0, "deceleration_pct": 50.0});
    json!({
        "name": "loadtest",
        "motions": [
            {"start": home, "end": there, "dwell_s": 0.2, "nominal": nominal},
            {"start": there, "end": home, "dwell_s": 0.2, "nominal": nominal}
        ]
    })
}

/// A session that runs long: many cycles, a tiny final radius.
fn session_body(task_id: i64) -> Value {
    json!({"task_id": task_id, "generator": {"kind": "bang_zero_bang"},
           "stop": {"max_cycles": 100_000, "rho_end": 1e-6}})
}

/// One session as a gateway drives it.
struct Driven {
    cell_id: i64,
    task_id: i64,
    session_id: i64,
    sim: SimulatedCell,
    /// Traces only: the body before and after the cycle number.
    template: Option<(Vec<u8>, Vec<u8>)>,
}

/// What one gateway counted.
#[derive(Default)]
struct Tally {
    post_micros: Vec<u32>,
    next_micros: Vec<u32>,
    refused: Vec<u16>,
    restarted: usize,
    body_bytes: usize,
    posted: usize,
}

#[derive(Clone)]
struct Client {
    http: reqwest::Client,
    /// The replicas' base URLs, taken in turn.
    bases: Arc<[String]>,
    turn: Arc<std::sync::atomic::AtomicUsize>,
    token: Option<String>,
}

impl Client {
    fn request(&self, method: reqwest::Method, path: &str) -> reqwest::RequestBuilder {
        let turn = self.turn.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let base = &self.bases[turn % self.bases.len()];
        let builder = self
            .http
            .request(method, format!("{base}{path}"))
            .timeout(REQUEST_TIMEOUT);
        match &self.token {
            Some(token) => builder.bearer_auth(token),
            None => builder,
        }
    }

    async fn create(&self, path: &str, body: &Value) -> Result<Value, LoadError> {
        let reply = self
            .request(reqwest::Method::POST, path)
            .json(body)
            .send()
            .await
            .map_err(|err| LoadError::Server(format!("POST {path}: {err}")))?;
        let status = reply.status();
        let text = reply.text().await.unwrap_or_default();
        if status != reqwest::StatusCode::CREATED {
            return Err(LoadError::Server(format!("POST {path}: {status} {text}")));
        }
        serde_json::from_str(&text).map_err(|err| LoadError::Server(format!("POST {path}: {err}")))
    }
}

fn key(value: &Value, name: &str) -> Result<i64, LoadError> {
    value[name]
        .as_i64()
        .ok_or_else(|| LoadError::Server(format!("the answer has no {name}: {value}")))
}

/// The server's resident memory [kB], from `/proc/PID/status`.
pub fn resident_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
}

/// CPU time used by the process so far [s] (user + system, at 100 ticks per second).
fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name may hold spaces; the fields after its closing parenthesis do not.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let user: f64 = fields.get(11)?.parse().ok()?;
    let system: f64 = fields.get(12)?.parse().ok()?;
    Some((user + system) / 100.0)
}

/// Logical size of the database at `path` (pages in use, the write-ahead log included) [bytes].
async fn database_bytes(path: &std::path::Path) -> Option<u64> {
    use sqlx::ConnectOptions;
    let options = sqlx::sqlite::SqliteConnectOptions::new()
        .filename(path)
        .read_only(true);
    let mut conn = options.connect().await.ok()?;
    let pages: i64 = sqlx::query_scalar("pragma page_count")
        .fetch_one(&mut conn)
        .await
        .ok()?;
    let size: i64 = sqlx::query_scalar("pragma page_size")
        .fetch_one(&mut conn)
        .await
        .ok()?;
    u64::try_from(pages * size).ok()
}

/// A traces body for the measured cycle `measured`: a sinusoid per axis whose mean squares are
/// those measured, `samples` instants over its cycle time, three decimals; split around the
/// cycle number.
fn trace_template(measured: &Measurement, samples: usize) -> Option<(Vec<u8>, Vec<u8>)> {
    let Measurement::Completed {
        cycle_time_s,
        duty:
            crate::session::MeasuredDuty::MeanSquares {
                mean_sq_torque,
                mean_sq_velocity,
            },
        ..
    } = measured
    else {
        return None;
    };
    // Three decimals of a period keep the last instant at the cycle time within the tolerance.
    let period = (cycle_time_s / (samples - 1) as f64 * 1e6).round() / 1e6;
    let span = period * (samples - 1) as f64;
    let mut text = String::with_capacity(samples * AXES * 16);
    text.push_str(&format!(
        "\"status\":\"completed\",\"cycle_time_s\":{span},\"duty\":{{\"kind\":\"traces\",\
         \"timestamps\":["
    ));
    for i in 0..samples {
        if i > 0 {
            text.push(',');
        }
        text.push_str(&format!("{}", (i as f64 * period * 1e6).round() / 1e6));
    }
    text.push(']');
    for (name, squares) in [("torque", mean_sq_torque), ("velocity", mean_sq_velocity)] {
        text.push_str(&format!(",\"{name}\":["));
        for (k, square) in squares.iter().enumerate() {
            if k > 0 {
                text.push(',');
            }
            text.push('[');
            let amplitude = (2.0 * square).sqrt();
            for i in 0..samples {
                if i > 0 {
                    text.push(',');
                }
                let phase = std::f64::consts::TAU * (k + 1) as f64 * i as f64 / samples as f64;
                text.push_str(&format!("{:.3}", amplitude * phase.sin()));
            }
            text.push(']');
        }
        text.push(']');
    }
    text.push_str("}}");
    Some((b"{\"cycle\":".to_vec(), format!(",{text}").into_bytes()))
}

impl Driven {
    /// The body of the measurement of `request`.
    fn body(&mut self, request: &CycleRequest, form: DutyForm, samples: usize) -> Vec<u8> {
        if form == DutyForm::Traces
            && let Some((head, tail)) = &self.template
        {
            let mut body = Vec::with_capacity(head.len() + tail.len() + 20);
            body.extend_from_slice(head);
            body.extend_from_slice(request.cycle.to_string().as_bytes());
            body.extend_from_slice(tail);
            return body;
        }
        let measured = self.sim.run(request).unwrap_or(Measurement::Aborted {
            cycle: request.cycle,
            reason: "simulation refused".to_owned(),
            motor_temperature_c: None,
        });
        if form == DutyForm::Traces
            && let Some(template) = trace_template(&measured, samples)
        {
            self.template = Some(template);
            return self.body(request, form, samples);
        }
        serde_json::to_vec(&measured).unwrap_or_default()
    }
}

fn micros(since: Instant) -> u32 {
    u32::try_from(since.elapsed().as_micros()).unwrap_or(u32::MAX)
}

/// One gateway: drives its sessions in turn until `deadline`.
async fn gateway(
    client: Client,
    mut sessions: Vec<Driven>,
    deadline: Instant,
    form: DutyForm,
    samples: usize,
) -> Tally {
    let mut tally = Tally::default();
    if sessions.is_empty() {
        return tally;
    }
    let mut turn = 0;
    while Instant::now() < deadline {
        let count = sessions.len();
        let driven = &mut sessions[turn % count];
        turn += 1;
        let started = Instant::now();
        let path = format!("/v1/sessions/{}/next", driven.session_id);
        let Ok(reply) = client.request(reqwest::Method::GET, &path).send().await else {
            tally.refused.push(0);
            continue;
        };
        let status = reply.status().as_u16();
        let Ok(text) = reply.bytes().await else {
            tally.refused.push(0);
            continue;
        };
        tally.next_micros.push(micros(started));
        if status == 204 {
            let started = client
                .create(
                    &format!("/v1/cells/{}/sessions", driven.cell_id),
                    &session_body(driven.task_id),
                )
                .await;
            if let Ok(session) = started
                && let Ok(session_id) = key(&session, "session_id")
            {
                driven.session_id = session_id;
                tally.restarted += 1;
            }
            continue;
        }
        let Ok(request) = serde_json::from_slice::<CycleRequest>(&text) else {
            continue;
        };
        let body = driven.body(&request, form, samples);
        tally.body_bytes += body.len();
        tally.posted += 1;
        let started = Instant::now();
        let path = format!("/v1/sessions/{}/cycles", driven.session_id);
        let sent = client
            .request(reqwest::Method::POST, &path)
            .header(reqwest::header::CONTENT_TYPE, "application/json")
            .body(body)
            .send()
            .await;
        let Ok(reply) = sent else {
            tally.refused.push(0);
            continue;
        };
        let status = reply.status().as_u16();
        let _ = reply.bytes().await;
        if status == 200 {
            tally.post_micros.push(micros(started));
        } else {
            tally.refused.push(status);
        }
    }
    tally
}

/// Creates the cells, tasks and sessions of the load test, `SETUP_CONCURRENCY` at a time.
async fn set_up(client: &Client, options: &LoadOptions) -> Result<Vec<Driven>, LoadError> {
    let task = task_body();
    let mut driven = Vec::with_capacity(options.sessions);
    let indices: Vec<usize> = (0..options.sessions).collect();
    for chunk in indices.chunks(SETUP_CONCURRENCY) {
        let mut pending = Vec::new();
        for &index in chunk {
            let (client, task) = (client.clone(), task.clone());
            pending.push(tokio::spawn(async move {
                let cell_json = cell_body(index);
                let cell = client.create("/v1/cells", &cell_json).await?;
                let cell_id = key(&cell, "cell_id")?;
                let task = client
                    .create(&format!("/v1/cells/{cell_id}/tasks"), &task)
                    .await?;
                let task_id = key(&task, "task_id")?;
                let session = client
                    .create(
                        &format!("/v1/cells/{cell_id}/sessions"),
                        &session_body(task_id),
                    )
                    .await?;
                let spec: crate::cell::CellSpec = serde_json::from_value(cell_json)
                    .map_err(|err| LoadError::Server(err.to_string()))?;
                let model = CellModel::from_spec(&spec)
                    .map_err(|err| LoadError::Server(err.to_string()))?;
                let sim = SimulatedCell::gateway(&model, index as u64)
                    .map_err(|err| LoadError::Server(err.to_string()))?;
                Ok::<_, LoadError>(Driven {
                    cell_id,
                    task_id,
                    session_id: key(&session, "session_id")?,
                    sim,
                    template: None,
                })
            }));
        }
        for handle in pending {
            driven.push(
                handle
                    .await
                    .map_err(|err| LoadError::Server(format!("set-up failed: {err}")))??,
            );
        }
    }
    Ok(driven)
}

/// `GET /v1/fleet` `count` times, then as often with `If-None-Match` of its last ETag.
async fn fleet(client: &Client, count: usize, query: Option<&str>, report: &mut LoadReport) {
    let path = match query {
        Some(query) => format!("/v1/fleet?{query}"),
        None => "/v1/fleet".to_owned(),
    };
    let path = path.as_str();
    let mut plain = Vec::new();
    let mut etag = None;
    for _ in 0..count {
        let started = Instant::now();
        let Ok(reply) = client.request(reqwest::Method::GET, path).send().await else {
            continue;
        };
        etag = reply
            .headers()
            .get(reqwest::header::ETAG)
            .and_then(|value| value.to_str().ok())
            .map(str::to_owned);
        if let Ok(body) = reply.bytes().await {
            report.fleet_bytes = body.len();
            plain.push(micros(started));
        }
    }
    report.fleet = Latency::of(plain);
    let Some(etag) = etag else {
        return;
    };
    let mut conditional = Vec::new();
    for _ in 0..count {
        let started = Instant::now();
        let Ok(reply) = client
            .request(reqwest::Method::GET, path)
            .header(reqwest::header::IF_NONE_MATCH, &etag)
            .send()
            .await
        else {
            continue;
        };
        if reply.status() == reqwest::StatusCode::NOT_MODIFIED {
            report.fleet_not_modified += 1;
        }
        if reply.bytes().await.is_ok() {
            conditional.push(micros(started));
        }
    }
    report.fleet_conditional = Latency::of(conditional);
}

/// Runs the load test of `options` against its server.
pub async fn run(options: &LoadOptions) -> Result<LoadReport, LoadError> {
    options.validate()?;
    let client = Client {
        http: reqwest::Client::builder()
            .pool_max_idle_per_host(options.gateways + SETUP_CONCURRENCY)
            .build()
            .map_err(|err| LoadError::Invalid(err.to_string()))?,
        bases: options.servers().map(str::to_owned).collect(),
        turn: Arc::default(),
        token: options.token.clone(),
    };
    let pid = options.server_pid;
    let mut report = LoadReport {
        form: options.form.as_str(),
        sessions: options.sessions,
        gateways: options.gateways,
        rss_start_kb: pid.and_then(resident_kb),
        ..LoadReport::default()
    };
    let driven = set_up(&client, options).await?;
    // Let the set-up's allocations settle before reading the idle footprint.
    tokio::time::sleep(Duration::from_millis(500)).await;
    report.rss_idle_kb = pid.and_then(resident_kb);
    let db_before = match &options.database {
        Some(path) => database_bytes(path).await,
        None => None,
    };
    let mut shares: Vec<Vec<Driven>> = (0..options.gateways).map(|_| Vec::new()).collect();
    for (index, session) in driven.into_iter().enumerate() {
        shares[index % options.gateways].push(session);
    }
    let cpu_before = pid.and_then(cpu_seconds);
    let started = Instant::now();
    let deadline = started + options.duration;
    let handles: Vec<_> = shares
        .into_iter()
        .map(|share| {
            tokio::spawn(gateway(
                client.clone(),
                share,
                deadline,
                options.form,
                options.samples,
            ))
        })
        .collect();
    let mut tally = Tally::default();
    for handle in handles {
        let Ok(part) = handle.await else { continue };
        tally.post_micros.extend(part.post_micros);
        tally.next_micros.extend(part.next_micros);
        tally.refused.extend(part.refused);
        tally.restarted += part.restarted;
        tally.body_bytes += part.body_bytes;
        tally.posted += part.posted;
    }
    let elapsed = started.elapsed().as_secs_f64();
    report.server_cores = match (cpu_before, pid.and_then(cpu_seconds)) {
        (Some(before), Some(after)) => Some((after - before) / elapsed),
        _ => None,
    };
    report.rss_end_kb = pid.and_then(resident_kb);
    report.database_bytes = match (&options.database, db_before) {
        (Some(path), Some(before)) => database_bytes(path).await.map(|after| (before, after)),
        _ => None,
    };
    report.elapsed_s = elapsed;
    report.accepted = tally.post_micros.len();
    report.refused = tally.refused.len();
    let mut statuses = std::collections::BTreeMap::new();
    for status in &tally.refused {
        *statuses.entry(*status).or_insert(0) += 1;
    }
    report.refused_statuses = statuses.into_iter().collect();
    report.restarted = tally.restarted;
    report.body_bytes = tally.body_bytes / tally.posted.max(1);
    report.posts_per_s = report.accepted as f64 / elapsed;
    report.post = Latency::of(tally.post_micros);
    report.next = Latency::of(tally.next_micros);
    fleet(
        &client,
        options.fleet_requests,
        options.fleet_query.as_deref(),
        &mut report,
    )
    .await;
    report.load_average = std::fs::read_to_string("/proc/loadavg")
        .map(|text| {
            text.split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" ")
        })
        .unwrap_or_default();
    Ok(report)
}

/// The report as aligned text lines.
pub fn format_report(report: &LoadReport) -> String {
    let latency = |l: &Latency| {
        format!(
            "p50 {:.1} ms, p90 {:.1} ms, p99 {:.1} ms, max {:.1} ms ({} requests)",
            l.p50_ms, l.p90_ms, l.p99_ms, l.max_ms, l.count
        )
    };
    let mut lines = vec![
        format!(
            "form {}, {} sessions, {} gateways, {:.1} s, body {} bytes",
            report.form, report.sessions, report.gateways, report.elapsed_s, report.body_bytes
        ),
        format!(
            "accepted {} posts, {:.0} POST/s; refused {} {:?}; sessions restarted {}",
            report.accepted,
            report.posts_per_s,
            report.refused,
            report.refused_statuses,
            report.restarted
        ),
        format!("POST cycles  {}", latency(&report.post)),
        format!("GET next     {}", latency(&report.next)),
    ];
    if let Some(cores) = report.server_cores {
        lines.push(format!("server CPU   {cores:.2} cores"));
    }
    if let (Some(start), Some(idle), Some(end)) =
        (report.rss_start_kb, report.rss_idle_kb, report.rss_end_kb)
    {
        let per_session = idle.saturating_sub(start) as f64 * 1024.0 / report.sessions as f64;
        let per_measurement = (end as f64 - idle as f64) * 1024.0 / report.accepted.max(1) as f64;
        lines.push(format!(
            "server RSS   {:.1} MB at start, {:.1} MB idle with the sessions, {:.1} MB at the \
             end; {:.1} kB per idle session, {:+.2} kB per accepted measurement",
            start as f64 / 1024.0,
            idle as f64 / 1024.0,
            end as f64 / 1024.0,
            per_session / 1024.0,
            per_measurement / 1024.0
        ));
    }
    if let Some((before, after)) = report.database_bytes {
        lines.push(format!(
            "database     {:.1} MB before, {:.1} MB after; {:.1} kB per accepted post",
            before as f64 / 1e6,
            after as f64 / 1e6,
            after.saturating_sub(before) as f64 / 1e3 / report.accepted.max(1) as f64
        ));
    }
    if report.fleet.count > 0 {
        lines.push(format!(
            "GET fleet    {} bytes, {}",
            report.fleet_bytes,
            latency(&report.fleet)
        ));
        lines.push(format!(
            "  If-None-Match: {} of {} answered 304, {}",
            report.fleet_not_modified,
            report.fleet_conditional.count,
            latency(&report.fleet_conditional)
        ));
    }
    lines.push(format!("load average {}", report.load_average));
    lines.join("\n")
}

/// Runs a load test with `options`, reporting on stdout.
pub async fn run_and_print(options: LoadOptions) -> Result<(), String> {
    let options = Arc::new(options);
    let report = run(&options).await.map_err(|err| err.to_string())?;
    println!("{}", format_report(&report));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(server: &str) -> LoadOptions {
        LoadOptions {
            server: server.to_owned(),
            token: None,
            sessions: 10,
            gateways: 2,
            duration: Duration::from_secs(1),
            form: DutyForm::MeanSquares,
            samples: 100,
            server_pid: None,
            database: None,
            fleet_requests: 0,
            fleet_query: None,
        }
    }

    #[test]
    fn only_loopback_servers_are_loaded() {
        for good in [
            "http://127.0.0.1:8080",
            "http://localhost:1",
            "http://[::1]:80",
        ] {
            assert!(options(good).validate().is_ok(), "{good}");
        }
        for bad in [
            "http://10.0.0.1:8080",
            "http://example.org",
            "https://127.0.0.1:1",
        ] {
            assert!(options(bad).validate().is_err(), "{bad}");
        }
        let mut many = options("http://127.0.0.1:1");
        many.sessions = MAX_SESSIONS + 1;
        assert!(many.validate().is_err());
    }

    #[test]
    fn percentiles_are_nearest_ranks() {
        let latency = Latency::of((1..=100).map(|ms| ms * 1000).collect());
        assert_eq!(
            (
                latency.p50_ms,
                latency.p90_ms,
                latency.p99_ms,
                latency.max_ms
            ),
            (50.0, 90.0, 99.0, 100.0)
        );
    }

    #[test]
    fn trace_bodies_read_as_measurements_of_their_cycle() {
        let measured = Measurement::Completed {
            cycle: 1,
            cycle_time_s: 2.5,
            duty: crate::session::MeasuredDuty::MeanSquares {
                mean_sq_torque: vec![100.0; AXES],
                mean_sq_velocity: vec![1.0; AXES],
            },
            motor_temperature_c: None,
        };
        let (head, tail) = trace_template(&measured, 400).unwrap();
        let body = [head, b"7".to_vec(), tail].concat();
        let read: Measurement = serde_json::from_slice(&body).unwrap();
        assert_eq!(read.cycle(), 7);
        let Measurement::Completed { duty, .. } = read else {
            panic!("completed");
        };
        let crate::session::MeasuredDuty::Traces(trace) = duty else {
            panic!("traces");
        };
        assert_eq!(trace.timestamps.len(), 400);
        assert_eq!(trace.torque.len(), AXES);
    }
}
