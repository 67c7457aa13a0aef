#!/usr/bin/env bash
# Builds the `seer` program of one recorded commit, once: an experiment that runs over many
# sessions then never sees the work tree's later changes (the presets are compiled in). Usage:
# pin_build.sh COMMIT DIR. Prints the program's path, DIR/build/seer. PIN_TARGETS (default
# "seer") names the targets built; a target missing from an existing build is added to it.
#
# The build lives outside the work tree, in $SEER_PIN_CACHE/COMMIT (default
# /var/cache/seer-pins), configured with those absolute paths, and DIR in the work tree is a link
# to it. Each session lays the work tree anew, but a machine kept for the next session keeps its
# pinned programs, which are then not built again; and experiments pinned at the same commit
# (human and offline data; learning-unchanged and CraftEnv) share one build. A cache folder
# holding another commit is an error, never silently replaced.
set -euo pipefail
commit=$1 dir=$2
cd "$(dirname "$0")/../.."
root=${SEER_PIN_CACHE:-/var/cache/seer-pins}
mkdir -p "$root"
cache=$root/$commit
# Session 15 first named the cache folders after a driver's DIR and configured them through
# the work-tree link of that name: such a build of this commit stays in use, and its link is
# laid again too, since its compiled-in paths go through it.
if [ ! -f "$cache/COMMIT" ]; then
  for legacy in "$root"/build-*; do
    if [ -x "$legacy/build/seer" ] && [ "$(cat "$legacy/COMMIT" 2> /dev/null)" = "$commit" ]; then
      cache=$legacy
      name=$(basename "$legacy")
      [ "$name" = "$dir" ] || { [ -L "$name" ] || rm -rf "$name"; ln -sfn "$legacy" "$name"; }
      break
    fi
  done
fi
# A folder in the work tree from before the pins moved out is built again in the cache.
[ -L "$dir" ] || rm -rf "$dir"
ln -sfn "$cache" "$dir"
(
  # Two drivers pinning the same commit at once build it once.
  flock 8
  if [ -f "$cache/COMMIT" ] && [ "$(cat "$cache/COMMIT")" != "$commit" ]; then
    echo "pin_build.sh: $cache holds commit $(cat "$cache/COMMIT"), not $commit" >&2
    exit 1
  fi
  missing=()
  for t in ${PIN_TARGETS:-seer}; do
    [ -x "$cache/build/$t" ] || missing+=("$t")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    bash scripts/setup.sh >&2
    if [ ! -f "$cache/build/build.ninja" ]; then
      rm -rf "$cache"
      mkdir -p "$cache/src"
      git archive "$commit" | tar -x -C "$cache/src"
      # git archive leaves no .git: the program learns its commit from SEER_SOURCE_COMMIT, so
      # that every run's log.txt and config.yaml name it.
      cmake -S "$cache/src" -B "$cache/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
        -DSEER_SOURCE_COMMIT="$commit" > /dev/null
    fi
    nice -n 5 cmake --build "$cache/build" -j "$(nproc)" --target "${missing[@]}" >&2
    echo "$commit" > "$cache/COMMIT"
  fi
) 8> "$root/.$commit.lock"
echo "$dir/build/seer"
