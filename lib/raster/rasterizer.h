// The instrumented scanline rasterizer: flat, Gouraud, Phong and fast Phong shading.
#pragma once

#include "render/render.h"

namespace shadelab {

RenderResult RasterRender(const Scene& scene, const RenderOptions& options);
Trace RasterTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result);

}  // namespace shadelab
