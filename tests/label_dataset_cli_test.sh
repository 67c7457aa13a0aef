#!/usr/bin/env bash
# `seer label dataset` from the command line to `seer offline` (docs/human.md, "Offline"): the
# command publishes 6 pairs of the committed hopper fixture's segments into a store, a scripted
# person (`seer_label_fixture answer`: every 7th pair id skipped, else left or right by parity)
# answers them through another connection, the command writes the offline label file once every
# pair is answered, and `seer offline ... method=mr labels=FILE` trains its reward model on
# exactly the decisive answers.
#
# Usage: tests/label_dataset_cli_test.sh BUILD_DIR SOURCE_DIR [WORK_DIR]
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR SOURCE_DIR [WORK_DIR]}
src=${2:?usage: $0 BUILD_DIR SOURCE_DIR [WORK_DIR]}
work=${3:-/tmp/seer_label_dataset_cli_test}
seer=$build/seer
fixture=$build/seer_label_fixture
data=$src/src/seer/data/testdata/hopper_tiny.hdf5
fail() { echo "FAILED: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
labeller=""
trap '[ -n "$labeller" ] && kill "$labeller" 2>/dev/null || true' EXIT

"$seer" label dataset "$data" --task gym-hopper --pairs 6 --segment 3 --seed 2 --size 32 \
  --dir "$work/l" > "$work/label_dataset.log" 2>&1 &
command=$!
for _ in $(seq 400); do [ -f "$work/l/labels.sqlite" ] && break; sleep 0.05; done
[ -f "$work/l/labels.sqlite" ] || { cat "$work/label_dataset.log" >&2; fail "no store"; }
"$fixture" answer "$work/l/labels.sqlite" --delay-ms 5 > "$work/person.log" 2>&1 &
labeller=$!
wait "$command" || { cat "$work/label_dataset.log" >&2; fail "seer label dataset failed"; }
kill "$labeller" 2>/dev/null || true
wait "$labeller" 2>/dev/null || true
labeller=""
file=$work/l/offline_labels.txt
[ -f "$file" ] || fail "no label file $file"

# The store's decisive answers are the file's pairs.
decisive=$(/usr/bin/python3 - "$work/l/labels.sqlite" <<'PY'
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
print(db.execute("SELECT COUNT(*) FROM labels WHERE retracted = 0 AND preference <> 'skip'")
      .fetchone()[0])
PY
)
[ "$decisive" -ge 1 ] || fail "no decisive answers"

"$seer" offline task=gym-hopper method=mr "dataset=$data" "labels=$file" train.steps=20 \
  train.eval_every=10 train.eval_episodes=1 train.batch=8 iql.hidden=16 reward.heldout=0 \
  "runs_dir=$work/runs" name=h > "$work/offline.log" 2>&1 || { cat "$work/offline.log" >&2; fail "seer offline failed"; }
rm=$work/runs/gym-hopper/mr/h/reward_model.csv
[ -f "$rm" ] || fail "no $rm"
pairs=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "pairs") c = i } NR == 2 { print $c }' "$rm")
[ "$pairs" = "$decisive" ] || fail "the reward model trained on $pairs pairs, the store holds $decisive decisive answers"
echo "OK: seer label dataset wrote $decisive labels that seer offline trained on"
