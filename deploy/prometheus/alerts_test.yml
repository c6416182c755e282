# promtool test rules deploy/prometheus/alerts_test.yml
# Each group feeds one alert a firing case and a non-firing case side by side
# (distinct job or instance labels): exp_alerts lists only the firing one, so
# promtool also fails if the other fires. An early eval_time checks that
# nothing fires before the `for:` duration.
rule_files:
  - alerts.yml
evaluation_interval: 1m

tests:
  - name: CdrDown
    interval: 1m
    input_series:
      - series: 'up{job="cdr",instance="a:9090"}'
        values: '1 1 0 0 0 0 0'
      - series: 'up{job="cdr",instance="b:9090"}'
        values: '1x6'
      # Annotation-based pod discovery: its own job name, the pod's labels.
      - series: 'up{job="kubernetes-pods",instance="10.0.0.7:9090",app_kubernetes_io_name="cdr",pod="cdr-7d4b9-x2x"}'
        values: '1 1 0 0 0 0 0'
      - series: 'up{job="kubernetes-pods",instance="10.0.0.8:9090",app_kubernetes_io_name="cdr",pod="cdr-7d4b9-y3y"}'
        values: '1x6'
      # Another application's pod on the same route: not cdr's alert.
      - series: 'up{job="kubernetes-pods",instance="10.0.0.9:8080",app_kubernetes_io_name="other"}'
        values: '0x6'
    alert_rule_test:
      - eval_time: 2m
        alertname: CdrDown
        exp_alerts: []
      - eval_time: 5m
        alertname: CdrDown
        exp_alerts:
          - exp_labels: {alertname: CdrDown, severity: critical, job: cdr, instance: "a:9090"}
            exp_annotations:
              summary: "cdr-server a:9090 is not being scraped"
              description: "The metrics endpoint of a:9090 has not answered for 1 minute."
          - exp_labels: {alertname: CdrDown, severity: critical, job: kubernetes-pods, instance: "10.0.0.7:9090", app_kubernetes_io_name: cdr, pod: cdr-7d4b9-x2x}
            exp_annotations:
              summary: "cdr-server 10.0.0.7:9090 is not being scraped"
              description: "The metrics endpoint of 10.0.0.7:9090 has not answered for 1 minute."

  - name: CdrHighErrorRatio
    interval: 1m
    input_series:
      # job bad: 5 UNAVAILABLE per 100 OK (4.8%) -> fires.
      - series: 'cdr_requests_total{job="bad",instance="a",method="Resolve",code="OK"}'
        values: '0+100x20'
      - series: 'cdr_requests_total{job="bad",instance="a",method="Resolve",code="UNAVAILABLE"}'
        values: '0+5x20'
      # job good: many INVALID_ARGUMENT (the caller's fault), 0.5% INTERNAL -> silent.
      - series: 'cdr_requests_total{job="good",instance="b",method="Resolve",code="OK"}'
        values: '0+200x20'
      - series: 'cdr_requests_total{job="good",instance="b",method="Resolve",code="INVALID_ARGUMENT"}'
        values: '0+100x20'
      - series: 'cdr_requests_total{job="good",instance="b",method="Resolve",code="INTERNAL"}'
        values: '0+1x20'
    alert_rule_test:
      - eval_time: 4m
        alertname: CdrHighErrorRatio
        exp_alerts: []
      - eval_time: 10m
        alertname: CdrHighErrorRatio
        exp_alerts:
          - exp_labels: {alertname: CdrHighErrorRatio, severity: critical, job: bad}
            exp_annotations:
              summary: "cdr error ratio 4.762% (> 1%)"
              description: "More than 1% of cdr requests of job bad ended in a server-side error code for 5 minutes."

  - name: CdrP99LatencyHigh
    interval: 1m
    input_series:
      # instance slow: every Resolve between 10 and 25 ms -> p99 ~24.9 ms, fires.
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="slow",method="Resolve",le="0.005"}'
        values: '0x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="slow",method="Resolve",le="0.01"}'
        values: '0x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="slow",method="Resolve",le="0.025"}'
        values: '0+10x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="slow",method="Resolve",le="+Inf"}'
        values: '0+10x30'
      # Detect: every call under 5 ms -> p99 ~4.95 ms, silent.
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="fast",method="Detect",le="0.005"}'
        values: '0+10x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="fast",method="Detect",le="0.01"}'
        values: '0+10x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="fast",method="Detect",le="0.025"}'
        values: '0+10x30'
      - series: 'cdr_request_duration_seconds_bucket{job="cdr",instance="fast",method="Detect",le="+Inf"}'
        values: '0+10x30'
    alert_rule_test:
      - eval_time: 5m
        alertname: CdrP99LatencyHigh
        exp_alerts: []
      - eval_time: 20m
        alertname: CdrP99LatencyHigh
        exp_alerts:
          - exp_labels: {alertname: CdrP99LatencyHigh, severity: warning, job: cdr, method: Resolve}
            exp_annotations:
              summary: "cdr Resolve p99 latency 24.85ms (> 10 ms)"
              description: "The 99th percentile of cdr_request_duration_seconds for Resolve has been over the 10 ms target for 10 minutes."

  - name: CdrNoSafeManeuverRate
    interval: 1m
    input_series:
      # job hard: 10% NO_SAFE_MANEUVER -> fires.
      - series: 'cdr_resolutions_total{job="hard",instance="a",termination="TERMINATION_RESOLVED"}'
        values: '0+90x40'
      - series: 'cdr_resolutions_total{job="hard",instance="a",termination="TERMINATION_NO_SAFE_MANEUVER"}'
        values: '0+10x40'
      # job easy: 1% NO_SAFE_MANEUVER -> silent.
      - series: 'cdr_resolutions_total{job="easy",instance="b",termination="TERMINATION_RESOLVED"}'
        values: '0+98x40'
      - series: 'cdr_resolutions_total{job="easy",instance="b",termination="TERMINATION_LIMIT_REACHED"}'
        values: '0+1x40'
      - series: 'cdr_resolutions_total{job="easy",instance="b",termination="TERMINATION_NO_SAFE_MANEUVER"}'
        values: '0+1x40'
    alert_rule_test:
      - eval_time: 8m
        alertname: CdrNoSafeManeuverRate
        exp_alerts: []
      - eval_time: 30m
        alertname: CdrNoSafeManeuverRate
        exp_alerts:
          - exp_labels: {alertname: CdrNoSafeManeuverRate, severity: warning, job: hard}
            exp_annotations:
              summary: "10% of cdr resolutions found no safe maneuver (> 5%)"
              description: "More than 5% of resolutions ended TERMINATION_NO_SAFE_MANEUVER for 10 minutes: check the traffic picture or the encounter parameters."

  - name: CdrQueueShedding
    interval: 1m
    input_series:
      # instance full: 3 rejections a minute -> fires.
      - series: 'cdr_requests_total{job="cdr",instance="full",method="Resolve",code="RESOURCE_EXHAUSTED"}'
        values: '0+3x20'
      # instance ok: some rejections long ago, none since -> silent.
      - series: 'cdr_requests_total{job="cdr",instance="ok",method="Resolve",code="RESOURCE_EXHAUSTED"}'
        values: '5x20'
    alert_rule_test:
      - eval_time: 3m
        alertname: CdrQueueShedding
        exp_alerts: []
      - eval_time: 12m
        alertname: CdrQueueShedding
        exp_alerts:
          - exp_labels: {alertname: CdrQueueShedding, severity: critical, job: cdr, instance: full}
            exp_annotations:
              summary: "cdr full is rejecting requests: worker queue full"
              description: "full answered RESOURCE_EXHAUSTED at 50m/s for 5 minutes: add replicas (HPA) or workers."

  - name: CdrQueueSaturated
    interval: 1m
    input_series:
      # instance busy: 10 waiting on 2 workers -> fires.
      - series: 'cdr_queue_depth{job="cdr",instance="busy"}'
        values: '10x30'
      - series: 'cdr_workers{job="cdr",instance="busy"}'
        values: '2x30'
      # instance idle: 1 waiting on 2 workers -> silent.
      - series: 'cdr_queue_depth{job="cdr",instance="idle"}'
        values: '1x30'
      - series: 'cdr_workers{job="cdr",instance="idle"}'
        values: '2x30'
    alert_rule_test:
      - eval_time: 5m
        alertname: CdrQueueSaturated
        exp_alerts: []
      - eval_time: 20m
        alertname: CdrQueueSaturated
        exp_alerts:
          - exp_labels: {alertname: CdrQueueSaturated, severity: warning, job: cdr, instance: busy}
            exp_annotations:
              summary: "cdr busy queue depth 10 exceeds its worker count"
              description: "The worker queue of busy held more requests than workers on average for 10 minutes; requests wait (see cdr_queue_wait_seconds)."

  - name: CdrQueueWaitHigh
    interval: 1m
    input_series:
      # instance slow: every wait between 1 and 10 ms -> p99 ~9.9 ms, fires.
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="slow",le="0.001"}'
        values: '0x30'
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="slow",le="0.01"}'
        values: '0+20x30'
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="slow",le="+Inf"}'
        values: '0+20x30'
      # instance fast: every wait under 1 ms -> silent.
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="fast",le="0.001"}'
        values: '0+20x30'
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="fast",le="0.01"}'
        values: '0+20x30'
      - series: 'cdr_queue_wait_seconds_bucket{job="cdr",instance="fast",le="+Inf"}'
        values: '0+20x30'
    alert_rule_test:
      - eval_time: 5m
        alertname: CdrQueueWaitHigh
        exp_alerts: []
      - eval_time: 20m
        alertname: CdrQueueWaitHigh
        exp_alerts:
          - exp_labels: {alertname: CdrQueueWaitHigh, severity: warning, job: cdr, instance: slow}
            exp_annotations:
              summary: "cdr slow p99 queue wait 9.91ms (> 5 ms)"
              description: "Requests on slow wait more than 5 ms for a worker at p99."
