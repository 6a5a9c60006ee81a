// The instrumented scanline rasterizer: flat, Gouraud, Phong and fast Phong shading.
#pragma once

#include "render/render.h"

namespace shadelab {

// reuse: a framebuffer whose memory the frame may take (Framebuffer::Uninitialized); its
// pixels do not matter, every one is cleared.
RenderResult RasterRender(const Scene& scene, const RenderOptions& options, Framebuffer&& reuse = {});
// result (when not null) receives the render, in its own framebuffer's memory where that fits.
Trace RasterTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result);

}  // namespace shadelab
