// The Whitted-style ray tracer on the same scene model, and the exact reference shading.
#pragma once

#include "render/render.h"

namespace shadelab {

RenderResult RayRender(const Scene& scene, const RenderOptions& options);
Trace RayTraceRecord(const Scene& scene, const RenderOptions& options, const Selection& selection,
                     RenderResult* result);

}  // namespace shadelab
