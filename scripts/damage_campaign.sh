#!/usr/bin/env bash
# The damaged-files campaign (issue 24, docs/reliability.md).
#
#   bash scripts/damage_campaign.sh [BUILD] [COUNT] [CLI_COUNT]
#
# BUILD (default build-sanitize: run `bash scripts/test.sh --sanitize-subset` or `--sanitize`
# first) holds damage_campaign and seer. A short SEER run on Sokoban Push-5x5-1 makes a real
# checkpoint; then damage_campaign reads COUNT (default 300) truncated, bit-flipped or torn
# copies each of an HDF5 dataset seer wrote (uncompressed and gzip), an offline label file and
# that checkpoint, in process, under the sanitizers. Then CLI_COUNT (default 20) runs whose only
# checkpoint is damaged are resumed with `seer train --resume`: each must exit with an error
# that names the checkpoint and leave every file of the run as it was. Prints the table of
# docs/reliability.md; exits 1 on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-sanitize}
count=${2:-300}
cli_count=${3:-20}
for exe in damage_campaign seer; do
  [ -x "$build/$exe" ] || { echo "damage_campaign.sh: no $build/$exe (build it first)" >&2; exit 2; }
done
sup=$PWD/tests/sanitizers
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$sup/ubsan.supp:print_stacktrace=1:halt_on_error=1"
export SEER_SOURCE_DIR=$PWD

work=$(mktemp -d /tmp/seer_damage.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "== a checkpoint to damage ($build/seer, Sokoban Push-5x5-1, 1500 steps)"
"$build/seer" train task=sokoban-push-5x5-1 method=seer seed=5 threads=1 train.steps=1500 \
  train.seed_steps=500 train.eval_every=1500 train.eval_episodes=2 pref.feedback_every=500 \
  pref.budget=40 train.progress_seconds=3600 runs_dir="$work/runs" name=original \
  > "$work/train.log" 2>&1 || { cat "$work/train.log"; exit 1; }
run=$work/runs/sokoban-push-5x5-1/seer/original
ckpt=$(ls "$run"/checkpoints/*.ckpt | tail -1)

echo "== in process: damage_campaign $count copies of each file"
status=0
"$build/damage_campaign" "$work/out" "$count" 1 "$ckpt" || status=1

echo "== seer train --resume on $cli_count runs whose only checkpoint is damaged"
fingerprint() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
rejected=0 failed=0
for ((i = 0; i < cli_count; ++i)); do
  copy=$work/cli_$i
  cp -a "$run" "$copy"
  victim=$copy/checkpoints/$(basename "$ckpt")
  for old in "$copy"/checkpoints/*.ckpt; do [ "$old" = "$victim" ] || rm "$old"; done
  size=$(stat -c %s "$victim")
  # Alternately cut at a random length and flip one random bit.
  if ((i % 2 == 0)); then
    truncate -s $((RANDOM * 32768 % size)) "$victim"
  else
    at=$(( (RANDOM * 32768 + RANDOM) % size ))
    byte=$(od -An -tu1 -j "$at" -N1 "$victim" | tr -d ' ')
    printf "$(printf '\\%03o' $((byte ^ (1 << (RANDOM % 8)))))" |
      dd of="$victim" bs=1 seek="$at" conv=notrunc status=none
  fi
  before=$(fingerprint "$copy")
  rc=0
  "$build/seer" train --resume "$copy" > "$work/cli_$i.log" 2>&1 || rc=$?
  after=$(fingerprint "$copy")
  if ((rc != 0)) && grep -q "^error: " "$work/cli_$i.log" && grep -qF "$victim" "$work/cli_$i.log" &&
     [ "$before" = "$after" ]; then
    rejected=$((rejected + 1))
  else
    failed=$((failed + 1))
    echo "FAIL resume $i (exit $rc; run unchanged: $([ "$before" = "$after" ] && echo yes || echo no)):"
    tail -5 "$work/cli_$i.log"
  fi
done
echo "| seer train --resume, only checkpoint damaged | $(stat -c %s "$ckpt") | $cli_count | $rejected | 0 | $failed |"
((failed == 0)) || status=1
exit $status
