#!/usr/bin/env bash
# Tables and plots of results/sokoban-1m/ from the committed raw outputs (PLAN.md): the final
# score (last 5 evaluations, 960k–1M), the early area under the curve (evaluations 10k–200k) and
# the overall area (10k–1M), each with the bootstrap comparisons; success rates; value accuracy
# from 900k on; CPU hours and the seer / pebble-dqn and seer / pebble CPU ratios (cost.md); curves. Only runs that reached 1M count (the others are listed as left out).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=results/sokoban-1m/runs
out=${OUT:-results/sokoban-1m}  # OUT: another folder, e.g. an interim summary
mkdir -p "$out"
seer=./build/seer
done_at="--finished-at 1000000"
$seer report $runs $done_at --values-from 900000 --normalize-by sac --out $out/final.md > /dev/null
$seer report $runs $done_at --window 10000:200000 --out $out/early_auc.md > /dev/null
$seer report $runs $done_at --window 10000:1000000 --out $out/overall_auc.md > /dev/null
$seer report $runs $done_at --metric success_rate --out $out/success.md > /dev/null
$seer plot $runs $done_at --out $out/curves.png > /dev/null
$seer plot $runs $done_at --metric success_rate --out $out/success.png > /dev/null
$seer plot $runs $done_at --table values.csv --metric q_theta_relative_bias --out $out/value_bias.png > /dev/null
/usr/bin/python3 scripts/experiments/sokoban_1m_cost.py $runs $out
echo "wrote $out/final.md, early_auc.md, overall_auc.md, success.md, cost.md, curves.png, success.png, value_bias.png"
