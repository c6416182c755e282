#!/usr/bin/env bash
# CI stage "buf": installs the pinned buf (tools/buf/package-lock.json, from the
# npm registry) and runs scripts/check-proto.sh (lint, breaking against the
# frozen v1 image, and the breaking check's self-test).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v npm >/dev/null; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends nodejs npm
fi
npm ci --ignore-scripts --no-audit --no-fund --prefix tools/buf
scripts/check-proto.sh tools/buf/node_modules/.bin/buf
