#!/usr/bin/env bash
# ThreadSanitizer build of the unit tests (build-tsan/) and a run of the multithreaded rasterizer
# and ray-tracer tests in it. See docs/hardening.md.
#
#   scripts/tsan.sh                    the tests matching TSAN_FILTER (default '*Thread*:*Determinis*')
#   TSAN_FILTER='Raster*' scripts/tsan.sh
#
# Succeeds when no test matches (the threaded tests may not exist yet); fails on any data race
# (halt_on_error) or failing test.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build-tsan
filter=${TSAN_FILTER:-'*Thread*:*Determinis*'}
t0=$(date +%s)
echo "tsan: configuring and building $dir (shadelab_tests with -fsanitize=thread)"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DSHADELAB_SANITIZE=thread -DSHADELAB_VIEWER=OFF \
  -DSHADELAB_BENCHMARKS=OFF -DSHADELAB_TESTS=ON -DSHADELAB_FUZZ=OFF > "$dir.configure.log" 2>&1 \
  || { cat "$dir.configure.log"; exit 1; }
cmake --build "$dir" -j "$(nproc 2>/dev/null || echo 2)" --target shadelab_tests > "$dir.build.log" 2>&1 \
  || { grep -E "error|Error" "$dir.build.log" | head -40; echo "tsan.sh: build failed (full log: $dir.build.log)" >&2; exit 1; }
t1=$(date +%s)
echo "tsan: build took $((t1 - t0)) s"

tests=$("$dir/bin/shadelab_tests" --gtest_list_tests --gtest_filter="$filter" | grep -c '^  ' || true)
echo "tsan: $tests tests match '$filter'"
if [ "$tests" = 0 ]; then
  echo "tsan: nothing to run yet"
  exit 0
fi
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 history_size=4" \
  "$dir/bin/shadelab_tests" --gtest_filter="$filter" --gtest_brief=1
t2=$(date +%s)
echo "tsan: $tests tests clean in $((t2 - t1)) s (build + run $((t2 - t0)) s)"
