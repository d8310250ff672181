//! Tokens over HTTP (created by an admin, shown once, stored as a hash, revoked and expired at
//! the next request), the audit trail, the dashboard's login cookie, same-origin proofs of
//! browser writes, the Host check of anonymous loopback callers, CORS and write rate limits.

mod common;

use std::sync::Arc;

use common::{
    TestDir, TestServer, assert_detail_contains, assert_problem, cell_example, task_example,
};
use cycletune::api::{AuthMode, AuthSettings, Settings};
use cycletune::store::tokens::{Role, secret_hash};
use reqwest::Method;
use serde_json::{Value, json};

/// A cell, its task and a running session on `server`; the session's key.
async fn running_session(server: &TestServer) -> i64 {
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    common::start_session(server, &cell_example(), &task_example(), &start)
        .await
        .2
}

/// `POST /v1/tokens` with `body` as the server's admin.
async fn post_token(server: &TestServer, body: Value) -> common::Reply {
    server
        .send_as(
            Some(&server.tokens.admin),
            Method::POST,
            "/v1/tokens",
            Some(&body),
            &[],
        )
        .await
}

async fn state_of(server: &TestServer, session_id: i64) -> Value {
    server.get(&format!("/v1/sessions/{session_id}")).await.json["state"].clone()
}

#[tokio::test]
async fn an_admin_creates_a_token_whose_secret_is_shown_once_and_stored_as_a_hash() {
    let server = TestServer::start().await;
    server.create("/v1/cells", &cell_example()).await;
    let admin = Some(server.tokens.admin.as_str());
    let created = post_token(
        &server,
        json!({"name": "plc-line-2", "role": "gateway", "cell_id": 1}),
    )
    .await;
    assert_eq!(created.status, 201, "{}", created.text);
    assert_eq!(created.headers["location"], "/v1/tokens/4");
    let secret = created.json["secret"].as_str().unwrap().to_owned();
    assert!(secret.starts_with("ctk_") && secret.len() == 47, "{secret}");
    assert_eq!(created.json["token"]["role"], "gateway");
    assert_eq!(created.json["token"]["cell_id"], 1);
    assert_eq!(created.json["token"]["created_by"], "test-admin");

    // The listing never shows a secret; the database holds its SHA-256 only.
    let listed = server
        .send_as(admin, Method::GET, "/v1/tokens", None, &[])
        .await;
    assert_eq!(listed.status, 200);
    assert!(!listed.text.contains(&secret));
    assert!(listed.text.contains("plc-line-2"));
    let snapshot = server.snapshot().await;
    assert!(!snapshot.contains(&secret), "the secret is stored in clear");
    assert!(snapshot.contains(&secret_hash(&secret)));

    // It works as the gateway of cell 1, and is revoked for the very next request.
    let me = server
        .send_as(Some(&secret), Method::GET, "/v1/me", None, &[])
        .await;
    assert_eq!(
        (me.json["name"].clone(), me.json["role"].clone()),
        (json!("plc-line-2"), json!("gateway"))
    );
    let cell = server
        .send_as(Some(&secret), Method::GET, "/v1/cells/1", None, &[])
        .await;
    assert_eq!(cell.status, 200);
    let revoked = server
        .send_as(admin, Method::DELETE, "/v1/tokens/4", None, &[])
        .await;
    assert_eq!(revoked.status, 200, "{}", revoked.text);
    assert!(revoked.json["revoked_at"].is_string());
    let refused = server
        .send_as(Some(&secret), Method::GET, "/v1/cells/1", None, &[])
        .await;
    assert_problem(&refused, 401, None);
    assert_detail_contains(&refused, "revoked");
    assert!(!refused.text.contains(&secret));
    // The name is free again once revoked.
    let again = post_token(
        &server,
        json!({"name": "plc-line-2", "role": "gateway", "cell_id": 1}),
    )
    .await;
    assert_eq!(again.status, 201, "{}", again.text);
    server.stop().await;
}

#[tokio::test]
async fn bad_token_requests_are_refused_naming_the_field_and_change_nothing() {
    let server = TestServer::start().await;
    let admin = Some(server.tokens.admin.as_str());
    let before = server.snapshot().await;
    for (body, status, field) in [
        (json!({"name": "x", "role": "gateway"}), 422, "cell_id"),
        (
            json!({"name": "x", "role": "gateway", "cell_id": 7}),
            422,
            "cell_id",
        ),
        (
            json!({"name": "x", "role": "viewer", "cell_id": 1}),
            422,
            "cell_id",
        ),
        (json!({"name": "", "role": "viewer"}), 422, "name"),
        (json!({"name": "a b", "role": "viewer"}), 422, "name"),
        (json!({"name": "x", "role": "root"}), 422, "role"),
        (
            json!({"name": "x", "role": "viewer", "expires_in_s": 0}),
            422,
            "expires_in_s",
        ),
        (
            json!({"name": "x", "role": "viewer", "expires_in_s": -5}),
            422,
            "expires_in_s",
        ),
        (
            json!({"name": "x", "role": "viewer", "secret": "mine"}),
            422,
            "",
        ),
        (
            json!({"name": "test-viewer", "role": "viewer"}),
            409,
            "name",
        ),
    ] {
        let reply = server
            .send_as(admin, Method::POST, "/v1/tokens", Some(&body), &[])
            .await;
        assert_problem(&reply, status, (!field.is_empty()).then_some(field));
    }
    let missing = server
        .send_as(admin, Method::DELETE, "/v1/tokens/77", None, &[])
        .await;
    assert_problem(&missing, 404, None);
    for query in [
        "limit=0",
        "limit=1001",
        "since=yesterday",
        "before=-1",
        "colour=red",
    ] {
        let reply = server
            .send_as(admin, Method::GET, &format!("/v1/audit?{query}"), None, &[])
            .await;
        assert_problem(&reply, 422, None);
    }
    // A malformed Authorization header is a 401, not an anonymous request.
    let basic = server
        .send_as(
            None,
            Method::GET,
            "/v1/cells",
            None,
            &[("authorization", "Basic eDp5")],
        )
        .await;
    assert_problem(&basic, 401, None);
    assert_eq!(server.snapshot().await, before);
    server.stop().await;
}

#[tokio::test]
async fn a_token_stops_working_when_it_expires() {
    let server = TestServer::start().await;
    let reply = post_token(
        &server,
        json!({"name": "visitor", "role": "viewer", "expires_in_s": 1}),
    )
    .await;
    assert_eq!(reply.status, 201, "{}", reply.text);
    let secret = reply.json["secret"].as_str().unwrap().to_owned();
    assert!(reply.json["token"]["expires_at"].is_string());
    let before = server
        .send_as(Some(&secret), Method::GET, "/v1/fleet", None, &[])
        .await;
    assert_eq!(before.status, 200);
    tokio::time::sleep(std::time::Duration::from_millis(1200)).await;
    let after = server
        .send_as(Some(&secret), Method::GET, "/v1/fleet", None, &[])
        .await;
    assert_problem(&after, 401, None);
    assert_detail_contains(&after, "expired");
    server.stop().await;
}

#[tokio::test]
async fn the_audit_trail_names_who_changed_what_and_filters_and_pages() {
    let server = TestServer::start().await;
    let session_id = running_session(&server).await;
    let pause = server
        .json(
            Method::POST,
            &format!("/v1/sessions/{session_id}/pause"),
            &json!({}),
        )
        .await;
    assert_eq!(pause.status, 200);
    // A refused write and a read leave no trace.
    let viewer = Some(server.tokens.viewer.as_str());
    server
        .send_as(
            viewer,
            Method::POST,
            "/v1/cells",
            Some(&cell_example()),
            &[],
        )
        .await;
    server.get("/v1/cells").await;
    let admin = Some(server.tokens.admin.as_str());
    let all = server
        .send_as(admin, Method::GET, "/v1/audit", None, &[])
        .await;
    assert_eq!(all.status, 200, "{}", all.text);
    let events = all.json["events"].as_array().unwrap();
    let lines: Vec<String> = events
        .iter()
        .map(|e| {
            format!(
                "{} {} {} {}",
                e["actor"], e["method"], e["path"], e["status"]
            )
        })
        .collect();
    assert_eq!(
        lines,
        [
            "\"test-engineer\" \"POST\" \"/v1/sessions/1/pause\" 200",
            "\"test-engineer\" \"POST\" \"/v1/cells/1/sessions\" 201",
            "\"test-engineer\" \"POST\" \"/v1/cells/1/tasks\" 201",
            "\"test-engineer\" \"POST\" \"/v1/cells\" 201",
        ],
        "newest first"
    );
    assert!(events.iter().all(|e| e["request_id"].is_string()));
    let filtered = server
        .send_as(
            admin,
            Method::GET,
            "/v1/audit?path=/v1/cells/1/&limit=1",
            None,
            &[],
        )
        .await;
    let page: Vec<&str> = filtered.json["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["path"].as_str().unwrap())
        .collect();
    assert_eq!(page, ["/v1/cells/1/sessions"]);
    let before = filtered.json["events"][0]["audit_event_id"]
        .as_i64()
        .unwrap();
    let next = server
        .send_as(
            admin,
            Method::GET,
            &format!("/v1/audit?path=/v1/cells/1/&before={before}"),
            None,
            &[],
        )
        .await;
    assert_eq!(next.json["events"][0]["path"], "/v1/cells/1/tasks");
    assert_eq!(next.json["events"].as_array().unwrap().len(), 1);
    // Filters that select nothing, and one that selects every event.
    for (query, count) in [
        ("actor=test-viewer", 0),
        ("since=2999-01-01T00:00:00Z", 0),
        ("until=2000-01-01T00:00:00Z", 0),
        ("method=post&since=2000-01-01T00:00:00.5Z", 4),
    ] {
        let reply = server
            .send_as(admin, Method::GET, &format!("/v1/audit?{query}"), None, &[])
            .await;
        assert_eq!(reply.status, 200, "{query}: {}", reply.text);
        assert_eq!(
            reply.json["events"].as_array().unwrap().len(),
            count,
            "{query}"
        );
    }
    server.stop().await;
}

#[tokio::test]
async fn browser_writes_need_a_same_origin_proof() {
    let server = TestServer::start().await;
    let session_id = running_session(&server).await;
    let cancel = format!("/v1/sessions/{session_id}/cancel");
    let engineer = Some(server.tokens.engineer.as_str());
    let own_origin = server.base.clone();
    let before = server.snapshot().await;
    for headers in [
        vec![("origin", "http://evil.example")],
        vec![("origin", "null")],
        vec![("sec-fetch-site", "cross-site")],
        vec![("sec-fetch-site", "same-site")],
    ] {
        let reply = server
            .send_as(engineer, Method::POST, &cancel, None, &headers)
            .await;
        assert_problem(&reply, 403, None);
        assert_eq!(server.snapshot().await, before, "{headers:?}");
    }
    // The dashboard's cookie, without an Origin, is no proof.
    let cookie = format!("cycletune_token={}", server.tokens.engineer);
    let bare_cookie = server
        .send_as(None, Method::POST, &cancel, None, &[("cookie", &cookie)])
        .await;
    assert_problem(&bare_cookie, 403, None);
    assert_eq!(server.snapshot().await, before);
    assert_eq!(state_of(&server, session_id).await, "running");
    // With this service's own origin it is.
    let same = server
        .send_as(
            None,
            Method::POST,
            &cancel,
            None,
            &[("cookie", &cookie), ("origin", &own_origin)],
        )
        .await;
    assert_eq!(same.status, 200, "{}", same.text);
    assert_eq!(state_of(&server, session_id).await, "cancelled");
    server.stop().await;
}

#[tokio::test]
async fn the_dashboard_login_keeps_a_viewer_token_in_a_strict_http_only_cookie() {
    let server = TestServer::start().await;
    let origin = server.base.clone();
    let headers = [("origin", origin.as_str())];
    let login = server
        .send_as(
            None,
            Method::POST,
            "/v1/login",
            Some(&json!({"token": server.tokens.viewer})),
            &headers,
        )
        .await;
    assert_eq!(login.status, 200, "{}", login.text);
    assert_eq!(login.json["role"], "viewer");
    let cookie = login.headers["set-cookie"].to_str().unwrap().to_owned();
    for part in [
        "cycletune_token=ctk_",
        "HttpOnly",
        "SameSite=Strict",
        "Path=/",
    ] {
        assert!(cookie.contains(part), "{part} missing from {cookie}");
    }
    assert!(!cookie.contains("Secure"), "plain HTTP: {cookie}");
    assert!(
        !login.text.contains(&server.tokens.viewer),
        "the body repeats the secret"
    );
    let pair = cookie.split(';').next().unwrap().to_owned();
    let fleet = server
        .send_as(None, Method::GET, "/v1/fleet", None, &[("cookie", &pair)])
        .await;
    assert_eq!(fleet.status, 200, "{}", fleet.text);
    // Behind a TLS proxy the cookie is Secure.
    let proxied = server
        .send_as(
            None,
            Method::POST,
            "/v1/login",
            Some(&json!({"token": server.tokens.viewer})),
            &[("origin", &origin), ("x-forwarded-proto", "https")],
        )
        .await;
    assert!(
        proxied.headers["set-cookie"]
            .to_str()
            .unwrap()
            .contains("; Secure")
    );
    // A gateway token does not log in; a wrong one is a 401 that does not echo it.
    let gateway = server.mint("plc", Role::Gateway, Some(1)).await;
    let refused = server
        .send_as(
            None,
            Method::POST,
            "/v1/login",
            Some(&json!({"token": gateway})),
            &headers,
        )
        .await;
    assert_problem(&refused, 403, None);
    let wrong = "ctk_AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA";
    let unknown = server
        .send_as(
            None,
            Method::POST,
            "/v1/login",
            Some(&json!({"token": wrong})),
            &headers,
        )
        .await;
    assert_problem(&unknown, 401, None);
    assert!(!unknown.text.contains(wrong));
    assert!(unknown.headers.get("set-cookie").is_none());
    let logout = server
        .send_as(
            None,
            Method::POST,
            "/v1/logout",
            None,
            &[("cookie", &pair), ("origin", &origin)],
        )
        .await;
    assert_eq!(logout.status, 204);
    assert!(
        logout.headers["set-cookie"]
            .to_str()
            .unwrap()
            .contains("Max-Age=0")
    );
    server.stop().await;
}

#[tokio::test]
async fn anonymous_loopback_callers_act_as_engineers_only_under_a_loopback_host() {
    let server = TestServer::start_anonymous().await;
    let anonymous = server
        .send_as(None, Method::POST, "/v1/cells", Some(&cell_example()), &[])
        .await;
    assert_eq!(anonymous.status, 201, "{}", anonymous.text);
    let me = server.send_as(None, Method::GET, "/v1/me", None, &[]).await;
    assert_eq!(
        me.json,
        json!({"name": "anonymous", "role": "engineer", "cell_id": null, "token_id": null})
    );
    for host in ["localhost", "127.0.0.1:8080", "[::1]:8080"] {
        let reply = server
            .send_as(None, Method::GET, "/v1/cells", None, &[("host", host)])
            .await;
        assert_eq!(reply.status, 200, "Host {host}");
    }
    // A DNS-rebinding page reaches the loopback port under its own name.
    let before = server.snapshot().await;
    for host in [
        "evil.example",
        "evil.example:8080",
        "localhost.evil.example",
    ] {
        let reply = server
            .send_as(None, Method::GET, "/v1/cells", None, &[("host", host)])
            .await;
        assert_problem(&reply, 401, None);
    }
    // Tokens and the audit trail stay an admin's; a bad token is not downgraded to anonymous.
    for path in ["/v1/tokens", "/v1/audit"] {
        let reply = server.send_as(None, Method::GET, path, None, &[]).await;
        assert_problem(&reply, 403, None);
    }
    let bad = server
        .send_as(Some("ctk_nonsense"), Method::GET, "/v1/cells", None, &[])
        .await;
    assert_problem(&bad, 401, None);
    assert_eq!(server.snapshot().await, before);

    // The cross-site cancel of issue 14: a text/plain form post from another page.
    server.create("/v1/cells/1/tasks", &task_example()).await;
    let session = server
        .create(
            "/v1/cells/1/sessions",
            &json!({"task_id": 1, "generator": {"kind": "bang_zero_bang"}}),
        )
        .await;
    let before_cancel = server.snapshot().await;
    let response = server
        .bare
        .post(format!(
            "{}/v1/sessions/{}/cancel",
            server.base, session["session_id"]
        ))
        .header("origin", "http://evil.example")
        .header("content-type", "text/plain")
        .body("x")
        .send()
        .await
        .unwrap();
    assert_eq!(response.status().as_u16(), 403);
    assert_eq!(server.snapshot().await, before_cancel);
    assert_eq!(state_of(&server, 1).await, "running");
    let audit_actor: String = server
        .query_one("select actor from audit_event limit 1")
        .await;
    assert_eq!(audit_actor, "anonymous");
    server.stop().await;
}

#[tokio::test]
async fn writes_beyond_a_tokens_rate_are_429_with_retry_after_and_spare_other_tokens() {
    let dir = Arc::new(TestDir::new());
    let settings = Settings {
        auth: AuthSettings {
            mode: AuthMode::Required,
            write_rate_per_s: 1,
            write_burst: 2,
            ..AuthSettings::default()
        },
        ..Settings::default()
    };
    let server = TestServer::start_exact(dir, settings).await;
    let engineer = Some(server.tokens.engineer.as_str());
    let mut statuses = Vec::new();
    for _ in 0..4 {
        let reply = server
            .send_as(engineer, Method::POST, "/v1/cells", Some(&json!({})), &[])
            .await;
        statuses.push(reply.status);
        if reply.status == 429 {
            assert_problem(&reply, 429, None);
            let retry: u64 = reply.headers["retry-after"]
                .to_str()
                .unwrap()
                .parse()
                .unwrap();
            assert!((1..=2).contains(&retry), "Retry-After {retry}");
        }
    }
    assert_eq!(&statuses[..2], [422, 422], "the burst passes to validation");
    assert_eq!(statuses[3], 429, "{statuses:?}");
    // Reads are not limited, and another token has its own bucket.
    let read = server
        .send_as(engineer, Method::GET, "/v1/cells", None, &[])
        .await;
    assert_eq!(read.status, 200);
    let admin = server
        .send_as(
            Some(&server.tokens.admin),
            Method::POST,
            "/v1/cells",
            Some(&json!({})),
            &[],
        )
        .await;
    assert_eq!(admin.status, 422);
    server.stop().await;
}

#[tokio::test]
async fn cors_stays_closed_unless_origins_are_configured() {
    let preflight = |server: &TestServer, origin: &'static str| {
        server
            .bare
            .request(Method::OPTIONS, format!("{}/v1/cells", server.base))
            .header("origin", origin)
            .header("access-control-request-method", "POST")
            .header(
                "access-control-request-headers",
                "authorization, content-type",
            )
            .send()
    };
    let closed = TestServer::start().await;
    let reply = preflight(&closed, "https://scada.plant.example")
        .await
        .unwrap();
    assert!(reply.headers().get("access-control-allow-origin").is_none());
    closed.stop().await;

    let dir = Arc::new(TestDir::new());
    let settings = Settings {
        auth: AuthSettings {
            cors_origins: vec!["https://scada.plant.example".to_owned()],
            ..AuthSettings::default()
        },
        ..Settings::default()
    };
    let open = TestServer::start_in(dir, settings).await;
    let allowed = preflight(&open, "https://scada.plant.example")
        .await
        .unwrap();
    assert_eq!(
        allowed.headers()["access-control-allow-origin"],
        "https://scada.plant.example"
    );
    let other = preflight(&open, "https://evil.example").await.unwrap();
    assert!(other.headers().get("access-control-allow-origin").is_none());
    // The allowed origin's page may write with a bearer token; another origin may not.
    let write = open
        .send_as(
            Some(&open.tokens.engineer),
            Method::POST,
            "/v1/cells",
            Some(&cell_example()),
            &[("origin", "https://scada.plant.example")],
        )
        .await;
    assert_eq!(write.status, 201, "{}", write.text);
    let foreign = open
        .send_as(
            Some(&open.tokens.engineer),
            Method::POST,
            "/v1/cells",
            Some(&cell_example()),
            &[("origin", "https://evil.example")],
        )
        .await;
    assert_problem(&foreign, 403, None);
    open.stop().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_open_event_stream_ends_when_its_token_is_revoked() {
    let server = TestServer::start().await;
    let cell = common::pick_and_place_cell();
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (_, _, session_id) =
        common::start_session(&server, &cell, &common::pick_and_place_task(), &start).await;
    let watcher = server.mint("wall-screen", Role::Viewer, None).await;
    let stream = server
        .bare
        .get(format!("{}/v1/sessions/{session_id}/events", server.base))
        .bearer_auth(&watcher)
        .send()
        .await
        .unwrap();
    assert_eq!(stream.status().as_u16(), 200);
    let token_id: i64 = server
        .query_one("select token_id from api_token where name = 'wall-screen'")
        .await;
    let revoked = server
        .send_as(
            Some(&server.tokens.admin),
            Method::DELETE,
            &format!("/v1/tokens/{token_id}"),
            None,
            &[],
        )
        .await;
    assert_eq!(revoked.status, 200);
    // The session changes; the stream of the revoked token ends instead of telling it.
    let mut sim = common::exact_sim(&cell, 1);
    common::drive_gateway(&server.client, &server.base, session_id, &mut sim, 1).await;
    let body = tokio::time::timeout(std::time::Duration::from_secs(30), stream.text())
        .await
        .expect("the stream ends")
        .unwrap();
    assert_eq!(body.matches("event: session").count(), 1, "{body}");
    server.stop().await;
}
