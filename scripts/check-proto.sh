#!/usr/bin/env bash
# The wire schema's checks: buf lint (STANDARD rules, buf.yaml) and buf breaking
# against the frozen v1 image (proto/cdr/v1/frozen/cdr-v1.binpb), so every change
# to proto/ is additive. Then a self-test of the breaking check: a copy of the
# schema with one field renumbered must fail it.
# Usage: scripts/check-proto.sh [BUF]   (default: the pinned tools/buf, installed
# with `npm ci --ignore-scripts --prefix tools/buf`; scripts/ci-buf.sh does both)
set -euo pipefail
cd "$(dirname "$0")/.."
buf=${1:-tools/buf/node_modules/.bin/buf}
frozen=proto/cdr/v1/frozen/cdr-v1.binpb
if [ ! -x "$buf" ] && ! command -v "$buf" >/dev/null; then
  echo "check-proto: $buf not found (npm ci --ignore-scripts --prefix tools/buf)" >&2
  exit 2
fi
echo "buf $("$buf" --version)"
"$buf" lint
echo "buf lint: ok"
"$buf" breaking --against "$frozen"
echo "buf breaking against $frozen: ok"

# Self-test: Kinematics.x_m renumbered 1 -> 99 is a wire break buf must report.
tmp=$(mktemp -d /tmp/cdr_check_proto_XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cp -r buf.yaml proto "$tmp/"
sed -i '0,/^  double x_m = 1; /s//  double x_m = 99;/' "$tmp/proto/cdr/v1/cdr.proto"
if cmp -s proto/cdr/v1/cdr.proto "$tmp/proto/cdr/v1/cdr.proto"; then
  echo "check-proto: self-test edit did not apply (Kinematics.x_m moved?)" >&2
  exit 1
fi
if (cd "$tmp" && "$OLDPWD/$buf" breaking --against "$OLDPWD/$frozen" >"$tmp/out" 2>&1); then
  echo "check-proto: buf breaking accepted a renumbered field" >&2
  exit 1
fi
grep -q 'x_m' "$tmp/out" || { cat "$tmp/out" >&2; exit 1; }
echo "buf breaking self-test: a renumbered field fails ($(head -1 "$tmp/out"))"
