#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md change 4: seer on cheetah run at d327ebb (the program before
# ad4105e's vector outputs and Gumbel node in Q_xi/V_xi), seeds 1-3, 100k steps, made exactly as
# the cheetah part's after runs (the same command), into results/learning-unchanged/runs-d327ebb/.
# A program pinned at d327ebb (pin_build.sh into build-learning-unchanged-d327ebb/), nice 10,
# 1 thread, resumable and committed run by run (lib_runs.sh); JOBS runs side by side (default 1).
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=d327ebb5aedab57c938c31c1818fc02760590b7f
export ROOT=results/learning-unchanged/runs-d327ebb TAG=learning-unchanged-d327ebb STEPS=100000
mkdir -p "$ROOT"
start_driver results/learning-unchanged/.bisect.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-learning-unchanged-d327ebb)
export BIN
jobs=()
for seed in 1 2 3; do jobs+=("dmc-cheetah-run seer $seed pref.feedback_every=8000"); done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; run_one "$0" "$1" "$2" "${@:3}"'
