#!/usr/bin/env bash
# The command as a real process: --help everywhere, exit codes 0 / 1 / 2, one-line errors.
# Usage: commands_cli.sh PATH/TO/shadelab TESTS_DIR
set -u
bin=$1
source "$(dirname "$0")/common.bash"

check "top --help" 0 "$bin" --help
for sub in render trace export bench mesh info diff view; do
    check "$sub --help" 0 "$bin" "$sub" --help
    grep -q "Usage" "$tmp/out" || { echo "FAIL $sub --help prints no usage"; fail=1; }
done
grep -q "bench-sphere" <("$bin" render --help) || { echo "FAIL render --help does not list the built-ins"; fail=1; }

check "unknown subcommand" 2 "$bin" frobnicate
check "unknown option" 2 "$bin" render bench-sphere --shading flat --out "$tmp/x.png" --frobnicate
check "missing required" 2 "$bin" render bench-sphere --out "$tmp/x.png"

check "missing scene file" 1 "$bin" render "$tmp/nope.json" --shading flat --out "$tmp/x.png"
one_line_naming "missing scene file" "$tmp/nope.json"
check "unknown built-in" 1 "$bin" render no-such-scene --shading flat --out "$tmp/x.png"
one_line_naming "unknown built-in" "no-such-scene"
check "bad shading" 1 "$bin" render bench-sphere --shading wobbly --out "$tmp/x.png"
one_line_naming "bad shading" "wobbly"
check "bad size" 1 "$bin" render bench-sphere --shading reference --size -5x10 --out "$tmp/x.png"
one_line_naming "bad size" "size"
check "huge size" 1 "$bin" render bench-sphere --shading reference --size 100000x100000 --out "$tmp/x.png"
one_line_naming "huge size" "too large"
# bench --slices: only with --llvmpipe, and in range (refused before anything is measured)
check "bench --slices without --llvmpipe" 1 "$bin" bench --slices 64
one_line_naming "bench --slices without --llvmpipe" "--slices" "--llvmpipe"
check "bench --slices out of range" 1 "$bin" bench --llvmpipe --slices 64,1
one_line_naming "bench --slices out of range" "--slices" "1 is out of range"
echo '{"objects": [{"generator": {"type": "cube"}, "material": {"kd": "lots"}}]}' >"$tmp/bad.json"
check "wrong type in scene" 1 "$bin" render "$tmp/bad.json" --shading flat --out "$tmp/x.png"
one_line_naming "wrong type in scene" "$tmp/bad.json: objects[0].material.kd: expected a number"
[ ! -e "$tmp/x.png" ] || { echo "FAIL an output file was left behind after errors"; fail=1; }

[ $fail = 0 ] && echo "commands_cli: all checks passed"
exit $fail
