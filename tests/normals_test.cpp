// Face normals (Newell) and vertex normals (Eq 14-37 and the weighted variants) against values
// computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/generators.h"
#include "scene/mesh.h"

namespace shadelab {
namespace {

void ExpectVec(const Vec3& got, const Vec3& want, float tol = 1e-6f) {
    EXPECT_NEAR(got.x, want.x, tol) << "got (" << got.x << ", " << got.y << ", " << got.z << ")";
    EXPECT_NEAR(got.y, want.y, tol) << "got (" << got.x << ", " << got.y << ", " << got.z << ")";
    EXPECT_NEAR(got.z, want.z, tol) << "got (" << got.x << ", " << got.y << ", " << got.z << ")";
}

TEST(VertexNormals, Eq14_37AtCubeCorner) {
    // [Eq 14-37] The corner (1,1,1) of the cube [-1,1]^3 touches the +x, +y and +z faces:
    // N_V = ((1,0,0) + (0,1,0) + (0,0,1)) / |...| = (1,1,1)/sqrt(3).
    Mesh cube = Cube(2.0f);
    const float s = 1.0f / std::sqrt(3.0f);
    ASSERT_EQ(cube.positions[7], Vec3(1.0f, 1.0f, 1.0f));
    ExpectVec(cube.normals[7], Vec3(s, s, s));
    ExpectVec(cube.normals[0], Vec3(-s, -s, -s));
    // Recomputing gives the same, and every corner's normal is its position / sqrt(3).
    ComputeVertexNormals(cube, NormalWeighting::Unweighted);
    for (size_t v = 0; v < 8; ++v) ExpectVec(cube.normals[v], cube.positions[v] * s);
}

// A fan of three triangles around the origin with different areas and corner angles:
//   A: (0,0,0) (2,0,0) (0,2,0)  normal +z, area 2,   angle at origin pi/2
//   B: (0,0,0) (0,1,0) (0,1,1)  normal +x, area 1/2, angle at origin pi/4
//   C: (0,0,0) (0,0,3) (3,0,3)  normal +y, area 9/2, angle at origin pi/4
// (normals: (2,0,0)x(0,2,0) = (0,0,4); (0,1,0)x(0,1,1) = (1,0,0); (0,0,3)x(3,0,3) = (0,9,0)).
Mesh IrregularFan() {
    Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 3}, {3, 0, 3}};
    m.AddFace({0, 1, 2});
    m.AddFace({0, 3, 4});
    m.AddFace({0, 5, 6});
    ComputeFaceNormals(m);
    return m;
}

TEST(VertexNormals, FanFaceNormals) {
    Mesh m = IrregularFan();
    ExpectVec(m.face_normals[0], {0, 0, 1});
    ExpectVec(m.face_normals[1], {1, 0, 0});
    ExpectVec(m.face_normals[2], {0, 1, 0});
    // Newell's vector has length twice the area: 4, 1, 9.
    EXPECT_NEAR(glm::length(NewellNormal(m, 0)), 4.0f, 1e-6f);
    EXPECT_NEAR(glm::length(NewellNormal(m, 1)), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(NewellNormal(m, 2)), 9.0f, 1e-6f);
}

TEST(VertexNormals, UnweightedFan) {
    // [Eq 14-37] (0,0,1) + (1,0,0) + (0,1,0) = (1,1,1), normalized (1,1,1)/sqrt3.
    Mesh m = IrregularFan();
    ComputeVertexNormals(m, NormalWeighting::Unweighted);
    const float s = 1.0f / std::sqrt(3.0f);
    ExpectVec(m.normals[0], {s, s, s});
}

TEST(VertexNormals, AreaWeightedFan) {
    // 2 (0,0,1) + 0.5 (1,0,0) + 4.5 (0,1,0) = (0.5, 4.5, 2); |.| = sqrt(0.25 + 20.25 + 4) = sqrt(24.5).
    Mesh m = IrregularFan();
    ComputeVertexNormals(m, NormalWeighting::AreaWeighted);
    const float L = std::sqrt(24.5f);
    ExpectVec(m.normals[0], {0.5f / L, 4.5f / L, 2.0f / L});
    // A vertex of one face only gets that face's normal.
    ExpectVec(m.normals[6], {0, 1, 0});
}

TEST(VertexNormals, AngleWeightedFan) {
    // pi/2 (0,0,1) + pi/4 (1,0,0) + pi/4 (0,1,0) = (pi/4)(1, 1, 2); normalized (1,1,2)/sqrt6.
    Mesh m = IrregularFan();
    ComputeVertexNormals(m, NormalWeighting::AngleWeighted);
    const float s = 1.0f / std::sqrt(6.0f);
    ExpectVec(m.normals[0], {s, s, 2 * s});
}

TEST(VertexNormals, AngleWeightedReflexCorner) {
    // An L-shaped hexagon in z = 0 (area 3) plus a triangle in x = 0 sharing corner (1,1,0),
    // where the hexagon's interior angle is reflex (3pi/2):
    //   hexagon (0,0)(2,0)(2,1)(1,1)(1,2)(0,2): normal +z, angle at (1,1) = 3pi/2
    //   triangle (1,1,0) (1,1,1) (1,0,0): (0,0,1)x(0,-1,0) = (1,0,0), angle pi/2
    // Angle-weighted: 3pi/2 (0,0,1) + pi/2 (1,0,0) ~ (1, 0, 3)/sqrt10.
    Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {1, 1, 1}, {1, 0, 0}};
    m.AddFace({0, 1, 2, 3, 4, 5});
    m.AddFace({3, 6, 7});
    ComputeFaceNormals(m);
    EXPECT_NEAR(NewellNormal(m, 0).z, 6.0f, 1e-6f);  // twice the area 3
    ExpectVec(m.face_normals[1], {1, 0, 0});
    ComputeVertexNormals(m, NormalWeighting::AngleWeighted);
    const float s = 1.0f / std::sqrt(10.0f);
    ExpectVec(m.normals[3], {s, 0, 3 * s});
}

TEST(Newell, NonPlanarQuad) {
    // P0 (0,0,0), P1 (1,0,0), P2 (1,1,1), P3 (0,1,0). Newell, edges (i, i+1):
    //   Nx = sum (yi - yj)(zi + zj) = 0 + (0-1)(0+1) + 0 + 0           = -1
    //   Ny = sum (zi - zj)(xi + xj) = 0 + (0-1)(1+1) + (1-0)(1+0) + 0  = -1
    //   Nz = sum (xi - xj)(yi + yj) = 0 + 0 + (1-0)(1+1) + 0           =  2
    // (equal to the cross product of the diagonals (P2-P0) x (P3-P1) = (1,1,1)x(-1,1,0)).
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}};
    m.AddFace({0, 1, 2, 3});
    ExpectVec(NewellNormal(m, 0), {-1, -1, 2});
    ComputeFaceNormals(m);
    const float s = 1.0f / std::sqrt(6.0f);
    ExpectVec(m.face_normals[0], {-s, -s, 2 * s});
}

TEST(Newell, NonConvexAndOrientation) {
    // The L-shaped hexagon of area 3: Newell z = 2 * 3; reversed winding flips the sign.
    Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    m.AddFace({0, 1, 2, 3, 4, 5});
    m.AddFace({5, 4, 3, 2, 1, 0});
    ExpectVec(NewellNormal(m, 0), {0, 0, 6});
    ExpectVec(NewellNormal(m, 1), {0, 0, -6});
}

TEST(Newell, DegenerateFaceHasZeroNormal) {
    // Collinear triangle: zero area, zero normal; its vertices fall back to (0,0,1) when no
    // other face touches them, and it does not disturb the normals of a neighbour.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}};
    m.AddFace({0, 1, 2});
    m.AddFace({0, 3, 1});  // (0,0,1)x(1,0,0) = (0,1,0)
    ComputeFaceNormals(m);
    ExpectVec(m.face_normals[0], {0, 0, 0});
    ExpectVec(m.face_normals[1], {0, 1, 0});
    ComputeVertexNormals(m);
    ExpectVec(m.normals[2], {0, 0, 1});
    ExpectVec(m.normals[0], {0, 1, 0});
}

TEST(Newell, LargeOffsetStaysAccurate) {
    // A unit right triangle far from the origin: Newell in double keeps the normal exact.
    Mesh m;
    const float o = 1e5f;
    m.positions = {{o, o, o}, {o + 1, o, o}, {o, o + 1, o}};
    m.AddFace({0, 1, 2});
    ComputeFaceNormals(m);
    ExpectVec(m.face_normals[0], {0, 0, 1});
}

}  // namespace
}  // namespace shadelab
