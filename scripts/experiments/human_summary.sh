#!/usr/bin/env bash
# Tables, plots and the verdict of results/human/ (results/human/PLAN.md, "Scores and the rule")
# from the raw outputs; runs not yet at 100k steps are left out (and named), so it can run while
# the experiment goes on.
#   - final fraction = mean on_hind_legs_fraction of the evaluations at 80k..100k; final return
#     the same evaluations' hind-legs reward (seer report --window 80000:100000);
#   - "learns the gait" = final fraction ≥ 0.5 in ≥ 4 of 5 seeds (fixed in PLAN.md);
#   - the stand-in's consistency on the gold pairs (labels.csv: a gold pair repeats an earlier
#     pair; consistent when it gets the same preference), per run.
# CLIPS=1 also renders an evaluation episode of the best and the median seer run's final actor.
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${RUNS:-results/human/runs}
out=${OUT:-results/human}
bin=${SEER:-./build/seer}
"$bin" report $runs --finished-at 100000 --window 80000:100000 --metric on_hind_legs_fraction \
  --out $out/summary_fraction.md > /dev/null
"$bin" report $runs --finished-at 100000 --window 80000:100000 --out $out/summary_return.md > /dev/null
"$bin" plot $runs --finished-at 100000 --metric on_hind_legs_fraction --out $out/fraction.png > /dev/null
"$bin" plot $runs --finished-at 100000 --out $out/curves.png > /dev/null
"$bin" plot $runs --finished-at 100000 --table updates.csv --metric entropy --out $out/entropy.png \
  > /dev/null

# The rule, per arm, from each finished run's eval.csv.
final_of() {  # COLUMN eval.csv → mean of COLUMN over steps 80000..100000
  awk -F, -v col="$1" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == col) c = i; next }
           $1 >= 80000 && $1 <= 100000 { s += $c; n++ }
           END { if (n == 3) printf "%.4f", s / n; else printf "nan" }' "$2"
}
final_fraction() { final_of on_hind_legs_fraction "$1"; }
consistency() {  # labels.csv → "agreed/gold" over the gold pairs (retractions left out)
  /usr/bin/python3 - "$1" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["retracted"] in ("0", "")]
if rows and "gold_of" not in rows[0]:
    print("n/a (exported without gold_of)")
    sys.exit()
first = {}
for r in rows:
    if r["gold"] == "0":
        first.setdefault(r["pair_id"], r["preference"])
gold = [r for r in rows if r["gold"] == "1" and r["gold_of"] in first]
agreed = sum(r["preference"] == first[r["gold_of"]] for r in gold)
print(f"{agreed}/{len(gold)}")
PY
}
{
  echo "# The human experiment: final fractions and the rule"
  echo
  echo "Written by scripts/experiments/human_summary.sh from the runs' eval.csv (finished runs"
  echo "only). Final fraction = mean on_hind_legs_fraction of the evaluations at 80k, 90k, 100k;"
  echo "an arm learns the gait when it is ≥ 0.5 in ≥ 4 of 5 seeds (results/human/PLAN.md)."
  echo
  echo "| arm | seeds | final fraction per seed | ≥ 0.5 | verdict | gold consistency |"
  echo "|---|---:|---|---:|---|---|"
  for arm in dmc-cheetah-hind-legs/seer dmc-cheetah-hind-legs/pebble dmc-cheetah-hind-legs/sac \
             dmc-cheetah-run/sac; do
    fr=() cons=() n=0 hit=0
    for d in $runs/$arm/seed*; do
      [ -f "$d/eval.csv" ] && tail -n 1 "$d/eval.csv" | grep -q "^100000," || continue
      f=$(final_fraction "$d/eval.csv")
      fr+=("$(basename "$d"): $f")
      n=$((n + 1))
      awk -v f="$f" 'BEGIN { exit !(f >= 0.5) }' && hit=$((hit + 1))
      [ -f "$d/labels.csv" ] && cons+=("$(basename "$d"): $(consistency "$d/labels.csv")")
    done
    verdict="—"
    if [ "$n" -ge 5 ]; then
      if [ "$hit" -ge 4 ]; then verdict="learns the gait"; else verdict="does not learn the gait"; fi
    elif [ "$n" -gt 0 ]; then
      verdict="$n of 5 seeds so far"
    fi
    [ "$arm" = dmc-cheetah-run/sac ] && [ "$n" -gt 0 ] && verdict="control ($n of 3 seeds)"
    echo "| $arm | $n | ${fr[*]:-} | $hit | $verdict | ${cons[*]:-—} |"
  done
} > $out/verdict.md

if [ "${CLIPS:-0}" = 1 ]; then
  # The best and the median seer run by final fraction (the median: the lower middle one);
  # equal fractions (all 0, say) are ranked by the final return of the same evaluations.
  mapfile -t ranked < <(for d in $runs/dmc-cheetah-hind-legs/seer/seed*; do
      [ -f "$d/actors/step_100000.ckpt" ] || continue
      echo "$(final_fraction "$d/eval.csv") $(final_of true_episode_reward "$d/eval.csv") $d"
    done | sort -k1,1gr -k2,2gr | cut -d' ' -f3-)
  if [ "${#ranked[@]}" -gt 0 ]; then
    best=${ranked[0]} median=${ranked[$(( (${#ranked[@]} - 1) / 2 ))]}
    for pick in "best:$best" "median:$median"; do
      name=${pick%%:*} d=${pick#*:}
      "$bin" env video --task dmc-cheetah-hind-legs --seed 0 --actor "$d/actors/step_100000.ckpt" --size 320x320 \
        --out "$out/clip_seer_${name}_$(basename "$d").webp" > /dev/null
    done
  fi
fi
echo "wrote the tables and plots under $out/"
