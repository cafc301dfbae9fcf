#!/bin/bash
# Sharded sloshfem sweep (or burn schedule) on a Slurm cluster: a job array runs one shard per
# task, and the task that completes the set merges them into the tables one unsharded run would
# write. Runs from any directory (paths are taken from the repository this script lives in).
#
#   bash examples/slurm/sweep_array.sh                    # submits the array (and a final check)
#   bash examples/slurm/sweep_array.sh local              # the same without Slurm, sequentially
#   bash examples/slurm/sweep_array.sh merge              # merge by hand; names missing shards
#
# Every task writes DIR/shard<K>/levels/level_<iiiii>.json (five digits, level_00000.json first)
# as each level finishes, so a task that was preempted or hit its time limit resumes where it
# stopped when resubmitted (`bash examples/slurm/sweep_array.sh resubmit K`): complete levels are
# skipped. Merging is chained to the tasks themselves rather than to an `afterok` dependency, which
# is never satisfied again once a task has failed: each task, when it finishes, merges if every
# shard is complete (under a lock, so two tasks finishing together merge once). A final job
# (`afterany`) reports the shards still missing, which is what to resubmit.
# Edit the variables below; SLOSHFEM must be reachable from the compute nodes.
#SBATCH --job-name=sloshfem-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
set -euo pipefail

# sbatch runs a copy of the script from its spool directory: the submitting call exports the
# repository's location to the tasks.
if [[ -z "${SLOSHFEM_REPO:-}" ]]; then
  SLOSHFEM_REPO=$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/../.." && pwd)
  export SLOSHFEM_REPO
fi
SCRIPT="$SLOSHFEM_REPO/examples/slurm/sweep_array.sh"
cd "$SLOSHFEM_REPO"
SLOSHFEM=${SLOSHFEM:-$SLOSHFEM_REPO/build/bin/sloshfem}
SHARDS=${SHARDS:-8}
OUT=${OUT:-out/sweep_cluster}
# The run to shard: any `sweep` or `vehicle --schedule` command line without --out/--shard.
RUN=${RUN:-"sweep data/tanks/capsule.yaml --fill 0.05:0.95:0.05 --by fraction"}

# The job's memory for the memory guard (sloshfem also reads Slurm's variables and the cgroup).
memory_option() {
  if [[ -n "${SLURM_MEM_PER_NODE:-}" ]]; then
    echo "--max-memory ${SLURM_MEM_PER_NODE}M"
  elif [[ -n "${SLURM_MEM_PER_CPU:-}" ]]; then
    echo "--max-memory $((SLURM_MEM_PER_CPU * ${SLURM_CPUS_PER_TASK:-1}))M"
  fi
}

# Shards without a finished shard.json (written after the shard's last level).
missing_shards() {
  for k in $(seq 1 "$SHARDS"); do [[ -f "$OUT/shard$k/shard.json" ]] || echo "$k"; done
}

merge() {
  local missing
  missing=$(missing_shards | tr '\n' ' ')
  if [[ -n "$missing" ]]; then
    echo "sweep_array.sh: shards not finished: $missing(resubmit each: bash $SCRIPT resubmit K)" >&2
    return 2
  fi
  local dirs=()
  for k in $(seq 1 "$SHARDS"); do dirs+=("$OUT/shard$k"); done
  # Exit 2 (and no tables) if a shard is missing, duplicated or from another input.
  "$SLOSHFEM" merge "${dirs[@]}" --out "$OUT/merged"
}

case "${1:-submit}" in
  submit)
    array=$(sbatch --parsable --array=1-"$SHARDS" --export=ALL "$SCRIPT" task)
    array=${array%%;*}  # --parsable prints "id;cluster" on multi-cluster sites
    sbatch --dependency=afterany:"$array" --job-name=sloshfem-check --export=ALL "$SCRIPT" check
    ;;
  resubmit)
    k=${2:?usage: $0 resubmit K}
    sbatch --array="$k" --export=ALL "$SCRIPT" task
    ;;
  task)
    k=${SLURM_ARRAY_TASK_ID:?run as an array task}
    # shellcheck disable=SC2086,SC2046  # RUN and the memory option are split on purpose
    "$SLOSHFEM" $RUN $(memory_option) --shard "$k/$SHARDS" --out "$OUT/shard$k" --quiet
    mkdir -p "$OUT"
    (
      flock 9
      if [[ -z "$(missing_shards)" && ! -f "$OUT/merged/sweep.json" && ! -f "$OUT/merged/schedule.json" ]]; then merge; fi
    ) 9>"$OUT/.merge.lock"
    ;;
  check)
    missing=$(missing_shards | tr '\n' ' ')
    if [[ -n "$missing" ]]; then
      echo "sweep_array.sh: shards not finished: $missing(resubmit each: bash $SCRIPT resubmit K; the last one merges)" >&2
      exit 2
    fi
    ;;
  local)
    # The same tasks and merge without Slurm, one after the other (to try the script).
    for k in $(seq 1 "$SHARDS"); do SLURM_ARRAY_TASK_ID=$k bash "$SCRIPT" task; done
    ;;
  merge)
    merge
    ;;
  *)
    echo "usage: $0 [submit|resubmit K|task|check|merge|local]" >&2
    exit 2
    ;;
esac
