# Prometheus on Kubernetes without the Prometheus Operator: discovers pods
# through the API server and scrapes those annotated prometheus.io/scrape:
# "true" (deploy/k8s/base/deployment.yaml is) on prometheus.io/port and
# prometheus.io/path. The relabelling is the usual "kubernetes-pods" job:
# pod labels become target labels (app.kubernetes.io/name ->
# app_kubernetes_io_name, which the CdrDown alert matches), plus namespace and
# pod. Prometheus' service account needs get/list/watch on pods.
# tests/deploy/prometheus_check.py runs this job's relabelling on static
# targets that carry the pod's labels and annotations.
global:
  scrape_interval: 15s
  evaluation_interval: 15s

rule_files:
  - alerts.yml

scrape_configs:
  - job_name: kubernetes-pods
    kubernetes_sd_configs:
      - role: pod
    relabel_configs:
      - source_labels: [__meta_kubernetes_pod_annotation_prometheus_io_scrape]
        action: keep
        regex: "true"
      - source_labels: [__meta_kubernetes_pod_annotation_prometheus_io_path]
        action: replace
        target_label: __metrics_path__
        regex: (.+)
      # The annotated port on the pod's IP (IPv6, then IPv4).
      - source_labels: [__meta_kubernetes_pod_annotation_prometheus_io_port, __meta_kubernetes_pod_ip]
        action: replace
        regex: (\d+);(([A-Fa-f0-9]{1,4}::?){1,7}[A-Fa-f0-9]{1,4})
        replacement: "[$2]:$1"
        target_label: __address__
      - source_labels: [__meta_kubernetes_pod_annotation_prometheus_io_port, __meta_kubernetes_pod_ip]
        action: replace
        regex: (\d+);((([0-9]+?)(\.|$)){4})
        replacement: "$2:$1"
        target_label: __address__
      - action: labelmap
        regex: __meta_kubernetes_pod_label_(.+)
      - source_labels: [__meta_kubernetes_namespace]
        target_label: namespace
      - source_labels: [__meta_kubernetes_pod_name]
        target_label: pod
      # Not-yet-running and finished pods have no metrics endpoint.
      - source_labels: [__meta_kubernetes_pod_phase]
        regex: Pending|Succeeded|Failed|Completed
        action: drop
