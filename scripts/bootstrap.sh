#!/usr/bin/env bash
# Installs the Debian 12 packages cdr builds with (as root, or with sudo),
# configures ./build and builds the named targets: by default only cdr-cli, what
# the README's first command runs (scripts/test.sh builds everything). Safe to
# run again.
# Usage: scripts/bootstrap.sh [-DNAME=VALUE...] [TARGET...|all]
#   -D...   extra configure arguments, e.g. -DCDR_TEST_COMPILE_OPTIONS=-O1 as
#           .ci/run passes (they stay cached)
#   TARGET  what to build (default cdr-cli); "all" builds every target
set -euo pipefail
cd "$(dirname "$0")/.."
cmake_args=()
targets=()
for a in "$@"; do
  case "$a" in
    -*) cmake_args+=("$a") ;;
    *) targets+=("$a") ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(cdr-cli)

packages=(cmake ninja-build g++ pkg-config
  libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler
  libabsl-dev libeigen3-dev libgtest-dev libgmock-dev libcli11-dev
  libboost-dev  # Boost.Beast + Asio, header-only: the HTTP server (server/http_server)
  prometheus-cpp-dev
  libgeographiclib-dev  # GeographicLib: the geodetic form of a request (api/geodetic)
  libcurl4-openssl-dev  # the server tests' HTTP(S) client (tests/server/http_client)
  curl  # the README's and docs/api.md's curl examples, run as written (tests/server)
  prometheus  # promtool: the server's metrics test and tests/deploy use it
  python3-yaml  # tests/deploy: YAML well-formedness of deploy/ (/usr/bin/python3)
  python3-grpcio python3-protobuf  # clients/python (/usr/bin/python3)
  python3-venv python3-setuptools python3-wheel  # the Python client's pip-install test
  librsvg2-bin  # rsvg-convert: --png of cdr-cli / cdr-sim (and their tests)
  clang-format  # scripts/format.sh --check (the CI's format stage)
  openssl)  # throwaway certificates for the TLS tests
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" "${cmake_args[@]}"
cmake --build build -j"$(nproc)" --target "${targets[@]}"
