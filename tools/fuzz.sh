#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (address + undefined sanitizers) into build-fuzz/ and
# runs each for a bounded number of inputs from its seed corpus (tests/fuzz/corpus/<target>).
# Any crash, sanitizer report, leak, uncaught exception or timeout fails the script; the input
# that caused it is left in build-fuzz/artifacts/ — copy it to tests/fuzz/regressions/<target>/
# so the regression test keeps it fixed.
#   FUZZ_RUNS=N (default 4000 per target)   FUZZ_TARGETS="scene sonar mission mesh"
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${FUZZ_RUNS:-4000}"
targets="${FUZZ_TARGETS:-scene sonar mission mesh}"
build_dir="${FLSIM_FUZZ_BUILD_DIR:-build-fuzz}"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 1; }
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFLSIM_FUZZ=ON -DFLSIM_BUILD_TESTS=OFF >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target $(for t in $targets; do printf 'fuzz_%s ' "$t"; done)
mkdir -p "$build_dir/artifacts"
status=0
for t in $targets; do
  work=$(mktemp -d)
  echo "fuzz.sh: fuzz_$t, $runs runs"
  if ! ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp "$build_dir/fuzz_$t" -runs="$runs" -seed=1 -timeout=20 -rss_limit_mb=2048 \
       -max_len=8192 -print_final_stats=0 -artifact_prefix="$build_dir/artifacts/${t}-" \
       "$work" "tests/fuzz/corpus/$t" > "$build_dir/fuzz_$t.log" 2>&1; then
    echo "fuzz.sh: fuzz_$t FAILED (log: $build_dir/fuzz_$t.log):" >&2
    { grep -E "ERROR|SUMMARY|==[0-9]+==|Test unit written|uncaught" "$build_dir/fuzz_$t.log" || tail -5 "$build_dir/fuzz_$t.log"; } | head -20 >&2
    status=1
  fi
  rm -rf "$work"
done
exit $status
