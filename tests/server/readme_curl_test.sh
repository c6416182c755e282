#!/usr/bin/env bash
# Runs a document's curl example as written (only the port changes: the test
# server listens on an ephemeral port) against a real cdr-server: the first
# ```bash block of DOC (default README.md) with a curl to /v1/resolve.
# Usage: readme_curl_test.sh CDR_SERVER SOURCE_DIR [DOC]
set -euo pipefail
server=$1
src=$2
doc=${3:-README.md}
command -v curl >/dev/null || { echo "curl not installed: skipped"; exit 77; }  # ctest SKIP_RETURN_CODE
dir=$(mktemp -d /tmp/cdr_readme_XXXXXX)
"$server" --grpc-port=0 --rest-port=0 --metrics-port=-1 --workers=1 \
  --port-file="$dir/ports" >"$dir/log" 2>&1 &
pid=$!
trap 'kill -9 $pid 2>/dev/null || true; rm -rf "$dir"' EXIT
for _ in $(seq 500); do [ -f "$dir/ports" ] && break; sleep 0.01; done
rest=$(sed -n 's/^rest=//p' "$dir/ports")
[ -n "$rest" ] || { cat "$dir/log"; exit 1; }
# The example: the first ```bash ... ``` block of the document that holds a
# curl line and /v1/resolve.
example=$(awk '/^```bash/{g=1;b="";next} g&&/^```/{if(b~/(^|\n)curl /&&b~/\/v1\/resolve/){printf "%s",b;exit} g=0;next} g{b=b $0 "\n"}' "$src/$doc")
echo "$example" | grep -q '^curl ' || { echo "no curl example to /v1/resolve in $doc"; exit 1; }
out=$(cd "$src" && eval "${example//127.0.0.1:8080/127.0.0.1:$rest}")
printf '%s\n' "${out:0:200}"
# A here-string, not a pipe: grep -q stops reading at the first match, and a
# writer into the pipe would then die of SIGPIPE (a failure under pipefail).
grep -q '"termination":"TERMINATION_RESOLVED"' <<< "$out"
kill -TERM $pid
wait $pid
