//! The dashboard in a real headless browser (Debian's chromium) against a real server on
//! loopback: the cells page loads, its script runs to completion, and it lists the registered
//! cell. Screenshots of a control-room and a phone-sized window are saved under `target/`.
//!
//! The session page, which follows its session's server-sent events (a stream that keeps
//! `--dump-dom`'s virtual time from running out), is tested live through chromedriver in
//! `dashboard_live.rs`, which also logs in with a viewer token. `--dump-dom` cannot fill a
//! form, so the server here lets loopback callers in without a token, as the quick start does.
//!
//! Skips with a message when no chromium is installed, except in CI (`CI=true`), where
//! `.ci/run` installs it and a missing browser is a failure. `CYCLETUNE_CHROMIUM` overrides
//! the browser's path (empty: as if none were installed).

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{TestServer, cell_example, with};
use serde_json::json;

/// Longest a browser run may take before it is killed and the test fails.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(60);

/// Virtual time the page gets to load and run its first polls [ms]; the browser stops waiting
/// as soon as the page is idle for that long, so this bounds the run, it does not slow it.
const VIRTUAL_TIME_BUDGET_MS: u32 = 5000;

const CELL_NAME: &str = "dashboard-browser-cell";

/// `CYCLETUNE_CHROMIUM` if set (empty: no browser), else `chromium` on the PATH.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("CYCLETUNE_CHROMIUM") {
        return (!path.is_empty()).then(|| PathBuf::from(path));
    }
    let dirs = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&dirs)
        .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name)))
        .find(|path| path.is_file())
}

/// Runs chromium headless on `url` with `extra` arguments; its stdout, or a panic after
/// [`BROWSER_TIMEOUT`] or when the page wrote to the console (the script never logs, so any
/// console line is an error: an uncaught exception or a failed load).
fn run_browser(browser: &Path, url: &str, extra: &[String]) -> String {
    let profile = tempfile::tempdir().expect("browser profile directory");
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--disable-dev-shm-usage",
            // Console messages go to stderr as `INFO:CONSOLE` lines.
            "--enable-logging=stderr",
            "--v=0",
            // Loopback only: every other host name fails to resolve.
            "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
            &format!("--virtual-time-budget={VIRTUAL_TIME_BUDGET_MS}"),
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start chromium");
    let mut stdout = child.stdout.take().expect("piped stdout");
    let mut stderr = child.stderr.take().expect("piped stderr");
    let out_reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stdout.read_to_string(&mut text);
        text
    });
    let err_reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stderr.read_to_string(&mut text);
        text
    });
    let deadline = Instant::now() + BROWSER_TIMEOUT;
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for chromium") {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium did not finish {url} within {BROWSER_TIMEOUT:?}; stderr: {}",
                err_reader.join().unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = out_reader.join().unwrap_or_default();
    let err = err_reader.join().unwrap_or_default();
    assert!(
        status.success(),
        "chromium failed on {url}: {status}; stderr: {err}"
    );
    let console: Vec<&str> = err.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(
        console.is_empty(),
        "console messages on {url}: {console:#?}"
    );
    out
}

/// The browser, or `None` (the test skips) when it is missing outside CI.
fn browser_or_skip() -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but no chromium: .ci/run should have installed it"
        );
        eprintln!(
            "SKIPPED dashboard browser test: chromium is not installed (apt-get install chromium)"
        );
    }
    found
}

async fn dump_dom(browser: &Path, url: &str) -> String {
    let (browser, url) = (browser.to_path_buf(), url.to_owned());
    tokio::task::spawn_blocking(move || {
        run_browser(
            &browser,
            &url,
            &["--dump-dom".to_owned(), "--window-size=1280,800".to_owned()],
        )
    })
    .await
    .expect("browser thread")
}

async fn screenshot(browser: &Path, url: &str, file: &str, size: &str) {
    let path = common::target_dir().join(file);
    let _ = std::fs::remove_file(&path);
    let args = vec![
        format!("--screenshot={}", path.display()),
        format!("--window-size={size}"),
        "--hide-scrollbars".to_owned(),
    ];
    let (browser, url) = (browser.to_path_buf(), url.to_owned());
    tokio::task::spawn_blocking(move || run_browser(&browser, &url, &args))
        .await
        .expect("browser thread");
    let png = std::fs::read(&path).expect("the screenshot was written");
    assert!(png.starts_with(b"\x89PNG"), "{} is a PNG", path.display());
    eprintln!("screenshot: {}", path.display());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_cells_page_lists_the_cell_in_a_real_browser() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let server = TestServer::start_anonymous().await;
    let cell = with(cell_example(), "/name", json!(CELL_NAME));
    let created = server.create("/v1/cells", &cell).await;
    let cell_id = created["cell_id"].as_i64().expect("cell_id");

    let url = format!("{}/", server.base);
    let dom = dump_dom(&browser, &url).await;
    assert!(dom.contains(CELL_NAME), "the page shows the cell: {dom}");
    assert!(
        dom.contains(&format!("data-cell=\"{cell_id}\"")),
        "one row for the cell: {dom}"
    );
    // The status line changes only after a complete refresh without a script error.
    assert!(dom.contains("Updated "), "the first poll completed: {dom}");
    assert!(!dom.contains("Update failed"), "{dom}");
    screenshot(&browser, &url, "dashboard-cells.png", "1280,800").await;
    screenshot(&browser, &url, "dashboard-cells-phone.png", "390,844").await;
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_point_near_its_limit_is_marked_in_words_not_only_in_colour() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    // Limits at 34.6 °C: the nominal cycle's points (34.1 and 34.3 °C at the 38 °C limits) are
    // left with 5.7 % and 3.4 % of their 6.6 K headroom (34.6 − 3 − 25).
    let server = TestServer::start_anonymous().await;
    let (_, margins) = common::nominal_session_with_limit(&server, CELL_NAME, 34.6).await;
    let near = margins.iter().filter(|m| (0.0..0.05).contains(*m)).count();
    assert!(
        near > 0,
        "the setup puts a point near its limit: margins {margins:?}"
    );
    let index = format!("{}/", server.base);
    let cells = dump_dom(&browser, &index).await;
    assert_eq!(
        cells.matches("near limit\"").count(),
        near,
        "every near point, and only those, says so: {cells}"
    );
    assert_eq!(
        cells.matches("data-safety=\"near\"").count(),
        near,
        "{cells}"
    );
    assert!(
        cells.contains("▲ P"),
        "a symbol marks it besides the colour"
    );
    screenshot(&browser, &index, "dashboard-near-limit.png", "1280,500").await;
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_alert_beyond_the_first_page_is_announced_for_the_whole_fleet() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    // A hundred quiet cells, then one over its limit (34.3 °C) whose name sorts last: by name,
    // it is on the second page of 100. Anonymous on loopback, as the quick start, but without
    // the write rate limit: the setup posts faster than any engineer.
    let defaults = cycletune::api::Settings::default();
    let settings = cycletune::api::Settings {
        auth: cycletune::api::AuthSettings {
            write_rate_per_s: 0,
            ..defaults.auth.clone()
        },
        ..defaults
    };
    let server =
        TestServer::start_exact(std::sync::Arc::new(common::TestDir::new()), settings).await;
    for n in 0..100 {
        let cell = with(cell_example(), "/name", json!(format!("cell-{n:03}")));
        server.create("/v1/cells", &cell).await;
    }
    let (session_id, _) = common::nominal_session_with_limit(&server, "zz-hot", 34.3).await;
    let hot = server.get(&format!("/v1/sessions/{session_id}")).await.json["cell_id"]
        .as_i64()
        .expect("cell_id");

    let by_name = format!("{}/?sort=name", server.base);
    let dom = dump_dom(&browser, &by_name).await;
    assert!(dom.contains("Updated "), "the first poll completed: {dom}");
    assert!(
        !dom.contains(&format!("data-cell=\"{hot}\"")),
        "the hot cell is not on the first page by name"
    );
    assert!(
        dom.contains("⚠ 1 cell needs attention across the fleet (1 over limit): zz-hot"),
        "the banner names it all the same: {dom}"
    );
    assert!(dom.contains("List them first"), "{dom}");
    assert!(dom.contains("100 cells on this page, 101 in all"), "{dom}");
    assert!(dom.contains("Next 100 cells"), "{dom}");

    // Alerts first (the page's default order): the hot cell leads the first page.
    let dom = dump_dom(&browser, &format!("{}/", server.base)).await;
    let first_row = dom.find("data-cell=").expect("rows");
    assert!(
        dom[first_row..].starts_with(&format!("data-cell=\"{hot}\"")),
        "the alert is the first row: {dom}"
    );
    assert!(dom.contains("(listed first)"), "{dom}");
    server.stop().await;
}
