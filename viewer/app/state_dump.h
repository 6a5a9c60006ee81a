// --dump-state FILE.json: what the panels show, for tests and for checking a class's notes.
//   { "target", "scene", "shading", "width", "height", "scanline",
//     "step": { "index", "count", "kind", "eq", "label", "polygon", "edge", "x", "y",
//               "operands": [{"name", "value"}], "result", "has_direct", "direct", "note",
//               "symbolic", "numeric" },          (null before a trace has arrived)
//     "pixel": { "x", "y", "raster_color": [r, g, b], "polygon", "ray_color": [r, g, b] | null,
//                "methods": { "flat": [r, g, b], ... } },
//     "timing": { "frames", "ui_frame_ms_avg", "ui_frame_ms_max", "render_ms",
//                 "render_latency_ms": [...] } }
// A Value is a number when it has one component and a list of three otherwise.
#pragma once

#include <string>

#include "app/app_state.h"

namespace shadelab::app {

std::string DumpState(const AppState& s);
void WriteStateFile(const AppState& s, const std::string& path);

}  // namespace shadelab::app
