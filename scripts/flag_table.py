#!/usr/bin/env python3
"""The flag table of docs/operations.md, derived from each program's --help.

Usage:
  scripts/flag_table.py --check DOC BUILD_DIR   exit 1 (with a diff) when the table
                                                 in DOC is not what --help says
  scripts/flag_table.py --write DOC BUILD_DIR   rewrite the table in DOC

The table sits between the markers "<!-- flag-table" and "<!-- /flag-table -->".
One row per (program, flag): the program (with its subcommands), the flag, its
environment variable, its default and its meaning. Flag, environment variable and
meaning are --help's; so is the default when --help prints one. When --help prints
no default, the default cell is kept from DOC as written by hand (a new flag gets
"-" until someone fills it in). --check compares the whole table, so a flag added,
removed or renamed in a program, or a changed help text or default, fails it.
"""
import difflib
import os
import re
import subprocess
import sys

# (program, subcommand or None, path below the build folder). Subcommands of one
# program that share a flag with the same help text share one row.
PROGRAMS = [
    ("cdr-cli", "detect", "clients/cli/cdr-cli"),
    ("cdr-cli", "resolve", "clients/cli/cdr-cli"),
    ("cdr-cli", "detect-sector", "clients/cli/cdr-cli"),
    ("cdr-cli", "resolve-sector", "clients/cli/cdr-cli"),
    ("cdr-cli", "generate-sector", "clients/cli/cdr-cli"),
    ("cdr-server", None, "server/cdr-server"),
    ("cdr-load", None, "clients/load/cdr-load"),
    ("cdr-sim", None, "clients/sim/cdr-sim"),
    ("cdr-bench", "table", "bench/cdr-bench"),
    ("cdr-bench", "micro", "bench/cdr-bench"),
    ("cdr-bench", "pc-methods", "bench/cdr-bench"),
    ("cdr-bench", "exact-worst", "bench/cdr-bench"),
    ("cdr-bench", "scaling", "bench/cdr-bench"),
    ("cdr-bench", "sector", "bench/cdr-bench"),
    ("cdr-plot", "bench-chart", "clients/plot/cdr-plot"),
    ("cdr-geodetic", None, "clients/geodetic/cdr-geodetic"),
]
BEGIN = "<!-- flag-table"
END = "<!-- /flag-table -->"
HEADER = ("| program | flag | env | default | meaning |\n"
          "|---|---|---|---|---|\n")


def run_help(binary, sub):
    args = [binary] + ([sub] if sub else []) + ["--help"]
    out = subprocess.run(args, capture_output=True, text=True, timeout=30, check=False)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(args)} exited {out.returncode}: {out.stderr}")
    return out.stdout


def value_of(spec):
    """The value a flag takes, from CLI11's "TYPE[:CHECK][=DEFAULT]": the set of
    choices when there is one, else the type (" UINT"); "" for a switch."""
    spec = spec.rsplit("=", 1)[0] if "=" in spec else spec
    choices = re.search(r"\{[^}]*\}", spec)
    if choices:
        return " " + choices.group(0)
    word = spec.split(":")[0].split(" ")[0]
    return (" " + word) if word else ""


def parse_cli11(text):
    """[(flag with its value, short form, env, default or None, help)] from a CLI11
    --help."""
    lines = text.splitlines()
    try:
        start = lines.index("Options:") + 1
    except ValueError:
        return []
    flags = []
    for line in lines[start:]:
        if not line.strip():
            continue
        if re.match(r"^\S", line):
            break  # the next section (Subcommands:)
        m = re.match(r"^  (-\w,)?(--[\w-]+)(.*)$", line)
        env = None
        if m:
            # "(Env:NAME)" follows the value spec, before the help.
            em = re.search(r" \(Env:(\w+)\)", m.group(3))
            if em:
                env = em.group(1)
                m = re.match(r"^  (-\w,)?(--[\w-]+)(.*)$", line.replace(em.group(0), ""))
            # " TYPE[:CHECK][=DEFAULT]", then two or more spaces and the help
            # (or the help on the next lines when the first column is full).
            mm = re.match(r"^( [^ ].*?)?(?:\s{2,}(.*))?$", m.group(3))
            spec = (mm.group(1) or "").strip()
            help_text = (mm.group(2) or "").strip()
            default = spec.rsplit("=", 1)[1] if "=" in spec else None
            short = (m.group(1) or "").rstrip(",")
            flags.append([m.group(2) + value_of(spec), short, env, default, help_text])
        elif flags:
            flags[-1][4] = (flags[-1][4] + " " + line.strip()).strip()
    return [tuple(f) for f in flags if f[0] not in ("--help", "--version")]



def parse_server(text):
    """cdr-server's own --help: "  --name (ENV)" then "      help; default: X"."""
    flags = []
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"^  (--[\w-]+)(?: \((\w+)\))?$", line)
        if not m or m.group(1) in ("--help", "--version"):
            continue
        desc = lines[i + 1].strip() if i + 1 < len(lines) else ""
        default = None
        dm = re.match(r"^(.*); default: (.*)$", desc)
        if dm:
            desc, default = dm.group(1), dm.group(2)
            if default == '""':
                default = ""
        flags.append((m.group(1) + " VALUE", "", m.group(2), default, desc))
    return flags


SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def collect(build_dir):
    """{(program, flag): row} with rows in --help order."""
    rows = {}
    order = []
    for program, sub, rel in PROGRAMS:
        binary = os.path.join(build_dir, rel)
        if not os.path.exists(binary):
            raise SystemExit(f"{binary}: not built (build every target first)")
        text = run_help(binary, sub)
        parsed = parse_server(text) if program == "cdr-server" else parse_cli11(text)
        for flag, short, env, default, help_text in parsed:
            if default and SOURCE_DIR in default:  # the build's source tree, wherever it is
                default = default.replace(SOURCE_DIR, "<source>")
            key = (program, flag, help_text)
            if key not in rows:
                rows[key] = {"program": program, "subs": [], "flag": flag, "short": short,
                             "env": env, "default": default, "help": help_text}
                order.append(key)
            elif rows[key]["default"] != default:
                rows[key]["default"] = None  # differs per subcommand: written by hand
            if sub:
                rows[key]["subs"].append(sub)
    return [rows[k] for k in order]


def md(text):
    return text.replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")


def cell_program(row):
    return row["program"] + (" " + ", ".join(row["subs"]) if row["subs"] else "")


def cell_flag(row):
    return f"`{row['short']}`, `{row['flag']}`" if row["short"] else f"`{row['flag']}`"


def existing_defaults(doc_text):
    """{(program cell, flag cell): default cell} of the table now in the doc."""
    out = {}
    block = table_block(doc_text)
    for line in block.splitlines()[2:]:
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        if len(cells) == 5:
            out[(cells[0], cells[1])] = cells[3]
    return out


def render(rows, manual):
    lines = [HEADER]
    for r in rows:
        program, flag = cell_program(r), cell_flag(r)
        if r["default"] is not None:
            default = f"`{r['default']}`" if r["default"] != "" else "(none)"
        else:
            default = manual.get((program, flag), "-")
        env = f"`{r['env']}`" if r["env"] else ""
        lines.append(f"| {program} | {flag} | {env} | {default} | {md(r['help'])} |\n")
    return "".join(lines)


def table_block(doc_text):
    a = doc_text.find(BEGIN)
    b = doc_text.find(END)
    if a < 0 or b < 0:
        raise SystemExit(f"no '{BEGIN}' ... '{END}' markers in the document")
    a = doc_text.index("\n", a) + 1
    return doc_text[a:b]


def main(argv):
    if len(argv) != 4 or argv[1] not in ("--check", "--write"):
        print(__doc__)
        return 2
    mode, doc, build_dir = argv[1:]
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    want = render(collect(build_dir), existing_defaults(text))
    have = table_block(text)
    if mode == "--write":
        a = text.index("\n", text.find(BEGIN)) + 1
        b = text.find(END)
        with open(doc, "w", encoding="utf-8") as f:
            f.write(text[:a] + want + text[b:])
        print(f"{doc}: {want.count(chr(10)) - 2} flags")
        return 0
    if have == want:
        print(f"{doc}: the flag table matches --help ({want.count(chr(10)) - 2} flags)")
        return 0
    sys.stdout.writelines(difflib.unified_diff(have.splitlines(True), want.splitlines(True),
                                               f"{doc} (now)", "from --help"))
    print(f"\n{doc}: the flag table differs from the programs' --help; "
          f"run scripts/flag_table.py --write {doc} BUILD_DIR and fill in any '-' default")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
