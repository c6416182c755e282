"""Every complete request example in the documentation is a valid request.

Usage: check_json_examples.py SOURCE_DIR CDR_CLI

Takes each ```json block of README.md and docs/*.md that holds a whole request
(starts with {"encounter" and elides nothing with "...") and runs
`cdr-cli resolve FILE --json` on it: it must exit 0 with a termination. Prints
one line per example; exits 1 if any fails."""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile


def examples(root):
    files = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    for path in files:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        for m in re.finditer(r"^```json\n(.*?)^```", text, re.S | re.M):
            block = m.group(1)
            if block.lstrip().startswith('{"encounter"') and "..." not in block:
                line = text[:m.start()].count("\n") + 1
                yield os.path.relpath(path, root), line, block


def main(argv):
    root, cli = argv[1], argv[2]
    failed = 0
    count = 0
    with tempfile.TemporaryDirectory() as d:
        for path, line, block in examples(root):
            count += 1
            request = os.path.join(d, "request.json")
            with open(request, "w") as f:
                f.write(block)
            run = subprocess.run([cli, "resolve", request, "--json"], capture_output=True,
                                 text=True, timeout=60, check=False)
            ok = run.returncode == 0 and "termination" in json.loads(run.stdout or "{}")
            print(f"{path}:{line}: {'ok, ' + json.loads(run.stdout)['termination'] if ok else 'FAILED: ' + run.stderr.strip()}")
            failed += not ok
    if count == 0:
        print("no complete request example found")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
