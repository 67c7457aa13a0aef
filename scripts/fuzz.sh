#!/usr/bin/env bash
# Runs every fuzz target (fuzz/, docs/reliability.md) under libFuzzer with AddressSanitizer and
# UndefinedBehaviorSanitizer for SECONDS each (default 600, issue 24's 10 CPU-minutes).
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]      targets: config checkpoint labels pt_labels
#                                                   hdf5 server (default: all)
#
# Installs clang-14 and libfuzzer-14-dev when missing, builds build-fuzz/ (clang, SEER_FUZZ=ON,
# torch-free targets only), and fuzzes each target from its seed corpus (fuzz/corpus/NAME; the
# inputs it grows go to build-fuzz/corpus/NAME, kept between runs). A crash, hang (> 10 s),
# leak, sanitizer report or escaped exception leaves its input in build-fuzz/artifacts/NAME/
# (counted as this run's findings when written during it);
# copy it to fuzz/regressions/NAME/ once fixed, and the test suite replays it from then on.
# Prints one line per target (runs, corpus size, coverage, findings) and a summary table row
# for docs/reliability.md; exits 1 when any target found anything.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config checkpoint labels pt_labels hdf5 server)

if ! command -v clang++-14 >/dev/null || [ ! -x /usr/bin/time ] ||
   ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends \
    clang-14 libfuzzer-14-dev time
fi
bash scripts/setup.sh >/dev/null

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DSEER_FUZZ=ON -DSEER_BUILD_TESTS=OFF -DSEER_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target seer_fuzz_targets

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizers/ubsan.supp}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}
status=0
for t in "${targets[@]}"; do
  [ -x "build-fuzz/fuzz_$t" ] || { echo "fuzz.sh: no target '$t'" >&2; exit 2; }
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/artifacts/$t"
  log=build-fuzz/fuzz_$t.log
  extra=()
  [ -f "fuzz/dict/$t.dict" ] && extra+=("-dict=fuzz/dict/$t.dict")
  rc=0
  marker=$(mktemp)  # findings are the artifacts this run writes, not those of earlier runs
  # CPU time of the fuzzer and its children (the hdf5 reader's), as the issue counts minutes.
  /usr/bin/time -f "%U %S" -o "$log.cpu" \
  "build-fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t/" "${extra[@]}" \
    "build-fuzz/corpus/$t" "fuzz/corpus/$t" > "$log" 2>&1 || rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  found=$(find "build-fuzz/artifacts/$t" -type f -newer "$marker" | wc -l)
  rm -f "$marker"
  corpus=$(find "build-fuzz/corpus/$t" -type f | wc -l)
  cpu=$(awk 'END { printf "%.0f", $1 + $2 }' "$log.cpu" 2>/dev/null || echo "?")
  echo "fuzz $t: ${seconds}s (${cpu} s CPU), $runs inputs, corpus $corpus, coverage $cov edges, findings $found (exit $rc; log $log)"
  if [ "$found" -gt 0 ] || [ "$rc" -ne 0 ]; then status=1; fi
done
exit $status
