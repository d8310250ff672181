//! The store's repository functions behave alike on both engines: this binary runs on SQLite
//! by default and on PostgreSQL with `CYCLETUNE_TEST_BACKEND=postgres` (`.ci/run` runs both).
//! Each test opens a store on a fresh database of its own, as a server does at start-up.

mod common;

use common::*;
use cycletune::cell::CellSpec;
use cycletune::store::sessions::{self, EncodedMeasurement, SessionLifecycle, SessionProgress};
use cycletune::store::tokens::{self, NewToken, Presented, Role};
use cycletune::store::{ProgressWrite, Store, audit, cells, tasks};
use serde_json::json;

/// A store on a fresh database of the tests' engine, and what keeps that database.
async fn fresh_store() -> (Store, TestDir) {
    let dir = TestDir::new();
    let store = Store::connect(dir.database())
        .await
        .expect("open the database");
    assert_eq!(store.backend(), backend());
    (store, dir)
}

/// A cell, a task and a running session on it: the session's key.
async fn running_session(store: &Store) -> (i64, i64, i64) {
    running_session_on(store, serde_json::from_value(cell_example()).unwrap()).await
}

/// The cell `cell`, a task and a running session on it: their keys.
async fn running_session_on(store: &Store, cell: CellSpec) -> (i64, i64, i64) {
    let task = task_spec(&task_example());
    let spec = session_spec(&json!({"generator": {"kind": "bang_zero_bang"}}));
    let replica = store.replica_id().await.unwrap();
    let mut tx = store.write().await.unwrap();
    let cell_id = cells::insert(&mut tx, &cell).await.unwrap().cell_id;
    let task_id = tasks::insert(&mut tx, cell_id, &task)
        .await
        .unwrap()
        .task_id;
    let session = sessions::insert(&mut tx, replica, cell_id, task_id, &spec, (&cell, &task))
        .await
        .unwrap();
    tx.commit().await.unwrap();
    (cell_id, task_id, session.session_id)
}

/// Whether `text` is a time as every timestamp column stores it: `2026-12-15T08:00:00.123Z`.
fn is_stored_time(text: &str) -> bool {
    let bytes = text.as_bytes();
    bytes.len() == 24
        && bytes.iter().enumerate().all(|(at, byte)| match at {
            4 | 7 => *byte == b'-',
            10 => *byte == b'T',
            13 | 16 => *byte == b':',
            19 => *byte == b'.',
            23 => *byte == b'Z',
            _ => byte.is_ascii_digit(),
        })
}

#[tokio::test]
async fn migrations_are_applied_once_and_reported_ready() {
    let (store, dir) = fresh_store().await;
    assert_eq!(
        store.schema_mismatches().await.unwrap(),
        Vec::<String>::new()
    );
    let expected = store
        .migrator()
        .iter()
        .filter(|migration| !migration.migration_type.is_down_migration())
        .count();
    // The same migrations, numbered and named alike, on both engines.
    let sqlite: Vec<_> = cycletune::store::MIGRATOR
        .iter()
        .map(|m| (m.version, m.description.to_string()))
        .collect();
    let postgres: Vec<_> = cycletune::store::POSTGRES_MIGRATOR
        .iter()
        .map(|m| (m.version, m.description.to_string()))
        .collect();
    assert_eq!(sqlite, postgres);
    assert_eq!(expected, sqlite.len());
    store.ping().await.unwrap();
    store.close().await;
    // Opening an up-to-date database again applies nothing and keeps it ready.
    let again = Store::connect(dir.database()).await.unwrap();
    assert!(again.schema_mismatches().await.unwrap().is_empty());
    again.close().await;
}

#[tokio::test]
async fn a_second_active_session_on_a_cell_is_a_unique_violation() {
    let (store, _dir) = fresh_store().await;
    let (cell_id, task_id, first) = running_session(&store).await;
    let cell: CellSpec = serde_json::from_value(cell_example()).unwrap();
    let task = task_spec(&task_example());
    let spec = session_spec(&json!({"generator": {"kind": "bang_zero_bang"}}));
    let replica = store.replica_id().await.unwrap();
    let mut tx = store.write().await.unwrap();
    let refused = sessions::insert(&mut tx, replica, cell_id, task_id, &spec, (&cell, &task))
        .await
        .expect_err("the unique index refuses a second active session");
    assert!(refused.is_unique_violation(), "{refused}");
    drop(tx);
    // Nothing of it stored; the first session stands, and the write connection is usable.
    let mut conn = store.read().await.unwrap();
    let active = sessions::active_on_cell(&mut conn, cell_id).await.unwrap();
    assert_eq!(active.map(|session| session.session_id), Some(first));
    assert_eq!(
        sessions::ids_of_task(&mut conn, cell_id, task_id)
            .await
            .unwrap(),
        [first]
    );
    drop(conn);
    let mut tx = store.write().await.unwrap();
    assert!(cells::get(&mut tx, cell_id).await.unwrap().is_some());
    drop(tx);
    store.close().await;
}

#[tokio::test]
async fn searches_by_cell_name_fold_ascii_case_only_on_both_engines() {
    let (store, _dir) = fresh_store().await;
    let mut cell: CellSpec = serde_json::from_value(cell_example()).unwrap();
    cell.name = "Zelle Ä-7".to_owned();
    let (_, _, session) = running_session_on(&store, cell).await;
    let mut conn = store.read().await.unwrap();
    for (search, found) in [
        ("zELLE ä", false),
        ("ZELLE Ä", true),
        ("e ä-7", false),
        ("lle", true),
    ] {
        let filter = sessions::SessionFilter {
            cell_name_contains: Some(search.to_owned()),
            ..Default::default()
        };
        let listed: Vec<i64> = sessions::list(&mut conn, &filter, 0, 10)
            .await
            .unwrap()
            .iter()
            .map(|record| record.session_id)
            .collect();
        let expected: Vec<i64> = if found { vec![session] } else { vec![] };
        assert_eq!(listed, expected, "{search:?}");
    }
    drop(conn);
    store.close().await;
}

#[tokio::test]
async fn measurements_round_trip_bit_for_bit_and_a_refused_one_is_rolled_back_alone() {
    let (store, _dir) = fresh_store().await;
    let (_, _, session_id) = running_session(&store).await;
    let measurement = |cycle: u64, torque: f64| {
        cycletune::session::Measurement::from_json(
            json!({"status": "completed", "cycle": cycle, "cycle_time_s": 4.12,
                   "duty": {"kind": "mean_squares", "mean_sq_torque": [torque],
                            "mean_sq_velocity": [8.21]}})
            .to_string()
            .as_bytes(),
        )
        .expect("a measurement")
    };
    // Values whose last bits a text round trip would be likely to lose.
    let torques = [2386.4, 0.1 + 0.2, 5e-324, f64::MAX];
    let progress = |cycles_used: u64| SessionProgress {
        state: SessionLifecycle::Running,
        stop_reason: None,
        cycles_used,
        nominal_cycle_time_s: Some(0.1 + 0.2),
        best_cycle_time_s: None,
        final_view: None,
    };
    let replica = store.replica_id().await.unwrap();
    let write = |cycle: u64, torque: f64, revision: i64| ProgressWrite {
        session_id,
        measurement: Some((
            cycle,
            EncodedMeasurement::of(&measurement(cycle, torque)),
            "plc-1".to_owned(),
        )),
        progress: progress(cycle),
        revision,
        replica,
        held_token: 1,
    };
    // Submitted together, so that they may share a transaction; the third repeats cycle 2
    // from the revision that follows it, the fourth comes from a revision long gone. In one
    // transaction the repeat fails halfway (its row advanced, its measurement refused): the
    // group is then written again with a savepoint per write, and only the repeat is undone.
    let (one, two, repeat, three, stale) = tokio::join!(
        store.commit_progress(write(1, torques[0], 0)),
        store.commit_progress(write(2, torques[1], 1)),
        store.commit_progress(write(2, torques[2], 2)),
        store.commit_progress(write(3, torques[3], 2)),
        store.commit_progress(write(4, torques[3], 1)),
    );
    let first = one.unwrap().expect("the session exists");
    assert!(is_stored_time(&first.updated_at), "{}", first.updated_at);
    assert_eq!((first.revision, first.lease_token), (1, 1));
    two.unwrap().unwrap();
    let refused = repeat.expect_err("cycle 2 is stored already");
    assert_eq!(three.unwrap().unwrap().revision, 3);
    assert!(refused.is_unique_violation(), "{refused}");
    assert!(
        matches!(
            stale,
            Err(cycletune::store::StoreError::Stale { revision: 3, .. })
        ),
        "{stale:?}"
    );

    let mut conn = store.read().await.unwrap();
    let stored = sessions::measurements(&mut conn, session_id).await.unwrap();
    assert_eq!(
        stored.iter().map(|m| m.cycle).collect::<Vec<_>>(),
        [1, 2, 3]
    );
    for (row, torque) in stored.iter().zip([torques[0], torques[1], torques[3]]) {
        let expected = measurement(row.cycle, torque);
        assert_eq!(
            row.body,
            sessions::StoredBody::Values(cycletune::store::encoding::encode(&expected))
        );
        let replayed = row.body.measurement().unwrap();
        assert_eq!(
            serde_json::to_string(&replayed).unwrap(),
            serde_json::to_string(&expected).unwrap()
        );
        assert!(is_stored_time(&row.created_at), "{}", row.created_at);
    }
    let origins = sessions::measurement_origins(&mut conn, session_id)
        .await
        .unwrap();
    assert!(
        origins
            .iter()
            .all(|o| o.posted_by.as_deref() == Some("plc-1"))
    );
    let session = sessions::get(&mut conn, session_id).await.unwrap().unwrap();
    assert_eq!(session.cycles_used, 3);
    assert_eq!(
        session.nominal_cycle_time_s.map(f64::to_bits),
        Some((0.1_f64 + 0.2).to_bits())
    );
    drop(conn);
    store.close().await;
}

/// A write of the session `session_id` by `store` from `revision`: its cycle `cycle`, with
/// the lease token `held` (0: none).
async fn write_from(
    store: &Store,
    session_id: i64,
    cycle: u64,
    revision: i64,
    held: i64,
) -> Result<Option<sessions::Advanced>, cycletune::store::StoreError> {
    let measurement = cycletune::session::Measurement::from_json(
        json!({"status": "completed", "cycle": cycle, "cycle_time_s": 2.5,
               "duty": {"kind": "mean_squares", "mean_sq_torque": [100.0],
                        "mean_sq_velocity": [1.0]}})
        .to_string()
        .as_bytes(),
    )
    .expect("a measurement");
    store
        .commit_progress(ProgressWrite {
            session_id,
            measurement: Some((
                cycle,
                EncodedMeasurement::of(&measurement),
                "plc-1".to_owned(),
            )),
            progress: SessionProgress {
                state: SessionLifecycle::Running,
                stop_reason: None,
                cycles_used: cycle,
                nominal_cycle_time_s: Some(2.5),
                best_cycle_time_s: None,
                final_view: None,
            },
            revision,
            replica: store.replica_id().await.unwrap(),
            held_token: held,
        })
        .await
}

#[tokio::test]
async fn a_session_lease_moves_to_the_replica_that_writes_and_fences_the_one_before() {
    let (a, dir) = fresh_store().await;
    let (_, _, session_id) = running_session(&a).await;
    // A second replica on the same database.
    let b = Store::connect(dir.database()).await.unwrap();
    let (a_id, b_id) = (a.replica_id().await.unwrap(), b.replica_id().await.unwrap());
    assert_ne!(a_id, b_id);

    // The replica that started the session holds token 1; the other takes the lease by
    // writing from the revision it read.
    let taken = write_from(&b, session_id, 1, 0, 0).await.unwrap().unwrap();
    assert_eq!((taken.revision, taken.lease_token), (1, 2));
    // The first replica, still at revision 0 with token 1, is fenced off...
    let fenced = write_from(&a, session_id, 1, 0, 1).await;
    assert!(
        matches!(
            fenced,
            Err(cycletune::store::StoreError::Stale { revision: 1, .. })
        ),
        "{fenced:?}"
    );
    // ...until it writes from the revision it catches up to, which takes the lease back.
    let back = write_from(&a, session_id, 2, 1, 1).await.unwrap().unwrap();
    assert_eq!((back.revision, back.lease_token), (2, 3));
    // The holder writing again keeps its token.
    let again = write_from(&a, session_id, 3, 2, 3).await.unwrap().unwrap();
    assert_eq!((again.revision, again.lease_token), (3, 3));

    let mut conn = a.read().await.unwrap();
    let grants: Vec<(i64, i64)> = sessions::lease_log(&mut conn, session_id)
        .await
        .unwrap()
        .into_iter()
        .map(|g| (g.token, g.replica_id))
        .collect();
    assert_eq!(grants, [(1, a_id), (2, b_id), (3, a_id)]);
    let tokens = sessions::measurement_leases(&mut conn, session_id)
        .await
        .unwrap();
    assert_eq!(tokens, [(1, Some(2)), (2, Some(3)), (3, Some(3))]);
    let record = sessions::get(&mut conn, session_id).await.unwrap().unwrap();
    assert_eq!(
        (record.revision, record.lease_replica, record.lease_token),
        (3, Some(a_id), 3)
    );
    // Each replica counts the leases it took from another.
    assert_eq!(
        (a.lease_takeovers().get(), b.lease_takeovers().get()),
        (1, 1)
    );
    drop(conn);
    b.close().await;
    a.close().await;
}

#[tokio::test]
async fn tokens_expire_and_names_are_unique_among_unrevoked_tokens() {
    let (store, _dir) = fresh_store().await;
    let new = |name: &str, expires_in_s| NewToken {
        name: name.to_owned(),
        role: Role::Viewer,
        cell_id: None,
        expires_in_s,
    };
    let mut tx = store.write().await.unwrap();
    let (lasting, secret) = tokens::create(&mut tx, &new("wall", Some(3600)), "test")
        .await
        .unwrap()
        .unwrap();
    let expires_at = lasting.expires_at.clone().unwrap();
    assert!(is_stored_time(&expires_at), "{expires_at}");
    assert!(
        expires_at > lasting.created_at,
        "{expires_at} after {}",
        lasting.created_at
    );
    assert_eq!(
        tokens::create(&mut tx, &new("wall", None), "test")
            .await
            .unwrap(),
        None,
        "a second unrevoked token of the same name"
    );
    assert!(matches!(
        tokens::authenticate(&mut tx, &secret).await.unwrap(),
        Presented::Valid(_)
    ));
    assert!(tokens::is_valid(&mut tx, lasting.token_id).await.unwrap());
    assert_eq!(tokens::count_valid(&mut tx).await.unwrap(), 1);
    let revoked = tokens::revoke(&mut tx, lasting.token_id)
        .await
        .unwrap()
        .unwrap();
    assert!(is_stored_time(revoked.revoked_at.as_deref().unwrap()));
    assert!(!tokens::is_valid(&mut tx, lasting.token_id).await.unwrap());
    // Revoked, its name is free again.
    let (_, other) = tokens::create(&mut tx, &new("wall", None), "test")
        .await
        .unwrap()
        .unwrap();
    assert!(matches!(
        tokens::authenticate(&mut tx, &other).await.unwrap(),
        Presented::Valid(_)
    ));
    tx.commit().await.unwrap();
    assert_eq!(
        tokens::count_valid(&mut store.read().await.unwrap())
            .await
            .unwrap(),
        1
    );
    store.close().await;
}

/// The events `filter` selects, at most 10.
async fn listed(
    store: &Store,
    filter: audit::AuditFilter,
) -> Result<Vec<audit::AuditEvent>, cycletune::store::StoreError> {
    let filter = audit::AuditFilter {
        limit: 10,
        ..filter
    };
    audit::list(&mut store.read().await.unwrap(), &filter).await
}

#[tokio::test]
async fn the_audit_trail_filters_times_given_with_any_offset() {
    let (store, _dir) = fresh_store().await;
    let mut tx = store.write().await.unwrap();
    for path in ["/v1/cells", "/v1/cells/1/tasks", "/v1/tokens"] {
        let event = audit::NewAuditEvent {
            actor: "test-admin",
            token_id: Some(1),
            role: "admin",
            method: "POST",
            path,
            status: 201,
            request_id: None,
        };
        audit::insert(&mut tx, &event).await.unwrap();
    }
    tx.commit().await.unwrap();
    let mut conn = store.read().await.unwrap();
    let all = audit::list(
        &mut conn,
        &audit::AuditFilter {
            limit: 10,
            ..Default::default()
        },
    )
    .await
    .unwrap();
    assert_eq!(all.len(), 3);
    assert!(all.iter().all(|event| event.status == 201));
    assert!(is_stored_time(&all[0].created_at), "{}", all[0].created_at);
    // 2000-01-01T00:00:00Z, written with another offset.
    let prefix = listed(
        &store,
        audit::AuditFilter {
            path_prefix: Some("/v1/cells".to_owned()),
            since: Some("2000-01-01T01:00:00+01:00".to_owned()),
            ..Default::default()
        },
    )
    .await
    .unwrap();
    assert_eq!(prefix.len(), 2);
    let future = listed(
        &store,
        audit::AuditFilter {
            since: Some("2999-01-01T23:59:59.999-11:00".to_owned()),
            ..Default::default()
        },
    )
    .await
    .unwrap();
    assert!(future.is_empty());
    let impossible = listed(
        &store,
        audit::AuditFilter {
            until: Some("2026-13-01T00:00:00Z".to_owned()),
            ..Default::default()
        },
    )
    .await
    .unwrap();
    assert!(impossible.is_empty(), "month 13 names no time");
    let older = listed(
        &store,
        audit::AuditFilter {
            before: Some(all[0].audit_event_id),
            ..Default::default()
        },
    )
    .await
    .unwrap();
    assert_eq!(older.len(), 2);
    drop(conn);
    store.close().await;
}

#[tokio::test]
async fn the_fleet_reads_latest_keys_and_ended_rows_alike_on_both_engines() {
    let (store, _dir) = fresh_store().await;
    let (ended_cell, _, ended) = running_session(&store).await;
    let (running_cell, _, running) = running_session(&store).await;
    let mut idle: CellSpec = serde_json::from_value(cell_example()).unwrap();
    idle.name = "Idle cell".to_owned();
    let mut tx = store.write().await.unwrap();
    let idle_cell = cells::insert(&mut tx, &idle).await.unwrap().cell_id;
    let view = json!({"status": {"cycles_used": 3, "message": "done"}, "history": [1, 2]});
    let progress = SessionProgress {
        state: SessionLifecycle::Converged,
        stop_reason: None,
        cycles_used: 3,
        nominal_cycle_time_s: Some(2.0),
        best_cycle_time_s: Some(1.5),
        final_view: Some(view.to_string()),
    };
    let replica = store.replica_id().await.unwrap();
    sessions::advance(&mut tx, ended, &progress, 0, replica)
        .await
        .unwrap()
        .expect("the session at revision 0");
    tx.commit().await.unwrap();

    let mut conn = store.read().await.unwrap();
    let rows = sessions::fleet(&mut conn, &sessions::FleetFilter::default())
        .await
        .unwrap();
    let keys: Vec<(i64, Option<i64>)> = rows.iter().map(|r| (r.cell_id, r.session_id)).collect();
    assert_eq!(
        keys,
        [
            (ended_cell, Some(ended)),
            (running_cell, Some(running)),
            (idle_cell, None)
        ]
    );
    let searched = sessions::FleetFilter {
        name_contains: Some("IDLE".to_owned()),
        ..Default::default()
    };
    let rows = sessions::fleet(&mut conn, &searched).await.unwrap();
    assert_eq!(
        rows.iter().map(|r| r.cell_id).collect::<Vec<_>>(),
        [idle_cell]
    );

    // Only ended sessions come back, unknown keys are left out, with the status alone.
    let read = sessions::ended_in_fleet(&mut conn, &[running, ended, 9_999])
        .await
        .unwrap();
    assert_eq!(read.len(), 1, "{read:?}");
    let (record, status) = &read[0];
    assert_eq!(
        (record.session_id, record.cell_id, record.state),
        (ended, ended_cell, SessionLifecycle::Converged)
    );
    let status: serde_json::Value = serde_json::from_str(status.as_deref().unwrap()).unwrap();
    assert_eq!(status, view["status"]);
    assert!(
        sessions::ended_in_fleet(&mut conn, &[])
            .await
            .unwrap()
            .is_empty()
    );
    drop(conn);
    store.close().await;
}
