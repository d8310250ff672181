-- Several replicas of the service on one database (issue 17): migrations/0005_replicas.sql in
-- PostgreSQL's dialect. Whichever replica writes a session's progress holds its lease, passed
-- on with a new fencing token whenever another replica writes it; a write commits only if the
-- session still has the revision its engine started from (README, "Several replicas").

create table replica (
    replica_id bigint generated always as identity primary key,
    -- Host name and process id, for the operator reading the lease log.
    host text not null,
    pid bigint not null,
    started_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')
);

alter table session
    -- Bumped by every write of the session's progress (a measurement or an operator's command).
    add column revision bigint not null default 0,
    -- The replica holding the session's lease and its fencing token; null and 0 before replicas.
    add column lease_replica bigint references replica (replica_id),
    add column lease_token bigint not null default 0;

-- Every lease granted: token k of a session belongs to exactly one replica.
create table session_lease (
    session_id bigint not null references session (session_id) on delete restrict,
    token bigint not null check (token >= 1),
    replica_id bigint not null references replica (replica_id) on delete restrict,
    granted_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    primary key (session_id, token)
);

-- The lease token a measurement was stored under; null for measurements stored before replicas.
alter table measurement add column lease_token bigint;
