#!/bin/bash
# odocal on a Slurm job array: array task i of n runs
#   odocal batch --shard=i/n --manifest=$ODOCAL_MANIFEST --jsonl=$ODOCAL_OUT/shard-i.jsonl
# and scripts/cluster/merge-shards puts the shards back into input order
# (docs/fleet.md "Slurm job array"). Tested by ctest cluster.slurm_array
# (tests/cluster/slurm_array_test.sh) on a one-node cluster on localhost.
#
#   ODOCAL_MANIFEST=fleet.txt ODOCAL_OUT=out sbatch --array=0-7 \
#     scripts/cluster/odocal-array.sbatch
#
# (sbatch passes its environment on by default; --export=ALL,VAR=... works
# too but delayed every task's launch by 8-14 s on the test cluster.)
#
# The array indices must be 0..n-1 (--array=0-7: n = SLURM_ARRAY_TASK_COUNT = 8).
# Environment: ODOCAL_MANIFEST (required), ODOCAL_OUT (default: out),
# ODOCAL (the binary, default: odocal on PATH), ODOCAL_ARGS (more batch flags,
# e.g. --methods=umbmark). Relative paths are relative to the job's working
# directory (sbatch --chdir, default: where sbatch ran), as are the manifest's.
#SBATCH --job-name=odocal-fleet
#SBATCH --cpus-per-task=1
#SBATCH --output=odocal-%A_%a.log
set -u
: "${ODOCAL_MANIFEST:?set ODOCAL_MANIFEST to the manifest (one dataset path a line)}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-N}"
out=${ODOCAL_OUT:-out}
mkdir -p "$out"
# shellcheck disable=SC2086  # ODOCAL_ARGS is a list of flags.
"${ODOCAL:-odocal}" batch --jobs="${SLURM_CPUS_PER_TASK:-1}" \
  --shard="$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --manifest="$ODOCAL_MANIFEST" --jsonl="$out/shard-$SLURM_ARRAY_TASK_ID.jsonl" \
  ${ODOCAL_ARGS:-}
status=$?
# 4: the shard's file is complete, some datasets failed (their "error" lines
# say why); retrying the task would not change that.
[[ $status -eq 4 ]] && exit 0
exit "$status"
