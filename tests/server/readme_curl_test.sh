#!/usr/bin/env bash
# Runs the README's curl example as written (only the port changes: the test
# server listens on an ephemeral port) against a real cdr-server.
# Usage: readme_curl_test.sh CDR_SERVER SOURCE_DIR
set -euo pipefail
server=$1
src=$2
command -v curl >/dev/null || { echo "curl not installed: skipped"; exit 0; }
dir=$(mktemp -d /tmp/cdr_readme_XXXXXX)
"$server" --grpc-port=0 --rest-port=0 --metrics-port=-1 --workers=1 \
  --port-file="$dir/ports" >"$dir/log" 2>&1 &
pid=$!
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$dir"' EXIT
for _ in $(seq 500); do [ -f "$dir/ports" ] && break; sleep 0.01; done
rest=$(sed -n 's/^rest=//p' "$dir/ports")
[ -n "$rest" ] || { cat "$dir/log"; exit 1; }
# The example: the README's curl lines between ```bash and ``` after "REST (".
example=$(awk '/^REST \(/{f=1} f&&/^```bash/{g=1;next} g&&/^```/{exit} g{print}' "$src/README.md")
echo "$example" | grep -q '^curl ' || { echo "no curl example in README.md"; exit 1; }
out=$(cd "$src" && eval "${example//127.0.0.1:8080/127.0.0.1:$rest}")
echo "$out" | head -c 200; echo
echo "$out" | grep -q '"termination":"TERMINATION_RESOLVED"'
kill -TERM $pid
wait $pid
