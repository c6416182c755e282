# Optional component for clusters with the Prometheus Operator (its CRDs):
# a ServiceMonitor on the cdr Service's metrics port, and the pods'
# prometheus.io/scrape annotation turned off so that an annotation-based
# scrape job does not scrape them a second time.
apiVersion: kustomize.config.k8s.io/v1alpha1
kind: Component
resources:
  - servicemonitor.yaml
patches:
  - target:
      kind: Deployment
      name: cdr
    patch: |-
      - op: replace
        path: /spec/template/metadata/annotations/prometheus.io~1scrape
        value: "false"
