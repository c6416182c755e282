#!/usr/bin/env bash
# CI stage "container": deploy/Dockerfile built and run for real, with podman,
# on a machine that reaches no image registry.
#  1. Installs podman, runc and debootstrap (Debian 12 packages) if missing.
#  2. Base image: Debian 12 (minbase) built here with debootstrap from this
#     machine's own Debian mirror (/etc/apt/sources.list*), slimmed like
#     debian:bookworm-slim and tagged as docker.io/library/debian:bookworm and
#     :bookworm-slim, the Dockerfile's FROM lines. Kept for later runs
#     (CDR_REBUILD_BASE=1 makes it anew).
#  3. podman build --format docker (keeps HEALTHCHECK) --isolation chroot;
#     prints the image size and fails over CDR_IMAGE_MAX_MB (default 120).
#  4. Two containers, each as uid 10001 with a read-only root filesystem, no
#     capabilities and its ports published on 127.0.0.1 only: one with the
#     image's defaults (plaintext), one with TLS on gRPC and REST. Each:
#     /healthz and /readyz (health port, and REST port when plaintext),
#     /metrics, REST POST /v1/resolve, the host's cdr-cli --server over gRPC
#     (same answer as the embedded engine), the image's own cdr-cli over gRPC
#     inside the container, a short cdr-load run (every call OK), the image's
#     HEALTHCHECK (podman healthcheck run), then podman stop with a call in
#     flight: the call is answered and the container exits 0.
# Usage: scripts/container-smoke.sh [BUILD_DIR]   (default build: the host's
# cdr-cli and cdr-load, from scripts/test.sh or scripts/bootstrap.sh all)
# As root (podman here runs rootful), or with sudo for apt.
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
build=${1:-build}
image=${CDR_IMAGE:-localhost/cdr:smoke}
max_mb=${CDR_IMAGE_MAX_MB:-120}
cli=$build/clients/cli/cdr-cli
load=$build/clients/load/cdr-load
for b in "$cli" "$load"; do
  [ -x "$b" ] || { echo "container-smoke: $b not built (scripts/bootstrap.sh all)" >&2; exit 2; }
done
t_start=$(date +%s)
step() { echo "container-smoke: $* ($(( $(date +%s) - t_start )) s)"; }

# ------------------------------------------------------------- 1. packages
need=()
for p in podman runc debootstrap openssl curl python3; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${need[@]}"
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "container-smoke: run as root (rootful podman; debootstrap)" >&2
  exit 2
fi
step "podman $(podman version --format '{{.Client.Version}}'), runc $(runc --version | head -1 | awk '{print $3}')"

tmp=$(mktemp -d /var/tmp/cdr_container_smoke_XXXXXX)
containers=()
cleanup() {
  for c in "${containers[@]}"; do podman rm -f -t 0 "$c" >/dev/null 2>&1 || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT

# ------------------------------------------------------------- 2. base image
# This machine's Debian mirrors: the URIs of its bookworm and bookworm-security
# sources (deb822 .sources files or one-line .list entries).
read -r mirror security < <(/usr/bin/python3 - <<'PY'
import glob, re
main = sec = None
for path in sorted(glob.glob("/etc/apt/sources.list.d/*.sources")):
    for stanza in open(path).read().split("\n\n"):
        f = dict(re.findall(r"^([A-Za-z-]+):\s*(.*)$", stanza, re.M))
        if f.get("Enabled", "yes") == "no" or "deb" not in f.get("Types", "").split():
            continue
        suites, uri = f.get("Suites", "").split(), f.get("URIs", "").split()[:1]
        if uri and "bookworm" in suites and not main: main = uri[0]
        if uri and "bookworm-security" in suites and not sec: sec = uri[0]
for path in ["/etc/apt/sources.list"] + sorted(glob.glob("/etc/apt/sources.list.d/*.list")):
    try:
        lines = open(path).read().splitlines()
    except OSError:
        continue
    for line in lines:
        m = re.match(r"^deb\s+(?:\[[^\]]*\]\s+)?(\S+)\s+(\S+)", line)
        if m and m.group(2) == "bookworm" and not main: main = m.group(1)
        if m and m.group(2) == "bookworm-security" and not sec: sec = m.group(1)
main = main or "http://deb.debian.org/debian"
print(main, sec or main.rstrip("/") + "-security")
PY
)
base=docker.io/library/debian
if [ "${CDR_REBUILD_BASE:-0}" = 1 ] || ! podman image exists "$base:bookworm-slim" \
    || ! podman image exists "$base:bookworm"; then
  step "debootstrap bookworm (minbase) from $mirror"
  rootfs=$tmp/rootfs
  debootstrap --variant=minbase --keyring=/usr/share/keyrings/debian-archive-keyring.gpg \
    bookworm "$rootfs" "$mirror" > "$tmp/debootstrap.log" 2>&1 \
    || { tail -30 "$tmp/debootstrap.log" >&2; exit 1; }
  rm -f "$rootfs/etc/apt/sources.list"
  cat > "$rootfs/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  # As debian:bookworm-slim: no documentation, manual pages or translations
  # (now, and in every package installed later), no apt caches.
  cat > "$rootfs/etc/dpkg/dpkg.cfg.d/slim" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
EOF
  find "$rootfs/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  rm -rf "$rootfs"/usr/share/man/* "$rootfs"/usr/share/info/* "$rootfs"/usr/share/lintian/*
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
  rm -rf "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/cache/apt/archives/*.deb \
    "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/log/*.log "$rootfs"/var/log/apt/*
  tar --numeric-owner -C "$rootfs" -c . \
    | podman import --quiet --change 'CMD ["bash"]' - "$base:bookworm" > /dev/null
  podman tag "$base:bookworm" "$base:bookworm-slim"
  rm -rf "$rootfs"
fi
step "base image $base:bookworm{,-slim} $(podman image inspect --format '{{.Size}}' "$base:bookworm" | awk '{printf "%.1f MB", $1/1e6}')"

# podman's OCI runtime: the default, or, where setrlimit is refused, runc
# without the rlimits (scripts/runc-no-rlimits).
runtime=()
if ! podman run --rm "$base:bookworm-slim" true > "$tmp/probe.log" 2>&1; then
  echo "container-smoke: plain podman run fails here: $(tail -1 "$tmp/probe.log")"
  runtime=(--runtime "$src/scripts/runc-no-rlimits")
  podman run --rm "${runtime[@]}" "$base:bookworm-slim" true
fi
step "OCI runtime: ${runtime[1]:-the default ($(podman info --format '{{.Host.OCIRuntime.Name}}'))}"

# ------------------------------------------------------------- 3. image
t0=$(date +%s)
podman build --format docker --isolation chroot --pull=never --network host \
  -f deploy/Dockerfile -t "$image" . > "$tmp/build.log" 2>&1 \
  || { tail -40 "$tmp/build.log" >&2; exit 1; }
build_s=$(( $(date +%s) - t0 ))
bytes=$(podman image inspect --format '{{.Size}}' "$image")
mb=$(awk -v b="$bytes" 'BEGIN {printf "%.1f", b / 1e6}')
echo "image $image: $mb MB ($bytes bytes), built in $build_s s"
if awk -v b="$bytes" -v m="$max_mb" 'BEGIN {exit !(b > m * 1e6)}'; then
  echo "container-smoke: image $mb MB is over $max_mb MB (CDR_IMAGE_MAX_MB)" >&2
  podman history "$image" >&2
  exit 1
fi
if [ "$(podman image inspect --format '{{json .Config.Healthcheck}}' "$image")" = null ]; then
  echo "container-smoke: the image has no HEALTHCHECK" >&2
  exit 1
fi

# ------------------------------------------------------------- 4. containers
free_ports() {
  /usr/bin/python3 -c '
import socket, sys
socks = [socket.socket() for _ in range(int(sys.argv[1]))]
for s in socks: s.bind(("127.0.0.1", 0))
print(" ".join(str(s.getsockname()[1]) for s in socks))' "$1"
}
fail() { echo "container-smoke: FAIL: $*" >&2; podman logs "$name" 2>&1 | tail -30 >&2; exit 1; }
# http [CURL_ARG...] URL: the body; exit 1 unless HTTP 2xx. (Read whole, then
# grepped: `curl | grep -q` fails under pipefail when grep stops reading.)
http() { curl -sS --fail --max-time 30 "$@"; }
# has TEXT REGEX: TEXT has a line matching REGEX.
has() { grep -qE "$2" <<< "$1"; }

scenario=clients/scenarios/paper/h1-2.json
# cdr-cli's text answer without its wall times (the only part that varies).
answer() { grep -v 'wall time'; }
want_text=$("$cli" resolve "$scenario" | answer)
# cslva over the unavoidable encounter with N = 11: a search of seconds, the
# call in flight when the container is stopped.
/usr/bin/python3 - "$tmp/hard.json" <<'PY'
import json, sys
r = json.load(open("clients/scenarios/paper/unavoidable.json"))
r["encounter"]["horizonSteps"] = 11
r["options"]["algorithm"] = "ALGORITHM_CSLVA"
json.dump(r, open(sys.argv[1], "w"))
PY

# Throwaway PKI for the TLS container (readable by its uid 10001).
pki=$tmp/tls
mkdir -p "$pki"
(
  cd "$pki"
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 \
    -keyout ca.key -out ca.pem -subj '/CN=cdr smoke CA' \
    -addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign
  printf 'subjectAltName=IP:127.0.0.1,DNS:localhost\nextendedKeyUsage=serverAuth\n' > server.ext
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes \
    -keyout server.key -out server.csr -subj '/CN=localhost'
  openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2 \
    -out server.pem -extfile server.ext
  chmod 0644 server.key server.pem
) > "$tmp/openssl.log" 2>&1 || { cat "$tmp/openssl.log" >&2; exit 1; }

# smoke NAME TLS(0|1): one container through every check.
smoke() {
  name=$1
  local tls=$2 grpc rest health metrics
  read -r grpc rest health metrics < <(free_ports 4)
  # A grace period with headroom for the slow call on a loaded machine.
  local run_args=(-d --name "$name" "${runtime[@]}"
    --read-only --read-only-tmpfs=false --cap-drop=ALL --security-opt=no-new-privileges
    -e CDR_GRACE_PERIOD_S=40
    -p "127.0.0.1:$grpc:50051" -p "127.0.0.1:$rest:8080"
    -p "127.0.0.1:$health:8081" -p "127.0.0.1:$metrics:9090")
  local scheme=http curl_tls=() cli_tls=()
  if [ "$tls" = 1 ]; then
    run_args+=(-v "$pki:/etc/cdr/tls:ro"
      -e CDR_TLS_CERT=/etc/cdr/tls/server.pem -e CDR_TLS_KEY=/etc/cdr/tls/server.key)
    scheme=https curl_tls=(--cacert "$pki/ca.pem") cli_tls=(--tls-ca "$pki/ca.pem")
  fi
  containers+=("$name")
  # (podman logs healthcheck-timer errors where systemd is not running;
  # `podman healthcheck run` below does not need it.)
  podman run "${run_args[@]}" "$image" > "$tmp/$name-run.log" 2>&1 \
    || { cat "$tmp/$name-run.log" >&2; exit 1; }
  local i
  for i in $(seq 1 150); do
    curl -sf --max-time 2 "http://127.0.0.1:$health/readyz" > /dev/null 2>&1 && break
    [ "$(podman inspect --format '{{.State.Running}}' "$name")" = true ] || fail "$name exited"
    sleep 0.2
  done
  step "$name: ready (gRPC $grpc, REST $scheme $rest, health $health, metrics $metrics)"

  # Non-root, read-only root filesystem.
  local uid
  uid=$(podman exec "$name" id -u)
  [ "$uid" = 10001 ] || fail "$name runs as uid $uid, want 10001"
  podman exec "$name" bash -c ': > /probe' 2>/dev/null && fail "$name: the root filesystem is writable"
  [ "$(podman inspect --format '{{.HostConfig.ReadonlyRootfs}}' "$name")" = true ] \
    || fail "$name: ReadonlyRootfs is not set"

  # Health and metrics: plaintext ports, whether or not TLS is on.
  has "$(http "http://127.0.0.1:$health/healthz")" live || fail "$name: health port /healthz"
  has "$(http "http://127.0.0.1:$health/readyz")" ready || fail "$name: health port /readyz"
  has "$(http "http://127.0.0.1:$metrics/metrics")" '^cdr_build_info' || fail "$name: /metrics"
  has "$(http "${curl_tls[@]}" "$scheme://127.0.0.1:$rest/healthz")" live || fail "$name: REST /healthz"
  has "$(http "${curl_tls[@]}" "$scheme://127.0.0.1:$rest/readyz")" ready || fail "$name: REST /readyz"
  if [ "$tls" = 1 ] && has "$(curl -s --max-time 5 "http://127.0.0.1:$rest/healthz" 2>/dev/null)" live; then
    fail "$name: the REST port answers plaintext with TLS on"
  fi
  podman healthcheck run "$name" > /dev/null || fail "$name: HEALTHCHECK unhealthy"
  echo "  $name: /healthz /readyz (health and REST ports), /metrics, HEALTHCHECK healthy"

  # REST, gRPC from the host, gRPC from the image's own cdr-cli.
  local termination want_term
  want_term=$("$cli" resolve "$scenario" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["termination"])')
  termination=$(http "${curl_tls[@]}" -X POST --data-binary @"$scenario" \
      "$scheme://127.0.0.1:$rest/v1/resolve?timeout=20" \
    | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["termination"])') \
    || fail "$name: REST /v1/resolve"
  [ "$termination" = "$want_term" ] || fail "$name: REST answered $termination, the embedded engine $want_term"
  local got
  got=$("$cli" resolve "$scenario" --server "127.0.0.1:$grpc" "${cli_tls[@]}" | answer) \
    || fail "$name: cdr-cli --server"
  [ "$got" = "$want_text" ] || fail "$name: cdr-cli --server differs from the embedded engine:
$got"
  local in_tls=()
  [ "$tls" = 1 ] && in_tls=(--tls-ca /etc/cdr/tls/ca.pem)
  got=$(podman exec "$name" cdr-cli resolve /usr/share/cdr/scenarios/paper/h1-2.json \
    --server 127.0.0.1:50051 "${in_tls[@]}" | answer) || fail "$name: the image's cdr-cli --server"
  [ "$got" = "$want_text" ] || fail "$name: the image's cdr-cli differs from the host's:
$got"
  echo "  $name: REST /v1/resolve $termination; cdr-cli --server (host and image) as the embedded engine"

  # A short load run: every call answered OK.
  "$load" --server "127.0.0.1:$grpc" "${cli_tls[@]}" -c 4 -d 3 --json > "$tmp/$name-load.json" \
    || fail "$name: cdr-load"
  /usr/bin/python3 - "$tmp/$name-load.json" "$name" <<'PY' || fail "$name: cdr-load calls failed"
import json, sys
r = json.load(open(sys.argv[1]))
lat = r["latency_ms"]
print(f"  {sys.argv[2]}: cdr-load -c 4 -d 3: {r['answered']} answered, {r['throughput_rps']:.0f}/s, "
      f"p50 {lat['p50']:.2f} ms, p99 {lat['p99']:.2f} ms, status {r['status']}")
sys.exit(0 if r["answered"] > 0 and r["errors"] == 0 and set(r["status"]) == {"OK"} else 1)
PY

  # podman stop with a call in flight: answered, exit 0.
  curl -sS "${curl_tls[@]}" --max-time 90 -o "$tmp/$name-inflight.json" -w '%{http_code}' \
    -H 'X-Request-Id: smoke-inflight' \
    -X POST --data-binary @"$tmp/hard.json" "$scheme://127.0.0.1:$rest/v1/resolve?timeout=30" \
    > "$tmp/$name-inflight.code" 2>&1 &
  local call=$!
  local inflight=0
  for i in $(seq 1 100); do
    if has "$(http "http://127.0.0.1:$metrics/metrics")" '^cdr_inflight_requests [1-9]'; then
      inflight=1
      break
    fi
    sleep 0.1
  done
  [ "$inflight" = 1 ] || fail "$name: the slow call never showed in cdr_inflight_requests"
  local t_stop; t_stop=$(date +%s.%N)
  podman stop -t 60 "$name" > /dev/null 2>&1
  local stop_s; stop_s=$(awk -v a="$t_stop" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
  wait "$call" || true
  local code exit_code
  code=$(cat "$tmp/$name-inflight.code")
  exit_code=$(podman inspect --format '{{.State.ExitCode}}' "$name")
  [ "$code" = 200 ] || fail "$name: the call in flight at podman stop got HTTP $code"
  /usr/bin/python3 -c 'import json,sys; json.load(open(sys.argv[1]))["termination"]' \
    "$tmp/$name-inflight.json" || fail "$name: the call in flight got no answer"
  [ "$exit_code" = 0 ] || fail "$name: exit code $exit_code after podman stop"
  # The call was still running at SIGTERM: its log line comes after. (The
  # server logs to stderr, which podman logs gives on its own stderr.)
  local last
  last=$(podman logs "$name" 2>&1 | grep -E 'received SIGTERM|request method=' | tail -1)
  has "$last" 'request_id=smoke-inflight' || fail "$name: the slow call was not answered after SIGTERM"
  echo "  $name: podman stop with a call in flight: HTTP $code with an answer, exit 0 after $stop_s s"
  podman rm "$name" > /dev/null 2>&1
}

smoke cdr-smoke-plain 0
smoke cdr-smoke-tls 1
step "container smoke: pass (image $mb MB, build $build_s s)"
