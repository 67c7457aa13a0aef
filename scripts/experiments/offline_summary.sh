#!/usr/bin/env bash
# Tables and plots of results/offline/ (results/offline/PLAN.md, "Report") from the raw outputs;
# runs not yet at 40,000 updates are left out (and named on stderr), so it can run while the
# experiment goes on.
#   - per dataset: the D4RL-normalised final score (mean d4rl_score of the last 5 evaluations,
#     24k–40k) of every method with the bootstrap comparisons (seer report), the raw returns,
#     the curves;
#   - the noisy-label arm (runs-noisy/<dataset>-<teacher>/, seed 1): the same tables, one per
#     (dataset, teacher);
#   - table.md: the paper's shape with its numbers beside ours (and the mean over the datasets),
#     seer against each method, the reward models' held-out accuracy and r̂–r correlation, value
#     accuracy, CPU hours, the noisy arm beside the oracle labels (offline_table.py).
# RUNS, OUT and FINISHED_AT override the folders and the budget (a test on small runs).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${RUNS:-results/offline/runs}
noisy=${NOISY:-results/offline/runs-noisy}
out=${OUT:-results/offline}
seer=${SEER_BIN:-./build/seer}
finished=${FINISHED_AT:-40000}
mkdir -p "$out"
# A table or plot whose runs have not reached their budget yet is skipped, with the reason.
err=$(mktemp)
trap 'rm -f "$err"' EXIT
try() { "$@" > /dev/null 2> "$err" || echo "skipped: $(tail -n 1 "$err")"; }
for ds in hopper-medium-replay hopper-medium-expert walker2d-medium-replay walker2d-medium-expert; do
  dir=$runs/$ds
  [ -d "$dir" ] || continue
  try "$seer" report "$dir" --finished-at "$finished" --metric d4rl_score --out "$out/$ds.md"
  try "$seer" report "$dir" --finished-at "$finished" --out "$out/${ds}_return.md"
  # The second normalisation, by seer's own uniform random policy and SAC expert.
  try "$seer" report "$dir" --finished-at "$finished" --metric own_score --out "$out/${ds}_own.md"
  try "$seer" plot "$dir" --finished-at "$finished" --metric d4rl_score --out "$out/${ds}_curves.png"
done
# The noisy arm, one report per (dataset, teacher): the teachers' runs share a task and a method,
# so one report over runs-noisy/ would pool them.
if [ -d "$noisy" ]; then
  for arm in "$noisy"/*/; do
    [ -d "$arm" ] || continue
    name=$(basename "$arm")
    try "$seer" report "$arm" --finished-at "$finished" --metric d4rl_score \
      --out "$out/noisy_$name.md"
  done
fi
/usr/bin/python3 scripts/experiments/offline_table.py "$out" "$runs" "$finished" "$noisy"
echo "wrote the tables (*.md, table.md) and curves (*_curves.png) into $out"
