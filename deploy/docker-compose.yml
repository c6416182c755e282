# cdr + Prometheus + Grafana on one host. From the repository root:
#   docker compose -f deploy/docker-compose.yml up --build
# cdr: gRPC localhost:50051, REST localhost:8080, metrics localhost:9090
# Prometheus: http://localhost:9091   Grafana: http://localhost:3000 (admin/admin)
name: cdr
services:
  cdr:
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    image: cdr:0.1.0
    environment:
      CDR_HOST: 0.0.0.0
      CDR_GRACE_PERIOD_S: "10"
      CDR_WORKERS: "0"
      CDR_QUEUE_CAPACITY: "64"
    ports:
      - "50051:50051"
      - "8080:8080"
      - "9090:9090"
    # SIGTERM, then the server's 10 s grace, plus a margin before SIGKILL.
    stop_signal: SIGTERM
    stop_grace_period: 15s
    restart: unless-stopped
    # The image's HEALTHCHECK (GET /healthz on the plaintext health port
    # 8081, over bash /dev/tcp) applies, with TLS on or off.

  prometheus:
    image: prom/prometheus:v2.53.0
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.retention.time=7d
      - --web.enable-lifecycle
    volumes:
      - ./prometheus:/etc/prometheus:ro
    ports:
      - "9091:9090"   # host 9090 is cdr's metrics port
    depends_on:
      - cdr
    restart: unless-stopped

  grafana:
    image: grafana/grafana:10.4.2
    environment:
      GF_SECURITY_ADMIN_USER: admin
      GF_SECURITY_ADMIN_PASSWORD: admin
      GF_USERS_ALLOW_SIGN_UP: "false"
      GF_DASHBOARDS_DEFAULT_HOME_DASHBOARD_PATH: /var/lib/grafana/dashboards/cdr.json
    volumes:
      - ./grafana/provisioning:/etc/grafana/provisioning:ro
      - ./grafana/dashboards:/var/lib/grafana/dashboards:ro
    ports:
      - "3000:3000"
    depends_on:
      - prometheus
    restart: unless-stopped
