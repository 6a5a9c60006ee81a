#!/usr/bin/env bash
# `shadelab render` and `shadelab trace` as real processes: every scanline shading to PNG and
# PFM, the stats JSON, trace files, and strict option values (exit 1 with one line, or 2).
# Usage: render_cli.sh PATH/TO/shadelab TESTS_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"

for s in flat gouraud phong fast-phong; do
    check "render $s png" 0 "$bin" render bench-sphere --slices 16 --shading "$s" --size 96x64 --out "$tmp/$s.png" --stats "$tmp/$s.json"
    [ -s "$tmp/$s.png" ] || { echo "FAIL render $s: no PNG"; fail=1; }
    for key in shading width height triangles polygons pixels_shaded ms threads degenerate_skipped polygons_culled; do
        grep -q "\"$key\"" "$tmp/$s.json" || { echo "FAIL render $s: stats lack $key"; fail=1; }
    done
    grep -q "\"shading\": \"$s\"" "$tmp/$s.json" || { echo "FAIL render $s: stats name another shading"; fail=1; }
    grep -q '"width": 96' "$tmp/$s.json" || { echo "FAIL render $s: width"; fail=1; }
    check "render $s pfm" 0 "$bin" render bench-sphere --slices 16 --shading "$s" --size 96x64 --threads 2 --out "$tmp/$s.pfm"
    head -c 2 "$tmp/$s.pfm" | grep -q PF || { echo "FAIL render $s: not a PFM"; fail=1; }
done
check "render incremental perspective" 0 "$bin" render bench-sphere --shading gouraud --size 64x64 --span incremental --interpolation perspective --out "$tmp/ip.png"
check "render fast-phong vertex" 0 "$bin" render bench-sphere --shading fast-phong --fast-phong vertex --size 64x64 --out "$tmp/fv.png"
check "render coverage" 0 "$bin" render bench-sphere --shading flat --coverage --size 64x64 --out "$tmp/cov.pfm"

# Fast Phong's guard tolerance (8-bit levels): a tighter guard refuses more triangles, a loose one
# none (bench-sphere 64 at 1024x1024: at the default none is subdivided, 33 are clamped at the
# terminator and 25 take their highlight's power per pixel; at a quarter level 4 are subdivided).
stat() { sed -n "s/.*\"$2\": \([0-9]*\).*/\1/p" "$1"; }
for t in 0.25 1 100; do
    check "guard tolerance $t" 0 "$bin" render bench-sphere --shading fast-phong --size 1024x1024 --guard-tolerance "$t" --out "$tmp/g$t.pfm" --stats "$tmp/g$t.json"
done
sub_tight=$(stat "$tmp/g0.25.json" fast_phong_subdivided); sub=$(stat "$tmp/g1.json" fast_phong_subdivided)
sub_loose=$(stat "$tmp/g100.json" fast_phong_subdivided); uns_loose=$(stat "$tmp/g100.json" fast_phong_unsplit)
split=$(( $(stat "$tmp/g1.json" fast_phong_clamped) + $(stat "$tmp/g1.json" fast_phong_highlight) ))
split_loose=$(( $(stat "$tmp/g100.json" fast_phong_clamped) + $(stat "$tmp/g100.json" fast_phong_highlight) ))
{ [ -n "$sub" ] && [ "$sub_tight" -gt "$sub" ] && [ "$sub_loose" -eq 0 ] && [ "$uns_loose" -eq 0 ] &&
  [ "$split" -gt 0 ] && [ "$split_loose" -eq 0 ]; } ||
    { echo "FAIL guard tolerance: subdivided $sub_tight / $sub / $sub_loose, unsplit at 100 levels $uns_loose, split $split / $split_loose"; fail=1; }
cmp -s "$tmp/g1.pfm" "$tmp/g100.pfm" && { echo "FAIL guard tolerance: 1 and 100 levels drew the same image"; fail=1; }
for t in 0 -1 300 nan; do
    check "bad guard tolerance $t" 1 "$bin" render bench-sphere --shading fast-phong --guard-tolerance "$t" --out "$tmp/x.png"
    one_line_naming "bad guard tolerance $t" "--guard-tolerance"
done
check "trace bad guard tolerance" 1 "$bin" trace bench-sphere --shading fast-phong --guard-tolerance 0 --scanline 3 --out "$tmp/y.json"
one_line_naming "trace bad guard tolerance" "--guard-tolerance"

# Strict values: exit 1 with one line naming the option.
check "bad interpolation" 1 "$bin" render bench-sphere --shading gouraud --interpolation linear --out "$tmp/x.png"
one_line_naming "bad interpolation" "--interpolation"
check "bad span" 1 "$bin" render bench-sphere --shading gouraud --span fast --out "$tmp/x.png"
one_line_naming "bad span" "--span"
check "bad fast-phong" 1 "$bin" render bench-sphere --shading fast-phong --fast-phong cubic --out "$tmp/x.png"
one_line_naming "bad fast-phong" "--fast-phong"
check "bad shading" 1 "$bin" render bench-sphere --shading toon --out "$tmp/x.png"
one_line_naming "bad shading" "--shading"
check "bad size" 1 "$bin" render bench-sphere --shading flat --size 10by10 --out "$tmp/x.png"
one_line_naming "bad size" "--size"
check "bad extension" 1 "$bin" render bench-sphere --shading flat --size 16x16 --out "$tmp/x.jpg"
one_line_naming "bad extension" "x.jpg"
check "no out" 2 "$bin" render bench-sphere --shading flat

# Traces.
check "trace scanline" 0 "$bin" trace bench-sphere --slices 16 --shading gouraud --size 128x128 --scanline 64 --out "$tmp/t.json"
grep -q '"format": "shadelab-trace"' "$tmp/t.json" || { echo "FAIL trace: not a trace file"; fail=1; }
grep -q '"label": "I4"' "$tmp/t.json" || { echo "FAIL trace: no I4 edge step"; fail=1; }
grep -q '"eq": "14-39"' "$tmp/t.json" || { echo "FAIL trace: no Eq 14-39 event"; fail=1; }
check "trace pixel" 0 "$bin" trace bench-sphere --slices 16 --shading phong --size 128x128 --pixel 70,50 --out "$tmp/p.json"
grep -q '"label": "Np"' "$tmp/p.json" || { echo "FAIL trace pixel: no Phong pixel"; fail=1; }
check "trace rect fast-phong" 0 "$bin" trace bench-sphere --slices 16 --shading fast-phong --size 128x128 --rect 60,40,70,45 --out "$tmp/f.json"
grep -q '"kind": "guard-decision"' "$tmp/f.json" || { echo "FAIL trace fast-phong: no guard decision"; fail=1; }
check "trace two selections" 2 "$bin" trace bench-sphere --shading gouraud --scanline 3 --pixel 1,1 --out "$tmp/y.json"
check "trace no selection" 1 "$bin" trace bench-sphere --shading gouraud --out "$tmp/y.json"
check "trace scanline outside" 1 "$bin" trace bench-sphere --shading gouraud --size 64x64 --scanline 64 --out "$tmp/y.json"
one_line_naming "trace scanline outside" "--scanline"
check "trace bad pixel" 1 "$bin" trace bench-sphere --shading gouraud --pixel 3 --out "$tmp/y.json"
one_line_naming "trace bad pixel" "--pixel"
check "trace bad rect" 1 "$bin" trace bench-sphere --shading gouraud --rect 5,5,1,1 --out "$tmp/y.json"
one_line_naming "trace bad rect" "--rect"

[ "$fail" = 0 ] && echo "render_cli: all passed"
exit "$fail"
