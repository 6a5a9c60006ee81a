# `shadelab view` with no target opens the default lesson; --screenshot writes a non-blank
# window. Without a display, `shadelab view` fails with one line and exit 1.
source "$3/common.sh"

view --screenshot lesson.png --frames 5 --dump-state state.json
"$CHECK" png lesson.png 1280 800
grep -q '"lesson": "03-gouraud"' state.json || { echo "FAIL: the default lesson did not open"; cat state.json; exit 1; }

set +e
msg=$(env -u DISPLAY "$SHADELAB" view bench-sphere 2>&1 >/dev/null)
code=$?
set -e
[ "$code" -eq 1 ] || { echo "FAIL: view without a display exited $code"; exit 1; }
echo "$msg" | grep -q "^shadelab: .*display" || { echo "FAIL: message: $msg"; exit 1; }
echo "default_lesson_test: ok"
