#!/usr/bin/python3
"""The Kubernetes manifests as a cluster would get them, checked offline.

  k8s_check.py SRC

Renders deploy/k8s (the base, for a cluster without the Prometheus Operator)
and deploy/k8s/overlays/prometheus-operator (the base plus the ServiceMonitor
component) with `kubectl kustomize`, and validates every rendered object
against the Kubernetes API schemas of the pinned kubernetes-models packages
(tools/k8s-models/validate.mjs, run by node). Checks that the base holds only
built-in kinds, that the overlay adds the ServiceMonitor and turns the pods'
prometheus.io/scrape annotation off (one scrape route, not two) and is
otherwise the base, that the probes use the plaintext health port, and that
the validator rejects a Deployment with wrong types (its self-test).

Exit 77 (ctest: skipped) when kubectl (with kustomize components, kubectl
1.21 or later) or the models (npm ci --ignore-scripts --prefix
tools/k8s-models) are not installed; scripts/ci-k8s-models.sh installs them.
Run with /usr/bin/python3 (Debian's, which has python3-yaml).
"""
import copy
import json
import os
import shutil
import subprocess
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from deploy_check import done, fail  # noqa: E402

BUILT_IN = {"v1", "apps/v1", "autoscaling/v2", "policy/v1"}


def skip(why):
    print(f"skipped: {why}")
    sys.exit(77)


def kubectl_minor(kubectl):
    r = subprocess.run([kubectl, "version", "--client", "-o", "json"], capture_output=True,
                       text=True, timeout=30)
    try:
        v = json.loads(r.stdout)["clientVersion"]
        return int(v["major"]), int(v["minor"].rstrip("+")), v.get("gitVersion")
    except (ValueError, KeyError):
        return 0, 0, r.stdout.strip() or r.stderr.strip()


def render(kubectl, path):
    r = subprocess.run([kubectl, "kustomize", path], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        fail(f"kubectl kustomize {path}: {r.stderr.strip()}")
        return []
    return [d for d in yaml.safe_load_all(r.stdout) if d is not None]


def validate(src, node, objects):
    """(exit code, output) of validate.mjs over objects."""
    r = subprocess.run([node, os.path.join(src, "tools/k8s-models/validate.mjs")],
                       input=json.dumps(objects), capture_output=True, text=True, timeout=60)
    return r.returncode, r.stdout + r.stderr


def key(obj):
    return (obj["apiVersion"], obj["kind"], obj["metadata"]["name"])


def check_probes(dep):
    """Probes on the plaintext health port, which works with TLS on."""
    c = dep["spec"]["template"]["spec"]["containers"][0]
    env = {e["name"]: e.get("value") for e in c.get("env", [])}
    ports = {p["name"]: p["containerPort"] for p in c["ports"]}
    if str(ports.get("health")) != env.get("CDR_HEALTH_PORT"):
        fail(f"rendered Deployment: health port {ports.get('health')} is not CDR_HEALTH_PORT "
             f"{env.get('CDR_HEALTH_PORT')}")
    for probe, path in (("readinessProbe", "/readyz"), ("livenessProbe", "/healthz")):
        p = c.get(probe, {})
        g = p.get("httpGet", {})
        if set(p) & {"grpc", "tcpSocket", "exec"} or g.get("path") != path \
                or g.get("port") not in ("health", ports.get("health")) \
                or g.get("scheme", "HTTP") != "HTTP":
            fail(f"rendered Deployment: {probe} is not plain GET {path} on the health port: {p}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    src = os.path.abspath(sys.argv[1])
    kubectl, node = shutil.which("kubectl"), shutil.which("node")
    if not kubectl:
        skip("kubectl not on PATH")
    major, minor, version = kubectl_minor(kubectl)
    if (major, minor) < (1, 21):
        skip(f"kubectl {version}: its kustomize has no components (kubectl 1.21 or later)")
    if not node or not os.path.isdir(os.path.join(src, "tools/k8s-models/node_modules/kubernetes-models")):
        skip("kubernetes-models not installed (npm ci --ignore-scripts --prefix tools/k8s-models)")
    print(f"  kubectl {version}, node {subprocess.run([node, '--version'], capture_output=True, text=True).stdout.strip()}")

    base = render(kubectl, os.path.join(src, "deploy/k8s"))
    operator = render(kubectl, os.path.join(src, "deploy/k8s/overlays/prometheus-operator"))
    if not base:
        done("k8s")

    # The base: built-in kinds only, so it applies without the operator's CRDs.
    kinds = sorted(f"{o['apiVersion']} {o['kind']}" for o in base)
    print(f"  deploy/k8s: {len(base)} objects: {', '.join(kinds)}")
    for o in base:
        if o["apiVersion"] not in BUILT_IN:
            fail(f"deploy/k8s renders {o['apiVersion']} {o['kind']}: not a built-in kind")
    want = {"Deployment", "Service", "HorizontalPodAutoscaler", "PodDisruptionBudget"}
    if {o["kind"] for o in base} != want:
        fail(f"deploy/k8s renders kinds {sorted({o['kind'] for o in base})}, want {sorted(want)}")

    # The overlay: the base + a ServiceMonitor, annotation scraping off.
    by_key = {key(o): o for o in operator}
    extra = [k for k in by_key if k not in {key(o) for o in base}]
    if [k[:2] for k in extra] != [("monitoring.coreos.com/v1", "ServiceMonitor")]:
        fail(f"the prometheus-operator overlay adds {extra}, want one ServiceMonitor")
    for o in base if operator else []:
        got = copy.deepcopy(by_key.get(key(o)))
        if o["kind"] == "Deployment" and got:
            ann = got["spec"]["template"]["metadata"].get("annotations", {})
            if ann.get("prometheus.io/scrape") != "false":
                fail(f"overlay Deployment: prometheus.io/scrape {ann.get('prometheus.io/scrape')!r}, "
                     "want \"false\" (the ServiceMonitor scrapes it)")
            ann["prometheus.io/scrape"] = "true"
        if got != o:
            fail(f"overlay changes {key(o)} beyond the scrape annotation")
    for o in base:
        if o["kind"] == "Deployment":
            check_probes(o)

    # Every rendered object against the API schemas.
    for name, objects in (("deploy/k8s", base), ("overlays/prometheus-operator", operator)):
        if not objects:
            continue
        rc, out = validate(src, node, objects)
        print("\n".join(f"  {name}: {line}" for line in out.strip().splitlines()))
        if rc != 0:
            fail(f"{name}: schema validation failed")

    # Self-test: wrong types in a Deployment must be reported.
    bad = copy.deepcopy(next(o for o in base if o["kind"] == "Deployment"))
    bad["spec"]["replicas"] = "two"
    bad["spec"]["template"]["spec"]["containers"][0]["ports"][0]["containerPort"] = "grpc"
    rc, out = validate(src, node, [bad])
    if rc == 0 or "/spec/replicas" not in out or "containerPort" not in out:
        fail(f"the validator accepted a Deployment with replicas \"two\" and containerPort \"grpc\": {out}")
    else:
        print("  self-test: a Deployment with replicas \"two\" and containerPort \"grpc\" is rejected")
    done("k8s")


if __name__ == "__main__":
    main()
