// The rasterizer's internal data (raster/rasterizer.cpp is the overview): what set-up makes of a
// polygon (screen vertices, its edge table) and what a frame shares with its band workers.
// Not part of the library's interface.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/default_init.h"
#include "raster/fast_phong.h"
#include "raster/lanes.h"
#include "raster/pixel_shader.h"
#include "render/render.h"
#include "scene/scene.h"
#include "trace/trace.h"

namespace shadelab::raster {

constexpr int kBandRows = 32;   // rows per band: the unit of work of one thread
// The set-up phases' units of work: vertices per block, and faces per block (at least
// kMinFaceBlock, at most about 1/kFaceBlocksPerFrame of the faces).
constexpr size_t kVertexBlock = 1024;
constexpr size_t kMinFaceBlock = 256, kFaceBlocksPerFrame = 64;
constexpr int kMaxAttr = 7;     // Phong: N (3) + P (3), + q = 1/w when perspective-correct
constexpr int kMaxPolygonVertices = 4096;
// Below this width (pixels) a span's increment is taken as 0: its single sample gets I4.
constexpr double kMinSpanWidth = 1e-9;
// Below this height (pixels) an edge's increments are 0 (it can contain at most one scanline
// centre, at its top, where the value is its top value).
constexpr double kMinEdgeHeight = 1e-9;

using DVec4 = glm::dvec4;

// What a (sub)polygon is shaded with.
enum class Kind : uint8_t { Flat, Gouraud, Phong, Quadratic };

// Number of interpolated attributes per kind (before the perspective q).
constexpr int AttrCount(Kind k) {
    return k == Kind::Gouraud ? 3 : k == Kind::Phong ? 6 : 0;
}

struct ClipVertex {
    DVec4 c;                 // clip coordinates
    float a[kMaxAttr];       // attributes (not divided by w)
};

// A vertex after viewport mapping.
struct ScreenVertex {
    double x, y;             // pixels, y down
    float z;                 // window depth in [0, 1]
    float a[kMaxAttr];       // attributes; perspective-correct mode: a/w, and a[K] = q = 1/w
};

// One entry of a polygon's edge table (a non-horizontal edge), top end first.
struct Edge {
    double y_top, y_bot;     // y_top < y_bot (y down)
    double x_top, dxdy;      // x at y_top and its change per unit y
    float z_top, dzdy;
    float a_top[kMaxAttr];   // values at the upper end point
    float dady[kMaxAttr];    // [Eq 14-41] increments per scanline (y down: (I2 - I1)/(y2 - y1))
    int v_top, v_bot;        // end points, indices into the polygon's screen vertices
};

struct FastQuads;

// max(x, 0)^n per pixel, fast Phong's has_spec term (a Taylor form's specular, a split triangle's
// term): integer n (1 to 1024) by repeated squaring, as Phong's pixel shader raises its power (a
// few ulp from std::pow), other n by Bishop and Weimer's table (PowTable). Bases below min_base,
// whose power is below the smallest normal float, give 0 (no subnormal arithmetic, as in the
// pixel shader); for n = 1 (the terminator's clamp) min_base is 0: exactly max(x, 0).
struct SpecPower {
    int int_n = 0;
    float min_base = 0.0f;
    std::shared_ptr<const PowTable> table;  // non-integer n
    static SpecPower For(float n) {
        SpecPower p;
        p.int_n = IntegerExponent(n);
        if (p.int_n > 1) p.min_base = MinPowerBase(p.int_n);
        if (p.int_n == 0) p.table = PowTable::Shared(n);
        return p;
    }
    float operator()(float x) const {
        if (!(x > 0.0f)) return 0.0f;
        if (int_n > 0) return x < min_base ? 0.0f : PowInt(x, unsigned(int_n));
        return (*table)(x);
    }
};

struct RasterPolygon {
    int32_t id = -1, object = -1, face = -1;
    Kind kind = Kind::Flat;
    int attrs = 0;           // interpolated attributes incl. q
    uint32_t first_vertex = 0, vertex_count = 0;  // (indices into its set-up block's arrays)
    uint32_t first_edge = 0, edge_count = 0;
    int y_begin = 0, y_end = 0;  // scanlines [y_begin, y_end)
    double x_min = 0, x_max = 0;
    Color flat{0.0f};
    const Material* material = nullptr;
    int fast = -1;           // fast Phong: index into its set-up block's `fast` (-1: none)
    int fast_depth = 0;
    int info = -1;           // trace mode: index into its set-up block's `fast_info` (-1: not kept)
    bool wanted = false;     // the recorder wants this polygon (trace mode)
    // Where the scanner finds them, set when their block is done (their arrays stay where the
    // set-up made them, in its SetupChunk): the screen vertices, the edge table, and for fast
    // Phong the quadratics and (trace mode) the full set-up.
    const ScreenVertex* vertices = nullptr;
    const Edge* edges = nullptr;
    const FastQuads* quads = nullptr;
    const FastPhongTriangle* fast_info = nullptr;
};

// The bands (kBandRows rows each) that polygon p's scanlines touch: FirstBand(p) .. LastBand(p).
inline int FirstBand(const RasterPolygon& p) { return p.y_begin / kBandRows; }
inline int LastBand(const RasterPolygon& p) { return (p.y_end - 1) / kBandRows; }

// What a fast-Phong span needs of its triangle's set-up (FastPhongTriangle without the trace's
// FastPhongSetupInfo, which is kept only in trace mode: 416 bytes a triangle instead of 776).
struct FastQuads {
    Quadratic I[3];          // [Eq 14-48] per channel r, g, b
    bool has_spec = false;   // + spec_scale * (spec_base)^n per pixel
    Quadratic spec_base;
    Color spec_scale{0.0f};
    // Direct mode's copy: T0..T5 as floats, lanes r, g, b and the specular base, about (ox, oy)
    // (SetupFastPhong gives all four quadratics one origin).
    F4 T[6];
    double ox = 0.0, oy = 0.0;
    // Clamped at the terminator (FastPhongSetupInfo::clamped_light): the has_spec term is
    // spec_scale max(spec_base, 0), exponent 1 (FrameData::linear_power), not the material's n.
    bool clamped = false;
    explicit FastQuads(const FastPhongTriangle& t)
        : I{t.I[0], t.I[1], t.I[2]}, has_spec(t.has_spec), spec_base(t.spec_base), spec_scale(t.spec_scale),
          ox(t.I[0].ox), oy(t.I[0].oy), clamped(t.info.clamped_light >= 0) {
        for (int k = 0; k < 6; ++k)
            T[k] = F4{float(I[0].T[k]), float(I[1].T[k]), float(I[2].T[k]), has_spec ? float(spec_base.T[k]) : 0.0f};
    }
};

// Fast Phong's exact samples and guard checks by the Phong pixel shader's lanes (ExactSampler):
// the values Phong shading puts on the screen, sixteen at a time. get() is null when the material
// is not vectorizable (SetupFastPhong then calls Illuminate point by point).
struct LaneSampler final : ExactSampler {
    const PixelShader& shader;
    explicit LaneSampler(const PixelShader& s) : shader(s) {}
    const ExactSampler* get() const { return shader.vectorizable() ? this : nullptr; }
    void Shade(int count, const Vec3* N, const Vec3* P, Color* out) const override {
        constexpr int C = 32;  // SetupFastPhong's batches are smaller
        alignas(64) float attr[6][C], rgb[3][C];
        PixelShader::Input in;
        for (int k = 0; k < 6; ++k) in.attr[k] = attr[k];
        for (int k0 = 0; k0 < count; k0 += C) {
            const int n = std::min(C, count - k0);
            const int lanes = shader.RoundToLanes(n);
            for (int j = 0; j < lanes; ++j) {
                const int k = k0 + (j < n ? j : 0);  // idle lanes repeat the first point
                attr[0][j] = N[k].x; attr[1][j] = N[k].y; attr[2][j] = N[k].z;
                attr[3][j] = P[k].x; attr[4][j] = P[k].y; attr[5][j] = P[k].z;
            }
            shader.ShadeChunk(lanes, in, nullptr, nullptr, nullptr, rgb[0], rgb[1], rgb[2]);
            for (int j = 0; j < n; ++j) out[k0 + j] = Color(rgb[0][j], rgb[1][j], rgb[2][j]);
        }
    }
};

// Per-thread counters, summed at the end.
struct Counters {
    size_t pixels_shaded = 0, pixels_tested = 0;
    size_t culled = 0, outside = 0, clipped = 0, degenerate = 0;
    size_t fp_accept = 0, fp_subdivide = 0, fp_fallback = 0, fp_quads = 0, fp_small = 0, fp_unsplit = 0,
           fp_clamped = 0, fp_highlight = 0;
    void Add(const Counters& o) {
        pixels_shaded += o.pixels_shaded; pixels_tested += o.pixels_tested;
        culled += o.culled; outside += o.outside; clipped += o.clipped; degenerate += o.degenerate;
        fp_accept += o.fp_accept; fp_subdivide += o.fp_subdivide; fp_fallback += o.fp_fallback; fp_quads += o.fp_quads;
        fp_small += o.fp_small; fp_unsplit += o.fp_unsplit; fp_clamped += o.fp_clamped;
        fp_highlight += o.fp_highlight;
    }
};

// Polygons set up from one block of consecutive faces (kept in face order).
struct SetupChunk {
    std::vector<RasterPolygon> polygons;
    std::vector<ScreenVertex> vertices;
    std::vector<Edge> edges;
    std::vector<FastQuads> fast;
    // Trace mode: the full set-ups of the fast-Phong polygons the selection can reach
    // (RasterPolygon::info), the others' are not kept.
    std::vector<FastPhongTriangle> fast_info;
    std::vector<Event> events;     // trace mode: polygon-level events (culled, degenerate)
    Counters counters;
    // Filled when the block is done (by the thread that made it): per band, how many of its
    // polygons touch it; then, when the frame is gathered, where in each band's list its first
    // one goes, and where in FrameData::polygons.
    std::vector<uint32_t> band_count;
    std::vector<uint32_t> band_at;
    size_t first_polygon = 0;
};


// Everything a frame needs, shared read-only by the workers during scan conversion.
struct FrameData {
    const Scene* scene = nullptr;
    RenderOptions options;
    int width = 0, height = 0;
    bool perspective = false;      // perspective-correct interpolation
    bool incremental = false;      // SpanEval::Incremental
    DVec4 vp[4];                   // view-projection matrix columns (double)
    // Set up polygons, in global polygon order. They, their vertices, edges and fast-Phong
    // set-ups stay in the set-up blocks that made them (RasterPolygon::vertices ...), which the
    // frame keeps until it is done. (Both lists sized unwritten: the threads write every element,
    // block by block.)
    UninitVector<const RasterPolygon*> polygons;
    std::vector<UninitVector<uint32_t>> bands;  // per band: indices of polygons touching it
    std::vector<std::unique_ptr<PixelShader>> shaders;   // per object
    std::vector<SpecPower> spec_powers;  // per object, its material's n (fast Phong's has_spec term)
    SpecPower linear_power = SpecPower::For(1.0f);  // exponent 1 (fast Phong, clamped triangles)
    // Per object: first global polygon id, per-vertex clip coordinates and Gouraud intensities.
    // Sized unwritten: the vertex phase writes every element before any is read (zero-filling
    // them first was 7 us of serial work a bench-sphere 64 frame, 20 MB at 1024 slices).
    std::vector<int32_t> first_id;
    std::vector<UninitVector<DVec4>> clip;
    std::vector<UninitVector<uint8_t>> vertex_code;  // per vertex: VertexCode (raster/setup.h)
    std::vector<UninitVector<Color>> vertex_I;
    const Selection* selection = nullptr;  // trace mode
    bool avx512 = false;  // the span loops' sixteen-lane path (ProcessorHasAvx512)
};


}  // namespace shadelab::raster
