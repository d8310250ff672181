# cycletune with its database in a named volume, published on this host's loopback only:
#   docker compose -f docker/compose.yaml run --rm cycletune token create --role admin --name ops
#   docker compose -f docker/compose.yaml up --build
# The first command prints the admin token's secret once; inside the container the service
# listens on every interface, so every request needs a token. To publish on another address,
# set CYCLETUNE_PUBLISH (for example 0.0.0.0:8080), preferably behind the TLS proxy of
# docker/compose.tls.yaml.
# The database lives in the named volume cycletune-data, which the service (uid 10001) can write
# to. To keep it in a host folder instead, replace the volume line with `- ./data:/data` and
# either give the folder to that uid first (`mkdir -p data && sudo chown 10001:10001 data`) or
# uncomment `user:` below to run as the folder's owner (CYCLETUNE_UID=$(id -u)
# CYCLETUNE_GID=$(id -g) docker compose ... up).
# Metrics: `GET /metrics` with a viewer token (`token create --role viewer --name prometheus`);
# docker/grafana-dashboard.json shows them.
services:
  cycletune:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: cycletune:latest
    ports:
      - "${CYCLETUNE_PUBLISH:-127.0.0.1:8080}:8080"
    environment:
      RUST_LOG: cycletune=info,tower_http=info
      CYCLETUNE_LOG_FORMAT: json
    volumes:
      - cycletune-data:/data
    # user: "${CYCLETUNE_UID:-10001}:${CYCLETUNE_GID:-10001}"
    # Healthy once ready: the database answers and its schema is migrated (GET /readyz).
    healthcheck:
      test: ["CMD", "cycletune", "healthcheck", "--timeout", "4"]
      interval: 15s
      timeout: 5s
      start_period: 60s
      retries: 3
    restart: unless-stopped
    stop_grace_period: 30s

volumes:
  cycletune-data:
