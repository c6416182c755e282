# The cdr-server workload: built-in kinds only (apps/v1, v1, autoscaling/v2,
# policy/v1), so it applies on any cluster. Prometheus finds the pods through
# their prometheus.io/* annotations (deploy/prometheus/prometheus-k8s.yml is
# such a scrape config).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
