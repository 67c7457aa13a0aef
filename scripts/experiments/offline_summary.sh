#!/usr/bin/env bash
# Tables and plots of results/offline/ (results/offline/PLAN.md, "Report") from the raw outputs;
# runs not yet at 40,000 updates are left out (and named on stderr), so it can run while the
# experiment goes on.
#   - per dataset: the D4RL-normalised final score (mean d4rl_score of the last 5 evaluations,
#     24k–40k) of every method with the bootstrap comparisons (seer report), the raw returns,
#     the curves;
#   - the noisy-label arm (runs-noisy/, seed 1): the same tables;
#   - table.md: the paper's shape with its numbers beside ours, seer against each method, the
#     reward models' held-out accuracy and r̂–r correlation, CPU hours (offline_table.py).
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
  try "$seer" plot "$dir" --finished-at "$finished" --metric d4rl_score --out "$out/${ds}_curves.png"
done
if [ -d "$noisy" ]; then
  try "$seer" report "$noisy" --finished-at "$finished" --metric d4rl_score --out "$out/noisy.md"
fi
/usr/bin/python3 scripts/experiments/offline_table.py "$out" "$runs" "$finished"
echo "wrote the tables (*.md, table.md) and curves (*_curves.png) into $out"
