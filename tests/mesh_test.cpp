// The flat polygon mesh: face table, triangle count, bounds, invariants.
#include "scene/mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "scene/generators.h"
#include "scene/mesh_topology.h"

namespace shadelab {
namespace {

Mesh QuadAndTriangle() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
    m.AddFace({0, 1, 2, 3});
    const uint32_t tri[] = {0, 4, 1};
    m.AddFace(tri, 3);
    return m;
}

TEST(Mesh, FaceTable) {
    Mesh m = QuadAndTriangle();
    EXPECT_EQ(m.FaceCount(), 2u);
    EXPECT_EQ(m.FaceSize(0), 4u);
    EXPECT_EQ(m.FaceSize(1), 3u);
    EXPECT_EQ(m.FaceBegin(1)[1], 4u);
    EXPECT_EQ(m.face_start, (std::vector<uint32_t>{0, 4, 7}));
    EXPECT_EQ(m.TriangleCount(), 2u + 1u);  // (4 - 2) + (3 - 2)
    EXPECT_EQ(Mesh().FaceCount(), 0u);
    EXPECT_EQ(Mesh().TriangleCount(), 0u);
}

TEST(Mesh, FanTriangulateKeepsTheVerticesAndFansFromTheFirstCorner) {
    Mesh m = QuadAndTriangle();
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, -1, 0}};
    const Mesh t = FanTriangulate(m);
    EXPECT_EQ(t.FaceCount(), m.TriangleCount());
    EXPECT_EQ(t.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 4, 1}));
    EXPECT_EQ(t.face_start, (std::vector<uint32_t>{0, 3, 6, 9}));
    EXPECT_EQ(t.positions, m.positions);
    EXPECT_EQ(t.normals, m.normals);
    // Each triangle's own face normal: the quad's two halves lie in z = 0 (normal +z), the
    // triangle (0, 4, 1) in y = 0: (p4 - p0) x (p1 - p0) = (0, 0, 1) x (1, 0, 0) = (0, 1, 0).
    ASSERT_EQ(t.face_normals.size(), 3u);
    EXPECT_EQ(t.face_normals[0], Vec3(0, 0, 1));
    EXPECT_EQ(t.face_normals[1], Vec3(0, 0, 1));
    EXPECT_EQ(t.face_normals[2], Vec3(0, 1, 0));
    EXPECT_EQ(FanTriangulate(Mesh()).FaceCount(), 0u);
}

TEST(Mesh, Bounds) {
    Mesh m = QuadAndTriangle();
    m.positions.push_back({-2, 5, 0.5f});
    Bounds b = ComputeBounds(m);
    EXPECT_EQ(b.min, Vec3(-2, 0, 0));
    EXPECT_EQ(b.max, Vec3(1, 5, 1));
    EXPECT_EQ(b.Center(), Vec3(-0.5f, 2.5f, 0.5f));
    EXPECT_EQ(ComputeBounds(Mesh()).min, Vec3(0.0f));
}

TEST(Mesh, ValidateAcceptsGoodMesh) {
    Mesh m = QuadAndTriangle();
    ComputeFaceNormals(m);
    ComputeVertexNormals(m);
    EXPECT_NO_THROW(ValidateMesh(m, "good"));
}

void ExpectInvalid(const Mesh& m, const char* why) {
    try {
        ValidateMesh(m, "mesh.obj");
        ADD_FAILURE() << "accepted: " << why;
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("mesh.obj: ", 0), 0u) << e.what();
    }
}

TEST(Mesh, ValidateRejectsBrokenInvariants) {
    Mesh a = QuadAndTriangle();
    a.indices[2] = 99;
    ExpectInvalid(a, "index out of range");
    Mesh b = QuadAndTriangle();
    b.positions[1].x = NAN;
    ExpectInvalid(b, "NaN position");
    Mesh c = QuadAndTriangle();
    c.positions[1].y = INFINITY;
    ExpectInvalid(c, "infinite position");
    Mesh d;
    d.positions = {{0, 0, 0}, {1, 0, 0}};
    d.AddFace({0, 1});
    ExpectInvalid(d, "two corners");
    Mesh e = QuadAndTriangle();
    e.normals.resize(2);
    ExpectInvalid(e, "normal count");
    Mesh f = QuadAndTriangle();
    f.face_start.back() = 5;
    ExpectInvalid(f, "face table");
}

TEST(HalfEdges, ClosedSurfaces) {
    // Cube: V - E + F = 8 - 12 + 6 = 2. Torus 16 x 8: 128 - 256 + 128 = 0 (genus 1).
    HalfEdgeReport cube = AnalyzeHalfEdges(Cube());
    EXPECT_EQ(cube.faces_kept, 6u);
    EXPECT_EQ(cube.faces_rejected, 0u);
    EXPECT_EQ(cube.edges, 12u);
    EXPECT_EQ(cube.boundary_loops, 0u);
    EXPECT_EQ(cube.euler, 2);
    HalfEdgeReport torus = AnalyzeHalfEdges(Torus(16, 8));
    EXPECT_EQ(torus.edges, 256u);
    EXPECT_EQ(torus.euler, 0);
}

TEST(HalfEdges, HolesAndRejectedFaces) {
    // A cube without its +z face: one hole, 8 - 12 + 5 = 1.
    Mesh box = Cube();
    box.indices.resize(box.face_start[5]);
    box.face_start.resize(6);
    HalfEdgeReport open = AnalyzeHalfEdges(box);
    EXPECT_EQ(open.boundary_loops, 1u);
    EXPECT_EQ(open.euler, 1);
    // Three triangles on edge 0-1: the half-edge structure keeps two, refuses the third.
    Mesh fin;
    fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    fin.AddFace({0, 1, 2});
    fin.AddFace({1, 0, 3});
    fin.AddFace({0, 1, 4});
    HalfEdgeReport r = AnalyzeHalfEdges(fin);
    EXPECT_EQ(r.faces_kept, 2u);
    EXPECT_EQ(r.faces_rejected, 1u);
    // Cylinder: the side's two rims and the two caps' rims are four loops (caps have own vertices).
    EXPECT_EQ(AnalyzeHalfEdges(Cylinder(8)).boundary_loops, 4u);
}

}  // namespace
}  // namespace shadelab
