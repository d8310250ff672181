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
# The database (and its WAL files) live here; mount a volume to keep them.
VOLUME ["/data"]
EXPOSE 8080
ENV RUST_LOG=cycletune=info,tower_http=info
# `cycletune token …` run in the container finds the service's database without a flag.
ENV CYCLETUNE_DATABASE=/data/cycletune.db
# On every interface every request needs a token, and the service does not start before one
# exists: create the first with `docker compose run --rm cycletune token create --role admin
# --name NAME` (docker/compose.yaml).
# cycletune finishes the requests in flight on SIGTERM, then closes the database.
STOPSIGNAL SIGTERM
ENTRYPOINT ["cycletune"]
CMD ["serve", "--listen", "0.0.0.0:8080", "--database", "/data/cycletune.db"]
