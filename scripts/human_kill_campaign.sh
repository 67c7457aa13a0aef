#!/usr/bin/env bash
# Kill -9 campaign for the trainer with a person in the loop (docs/human.md, "What resume
# guarantees"). A scripted person (`seer_label_fixture answer`) labels through the run's store
# while `seer train ... pref.teacher=human` is killed with SIGKILL at KILLS random moments and
# resumed with `seer train --resume` each time; the last run goes to the end. Then every answer of
# every closed session must be counted by the trainer exactly once: feedback.csv's queries and
# labels and eval.csv's final totals equal the store's non-gold answers and decisive labels, and
# the finished run's preference dataset holds exactly the store's decisive answers, pair by pair
# (segments and label), none twice (human_trainer_test's KillCampaignRunHoldsExactlyTheStoresLabels
# reads the final checkpoint).
#
# Usage: scripts/human_kill_campaign.sh BUILD_DIR [KILLS] [WORK_DIR]
#   BUILD_DIR  a build folder holding `seer`, `seer_label_fixture` and `human_trainer_test`
#   KILLS      SIGKILLs of the trainer (default 20), each 0.2–2.5 s after its start
#   WORK_DIR   scratch folder, emptied first (default /tmp/seer_human_kill_campaign)
set -euo pipefail

build=${1:?usage: $0 BUILD_DIR [KILLS] [WORK_DIR]}
kills=${2:-20}
work=${3:-/tmp/seer_human_kill_campaign}
seer=$build/seer
fixture=$build/seer_label_fixture
check=$build/human_trainer_test
for b in "$seer" "$fixture" "$check"; do
  [[ -x $b ]] || { echo "error: $b is not built" >&2; exit 2; }
done
rm -rf "$work"
mkdir -p "$work"
run=$work/debug-chain-8/seer/run
args=(task=debug-chain-8 method=seer seed=7 train.steps=20000 train.seed_steps=200
      train.unsup_steps=0 train.eval_every=500 train.eval_episodes=2 train.value_states=0
      pref.feedback_every=300 pref.budget=300 pref.sessions=30 pref.segment=8
      pref.reward_epochs=5 pref.heldout_pairs=0 agent.batch=32 pref.teacher=human
      pref.human_timeout=3 pref.human_gold_rate=0.1 "runs_dir=$work" name=run)

person=""
trainer=""
cleanup() {
  [[ -n $trainer ]] && kill -9 "$trainer" 2>/dev/null || true
  [[ -n $person ]] && kill "$person" 2>/dev/null || true
}
trap cleanup EXIT

# The first run, and the person once the store exists.
"$seer" train "${args[@]}" >"$work/train.0.log" 2>&1 &
trainer=$!
until [[ -f $run/labels.sqlite ]]; do sleep 0.05; done
"$fixture" answer "$run/labels.sqlite" --delay-ms 20 >"$work/person.log" 2>&1 &
person=$!
# Kill only once a checkpoint exists (before it there is nothing to resume).
until [[ -f $run/checkpoints/LATEST ]]; do sleep 0.05; done

for ((k = 1; k <= kills; ++k)); do
  sleep "$(awk -v s="$RANDOM" 'BEGIN { srand(s); printf "%.2f", 0.2 + 2.3 * rand() }')"
  if ! kill -0 "$trainer" 2>/dev/null; then
    echo "the run finished before kill $k; use a longer run or fewer kills" >&2
    exit 1
  fi
  kill -9 "$trainer"
  wait "$trainer" 2>/dev/null || true
  step=$(tail -n 1 "$run/train.csv" | cut -d, -f1)
  echo "kill $k: near step $step"
  "$seer" train --resume "$run" >"$work/train.$k.log" 2>&1 &
  trainer=$!
done
wait "$trainer"
trainer=""
kill "$person" 2>/dev/null || true
wait "$person" 2>/dev/null || true
person=""

# The store's answers against the trainer's counts.
/usr/bin/python3 - "$run" <<'EOF'
import csv, sqlite3, sys
run = sys.argv[1]
db = sqlite3.connect(f"file:{run}/labels.sqlite?mode=ro", uri=True)
open_sessions = db.execute("SELECT COUNT(*) FROM sessions WHERE closed_at IS NULL").fetchone()[0]
answered, decisive = db.execute(
    "SELECT COUNT(*), COALESCE(SUM(l.preference <> 'skip'), 0) FROM labels l "
    "JOIN pairs p ON p.id = l.pair_id WHERE l.retracted = 0 AND p.gold_of IS NULL").fetchone()
sessions = db.execute("SELECT COUNT(*) FROM sessions").fetchone()[0]
steps = [r[0] for r in db.execute("SELECT step FROM sessions ORDER BY id")]
with open(f"{run}/feedback.csv") as f:
    fb = list(csv.DictReader(f))
with open(f"{run}/eval.csv") as f:
    ev = list(csv.DictReader(f))
q = sum(int(float(r["queries"])) for r in fb)
l = sum(int(float(r["labels"])) for r in fb)
total, labelled = int(float(ev[-1]["total_feedback"])), int(float(ev[-1]["labeled_feedback"]))
print(f"store: {sessions} sessions, {answered} answers, {decisive} labels (gold left out)")
print(f"trainer: feedback.csv {q} answers, {l} labels; final eval.csv {total}, {labelled}")
ok = (open_sessions == 0 and q == answered == total and l == decisive == labelled
      and len(steps) == len(set(steps)))
print("OK: every answer applied exactly once" if ok else
      f"FAILED (open sessions {open_sessions}, duplicate steps {len(steps) - len(set(steps))})")
sys.exit(0 if ok else 1)
EOF
# Pair by pair: the final checkpoint's dataset against the store.
SEER_KILL_CAMPAIGN_RUN=$run "$check" --gtest_filter=HumanTrainer.KillCampaignRunHoldsExactlyTheStoresLabels \
  > "$work/check.log" 2>&1 || { cat "$work/check.log" >&2; echo "FAILED: the dataset is not the store's" >&2; exit 1; }
grep -q "\[  PASSED  \] 1 test" "$work/check.log" ||
  { cat "$work/check.log" >&2; echo "FAILED: the pair-by-pair check did not run" >&2; exit 1; }
echo "OK: the trainer's dataset is the store's decisive answers, pair by pair"
