// Placeholder until the ray tracer lands (issue 4). Delete this file when ray_tracer.cpp exists.
#include "core/error.h"
#include "ray/ray_tracer.h"

namespace shadelab {
RenderResult RayRender(const Scene& scene, const RenderOptions&) {
    throw InputError(scene.source, "ray tracing is not implemented yet");
}
Trace RayTraceRecord(const Scene& scene, const RenderOptions&, const Selection&, RenderResult*) {
    throw InputError(scene.source, "ray tracing is not implemented yet");
}
}  // namespace shadelab
