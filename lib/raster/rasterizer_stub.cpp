// Placeholder until the rasterizer lands (issue 3). Delete this file when rasterizer.cpp exists.
#include "core/error.h"
#include "raster/rasterizer.h"

namespace shadelab {
RenderResult RasterRender(const Scene& scene, const RenderOptions&) {
    throw InputError(scene.source, "scanline shading is not implemented yet");
}
Trace RasterTrace(const Scene& scene, const RenderOptions&, const Selection&, RenderResult*) {
    throw InputError(scene.source, "scanline tracing is not implemented yet");
}
}  // namespace shadelab
