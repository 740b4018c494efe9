#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite: an ordinary optimised build,
# then (unless GEPPETTO_SKIP_SANITIZE=1) a clang AddressSanitizer + UBSan build of the same tests
# (line tables only: reports keep file and line, and a file compiles 10-20 % quicker than with -g).
# Heavy statistical tests run at their CI size; GEPPETTO_FULL=1 selects the full size.
# The sanitizer build also builds the libFuzzer targets (tests/fuzz) and runs each for a few
# seconds (GEPPETTO_FUZZ_SECONDS, default 7) on its seed corpus; a crash fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# Unity builds (CMake joins up to 8 sources of a target into one compilation): most of a source's
# compile time is the same headers (the standard library, GLM, OpenMesh, nlohmann/json, GoogleTest)
# parsed again, and joined sources parse them once - the builds are most of CI's time.
unity=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=8)

echo "== build (Release)"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release "${unity[@]}" >/dev/null
cmake --build build/release -j"$jobs"
echo "== tests (Release)"
(cd build/release && ctest -j"$jobs" --output-on-failure --timeout 600)

if [[ "${GEPPETTO_SKIP_SANITIZE:-0}" != 1 ]]; then
  echo "== build (clang, ASan + UBSan)"
  CC=clang CXX=clang++ cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DGEPPETTO_SANITIZE=ON -DGEPPETTO_FUZZ=ON "${unity[@]}" >/dev/null
  cmake --build build/sanitize -j"$jobs"
  echo "== tests (ASan + UBSan)"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitizer/ubsan.supp"
  # The end-to-end GUI tests (e2e_*) run the real viewer through X11, GLX and Mesa, whose
  # dlopen'ed driver modules leave allocations LeakSanitizer can only attribute to "<unknown module>"
  # (so no suppression can name them); they run in the Release pass above instead.
  (cd build/sanitize && ctest -j"$jobs" --output-on-failure --timeout 900 -E 'bench_smoke|^e2e_')

  echo "== fuzz (libFuzzer, ${GEPPETTO_FUZZ_SECONDS:-7} s per loader)"
  # New inputs go to a fresh scratch folder in the build tree (listed first); the seed corpus in
  # the repository is only read. A fixed -seed makes each run explore the same way, so CI does not
  # flicker. A crash, a leak, a sanitizer report or a hang (-timeout) writes the input to
  # build/sanitize/fuzz/artifacts/ and fails the run; turn it into a regression test.
  fuzz_root=build/sanitize/fuzz
  mkdir -p "$fuzz_root/artifacts"
  for target in scene bvh rig obj off ply gltf glb competence; do
    rm -rf "${fuzz_root:?}/$target"
    mkdir -p "$fuzz_root/$target"
    start=$SECONDS
    if ! build/sanitize/tests/fuzz/fuzz_$target "$fuzz_root/$target" "tests/fuzz/corpus/$target" \
        -max_total_time="${GEPPETTO_FUZZ_SECONDS:-7}" -seed=1 -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="$fuzz_root/artifacts/${target}-" >"$fuzz_root/$target.log" 2>&1; then
      tail -n 60 "$fuzz_root/$target.log"
      echo "fuzz_$target found a crash: the input is in $fuzz_root/artifacts/" >&2
      exit 1
    fi
    echo "fuzz_$target: $(grep -o 'Done [0-9]* runs.*' "$fuzz_root/$target.log" | head -1) ($((SECONDS - start)) s)"
  done
fi
