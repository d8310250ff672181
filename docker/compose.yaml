# cycletune with its database in a named volume, published on this host's loopback only:
#   docker compose -f docker/compose.yaml run --rm cycletune token create --role admin --name ops
#   docker compose -f docker/compose.yaml up --build
# The first command prints the admin token's secret once; inside the container the service
# listens on every interface, so every request needs a token. To publish on another address,
# set CYCLETUNE_PUBLISH (for example 0.0.0.0:8080), preferably behind the TLS proxy of
# docker/compose.tls.yaml.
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
    restart: unless-stopped
    stop_grace_period: 30s

volumes:
  cycletune-data:
