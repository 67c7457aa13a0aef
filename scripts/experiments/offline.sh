#!/usr/bin/env bash
# results/offline/PLAN.md (issue 23): does offline SEER beat MR, PT, LSTM and IPL at equal labels?
# Seven methods (iql and td3bc on the true reward; mr, lstm, pt, ipl, seer on the labels) on
# seer's four self-made datasets, 5 seeds, 40,000 updates each, evaluations every 4,000; then the
# noisy-label arm (mr, pt, seer with B-Pref's mistake teacher and an equal-share oracle on the two
# medium-replay datasets, seed 1).
#
# A program pinned at 870c354 (PLAN.md change 6: 2096370, which added the value accuracy, with
# the label draw and the sequence-model fixes cherry-picked), nice 10, 1 thread,
# resumable (a stopped run continues from its checkpoint, bit-identically); each finished run's
# raw outputs, with its CPU time (cputime.csv), are committed at once. One label file per
# (dataset, seed, teacher) under results/offline/labels/, shared by every label-using method and
# committed before its first run. Waits for nothing: a dataset not made yet (offline_data.sh) is
# skipped, and seer's runs wait for the sweep's choices (results/offline/sweep/choice.csv), whose
# η, β_awr and β they are given; the other methods do not depend on them and run meanwhile.
# JOBS=N runs N at once (default 1). STEPS, SEEDS, METHODS (the plan's 40,000 updates, seeds 1-5,
# seven methods) and SMOKE_BIN (a program instead of the pinned one) are for a smoke test of the
# driver only. Runs go to results/offline/runs/<dataset>/<task>/<method>/
# seed<k>/ and results/offline/runs-noisy/<dataset>-<teacher>/<task>/<method>/seed1/.
set -euo pipefail
cd "$(dirname "$0")/../.."
source scripts/experiments/lib_env.sh
PIN_COMMIT=870c35434e43c1955be07ba4cfc1de13cb0aec8a
out=results/offline
data=$out/data
mkdir -p "$out/labels" "$out/runs" "$out/runs-noisy"
start_driver "$out/.driver.lock"
made() { [ -f "$data/$1-seer.hdf5" ] && grep -q "^$1-seer.hdf5 " "$data/CHECKSUMS.txt" 2> /dev/null; }
sets=("hopper-medium-replay gym-hopper 500" "walker2d-medium-replay gym-walker2d 500"
      "hopper-medium-expert gym-hopper 100" "walker2d-medium-expert gym-walker2d 100")
any=""
for s in "${sets[@]}"; do made "${s%% *}" && any=1; done
if [ -z "$any" ]; then
  echo "offline.sh: no dataset is made yet (scripts/experiments/offline_data.sh)" >&2
  exit 0
fi
if [ -n "${SMOKE_BIN:-}" ]; then  # a smoke test of the driver with another program
  BIN=$SMOKE_BIN
  export SEER_CONFIG_DIR=$PWD/configs
else
  BIN=$(bash scripts/experiments/pin_build.sh "$PIN_COMMIT" build-offline)
  export SEER_CONFIG_DIR=$PWD/build-offline/src/configs
fi
log=$out/driver.log
STEPS=${STEPS:-40000}
seeds=${SEEDS:-"1 2 3 4 5"}
methods=${METHODS:-"iql td3bc mr lstm pt ipl seer"}
TAG="offline (issue 23)"
run_train() {
  shift
  nice -n 10 "$BIN" offline "$@" >> "$ROOT/driver.log" 2>&1
}
source scripts/experiments/lib_runs.sh  # run_one, commit_paths

# The sweep's choices, or nothing while it is unfinished.
seer_args=""
if [ -f "$out/sweep/choice.csv" ]; then
  seer_args=$(awk -F, '$1 == "eta" { e = $3 } $1 == "beta_awr" { a = $3 } $1 == "beta" { b = $3 }
    END { if (e != "" && a != "" && b != "")
            printf "offline_seer.eta=%s iql.temperature=%s offline_seer.beta=%s", e, a, b }' \
    "$out/sweep/choice.csv")
fi
[ -n "$seer_args" ] || echo "offline.sh: the sweep has not chosen η, β_awr and β yet; seer's runs wait" >&2

# labels NAME TASK PAIRS SEED SUFFIX TEACHER-FLAGS...: the label file's path, made and committed
# when missing (uniform pairs of 100-step segments).
labels() {
  local name=$1 task=$2 pairs=$3 seed=$4 suffix=$5
  shift 5
  local f=$out/labels/$name-seer.s$seed$suffix.labels
  if [ ! -f "$f" ]; then
    nice -n 10 "$BIN" dataset labels --dataset "$data/$name-seer.hdf5" --task "$task" \
      --pairs "$pairs" --segment 100 --seed "$seed" "$@" --out "$f.tmp" >> "$log" 2>&1
    mv "$f.tmp" "$f"
    commit_paths "$log" "$TAG: labels $(basename "$f")" "$f"
  fi
  echo "$f"
}

# The per-method settings (PLAN.md, "Methods").
method_args() {  # METHOD LABELS DATASET
  case "$1" in
    iql | td3bc) ;;
    mr | ipl) echo "labels=$2" ;;
    # PLAN changes 4 and 6: minibatches of 16 pairs and 4500 pair-passes a model (10 epochs of
    # 450 training pairs, 50 of medium-expert's 90, there without early stopping), PT and LSTM
    # alike.
    pt | lstm) case "$3" in
          *-medium-expert) echo "labels=$2 $1.batch=16 $1.epochs=50 $1.patience=50" ;;
          *) echo "labels=$2 $1.batch=16 $1.epochs=10 $1.patience=5" ;;
        esac ;;
    seer) echo "labels=$2 $seer_args" ;;
  esac
}

# The second normalisation (own_score): the mean return of the SAC expert that made the task's
# datasets, the last save's row of its committed actors/returns.csv.
expert_return() {
  local f=$data/artefacts/$1/actors/returns.csv
  [ -f "$f" ] && awk -F, 'NR > 1 { r = $2 } END { if (r != "") print "score.expert_return=" r }' "$f"
  return 0
}

jobs=()
add() {  # ROOT NAME TASK METHOD SEED LABELS
  local root=$1 name=$2 task=$3 method=$4 seed=$5 labels=$6
  if [ "$method" = seer ] && [ -z "$seer_args" ]; then return 0; fi
  # (No value may hold a space: the job line is split on them. No trailing blank either: xargs
  # would continue the line onto the next.)
  local line="$root $task $method $seed preset=$name dataset=$data/$name-seer.hdf5 \
train.eval_every=4000 $(expert_return "$task") $(method_args "$method" "$labels" "$name")"
  jobs+=("${line% }")
}

# Main arm: seed by seed, medium-replay before medium-expert, all seven methods.
for seed in $seeds; do
  for s in "${sets[@]}"; do
    read -r name task pairs <<< "$s"
    made "$name" || continue
    l=$(labels "$name" "$task" "$pairs" "$seed" "" --teacher oracle)
    for method in $methods; do
      add "$out/runs/$name" "$name" "$task" "$method" "$seed" "$l"
    done
  done
done
# The noisy arm: seed 1, mr, pt and seer, two teachers (PT's human files' equal shares).
for s in "hopper-medium-replay gym-hopper 500 0.382" "walker2d-medium-replay gym-walker2d 500 0.234"; do
  read -r name task pairs share <<< "$s"
  made "$name" || continue
  mistake=$(labels "$name" "$task" "$pairs" 1 .mistake --teacher mistake)
  equal=$(labels "$name" "$task" "$pairs" 1 .equal --teacher oracle --equal-share "$share")
  for method in mr pt seer; do
    [[ " $methods " == *" $method "* ]] || continue
    add "$out/runs-noisy/$name-mistake" "$name" "$task" "$method" 1 "$mistake"
    add "$out/runs-noisy/$name-equal" "$name" "$task" "$method" 1 "$equal"
  done
done
[ "${#jobs[@]}" -gt 0 ] || exit 0
export -f run_one run_train commit_paths sample_cpu cpu_of_tree ticks_of_tree may_start
export BIN STEPS TAG PIN_COMMIT SEER_CONFIG_DIR
printf '%s\n' "${jobs[@]}" | xargs -r -P "${JOBS:-1}" -L 1 \
  bash -c 'ROOT=$0; mkdir -p "$ROOT"; export ROOT; run_one "$@"'
