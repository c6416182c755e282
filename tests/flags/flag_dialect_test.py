#!/usr/bin/env python3
"""The flag dialect (docs/operations.md#flag-dialect), checked on the built programs.

Usage: flag_dialect_test.py SOURCE_DIR BUILD_DIR

1. Every program's --help (every subcommand's) lists only dialect names:
   durations end in -s (never -ms, never a bare --timeout), memory sizes in -mb or
   -bytes, --json is a switch (JSON on stdout), output files are --*-out FILE,
   input request files are --scenario FILE (repeatable) and folders
   --scenario-dir DIR, a server address is --server, a PC method --pc-method with
   the API's words, and every environment fallback is CDR_ + the flag in upper
   snake case. No old spelling is listed.
2. Each old spelling still works for one release: the program does what the new
   spelling does (same exit code, same output) and prints one line on stderr that
   names the new flag.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

SOURCE, BUILD = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SOURCE, "scripts"))
import flag_table  # noqa: E402  (the --help parsers of the flag table)

# Spellings that name a concept the dialect spells otherwise.
OLD_SPELLINGS = {
    "--target": "--server", "--scenarios": "--scenario or --scenario-dir",
    "--timeout": "--timeout-s", "--deadline-ms": "--deadline-s", "--deadline": "--deadline-s",
    "--max-seconds": "--cell-budget-s", "--method": "--pc-method", "--methods": "--pc-method",
    "--seeds": "--sectors", "--markdown": "--markdown-out",
}
DURATION = re.compile(r"timeout|deadline|duration|period|budget-s|interval|delay")
SIZE = re.compile(r"memory|bytes|size")
PC_METHODS = {"monte-carlo", "confidence", "exact"}

failures = []


def fail(message):
    failures.append(message)


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=60, check=False, **kw)


def binary(rel):
    return os.path.join(BUILD, rel)


def check_help():
    seen = 0
    for program, sub, rel in flag_table.PROGRAMS:
        where = program + (" " + sub if sub else "")
        text = flag_table.run_help(binary(rel), sub)
        rows = (flag_table.parse_server(text) if program == "cdr-server"
                else flag_table.parse_cli11(text))
        if not rows:
            fail(f"{where}: no flags parsed from --help")
        for flag_spec, _short, env, _default, help_text in rows:
            seen += 1
            name = flag_spec.split(" ")[0]
            value = flag_spec[len(name):].strip()
            bare = name[2:]
            if name in OLD_SPELLINGS:
                fail(f"{where}: {name} listed; the dialect says {OLD_SPELLINGS[name]}")
            if bare.endswith("-ms") or "seconds" in bare:
                fail(f"{where}: {name}: durations are in seconds, suffix -s")
            if DURATION.search(bare) and not bare.endswith("-s"):
                fail(f"{where}: {name} is a duration without the -s suffix")
            if SIZE.search(bare) and not re.search(r"-(mb|bytes)$", bare):
                fail(f"{where}: {name} is a size without the -mb or -bytes suffix")
            if name == "--json" and value:
                fail(f"{where}: --json takes a value ({value}); it is a switch (a path: --json-out)")
            if "scenario" in bare and name not in ("--scenario", "--scenario-dir"):
                fail(f"{where}: {name}: input files are --scenario FILE, folders --scenario-dir")
            if name == "--scenario" and program != "cdr-server":
                line = next((l for l in text.splitlines() if l.startswith("  --scenario ")), "")
                if "..." not in line:
                    fail(f"{where}: --scenario is not repeatable ({line.strip()!r})")
            if bare in ("target", "address", "endpoint", "addr"):
                fail(f"{where}: {name}: a server address is --server HOST:PORT")
            if name == "--pc-method" and value.startswith("{"):
                words = set(re.findall(r"[\w-]+", value))
                if not words <= PC_METHODS:
                    fail(f"{where}: --pc-method words {sorted(words - PC_METHODS)} are not the API's")
            if env and env != "CDR_" + bare.upper().replace("-", "_"):
                fail(f"{where}: {name} falls back to {env}, not CDR_{bare.upper().replace('-', '_')}")
            if re.search(r"(^|-)out$", bare) is None and "write" in help_text.lower() \
                    and value == "TEXT" and name not in ("--svg", "--png", "--svg-dir", "--port-file"):
                fail(f"{where}: {name} writes a file: output files are --*-out FILE")
        # The connection flags fall back to the environment in every client.
        if program in ("cdr-cli", "cdr-load") and sub in (None, "detect", "resolve",
                                                           "detect-sector", "resolve-sector"):
            envs = {r[0].split(" ")[0]: r[2] for r in rows}
            for name in ("--server", "--tls-ca", "--tls-cert", "--tls-key"):
                if envs.get(name) is None:
                    fail(f"{where}: {name} has no environment fallback")
    return seen


def without_deprecation(stderr, old, new):
    lines = stderr.splitlines()
    warned = [l for l in lines if f"{old} is deprecated, use {new}" in l]
    rest = [l for l in lines if l not in warned]
    return len(warned), "\n".join(rest)


def same_as_new(title, program, old_args, new_args, old, new, compare_output=True):
    """Runs old_args and new_args: same exit code, same stdout (when asked), the
    same stderr but for exactly one deprecation line naming `new`."""
    a, b = run([binary(program)] + old_args), run([binary(program)] + new_args)
    warned, rest = without_deprecation(a.stderr, old, new)
    if warned != 1:
        fail(f"{title}: {warned} deprecation lines naming {new} for {old} (stderr: {a.stderr!r})")
    if a.returncode != b.returncode:
        fail(f"{title}: exit {a.returncode} with {old}, {b.returncode} with {new}")
    if compare_output and rest != b.stderr.rstrip("\n"):
        fail(f"{title}: stderr differs: {rest!r} vs {b.stderr!r}")
    if compare_output and a.stdout != b.stdout:
        fail(f"{title}: stdout differs")
    return a


def check_old_spellings():
    paper = os.path.join(SOURCE, "clients", "scenarios", "paper")
    h11 = os.path.join(paper, "h1-1.json")
    same_as_new("cdr-cli --timeout", "clients/cli/cdr-cli",
                ["resolve", h11, "--server", "127.0.0.1:1", "--timeout", "0.5"],
                ["resolve", h11, "--server", "127.0.0.1:1", "--timeout-s", "0.5"],
                "--timeout", "--timeout-s")
    same_as_new("cdr-load --target", "clients/load/cdr-load",
                ["--target", "127.0.0.1:1", "--requests", "1", "--connect-timeout-s", "0.2"],
                ["--server", "127.0.0.1:1", "--requests", "1", "--connect-timeout-s", "0.2"],
                "--target", "--server")
    same_as_new("cdr-load --scenarios", "clients/load/cdr-load",
                ["--server", "127.0.0.1:1", "--scenarios", h11 + ",/nonexistent/x.json"],
                ["--server", "127.0.0.1:1", "--scenario", h11, "--scenario", "/nonexistent/x.json"],
                "--scenarios", "--scenario")
    same_as_new("cdr-load --deadline-ms", "clients/load/cdr-load",
                ["--server", "127.0.0.1:1", "--deadline-ms", "0.1"],
                ["--server", "127.0.0.1:1", "--deadline-s", "0.0001"],
                "--deadline-ms", "--deadline-s")
    same_as_new("cdr-bench --scenarios", "bench/cdr-bench",
                ["table", "--scenarios", "/nonexistent"], ["table", "--scenario-dir", "/nonexistent"],
                "--scenarios", "--scenario-dir")
    same_as_new("cdr-bench --method", "bench/cdr-bench",
                ["sector", "--method", "nonsense"], ["sector", "--pc-method", "nonsense"],
                "--method", "--pc-method")
    same_as_new("cdr-sim --svg", "clients/sim/cdr-sim",
                ["--runs", "1", "--svg", "/dev/null/pictures"],
                ["--runs", "1", "--svg-dir", "/dev/null/pictures"], "--svg", "--svg-dir")
    # cdr-sim --json PATH (now --json-out PATH): the report is written there and the
    # markdown table still goes to stdout; --json - (now --json) prints the JSON.
    # (The reports' wall times differ from run to run: outputs are not compared.)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "report.json")
        sim = ["--scenario", h11, "--runs", "1", "--threads", "1", "--resolution", "off"]
        r = same_as_new("cdr-sim --json PATH", "clients/sim/cdr-sim", sim + ["--json", out],
                        sim + ["--json-out", os.path.join(tmp, "new.json")], "--json",
                        "--json-out", compare_output=False)
        try:
            with open(out, encoding="utf-8") as f:
                if json.load(f)["runs"] != 1:
                    fail("cdr-sim --json PATH: the report does not say runs 1")
        except (OSError, ValueError, KeyError) as e:
            fail(f"cdr-sim --json PATH: no JSON report at PATH ({e})")
        if "| H1:1 | off | 1 |" not in r.stdout:
            fail(f"cdr-sim --json PATH: no markdown table on stdout: {r.stdout!r}")
        r = run([binary("clients/sim/cdr-sim")] + sim + ["--json", "-"])
        try:
            json.loads(r.stdout)
        except ValueError:
            fail(f"cdr-sim --json -: stdout is not the JSON report: {r.stdout[:200]!r}")
        if "--json is deprecated" not in r.stderr:
            fail("cdr-sim --json -: no deprecation line")
        r = run([binary("clients/sim/cdr-sim")] + sim + ["--json"])
        if r.returncode != 0 or "deprecated" in r.stderr:
            fail(f"cdr-sim --json: exit {r.returncode}, stderr {r.stderr!r}")
        try:
            json.loads(r.stdout)
        except ValueError:
            fail(f"cdr-sim --json: stdout is not the JSON report: {r.stdout[:200]!r}")


def main():
    flags = check_help()
    check_old_spellings()
    for f in failures:
        print("FAIL:", f)
    print(f"{flags} flags of {len(flag_table.PROGRAMS)} programs and subcommands checked; "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
