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

/// The JavaScript value of `script` run asynchronously in the page (the script calls `done`).
async fn eval_async(browser: &Browser<'_>, script: &str) -> Value {
    browser
        .command(
            "POST",
            "/execute/async",
            Some(json!({
                "script": format!("const done = arguments[arguments.length - 1]; {script}"),
                "args": [],
            })),
        )
        .await
}

/// `value` with a true minus sign, as the dashboard writes numbers.
fn signed(value: f64, digits: usize) -> String {
    format!("{value:.digits$}").replace('-', "\u{2212}")
}

/// The best-so-far line, the deploy panel, the evaluation table's CSV and the collapsed
/// optimizer details of a session page showing `session_id`, against the service's own JSON.
async fn check_engineer_panels(server: &TestServer, browser: &Browser<'_>, session_id: i64) {
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let rows = history.json["history"].as_array().expect("history rows");
    // Best so far: per measured evaluation, the fastest cycle time up to it that the session
    // holds as its best: the nominal within the limits, then each one confirmed on fresh cycles.
    let mut expected = Vec::new();
    let mut best = f64::INFINITY;
    for row in rows.iter().filter(|row| row["cycle_time_s"].is_number()) {
        let counts = (row["purpose"] == "nominal" && row["feasible"] == true)
            || (row["purpose"] == "confirm" && row["confirmed"] == true);
        if counts {
            best = best.min(row["cycle_time_s"].as_f64().unwrap());
        }
        if best.is_finite() {
            expected.push(best);
        }
    }
    assert!(expected.len() > 3, "several evaluations within the limits");
    let line = browser
        .wait_for(
            "the best-so-far line over every evaluation",
            "const line = document.querySelector('#cycle-plot path.best-so-far'); \
             return line ? JSON.parse(line.dataset.values) : null;",
            |v| v.as_array().is_some_and(|a| a.len() == expected.len()),
        )
        .await;
    let drawn: Vec<f64> = line
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(
        drawn, expected,
        "the best-so-far line steps down at each record"
    );
    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(
        drawn.last().copied(),
        status.json["progress"]["best_cycle_time_s"].as_f64(),
        "the line ends at the session's best cycle time"
    );
    let legend = browser
        .eval(
            "return [...document.querySelectorAll('#cycle-legend [data-legend]')]\
             .map((li) => li.dataset.legend);",
        )
        .await;
    for entry in [
        "feasible",
        "infeasible",
        "best-so-far",
        "nominal",
        "phase-nominal",
    ] {
        assert!(
            legend.as_array().unwrap().iter().any(|v| v == entry),
            "the cycle-time legend names {entry}: {legend}"
        );
    }
    // The first 2n+1 = 25 evaluations of the derivative-free search build its model: their
    // band is named, the slower cycles in it are expected.
    assert_eq!(status.json["progress"]["strategy"], "derivative_free");
    let model_band = browser
        .eval("return document.querySelectorAll('#cycle-plot rect[data-phase=\"model\"]').length;")
        .await;
    assert!(
        model_band.as_u64().unwrap() >= 1,
        "the model building is marked"
    );

    // The deploy panel: per motion, the settings of the best cycle in % of the joint limits,
    // and what holds the motion.
    let result = server
        .get(&format!("/v1/sessions/{session_id}/result"))
        .await;
    assert_eq!(result.status, 200, "{}", result.text);
    let motions = result.json["motions"].as_array().expect("motions");
    let shown = browser
        .wait_for(
            "the deploy panel of the best cycle",
            "return [...document.querySelectorAll('#deploy-table tbody tr')].map((tr) => ({\
               motion: tr.dataset.motion, \
               settings: [...tr.querySelectorAll('td[data-setting] strong')].map((s) => s.textContent), \
               held: tr.lastElementChild.textContent}));",
            |v| v.as_array().is_some_and(|a| a.len() == motions.len()),
        )
        .await;
    for (motion, row) in motions.iter().zip(shown.as_array().unwrap()) {
        let index = motion["motion"].as_u64().unwrap();
        assert_eq!(row["motion"], json!((index + 1).to_string()), "{row}");
        let percent = &motion["settings"]["percent_of_limits"];
        let typed: Vec<String> = ["acceleration_pct", "velocity_pct", "deceleration_pct"]
            .iter()
            .map(|field| format!("{} %", signed(percent[field].as_f64().unwrap(), 1)))
            .collect();
        assert_eq!(row["settings"], json!(typed), "motion {index}: {row}");
        let binding = result.json["limited_by"]
            .as_array()
            .expect("limited_by")
            .iter()
            .find(|b| b["motion"] == motion["motion"])
            .expect("a binding per motion");
        let held = row["held"].as_str().unwrap();
        let binding = &binding["binding"];
        let words = match binding["kind"].as_str().unwrap() {
            "thermal_limit" => format!("P{}", binding["point"].as_u64().unwrap() + 1),
            "joint_limit" => format!(
                "J{} {} limit",
                binding["joint"].as_u64().unwrap() + 1,
                binding["quantity"].as_str().unwrap()
            ),
            "user_bound" => "scale bound".to_owned(),
            _ => "nothing".to_owned(),
        };
        assert!(
            held.contains(&words),
            "motion {index} held by {binding}: {held}"
        );
    }

    // The evaluation table downloads as CSV: a header and one line per history row.
    let csv = eval_async(
        browser,
        "const link = document.getElementById('history-csv'); \
         fetch(link.href).then((r) => r.text()).then((text) => done({name: link.download, text}));",
    )
    .await;
    assert_eq!(
        csv["name"],
        json!(format!("cycletune-session-{session_id}-evaluations.csv"))
    );
    let text = csv["text"].as_str().unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("evaluation,purpose,phase,role,cycles,cycle_time_s,within_limits"),
        "{}",
        lines[0]
    );
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let rows = history.json["history"].as_array().unwrap();
    assert_eq!(
        lines.len(),
        rows.len() + 1,
        "one line per evaluation: {text}"
    );
    for (line, row) in lines[1..].iter().zip(rows) {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields[0], row["evaluation"].to_string(), "{line}");
        assert_eq!(fields[1], row["purpose"].as_str().unwrap(), "{line}");
        match row["cycle_time_s"].as_f64() {
            Some(t) => assert_eq!(fields[5].parse::<f64>().unwrap(), t, "{line}"),
            None => assert_eq!(fields[5], "", "{line}"),
        }
        assert_eq!(fields[6], row["feasible"].to_string(), "{line}");
    }

    // Optimizer internals wait in a collapsed section, out of the summary.
    let details = browser
        .eval(
            "return {open: document.getElementById('details').open, \
             summary: document.getElementById('summary').textContent, \
             inside: document.getElementById('details').textContent};",
        )
        .await;
    assert_eq!(details["open"], json!(false));
    for internal in ["Trust radius", "Outer iteration", "Multiplier", "Penalty"] {
        assert!(
            !details["summary"].as_str().unwrap().contains(internal),
            "{details}"
        );
        assert!(
            details["inside"].as_str().unwrap().contains(internal),
            "{details}"
        );
    }
    let budget = status.json["spec"]["stop"]["max_cycles"].as_u64().unwrap();
    let cycles = status.json["progress"]["cycles_used"].as_u64().unwrap();
    assert!(
        details["summary"]
            .as_str()
            .unwrap()
            .contains(&format!("{cycles} of {budget}")),
        "cycles used out of the budget up front: {details}"
    );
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

    // More cycles, past the search's model building, and the same page, never reloaded,
    // shows more evaluations.
    common::drive_gateway(&server.client, &server.base, session_id, &mut sim, 34).await;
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

    check_engineer_panels(&server, &browser, session_id).await;

    // The whole page, as a control-room screen shows it when scrolled.
    browser.resize(1400, 4200).await;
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
        .eval("return document.querySelectorAll('#cells-body [data-safety=\"ok\"]').length === 0 || document.querySelectorAll('#cells-body [data-safety=\"near\"], #cells-body [data-safety=\"over\"]').length > 0;")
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

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_point_over_its_limit_reads_the_same_on_both_pages() {
    let Some(path) = driver_or_skip() else {
        return;
    };
    // Limits at 34.3 °C: the nominal cycle's points (34.22 and 34.38 °C) keep +1.2 % and
    // −1.2 % of their 6.3 K headroom (34.3 − 3 − 25): one near its limit, one over.
    let server = TestServer::start().await;
    let (session_id, margins) = common::nominal_session_with_limit(&server, CELL_NAME, 34.3).await;
    let badge = |point: usize, margin: f64| {
        let (symbol, words) = if margin < 0.0 {
            ("✖", "over limit")
        } else if margin < 0.05 {
            ("▲", "near limit")
        } else {
            ("✔", "ok")
        };
        format!(
            "{symbol} P{} {} % {words}",
            point + 1,
            signed(100.0 * margin, 1)
        )
    };
    let expected: Vec<String> = margins
        .iter()
        .enumerate()
        .map(|(point, margin)| badge(point, *margin))
        .collect();
    assert!(
        margins.iter().any(|m| *m < 0.0) && margins.iter().any(|m| (0.0..0.05).contains(m)),
        "the setup puts one point over and one near its limit: margins {margins:?}"
    );

    let driver = Driver::start(&path).await;
    let browser = driver.browser(1280, 900).await;
    let page = format!("/sessions/{session_id}");
    browser
        .login(&server.base, &server.tokens.viewer, &page)
        .await;
    let badges = "return [...document.querySelectorAll('#points-body .safety')]\
                  .map((b) => b.textContent);";
    let on_session = browser
        .wait_for(
            "the margin of every point on the session page",
            badges,
            |v| *v == json!(expected),
        )
        .await;
    let summary = browser
        .eval("return document.querySelector('#summary .safety-box dd').textContent;")
        .await;
    assert_eq!(
        summary,
        json!("✖ over limit"),
        "the summary names the worst state"
    );
    browser.screenshot("dashboard-over-limit-session.png").await;

    browser.open(&format!("{}/", server.base)).await;
    let on_cells = browser
        .wait_for(
            "the margin of every point on the cells page",
            "return [...document.querySelectorAll('#cells-body .safety')].map((b) => b.textContent);",
            |v| v.as_array().is_some_and(|a| !a.is_empty()),
        )
        .await;
    assert_eq!(on_cells, on_session, "the same words on both pages");
    let alert = browser
        .eval(
            "const row = document.querySelector('#cells-body tr.alert'); \
             return row ? row.children[1].textContent : null;",
        )
        .await;
    assert!(
        alert
            .as_str()
            .is_some_and(|a| a.starts_with("⚠ over limit")),
        "the cell stands out as an alert: {alert}"
    );
    browser.screenshot("dashboard-over-limit-cells.png").await;
    let console = browser.console().await;
    assert!(console.is_empty(), "console entries: {console:#?}");
    browser.close().await;
    server.stop().await;
}
