# Grafana dashboard provisioning: loads every JSON file of the folder the
# compose file mounts deploy/grafana/dashboards at.
apiVersion: 1
providers:
  - name: cdr
    folder: cdr
    type: file
    disableDeletion: true
    allowUiUpdates: false
    updateIntervalSeconds: 30
    options:
      path: /var/lib/grafana/dashboards
      foldersFromFilesStructure: false
