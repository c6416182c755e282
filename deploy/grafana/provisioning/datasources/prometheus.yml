# Grafana datasource provisioning: the compose Prometheus, with a fixed uid
# the dashboard refers to (deploy/grafana/dashboards/cdr.json).
apiVersion: 1
datasources:
  - name: Prometheus
    uid: cdr-prometheus
    type: prometheus
    access: proxy
    url: http://prometheus:9090
    isDefault: true
    editable: false
    jsonData:
      timeInterval: 5s
