#!/usr/bin/env bash
# Sets everything up and runs every test: the format check, the normal build's tests, then
# clang-tidy, the threaded tests built with ThreadSanitizer, every test built with
# AddressSanitizer and UndefinedBehaviorSanitizer, and a short smoke run of each fuzz target.
#   SBCORLA_SKIP_SANITIZERS=1 scripts/test.sh   only the format check and the normal build (quick local runs)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Sanitizer builds compile with clang at -O1 with line tables only: a quarter faster than
# g++ at the same level, with the same reports and line numbers in their stacks. The normal
# build stays with the system's g++, the compiler a user has.
sanitizer_flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG"
                 -DSBCORLA_BUILD_BENCH=OFF -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)

phase() { echo "== $1 (at ${SECONDS} s) =="; }  # the elapsed times show where CI's budget goes
phase "setup and build"
scripts/setup.sh
phase "format check"
scripts/format.sh --check
phase "tests"
(cd build && ctest --output-on-failure -j"$jobs")

if [ -z "${SBCORLA_SKIP_SANITIZERS:-}" ]; then
  phase "clang-tidy"
  scripts/tidy.sh build
  phase "threaded tests under ThreadSanitizer"
  threaded=(test_termination test_hybrid test_el test_experiment)
  cmake -S . -B build-tsan "${sanitizer_flags[@]}" -DSBCORLA_SANITIZE=thread >/dev/null
  cmake --build build-tsan -j"$jobs" $(printf -- '--target %s ' "${threaded[@]}")
  for t in "${threaded[@]}"; do
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build-tsan/bin/"$t" --gtest_brief=1
  done
  # One tree holds the tests and the fuzz targets: the library is compiled once for both. It is
  # built without MPI: its tests cover that build (the normal one covers mpirun).
  phase "tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake -S . -B build-asan "${sanitizer_flags[@]}" -DSBCORLA_SANITIZE=address,undefined \
    -DSBCORLA_BUILD_FUZZ=ON -DSBCORLA_FUZZ_COVERAGE=inputs -DSBCORLA_WITH_MPI=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  # Allocation stacks of 10 frames, not 30: a tenth less time in the allocator's unwinding.
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1:malloc_context_size=10 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$jobs")
  phase "fuzz targets: smoke run on the seed corpus"
  scripts/fuzz.sh 15 build-asan
fi
phase "done"
