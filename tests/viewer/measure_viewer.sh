#!/usr/bin/env bash
# Measures the viewer (not a test: timings never decide pass/fail). Usage:
#   tests/viewer/measure_viewer.sh build/bin/shadelab
# 1. UI frame time while replaying a 512x512 Gouraud render of bench-sphere at 1280x800:
#    playback at 600 events/s (10 events a frame, the raster view recomposed and uploaded every
#    frame), 300 frames measured after the first render has arrived.
# 2. Re-render latency of 512x512 Gouraud after a parameter change (k_s, k_d, n), from the change
#    to the swap of the first frame that shows the new image, 12 changes.
# Each runs twice: llvmpipe with its default threads, and LP_NUM_THREADS=0 (llvmpipe rasterizes
# in the UI thread, so the UI thread's CPU time is the whole cost of a frame).
set -euo pipefail
SHADELAB=$(realpath "${1:-build/bin/shadelab}")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
cat > replay.txt <<'SCRIPT'
open bench-sphere
set size 512
set shading gouraud
pick 256 256
set speed 600
set timing reset
play
wait 300
pause
dump replay.json
SCRIPT
{
  echo "open bench-sphere"; echo "set size 512"; echo "set shading gouraud"; echo "pick 256 256"
  echo "set timing reset"
  for v in 0.1 0.2 0.3 0.4; do echo "set ks $v"; echo "wait 5"; done
  for v in 0.5 0.6 0.8 0.7; do echo "set kd $v"; echo "wait 5"; done
  for v in 8 16 64 32; do echo "set n $v"; echo "wait 5"; done
  echo "dump latency.json"
} > latency.txt
report() {
  python3 - "$1" "$2" <<'PY' 2>/dev/null || grep -E '"(ui_frame_ms_avg|ui_frame_cpu_ms_avg|render_ms|frames)"' "$2"
import json, statistics, sys
t = json.load(open(sys.argv[2]))["timing"]
lat = t["render_latency_ms"]
print(f"{sys.argv[1]}: {t['frames']} frames, UI frame wall {t['ui_frame_ms_avg']:.1f} ms avg "
      f"(max {t['ui_frame_ms_max']:.1f}), UI thread CPU {t['ui_frame_cpu_ms_avg']:.1f} ms/frame, "
      f"phases {{{', '.join(f'{k} {v:.1f}' for k, v in t['phase_ms_avg'].items())}}}, "
      f"last render {t['render_ms']:.1f} ms"
      + (f", latency median {statistics.median(lat):.1f} ms (min {min(lat):.1f}, max {max(lat):.1f}, n={len(lat)})" if lat else ""))
PY
}
uptime
for threads in default 0; do
  if [ "$threads" = default ]; then envs=(); else envs=(LP_NUM_THREADS=0); fi
  env "${envs[@]}" xvfb-run -a -s "-screen 0 1280x800x24" "$SHADELAB" view --script replay.txt > /dev/null
  report "replay 512x512, llvmpipe threads $threads" replay.json
  env "${envs[@]}" xvfb-run -a -s "-screen 0 1280x800x24" "$SHADELAB" view --script latency.txt > /dev/null
  report "re-render latency 512x512 gouraud, llvmpipe threads $threads" latency.json
done
