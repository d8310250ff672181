//! The `cycletune` binary and tokens: `token create`, `list` and `revoke` on the database (as an
//! operator bootstraps the first admin token), `serve` refusing a non-loopback address without a
//! valid token and requiring one there, and token secrets never appearing in the log, in error
//! bodies or in the database files, even at the most verbose log level.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BINARY: &str = env!("CARGO_BIN_EXE_cycletune");

/// How long a started server may take to log its address.
const START_TIMEOUT: Duration = Duration::from_secs(30);

fn cycletune(database: &Path, args: &[&str]) -> Output {
    Command::new(BINARY)
        .args(args)
        .arg("--database")
        .arg(database)
        .env_remove("CYCLETUNE_DATABASE")
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .output()
        .expect("run cycletune")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Creates a token with the command line; its secret (the one line on stdout).
fn create(database: &Path, args: &[&str]) -> String {
    let mut all = vec!["token", "create"];
    all.extend_from_slice(args);
    let output = cycletune(database, &all);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let secret = text(&output.stdout).trim().to_owned();
    assert!(secret.starts_with("ctk_") && secret.len() == 47, "{secret}");
    assert!(
        text(&output.stderr).contains("shown this once"),
        "{}",
        text(&output.stderr)
    );
    secret
}

#[test]
fn tokens_are_created_listed_and_revoked_on_the_database() {
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("cycletune.db");
    let admin = create(&database, &["--role", "admin", "--name", "ops"]);
    let viewer = create(
        &database,
        &[
            "--role",
            "viewer",
            "--name",
            "control-room",
            "--expires-in",
            "90d",
        ],
    );
    assert_ne!(admin, viewer);

    let list = cycletune(&database, &["token", "list"]);
    assert!(list.status.success());
    let listing = text(&list.stdout);
    assert!(
        listing.contains("ops") && listing.contains("control-room"),
        "{listing}"
    );
    assert!(!listing.contains(&admin) && !listing.contains(&viewer));
    let viewer_line = listing
        .lines()
        .find(|line| line.contains("control-room"))
        .unwrap();
    assert!(!viewer_line.contains("never"), "it expires: {viewer_line}");

    // A gateway needs an existing cell; the same name twice is refused.
    for args in [
        &["--role", "gateway", "--name", "plc-line-2"][..],
        &["--role", "gateway", "--name", "plc-line-2", "--cell", "3"][..],
        &["--role", "admin", "--name", "ops"][..],
        &["--role", "superuser", "--name", "x"][..],
        &["--role", "viewer", "--name", "x", "--expires-in", "3w"][..],
    ] {
        let mut all = vec!["token", "create"];
        all.extend_from_slice(args);
        let output = cycletune(&database, &all);
        assert!(!output.status.success(), "{args:?} was accepted");
        assert!(output.stdout.is_empty(), "{args:?} printed a secret");
    }

    let revoked = cycletune(&database, &["token", "revoke", "control-room"]);
    assert!(revoked.status.success(), "{}", text(&revoked.stderr));
    assert!(text(&revoked.stdout).contains("revoked token 2"));
    let again = cycletune(&database, &["token", "revoke", "control-room"]);
    assert!(
        !again.status.success(),
        "no unrevoked token has that name any more"
    );
    let by_key = cycletune(&database, &["token", "revoke", "1"]);
    assert!(by_key.status.success());
    let listing = text(&cycletune(&database, &["token", "list"]).stdout);
    assert_eq!(
        listing
            .lines()
            .filter(|line| line.trim_end().ends_with('Z'))
            .count(),
        2,
        "both tokens show a revocation time: {listing}"
    );
}

/// A `cycletune serve` child whose JSON log is collected; killed on drop.
struct Served {
    child: Child,
    port: u16,
    /// The log line that gave the address.
    listening: String,
    log: std::sync::mpsc::Receiver<String>,
}

impl Served {
    fn start(database: &Path, listen: &str, extra_env: &[(&str, &str)]) -> Result<Self, String> {
        let mut child = Command::new(BINARY)
            .args(["--log-format", "json", "serve", "--listen", listen])
            .arg("--database")
            .arg(database)
            .env_remove("CYCLETUNE_DATABASE")
            .env_remove("CYCLETUNE_AUTH")
            .envs(extra_env.iter().copied())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start cycletune serve");
        let (tx, log) = std::sync::mpsc::channel();
        for stream in [
            Box::new(child.stdout.take().unwrap()) as Box<dyn Read + Send>,
            Box::new(child.stderr.take().unwrap()),
        ] {
            let tx = tx.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(stream).lines().map_while(Result::ok) {
                    if tx.send(line).is_err() {
                        break;
                    }
                }
            });
        }
        let deadline = Instant::now() + START_TIMEOUT;
        let mut seen = String::new();
        while Instant::now() < deadline {
            match log.recv_timeout(Duration::from_millis(100)) {
                Ok(line) => {
                    seen.push_str(&line);
                    seen.push('\n');
                    if let Ok(entry) = serde_json::from_str::<serde_json::Value>(&line)
                        && entry["fields"]["message"] == "cycletune listening"
                    {
                        let address = entry["fields"]["address"].as_str().unwrap().to_owned();
                        let port = address.rsplit(':').next().unwrap().parse().unwrap();
                        return Ok(Self {
                            child,
                            port,
                            listening: line,
                            log,
                        });
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Ok(Some(status)) = child.try_wait() {
                        while let Ok(line) = log.recv_timeout(Duration::from_millis(200)) {
                            seen.push_str(&line);
                            seen.push('\n');
                        }
                        return Err(format!("exited with {status}: {seen}"));
                    }
                }
                Err(_) => break,
            }
        }
        let _ = child.kill();
        let _ = child.wait();
        Err(format!("no address logged: {seen}"))
    }

    fn url(&self, path: &str) -> String {
        format!("http://127.0.0.1:{}{path}", self.port)
    }

    /// Stops the server (SIGTERM, a graceful stop) and returns everything it logged.
    fn stop(mut self) -> String {
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let deadline = Instant::now() + START_TIMEOUT;
        while Instant::now() < deadline && matches!(self.child.try_wait(), Ok(None)) {
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        let mut all = String::new();
        while let Ok(line) = self.log.recv_timeout(Duration::from_millis(200)) {
            all.push_str(&line);
            all.push('\n');
        }
        all
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn serve_refuses_every_interface_without_a_token_and_then_requires_one() {
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("cycletune.db");
    let refused = Served::start(&database, "0.0.0.0:0", &[])
        .err()
        .expect("refused");
    assert!(refused.contains("cycletune token create"), "{refused}");

    let secret = create(&database, &["--role", "engineer", "--name", "line-2"]);
    let served = Served::start(&database, "0.0.0.0:0", &[]).expect("serves with a token");
    let client = reqwest::Client::new();
    let anonymous = client.get(served.url("/v1/cells")).send().await.unwrap();
    assert_eq!(
        anonymous.status().as_u16(),
        401,
        "loopback Host, yet every interface"
    );
    let health = client.get(served.url("/healthz")).send().await.unwrap();
    assert_eq!(health.status().as_u16(), 200);
    let authorized = client
        .get(served.url("/v1/cells"))
        .bearer_auth(&secret)
        .send()
        .await
        .unwrap();
    assert_eq!(authorized.status().as_u16(), 200);
    assert!(
        served.listening.contains("every request needs a token"),
        "{}",
        served.listening
    );
    served.stop();

    // The required mode on loopback, too.
    let strict =
        Served::start(&database, "127.0.0.1:0", &[("CYCLETUNE_AUTH", "required")]).expect("serves");
    let anonymous = client.get(strict.url("/v1/cells")).send().await.unwrap();
    assert_eq!(anonymous.status().as_u16(), 401);
    strict.stop();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn secrets_never_reach_the_log_the_answers_or_the_database_files() {
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("cycletune.db");
    let admin = create(&database, &["--role", "admin", "--name", "ops"]);
    let served = Served::start(
        &database,
        "127.0.0.1:0",
        &[("RUST_LOG", "trace"), ("CYCLETUNE_AUTH", "required")],
    )
    .expect("serves");
    let client = reqwest::Client::new();
    let mut answers = String::new();
    let created = client
        .post(served.url("/v1/tokens"))
        .bearer_auth(&admin)
        .json(&serde_json::json!({"name": "plc", "role": "viewer"}))
        .send()
        .await
        .unwrap();
    assert_eq!(created.status().as_u16(), 201);
    let viewer = created.json::<serde_json::Value>().await.unwrap()["secret"]
        .as_str()
        .unwrap()
        .to_owned();
    let wrong = format!("ctk_{}", "Q".repeat(43));
    let cookie = format!("cycletune_token={viewer}");
    let requests = [
        (
            client.get(served.url("/v1/fleet")).bearer_auth(&viewer),
            200,
        ),
        (client.get(served.url("/v1/fleet")).bearer_auth(&wrong), 401),
        (
            client
                .post(served.url("/v1/cells"))
                .bearer_auth(&viewer)
                .json(&serde_json::json!({})),
            403,
        ),
        (
            client.get(served.url("/v1/me")).header("cookie", &cookie),
            200,
        ),
        (
            client
                .post(served.url("/v1/login"))
                .json(&serde_json::json!({"token": wrong})),
            401,
        ),
    ];
    for (request, expected) in requests {
        let response = request.send().await.unwrap();
        assert_eq!(keep(&mut answers, response).await, expected);
    }
    let revoke = client
        .delete(served.url("/v1/tokens/2"))
        .bearer_auth(&admin)
        .send()
        .await
        .unwrap();
    assert_eq!(revoke.status().as_u16(), 200);
    let after = client
        .get(served.url("/v1/fleet"))
        .bearer_auth(&viewer)
        .send()
        .await
        .unwrap();
    assert_eq!(keep(&mut answers, after).await, 401);
    let log = served.stop();
    assert!(log.lines().count() > 20, "a verbose log: {log}");
    assert!(log.contains("/v1/fleet"), "requests are logged");
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir.path()).unwrap() {
        let path = entry.unwrap().path();
        files.push((path.display().to_string(), std::fs::read(&path).unwrap()));
    }
    assert!(!files.is_empty());
    for secret in [&admin, &viewer, &wrong] {
        assert!(!log.contains(secret.as_str()), "a secret in the log");
        assert!(
            !answers.contains(secret.as_str()),
            "a secret in an answer: {answers}"
        );
        // The part after the prefix, in case something logged it apart.
        assert!(!log.contains(&secret[4..]), "a secret's body in the log");
        for (name, bytes) in &files {
            let found = bytes
                .windows(secret.len())
                .any(|window| window == secret.as_bytes());
            assert!(!found, "a secret in clear in {name}");
        }
    }
}

/// Keeps the headers and body of `response` in `answers`; its status.
async fn keep(answers: &mut String, response: reqwest::Response) -> u16 {
    let status = response.status().as_u16();
    answers.push_str(&format!("{:?}", response.headers()));
    answers.push_str(&response.text().await.unwrap());
    status
}
