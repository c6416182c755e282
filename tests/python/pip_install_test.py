"""clients/python installs with pip into a venv (system site packages, no network, no
build isolation: Debian's grpcio, protobuf and setuptools), and the installed client,
with the cdr.v1 stubs its build generated, resolves against a real cdr-server; the
tick-loop example runs on it. The client folder, proto/ and CMakeLists.txt are staged
in the build tree so that the in-tree build of pip leaves the checkout clean."""
import json
import os
import shutil
import subprocess
import unittest

from cdr_testing import BINARY_DIR, PYTHON, SOURCE_DIR, ServerProcess, cli_json, scenario

ROOT = os.path.join(BINARY_DIR, "python-pip-install-test")
VENV = os.path.join(ROOT, "venv")
STAGE = os.path.join(ROOT, "checkout")

PROBE = """
import importlib.metadata, json, sys
import cdr_client
from cdr.v1 import cdr_pb2
with cdr_client.Client(sys.argv[1], timeout=30) as client:
    r = client.resolve(sys.argv[2])
print(json.dumps({"client": cdr_client.__file__, "stubs": cdr_pb2.__file__,
                  "version": importlib.metadata.version("cdr-client"),
                  "termination": r.termination.name, "cost": r.maneuver.cost}))
"""


def run(args, **kwargs):
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "CDR_SOURCE_DIR", "VIRTUAL_ENV")}
    env["PYTHONNOUSERSITE"] = "1"
    r = subprocess.run(args, capture_output=True, text=True, timeout=120, env=env, check=False,
                       **kwargs)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(args)}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r.stdout


class PipInstallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(ROOT, ignore_errors=True)
        ignore = shutil.ignore_patterns("build", "*.egg-info", "__pycache__")
        shutil.copytree(os.path.join(SOURCE_DIR, "clients/python"),
                        os.path.join(STAGE, "clients/python"), ignore=ignore)
        shutil.copytree(os.path.join(SOURCE_DIR, "proto"), os.path.join(STAGE, "proto"))
        shutil.copy(os.path.join(SOURCE_DIR, "CMakeLists.txt"), STAGE)
        run([PYTHON, "-m", "venv", "--system-site-packages", VENV])
        cls.python = os.path.join(VENV, "bin", "python")
        run([cls.python, "-m", "pip", "install", "--no-build-isolation", "--no-index",
             "./clients/python"], cwd=STAGE)
        cls.server = ServerProcess()

    @classmethod
    def tearDownClass(cls):
        cls.server.close()
        shutil.rmtree(ROOT, ignore_errors=True)

    def test_the_installed_client_resolves_as_cdr_cli(self):
        got = json.loads(run([self.python, "-c", PROBE, self.server.target, scenario("h1-2")],
                             cwd="/"))
        site = os.path.join(VENV, "lib")
        self.assertTrue(got["client"].startswith(site), got["client"])
        self.assertTrue(got["stubs"].startswith(site), got["stubs"])
        self.assertEqual(got["version"], os.environ["CDR_VERSION"])
        want = cli_json("resolve", scenario("h1-2"))
        self.assertEqual(got["termination"], want["termination"])
        self.assertEqual(got["cost"], want["maneuver"]["cost"])

    def test_the_tick_loop_example_runs_on_the_installed_client(self):
        example = os.path.join(SOURCE_DIR, "clients/python/examples/tick_loop.py")
        out = run([self.python, example, scenario("h1-2"), "--target", self.server.target,
                   "--ticks", "3", "--period-s", "2", "--no-wait"], cwd="/")
        lines = out.splitlines()
        self.assertEqual([line.split()[:2] for line in lines],
                         [["tick", "0"], ["tick", "1"], ["tick", "2"]])
        want = cli_json("resolve", scenario("h1-2"))
        self.assertIn(f"t=0.0s  RESOLVED  cost {want['maneuver']['cost']:g}", lines[0])
        self.assertIn("t=4.0s", lines[2])


