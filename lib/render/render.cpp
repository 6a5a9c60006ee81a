#include "render/render.h"

#include <cstdio>
#include <thread>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "ray/ray_tracer.h"
#include "scene/scene_loader.h"

namespace shadelab {

namespace {
constexpr std::string_view kShadingNames[] = {"flat",       "gouraud",  "phong",
                                              "fast-phong", "raytrace", "reference"};
constexpr std::string_view kFastPhongFormNames[] = {"vertex", "centroid", "quadratic"};
constexpr std::string_view kInterpolationNames[] = {"screen", "perspective"};
constexpr std::string_view kSpanEvalNames[] = {"direct", "incremental"};

template <class E, size_t N>
std::optional<E> FromName(const std::string_view (&names)[N], std::string_view name) {
    for (size_t i = 0; i < N; ++i)
        if (names[i] == name) return E(i);
    return std::nullopt;
}
}

std::string_view FastPhongFormName(FastPhongForm f) { return kFastPhongFormNames[size_t(f)]; }
std::optional<FastPhongForm> FastPhongFormFromName(std::string_view name) {
    return FromName<FastPhongForm>(kFastPhongFormNames, name);
}

std::string_view ShadingName(Shading s) { return kShadingNames[size_t(s)]; }
std::optional<Shading> ShadingFromName(std::string_view name) { return FromName<Shading>(kShadingNames, name); }

std::string_view InterpolationName(Interpolation i) { return kInterpolationNames[size_t(i)]; }
std::optional<Interpolation> InterpolationFromName(std::string_view name) {
    return FromName<Interpolation>(kInterpolationNames, name);
}

std::string_view SpanEvalName(SpanEval e) { return kSpanEvalNames[size_t(e)]; }
std::optional<SpanEval> SpanEvalFromName(std::string_view name) { return FromName<SpanEval>(kSpanEvalNames, name); }

float GuardToleranceFromLevels(double levels, const std::string& what) {
    if (!(levels > 0.0 && levels <= 255.0)) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", levels);
        throw InputError(what, std::string("guard tolerance ") + text +
                                   " is out of range: (0, 255] 8-bit levels (1 = 1/255, the default)");
    }
    return float(levels / 255.0);
}

RenderOptions ResolveOptions(const Scene& scene, RenderOptions o, const std::string& what) {
    if (o.width == 0) o.width = scene.width;
    if (o.height == 0) o.height = scene.height;
    CheckImageSize(o.width, o.height, what);
    if (o.threads == 0) o.threads = int(std::max(1u, std::thread::hardware_concurrency()));
    if (o.threads < 0 || o.threads > 256)
        throw InputError(what, "--threads " + std::to_string(o.threads) + " is out of range (0..256)");
    if (o.supersample < 1 || o.supersample > 16)
        throw InputError(what, "supersample " + std::to_string(o.supersample) + " is out of range (1..16)");
    if (!(o.fast_phong_tolerance > 0.0f) || o.fast_phong_tolerance > 1.0f)
        throw InputError(what, "fast-phong tolerance must be in (0, 1]");
    // The ray budget at the size and supersampling actually asked for (a scene file's own size is
    // checked when it is loaded; --size and --supersample can ask for far more).
    if (o.shading == Shading::Raytrace) CheckRayBudget(scene, o.width, o.height, o.supersample, what);
    return o;
}

RenderResult Render(const Scene& scene, const RenderOptions& options) {
    RenderResult frame;  // (no framebuffer yet: a fresh one)
    RenderInto(scene, options, frame);
    return frame;
}

void RenderInto(const Scene& scene, const RenderOptions& options, RenderResult& frame) {
    RenderOptions o = ResolveOptions(scene, options, scene.source);
    frame = IsScanline(o.shading) ? RasterRender(scene, o, std::move(frame.framebuffer)) : RayRender(scene, o);
}

Trace RenderTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result) {
    RenderOptions o = ResolveOptions(scene, options, scene.source);
    return IsScanline(o.shading) ? RasterTrace(scene, o, selection, result)
                                 : RayTraceRecord(scene, o, selection, result);
}

}  // namespace shadelab
