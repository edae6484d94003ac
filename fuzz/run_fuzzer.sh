#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time from its seed corpus.
# Usage: fuzz/run_fuzzer.sh FUZZER_BINARY SEED_DIR SECONDS WORK_DIR [DICTIONARY]
# New inputs go to WORK_DIR/corpus (the seed directory is only read); a crash
# is saved as WORK_DIR/crash-* and makes this script fail.
set -euo pipefail
fuzzer=$1 seeds=$2 seconds=$3 work=$4
rm -rf "$work"
mkdir -p "$work/corpus"
dict=()
[[ -f "${5:-}" ]] && dict=(-dict="$5")
exec "$fuzzer" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$seeds"
