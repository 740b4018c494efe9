#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite: an ordinary optimised build,
# then (unless GEPPETTO_SKIP_SANITIZE=1) a clang AddressSanitizer + UBSan build of the same tests.
# Heavy statistical tests run at their CI size; GEPPETTO_FULL=1 selects the full size.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

echo "== build (Release)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$jobs"
echo "== tests (Release)"
(cd build/release && ctest -j"$jobs" --output-on-failure --timeout 600)

if [[ "${GEPPETTO_SKIP_SANITIZE:-0}" != 1 ]]; then
  echo "== build (clang, ASan + UBSan)"
  CC=clang CXX=clang++ cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DGEPPETTO_SANITIZE=ON >/dev/null
  cmake --build build/sanitize -j"$jobs"
  echo "== tests (ASan + UBSan)"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizer/ubsan.supp"
  (cd build/sanitize && ctest -j"$jobs" --output-on-failure --timeout 900 -E bench_smoke)
fi
