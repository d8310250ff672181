//! The fleet dashboard: HTML pages and their static assets, embedded in the binary.
//!
//! `/` lists every cell with the state of its latest session, the cycles used out of the
//! budget, the current and best cycle time, the gain over nominal, the temperature margin of
//! each representative point and the alerts (a point over its limit, a failed session, a
//! stalled gateway); `/sessions/{session_id}` shows what to deploy (per motion, the settings in
//! % of the joint limits and what binds them), the convergence (cycle time with the best so far
//! and the phases, predicted stabilized temperature per point, with the limits), the
//! evaluations as a table and a CSV file, and the joint velocities and torques of the current
//! and best cycle. The pages are static: their script polls the JSON routes of `/v1` (fleet,
//! sessions, history, result, next, profiles) from the same origin, so nothing is fetched from
//! another host and the service needs no template engine.
//!
//! The plots are drawn by uPlot 1.6.32 (MIT licence, 51 KB minified, no dependency), vendored
//! unchanged under `assets/dashboard/vendor/uplot-1.6.32/` with its licence, and served from
//! here at a path that names its version, so that browsers may keep it for a year.

use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};

/// The cells page.
pub const INDEX_HTML: &str = include_str!("../../assets/dashboard/index.html");
/// The session page (the same for every session; the script reads the id from the URL).
pub const SESSION_HTML: &str = include_str!("../../assets/dashboard/session.html");
/// The login page: a token in, kept in an `HttpOnly`, `SameSite=Strict` cookie.
pub const LOGIN_HTML: &str = include_str!("../../assets/dashboard/login.html");
/// The stylesheet of both pages.
pub const DASHBOARD_CSS: &str = include_str!("../../assets/dashboard/dashboard.css");
/// The script of both pages: polling, tables, and the plots through uPlot.
pub const DASHBOARD_JS: &str = include_str!("../../assets/dashboard/dashboard.js");
/// uPlot's script, as published in its npm package `uplot@1.6.32` (`dist/uPlot.iife.min.js`).
pub const UPLOT_JS: &str =
    include_str!("../../assets/dashboard/vendor/uplot-1.6.32/uPlot.iife.min.js");
/// uPlot's stylesheet, as published in the same package (`dist/uPlot.min.css`).
pub const UPLOT_CSS: &str =
    include_str!("../../assets/dashboard/vendor/uplot-1.6.32/uPlot.min.css");
/// Path of uPlot's script; the version in it lets browsers keep it.
pub const UPLOT_JS_PATH: &str = "/dashboard/assets/uplot-1.6.32.min.js";
/// Path of uPlot's stylesheet.
pub const UPLOT_CSS_PATH: &str = "/dashboard/assets/uplot-1.6.32.min.css";

/// Every embedded asset: (URL path, media type, body), for the tests and the route table.
pub const ASSETS: [(&str, &str, &str); 7] = [
    ("/", HTML, INDEX_HTML),
    ("/sessions/{session_id}", HTML, SESSION_HTML),
    ("/login", HTML, LOGIN_HTML),
    ("/dashboard/dashboard.css", CSS, DASHBOARD_CSS),
    ("/dashboard/dashboard.js", JS, DASHBOARD_JS),
    (UPLOT_JS_PATH, JS, UPLOT_JS),
    (UPLOT_CSS_PATH, CSS, UPLOT_CSS),
];

/// `Cache-Control` of the pages and of cycletune's own script and stylesheet.
pub const REVALIDATE: &str = "no-cache";
/// `Cache-Control` of the vendored files: their path changes with their version.
pub const IMMUTABLE: &str = "public, max-age=31536000, immutable";

const HTML: &str = "text/html; charset=utf-8";
const CSS: &str = "text/css; charset=utf-8";
const JS: &str = "text/javascript; charset=utf-8";

/// The pages and assets change only with the binary, but a revalidation is cheap and keeps an
/// operator's browser from running a stale script after an upgrade.
fn asset(content_type: &'static str, body: &'static str) -> Response {
    served(content_type, REVALIDATE, body)
}

fn served(content_type: &'static str, cache: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, HeaderValue::from_static(content_type)),
            (header::CACHE_CONTROL, HeaderValue::from_static(cache)),
            (
                header::HeaderName::from_static("x-content-type-options"),
                HeaderValue::from_static("nosniff"),
            ),
        ],
        body,
    )
        .into_response()
}

pub(super) async fn index() -> Response {
    asset(HTML, INDEX_HTML)
}

pub(super) async fn session() -> Response {
    asset(HTML, SESSION_HTML)
}

pub(super) async fn login() -> Response {
    asset(HTML, LOGIN_HTML)
}

pub(super) async fn css() -> Response {
    asset(CSS, DASHBOARD_CSS)
}

pub(super) async fn js() -> Response {
    asset(JS, DASHBOARD_JS)
}

pub(super) async fn uplot_js() -> Response {
    served(JS, IMMUTABLE, UPLOT_JS)
}

pub(super) async fn uplot_css() -> Response {
    served(CSS, IMMUTABLE, UPLOT_CSS)
}
