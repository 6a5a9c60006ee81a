# Sourced by the viewer tests: $1 shadelab, $2 viewer_check, $3 this folder. Makes a scratch
# folder, skips (exit 77) without xvfb-run, and offers `view ARGS...` that runs the viewer in a
# fresh 1280x800 Xvfb.
set -euo pipefail
SHADELAB=$1
CHECK=$2
HERE=$3
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIP: xvfb-run not found (install xvfb and xauth to run the viewer tests)"
  exit 77
fi
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
view() { xvfb-run -a -s "-screen 0 1280x800x24" "$SHADELAB" view "$@"; }
