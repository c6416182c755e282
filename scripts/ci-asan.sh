#!/usr/bin/env bash
# CI stage: the whole test suite under ASan + UBSan (+ LSan) with clang, in
# one build dir that also holds the libFuzzer harnesses (fuzz/, CDR_FUZZ=ON)
# for scripts/ci-fuzz.sh. Fails on any failing test or sanitizer report.
# Only the fuzzers and the libraries they link get coverage instrumentation
# (cdr_fuzz_instrument); cdr-load and its capacity tests, which this stage
# does not run (see below), are not built (CDR_BUILD_LOAD=OFF), nor is the
# bench (CDR_BUILD_BENCH=OFF, cdr_ci_configure).
# Usage: scripts/ci-asan.sh [BUILD_DIR]   (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ci-hardening-env.sh
dir=${1:-build-asan}
cdr_ci_install_clang
t0=$(date +%s)
cdr_ci_configure "$dir" -DCDR_SANITIZE=address,undefined -DCDR_FUZZ=ON -DCDR_BUILD_LOAD=OFF
cmake --build "$dir" -j"$(nproc)"
t1=$(date +%s)
echo "asan+ubsan: build finished in $(( t1 - t0 )) s"
# Left out, each for a stated reason (the same code paths run under ASan in
# faster tests):
#  - label `capacity` (tests/load, not even built here): they assert
#    throughput-dependent outcomes (a rate kept up with, fair shares, latency
#    under a burst) that an ASan build, tens of times slower, cannot meet;
#  - PaperClosedLoop (tests/sim, 6 x 200 closed-loop runs: minutes under ASan;
#    ClosedLoop.* and SimCli.* cover the loop) and the `unavoidable` paper
#    scenario (brute force over all 1,953,125 paths: ~2 min under ASan; the
#    other six scenarios run every algorithm);
#  - Python.* (tests/python, ~40 s of the run here): the Python side is not
#    instrumented, and the server calls they make (Detect, Resolve,
#    ResolveStream, errors, health, reflection) run under ASan in ServerGrpc.*,
#    ServerRest.*, ServerBadInput.* and CliServerMode.*; they run in the
#    normal ctest stage.
exclude='PaperClosedLoop|PaperScenario.*unavoidable|^Python\.'
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --timeout 900 -LE capacity -E "$exclude"
count=$(ctest --test-dir "$dir" -N -LE capacity -E "$exclude" | sed -n 's/^Total Tests: //p')
echo "asan+ubsan suite: pass ($count tests in $(( $(date +%s) - t1 )) s; left out: label capacity, $exclude)"
