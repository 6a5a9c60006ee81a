// Generated meshes: counts from the construction, analytic normals, outward (counter-clockwise)
// winding, closed surfaces with the right Euler characteristic.
#include "scene/generators.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/mesh_io.h"

namespace shadelab {
namespace {

Vec3 Centroid(const Mesh& m, size_t f) {
    Vec3 c(0.0f);
    for (uint32_t k = 0; k < m.FaceSize(f); ++k) c += m.positions[m.FaceBegin(f)[k]];
    return c / float(m.FaceSize(f));
}

// Every face of a solid star-shaped about `center` points away from it.
void ExpectOutward(const Mesh& m, Vec3 center, const char* what) {
    ASSERT_EQ(m.face_normals.size(), m.FaceCount()) << what;
    for (size_t f = 0; f < m.FaceCount(); ++f)
        ASSERT_GT(glm::dot(m.face_normals[f], Centroid(m, f) - center), 0.0f) << what << " face " << f;
}

// V - E + F for a closed mesh (edges counted from the corners: every edge has two sides).
long Euler(const Mesh& m) {
    MeshInfo in = AnalyzeMesh(m);
    EXPECT_TRUE(in.closed);
    EXPECT_EQ(in.boundary_edges, 0u);
    return long(m.VertexCount()) - long(m.indices.size() / 2) + long(m.FaceCount());
}

TEST(UvSphere, CountsAndAnalyticNormals) {
    // slices 8, stacks 4: 2 poles + 8 * (4 - 1) ring vertices = 26; faces 8 * 4 = 32, of which
    // 2 * 8 pole triangles and 8 * 2 quads; triangles 16 + 2 * 16 = 48.
    Mesh m = UvSphere(8, 4);
    EXPECT_EQ(m.VertexCount(), 26u);
    EXPECT_EQ(m.FaceCount(), 32u);
    EXPECT_EQ(m.TriangleCount(), 48u);
    MeshInfo in = AnalyzeMesh(m);
    EXPECT_EQ(in.polygon_sizes[3], 16u);
    EXPECT_EQ(in.polygon_sizes[4], 16u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (size_t v = 0; v < m.VertexCount(); ++v) {
        EXPECT_NEAR(glm::length(m.positions[v]), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::length(m.normals[v] - m.positions[v]), 0.0f, 1e-6f);  // (p - c) / r
    }
    EXPECT_EQ(m.positions.front(), Vec3(0, 1, 0));
    EXPECT_EQ(m.positions.back(), Vec3(0, -1, 0));
    ExpectOutward(m, Vec3(0.0f), "uv sphere");
    EXPECT_EQ(Euler(m), 2);
}

TEST(UvSphere, BenchSphereTessellation) {
    // DESIGN.md's bench-sphere: UvSphere(64, 32): 2 + 64 * 31 = 1986 vertices, 64 * 32 = 2048
    // faces, 2 * 64 * 31 = 3968 triangles.
    Mesh m = UvSphere(64, 32);
    EXPECT_EQ(m.VertexCount(), 1986u);
    EXPECT_EQ(m.FaceCount(), 2048u);
    EXPECT_EQ(m.TriangleCount(), 3968u);
    ExpectOutward(m, Vec3(0.0f), "bench sphere");
}

TEST(UvSphere, RadiusAndCenter) {
    const Vec3 c(1, 2, 3);
    Mesh m = UvSphere(6, 3, 2.5f, c);
    for (size_t v = 0; v < m.VertexCount(); ++v) {
        EXPECT_NEAR(glm::length(m.positions[v] - c), 2.5f, 1e-5f);
        EXPECT_NEAR(glm::length(m.normals[v] - (m.positions[v] - c) / 2.5f), 0.0f, 1e-5f);
    }
    ExpectOutward(m, c, "offset sphere");
}

TEST(Icosphere, CountsPerLevel) {
    // Level l: 20 * 4^l faces, 10 * 4^l + 2 vertices.
    for (int l = 0; l <= 3; ++l) {
        Mesh m = Icosphere(l);
        const size_t p = size_t(1) << (2 * l);
        EXPECT_EQ(m.FaceCount(), 20 * p) << "level " << l;
        EXPECT_EQ(m.VertexCount(), 10 * p + 2) << "level " << l;
        for (size_t v = 0; v < m.VertexCount(); ++v) EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-6f);
        ExpectOutward(m, Vec3(0.0f), "icosphere");
        EXPECT_EQ(Euler(m), 2);
    }
}

TEST(Cube, SixOutwardQuads) {
    Mesh m = Cube(2.0f, Vec3(0.0f));
    EXPECT_EQ(m.VertexCount(), 8u);
    EXPECT_EQ(m.FaceCount(), 6u);
    ExpectOutward(m, Vec3(0.0f), "cube");
    EXPECT_EQ(Euler(m), 2);
    Bounds b = ComputeBounds(m);
    EXPECT_EQ(b.min, Vec3(-1.0f));
    EXPECT_EQ(b.max, Vec3(1.0f));
}

TEST(Cylinder, SidesAnalyticCapsFlat) {
    // 2 * slices side vertices + 2 * slices cap vertices; slices quads + 2 caps.
    Mesh m = Cylinder(12, 1.0f, 2.0f);
    EXPECT_EQ(m.VertexCount(), 48u);
    EXPECT_EQ(m.FaceCount(), 14u);
    MeshInfo in = AnalyzeMesh(m);
    EXPECT_EQ(in.polygon_sizes[4], 12u);
    EXPECT_EQ(in.polygon_sizes[12], 2u);
    for (size_t v = 0; v < 24; ++v) {  // side vertices: horizontal radial normals
        Vec3 p = m.positions[v];
        EXPECT_NEAR(glm::length(m.normals[v] - glm::normalize(Vec3(p.x, 0, p.z))), 0.0f, 1e-6f);
    }
    for (size_t v = 24; v < 48; ++v) EXPECT_NEAR(std::fabs(m.normals[v].y), 1.0f, 0.0f);
    ExpectOutward(m, Vec3(0.0f), "cylinder");
    // Caps do not share vertices with the sides: the mesh has boundary edges (the rims, twice).
    EXPECT_EQ(in.boundary_edges, 4u * 12u);
}

TEST(Torus, CountsNormalsGenusOne) {
    const float R = 1.0f, r = 0.25f;
    Mesh m = Torus(16, 8, R, r);
    EXPECT_EQ(m.VertexCount(), 128u);
    EXPECT_EQ(m.FaceCount(), 128u);
    for (size_t v = 0; v < m.VertexCount(); ++v) {
        Vec3 p = m.positions[v];
        Vec3 axis = glm::normalize(Vec3(p.x, 0, p.z)) * R;  // nearest point of the core circle
        EXPECT_NEAR(glm::length(p - axis), r, 1e-5f);
        EXPECT_NEAR(glm::length(m.normals[v] - (p - axis) / r), 0.0f, 1e-5f);
    }
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        Vec3 n(0.0f);
        for (uint32_t k = 0; k < 4; ++k) n += m.normals[m.FaceBegin(f)[k]];
        EXPECT_GT(glm::dot(n, m.face_normals[f]), 0.0f) << "face " << f;
    }
    EXPECT_EQ(Euler(m), 0);  // genus 1
}

TEST(PlaneGrid, CountsAndUpNormals) {
    Mesh m = PlaneGrid(3, 2, 2.0f);
    EXPECT_EQ(m.VertexCount(), 12u);
    EXPECT_EQ(m.FaceCount(), 6u);
    for (const Vec3& n : m.face_normals) EXPECT_EQ(n, Vec3(0, 1, 0));
    for (const Vec3& n : m.normals) EXPECT_EQ(n, Vec3(0, 1, 0));
    Bounds b = ComputeBounds(m);
    EXPECT_EQ(b.min, Vec3(-1, 0, -1));
    EXPECT_EQ(b.max, Vec3(1, 0, 1));
    EXPECT_EQ(AnalyzeMesh(m).boundary_edges, 2u * (3 + 2));
}

TEST(Polyhedron, DodecahedronRegular) {
    Mesh m = Polyhedron("dodecahedron", 1.0f);
    EXPECT_EQ(m.VertexCount(), 20u);
    EXPECT_EQ(m.FaceCount(), 12u);
    EXPECT_EQ(AnalyzeMesh(m).polygon_sizes[5], 12u);
    // Regular: all pentagons have the same area, and they are planar and convex (the Newell
    // area equals the fan area), and all corners lie on the sphere.
    const float area0 = glm::length(NewellNormal(m, 0));
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        EXPECT_NEAR(glm::length(NewellNormal(m, f)), area0, 1e-5f);
        float fan = 0.0f;
        const uint32_t* c = m.FaceBegin(f);
        for (int k = 1; k < 4; ++k)
            fan += glm::length(glm::cross(m.positions[c[k]] - m.positions[c[0]], m.positions[c[k + 1]] - m.positions[c[0]]));
        EXPECT_NEAR(fan, area0, 1e-5f);
    }
    for (const Vec3& p : m.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-6f);
    ExpectOutward(m, Vec3(0.0f), "dodecahedron");
    EXPECT_EQ(Euler(m), 2);
}

TEST(Polyhedron, OtherKinds) {
    struct K { const char* name; size_t v, f; };
    for (K k : {K{"octahedron", 6, 8}, K{"icosahedron", 12, 20}, K{"prism", 12, 8}}) {
        Mesh m = Polyhedron(k.name, 2.0f);
        EXPECT_EQ(m.VertexCount(), k.v) << k.name;
        EXPECT_EQ(m.FaceCount(), k.f) << k.name;
        for (const Vec3& p : m.positions) EXPECT_NEAR(glm::length(p), 2.0f, 1e-5f) << k.name;
        ExpectOutward(m, Vec3(0.0f), k.name);
        EXPECT_EQ(Euler(m), 2) << k.name;
    }
    EXPECT_THROW(Polyhedron("teapot"), InputError);
}

TEST(Generators, BadParametersAreInputErrors) {
    EXPECT_THROW(UvSphere(2, 4), InputError);
    EXPECT_THROW(UvSphere(8, 1), InputError);
    EXPECT_THROW(UvSphere(-5, 4), InputError);
    EXPECT_THROW(UvSphere(8, 4, -1.0f), InputError);
    EXPECT_THROW(UvSphere(8, 4, NAN), InputError);
    EXPECT_THROW(UvSphere(100000, 100000), InputError);  // 1e10 faces: refused, not allocated
    EXPECT_THROW(Icosphere(-1), InputError);
    EXPECT_THROW(Icosphere(20), InputError);
    EXPECT_THROW(Cube(0.0f), InputError);
    EXPECT_THROW(Cylinder(2), InputError);
    EXPECT_THROW(Torus(3, 2), InputError);
    EXPECT_THROW(PlaneGrid(0, 3), InputError);
    EXPECT_THROW(PlaneGrid(10000, 10000), InputError);  // 1e8 faces
    EXPECT_THROW(Torus(100000, 100000), InputError);
}

}  // namespace
}  // namespace shadelab
