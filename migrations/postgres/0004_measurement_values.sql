-- Measurements stored as their typed values (issue 15): migrations/0004_measurement_values.sql
-- in PostgreSQL's dialect, where the table is altered in place rather than rebuilt.

alter table measurement
    alter column body drop not null,
    -- The measurement's values, deflated (cycletune::store::encoding).
    add column data bytea,
    -- 64-bit fingerprint of the values, as the engine compares re-posts (two's complement).
    add column digest bigint,
    add constraint measurement_body_or_data check ((body is null) <> (data is null));
