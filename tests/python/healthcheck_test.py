"""scripts/healthcheck.sh against a real cdr-server on 127.0.0.1: gRPC health
(grpc.health.v1) and GET /healthz, plaintext and with mutual TLS (the plaintext health
port beside TLS-only gRPC and REST); exit 0 healthy, 1 not, 2 bad usage."""
import os
import socket
import subprocess
import tempfile
import unittest

from cdr_testing import SOURCE_DIR, ServerProcess, make_pki

SCRIPT = os.path.join(SOURCE_DIR, "scripts/healthcheck.sh")


def healthcheck(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, timeout=60,
                          check=False)


def free_port() -> int:
    """A port nothing listens on (bound, then closed: connecting is refused)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PlaintextTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess("--rest-port=0")

    @classmethod
    def tearDownClass(cls):
        cls.server.close()

    def test_grpc_and_http_healthy(self):
        rest = self.server.ports["rest"]
        r = healthcheck("--grpc", self.server.target, "--http", f"127.0.0.1:{rest}")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(r.stdout.splitlines(),
                         [f"grpc {self.server.target}: SERVING",
                          f"http http://127.0.0.1:{rest}/healthz: 200"])
        r = healthcheck("--http", f"http://127.0.0.1:{rest}/readyz")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_named_services(self):
        r = healthcheck("--grpc", self.server.target, "--service",
                        "cdr.v1.ConflictResolutionService")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        r = healthcheck("--grpc", self.server.target, "--service", "no.such.Service")
        self.assertEqual(r.returncode, 1)
        self.assertIn("NOT_FOUND", r.stdout)

    def test_an_http_error_or_a_missing_path_is_unhealthy(self):
        r = healthcheck("--http", f"127.0.0.1:{self.server.ports['rest']}/nothing-here")
        self.assertEqual(r.returncode, 1)
        self.assertIn(": 404", r.stdout)

    def test_nothing_listening_is_unhealthy(self):
        port = free_port()
        r = healthcheck("--grpc", f"127.0.0.1:{port}", "--timeout", "2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("UNAVAILABLE", r.stdout)
        r = healthcheck("--http", f"127.0.0.1:{port}", "--timeout", "2")
        self.assertEqual(r.returncode, 1)
        self.assertIn("refused", r.stdout.lower())

    def test_bad_usage_exits_two(self):
        for args in ([], ["--grpc"], ["--grpc", self.server.target, "--tls-cert", "x.pem"],
                     ["--grpc", self.server.target, "--timeout", "0"]):
            with self.subTest(args=args):
                self.assertEqual(healthcheck(*args).returncode, 2)


class MutualTlsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.pki = make_pki(cls.dir.name)
        cert, key = cls.pki["server"]
        cls.server = ServerProcess("--rest-port=0", "--health-port=0", "--tls-cert=" + cert,
                                   "--tls-key=" + key, "--tls-client-ca=" + cls.pki["ca"][0])

    @classmethod
    def tearDownClass(cls):
        cls.server.close()
        cls.dir.cleanup()

    def test_tls_checks_with_the_client_certificate(self):
        cert, key = self.pki["client"]
        tls = ["--tls-ca", self.pki["ca"][0], "--tls-cert", cert, "--tls-key", key]
        r = healthcheck("--grpc", self.server.target,
                        "--http", f"https://127.0.0.1:{self.server.ports['rest']}/healthz", *tls)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn(f"grpc {self.server.target} (TLS): SERVING", r.stdout)

    def test_the_plaintext_health_port_needs_no_certificate(self):
        r = healthcheck("--http", f"127.0.0.1:{self.server.ports['health']}")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_without_tls_or_without_a_client_certificate_it_fails(self):
        for args in ([], ["--tls-ca", self.pki["ca"][0]]):
            with self.subTest(args=args):
                r = healthcheck("--grpc", self.server.target, *args)
                self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        r = healthcheck("--http", f"http://127.0.0.1:{self.server.ports['rest']}/healthz")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
