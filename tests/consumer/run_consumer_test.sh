#!/usr/bin/env bash
# The installed-package test (ctest "consumer_against_installed_package"):
# installs the odocal build into a temporary prefix with `cmake --install`,
# configures and builds examples/consumer against that prefix only, runs it
# on a bundled dataset and checks that it prints exactly the result JSON
# that `odocal calibrate DATASET --json=FILE` writes.
#
# Usage: run_consumer_test.sh BUILD_DIR SOURCE_DIR ODOCAL_BINARY DATASET_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
odocal=$3
dataset=$4

tmp=$(mktemp -d "${TMPDIR:-/tmp}/odocal-consumer.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

step() { echo "consumer test: $*" >&2; }
run_logged() {  # run_logged LOG COMMAND...: the log is shown on failure.
  local log=$1
  shift
  if ! "$@" >"$log" 2>&1; then
    tail -n 60 "$log" >&2
    step "FAILED: $*"
    exit 1
  fi
}

step "cmake --install $build_dir --prefix $prefix"
run_logged "$tmp/install.log" cmake --install "$build_dir" --prefix "$prefix"
for f in include/odocal/odocal.h include/odocal/calibration.h \
         include/odocal/report.h; do
  [[ -f $prefix/$f ]] || { step "missing $prefix/$f"; exit 1; }
done
config=$(find "$prefix" -name odocalConfig.cmake -print -quit)
version=$(find "$prefix" -name odocalConfigVersion.cmake -print -quit)
[[ -n $config && -n $version ]] || { step "no odocalConfig(Version).cmake"; exit 1; }

step "configure + build examples/consumer against $prefix"
# Only the temporary prefix is searched for odocal: a package registry or
# the build tree must not satisfy find_package(odocal).
run_logged "$tmp/configure.log" cmake -S "$source_dir/examples/consumer" \
  -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
found=$(sed -n 's/^odocal_DIR:PATH=//p' "$tmp/build/CMakeCache.txt")
[[ $found == "$prefix"/* ]] || { step "odocal_DIR=$found is not in $prefix"; exit 1; }
run_logged "$tmp/build.log" cmake --build "$tmp/build" -j"${ODOCAL_JOBS:-2}"

step "run the consumer on $dataset"
"$tmp/build/odocal_consumer" "$dataset" >"$tmp/consumer.json"
"$odocal" calibrate "$dataset" --json="$tmp/calibrate.json" >/dev/null 2>&1
if ! cmp "$tmp/consumer.json" "$tmp/calibrate.json"; then
  diff "$tmp/consumer.json" "$tmp/calibrate.json" | head -n 20 >&2
  step "FAILED: the consumer's JSON differs from odocal calibrate --json"
  exit 1
fi
grep -q '"format": "odocal-result/1"' "$tmp/consumer.json" ||
  { step "FAILED: no odocal-result/1 object"; exit 1; }

step "a missing dataset is exit 3"
status=0
"$tmp/build/odocal_consumer" "$tmp/no-such-dataset" 2>/dev/null || status=$?
[[ $status -eq 3 ]] || { step "FAILED: exit $status, expected 3"; exit 1; }
step "passed"
