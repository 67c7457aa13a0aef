#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md (issue 17): the runs that show the speed work left learning
# unchanged. Programs pinned at recorded commits (pin_build.sh into build-learning-unchanged*/),
# nice 10, 1 thread, resumable and committed run by run (lib_runs.sh). PART=sokoban (first, ≈ 0.8
# CPU-h) or PART=cheetah (≈ 6–7 CPU-h) or PART=all; the seer arms on cheetah, each at its own
# program and into its own runs folder: PART=d327ebb (PLAN.md change 4, the bisection arm, seeds
# 1-3) and PART=qxi-undone (change 5, the re-check with Q_xi's two changes undone, seeds 1-5).
# Restart it at the start of every session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
# Each part's program: the Sokoban part at ba6da47 (the commit holding PLAN.md's changes 1-2),
# the cheetah part at ad4105e (those, the fused MLP's row skipping of PLAN.md change 1, and the
# vector outputs and fused sample and Gumbel loss of change 2).
PIN_SOKOBAN=ba6da47322632a078472251bdad9423c96272e20
PIN_CHEETAH=ad4105edd0a9096cfabdce5f35c670bec816dd85
PIN_D327EBB=d327ebb5aedab57c938c31c1818fc02760590b7f
PIN_QXI_UNDONE=22bf70ef5c7c2709fa0205a280bf5c7fe66a8b71
start_driver results/learning-unchanged/.driver.lock
part=${PART:-sokoban}
case "$part" in sokoban | cheetah | all | d327ebb | qxi-undone) ;;
  *) echo "PART must be sokoban, cheetah, all, d327ebb or qxi-undone, got '$part'" >&2; exit 2 ;;
esac
runs=results/learning-unchanged/runs
# The cheetah seer job of the after runs, which every seer arm repeats exactly: cheetah_seer SEED.
cheetah_seer() { echo "100000 dmc-cheetah-run seer $1 pref.feedback_every=8000"; }
run_part() {  # PIN_COMMIT PIN_DIR RUNS_FOLDER TAG JOB...
  export PIN_COMMIT=$1 ROOT=$3 TAG=$4
  mkdir -p "$ROOT"
  BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" "$2")
  export BIN
  shift 4
  # shellcheck disable=SC2016
  printf '%s\n' "$@" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
    'source scripts/experiments/lib_runs.sh; STEPS=$0 run_one "$1" "$2" "$3" "${@:4}"'
}
if [ "$part" = sokoban ] || [ "$part" = all ]; then
  jobs=()
  for seed in 1 2 3; do
    for method in seer pebble; do jobs+=("300000 sokoban-push-5x5-2 $method $seed"); done
  done
  run_part "$PIN_SOKOBAN" build-learning-unchanged "$runs" learning-unchanged "${jobs[@]}"
fi
if [ "$part" = cheetah ] || [ "$part" = all ]; then
  jobs=()
  for seed in 1 2 3; do
    for method in seer pebble; do
      jobs+=("100000 dmc-cheetah-run $method $seed pref.feedback_every=8000")
    done
  done
  # PLAN.md change 3: seer's after side also gets seeds 4 and 5 (its seeds 1-3 all ended near 0).
  for seed in 4 5; do jobs+=("$(cheetah_seer $seed)"); done
  run_part "$PIN_CHEETAH" build-learning-unchanged-cheetah "$runs" learning-unchanged "${jobs[@]}"
fi
if [ "$part" = d327ebb ]; then
  jobs=()
  for seed in 1 2 3; do jobs+=("$(cheetah_seer $seed)"); done
  run_part "$PIN_D327EBB" build-learning-unchanged-d327ebb results/learning-unchanged/runs-d327ebb \
    learning-unchanged-d327ebb "${jobs[@]}"
fi
if [ "$part" = qxi-undone ]; then
  jobs=()
  for seed in 1 2 3 4 5; do jobs+=("$(cheetah_seer $seed)"); done
  run_part "$PIN_QXI_UNDONE" build-learning-unchanged-qxi-undone \
    results/learning-unchanged/runs-qxi-undone learning-unchanged-qxi-undone "${jobs[@]}"
fi
