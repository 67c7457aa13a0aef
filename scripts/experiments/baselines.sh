#!/usr/bin/env bash
# results/baselines/PLAN.md (issue 21): surf, mrn and pebble again on DMC cheetah run (100 labels)
# and walker walk (200), 5 seeds, 100k steps (arm 1); then quadruped walk (1000 labels) with
# pebble, seer, surf, mrn, sac, 3 seeds, 100k steps (arm 2, exploratory). A program pinned at a
# recorded commit (pin_build.sh into build-baselines/), nice 10, 1 thread, resumable and
# committed run by run (lib_runs.sh). ARM=dmc, ARM=quadruped or ARM=all (default); JOBS runs side
# by side (default 1). Restart it at the start of every session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=ad4105edd0a9096cfabdce5f35c670bec816dd85
export ROOT=results/baselines/runs TAG=baselines STEPS=100000
mkdir -p "$ROOT"
start_driver results/baselines/.driver.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-baselines)
export BIN
arm=${ARM:-all}
jobs=()
if [ "$arm" = dmc ] || [ "$arm" = all ]; then
  for seed in 1 2 3 4 5; do
    for task in dmc-cheetah-run dmc-walker-walk; do
      for method in pebble mrn surf; do
        # PLAN.md change 4: cheetah pebble seeds 1-3 are results/learning-unchanged's (the same
        # program and protocol), made by learning_unchanged.sh.
        if [ "$task" = dmc-cheetah-run ] && [ "$method" = pebble ] && [ "$seed" -le 3 ]; then continue; fi
        jobs+=("$task $method $seed pref.feedback_every=8000")
      done
    done
  done
fi
if [ "$arm" = quadruped ] || [ "$arm" = all ]; then
  for seed in 1 2 3; do
    for method in pebble seer surf mrn sac; do
      jobs+=("dmc-quadruped-walk $method $seed pref.feedback_every=7000")
    done
  done
fi
[ ${#jobs[@]} -gt 0 ] || { echo "ARM must be dmc, quadruped or all, got '$arm'" >&2; exit 2; }
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; run_one "$0" "$1" "$2" "${@:3}"'
