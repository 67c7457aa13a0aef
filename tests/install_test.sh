#!/usr/bin/env bash
# The installed program: `cmake --install BUILD --prefix P` puts seer and its presets under P, and
# P/bin/seer, run from another directory, finds the presets there without the source tree.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
tmp=$(mktemp -d /tmp/seer_install_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
[ -x "$prefix/bin/seer" ] || fail "no $prefix/bin/seer"
[ -f "$prefix/share/seer/configs/method/seer.yaml" ] || fail "no presets under $prefix/share/seer"
[ -f "$prefix/share/seer/configs/method/continuous/seer.yaml" ] || fail "no continuous presets"

mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
unset SEER_CONFIG_DIR
"$prefix/bin/seer" --help > help.txt
grep -q "Presets (configs/): $prefix/share/seer/configs" help.txt || fail "--help does not name $prefix/share/seer/configs: $(cat help.txt)"

# The installed presets are the ones read: a budget changed there shows in the resolved config.
sed -i 's/budget: 300/budget: 7/' "$prefix/share/seer/configs/task/sokoban-push-5x5-1.yaml"
"$prefix/bin/seer" train --print-config task=sokoban-push-5x5-1 > cfg.yaml
grep -q "budget: 7" cfg.yaml || fail "the installed program did not read its own presets"

"$prefix/bin/seer" env list > list.txt
grep -q "sokoban-push-7x7-2" list.txt && grep -q "dmc-cheetah-run" list.txt || fail "env list: $(cat list.txt)"

# 2000-step runs on a Sokoban task and on a DMC task, into this directory.
"$prefix/bin/seer" train task=sokoban-push-5x5-1 method=seer train.steps=2000 train.eval_every=1000 \
  train.eval_episodes=2 seed=1 name=sok > sok.log 2>&1 || fail "sokoban run: $(tail -5 sok.log)"
"$prefix/bin/seer" train task=dmc-cheetah-run method=seer train.steps=2000 train.eval_every=2000 \
  train.eval_episodes=1 train.value_states=0 seed=1 name=dmc > dmc.log 2>&1 || fail "dmc run: $(tail -5 dmc.log)"
for run in runs/sokoban-push-5x5-1/seer/sok runs/dmc-cheetah-run/seer/dmc; do
  tail -n 1 "$run/eval.csv" | grep -q '^2000,' || fail "$run did not reach step 2000"
  grep -q "commit " "$run/log.txt" || fail "$run/log.txt does not record the source commit"
  head -n 1 "$run/config.yaml" | grep -q "^# written by seer .*, commit " || fail "$run/config.yaml has no source line"
done
echo "install_test: ok ($prefix)"
