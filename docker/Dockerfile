# syntax=docker/dockerfile:1
# cycletune service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t cycletune .

FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
# SQLite is compiled in (bundled by the driver), so the runtime image needs no database library.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked --bin cycletune \
    && cp target/release/cycletune /usr/local/bin/cycletune

FROM debian:bookworm-slim
RUN useradd --system --uid 10001 --user-group --home-dir /data --shell /usr/sbin/nologin cycletune \
    && mkdir -p /data \
    && chown cycletune:cycletune /data
COPY --from=build /usr/local/bin/cycletune /usr/local/bin/cycletune
USER cycletune
WORKDIR /data
# The database (and its WAL files) live here; mount a volume to keep them. The service runs as
# uid 10001 and must be able to write here: a named volume is initialised from this directory
# (owned by 10001); a host folder bind-mounted instead keeps its host owner, so give it to
# 10001 first (`sudo chown 10001:10001 ./data`) or run the container as the folder's owner
# (`--user "$(id -u):$(id -g)"`, `user:` in compose). Otherwise the service stops at start-up
# with "the user running cycletune must be able to write to its directory".
VOLUME ["/data"]
EXPOSE 8080
# Every interface of the container; `serve` and `healthcheck` both read this address.
ENV CYCLETUNE_LISTEN=0.0.0.0:8080
# Ready (database answers, schema migrated) is healthy; `cycletune healthcheck` is the image's
# own HTTP client (the image has no curl) and asks CYCLETUNE_LISTEN's port on loopback. Change
# the port through CYCLETUNE_LISTEN, not `--listen`, so that the health check follows.
HEALTHCHECK --interval=15s --timeout=5s --start-period=60s --retries=3 \
    CMD ["cycletune", "healthcheck", "--timeout", "4"]
ENV RUST_LOG=cycletune=info,tower_http=info
# `cycletune token …` run in the container finds the service's database without a flag.
ENV CYCLETUNE_DATABASE=/data/cycletune.db
# On every interface every request needs a token, and the service does not start before one
# exists: create the first with `docker compose run --rm cycletune token create --role admin
# --name NAME` (docker/compose.yaml).
# cycletune finishes the requests in flight on SIGTERM, then closes the database.
STOPSIGNAL SIGTERM
ENTRYPOINT ["cycletune"]
CMD ["serve"]
