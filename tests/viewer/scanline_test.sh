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
echo "scanline_test: ok"
