-- Measurements stored as their typed values (issue 15): the numbers bit for bit, compressed
-- (cycletune::store::encoding), instead of the JSON text they were posted in, which SQLite
-- re-validated on every insert. The rows stored before keep their text; both replay alike.

create table measurement_values (
    measurement_id integer primary key autoincrement,
    session_id integer not null references session (session_id) on delete restrict,
    -- Cycle number k of the request this measurement answers, from 1.
    cycle integer not null check (cycle >= 1),
    -- The body the gateway posted (cycletune::session::Measurement as JSON), for the rows stored
    -- before this migration; null since.
    body text,
    -- The measurement's values, deflated (cycletune::store::encoding); null for the rows before.
    data blob,
    -- 64-bit fingerprint of the values, as the engine compares re-posts (two's complement);
    -- null for the rows before.
    digest integer,
    -- Name of the token that posted the measurement, or 'anonymous'; null for measurements
    -- stored before access control.
    posted_by text,
    created_at text not null default (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    unique (session_id, cycle),
    check ((body is null) <> (data is null))
) strict;

insert into measurement_values (measurement_id, session_id, cycle, body, posted_by, created_at)
    select measurement_id, session_id, cycle, body, posted_by, created_at from measurement;

drop table measurement;

alter table measurement_values rename to measurement;
