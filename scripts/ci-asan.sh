#!/usr/bin/env bash
# CI stage: the whole test suite under ASan + UBSan (+ LSan) with clang, in
# one build dir that also holds the libFuzzer harnesses (fuzz/, CDR_FUZZ=ON)
# for scripts/ci-fuzz.sh. Fails on any failing test or sanitizer report.
# Usage: scripts/ci-asan.sh [BUILD_DIR]   (default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ci-hardening-env.sh
dir=${1:-build-asan}
cdr_ci_install_clang
t0=$(date +%s)
cdr_ci_configure "$dir" -DCDR_SANITIZE=address,undefined -DCDR_FUZZ=ON
cmake --build "$dir" -j"$(nproc)"
t1=$(date +%s)
echo "asan+ubsan: build finished in $(( t1 - t0 )) s"
# Left out, each for a stated reason (the same code paths run under ASan in
# faster tests):
#  - label `capacity` (tests/load): they assert throughput-dependent outcomes
#    (a rate kept up with, fair shares, latency under a burst) that an ASan
#    build, tens of times slower, cannot meet;
#  - PaperClosedLoop (tests/sim, 6 x 200 closed-loop runs: minutes under ASan;
#    ClosedLoop.* and SimCli.* cover the loop) and the `unavoidable` paper
#    scenario (brute force over all 1,953,125 paths: ~2 min under ASan; the
#    other six scenarios run every algorithm).
exclude='PaperClosedLoop|PaperScenario.*unavoidable'
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --timeout 900 -LE capacity -E "$exclude"
count=$(ctest --test-dir "$dir" -N -LE capacity -E "$exclude" | sed -n 's/^Total Tests: //p')
echo "asan+ubsan suite: pass ($count tests in $(( $(date +%s) - t1 )) s; left out: label capacity, $exclude)"
