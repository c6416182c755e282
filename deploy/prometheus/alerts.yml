# Alert rules for cdr-server; metric names from docs/operations.md#metrics.
# Unit tests: deploy/prometheus/alerts_test.yml (promtool test rules).
groups:
  - name: cdr
    rules:
      # Either scrape route: job "cdr" (docker-compose's static job; the
      # Prometheus Operator names a ServiceMonitor's job after the Service,
      # "cdr"), or annotation-based pod discovery (prometheus-k8s.yml, any job
      # name), whose labelmap turns the pod label app.kubernetes.io/name into
      # app_kubernetes_io_name.
      - alert: CdrDown
        expr: up{job="cdr"} == 0 or up{app_kubernetes_io_name="cdr"} == 0
        for: 1m
        labels:
          severity: critical
        annotations:
          summary: "cdr-server {{ $labels.instance }} is not being scraped"
          description: "The metrics endpoint of {{ $labels.instance }} has not answered for 1 minute."

      # Server-side errors (the caller's own mistakes, INVALID_ARGUMENT and
      # CANCELLED, and NOT_FOUND are not counted) over all answers, per job.
      - alert: CdrHighErrorRatio
        expr: |
          sum by (job) (rate(cdr_requests_total{code=~"UNKNOWN|DEADLINE_EXCEEDED|RESOURCE_EXHAUSTED|UNIMPLEMENTED|INTERNAL|UNAVAILABLE|DATA_LOSS"}[5m]))
            /
          sum by (job) (rate(cdr_requests_total[5m]))
            > 0.01
        for: 5m
        labels:
          severity: critical
        annotations:
          summary: "cdr error ratio {{ $value | humanizePercentage }} (> 1%)"
          description: "More than 1% of cdr requests of job {{ $labels.job }} ended in a server-side error code for 5 minutes."

      # The service target (docs/design.md#numbers): p99 of a resolution under 10 ms.
      - alert: CdrP99LatencyHigh
        expr: |
          histogram_quantile(0.99,
            sum by (job, method, le) (rate(cdr_request_duration_seconds_bucket[5m])))
            > 0.010
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "cdr {{ $labels.method }} p99 latency {{ $value | humanizeDuration }} (> 10 ms)"
          description: "The 99th percentile of cdr_request_duration_seconds for {{ $labels.method }} has been over the 10 ms target for 10 minutes."

      # Share of resolutions where every candidate plan conflicts.
      - alert: CdrNoSafeManeuverRate
        expr: |
          sum by (job) (rate(cdr_resolutions_total{termination="TERMINATION_NO_SAFE_MANEUVER"}[10m]))
            /
          sum by (job) (rate(cdr_resolutions_total[10m]))
            > 0.05
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "{{ $value | humanizePercentage }} of cdr resolutions found no safe maneuver (> 5%)"
          description: "More than 5% of resolutions ended TERMINATION_NO_SAFE_MANEUVER for 10 minutes: check the traffic picture or the encounter parameters."

      # Queue saturation, part 1: the queue is full and requests are shed
      # (RESOURCE_EXHAUSTED, REST 503).
      - alert: CdrQueueShedding
        expr: sum by (job, instance) (rate(cdr_requests_total{code="RESOURCE_EXHAUSTED"}[5m])) > 0
        for: 5m
        labels:
          severity: critical
        annotations:
          summary: "cdr {{ $labels.instance }} is rejecting requests: worker queue full"
          description: "{{ $labels.instance }} answered RESOURCE_EXHAUSTED at {{ $value | humanize }}/s for 5 minutes: add replicas (HPA) or workers."

      # Queue saturation, part 2: on average more requests wait than there
      # are workers, i.e. the replica is running at capacity.
      - alert: CdrQueueSaturated
        expr: avg_over_time(cdr_queue_depth[10m]) > on (job, instance) cdr_workers
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "cdr {{ $labels.instance }} queue depth {{ $value | humanize }} exceeds its worker count"
          description: "The worker queue of {{ $labels.instance }} held more requests than workers on average for 10 minutes; requests wait (see cdr_queue_wait_seconds)."

      # Queue wait alone eats half of the 10 ms latency budget.
      - alert: CdrQueueWaitHigh
        expr: |
          histogram_quantile(0.99, sum by (job, instance, le) (rate(cdr_queue_wait_seconds_bucket[5m])))
            > 0.005
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "cdr {{ $labels.instance }} p99 queue wait {{ $value | humanizeDuration }} (> 5 ms)"
          description: "Requests on {{ $labels.instance }} wait more than 5 ms for a worker at p99."
