"""The README's "Python client" commands, run as written (only the port and the build
folder change: the test server listens on an ephemeral port, the binaries come from
this build) against a real cdr-server: the example and the usage snippet.
CDR_README names another markdown file to check (default: README.md)."""
import os
import re
import subprocess
import tempfile
import unittest

from cdr_testing import BINARY_DIR, PYTHON, SOURCE_DIR, ServerProcess, cli_json, example_env
from example_test import expand_runs, parse_report, unprefixed

README = os.environ.get("CDR_README", os.path.join(SOURCE_DIR, "README.md"))


def section() -> str:
    with open(README, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"^## Python client\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    if not m:
        raise AssertionError(f"{README} has no '## Python client' section")
    return m.group(1)


def block(language: str) -> str:
    m = re.search(rf"^```{language}\n(.*?)^```", section(), re.S | re.M)
    if not m:
        raise AssertionError(f"no ```{language} block in the README's Python client section")
    return m.group(1)


def in_this_build(command: str) -> str:
    """`build/...` -> this build folder (the same path for the default build)."""
    return re.sub(r"(?<![\w./-])build/", BINARY_DIR.rstrip("/") + "/", command)


class ReadmeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        commands = block("bash").replace("\\\n", " ").splitlines()
        server = [c for c in commands if "cdr-server" in c]
        cls.example = [c for c in commands if "resolve_scenario.py" in c]
        if len(server) != 1 or len(cls.example) != 1:
            raise AssertionError(f"want one cdr-server and one example command: {commands}")
        start = server[0].strip()
        if not start.endswith("&"):
            raise AssertionError(f"the server command should run in the background: {start}")
        # Without the "&" and the log redirection (the harness keeps the log).
        start = re.sub(r"\s[12]?>\s*\S+", " ", start[:-1]).strip()
        cls.server = ServerProcess(command=in_this_build(start))

    @classmethod
    def tearDownClass(cls):
        cls.server.close()

    def run_shell(self, command: str) -> subprocess.CompletedProcess:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        return subprocess.run(["bash", "-c", command], cwd=SOURCE_DIR, env=env, text=True,
                              capture_output=True, timeout=60, check=False)

    def test_example_command_prints_the_maneuver(self):
        command = self.example[0]
        self.assertIn("127.0.0.1:50051", command)
        run = self.run_shell(in_this_build(command.replace("127.0.0.1:50051", self.server.target)))
        self.assertEqual(run.returncode, 0, run.stderr)
        scenario = next(t for t in command.split() if t.endswith(".json"))
        want = cli_json("resolve", os.path.join(SOURCE_DIR, scenario))
        got = parse_report(run.stdout)
        self.assertEqual(got["termination"], unprefixed(want["termination"]))
        self.assertEqual(expand_runs(got["maneuver_line"][len("Maneuver: "):]),
                         want["maneuver"]["modeNames"])
        self.assertEqual(got["cost"], want["maneuver"]["cost"])
        self.assertEqual(got["safe"], want["safe"])

    def test_usage_snippet_runs(self):
        snippet = block("python")
        self.assertIn("127.0.0.1:50051", snippet)
        self.assertLessEqual(len(snippet.strip().splitlines()), 12)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "snippet.py")
            with open(path, "w") as f:
                f.write(snippet.replace("127.0.0.1:50051", self.server.target))
            run = subprocess.run([PYTHON, path], cwd=SOURCE_DIR, env=example_env(), text=True,
                                 capture_output=True, timeout=60, check=False)
        self.assertEqual(run.returncode, 0, run.stderr)
        want = cli_json("resolve", os.path.join(SOURCE_DIR, "clients/scenarios/paper/h1-2.json"),
                        "--algorithm", "cslva")
        lines = run.stdout.splitlines()
        self.assertEqual(lines[0], " ".join([want["termination"],
                                             repr(tuple(want["maneuver"]["modeNames"])),
                                             repr(float(want["maneuver"]["cost"])),
                                             repr(want["safe"])]))
        self.assertIn("INVALID_ARGUMENT options.samples - options.samples:", run.stdout)


if __name__ == "__main__":
    unittest.main()
