# Sourced by the experiment drivers: one resumable, niced, single-thread run of a pinned program.
#
# run_one TASK METHOD SEED [key=value ...] reads ROOT (the runs folder), BIN (the pinned program),
# STEPS, TAG (commit messages) and PIN_COMMIT from the environment. A finished run (eval.csv ends
# at STEPS) is skipped; one with a checkpoint resumes (bit-identical); one without starts again.
# Each process's wall and CPU time (getrusage, through bash's `times`) is appended to
# <run>/cputime.csv, and a finished run's raw outputs are committed at once (checkpoints are
# ignored by git). A process killed with its session never reaches `times`: a sampler keeps
# its wall and CPU so far in <run>/cputime.live (every CPU_SAMPLE_SECONDS, default 60), and the
# next run_one of that run appends that last sample as a row with exit `killed`. A driver may
# define run_train DIR ARGS... before sourcing this file to run the training process its own
# way (results/human's trainer, server and stand-in labeller).
#
# START_BEFORE (seconds since the epoch, optional): a run with no checkpoint is not started at or
# after that time (run_one returns 1 and logs it); resumes still go ahead. A session that may not
# keep its machine sets it to its end minus a run's length, so no run is started that would be
# lost half-way.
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
# ticks_of_tree PID: clock ticks of CPU used so far by PID and all its live descendants
# (children it has waited for are in its own cutime and cstime), from /proc.
ticks_of_tree() {
  local ticks c
  ticks=$(awk '{ sub(/.*\) /, ""); print $12 + $13 + $14 + $15 }' "/proc/$1/stat" 2> /dev/null) ||
    ticks=0
  for c in $(pgrep -P "$1" || true); do ticks=$((ticks + $(ticks_of_tree "$c"))); done
  echo "${ticks:-0}"
}
# cpu_of_tree PID: the same in seconds.
cpu_of_tree() {
  awk -v t="$(ticks_of_tree "$1")" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.1f", t / hz }'
}
# sample_cpu PID DIR T0: while PID lives, "started_utc,wall_s,cpu_s" of PID's tree into
# DIR/cputime.live (written whole: temp file, rename), once DIR exists.
sample_cpu() {
  local pid=$1 dir=$2 t0=$3 started
  started=$(date -u -d @"${t0%.*}" +%FT%TZ)
  while kill -0 "$pid" 2> /dev/null; do
    if [ -d "$dir" ]; then
      echo "$started,$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'),$(cpu_of_tree "$pid")" \
        > "$dir/cputime.live.tmp" && mv "$dir/cputime.live.tmp" "$dir/cputime.live"
    fi
    # Without the driver's lock (fd 9): a sleep that outlives a killed sampler would hold it.
    sleep "${CPU_SAMPLE_SECONDS:-60}" 9>&-
  done
}
# may_start LOG WHAT: false (and logged) once START_BEFORE has passed.
may_start() {
  if [ -n "${START_BEFORE:-}" ] && [ "$(date +%s)" -ge "$START_BEFORE" ]; then
    echo "$(date -u +%FT%TZ) not started (START_BEFORE) $2" >> "$1"
    return 1
  fi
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
    may_start "$ROOT/driver.log" "$task $method $seed" || return 1
    rm -rf "$dir"
    args=(task="$task" method="$method" seed="$seed" threads=1 train.steps="$STEPS"
          train.checkpoint_keep=2 runs_dir="$ROOT" name="seed$seed" train.progress_seconds=600 "$@")
  fi
  # The last sample of a process killed with its session, kept as its row.
  if [ -f "$dir/cputime.live" ]; then
    [ -f "$dir/cputime.csv" ] || echo "started_utc,wall_s,cpu_s,exit,commit" > "$dir/cputime.csv"
    echo "$(cat "$dir/cputime.live"),killed,$PIN_COMMIT" >> "$dir/cputime.csv"
    rm -f "$dir/cputime.live"
  fi
  local t0 rc=0 train_pid sampler
  t0=$(date +%s.%N)
  run_train "$dir" "${args[@]}" &
  train_pid=$!
  sample_cpu "$train_pid" "$dir" "$t0" &
  sampler=$!
  wait "$train_pid" || rc=$?
  kill "$sampler" 2> /dev/null || true
  wait "$sampler" 2> /dev/null || true
  rm -f "$dir/cputime.live" "$dir/cputime.live.tmp"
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
    # A committed run needs no checkpoints (ignored by git, up to 2 GB each with a 1M replay:
    # session 24 filled the disk with 72 finished runs' pairs of them).
    if git ls-files --error-unmatch "$dir/eval.csv" > /dev/null 2>&1; then rm -rf "$dir/checkpoints"; fi
  fi
}
