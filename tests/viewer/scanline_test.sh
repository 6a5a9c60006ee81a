# Steps through part of a traced scanline of bench-sphere (Gouraud, 128x128) in the real viewer,
# then checks: the screenshot is not blank; the dumped step equals `shadelab trace`'s event with
# the same index; the picked pixel's colours equal `shadelab render`'s PNGs (raster and ray).
source "$3/common.sh"

"$SHADELAB" trace bench-sphere --shading gouraud --size 128x128 --scanline 64 --out trace.json
"$SHADELAB" render bench-sphere --shading gouraud --size 128x128 --out gouraud.png --no-progress
"$SHADELAB" render bench-sphere --shading raytrace --size 128x128 --out raytrace.png --no-progress

cat > steps.txt <<'SCRIPT'
open bench-sphere
set size 128
pick 70 64        # selects the pixel and records scanline 64
seek 0
step pixel 12     # through the first pixels of the scanline
step event 1
key right         # the keyboard path: next pixel, then next event
key shift+right
set zoom 6
wait 2
screenshot shot.png
SCRIPT
view --script steps.txt --dump-state state.json
"$CHECK" png shot.png 1280 800
"$CHECK" step state.json trace.json
"$CHECK" pixel state.json gouraud.png raytrace.png
# Lesson 03's "Incremental steps" step runs incremental spans: a pixel past the span's first is
# the addition the rasterizer made (Eq 14-41, I_prev + dIdx), the same event as `shadelab trace
# --span incremental` records at that index; the next step is back at direct spans.
"$SHADELAB" trace gouraud-demo --shading gouraud --span incremental --size 640x520 --scanline 301 --out incr.json
cat > lesson.txt <<SCRIPT
open $HERE/../../lessons/03-gouraud.json
lesson-step 3
pick 330 301
step pixel 3
dump incr_state.json
lesson-step 4
dump next_state.json
SCRIPT
view --script lesson.txt
grep -q '"span_eval": "incremental"' incr_state.json || { echo "FAIL: lesson 03 step 4 is not incremental"; exit 1; }
grep -q '"eq": "14-41"' incr_state.json && grep -q '"symbolic": "Ip = I_prev + dIdx"' incr_state.json ||
  { echo "FAIL: the incremental pixel does not read as its addition"; grep -E '"(eq|symbolic|label)"' incr_state.json; exit 1; }
"$CHECK" step incr_state.json incr.json
grep -q '"span_eval": "direct"' next_state.json || { echo "FAIL: lesson 03 step 5 kept incremental spans"; exit 1; }

# Lesson 04's last step shows the textbook's screen-space interpolation; switched to
# perspective-correct in the panel, the step, taken again, is back at screen space.
cat > persp.txt <<SCRIPT
open $HERE/../../lessons/04-phong.json
lesson-step 3
set interpolation perspective
dump persp_state.json
lesson-step 3
dump screen_state.json
SCRIPT
view --script persp.txt
grep -q '"interpolation": "perspective"' persp_state.json && grep -q '"interpolation": "screen"' screen_state.json ||
  { echo "FAIL: lesson 04 step 4 does not set its interpolation"; grep interpolation persp_state.json screen_state.json; exit 1; }

# Lesson 06's ray steps open the ray paths, its last step the pixel by every method; a step
# without a tab leaves the one the user chose (the first step, after `set tab error`); the next
# lesson opens on the edge table.
cat > tabs.txt <<SCRIPT
open $HERE/../../lessons/06-ray-tracing.json
set tab error
lesson-step 0
dump tab0.json
lesson-step 1
dump tab1.json
lesson-step 3
dump tab3.json
open $HERE/../../lessons/05-fast-phong.json
dump tab5.json
SCRIPT
view --script tabs.txt
grep -q '"tab": "error"' tab0.json && grep -q '"tab": "rays"' tab1.json && grep -q '"tab": "pixel"' tab3.json ||
  { echo "FAIL: lesson 06's steps do not open their panels"; grep '"tab"' tab0.json tab1.json tab3.json; exit 1; }
grep -q '"tab": "edges"' tab5.json || { echo "FAIL: the next lesson kept lesson 06's panel"; grep '"tab"' tab5.json; exit 1; }
# Under ray tracing the equation panel reads the picked pixel as Whitted's I = I_local + k_r I_r +
# k_t I_t at the primary hit (the glass ball: k_r 0.1, k_t 0.9); the parts add up to the rendered
# pixel, which is `shadelab render`'s.
"$SHADELAB" render "$HERE/../../lessons/scenes/ray-demo.json" --shading raytrace --size 480x360 --out ray_demo.png --no-progress
"$CHECK" whitted tab1.json ray_demo.png 0.1 0.9

# Classroom mode under ray tracing: switched on, the pixel already shown counts as revealed; a new
# pick's I is the question, hidden in the equation panel until R reveals it, and the answer scored
# is the red channel of Whitted's sum at that pixel.
cat > classroom.txt <<SCRIPT
open $HERE/../../lessons/06-ray-tracing.json
lesson-step 1
set classroom on
dump class0.json
pick 200 150
set ray-frame scene
dump class1.json
key r
wait 2
dump class2.json
SCRIPT
view --script classroom.txt
grep -q '"ray_frame": "scene"' class1.json || { echo "FAIL: set ray-frame scene did not take"; exit 1; }
grep -q '"hidden": false' class0.json || { echo "FAIL: the pixel on screen when classroom mode began is hidden"; exit 1; }
# (The ray view frames the picked pixel's rays unless asked for the scene.)
grep -q '"ray_frame": "rays"' class0.json || { echo "FAIL: the ray view does not frame the rays by default"; exit 1; }
"$CHECK" classroom class1.json class2.json
echo "scanline_test: ok"
