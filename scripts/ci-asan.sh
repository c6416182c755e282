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
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" --timeout 900
echo "asan+ubsan suite: pass ($(ctest --test-dir "$dir" -N | sed -n 's/^Total Tests: //p') tests in $(( $(date +%s) - t1 )) s)"
