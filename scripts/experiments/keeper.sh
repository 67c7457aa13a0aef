#!/usr/bin/env bash
# Keeps unfinished runs' checkpoints across sessions. Each session lays the work tree anew, and
# checkpoints are ignored by git, so without this a run that spans sessions starts again from
# step 0 even when the machine itself is kept for the next session.
#
# keeper.sh restore  — (each driver runs this at its start) for each run kept in $SEER_KEEP (default /var/lib/seer-keep) whose
#                      work-tree folder has no checkpoints/LATEST and is not committed as
#                      finished, put the kept folder back (the drivers then --resume it).
# keeper.sh watch    — restore once, then every KEEP_EVERY seconds (default 300) mirror every
#                      run folder under results/ that has checkpoints/LATEST into $SEER_KEEP,
#                      and every dataset (results/**/*.hdf5, ignored by git: hundreds of MB).
#
# The mirror is made of hard links (same file system), so it costs no space and no copying, and
# every file in it is whole: the trainer writes checkpoints to a temp file and renames it, so a
# link names either the old complete file or the new one, and its CSVs grow in place (a resume
# rolls them back to the checkpoint's step). A snapshot can still catch LATEST a moment before
# or after its checkpoint appears: restore rewrites LATEST to name the newest checkpoint kept.
#
# A machine that is not kept (one unused for days is not) loses that mirror too. So the watcher
# also keeps a second one inside the work tree, in carry/ (not ignored by git, never committed):
# a session's uncommitted, untracked files are brought into the next session's work tree with
# its checkpoints, where the ignored checkpoints/ folders are not. carry/<run>/ holds the run's
# files (hard links again) and only its newest checkpoint, gzipped, and carry/ is pruned of runs
# that finished or stopped being mirrored. restore looks in both, the kept
# machine's mirror first.
set -euo pipefail
cd "$(dirname "$0")/../.."
keep=${SEER_KEEP:-/var/lib/seer-keep}/$(basename "$PWD")
carry=${SEER_CARRY:-carry}
mkdir -p "$keep"

restore() {
  restore_from "$keep"
  [ -d "$carry" ] && restore_from "$carry"
  return 0
}

restore_from() {
  local keep=$1 latest run kept newest
  while IFS= read -r latest; do
    kept=${latest%/checkpoints/LATEST}
    run=${kept#"$keep"/}
    # A copy caught half-made (the mirror's <run>.new, before its rename) is not a run.
    case $run in *.new) continue ;; esac
    [ -f "$run/checkpoints/LATEST" ] && continue
    # Committed as finished (its eval.csv is tracked): the kept copy is stale.
    if git ls-files --error-unmatch "$run/eval.csv" > /dev/null 2>&1; then
      rm -rf "$kept"
      continue
    fi
    # The newest checkpoint, plain or (carry/'s) gzipped.
    newest=$(find "$kept/checkpoints" -maxdepth 1 \( -name 'step_*.ckpt' -o -name 'step_*.ckpt.gz' \) \
             -printf '%f\n' | sed 's/[.]gz$//' | sort -t_ -k2 -n | tail -n 1)
    [ -n "$newest" ] || continue
    rm -rf "$run"
    mkdir -p "$(dirname "$run")"
    cp -al "$kept" "$run"
    local gz
    for gz in "$run"/checkpoints/*.ckpt.gz; do
      [ -e "$gz" ] || continue
      gunzip -c "$gz" > "${gz%.gz}.tmp" && mv "${gz%.gz}.tmp" "${gz%.gz}"
      rm -f "$gz"
    done
    # The link to the kept LATEST is replaced, never written through.
    rm -f "$run/checkpoints/LATEST"
    echo "$newest" > "$run/checkpoints/LATEST"
    echo "$(date -u +%FT%TZ) keeper: restored $run at $newest"
  done < <(find "$keep" -path '*/checkpoints/LATEST' 2> /dev/null)
  local file
  while IFS= read -r file; do
    [ -e "${file#"$keep"/}" ] && continue
    mkdir -p "$(dirname "${file#"$keep"/}")"
    ln "$file" "${file#"$keep"/}"
    echo "$(date -u +%FT%TZ) keeper: restored ${file#"$keep"/}"
  done < <(find "$keep/results" -name '*.hdf5' 2> /dev/null)
}

# The in-tree mirror: each unfinished run's files with its newest checkpoint only.
carry_runs() {
  local latest run newest f
  local -A live=()
  while IFS= read -r latest; do
    run=${latest%/checkpoints/LATEST}
    git ls-files --error-unmatch "$run/eval.csv" > /dev/null 2>&1 && continue
    newest=$(find "$run/checkpoints" -maxdepth 1 -name 'step_*.ckpt' -printf '%f\n' |
             sort -t_ -k2 -n | tail -n 1)
    [ -n "$newest" ] || continue
    live[$run]=1
    rm -rf "$carry/$run.new"
    mkdir -p "$(dirname "$carry/$run")"
    cp -al "$run" "$carry/$run.new" 2> /dev/null || { rm -rf "$carry/$run.new"; continue; }
    # The newest checkpoint only, gzipped (a Sokoban replay's bytes shrink 12×; made once per
    # checkpoint: an earlier pass's file is linked again); LATEST is replaced, never written
    # through.
    rm -f "$carry/$run.new"/checkpoints/*
    if [ -f "$carry/$run/checkpoints/$newest.gz" ]; then
      ln "$carry/$run/checkpoints/$newest.gz" "$carry/$run.new/checkpoints/$newest.gz"
    elif [ -f "$run/checkpoints/$newest" ]; then
      gzip -1 -c "$run/checkpoints/$newest" > "$carry/$run.new/checkpoints/$newest.gz.tmp" &&
        mv "$carry/$run.new/checkpoints/$newest.gz.tmp" "$carry/$run.new/checkpoints/$newest.gz"
    fi
    if [ -f "$carry/$run.new/checkpoints/$newest.gz" ]; then
      echo "$newest" > "$carry/$run.new/checkpoints/LATEST"
      rm -rf "${carry:?}/$run" && mv "$carry/$run.new" "$carry/$run"
    else
      rm -rf "$carry/$run.new"
    fi
  done < <(find results -path '*/checkpoints/LATEST' 2> /dev/null)
  # Runs no longer in flight here (finished and committed, or gone) leave carry/.
  while IFS= read -r latest; do
    run=${latest#"$carry"/}
    run=${run%/checkpoints/LATEST}
    [ -n "${live[$run]:-}" ] || rm -rf "${carry:?}/$run"
  done < <(find "$carry" -path '*/checkpoints/LATEST' 2> /dev/null)
  find "$carry" -mindepth 1 -type d -empty -delete 2> /dev/null || true
}

mirror() {
  local latest run
  while IFS= read -r latest; do
    run=${latest%/checkpoints/LATEST}
    rm -rf "$keep/$run.new"
    mkdir -p "$(dirname "$keep/$run")"
    if cp -al "$run" "$keep/$run.new" 2> /dev/null; then
      rm -rf "${keep:?}/$run" && mv "$keep/$run.new" "$keep/$run"
    fi
  done < <(find results -path '*/checkpoints/LATEST' 2> /dev/null)
  # A dataset is written once (temp file, rename), so one link keeps it.
  local file
  while IFS= read -r file; do
    [ "$file" -ef "$keep/$file" ] && continue
    mkdir -p "$(dirname "$keep/$file")"
    ln -f "$file" "$keep/$file"
  done < <(find results -name '*.hdf5' 2> /dev/null)
}

# One restore or mirror pass at a time: every driver runs `keeper.sh restore` at its start,
# before it decides which runs to resume, and the watcher mirrors beside them.
locked() { flock "$keep/.lock" "$@"; }
export -f restore restore_from mirror carry_runs
export keep carry
case ${1:-watch} in
  restore) locked bash -c restore ;;
  watch)
    locked bash -c restore
    while true; do
      locked bash -c mirror
      locked bash -c carry_runs
      sleep "${KEEP_EVERY:-300}"
    done
    ;;
  *) echo "usage: keeper.sh restore|watch" >&2; exit 2 ;;
esac
