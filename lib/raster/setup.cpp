// Steps 1 to 4 of the rasterizer (raster/rasterizer.cpp has the overview): a mesh face becomes a
// screen polygon with its per-vertex values and its edge table, or is rejected (outside, culled,
// degenerate) and counted.
#include "raster/setup.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "shade/illumination.h"

namespace shadelab::raster {

namespace {

// ---------------------------------------------------------------------------------------------
// 1.-3. Transform, clip, viewport
// ---------------------------------------------------------------------------------------------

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
        const ClipVertex& q = poly[i + 1 == n ? 0 : i + 1];  // (no integer division per vertex)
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

}  // namespace

uint8_t VertexCode(const DVec4& c, const Vec3* normal) {
    uint8_t code = uint8_t(Outcode(c));
    if (!Finite(c) || (normal && !IsFinite(*normal))) code |= kNotFinite;
    if (c.z + c.w < 0.0) code |= kBehindNear;  // ClipNear's test
    return code;
}

// ---------------------------------------------------------------------------------------------
// 4. Set-up
// ---------------------------------------------------------------------------------------------

// Screen polygon -> edge table, appended to `edges`, sorted by y_top. Returns the edge count.
uint32_t BuildEdgeTable(const ScreenVertex* v, int n, int attrs, std::vector<Edge>& edges) {
    const size_t first = edges.size();
    for (int i = 0; i < n; ++i) {
        int i1 = i, i2 = i + 1 == n ? 0 : i + 1;
        if (v[i1].y == v[i2].y) continue;  // horizontal edge: y1 = y2, no scanline crosses it
        if (v[i1].y > v[i2].y) std::swap(i1, i2);  // i1 = upper end point (smaller y)
        const ScreenVertex& a = v[i1];
        const ScreenVertex& b = v[i2];
        // Made in place, zeroed (the unused attributes stay 0): a copied-in Edge and the zeroing
        // of a variable count of attributes were two calls into the C library an edge.
        Edge& e = edges.emplace_back();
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
        e.v_top = i1;
        e.v_bot = i2;
    }
    // By y_top, stable. A polygon has a handful of edges: an insertion sort in place (std::
    // stable_sort allocates a buffer for every call, a tenth of a 1024-slice frame's set-up).
    Edge* table = edges.data() + first;
    const size_t count = edges.size() - first;
    if (count <= 16) {
        for (size_t i = 1; i < count; ++i)
            for (size_t j = i; j > 0 && table[j].y_top < table[j - 1].y_top; --j) std::swap(table[j], table[j - 1]);
    } else {
        std::stable_sort(table, table + count, [](const Edge& p, const Edge& q) { return p.y_top < q.y_top; });
    }
    return uint32_t(count);
}

namespace {
// 3. The viewport position of clip coordinates c, with q = 1/w: pixels, y = 0 at the top row.
// (The early back-face test and the viewport step both call this, so they agree to the bit.)
void ViewportXY(const DVec4& c, double q, int width, int height, ScreenVertex& s) {
    s.x = (c.x * q * 0.5 + 0.5) * width;
    s.y = (0.5 - c.y * q * 0.5) * height;
}
}  // namespace

double SignedArea2(const ScreenVertex* v, int n) {  // shoelace, y down
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
        const ScreenVertex& a = v[i];
        const ScreenVertex& b = v[i + 1 == n ? 0 : i + 1];
        s += a.x * b.y - b.x * a.y;
    }
    return s;
}



void Setup::AddPolygon(const RasterPolygon& proto, const ScreenVertex* v, int n) {
    RasterPolygon p = proto;
    double y0 = v[0].y, y1 = v[0].y;
    p.x_min = p.x_max = v[0].x;
    for (int i = 1; i < n; ++i) {
        y0 = std::min(y0, v[i].y); y1 = std::max(y1, v[i].y);
        p.x_min = std::min(p.x_min, v[i].x); p.x_max = std::max(p.x_max, v[i].x);
    }
    // Scanline y is covered when y_top <= y + 0.5 < y_bot.
    p.y_begin = int(std::clamp(std::ceil(y0 - 0.5), 0.0, double(f.height)));
    p.y_end = int(std::clamp(std::ceil(y1 - 0.5), 0.0, double(f.height)));
    // Covering no scanline centre of the image, it has nothing to draw: no vertices kept, no edge
    // table built (at 1024 slices, 3% of the polygons that get this far).
    if (p.y_begin >= p.y_end || p.x_max < -1.0 || p.x_min > f.width + 1.0) return;
    p.first_vertex = uint32_t(out.vertices.size());
    p.vertex_count = uint32_t(n);
    out.vertices.insert(out.vertices.end(), v, v + n);
    p.first_edge = uint32_t(out.edges.size());
    p.edge_count = BuildEdgeTable(v, n, p.attrs, out.edges);
    out.polygons.push_back(p);
}

// Screen triangles smaller than this (pixels) skip fast Phong's set-up for exact Phong: a
// triangle's set-up (six exact samples, the guard, a share of the quad fit) costs about what
// the quadratics save over exact Phong on 160 pixels, now that exact Phong runs sixteen pixels
// to a lane group (about 4 ns a pixel against fast Phong's 1.5). Measured, frame harness: fast Phong over Phong
// on bench-sphere 256 went from 1.14-1.18 (threshold 48) to 1.03-1.05, 128 slices from 0.97 to
// 0.91-0.95, 64 slices unchanged (its triangles are larger).
constexpr float kFastPhongMinArea = 160.0f;

// Fast Phong for one screen triangle: accept its quadratics, subdivide at edge midpoints, or
// fall back to exact Phong.
void Setup::FastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                      int depth, const Color* vertex_I) {
    const Scene& scene = *f.scene;
    // Skip the set-up where it cannot pay: fitting the quadratics and the guard's checks cost
    // about as much as exact Phong on kFastPhongMinArea pixels, so a smaller triangle is
    // shaded by exact Phong directly (counted as a fallback; the trace's note says why).
    if (depth == 0 && 0.5 * std::fabs(SignedArea2(sv, 3)) < kFastPhongMinArea) {
        ++out.counters.fp_fallback;
        ++out.counters.fp_small;
        RasterPolygon p = proto;
        p.kind = Kind::Phong;
        p.attrs = 6;
        p.fast = -1;  // no set-up was made: nothing for the trace's guard panel
        AddPolygon(p, sv, 3);
        return;
    }
    const LaneSampler lanes(*f.shaders[size_t(proto.object)]);
    FastPhongTriangle t = SetupFastPhong(tri, vertex_I, scene, *proto.material, f.options.fast_phong,
                                         f.options.fast_phong_tolerance, depth, lanes.get(), keep_this);
    PlaceFastPhong(proto, tri, sv, depth, t);
}

void Setup::PlaceFastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                           int depth, FastPhongTriangle& t) {
    // Subdividing makes four set-ups. Where the four would each be smaller than
    // kFastPhongMinArea they cost more than exact Phong on the whole triangle, which is then
    // shaded that way (a fallback before the depth limit: the trace's note says why). Measured,
    // frame harness, bench-sphere 64: 68 -> 38 subdivisions, fast Phong / Gouraud paired medians
    // 1.27-1.34 -> 1.23-1.28.
    if (t.decision == FastPhongDecision::Subdivide && 0.125 * std::fabs(SignedArea2(sv, 3)) < kFastPhongMinArea) {
        t.decision = t.info.decision = FastPhongDecision::Fallback;
        t.info.unsplit = true;
        ++out.counters.fp_unsplit;
    }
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
        // The children's corners are the parent's six samples (vertices 0, 1, 2, then the
        // midpoints 01, 12, 20, whose exact values the Quadratic form has already computed).
        const bool samples = f.options.fast_phong == FastPhongForm::Quadratic;
        for (const auto& s : sub) {
            FastPhongVertex ft[3];
            ScreenVertex st[3];
            Color sI[3];
            for (int k = 0; k < 3; ++k) {
                const int c = s[k];
                ft[k] = c >= 0 ? tri[c] : m[-c - 1];
                st[k] = c >= 0 ? sv[c] : ms[-c - 1];
                sI[k] = t.info.sample_I[c >= 0 ? c : 3 + (-c - 1)];
            }
            FastPhong(proto, ft, st, depth + 1, samples ? sI : nullptr);
        }
        return;
    }
    RasterPolygon p = proto;
    p.fast_depth = depth;
    if (t.decision == FastPhongDecision::Accept) {
        ++out.counters.fp_accept;
        if (t.info.clamped_light >= 0) ++out.counters.fp_clamped;
        if (t.info.highlight_light >= 0) ++out.counters.fp_highlight;
        p.kind = Kind::Quadratic;
        p.attrs = 0;
        p.fast = int(out.fast.size());
        out.fast.emplace_back(t);
        if (keep_this) {
            p.info = int(out.fast_info.size());
            out.fast_info.push_back(t);
        }
    } else {
        ++out.counters.fp_fallback;
        p.kind = Kind::Phong;
        p.attrs = 6;
        if (f.options.shading == Shading::FastPhong && keep_this) {
            t.decision = FastPhongDecision::Fallback;
            p.fast = int(out.fast.size());   // kept for the trace's guard decision
            out.fast.emplace_back(t);
            p.info = int(out.fast_info.size());
            out.fast_info.push_back(t);
        }
    }
    AddPolygon(p, sv, 3);
}

// A convex screen quad as one fast-Phong polygon: the two fan triangles' set-ups (which the
// fallback uses as they are), then one least-squares quadratic over both (FitFastPhongQuad). Half
// the edges and spans of two triangles, for no more exact evaluations. False when the quad is not
// convex, or a fan triangle is too small for fast Phong (the caller then fans it as usual).
FastPhongVertex Setup::FastPhongCorner(int k) const {
    const ScreenVertex& s = screen[size_t(k)];
    const ClipVertex& cv = poly[size_t(k)];
    return {Vec2(float(s.x), float(s.y)), Vec3(cv.a[0], cv.a[1], cv.a[2]), Vec3(cv.a[3], cv.a[4], cv.a[5])};
}

bool Setup::FastPhongQuad(const RasterPolygon& proto, const uint32_t* idx, bool clipped, size_t object) {
    const Scene& scene = *f.scene;
    const Mesh& mesh = scene.objects[object].mesh;
    FastPhongVertex v[4];
    for (int k = 0; k < 4; ++k) v[k] = FastPhongCorner(k);
    static constexpr int kFan[2][3] = {{0, 1, 2}, {0, 2, 3}};
    FastPhongVertex tri[2][3];
    ScreenVertex sv[2][3];
    double area2[2];
    for (int t = 0; t < 2; ++t) {
        for (int k = 0; k < 3; ++k) {
            tri[t][k] = v[kFan[t][k]];
            sv[t][k] = screen[size_t(kFan[t][k])];
        }
        area2[t] = SignedArea2(sv[t], 3);
        if (!(0.5 * std::fabs(area2[t]) >= kFastPhongMinArea)) return false;
    }
    if ((area2[0] > 0.0) != (area2[1] > 0.0)) return false;  // not convex (diagonal 02 outside)
    // The other diagonal must be inside too: 013 and 123 turn the same way.
    const ScreenVertex d[2][3] = {{screen[0], screen[1], screen[3]}, {screen[1], screen[2], screen[3]}};
    if ((SignedArea2(d[0], 3) > 0.0) != (area2[0] > 0.0) || (SignedArea2(d[1], 3) > 0.0) != (area2[0] > 0.0))
        return false;
    const bool known = !clipped && !mesh.normals.empty();
    const LaneSampler lanes(*f.shaders[object]);
    auto setup = [&](int t) {
        Color vI[3];
        if (known)
            for (int k = 0; k < 3; ++k) vI[k] = f.vertex_I[object][idx[kFan[t][k]]];
        // (Their own T0..T5 only if the quad is refused: the quad's fit replaces them.)
        return SetupFastPhong(tri[t], known ? vI : nullptr, scene, *proto.material, f.options.fast_phong,
                              f.options.fast_phong_tolerance, 0, lanes.get(), keep_this, false);
    };
    // (Built in place: a set-up is 776 bytes, and assigning them into a default array zeroed and
    // copied each twice more.)
    FastPhongTriangle ft[2] = {setup(0), setup(1)};
    // The quad's bound on each triangle is at least the triangle's own estimate: with either
    // past the tolerance no fit can pass, so none is made.
    const double tol = f.options.fast_phong_tolerance;
    FastPhongTriangle q = ft[0].info.est_error <= tol && ft[1].info.est_error <= tol ? FitFastPhongQuad(v, ft[0], ft[1])
                                                                                    : FastPhongTriangle{};
    if (q.decision == FastPhongDecision::Accept) {
        ++out.counters.fp_accept;
        ++out.counters.fp_quads;
        RasterPolygon p = proto;
        p.fast_depth = 0;
        p.kind = Kind::Quadratic;
        p.attrs = 0;
        p.fast = int(out.fast.size());
        out.fast.emplace_back(q);
        if (keep_this) {
            p.info = int(out.fast_info.size());
            out.fast_info.push_back(q);
        }
        AddPolygon(p, screen.data(), 4);
        return true;
    }
    // One quadratic does not fit the quad: each triangle by its own set-up.
    for (int t = 0; t < 2; ++t) {
        FitFastPhongMonomials(tri[t], ft[t]);
        PlaceFastPhong(proto, tri[t], sv[t], 0, ft[t]);
    }
    return true;
}

void Setup::Face(size_t object, size_t face, bool wanted) {
    const Scene& scene = *f.scene;
    const Object& obj = scene.objects[object];
    const Mesh& mesh = obj.mesh;
    const uint32_t* idx = mesh.FaceBegin(face);
    const int n = int(mesh.FaceSize(face));
    const int32_t id = f.first_id[object] + int32_t(face);
    const Shading shading = f.options.shading;

    const Kind kind = shading == Shading::Flat      ? Kind::Flat
                      : shading == Shading::Gouraud ? Kind::Gouraud
                                                    : Kind::Phong;
    const int K = AttrCount(kind);

    // Trace: why a polygon was skipped, for the polygons a selection names (not for every face of
    // a frame recording one scanline).
    const bool note_skips = wanted && f.selection && !f.selection->polygons.empty();
    auto note = [&](const char* what) {
        if (note_skips) [[unlikely]] {
            Event e;
            e.kind = EventKind::PolygonEnd;
            e.polygon = id;
            e.label = "skipped";
            e.note = what;
            out.events.push_back(std::move(e));
        }
    };

    if (n < 3 || n > kMaxPolygonVertices) { ++out.counters.degenerate; note("degenerate: fewer than 3 corners"); return; }

    // 1. Transform (done per vertex: f.clip, f.vertex_code); reject polygons wholly outside one
    // frustum plane.
    const UninitVector<DVec4>& clip = f.clip[object];
    const uint8_t* code = f.vertex_code[object].data();
    unsigned all_codes = ~0u, any_code = 0;
    for (int i = 0; i < n; ++i) {
        all_codes &= code[idx[i]];
        any_code |= code[idx[i]];
    }
    if (any_code & kNotFinite) { ++out.counters.degenerate; note("degenerate: non-finite vertex"); return; }
    if (all_codes & kOutsideBits) { ++out.counters.outside; note("outside the view volume"); return; }

    // Zero-area and (when culling) back-facing polygons, by the signed area of the screen
    // polygon: true when it rejected the polygon.
    const bool cull = f.options.cull_backfaces.value_or(obj.closed);
    auto rejected_by_area = [&](double area2) {
        if (!std::isfinite(area2) || area2 == 0.0) { ++out.counters.degenerate; note("degenerate: zero area"); return true; }
        if (cull && area2 > 0.0) { ++out.counters.culled; note("culled: back face"); return true; }  // CCW (front) is negative with y down
        return false;
    };
    // When no corner needs near clipping, the screen corners are known from the clip
    // coordinates alone: reject by area before copying any per-vertex value (half the polygons of
    // a closed mesh). Step 3 computes the same positions (ViewportXY), so the decision is the one
    // step 4 would make.
    const bool near_clip = (any_code & kBehindNear) != 0;
    if (!near_clip) {
        screen.resize(size_t(n));
        for (int i = 0; i < n; ++i) {
            const DVec4& c = clip[idx[i]];
            ViewportXY(c, 1.0 / c.w, f.width, f.height, screen[size_t(i)]);
        }
        if (rejected_by_area(SignedArea2(screen.data(), n))) return;
    }

    // The polygon (made only for those not rejected yet: half of a closed mesh's are culled).
    RasterPolygon proto;
    proto.id = id;
    proto.object = int32_t(object);
    proto.face = int32_t(face);
    proto.material = &obj.material;
    proto.kind = kind;
    proto.wanted = wanted;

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
    const bool clipped = near_clip && ClipNear(poly, scratch, K);  // (near_clip: a corner is behind it)
    if (clipped) {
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
        ViewportXY(c.c, q, f.width, f.height, s);
        s.z = float(c.c.z * q * 0.5 + 0.5);
        for (int k = 0; k < kMaxAttr; ++k) s.a[k] = 0.0f;
        for (int k = 0; k < K; ++k) s.a[k] = f.perspective ? float(c.a[k] * q) : c.a[k];
        if (attrs > K) s.a[K] = float(q);
    }

    // 4. Degenerate and back-facing polygons.
    const double area2 = SignedArea2(screen.data(), m);
    if (near_clip && rejected_by_area(area2)) return;  // (otherwise decided above)

    // Trace mode: whether the selection can reach this face (its screen bounds, a pixel wider
    // all round, against the selected rows and rectangle), so that its fast-Phong set-ups are
    // kept whole (keep_this).
    keep_this = false;
    if (keep_info && wanted && shading == Shading::FastPhong) {
        keep_this = true;
        if (const Selection* sel = f.selection) {
            double x0 = screen[0].x, x1 = x0, y0 = screen[0].y, y1 = y0;
            for (int i = 1; i < m; ++i) {
                x0 = std::min(x0, screen[size_t(i)].x); x1 = std::max(x1, screen[size_t(i)].x);
                y0 = std::min(y0, screen[size_t(i)].y); y1 = std::max(y1, screen[size_t(i)].y);
            }
            keep_this = sel->WantsRows(int(std::floor(y0)) - 1, int(std::ceil(y1)) + 2) &&
                        (!sel->HasRect() || (x1 >= sel->rect_x0 - 1 && x0 <= sel->rect_x1 + 2));
        }
    }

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
        out.counters.fp_small += size_t(m - 2);
        proto.kind = Kind::Phong;
        proto.attrs = 6;
        proto.fast = -1;
        AddPolygon(proto, screen.data(), m);
        return;
    }
    if (shading == Shading::FastPhong && m == 4 && f.options.fast_phong == FastPhongForm::Quadratic &&
        f.options.fast_phong_quads && FastPhongQuad(proto, idx, clipped, object))
        return;
    if (shading == Shading::FastPhong) {
        // Fan-triangulate; each triangle gets its quadratics (screen-space N and P).
        for (int i = 1; i + 1 < m; ++i) {
            const int c[3] = {0, i, i + 1};
            FastPhongVertex tri[3];
            ScreenVertex sv[3];
            for (int k = 0; k < 3; ++k) {
                tri[k] = FastPhongCorner(c[k]);
                sv[k] = screen[size_t(c[k])];
            }
            if (SignedArea2(sv, 3) == 0.0) continue;  // a zero-area fan triangle covers nothing
            // The exact values at mesh vertices, computed once per vertex (not for clipped
            // polygons' new corners, nor face normals).
            Color vI[3];
            const bool known = !clipped && !mesh.normals.empty();
            if (known)
                for (int k = 0; k < 3; ++k) vI[k] = f.vertex_I[object][idx[c[k]]];
            FastPhong(proto, tri, sv, 0, known ? vI : nullptr);
        }
        return;
    }
    AddPolygon(proto, screen.data(), m);
}


}  // namespace shadelab::raster
