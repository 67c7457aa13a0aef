#!/usr/bin/env bash
# The scripted stand-in labels through the label server's HTTP endpoints (issue 20,
# results/human): a run with pref.teacher=human whose every label the oracle stand-in gave
# through `seer label serve` must equal, byte for byte, the same run with the scripted oracle
# (eval.csv, train.csv, feedback.csv); the store holds every answer, gold pairs included.
#
# Usage: tests/human_standin_test.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR}
work=$(mktemp -d /tmp/seer_standin_test.XXXXXX)
server=""
trainer=""
cleanup() {
  [[ -n $server ]] && kill "$server" 2>/dev/null || true
  [[ -n $trainer ]] && kill -9 "$trainer" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
args=(task=debug-chain-8 method=seer seed=7 train.steps=3000 train.seed_steps=200
      train.unsup_steps=0 train.eval_every=500 train.eval_episodes=2 train.value_states=0
      pref.feedback_every=300 pref.budget=60 pref.sessions=6 pref.segment=8
      pref.reward_epochs=5 pref.heldout_pairs=0 agent.batch=32 "runs_dir=$work")
run=$work/debug-chain-8/seer/human

"$build/seer" train "${args[@]}" pref.teacher=oracle name=oracle >"$work/oracle.log" 2>&1
"$build/seer" train "${args[@]}" pref.teacher=human pref.human_timeout=120 \
  pref.human_gold_rate=0.1 name=human >"$work/human.log" 2>&1 &
trainer=$!
until [[ -f $run/labels.sqlite ]]; do sleep 0.05; done
"$build/seer" label serve "$run" --port 0 >"$work/serve.log" 2>&1 &
server=$!
until grep -q 'token=' "$work/serve.log"; do sleep 0.05; done
url=$(grep -o 'http://[^ ]*token=[0-9a-f]*' "$work/serve.log")
"$build/seer_standin_labeller" --url "$url" --store "$run/labels.sqlite" --pid "$trainer" \
  >"$work/standin.log"
wait "$trainer"
trainer=""

for f in eval.csv train.csv feedback.csv; do
  if ! cmp -s "$work/debug-chain-8/seer/oracle/$f" "$run/$f"; then
    echo "FAIL: $f of the run labelled through the server differs from the scripted oracle's" >&2
    diff "$work/debug-chain-8/seer/oracle/$f" "$run/$f" | head -5 >&2
    exit 1
  fi
done
answers=$(tail -n 1 "$work/standin.log" | sed -n 's/.*: \([0-9]*\) answers.*/\1/p')
labels=$(tail -n 1 "$run/eval.csv" | awk -F, '{print $7}')
(( labels == 60 )) || { echo "FAIL: the trainer took $labels labels, not 60" >&2; exit 1; }
(( answers > 60 )) || { echo "FAIL: $answers answers: no gold pairs were answered" >&2; exit 1; }
echo "ok: 60 labels through the server ($answers answers with the gold pairs); the run equals the scripted oracle's"
