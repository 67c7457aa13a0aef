#!/usr/bin/env bash
# Tables and plots of results/craftenv/ from the committed raw outputs (PLAN.md): per task, the
# final score (mean of the last 5 evaluations of the true return) of seer, pebble-dqn, pebble and
# sac with the bootstrap comparisons, and the success rate beside it; on craft-strip, seer and
# pebble at 1M steps (960k–1M) and all four methods at 260k–300k (the seer–pebble-dqn
# comparison); the curves; and the test of the paper's 30%-of-samples sentence
# (craftenv_fraction.py). Only runs that reached their step budget count (the others are named
# on stderr as left out).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=results/craftenv/runs
out=results/craftenv
seer=${SEER_BIN:-./build/seer}
strip=$runs/craft-strip
# A table or plot whose runs have not reached their budget yet is skipped, with the reason.
err=$(mktemp)
trap 'rm -f "$err"' EXIT
try() { "$@" > /dev/null 2> "$err" || echo "skipped: $(tail -n 1 "$err")"; }
if [ -d "$strip" ]; then
  long=()
  for m in seer pebble; do [ -d "$strip/$m" ] && long+=("$strip/$m"); done
  if [ ${#long[@]} -gt 0 ]; then
    try $seer report "${long[@]}" --finished-at 1000000 --out $out/strip_1m.md
    try $seer report "${long[@]}" --finished-at 1000000 --metric success_rate \
      --out $out/strip_1m_success.md
    try $seer plot "${long[@]}" --finished-at 1000000 --out $out/strip_1m_curves.png
  fi
  # Every strip run at 260k-300k: the 1M runs read at the short runs' last five evaluations.
  try $seer report "$strip" --finished-at 300000 --window 260000:300000 \
    --out $out/strip_300k.md
  try $seer report "$strip" --finished-at 300000 --window 260000:300000 --metric success_rate \
    --out $out/strip_300k_success.md
fi
for task in craft-block craft-two-story; do
  [ -d "$runs/$task" ] || continue
  short=${task#craft-}
  try $seer report "$runs/$task" --finished-at 300000 --out $out/${short}.md
  try $seer report "$runs/$task" --finished-at 300000 --metric success_rate \
    --out $out/${short}_success.md
  try $seer plot "$runs/$task" --finished-at 300000 --out $out/${short}_curves.png
done
if [ -d "$strip/seer" ] && [ -d "$strip/pebble" ]; then
  /usr/bin/python3 scripts/experiments/craftenv_fraction.py "$strip/seer" "$strip/pebble" 1000000 \
    > $out/strip_30_percent.txt.tmp && mv $out/strip_30_percent.txt.tmp $out/strip_30_percent.txt ||
    { rm -f $out/strip_30_percent.txt.tmp; echo "skipped: the 30% test (no finished seer and pebble runs)"; }
fi
echo "wrote the tables (*.md), curves (*.png) and strip_30_percent.txt into $out"
