#!/usr/bin/env bash
# Tables and plots of results/sokoban/ from the committed raw outputs (results/sokoban/PLAN.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=results/sokoban/runs
out=results/sokoban
./build/seer report $runs --values-from 20000 --normalize-by sac --out $out/summary.md > /dev/null
./build/seer report $runs --metric success_rate --out $out/success.md > /dev/null
./build/seer plot $runs --out $out/curves.png > /dev/null
./build/seer plot $runs --metric success_rate --out $out/success.png > /dev/null
./build/seer plot $runs --table values.csv --metric q_theta_relative_bias --out $out/value_bias.png > /dev/null
echo "wrote $out/summary.md, success.md, curves.png, success.png, value_bias.png"
