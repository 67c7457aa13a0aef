#!/usr/bin/env bash
# The 1M-step Sokoban experiment of results/sokoban-1m/PLAN.md: Push-7x7-1 (300 labels),
# Push-6x6-2 and Push-7x7-2 (1000 labels) × seer, pebble-dqn, pebble, sac × 5 seeds, plus
# seer-no-reg × 3 seeds on Push-7x7-2; 1M steps each, two single-thread runs side by side, niced.
#
# The program is pinned: it is built from the source of commit $COMMIT (git archive, so the
# work tree's later changes never reach it) into build-sokoban-1m/, once, and never rebuilt
# while that folder holds it. Its presets are that commit's configs/ (compiled in).
#
# Resumable and idempotent: a finished run is skipped, a stopped one continues from its last
# checkpoint, a run without one starts again from zero. Every seer process appends its wall and
# CPU time (getrusage of the child: user + system) to <run>/cputime.csv. SEEDS, TASKS, METHODS
# restrict the set; JOBS sets the runs side by side (default 2). Only one driver runs at a time.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
COMMIT=b45a4c5d7334c216043ed459b9a417bbedd9ca28
root=results/sokoban-1m/runs
pin=build-sokoban-1m
steps=1000000
mkdir -p "$root"
start_driver results/sokoban-1m/.driver.lock

# The pinned program, built once from the recorded commit.
bash scripts/experiments/pin_build.sh "$COMMIT" "$pin" > /dev/null

# Order: seed by seed, so that every (task, method) has its first seeds early.
tasks=${TASKS:-"sokoban-push-7x7-2 sokoban-push-6x6-2 sokoban-push-7x7-1"}
methods=${METHODS:-"seer pebble-dqn pebble sac seer-no-reg"}
seeds=${SEEDS-"1 2 3 4 5"}
jobs=()
for seed in $seeds; do
  for task in $tasks; do
    for method in $methods; do
      if [ "$method" = seer-no-reg ] && { [ "$task" != sokoban-push-7x7-2 ] || [ "$seed" -gt 3 ]; }; then
        continue
      fi
      jobs+=("$task $method $seed")
    done
  done
done

run_one() {
  local task=$1 method=$2 seed=$3
  local dir=$root/$task/$method/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then
    return 0
  fi
  local args
  if [ -f "$dir/checkpoints/LATEST" ]; then
    args=(--resume "$dir")
  else
    rm -rf "$dir"
    args=(task="$task" method="$method" seed="$seed" threads=1 train.steps=$steps
          train.eval_episodes=50 train.checkpoint_keep=2 runs_dir=$root name="seed$seed"
          train.progress_seconds=600)
  fi
  local t0 rc=0
  t0=$(date +%s.%N)
  nice -n 10 "$pin/build/seer" train "${args[@]}" >> "$root/driver.log" 2>&1 || rc=$?
  # bash's `times`, second line: the children's user and system CPU time (getrusage). It must
  # run in this shell, not in a pipeline's subshell (whose children are none).
  local cpu tfile
  tfile=$(mktemp)
  times > "$tfile"
  cpu=$(tail -n 1 "$tfile" | awk '{ split($1,u,"m"); split($2,s,"m");
        printf "%.1f", u[1]*60 + u[2] + s[1]*60 + s[2] }')
  rm -f "$tfile"
  mkdir -p "$dir"
  [ -f "$dir/cputime.csv" ] || echo "started_utc,wall_s,cpu_s,exit,commit" > "$dir/cputime.csv"
  echo "$(date -u -d @"${t0%.*}" +%FT%TZ),$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'),$cpu,$rc,$COMMIT" >> "$dir/cputime.csv"
  echo "$(date -u +%FT%TZ) exit $rc $task $method $seed" >> "$root/driver.log"
  # A finished run is committed at once (its raw outputs only; checkpoints are ignored by git).
  if [ "$rc" = 0 ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      if { git add -- "$dir" && git commit -q -m "sokoban-1m: finished $task $method seed$seed" -- "$dir"; } \
           >> "$root/driver.log" 2>&1; then
        break
      fi
      sleep 5
    done
  fi
}
export -f run_one
export root steps pin COMMIT
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-2}" -L 1 bash -c 'run_one $0 $1 $2'
