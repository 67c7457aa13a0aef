#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md (issue 17): the runs that show the speed work left learning
# unchanged. Programs pinned at recorded commits (pin_build.sh into build-learning-unchanged*/),
# nice 10, 1 thread, resumable and committed run by run (lib_runs.sh). PART=sokoban (first, ≈ 0.8
# CPU-h) or PART=cheetah (≈ 6–7 CPU-h) or PART=all. Restart it at the start of every session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
# Each part's program: the Sokoban part at ba6da47 (the commit holding PLAN.md's changes 1-2),
# the cheetah part at ad4105e (those, the fused MLP's row skipping of PLAN.md change 1, and the
# vector outputs and fused sample and Gumbel loss of change 2).
PIN_SOKOBAN=ba6da47322632a078472251bdad9423c96272e20
PIN_CHEETAH=ad4105edd0a9096cfabdce5f35c670bec816dd85
export ROOT=results/learning-unchanged/runs TAG=learning-unchanged
mkdir -p "$ROOT"
start_driver results/learning-unchanged/.driver.lock
part=${PART:-sokoban}
run_part() {  # PIN_COMMIT PIN_DIR JOB...
  export PIN_COMMIT=$1
  BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" "$2")
  export BIN
  shift 2
  # shellcheck disable=SC2016
  printf '%s\n' "$@" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
    'source scripts/experiments/lib_runs.sh; STEPS=$0 run_one "$1" "$2" "$3" "${@:4}"'
}
if [ "$part" = sokoban ] || [ "$part" = all ]; then
  jobs=()
  for seed in 1 2 3; do
    for method in seer pebble; do jobs+=("300000 sokoban-push-5x5-2 $method $seed"); done
  done
  run_part "$PIN_SOKOBAN" build-learning-unchanged "${jobs[@]}"
fi
if [ "$part" = cheetah ] || [ "$part" = all ]; then
  jobs=()
  for seed in 1 2 3; do
    for method in seer pebble; do
      jobs+=("100000 dmc-cheetah-run $method $seed pref.feedback_every=8000")
    done
  done
  # PLAN.md change 3: seer's after side also gets seeds 4 and 5 (its seeds 1-3 all ended near 0).
  for seed in 4 5; do jobs+=("100000 dmc-cheetah-run seer $seed pref.feedback_every=8000"); done
  run_part "$PIN_CHEETAH" build-learning-unchanged-cheetah "${jobs[@]}"
fi
