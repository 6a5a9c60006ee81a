// One entry point for every shading method, so commands, the viewer, lessons and the benchmark
// render the same way. Scanline methods go to raster/, raytrace and reference to ray/.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "image/image.h"
#include "scene/scene.h"
#include "trace/trace.h"

namespace shadelab {

enum class Shading { Flat, Gouraud, Phong, FastPhong, Raytrace, Reference };
std::string_view ShadingName(Shading s);                     // "flat", "fast-phong", ...
std::optional<Shading> ShadingFromName(std::string_view name);
inline bool IsScanline(Shading s) { return s != Shading::Raytrace && s != Shading::Reference; }

enum class Interpolation { Screen, Perspective };  // textbook screen-space, or perspective-correct
std::string_view InterpolationName(Interpolation i);          // "screen", "perspective"
std::optional<Interpolation> InterpolationFromName(std::string_view name);
enum class SpanEval { Direct, Incremental };       // Eq 14-39 evaluated directly, or Eq 14-41 style
std::string_view SpanEvalName(SpanEval e);                    // "direct", "incremental"
std::optional<SpanEval> SpanEvalFromName(std::string_view name);
// Where fast Phong's second-order expansion (Eq 14-48) is made:
enum class FastPhongForm {
    Vertex,     // the textbook: Taylor series about a vertex of the triangle
    Centroid,   // Taylor series about the triangle's centroid
    Quadratic   // the quadratic through six exact samples (vertices and edge midpoints)
};
std::string_view FastPhongFormName(FastPhongForm f);          // "vertex", "centroid", "quadratic"
std::optional<FastPhongForm> FastPhongFormFromName(std::string_view name);

struct RenderOptions {
    Shading shading = Shading::Gouraud;
    int width = 0, height = 0;     // 0: the scene's size
    int threads = 1;               // 0: all cores
    Interpolation interpolation = Interpolation::Screen;
    SpanEval span_eval = SpanEval::Direct;
    FastPhongForm fast_phong = FastPhongForm::Quadratic;
    float fast_phong_tolerance = 1.0f / 255.0f;  // guard: subdivide / fall back above this
    // Quadratic form: a convex quad whose nine exact samples one quadratic fits within the
    // tolerance is drawn as one polygon (FitFastPhongQuad); false: always its two triangles.
    bool fast_phong_quads = true;
    std::optional<bool> cull_backfaces;          // default: on for closed meshes
    bool coverage_count = false;   // raster: count hits per pixel into the colour's red channel
    int supersample = 1;           // ray: n x n samples per pixel
    bool progress = false;         // a progress bar on stderr for long renders
};

struct RenderStats {
    std::string shading;
    int width = 0, height = 0, threads = 1;
    // Of `threads`, how many took part in the frame, and how many in its set-up (the scanline
    // renderers): the caller's thread always; a pool thread that came too late, none of it
    // (core/worker_pool.h). The ray tracer's threads all take their tiles: it reports `threads`
    // in both.
    int threads_used = 0, threads_in_setup = 0;
    size_t triangles = 0, polygons = 0;
    size_t pixels_shaded = 0;          // pixels written (after the depth test)
    size_t pixels_tested = 0;          // samples that reached the depth test
    double ms = 0.0;                   // the render alone: clear, set-up, rasterization
    // The rasterizer's phases: set-up (vertex transform and shading, polygon set-up and the
    // gathering into bands; wall clock until the bands start), then in the bands the clear of
    // their rows and the scanning of their polygons (thread time, summed over the threads: with
    // one thread setup_ms + clear_ms + scan_ms <= ms, the rest being the frame's own allocation).
    double setup_ms = 0.0, clear_ms = 0.0, scan_ms = 0.0;
    // Rasterizer
    size_t polygons_culled = 0, polygons_outside = 0, polygons_clipped = 0, degenerate_skipped = 0;
    // Fast Phong's guard, in polygons: accepted (of which quads fitted as one: fast_phong_quads),
    // subdivided, and shaded by exact Phong (fallback, triangles). Of the fallbacks: triangles too
    // small for a set-up to pay (fast_phong_small, under 160 px^2: no set-up is made) and refused
    // ones whose four pieces would be (fast_phong_unsplit); the rest were still over the tolerance
    // at the depth limit, or degenerate.
    size_t fast_phong_accepted = 0, fast_phong_subdivided = 0, fast_phong_fallback = 0, fast_phong_quads = 0;
    size_t fast_phong_small = 0, fast_phong_unsplit = 0;
    // Of the accepted, triangles with one light's term split off per pixel: clamped at its
    // terminator (FastPhongSetupInfo::clamped_light), or its highlight's power (highlight_light).
    size_t fast_phong_clamped = 0, fast_phong_highlight = 0;
    // Ray tracer
    double bvh_build_ms = 0.0;
    size_t primary_rays = 0, shadow_rays = 0, secondary_rays = 0, shadow_rays_skipped = 0;
};

struct RenderResult {
    Framebuffer framebuffer;
    RenderStats stats;
};

// Renders `scene` with options.shading. Throws InputError on unusable options.
RenderResult Render(const Scene& scene, const RenderOptions& options);

// The same into `frame`, in its framebuffer's memory when that has the size asked for (the
// scanline methods; the ray tracer makes its own): for a viewer or a benchmark rendering frame
// after frame. The last frame's framebuffer is still largely in the cache; a fresh block
// elsewhere in the heap is not, and at 1024 x 1024 clearing it took about 0.2 ms more per
// Gouraud frame on the project's machines, 0.51-0.55 ms against 0.33-0.35 (docs/bench.md, "A
// frame's framebuffer"). The image is
// Render's, bit for bit, whatever the framebuffer held.
void RenderInto(const Scene& scene, const RenderOptions& options, RenderResult& frame);

// Renders while recording what `selection` asks for; the image is the same as Render's
// (bit-identical). `result` receives the render when not null, in its framebuffer's memory as
// RenderInto's.
Trace RenderTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result = nullptr);

// Resolves width/height/threads defaults and checks ranges (InputError naming `what`).
RenderOptions ResolveOptions(const Scene& scene, RenderOptions options, const std::string& what);

// Fast Phong's guard tolerance given in 8-bit levels (1 = 1/255, the default), as the CLI's
// --guard-tolerance and the viewer take it: the value for RenderOptions::fast_phong_tolerance.
// Throws InputError naming `what` outside (0, 255].
float GuardToleranceFromLevels(double levels, const std::string& what);

}  // namespace shadelab
