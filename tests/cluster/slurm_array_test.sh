#!/usr/bin/env bash
# ctest cluster.slurm_array: scripts/cluster/odocal-array.sbatch on a real
# one-node Slurm cluster on localhost (scripts/cluster/local-slurm), 4 array
# tasks over a manifest of 20 simulated robots and one broken dataset, the
# shards merged by scripts/cluster/merge-shards; the merged file must equal one
# single-process `odocal batch` byte for byte.
#
# Usage: slurm_array_test.sh ODOCAL SOURCE_DIR
# Exit: 0 pass, 1 fail, 77 skipped (the cluster cannot be started here; the
# reason is printed). Every daemon started is stopped by pid, also on failure.
set -euo pipefail
odocal=$(realpath "$1")
src=$(realpath "$2")
shards=4
robots=20
timeout_s=90

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

work=$(mktemp -d /tmp/odocal-slurm-test.XXXXXX)
cleanup() {
  local status=$?
  if [[ -n "${job:-}" ]]; then scancel "$job" 2>/dev/null || true; fi
  "$src/scripts/cluster/local-slurm" stop "$work/cluster" || true
  if [[ $status -eq 0 || $status -eq 77 ]]; then
    rm -rf "$work"
  else
    echo "kept $work for inspection" >&2
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 143' TERM INT  # so that the EXIT trap runs on ctest's timeout too

# The fleet: robots with known, different errors, and one broken dataset
# (its error line must come back in its place too).
mkdir -p "$work/fleet"
for ((k = 0; k < robots; k++)); do
  "$odocal" simulate --out="$work/fleet/robot-$k" --runs_per_direction=3 \
    --e_b="$(awk -v k="$k" 'BEGIN { printf "%.4f", 0.98 + 0.002 * k }')" \
    --e_d="$(awk -v k="$k" 'BEGIN { printf "%.4f", 1.01 - 0.001 * k }')" \
    --endpoint_std_m=0.002 --seed="$((k + 1))" >/dev/null 2>&1
done
mkdir -p "$work/fleet/broken"
echo "not: [valid" >"$work/fleet/broken/dataset.yaml"
{
  for ((k = 0; k < robots; k++)); do
    echo "fleet/robot-$k"
    ((k == 7)) && echo "fleet/broken"
  done
} >"$work/fleet.txt"
entries=$(wc -l <"$work/fleet.txt")

# The truth: one process, one job.
status=0
(cd "$work" && "$odocal" batch --manifest=fleet.txt --jsonl=single.jsonl 2>single.log) ||
  status=$?
[[ $status -eq 4 ]] || fail "single batch exited $status, expected 4 (one broken dataset)"
[[ $(wc -l <"$work/single.jsonl") -eq $entries ]] || fail "single batch: not $entries lines"

# The cluster (exit 77 from local-slurm: skip, with its reason).
fleet_s=$SECONDS
status=0
"$src/scripts/cluster/local-slurm" start "$work/cluster" || status=$?
[[ $status -eq 0 ]] || {
  echo "SKIP: no Slurm cluster on localhost (exit $status from local-slurm)" >&2
  exit "$status"
}
export SLURM_CONF=$work/cluster/slurm.conf
cluster_s=$((SECONDS - fleet_s))

started=$SECONDS
mkdir -p "$work/logs"  # sbatch does not create the --output directory
# The settings travel in sbatch's environment (its default --export=ALL):
# --export=ALL,VAR=... delays every task's launch by 8-14 s here (docs/fleet.md).
job=$(cd "$work" && ODOCAL=$odocal ODOCAL_MANIFEST=fleet.txt ODOCAL_OUT=out \
  sbatch --parsable --array="0-$((shards - 1))" --chdir="$work" \
  --output="$work/logs/odocal-%A_%a.log" "$src/scripts/cluster/odocal-array.sbatch")
echo "submitted job array $job ($shards tasks, $entries datasets)"

# Wait until no task of the array is pending or running (scontrol keeps the
# finished records for MinJobAge = 600 s; no accounting needed).
states=""
while ((SECONDS - started < timeout_s)); do
  states=$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' \n' ' ')
  if ! grep -Eq 'PENDING|RUNNING|CONFIGURING|COMPLETING' <<<"$states"; then break; fi
  sleep 0.5
done
elapsed=$((SECONDS - started))
echo "array states after ${elapsed} s: $states"
[[ "$states" == *"$shards JobState=COMPLETED"* ]] ||
  fail "after ${elapsed} s (limit $timeout_s s) the tasks are not all COMPLETED: $states; logs in $work/logs"
job_done=$job
job=""

shard_files=()
for ((i = 0; i < shards; i++)); do shard_files+=("$work/out/shard-$i.jsonl"); done
"$src/scripts/cluster/merge-shards" "${shard_files[@]}" >"$work/merged.jsonl"
cmp "$work/single.jsonl" "$work/merged.jsonl" ||
  fail "merged Slurm output differs from the single batch (diff $work/single.jsonl $work/merged.jsonl)"
grep -q '"error"' "$work/merged.jsonl" || fail "the broken dataset's error line is missing"

# merge-shards refuses a missing, misordered or truncated shard instead of
# misplacing lines.
rejects() {
  ! "$src/scripts/cluster/merge-shards" "$@" >/dev/null 2>&1
}
rejects --entries="$entries" "${shard_files[@]:1}" || fail "merge-shards accepted a missing shard 0"
rejects "${shard_files[3]}" "${shard_files[@]:0:3}" || fail "merge-shards accepted misordered shards"
head -n -1 "${shard_files[2]}" >"$work/truncated.jsonl"
rejects --entries="$entries" "${shard_files[@]:0:2}" "$work/truncated.jsonl" "${shard_files[3]}" ||
  fail "merge-shards accepted a truncated shard"
"$src/scripts/cluster/merge-shards" --entries="$entries" "${shard_files[@]}" | cmp - "$work/merged.jsonl" ||
  fail "merge-shards --entries=$entries gave another merge"

echo "PASS: job array $job_done: $shards tasks, $entries datasets, merged == single batch" \
  "($(wc -c <"$work/merged.jsonl") bytes); ${fleet_s} s to simulate and run the single batch," \
  "${cluster_s} s to start the cluster, ${elapsed} s from sbatch to all COMPLETED"
