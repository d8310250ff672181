//! Access control, route by route: every route of `api::endpoints()` is called without a
//! token, with a token of each role, with a revoked and an expired token, and with the gateway
//! token of another cell. The expected answers are written out by hand below, one row per route,
//! from the roles of issue 14 (not from the route table's own classes); a route without a row
//! fails the test. Every refusal is checked to leave the database as it was.

mod common;

use common::{TestServer, cell_example, start_session, task_example};
use cycletune::api;
use cycletune::store::tokens::Role;
use reqwest::Method;
use serde_json::{Value, json};

/// Who calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Who {
    Nobody,
    Admin,
    Engineer,
    Viewer,
    /// The gateway of cell 1, which the probes' paths name.
    Gateway,
    /// The gateway of cell 2.
    OtherGateway,
    Revoked,
    Expired,
}

const EVERYONE: [Who; 8] = [
    Who::Nobody,
    Who::Admin,
    Who::Engineer,
    Who::Viewer,
    Who::Gateway,
    Who::OtherGateway,
    Who::Revoked,
    Who::Expired,
];

use Who::{Admin, Engineer, Gateway, OtherGateway, Viewer};

/// Public routes: anyone, even with a bad token.
const PUBLIC: &[Who] = &EVERYONE;
/// Reads of cell 1 and its sessions: every valid role, the gateway of cell 1 included.
const READ_OWN: &[Who] = &[Admin, Engineer, Viewer, Gateway];
/// Reads of the whole fleet: not a gateway.
const READ_ALL: &[Who] = &[Admin, Engineer, Viewer];
/// Changes: engineers and admins.
const CHANGE: &[Who] = &[Admin, Engineer];
/// The gateway loop of cell 1.
const DRIVE: &[Who] = &[Admin, Engineer, Gateway];
/// Who am I: every valid token.
const ANY_TOKEN: &[Who] = &[Admin, Engineer, Viewer, Gateway, OtherGateway];
/// Tokens and the audit trail.
const ADMIN: &[Who] = &[Admin];

/// One route's probe: the request (ids of the fixture below) and who may make it.
struct Row {
    method: Method,
    template: &'static str,
    path: &'static str,
    body: Option<Value>,
    allowed: &'static [Who],
}

fn row(
    method: Method,
    template: &'static str,
    path: &'static str,
    body: Option<Value>,
    allowed: &'static [Who],
) -> Row {
    Row {
        method,
        template,
        path,
        body,
        allowed,
    }
}

/// The expected access of every route. Bodies are invalid on purpose where a valid one would
/// change the fixture: an allowed caller gets a 422 (or a 409), which is past the checks.
fn table() -> Vec<Row> {
    let empty = || Some(json!({}));
    vec![
        row(Method::GET, "/healthz", "/healthz", None, PUBLIC),
        row(Method::GET, "/readyz", "/readyz", None, PUBLIC),
        row(Method::GET, "/metrics", "/metrics", None, READ_ALL),
        row(Method::GET, "/", "/", None, PUBLIC),
        row(
            Method::GET,
            "/sessions/{session_id}",
            "/sessions/2",
            None,
            PUBLIC,
        ),
        row(Method::GET, "/login", "/login", None, PUBLIC),
        row(
            Method::GET,
            "/dashboard/dashboard.css",
            "/dashboard/dashboard.css",
            None,
            PUBLIC,
        ),
        row(
            Method::GET,
            "/dashboard/dashboard.js",
            "/dashboard/dashboard.js",
            None,
            PUBLIC,
        ),
        row(
            Method::GET,
            "/dashboard/assets/uplot-1.6.32.min.js",
            "/dashboard/assets/uplot-1.6.32.min.js",
            None,
            PUBLIC,
        ),
        row(
            Method::GET,
            "/dashboard/assets/uplot-1.6.32.min.css",
            "/dashboard/assets/uplot-1.6.32.min.css",
            None,
            PUBLIC,
        ),
        row(
            Method::GET,
            "/v1/openapi.yaml",
            "/v1/openapi.yaml",
            None,
            PUBLIC,
        ),
        row(Method::POST, "/v1/login", "/v1/login", empty(), PUBLIC),
        row(Method::POST, "/v1/logout", "/v1/logout", None, PUBLIC),
        row(Method::GET, "/v1/me", "/v1/me", None, ANY_TOKEN),
        row(Method::GET, "/v1/tokens", "/v1/tokens", None, ADMIN),
        row(Method::POST, "/v1/tokens", "/v1/tokens", empty(), ADMIN),
        row(
            Method::DELETE,
            "/v1/tokens/{token_id}",
            "/v1/tokens/9999",
            None,
            ADMIN,
        ),
        row(Method::GET, "/v1/audit", "/v1/audit", None, ADMIN),
        row(Method::GET, "/v1/cells", "/v1/cells", None, READ_ALL),
        row(Method::POST, "/v1/cells", "/v1/cells", empty(), CHANGE),
        row(
            Method::GET,
            "/v1/cells/{cell_id}",
            "/v1/cells/1",
            None,
            READ_OWN,
        ),
        row(
            Method::PUT,
            "/v1/cells/{cell_id}",
            "/v1/cells/1",
            empty(),
            CHANGE,
        ),
        // Cell 1 has tasks: an allowed delete is a 409.
        row(
            Method::DELETE,
            "/v1/cells/{cell_id}",
            "/v1/cells/1",
            None,
            CHANGE,
        ),
        row(
            Method::GET,
            "/v1/cells/{cell_id}/tasks",
            "/v1/cells/1/tasks",
            None,
            READ_OWN,
        ),
        row(
            Method::POST,
            "/v1/cells/{cell_id}/tasks",
            "/v1/cells/1/tasks",
            empty(),
            CHANGE,
        ),
        row(
            Method::GET,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            "/v1/cells/1/tasks/1",
            None,
            READ_OWN,
        ),
        row(
            Method::PUT,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            "/v1/cells/1/tasks/1",
            empty(),
            CHANGE,
        ),
        // Task 1 has sessions: an allowed delete is a 409.
        row(
            Method::DELETE,
            "/v1/cells/{cell_id}/tasks/{task_id}",
            "/v1/cells/1/tasks/1",
            None,
            CHANGE,
        ),
        row(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-identification",
            "/v1/cells/1/thermal-identification",
            empty(),
            CHANGE,
        ),
        row(
            Method::POST,
            "/v1/cells/{cell_id}/thermal-prediction",
            "/v1/cells/1/thermal-prediction",
            empty(),
            READ_OWN,
        ),
        row(
            Method::POST,
            "/v1/profiles",
            "/v1/profiles",
            empty(),
            READ_ALL,
        ),
        row(
            Method::POST,
            "/v1/cells/{cell_id}/sessions",
            "/v1/cells/1/sessions",
            empty(),
            CHANGE,
        ),
        row(Method::GET, "/v1/sessions", "/v1/sessions", None, READ_ALL),
        row(Method::GET, "/v1/fleet", "/v1/fleet", None, READ_ALL),
        row(
            Method::GET,
            "/v1/sessions/{session_id}",
            "/v1/sessions/2",
            None,
            READ_OWN,
        ),
        row(
            Method::GET,
            "/v1/sessions/{session_id}/next",
            "/v1/sessions/2/next",
            None,
            READ_OWN,
        ),
        row(
            Method::POST,
            "/v1/sessions/{session_id}/cycles",
            "/v1/sessions/2/cycles",
            empty(),
            DRIVE,
        ),
        row(
            Method::GET,
            "/v1/sessions/{session_id}/history",
            "/v1/sessions/2/history",
            None,
            READ_OWN,
        ),
        row(
            Method::GET,
            "/v1/sessions/{session_id}/result",
            "/v1/sessions/2/result",
            None,
            READ_OWN,
        ),
        row(
            Method::GET,
            "/v1/sessions/{session_id}/profiles",
            "/v1/sessions/2/profiles",
            None,
            READ_OWN,
        ),
        // Session 1 has ended: its stream sends one event and closes.
        row(
            Method::GET,
            "/v1/sessions/{session_id}/events",
            "/v1/sessions/1/events",
            None,
            READ_OWN,
        ),
        row(
            Method::POST,
            "/v1/sessions/{session_id}/pause",
            "/v1/sessions/2/pause",
            None,
            CHANGE,
        ),
        row(
            Method::POST,
            "/v1/sessions/{session_id}/resume",
            "/v1/sessions/2/resume",
            None,
            CHANGE,
        ),
        row(
            Method::POST,
            "/v1/sessions/{session_id}/cancel",
            "/v1/sessions/2/cancel",
            None,
            CHANGE,
        ),
    ]
}

/// Cell 1 with task 1, a cancelled session 1 and a running session 2; cell 2 with task 2 and a
/// running session 3. Tokens: a gateway of each cell, a revoked and an expired engineer token.
async fn fixture(server: &TestServer) -> Vec<(Who, Option<String>)> {
    let start = json!({"generator": {"kind": "bang_zero_bang"}});
    let (cell_a, _, first) = start_session(server, &cell_example(), &task_example(), &start).await;
    let cancel = server
        .json(
            Method::POST,
            &format!("/v1/sessions/{first}/cancel"),
            &json!({}),
        )
        .await;
    assert_eq!(cancel.status, 200, "{}", cancel.text);
    let second = server
        .create(
            &format!("/v1/cells/{cell_a}/sessions"),
            &json!({"task_id": 1, "generator": {"kind": "bang_zero_bang"}}),
        )
        .await;
    assert_eq!((cell_a, second["session_id"].as_i64()), (1, Some(2)));
    let (cell_b, _, third) = start_session(server, &cell_example(), &task_example(), &start).await;
    assert_eq!((cell_b, third), (2, 3));

    let gateway = server.mint("plc-cell-1", Role::Gateway, Some(1)).await;
    let other = server.mint("plc-cell-2", Role::Gateway, Some(2)).await;
    let revoked = server.mint("revoked-engineer", Role::Engineer, None).await;
    let expired = server.mint("expired-engineer", Role::Engineer, None).await;
    server
        .tamper(
            "update api_token set revoked_at = '2026-12-01T08:00:00.000Z' \
             where name = 'revoked-engineer'",
        )
        .await;
    server
        .tamper(
            "update api_token set expires_at = '2000-01-01T00:00:00.000Z' \
             where name = 'expired-engineer'",
        )
        .await;
    let tokens = server.tokens.clone();
    vec![
        (Who::Nobody, None),
        (Who::Admin, Some(tokens.admin)),
        (Who::Engineer, Some(tokens.engineer)),
        (Who::Viewer, Some(tokens.viewer)),
        (Who::Gateway, Some(gateway)),
        (Who::OtherGateway, Some(other)),
        (Who::Revoked, Some(revoked)),
        (Who::Expired, Some(expired)),
    ]
}

#[test]
fn every_route_has_a_row_and_every_row_a_route() {
    let rows = table();
    for endpoint in api::endpoints() {
        assert!(
            rows.iter()
                .any(|row| row.method == endpoint.method && row.template == endpoint.path),
            "{} {} has no row in the access table of tests/api_access.rs",
            endpoint.method,
            endpoint.path
        );
    }
    let routes = api::routes();
    for row in &rows {
        assert!(
            routes.contains(&(row.method.clone(), row.template)),
            "the row {} {} names no route",
            row.method,
            row.template
        );
    }
}

#[tokio::test]
async fn every_route_answers_every_caller_as_the_table_says() {
    let server = TestServer::start().await;
    let callers = fixture(&server).await;
    for row in table() {
        for (who, token) in &callers {
            let before = server.snapshot().await;
            let reply = server
                .send_as(
                    token.as_deref(),
                    row.method.clone(),
                    row.path,
                    row.body.as_ref(),
                    &[],
                )
                .await;
            let what = format!("{who:?}: {} {} → {}", row.method, row.path, reply.text);
            if row.allowed.contains(who) {
                assert!(
                    ![401, 403, 429].contains(&reply.status),
                    "allowed, yet {} for {what}",
                    reply.status
                );
                continue;
            }
            let expected = match who {
                Who::Nobody | Who::Revoked | Who::Expired => 401,
                _ => 403,
            };
            common::assert_problem(&reply, expected, None);
            if expected == 401 {
                assert_eq!(
                    reply.headers["www-authenticate"], "Bearer realm=\"cycletune\"",
                    "{what}"
                );
            }
            assert_eq!(
                server.snapshot().await,
                before,
                "a refusal changed the database: {what}"
            );
        }
    }
    server.stop().await;
}

#[tokio::test]
async fn a_gateway_lists_only_its_own_cells_sessions_and_drives_only_them() {
    let server = TestServer::start().await;
    let callers = fixture(&server).await;
    let token = |who: Who| {
        callers
            .iter()
            .find(|(w, _)| *w == who)
            .and_then(|(_, t)| t.clone())
    };
    let (gateway, other) = (token(Who::Gateway), token(Who::OtherGateway));
    let own = server
        .send_as(
            gateway.as_deref(),
            Method::GET,
            "/v1/sessions?cell=1",
            None,
            &[],
        )
        .await;
    assert_eq!(own.status, 200, "{}", own.text);
    let listed: Vec<i64> = own.json["sessions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["session_id"].as_i64().unwrap())
        .collect();
    assert_eq!(listed, vec![1, 2]);
    let foreign = server
        .send_as(
            other.as_deref(),
            Method::GET,
            "/v1/sessions?cell=1",
            None,
            &[],
        )
        .await;
    common::assert_problem(&foreign, 403, None);
    // Neither a repeated nor a percent-encoded parameter lists another cell's sessions.
    for query in [
        "cell=1&cell=2",
        "cell=1&c%65ll=2",
        "cell=01&cell=2",
        "state=running",
    ] {
        let sneaky = server
            .send_as(
                gateway.as_deref(),
                Method::GET,
                &format!("/v1/sessions?{query}"),
                None,
                &[],
            )
            .await;
        common::assert_problem(&sneaky, 403, None);
    }
    let padded = server
        .send_as(
            gateway.as_deref(),
            Method::GET,
            "/v1/sessions?cell=01",
            None,
            &[],
        )
        .await;
    assert_eq!(
        padded.status, 200,
        "the same cell written otherwise: {}",
        padded.text
    );

    // The pending cycle of session 2 (cell 1): its gateway may post it, the other may not.
    let next = server
        .send_as(
            gateway.as_deref(),
            Method::GET,
            "/v1/sessions/2/next",
            None,
            &[],
        )
        .await;
    assert_eq!(next.status, 200, "{}", next.text);
    let request: cycletune::session::CycleRequest = serde_json::from_value(next.json).unwrap();
    let mut sim = common::exact_sim(&cell_example(), 1);
    let measurement = serde_json::to_value(sim.run(&request).unwrap()).unwrap();
    let before = server.snapshot().await;
    let refused = server
        .send_as(
            other.as_deref(),
            Method::POST,
            "/v1/sessions/2/cycles",
            Some(&measurement),
            &[],
        )
        .await;
    common::assert_problem(&refused, 403, None);
    common::assert_detail_contains(&refused, "drives cell 2 only");
    assert_eq!(server.snapshot().await, before);
    let posted = server
        .send_as(
            gateway.as_deref(),
            Method::POST,
            "/v1/sessions/2/cycles",
            Some(&measurement),
            &[],
        )
        .await;
    assert_eq!(posted.status, 200, "{}", posted.text);
    // The history says which gateway posted the cycle.
    let history = server.get("/v1/sessions/2/history").await;
    assert_eq!(history.json["measurements"][0]["cycle"], 1);
    assert_eq!(history.json["measurements"][0]["posted_by"], "plc-cell-1");
    // An unknown session is a 404 for a gateway too, not a hint about other cells.
    let missing = server
        .send_as(
            gateway.as_deref(),
            Method::GET,
            "/v1/sessions/99/next",
            None,
            &[],
        )
        .await;
    common::assert_problem(&missing, 404, None);
    server.stop().await;
}
