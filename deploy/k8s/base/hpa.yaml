# Scale on CPU: each request is CPU-bound numerics on the worker pool.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: cdr
  labels:
    app.kubernetes.io/name: cdr
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: cdr
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70   # of the 1-CPU request
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - type: Pods
          value: 2
          periodSeconds: 30
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
