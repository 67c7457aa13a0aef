#!/usr/bin/env bash
# Tables and plots of results/dmc/ from the raw outputs (results/dmc/PLAN.md); runs not yet at
# 100k steps are left out (and named), so it can run while the experiment goes on.
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=results/dmc/runs
out=results/dmc
./build/seer report $runs --finished-at 100000 --values-from 20000 --normalize-by sac --out $out/summary.md > /dev/null
./build/seer report $runs --finished-at 100000 --last 3 --normalize-by sac --out $out/summary_last3.md > /dev/null
./build/seer plot $runs --finished-at 100000 --out $out/curves.png > /dev/null
./build/seer plot $runs --finished-at 100000 --table values.csv --metric q_min_relative_bias --out $out/value_bias.png > /dev/null
./build/seer plot $runs --finished-at 100000 --table updates.csv --metric entropy --out $out/entropy.png > /dev/null
if [ -d results/dmc/eta ]; then
  # η = 6 is the main runs' seer, seeds 1-3.
  main=()
  for s in 1 2 3; do
    d=$runs/dmc-cheetah-run/seer/seed$s
    [ -f "$d/eval.csv" ] && main+=("$d")
  done
  ./build/seer report results/dmc/eta --finished-at 100000 "${main[@]}" --by seer.eta --out $out/eta.md > /dev/null
  ./build/seer plot results/dmc/eta --finished-at 100000 "${main[@]}" --by seer.eta --out $out/eta.png > /dev/null
  ./build/seer plot results/dmc/eta --finished-at 100000 "${main[@]}" --by seer.eta --table updates.csv --metric entropy --out $out/eta_entropy.png > /dev/null
  # The two smallest η against PEBBLE of the same seeds. PEBBLE does not use seer.eta: its
  # group label shows the config's unused default (6).
  ./build/seer report results/dmc/eta/eta0 results/dmc/eta/eta0.1 \
    $runs/dmc-cheetah-run/pebble/seed{1,2,3} --finished-at 100000 --by seer.eta \
    --out $out/eta_pebble.md > /dev/null
  # Issue 18: η = 0.1 (the continuous presets' default) against PEBBLE and against η = 0, both
  # tasks, 5 seeds each (PLAN.md's protocol; results/dmc/eta/eta0 and eta0.1).
  ./build/seer report results/dmc/eta/eta0 results/dmc/eta/eta0.1 \
    $runs/dmc-cheetah-run/pebble $runs/dmc-walker-walk/pebble --finished-at 100000 --by seer.eta \
    --out $out/eta01.md > /dev/null
  ./build/seer plot results/dmc/eta/eta0 results/dmc/eta/eta0.1 \
    $runs/dmc-cheetah-run/pebble $runs/dmc-walker-walk/pebble --finished-at 100000 --by seer.eta \
    --out $out/eta01.png > /dev/null
fi
echo "wrote the tables and plots under $out/"
