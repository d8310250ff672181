-- Robot cells and their cyclic tasks: migrations/0001_cell_and_task.sql in PostgreSQL's dialect.
-- Keys are 64-bit identities, never reused (SQLite's autoincrement). Times are text, UTC,
-- RFC 3339 with milliseconds, as SQLite stores them: both engines answer the same strings and
-- compare them as such (cycletune::store::db).

create table cell (
    cell_id bigint generated always as identity primary key,
    name text not null,
    -- Robot model as JSON, tagged by "kind" (cycletune::cell::RobotSpec).
    robot text not null,
    -- Thermal model of eq. (1) as JSON: a, b (points x axes), gamma, temperatures
    -- (cycletune::cell::ThermalSpec).
    thermal text not null,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    -- Time of the last replacement (PUT); equal to created_at until then.
    updated_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')
);

create table task (
    task_id bigint generated always as identity primary key,
    -- A cell cannot be deleted while it has tasks.
    cell_id bigint not null references cell (cell_id) on delete restrict,
    name text not null,
    -- Motions of one cycle as JSON, in order (cycletune::cell::Motion).
    motions text not null,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    -- Time of the last replacement (PUT); equal to created_at until then.
    updated_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')
);

create index task_cell_id on task (cell_id);
