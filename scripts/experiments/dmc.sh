#!/usr/bin/env bash
# The DMC experiment of results/dmc/PLAN.md: cheetah run (100 labels) and walker walk (200
# labels) × seer, pebble, sac × 5 seeds, then the η sweep on cheetah run (η 0, 0.1, 1, 5, 10 ×
# seeds 1–3); 100k steps each, two single-thread runs side by side. Resumable: a finished run is
# skipped, a stopped one continues from its last checkpoint, a run without a checkpoint starts
# again. PHASE=main or PHASE=eta runs one part only; JOBS sets the runs side by side (default 2).
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=100000
common="threads=1 train.steps=$steps train.checkpoint_keep=1 pref.feedback_every=8000 train.progress_seconds=600"
phase=${PHASE:-all}
jobs=()
if [ "$phase" = all ] || [ "$phase" = main ]; then
  for seed in 1 2 3 4 5; do
    for task in dmc-cheetah-run dmc-walker-walk; do
      for method in seer pebble sac; do
        jobs+=("results/dmc/runs $task $method $seed -")
      done
    done
  done
fi
if [ "$phase" = all ] || [ "$phase" = eta ]; then
  for seed in 1 2 3; do
    for eta in 0 0.1 1 5 10; do
      jobs+=("results/dmc/eta/eta$eta dmc-cheetah-run seer $seed $eta")
    done
  done
fi

run_one() {
  local root=$1 task=$2 method=$3 seed=$4 eta=$5
  local dir=$root/$task/$method/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then
    return 0
  fi
  mkdir -p "$root"
  if [ -f "$dir/checkpoints/LATEST" ]; then
    nice -n 10 ./build/seer train --resume "$dir" >> "$root/driver.log" 2>&1
  else
    rm -rf "$dir"
    local extra=""
    [ "$eta" != "-" ] && extra="seer.eta=$eta"
    # shellcheck disable=SC2086
    nice -n 10 ./build/seer train task="$task" method="$method" seed="$seed" $common $extra \
      runs_dir="$root" name="seed$seed" >> "$root/driver.log" 2>&1
  fi
  echo "$(date -u +%FT%TZ) done $task $method $seed eta=$eta" >> "$root/driver.log"
}
export -f run_one
export steps common
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c 'run_one $0 $1 $2 $3 $4'
