#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang++, ASan and UBSan into build-fuzz/ and runs
# each one for a bounded time. See docs/hardening.md.
#
#   scripts/fuzz.sh --bounded            CI: every target FUZZ_SECONDS (default 45) s, two at a time
#   scripts/fuzz.sh                      a deeper run: every target 600 s (FUZZ_SECONDS overrides)
#   scripts/fuzz.sh [--bounded] scene_json mesh_ply ...   only these targets
#
# Each run starts from the seed corpus (tests/fuzz/corpus/<target>/ plus the bad-input files of
# tests/bad_input/), keeps what it learns in build-fuzz/fuzz-work/<target>/ (reused by the next
# run), writes crashers to build-fuzz/fuzz-artifacts/ and fails if any target crashes, leaks,
# hangs (-timeout) or goes past -rss_limit_mb. Prints executions per second and total executions.
# To keep a crasher as a regression test: copy it into tests/fuzz/corpus/<target>/ (every seed is
# replayed at the start of every run, and by `ctest -L fuzz` in build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

bounded=0
targets=()
for a in "$@"; do
  case "$a" in
    --bounded) bounded=1 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $a" >&2; exit 2 ;;
    *) targets+=("$a") ;;
  esac
done
if ((bounded)); then seconds=${FUZZ_SECONDS:-45}; else seconds=${FUZZ_SECONDS:-600}; fi
jobs=${FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}
((jobs > 2)) && jobs=2   # two at a time: the CI machine has two cores

if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found (scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 1
fi

dir=build-fuzz
t0=$(date +%s)
echo "fuzz: configuring and building $dir (clang++, -fsanitize=fuzzer,address,undefined)"
CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DSHADELAB_FUZZ=ON \
  -DSHADELAB_SANITIZE=address,undefined -DSHADELAB_VIEWER=OFF -DSHADELAB_BENCHMARKS=OFF -DSHADELAB_TESTS=ON \
  -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=undefined" > "$dir.configure.log" 2>&1 \
  || { cat "$dir.configure.log"; exit 1; }
cmake --build "$dir" -j "$(nproc 2>/dev/null || echo 2)" --target fuzz_all > "$dir.build.log" 2>&1 \
  || { grep -E "error|Error" "$dir.build.log" | head -40; echo "fuzz.sh: build failed (full log: $dir.build.log)" >&2; exit 1; }
t1=$(date +%s)
echo "fuzz: build took $((t1 - t0)) s"

if ((${#targets[@]} == 0)); then
  for exe in "$dir"/fuzz/fuzz_*; do targets+=("$(basename "$exe" | sed 's/^fuzz_//')"); done
fi

# The seed directories of a target (tests/fuzz/CMakeLists.txt has the same mapping).
seeds_of() {
  local name=$1 bad=$root/tests/bad_input
  echo "$root/tests/fuzz/corpus/$name"
  case "$name" in
    scene_json) echo "$bad/scene"; echo "$bad/scene_ok" ;;
    lesson_json) echo "$bad/lesson" ;;
    mesh_*) echo "$bad/mesh/${name#mesh_}"; echo "$bad/mesh_ok/${name#mesh_}" ;;
  esac
}
dict_of() {
  local d=$root/tests/fuzz/$1.dict
  [ -f "$d" ] && echo "-dict=$d"
}

mkdir -p "$dir/fuzz-work" "$dir/fuzz-artifacts" "$dir/fuzz-logs"
run_one() {
  local name=$1 exe=$dir/fuzz/fuzz_$1 log=$dir/fuzz-logs/$1.log
  local seeds=()
  while read -r s; do [ -d "$s" ] && seeds+=("$s"); done < <(seeds_of "$name")
  mkdir -p "$dir/fuzz-work/$name"
  # The real lessons are seeds too (copied: the lessons folder also holds sources).
  [ "$name" = lesson_json ] && cp "$root"/lessons/*.json "$dir/fuzz-work/$name/" 2>/dev/null
  # -max_total_time bounds the fuzzing; the outer timeout only catches a stuck fuzzer.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    timeout $((seconds + 120)) "$exe" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
      -max_len=65536 -print_final_stats=1 $(dict_of "$name") \
      -artifact_prefix="$dir/fuzz-artifacts/$name-" "$dir/fuzz-work/$name" "${seeds[@]}" > "$log" 2>&1 \
    && echo 0 > "$log.rc" || echo $? > "$log.rc"
}

echo "fuzz: ${#targets[@]} targets, $seconds s each, $jobs at a time"
running=0
for name in "${targets[@]}"; do
  if [ ! -x "$dir/fuzz/fuzz_$name" ]; then echo "fuzz.sh: no target fuzz_$name" >&2; exit 2; fi
  run_one "$name" &
  running=$((running + 1))
  if ((running >= jobs)); then wait -n || true; running=$((running - 1)); fi
done
wait || true
t2=$(date +%s)

failed=0
printf "%-14s %10s %12s %8s  %s\n" target "execs/s" "total execs" corpus result
for name in "${targets[@]}"; do
  log=$dir/fuzz-logs/$name.log
  rc=$(cat "$log.rc" 2>/dev/null || echo 99)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  corpus=$(grep -oE 'corp: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || true)
  if [ "$rc" = 0 ]; then result=ok; else result="FAILED (exit $rc)"; failed=1; fi
  printf "%-14s %10s %12s %8s  %s\n" "$name" "${rate:-?}" "${execs:-?}" "${corpus:-?}" "$result"
done
echo "fuzz: fuzzing took $((t2 - t1)) s, build + fuzzing $((t2 - t0)) s"
if ((failed)); then
  for name in "${targets[@]}"; do
    log=$dir/fuzz-logs/$name.log
    [ "$(cat "$log.rc" 2>/dev/null)" = 0 ] && continue
    echo "---- fuzz_$name ($log)"
    grep -E "ERROR|SUMMARY|what\(\)|Test unit written|accepted mesh|#[0-9]+ in " "$log" | head -30
  done
  echo "fuzz.sh: a target failed; reproduce with $dir/fuzz/fuzz_<target> <artifact>, fix, and add the artifact to tests/fuzz/corpus/<target>/" >&2
  exit 1
fi
