#!/usr/bin/python3
"""A real Prometheus (Debian's) scraping a real cdr-server, both on 127.0.0.1.

  prometheus_check.py SRC SERVER PROMETHEUS

The Prometheus config is deploy/prometheus/prometheus.yml with its targets
pointed here (1 s scrapes and rule evaluations) plus the annotation route of
deploy/prometheus/prometheus-k8s.yml: its relabelling applied to static
targets carrying the labels and annotations of the pod template in
deploy/k8s/base/deployment.yaml, as Kubernetes pod discovery would give them
(Debian's Prometheus is built without Kubernetes discovery). Each route has a
live target (the server) and a dead one (a closed port).

After a known set of calls, Prometheus' HTTP API must return:
  - the call counts by method and code, and every cdr_* series of the server's
    own /metrics (counters, gauges, every histogram bucket, _sum, _count) with
    the server's values;
  - a non-empty result for every query of the Grafana dashboard (its
    variables set to the live instance) and for its variables' label queries;
  - every alert rule evaluated, none with an error;
  - CdrDown active (pending: `for` is 1 min) for exactly the two dead
    targets, one per route.

Run with /usr/bin/python3 (Debian's, which has python3-yaml).
"""
import copy
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from deploy_check import done, fail, start_server  # noqa: E402

TIMEOUT_S = 30  # for each state waited on


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def reserved_dead_port():
    """A port that refuses connections for as long as the returned socket
    lives: bound, never listening, so no other process can take it."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    return s, s.getsockname()[1]


def http(url, data=None, timeout=15):
    """(status, body) of a GET, or a POST when data is given; never raises on 4xx/5xx."""
    req = urllib.request.Request(url, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def wait_for(what, probe):
    """probe() until it returns a true value; fails after TIMEOUT_S."""
    deadline = time.monotonic() + TIMEOUT_S
    last = None
    while time.monotonic() < deadline:
        last = probe()
        if last:
            return last
        time.sleep(0.2)
    fail(f"timed out waiting for {what}")
    return None


def meta_name(key):
    return re.sub(r"[^a-zA-Z0-9_]", "_", key)


def pod_targets(src, live_port, dead_port):
    """Static targets as Kubernetes pod discovery would give them for two pods
    of the Deployment: its labels and annotations, the live pod's metrics
    annotation pointing at the server, the dead pod's at a closed port."""
    with open(os.path.join(src, "deploy/k8s/base/deployment.yaml")) as f:
        tmpl = yaml.safe_load(f)["spec"]["template"]["metadata"]
    groups = []
    for pod, port in (("cdr-5d9c7-live", live_port), ("cdr-5d9c7-dead", dead_port)):
        labels = {"__meta_kubernetes_namespace": "default",
                  "__meta_kubernetes_pod_name": pod,
                  "__meta_kubernetes_pod_ip": "127.0.0.1",
                  "__meta_kubernetes_pod_phase": "Running"}
        for k, v in tmpl.get("labels", {}).items():
            labels["__meta_kubernetes_pod_label_" + meta_name(k)] = v
        for k, v in tmpl.get("annotations", {}).items():
            labels["__meta_kubernetes_pod_annotation_" + meta_name(k)] = v
        if labels.get("__meta_kubernetes_pod_annotation_prometheus_io_scrape") != "true":
            fail("deployment.yaml: the pod template is not annotated prometheus.io/scrape: \"true\"")
        labels["__meta_kubernetes_pod_annotation_prometheus_io_port"] = str(port)
        # Discovery's address: the pod IP and its first container port.
        groups.append({"targets": ["127.0.0.1:50051"], "labels": labels})
    return groups


def prometheus_config(src, tmp, metrics_port, dead_port, dead_pod_port, prom_port):
    with open(os.path.join(src, "deploy/prometheus/prometheus.yml")) as f:
        cfg = yaml.safe_load(f)
    with open(os.path.join(src, "deploy/prometheus/prometheus-k8s.yml")) as f:
        k8s = yaml.safe_load(f)
    cfg["global"]["scrape_interval"] = "1s"
    cfg["global"]["evaluation_interval"] = "1s"
    cfg["rule_files"] = [os.path.join(src, "deploy/prometheus", r) for r in cfg["rule_files"]]
    jobs = {j["job_name"]: j for j in cfg["scrape_configs"]}
    if "cdr" not in jobs:
        fail("prometheus.yml has no job cdr")
        done("prometheus")
    cdr = jobs["cdr"]
    cdr["scrape_interval"] = "1s"
    labels = cdr["static_configs"][0].get("labels", {})
    cdr["static_configs"] = [{"targets": [f"127.0.0.1:{metrics_port}", f"127.0.0.1:{dead_port}"],
                              "labels": labels}]
    if "prometheus" in jobs:
        jobs["prometheus"]["static_configs"] = [{"targets": [f"127.0.0.1:{prom_port}"]}]
    for job in k8s["scrape_configs"]:
        job = copy.deepcopy(job)
        if "kubernetes_sd_configs" not in job:
            fail(f"prometheus-k8s.yml: job {job['job_name']} does not discover pods")
            continue
        del job["kubernetes_sd_configs"]
        job["static_configs"] = pod_targets(src, metrics_port, dead_pod_port)
        job["scrape_interval"] = "1s"
        cfg["scrape_configs"].append(job)
    path = os.path.join(tmp, "prometheus.yml")
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f, sort_keys=False)
    return path


def calls(src, rest):
    """The known calls, over REST. Returns {(method, code): count}."""
    paper = os.path.join(src, "clients/scenarios/paper")

    def body(name):
        with open(os.path.join(paper, name + ".json"), "rb") as f:
            return f.read()

    made = {}

    def call(path, data, want_status, method, code):
        status, answer = http(f"http://127.0.0.1:{rest}{path}", data)
        if status != want_status:
            fail(f"POST {path}: HTTP {status}, want {want_status}: {answer[:200]!r}")
        made[(method, code)] = made.get((method, code), 0) + 1

    for name in ("h1-1", "h1-2", "h2-1", "h2-2", "v-1", "unavoidable"):
        call("/v1/resolve?timeout=20", body(name), 200, "Resolve", "OK")
    for name in ("h1-2", "v-2"):
        call("/v1/detect?timeout=20", body(name), 200, "Detect", "OK")
    # A server-side code for the error-ratio panel: a deadline that expires
    # (cslva over the unavoidable encounter with N = 11 searches for seconds).
    hard = json.loads(body("unavoidable"))
    hard["encounter"]["horizonSteps"] = 11
    hard["options"]["algorithm"] = "ALGORITHM_CSLVA"
    call("/v1/resolve?timeout=0.05", json.dumps(hard).encode(), 504, "Resolve", "DEADLINE_EXCEEDED")
    # Two refusals before the dispatcher, for the refusals panel.
    call("/v1/resolve", b"{not json", 400, "Resolve", "INVALID_ARGUMENT")
    status, _ = http(f"http://127.0.0.1:{rest}/nowhere")
    if status != 404:
        fail(f"GET /nowhere: HTTP {status}, want 404")
    made[("http", "NOT_FOUND")] = 1  # a refusal with no RPC is method "http"
    return made


def parse_scrape(text):
    """{(name, frozenset(labels)): value} of every cdr_* sample."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"^(cdr_[a-zA-Z0-9_]+)(?:\{(.*)\})?\s+(\S+)$", line)
        if m:
            labels = frozenset(re.findall(r'([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)"',
                                          m.group(2) or ""))
            out[(m.group(1), labels)] = float(m.group(3))
    return out


class Prom:
    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"

    def api(self, path, **params):
        url = f"{self.base}/api/v1/{path}"
        if params:
            url += "?" + urllib.parse.urlencode(params, doseq=True)
        status, body = http(url)
        doc = json.loads(body)
        if status != 200 or doc.get("status") != "success":
            raise RuntimeError(f"{path} {params}: HTTP {status}: {doc.get('error')}")
        return doc["data"]

    def query(self, expr):
        return self.api("query", query=expr)["result"]


def check(src, server, prometheus):
    with open(os.path.join(src, "deploy/grafana/dashboards/cdr.json")) as f:
        dash = json.load(f)
    tmp = tempfile.mkdtemp(prefix="cdr_prometheus_")
    proc, ports = start_server(server, "--workers", "2")
    if not ports:
        done("prometheus")
    prom_proc = None
    try:
        # (dead, dead_pod: held until the check ends, so the ports stay dead)
        (dead, dead_port), (dead_pod, dead_pod_port) = reserved_dead_port(), reserved_dead_port()
        prom_port = free_port()
        cfg = prometheus_config(src, tmp, ports["metrics"], dead_port, dead_pod_port, prom_port)
        t0 = time.monotonic()
        prom_log = open(os.path.join(tmp, "prometheus.log"), "w+")
        prom_proc = subprocess.Popen(
            [prometheus, f"--config.file={cfg}", f"--storage.tsdb.path={tmp}/data",
             f"--web.listen-address=127.0.0.1:{prom_port}", "--log.level=warn"],
            stdout=prom_log, stderr=subprocess.STDOUT)
        prom = Prom(prom_port)

        def ready():
            if prom_proc.poll() is not None:
                return "exited"
            try:
                return http(f"{prom.base}/-/ready", timeout=2)[0] == 200
            except OSError:
                return False
        if wait_for("Prometheus to be ready", ready) != True:  # noqa: E712
            prom_log.seek(0)
            fail("Prometheus did not start: " + prom_log.read()[-2000:])
            done("prometheus")
        print(f"  prometheus ready after {time.monotonic() - t0:.1f} s")

        made = calls(src, ports["rest"])
        live = f"127.0.0.1:{ports['metrics']}"
        sel = f'job="cdr",instance="{live}"'

        # The server's own /metrics once nothing is in flight (a call past
        # its deadline may still be stopping its search when answered).
        def quiet():
            status, text = http(f"http://127.0.0.1:{ports['metrics']}/metrics")
            own = parse_scrape(text.decode())
            idle = all(own.get((g, frozenset())) == 0
                       for g in ("cdr_inflight_requests", "cdr_queue_depth"))
            return own if status == 200 and idle else None
        own = wait_for("the server to be idle", quiet) or {}

        # Prometheus' latest samples: every cdr_* series of that scrape, same value.
        def differences():
            got = {}
            for r in prom.query(f'{{__name__=~"cdr_.+",{sel}}}'):
                m = dict(r["metric"])
                name = m.pop("__name__")
                for k in ("job", "instance", "service"):
                    m.pop(k, None)
                got[(name, frozenset(m.items()))] = float(r["value"][1])
            return [f"{n}{dict(l)}: Prometheus {got.get((n, l))}, server {v}"
                    for (n, l), v in sorted(own.items()) if got.get((n, l)) != v]
        if wait_for("Prometheus to have the server's values", lambda: not differences()):
            print(f"  {len(own)} cdr_* series as on the server's /metrics "
                  f"(counters, gauges, histograms bucket by bucket)")
        else:
            for d in differences():
                fail(d)

        # The known calls, by method and code.
        for (method, code), n in sorted(made.items()):
            got = prom.query(f'cdr_requests_total{{{sel},method="{method}",code="{code}"}}')
            value = float(got[0]["value"][1]) if got else None
            if value != n:
                fail(f"cdr_requests_total {method} {code}: Prometheus has {value}, made {n}")
            else:
                print(f"  cdr_requests_total{{method={method},code={code}}} = {n}")
        for reason in ("bad_json", "not_found"):
            got = prom.query(f'cdr_http_refusals_total{{{sel},reason="{reason}"}}')
            if not got or float(got[0]["value"][1]) != 1:
                fail(f"cdr_http_refusals_total {reason}: Prometheus has {got}, made 1")
        names = sorted({n for n, _ in own})
        for histogram in ("cdr_request_duration_seconds", "cdr_queue_wait_seconds",
                          "cdr_search_depth", "cdr_pc_checks"):
            if f"{histogram}_bucket" not in names:
                fail(f"the server's scrape has no {histogram}_bucket")

        # The dashboard's queries and variables.
        def substitute(expr):
            return (expr.replace("$__rate_interval", "1m").replace("$__interval", "1s")
                    .replace("$job", "cdr").replace("$instance", live))
        exprs = [(p["title"], t["expr"]) for p in dash["panels"] for t in p.get("targets", [])]
        for title, expr in exprs:
            q = substitute(expr)
            got = wait_for(f"panel {title!r}: {q}", lambda: prom.query(q))
            if got:
                print(f"  panel {title!r}: {len(got)} series")
        for var in dash.get("templating", {}).get("list", []):
            m = re.match(r"label_values\((.*),\s*(\w+)\)$", var.get("definition", ""))
            if not m:
                continue
            values = prom.api(f"label/{m.group(2)}/values", **{"match[]": substitute(m.group(1))})
            want = {"job": "cdr", "instance": live}.get(m.group(2))
            if want not in values:
                fail(f"variable {var['name']}: {values} lacks {want}")
            else:
                print(f"  variable {var['name']}: {values}")

        # The annotation route scrapes the live pod like the static job.
        pod_sel = 'job="kubernetes-pods",app_kubernetes_io_name="cdr"'
        got = wait_for("the annotation route's live target",
                       lambda: prom.query(f'cdr_build_info{{{pod_sel},pod="cdr-5d9c7-live"}}'))
        if got:
            m = got[0]["metric"]
            if m.get("instance") != live or m.get("namespace") != "default":
                fail(f"annotation route: labels {m}")
            print(f"  annotation route: cdr_build_info{{instance={m['instance']},pod={m['pod']}}}")

        # Alert rules: every one evaluated, none with an error.
        def evaluated():
            rules = [r for g in prom.api("rules")["groups"] for r in g["rules"]]
            if rules and all(not r.get("lastEvaluation", "").startswith("0001") for r in rules):
                return rules
            return None
        rules = wait_for("every alert rule to be evaluated", evaluated) or []
        for r in rules:
            if r.get("health") != "ok" or r.get("lastError"):
                fail(f"rule {r['name']}: health {r.get('health')}: {r.get('lastError')}")
        print(f"  {len(rules)} rules evaluated, health: "
              f"{sorted({r.get('health') for r in rules})}")

        # CdrDown: active for the two dead targets, one per route, and no other.
        want = {("cdr", f"127.0.0.1:{dead_port}"), ("kubernetes-pods", f"127.0.0.1:{dead_pod_port}")}

        def down():
            alerts = [a for a in prom.api("alerts")["alerts"] if a["labels"]["alertname"] == "CdrDown"]
            got = {(a["labels"].get("job"), a["labels"].get("instance")) for a in alerts}
            return alerts if got == want else None
        alerts = wait_for(f"CdrDown on {sorted(want)} only", down)
        for a in alerts or []:
            print(f"  CdrDown {a['state']}: job={a['labels']['job']} instance={a['labels']['instance']}")
        print(f"  checked {time.monotonic() - t0:.1f} s after Prometheus started")
    finally:
        if prom_proc is not None:
            prom_proc.send_signal(signal.SIGTERM)
            try:
                prom_proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                prom_proc.kill()
                prom_proc.wait()
        proc.kill()
        proc.wait()
    if not os.environ.get("CDR_KEEP_TMP"):
        shutil.rmtree(tmp, ignore_errors=True)
    done("prometheus")


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    check(os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3])


if __name__ == "__main__":
    main()
