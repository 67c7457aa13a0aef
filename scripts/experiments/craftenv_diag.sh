#!/usr/bin/env bash
# CraftEnv's control diagnostic (results/craftenv/PLAN.md change 4): with the true reward, does
# any agent of the pinned program build beyond one block on craft-strip, and does the control
# option (joint 225 actions, cars in turns, one car) decide it? dqn and sac, seed 1, 300k steps,
# on craft-strip, craft-strip-alternate and craft-strip-single. craft-strip's sac seed 1 is the
# experiment's own run (runs/), not repeated. Same pin, settings and evaluation as craftenv.sh;
# resumable (lib_runs.sh); one driver at a time; restart it at the start of a session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=3c38ae179e8fea5b7199c5a65a53d758ea43d588
export TAG=craftenv-diag
mkdir -p results/craftenv/diagnostic/runs
start_driver results/craftenv/.diag.lock
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-craftenv)
export BIN
# each line: runs folder, steps, task, method, seed
jobs=("results/craftenv/runs 300000 craft-strip sac 1")
for task in craft-strip craft-strip-alternate craft-strip-single; do
  for method in dqn sac; do
    [ "$task/$method" = craft-strip/sac ] || jobs+=("results/craftenv/diagnostic/runs 300000 $task $method 1")
  done
done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-2}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; ROOT=$0 STEPS=$1 run_one "$2" "$3" "$4" train.eval_episodes=20'
