#!/usr/bin/env bash
# Where the experiments stand: for each experiment folder under results/, the finished runs
# committed (a tracked eval.csv), and the runs in flight in this work tree (checkpoints, not yet
# committed), with their last evaluated step. Reads files only; starts nothing.
set -euo pipefail
cd "$(dirname "$0")/../.."
echo "finished runs committed, by experiment:"
git ls-files 'results/**/eval.csv' | awk -F/ '{
    # results/<exp>/[<sub>/]runs/<task>/<method>/seed<k>/eval.csv, or results/dmc/eta/eta<x>/...
    n = NF - 4; key = $2; for (i = 3; i <= n; ++i) key = key "/" $i
    count[key]++ } END { for (k in count) printf "  %-34s %4d\n", k, count[k] }' | sort
echo "in flight (checkpointed, not committed):"
find results -path '*/checkpoints/LATEST' 2> /dev/null | sort | while IFS= read -r latest; do
  run=${latest%/checkpoints/LATEST}
  git ls-files --error-unmatch "$run/eval.csv" > /dev/null 2>&1 && continue
  step=$(tail -n 1 "$run/eval.csv" 2> /dev/null | cut -d, -f1)
  printf '  %-70s last evaluation at step %s\n' "$run" "${step:-none}"
done
