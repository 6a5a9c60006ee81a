# The text size for a projector: `--text-size` and `set text-size` scale the fonts and the
# style (the menu bar is 1.5 and 2 times as tall in the screenshots), Ctrl+- / Ctrl+= step
# through the sizes and Ctrl+0 goes back to 100%; a size outside [0.5, 3] is refused with one
# line naming the option or the script line, and nothing is written.
source "$3/common.sh"

number() { sed -n "s/.*\"$2\": \([0-9.]*\).*/\1/p" "$1" | head -1; }
cat > plain.txt <<'SCRIPT'
open gouraud-demo
wait 2
screenshot shot100.png
SCRIPT
view --script plain.txt
cat > sizes.txt <<'SCRIPT'
open gouraud-demo
wait 2
dump state150.json
screenshot shot150.png
set text-size 2
wait 2
screenshot shot200.png
key ctrl+minus
dump state175.json
key ctrl+plus
key ctrl+plus
dump state250.json
key ctrl+0
dump state100.json
SCRIPT
view --text-size 1.5 --script sizes.txt
for f in shot100 shot150 shot200; do "$CHECK" png $f.png 1280 800; done
"$CHECK" menubar shot100.png shot150.png 1.5
"$CHECK" menubar shot100.png shot200.png 2
for pair in "state150.json 1.5 22.5" "state175.json 1.75 26.25" "state250.json 2.5 37.5" "state100.json 1.0 15.0"; do
  set -- $pair
  [ "$(number "$1" text_size)" = "$2" ] && [ "$(number "$1" font_px)" = "$3" ] ||
    { echo "FAIL $1: text_size $(number "$1" text_size), font_px $(number "$1" font_px), expected $2 and $3"; exit 1; }
done

# Bad sizes: one line, exit 1, no screenshot.
if view --text-size 9 --screenshot bad.png 2> err.txt; then echo "FAIL: --text-size 9 accepted"; exit 1; fi
grep -qx "shadelab: --text-size: must be in \[0.5, 3\] (1 = 100%)" err.txt || { echo "FAIL: message"; cat err.txt; exit 1; }
[ ! -e bad.png ] || { echo "FAIL: a screenshot was written"; exit 1; }
printf 'open gouraud-demo\nset text-size 0.1\nscreenshot bad2.png\n' > bad.txt
if view --script bad.txt 2> err2.txt; then echo "FAIL: set text-size 0.1 accepted"; exit 1; fi
grep -q "bad.txt:2: set text-size: must be in \[0.5, 3\]" err2.txt || { echo "FAIL: message"; cat err2.txt; exit 1; }
[ ! -e bad2.png ] || { echo "FAIL: a screenshot was written"; exit 1; }
echo "text size: ok"
