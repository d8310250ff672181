-- Access control: bearer tokens with a role, the audit trail of writes, and who posted each
-- measurement: migrations/0003_access.sql in PostgreSQL's dialect.

create table api_token (
    token_id bigint generated always as identity primary key,
    -- Who holds it, as the audit trail names them (plc-line-2); unique among unrevoked tokens.
    name text not null,
    -- admin, engineer, gateway or viewer (cycletune::store::tokens::Role).
    role text not null check (role in ('admin', 'engineer', 'gateway', 'viewer')),
    -- The one cell a gateway token drives; null for every other role. No foreign key: a token
    -- of a deleted cell reaches nothing, and cell keys are never reused.
    cell_id bigint check ((role = 'gateway') = (cell_id is not null)),
    -- SHA-256 of the secret, lowercase hex. The secret is shown once, when the token is
    -- created, and never stored.
    secret_sha256 text not null unique,
    -- The name of the token (or "cli" for the command line) that created it.
    created_by text not null,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"'),
    -- Null: never expires.
    expires_at text,
    -- Null while valid; revoked tokens are kept so that the audit trail keeps its names.
    revoked_at text
);

create unique index api_token_unrevoked_name on api_token (name) where revoked_at is null;

create table audit_event (
    audit_event_id bigint generated always as identity primary key,
    -- Name of the token that made the request, or 'anonymous' (loopback without a token).
    actor text not null,
    -- Null for anonymous requests.
    token_id bigint,
    role text not null,
    method text not null,
    -- Path of the request, without its query string.
    path text not null,
    -- Status code of the answer (only successful writes are recorded).
    status bigint not null,
    -- The x-request-id of the request, also found in the log.
    request_id text,
    created_at text not null
        default to_char(statement_timestamp() at time zone 'utc', 'YYYY-MM-DD"T"HH24:MI:SS.MS"Z"')
);

create index audit_event_actor on audit_event (actor, audit_event_id);

-- Name of the token that posted the measurement, or 'anonymous'; null for measurements stored
-- before access control.
alter table measurement add column posted_by text;
