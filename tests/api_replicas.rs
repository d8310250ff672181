//! Several replicas of the service on one PostgreSQL database (issue 17): three `cycletune`
//! processes serve 20 sessions whose gateways send every request to a replica picked at random;
//! one replica is killed (SIGKILL) mid-run and started again. Every session hands out the very
//! cycles, byte for byte, and ends with the very result of a single SQLite server fed the same
//! measurements; no acknowledged measurement is lost; the stored lease log shows that no two
//! engines ever advanced one session. A session paused on one replica and resumed on another
//! wakes the followers on a third.
//!
//! The replicas run on the machine's PostgreSQL server whatever `CYCLETUNE_TEST_BACKEND` says
//! (the reference on SQLite), each on a database of its own, dropped at the end.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::events::{EVENT_WAIT, Events};
use common::process::ServerProcess;
use common::*;
use cycletune::api::Settings;
use cycletune::sim::SimulatedCell;
use cycletune::store::{Backend, Store, sessions};
use serde_json::{Value, json};

/// Sessions driven at once.
const SESSIONS: usize = 20;
/// Cycles of each session, at most.
const MAX_CYCLES: u64 = 24;
/// Replicas serving them.
const REPLICAS: usize = 3;
/// Wait before a gateway tries again after a replica did not answer.
const RETRY: Duration = Duration::from_millis(20);

fn cell(i: usize) -> Value {
    let cell = cell_example();
    let inertia = cell["robot"]["axes"][0]["inertia"].as_f64().unwrap() * (1.0 + 0.02 * i as f64);
    let cell = with(cell, "/robot/axes/0/inertia", json!(inertia));
    with(cell, "/name", json!(format!("cell-{i}")))
}

fn start(task_id: i64) -> Value {
    let start = example("/v1/cells/{cell_id}/sessions", "post");
    let start = with(start, "/stop/max_cycles", json!(MAX_CYCLES));
    with(start, "/task_id", json!(task_id))
}

/// Posts `body` to `url`; the key `key` of what it created.
async fn created(client: &reqwest::Client, url: String, body: &Value, key: &str) -> i64 {
    let reply = client.post(url).json(body).send().await.unwrap();
    let status = reply.status();
    let body: Value = reply.json().await.unwrap();
    assert_eq!(status, 201, "{body}");
    body[key].as_i64().unwrap()
}

/// Creates the cells, tasks and sessions of the test at `base`, in order; their session keys.
async fn create_sessions(client: &reqwest::Client, base: &str) -> Vec<i64> {
    let mut ids = Vec::new();
    for i in 0..SESSIONS {
        ids.push(create_session(client, base, i).await);
    }
    ids
}

/// The cell `cell(i)`, a task and a session at `base`: the session's key.
async fn create_session(client: &reqwest::Client, base: &str, i: usize) -> i64 {
    let cell_id = created(client, format!("{base}/v1/cells"), &cell(i), "cell_id").await;
    let url = format!("{base}/v1/cells/{cell_id}/tasks");
    let task_id = created(client, url, &task_example(), "task_id").await;
    let url = format!("{base}/v1/cells/{cell_id}/sessions");
    created(client, url, &start(task_id), "session_id").await
}

/// What a session's gateway saw: every cycle handed out (in cycle order) and the result.
#[derive(Debug, PartialEq)]
struct Run {
    requests: Vec<String>,
    result: String,
}

/// The replicas' addresses; a gateway picks one at random for each request.
type Pool = Arc<Mutex<Vec<String>>>;

/// A small deterministic generator of replica picks (xorshift64).
struct Picks(u64);

impl Picks {
    fn pick(&mut self, pool: &Pool) -> String {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        let pool = pool.lock().unwrap();
        pool[(self.0 % pool.len() as u64) as usize].clone()
    }
}

/// A gateway whose every request goes to a replica picked at random, and which tries another
/// one when a replica does not answer or answers 5xx. A measurement is run once per cycle and
/// posted again as is, whatever happened to the first post.
async fn gateway(
    pool: Pool,
    session_id: i64,
    mut sim: SimulatedCell,
    seed: u64,
    acknowledged: Arc<AtomicUsize>,
) -> Run {
    let client = reqwest::Client::builder()
        .timeout(Duration::from_secs(60))
        .build()
        .unwrap();
    let mut picks = Picks(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    let mut requests: Vec<String> = Vec::new();
    let mut measurements: Vec<Value> = Vec::new();
    loop {
        let base = picks.pick(&pool);
        let url = format!("{base}/v1/sessions/{session_id}/next");
        let Ok(reply) = client.get(url).send().await else {
            tokio::time::sleep(RETRY).await;
            continue;
        };
        let status = reply.status().as_u16();
        let Ok(text) = reply.text().await else {
            continue;
        };
        if status == 204 {
            break;
        }
        if status >= 500 {
            tokio::time::sleep(RETRY).await;
            continue;
        }
        assert_eq!(
            status, 200,
            "next of session {session_id} at {base}: {text}"
        );
        let request: cycletune::session::CycleRequest = serde_json::from_str(&text).unwrap();
        let k = request.cycle as usize;
        if k <= requests.len() {
            // Asked again after a post that may not have arrived: the same cycle, from any
            // replica.
            assert_eq!(
                requests[k - 1],
                text,
                "session {session_id}, cycle {k} again"
            );
        } else {
            assert_eq!(
                k,
                requests.len() + 1,
                "session {session_id}: cycles in order"
            );
            requests.push(text);
            measurements.push(serde_json::to_value(sim.run(&request).unwrap()).unwrap());
        }
        let measurement = &measurements[k - 1];
        loop {
            let base = picks.pick(&pool);
            let url = format!("{base}/v1/sessions/{session_id}/cycles");
            let Ok(reply) = client.post(url).json(measurement).send().await else {
                tokio::time::sleep(RETRY).await;
                continue;
            };
            let status = reply.status().as_u16();
            // An answer cut by the kill acknowledges nothing.
            let Ok(text) = reply.text().await else {
                continue;
            };
            if status >= 500 {
                tokio::time::sleep(RETRY).await;
                continue;
            }
            assert_eq!(
                status, 200,
                "cycle {k} of session {session_id} at {base}: {text}"
            );
            acknowledged.fetch_add(1, Ordering::SeqCst);
            break;
        }
    }
    let result = loop {
        let base = picks.pick(&pool);
        let url = format!("{base}/v1/sessions/{session_id}/result");
        match client.get(url).send().await {
            Ok(reply) if reply.status().as_u16() < 500 => break reply.text().await.unwrap(),
            _ => tokio::time::sleep(RETRY).await,
        }
    };
    Run { requests, result }
}

/// The sessions on one SQLite server, each fed by its own simulated cell.
async fn reference() -> Vec<Run> {
    let server =
        TestServer::start_in(Arc::new(TestDir::on(Backend::Sqlite)), Settings::default()).await;
    let ids = create_sessions(&server.client, &server.base).await;
    let mut runs = Vec::new();
    for (i, session_id) in ids.into_iter().enumerate() {
        let mut sim = gateway_sim(&cell(i), i as u64);
        let turns = drive_gateway(&server.client, &server.base, session_id, &mut sim, 10_000).await;
        let result = server
            .get(&format!("/v1/sessions/{session_id}/result"))
            .await;
        runs.push(Run {
            requests: turns.into_iter().map(|t| t.request).collect(),
            result: result.text,
        });
    }
    server.stop().await;
    runs
}

/// Waits until at least `count` measurements were acknowledged.
async fn until_acknowledged(acknowledged: &AtomicUsize, count: usize) {
    while acknowledged.load(Ordering::SeqCst) < count {
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn three_replicas_with_one_killed_hand_out_what_one_sqlite_server_does() {
    let expected = reference().await;
    assert!(
        expected
            .iter()
            .all(|run| run.requests.len() as u64 == MAX_CYCLES),
        "every reference session runs its {MAX_CYCLES} cycles"
    );

    let dir = TestDir::on(Backend::Postgres);
    let database = dir.database_arg();
    let mut replicas: Vec<ServerProcess> = (0..REPLICAS)
        .map(|_| ServerProcess::start(&database))
        .collect();
    let pool: Pool = Arc::new(Mutex::new(
        replicas.iter().map(|r| r.base.clone()).collect(),
    ));
    let client = reqwest::Client::new();
    let ids = create_sessions(&client, &replicas[1].base).await;

    let acknowledged = Arc::new(AtomicUsize::new(0));
    let gateways: Vec<_> = ids
        .iter()
        .enumerate()
        .map(|(i, &session_id)| {
            tokio::spawn(gateway(
                pool.clone(),
                session_id,
                gateway_sim(&cell(i), i as u64),
                i as u64 + 1,
                acknowledged.clone(),
            ))
        })
        .collect();
    let total = SESSIONS * MAX_CYCLES as usize;
    until_acknowledged(&acknowledged, total / 3).await;
    // SIGKILL with requests in flight; the gateways try the other replicas meanwhile.
    let killed = replicas.remove(0);
    let killed_pid = killed.pid();
    killed.kill();
    until_acknowledged(&acknowledged, 2 * total / 3).await;
    let restarted = ServerProcess::start(&database);
    pool.lock().unwrap()[0] = restarted.base.clone();
    replicas.push(restarted);
    let mut runs = Vec::new();
    for gateway in gateways {
        runs.push(gateway.await.expect("the gateway ends"));
    }

    for (i, (got, want)) in runs.iter().zip(&expected).enumerate() {
        assert_eq!(
            got.requests.len(),
            want.requests.len(),
            "session {}",
            ids[i]
        );
        for (k, (a, b)) in got.requests.iter().zip(&want.requests).enumerate() {
            assert_eq!(a, b, "session {}, cycle {}", ids[i], k + 1);
        }
        assert_eq!(got.result, want.result, "result of session {}", ids[i]);
    }
    assert_eq!(acknowledged.load(Ordering::SeqCst), total);

    // The lease log: for each session, tokens 1, 2, ... each granted to one replica, and its
    // measurements stored under tokens that never go back: one engine at a time advanced it.
    let store = Store::connect(dir.database()).await.unwrap();
    let mut conn = store.read().await.unwrap();
    let mut grants_total = 0;
    let mut killed_grants = 0;
    let killed_replica: Vec<i64> = sqlx_ids(&dir, killed_pid).await;
    for &session_id in &ids {
        let grants = sessions::lease_log(&mut conn, session_id).await.unwrap();
        let tokens: Vec<i64> = grants.iter().map(|g| g.token).collect();
        assert_eq!(tokens, (1..=grants.len() as i64).collect::<Vec<_>>());
        grants_total += grants.len();
        killed_grants += grants
            .iter()
            .filter(|g| killed_replica.contains(&g.replica_id))
            .count();
        let stored = sessions::measurement_leases(&mut conn, session_id)
            .await
            .unwrap();
        assert_eq!(
            stored.len() as u64,
            MAX_CYCLES,
            "session {session_id}: every cycle stored"
        );
        let under: Vec<i64> = stored
            .iter()
            .map(|(_, token)| token.expect("stored under a lease"))
            .collect();
        assert!(
            under.windows(2).all(|w| w[0] <= w[1]),
            "session {session_id}: lease tokens {under:?}"
        );
        assert!(under.iter().all(|t| tokens.contains(t)));
    }
    // Leases moved between replicas, and the killed one had held some.
    assert!(grants_total > 2 * SESSIONS, "{grants_total} leases granted");
    assert!(killed_grants > 0, "the killed replica held no lease");
    drop(conn);
    store.close().await;

    // Each replica counts the leases it took over.
    let mut takeovers = 0.0;
    for replica in &replicas {
        let text = client
            .get(format!("{}/metrics", replica.base))
            .send()
            .await
            .unwrap()
            .text()
            .await
            .unwrap();
        takeovers += text
            .lines()
            .find_map(|line| line.strip_prefix("cycletune_lease_takeovers_total "))
            .expect("the takeover counter")
            .trim()
            .parse::<f64>()
            .unwrap();
    }
    assert!(takeovers > 0.0);
}

/// The replica keys the process `pid` registered on the database of `dir`.
async fn sqlx_ids(dir: &TestDir, pid: u32) -> Vec<i64> {
    use sqlx::Connection as _;
    let cycletune::store::Location::Postgres(url) = dir.database() else {
        panic!("replicas run on PostgreSQL");
    };
    let mut conn = sqlx::PgConnection::connect(url).await.unwrap();
    let ids = sqlx::query_scalar("select replica_id from replica where pid = $1")
        .bind(i64::from(pid))
        .fetch_all(&mut conn)
        .await
        .unwrap();
    let _ = conn.close().await;
    ids
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_resume_on_one_replica_wakes_the_followers_on_another() {
    let (_dir, a, b) = two_replicas().await;
    let client = reqwest::Client::new();
    let session_id = create_session(&client, &a.base, 0).await;
    command(&client, &a.base, session_id, "pause").await;

    // The other replica follows the session as it is now: paused...
    let url = format!("{}/v1/sessions/{session_id}/events", b.base);
    let mut events = Events::open_at(&client, &url).await;
    let (_, _, first) = next_event(&mut events).await.expect("the current state");
    assert_eq!(first["state"], "paused");
    // ...and hears of the resume on the first one.
    command(&client, &a.base, session_id, "resume").await;
    let (_, _, then) = next_event(&mut events)
        .await
        .expect("an event for the resume");
    assert_eq!(then["state"], "running");

    // A pause there, and a long poll here that is answered by the resume there.
    command(&client, &a.base, session_id, "pause").await;
    let (_, _, then) = next_event(&mut events)
        .await
        .expect("an event for the pause");
    assert_eq!(then["state"], "paused");
    let poll = tokio::spawn({
        let client = client.clone();
        let url = format!("{}/v1/sessions/{session_id}/next?wait_s=25", b.base);
        async move {
            let reply = client.get(url).send().await.unwrap();
            (reply.status().as_u16(), reply.text().await.unwrap())
        }
    });
    command(&client, &a.base, session_id, "resume").await;
    let (status, text) = poll.await.unwrap();
    assert_eq!(status, 200, "{text}");
    let cycle: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(cycle["cycle"], 1);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn one_measurement_posted_to_two_replicas_at_once_is_stored_once() {
    let (dir, a, b) = two_replicas().await;
    let client = reqwest::Client::new();
    let session_id = create_session(&client, &a.base, 0).await;
    let mut sim = gateway_sim(&cell(0), 7);
    let cycles = 12;
    for k in 1..=cycles {
        let next = client
            .get(format!("{}/v1/sessions/{session_id}/next", b.base))
            .send()
            .await
            .unwrap();
        assert_eq!(next.status(), 200);
        let request: cycletune::session::CycleRequest = next.json().await.unwrap();
        assert_eq!(request.cycle, k);
        let measurement = sim.run(&request).unwrap();
        // A gateway's retry racing its first post: both replicas compute the cycle, one of them
        // stores it, the other finds it stored and answers the same.
        let post = |base: &str| {
            client
                .post(format!("{base}/v1/sessions/{session_id}/cycles"))
                .json(&measurement)
                .send()
        };
        let (first, second) = tokio::join!(post(&a.base), post(&b.base));
        let (first, second) = (first.unwrap(), second.unwrap());
        let statuses = (first.status().as_u16(), second.status().as_u16());
        assert_eq!(statuses, (200, 200), "cycle {k}");
        let (first, second) = (first.text().await.unwrap(), second.text().await.unwrap());
        assert_eq!(first, second, "cycle {k}: one outcome");
    }
    let store = Store::connect(dir.database()).await.unwrap();
    let mut conn = store.read().await.unwrap();
    let stored = sessions::measurement_leases(&mut conn, session_id)
        .await
        .unwrap();
    assert_eq!(stored.len() as u64, cycles);
    let grants = sessions::lease_log(&mut conn, session_id).await.unwrap();
    let tokens: Vec<i64> = grants.iter().map(|g| g.token).collect();
    assert_eq!(tokens, (1..=grants.len() as i64).collect::<Vec<_>>());
    // The lease went back and forth: the next cycle was asked from the replica that had not
    // started the session.
    assert!(grants.len() > 2, "{grants:?}");
    drop(conn);
    store.close().await;
}

/// Two replicas on a fresh PostgreSQL database, and what keeps that database.
async fn two_replicas() -> (TestDir, ServerProcess, ServerProcess) {
    let dir = TestDir::on(Backend::Postgres);
    let database = dir.database_arg();
    let (a, b) = (
        ServerProcess::start(&database),
        ServerProcess::start(&database),
    );
    (dir, a, b)
}

/// Posts the operator's command `action` (`pause`, `resume`) on the session `session_id` at
/// `base`, which must answer 200.
async fn command(client: &reqwest::Client, base: &str, session_id: i64, action: &str) {
    let reply = client
        .post(format!("{base}/v1/sessions/{session_id}/{action}"))
        .send()
        .await
        .unwrap();
    assert_eq!(reply.status(), 200, "{action}");
}

/// The next event of `events`, within [`EVENT_WAIT`] however many keep-alive comments come.
async fn next_event(events: &mut Events) -> Option<(String, String, Value)> {
    tokio::time::timeout(EVENT_WAIT, events.next())
        .await
        .expect("an event in time")
}
