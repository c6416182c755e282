#!/usr/bin/env bash
# Regenerates docs/pictures/ from a build: one picture per paper scenario
# (cdr-cli resolve --svg, paper Figs. 2-4 style), one picture of a closed-loop
# run per paper scenario (cdr-sim --svg-dir: the first alert of the first run that
# alerts, and the paths flown; sim-<stem>.svg) and the chart of cdr-bench's
# Table IV (cdr-bench table --json | cdr-plot bench-chart). PNG copies too
# when rsvg-convert (Debian package librsvg2-bin) is on PATH; the build never
# needs it.
#
#   scripts/make_pictures.sh [BUILD_DIR]     (default: build; REPEATS=11 for the bench)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cli="$build/clients/cli/cdr-cli"
plot="$build/clients/plot/cdr-plot"
bench="$build/bench/cdr-bench"
sim="$build/clients/sim/cdr-sim"
out=docs/pictures
for tool in "$cli" "$plot" "$bench" "$sim"; do
  [[ -x "$tool" ]] || { echo "make_pictures: $tool not built" >&2; exit 2; }
done
png=false
if command -v rsvg-convert >/dev/null 2>&1; then png=true; else
  echo "make_pictures: rsvg-convert not on PATH (apt-get install librsvg2-bin): SVG only" >&2
fi
mkdir -p "$out"

for f in clients/scenarios/paper/*.json; do
  name=$(basename "$f" .json)
  args=(resolve "$f" --svg "$out/$name.svg")
  $png && args+=(--png "$out/$name.png")
  "$cli" "${args[@]}" >/dev/null
  echo "$out/$name.svg"
done

# cdr-sim writes <stem>.svg (and <stem>.png when rsvg-convert is on PATH).
sim_dir=$(mktemp -d)
table=$(mktemp)
trap 'rm -rf "$sim_dir" "$table"' EXIT
"$sim" --runs 3 --resolution on --svg-dir "$sim_dir" >/dev/null 2>"$sim_dir/log" ||
  { cat "$sim_dir/log" >&2; exit 1; }
for f in "$sim_dir"/*.svg; do
  name=$(basename "$f" .svg)
  mv "$f" "$out/sim-$name.svg"
  [[ -f "$sim_dir/$name.png" ]] && mv "$sim_dir/$name.png" "$out/sim-$name.png"
  echo "$out/sim-$name.svg"
done

repeats=${REPEATS:-11}
"$bench" table --json --repeats "$repeats" > "$table"
args=(bench-chart --input "$table" --svg "$out/table-iv.svg"
      --subtitle "cdr-bench table --repeats $repeats: medians of interleaved runs, $(nproc)-core machine; ours, not the paper's")
$png && args+=(--png "$out/table-iv.png")
"$plot" "${args[@]}"
echo "$out/table-iv.svg"
