"""clients/python/examples/resolve_scenario.py against a real cdr-server: it prints the
paper scenarios' maneuvers, and what it prints equals cdr-cli's answer for the same
file (parsed fields: termination, maneuver, cost, safety, PC tables, diagnostics)."""
import contextlib
import importlib.util
import io
import json
import os
import re
import tempfile
import unittest

from cdr_testing import (EXAMPLE, PAPER_SCENARIOS, SOURCE_DIR, ServerProcess, cli_json, load_json,
                         run_cli, run_example, scenario)


def load_example():
    """The example script as a module, to run its main() in this process."""
    spec = importlib.util.spec_from_file_location("resolve_scenario", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def unprefixed(name: str) -> str:
    """A wire enum value as the reports print it: "TERMINATION_RESOLVED" -> "RESOLVED"."""
    for prefix in ("TERMINATION_", "ALGORITHM_", "PC_METHOD_", "STOP_REASON_"):
        if name.startswith(prefix):
            return name[len(prefix):]
    raise AssertionError(f"not a known enum value: {name!r}")


def expand_runs(runs: str) -> list:
    """"CT+2 steps 1-6, CV step 7" -> ["CT+2"] * 6 + ["CV"]."""
    names = []
    for run in runs.split(", "):
        m = re.fullmatch(r"(\S+) steps? (\d+)(?:-(\d+))?", run)
        if not m:
            raise AssertionError(f"not a mode run: {run!r}")
        first, last = int(m.group(2)), int(m.group(3) or m.group(2))
        if first != len(names) + 1:
            raise AssertionError(f"runs out of order: {runs!r}")
        names += [m.group(1)] * (last - first + 1)
    return names


def parse_report(text: str) -> dict:
    """The fields of the example's report (the layout of cdr-cli's report)."""
    lines = text.splitlines()
    out = {"plans": {}, "diagnostics": {}}
    out["termination"] = re.match(r"Termination: (\w+)", lines[0]).group(1)
    i = lines.index(next(l for l in lines if l.startswith("Maneuver: ")))
    out["maneuver_line"] = lines[i]
    m = re.fullmatch(r"  cost (\S+), max PC (\S+), (safe|NOT SAFE)", lines[i + 1])
    out["cost"], out["max_pc"], out["safe"] = float(m.group(1)), float(m.group(2)), m.group(3) == "safe"
    for k, line in enumerate(lines):
        m = re.fullmatch(r"(Current|New) plan: (.+)", line)
        if m and m.group(2) != "the current plan":
            header = lines[k + 3].split()
            if header[:8] != "step mode x (m) y (m) z (m)".split():
                raise AssertionError(f"unexpected table header: {lines[k + 3]!r}")
            intruders = header[8:]
            pcs, marks = {n: [] for n in intruders}, {n: [] for n in intruders}
            row = k + 5
            while row < len(lines) and lines[row].strip():
                cells = lines[row].split()
                if cells[1] != "start":
                    for n, cell in zip(intruders, cells[5:]):
                        pcs[n].append(float(cell.rstrip("*")))
                        marks[n].append(cell.endswith("*"))
                row += 1
            out["plans"][m.group(1)] = {"modes": expand_runs(m.group(2)), "pc": pcs, "marks": marks}
    k = lines.index("Diagnostics")
    for line in lines[k + 1:]:
        if not line.startswith("  "):
            break
        key, value = re.fullmatch(r"  (.+?)\s{2,}(.+)", line).groups()
        out["diagnostics"][key] = value
    return out


class ExampleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess()

    @classmethod
    def tearDownClass(cls):
        cls.server.close()

    def run_in_process(self, *args: str) -> str:
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = load_example().main(list(args))
        self.assertEqual(code, 0, err.getvalue())
        return out.getvalue()

    def check_against_cli(self, name: str, *flags: str, subprocess: bool = False):
        """Runs the example on scenario `name` (as a subprocess, or its main() here) and
        compares what it prints with cdr-cli's JSON, and the golden answer without flags."""
        path = scenario(name)
        args = (path, "--server", self.server.target, *flags)
        if subprocess:
            run = run_example(*args)
            self.assertEqual(run.returncode, 0, run.stderr)
            text = run.stdout
        else:
            text = self.run_in_process(*args)
        got = parse_report(text)
        want = cli_json("resolve", path, *flags)
        self.assertEqual(got["termination"], unprefixed(want["termination"]))
        self.assertEqual(expand_runs(got["maneuver_line"][len("Maneuver: "):]),
                         want["maneuver"]["modeNames"])
        self.assertEqual(got["cost"], want["maneuver"]["cost"])
        self.assertEqual(got["safe"], want["safe"])
        self.assertAlmostEqual(got["max_pc"], want["maneuver"]["maxPc"], delta=5e-4)
        threshold = want["diagnostics"]["pcThreshold"]
        for title, key in (("Current", "currentPlan"), ("New", "maneuver")):
            if title not in got["plans"]:
                self.assertEqual(title, "New")  # printed as "New plan: the current plan"
                self.assertEqual(want["maneuver"]["modeIndices"],
                                 want["currentPlan"]["modeIndices"])
                continue
            plan = got["plans"][title]
            self.assertEqual(plan["modes"], want[key]["modeNames"])
            for intruder in want[key]["intruders"]:
                pcs = plan["pc"][intruder["intruderId"]]
                self.assertEqual(len(pcs), len(intruder["pc"]))
                tested = intruder.get("pcUpperBound", intruder["pc"])
                for shown, pc, upper, mark in zip(pcs, intruder["pc"], tested,
                                                  plan["marks"][intruder["intruderId"]]):
                    self.assertAlmostEqual(shown, pc, delta=5e-4)
                    self.assertEqual(mark, upper >= threshold)
        d, wd = got["diagnostics"], want["diagnostics"]
        self.assertEqual(d["algorithm"], unprefixed(wd["algorithm"]))
        self.assertEqual(d["PC method"], unprefixed(wd["pcMethod"]))
        self.assertEqual(int(d["search depth"]), int(wd["searchDepth"]))
        self.assertEqual(int(d["PC checks"]), int(wd["pcChecks"]))
        self.assertEqual(int(d["nodes"]), int(wd["nodes"]))
        self.assertEqual(int(d.get("samples R", 0)), wd.get("samples", 0))
        if "samples R" in d:  # the seed matters only where samples were drawn
            self.assertEqual(int(d["seed"]), int(wd.get("seed", 0)))
        self.assertEqual(d["safety guarantee"].split()[0],
                         wd["safetyGuarantee"].removeprefix("SAFETY_GUARANTEE_").lower()
                         .replace("_", " ").split()[0])
        if not flags:  # the project's reference answer (tests/scenarios/golden)
            golden = load_json(os.path.join(SOURCE_DIR, "tests/scenarios/golden", name + ".json"))
            self.assertEqual(got["termination"], unprefixed(golden["termination"]))
            self.assertEqual(expand_runs(got["maneuver_line"][len("Maneuver: "):]),
                             golden["maneuver"]["modeNames"])
            self.assertEqual(got["cost"], golden["maneuver"]["cost"])
        return got

    def test_prints_the_paper_maneuver_of_h1_2(self):
        got = self.check_against_cli("h1-2", subprocess=True)
        self.assertEqual(got["termination"], "RESOLVED")
        human = run_cli("resolve", scenario("h1-2")).stdout.splitlines()
        self.assertIn(got["maneuver_line"], human)  # cdr-cli's own wording of the maneuver

    def test_equals_cli_for_every_paper_scenario(self):
        for name in PAPER_SCENARIOS:
            with self.subTest(scenario=name):
                self.check_against_cli(name)

    def test_flags_override_the_file(self):
        got = self.check_against_cli("h1-2", "--seed", "3", "--algorithm", "cslva",
                                     "--pc-method", "monte-carlo")
        self.assertEqual(got["termination"], "NO_SAFE_MANEUVER")
        self.assertFalse(got["safe"])

    def test_bad_input_exits_2_naming_the_field(self):
        bad = load_json(scenario("h1-2"))
        bad["encounter"]["intruders"][0]["transitionProbabilities"][0] = 0.5
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.json")
            with open(path, "w") as f:
                json.dump(bad, f)
            run = run_example(path, "--server", self.server.target)
        self.assertEqual(run.returncode, 2, run.stdout)
        self.assertIn("INVALID_ARGUMENT", run.stderr)
        self.assertIn("encounter.intruders[0].transition_probabilities", run.stderr)
        self.assertEqual(run.stdout, "")

    def test_tiny_timeout_exits_1_with_deadline_exceeded(self):
        run = run_example(scenario("unavoidable"), "--server", self.server.target,
                          "--algorithm", "slva", "--timeout-s", "0.001")
        self.assertEqual(run.returncode, 1, run.stdout)
        self.assertIn("DEADLINE_EXCEEDED", run.stderr)


if __name__ == "__main__":
    unittest.main()
