#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) and runs each for a bounded time
# from its seed corpus in tests/fuzz_corpus/. A crash, leak, sanitizer report or timeout fails
# the script; the input that caused it is left in build-fuzz/artifacts/ (add it to the seed
# corpus as a regression input once fixed).
#   .ci/fuzz.sh [SECONDS_PER_TARGET]      (default 60; FUZZ_SECONDS overrides too)
set -euo pipefail
cd "$(dirname "$0")/.."
secs="${1:-${FUZZ_SECONDS:-60}}"
jobs="$(nproc)"
tools/install_fuzz_deps.sh
start=$(date +%s)
CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
cmake --build build-fuzz -j"$jobs" >> build-fuzz.log 2>&1 || { tail -50 build-fuzz.log; exit 1; }
echo "fuzz: build $(( $(date +%s) - start )) s"
mkdir -p build-fuzz/artifacts build-fuzz/corpus
# the checkpoint seeds are written by the engine being tested, so they follow its format
rm -rf build-fuzz/seeds
mkdir -p build-fuzz/seeds
build-fuzz/make_checkpoint_seeds build-fuzz/seeds
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_NUM_THREADS=1
status=0
for t in scene_loader:scene mesh_loader:mesh checkpoint:checkpoint; do
  name="${t%%:*}"
  seeds="${t##*:}"
  work="build-fuzz/corpus/$name"
  mkdir -p "$work"
  t0=$(date +%s)
  # corpus dirs: the working one (grows) first, then the committed seeds (read only)
  extra=("tests/fuzz_corpus/$seeds")
  [ "$name" = checkpoint ] && extra+=(build-fuzz/seeds)
  if ! "build-fuzz/fuzz_$name" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/"$name"- \
      "$work" "${extra[@]}" > "build-fuzz/$name.log" 2>&1; then
    echo "fuzz: fuzz_$name FAILED; last lines of build-fuzz/$name.log:"
    tail -40 "build-fuzz/$name.log"
    status=1
  fi
  runs=$(grep -o "stat::number_of_executed_units: *[0-9]*" "build-fuzz/$name.log" | grep -o "[0-9]*$" || echo "?")
  echo "fuzz: fuzz_$name $(( $(date +%s) - t0 )) s, $runs inputs"
done
echo "fuzz: total $(( $(date +%s) - start )) s"
exit $status
