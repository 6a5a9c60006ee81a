// Watertightness: rays aimed from outside at the shared edges and vertices of closed meshes
// (including the diagonals that fan triangulation puts inside quads) must never slip through.
// Each ray is chosen to truly enter the solid there: its direction points into every face
// meeting at the target (d . n_f < -0.1), so the exact line crosses the surface at the target
// and a miss can only be a leak between triangles.
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "ray/geometry.h"
#include "scene/generators.h"

namespace shadelab {
namespace {

// At least 1 000 000 rays in all in a normal build; fewer under a sanitizer (slow there).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(SHADELAB_SANITIZED)
constexpr int kRaysPerMesh = 50000;
#else
constexpr int kRaysPerMesh = 260000;
#endif

struct Target {
    uint32_t a, b;              // edge a-b, or vertex a when a == b
    std::vector<Vec3> normals;  // normals of the faces (triangles) meeting there
};

struct Triangles {
    std::vector<std::array<uint32_t, 3>> tris;
    std::vector<Vec3> normals;
};

// The same fan triangulation as the tracer: (c0, ck, ck+1).
Triangles TracerTriangles(const Mesh& m) {
    Triangles t;
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        const uint32_t* c = m.FaceBegin(f);
        for (uint32_t k = 1; k + 1 < m.FaceSize(f); ++k) {
            t.tris.push_back({c[0], c[k], c[k + 1]});
            Vec3 n = glm::cross(m.positions[c[k]] - m.positions[c[0]],
                                m.positions[c[k + 1]] - m.positions[c[0]]);
            t.normals.push_back(glm::normalize(n));
        }
    }
    return t;
}

std::vector<Target> EdgesAndVertices(const Mesh& m, const Triangles& t) {
    std::map<std::pair<uint32_t, uint32_t>, std::vector<Vec3>> edges;
    std::vector<std::vector<Vec3>> at_vertex(m.VertexCount());
    for (size_t i = 0; i < t.tris.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            uint32_t a = t.tris[i][k], b = t.tris[i][(k + 1) % 3];
            edges[{std::min(a, b), std::max(a, b)}].push_back(t.normals[i]);
            at_vertex[a].push_back(t.normals[i]);
        }
    }
    std::vector<Target> targets;
    for (auto& [e, normals] : edges) {
        EXPECT_EQ(normals.size(), 2u)
            << "edge " << e.first << "-" << e.second << " is not shared by two triangles";
        targets.push_back({e.first, e.second, normals});
    }
    for (uint32_t v = 0; v < m.VertexCount(); ++v)
        if (!at_vertex[v].empty()) targets.push_back({v, v, at_vertex[v]});
    return targets;
}

// Fires kRaysPerMesh rays at edges and vertices of `mesh`; returns the number that hit nothing.
size_t CountLeaks(const Mesh& mesh, uint32_t seed, size_t* fired) {
    Scene scene;
    Object o;
    o.mesh = mesh;
    o.closed = true;
    scene.objects.push_back(o);
    const TraceGeometry geo(scene, GeometryMode::Raytrace);
    const Triangles t = TracerTriangles(mesh);
    const std::vector<Target> targets = EdgesAndVertices(mesh, t);
    Bounds b = ComputeBounds(mesh);
    const float radius = glm::length(b.max - b.min);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), s01(0.0f, 1.0f);
    size_t leaks = 0;
    *fired = 0;
    for (int i = 0; i < kRaysPerMesh; ++i) {
        const Target& tg = targets[rng() % targets.size()];
        // The target point: a vertex, an edge's end or midpoint, or a random point on the edge.
        Vec3 p;
        if (tg.a == tg.b) {
            p = mesh.positions[tg.a];
        } else {
            float s = (i % 4 == 0) ? 0.5f : s01(rng);
            p = mesh.positions[tg.a] + s * (mesh.positions[tg.b] - mesh.positions[tg.a]);
        }
        // A direction into every face meeting there (rejection sampling).
        Vec3 d;
        bool ok = false;
        for (int tries = 0; tries < 200 && !ok; ++tries) {
            d = Vec3(unit(rng), unit(rng), unit(rng));
            if (glm::length(d) < 0.2f || glm::length(d) > 1.0f) continue;
            d = glm::normalize(d);
            ok = true;
            for (const Vec3& n : tg.normals) ok = ok && glm::dot(d, n) < -0.1f;
        }
        if (!ok) continue;
        Ray r;
        r.origin = p - (2.0f + 2.0f * s01(rng)) * radius * d;  // outside, at some distance
        r.direction = glm::normalize(p - r.origin);            // aimed at p as stored in float
        ++*fired;
        SurfaceHit h;
        if (!geo.Intersect(r, h)) ++leaks;
    }
    return leaks;
}

TEST(Watertight, MillionRaysAtSharedEdgesAndVerticesDoNotLeak) {
    struct Case {
        const char* name;
        Mesh mesh;
    };
    std::vector<Case> cases;
    cases.push_back({"uv-sphere 64", UvSphere(64, 32)});
    cases.push_back(
        {"uv-sphere 7 (coarse quads)", UvSphere(7, 5, 3.0f, Vec3(10.5f, -3.25f, 7.0f))});
    cases.push_back({"icosphere 3", Icosphere(3, 1.0f, Vec3(0.1f, 0.2f, 0.3f))});
    cases.push_back({"cube", Cube(2.0f, Vec3(0.3f, -0.7f, 1.1f))});
    size_t total = 0, total_leaks = 0;
    for (uint32_t i = 0; i < cases.size(); ++i) {
        size_t fired = 0;
        const size_t leaks = CountLeaks(cases[i].mesh, 1000 + i, &fired);
        EXPECT_EQ(leaks, 0u) << cases[i].name << ": " << leaks << " of " << fired << " rays leaked";
        EXPECT_GT(fired, size_t(kRaysPerMesh) * 9 / 10)
            << cases[i].name << ": too few admissible directions";
        total += fired;
        total_leaks += leaks;
    }
#if !(defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(SHADELAB_SANITIZED))
    EXPECT_GE(total, 1000000u);
#endif
    EXPECT_EQ(total_leaks, 0u);
}

}  // namespace
}  // namespace shadelab
