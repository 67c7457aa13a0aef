#!/usr/bin/env bash
# The main job: installs what is missing, builds the seer program, runs `seer train` with the
# given key=value overrides. With none, the README's main job: SEER (DQN, oracle teacher,
# 300 labels) on Push-5x5-1 for 300k steps, evaluated on 50 held-out rooms, about 3-5 minutes of
# training on 2 cores, which ended above a uniform random policy on the same rooms in every seed
# measured (results/main-job/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh seer
if [ $# -eq 0 ]; then
  set -- task=sokoban-push-5x5-1 method=seer train.steps=300000 train.eval_episodes=50
fi
exec ./build/seer train "$@"
