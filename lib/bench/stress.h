// Numerical stress cases shared by tests/stress (which assert bounds on them) and
// `shadelab bench --stress` (which prints them as tables): interpolation drift, and scenes built
// to break a renderer (slivers, sub-pixel triangles, huge and tiny coordinates, nearly horizontal
// edges, vertices on pixel centres, cancelling and non-unit normals, lights on the surface,
// extreme exponents, fast Phong over growing normal spread).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/render.h"
#include "scene/scene.h"

namespace shadelab {

// ---------------------------------------------------------------------------------------------
// Drift of incremental evaluation against the direct formula (no renderer involved)
// ---------------------------------------------------------------------------------------------

struct DriftResult {
    int length = 0;
    double incremental = 0.0;  // max |incremental - exact| over the span
    double direct = 0.0;       // max |direct - exact| over the span
    double bound = 0.0;        // the a-priori bound on `incremental` (see the .cpp)
};

// A linear span from I0 = 0.1 to I1 = 0.9 over `length` pixels in T (float or double):
// incremental I += dI [Eq 14-41 style] against direct I0 + x dI [Eq 14-39], both against the
// exact value in long double. bound = length * 2^-p (p = 24 float, 53 double) * 2: every addition
// rounds by at most half an ulp of a value below 1, the rounded step adds the same again.
template <class T>
DriftResult LinearSpanDrift(int length);

// A quadratic f(s) = 0.1 + 3.2 s - 3.2 s^2, s = x / length, by forward differences [Eq 14-48]:
// f += d; d += dd, against direct evaluation. bound = k^2 * ulp(max |d|) + k * ulp(1) summed over
// the span (the error of d grows linearly, f sums it).
template <class T>
DriftResult QuadraticSpanDrift(int length);

// ---------------------------------------------------------------------------------------------
// Scenes in pixel coordinates
// ---------------------------------------------------------------------------------------------

// A w x h scene whose orthographic camera maps world (x, y, 0) to pixel (x, h - y): a vertex at
// world (px, h - py) lands at pixel position (px, py), y down as in the image. Every step of the
// mapping is exact in float for power-of-two sizes. One point light above the middle, the
// bench-sphere material, no objects yet.
Scene PixelScene(int w, int h);

// A triangle in pixel coordinates (y down) with vertex normals (world; +z faces the camera).
struct PixelTriangle {
    Vec2 p[3];
    Vec3 N[3] = {Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 1)};
};
// Adds a mesh object made of `tris` (vertices shared where positions are equal) to a PixelScene.
void AddPixelMesh(Scene& scene, const std::vector<PixelTriangle>& tris, const std::string& name);
// The same from shared vertex arrays (exactly shared edges).
void AddPixelMesh(Scene& scene, const std::vector<Vec2>& points, const std::vector<Vec3>& normals,
                  const std::vector<uint32_t>& triangles, const std::string& name);

// A rectangle [x0, x1] x [y0, y1] (pixel units, y down) tiled by a vertex grid of nx x ny cells,
// each split into two triangles, optionally with the interior vertices jittered by `jitter`
// cells (deterministic). Pixels whose centre is strictly inside must be covered exactly once.
void AddTiledRect(Scene& scene, float x0, float y0, float x1, float y1, int nx, int ny, float jitter,
                  const std::string& name);

// ---------------------------------------------------------------------------------------------
// Stress cases
// ---------------------------------------------------------------------------------------------

struct StressCase {
    std::string name;
    std::string what;              // one line: what is stressed
    Scene scene;
    int width = 256, height = 256;
    // Pixels in [x0, x1) x [y0, y1) must be covered exactly once (no crack, no double hit).
    std::optional<std::array<int, 4>> exact_region;
    // Total number of covered pixels when known exactly (fill rule).
    std::optional<size_t> exact_total;
    double max_value = 0.0;        // no channel may exceed this (the model's largest value)
};

// The scenes the stress suite and the summary run through every method.
std::vector<StressCase> StressCases();

struct StressOutcome {
    bool available = false;
    std::string note;              // why unavailable
    size_t nonfinite = 0;          // NaN or infinite channels
    size_t negative = 0;           // channels below 0
    size_t above_max = 0;          // channels above max_value (+1e-4)
    size_t covered = 0;            // pixels with coverage count >= 1
    size_t cracks = 0;             // count 0 inside exact_region
    size_t overlaps = 0;           // count >= 2 anywhere
    int max_count = 0;
};

// Renders the case with `shading` (and, for scanline methods, once more with coverage_count)
// and checks the result. Never throws for a method that is not implemented: available = false.
StressOutcome RunStressCase(const StressCase& c, Shading shading);

// Fast Phong over growing normal spread: a large triangle whose vertex normals spread by
// `spread_deg` (pairwise), rendered with Phong and fast Phong; max error of fast Phong against
// Phong and the guard's decisions. Unavailable until both render.
struct SpreadPoint {
    double spread_deg = 0.0;
    bool available = false;
    std::string note;
    double max_error = 0.0, gouraud_max_error = 0.0;
    size_t accepted = 0, subdivided = 0, fallback = 0;
    size_t nonfinite = 0;
};
SpreadPoint MeasureSpread(double spread_deg, FastPhongForm form = FastPhongForm::Quadratic);

// The text of `shadelab bench --stress`: drift tables, the stress cases by method, fast Phong
// over spread.
std::string StressSummary();

}  // namespace shadelab
