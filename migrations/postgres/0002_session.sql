-- Optimization sessions and the measurements their cells posted: migrations/0002_session.sql in
-- PostgreSQL's dialect. The measurements are the source of truth: a session's optimizer state
-- is the replay of its measurements, in cycle order, through the deterministic engine
-- (cycletune::session::Engine).

create table session (
    session_id bigint generated always as identity primary key,
    -- Neither a cell nor a task can be deleted while it has sessions.
    cell_id bigint not null references cell (cell_id) on delete restrict,
    task_id bigint not null references task (task_id) on delete restrict,
    -- Settings as JSON: generator, penalty, stop rule... (cycletune::session::SessionSpec).
    spec text not null,
    -- The cell and the task as they were at the start, as JSON (cycletune::cell::CellSpec,
    -- TaskSpec): the session replays against these, whatever later edits of the cell say.
    cell_snapshot text not null,
    task_snapshot text not null,
    -- running, paused, converged, stopped, failed or cancelled. Paused and cancelled are the
    -- operator's; the others follow from the replay of the measurements.
    state text not null default 'running'
        check (state in ('running', 'paused', 'converged', 'stopped', 'failed', 'cancelled')),
    -- Why the optimizer ended (cycletune::session::StopReason, snake_case); null until then.
    stop_reason text,
    -- Cached from the replay for listings: measured cycles, and the measured cycle time of the
    -- nominal settings and of the best feasible evaluation [s].
    cycles_used bigint not null default 0,
    nominal_cycle_time_s double precision,
    best_cycle_time_s double precision,
    -- Once ended: status, history and result as JSON, cached from the replay so that an ended
    -- session is read without replaying it; null while running or paused.
    final_view text,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    -- Time of the last measurement or change of state.
    updated_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')
);

create index session_cell_id on session (cell_id);
create index session_task_id on session (task_id);

-- At most one active (running or paused) session per cell: the cell runs one cycle at a time.
create unique index session_one_active_per_cell on session (cell_id)
    where state in ('running', 'paused');

create table measurement (
    measurement_id bigint generated always as identity primary key,
    session_id bigint not null references session (session_id) on delete restrict,
    -- Cycle number k of the request this measurement answers, from 1.
    cycle bigint not null check (cycle >= 1),
    -- The body the gateway posted, byte for byte (cycletune::session::Measurement as JSON).
    -- Never filled on PostgreSQL: migration 0004 comes with the same binary and stores values.
    body text not null,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    unique (session_id, cycle)
);
