#!/usr/bin/env bash
# The CraftEnv experiment of results/craftenv/PLAN.md (issue 22): seer, pebble-dqn, pebble and
# sac on craft-strip, craft-block and craft-two-story, 5 seeds, 1000 labels; strip's seer and
# pebble to 1M steps, every other run to 300k. A program pinned at a recorded commit
# (pin_build.sh into build-craftenv/), two runs side by side (JOBS), nice 10, 1 thread, resumable
# (see lib_runs.sh). Restart it at the start of every session. Only one driver runs at a time.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=3c38ae179e8fea5b7199c5a65a53d758ea43d588
export ROOT=results/craftenv/runs TAG=craftenv
mkdir -p "$ROOT"
start_driver results/craftenv/.driver.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-craftenv)
export BIN

# Seed by seed; within a seed the short strip runs, then the long ones (PLAN.md change 3); each
# line: steps task method seed. The seer run of seed 1 started first, before change 3.
jobs=("1000000 craft-strip seer 1")
for seed in 1 2 3 4 5; do
  jobs+=("300000 craft-strip pebble-dqn $seed" "300000 craft-strip sac $seed")
  [ "$seed" = 1 ] || jobs+=("1000000 craft-strip seer $seed")  # seed 1's is the first job
  jobs+=("1000000 craft-strip pebble $seed")
  for task in craft-block craft-two-story; do
    for method in seer pebble-dqn pebble sac; do jobs+=("300000 $task $method $seed"); done
  done
done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-2}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; STEPS=$0 run_one "$1" "$2" "$3" train.eval_episodes=20'
