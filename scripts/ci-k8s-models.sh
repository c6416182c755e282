#!/usr/bin/env bash
# CI stage "k8s-schemas": installs the pinned Kubernetes API schemas
# (tools/k8s-models/package-lock.json, from the npm registry) and runs
# tests/deploy/k8s_check.py: deploy/k8s and its prometheus-operator overlay
# rendered with `kubectl kustomize`, every object validated against the
# schemas. The ctest case Deploy.KubernetesManifestsValidate runs the same check
# and is reported skipped until the schemas are installed.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v npm >/dev/null; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends nodejs npm
fi
npm ci --ignore-scripts --no-audit --no-fund --prefix tools/k8s-models
# Exit 77: no kubectl 1.21+ on PATH (Debian 12's own kubernetes-client is
# kubectl 1.20, whose kustomize has no components); say so and go on.
rc=0
/usr/bin/python3 tests/deploy/k8s_check.py . || rc=$?
if [ "$rc" -eq 77 ]; then
  echo "k8s-schemas: skipped, see above"
  exit 0
fi
exit "$rc"
