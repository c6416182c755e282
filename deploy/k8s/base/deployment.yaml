# cdr-server Deployment: stateless replicas; any pod can answer any request.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cdr
  labels:
    app.kubernetes.io/name: cdr
    app.kubernetes.io/component: server
spec:
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: cdr
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cdr
        app.kubernetes.io/component: server
      annotations:
        # For annotation-based Prometheus scraping; with the Prometheus
        # Operator use servicemonitor.yaml instead (not both: double scrape).
        prometheus.io/scrape: "true"
        prometheus.io/port: "9090"
        prometheus.io/path: /metrics
    spec:
      # preStop sleep (5 s, endpoints removal propagates to clients and
      # proxies) + the server's --grace-period-s (10 s) + 5 s margin.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: cdr
      containers:
        - name: cdr-server
          image: cdr:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: http
              containerPort: 8080
              protocol: TCP
            - name: health
              containerPort: 8081
              protocol: TCP
            - name: metrics
              containerPort: 9090
              protocol: TCP
          env:
            - name: CDR_HOST
              value: "0.0.0.0"
            - name: CDR_GRPC_PORT
              value: "50051"
            - name: CDR_REST_PORT
              value: "8080"
            - name: CDR_METRICS_PORT
              value: "9090"
            # Plaintext GET /healthz /readyz only, for the probes below: they
            # work whether or not gRPC and REST are TLS-only.
            - name: CDR_HEALTH_PORT
              value: "8081"
            - name: CDR_GRACE_PERIOD_S
              value: "10"
            # One worker per CPU of the limit (the default, hardware threads,
            # would see every core of the node, not the cgroup's share).
            - name: CDR_WORKERS
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
            - name: CDR_QUEUE_CAPACITY
              value: "64"
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          # HTTP probes on the plaintext health port (native gRPC probes
          # cannot speak TLS). On SIGTERM /readyz answers 503, so the pod
          # leaves the Service endpoints at once; /healthz stays 200.
          readinessProbe:
            httpGet:
              path: /readyz
              port: health
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: health
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
