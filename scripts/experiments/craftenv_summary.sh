#!/usr/bin/env bash
# Tables and plots of results/craftenv/ from the committed raw outputs (PLAN.md, change 5): per
# task (craft-*-alternate), the final score (mean of the last 5 evaluations of the true return,
# 960k–1M) of seer, pebble, pebble-dqn and sac with the bootstrap comparisons, and the success
# rate beside it; the curves; and the test of the paper's 30%-of-samples sentence on the strip
# (craftenv_fraction.py). Only runs that reached 1M steps count (the others are named on stderr
# as left out).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=results/craftenv/runs
out=${OUT:-results/craftenv}
seer=${SEER_BIN:-./build/seer}
steps=1000000
# A table or plot whose runs have not reached their budget yet is skipped, with the reason.
err=$(mktemp)
trap 'rm -f "$err"' EXIT
try() { "$@" > /dev/null 2> "$err" || echo "skipped: $(tail -n 1 "$err")"; }
for task in craft-strip craft-block craft-two-story; do
  dir=$runs/$task-alternate
  [ -d "$dir" ] || continue
  short=${task#craft-}
  try $seer report "$dir" --finished-at $steps --out $out/${short}.md
  try $seer report "$dir" --finished-at $steps --metric success_rate --out $out/${short}_success.md
  try $seer plot "$dir" --finished-at $steps --out $out/${short}_curves.png
done
strip=$runs/craft-strip-alternate
if [ -d "$strip/seer" ] && [ -d "$strip/pebble" ]; then
  /usr/bin/python3 scripts/experiments/craftenv_fraction.py "$strip/seer" "$strip/pebble" $steps \
    > $out/strip_30_percent.txt.tmp && mv $out/strip_30_percent.txt.tmp $out/strip_30_percent.txt ||
    { rm -f $out/strip_30_percent.txt.tmp; echo "skipped: the 30% test (no finished seer and pebble runs)"; }
fi
echo "wrote the tables (*.md), curves (*.png) and strip_30_percent.txt into $out"
