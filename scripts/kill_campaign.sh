#!/usr/bin/env bash
# The kill -9 campaign of docs/reliability.md (issue 24): SIGKILL at random moments of
#   train   `seer train` (SEER on Sokoban Push-5x5-1; an evaluation and a checkpoint every 250
#           steps; every other kill waits until a checkpoint is being written), resumed with
#           `seer train --resume`; at the end its eval.csv, feedback.csv and values.csv must
#           equal, byte for byte, those of the same run never killed;
#   make    `seer dataset make --kind medium-replay` on a short SAC run (its resumable rerun to
#           the medium step, the returns cache, the atomic HDF5 write), run again after each
#           kill; at the end the file must equal the one an unkilled make wrote, and after every
#           kill there is either no output file or that same file;
#   serve   `seer label serve` while a scripted labeller (scripts/kill_labeller.py) posts
#           labels; restarted after each kill; every label the server acknowledged with a 2xx
#           must be in the store with the choice sent (none lost, none changed);
#   human   the trainer with a person in the loop (scripts/human_kill_campaign.sh).
# After every kill, each SQLite store and checkpoint left must open; counted: kills, kills that
# landed inside a checkpoint or dataset write (a *.tmp file left behind), resumes, failures.
#
# Usage: scripts/kill_campaign.sh BUILD_DIR [TRAIN_KILLS] [MAKE_KILLS] [SERVE_KILLS]
#                                 [HUMAN_KILLS] [WORK_DIR]
#   defaults 40 20 25 20 (105 kills), WORK_DIR /tmp/seer_kill_campaign (emptied first).
# Prints one line per part and a table row for docs/reliability.md; exits 1 on any failure.
set -euo pipefail
build=$(cd "${1:?usage: $0 BUILD_DIR [TRAIN] [MAKE] [SERVE] [HUMAN] [WORK]}" && pwd)
train_kills=${2:-40} make_kills=${3:-20} serve_kills=${4:-25} human_kills=${5:-20}
work=${6:-/tmp/seer_kill_campaign}
here=$(cd "$(dirname "$0")" && pwd)
seer=$build/seer
fixture=$build/seer_label_fixture
for b in "$seer" "$fixture"; do [[ -x $b ]] || { echo "error: $b is not built" >&2; exit 2; }; done
rm -rf "$work"
mkdir -p "$work"
fail=0
failure() { echo "FAIL: $*" >&2; fail=1; }
# A delay drawn uniformly in [lo, hi) seconds.
delay() { awk -v s="$RANDOM$RANDOM" -v lo="$1" -v hi="$2" 'BEGIN { srand(s); printf "%.2f", lo + (hi - lo) * rand() }'; }
# Files a write left half-done (the atomic writes' temp files) under a folder.
tmp_left() { find "$1" -name '*.tmp' 2>/dev/null | wc -l; }
# Waits (busy, at most `3` seconds) until a temp file of an atomic write exists under folder `2`
# and then kills process `1`: a kill inside a write. Falls back to killing at the deadline.
kill_in_write() {
  local pid=$1 dir=$2 end=$((SECONDS + ${3:-20}))
  while ((SECONDS < end)) && kill -0 "$pid" 2>/dev/null; do
    if [[ -n $(find "$dir" -name '*.tmp' -print -quit 2>/dev/null) ]]; then break; fi
  done
  kill -9 "$pid" 2>/dev/null || true
}

# ---- train ---------------------------------------------------------------------------------
train_args=(task=sokoban-push-5x5-1 method=seer seed=3 threads=1 train.steps=15000
            train.seed_steps=500 train.eval_every=250 train.eval_episodes=2
            train.checkpoint_keep=2 pref.feedback_every=1000 pref.budget=100
            train.progress_seconds=3600)
"$seer" train "${train_args[@]}" runs_dir="$work/train" name=reference > "$work/train.ref.log" 2>&1
ref=$work/train/sokoban-push-5x5-1/seer/reference
victim=$work/train/sokoban-push-5x5-1/seer/victim
in_write=0 resumed=0
for ((k = 0; k <= train_kills; ++k)); do
  if [[ -f $victim/checkpoints/LATEST ]]; then
    args=(--resume "$victim")
    resumed=$((resumed + 1))
  else
    rm -rf "$victim"
    args=("${train_args[@]}" runs_dir="$work/train" name=victim)
  fi
  "$seer" train "${args[@]}" >> "$work/train.victim.log" 2>&1 &
  pid=$!
  if ((k == train_kills)); then
    wait $pid || failure "train: the last run (no kill) exited with an error"
    break
  fi
  # Every other kill waits for a checkpoint being written; the others come at random times.
  if ((k % 2 == 1)); then
    sleep "$(delay 0.2 1)"
    kill_in_write $pid "$victim/checkpoints"
  else
    sleep "$(delay 0.3 4)"
    kill -9 $pid 2>/dev/null || true
  fi
  wait $pid 2>/dev/null || true
  n=$(tmp_left "$victim")
  ((n > 0)) && in_write=$((in_write + 1))
  # Ended before the kill: start the next one earlier, but keep the count of kills honest.
  if [[ -f $victim/eval.csv ]] && tail -n 1 "$victim/eval.csv" | grep -q "^15000,"; then
    failure "train: the run finished before kill $k (choose shorter delays)"
    break
  fi
done
for f in eval.csv feedback.csv values.csv; do
  if [[ -f $ref/$f ]] && ! cmp -s "$ref/$f" "$victim/$f"; then
    failure "train: $f differs from the unkilled run's"
  fi
done
echo "train: $train_kills kills, $in_write inside a checkpoint write, $resumed resumes; eval, feedback and value curves identical to the unkilled run: $([[ $fail == 0 ]] && echo yes || echo NO)"
train_fail=$fail

# ---- make ----------------------------------------------------------------------------------
fail=0
sac_args=(task=gym-hopper method=sac seed=2 threads=1 train.steps=3000 train.seed_steps=500
          train.eval_every=1000 train.eval_episodes=2 train.actor_every=1000
          train.value_states=0 runs_dir="$work/make" name=sac)
"$seer" train "${sac_args[@]}" > "$work/make.sac.log" 2>&1
cp -r "$work/make/gym-hopper/sac/sac" "$work/make/gym-hopper/sac/sac-victim"
make_args=(--task gym-hopper --kind medium-replay --seed 1 --eval-episodes 2)
"$seer" dataset make --run "$work/make/gym-hopper/sac/sac" "${make_args[@]}" \
  --out "$work/make/reference.hdf5" > "$work/make.ref.log" 2>&1
out=$work/make/victim.hdf5
in_write=0 landed=0
for ((k = 0; k <= make_kills; ++k)); do
  "$seer" dataset make --run "$work/make/gym-hopper/sac/sac-victim" "${make_args[@]}" \
    --out "$out" >> "$work/make.victim.log" 2>&1 &
  pid=$!
  if ((k == make_kills)); then
    wait $pid || failure "make: the last make (no kill) exited with an error"
    break
  fi
  # Every other kill waits for a write (the rerun's checkpoints, the returns cache, the HDF5).
  if ((k % 2 == 1)); then
    kill_in_write $pid "$work/make" 60
    landed=$((landed + 1))
  else
    sleep "$(delay 0.2 3)"
    kill -9 $pid 2>/dev/null && landed=$((landed + 1)) || true
  fi
  wait $pid 2>/dev/null || true
  n=$(tmp_left "$work/make")
  ((n > 0)) && in_write=$((in_write + 1))
  if [[ -f $out ]]; then
    cmp -s "$out" "$work/make/reference.hdf5" || failure "make: kill $k left a different $out"
    rm -f "$out"
  fi
done
cmp -s "$out" "$work/make/reference.hdf5" || failure "make: the dataset differs from the unkilled make's"
"$seer" dataset info "$out" > /dev/null || failure "make: the dataset does not read"
echo "make: $make_kills kills ($landed while running), $in_write inside a write; dataset identical to the unkilled make's: $([[ $fail == 0 ]] && echo yes || echo NO)"
make_fail=$fail

# ---- serve ---------------------------------------------------------------------------------
fail=0
run=$work/serve/run
mkdir -p "$run"
"$fixture" publish "$run/labels.sqlite" --pairs 10000 --frames 2 --size 8 > /dev/null
acked=$work/serve/acked.txt
: > "$acked"
for ((k = 1; k <= serve_kills; ++k)); do
  log=$work/serve/serve.$k.log
  "$seer" label serve "$run" --port 0 --rate 100000 > "$log" 2>&1 &
  pid=$!
  for ((i = 0; i < 200; ++i)); do grep -qs "login?token=" "$log" && break; sleep 0.05; done
  url=$(grep -o 'http://[^ ]*login?token=[0-9a-f]*' "$log" | head -1)
  [[ -n $url ]] || { failure "serve: no login URL in $log"; kill -9 $pid; break; }
  /usr/bin/python3 "$here/kill_labeller.py" "$url" "$acked" --seconds 60 &
  person=$!
  sleep "$(delay 0.3 2)"
  kill -9 $pid 2>/dev/null || true
  wait $pid 2>/dev/null || true
  wait $person 2>/dev/null || true
done
"$fixture" dump "$run/labels.sqlite" > "$work/serve/dump.json" || failure "serve: the store does not open"
/usr/bin/python3 - "$work/serve/dump.json" "$acked" <<'PY' || fail=1
import json, sys
dump = json.load(open(sys.argv[1]))
stored = {l["pair_id"]: l["choice"] for l in dump["labels"]}
acked = [line.split() for line in open(sys.argv[2]) if line.strip()]
lost = [p for p, c in acked if int(p) not in stored]
changed = [p for p, c in acked if int(p) in stored and stored[int(p)] != c]
print(f"serve: {len(acked)} labels acknowledged, {len(stored)} in the store, "
      f"{len(lost)} lost, {len(changed)} changed")
sys.exit(1 if lost or changed or not acked else 0)
PY
((fail)) && echo "FAIL: serve: an acknowledged label is missing or changed" >&2
echo "serve: $serve_kills kills of the label server while labelling: $([[ $fail == 0 ]] && echo ok || echo FAILED)"
serve_fail=$fail

# ---- human ---------------------------------------------------------------------------------
fail=0
bash "$here/human_kill_campaign.sh" "$build" "$human_kills" "$work/human" > "$work/human.log" 2>&1 ||
  failure "human: scripts/human_kill_campaign.sh failed (see $work/human.log)"
tail -n 1 "$work/human.log"
human_fail=$fail

total=$((train_kills + make_kills + serve_kills + human_kills))
echo "| kill -9 | $total kills (train $train_kills, make $make_kills, serve $serve_kills, human $human_kills) | failures: train $train_fail, make $make_fail, serve $serve_fail, human $human_fail |"
((train_fail + make_fail + serve_fail + human_fail == 0))
