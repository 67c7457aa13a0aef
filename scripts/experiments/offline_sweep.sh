#!/usr/bin/env bash
# results/offline/sweep/PLAN.md (issue 19): offline SEER's η, then β on hopper-medium-replay-seer,
# seed 6 (PLAN.md change 5: a seed no reported run uses; β_awr stays at IQL's 3, as for every
# IQL-backbone method), 40k updates per run (PLAN.md change 2), one factor at a time; each stage's
# choice by the plan's rule, written to choice.csv, and the next stage run at it. A program pinned
# at a recorded commit (pin_build.sh into build-offline-sweep/), nice 10, 1 thread, resumable
# (a stopped run continues from its checkpoint), each finished run committed at once. Waits for
# nothing: without the dataset (offline_data.sh makes it) it says so and stops.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
PIN_COMMIT=870c35434e43c1955be07ba4cfc1de13cb0aec8a
out=results/offline/sweep
root=$out/runs
data=results/offline/data/hopper-medium-replay-seer.hdf5
seed=6
labels=$out/hopper-medium-replay-seer.s$seed.labels
steps=40000
mkdir -p "$root"
start_driver "$out/.driver.lock"
if [ ! -f "$data" ] || ! grep -q "^$(basename "$data") " results/offline/data/CHECKSUMS.txt 2>/dev/null; then
  echo "offline_sweep.sh: $data is not made yet (scripts/experiments/offline_data.sh)" >&2
  exit 0
fi
bin=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-offline-sweep)
export SEER_CONFIG_DIR=$PWD/build-offline-sweep/src/configs
log=$out/driver.log
source scripts/experiments/lib_runs.sh  # commit_paths
if [ ! -f "$labels" ]; then
  nice -n 10 "$bin" dataset labels --dataset "$data" --task gym-hopper --pairs 500 --segment 100 \
    --seed $seed --teacher oracle --equal-share 0.382 --out "$labels.tmp" >> "$log" 2>&1
  mv "$labels.tmp" "$labels"
  commit_paths "$log" "offline sweep: the labels" "$labels"
fi
# A run's score: the mean true return of its last 5 evaluations; empty while unfinished.
score() {
  local f=$root/$1/gym-hopper/seer/seed$seed/eval.csv
  [ -f "$f" ] && tail -n 1 "$f" | grep -q "^$steps," || return 0
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "true_episode_reward") c = i; next }
           { v[n++] = $c } END { s = 0; for (i = n - 5; i < n; ++i) s += v[i]; printf "%.3f", s / 5 }' "$f"
}
run() {  # name eta beta_awr beta
  local name=$1 dir=$root/$1/gym-hopper/seer/seed$seed
  if [ -n "$(score "$name")" ]; then return 0; fi
  local args
  if [ -f "$dir/checkpoints/LATEST" ]; then
    args=(--resume "$dir")
  else
    # lib_runs.sh's START_BEFORE: no run is started that the session's end would cut off.
    may_start "$log" "$name" || exit 0
    rm -rf "$dir"
    args=(preset=hopper-medium-replay method=seer dataset="$data" labels="$labels" seed=$seed
          threads=1 train.steps=$steps train.eval_every=4000 train.checkpoint_keep=2
          train.progress_seconds=600 runs_dir="$root/$name" name=seed$seed
          offline_seer.eta="$2" iql.temperature="$3" offline_seer.beta="$4")
  fi
  echo "$(date -u +%FT%TZ) start $name" >> "$log"
  nice -n 10 "$bin" offline "${args[@]}" >> "$log" 2>&1
  if [ -n "$(score "$name")" ]; then commit_paths "$log" "offline sweep: finished $name" "$root/$name"; fi
}
# The plan's rule: the incumbent stays unless another value's score is above 1.05 × its own.
choose() {  # stage incumbent-name incumbent-value name=value...
  local stage=$1 best=$2 value=$3 s
  local best_score
  best_score=$(score "$best")
  shift 3
  for nv in "$@"; do
    s=$(score "${nv%%=*}")
    if awk -v a="$s" -v b="$best_score" 'BEGIN { exit !(a > b + 0.05 * (b < 0 ? -b : b)) }'; then
      best=${nv%%=*} value=${nv#*=} best_score=$s
    fi
  done
  [ -f "$out/choice.csv" ] || echo "stage,run,value,score" > "$out/choice.csv"
  grep -q "^$stage," "$out/choice.csv" || echo "$stage,$best,$value,$best_score" >> "$out/choice.csv"
  echo "$value"
}
# Stage 1: η.
for eta in 0.1 0 0.3 1; do run "eta$eta" "$eta" 3 6; done
eta=$(choose eta eta0.1 0.1 eta0=0 eta0.3=0.3 eta1=1)
# β_awr is not swept (PLAN.md change 5): IQL's 3, which every IQL-backbone method keeps.
awr=3
grep -q "^beta_awr," "$out/choice.csv" || echo "beta_awr,fixed,$awr," >> "$out/choice.csv"
# Stage 2: β at that η.
for b in 2 20; do run "eta$eta-beta$b" "$eta" "$awr" "$b"; done
beta=$(choose beta "eta$eta" 6 "eta$eta-beta2=2" "eta$eta-beta20=20")
commit_paths "$log" "offline sweep: choices (η $eta, β_awr $awr, β $beta)" "$out/choice.csv"
echo "offline sweep: η = $eta, β_awr = $awr, β = $beta (results/offline/sweep/choice.csv)"
