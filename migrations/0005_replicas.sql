-- Several replicas of the service on one database (issue 17; on SQLite, one process at a time).
-- Every process that serves sessions registers as a replica. Whichever replica writes a
-- session's progress holds its lease: the right to run its engine, passed on with a new fencing
-- token whenever another replica writes it. A write states the session's revision its engine
-- started from and commits only if the row still has it, so that no two engines ever advance
-- one session from the same state (README, "Several replicas").

create table replica (
    replica_id integer primary key autoincrement,
    -- Host name and process id, for the operator reading the lease log.
    host text not null,
    pid integer not null,
    started_at text not null default (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) strict;

-- Bumped by every write of the session's progress (a measurement or an operator's command).
alter table session add column revision integer not null default 0;
-- The replica holding the session's lease and the lease's fencing token; null and 0 for
-- sessions stored before replicas.
alter table session add column lease_replica integer references replica (replica_id);
alter table session add column lease_token integer not null default 0;

-- Every lease granted: token k of a session belongs to exactly one replica.
create table session_lease (
    session_id integer not null references session (session_id) on delete restrict,
    token integer not null check (token >= 1),
    replica_id integer not null references replica (replica_id) on delete restrict,
    granted_at text not null default (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    primary key (session_id, token)
) strict;

-- The lease token a measurement was stored under; null for measurements stored before replicas.
alter table measurement add column lease_token integer;
