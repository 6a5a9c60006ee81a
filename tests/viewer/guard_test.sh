# Fast Phong's guard in the real viewer: `set guard-tolerance` (8-bit levels) re-renders, and the
# guard's decisions the viewer shows are those of `shadelab render --stats` at the same tolerance
# (a tight guard refuses more triangles than the default; a loose one subdivides none); a lesson
# step sets the form and the guard its text describes. A bad tolerance is refused with one line
# naming the action.
source "$3/common.sh"

stat() { sed -n "s/.*\"$2\": \([0-9]*\).*/\1/p" "$1" | head -1; }
for t in 0.25 100; do
  "$SHADELAB" render bench-sphere --shading fast-phong --size 512x512 --guard-tolerance "$t" --out "cli$t.pfm" --stats "cli$t.json"
  cat > "steps$t.txt" <<SCRIPT
open bench-sphere
set size 512
set shading fast-phong
set guard-tolerance $t
wait 2
screenshot shot$t.png
dump state$t.json
SCRIPT
  view --script "steps$t.txt"
  "$CHECK" png "shot$t.png" 1280 800
  for key in accepted subdivided fallback small unsplit clamped highlight; do
    ours=$(stat "state$t.json" "$key"); cli=$(stat "cli$t.json" "fast_phong_$key")
    [ -n "$ours" ] && [ "$ours" = "$cli" ] || { echo "FAIL tolerance $t: viewer $key '$ours', render --stats '$cli'"; exit 1; }
  done
done
[ "$(stat state0.25.json unsplit)" -gt 0 ] || { echo "FAIL: a tight guard refused nothing"; exit 1; }
[ "$(stat state100.json subdivided)" -eq 0 ] && [ "$(stat state100.json unsplit)" -eq 0 ] ||
  { echo "FAIL: a loose guard still refused triangles"; exit 1; }
grep -q '"guard_tolerance_levels": 100' state100.json || { echo "FAIL: the dump does not show 100 levels"; exit 1; }

# Lesson 05's steps set the live view their text describes: step 1 the textbook's vertex form
# with the guard off (tolerance 1 = 255 levels), step 3 the defaults (quadratic, 1 level).
cat > lesson.txt <<SCRIPT
open $HERE/../../lessons/05-fast-phong.json
dump step0.json
lesson-step 2
dump step2.json
SCRIPT
view --script lesson.txt
grep -q '"form": "vertex"' step0.json && grep -q '"guard_tolerance_levels": 255' step0.json ||
  { echo "FAIL: lesson 05 step 1 is not the vertex form with the guard off"; grep -A3 fast_phong step0.json; exit 1; }
grep -q '"form": "quadratic"' step2.json && grep -Eq '"guard_tolerance_levels": 1(\.0+[0-9]*)?,?$' step2.json ||
  { echo "FAIL: lesson 05 step 3 is not back at the defaults"; grep -A3 fast_phong step2.json; exit 1; }

printf 'open bench-sphere\nset shading fast-phong\nset guard-tolerance 0\nquit\n' > bad.txt
set +e
msg=$(view --script bad.txt 2>&1 >/dev/null)
code=$?
set -e
[ "$code" -ne 0 ] && echo "$msg" | grep -q "guard-tolerance" || { echo "FAIL bad tolerance: exit $code, $msg"; exit 1; }
echo "guard_test: ok"
