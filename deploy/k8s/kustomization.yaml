# kubectl apply -k deploy/k8s   (servicemonitor.yaml needs the Prometheus
# Operator CRDs; drop it from the list on a cluster without them)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
  - servicemonitor.yaml
