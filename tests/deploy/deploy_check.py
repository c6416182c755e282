#!/usr/bin/python3
"""CI checks of deploy/ that can run without Docker or a cluster.

  deploy_check.py yaml SRC                 every YAML file under deploy/ parses;
                                           k8s / compose / provisioning sanity
  deploy_check.py dockerfile SRC BIN...    runtime stage installs a package for
                                           every NEEDED library of BIN...; build
                                           stage matches scripts/bootstrap.sh
  deploy_check.py scrape SRC SERVER        start SERVER, one REST resolve, scrape
                                           /metrics: every metric the dashboard and
                                           the alert rules query exists; the
                                           Dockerfile HEALTHCHECK passes against
                                           its health port

Run with /usr/bin/python3 (Debian's, which has python3-yaml).
"""
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

import yaml

failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL: " + msg)


def done(what):
    if failures:
        print(f"{what}: {len(failures)} failure(s)")
        sys.exit(1)
    print(f"{what}: OK")
    sys.exit(0)


# ---------------------------------------------------------------- yaml

def check_yaml(src):
    deploy = os.path.join(src, "deploy")
    docs_by_file = {}
    for root, _, files in os.walk(deploy):
        for name in sorted(files):
            if not name.endswith((".yml", ".yaml")):
                continue
            path = os.path.join(root, name)
            rel = os.path.relpath(path, src)
            try:
                with open(path) as f:
                    docs = [d for d in yaml.safe_load_all(f) if d is not None]
            except yaml.YAMLError as e:
                fail(f"{rel}: not well-formed YAML: {e}")
                continue
            if not docs:
                fail(f"{rel}: empty")
            docs_by_file[rel] = docs
            print(f"  {rel}: {len(docs)} document(s)")
    if len(docs_by_file) < 10:
        fail(f"only {len(docs_by_file)} YAML files under deploy/")

    # Kubernetes manifests: apiVersion, kind, metadata.name.
    k8s = {}
    for rel, docs in docs_by_file.items():
        if not rel.startswith("deploy/k8s/"):
            continue
        for d in docs:
            if d.get("kind") in ("Kustomization", "Component"):
                here = os.path.join(src, os.path.dirname(rel))
                for r in d.get("resources", []) + d.get("components", []):
                    if not os.path.exists(os.path.join(here, r)):
                        fail(f"{rel}: {r} does not exist")
                continue
            for key in ("apiVersion", "kind"):
                if key not in d:
                    fail(f"{rel}: document without {key}")
            if not d.get("metadata", {}).get("name"):
                fail(f"{rel}: {d.get('kind')} without metadata.name")
            k8s.setdefault(d.get("kind"), []).append(d)
    # What `kubectl apply -k deploy/k8s` applies: built-in kinds only (no
    # Prometheus Operator CRDs), so it works on any cluster.
    for path in kustomize_files(os.path.join(src, "deploy/k8s")):
        with open(path) as f:
            for d in yaml.safe_load_all(f):
                if d and "monitoring.coreos.com" in d.get("apiVersion", ""):
                    fail(f"deploy/k8s applies {d['kind']} ({os.path.relpath(path, src)}), "
                         "which needs the Prometheus Operator")
    want = {"Deployment": "apps/v1", "Service": "v1",
            "HorizontalPodAutoscaler": "autoscaling/v2",
            "PodDisruptionBudget": "policy/v1",
            "ServiceMonitor": "monitoring.coreos.com/v1"}
    for kind, api in want.items():
        if kind not in k8s:
            fail(f"deploy/k8s: no {kind}")
        for d in k8s.get(kind, []):
            if d["apiVersion"] != api:
                fail(f"{kind} {d['metadata']['name']}: apiVersion {d['apiVersion']}, want {api}")
    services = k8s.get("Service", [])
    if not any(s["spec"].get("clusterIP") == "None" for s in services):
        fail("no headless Service (clusterIP: None)")
    if not any(s["spec"].get("clusterIP") != "None" for s in services):
        fail("no ClusterIP Service")
    for dep in k8s.get("Deployment", []):
        pod = dep["spec"]["template"]["spec"]
        labels = dep["spec"]["template"]["metadata"]["labels"]
        for k, v in dep["spec"]["selector"]["matchLabels"].items():
            if labels.get(k) != v:
                fail(f"Deployment selector {k}={v} does not match the pod labels")
        for s in services:
            for k, v in s["spec"]["selector"].items():
                if labels.get(k) != v:
                    fail(f"Service {s['metadata']['name']} selector {k}={v} matches no pod")
        c = pod["containers"][0]
        env = {e["name"]: e.get("value") for e in c.get("env", [])}
        if env.get("CDR_HOST") != "0.0.0.0":
            fail("Deployment: CDR_HOST is not 0.0.0.0")
        grace = int(env.get("CDR_GRACE_PERIOD_S") or 10)
        pre_stop = 0
        cmd = c.get("lifecycle", {}).get("preStop", {}).get("exec", {}).get("command", [])
        if cmd[:1] == ["sleep"]:
            pre_stop = int(cmd[1])
        tgps = pod.get("terminationGracePeriodSeconds", 30)
        if tgps <= grace + pre_stop:
            fail(f"terminationGracePeriodSeconds {tgps} leaves no margin over preStop {pre_stop} + grace {grace}")
        ports = {p["name"]: p["containerPort"] for p in c["ports"]}
        # HTTP probes on the plaintext health port (gRPC probes cannot speak TLS).
        if str(ports.get("health")) != env.get("CDR_HEALTH_PORT"):
            fail(f"Deployment: container port health {ports.get('health')} is not CDR_HEALTH_PORT")
        for probe, path in (("readinessProbe", "/readyz"), ("livenessProbe", "/healthz")):
            g = c.get(probe, {}).get("httpGet")
            if not g:
                fail(f"Deployment: {probe} is not an httpGet probe")
            elif g.get("port") not in ("health", ports.get("health")) or g.get("path") != path:
                fail(f"Deployment: {probe} is not GET {path} on the health port: {g}")
        for r in ("requests", "limits"):
            if not c.get("resources", {}).get(r, {}).get("cpu"):
                fail(f"Deployment: no resources.{r}.cpu (the HPA needs requests)")
        ann = dep["spec"]["template"]["metadata"].get("annotations", {})
        if ann.get("prometheus.io/port") != str(ports.get("metrics")):
            fail("Deployment: prometheus.io/port is not the metrics port")
    for sm in k8s.get("ServiceMonitor", []):
        sel = sm["spec"]["selector"]["matchLabels"]
        matched = [s for s in services
                   if all(s["metadata"].get("labels", {}).get(k) == v for k, v in sel.items())]
        if len(matched) != 1:
            fail(f"ServiceMonitor selects {len(matched)} Services, want exactly 1")
        for ep in sm["spec"]["endpoints"]:
            for s in matched:
                if ep["port"] not in [p["name"] for p in s["spec"]["ports"]]:
                    fail(f"ServiceMonitor port {ep['port']} not on Service {s['metadata']['name']}")

    # docker-compose: the files it mounts or builds from exist.
    compose = docs_by_file.get("deploy/docker-compose.yml", [{}])[0]
    for name in ("cdr", "prometheus", "grafana"):
        if name not in compose.get("services", {}):
            fail(f"docker-compose.yml: no service {name}")
    for name, svc in compose.get("services", {}).items():
        for v in svc.get("volumes", []):
            host = v.split(":")[0]
            if not os.path.exists(os.path.join(deploy, host)):
                fail(f"docker-compose.yml: {name} mounts missing {host}")
        b = svc.get("build")
        if b and not os.path.exists(os.path.join(deploy, b["context"], b["dockerfile"])):
            fail(f"docker-compose.yml: {name} builds from a missing Dockerfile")

    # Grafana: the dashboards' datasource uid is the provisioned one.
    ds = docs_by_file.get("deploy/grafana/provisioning/datasources/prometheus.yml", [{}])[0]
    uids = {d.get("uid") for d in ds.get("datasources", [])}
    with open(os.path.join(deploy, "grafana/dashboards/cdr.json")) as f:
        dash = json.load(f)
    for p in dash["panels"]:
        for t in p.get("targets", []):
            uid = t.get("datasource", p.get("datasource", {})).get("uid")
            if uid not in uids:
                fail(f"dashboard panel {p['title']!r}: datasource uid {uid} is not provisioned {uids}")
    done("yaml")


def kustomize_files(folder):
    """The manifest files a kustomization folder applies, following its
    resources and components into other folders."""
    with open(os.path.join(folder, "kustomization.yaml")) as f:
        k = yaml.safe_load(f)
    out = []
    for r in k.get("resources", []) + k.get("components", []):
        path = os.path.join(folder, r)
        out += kustomize_files(path) if os.path.isdir(path) else [path]
    return out


# ---------------------------------------------------------------- dockerfile

def dockerfile_stages(src):
    with open(os.path.join(src, "deploy/Dockerfile")) as f:
        text = f.read().replace("\\\n", " ")
    stages = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        word, _, rest = line.partition(" ")
        if word.upper() == "FROM":
            stages.append({"from": rest.split()[0], "lines": []})
        elif stages:
            stages[-1]["lines"].append((word.upper(), rest.strip()))
    return stages


def apt_packages(lines):
    pkgs = []
    for word, rest in lines:
        if word != "RUN":
            continue
        for cmd in re.split(r"&&|;", rest):
            toks = shlex.split(cmd)
            if "apt-get" in toks and "install" in toks:
                pkgs += [t for t in toks[toks.index("install") + 1:] if not t.startswith("-")]
    return pkgs


def soname_packages(sonames):
    """soname -> Debian package, from one `dpkg -S` over every candidate path."""
    cands = {}
    for soname in sonames:
        for d in ("/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu", "/lib64", "/usr/lib"):
            path = os.path.join(d, soname)
            if os.path.exists(path):
                real = os.path.realpath(path)
                # usrmerge: dpkg knows a file under /lib or /usr/lib, not both.
                for c in (path, real, real.replace("/usr/lib/", "/lib/", 1),
                          real.replace("/lib/", "/usr/lib/", 1)):
                    cands.setdefault(c, soname)
    owner = {}
    if cands:
        out = subprocess.run(["dpkg", "-S", *sorted(cands)], capture_output=True, text=True).stdout
        for line in out.splitlines():
            pkgs, _, path = line.partition(": ")
            if path.strip() in cands:
                owner.setdefault(cands[path.strip()], pkgs.split(",")[0].split(":")[0].strip())
    return owner


# In every Debian image (dependencies of essential packages).
BASE_IMAGE_PACKAGES = {"libc6", "libgcc-s1"}
# Packages only the tests (or the Python client, which the image does not ship) need.
TEST_ONLY = {"libgtest-dev", "libgmock-dev", "prometheus", "python3-yaml",
             "python3-grpcio", "python3-protobuf", "openssl", "libcurl4-openssl-dev", "curl",
             # the Python client's pip-install test; rsvg-convert for --png (not in the image)
             "python3-venv", "python3-setuptools", "python3-wheel", "librsvg2-bin",
             "clang-format"}  # scripts/format.sh --check (a CI stage, not the image)


def check_dockerfile(src, binaries):
    stages = dockerfile_stages(src)
    if len(stages) < 2:
        fail("Dockerfile is not multi-stage")
        done("dockerfile")
    build, run = stages[0], stages[-1]
    if build["from"] != "debian:bookworm":
        fail(f"build stage FROM {build['from']}, want debian:bookworm")
    if run["from"] != "debian:bookworm-slim":
        fail(f"runtime stage FROM {run['from']}, want debian:bookworm-slim")

    # Build stage = bootstrap.sh's packages minus the test-only ones.
    with open(os.path.join(src, "scripts/bootstrap.sh")) as f:
        m = re.search(r"packages=\((.*?)\)", re.sub(r"#[^\n]*", "", f.read()), re.S)
    boot = set(m.group(1).split())
    built = set(apt_packages(build["lines"]))
    if built - boot:
        fail(f"build stage installs packages bootstrap.sh does not: {sorted(built - boot)}")
    if boot - TEST_ONLY - built:
        fail(f"build stage misses bootstrap.sh packages: {sorted(boot - TEST_ONLY - built)}")

    runtime = set(apt_packages(run["lines"]))
    if any(p.endswith("-dev") for p in runtime):
        fail(f"runtime stage installs -dev packages: {sorted(p for p in runtime if p.endswith('-dev'))}")
    for binary in binaries:
        out = subprocess.run(["objdump", "-p", binary], capture_output=True, text=True, check=True).stdout
        needed = re.findall(r"^\s*NEEDED\s+(\S+)", out, re.M)
        owner = soname_packages(needed)
        for soname in needed:
            pkg = owner.get(soname)
            if pkg is None:
                fail(f"{os.path.basename(binary)}: NEEDED {soname}: no Debian package owns it")
            elif pkg not in runtime and pkg not in BASE_IMAGE_PACKAGES:
                fail(f"{os.path.basename(binary)}: NEEDED {soname} is in {pkg}, not installed by the runtime stage")
            else:
                print(f"  {os.path.basename(binary)}: {soname} -> {pkg}")

    words = {}
    for w, rest in run["lines"]:
        words.setdefault(w, []).append(rest)
    if not any("cdr-server" in c for c in words.get("ENTRYPOINT", [])):
        fail("runtime stage: ENTRYPOINT is not cdr-server")
    if not any(c.startswith(("10001", "cdr")) for c in words.get("USER", [])):
        fail("runtime stage: no non-root USER")
    exposed = set(" ".join(words.get("EXPOSE", [])).split())
    if exposed != {"50051", "8080", "8081", "9090"}:
        fail(f"runtime stage EXPOSE {sorted(exposed)}, want 50051 8080 8081 9090")
    if not any(re.search(r"CDR_HEALTH_PORT=8081", e) for e in words.get("ENV", [])):
        fail("runtime stage: no ENV CDR_HEALTH_PORT=8081 (the HEALTHCHECK's port)")
    if not any(re.search(r"CDR_HOST=0\.0\.0\.0", e) for e in words.get("ENV", [])):
        fail("runtime stage: no ENV CDR_HOST=0.0.0.0")
    if words.get("STOPSIGNAL") != ["SIGTERM"]:
        fail("runtime stage: STOPSIGNAL is not SIGTERM")
    if not words.get("HEALTHCHECK"):
        fail("runtime stage: no HEALTHCHECK")
    elif not any("CDR_HEALTH_PORT" in h for h in words["HEALTHCHECK"]):
        fail("runtime stage: HEALTHCHECK does not use the plaintext health port (CDR_HEALTH_PORT)")
    runs = " ".join(words.get("RUN", []))
    for clean in ("apt-get clean", "rm -rf /var/lib/apt/lists/*", "path-exclude /usr/share/doc/*"):
        if clean not in runs:
            fail(f"runtime stage: no `{clean}` (the image keeps what it does not need)")
    with open(os.path.join(src, ".dockerignore")) as f:
        if "build*/" not in f.read().split():
            fail(".dockerignore does not exclude build*/")
    done("dockerfile")


# ---------------------------------------------------------------- scrape

def start_server(server, *flags):
    """cdr-server on 127.0.0.1 with every port ephemeral (gRPC, REST, metrics,
    health), its output in a temporary log. Returns (process, {name: port}),
    or (None, {}) after a failure saying why."""
    tmp = tempfile.mkdtemp(prefix="cdr_deploy_")
    port_file = os.path.join(tmp, "ports")
    log = open(os.path.join(tmp, "log"), "w+")
    proc = subprocess.Popen([server, "--host", "127.0.0.1", "--grpc-port", "0", "--rest-port", "0",
                             "--metrics-port", "0", "--health-port", "0", *flags,
                             "--port-file", port_file],
                            stdout=log, stderr=subprocess.STDOUT)
    want = {"grpc", "rest", "metrics", "health"}
    deadline = time.time() + 10
    while time.time() < deadline and proc.poll() is None:
        if os.path.exists(port_file):
            with open(port_file) as f:
                text = f.read()
            ports = dict(line.split("=", 1) for line in text.splitlines() if "=" in line)
            if want <= ports.keys() and text.endswith("\n"):
                return proc, {k: int(v) for k, v in ports.items()}
        time.sleep(0.02)
    proc.kill()
    proc.wait()
    log.seek(0)
    fail("cdr-server wrote no complete port file: " + log.read())
    return None, {}


def healthcheck_cmd(src):
    for w, rest in dockerfile_stages(src)[-1]["lines"]:
        if w == "HEALTHCHECK":
            return json.loads(rest[rest.index("CMD") + 3:].strip())
    return None


def queried_metrics(exprs):
    names = set()
    for e in exprs:
        names.update(re.findall(r"\b(cdr_[a-zA-Z0-9_]+)", e))
    return names


def check_scrape(src, server):
    with open(os.path.join(src, "deploy/grafana/dashboards/cdr.json")) as f:
        dash = json.load(f)
    dash_exprs = [t["expr"] for p in dash["panels"] for t in p.get("targets", [])]
    dash_exprs += [v.get("definition", "") for v in dash.get("templating", {}).get("list", [])]
    with open(os.path.join(src, "deploy/prometheus/alerts.yml")) as f:
        rules = yaml.safe_load(f)
    alert_exprs = [r["expr"] for g in rules["groups"] for r in g["rules"]]

    proc, ports = start_server(server, "--workers", "1")
    if not ports:
        done("scrape")
    try:
        rest, metrics, health = ports["rest"], ports["metrics"], ports["health"]

        with open(os.path.join(src, "clients/scenarios/paper/h1-2.json"), "rb") as f:
            body = f.read()
        req = urllib.request.Request(f"http://127.0.0.1:{rest}/v1/resolve?timeout=10", data=body,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=15) as r:
            answer = json.load(r)
        print(f"  resolve: termination {answer.get('termination')}")
        # One refusal (404), so that cdr_http_refusals_total has a series.
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{rest}/nowhere", timeout=5)
            fail("GET /nowhere was not refused")
        except urllib.error.HTTPError as e:
            if e.code != 404:
                fail(f"GET /nowhere: {e.code}, want 404")
        with urllib.request.urlopen(f"http://127.0.0.1:{metrics}/metrics", timeout=5) as r:
            scrape = r.read().decode()

        present = set(re.findall(r"^([a-zA-Z_:][a-zA-Z0-9_:]*)(?:\{|\s)", scrape, re.M))
        print(f"  scrape: {len(present)} series names")
        for what, exprs in (("dashboard", dash_exprs), ("alerts.yml", alert_exprs)):
            names = queried_metrics(exprs)
            if not names:
                fail(f"{what}: queries no cdr_ metric")
            for n in sorted(names):
                if n in present:
                    print(f"  {what}: {n} ok")
                else:
                    fail(f"{what} queries {n}, not in a real /metrics scrape")
        # Every metric the server exports is on the dashboard (base names).
        base = {re.sub(r"_(bucket|sum|count)$", "", n) for n in present if n.startswith("cdr_")}
        shown = {re.sub(r"_(bucket|sum|count)$", "", n) for n in queried_metrics(dash_exprs)}
        for n in sorted(base - shown):
            fail(f"dashboard does not show {n}")

        # The Dockerfile's HEALTHCHECK, run as Docker would (exec form).
        cmd = healthcheck_cmd(src)
        if not cmd:
            fail("Dockerfile has no exec-form HEALTHCHECK CMD")
        else:
            env = dict(os.environ, CDR_HEALTH_PORT=str(health))
            r = subprocess.run(cmd, env=env, timeout=5, capture_output=True, text=True)
            if r.returncode != 0:
                fail(f"HEALTHCHECK fails against a live server: rc {r.returncode} {r.stderr}")
            else:
                print("  HEALTHCHECK: healthy against the live server")
    finally:
        proc.kill()
        proc.wait()
    if cmd:
        r = subprocess.run(cmd, env=dict(os.environ, CDR_HEALTH_PORT=str(health)), timeout=5,
                           capture_output=True, text=True)
        if r.returncode == 0:
            fail("HEALTHCHECK passes with the server gone")
        else:
            print("  HEALTHCHECK: unhealthy once the server is gone")
    done("scrape")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    mode, src = sys.argv[1], os.path.abspath(sys.argv[2])
    if mode == "yaml":
        check_yaml(src)
    elif mode == "dockerfile" and len(sys.argv) >= 4:
        check_dockerfile(src, sys.argv[3:])
    elif mode == "scrape" and len(sys.argv) == 4:
        check_scrape(src, sys.argv[3])
    else:
        print(__doc__)
        sys.exit(2)


if __name__ == "__main__":
    main()
