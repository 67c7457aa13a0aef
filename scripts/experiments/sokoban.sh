#!/usr/bin/env bash
# The Sokoban experiment of results/sokoban/PLAN.md: 2 tasks × 6 methods × 5 seeds, 300k steps
# each, two single-thread runs side by side. Resumable: a finished run is skipped, a stopped one
# continues from its last checkpoint, a run without a checkpoint starts again.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=results/sokoban/runs
steps=300000
# Optional filters: METHODS="seer pebble-dqn" and SEEDS="1 2" restrict the set; JOBS sets the
# number of runs side by side (default 2).
methods=${METHODS:-"seer pebble pebble-dqn sac seer-no-smoothing seer-no-reg"}
seeds=${SEEDS:-"1 2 3 4 5"}
jobs=()
for seed in $seeds; do
  for task in sokoban-push-5x5-1 sokoban-push-5x5-2; do
    for method in $methods; do
      jobs+=("$task $method $seed")
    done
  done
done

run_one() {
  local task=$1 method=$2 seed=$3
  local dir=$root/$task/$method/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then
    return 0
  fi
  if [ -f "$dir/checkpoints/LATEST" ]; then
    nice -n 10 ./build/seer train --resume "$dir" >> "$root/driver.log" 2>&1
  else
    rm -rf "$dir"
    nice -n 10 ./build/seer train task="$task" method="$method" seed="$seed" threads=1 \
      train.steps=$steps train.checkpoint_keep=2 runs_dir=$root name="seed$seed" \
      train.progress_seconds=600 >> "$root/driver.log" 2>&1
  fi
  echo "$(date -u +%FT%TZ) done $task $method $seed" >> "$root/driver.log"
}
export -f run_one
export root steps
mkdir -p "$root"
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c 'run_one $0 $1 $2'
