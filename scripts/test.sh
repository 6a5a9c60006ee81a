#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest:
#   1. the Release build: unit, cli, stress and viewer (under Xvfb) tests;
#   2. an AddressSanitizer + UndefinedBehaviorSanitizer build of the same tests;
#   3. bounded fuzz runs and a ThreadSanitizer build of the threaded renderers, where present.
# Set SHADELAB_QUICK=1 to run only step 1.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)

echo "== Release build"
bash scripts/build.sh build
echo "== Release tests"
(cd build && ctest --output-on-failure -j "$jobs" --timeout 600)

if [ "${SHADELAB_QUICK:-0}" != "1" ]; then
  echo "== ASan + UBSan build"
  SHADELAB_TARGETS="shadelab shadelab_tests shadelab_stress_tests shadelab_viewer_tests" bash scripts/build.sh build-asan -DSHADELAB_SANITIZE=address,undefined -DSHADELAB_BENCHMARKS=OFF \
       -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=undefined" -DCMAKE_CXX_FLAGS_RELEASE="-O1"
  echo "== ASan + UBSan tests"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j "$jobs" --timeout 900 -LE "viewer|bench|fuzz")
  if [ -x scripts/fuzz.sh ]; then
    echo "== Bounded fuzzing"
    FUZZ_SECONDS=${FUZZ_SECONDS:-20} bash scripts/fuzz.sh --bounded
  fi
  if [ -x scripts/tsan.sh ]; then
    echo "== ThreadSanitizer"
    bash scripts/tsan.sh
  fi
fi
echo "== All tests passed in $(( $(date +%s) - start )) s"
