#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md change 5: seer on cheetah run at 22bf70e (ad4105e's Q_xi/V_xi
# vector outputs and Gumbel node undone; SAC's changes kept), seeds 1-5, 100k steps, made exactly
# as the cheetah part's after runs (the same command), into results/learning-unchanged/
# runs-qxi-undone/. A program pinned at that commit (pin_build.sh into
# build-learning-unchanged-qxi-undone/), nice 10, 1 thread, resumable and committed run by run
# (lib_runs.sh); JOBS runs side by side (default 1).
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=22bf70ef5c7c2709fa0205a280bf5c7fe66a8b71
export ROOT=results/learning-unchanged/runs-qxi-undone TAG=learning-unchanged-qxi-undone
export STEPS=100000
mkdir -p "$ROOT"
start_driver results/learning-unchanged/.recheck.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-learning-unchanged-qxi-undone)
export BIN
jobs=()
for seed in 1 2 3 4 5; do jobs+=("dmc-cheetah-run seer $seed pref.feedback_every=8000"); done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; run_one "$0" "$1" "$2" "${@:3}"'
