# kubectl apply -k deploy/k8s/overlays/prometheus-operator: the base with the
# ServiceMonitor component (needs the Prometheus Operator's CRDs).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../../base
components:
  - ../../components/servicemonitor
