#!/usr/bin/env bash
# Health check of a running cdr-server without grpcurl: gRPC grpc.health.v1.Health/Check
# and/or an HTTP GET of /healthz (or /readyz), each over TLS when asked. For exec probes,
# container HEALTHCHECKs and operators; needs /usr/bin/python3 with python3-grpcio
# (the HTTP check alone needs only python3).
#
# Usage: scripts/healthcheck.sh [--grpc HOST:PORT] [--http URL] [--service NAME]
#            [--tls-ca CA.pem] [--tls-cert CERT.pem --tls-key KEY.pem] [--timeout S]
#   --grpc HOST:PORT  call grpc.health.v1.Health/Check; healthy when SERVING
#                     (TLS when a --tls-* file is given, as cdr-cli --server)
#   --http URL        GET URL, healthy on 200: http://127.0.0.1:8081/healthz (the
#                     plaintext health port), https://HOST:PORT/readyz (the REST port
#                     with TLS: trusts --tls-ca, presents --tls-cert); a URL without a
#                     path gets /healthz
#   --service NAME    the health service name (default "", the whole server;
#                     cdr.v1.ConflictResolutionService is also served)
#   --timeout S       per check, default 3
# At least one of --grpc and --http. Prints one line per check; exit 0 when every
# check passes, 1 when one fails (not serving, refused, timed out), 2 on bad usage.
set -uo pipefail
exec /usr/bin/python3 - "$@" <<'PY'
import argparse
import ssl
import sys
import urllib.error
import urllib.parse
import urllib.request

parser = argparse.ArgumentParser(prog="healthcheck.sh", description="cdr-server health check")
parser.add_argument("--grpc", metavar="HOST:PORT")
parser.add_argument("--http", metavar="URL")
parser.add_argument("--service", default="")
parser.add_argument("--tls-ca")
parser.add_argument("--tls-cert")
parser.add_argument("--tls-key")
parser.add_argument("--timeout", type=float, default=3.0)
args = parser.parse_args()  # exits 2 on bad usage
if not args.grpc and not args.http:
    parser.error("give --grpc HOST:PORT and/or --http URL")
if (args.tls_cert is None) != (args.tls_key is None):
    parser.error("--tls-cert and --tls-key go together")
if args.timeout <= 0:
    parser.error("--timeout must be > 0")

STATUS = {0: "UNKNOWN", 1: "SERVING", 2: "NOT_SERVING", 3: "SERVICE_UNKNOWN"}


def read(path):
    if path is None:
        return None
    with open(path, "rb") as f:
        return f.read()


def check_grpc() -> bool:
    try:
        import grpc
    except ImportError:
        print("healthcheck.sh: --grpc needs python3-grpcio (apt-get install python3-grpcio)",
              file=sys.stderr)
        sys.exit(2)
    tls = any(p is not None for p in (args.tls_ca, args.tls_cert, args.tls_key))
    if tls:
        creds = grpc.ssl_channel_credentials(root_certificates=read(args.tls_ca),
                                             private_key=read(args.tls_key),
                                             certificate_chain=read(args.tls_cert))
        channel = grpc.secure_channel(args.grpc, creds)
    else:
        channel = grpc.insecure_channel(args.grpc)
    # HealthCheckRequest {string service = 1} and HealthCheckResponse {ServingStatus
    # status = 1}, coded by hand: Debian ships no health.proto for Python.
    name = args.service.encode()
    request = (b"\x0a" + bytes([len(name)]) + name) if name else b""
    check = channel.unary_unary("/grpc.health.v1.Health/Check")
    where = f"grpc {args.grpc}{' (TLS)' if tls else ''}"
    try:
        response = check(request, timeout=args.timeout)
    except grpc.RpcError as e:
        print(f"{where}: {e.code().name}: {e.details()}")
        return False
    finally:
        channel.close()
    status = response[1] if len(response) >= 2 and response[0] == 0x08 else 0
    print(f"{where}: {STATUS.get(status, status)}")
    return status == 1


def check_http() -> bool:
    url = args.http if "://" in args.http else "http://" + args.http
    parts = urllib.parse.urlsplit(url)
    if not parts.path:
        url = urllib.parse.urlunsplit(parts._replace(path="/healthz"))
    context = None
    if parts.scheme == "https":
        context = ssl.create_default_context(cafile=args.tls_ca)
        if args.tls_cert:
            context.load_cert_chain(args.tls_cert, args.tls_key)
    try:
        with urllib.request.urlopen(url, timeout=args.timeout, context=context) as r:
            code = r.status
    except urllib.error.HTTPError as e:
        code = e.code
    except (urllib.error.URLError, OSError) as e:
        print(f"http {url}: {getattr(e, 'reason', e)}")
        return False
    print(f"http {url}: {code}")
    return code == 200


if len(args.service.encode()) > 127:
    parser.error("--service: at most 127 bytes")
ok = True
try:
    if args.grpc:
        ok = check_grpc() and ok
    if args.http:
        ok = check_http() and ok
except OSError as e:  # an unreadable --tls-* file
    print(f"healthcheck.sh: {e}", file=sys.stderr)
    sys.exit(2)
sys.exit(0 if ok else 1)
PY
