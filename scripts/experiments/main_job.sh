#!/usr/bin/env bash
# The README's main job, measured over seeds (results/main-job/README.md): SEER on Push-5x5-1,
# 300k steps, 300 labels, 50 held-out rooms, exactly as `bash scripts/train.sh` runs it but for
# the seed, one run at
# a time at normal priority (so that its wall time is the one a user sees beside niced
# experiments). Appends wall and CPU seconds per run to results/main-job/times.csv.
# Resumable: finished runs are skipped, a stopped one resumes from its checkpoint. ROOT (default
# results/main-job/runs) chooses where the runs go, so that a later commit's runs sit beside the
# earlier ones; times go to ROOT/../times<suffix of ROOT>.csv. EXTRA: more key=value overrides
# for a candidate main job, space-separated. EVAL=train.eval_episodes=10 reruns the earlier
# main job's 10-room evaluation (runs/ and runs-1d170a2/).
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
root=${ROOT:-results/main-job/runs}
times=$(dirname "$root")/times$(basename "$root" | sed 's/^runs//').csv
steps=300000
# SEER_BIN: the program (default ./build/seer); a copy outside build/ keeps a long series on one
# binary while build/ is rebuilt.
export SEER_BIN=${SEER_BIN:-./build/seer}
mkdir -p "$root"
[ -f "$times" ] || echo "seed,wall_s,cpu_s,exit" > "$times"
for seed in ${SEEDS:-1 2 3 4 5}; do
  dir=$root/sokoban-push-5x5-1/seer/seed$seed
  if [ -f "$dir/eval.csv" ] && tail -n 1 "$dir/eval.csv" | grep -q "^$steps,"; then continue; fi
  if [ -f "$dir/checkpoints/LATEST" ]; then
    args=(--resume "$dir")
  else
    rm -rf "$dir"
    # shellcheck disable=SC2206
    args=(task=sokoban-push-5x5-1 method=seer train.steps=$steps ${EVAL:-train.eval_episodes=50}
          seed="$seed" runs_dir=$root name="seed$seed" ${EXTRA:-})
  fi
  rc=0
  t0=$(date +%s.%N)
  # `times` in that shell itself (a pipeline's subshell has no children): its second line is the
  # seer process's user and system CPU time (getrusage).
  bash -c '"$SEER_BIN" train "$@" > /dev/null; r=$?; times > /tmp/seer_main_job_times; exit $r' \
    _ "${args[@]}" || rc=$?
  cpu=$(tail -n 1 /tmp/seer_main_job_times |
        awk '{ split($1,u,"m"); split($2,s,"m"); printf "%.1f", u[1]*60 + u[2] + s[1]*60 + s[2] }')
  wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  echo "$seed,$wall,$cpu,$rc" >> "$times"
done
