#!/usr/bin/env bash
# The CraftEnv experiment of results/craftenv/PLAN.md (issue 22): seer, pebble and pebble-dqn
# with 1000 labels, and sac on the true reward, on craft-strip-alternate, craft-block-alternate
# and craft-two-story-alternate (the cars in turns: PLAN.md change 5), 5 seeds, 1M steps each. A
# program pinned at a recorded commit (pin_build.sh into build-craftenv/), two runs side by side
# (JOBS), nice 10, 1 thread, resumable (see lib_runs.sh). Restart it at the start of every
# session. Only one driver runs at a time.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=3c38ae179e8fea5b7199c5a65a53d758ea43d588
export ROOT=results/craftenv/runs TAG=craftenv
mkdir -p "$ROOT"
start_driver results/craftenv/.driver.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-craftenv)
export BIN

# Seed by seed (seed 1's twelve runs first: change 5's cost check); each line: steps task method
# seed.
jobs=()
for seed in 1 2 3 4 5; do
  for task in craft-strip craft-block craft-two-story; do
    for method in seer pebble pebble-dqn sac; do jobs+=("1000000 $task-alternate $method $seed"); done
  done
done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-2}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; STEPS=$0 run_one "$1" "$2" "$3" train.eval_episodes=20'
