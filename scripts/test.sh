#!/usr/bin/env bash
# The README's second command: builds every target into ./build (installing the
# packages and configuring first, as scripts/bootstrap.sh does) and runs the whole
# test suite. Safe to run again.
# Usage: scripts/test.sh [CTEST_ARG...]   (e.g. -R Docs; they follow the defaults)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh -DCDR_REQUIRE_ALL_TESTS=ON all
ctest --test-dir build --output-on-failure -j2 --timeout 600 "$@"
