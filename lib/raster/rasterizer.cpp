// The instrumented scanline rasterizer (issue 3): flat, Gouraud, Phong and fast Phong shading.
//
// How a polygon becomes pixels, in the order of this file:
//  1. Transform   world -> clip by the camera (model = identity: meshes are in world space).
//  2. Clip        against the near plane in clip space (Sutherland-Hodgman); polygons wholly
//                 outside one frustum plane are rejected before any set-up.
//  3. Viewport    pixel (x, y) has its centre at (x + 0.5, y + 0.5); y = 0 is the top row.
//  4. Set-up      back-face culling, the per-vertex values (Gouraud: [Eq 14-37] normal and the
//                 illumination model at each vertex; Phong: normal and world position), and the
//                 polygon's edge table: its non-horizontal edges sorted by their top y.
//  5. Scan        scanline by scanline inside a band of rows: the active edge list gives the
//                 edge intersections x4, x5 and the edge values ([Eq 14-38] / [Eq 14-40], or
//                 stepped by [Eq 14-41]); spans between pairs of intersections (even-odd); in
//                 each span the values by [Eq 14-39]; z-buffer test in the same walk.
//
// Fill rule: a pixel centre is inside when x4 <= xc < x5 on a scanline whose centre yc has
// y_top <= yc < y_bot for both edges (top-left rule: samples on left and top edges belong to the
// polygon, samples on right and bottom edges do not). Every edge's x at a scanline is computed
// directly from its upper end point, so two polygons sharing an edge compute the same x: no
// cracks, no double hits.
//
// Bands are fixed blocks of kBandRows scanlines, whatever the thread count; incremental
// stepping restarts exactly at the top of each band, so the image is bit-identical for any
// number of threads. Recording is a template policy (trace/recorder.h): with NullRecorder every
// `if constexpr (Rec::kEnabled)` vanishes; with a TraceRecorder only the selected spans take the
// recording instantiation of the same span code.
#include "raster/rasterizer.h"


#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/worker_pool.h"
#include "raster/fast_phong.h"
#include "raster/lanes.h"
#include "raster/pixel_shader.h"
#include "shade/illumination.h"
#include "trace/recorder.h"

namespace shadelab {

namespace {

using namespace raster;

constexpr int kBandRows = 32;   // rows per band: the unit of work of one thread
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

struct RasterPolygon {
    int32_t id = -1, object = -1, face = -1;
    Kind kind = Kind::Flat;
    int attrs = 0;           // interpolated attributes incl. q
    uint32_t first_vertex = 0, vertex_count = 0;
    uint32_t first_edge = 0, edge_count = 0;
    int y_begin = 0, y_end = 0;  // scanlines [y_begin, y_end)
    double x_min = 0, x_max = 0;
    Color flat{0.0f};
    const Material* material = nullptr;
    int fast = -1;           // Quadratic: index into FrameData::fast
    int fast_depth = 0;
    bool wanted = false;     // the recorder wants this polygon (trace mode)
};

// What a fast-Phong span needs of its triangle's set-up (FastPhongTriangle without the trace's
// FastPhongSetupInfo, which is kept only in trace mode: 300 bytes a triangle instead of 2 KB).
struct FastQuads {
    Quadratic I[3];          // [Eq 14-48] per channel r, g, b
    bool has_spec = false;   // + spec_scale * (spec_base)^n per pixel
    Quadratic spec_base;
    Color spec_scale{0.0f};
    explicit FastQuads(const FastPhongTriangle& t)
        : I{t.I[0], t.I[1], t.I[2]}, has_spec(t.has_spec), spec_base(t.spec_base), spec_scale(t.spec_scale) {}
};

// Per-thread counters, summed at the end.
struct Counters {
    size_t pixels_shaded = 0, pixels_tested = 0;
    size_t culled = 0, outside = 0, clipped = 0, degenerate = 0;
    size_t fp_accept = 0, fp_subdivide = 0, fp_fallback = 0;
    void Add(const Counters& o) {
        pixels_shaded += o.pixels_shaded; pixels_tested += o.pixels_tested;
        culled += o.culled; outside += o.outside; clipped += o.clipped; degenerate += o.degenerate;
        fp_accept += o.fp_accept; fp_subdivide += o.fp_subdivide; fp_fallback += o.fp_fallback;
    }
};

// Polygons set up by one worker over a contiguous range of faces (kept in face order).
struct SetupChunk {
    std::vector<RasterPolygon> polygons;
    std::vector<ScreenVertex> vertices;
    std::vector<Edge> edges;
    std::vector<FastQuads> fast;
    std::vector<FastPhongTriangle> fast_info;  // trace mode: the full set-up, same indices
    std::vector<Event> events;     // trace mode: polygon-level events (culled, degenerate)
    Counters counters;
};


// Everything a frame needs, shared read-only by the workers during scan conversion.
struct FrameData {
    const Scene* scene = nullptr;
    RenderOptions options;
    int width = 0, height = 0;
    bool perspective = false;      // perspective-correct interpolation
    bool incremental = false;      // SpanEval::Incremental
    DVec4 vp[4];                   // view-projection matrix columns (double)
    // Set up polygons, in global polygon order.
    std::vector<RasterPolygon> polygons;
    std::vector<ScreenVertex> vertices;
    std::vector<Edge> edges;
    std::vector<FastQuads> fast;
    std::vector<FastPhongTriangle> fast_info;  // trace mode: the full set-up, same indices
    std::vector<std::vector<uint32_t>> bands;  // per band: indices of polygons touching it
    std::vector<std::unique_ptr<PixelShader>> shaders;   // per object
    std::vector<std::unique_ptr<PowTable>> pow_tables;   // per object (fast Phong specular)
    // Per object: first global polygon id, per-vertex clip coordinates and Gouraud intensities.
    std::vector<int32_t> first_id;
    std::vector<std::vector<DVec4>> clip;
    std::vector<std::vector<Color>> vertex_I;
    const Selection* selection = nullptr;  // trace mode
};

// ---------------------------------------------------------------------------------------------
// 1.-3. Transform, clip, viewport
// ---------------------------------------------------------------------------------------------

DVec4 Transform(const DVec4 m[4], const Vec3& p) {
    return m[0] * double(p.x) + m[1] * double(p.y) + m[2] * double(p.z) + m[3];
}

bool Finite(const DVec4& c) {
    return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
}

// Strict lexicographic order on clip coordinates: an edge's intersection with a plane is always
// computed from the same end point, so the polygons on both sides of it agree to the bit.
bool Before(const DVec4& a, const DVec4& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.w < b.w;
}

ClipVertex Intersect(const ClipVertex& p, const ClipVertex& q, int attrs) {
    const ClipVertex& a = Before(p.c, q.c) ? p : q;
    const ClipVertex& b = Before(p.c, q.c) ? q : p;
    const double da = a.c.z + a.c.w, db = b.c.z + b.c.w;  // distance to the near plane z = -w
    const double t = da / (da - db);
    ClipVertex r;
    r.c = a.c + t * (b.c - a.c);
    for (int k = 0; k < attrs; ++k) r.a[k] = float(a.a[k] + t * (double(b.a[k]) - a.a[k]));
    return r;
}

// Sutherland-Hodgman against the near plane z >= -w (OpenGL clip space). Returns true when
// the polygon was changed.
bool ClipNear(std::vector<ClipVertex>& poly, std::vector<ClipVertex>& scratch, int attrs) {
    bool any_out = false;
    for (const ClipVertex& v : poly)
        if (v.c.z + v.c.w < 0.0) { any_out = true; break; }
    if (!any_out) return false;
    scratch.clear();
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
        const ClipVertex& p = poly[i];
        const ClipVertex& q = poly[(i + 1) % n];
        const bool p_in = p.c.z + p.c.w >= 0.0, q_in = q.c.z + q.c.w >= 0.0;
        if (p_in) scratch.push_back(p);
        if (p_in != q_in) scratch.push_back(Intersect(p, q, attrs));
    }
    poly.swap(scratch);
    return true;
}

// Outcodes: a polygon with every vertex outside the same frustum plane is not drawn.
unsigned Outcode(const DVec4& c) {
    unsigned code = 0;
    if (c.x < -c.w) code |= 1;
    if (c.x > c.w) code |= 2;
    if (c.y < -c.w) code |= 4;
    if (c.y > c.w) code |= 8;
    if (c.z < -c.w) code |= 16;
    if (c.z > c.w) code |= 32;
    return code;
}

// ---------------------------------------------------------------------------------------------
// 4. Set-up
// ---------------------------------------------------------------------------------------------

// Screen polygon -> edge table, appended to `edges`, sorted by y_top. Returns the edge count.
uint32_t BuildEdgeTable(const ScreenVertex* v, int n, int attrs, std::vector<Edge>& edges) {
    const size_t first = edges.size();
    for (int i = 0; i < n; ++i) {
        int i1 = i, i2 = (i + 1) % n;
        if (v[i1].y == v[i2].y) continue;  // horizontal edge: y1 = y2, no scanline crosses it
        if (v[i1].y > v[i2].y) std::swap(i1, i2);  // i1 = upper end point (smaller y)
        const ScreenVertex& a = v[i1];
        const ScreenVertex& b = v[i2];
        Edge e;
        e.y_top = a.y;
        e.y_bot = b.y;
        e.x_top = a.x;
        const double dy = b.y - a.y;
        const bool tall = dy >= kMinEdgeHeight;
        e.dxdy = tall ? (b.x - a.x) / dy : 0.0;
        e.z_top = a.z;
        e.dzdy = tall ? float((double(b.z) - a.z) / dy) : 0.0f;
        for (int k = 0; k < attrs; ++k) {
            e.a_top[k] = a.a[k];
            // [Eq 14-41] the increment per scanline: (I2 - I1) / (y2 - y1), y down
            e.dady[k] = tall ? float((double(b.a[k]) - a.a[k]) / dy) : 0.0f;
        }
        for (int k = attrs; k < kMaxAttr; ++k) e.a_top[k] = e.dady[k] = 0.0f;
        e.v_top = i1;
        e.v_bot = i2;
        edges.push_back(e);
    }
    std::stable_sort(edges.begin() + first, edges.end(),
                     [](const Edge& p, const Edge& q) { return p.y_top < q.y_top; });
    return uint32_t(edges.size() - first);
}

Vec3 FaceNormal(const Mesh& mesh, size_t face) {
    if (face < mesh.face_normals.size()) return mesh.face_normals[face];
    const Vec3 n = NewellNormal(mesh, face);
    const float len = glm::length(n);
    return len > 0.0f ? n / len : Vec3(0.0f);
}

double SignedArea2(const ScreenVertex* v, int n) {  // shoelace, y down
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
        const ScreenVertex& a = v[i];
        const ScreenVertex& b = v[(i + 1) % n];
        s += a.x * b.y - b.x * a.y;
    }
    return s;
}

struct Setup {
    const FrameData& f;
    SetupChunk& out;
    std::vector<ClipVertex> poly, scratch;
    std::vector<ScreenVertex> screen;
    bool keep_info = false;  // trace mode: keep each fast-Phong triangle's full set-up
    template <class Rec>
    void Face(Rec& rec, size_t object, size_t face);
    void AddPolygon(const RasterPolygon& proto, const ScreenVertex* v, int n);
    void FastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                   int depth);
};

void Setup::AddPolygon(const RasterPolygon& proto, const ScreenVertex* v, int n) {
    RasterPolygon p = proto;
    p.first_vertex = uint32_t(out.vertices.size());
    p.vertex_count = uint32_t(n);
    out.vertices.insert(out.vertices.end(), v, v + n);
    p.first_edge = uint32_t(out.edges.size());
    p.edge_count = BuildEdgeTable(v, n, p.attrs, out.edges);
    double y0 = v[0].y, y1 = v[0].y;
    p.x_min = p.x_max = v[0].x;
    for (int i = 1; i < n; ++i) {
        y0 = std::min(y0, v[i].y); y1 = std::max(y1, v[i].y);
        p.x_min = std::min(p.x_min, v[i].x); p.x_max = std::max(p.x_max, v[i].x);
    }
    // Scanline y is covered when y_top <= y + 0.5 < y_bot.
    p.y_begin = int(std::clamp(std::ceil(y0 - 0.5), 0.0, double(f.height)));
    p.y_end = int(std::clamp(std::ceil(y1 - 0.5), 0.0, double(f.height)));
    if (p.y_begin >= p.y_end || p.x_max < -1.0 || p.x_min > f.width + 1.0) {
        out.vertices.resize(p.first_vertex);
        out.edges.resize(p.first_edge);
        return;  // covers no scanline centre of the image
    }
    out.polygons.push_back(p);
}

// Screen triangles smaller than this (pixels) skip fast Phong's set-up for exact Phong.
constexpr float kFastPhongMinArea = 48.0f;

// Fast Phong for one screen triangle: accept its quadratics, subdivide at edge midpoints, or
// fall back to exact Phong.
void Setup::FastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                      int depth) {
    const Scene& scene = *f.scene;
    // Skip the set-up where it cannot pay: fitting the quadratics and the guard's checks cost
    // about as much as exact Phong on kFastPhongMinArea pixels, so a smaller triangle is
    // shaded by exact Phong directly (counted as a fallback; the trace's note says why).
    const float area2 = std::fabs((tri[1].p.x - tri[0].p.x) * (tri[2].p.y - tri[0].p.y) -
                                  (tri[2].p.x - tri[0].p.x) * (tri[1].p.y - tri[0].p.y));
    if (depth == 0 && 0.5f * area2 < kFastPhongMinArea) {
        ++out.counters.fp_fallback;
        RasterPolygon p = proto;
        p.kind = Kind::Phong;
        p.attrs = 6;
        p.fast = -1;  // no set-up was made: nothing for the trace's guard panel
        AddPolygon(p, sv, 3);
        return;
    }
    FastPhongTriangle t = SetupFastPhong(tri, scene, *proto.material, f.options.fast_phong,
                                         f.options.fast_phong_tolerance, depth);
    if (t.decision == FastPhongDecision::Subdivide && depth < kFastPhongMaxDepth) {
        ++out.counters.fp_subdivide;
        // Midpoints in screen space; N and P linearly, exactly as Phong interpolates them.
        FastPhongVertex m[3];
        ScreenVertex ms[3];
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3;
            m[i].p = 0.5f * (tri[i].p + tri[j].p);
            m[i].N = 0.5f * (tri[i].N + tri[j].N);
            m[i].P = 0.5f * (tri[i].P + tri[j].P);
            ms[i].x = 0.5 * (sv[i].x + sv[j].x);
            ms[i].y = 0.5 * (sv[i].y + sv[j].y);
            ms[i].z = 0.5f * (sv[i].z + sv[j].z);
            for (int k = 0; k < kMaxAttr; ++k) ms[i].a[k] = 0.5f * (sv[i].a[k] + sv[j].a[k]);
        }
        const int sub[4][3] = {{0, -1, -3}, {-1, 1, -2}, {-3, -2, 2}, {-1, -2, -3}};
        for (const auto& s : sub) {
            FastPhongVertex ft[3];
            ScreenVertex st[3];
            for (int k = 0; k < 3; ++k) {
                const int c = s[k];
                ft[k] = c >= 0 ? tri[c] : m[-c - 1];
                st[k] = c >= 0 ? sv[c] : ms[-c - 1];
            }
            FastPhong(proto, ft, st, depth + 1);
        }
        return;
    }
    RasterPolygon p = proto;
    p.fast_depth = depth;
    if (t.decision == FastPhongDecision::Accept) {
        ++out.counters.fp_accept;
        p.kind = Kind::Quadratic;
        p.attrs = 0;
        p.fast = int(out.fast.size());
        out.fast.emplace_back(t);
        if (keep_info) out.fast_info.push_back(t);
    } else {
        ++out.counters.fp_fallback;
        p.kind = Kind::Phong;
        p.attrs = 6;
        if (f.options.shading == Shading::FastPhong && keep_info) {
            t.decision = FastPhongDecision::Fallback;
            p.fast = int(out.fast.size());   // kept for the trace's guard decision
            out.fast.emplace_back(t);
            out.fast_info.push_back(t);
        }
    }
    AddPolygon(p, sv, 3);
}

template <class Rec>
void Setup::Face(Rec& rec, size_t object, size_t face) {
    const Scene& scene = *f.scene;
    const Object& obj = scene.objects[object];
    const Mesh& mesh = obj.mesh;
    const uint32_t* idx = mesh.FaceBegin(face);
    const int n = int(mesh.FaceSize(face));
    const int32_t id = f.first_id[object] + int32_t(face);
    const Shading shading = f.options.shading;

    RasterPolygon proto;
    proto.id = id;
    proto.object = int32_t(object);
    proto.face = int32_t(face);
    proto.material = &obj.material;
    proto.kind = shading == Shading::Flat      ? Kind::Flat
                 : shading == Shading::Gouraud ? Kind::Gouraud
                                               : Kind::Phong;
    const int K = AttrCount(proto.kind);
    if constexpr (Rec::kEnabled) proto.wanted = rec.WantsPolygon(id);

    auto note = [&](const char* what) {  // trace: why a polygon was skipped
        if constexpr (Rec::kEnabled) {
            if (proto.wanted && f.selection && !f.selection->polygons.empty()) {
                Event e;
                e.kind = EventKind::PolygonEnd;
                e.polygon = id;
                e.label = "skipped";
                e.note = what;
                out.events.push_back(std::move(e));
            }
        }
    };

    if (n < 3 || n > kMaxPolygonVertices) { ++out.counters.degenerate; note("degenerate: fewer than 3 corners"); return; }

    // 1. Transform; reject polygons wholly outside one frustum plane.
    const std::vector<DVec4>& clip = f.clip[object];
    unsigned all_out = ~0u;
    bool finite = true;
    for (int i = 0; i < n; ++i) {
        const DVec4& c = clip[idx[i]];
        finite = finite && Finite(c) && IsFinite(mesh.normals.empty() ? Vec3(0.0f) : mesh.normals[idx[i]]);
        all_out &= Outcode(c);
    }
    if (!finite) { ++out.counters.degenerate; note("degenerate: non-finite vertex"); return; }
    if (all_out) { ++out.counters.outside; note("outside the view volume"); return; }

    // Per-vertex values: Gouraud intensity (computed once per mesh vertex), Phong N and P.
    poly.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
        ClipVertex& v = poly[size_t(i)];
        v.c = clip[idx[i]];
        if (proto.kind == Kind::Gouraud) {
            const Color& I = f.vertex_I[object][idx[i]];
            v.a[0] = I.r; v.a[1] = I.g; v.a[2] = I.b;
        } else if (proto.kind == Kind::Phong) {
            const Vec3 N = mesh.normals.empty() ? FaceNormal(mesh, face) : mesh.normals[idx[i]];
            const Vec3& P = mesh.positions[idx[i]];
            v.a[0] = N.x; v.a[1] = N.y; v.a[2] = N.z;
            v.a[3] = P.x; v.a[4] = P.y; v.a[5] = P.z;
        }
    }

    // 2. Near-plane clipping.
    if (ClipNear(poly, scratch, K)) {
        ++out.counters.clipped;
        if (poly.size() < 3) { ++out.counters.outside; note("clipped away by the near plane"); return; }
    }

    // 3. Viewport mapping (and q = 1/w for perspective-correct interpolation).
    const int m = int(poly.size());
    const int attrs = K + (f.perspective && K > 0 ? 1 : 0);
    proto.attrs = attrs;
    screen.resize(size_t(m));
    for (int i = 0; i < m; ++i) {
        const ClipVertex& c = poly[size_t(i)];
        ScreenVertex& s = screen[size_t(i)];
        const double q = 1.0 / c.c.w;
        s.x = (c.c.x * q * 0.5 + 0.5) * f.width;
        s.y = (0.5 - c.c.y * q * 0.5) * f.height;   // y = 0 at the top row
        s.z = float(c.c.z * q * 0.5 + 0.5);
        for (int k = 0; k < kMaxAttr; ++k) s.a[k] = 0.0f;
        for (int k = 0; k < K; ++k) s.a[k] = f.perspective ? float(c.a[k] * q) : c.a[k];
        if (attrs > K) s.a[K] = float(q);
    }

    // 4. Degenerate and back-facing polygons.
    const double area2 = SignedArea2(screen.data(), m);
    if (!std::isfinite(area2) || area2 == 0.0) { ++out.counters.degenerate; note("degenerate: zero area"); return; }
    const bool cull = f.options.cull_backfaces.value_or(obj.closed);
    if (cull && area2 > 0.0) { ++out.counters.culled; note("culled: back face"); return; }  // CCW (front) is negative with y down

    if (proto.kind == Kind::Flat) {
        // One intensity per polygon: the model at the centroid with the face normal.
        Vec3 centroid(0.0f);
        for (int i = 0; i < n; ++i) centroid += mesh.positions[idx[i]];
        centroid /= float(n);
        const Vec3 N = FaceNormal(mesh, face);
        proto.flat = Illuminate(scene, obj.material, centroid, N, scene.camera.ToEye(centroid));
    }

    if (shading == Shading::FastPhong && 0.5 * std::fabs(area2) < kFastPhongMinArea * (m - 2)) {
        // Too small for fast Phong's set-up to pay (see kFastPhongMinArea): exact Phong on the
        // whole polygon, its triangles counted as fallbacks.
        out.counters.fp_fallback += size_t(m - 2);
        proto.kind = Kind::Phong;
        proto.attrs = 6;
        proto.fast = -1;
        AddPolygon(proto, screen.data(), m);
        return;
    }
    if (shading == Shading::FastPhong) {
        // Fan-triangulate; each triangle gets its quadratics (screen-space N and P).
        for (int i = 1; i + 1 < m; ++i) {
            const int c[3] = {0, i, i + 1};
            FastPhongVertex tri[3];
            ScreenVertex sv[3];
            for (int k = 0; k < 3; ++k) {
                const ScreenVertex& s = screen[size_t(c[k])];
                const ClipVertex& cv = poly[size_t(c[k])];
                tri[k].p = Vec2(float(s.x), float(s.y));
                tri[k].N = Vec3(cv.a[0], cv.a[1], cv.a[2]);
                tri[k].P = Vec3(cv.a[3], cv.a[4], cv.a[5]);
                sv[k] = s;
            }
            if (SignedArea2(sv, 3) == 0.0) continue;  // a zero-area fan triangle covers nothing
            FastPhong(proto, tri, sv, 0);
        }
        return;
    }
    AddPolygon(proto, screen.data(), m);
}

// ---------------------------------------------------------------------------------------------
// 5. Scan conversion
// ---------------------------------------------------------------------------------------------

// One span, ready for the pixel loop: values at the first pixel centre and per-pixel steps.
struct Span {
    int y = 0, x_begin = 0, x_end = 0;  // pixels [x_begin, x_end)
    double x4 = 0, x5 = 0;              // edge intersections
    float z4 = 0, z5 = 0, dzdx = 0, z0 = 0;
    float a4[kMaxAttr], a5[kMaxAttr];   // values at x4 and x5
    float dadx[kMaxAttr];               // increments along x
    float a0[kMaxAttr];                 // values at the first pixel centre
};

struct ActiveEdge {
    const Edge* e;
    int index;       // within the polygon's edge table
    double x;        // intersection with the current scanline
    float a[kMaxAttr];  // values at the intersection (direct, or stepped by Eq 14-41)
    float z;
};

constexpr int kMaxSorted = 64;  // active edges sorted through an index array
// Left-to-right order of intersections; on a tie the edge leaning left below comes first.
inline bool Less(const ActiveEdge& a, const ActiveEdge& b) {
    return a.x < b.x || (a.x == b.x && a.e->dxdy < b.e->dxdy);
}

// ceil(v) clamped to [0, hi] (std::ceil is a library call on baseline x86-64, which has no
// rounding instruction; this is the same value).
inline int CeilClamped(double v, int hi) {
    if (!(v > 0.0)) return 0;
    if (v >= double(hi)) return hi;
    const int c = int(v);  // 0 < v < hi: truncation is floor
    return c + (double(c) < v ? 1 : 0);
}

// A band worker's view of the framebuffer.
struct Target {
    Color* color;
    float* depth;
    int32_t* polygon;
    int width;
};

Vec3 Normalized(Vec3 N) {
    const float len2 = glm::dot(N, N);
    return len2 > 0.0f ? N * (1.0f / std::sqrt(len2)) : N;  // a zero normal stays zero (no NaN)
}

// An operand list with room for the `more` operands pushed after it (one allocation per event).
std::vector<Operand> Ops(std::initializer_list<Operand> list, size_t more = 0) {
    std::vector<Operand> v;
    v.reserve(list.size() + more);
    v.insert(v.end(), list);
    return v;
}

// The z-buffer test and the writes for the four pixels x .. x + 3 of a row: where the lane is
// `inside` the span and z is nearer than what is there, the depth, the polygon id and the colour
// (lanes r, g, b). Lanes outside the span are read and written back unchanged, so the four
// pixels must lie in the row (x + 4 <= width: the row belongs to this thread's band). Returns
// the mask of pixels written (lanes -1).
inline I4 DepthTestAndWrite4(float* drow, int32_t* prow, Color* crow, int x, I4 inside, F4 z, I4 ids,
                             F4 r, F4 g, F4 b) {
    const F4 zbuf = Load(drow + x);
    const I4 pass = (z < zbuf) & inside;  // z-buffer: nearer than what is there
    Store(drow + x, Select(pass, z, zbuf));
    StoreI(prow + x, SelectI(pass, ids, LoadI(prow + x)));
    if (crow) StoreColors4(crow + x, r, g, b, pass);  // null: flat (ResolveBand)
    return pass;
}

inline I4 LaneIndex(int i) { return I4{i, i + 1, i + 2, i + 3}; }
inline I4 SplatI(int v) { return I4{v, v, v, v}; }
// How many of a span's n pixels from x the four-lane loop takes: all of them when the last
// group of four stays in the row, else the whole groups (the scalar loop does the rest).
inline int VectorPixels(int x, int n, int width) { return x + ((n + 3) & ~3) <= width ? n : n & ~3; }

inline size_t CountLanes(I4 passed) {  // `passed` holds minus the number of writes per lane
    return size_t(-(passed[0] + passed[1] + passed[2] + passed[3]));
}

template <class Rec>
struct Scanner {
    const FrameData& f;
    Target t;
    Counters& counters;
    Rec& rec;

    // ----- the pixel loop of one span --------------------------------------------------------
    // Record = false is the fast path; Record = true is the same code emitting Pixel events.
    template <Kind K, bool Persp, bool Incr, bool Record>
    void ShadeSpan(const RasterPolygon& p, const Span& s) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        const int y = s.y;
        Color* crow = t.color + size_t(y) * t.width;
        float* drow = t.depth + size_t(y) * t.width;
        int32_t* prow = t.polygon + size_t(y) * t.width;
        const int n = s.x_end - s.x_begin;
        const int x0 = s.x_begin;
        const int32_t id = p.id;
        size_t shaded = 0;

        if (f.options.coverage_count) {  // watertightness test: count every covered sample
            for (int i = 0; i < n; ++i) crow[x0 + i].r += 1.0f;
            counters.pixels_tested += size_t(n);
            counters.pixels_shaded += size_t(n);
            return;
        }

        [[maybe_unused]] float inc[kMaxAttr];  // Incremental: running values
        if constexpr (Incr) for (int k = 0; k < NA; ++k) inc[k] = s.a0[k];

        [[maybe_unused]] const PixelShader* shader = nullptr;
        if constexpr (K == Kind::Phong) shader = f.shaders[size_t(p.object)].get();

        if constexpr (K == Kind::Quadratic) {
            // Fast Phong: each channel's quadratic (Eq 14-48) by forward differences along the
            // span, restarted exactly from the quadratic at the span's first pixel centre.
            const FastQuads& ft = f.fast[size_t(p.fast)];
            const double yc = y + 0.5, xc = x0 + 0.5;
            float fr = 0, dr = 0, fg = 0, dg = 0, fb = 0, db = 0, fs = 0, ds = 0;
            const float ddr = float(2.0 * ft.I[0].T[5]), ddg = float(2.0 * ft.I[1].T[5]),
                        ddb = float(2.0 * ft.I[2].T[5]), dds = float(2.0 * ft.spec_base.T[5]);
            if (Incr || ft.has_spec) {
                ForwardDiff r = SpanStart(ft.I[0], xc, yc), g = SpanStart(ft.I[1], xc, yc),
                            b = SpanStart(ft.I[2], xc, yc);
                fr = float(r.f); dr = float(r.d); fg = float(g.f); dg = float(g.d);
                fb = float(b.f); db = float(b.d);
                if (ft.has_spec) {
                    ForwardDiff sp = SpanStart(ft.spec_base, xc, yc);
                    fs = float(sp.f); ds = float(sp.d);
                }
            }
            if constexpr (!Incr) {
                if (!ft.has_spec) {
                    // Direct mode: the same quadratic as a polynomial in the pixel index i,
                    // q(x0 + i, y) = a + i (b + i c) with a = q(x0, y), b = T2 + T4 dy + 2 T5 dx0,
                    // c = T5: no loop-carried additions (Incremental mode below keeps the
                    // lecture's two additions per pixel).
                    float A[3], Bc[3], Cc[3];
                    for (int c = 0; c < 3; ++c) {
                        const Quadratic& q = ft.I[c];
                        const double dx0 = xc - q.ox, dy = yc - q.oy;
                        A[c] = float(q(xc, yc));
                        Bc[c] = float(q.T[2] + q.T[4] * dy + 2.0 * q.T[5] * dx0);
                        Cc[c] = float(q.T[5]);
                    }
                    int i = 0;
                    if constexpr (!Record) {  // four pixels at a time, the same arithmetic per lane
                        const I4 ids = I4{id, id, id, id};
                        I4 passed = I4{0, 0, 0, 0};
                        F4 fi = F4{0.0f, 1.0f, 2.0f, 3.0f};
                        for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, fi += Splat(4.0f)) {
                            const F4 z = Splat(s.z0) + fi * Splat(s.dzdx);
                            F4 c[3];
                            for (int k = 0; k < 3; ++k)  // [Eq 14-48] along the span
                                c[k] = Splat(A[k]) + fi * (Splat(Bc[k]) + fi * Splat(Cc[k]));
                            passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, LaneIndex(i) < SplatI(n), z,
                                                         ids, c[0], c[1], c[2]);
                        }
                        shaded += CountLanes(passed);
                    }
                    for (; i < n; ++i) {
                        const float fi = float(i);
                        const float z = s.z0 + fi * s.dzdx;
                        const float zbuf = drow[x0 + i];
                        const bool pass = z < zbuf;
                        // [Eq 14-48] along the span
                        const Color c(A[0] + fi * (Bc[0] + fi * Cc[0]), A[1] + fi * (Bc[1] + fi * Cc[1]),
                                      A[2] + fi * (Bc[2] + fi * Cc[2]));
                        if (pass) {
                            drow[x0 + i] = z;
                            crow[x0 + i] = c;
                            prow[x0 + i] = id;
                            ++shaded;
                        }
                        if constexpr (Record) {
                            const int x = x0 + i;
                            if (rec.WantsPixel(x, y)) {
                                Event e;
                                e.kind = EventKind::FastPhongStep;
                                e.eq = Eq::Eq14_48;
                                e.polygon = id; e.x = x; e.y = y;
                                e.label = "I";
                                // The forward-difference state this pixel would have (f, delta, 2T5),
                                // then the polynomial's coefficients actually used.
                                const Vec3 delta(Bc[0] + Cc[0] * (2.0f * fi + 1.0f), Bc[1] + Cc[1] * (2.0f * fi + 1.0f),
                                                 Bc[2] + Cc[2] * (2.0f * fi + 1.0f));
                                e.operands = Ops({{"i", double(i)}, {"f", c}, {"delta", delta},
                                                  {"2T5", Vec3(2.0f * Cc[0], 2.0f * Cc[1], 2.0f * Cc[2])},
                                                  {"a", Vec3(A[0], A[1], A[2])},
                                                  {"b", Vec3(Bc[0], Bc[1], Bc[2])}, {"c", Vec3(Cc[0], Cc[1], Cc[2])},
                                                  {"xp", x + 0.5}, {"yp", yc}, {"z", double(z)},
                                                  {"zbuffer", double(zbuf)}, {"colour", c}});
                                e.result = c;
                                e.has_direct = true;
                                e.direct = f.fast_info[size_t(p.fast)].Evaluate(x + 0.5, yc);
                                e.note = pass ? "depth test passed" : "depth test failed";
                                rec.Add(std::move(e));
                            }
                        }
                    }
                    counters.pixels_tested += size_t(n);
                    counters.pixels_shaded += shaded;
                    return;
                }
            }
            const PowTable* pow_table = f.pow_tables[size_t(p.object)].get();
            const Color sc = ft.spec_scale;
            for (int i = 0; i < n; ++i) {
                const float z = s.z0 + float(i) * s.dzdx;
                const bool pass = z < drow[x0 + i];
                Color c(fr, fg, fb);
                if (ft.has_spec) c += sc * (*pow_table)(fs);
                if (pass) {
                    drow[x0 + i] = z;
                    crow[x0 + i] = c;
                    prow[x0 + i] = id;
                    ++shaded;
                }
                if constexpr (Record) {
                    if (rec.WantsPixel(x0 + i, y)) {
                        Event e;
                        e.kind = EventKind::FastPhongStep;
                        e.eq = Eq::Eq14_48;
                        e.polygon = id; e.x = x0 + i; e.y = y;
                        e.label = "I";
                        e.operands = Ops({{"i", double(i)}, {"f", Vec3(fr, fg, fb)}, {"delta", Vec3(dr, dg, db)},
                                      {"2T5", Vec3(ddr, ddg, ddb)}, {"xp", x0 + i + 0.5}, {"yp", yc}}, 1);
                        if (ft.has_spec) e.operands.push_back({"spec_base", double(fs)});
                        e.result = c;
                        e.has_direct = true;
                        e.direct = f.fast_info[size_t(p.fast)].Evaluate(x0 + i + 0.5, yc);
                        e.note = pass ? "depth test passed" : "depth test failed";
                        rec.Add(std::move(e));
                        Event px;
                        px.kind = EventKind::Pixel;
                        px.eq = Eq::DepthTest;
                        px.polygon = id; px.x = x0 + i; px.y = y;
                        px.label = "pixel";
                        px.operands = Ops({{"z", double(z)}, {"zbuffer", double(pass ? 1.0f : drow[x0 + i])},
                                       {"colour", c}});
                        px.result = c;
                        px.note = pass ? "depth test passed" : "depth test failed";
                        rec.Add(std::move(px));
                    }
                }
                fr += dr; dr += ddr;  // [Eq 14-48] forward differences: two additions
                fg += dg; dg += ddg;
                fb += db; db += ddb;
                fs += ds; ds += dds;
            }
            counters.pixels_tested += size_t(n);
            counters.pixels_shaded += shaded;
            return;
        }

        if constexpr (K == Kind::Phong) {
            if (shader->vectorizable()) {
                // Phong, kChunk pixels at a time: interpolate N and P ([Eq 14-39] for each
                // component), renormalize N, the illumination model per pixel; then the depth
                // test and the writes.
                constexpr int C = PixelShader::kChunk;
                // The plain screen-space direct span: the shader interpolates N and P itself.
                constexpr bool kFromSpan = !Record && !Incr && !Persp;
                for (int i0 = 0; i0 < n; i0 += C) {
                    const int m = std::min(C, n - i0);
                    const int lanes = (m + PixelShader::kLanes - 1) & ~(PixelShader::kLanes - 1);  // whole groups
                    float raw[kMaxAttr][C], z[C];
                    [[maybe_unused]] float divided[Persp ? 6 : 1][C];  // perspective: raw / q
                    float (*a)[C] = Persp ? divided : raw;  // the N and P the shader gets
                    if constexpr (Incr) {
                        for (int k = 0; k < NA; ++k) {
                            float v = inc[k];
                            for (int j = 0; j < lanes; ++j) { raw[k][j] = v; v += s.dadx[k]; }  // I += dI/dx
                            inc[k] = m < lanes ? raw[k][m] : v;
                        }
                    }
                    for (int j = 0; j < lanes; j += 4) {
                        const F4 idx = F4{float(i0 + j), float(i0 + j + 1), float(i0 + j + 2), float(i0 + j + 3)};
                        Store(z + j, Splat(s.z0) + idx * Splat(s.dzdx));  // depth: linear in screen space
                        if constexpr (!Incr && !kFromSpan)
                            for (int k = 0; k < NA; ++k)  // [Eq 14-39] I0 + i dI/dx, I0 at the first centre
                                Store(raw[k] + j, Splat(s.a0[k]) + idx * Splat(s.dadx[k]));
                        if constexpr (Persp) {
                            const F4 w = Splat(1.0f) / Load(raw[NA - 1] + j);  // (a/w) / (1/w)
                            for (int k = 0; k < 6; ++k) Store(a[k] + j, Load(raw[k] + j) * w);
                        }
                    }
                    float Nu[3][C], col[3][C];
                    PixelShader::Input in;
                    if constexpr (kFromSpan) {
                        in.a0 = s.a0;
                        in.dadx = s.dadx;
                        in.i0 = i0;
                    } else {
                        for (int k = 0; k < 6; ++k) in.attr[k] = a[k];
                    }
                    shader->ShadeChunk(lanes, in, Nu[0], Nu[1], Nu[2], col[0], col[1], col[2]);
                    int j = 0;
                    if constexpr (!Record) {  // the depth test and the writes, four pixels at a time
                        const I4 ids = I4{id, id, id, id};
                        I4 passed = I4{0, 0, 0, 0};
                        for (const int mv = VectorPixels(x0 + i0, m, t.width); j < mv; j += 4)
                            passed += DepthTestAndWrite4(drow, prow, crow, x0 + i0 + j, LaneIndex(j) < SplatI(m),
                                                         Load(z + j), ids, Load(col[0] + j), Load(col[1] + j),
                                                         Load(col[2] + j));
                        shaded += CountLanes(passed);
                    }
                    for (; j < m; ++j) {
                        const int x = x0 + i0 + j;
                        const float zbuf = drow[x];
                        const bool pass = z[j] < zbuf;  // z-buffer
                        const Color c(col[0][j], col[1][j], col[2][j]);
                        if (pass) {
                            drow[x] = z[j];
                            crow[x] = c;
                            prow[x] = id;
                            ++shaded;
                        }
                        if constexpr (Record) {
                            if (rec.WantsPixel(x, y)) {
                                float rv[kMaxAttr], av[kMaxAttr];
                                for (int k = 0; k < NA; ++k) rv[k] = raw[k][j];
                                for (int k = 0; k < 6; ++k) av[k] = a[k][j];
                                RecordPixel<K, Persp>(p, s, i0 + j, rv, av, Vec3(Nu[0][j], Nu[1][j], Nu[2][j]), c,
                                                      z[j], zbuf, pass);
                            }
                        }
                    }
                }
                counters.pixels_tested += size_t(n);
                counters.pixels_shaded += shaded;
                return;
            }
        }

        int i = 0;
        if constexpr ((K == Kind::Flat || K == Kind::Gouraud) && !Incr && !Record) {
            // Four pixels at a time: the same arithmetic as the loop below, lane by lane (so the
            // same bits), with the depth test as a mask; the last group masks the lanes past the
            // span's end, unless it would run past the row's end (then the loop below takes the
            // last n % 4 pixels).
            const I4 ids = I4{id, id, id, id};
            F4 fi = F4{0.0f, 1.0f, 2.0f, 3.0f};
            I4 passed = I4{0, 0, 0, 0};
            for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, fi += Splat(4.0f)) {
                const I4 inside = LaneIndex(i) < SplatI(n);
                const F4 z = Splat(s.z0) + fi * Splat(s.dzdx);  // depth: linear in screen space
                if constexpr (K == Kind::Gouraud) {
                    F4 a[NA];
                    for (int k = 0; k < NA; ++k) a[k] = Splat(s.a0[k]) + fi * Splat(s.dadx[k]);  // [Eq 14-39]
                    if constexpr (Persp) {
                        const F4 w = Splat(1.0f) / a[NA - 1];  // perspective-correct: (a/w) / (1/w)
                        for (int k = 0; k < NA - 1; ++k) a[k] *= w;
                    }
                    passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, inside, z, ids, a[0], a[1], a[2]);
                } else {  // flat: depth and polygon id only, the colour comes from ResolveBand
                    passed += DepthTestAndWrite4(drow, prow, nullptr, x0 + i, inside, z, ids, F4{}, F4{}, F4{});
                }
            }
            shaded += CountLanes(passed);
        }
        for (; i < n; ++i) {
            const float fi = float(i);
            const float z = s.z0 + fi * s.dzdx;  // depth: linear in screen space
            [[maybe_unused]] const float zbuf = drow[x0 + i];
            const bool pass = z < drow[x0 + i];  // z-buffer: nearer than what is there
            float raw[kMaxAttr], a[kMaxAttr];
            for (int k = 0; k < NA; ++k) {
                if constexpr (Incr) raw[k] = inc[k];
                else raw[k] = s.a0[k] + fi * s.dadx[k];  // [Eq 14-39] I4 + (xp - x4) dI/dx
                a[k] = raw[k];
            }
            if constexpr (Persp) {
                if constexpr (NA > 0) {
                    const float w = 1.0f / a[NA - 1];  // perspective-correct: (a/w) / (1/w)
                    for (int k = 0; k < NA - 1; ++k) a[k] *= w;
                }
            }
            Color c = p.flat;
            Vec3 N(0.0f);
            if constexpr (K == Kind::Gouraud) c = Color(a[0], a[1], a[2]);
            if constexpr (K == Kind::Phong) {
                if (pass || Record) {
                    N = Normalized(Vec3(a[0], a[1], a[2]));  // renormalized interpolated normal
                    c = (*shader)(Vec3(a[3], a[4], a[5]), N);  // the illumination model per pixel
                }
            }
            if (pass) {
                drow[x0 + i] = z;
                if constexpr (K != Kind::Flat) crow[x0 + i] = c;  // flat: ResolveBand writes it
                prow[x0 + i] = id;
                ++shaded;
            }
            if constexpr (Record) {
                if (rec.WantsPixel(x0 + i, y)) RecordPixel<K, Persp>(p, s, i, raw, a, N, c, z, zbuf, pass);
            }
            if constexpr (Incr)
                for (int k = 0; k < NA; ++k) inc[k] += s.dadx[k];  // [Eq 14-41] along x: I += dI/dx
        }
        counters.pixels_tested += size_t(n);
        counters.pixels_shaded += shaded;
    }

    template <Kind K, bool Persp>
    void RecordPixel(const RasterPolygon& p, const Span& s, int i, const float* raw, const float* a, const Vec3& N,
                     const Color& c, float z, float zbuf, bool pass) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        const int x = s.x_begin + i;
        const double xp = x + 0.5;
        Event e;
        e.kind = EventKind::Pixel;
        e.eq = K == Kind::Gouraud ? Eq::Eq14_39 : K == Kind::Phong ? Eq::Eq14_39 : Eq::DepthTest;
        e.polygon = p.id;
        e.x = x;
        e.y = s.y;
        e.label = K == Kind::Gouraud ? "Ip" : K == Kind::Phong ? "Np" : "pixel";
        e.operands = Ops({{"xp", xp}, {"x4", s.x4}, {"x5", s.x5}}, 17);
        auto vec = [](const float* v, int o) { return Vec3(v[o], v[o + 1], v[o + 2]); };
        // The interpolated (before any perspective division) and Eq 14-39 as written.
        auto lerp39 = [&](int o) {
            const double w = s.x5 - s.x4;
            DVec3 a4(s.a4[o], s.a4[o + 1], s.a4[o + 2]), a5(s.a5[o], s.a5[o + 1], s.a5[o + 2]);
            if (!(w >= kMinSpanWidth)) return a4;
            return (s.x5 - xp) / w * a4 + (xp - s.x4) / w * a5;  // [Eq 14-39]
        };
        e.operands.push_back({"i", double(i)});
        e.operands.push_back({"t0", double((s.x_begin + 0.5) - s.x4)});
        if constexpr (K == Kind::Gouraud) {
            e.operands.push_back({"I4", vec(s.a4, 0)});
            e.operands.push_back({"I5", vec(s.a5, 0)});
            e.operands.push_back({"dIdx", vec(s.dadx, 0)});
            e.operands.push_back({"I0", vec(s.a0, 0)});
            e.result = vec(raw, 0);
            e.has_direct = true;
            e.direct = lerp39(0);
        } else if constexpr (K == Kind::Phong) {
            e.operands.push_back({"N4", vec(s.a4, 0)});
            e.operands.push_back({"N5", vec(s.a5, 0)});
            e.operands.push_back({"dNdx", vec(s.dadx, 0)});
            e.operands.push_back({"N0", vec(s.a0, 0)});
            e.operands.push_back({"P4", vec(s.a4, 3)});
            e.operands.push_back({"P5", vec(s.a5, 3)});
            e.operands.push_back({"P", vec(a, 3)});
            e.operands.push_back({"N_unit", N});
            e.result = vec(raw, 0);
            e.has_direct = true;
            e.direct = lerp39(0);
        } else {
            e.result = c;
        }
        if constexpr (Persp) {
            if constexpr (NA > 0) {
                e.operands.push_back({"q", double(raw[NA - 1])});
                e.operands.push_back({"value", vec(a, 0)});
            }
        }
        e.operands.push_back({"z", double(z)});
        e.operands.push_back({"zbuffer", double(zbuf)});
        e.operands.push_back({"colour", c});
        e.note = pass ? "depth test passed" : "depth test failed";
        rec.Add(std::move(e));
    }

    // ----- span set-up -------------------------------------------------------------------------
    template <Kind K, bool Persp, bool Incr>
    void DoSpan(const RasterPolygon& p, int y, const ActiveEdge& L, const ActiveEdge& R, bool record) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        Span s;
        s.y = y;
        s.x4 = L.x;
        s.x5 = R.x;
        // Samples x + 0.5 in [x4, x5): the left edge's samples are in, the right edge's out.
        s.x_begin = CeilClamped(s.x4 - 0.5, t.width);
        s.x_end = CeilClamped(s.x5 - 0.5, t.width);
        if (s.x_begin >= s.x_end) return;
        const double width = s.x5 - s.x4;
        const double inv = width >= kMinSpanWidth ? 1.0 / width : 0.0;
        const float t0 = float((s.x_begin + 0.5) - s.x4);  // first pixel centre, relative to x4
        s.z4 = L.z;
        s.z5 = R.z;
        s.dzdx = float((double(R.z) - L.z) * inv);
        s.z0 = s.z4 + t0 * s.dzdx;
        for (int k = 0; k < NA; ++k) {
            s.a4[k] = L.a[k];
            s.a5[k] = R.a[k];
            s.dadx[k] = float((double(R.a[k]) - L.a[k]) * inv);  // (I5 - I4) / (x5 - x4)
            s.a0[k] = s.a4[k] + t0 * s.dadx[k];  // [Eq 14-39] at the first pixel centre
        }
        if constexpr (Rec::kEnabled) {
            if (record) {
                RecordSpanSetup<K, Persp>(p, s);
                ShadeSpan<K, Persp, Incr, true>(p, s);
                return;
            }
        }
        ShadeSpan<K, Persp, Incr, false>(p, s);
    }

    template <Kind K, bool Persp>
    void RecordSpanSetup(const RasterPolygon& p, const Span& s) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        Event e;
        e.kind = EventKind::SpanSetup;
        e.eq = K == Kind::Gouraud || K == Kind::Phong ? Eq::Eq14_39 : Eq::None;
        e.polygon = p.id;
        e.y = s.y;
        e.x = s.x_begin;
        e.operands = Ops({{"y", s.y + 0.5}, {"x4", s.x4}, {"x5", s.x5},
                      {"x_begin", double(s.x_begin)}, {"x_end", double(s.x_end)},
                      {"z4", double(s.z4)}, {"z5", double(s.z5)}, {"dzdx", double(s.dzdx)}}, 9);
        auto vec = [](const float* v, int o) { return Vec3(v[o], v[o + 1], v[o + 2]); };
        if constexpr (K == Kind::Gouraud) {
            e.label = "dIdx";
            e.operands.push_back({"I4", vec(s.a4, 0)});
            e.operands.push_back({"I5", vec(s.a5, 0)});
            e.operands.push_back({"I0", vec(s.a0, 0)});
            e.result = vec(s.dadx, 0);  // (I5 - I4) / (x5 - x4)
        } else if constexpr (K == Kind::Phong) {
            e.label = "dNdx";
            e.operands.push_back({"N4", vec(s.a4, 0)});
            e.operands.push_back({"N5", vec(s.a5, 0)});
            e.operands.push_back({"P4", vec(s.a4, 3)});
            e.operands.push_back({"P5", vec(s.a5, 3)});
            e.operands.push_back({"dPdx", vec(s.dadx, 3)});
            e.operands.push_back({"N0", vec(s.a0, 0)});
            e.result = vec(s.dadx, 0);
        } else {
            e.label = "span";
            e.result = double(s.x_end - s.x_begin);
        }
        if constexpr (Persp && NA > 0) {
            e.operands.push_back({"q4", double(s.a4[NA - 1])});
            e.operands.push_back({"q5", double(s.a5[NA - 1])});
            e.operands.push_back({"dqdx", double(s.dadx[NA - 1])});
            e.note = "perspective-correct: values are a/w, q = 1/w";
        }
        rec.Add(std::move(e));
    }

    void RecordEdgeStep(const RasterPolygon& p, const ActiveEdge& ae, int y, int attrs, bool left,
                        bool incr) {
        const Edge& e = *ae.e;
        const ScreenVertex* v = &f.vertices[p.first_vertex];
        const ScreenVertex& v1 = v[e.v_top];
        const ScreenVertex& v2 = v[e.v_bot];
        const double y4 = y + 0.5;
        // x of the intersection (always direct).
        Event ex;
        ex.kind = EventKind::EdgeStep;
        ex.eq = Eq::None;
        ex.polygon = p.id; ex.edge = ae.index; ex.y = y;
        ex.label = left ? "x4" : "x5";
        ex.operands = Ops({{"y4", y4}, {"x1", v1.x}, {"y1", v1.y}, {"x2", v2.x}, {"y2", v2.y}});
        ex.result = ae.x;
        ex.has_direct = true;
        ex.direct = v1.x + (y4 - v1.y) * (v2.x - v1.x) / (v2.y - v1.y);
        ex.note = "x = x1 + (y4 - y1)(x2 - x1)/(y2 - y1)";
        rec.Add(std::move(ex));
        if (attrs == 0 || p.kind == Kind::Quadratic) return;
        auto lerp = [&](int o) {  // [Eq 14-38] / [Eq 14-40] / [Eq 14-42] as written
            DVec3 a1(v1.a[o], v1.a[o + 1], v1.a[o + 2]), a2(v2.a[o], v2.a[o + 1], v2.a[o + 2]);
            return (y4 - v2.y) / (v1.y - v2.y) * a1 + (v1.y - y4) / (v1.y - v2.y) * a2;
        };
        auto vec = [](const float* a, int o) { return Vec3(a[o], a[o + 1], a[o + 2]); };
        const int groups = p.kind == Kind::Phong ? 2 : 1;
        for (int g = 0; g < groups; ++g) {
            Event ev;
            ev.kind = EventKind::EdgeStep;
            const char* sym = p.kind == Kind::Gouraud ? "I" : g == 0 ? "N" : "P";
            ev.eq = p.kind == Kind::Gouraud ? Eq::Eq14_38 : Eq::Eq14_42;
            ev.polygon = p.id; ev.edge = ae.index; ev.y = y;
            ev.label = std::string(sym) + (left ? "4" : "5");
            ev.operands = Ops({{"y4", y4}, {"y1", v1.y}, {"y2", v2.y},
                           {std::string(sym) + "1", vec(v1.a, 3 * g)},
                           {std::string(sym) + "2", vec(v2.a, 3 * g)},
                           {std::string("d") + sym + "dy", vec(e.dady, 3 * g)}});
            ev.result = vec(ae.a, 3 * g);
            ev.has_direct = true;
            ev.direct = lerp(3 * g);
            ev.note = incr ? "incremental: [Eq 14-41] I' = I + dIdy from the band's first scanline"
                           : "direct: a_top + (y4 - y1) dIdy";
            rec.Add(std::move(ev));
        }
    }

    // ----- one polygon over the scanlines [y0, y1) of a band -----------------------------------
    template <Kind K, bool Persp, bool Incr>
    void ScanPolygon(const RasterPolygon& p, int y0, int y1, bool& header_done) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        const Edge* table = &f.edges[p.first_edge];
        const int ne = int(p.edge_count);
        ActiveEdge stack_ael[16];
        std::vector<ActiveEdge> heap_ael;
        ActiveEdge* ael = stack_ael;
        if (ne > 16) { heap_ael.resize(size_t(ne)); ael = heap_ael.data(); }
        int active = 0, next = 0;
        for (int y = std::max(y0, p.y_begin); y < std::min(y1, p.y_end); ++y) {
            const double yc = y + 0.5;
            // Active edge list: drop edges that ended above this scanline centre...
            int w = 0;
            for (int i = 0; i < active; ++i)
                if (ael[i].e->y_bot > yc) ael[w++] = ael[i];
            active = w;
            // ... step the survivors ([Eq 14-41], incremental mode) ...
            if constexpr (Incr) {
                for (int i = 0; i < active; ++i)
                    for (int k = 0; k < NA; ++k) ael[i].a[k] += ael[i].e->dady[k];  // I' = I + dI/dy
            }
            // ... and take in the edge table's edges that start at or above it.
            while (next < ne && table[next].y_top <= yc) {
                const Edge& e = table[next];
                if (e.y_bot > yc) {
                    ActiveEdge& ae = ael[active++];
                    ae.e = &e;
                    ae.index = next;
                    if constexpr (Incr) {  // seeded exactly where the edge enters the band
                        const float dy = float(yc - e.y_top);
                        for (int k = 0; k < NA; ++k) ae.a[k] = e.a_top[k] + dy * e.dady[k];  // [Eq 14-40]
                    }
                }
                ++next;
            }
            // Intersections x = x_top + (yc - y_top) dx/dy, computed directly (watertight), the
            // depth, and in direct mode the values:
            // [Eq 14-40] I = I1 + (y - y1)(I2 - I1)/(y2 - y1), relative to the upper end point.
            // Phong: the same line interpolates the normal, [Eq 14-42] N = (y - y2)/(y1 - y2) N1 +
            // (y1 - y)/(y1 - y2) N2, and the world position, component by component.
            for (int i = 0; i < active; ++i) {
                ActiveEdge& ae = ael[i];
                const Edge& e = *ae.e;
                ae.x = e.x_top + (yc - e.y_top) * e.dxdy;
                const float dy = float(yc - e.y_top);
                ae.z = e.z_top + dy * e.dzdy;
                if constexpr (!Incr)
                    for (int k = 0; k < NA; ++k) ae.a[k] = e.a_top[k] + dy * e.dady[k];
            }
            // Sort by x (insertion sort on indices: the list is short and nearly sorted).
            int order[kMaxSorted];
            const bool small = active <= kMaxSorted;
            if (small) {
                for (int i = 0; i < active; ++i) {
                    int j = i;
                    while (j > 0 && Less(ael[i], ael[order[j - 1]])) { order[j] = order[j - 1]; --j; }
                    order[j] = i;
                }
            } else {
                std::sort(ael, ael + active, [](const ActiveEdge& a, const ActiveEdge& b) { return Less(a, b); });
            }
            auto edge_at = [&](int i) -> const ActiveEdge& { return small ? ael[order[i]] : ael[i]; };
            bool record = false;
            if constexpr (Rec::kEnabled) {
                if (p.wanted && rec.WantsScanline(y)) {
                    const Selection* sel = f.selection;
                    record = !sel || !sel->HasRect() ||
                             (p.x_max >= sel->rect_x0 && p.x_min <= sel->rect_x1 + 1);
                    if (record) {
                        if (!header_done) { RecordHeader(p); header_done = true; }
                        for (int i = 0; i + 1 < active; i += 2) {
                            RecordEdgeStep(p, edge_at(i), y, NA, true, Incr);
                            RecordEdgeStep(p, edge_at(i + 1), y, NA, false, Incr);
                        }
                    }
                }
            }
            // Spans between pairs of intersections (even-odd rule).
            for (int i = 0; i + 1 < active; i += 2) DoSpan<K, Persp, Incr>(p, y, edge_at(i), edge_at(i + 1), record);
        }
    }

    void RecordHeader(const RasterPolygon& p) {
        const Scene& scene = *f.scene;
        const Object& obj = scene.objects[size_t(p.object)];
        const Mesh& mesh = obj.mesh;
        TracePolygon tp;
        tp.id = p.id;
        tp.object = p.object;
        tp.face = p.face;
        const ScreenVertex* v = &f.vertices[p.first_vertex];
        for (uint32_t i = 0; i < p.vertex_count; ++i) {
            tp.screen.push_back(Vec3(float(v[i].x), float(v[i].y), v[i].z));
            if (p.kind == Kind::Gouraud || p.kind == Kind::Phong)
                tp.values.push_back(Vec3(v[i].a[0], v[i].a[1], v[i].a[2]));
        }
        rec.AddPolygon(std::move(tp));
        Event b;
        b.kind = EventKind::PolygonBegin;
        b.polygon = p.id;
        b.label = "polygon";
        b.result = double(p.vertex_count);
        b.operands = Ops({{"object", double(p.object)}, {"face", double(p.face)},
                      {"vertices", double(p.vertex_count)}, {"edges", double(p.edge_count)}});
        b.note = std::string(p.kind == Kind::Flat      ? "flat"
                             : p.kind == Kind::Gouraud ? "gouraud"
                             : p.kind == Kind::Phong   ? (p.fast >= 0 ? "fast-phong fallback: exact phong" : "phong")
                                                       : "fast-phong");
        if (p.kind == Kind::Flat) b.operands.push_back({"I", p.flat});
        rec.Add(std::move(b));
        // Vertex shading: the model at the mesh vertices of this face (Gouraud).
        if (p.kind == Kind::Gouraud) {
            const uint32_t* idx = mesh.FaceBegin(size_t(p.face));
            for (uint32_t i = 0; i < mesh.FaceSize(size_t(p.face)); ++i) {
                const Vec3& P = mesh.positions[idx[i]];
                const Vec3 N = mesh.normals[idx[i]];
                const Vec3 V = scene.camera.ToEye(P);
                IlluminationTerms terms = IlluminateTerms(scene, obj.material, P, N, V);
                Event e;
                e.kind = EventKind::VertexShade;
                e.eq = Eq::Illumination;
                e.polygon = p.id;
                e.edge = int32_t(i);
                e.label = "Iv" + std::to_string(i);  // the face's corner i (before clipping)
                e.operands = Ops({{"N", N}, {"P", P}, {"V", V}, {"ambient", terms.ambient}}, 3 * terms.lights.size());
                for (size_t l = 0; l < terms.lights.size(); ++l) {
                    const std::string s = std::to_string(l);
                    e.operands.push_back({"NdotL" + s, double(terms.lights[l].NdotL)});
                    e.operands.push_back({"diffuse" + s, terms.lights[l].diffuse});
                    e.operands.push_back({"specular" + s, terms.lights[l].specular});
                }
                e.result = f.vertex_I[size_t(p.object)][idx[i]];
                e.note = "[Eq 14-37] vertex normal from the mesh";
                rec.Add(std::move(e));
            }
        }
        // Fast Phong: the set-up and the guard's decision.
        if (p.fast >= 0) {
            const FastPhongTriangle& ft = f.fast_info[size_t(p.fast)];
            const FastPhongSetupInfo& in = ft.info;
            Event e;
            e.kind = EventKind::FastPhongSetup;
            e.eq = in.form == FastPhongForm::Quadratic ? Eq::Eq14_48 : Eq::Eq14_47;
            e.polygon = p.id;
            e.label = "T";
            e.operands = Ops({{"A", in.A}, {"B", in.B}, {"C", in.C}, {"a", in.a}, {"b", in.b}, {"c", in.c},
                          {"d", in.d}, {"e", in.e}, {"f", in.f}, {"g", in.g}, {"h", in.h}, {"i", in.i}}, 29);
            for (int k = 0; k < 6; ++k) e.operands.push_back({"T" + std::to_string(k), in.T[k]});
            for (int c = 0; c < 3; ++c)
                for (int k = 0; k < 6; ++k)
                    e.operands.push_back({"I" + std::string(1, "rgb"[c]) + "_T" + std::to_string(k), ft.I[c].T[k]});
            e.operands.push_back({"ox", ft.I[0].ox});
            e.operands.push_back({"oy", ft.I[0].oy});
            e.operands.push_back({"est_error", in.est_error});
            e.operands.push_back({"spread_deg", in.spread_deg});
            e.operands.push_back({"depth", double(p.fast_depth)});
            e.result = in.est_error;
            e.note = in.form == FastPhongForm::Vertex     ? "form: vertex (textbook)"
                     : in.form == FastPhongForm::Centroid ? "form: centroid"
                                                          : "form: quadratic through 6 exact samples";
            rec.Add(std::move(e));
            Event g;
            g.kind = EventKind::GuardDecision;
            g.polygon = p.id;
            g.label = FastPhongDecisionName(ft.decision);
            g.operands = Ops({{"est_error", in.est_error}, {"tolerance", double(in.tolerance)},
                          {"spread_deg", in.spread_deg}, {"depth", double(p.fast_depth)}});
            g.result = in.est_error;
            g.note = std::string(FastPhongDecisionName(ft.decision)) + ": estimated error " +
                     std::to_string(in.est_error);
            rec.Add(std::move(g));
        }
        // The edge table.
        const Edge* table = &f.edges[p.first_edge];
        for (uint32_t i = 0; i < p.edge_count; ++i) {
            const Edge& ed = table[i];
            const ScreenVertex& v1 = v[ed.v_top];
            const ScreenVertex& v2 = v[ed.v_bot];
            Event e;
            e.kind = EventKind::EdgeSetup;
            e.eq = p.kind == Kind::Gouraud ? Eq::Eq14_41 : p.kind == Kind::Phong ? Eq::Eq14_42 : Eq::None;
            e.polygon = p.id;
            e.edge = int32_t(i);
            e.label = "edge";
            e.operands = Ops({{"x1", v1.x}, {"y1", v1.y}, {"x2", v2.x}, {"y2", v2.y}, {"z1", double(v1.z)},
                          {"z2", double(v2.z)}, {"dxdy", ed.dxdy}, {"dzdy", double(ed.dzdy)}}, 8);
            auto vec = [](const float* a, int o) { return Vec3(a[o], a[o + 1], a[o + 2]); };
            if (p.kind == Kind::Gouraud) {
                e.operands.push_back({"I1", vec(v1.a, 0)});
                e.operands.push_back({"I2", vec(v2.a, 0)});
                e.operands.push_back({"dIdy", vec(ed.dady, 0)});
                e.result = vec(ed.dady, 0);  // [Eq 14-41] (I2 - I1) / (y2 - y1), y down
                e.label = "dIdy";
            } else if (p.kind == Kind::Phong) {
                e.operands.push_back({"N1", vec(v1.a, 0)});
                e.operands.push_back({"N2", vec(v2.a, 0)});
                e.operands.push_back({"dNdy", vec(ed.dady, 0)});
                e.operands.push_back({"P1", vec(v1.a, 3)});
                e.operands.push_back({"P2", vec(v2.a, 3)});
                e.operands.push_back({"dPdy", vec(ed.dady, 3)});
                e.result = vec(ed.dady, 0);
                e.label = "dNdy";
            } else {
                e.result = ed.dxdy;
                e.label = "dxdy";
            }
            if (p.attrs > AttrCount(p.kind) && AttrCount(p.kind) > 0) {
                e.operands.push_back({"q1", double(v1.a[p.attrs - 1])});
                e.operands.push_back({"q2", double(v2.a[p.attrs - 1])});
                e.note = "perspective-correct: values are a/w, q = 1/w";
            }
            rec.Add(std::move(e));
        }
    }

    void Polygon(const RasterPolygon& p, int y0, int y1, bool& header_done) {
        const bool persp = p.attrs > AttrCount(p.kind);
        const bool incr = f.incremental;
#define SHADELAB_SCAN(KIND)                                                              \
    if (persp) { if (incr) ScanPolygon<KIND, true, true>(p, y0, y1, header_done);        \
                 else ScanPolygon<KIND, true, false>(p, y0, y1, header_done); }          \
    else { if (incr) ScanPolygon<KIND, false, true>(p, y0, y1, header_done);             \
           else ScanPolygon<KIND, false, false>(p, y0, y1, header_done); }
        switch (p.kind) {
            case Kind::Flat: ScanPolygon<Kind::Flat, false, false>(p, y0, y1, header_done); break;
            case Kind::Gouraud: SHADELAB_SCAN(Kind::Gouraud) break;
            case Kind::Phong: SHADELAB_SCAN(Kind::Phong) break;
            case Kind::Quadratic:
                if (incr) ScanPolygon<Kind::Quadratic, false, true>(p, y0, y1, header_done);
                else ScanPolygon<Kind::Quadratic, false, false>(p, y0, y1, header_done);
                break;
        }
#undef SHADELAB_SCAN
    }
};

// ---------------------------------------------------------------------------------------------
// The frame
// ---------------------------------------------------------------------------------------------

// A band's rows before its polygons: depth 1 (far), no polygon; the colour only for the coverage
// count (which adds to it). Every other pixel's colour is written by a span or by ResolveBand.
void ClearBand(Framebuffer& fb, int y0, int y1, bool colour, Color background) {
    const size_t b = size_t(y0) * size_t(fb.width()), e = size_t(y1) * size_t(fb.width());
    std::fill(fb.depth.data() + b, fb.depth.data() + e, 1.0f);
    std::fill(fb.polygon.data() + b, fb.polygon.data() + e, -1);
    if (colour) std::fill(fb.color.pixels.data() + b, fb.color.pixels.data() + e, background);
}

// A band's rows after its polygons: the background where no polygon is visible (spans write
// the colour of every pixel they cover, so each pixel's colour is written once, not cleared
// first and then overwritten). Under flat shading (`flat`: each polygon's one intensity, by
// polygon id) the spans write only depth and id, and every pixel's colour is written here: the
// colour is a function of the visible polygon, looked up once per pixel.
void ResolveBand(Framebuffer& fb, int y0, int y1, Color background, const Color* flat) {
    const size_t b = size_t(y0) * size_t(fb.width()), e = size_t(y1) * size_t(fb.width());
    Color* colour = fb.color.pixels.data();
    const int32_t* polygon = fb.polygon.data();
    auto one = [&](size_t i) {
        if (polygon[i] < 0) colour[i] = background;
        else if (flat) colour[i] = flat[polygon[i]];
    };
    const F4 r = Splat(background.r), g = Splat(background.g), bl = Splat(background.b);
    const I4 zero = I4{0, 0, 0, 0};
    size_t i = b;
    for (; i + 4 <= e; i += 4) {
        const I4 id = LoadI(polygon + i);
        const I4 uncovered = id < zero;
        if (!flat) {
            if (AnyLane(uncovered)) StoreColors4(colour + i, r, g, bl, uncovered);
        } else if (!AnyLane(id != SplatI(id[0]))) {  // one polygon (or none) in all four
            const Color c = id[0] < 0 ? background : flat[id[0]];
            StoreColors4(colour + i, Splat(c.r), Splat(c.g), Splat(c.b), id == id);
        } else {
            for (size_t k = i; k < i + 4; ++k) one(k);
        }
    }
    for (; i < e; ++i) one(i);
}


template <class Rec>
RenderResult RasterFrame(const Scene& scene, const RenderOptions& options, Rec& rec,
                         const Selection* selection) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    FrameData f;
    f.scene = &scene;
    f.options = options;
    f.width = options.width;
    f.height = options.height;
    f.incremental = options.span_eval == SpanEval::Incremental;
    f.perspective = options.interpolation == Interpolation::Perspective;
    if (options.shading == Shading::FastPhong) f.perspective = false;  // fast Phong is screen-space
    f.selection = selection;
    const int threads = Rec::kEnabled ? 1 : std::max(1, options.threads);

    {
        const glm::dmat4 vp = glm::dmat4(scene.camera.ProjectionMatrix(float(f.width) / float(f.height))) *
                              glm::dmat4(scene.camera.ViewMatrix());
        for (int i = 0; i < 4; ++i) f.vp[i] = vp[i];
    }

    RenderResult result;
    Framebuffer& fb = result.framebuffer;
    // The framebuffer (20 MB: colour, depth, polygon id) is allocated unwritten; each band's
    // rows are cleared by the thread that renders the band, just before it does, so the clear
    // is parallel and the band's pixels are still in the cache when its polygons write them.
    fb = Framebuffer::Uninitialized(f.width, f.height);

    // Per-object tables; per-vertex transform and Gouraud vertex intensities.
    const size_t objects = scene.objects.size();
    f.first_id.resize(objects);
    f.clip.resize(objects);
    f.vertex_I.resize(objects);
    int32_t next_id = 0;
    size_t total_vertices = 0, total_faces = 0;
    for (size_t o = 0; o < objects; ++o) {
        const Object& obj = scene.objects[o];
        f.first_id[o] = next_id;
        next_id += int32_t(obj.mesh.FaceCount());
        f.clip[o].resize(obj.mesh.VertexCount());
        if (options.shading == Shading::Gouraud) f.vertex_I[o].resize(obj.mesh.VertexCount());
        f.shaders.push_back(std::make_unique<PixelShader>(scene, obj.material));
        f.pow_tables.push_back(options.shading == Shading::FastPhong ? std::make_unique<PowTable>(obj.material.n)
                                                                     : nullptr);
        total_vertices += obj.mesh.VertexCount();
        total_faces += obj.mesh.FaceCount();
    }

    std::vector<SetupChunk> chunks(static_cast<size_t>(threads));
    const int nbands = (f.height + kBandRows - 1) / kBandRows;
    std::vector<Counters> band_counters(static_cast<size_t>(threads));
    std::atomic<int> next_band{0};

    auto vertices_phase = [&](int t) {
        for (size_t o = 0; o < objects; ++o) {
            const Object& obj = scene.objects[o];
            const Mesh& mesh = obj.mesh;
            const size_t n = mesh.VertexCount();
            const size_t b = n * size_t(t) / size_t(threads), e = n * size_t(t + 1) / size_t(threads);
            for (size_t v = b; v < e; ++v) {
                f.clip[o][v] = Transform(f.vp, mesh.positions[v]);
                if (options.shading == Shading::Gouraud) {
                    // Gouraud step 2: the illumination model at each vertex, with its
                    // [Eq 14-37] unit vertex normal.
                    const Vec3& P = mesh.positions[v];
                    Vec3 N = mesh.normals.empty() ? Vec3(0.0f) : mesh.normals[v];
                    const float len = glm::length(N);
                    if (len > 0.0f && len != 1.0f) N /= len;  // normals from files need not be unit
                    f.vertex_I[o][v] = IsFinite(P) && IsFinite(N)
                                           ? Illuminate(scene, obj.material, P, N, scene.camera.ToEye(P))
                                           : Color(0.0f);
                }
            }
        }
    };
    auto faces_phase = [&](int t) {
        Setup s{f, chunks[size_t(t)], {}, {}, {}, Rec::kEnabled};
        const size_t b = total_faces * size_t(t) / size_t(threads);
        const size_t e = total_faces * size_t(t + 1) / size_t(threads);
        s.out.polygons.reserve(e - b);
        s.out.vertices.reserve(4 * (e - b));
        s.out.edges.reserve(4 * (e - b));
        size_t base = 0;
        for (size_t o = 0; o < objects; ++o) {
            const size_t nf = scene.objects[o].mesh.FaceCount();
            const size_t lo = std::max(b, base), hi = std::min(e, base + nf);
            for (size_t g = lo; g < hi; ++g) s.Face(rec, o, g - base);
            base += nf;
        }
    };
    // Per band: clear its rows, scan its polygons in polygon order, then the background where
    // no span wrote (ResolveBand). Trace mode (one thread) also notes, per polygon, whether its
    // header was recorded, how many pixels it wrote, and which events it made, so that the trace
    // can list each polygon's events together afterwards.
    std::vector<uint8_t> header_done;
    std::vector<size_t> polygon_pixels;
    std::vector<int64_t> event_owner;  // trace mode: per event, the polygon index (-1: none)
    std::vector<Color> flat_by_id;     // flat shading: each polygon's intensity, by polygon id
    const Color* flat_colour = nullptr;
    auto band_phase = [&](int t) {
        Target target{fb.color.pixels.data(), fb.depth.data(), fb.polygon.data(), f.width};
        Counters& counters_t = band_counters[size_t(t)];
        Scanner<Rec> scanner{f, target, counters_t, rec};
        for (int band = next_band.fetch_add(1); band < nbands; band = next_band.fetch_add(1)) {
            const int y0 = band * kBandRows, y1 = std::min(f.height, y0 + kBandRows);
            ClearBand(fb, y0, y1, options.coverage_count, scene.background);
            for (uint32_t pi : f.bands[size_t(band)]) {
                if constexpr (Rec::kEnabled) {
                    const size_t pixels_before = counters_t.pixels_shaded;
                    bool header = header_done[pi] != 0;
                    scanner.Polygon(f.polygons[pi], y0, y1, header);
                    header_done[pi] = header;
                    polygon_pixels[pi] += counters_t.pixels_shaded - pixels_before;
                    event_owner.resize(rec.trace().events.size(), int64_t(pi));
                } else {
                    bool header = true;
                    scanner.Polygon(f.polygons[pi], y0, y1, header);
                }
            }
            if (!options.coverage_count) ResolveBand(fb, y0, y1, scene.background, flat_colour);
        }
    };

    // Concatenate the chunks in face order; bucket the polygons by band.
    Counters counters;
    auto gather = [&] {
    {
        size_t np = 0, nv = 0, ne = 0, nf = 0;
        for (const SetupChunk& c : chunks) {
            np += c.polygons.size(); nv += c.vertices.size(); ne += c.edges.size(); nf += c.fast.size();
        }
        f.polygons.reserve(np); f.vertices.reserve(nv); f.edges.reserve(ne); f.fast.reserve(nf);
    }
    for (SetupChunk& c : chunks) {
        const uint32_t vbase = uint32_t(f.vertices.size()), ebase = uint32_t(f.edges.size());
        const int fbase = int(f.fast.size());
        for (RasterPolygon p : c.polygons) {
            p.first_vertex += vbase;
            p.first_edge += ebase;
            if (p.fast >= 0) p.fast += fbase;
            f.polygons.push_back(p);
        }
        f.vertices.insert(f.vertices.end(), c.vertices.begin(), c.vertices.end());
        f.edges.insert(f.edges.end(), c.edges.begin(), c.edges.end());
        f.fast.insert(f.fast.end(), c.fast.begin(), c.fast.end());
        f.fast_info.insert(f.fast_info.end(), std::make_move_iterator(c.fast_info.begin()),
                           std::make_move_iterator(c.fast_info.end()));
        if constexpr (Rec::kEnabled)
            for (Event& e : c.events) rec.Add(std::move(e));
        counters.Add(c.counters);
        c = SetupChunk();
    }
    f.bands.resize(size_t(nbands));
    for (uint32_t i = 0; i < f.polygons.size(); ++i) {
        const RasterPolygon& p = f.polygons[i];
        for (int b = p.y_begin / kBandRows; b <= (p.y_end - 1) / kBandRows; ++b) f.bands[size_t(b)].push_back(i);
    }
    if (options.shading == Shading::Flat) {
        flat_by_id.resize(size_t(next_id));
        for (const RasterPolygon& p : f.polygons) flat_by_id[size_t(p.id)] = p.flat;
        flat_colour = flat_by_id.data();
    }
    };

    if constexpr (Rec::kEnabled) {
        vertices_phase(0);
        faces_phase(0);
        gather();
        // Trace mode: the same bands in the same order on one thread; then each polygon's events
        // are brought together (in polygon order, each polygon's scanlines top to bottom) and
        // closed by its pixel count. The image is the banded render's.
        header_done.assign(f.polygons.size(), 0);
        polygon_pixels.assign(f.polygons.size(), 0);
        event_owner.assign(rec.trace().events.size(), -1);  // set-up events (skipped polygons) first
        band_phase(0);
        for (size_t pi = 0; pi < f.polygons.size(); ++pi) {
            if (!header_done[pi]) continue;
            Event e;
            e.kind = EventKind::PolygonEnd;
            e.polygon = f.polygons[pi].id;
            e.label = "pixels";
            e.result = double(polygon_pixels[pi]);
            e.note = "pixels written by this polygon (whole polygon)";
            rec.Add(std::move(e));
            event_owner.push_back(int64_t(pi));
        }
        std::vector<Event>& events = rec.trace().events;
        std::vector<size_t> order(events.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return event_owner[a] < event_owner[b]; });
        std::vector<Event> sorted;
        sorted.reserve(events.size());
        for (size_t i : order) sorted.push_back(std::move(events[i]));
        events.swap(sorted);
        std::stable_sort(rec.trace().polygons.begin(), rec.trace().polygons.end(),
                         [](const TracePolygon& a, const TracePolygon& b) { return a.id < b.id; });
    } else {
        // One parallel region: transform and vertex shading, polygon set-up, (one thread) the
        // gathering into bands, then the bands; each phase waits for the one before.
        std::barrier sync(threads);
        RunOnThreads(threads, [&](int t) {
            vertices_phase(t);
            sync.arrive_and_wait();
            faces_phase(t);
            sync.arrive_and_wait();
            if (t == 0) gather();
            sync.arrive_and_wait();
            band_phase(t);
        });
    }
    for (const Counters& c : band_counters) counters.Add(c);

    RenderStats& st = result.stats;
    st.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    st.shading = std::string(ShadingName(options.shading));
    st.width = f.width;
    st.height = f.height;
    st.threads = threads;
    st.triangles = scene.TriangleCount();
    st.polygons = scene.PolygonCount();
    st.pixels_shaded = counters.pixels_shaded;
    st.pixels_tested = counters.pixels_tested;
    st.polygons_culled = counters.culled;
    st.polygons_outside = counters.outside;
    st.polygons_clipped = counters.clipped;
    st.degenerate_skipped = counters.degenerate;
    st.fast_phong_accepted = counters.fp_accept;
    st.fast_phong_subdivided = counters.fp_subdivide;
    st.fast_phong_fallback = counters.fp_fallback;
    (void)total_vertices;
    return result;
}

void CheckOptions(const Scene& scene, const RenderOptions& o) {
    if (!IsScanline(o.shading))
        throw InputError(scene.source, "the rasterizer cannot render '" + std::string(ShadingName(o.shading)) + "'");
    if (o.width <= 0 || o.height <= 0) throw InputError(scene.source, "image size not resolved");
}

}  // namespace

RenderResult RasterRender(const Scene& scene, const RenderOptions& options) {
    CheckOptions(scene, options);
    NullRecorder rec;
    return RasterFrame(scene, options, rec, nullptr);
}

Trace RasterTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result) {
    CheckOptions(scene, options);
    TraceRecorder rec(selection);
    rec.trace().events.reserve(4096);  // no reallocation (and moving) of events for a scanline
    RenderResult r = RasterFrame(scene, options, rec, &selection);
    Trace trace = rec.Take();
    trace.scene = scene.source.empty() ? scene.name : scene.source;
    trace.shading = std::string(ShadingName(options.shading));
    trace.width = options.width;
    trace.height = options.height;
    trace.y_down = true;
    trace.interpolation = options.interpolation == Interpolation::Perspective && options.shading != Shading::FastPhong
                              ? "perspective"
                              : "screen";
    trace.selection = selection;
    if (result) *result = std::move(r);
    return trace;
}

}  // namespace shadelab
