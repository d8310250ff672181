# Two cycletune replicas on one PostgreSQL database behind a load balancer (README, "Several
# replicas"), published on this host's loopback only:
#   docker compose -f docker/compose.replicas.yaml run --rm replica-a token create --role admin --name ops
#   docker compose -f docker/compose.replicas.yaml up --build
# Any replica answers any request: the balancer may send each request anywhere (round robin
# here). A replica that stops loses nothing: the other one serves its sessions at the next
# request. Put TLS in front as in docker/compose.tls.yaml for other machines
# (CYCLETUNE_PUBLISH=0.0.0.0:8080 publishes the balancer on every interface).
# The database's password comes from CYCLETUNE_DB_PASSWORD (a default for trying it out only).
x-replica: &replica
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: cycletune:latest
  depends_on:
    postgres:
      condition: service_healthy
  # No published port: only the balancer reaches the replicas.
  expose:
    - "8080"
  environment:
    RUST_LOG: cycletune=info,tower_http=info
    CYCLETUNE_LOG_FORMAT: json
    CYCLETUNE_DATABASE: postgres://cycletune:${CYCLETUNE_DB_PASSWORD:-cycletune}@postgres:5432/cycletune
  # Healthy once ready: the database answers and its schema is migrated (GET /readyz).
  healthcheck:
    test: ["CMD", "cycletune", "healthcheck", "--timeout", "4"]
    interval: 15s
    timeout: 5s
    start_period: 60s
    retries: 3
  restart: unless-stopped
  stop_grace_period: 30s

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: cycletune
      POSTGRES_PASSWORD: ${CYCLETUNE_DB_PASSWORD:-cycletune}
      POSTGRES_DB: cycletune
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "--username", "cycletune", "--dbname", "cycletune"]
      interval: 5s
      timeout: 5s
      retries: 12
    restart: unless-stopped

  replica-a: *replica
  replica-b: *replica

  balancer:
    image: caddy:2
    depends_on:
      replica-a:
        condition: service_healthy
      replica-b:
        condition: service_healthy
    ports:
      - "${CYCLETUNE_PUBLISH:-127.0.0.1:8080}:8080"
    volumes:
      - ./Caddyfile.replicas:/etc/caddy/Caddyfile:ro
    restart: unless-stopped

volumes:
  postgres-data:
