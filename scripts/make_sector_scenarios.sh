#!/usr/bin/env bash
# Writes the bundled sector files (clients/scenarios/sector/) with the sector
# generator: 10, 50 and 100 aircraft in a 200 km square with 2, 5 and 8
# seeded conflicting pairs. Same cdr-cli => the same files
# (tests/cli/sector_cli_test.cc checks that they are what this writes).
#   scripts/make_sector_scenarios.sh [path/to/cdr-cli]
set -euo pipefail
cd "$(dirname "$0")/.."
cli=${1:-build/clients/cli/cdr-cli}
out=clients/scenarios/sector
mkdir -p "$out"
while read -r name aircraft conflicts; do
  "$cli" generate-sector --seed 1 --aircraft "$aircraft" --conflicts "$conflicts" \
    --side-km 200 --out "$out/$name.json"
done <<'LIST'
sector-10 10 2
sector-50 50 5
sector-100 100 8
LIST
