#!/usr/bin/env bash
# The main job: installs what is missing, builds the seer program, runs `seer train` with the
# given key=value overrides (none: the default task and method).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh seer
exec ./build/seer train "$@"
