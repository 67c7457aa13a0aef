#!/usr/bin/env bash
# results/learning-unchanged/PLAN.md's readings from the raw outputs: per (task, method), the
# bootstrap CI of mean(after) − mean(before) with "before" its seeds 1–3 and, second, all
# committed seeds (`seer report --by runs_dir`), and the share of evaluation steps at which the
# after runs' mean lies within the before seeds' range. Runs not finished are left out.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-results/learning-unchanged}
after=${AFTER:-$out/runs}
bin=${SEER_BIN:-./build/seer}
declare -A before=(
  [sokoban-push-5x5-2/seer]=results/sokoban/runs/sokoban-push-5x5-2/seer
  [sokoban-push-5x5-2/pebble]=results/sokoban/runs/sokoban-push-5x5-2/pebble
  [dmc-cheetah-run/seer]=results/dmc/eta/eta0.1/dmc-cheetah-run/seer
  [dmc-cheetah-run/pebble]=results/dmc/runs/dmc-cheetah-run/pebble
)
same=() all=() present=()
for key in "${!before[@]}"; do
  [ -d "$after/$key" ] || continue
  task=${key%/*}
  steps=300000
  [[ $task == dmc-* ]] && steps=100000
  done_runs=()
  for d in "$after/$key"/seed*; do
    if tail -n 1 "$d/eval.csv" 2>/dev/null | grep -q "^$steps,"; then done_runs+=("$d"); fi
  done
  [ ${#done_runs[@]} -gt 0 ] || continue
  present+=("$key")
  # The same-seeds reading pairs after seeds 1-3 with before seeds 1-3; the second reading takes
  # every finished after run (PLAN.md change 3: seer's seeds 4-5 on cheetah) and every before seed.
  for d in "${done_runs[@]}"; do
    case ${d##*/seed} in 1 | 2 | 3) same+=("$d") ;; esac
    all+=("$d")
  done
  for s in 1 2 3; do same+=("${before[$key]}/seed$s"); done
  all+=("${before[$key]}")
done
if [ ${#present[@]} -eq 0 ]; then echo "no finished after-runs yet"; exit 0; fi
for part in sokoban dmc; do
  s=() a=()
  for d in "${same[@]}"; do [[ $d == *"$part"* ]] && s+=("$d"); done
  for d in "${all[@]}"; do [[ $d == *"$part"* ]] && a+=("$d"); done
  [ ${#s[@]} -gt 0 ] || continue
  steps=300000
  [ "$part" = dmc ] && steps=100000
  "$bin" report "${s[@]}" --by runs_dir --finished-at $steps --out $out/summary_${part}_seeds123.md > /dev/null
  "$bin" report "${a[@]}" --by runs_dir --finished-at $steps --out $out/summary_${part}_all_seeds.md > /dev/null
  "$bin" plot "${s[@]}" --by runs_dir --finished-at $steps --out $out/curves_${part}.png > /dev/null
done
# The share of evaluation steps at which the after runs' mean lies within the before seeds'
# range (the same seeds 1-3, and all committed seeds).
pairs=()
for key in "${present[@]}"; do pairs+=("$key=${before[$key]}"); done
/usr/bin/python3 - "$after" "${pairs[@]}" <<'PY' > $out/within_range.md
import csv, glob, os, sys
after = sys.argv[1]
before = dict(a.split("=", 1) for a in sys.argv[2:])  # key -> committed runs, from the script's map
keys = list(before)
def curve(d):
    with open(os.path.join(d, "eval.csv")) as f:
        return {int(r["step"]): float(r["true_episode_reward"]) for r in csv.DictReader(f)}
print("# After-runs' mean within the before seeds' range, per evaluation step\n")
print("| task / method | after seeds | before seeds | steps | within range (seeds 1-3 against 1-3) | within range (all after against all before) |")
print("|---|---:|---:|---:|---:|---:|")
for key in sorted(keys):
    last = 300000 if key.startswith("sokoban") else 100000
    a_all = {os.path.basename(d): c for d, c in
             ((d, curve(d)) for d in sorted(glob.glob(os.path.join(after, key, "seed*"))))
             if c and max(c) >= last}
    b_all = {os.path.basename(d): curve(d) for d in sorted(glob.glob(os.path.join(before[key], "seed*")))}
    same = ("seed1", "seed2", "seed3")
    a_same = [a_all[s] for s in same if s in a_all]
    b_same = [b_all[s] for s in same if s in b_all]
    steps = sorted(set.intersection(*[set(c) for c in list(a_all.values()) + list(b_all.values())]))
    def share(a, bs):
        n = 0
        for t in steps:
            m = sum(c[t] for c in a) / len(a)
            n += min(c[t] for c in bs) <= m <= max(c[t] for c in bs)
        return n / len(steps) if steps and a else float("nan")
    print(f"| {key} | {len(a_all)} | {len(b_all)} | {len(steps)} | {share(a_same, b_same):.2f} | "
          f"{share(list(a_all.values()), list(b_all.values())):.2f} |")
PY
echo "wrote $out/summary_*.md, curves_*.png, within_range.md"
