#!/usr/bin/env bash
# The human experiment of results/human/PLAN.md (issue 20), with the scripted stand-in for the
# person: dmc-cheetah-hind-legs × seer and pebble (200 labels, every one given by
# seer_standin_labeller through `seer label serve`'s HTTP endpoints and the run's label store),
# sac on the hind-legs reward (the upper bound) and sac on cheetah run's reward (the control,
# seeds 1-3); 5 seeds, 100k steps. A program pinned at a recorded commit (pin_build.sh into build-human/),
# JOBS runs side by side (default 1), nice 10, 1 thread, resumable (lib_runs.sh; a human run
# resumes from its checkpoint and its store). Restart it at the start of every session.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
export PIN_COMMIT=8a533560eade9a0f0e469e6cad98ec60a6fb69ce
export ROOT=results/human/runs TAG=human STEPS=100000
mkdir -p "$ROOT"
start_driver results/human/.driver.lock
BIN=$(PIN_TARGETS="seer seer_standin_labeller" bash scripts/experiments/pin_build.sh \
      "$PIN_COMMIT" build-human)
export BIN
[ -x "$(dirname "$BIN")/seer_standin_labeller" ] || { echo "human.sh: no stand-in in $BIN's folder" >&2; exit 1; }

# Seed by seed; each line: labeller? task method seed.
jobs=()
for seed in 1 2 3 4 5; do
  jobs+=("1 dmc-cheetah-hind-legs seer $seed" "1 dmc-cheetah-hind-legs pebble $seed")
  jobs+=("0 dmc-cheetah-hind-legs sac $seed")
  if [ "$seed" -le 3 ]; then jobs+=("0 dmc-cheetah-run sac $seed"); fi  # the control: 3 seeds
done
# shellcheck disable=SC2016
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 bash -c \
  'source scripts/experiments/lib_human.sh; source scripts/experiments/lib_runs.sh
   if [ "$0" = 1 ]; then human=(pref.teacher=human pref.human_timeout=0); else human=(); fi
   LABELLER=$0 run_one "$1" "$2" "$3" pref.feedback_every=8000 train.actor_every=100000 \
     "${human[@]}"'
