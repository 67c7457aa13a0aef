#!/usr/bin/env bash
# The experiment drivers' CPU record (scripts/experiments/lib_runs.sh), with a stand-in trainer
# that burns CPU: a process that ends has its row from `times`; a process killed with its
# session (SIGKILL to its whole process group) leaves its last sample in cputime.live, and the
# next run_one of that run records it as a `killed` row before resuming.
# Usage: lib_runs_test.sh SOURCE_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
git init -q .
git config user.email test@example.invalid
git config user.name test

# The stand-in: `train task=T method=M seed=S ... runs_dir=R name=N train.steps=STEPS` or
# `train --resume DIR`. It burns BURN seconds of CPU; with HANG=1 it then
# writes a checkpoint marker and waits to be killed, else it writes eval.csv's last row.
cat > fake_seer <<'EOF'
#!/usr/bin/env bash
shift
dir="" task="" method="" runs="" name="" steps=""
while [ $# -gt 0 ]; do
  case $1 in
    --resume) dir=$2; shift ;;
    task=*) task=${1#task=} ;;
    method=*) method=${1#method=} ;;
    runs_dir=*) runs=${1#runs_dir=} ;;
    name=*) name=${1#name=} ;;
    train.steps=*) steps=${1#train.steps=} ;;
  esac
  shift
done
[ -n "$dir" ] || { dir=$runs/$task/$method/$name; mkdir -p "$dir"; echo "$steps" > "$dir/steps"; }
# BURN seconds of this shell's own CPU (utime + stime from /proc), however loaded the machine.
want=$((BURN * $(getconf CLK_TCK)))
while [ "$(awk '{ sub(/.*\) /, ""); print $12 + $13 }' "/proc/$$/stat")" -lt "$want" ]; do
  for ((i = 0; i < 20000; i++)); do :; done
done
if [ "${HANG:-0}" = 1 ]; then
  mkdir -p "$dir/checkpoints"
  touch "$dir/checkpoints/LATEST"
  sleep 600
fi
mkdir -p "$dir/checkpoints" && echo ckpt > "$dir/checkpoints/step_final.ckpt"
printf 'step,return\n%s,1\n' "$(cat "$dir/steps")" > "$dir/eval.csv"
EOF
chmod +x fake_seer
mkdir -p runs
export ROOT=runs BIN=$work/fake_seer STEPS=100 TAG=test PIN_COMMIT=abc123 CPU_SAMPLE_SECONDS=1
fail() { echo "FAIL: $*" >&2; exit 1; }
# cpu_s of a cputime.csv row (3rd column) at least the given seconds.
at_least() { awk -F, -v want="$2" '{ exit !($3 >= want) }' <<< "$1"; }

# 1. A process that ends: one row, exit 0, its CPU measured; the run committed; no live file.
BURN=2 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 1"
rows=$(tail -n +2 runs/task/m/seed1/cputime.csv)
[ "$(wc -l <<< "$rows")" = 1 ] || fail "one row expected, got: $rows"
[ "$(cut -d, -f4 <<< "$rows")" = 0 ] || fail "exit 0 expected: $rows"
at_least "$rows" 1.5 || fail "about 2 CPU-s expected: $rows"
[ ! -e runs/task/m/seed1/cputime.live ] || fail "cputime.live left behind"
git log --oneline | grep -q "test: finished task m seed1" || fail "the finished run was not committed"
[ ! -e runs/task/m/seed1/checkpoints ] || fail "a committed run's checkpoints were kept"

# 2. A process killed with its session: its last sample stays in cputime.live ...
setsid env BURN=2 HANG=1 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 2" &
leader=$!
for _ in $(seq 1 300); do
  [ -f runs/task/m/seed2/checkpoints/LATEST ] && [ -f runs/task/m/seed2/cputime.live ] &&
    at_least "$(cat runs/task/m/seed2/cputime.live)" 1.5 && break
  sleep 0.2
done
kill -KILL -- "-$leader"
wait "$leader" 2> /dev/null || true
live=$(cat runs/task/m/seed2/cputime.live)
at_least "$live" 1.5 || fail "the live sample should hold about 2 CPU-s: $live"
[ ! -e runs/task/m/seed2/cputime.csv ] || fail "a killed process cannot have written its row"

# ... and the next run_one records it as a killed row, then resumes and adds its own.
BURN=1 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 2"
rows=$(tail -n +2 runs/task/m/seed2/cputime.csv)
[ "$(wc -l <<< "$rows")" = 2 ] || fail "two rows expected, got: $rows"
first=$(head -n 1 <<< "$rows")
[ "$(cut -d, -f4,5 <<< "$first")" = "killed,abc123" ] || fail "a killed row expected first: $first"
at_least "$first" 1.5 || fail "the killed row should hold about 2 CPU-s: $first"
[ "$(tail -n 1 <<< "$rows" | cut -d, -f4)" = 0 ] || fail "the resumed process's row: $rows"
[ ! -e runs/task/m/seed2/cputime.live ] || fail "cputime.live left behind after the resume"
# 3. START_BEFORE in the past: a new run is not started (nothing written, exit 1, logged) ...
past=$(($(date +%s) - 1))
rc=0
START_BEFORE=$past BURN=1 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 3" || rc=$?
[ "$rc" = 1 ] || fail "a run past START_BEFORE should return 1, got $rc"
[ ! -e runs/task/m/seed3 ] || fail "a run past START_BEFORE was started"
grep -q "not started (START_BEFORE) task m 3" runs/driver.log || fail "the skip was not logged"
# ... but one with a checkpoint resumes, and one before the cutoff starts.
setsid env BURN=1 HANG=1 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 4" &
leader=$!
for _ in $(seq 1 300); do [ -f runs/task/m/seed4/checkpoints/LATEST ] && break; sleep 0.2; done
kill -KILL -- "-$leader"
wait "$leader" 2> /dev/null || true
START_BEFORE=$past BURN=1 bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 4" ||
  fail "a checkpointed run should resume past START_BEFORE"
tail -n 1 runs/task/m/seed4/eval.csv | grep -q "^100," || fail "the resumed run did not finish"
START_BEFORE=$(($(date +%s) + 3600)) BURN=1 \
  bash -c "source '$src/scripts/experiments/lib_runs.sh'; run_one task m 5" ||
  fail "a run before START_BEFORE should start"
tail -n 1 runs/task/m/seed5/eval.csv | grep -q "^100," || fail "the run before the cutoff did not finish"
echo "lib_runs_test: ok"
