#!/usr/bin/env bash
# clang-format (.clang-format) over every tracked C++ and proto file.
#   scripts/format.sh                     rewrite the files in place
#   scripts/format.sh --check             list the files that differ; exit 1 if any
#   scripts/format.sh --check --advisory  the same, but exit 0 (CI, until the tree
#                                         has been reformatted once)
# Needs clang-format (Debian package clang-format; scripts/bootstrap.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
check=0 advisory=0
for a in "$@"; do
  case "$a" in
    --check) check=1 ;;
    --advisory) advisory=1 ;;
    *) echo "usage: scripts/format.sh [--check [--advisory]]" >&2; exit 2 ;;
  esac
done
command -v clang-format >/dev/null || { echo "format: clang-format not found (apt-get install clang-format)" >&2; exit 2; }
mapfile -t files < <(git ls-files '*.cc' '*.h' '*.proto')
if [ "$check" -eq 0 ]; then
  clang-format -i "${files[@]}"
  echo "format: ${#files[@]} files formatted"
  exit 0
fi
differ=()
for f in "${files[@]}"; do
  clang-format "$f" | cmp -s - "$f" || differ+=("$f")
done
for f in "${differ[@]}"; do echo "format: $f differs from clang-format"; done
echo "format: ${#differ[@]} of ${#files[@]} files differ from .clang-format"
[ ${#differ[@]} -eq 0 ] || [ "$advisory" -eq 1 ] || exit 1
