#!/usr/bin/env bash
# Regenerates tests/scenarios/golden/*.json from the built cdr-cli: the
# best-first response to every paper scenario, wall times removed. Run after a
# deliberate change of the engine's answers, and say why in the commit.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build/clients/cli/cdr-cli}
for f in clients/scenarios/paper/*.json; do
  name=$(basename "$f")
  "$cli" resolve "$f" --json | /usr/bin/env python3 -c '
import json, sys
r = json.load(sys.stdin)
r.get("diagnostics", {}).pop("timing", None)
json.dump(r, sys.stdout, indent=2, sort_keys=True)
print()' > "tests/scenarios/golden/$name"
done
echo "updated $(ls tests/scenarios/golden | wc -l) golden files"
