#!/usr/bin/env bash
# Sets everything up and runs every test: the normal build, then the same tests built with
# AddressSanitizer and UndefinedBehaviorSanitizer, then a short smoke run of each fuzz target.
#   SBCORLA_SKIP_SANITIZERS=1 scripts/test.sh   only the normal build (quick local runs)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

scripts/setup.sh
(cd build && ctest --output-on-failure -j"$jobs")

if [ -z "${SBCORLA_SKIP_SANITIZERS:-}" ]; then
  echo "== fuzz targets: smoke run on the seed corpus =="
  scripts/fuzz.sh 20
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer =="
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSBCORLA_SANITIZE=address,undefined \
        -DSBCORLA_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$jobs")
fi
