#!/usr/bin/env bash
# CI stage: each libFuzzer harness (fuzz/) for a bounded time, both at once
# (one core each), from the seed corpora the build generated. Fails on any
# crash, leak, sanitizer report, timeout or out-of-memory input; prints the
# executions of each. Reproduce a failure: <fuzzer> <artifact file>.
# Usage: scripts/ci-fuzz.sh [BUILD_DIR] [SECONDS]   (default build-asan, 60)
# BUILD_DIR must come from scripts/ci-asan.sh (CDR_FUZZ=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ci-hardening-env.sh
dir=${1:-build-asan}
seconds=${2:-60}
work="$dir/fuzz/run"
rm -rf "$work"
fuzzers=(json_request_fuzzer:json proto_request_fuzzer:proto)
pids=()
for entry in "${fuzzers[@]}"; do
  name=${entry%%:*} corpus=${entry##*:}
  mkdir -p "$work/$name/corpus" "$work/$name/artifacts"
  cp "$dir/fuzz/corpus/$corpus"/* "$work/$name/corpus/"
  # -timeout: one input over 10 s is a hang; -rss_limit_mb: a runaway
  # allocation is a failure; -max_len: room beyond the ~3 KB seeds.
  "$dir/fuzz/$name" "$work/$name/corpus" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$work/$name/artifacts/" >"$work/$name/log" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!fuzzers[@]}"; do
  name=${fuzzers[$i]%%:*}
  rc=0
  wait "${pids[$i]}" || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$name/log" | tail -1)
  crashes=$(find "$work/$name/artifacts" -type f | wc -l)
  corpus_size=$(find "$work/$name/corpus" -type f | wc -l)
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ] || [ -z "$execs" ]; then
    echo "fuzz $name: FAILED (exit $rc, ${execs:-?} executions, $crashes crash artifacts)"
    tail -60 "$work/$name/log"
    failed=1
  else
    echo "fuzz $name: ${execs} executions in ${seconds} s, 0 crashes (corpus $corpus_size inputs)"
  fi
done
exit "$failed"
