#!/usr/bin/env bash
# Sanitizer builds, separate from the main build:
#  1. AddressSanitizer + UndefinedBehaviorSanitizer (g++, libgomp): the whole test suite, or
#     the ctest regex given as SAN_TESTS (the MPI tests without the leak check: Open MPI's
#     own), except two that run in the main build only: the
#     install test (its outside project links the installed library without the sanitizer
#     runtime) and the 1e6-triangle mesh load (it bounds the process's peak memory, which the
#     sanitizer's shadow memory inflates, and a sanitizer makes it 20x slower); the Python
#     module is not built there (DEM_BUILD_PYTHON=OFF: an instrumented module cannot load
#     into an uninstrumented python3, whose runtime comes first), its tests run in the main build;
#  2. ThreadSanitizer for the threaded kernels (clang, LLVM's libomp with its Archer tool, so
#     TSan sees OpenMP's barriers and tasks): the tests that run 2 threads and compare with 1
#     (world_reproducibility_test, world_owned_forces_test, world_fused_steps_test,
#     neighbor_list_test, hard_stability_test, hard_tool_test, core_spin_barrier_test),
#     with OMP_NUM_THREADS=2.
# Any sanitizer report fails the script.
#   .ci/sanitize.sh [asan|tsan|all]     (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-all}"
jobs="$(nproc)"
status=0

if [ "$what" = asan ] || [ "$what" = all ]; then
  t0=$(date +%s)
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEM_WITH_BULLET=ON -DDEM_BUILD_PYTHON=OFF \
    -DCMAKE_CXX_FLAGS="-O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" > build-asan.log 2>&1 \
    || { cat build-asan.log; exit 1; }
  cmake --build build-asan -j"$jobs" >> build-asan.log 2>&1 || { tail -50 build-asan.log; exit 1; }
  t1=$(date +%s)
  echo "sanitize: asan build $(( t1 - t0 )) s"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # assimp 5.2 leaks on some malformed meshes (the bad-input tests feed it some)
  export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp"
  sel=(-E "^install|1e6 triangles loads whole|^parallel_")
  [ -n "${SAN_TESTS:-}" ] && sel=(-R "$SAN_TESTS")
  (cd build-asan && ctest --output-on-failure -j"$jobs" "${sel[@]}") || status=1
  # the MPI tests (tests/parallel/) without the leak check: Open MPI 4.1 keeps what MPI_Init
  # allocates past MPI_Finalize, much of it in plugins it has unloaded by then, which no
  # suppression can name; every other check of both sanitizers stays on
  if [ -z "${SAN_TESTS:-}" ]; then
    (cd build-asan && ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" \
      ctest --output-on-failure -R "^parallel_") || status=1
  fi
  echo "sanitize: asan tests $(( $(date +%s) - t1 )) s"
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  tools/install_fuzz_deps.sh
  archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | tail -1)"
  if [ -z "$archer" ]; then
    echo "sanitize: libarcher.so not found (libomp-dev); ThreadSanitizer skipped"
    exit 1
  fi
  t0=$(date +%s)
  CC=clang CXX=clang++ cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DDEM_WITH_BULLET=OFF -DDEM_BUILD_TOOLS=ON \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" > build-tsan.log 2>&1 \
    || { cat build-tsan.log; exit 1; }
  tsan_targets=(world_reproducibility_test world_owned_forces_test world_fused_steps_test
                neighbor_list_test hard_stability_test hard_tool_test core_spin_barrier_test)
  cmake --build build-tsan -j"$jobs" --target "${tsan_targets[@]}" >> build-tsan.log 2>&1 \
    || { tail -50 build-tsan.log; exit 1; }
  t1=$(date +%s)
  echo "sanitize: tsan build $(( t1 - t0 )) s"
  export OMP_TOOL_LIBRARIES="$archer" OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1"
  export ARCHER_OPTIONS="verbose=1"
  for t in "${tsan_targets[@]}"; do
    t2=$(date +%s)
    # the slow single-thread cases ([rest], [insertion]) add nothing for TSan
    filter=()
    [ "$t" = hard_stability_test ] && filter=("[stiff],[step]")
    if ! "build-tsan/tests/$t" "${filter[@]}" > "build-tsan/$t.log" 2>&1; then
      echo "sanitize: tsan $t FAILED:"
      grep -A30 "WARNING: ThreadSanitizer" "build-tsan/$t.log" | head -60 || tail -30 "build-tsan/$t.log"
      status=1
    fi
    echo "sanitize: tsan $t $(( $(date +%s) - t2 )) s"
  done
fi
exit $status
