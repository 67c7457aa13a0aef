#!/usr/bin/env bash
# The DMC experiment of results/dmc/PLAN.md: cheetah run (100 labels) and walker walk (200
# labels) × seer, pebble, sac × 5 seeds, the η sweep on cheetah run (η 0, 0.1, 1, 5, 10 ×
# seeds 1–3), and the exploratory seer-alpha-kl × both tasks × 5 seeds; 100k steps each, two single-thread runs side by side. Resumable: a finished run is
# skipped, a stopped one continues from its last checkpoint, a run without a checkpoint starts
# again. PHASE=main, PHASE=eta or PHASE=eta01 (issue 18: η = 0.1 and 0 to 5 seeds on both
# tasks) runs one part only; JOBS sets the runs side by side (default 2).
# Do not start a second driver while one runs: two processes would share a run directory.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
steps=100000
common="threads=1 train.steps=$steps train.checkpoint_keep=2 pref.feedback_every=8000 train.progress_seconds=600"
phase=${PHASE:-all}
mkdir -p results/dmc
start_driver results/dmc/.driver.lock
jobs=()
main_seed() {
  for task in dmc-cheetah-run dmc-walker-walk; do
    for method in seer pebble sac; do
      jobs+=("results/dmc/runs $task $method $1 -")
    done
  done
}
alpha_seed() {  # the exploratory arm of PLAN.md change 3
  for task in dmc-cheetah-run dmc-walker-walk; do
    jobs+=("results/dmc/runs $task seer-alpha-kl $1 -")
  done
}
eta_seed() {
  for eta in 0 0.1 1 5 10; do
    jobs+=("results/dmc/eta/eta$eta dmc-cheetah-run seer $1 $eta")
  done
}
# Issue 18: η = 0.1 (the continuous presets' new default) and η = 0 to 5 seeds on both tasks,
# in the η sweep's layout (method seer with seer.eta given, as the sweep's runs).
eta01_seed() {
  for task in dmc-cheetah-run dmc-walker-walk; do
    for eta in 0.1 0; do
      if [ "$task" = dmc-cheetah-run ] && [ "$1" -le 3 ]; then continue; fi  # the sweep has them
      jobs+=("results/dmc/eta/eta$eta $task seer $1 $eta")
    done
  done
}
# Order (PLAN.md changes 2, 3): main seed 1, η seed 1, seer-alpha-kl seed 1, main seeds 2-5,
# η seeds 2-3, seer-alpha-kl seeds 2-5.
case "$phase" in
  all)
    main_seed 1; eta_seed 1; alpha_seed 1
    for s in 2 3 4 5; do main_seed $s; done
    eta_seed 2; eta_seed 3
    for s in 2 3 4 5; do alpha_seed $s; done ;;
  main) for s in 1 2 3 4 5; do main_seed $s; done ;;
  eta) for s in 1 2 3; do eta_seed $s; done ;;
  eta01) for s in 1 2 3 4 5; do eta01_seed $s; done ;;
  *) echo "PHASE must be all, main, eta or eta01, got '$phase'" >&2; exit 2 ;;
esac

# The η = 0.1 runs of issue 18 use a program pinned at a recorded commit (they span sessions
# while the code changes); the earlier phases ran ./build/seer, whose commit each log.txt names.
bin=./build/seer
if [ "$phase" = eta01 ]; then
  bin=$(bash scripts/experiments/pin_build.sh 18e92775f6a652b2a97b800d7b2df89e2b4ac7c9 build-dmc-eta01)
fi

run_one() {
  local root=$1 task=$2 method=$3 seed=$4 eta=$5
  local dir=$root/$task/$method/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then
    return 0
  fi
  mkdir -p "$root"
  if [ -f "$dir/checkpoints/LATEST" ]; then
    nice -n 10 "$bin" train --resume "$dir" >> "$root/driver.log" 2>&1
  else
    rm -rf "$dir"
    local extra=""
    [ "$eta" != "-" ] && extra="seer.eta=$eta"
    # shellcheck disable=SC2086
    nice -n 10 "$bin" train task="$task" method="$method" seed="$seed" $common $extra \
      runs_dir="$root" name="seed$seed" >> "$root/driver.log" 2>&1
  fi
  echo "$(date -u +%FT%TZ) done $task $method $seed eta=$eta" >> "$root/driver.log"
  # A finished run's raw outputs are committed at once (checkpoints are ignored by git).
  if tail -n 1 "$dir/eval.csv" 2> /dev/null | grep -q "^$steps,"; then
    source scripts/experiments/lib_runs.sh
    commit_paths "$root/driver.log" "dmc ($root): finished $task $method seed$seed" "$dir"
  fi
}
export -f run_one
export steps common bin
printf '%s\n' "${jobs[@]}" | xargs -P "${JOBS:-2}" -L 1 bash -c 'run_one $0 $1 $2 $3 $4'
