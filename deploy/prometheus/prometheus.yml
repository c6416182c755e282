# Prometheus for docker-compose (deploy/docker-compose.yml mounts this folder
# at /etc/prometheus). On Kubernetes: prometheus-k8s.yml (pod discovery via the
# prometheus.io/* annotations) or, with the Prometheus Operator, the
# ServiceMonitor of deploy/k8s/overlays/prometheus-operator.
global:
  scrape_interval: 15s
  evaluation_interval: 15s
  external_labels:
    deployment: cdr-compose

rule_files:
  - alerts.yml

scrape_configs:
  - job_name: cdr
    metrics_path: /metrics
    scrape_interval: 5s
    static_configs:
      - targets: ["cdr:9090"]
        labels:
          service: cdr
  - job_name: prometheus
    static_configs:
      - targets: ["localhost:9090"]
