# Two Services over the same pods:
# - cdr-headless (clusterIP: None): DNS returns every ready pod IP, for
#   client-side load balancing, e.g. gRPC target
#   dns:///cdr-headless.default.svc.cluster.local:50051 with round_robin.
# - cdr (ClusterIP): one virtual IP for REST, metrics, and gRPC callers that
#   go through an L7 proxy (Envoy, a service mesh) or need only one connection.
apiVersion: v1
kind: Service
metadata:
  name: cdr-headless
  labels:
    app.kubernetes.io/name: cdr
    app.kubernetes.io/component: headless
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: cdr
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
---
apiVersion: v1
kind: Service
metadata:
  name: cdr
  labels:
    app.kubernetes.io/name: cdr
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: cdr
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      appProtocol: grpc
    - name: http
      port: 8080
      targetPort: http
      appProtocol: http
    - name: metrics
      port: 9090
      targetPort: metrics
      appProtocol: http
