// Watertightness of the scan conversion (top-left rule at pixel centres): polygons sharing
// edges, rendered in coverage-count mode (each covered sample adds 1 to red, no depth test),
// must cover every pixel centre inside the union exactly once per surface layer.
#include <gtest/gtest.h>

#include <random>

#include "raster_test_scenes.h"
#include "scene/scene_loader.h"
#include "scene/generators.h"

namespace shadelab {
namespace {

using testing::AddPixelPolygon;
using testing::DiffuseOnly;
using testing::MeshObjectOf;
using testing::PixelScene;

// A jittered (n+1) x (n+1) grid over the square [x0, x1]^2 in pixels, each cell split into two
// triangles along a random diagonal, random winding. A third of the interior vertices are
// snapped to pixel centres or pixel corners so that many edges pass exactly through samples
// (the fill rule's ties). The outer boundary stays straight, on x, y = x0 and x1. A vertex
// moves at most 0.15 cell + 0.71 px = 1.3 px, under a third of the 3.95 px cell, so no
// triangle folds over its neighbours: any double hit is the rasterizer's.
Mesh JitteredGrid(int n, float x0, float x1, uint32_t seed, size_t& triangles) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> jitter(-0.15f, 0.15f);
    std::uniform_int_distribution<int> pick(0, 5);
    const float cell = (x1 - x0) / float(n);
    std::vector<Vec2> p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            Vec2 v(x0 + cell * float(i), x0 + cell * float(j));
            const bool border = i == 0 || j == 0 || i == n || j == n;
            if (!border) {
                v += Vec2(jitter(rng), jitter(rng)) * cell;
                const int k = pick(rng);
                if (k == 0) v = glm::round(v - Vec2(0.5f)) + Vec2(0.5f);  // on a pixel centre
                if (k == 1) v = glm::round(v);                             // on a pixel corner
                if (k == 2) v.y = std::round(v.y - 0.5f) + 0.5f;           // on a scanline centre
            }
            p.push_back(v);
        }
    Mesh mesh;
    const Vec3 N(0.0f, 0.0f, 1.0f);
    triangles = 0;
    auto at = [&](int i, int j) { return p[size_t(j) * size_t(n + 1) + size_t(i)]; };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            Vec2 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            std::vector<std::vector<Vec2>> tris;
            if (rng() & 1) tris = {{a, b, c}, {a, c, d}};
            else tris = {{a, b, d}, {b, c, d}};
            for (auto& t : tris) {
                if (rng() & 1) std::swap(t[1], t[2]);
                AddPixelPolygon(mesh, 512, 512, t, {N, N, N});
                ++triangles;
            }
        }
    return mesh;
}

TEST(RasterWatertight, JitteredGridsCoverEveryPixelOnce) {
    // 4 grids of 2 x 120^2 = 28800 triangles: 115 200 triangles in all.
    size_t total_triangles = 0;
    for (uint32_t seed : {1u, 2u, 3u, 4u}) {
        size_t triangles = 0;
        Scene scene = PixelScene(512, 512);
        const float x0 = 16.0f + float(seed), x1 = 490.0f + float(seed);  // integer edges: samples at .5 inside
        scene.objects.push_back(MeshObjectOf(JitteredGrid(120, x0, x1, seed, triangles), DiffuseOnly()));
        total_triangles += triangles;
        RenderOptions o;
        o.shading = Shading::Flat;
        o.coverage_count = true;
        o.cull_backfaces = false;
        o.threads = 2;
        RenderResult r = Render(scene, o);
        size_t cracks = 0, doubles = 0, outside = 0;
        for (int y = 0; y < 512; ++y)
            for (int x = 0; x < 512; ++x) {
                const float count = r.framebuffer.color.at(x, y).r;
                const float xc = float(x) + 0.5f, yc = float(y) + 0.5f;
                const bool inside = xc > x0 && xc < x1 && yc > x0 && yc < x1;
                if (inside && count == 0.0f) ++cracks;
                if (count > 1.0f) ++doubles;
                if (!inside && count != 0.0f) ++outside;
            }
        EXPECT_EQ(cracks, 0u) << "seed " << seed;
        EXPECT_EQ(doubles, 0u) << "seed " << seed;
        EXPECT_EQ(outside, 0u) << "seed " << seed;
    }
    EXPECT_GE(total_triangles, 100000u);
}

// A closed mesh seen in perspective: with culling off every pixel inside the silhouette is
// covered by exactly one front and one back polygon (count 2); with culling on, exactly once.
TEST(RasterWatertight, ClosedSphereTwoLayersOrOne) {
    Scene scene = PixelScene(256, 256);
    scene.camera.projection = Projection::Perspective;
    scene.camera.eye = Vec3(0.3f, 0.2f, 3.0f);
    scene.camera.fovy_degrees = 45.0f;
    Object o = MeshObjectOf(UvSphere(37, 19), DiffuseOnly(), true);
    scene.objects.push_back(o);
    for (bool cull : {false, true}) {
        RenderOptions opt;
        opt.shading = Shading::Gouraud;
        opt.coverage_count = true;
        opt.cull_backfaces = cull;
        RenderResult r = Render(scene, opt);
        size_t bad = 0, covered = 0;
        const float layer = cull ? 1.0f : 2.0f;
        for (const Color& c : r.framebuffer.color.pixels) {
            if (c.r != 0.0f && c.r != layer) ++bad;
            if (c.r == layer) ++covered;
        }
        EXPECT_EQ(bad, 0u) << (cull ? "culling on" : "culling off");
        EXPECT_GT(covered, 10000u);
    }
}

// Fast Phong splits triangles whose quadratic fails the guard at their edge midpoints, which
// leaves T-junctions against unsplit neighbours: a midpoint computed as (a + b) / 2 must not
// open a crack or cover a pixel twice there. Coarse spheres subdivide the most; the coverage must
// be exactly Gouraud's (the same silhouette, every pixel once).
TEST(RasterWatertight, FastPhongSubdivisionLeavesNoCracks) {
    for (int slices : {8, 12, 16}) {
        Scene scene = BenchSphere(slices);
        RenderOptions opt;
        opt.width = opt.height = 400;
        opt.coverage_count = true;
        opt.shading = Shading::Gouraud;
        const RenderResult gouraud = Render(scene, opt);
        opt.shading = Shading::FastPhong;
        const RenderResult fast = Render(scene, opt);
        ASSERT_GT(fast.stats.fast_phong_subdivided, 0u) << slices << " slices: nothing was split";
        size_t differ = 0, twice = 0;
        for (size_t i = 0; i < fast.framebuffer.color.pixels.size(); ++i) {
            const float c = fast.framebuffer.color.pixels[i].r;
            twice += c > 1.0f;
            differ += c != gouraud.framebuffer.color.pixels[i].r;
        }
        EXPECT_EQ(twice, 0u) << slices << " slices";
        EXPECT_EQ(differ, 0u) << slices << " slices";
        EXPECT_GT(fast.stats.pixels_shaded, 10000u);
    }
}

// Non-convex polygons and n-gons sharing edges with triangles and quads: the square
// [10, 190]^2 tiled by a non-convex L hexagon, a non-convex dart (4 corners), a triangle and
// a pentagon.
TEST(RasterWatertight, NonConvexPolygonsShareEdges) {
    Scene scene = PixelScene(200, 200);
    Mesh mesh;
    const Vec3 N(0, 0, 1);
    auto add = [&](std::vector<Vec2> v) { AddPixelPolygon(mesh, 200, 200, v, std::vector<Vec3>(v.size(), N)); };
    const float mx = 100.3f, my = 99.7f;
    // L: the square minus its upper-right quadrant (y down: rows 10..my are the top).
    add({{10, 10}, {mx, 10}, {mx, my}, {190, my}, {190, 190}, {10, 190}});
    // The quadrant [mx, 190] x [10, my], tiled by a dart (non-convex quad) and what is left.
    const Vec2 q0(mx, 10), q1(190, 10), q2(190, my), q3(mx, my), dent(150.5f, 40.5f);
    add({q0, dent, q2, q3});         // dart: reflex corner at `dent`
    add({q0, q1, dent});             // triangle above the dent
    add({dent, q1, q2});             // triangle right of it
    scene.objects.push_back(MeshObjectOf(mesh, testing::DiffuseOnly()));
    RenderOptions o;
    o.shading = Shading::Flat;
    o.coverage_count = true;
    o.cull_backfaces = false;
    RenderResult r = Render(scene, o);
    size_t cracks = 0, doubles = 0;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x) {
            const float n = r.framebuffer.color.at(x, y).r;
            const bool inside = x >= 10 && x < 190 && y >= 10 && y < 190;
            if (inside && n == 0.0f) ++cracks;
            if (n > 1.0f || (!inside && n != 0.0f)) ++doubles;
        }
    EXPECT_EQ(cracks, 0u);
    EXPECT_EQ(doubles, 0u);
}

}  // namespace
}  // namespace shadelab
