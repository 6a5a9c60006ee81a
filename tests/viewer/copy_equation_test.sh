# The equation panel's copy buttons, by their keys (Ctrl+C, Ctrl+Shift+C) and the script's
# `copy-equation`: lesson 03's I4 step as plain text and as LaTeX with the trace's numbers; in classroom mode, before the reveal, without the
# result; a bad form, or nothing to copy, is refused with one line naming the script line.
source "$3/common.sh"

cat > copy.txt <<SCRIPT
open $HERE/../../lessons/03-gouraud.json
lesson-step 1
key ctrl+c
dump text.json
key ctrl+shift+c
dump latex.json
set classroom on
step event 1
copy-equation
dump hidden.json
key r
copy-equation
dump revealed.json
SCRIPT
view --script copy.txt
clip() { python3 -c "import json,sys; sys.stdout.write(json.load(open(sys.argv[1]))['clipboard'])" "$1"; }
clip text.json > text.txt
clip latex.json > latex.txt
clip hidden.json > hidden.txt
clip revealed.json > revealed.txt
grep -qx 'I4 = (y4 − y2)/(y1 − y2)·I1 + (y1 − y4)/(y1 − y2)·I2' text.txt &&
  grep -qx '  = (0.3326408, 0.2956808, 0.2217606)' text.txt ||
  { echo "FAIL: the plain text"; cat text.txt; exit 1; }
grep -qxF '\[ I_{4} = (y_{4} - y_{2})/(y_{1} - y_{2}) \cdot I_{1} + (y_{1} - y_{4})/(y_{1} - y_{2}) \cdot I_{2} \]' latex.txt &&
  grep -qxF '\[ = (0.3326408, 0.2956808, 0.2217606) \]' latex.txt ||
  { echo "FAIL: the LaTeX"; cat latex.txt; exit 1; }
# Hidden: title, symbols, numbers; revealed (R): the same and the result.
[ "$(wc -l < hidden.txt)" = 3 ] && [ "$(wc -l < revealed.txt)" = 4 ] && [ "$(head -3 revealed.txt)" = "$(cat hidden.txt)" ] &&
  grep -q '^  = [0-9(]' <(tail -1 revealed.txt) ||
  { echo "FAIL: classroom mode: hidden / revealed copies"; cat hidden.txt revealed.txt; exit 1; }
# Under ray tracing (lesson 06, step 2: the glass ball's pixel) the copy is Whitted's sum with the
# ray tree's numbers, the same lines the panel shows (the sum is lesson 06's pixel's value, as in
# scanline_test.sh's Whitted check).
cat > ray.txt <<SCRIPT
open $HERE/../../lessons/06-ray-tracing.json
lesson-step 1
copy-equation latex
dump ray.json
SCRIPT
view --script ray.txt
clip ray.json > ray_clip.txt
grep -qxF '\[ I = I_{\mathrm{local}} + k_{r} \cdot I_{r} + k_{t} \cdot I_{t} \]' ray_clip.txt &&
  grep -q '^\\\[ = (0\.[0-9]*, 0\.[0-9]*, 0\.[0-9]*) + 0\.1 \\cdot (' ray_clip.txt &&
  grep -qxF '\[ = (0.1384939, 0.1692542, 0.3042392) \]' ray_clip.txt ||
  { echo "FAIL: the ray-traced pixel's copy"; cat ray_clip.txt; exit 1; }
# Nothing to copy: a scanline that crosses no polygon has no step.
printf 'open gouraud-demo\nset scanline 0\ncopy-equation\ndump none.json\n' > none.txt
if view --script none.txt 2> err0.txt; then echo "FAIL: copy-equation without a step accepted"; exit 1; fi
grep -q "none.txt:3: copy-equation: no step to copy (no trace on screen)" err0.txt || { echo "FAIL: message"; cat err0.txt; exit 1; }
[ ! -e none.json ] || { echo "FAIL: the run went on after the error"; exit 1; }
printf 'open gouraud-demo\ncopy-equation pdf\n' > bad.txt
if view --script bad.txt 2> err.txt; then echo "FAIL: copy-equation pdf accepted"; exit 1; fi
grep -q "bad.txt:2: copy-equation: text or latex, not 'pdf'" err.txt || { echo "FAIL: message"; cat err.txt; exit 1; }
echo "copy equation: ok"
