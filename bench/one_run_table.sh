#!/usr/bin/env bash
# Issue 17's one-run table: the issue's figures before (BEFORE, default f7817f0: the commit that
# fixed the benchmarks, before any speed change) and after (this tree's build/), measured in one
# sitting, the two programs alternating REPS times (default 3), then tabulated with medians by
# bench/one_run_table.py. Run it on a quiet machine: pause the experiments first (SIGSTOP).
# Raw outputs go to OUT (default /tmp/one_run_table); the table is printed.
#   BEFORE=<commit> REPS=3 OUT=/tmp/one_run_table bash bench/one_run_table.sh > table.md
set -euo pipefail
cd "$(dirname "$0")/.."
before=${BEFORE:-f7817f02d6f38f61a9b4861fa09616bc71d07e5e}
reps=${REPS:-3}
out=${OUT:-/tmp/one_run_table}
mkdir -p "$out"
export OPENBLAS_CORETYPE=Haswell ONEDNN_MAX_CPU_ISA=AVX2
# The before programs: built once from that commit's source (scripts/experiments/pin_build.sh).
PIN_TARGETS="sac_bench loop_bench pref_bench" \
  bash scripts/experiments/pin_build.sh "$before" build-bench-before > /dev/null
cmake --build build --target sac_bench loop_bench pref_bench > /dev/null
for r in $(seq 1 "$reps"); do
  for v in before after; do
    bin=build/; [ "$v" = before ] && bin=build-bench-before/build/
    echo "rep $r: $v" >&2
    "${bin}sac_bench" --benchmark_filter='BM_SacUpdate|BM_ConservativeCriticUpdate' \
      --benchmark_out="$out/sac.$v.$r.json" --benchmark_out_format=json > /dev/null 2>&1
    # r̂ of new transitions: one row at a time before; late, in blocks, after.
    filter='BM_RewardLateSteps'; [ "$v" = before ] && filter='BM_RewardOneStep'
    "${bin}pref_bench" --benchmark_filter="$filter" \
      --benchmark_out="$out/pref.$v.$r.json" --benchmark_out_format=json > /dev/null 2>&1
    SEER_BENCH_REPS=1 "${bin}loop_bench" --benchmark_filter='BM_ContinuousWindows|BM_SokobanSteady' \
      > "$out/loop.$v.$r.txt" 2>&1
  done
done
/usr/bin/python3 bench/one_run_table.py "$out" "$reps" "$before"
