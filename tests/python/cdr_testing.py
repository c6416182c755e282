"""Shared helpers of the Python client tests: the real cdr-server on 127.0.0.1 with
ephemeral ports (the Python twin of tests/server/server_harness.h), cdr-cli runs,
and a field-by-field comparison of typed results against cdr-cli's JSON."""
import dataclasses
import enum
import json
import math
import os
import shutil
import signal
import subprocess
import tempfile
import time

SOURCE_DIR = os.environ["CDR_SOURCE_DIR"]
BINARY_DIR = os.environ["CDR_BINARY_DIR"]
SERVER = os.environ["CDR_SERVER_PATH"]  # not CDR_SERVER: that is the clients' --server fallback
CLI = os.environ["CDR_CLI"]
PYTHON = "/usr/bin/python3"
PAPER_SCENARIOS = ["h1-1", "h1-2", "h2-1", "h2-2", "unavoidable", "v-1", "v-2"]
EXAMPLE = os.path.join(SOURCE_DIR, "clients/python/examples/resolve_scenario.py")


def scenario(name: str) -> str:
    return os.path.join(SOURCE_DIR, "clients/scenarios/paper", name + ".json")


def load_json(path: str):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def very_hard_request() -> dict:
    """cslva on the unavoidable encounter with N = 11: a search of seconds (as
    VeryHardRequest() in server_harness.h), for deadline tests."""
    r = load_json(scenario("unavoidable"))
    r["encounter"]["horizonSteps"] = 11
    r["options"]["algorithm"] = "ALGORITHM_CSLVA"
    return r


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=60, check=False)


def cli_json(command: str, path: str, *flags: str) -> dict:
    """`cdr-cli COMMAND PATH FLAGS --json` (the embedded engine), parsed."""
    r = run_cli(command, path, *flags, "--json")
    if r.returncode != 0:
        raise AssertionError(f"cdr-cli {command} {path}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def camel(name: str) -> str:
    head, *rest = name.split("_")
    return head + "".join(p[:1].upper() + p[1:] for p in rest)


def json_differences(value, wire, path="", skip=("timing",)) -> list:
    """Where the typed result `value` (dataclasses, tuples, enums, scalars) differs from
    `wire`, the protobuf JSON mapping of the same message as cdr-cli prints it (every
    primitive field printed, lowerCamelCase keys, 64-bit integers as strings). Each
    dataclass field is looked up under its wire name, so a field the converter drops,
    renames or misreads is reported. Fields named in `skip` are not compared."""
    out = []
    if dataclasses.is_dataclass(value):
        if not isinstance(wire, dict):
            return [f"{path}: {type(value).__name__} vs {wire!r}"]
        for f in dataclasses.fields(value):
            if not f.compare or f.name in skip:
                continue
            key = camel(f.name)
            sub = getattr(value, f.name)
            if key not in wire:
                if sub is not None:
                    out.append(f"{path}.{f.name}: {sub!r} but absent on the wire")
                continue
            out += json_differences(sub, wire[key], f"{path}.{f.name}", skip)
    elif isinstance(value, tuple):
        if not isinstance(wire, list) or len(wire) != len(value):
            return [f"{path}: {value!r} vs {wire!r}"]
        for i, (v, w) in enumerate(zip(value, wire)):
            out += json_differences(v, w, f"{path}[{i}]", skip)
    elif isinstance(value, enum.Enum):
        if value.name != wire:
            out.append(f"{path}: {value.name} vs {wire!r}")
    elif isinstance(value, bool):
        if value is not wire:
            out.append(f"{path}: {value!r} vs {wire!r}")
    elif isinstance(value, int):
        if not isinstance(wire, (int, str)) or int(wire) != value:
            out.append(f"{path}: {value!r} vs {wire!r}")
    elif isinstance(value, float):
        w = {"Infinity": math.inf, "-Infinity": -math.inf}.get(wire, wire)
        if not isinstance(w, (int, float)) or float(w) != value:
            out.append(f"{path}: {value!r} vs {wire!r}")
    elif value is None:
        out.append(f"{path}: None vs {wire!r}")
    elif value != wire:
        out.append(f"{path}: {value!r} vs {wire!r}")
    return out


class ServerProcess:
    """cdr-server on 127.0.0.1, gRPC on an ephemeral port (read from --port-file), REST
    and metrics off unless `flags` turn them on (e.g. "--rest-port=0"; `ports` has
    every port the file lists); `command` replaces the binary (a shell line, run from SOURCE_DIR,
    e.g. the README's). Always killed on exit."""

    def __init__(self, *flags: str, command: str | None = None):
        self.dir = tempfile.mkdtemp(prefix="cdr_python_test_")
        port_file = os.path.join(self.dir, "ports")
        ours = ["--host=127.0.0.1", "--grpc-port=0", "--rest-port=-1", "--metrics-port=-1",
                "--workers=2", "--queue-capacity=16", *flags, "--port-file=" + port_file]
        self.log_path = os.path.join(self.dir, "server.log")
        with open(self.log_path, "w") as log:
            if command is None:
                self.proc = subprocess.Popen([SERVER, *ours], stdout=log, stderr=log)
            else:
                self.proc = subprocess.Popen(["bash", "-c", "exec " + command + " " + " ".join(ours)],
                                             cwd=SOURCE_DIR, stdout=log, stderr=log)
        self.grpc_port = 0
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and self.proc.poll() is None:
            if os.path.exists(port_file):
                with open(port_file) as f:
                    ports = dict(line.split("=", 1) for line in f.read().split())
                if int(ports.get("grpc", 0)) > 0:
                    self.grpc_port = int(ports["grpc"])
                    self.ports = {k: int(v) for k, v in ports.items()}  # -1 = off
                    return
            time.sleep(0.01)
        self.close()
        raise RuntimeError(f"cdr-server did not start: {self.log()}")

    @property
    def target(self) -> str:
        return f"127.0.0.1:{self.grpc_port}"

    def log(self) -> str:
        with open(self.log_path) as f:
            return f.read()

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait()
        shutil.rmtree(self.dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def make_pki(directory: str) -> dict:
    """Throwaway certificates made with the openssl command line in `directory` (as
    tests/server/test_pki.h): a CA, a server certificate for 127.0.0.1 and localhost,
    a client certificate signed by the CA. {name: (cert path, key path)}."""
    def openssl(*args):
        subprocess.run(["openssl", *args], cwd=directory, check=True, capture_output=True,
                       timeout=30)
    ec = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
    openssl("req", "-x509", *ec, "-days", "2", "-keyout", "ca.key", "-out", "ca.pem",
            "-subj", "/CN=cdr test CA", "-addext", "basicConstraints=critical,CA:TRUE",
            "-addext", "keyUsage=critical,keyCertSign,cRLSign")
    exts = {"server": "subjectAltName=IP:127.0.0.1,DNS:localhost\nextendedKeyUsage=serverAuth\n",
            "client": "extendedKeyUsage=clientAuth\n"}
    for name, ext in exts.items():
        with open(os.path.join(directory, name + ".ext"), "w") as f:
            f.write(ext)
        openssl("req", *ec, "-keyout", name + ".key", "-out", name + ".csr", "-subj", "/CN=" + name)
        openssl("x509", "-req", "-in", name + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                "-CAcreateserial", "-days", "2", "-out", name + ".pem", "-extfile", name + ".ext")
    return {n: (os.path.join(directory, n + ".pem"), os.path.join(directory, n + ".key"))
            for n in ("ca", "server", "client")}


def example_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(BINARY_DIR, "clients/python")
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def run_example(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([PYTHON, EXAMPLE, *args], capture_output=True, text=True, timeout=60,
                          env=example_env(), check=False)
