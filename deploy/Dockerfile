# cdr-server container image. Build from the repository root:
#   docker build -f deploy/Dockerfile -t cdr:0.1.0 .
# or with podman (keep HEALTHCHECK: --format docker), as the CI stage
# "container" does (scripts/container-smoke.sh, which also makes the Debian
# base images with debootstrap where no registry is reachable):
#   podman build --format docker --isolation chroot -f deploy/Dockerfile -t cdr:0.1.0 .
# Stage 1 builds on debian:bookworm with the packages scripts/bootstrap.sh
# installs (minus the test/bench-only ones); stage 2 is debian:bookworm-slim
# with only the shared libraries the binaries need (tests/deploy checks that
# this list covers every NEEDED library of the built cdr-server and cdr-cli).

FROM debian:bookworm AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake ninja-build g++ pkg-config \
      libgrpc++-dev libgrpc-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler \
      libabsl-dev libeigen3-dev libcli11-dev \
      libboost-dev prometheus-cpp-dev libgeographiclib-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCDR_BUILD_TESTS=OFF -DCDR_BUILD_BENCH=OFF \
 && cmake --build /build --target cdr-server cdr-cli -j"$(nproc)" \
 && strip --strip-debug /build/server/cdr-server /build/clients/cli/cdr-cli

FROM debian:bookworm-slim AS runtime
# Runtime libraries only (package per NEEDED soname; the rest come in as
# their dependencies): gRPC, protobuf, Abseil, prometheus-cpp core,
# GeographicLib, OpenSSL, c-ares, RE2, zlib (the HTTP server, Boost.Beast, is header-only). Without
# their documentation, manual pages and translations (as bookworm-slim
# itself), and without apt's package cache and lists: ~115 MB in all, of
# which the base is ~77 MB.
RUN printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
      'path-exclude /usr/share/man/*' 'path-exclude /usr/share/info/*' \
      'path-exclude /usr/share/locale/*' 'path-exclude /usr/share/lintian/*' \
      > /etc/dpkg/dpkg.cfg.d/cdr-slim \
 && apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libabsl20220623 \
      libprometheus-cpp-core1.0 libgeographiclib23 \
      libc-ares2 libre2-9 libssl3 zlib1g libstdc++6 \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log \
 && groupadd --system --gid 10001 cdr \
 && useradd --system --uid 10001 --gid cdr --no-create-home --shell /usr/sbin/nologin cdr
COPY --from=build /build/server/cdr-server /build/clients/cli/cdr-cli /usr/local/bin/
COPY clients/scenarios /usr/share/cdr/scenarios

# Every port on all interfaces (the server's default is loopback only).
ENV CDR_HOST=0.0.0.0 \
    CDR_GRPC_PORT=50051 \
    CDR_REST_PORT=8080 \
    CDR_METRICS_PORT=9090 \
    CDR_HEALTH_PORT=8081 \
    CDR_GRACE_PERIOD_S=10
EXPOSE 50051 8080 8081 9090
USER 10001:10001

# Liveness from bash's /dev/tcp against GET /healthz on the health port,
# which stays plaintext when REST and gRPC are TLS-only: nothing extra in the
# image (no curl). Exec form, because /bin/sh (dash) has no /dev/tcp.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${CDR_HEALTH_PORT:-8081} && printf 'GET /healthz HTTP/1.0\\r\\nHost: localhost\\r\\n\\r\\n' >&3 && head -n1 <&3 | grep -q ' 200 '"]

# SIGTERM drains: not ready, new calls UNAVAILABLE, in-flight work gets
# CDR_GRACE_PERIOD_S, then exit 0. Give `docker stop -t` more than that.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/cdr-server"]
