#!/usr/bin/env bash
# Builds the `seer` program of one recorded commit into its own folder, once: an experiment that
# runs over many sessions then never sees the work tree's later changes (the presets are compiled
# in). Usage: pin_build.sh COMMIT DIR. Prints the program's path. A DIR built from another commit
# is an error, never silently replaced. PIN_TARGETS (default "seer") names the targets built.
#
# The build lives outside the work tree, in $SEER_PIN_CACHE/DIR (default /var/cache/seer-pins),
# and DIR in the work tree is a link to it: each session lays the work tree anew, but a machine
# kept for the next session keeps its pinned programs, which then are not built again.
set -euo pipefail
commit=$1 dir=$2
cd "$(dirname "$0")/../.."
cache=${SEER_PIN_CACHE:-/var/cache/seer-pins}/$dir
mkdir -p "$cache"
if [ -d "$dir" ] && [ ! -L "$dir" ]; then
  # A build made in the work tree before pins moved out: moved into the cache if it is complete.
  if [ -f "$dir/COMMIT" ] && [ ! -f "$cache/COMMIT" ]; then
    rm -rf "$cache" && mv "$dir" "$cache"
  else
    rm -rf "$dir"
  fi
fi
ln -sfn "$cache" "$dir"
if [ -f "$dir/COMMIT" ] && [ "$(cat "$dir/COMMIT")" != "$commit" ]; then
  echo "pin_build.sh: $dir holds commit $(cat "$dir/COMMIT"), not $commit" >&2
  exit 1
fi
if [ ! -x "$dir/build/seer" ] || [ ! -f "$dir/COMMIT" ]; then
  bash scripts/setup.sh >&2
  rm -rf "${cache:?}"/*
  mkdir -p "$dir/src"
  git archive "$commit" | tar -x -C "$dir/src"
  # git archive leaves no .git: the program learns its commit from SEER_SOURCE_COMMIT, so that
  # every run's log.txt and config.yaml name it.
  cmake -S "$dir/src" -B "$dir/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSEER_SOURCE_COMMIT="$commit" > /dev/null
  # shellcheck disable=SC2086
  nice -n 5 cmake --build "$dir/build" -j "$(nproc)" --target ${PIN_TARGETS:-seer} >&2
  echo "$commit" > "$dir/COMMIT"
fi
echo "$dir/build/seer"
