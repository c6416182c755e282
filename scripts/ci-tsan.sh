#!/usr/bin/env bash
# CI stage: the tests labelled tsan-safe (worker pool and queue, core
# concurrency: no gRPC or protobuf, which Debian does not build for TSan)
# under ThreadSanitizer with clang. Builds only those test targets.
# Usage: scripts/ci-tsan.sh [BUILD_DIR]   (default build-tsan)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ci-hardening-env.sh
dir=${1:-build-tsan}
cdr_ci_install_clang
t0=$(date +%s)
cdr_ci_configure "$dir" -DCDR_SANITIZE=thread
cmake --build "$dir" -j"$(nproc)" --target tsan_safe_tests
t1=$(date +%s)
echo "tsan: build of the tsan-safe tests finished in $(( t1 - t0 )) s"
ctest --test-dir "$dir" -L tsan-safe --output-on-failure -j"$(nproc)" --timeout 600 --no-tests=error
echo "tsan suite: pass ($(ctest --test-dir "$dir" -N -L tsan-safe | sed -n 's/^Total Tests: //p') tests in $(( $(date +%s) - t1 )) s)"
