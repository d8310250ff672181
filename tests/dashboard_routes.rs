//! The dashboard's pages and assets on a real server: media types, the embedded bytes served
//! as they are, every asset a page links to served, and nothing fetched from another origin.
//! The vendored charting library (uPlot) is the published file, kept for a year by browsers.

mod common;

use common::TestServer;
use cycletune::api::dashboard::{
    ASSETS, IMMUTABLE, REVALIDATE, UPLOT_CSS, UPLOT_CSS_PATH, UPLOT_JS, UPLOT_JS_PATH,
};
use sha2::Digest;

/// The one absolute URL an asset may hold: the banner comment that opens uPlot's published
/// script, naming its project, which nothing fetches.
const UPLOT_BANNER: &str = "/*! https://github.com/leeoniya/uPlot (v1.6.32) */";

/// The vendored files' notes, with their SHA-256 as published.
const UPLOT_README: &str = include_str!("../assets/dashboard/vendor/uplot-1.6.32/README.md");

#[tokio::test]
async fn pages_and_assets_are_served_with_their_media_types() {
    let server = TestServer::start().await;
    for (path, media_type, body) in ASSETS {
        let url = path.replace("{session_id}", "1");
        let reply = server.get(&url).await;
        assert_eq!(reply.status, 200, "GET {url}: {}", reply.text);
        assert_eq!(reply.content_type(), media_type, "GET {url}");
        assert_eq!(reply.text, body, "GET {url} serves the embedded asset");
        assert_eq!(reply.headers["x-content-type-options"], "nosniff");
        // Only a path that names its version may be kept without asking again.
        let cache = if path.contains("uplot-1.6.32") {
            IMMUTABLE
        } else {
            REVALIDATE
        };
        assert_eq!(reply.headers["cache-control"], cache, "GET {url}");
    }
}

fn sha256(text: &str) -> String {
    sha2::Sha256::digest(text.as_bytes())
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
}

#[test]
fn the_vendored_charting_library_is_the_published_file() {
    for (file, body, path) in [
        ("uPlot.iife.min.js", UPLOT_JS, UPLOT_JS_PATH),
        ("uPlot.min.css", UPLOT_CSS, UPLOT_CSS_PATH),
    ] {
        let row = UPLOT_README
            .lines()
            .find(|line| line.starts_with(&format!("| `{file}`")))
            .unwrap_or_else(|| panic!("the vendor notes list {file}"));
        assert!(
            row.contains(&format!("| {} |", body.len())),
            "{file}: {} bytes, as noted: {row}",
            body.len()
        );
        assert!(
            row.contains(&format!("`{}`", sha256(body))),
            "{file}: SHA-256 {} as noted: {row}",
            sha256(body)
        );
        assert!(path.contains("1.6.32"), "{path} names the version");
    }
    assert!(
        UPLOT_JS.starts_with(UPLOT_BANNER),
        "uPlot 1.6.32's own banner"
    );
    // The licence travels with the files.
    let licence = include_str!("../assets/dashboard/vendor/uplot-1.6.32/LICENSE");
    assert!(licence.starts_with("The MIT License (MIT)"));
    assert!(licence.contains("Copyright (c) 2022 Leon Sorokin"));
}

#[tokio::test]
async fn any_session_key_serves_the_session_page_and_unknown_assets_are_404() {
    let server = TestServer::start().await;
    let session = server.get("/sessions/1").await;
    let other = server.get("/sessions/987654").await;
    assert_eq!(session.text, other.text);
    assert!(session.text.contains("data-page=\"session\""));
    let index = server.get("/").await;
    assert!(index.text.contains("data-page=\"cells\""));
    assert_ne!(index.text, session.text);
    let missing = server.get("/dashboard/missing.js").await;
    common::assert_problem(&missing, 404, None);
}

/// Every `href="…"` and `src="…"` of a page.
fn links(html: &str) -> Vec<String> {
    let mut found = Vec::new();
    for attribute in ["href=\"", "src=\""] {
        let mut rest = html;
        while let Some(start) = rest.find(attribute) {
            rest = &rest[start + attribute.len()..];
            let end = rest.find('"').expect("a closed attribute");
            found.push(rest[..end].to_owned());
            rest = &rest[end..];
        }
    }
    found
}

#[tokio::test]
async fn every_link_of_the_pages_is_same_origin_and_served() {
    let server = TestServer::start().await;
    for page in ["/", "/sessions/1"] {
        let html = server.get(page).await.text;
        let found = links(&html);
        // The session page draws its plots with uPlot, from this service.
        let charts = [UPLOT_JS_PATH, UPLOT_CSS_PATH]
            .iter()
            .filter(|path| found.iter().any(|l| l == *path))
            .count();
        assert_eq!(charts, if page == "/" { 0 } else { 2 }, "{page}");
        assert!(
            found.iter().any(|l| l == "/dashboard/dashboard.js"),
            "{page}"
        );
        assert!(
            found.iter().any(|l| l == "/dashboard/dashboard.css"),
            "{page}"
        );
        for link in found {
            if link.starts_with("data:") {
                continue;
            }
            assert!(
                link.starts_with('/') && !link.starts_with("//"),
                "{page} links to {link}, not a same-origin path"
            );
            let reply = server.get(&link).await;
            assert_eq!(reply.status, 200, "{page} links to {link}");
        }
    }
}

#[test]
fn no_asset_refers_to_another_origin() {
    for (path, _, body) in ASSETS {
        let stripped = body.strip_prefix(UPLOT_BANNER).unwrap_or(body);
        for scheme in ["http://", "https://", "ws://", "wss://", "//cdn", "@import"] {
            assert!(
                !stripped.contains(scheme),
                "{path} holds {scheme:?}: assets must be same-origin"
            );
        }
        // A bare `url(` in CSS or a `fetch(` of an absolute address would fetch off-site.
        assert!(
            !stripped.contains("url("),
            "{path} uses url(): nothing to fetch"
        );
    }
}

#[test]
fn pages_have_accessible_structure() {
    for (path, media_type, body) in ASSETS {
        if !media_type.starts_with("text/html") {
            continue;
        }
        assert!(
            body.contains("<html lang=\"en\">"),
            "{path}: document language"
        );
        assert!(
            body.contains("name=\"viewport\""),
            "{path}: phone-sized viewport"
        );
        assert!(body.contains("<h1"), "{path}: a top heading");
        assert!(body.contains("<h2"), "{path}: section headings");
        if path == "/login" {
            // A form instead of tables: its field is labelled, its refusal announced.
            assert!(
                body.contains("<label for=\"token\""),
                "{path}: labelled field"
            );
            assert!(body.contains("role=\"alert\""), "{path}: refusal announced");
            continue;
        }
        assert!(body.contains("<th scope=\"col\""), "{path}: table headers");
        assert!(body.contains("aria-live"), "{path}: live status announced");
    }
    // Plots are drawn by the script: each canvas an image with an aria-label; the browser
    // tests (`dashboard_live.rs`) check the label's count.
    let script = ASSETS
        .iter()
        .find(|(path, _, _)| *path == "/dashboard/dashboard.js")
        .expect("the script is an asset")
        .2;
    assert!(script.contains("canvas.setAttribute(\"role\", \"img\")"));
    assert!(script.contains("canvas.setAttribute(\"aria-label\", `${spec.label}"));
}
