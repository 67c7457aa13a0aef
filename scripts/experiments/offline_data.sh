#!/usr/bin/env bash
# The full-size offline datasets of issue 19 (results/offline/data/README.md): for gym-hopper and
# gym-walker2d, one SAC run on the true reward (1M steps for hopper, 500k for walker2d: README,
# change 1) with an actor save every 10k steps, then D4RL's five kinds from it with
# `seer dataset make` (docs/data.md, "Making datasets"):
# random, medium, expert (1M rows each), medium-expert (2M) and medium-replay (every training
# transition up to the medium step, from a deterministic rerun).
#
# The program is pinned: built from the source of commit $COMMIT into build-offline-data/, once,
# never rebuilt while that folder holds it (scripts/experiments/pin_build.sh).
#
# Resumable and idempotent: `seer train --resume` continues a stopped run, `seer dataset make`
# continues the run or the medium-replay rerun from their checkpoints and skips the saves it has
# evaluated (actors/returns.csv); a dataset whose file exists with its checksum recorded is
# skipped. A fresh checkout rebuilds a finished task from its committed artefacts and checks
# each file against the recorded checksum (a mismatch is removed and stops the task). What is committed when a task is done (never the hundreds of MB): the run's
# config.yaml, eval.csv, actors/returns.csv, the actor saves of step 0, of the medium step and
# of the last step, the commands, and each dataset's content checksum (CHECKSUMS.txt). The
# .hdf5 files stay in results/offline/data/ (ignored by git) for the offline experiment.
# TASKS restricts the set; JOBS sets the tasks side by side (default 1). One driver at a time.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
COMMIT=8a533560eade9a0f0e469e6cad98ec60a6fb69ce
root=results/offline/data
pin=build-offline-data
mkdir -p "$root"
start_driver "$root/.driver.lock"
seer=$(bash scripts/experiments/pin_build.sh "$COMMIT" "$pin")
source scripts/experiments/lib_runs.sh  # commit_paths
# The pinned commit's presets, wherever the program was built (a copy of another pinned folder of
# the same commit keeps its compiled-in path).
export SEER_CONFIG_DIR=$PWD/$pin/src/configs

run_task() {
  local task=$1
  local short=${task#gym-}
  local run=$root/runs/$task/sac/d4rl
  local log=$root/driver.log
  local keep=$root/artefacts/$task
  local t0 rc=0 rebuilt=""
  t0=$(date +%s)
  # The SAC run's steps: gym-hopper's run (session 23) took 1M; gym-walker2d's takes 500k, so
  # that its training, the medium-replay rerun and the rollouts fit in one session on a machine
  # the next session may not keep (README, change 1).
  local steps=1000000
  [ "$task" = gym-walker2d ] && steps=500000
  if [ -f "$keep/config.yaml" ] && [ ! -f "$run/config.yaml" ]; then
    # A fresh checkout: the committed artefacts make the run directory (docs/data.md,
    # "Rebuilding from committed artefacts"); make trains nothing, reruns SAC to the medium step
    # for medium-replay, and the checksums below must come out as recorded.
    mkdir -p "$run/actors"
    cp "$keep/config.yaml" "$keep/eval.csv" "$run/"
    cp "$keep/actors/"* "$run/actors/"
    rebuilt=1
    echo "$(date -u +%FT%TZ) rebuild $task from $keep" >> "$log"
  elif [ -f "$keep/config.yaml" ]; then
    rebuilt=1
  elif [ ! -f "$run/checkpoints/LATEST" ]; then
    rm -rf "$run"
    # The SAC settings of docs/data.md: 256 × 2, batch 256, lr 3e-4, 1000 seed steps, no
    # unsupervised phase, threads 1.
    echo "$(date -u +%FT%TZ) start $task ($steps steps)" >> "$log"
    nice -n 10 "$seer" train task="$task" method=sac seed=1 threads=1 train.steps=$steps \
      train.actor_every=10000 train.eval_every=10000 agent.sac_lr=3e-4 train.value_states=0 \
      train.progress_seconds=600 runs_dir="$root/runs" name=d4rl >> "$log" 2>&1 || rc=$?
  fi
  # make resumes the run first when it has not finished (SIGINT: checkpoint and stop).
  # medium first: it evaluates every save (actors/returns.csv), after which the artefacts are
  # committed at once, so a session cut off later loses no more than the files, which a later
  # session rebuilds from them. Then the medium-replay rerun runs beside the other rollouts.
  [ "$rc" = 0 ] || { end_task; return 0; }
  make_kind medium || rc=$?
  if [ "$rc" = 0 ] && [ -z "$rebuilt" ]; then commit_artefacts; fi
  if [ "$rc" = 0 ]; then
    local bg=0 bg_pid
    make_kind medium-replay &
    bg_pid=$!
    for kind in random expert medium-expert; do
      make_kind "$kind" || { rc=$?; break; }
    done
    wait "$bg_pid" || bg=$?
    [ "$rc" != 0 ] || rc=$bg
  fi
  end_task
}
# make_kind KIND: one dataset (skipped when its file exists with its checksum recorded); a new
# checksum is recorded, a rebuilt file must match the recorded one (else it is removed, exit 3).
make_kind() {
  local kind=$1 short=${task#gym-}
  local out=$root/$short-$kind-seer.hdf5
  if [ -f "$out" ] && grep -q "^$short-$kind-seer.hdf5 " "$root/CHECKSUMS.txt" 2>/dev/null; then
    return 0
  fi
  local mlog rc=0
  mlog=$(mktemp)
  nice -n 10 "$seer" dataset make --run "$run" --task "$task" --kind "$kind" --rows 1000000 \
    --seed 0 --out "$out" > "$mlog" 2>&1 || rc=$?
  cat "$mlog" >> "$log"
  if [ "$rc" = 0 ]; then
    local sum want
    sum=$(sed -n 's/^content checksum (XXH64, labels.* dataset_xxh64): //p' "$mlog" | tail -n 1)
    want=$(awk -v f="$short-$kind-seer.hdf5" '$1 == f { print $2 }' "$root/CHECKSUMS.txt" 2> /dev/null)
    if [ -z "$want" ]; then
      echo "$short-$kind-seer.hdf5 $sum seer dataset make --run $run --task $task --kind $kind --rows 1000000 --seed 0" \
        >> "$root/CHECKSUMS.txt"
    elif [ "$want" != "$sum" ]; then
      # A rebuild that differs from the recorded file: the committed label files name the
      # recorded checksum, so this file must not be used.
      echo "$(date -u +%FT%TZ) $out: checksum $sum, recorded $want: removed" >> "$log"
      rm -f "$out"
      rc=3
    else
      echo "$(date -u +%FT%TZ) $out: checksum $sum as recorded" >> "$log"
    fi
  fi
  rm -f "$mlog"
  return "$rc"
}
# The committed artefacts: enough to rebuild every dataset (docs/data.md). Needs every save
# evaluated (actors/returns.csv, which make's medium pass writes).
commit_artefacts() {
  mkdir -p "$keep/actors"
  cp "$run/config.yaml" "$run/eval.csv" "$keep/"
  cp "$run/actors/returns.csv" "$keep/actors/"
  local final medium
  final=$(awk -F, 'NR > 1 { s = $1 } END { print s }' "$run/actors/returns.csv")
  # The medium step, by make's rule: the first save after step 0 whose return is ≥ ⅓ of the
  # final save's.
  medium=$(awk -F, -v f="$final" 'NR > 1 { r[$1] = $2; o[n++] = $1 }
    END { for (i = 0; i < n; ++i) if (o[i] > 0 && r[o[i]] >= r[f] / 3) { print o[i]; exit } }' \
    "$run/actors/returns.csv")
  for s in 0 "$medium" "$final"; do cp "$run/actors/step_$s.ckpt" "$keep/actors/"; done
  commit_paths "$log" "offline data: $task artefacts (medium step $medium of $final)" "$keep" \
    "$root/CHECKSUMS.txt"
}
# end_task: the log line, and the checksums recorded this pass committed.
end_task() {
  echo "$(date -u +%FT%TZ) exit $rc $task ($(( $(date +%s) - t0 )) s wall this session)" >> "$log"
  if [ "$rc" = 0 ] && ! git diff --quiet -- "$root/CHECKSUMS.txt"; then
    commit_paths "$log" "offline data: $task datasets made" "$root/CHECKSUMS.txt"
  fi
  # Every file made and its checksum committed: the run's checkpoints and the medium-replay
  # rerun (a replay buffer each, 100 MB and more) are needed no more (a later rebuild reruns),
  # and keeper.sh would mirror them forever.
  if [ "$rc" = 0 ] && git diff --quiet -- "$root/CHECKSUMS.txt"; then
    rm -rf "$run/checkpoints" "$run/rerun"
  fi
}
export -f run_task make_kind commit_artefacts end_task commit_paths
export root pin COMMIT seer
tasks=${TASKS:-"gym-hopper gym-walker2d"}
printf '%s\n' $tasks | xargs -r -P "${JOBS:-1}" -L 1 bash -c 'run_task $0'
