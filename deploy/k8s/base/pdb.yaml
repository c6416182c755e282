# Voluntary disruptions (node drains, upgrades) keep at least one replica.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: cdr
  labels:
    app.kubernetes.io/name: cdr
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: cdr
