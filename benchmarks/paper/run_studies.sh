#!/bin/sh
# Reproduces the seed paper's simulation studies (docs/results.md):
#   benchmarks/paper/run_studies.sh [BUILD_DIR [STUDY...]]
# STUDY: fig3 fig4 fig5 table2 efficiency (default: all). Builds the
# paper_studies target in BUILD_DIR (default: build) and writes
# docs/results/<study>.{svg,json,md}. Seeded: the output is the same on
# every run. About 3 minutes on 2 cores (efficiency's 16 m square dominates).
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
[ $# -gt 0 ] && shift
studies=${*:-fig3 fig4 fig5 table2 efficiency}
cmake --build "$build" -j2 --target paper_studies
out=$root/docs/results
mkdir -p "$out"
for study in $studies; do
  case $study in
    fig5 | efficiency) trials=2000 ;;
    table2) trials=1000 ;;
    *) trials=1 ;;  # Noise-free studies: one trial is exact.
  esac
  echo "== $study ($trials trials)" >&2
  "$build/benchmarks/paper/paper_studies" "$study" --out="$out" \
    --trials="$trials" --jobs=2 --seed=1 > "$out/$study.md"
  cat "$out/$study.md"
done
