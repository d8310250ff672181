//! The session page in a real headless browser (Debian's chromium, driven through its
//! chromedriver over the W3C WebDriver protocol) against a real server on loopback, with a
//! session driven over HTTP by a simulated PLC gateway (GET next, simulate the cycle, POST
//! cycles).
//!
//! The page is loaded once and never reloaded: it shows the cell, its cycle-time plot has one
//! data point per measured evaluation, its velocity and torque plots draw every sample of
//! `GET /v1/sessions/{id}/profiles`, and after more cycles are posted the same page shows more
//! evaluations, told by the session's server-sent events; the cells page links the session.
//! The plots are uPlot charts: the tests read each chart's data (`element.uplot`) against the
//! JSON routes, move the mouse over it (its legend shows the values under the pointer), zoom it
//! by a drag and reset it by a double click, and read its canvas where a point is drawn.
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

    /// Runs one sequence of mouse actions (moves, presses, releases), then releases the mouse.
    async fn pointer(&self, steps: Vec<Value>) {
        let actions = json!({"actions": [{
            "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
            "actions": steps,
        }]});
        self.command("POST", "/actions", Some(actions)).await;
        self.command("DELETE", "/actions", None).await;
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
    // Best so far: per evaluation, the fastest measured cycle time up to it that the session
    // holds as its best: the nominal within the limits, then each one confirmed on fresh cycles;
    // nothing before the first.
    let mut expected = Vec::new();
    let mut best = f64::INFINITY;
    for row in rows {
        let counts = (row["purpose"] == "nominal" && row["feasible"] == true)
            || (row["purpose"] == "confirm" && row["confirmed"] == true);
        if counts && let Some(time) = row["cycle_time_s"].as_f64() {
            best = best.min(time);
        }
        expected.push(best.is_finite().then_some(best));
    }
    assert!(
        expected.iter().flatten().count() > 3,
        "several evaluations within the limits"
    );
    let chart = browser
        .wait_for(
            "the best-so-far line over every evaluation",
            &chart_of("cycle-plot"),
            |v| v["x"].as_array().is_some_and(|a| a.len() == expected.len()),
        )
        .await;
    let drawn: Vec<Option<f64>> = series(&chart, "best-so-far")
        .iter()
        .map(Value::as_f64)
        .collect();
    assert_eq!(
        drawn, expected,
        "the best-so-far line steps down at each record"
    );
    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    assert_eq!(
        drawn.last().copied().flatten(),
        status.json["progress"]["best_cycle_time_s"].as_f64(),
        "the line ends at the session's best cycle time"
    );
    // The chart's own legend names every series, the one under it every phase shown.
    for label in [
        "within the limits",
        "over a limit",
        "best so far (confirmed)",
        "fastest screened, awaiting confirmation",
        "nominal cycle time",
    ] {
        assert!(
            chart["legend"]
                .as_array()
                .unwrap()
                .iter()
                .any(|entry| entry["label"] == label),
            "the cycle-time legend names {label}: {}",
            chart["legend"]
        );
    }
    let phases = browser
        .eval(
            "return [...document.querySelectorAll('#cycle-legend [data-legend]')]\
             .map((li) => li.dataset.legend);",
        )
        .await;
    for entry in ["phase-nominal", "phase-model"] {
        assert!(
            phases.as_array().unwrap().iter().any(|v| v == entry),
            "the phases' legend names {entry}: {phases}"
        );
    }
    // The first 2n+1 = 25 evaluations of the derivative-free search build its model: their
    // band covers exactly those, at their place on the x axis; the slower cycles in it are
    // expected.
    assert_eq!(status.json["progress"]["strategy"], "derivative_free");
    let optimize: Vec<&Value> = rows.iter().filter(|r| r["purpose"] == "optimize").collect();
    let initial = 2 * optimize[0]["parameters"].as_array().unwrap().len() + 1;
    assert_eq!(initial, 25, "four motions, three settings each");
    let model: Vec<i64> = optimize
        .iter()
        .take(initial)
        .map(|r| r["evaluation"].as_i64().unwrap())
        .collect();
    let bands = browser
        .eval(
            "const u = document.getElementById('cycle-plot').uplot; \
             return [...u.under.querySelectorAll('.band[data-phase=\"model\"]')].map((b) => ({\
               from: Number(b.dataset.from), to: Number(b.dataset.to), \
               left: parseFloat(b.style.left), width: parseFloat(b.style.width), \
               expected_left: u.valToPos(Number(b.dataset.from) - 0.5, 'x'), \
               expected_right: u.valToPos(Number(b.dataset.to) + 0.5, 'x')}));",
        )
        .await;
    let bands = bands.as_array().unwrap();
    assert!(!bands.is_empty(), "the model building is marked");
    let mut covered = Vec::new();
    for band in bands {
        let (from, to) = (band["from"].as_i64().unwrap(), band["to"].as_i64().unwrap());
        covered.extend(
            rows.iter()
                .map(|r| r["evaluation"].as_i64().unwrap())
                .filter(|e| (from..=to).contains(e)),
        );
        let left = band["left"].as_f64().unwrap();
        let right = left + band["width"].as_f64().unwrap();
        assert!(
            (left - band["expected_left"].as_f64().unwrap()).abs() < 1.0
                && (right - band["expected_right"].as_f64().unwrap()).abs() < 1.0,
            "the band is drawn over its evaluations: {band}"
        );
    }
    assert_eq!(
        covered, model,
        "the model band covers the first 2n+1 searches"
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

/// The uPlot chart of the plot with HTML id `id` as the page holds it (`element.uplot`): its x
/// values, each series' key, label and values, its legend as shown (label and value per row,
/// the x row first) and its x range; `null` while it is not drawn.
fn chart_of(id: &str) -> String {
    format!(
        "const u = (document.getElementById({id:?}) || {{}}).uplot; \
         if (!u) return null; \
         const rows = [...u.root.querySelectorAll('.u-legend .u-series')]; \
         return {{x: u.data[0], \
           series: u.series.slice(1).map((s, i) => ({{key: s.key, label: s.label, values: u.data[i + 1]}})), \
           legend: rows.map((row) => ({{label: row.querySelector('.u-label').textContent, \
                                        value: row.querySelector('.u-value').textContent}})), \
           cursor: u.cursor.idx, min: u.scales.x.min, max: u.scales.x.max, \
           ymin: u.scales.y.min, ymax: u.scales.y.max, \
           zoomed: u.root.parentNode.dataset.zoomed}};"
    )
}

/// The value the legend of a chart read by [`chart_of`] shows for the series `label`.
fn legend_value(chart: &Value, label: &str) -> String {
    let legend = chart["legend"].as_array().expect("legend");
    legend
        .iter()
        .find(|e| e["label"] == label)
        .unwrap_or_else(|| panic!("{label} in the legend: {legend:?}"))["value"]
        .as_str()
        .unwrap()
        .to_owned()
}

/// The values of the series `key` of a chart read by [`chart_of`].
fn series<'a>(chart: &'a Value, key: &str) -> &'a Vec<Value> {
    chart["series"]
        .as_array()
        .expect("series")
        .iter()
        .find(|s| s["key"] == key)
        .unwrap_or_else(|| panic!("no series {key} in {}", chart["series"]))["values"]
        .as_array()
        .expect("values")
}

/// JSON numbers as numbers (a browser writes 38.0 as 38), nulls as `None`.
fn numbers(values: &[Value]) -> Vec<Option<f64>> {
    values.iter().map(Value::as_f64).collect()
}

/// The series of a chart whose key starts with `prefix`: (key, label, values).
fn series_like<'a>(chart: &'a Value, prefix: &str) -> Vec<(&'a str, &'a str, &'a Vec<Value>)> {
    chart["series"]
        .as_array()
        .expect("series")
        .iter()
        .filter(|s| s["key"].as_str().is_some_and(|k| k.starts_with(prefix)))
        .map(|s| {
            (
                s["key"].as_str().unwrap(),
                s["label"].as_str().unwrap(),
                s["values"].as_array().unwrap(),
            )
        })
        .collect()
}

/// The cycle-time and temperature charts against the session's history, once they show
/// `measured` evaluations: one x per evaluation of the history (measured or not yet), each
/// cycle time under "within the limits" or "over a limit" as the history says, the nominal
/// line at the nominal cycle time,
/// each point's predicted temperature, each limit with its value in the legend, and each
/// evaluation over a point's limit marked for that point.
async fn check_convergence_charts(
    server: &TestServer,
    browser: &Browser<'_>,
    session_id: i64,
    measured: usize,
) {
    browser
        .wait_for(
            "one point per measured evaluation",
            &points_of("cycle-plot"),
            |v| *v == json!(measured),
        )
        .await;
    let chart = browser.eval(&chart_of("cycle-plot")).await;
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let status = server.get(&format!("/v1/sessions/{session_id}")).await;
    let rows = history.json["history"].as_array().unwrap();
    let is_measured = |row: &Value| row["cycle_time_s"].is_number();
    assert_eq!(rows.iter().filter(|row| is_measured(row)).count(), measured);
    let evaluations: Vec<Option<f64>> = rows.iter().map(|row| row["evaluation"].as_f64()).collect();
    assert_eq!(numbers(chart["x"].as_array().unwrap()), evaluations);
    let within = numbers(series(&chart, "feasible"));
    let over = numbers(series(&chart, "infeasible"));
    let nominal = status.json["progress"]["nominal_cycle_time_s"].as_f64();
    assert!(nominal.is_some(), "{}", status.text);
    for (i, row) in rows.iter().enumerate() {
        let (shown, empty) = if row["feasible"] == true {
            (within[i], over[i])
        } else {
            (over[i], within[i])
        };
        assert_eq!(
            shown,
            row["cycle_time_s"].as_f64(),
            "evaluation {}",
            row["evaluation"]
        );
        assert_eq!(empty, None, "evaluation {}", row["evaluation"]);
    }
    assert!(
        numbers(series(&chart, "nominal"))
            .iter()
            .all(|v| *v == nominal),
        "the nominal line at {nominal:?}"
    );

    let chart = browser.eval(&chart_of("temperature-plot")).await;
    assert_eq!(numbers(chart["x"].as_array().unwrap()), evaluations);
    let limits = status.json["progress"]["max_temperature_c"]
        .as_array()
        .unwrap();
    for (point, limit) in limits.iter().enumerate() {
        let name = format!("P{}", point + 1);
        let values = numbers(series(&chart, &name));
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(
                values[i],
                row["predicted_temperature_c"][point].as_f64(),
                "{name}"
            );
        }
        // Its limit, with the value in the legend (points sharing a limit share the line).
        let line = series_like(&chart, "limit-")
            .into_iter()
            .find(|(key, _, _)| key.split('-').any(|p| p == name))
            .unwrap_or_else(|| panic!("a limit line for {name}: {}", chart["series"]));
        assert!(
            numbers(line.2).iter().all(|v| *v == limit.as_f64()),
            "{name}: {line:?}"
        );
        let words = format!("{} °C", signed(limit.as_f64().unwrap(), 1));
        assert!(
            line.1.contains(&words)
                && chart["legend"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|e| e["label"] == line.1),
            "the legend names {name}'s limit {words}: {}",
            chart["legend"]
        );
        // Evaluations over this point's limit, and only those, are marked for it.
        let over: Vec<Option<f64>> = rows
            .iter()
            .map(|row| {
                (row["constraints"][point].as_f64().is_some_and(|c| c > 0.0))
                    .then(|| row["predicted_temperature_c"][point].as_f64().unwrap())
            })
            .collect();
        let key = format!("over-{name}");
        if over.iter().all(Option::is_none) {
            assert!(series_like(&chart, &key).is_empty(), "{key}");
        } else {
            assert_eq!(numbers(series(&chart, &key)), over, "{key}");
        }
    }
}

/// The velocity and torque charts of each motion against `GET /v1/sessions/{id}/profiles`:
/// every sample of the current and the best cycle, per joint, at its time, and per sign at
/// most one limit line at the limit of the joint it names. The samples drawn, in total.
async fn check_profile_charts(server: &TestServer, browser: &Browser<'_>, session_id: i64) {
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
        for (kind, limit) in [("torque", "torque_limit"), ("velocity", "velocity_limit")] {
            let id = format!("{kind}-plot-{}", motion + 1);
            let samples: usize = ["current", "best"]
                .iter()
                .map(|cycle| {
                    let trace = &profiles.json[cycle]["motions"][motion];
                    trace["time_s"].as_array().unwrap().len()
                        * trace[kind].as_array().unwrap().len()
                })
                .sum();
            browser
                .wait_for(&format!("every sample in {id}"), &points_of(&id), |v| {
                    *v == json!(samples)
                })
                .await;
            let chart = browser.eval(&chart_of(&id)).await;
            let times = chart["x"].as_array().unwrap();
            for cycle in ["current", "best"] {
                let trace = &profiles.json[cycle]["motions"][motion];
                for (axis, expected) in trace[kind].as_array().unwrap().iter().enumerate() {
                    let values = series(&chart, &format!("{cycle}-J{}", axis + 1));
                    let drawn: Vec<(Option<f64>, Option<f64>)> = times
                        .iter()
                        .zip(values)
                        .filter(|(_, v)| !v.is_null())
                        .map(|(t, v)| (t.as_f64(), v.as_f64()))
                        .collect();
                    let wanted: Vec<(Option<f64>, Option<f64>)> = trace["time_s"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .zip(expected.as_array().unwrap())
                        .map(|(t, v)| (t.as_f64(), v.as_f64()))
                        .collect();
                    assert_eq!(drawn, wanted, "{id}: {cycle} J{}", axis + 1);
                }
            }
            for sign in ["up", "down"] {
                let lines = series_like(&chart, &format!("limit-{sign}"));
                assert!(lines.len() <= 1, "{id}: one limit line per sign: {lines:?}");
                for (_, label, values) in lines {
                    let joint: usize = label
                        .split("(J")
                        .nth(1)
                        .and_then(|rest| rest.split(',').next())
                        .and_then(|n| n.parse().ok())
                        .unwrap_or_else(|| panic!("{id}: the limit names its joint: {label}"));
                    let bound = profiles.json[limit][joint - 1].as_f64().unwrap();
                    let y = if sign == "up" { bound } else { -bound };
                    assert!(
                        values.iter().all(|v| v.as_f64() == Some(y)),
                        "{id}: {label}"
                    );
                }
            }
        }
    }
}

/// Where, in the window (CSS pixels of the viewport), the chart `id` draws the value `x` (at
/// `y`, or half-way up the plot area); the chart is scrolled into view first.
async fn chart_point(browser: &Browser<'_>, id: &str, x: f64, y: Option<f64>) -> (i64, i64) {
    let at = browser
        .command(
            "POST",
            "/execute/sync",
            Some(json!({
                "script": "const u = document.getElementById(arguments[0]).uplot; \
                           u.root.scrollIntoView({block: 'center'}); \
                           const r = u.over.getBoundingClientRect(); \
                           const top = arguments[2] === null ? r.height / 2 : u.valToPos(arguments[2], 'y'); \
                           return [Math.round(r.left + u.valToPos(arguments[1], 'x')), Math.round(r.top + top)];",
                "args": [id, x, y],
            })),
        )
        .await;
    (at[0].as_i64().unwrap(), at[1].as_i64().unwrap())
}

/// A pointer move to `(x, y)` of the viewport, taking `duration_ms`.
fn move_to((x, y): (i64, i64), duration_ms: u64) -> Value {
    json!({"type": "pointerMove", "origin": "viewport", "x": x, "y": y, "duration": duration_ms})
}

/// The first colours of the dashboard's palette (light scheme), of P1 and P2, as RGBA.
const PALETTE: [[u8; 4]; 2] = [[0x00, 0x72, 0xb2, 255], [0xd5, 0x5e, 0x00, 255]];

/// The pixels of a point of series `key`, index `index`, of the chart `id`: its centre and a
/// pixel 3 CSS pixels left of it, on the ring of a hollow point, as RGBA. They are read from a
/// copy of the chart's canvas, made for reading (the browser warns of repeated reads).
fn marker_pixels(id: &str, key: &str, index: usize) -> String {
    format!(
        "const u = document.getElementById({id:?}).uplot; \
         const s = u.series.findIndex((s) => s.key === {key:?}); \
         const x = Math.round(u.valToPos(u.data[0][{index}], 'x', true)); \
         const y = Math.round(u.valToPos(u.data[s][{index}], 'y', true)); \
         const copy = document.createElement('canvas'); \
         copy.width = u.ctx.canvas.width; copy.height = u.ctx.canvas.height; \
         const pen = copy.getContext('2d', {{willReadFrequently: true}}); \
         pen.drawImage(u.ctx.canvas, 0, 0); \
         const at = (dx) => [...pen.getImageData(x + dx, y, 1, 1).data]; \
         return {{centre: at(0), ring: at(-Math.round(3 * devicePixelRatio))}};"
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
    check_convergence_charts(&server, &browser, session_id, first as usize).await;
    let title = browser
        .eval("return document.getElementById('title').textContent;")
        .await;
    assert!(title.as_str().unwrap().contains(CELL_NAME), "{title}");

    // The torque and velocity plots of each motion draw every sample the service computed
    // through the cell's dynamics, for the current and for the best cycle.
    check_profile_charts(&server, &browser, session_id).await;

    // A drag across the cycle-time plot, from the first evaluation to the second, zooms in on
    // them; the zoom stays while the page follows the session.
    let chart = browser.eval(&chart_of("cycle-plot")).await;
    let xs = numbers(chart["x"].as_array().unwrap());
    let (from, to) = (xs[0].unwrap(), xs[1].unwrap());
    let start = chart_point(&browser, "cycle-plot", from, None).await;
    let end = chart_point(&browser, "cycle-plot", to, None).await;
    browser
        .pointer(vec![
            move_to(start, 0),
            json!({"type": "pointerDown", "button": 0}),
            move_to(end, 150),
            json!({"type": "pointerUp", "button": 0}),
        ])
        .await;
    let zoomed = browser
        .wait_for("the zoom", &chart_of("cycle-plot"), |v| {
            v["zoomed"] == "true"
        })
        .await;
    let (min, max) = (
        zoomed["min"].as_f64().unwrap(),
        zoomed["max"].as_f64().unwrap(),
    );
    assert!(
        (min - from).abs() < 0.5 && (max - to).abs() < 0.5,
        "zoomed on evaluations {from} to {to}: {min} to {max}"
    );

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
    let chart = browser.eval(&chart_of("cycle-plot")).await;
    assert_eq!(
        (chart["min"].as_f64(), chart["max"].as_f64()),
        (Some(min), Some(max)),
        "the zoom stays while new evaluations come"
    );
    let status = browser
        .eval("return document.getElementById('updated').textContent;")
        .await;
    assert!(status.as_str().unwrap().contains("live"), "{status}");
    check_convergence_charts(&server, &browser, session_id, later as usize).await;

    // A double click shows every evaluation again, half an evaluation of room at each end.
    let xs = numbers(chart["x"].as_array().unwrap());
    let middle = chart_point(&browser, "cycle-plot", (min + max) / 2.0, None).await;
    browser
        .pointer(vec![
            move_to(middle, 0),
            json!({"type": "pointerDown", "button": 0}),
            json!({"type": "pointerUp", "button": 0}),
            json!({"type": "pointerDown", "button": 0}),
            json!({"type": "pointerUp", "button": 0}),
        ])
        .await;
    let whole = browser
        .wait_for("the zoom reset", &chart_of("cycle-plot"), |v| {
            v["zoomed"] == "false"
        })
        .await;
    assert_eq!(
        (whole["min"].as_f64(), whole["max"].as_f64()),
        (
            Some(xs[0].unwrap() - 0.5),
            Some(xs[xs.len() - 1].unwrap() + 0.5)
        ),
        "every evaluation again"
    );

    // Pointing at an evaluation shows its number and cycle time in the plot's legend, under
    // "within the limits" or "over a limit" as the history has it; away from the plot, the
    // legend shows the latest evaluation.
    let history = server
        .get(&format!("/v1/sessions/{session_id}/history"))
        .await;
    let rows = history.json["history"].as_array().unwrap();
    let measured: Vec<usize> = (0..rows.len())
        .filter(|i| rows[*i]["cycle_time_s"].is_number())
        .collect();
    browser.pointer(vec![move_to((2, 2), 0)]).await;
    let latest = &rows[measured[measured.len() - 1]];
    let idle = browser
        .wait_for(
            "the latest evaluation in the legend",
            &chart_of("cycle-plot"),
            |v| v["cursor"].is_null(),
        )
        .await;
    assert_eq!(
        legend_value(&idle, "evaluation"),
        latest["evaluation"].to_string()
    );
    let shown = if latest["feasible"] == true {
        "within the limits"
    } else {
        "over a limit"
    };
    assert_eq!(
        legend_value(&idle, shown),
        format!("{} s", signed(latest["cycle_time_s"].as_f64().unwrap(), 3))
    );
    for index in [measured[measured.len() / 3], measured[measured.len() - 1]] {
        let row = &rows[index];
        let evaluation = row["evaluation"].as_f64().unwrap();
        let cycle_time = row["cycle_time_s"].as_f64().unwrap();
        let at = chart_point(&browser, "cycle-plot", evaluation, Some(cycle_time)).await;
        browser.pointer(vec![move_to(at, 0)]).await;
        let chart = browser
            .wait_for(
                &format!("the legend of evaluation {evaluation}"),
                &chart_of("cycle-plot"),
                |v| v["cursor"] == json!(index),
            )
            .await;
        let value = |label: &str| legend_value(&chart, label);
        assert_eq!(value("evaluation"), row["evaluation"].to_string());
        let (shown, empty) = if row["feasible"] == true {
            ("within the limits", "over a limit")
        } else {
            ("over a limit", "within the limits")
        };
        assert_eq!(
            value(shown),
            format!("{} s", signed(cycle_time, 3)),
            "{row}"
        );
        assert_eq!(value(empty), "—", "{row}");
    }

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
    // On the plots too: the nominal cycle over a limit is a hollow red point, the point over
    // its limit hollow and red in the temperatures, the one within it filled in its colour.
    let chart = browser
        .wait_for("the cycle-time plot", &chart_of("cycle-plot"), |v| {
            v["x"].as_array().is_some_and(|a| !a.is_empty())
        })
        .await;
    let over = numbers(series(&chart, "infeasible"));
    let within = numbers(series(&chart, "feasible"));
    let over_at: Vec<usize> = (0..over.len()).filter(|i| over[*i].is_some()).collect();
    assert!(
        !over_at.is_empty() && within.iter().all(Option::is_none),
        "the nominal evaluation is over a limit: {over:?}"
    );
    // Half an evaluation of room at each end, and about a second around the cycle time, not
    // a span from zero.
    let xs = numbers(chart["x"].as_array().unwrap());
    assert_eq!(
        (chart["min"].as_f64(), chart["max"].as_f64()),
        (
            Some(xs[0].unwrap() - 0.5),
            Some(xs[xs.len() - 1].unwrap() + 0.5)
        ),
        "{chart}"
    );
    let (low, high) = (
        chart["ymin"].as_f64().unwrap(),
        chart["ymax"].as_f64().unwrap(),
    );
    assert!(
        over.iter().flatten().all(|t| (low..=high).contains(t)) && high - low <= 1.5,
        "the cycle time's scale {low} to {high} fits {over:?}"
    );
    let temperatures = browser.eval(&chart_of("temperature-plot")).await;
    let hollow = |pixels: &Value, what: &str| {
        assert_eq!(
            pixels["centre"],
            json!([255, 255, 255, 255]),
            "{what}: {pixels}"
        );
        let ring = numbers(pixels["ring"].as_array().unwrap());
        let [r, g, b, a] = [0, 1, 2, 3].map(|i| ring[i].unwrap());
        assert!(
            r > g + 60.0 && r > b + 60.0 && a > 200.0,
            "{what}: a red ring, {pixels}"
        );
    };
    let mut hollow_points = 0;
    assert_eq!(margins.len(), PALETTE.len(), "two points");
    for index in over_at {
        let pixels = browser
            .eval(&marker_pixels("cycle-plot", "infeasible", index))
            .await;
        hollow(&pixels, &format!("cycle time {index}"));
        for (point, colour) in PALETTE.iter().enumerate() {
            let key = format!("P{}", point + 1);
            let marked = series_like(&temperatures, &format!("over-{key}"));
            if marked.first().is_some_and(|(_, _, v)| !v[index].is_null()) {
                let pixels = browser
                    .eval(&marker_pixels(
                        "temperature-plot",
                        &format!("over-{key}"),
                        index,
                    ))
                    .await;
                hollow(&pixels, &key);
                hollow_points += 1;
            } else {
                let pixels = browser
                    .eval(&marker_pixels("temperature-plot", &key, index))
                    .await;
                assert_eq!(
                    pixels["centre"],
                    json!(colour),
                    "{key} within its limit, filled in its colour: {pixels}"
                );
            }
        }
    }
    assert!(hollow_points > 0, "the point over its limit is marked");
    browser.screenshot("dashboard-over-limit-session.png").await;
    browser
        .eval("document.getElementById('convergence-title').scrollIntoView();")
        .await;
    browser.screenshot("dashboard-over-limit-plots.png").await;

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
