# Prometheus Operator scrape of the ClusterIP Service's metrics port (the
# headless Service has no metrics port, so each pod is scraped once).
apiVersion: monitoring.coreos.com/v1
kind: ServiceMonitor
metadata:
  name: cdr
  labels:
    app.kubernetes.io/name: cdr
    release: prometheus   # match your Prometheus' serviceMonitorSelector
spec:
  selector:
    matchLabels:
      app.kubernetes.io/name: cdr
      app.kubernetes.io/component: server
  endpoints:
    - port: metrics
      path: /metrics
      interval: 15s
      scrapeTimeout: 5s
