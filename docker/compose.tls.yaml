# cycletune behind Caddy, which terminates TLS: HTTPS on ports 443 (and 80, redirected) of
# every interface, cycletune itself reachable only through the proxy.
#   docker compose -f docker/compose.tls.yaml run --rm cycletune token create --role admin --name ops
#   CYCLETUNE_HOST=cycletune.plant.example docker compose -f docker/compose.tls.yaml up --build
# CYCLETUNE_HOST is the name clients use. A public name gets a certificate from an ACME
# authority (set CYCLETUNE_TLS to the e-mail address of the ACME account); CYCLETUNE_TLS=internal,
# the default, is for a name on the plant network only: Caddy then signs
# with its own local authority, whose root (in the caddy-data volume,
# /data/caddy/pki/authorities/local/root.crt) clients must trust. Or mount your own certificate
# and key and set CYCLETUNE_TLS="/certs/cert.pem /certs/key.pem".
services:
  cycletune:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: cycletune:latest
    # No published port: only the proxy reaches it.
    expose:
      - "8080"
    environment:
      RUST_LOG: cycletune=info,tower_http=info
      CYCLETUNE_LOG_FORMAT: json
    volumes:
      - cycletune-data:/data
    # Healthy once ready: the database answers and its schema is migrated (GET /readyz).
    healthcheck:
      test: ["CMD", "cycletune", "healthcheck", "--timeout", "4"]
      interval: 15s
      timeout: 5s
      start_period: 60s
      retries: 3
    restart: unless-stopped
    stop_grace_period: 30s

  proxy:
    image: caddy:2
    depends_on:
      cycletune:
        condition: service_healthy
    ports:
      - "443:443"
      - "80:80"
    environment:
      CYCLETUNE_HOST: ${CYCLETUNE_HOST:-localhost}
      CYCLETUNE_TLS: ${CYCLETUNE_TLS:-internal}
      CYCLETUNE_UPSTREAM: cycletune:8080
    volumes:
      - ./Caddyfile:/etc/caddy/Caddyfile:ro
      - caddy-data:/data
    restart: unless-stopped

volumes:
  cycletune-data:
  caddy-data:
