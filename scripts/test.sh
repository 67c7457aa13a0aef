#!/usr/bin/env bash
# The test command: installs what is missing, builds everything, runs the whole suite.
# Exits non-zero on any failure.
#
#   bash scripts/test.sh                 the suite (Release, build/)
#   bash scripts/test.sh --sanitize      the whole suite built with AddressSanitizer and
#                                        UndefinedBehaviorSanitizer (build-sanitize/); any
#                                        report fails its test (docs/reliability.md)
#   bash scripts/test.sh --sanitize-subset   the same for the torch-free parts only (core,
#                                        data, labels, human, replay, the fuzz corpora): what CI
#                                        runs after the suite, within its time
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-}
bash scripts/setup.sh
case "$mode" in
  "")
    bash scripts/build.sh
    cd build
    # The browser tests are registered only where CMake found node (setup.sh installs it): a
    # suite without them must not pass.
    ctest -N -R '^label_(browser|trainer_browser)_test$' | grep -q '^Total Tests: 2$' ||
      { echo "test.sh: the browser tests are not registered (no node at configure time?)" >&2; exit 1; }
    ctest --output-on-failure -j "$(nproc)" --timeout 900
    # A test that skips for want of something setup.sh installs (numpy for the PT converter,
    # gnuplot, script) passes without testing anything: only the kill campaign's inner test may
    # skip here (human_kill_campaign_test runs it).
    skipped=$(grep -hoE '^\[  SKIPPED \] [A-Za-z0-9_/]+\.[A-Za-z0-9_/]+' Testing/Temporary/LastTest.log |
      grep -v 'HumanTrainer[.]KillCampaignRunHoldsExactlyTheStoresLabels$' | sort -u || true)
    if [ -n "$skipped" ]; then
      echo "test.sh: these tests were skipped, so the suite did not test them:" >&2
      echo "$skipped" >&2
      exit 1
    fi
    ;;
  --sanitize|--sanitize-subset)
    cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEER_SANITIZE=ON \
      -DSEER_BUILD_BENCH=OFF >/dev/null
    sup=$PWD/tests/sanitizers
    # The suppressions and every option are explained in tests/sanitizers/README.md.
    export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
    export LSAN_OPTIONS="suppressions=$sup/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="suppressions=$sup/ubsan.supp:print_stacktrace=1:halt_on_error=1"
    if [ "$mode" = --sanitize ]; then
      cmake --build build-sanitize -j "$(nproc)"
      cd build-sanitize
      ctest --output-on-failure -j "$(nproc)" --timeout 2700
    else
      tests=(core_test data_test data_labels_test human_test human_server_test replay_test)
      cmake --build build-sanitize -j "$(nproc)" --target "${tests[@]}" seer_label_fixture \
        seer_fuzz_targets
      export SEER_SOURCE_DIR=$PWD
      for t in "${tests[@]}"; do
        echo "== $t (sanitized)"
        "build-sanitize/$t" --gtest_brief=1
      done
      cd build-sanitize
      ctest --output-on-failure -j "$(nproc)" --timeout 1800 -R '^fuzz_corpus[.]'
    fi
    ;;
  *)
    echo "usage: scripts/test.sh [--sanitize | --sanitize-subset]" >&2
    exit 2
    ;;
esac
