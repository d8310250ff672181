//! The session page in a real headless browser (Debian's chromium, driven through its
//! chromedriver over the W3C WebDriver protocol) against a real server on loopback, with a
//! session driven over HTTP by a simulated PLC gateway (GET next, simulate the cycle, POST
//! cycles).
//!
//! The page is loaded once and never reloaded: it shows the cell, its cycle-time plot has one
//! data point per measured evaluation, its velocity and torque plots draw every sample of
//! `GET /v1/sessions/{id}/profiles`, and after more cycles are posted the same page shows more
//! evaluations, told by the session's server-sent events; the cells page links the session.
//! The browser's console stays empty. The browser logs in on the login page with a viewer
//! token first; the server, as every test server, takes no request without a token.
//!
//! A page of another origin, in a browser logged in as an engineer, cannot cancel a session;
//! the same request from the dashboard's own origin can.
//! Screenshots of a control-room and a phone-sized window are saved under `target/`.
//!
//! Skips with a message when chromedriver is not installed, except in CI (`CI=true`), where
//! `.ci/run` installs it and a missing driver is a failure. `CYCLETUNE_CHROMEDRIVER` overrides
//! the driver's path (empty: as if none were installed).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine as _;
use common::{TestServer, with};
use serde_json::{Value, json};

/// Longest wait for the driver, for a page to show what is expected, or for one command.
const WAIT: Duration = Duration::from_secs(60);
/// Pause between two looks at the page while waiting.
const LOOK_EVERY: Duration = Duration::from_millis(100);

const CELL_NAME: &str = "dashboard-live-cell";

/// `CYCLETUNE_CHROMEDRIVER` if set (empty: no driver), else `chromedriver` on the PATH.
fn chromedriver() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("CYCLETUNE_CHROMEDRIVER") {
        return (!path.is_empty()).then(|| PathBuf::from(path));
    }
    let dirs = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&dirs)
        .map(|dir| dir.join("chromedriver"))
        .find(|path| path.is_file())
}

/// A chromedriver process on a free loopback port, killed on drop.
struct Driver {
    child: Child,
    base: String,
    client: reqwest::Client,
}

impl Driver {
    async fn start(path: &Path) -> Self {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|listener| listener.local_addr())
            .expect("a free port")
            .port();
        let child = Command::new(path)
            .arg(format!("--port={port}"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start chromedriver");
        let driver = Self {
            child,
            base: format!("http://127.0.0.1:{port}"),
            client: reqwest::Client::new(),
        };
        let deadline = Instant::now() + WAIT;
        loop {
            let ready = driver
                .client
                .get(format!("{}/status", driver.base))
                .send()
                .await;
            if let Ok(reply) = ready
                && let Ok(body) = reply.json::<Value>().await
                && body["value"]["ready"] == true
            {
                return driver;
            }
            assert!(Instant::now() < deadline, "chromedriver did not get ready");
            tokio::time::sleep(LOOK_EVERY).await;
        }
    }

    /// A new headless browser window of `width`×`height` pixels.
    async fn browser(&self, width: u32, height: u32) -> Browser<'_> {
        let mut options = json!({"args": [
            "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--no-first-run", "--disable-background-networking", "--disable-extensions",
            "--disable-component-update", "--disable-sync", "--hide-scrollbars",
            // Loopback only: every other host name fails to resolve.
            "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
            format!("--window-size={width},{height}"),
        ]});
        if let Some(binary) = std::env::var_os("CYCLETUNE_CHROMIUM").filter(|b| !b.is_empty()) {
            options["binary"] = json!(binary.to_string_lossy());
        }
        let body = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": options,
            "goog:loggingPrefs": {"browser": "ALL"},
        }}});
        let reply = self.command("POST", "/session", Some(body)).await;
        let id = reply["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no WebDriver session: {reply}"))
            .to_owned();
        Browser { driver: self, id }
    }

    /// Sends one WebDriver command; its `value`, or a panic with the driver's error.
    async fn command(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let url = format!("{}{path}", self.base);
        let request = match method {
            "GET" => self.client.get(url),
            "DELETE" => self.client.delete(url),
            _ => self
                .client
                .post(url)
                .json(&body.unwrap_or_else(|| json!({}))),
        };
        let reply = tokio::time::timeout(WAIT, request.send())
            .await
            .unwrap_or_else(|_| panic!("WebDriver {method} {path} timed out"))
            .expect("chromedriver answers");
        let status = reply.status();
        let body: Value = reply.json().await.expect("a JSON answer");
        assert!(status.is_success(), "WebDriver {method} {path}: {body}");
        body["value"].clone()
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One browser window.
struct Browser<'a> {
    driver: &'a Driver,
    id: String,
}

impl Browser<'_> {
    async fn command(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let path = format!("/session/{}{path}", self.id);
        self.driver.command(method, &path, body).await
    }

    async fn open(&self, url: &str) {
        self.command("POST", "/url", Some(json!({"url": url})))
            .await;
    }

    /// The value of a JavaScript function body run in the page.
    async fn eval(&self, script: &str) -> Value {
        self.command(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
        .await
    }

    /// Looks at the page with `script` until `accept` takes what it returns; that value.
    async fn wait_for(&self, what: &str, script: &str, accept: impl Fn(&Value) -> bool) -> Value {
        let deadline = Instant::now() + WAIT;
        loop {
            let value = self.eval(script).await;
            if accept(&value) {
                return value;
            }
            assert!(
                Instant::now() < deadline,
                "the page never showed {what}; last look: {value}"
            );
            tokio::time::sleep(LOOK_EVERY).await;
        }
    }

    /// Every console entry so far (errors, warnings, failed loads, logs); the script never
    /// logs, so each one is a fault.
    async fn console(&self) -> Vec<Value> {
        let entries = self
            .command("POST", "/se/log", Some(json!({"type": "browser"})))
            .await;
        entries.as_array().cloned().unwrap_or_default()
    }

    async fn screenshot(&self, file: &str) {
        let encoded = self.command("GET", "/screenshot", None).await;
        let png = base64::engine::general_purpose::STANDARD
            .decode(encoded.as_str().expect("base64 text"))
            .expect("base64 PNG");
        assert!(png.starts_with(b"\x89PNG"), "{file} is a PNG");
        let path = common::target_dir().join(file);
        std::fs::write(&path, png).expect("write the screenshot");
        eprintln!("screenshot: {}", path.display());
    }

    async fn resize(&self, width: u32, height: u32) {
        self.command(
            "POST",
            "/window/rect",
            Some(json!({"width": width, "height": height})),
        )
        .await;
    }

    async fn close(self) {
        self.command("DELETE", "", None).await;
    }

    /// Logs in on the login page of `base` with `token` and waits for the page `next`.
    async fn login(&self, base: &str, token: &str, next: &str) {
        self.open(&format!("{base}/login?next={next}")).await;
        self.wait_for(
            "the login form",
            "return document.getElementById('login') !== null;",
            |v| *v == json!(true),
        )
        .await;
        self.command(
            "POST",
            "/execute/sync",
            Some(json!({
                "script": "document.getElementById('token').value = arguments[0]; \
                           document.getElementById('login').requestSubmit();",
                "args": [token],
            })),
        )
        .await;
        self.wait_for(
            "the page after the login",
            "return location.pathname;",
            |v| v == next,
        )
        .await;
    }
}

/// The driver, or `None` (the test skips) when it is missing outside CI.
fn driver_or_skip() -> Option<PathBuf> {
    let found = chromedriver();
    if found.is_none() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but no chromedriver: .ci/run should have installed it"
        );
        eprintln!(
            "SKIPPED live dashboard test: chromedriver is not installed \
             (apt-get install chromium-driver)"
        );
    }
    found
}

/// Evaluations with a measured cycle time, from the session's history route.
async fn measured_evaluations(server: &TestServer, session_id: i64) -> u64 {
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    assert_eq!(history.status, 200, "{}", history.text);
    history.json["history"]
        .as_array()
        .expect("history rows")
        .iter()
        .filter(|row| row["cycle_time_s"].is_number())
        .count() as u64
}

/// The `data-points` count of the plot with HTML id `id`, `null` while it is not drawn.
fn points_of(id: &str) -> String {
    format!(
        "const plot = document.getElementById({id:?}); \
         return plot && plot.dataset.points !== undefined ? Number(plot.dataset.points) : null;"
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_session_page_follows_the_session_live() {
    let Some(path) = driver_or_skip() else {
        return;
    };
    let server = TestServer::start().await;
    let cell = with(common::pick_and_place_cell(), "/name", json!(CELL_NAME));
    let start = common::augmented_lagrangian_start();
    let (_, _, session_id) =
        common::start_session(&server, &cell, &common::pick_and_place_task(), &start).await;
    let mut sim = common::exact_sim(&cell, 1);
    let turns = common::drive_gateway(&server.client, &server.base, session_id, &mut sim, 6).await;
    assert_eq!(turns.len(), 6);
    let first = measured_evaluations(&server, session_id).await;
    assert!(first >= 3, "six cycles measure several evaluations");

    let driver = Driver::start(&path).await;
    let browser = driver.browser(1280, 1600).await;
    // A viewer logs in: the login page keeps the token in a cookie and goes to the session.
    let page = format!("/sessions/{session_id}");
    browser
        .login(&server.base, &server.tokens.viewer, &page)
        .await;
    let who = browser
        .wait_for(
            "the caller in the header",
            "const who = document.getElementById('who'); return who ? who.textContent : null;",
            |v| v.is_string(),
        )
        .await;
    assert!(
        who.as_str().unwrap().contains("test-viewer · viewer"),
        "{who}"
    );
    browser
        .wait_for(
            "one point per measured evaluation",
            &points_of("cycle-plot"),
            |v| *v == json!(first),
        )
        .await;
    let title = browser
        .eval("return document.getElementById('title').textContent;")
        .await;
    assert!(title.as_str().unwrap().contains(CELL_NAME), "{title}");
    let temperatures = browser.eval(&points_of("temperature-plot")).await;
    assert!(temperatures.as_u64().unwrap() >= first, "{temperatures}");
    let limits = browser
        .eval("return document.querySelectorAll('#temperature-plot .limit').length;")
        .await;
    assert!(
        limits.as_u64().unwrap() > 0,
        "the temperature limit is drawn"
    );

    // The torque and velocity plots of each motion draw every sample the service computed
    // through the cell's dynamics, for the current and for the best cycle.
    let profiles = server
        .get(&format!("/v1/sessions/{session_id}/profiles"))
        .await;
    assert_eq!(profiles.status, 200, "{}", profiles.text);
    assert!(
        !profiles.json["best"].is_null(),
        "a feasible cycle is measured"
    );
    let motions = profiles.json["current"]["motions"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(motions, 4);
    for motion in 0..motions {
        let samples: usize = ["current", "best"]
            .iter()
            .map(|cycle| {
                let trace = &profiles.json[cycle]["motions"][motion];
                trace["time_s"].as_array().unwrap().len()
                    * trace["torque"].as_array().unwrap().len()
            })
            .sum();
        for kind in ["torque", "velocity"] {
            let id = format!("{kind}-plot-{}", motion + 1);
            browser
                .wait_for(&format!("every sample in {id}"), &points_of(&id), |v| {
                    *v == json!(samples)
                })
                .await;
        }
    }

    // More cycles, and the same page, never reloaded, shows more evaluations.
    common::drive_gateway(&server.client, &server.base, session_id, &mut sim, 10).await;
    let later = measured_evaluations(&server, session_id).await;
    assert!(later > first);
    browser
        .wait_for(
            "the evaluations measured since",
            &points_of("cycle-plot"),
            |v| *v == json!(later),
        )
        .await;
    let status = browser
        .eval("return document.getElementById('updated').textContent;")
        .await;
    assert!(status.as_str().unwrap().contains("live"), "{status}");

    browser.screenshot("dashboard-screenshot.png").await;
    browser.resize(390, 1600).await;
    browser
        .wait_for("the phone layout", "return window.innerWidth;", |v| {
            v.as_u64().is_some_and(|w| w <= 400)
        })
        .await;
    browser.screenshot("dashboard-screenshot-phone.png").await;

    // The fleet page links the session, whose points keep 37 % of their headroom: not near.
    browser.resize(1280, 500).await;
    browser.open(&format!("{}/", server.base)).await;
    let link = format!("/sessions/{session_id}");
    browser
        .wait_for(
            "the session's link",
            &format!("return document.querySelector('a[href=\"{link}\"]') !== null;"),
            |v| *v == json!(true),
        )
        .await;
    let near = browser
        .eval("return document.body.innerHTML.includes('near the limit');")
        .await;
    assert_eq!(near, json!(false), "37 % of headroom left is not near");
    browser.screenshot("dashboard-fleet.png").await;
    let console = browser.console().await;
    assert!(console.is_empty(), "console entries: {console:#?}");
    browser.close().await;
    server.stop().await;
}

/// A page of another origin (another port of 127.0.0.1) whose script posts a bodyless
/// command to `target` as a cross-site "simple" request, the kind a browser sends without a
/// preflight and with the cookies of the target; the title says when the post went out.
async fn hostile_origin(target: String) -> (String, tokio::task::JoinHandle<()>) {
    let page = format!(
        "<!doctype html><html lang=\"en\"><head><title>loading</title></head><body><script>\
         fetch({target:?}, {{method: 'POST', mode: 'no-cors', credentials: 'include', \
         headers: {{'content-type': 'text/plain'}}, body: 'x'}})\
         .then(() => {{ document.title = 'sent'; }}, () => {{ document.title = 'failed'; }});\
         </script></body></html>"
    );
    let app = axum::Router::new().route(
        "/",
        axum::routing::get(move || {
            let page = page.clone();
            async move { axum::response::Html(page) }
        }),
    );
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let base = format!("http://{}", listener.local_addr().unwrap());
    let handle = tokio::spawn(async move {
        axum::serve(listener, app).await.unwrap();
    });
    (base, handle)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_page_of_another_origin_cannot_cancel_a_session() {
    let Some(path) = driver_or_skip() else {
        return;
    };
    let server = TestServer::start().await;
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (_, _, session_id) = common::start_session(
        &server,
        &common::cell_example(),
        &common::task_example(),
        &start,
    )
    .await;
    let cancel = format!("{}/v1/sessions/{session_id}/cancel", server.base);
    let (hostile, hostile_server) = hostile_origin(cancel.clone()).await;

    let driver = Driver::start(&path).await;
    let browser = driver.browser(1024, 768).await;
    // An engineer, logged in to the dashboard, opens another site in the same browser.
    browser
        .login(&server.base, &server.tokens.engineer, "/")
        .await;
    let before = server.snapshot().await;
    browser.open(&format!("{hostile}/")).await;
    browser
        .wait_for("the hostile post sent", "return document.title;", |v| {
            v == "sent" || v == "failed"
        })
        .await;
    let state = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(state.json["state"], "running", "{}", state.text);
    assert_eq!(
        server.snapshot().await,
        before,
        "the hostile post changed nothing"
    );

    // The very same request from the dashboard's own origin is the engineer's to make.
    browser.open(&format!("{}/", server.base)).await;
    let status = browser
        .command(
            "POST",
            "/execute/async",
            Some(json!({
                "script": "const done = arguments[arguments.length - 1]; \
                           fetch(arguments[0], {method: 'POST', headers: \
                           {'content-type': 'text/plain'}, body: 'x'}) \
                           .then((r) => done(r.status), (e) => done(String(e)));",
                "args": [cancel],
            })),
        )
        .await;
    assert_eq!(status, json!(200));
    let state = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(state.json["state"], "cancelled");
    browser.close().await;
    hostile_server.abort();
    server.stop().await;
}
