# kubectl apply -k deploy/k8s: the base, on a cluster without the Prometheus
# Operator. With the operator: kubectl apply -k deploy/k8s/overlays/prometheus-operator
# (the base plus components/servicemonitor), or add that component to your
# own overlay.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - base
