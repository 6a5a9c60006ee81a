#!/usr/bin/env bash
# Determinism (issue 8): the same command twice gives byte-identical PNG, PFM, trace and figure
# files, with 1 and with 2 threads. Shadings that still say "not implemented yet" are skipped.
# Usage: determinism_cli.sh PATH/TO/shadelab TESTS_DIR
set -u
bin=$1
tests=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0 compared=0 skipped=0

run() {  # run COMMAND...: bounded; returns 0 on success, 1 on failure, 2 when not implemented
    timeout -k 5 120 "$@" >"$tmp/out" 2>"$tmp/err"
    local code=$?
    if grep -q "not implemented yet" "$tmp/err"; then return 2; fi
    if [ "$code" != 0 ]; then
        echo "FAIL exit $code: $*"; sed 's/^/  stderr: /' "$tmp/err" | head -3
        fail=1
        return 1
    fi
    return 0
}
same() {  # same LABEL FILE FILE
    compared=$((compared + 1))
    if ! cmp -s "$2" "$3"; then echo "FAIL $1: $(basename "$2") and $(basename "$3") differ"; fail=1; fi
}

# scene per shading: the raster shadings and the reference on bench-sphere, the ray tracer on a
# scene with shadows, reflection and an area light.
for shading in flat gouraud phong fast-phong reference raytrace; do
    scenes=("bench-sphere --slices 24")
    [ "$shading" = raytrace ] && scenes=("mirror-sphere --slices 24" "soft-shadow --slices 24")
    for spec in "${scenes[@]}"; do
        read -r -a scene <<<"$spec"
        label="$shading ${scene[0]}"
        ok=1
        for ext in png pfm; do
            for threads in 1 2; do
                for rep in a b; do
                    run "$bin" render "${scene[@]}" --shading "$shading" --size 96x72 --threads "$threads" \
                        --no-progress --out "$tmp/$shading-$threads-$rep.$ext"
                    r=$?
                    if [ $r = 2 ]; then ok=2; break 3; fi
                    [ $r = 0 ] || { ok=0; break 3; }
                done
            done
            same "$label $ext, twice with 1 thread" "$tmp/$shading-1-a.$ext" "$tmp/$shading-1-b.$ext"
            same "$label $ext, twice with 2 threads" "$tmp/$shading-2-a.$ext" "$tmp/$shading-2-b.$ext"
            same "$label $ext, 1 thread vs 2 threads" "$tmp/$shading-1-a.$ext" "$tmp/$shading-2-a.$ext"
        done
        if [ $ok = 2 ]; then echo "skip: render --shading $shading (not implemented yet)"; skipped=$((skipped + 1)); fi
    done
done

# Traces: a scanline of each raster shading, a pixel of the ray tracer, twice each.
for shading in flat gouraud phong fast-phong raytrace; do
    where=(--scanline 36)
    scene=(bench-sphere --slices 12)
    [ "$shading" = raytrace ] && where=(--pixel 48,36) && scene=(mirror-sphere --slices 12)
    ok=1
    for rep in a b; do
        run "$bin" trace "${scene[@]}" --shading "$shading" --size 96x72 "${where[@]}" --out "$tmp/trace-$shading-$rep.json"
        r=$?
        if [ $r = 2 ]; then ok=2; break; fi
        [ $r = 0 ] || { ok=0; break; }
    done
    if [ $ok = 1 ]; then same "trace $shading" "$tmp/trace-$shading-a.json" "$tmp/trace-$shading-b.json"; fi
    if [ $ok = 2 ]; then echo "skip: trace --shading $shading (not implemented yet)"; skipped=$((skipped + 1)); fi
done

# Figures: the default lesson exported twice (--quick), every file byte-identical.
lesson=$tests/../lessons/03-gouraud.json
if [ -f "$lesson" ]; then
    ok=1
    for rep in a b; do
        run "$bin" export "$lesson" --quick --out "$tmp/figs-$rep"
        r=$?
        if [ $r = 2 ]; then ok=2; break; fi
        [ $r = 0 ] || { ok=0; break; }
    done
    if [ $ok = 1 ]; then
        n=$(find "$tmp/figs-a" -type f | wc -l)
        [ "$n" -gt 0 ] || { echo "FAIL export wrote no files"; fail=1; }
        compared=$((compared + n))
        if ! diff -r "$tmp/figs-a" "$tmp/figs-b" >"$tmp/diff" 2>&1; then
            echo "FAIL export twice: figures differ:"; sed 's/^/  /' "$tmp/diff" | head -5; fail=1
        fi
    fi
    if [ $ok = 2 ]; then echo "skip: export (not implemented yet)"; skipped=$((skipped + 1)); fi
fi

echo "determinism_cli: $compared byte comparisons, $skipped skipped (not implemented yet)"
if [ "$fail" != 0 ]; then echo "determinism_cli: FAILED"; exit 1; fi
echo "determinism_cli: all identical"
