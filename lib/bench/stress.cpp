// Numerical stress cases: drift measurements, scenes built to break renderers, their checks.
#include "bench/stress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "core/error.h"
#include "scene/scene_loader.h"

namespace shadelab {

// ---------------------------------------------------------------------------------------------
// Drift
// ---------------------------------------------------------------------------------------------

template <class T>
DriftResult LinearSpanDrift(int length) {
    const T I0 = T(0.1), I1 = T(0.9);
    const T dI = (I1 - I0) / T(length);  // [Eq 14-39] the span's step
    const long double exact_step = ((long double)I1 - (long double)I0) / length;
    DriftResult r;
    r.length = length;
    T I = I0;
    for (int x = 0; x <= length; ++x) {
        const long double exact = (long double)I0 + x * exact_step;
        const T direct = I0 + T(x) * dI;  // [Eq 14-39] evaluated directly
        r.incremental = std::max(r.incremental, double(std::fabs((long double)I - exact)));
        r.direct = std::max(r.direct, double(std::fabs((long double)direct - exact)));
        I += dI;  // [Eq 14-41 style] one addition per pixel
    }
    const double ulp1 = std::is_same_v<T, float> ? std::ldexp(1.0, -24) : std::ldexp(1.0, -53);
    r.bound = 2.0 * length * ulp1;
    return r;
}

template <class T>
DriftResult QuadraticSpanDrift(int length) {
    // f(x) = T0 + T2 x + T5 x^2 with s = x / L: 0.1 + 3.2 s - 3.2 s^2 (0.1 .. 0.9 .. 0.1).
    const long double L = length;
    const long double e0 = 0.1L, e2 = 3.2L / L, e5 = -3.2L / (L * L);
    const T T0 = T(e0), T2 = T(e2), T5 = T(e5);
    // [Eq 14-48] forward differences: f(x+1) - f(x) = T2 + T5 (2x + 1), second difference 2 T5.
    T f = T0, d = T2 + T5, dd = T(2) * T5;
    DriftResult r;
    r.length = length;
    double max_d = 0.0;
    for (int x = 0; x <= length; ++x) {
        const long double xl = x;
        const long double exact = (long double)T0 + (long double)T2 * xl + (long double)T5 * xl * xl;
        const T direct = T0 + T(x) * (T2 + T(x) * T5);
        r.incremental = std::max(r.incremental, double(std::fabs((long double)f - exact)));
        r.direct = std::max(r.direct, double(std::fabs((long double)direct - exact)));
        max_d = std::max(max_d, double(std::fabs(d)));
        f += d;  // two additions per pixel
        d += dd;
    }
    const double u = std::is_same_v<T, float> ? std::ldexp(1.0, -24) : std::ldexp(1.0, -53);
    // d after k steps is off by at most k half-ulps of max|d| (plus the rounding of d0 and dd,
    // which are of the same size); f sums those errors: sum k = L^2 / 2, plus L half-ulps of 1.
    const double Ld = double(length) + 1.0;
    r.bound = 2.0 * (Ld * Ld * u * max_d + Ld * u) + 4.0 * u;
    return r;
}

template DriftResult LinearSpanDrift<float>(int);
template DriftResult LinearSpanDrift<double>(int);
template DriftResult QuadraticSpanDrift<float>(int);
template DriftResult QuadraticSpanDrift<double>(int);

// ---------------------------------------------------------------------------------------------
// Scenes in pixel coordinates
// ---------------------------------------------------------------------------------------------

Scene PixelScene(int w, int h) {
    Scene s;
    s.name = "pixel-scene";
    s.source = "stress";
    s.width = w;
    s.height = h;
    s.camera.projection = Projection::Orthographic;
    s.camera.eye = Vec3(0.5f * float(w), 0.5f * float(h), 100.0f);
    s.camera.target = Vec3(0.5f * float(w), 0.5f * float(h), 0.0f);
    s.camera.up = Vec3(0, 1, 0);
    s.camera.ortho_height = float(h);
    s.camera.near_plane = 1.0f;
    s.camera.far_plane = 1000.0f;
    s.ambient = Color(1.0f);
    s.background = Color(0.0f);
    Light l;
    l.kind = LightKind::Point;
    l.position = Vec3(0.3f * float(w), 0.6f * float(h), 0.8f * float(std::max(w, h)));
    l.intensity = Color(1.0f);
    l.name = "light";
    s.lights.push_back(l);
    return s;
}

void AddPixelMesh(Scene& scene, const std::vector<Vec2>& points, const std::vector<Vec3>& normals,
                  const std::vector<uint32_t>& triangles, const std::string& name) {
    Object o;
    o.name = name;
    const float h = float(scene.height);
    for (size_t i = 0; i < points.size(); ++i) {
        o.mesh.positions.push_back(Vec3(points[i].x, h - points[i].y, 0.0f));
        o.mesh.normals.push_back(normals[i]);
    }
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        // Counter-clockwise in the world (facing the camera on +z).
        const Vec3 pa = o.mesh.positions[a], pb = o.mesh.positions[b], pc = o.mesh.positions[c];
        const double cross = double(pb.x - pa.x) * double(pc.y - pa.y) - double(pb.y - pa.y) * double(pc.x - pa.x);
        if (cross < 0) std::swap(b, c);
        o.mesh.AddFace({a, b, c});
    }
    ComputeFaceNormals(o.mesh);
    o.closed = false;
    scene.objects.push_back(std::move(o));
}

void AddPixelMesh(Scene& scene, const std::vector<PixelTriangle>& tris, const std::string& name) {
    std::vector<Vec2> points;
    std::vector<Vec3> normals;
    std::vector<uint32_t> indices;
    std::map<std::tuple<float, float, float, float, float>, uint32_t> seen;
    for (const PixelTriangle& t : tris) {
        for (int k = 0; k < 3; ++k) {
            const auto key = std::make_tuple(t.p[k].x, t.p[k].y, t.N[k].x, t.N[k].y, t.N[k].z);
            auto it = seen.find(key);
            if (it == seen.end()) {
                it = seen.emplace(key, uint32_t(points.size())).first;
                points.push_back(t.p[k]);
                normals.push_back(t.N[k]);
            }
            indices.push_back(it->second);
        }
    }
    AddPixelMesh(scene, points, normals, indices, name);
}

void AddTiledRect(Scene& scene, float x0, float y0, float x1, float y1, int nx, int ny, float jitter,
                  const std::string& name) {
    std::vector<Vec2> points;
    std::vector<Vec3> normals;
    std::vector<uint32_t> tris;
    const float cw = (x1 - x0) / float(nx), ch = (y1 - y0) / float(ny);
    auto hash = [](uint32_t v) {  // deterministic jitter in [-0.5, 0.5)
        v ^= v >> 16;
        v *= 0x7feb352dU;
        v ^= v >> 15;
        v *= 0x846ca68bU;
        v ^= v >> 16;
        return float(v & 0xffffff) / float(0x1000000) - 0.5f;
    };
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i) {
            float x = (i == nx) ? x1 : x0 + float(i) * cw;
            float y = (j == ny) ? y1 : y0 + float(j) * ch;
            if (jitter != 0.0f && i > 0 && i < nx && j > 0 && j < ny) {
                x += jitter * cw * hash(uint32_t(j * 7919 + i) * 2u);
                y += jitter * ch * hash(uint32_t(j * 7919 + i) * 2u + 1u);
            }
            points.emplace_back(x, y);
            normals.emplace_back(0.0f, 0.0f, 1.0f);
        }
    }
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const uint32_t a = uint32_t(j * (nx + 1) + i), b = a + 1, d = a + uint32_t(nx + 1), c = d + 1;
            if ((i + j) % 2) {  // alternate the diagonal so both orientations meet
                tris.insert(tris.end(), {a, b, c, a, c, d});
            } else {
                tris.insert(tris.end(), {a, b, d, b, c, d});
            }
        }
    }
    AddPixelMesh(scene, points, normals, tris, name);
}

// ---------------------------------------------------------------------------------------------
// Stress cases
// ---------------------------------------------------------------------------------------------

namespace {

// bench-sphere with every length multiplied by `scale` (camera, light, clip planes).
Scene ScaledBenchSphere(float scale, int slices) {
    Scene s = BenchSphere(slices);
    s.name = "bench-sphere x" + std::to_string(scale);
    for (Object& o : s.objects) {
        for (Vec3& p : o.mesh.positions) p *= scale;
        if (o.exact_sphere) {
            o.exact_sphere->center *= scale;
            o.exact_sphere->radius *= scale;
        }
    }
    s.camera.eye *= scale;
    s.camera.target *= scale;
    s.camera.near_plane *= scale;
    s.camera.far_plane *= scale;
    for (Light& l : s.lights) l.position *= scale;
    return s;
}

StressCase Case(std::string name, std::string what, Scene scene) {
    StressCase c;
    c.name = std::move(name);
    c.what = std::move(what);
    c.scene = std::move(scene);
    return c;
}

constexpr double kModelMax = 0.1 + 0.7 + 0.5;  // k_a I_a + I_l (k_d + k_s), white, one light

}  // namespace

std::vector<StressCase> StressCases() {
    std::vector<StressCase> cases;
    auto add = [&](StressCase c) {
        c.scene.width = c.width;
        c.scene.height = c.height;
        if (c.max_value == 0.0) c.max_value = kModelMax;
        cases.push_back(std::move(c));
    };

    {  // Slivers: a fan from one corner; 4000 of its triangles have an aspect ratio near 1e6.
        StressCase c = Case("slivers", "fan of 4 400 triangles, 4 000 of aspect ~1e6, tiling a square",
                     PixelScene(256, 256));
        std::vector<Vec2> pts{{16, 16}};
        for (int y = 16; y < 100; ++y) pts.emplace_back(240.0f, float(y));
        for (int k = 0; k < 4000; ++k) pts.emplace_back(240.0f, 100.0f + float(k) * 2.5e-4f);
        for (int y = 101; y <= 240; ++y) pts.emplace_back(240.0f, float(y));
        for (int x = 239; x >= 16; --x) pts.emplace_back(float(x), 240.0f);
        std::vector<Vec3> nrm(pts.size(), Vec3(0, 0, 1));
        std::vector<uint32_t> tris;
        for (uint32_t k = 1; k + 1 < pts.size(); ++k) tris.insert(tris.end(), {0u, k, k + 1});
        AddPixelMesh(c.scene, pts, nrm, tris, "fan");
        c.exact_region = std::array<int, 4>{16, 16, 240, 240};
        c.exact_total = size_t(224) * 224;
        add(std::move(c));
    }
    {  // Sub-pixel triangles: cells of 0.64 px, jittered; most triangles cover no pixel centre.
        StressCase c = Case("sub-pixel", "80 000 jittered triangles of ~0.2 px^2 tiling a 128 px square",
                     PixelScene(256, 256));
        AddTiledRect(c.scene, 64, 64, 192, 192, 200, 200, 0.4f, "grid");
        c.exact_region = std::array<int, 4>{64, 64, 192, 192};
        c.exact_total = size_t(128) * 128;
        add(std::move(c));
    }
    {  // Vertices exactly on pixel centres: edges (and diagonals) run through centres.
        StressCase c = Case("pixel-centres", "grid vertices on pixel centres: every edge crosses centres",
                     PixelScene(256, 256));
        AddTiledRect(c.scene, 32.5f, 32.5f, 224.5f, 224.5f, 48, 48, 0.0f, "grid");
        c.exact_region = std::array<int, 4>{33, 33, 224, 224};
        c.exact_total = size_t(192) * 192;  // top-left rule: left and top edges in, right and bottom out
        add(std::move(c));
    }
    {  // Nearly horizontal shared edges, one of them within 1e-5 px of a row of pixel centres.
        StressCase c = Case("near-horizontal", "shared edges of slope 4e-7 and 4e-8, one 1e-5 px off centres",
                     PixelScene(256, 256));
        const std::vector<Vec2> pts{{8, 100}, {248, 100}, {8, 120}, {248, 120.0001f},
                                    {8, 130.5f}, {248, 130.50001f}, {8, 140}, {248, 140}};
        std::vector<Vec3> nrm{{0, 0, 1}, {0.3f, 0, 0.954f}, {0, 0.3f, 0.954f}, {0, 0, 1},
                              {0, 0, 1}, {-0.3f, 0, 0.954f}, {0, -0.3f, 0.954f}, {0, 0, 1}};
        const std::vector<uint32_t> tris{0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4, 4, 5, 7, 4, 7, 6};
        AddPixelMesh(c.scene, pts, nrm, tris, "strips");
        c.exact_region = std::array<int, 4>{8, 100, 248, 140};
        c.exact_total = size_t(240) * 40;
        add(std::move(c));
    }
    {  // Normals that cancel: n on the left, -n on the right; zero exactly at pixel centre x = 128.5.
        StressCase c = Case("cancelling-normals", "vertex normals n and -n: the interpolated normal is 0 at x = 128.5",
                     PixelScene(256, 256));
        const Vec3 n(0.6f, 0.0f, 0.8f);
        const std::vector<Vec2> pts{{32.5f, 96}, {224.5f, 96}, {224.5f, 160}, {32.5f, 160}};
        const std::vector<Vec3> nrm{n, -n, -n, n};
        AddPixelMesh(c.scene, pts, nrm, {0, 1, 2, 0, 2, 3}, "quad");
        c.exact_region = std::array<int, 4>{33, 96, 224, 160};
        add(std::move(c));
    }
    {  // Normals far from unit length (1e-4 and 1e4) on a tiled square.
        StressCase c = Case("non-unit-normals", "vertex normals of length 1e-4 and 1e4", PixelScene(256, 256));
        AddTiledRect(c.scene, 32, 32, 224, 224, 8, 8, 0.2f, "grid");
        Mesh& m = c.scene.objects.back().mesh;
        for (size_t i = 0; i < m.normals.size(); ++i) {
            const Vec3 dir = glm::normalize(Vec3(0.3f * std::sin(float(i)), 0.3f * std::cos(float(i)), 1.0f));
            m.normals[i] = dir * (i % 2 ? 1e4f : 1e-4f);
        }
        c.exact_region = std::array<int, 4>{32, 32, 224, 224};
        add(std::move(c));
    }
    {  // A light exactly on the surface (at a vertex and at a pixel centre), with 1/d^2 attenuation.
        StressCase c = Case("light-on-surface", "point lights at a vertex and at a pixel centre, f = min(1, 1/d^2)",
                     PixelScene(256, 256));
        AddTiledRect(c.scene, 32, 32, 224, 224, 4, 4, 0.0f, "grid");
        c.scene.lights[0].position = Vec3(128.0f, 256.0f - 128.0f, 0.0f);  // a grid vertex
        c.scene.lights[0].attenuation = Attenuation{true, 0.0f, 0.0f, 1.0f};
        Light l2 = c.scene.lights[0];
        l2.position = Vec3(64.5f, 256.0f - 64.5f, 0.0f);  // a pixel centre inside a triangle
        c.scene.lights.push_back(l2);
        c.exact_region = std::array<int, 4>{32, 32, 224, 224};
        c.max_value = 0.1 + 2 * (0.7 + 0.5);
        add(std::move(c));
    }
    {  // bench-sphere with the light on the sphere itself.
        StressCase c = Case("light-on-sphere", "bench-sphere with its light at (0, 0, 1), on the sphere",
                     BenchSphere(64));
        c.scene.lights[0].position = Vec3(0, 0, 1);
        add(std::move(c));
    }
    for (float n : {0.0f, 10000.0f}) {
        StressCase c = Case(n == 0 ? "n=0" : "n=10000", n == 0 ? "specular exponent 0 (spec = 1 wherever N.L > 0)"
                                                       : "specular exponent 10 000 (a pin-point highlight)",
                     BenchSphere(64));
        c.scene.objects[0].material.n = n;
        add(std::move(c));
    }
    {
        StressCase c = Case("coords-1e6", "bench-sphere scaled by 1e6 (radius 1e6, eye at 3e6)",
                     ScaledBenchSphere(1e6f, 64));
        add(std::move(c));
    }
    {
        StressCase c = Case("coords-1e-6", "bench-sphere scaled by 1e-6 (radius 1e-6, eye at 3e-6)",
                     ScaledBenchSphere(1e-6f, 64));
        add(std::move(c));
    }
    return cases;
}

StressOutcome RunStressCase(const StressCase& c, Shading shading) {
    StressOutcome out;
    RenderOptions o;
    o.shading = shading;
    o.width = c.width;
    o.height = c.height;
    RenderResult r;
    try {
        r = Render(c.scene, o);
    } catch (const std::exception& e) {
        out.note = e.what();
        return out;
    }
    out.available = true;
    for (const Color& p : r.framebuffer.color.pixels) {
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[k])) ++out.nonfinite;
            else if (p[k] < 0.0f) ++out.negative;
            else if (p[k] > c.max_value + 1e-4) ++out.above_max;
        }
    }
    // Coverage counts: the rasterizer's coverage mode, or the ray tracer's polygon ids (0 or 1).
    std::vector<int> count(size_t(c.width) * c.height, 0);
    if (IsScanline(shading)) {
        RenderOptions oc = o;
        oc.coverage_count = true;
        try {
            const RenderResult rc = Render(c.scene, oc);
            for (size_t i = 0; i < count.size(); ++i) count[i] = int(std::lround(rc.framebuffer.color.pixels[i].r));
        } catch (const std::exception& e) {
            out.note = std::string("coverage: ") + e.what();
            for (size_t i = 0; i < count.size(); ++i) count[i] = r.framebuffer.polygon[i] >= 0;
        }
    } else {
        for (size_t i = 0; i < count.size(); ++i) count[i] = r.framebuffer.polygon[i] >= 0;
    }
    for (int y = 0; y < c.height; ++y) {
        for (int x = 0; x < c.width; ++x) {
            const int n = count[size_t(y) * c.width + x];
            out.max_count = std::max(out.max_count, n);
            if (n >= 1) ++out.covered;
            if (n >= 2) ++out.overlaps;
            if (c.exact_region) {
                const auto& R = *c.exact_region;
                if (x >= R[0] && x < R[2] && y >= R[1] && y < R[3] && n == 0) ++out.cracks;
            }
        }
    }
    return out;
}

SpreadPoint MeasureSpread(double spread_deg, FastPhongForm form) {
    SpreadPoint sp;
    sp.spread_deg = spread_deg;
    // Unit normals on a cone of half-angle r about +z: N_i . N_j = cos^2 r - sin^2 r / 2
    // = 1 - 1.5 sin^2 r = cos(spread), so sin^2 r = (1 - cos spread) / 1.5.
    const double s = spread_deg * 3.14159265358979323846 / 180.0;
    const double r = std::asin(std::sqrt((1.0 - std::cos(s)) / 1.5));
    Scene scene = PixelScene(256, 256);
    scene.lights[0].kind = LightKind::Directional;
    scene.lights[0].direction = Vec3(0, 0, -1);
    PixelTriangle t;
    const double cx = 128, cy = 136, R = 110;
    for (int k = 0; k < 3; ++k) {
        const double a = (90.0 + 120.0 * k) * 3.14159265358979323846 / 180.0;
        t.p[k] = Vec2(float(cx + R * std::cos(a)), float(cy - R * std::sin(a)));
        t.N[k] = Vec3(float(std::sin(r) * std::cos(a)), float(std::sin(r) * std::sin(a)), float(std::cos(r)));
    }
    AddPixelMesh(scene, {t}, "spread");
    Material& m = scene.objects.back().material;
    m.k_a = 0.0f;
    m.k_d = 1.0f;
    m.k_s = 0.0f;
    RenderOptions o;
    o.width = o.height = 256;
    o.fast_phong = form;
    try {
        o.shading = Shading::Phong;
        const RenderResult phong = Render(scene, o);
        o.shading = Shading::FastPhong;
        const RenderResult fast = Render(scene, o);
        o.shading = Shading::Gouraud;
        const RenderResult gouraud = Render(scene, o);
        const Mask mp = phong.framebuffer.CoverageMask(), mf = fast.framebuffer.CoverageMask(),
                   mg = gouraud.framebuffer.CoverageMask();
        sp.max_error = CompareImages(fast.framebuffer.color, phong.framebuffer.color, &mf, &mp).max_abs;
        sp.gouraud_max_error = CompareImages(gouraud.framebuffer.color, phong.framebuffer.color, &mg, &mp).max_abs;
        sp.accepted = fast.stats.fast_phong_accepted;
        sp.subdivided = fast.stats.fast_phong_subdivided;
        sp.fallback = fast.stats.fast_phong_fallback;
        for (const Color& p : fast.framebuffer.color.pixels)
            for (int k = 0; k < 3; ++k) sp.nonfinite += !std::isfinite(p[k]);
        sp.available = true;
    } catch (const std::exception& e) {
        sp.note = e.what();
    }
    return sp;
}

std::string StressSummary() {
    std::ostringstream out;
    char buf[256];
    out << "Drift of incremental evaluation against the direct formula (max |error|, values 0.1..0.9)\n";
    out << "  linear span I += dI [Eq 14-41 style] vs I0 + x dI [Eq 14-39]\n";
    std::snprintf(buf, sizeof buf, "  %8s %12s %12s %12s %12s %12s\n", "length", "float incr", "float direct",
                  "float bound", "double incr", "double direct");
    out << buf;
    for (int L = 16; L <= 65536; L *= 4) {
        const DriftResult f = LinearSpanDrift<float>(L), d = LinearSpanDrift<double>(L);
        std::snprintf(buf, sizeof buf, "  %8d %12.2e %12.2e %12.2e %12.2e %12.2e\n", L, f.incremental, f.direct,
                      f.bound, d.incremental, d.direct);
        out << buf;
    }
    out << "  quadratic by forward differences f += d, d += 2 T5 [Eq 14-48] vs direct\n";
    std::snprintf(buf, sizeof buf, "  %8s %12s %12s %12s %12s %12s\n", "length", "float incr", "float direct",
                  "float bound", "double incr", "double direct");
    out << buf;
    for (int L = 16; L <= 65536; L *= 4) {
        const DriftResult f = QuadraticSpanDrift<float>(L), d = QuadraticSpanDrift<double>(L);
        std::snprintf(buf, sizeof buf, "  %8d %12.2e %12.2e %12.2e %12.2e %12.2e\n", L, f.incremental, f.direct,
                      f.bound, d.incremental, d.direct);
        out << buf;
    }

    out << "\nStress scenes, 256x256 (nonfinite / negative / above the model's max channels; "
           "cracks = uncovered pixels that must be covered; overlaps = pixels covered twice or more)\n";
    std::snprintf(buf, sizeof buf, "  %-19s %-10s %9s %8s %8s %8s %8s %6s\n", "case", "method", "nonfinite",
                  "negative", "abovemax", "cracks", "overlaps", "maxcnt");
    out << buf;
    const Shading methods[] = {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong,
                               Shading::Raytrace, Shading::Reference};
    for (const StressCase& c : StressCases()) {
        for (Shading s : methods) {
            if (s == Shading::Reference && !c.scene.objects[0].exact_sphere) continue;
            const StressOutcome o = RunStressCase(c, s);
            if (!o.available) {
                std::snprintf(buf, sizeof buf, "  %-19s %-10s unavailable: %s\n", c.name.c_str(),
                              std::string(ShadingName(s)).c_str(), o.note.c_str());
            } else {
                std::snprintf(buf, sizeof buf, "  %-19s %-10s %9zu %8zu %8zu %8zu %8zu %6d%s\n", c.name.c_str(),
                              std::string(ShadingName(s)).c_str(), o.nonfinite, o.negative, o.above_max,
                              o.cracks, o.overlaps, o.max_count,
                              c.exact_total && IsScanline(s) && o.covered != *c.exact_total
                                  ? ("  covered " + std::to_string(o.covered) + " != " +
                                     std::to_string(*c.exact_total))
                                        .c_str()
                                  : "");
            }
            out << buf;
        }
    }

    out << "\nFast Phong (tolerance 1/255, the guard on) against exact Phong over growing normal spread:\n"
           "max error per form; the guard's decisions (triangles accepted / subdivided / fallen back)\n"
           "for the default quadratic form\n";
    std::snprintf(buf, sizeof buf, "  %8s %12s %10s %10s %10s %9s %10s %9s\n", "spread", "gouraud", "vertex",
                  "centroid", "quadratic", "accepted", "subdivided", "fallback");
    out << buf;
    double switch_point = -1;
    for (double spread : {2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 50.0, 60.0, 75.0, 90.0}) {
        const SpreadPoint q = MeasureSpread(spread, FastPhongForm::Quadratic);
        if (!q.available) {
            std::snprintf(buf, sizeof buf, "  %7.0f deg unavailable: %s\n", spread, q.note.c_str());
            out << buf;
            continue;
        }
        const SpreadPoint v = MeasureSpread(spread, FastPhongForm::Vertex);
        const SpreadPoint c = MeasureSpread(spread, FastPhongForm::Centroid);
        std::snprintf(buf, sizeof buf, "  %4.0f deg %12.5f %10.5f %10.5f %10.5f %9zu %10zu %9zu\n", spread,
                      q.gouraud_max_error, v.max_error, c.max_error, q.max_error, q.accepted, q.subdivided,
                      q.fallback);
        out << buf;
        if (switch_point < 0 && (q.subdivided > 0 || q.fallback > 0)) switch_point = spread;
    }
    if (switch_point >= 0)
        out << "  the guard (quadratic form) first subdivides at a spread of " << switch_point << " deg\n";
    return out.str();
}

}  // namespace shadelab
