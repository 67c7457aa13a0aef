#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md (issue 17): the runs that show the speed work left learning
# unchanged. A program pinned at a recorded commit (pin_build.sh into build-learning-unchanged/),
# nice 10, 1 thread, resumable and committed run by run (lib_runs.sh). PART=sokoban (first, ≈ 0.8
# CPU-h) or PART=cheetah (≈ 6–7 CPU-h) or PART=all. Restart it at the start of every session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=ba6da47322632a078472251bdad9423c96272e20
export ROOT=results/learning-unchanged/runs TAG=learning-unchanged
mkdir -p "$ROOT"
exec 9> results/learning-unchanged/.driver.lock
flock -n 9 || { echo "learning_unchanged.sh: another driver is running" >&2; exit 1; }
# Runs that a kept machine still holds from an earlier session come back first (keeper.sh).
bash scripts/experiments/keeper.sh restore
BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-learning-unchanged)
export BIN
jobs=()
part=${PART:-sokoban}
for seed in 1 2 3; do
  if [ "$part" = sokoban ] || [ "$part" = all ]; then
    for method in seer pebble; do jobs+=("300000 sokoban-push-5x5-2 $method $seed"); done
  fi
  if [ "$part" = cheetah ] || [ "$part" = all ]; then
    for method in seer pebble; do
      jobs+=("100000 dmc-cheetah-run $method $seed pref.feedback_every=8000")
    done
  fi
done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
  'source scripts/experiments/lib_runs.sh; STEPS=$0 run_one "$1" "$2" "$3" "${@:4}"'
