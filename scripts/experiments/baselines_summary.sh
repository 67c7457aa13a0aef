#!/usr/bin/env bash
# Tables and plots of results/baselines/ (results/baselines/PLAN.md) from the raw outputs; runs
# not yet at 100k steps are left out (and named on stderr), so it can run while the experiment
# goes on. Arm 1 (DMC): the new pebble, surf and mrn runs beside sac (results/dmc/runs, true
# reward) and seer at η = 0.1 (results/dmc/eta/eta0.1). Arm 2 (quadruped walk): its own runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=results/baselines
runs=$out/runs
bin=${SEER_BIN:-./build/seer}
dmc=()
for task in dmc-cheetah-run dmc-walker-walk; do
  for m in pebble surf mrn; do [ -d "$runs/$task/$m" ] && dmc+=("$runs/$task/$m"); done
  # PLAN.md change 4: cheetah pebble seeds 1-3 are results/learning-unchanged's.
  lu=results/learning-unchanged/runs/$task/pebble
  [ "$task" = dmc-cheetah-run ] && [ -d "$lu" ] && dmc+=("$lu")
  [ -d "results/dmc/runs/$task/sac" ] && dmc+=("results/dmc/runs/$task/sac")
  [ -d "results/dmc/eta/eta0.1/$task/seer" ] && dmc+=("results/dmc/eta/eta0.1/$task/seer")
done
if [ ${#dmc[@]} -gt 0 ]; then
  "$bin" report "${dmc[@]}" --finished-at 100000 --values-from 20000 --normalize-by sac \
    --out $out/summary_dmc.md > /dev/null
  "$bin" report "${dmc[@]}" --finished-at 100000 --last 3 --normalize-by sac \
    --out $out/summary_dmc_last3.md > /dev/null
  "$bin" plot "${dmc[@]}" --finished-at 100000 --out $out/curves_dmc.png > /dev/null
  "$bin" plot "${dmc[@]}" --finished-at 100000 --table values.csv \
    --metric q_min_relative_bias --out $out/value_bias_dmc.png > /dev/null
fi
if [ -d "$runs/dmc-quadruped-walk" ]; then
  "$bin" report "$runs/dmc-quadruped-walk" --finished-at 100000 --values-from 20000 \
    --normalize-by sac --out $out/summary_quadruped.md > /dev/null
  "$bin" plot "$runs/dmc-quadruped-walk" --finished-at 100000 --out $out/curves_quadruped.png > /dev/null
fi
# table.md (baselines_table.py): score over SAC and its mean beside the later version's Table 1,
# the η = 6 seer runs labelled, seer against each method, value bias, CPU time per run.
groups=$(mktemp)
trap 'rm -f "$groups"' EXIT
for task in dmc-cheetah-run dmc-walker-walk; do
  for m in pebble surf mrn; do
    [ -d "$runs/$task/$m" ] && printf '%s\t%s\t%s\n' "$task" "$m" "$runs/$task/$m"
  done
  lu=results/learning-unchanged/runs/$task/pebble
  [ "$task" = dmc-cheetah-run ] && [ -d "$lu" ] && printf '%s\tpebble\t%s\n' "$task" "$lu"
  printf '%s\tsac\t%s\n' "$task" "results/dmc/runs/$task/sac"
  printf '%s\tseer\t%s\n' "$task" "results/dmc/eta/eta0.1/$task/seer"
  printf '%s\tseer (η = 6)\t%s\n' "$task" "results/dmc/runs/$task/seer"
done > "$groups"
if [ -d "$runs/dmc-quadruped-walk" ]; then
  for d in "$runs"/dmc-quadruped-walk/*/; do
    printf 'dmc-quadruped-walk\t%s\t%s\n' "$(basename "$d")" "${d%/}"
  done >> "$groups"
fi
/usr/bin/python3 scripts/experiments/baselines_table.py "$out" "$groups"
echo "wrote the tables and plots under $out/"
