# Sourced by the experiment drivers: one resumable, niced, single-thread run of a pinned program.
#
# run_one TASK METHOD SEED [key=value ...] reads ROOT (the runs folder), BIN (the pinned program),
# STEPS, TAG (commit messages) and PIN_COMMIT from the environment. A finished run (eval.csv ends
# at STEPS) is skipped; one with a checkpoint resumes (bit-identical); one without starts again.
# Each process's wall and CPU time (getrusage, through bash's `times`) is appended to
# <run>/cputime.csv, and a finished run's raw outputs are committed at once (checkpoints are
# ignored by git). A driver may define run_train DIR ARGS... before sourcing this file to run
# the training process its own way (results/human's trainer, server and stand-in labeller).
if ! declare -F run_train > /dev/null; then
  run_train() {
    shift
    nice -n 10 "$BIN" train "$@" >> "$ROOT/driver.log" 2>&1
  }
fi
# commit_paths LOG MESSAGE PATH...: git add and commit PATHs, retried while another driver holds
# git's index lock; git's output goes to LOG.
commit_paths() {
  local log=$1 msg=$2
  shift 2
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    if { git add -- "$@" && git commit -q -m "$msg" -- "$@"; } >> "$log" 2>&1; then return 0; fi
    sleep 5
  done
}
run_one() {
  local task=$1 method=$2 seed=$3
  shift 3
  local dir=$ROOT/$task/$method/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$STEPS,"; then
    return 0
  fi
  local args
  if [ -f "$dir/checkpoints/LATEST" ]; then
    args=(--resume "$dir")
  else
    rm -rf "$dir"
    args=(task="$task" method="$method" seed="$seed" threads=1 train.steps="$STEPS"
          train.checkpoint_keep=2 runs_dir="$ROOT" name="seed$seed" train.progress_seconds=600 "$@")
  fi
  local t0 rc=0
  t0=$(date +%s.%N)
  run_train "$dir" "${args[@]}" || rc=$?
  # `times` must run in this shell, not in a pipeline's subshell (whose children are none).
  local cpu tfile
  tfile=$(mktemp)
  times > "$tfile"
  cpu=$(tail -n 1 "$tfile" | awk '{ split($1,u,"m"); split($2,s,"m");
        printf "%.1f", u[1]*60 + u[2] + s[1]*60 + s[2] }')
  rm -f "$tfile"
  mkdir -p "$dir"
  [ -f "$dir/cputime.csv" ] || echo "started_utc,wall_s,cpu_s,exit,commit" > "$dir/cputime.csv"
  echo "$(date -u -d @"${t0%.*}" +%FT%TZ),$(awk -v a="$t0" -v b="$(date +%s.%N)" \
    'BEGIN { printf "%.1f", b - a }'),$cpu,$rc,$PIN_COMMIT" >> "$dir/cputime.csv"
  echo "$(date -u +%FT%TZ) exit $rc $task $method $seed" >> "$ROOT/driver.log"
  if [ "$rc" = 0 ] && tail -n 1 "$dir/eval.csv" | grep -q "^$STEPS,"; then
    commit_paths "$ROOT/driver.log" "$TAG: finished $task $method seed$seed" "$dir"
  fi
}
