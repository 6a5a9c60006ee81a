// `shadelab bench --llvmpipe`: shadelab's rasterizer and Mesa's llvmpipe (llvmpipe/llvmpipe.h)
// on bench-sphere, the same mesh at the same size with the same shading and one thread each,
// their frames interleaved in one run, each image's error against `--shading reference`.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/bench.h"

namespace shadelab::llvmpipe {

struct SideBySideConfig {
    std::vector<int> slices{16, 64, 256};
    std::vector<Shading> methods{Shading::Flat, Shading::Gouraud, Shading::Phong};
    int width = 1024, height = 1024;
    int repeats = 21;  // timed frames of each renderer (in blocks: side_by_side.cpp)
};

struct SideBySideRow {
    int slices = 0;
    Shading method = Shading::Gouraud;
    size_t triangles = 0;      // llvmpipe's (fan triangles); shadelab draws the polygons
    Timing ours, gl, gl8;      // ms per frame, from the same interleaved run (gl8: into RGBA8)
    ErrorStats ours_error;             // shadelab's default (screen-space interpolation)
    ErrorStats ours_perspective_error; // shadelab --interpolation perspective
    ErrorStats gl_error;               // llvmpipe's default (perspective-correct "smooth")
    ErrorStats gl_screen_error;        // llvmpipe with `noperspective` (flat: the same as gl_error)
    ErrorStats gl_vs_ours;             // llvmpipe (smooth) against shadelab perspective-correct
    // shadelab on the very triangles llvmpipe draws (the polygons fanned, as llvmpipe gets them),
    // screen-space and perspective-correct: with these its errors are llvmpipe's, so what differs
    // in the default columns is interpolating over the whole polygon (Gouraud and Phong only;
    // flat is the same either way).
    bool has_triangles = false;
    ErrorStats ours_triangles_error, ours_triangles_perspective_error;
};

struct SideBySide {
    std::string renderer;  // GL_RENDERER
    std::string threads;   // how llvmpipe was held to one thread
    std::vector<SideBySideRow> rows;
};

using Progress = std::function<void(double fraction, const std::string& what)>;

// Throws std::runtime_error ("llvmpipe: ...") when llvmpipe cannot be opened.
SideBySide RunSideBySide(const SideBySideConfig& config, const Progress& progress = {});

std::string FormatSideBySide(const SideBySide& result, const SideBySideConfig& config);
// Bench JSON records (../shared/DESIGN.md): shadelab's as "flat", "gouraud", "phong"; llvmpipe's
// as "llvmpipe-flat", ... with the renderer in "note".
std::vector<BenchRecord> SideBySideRecords(const SideBySide& result, const SideBySideConfig& config);

}  // namespace shadelab::llvmpipe
