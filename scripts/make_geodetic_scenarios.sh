#!/usr/bin/env bash
# Writes clients/scenarios/paper-geodetic/*.json, the geodetic form of every
# clients/scenarios/paper/*.json, with the built cdr-geodetic. The reference
# (the ENU origin, where each scenario's ownship starts) is 50 N, 8.5 E,
# 30000 ft above the WGS-84 ellipsoid: a mid-latitude point, so that the
# meridians' convergence shows in the intruders' true tracks.
# tests/scenarios/geodetic_scenarios_test.cc checks that the files are what
# this writes and that each answers as its original.
# Usage: scripts/make_geodetic_scenarios.sh [CDR_GEODETIC]
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${1:-build/clients/geodetic/cdr-geodetic}
reference=0,-30,30000
mkdir -p clients/scenarios/paper-geodetic
for f in clients/scenarios/paper/*.json; do
  name=$(basename "$f")
  "$tool" --reference "$reference" \
    --note "Geodetic form of clients/scenarios/paper/$name (scripts/make_geodetic_scenarios.sh, reference $reference ft): the same answers." \
    "$f" > "clients/scenarios/paper-geodetic/$name"
done
echo "wrote $(ls clients/scenarios/paper-geodetic | wc -l) geodetic scenarios"
