// A polygon mesh as the renderers read it: flat arrays, polygons of any size (not only
// triangles). Loaders build it from validated data; OpenMesh (PolyMesh) is used behind
// mesh_io.cpp and mesh_topology.cpp for topology and writing, and kept out of this header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/math.h"

namespace shadelab {

enum class NormalWeighting {
    Unweighted,    // [Eq 14-37] N_V = sum N_k / |sum N_k|, the textbook's default
    AreaWeighted,  // each face normal weighted by its polygon's area
    AngleWeighted  // each face normal weighted by the polygon's interior angle at the vertex
};

struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;            // one unit normal per vertex (empty until computed)
    std::vector<uint32_t> indices;        // polygon corners, polygon after polygon
    std::vector<uint32_t> face_start;     // polygon f has corners [face_start[f], face_start[f+1])
    std::vector<Vec3> face_normals;       // one unit normal per polygon (Newell's method)

    size_t VertexCount() const { return positions.size(); }
    size_t FaceCount() const { return face_start.empty() ? 0 : face_start.size() - 1; }
    uint32_t FaceSize(size_t f) const { return face_start[f + 1] - face_start[f]; }
    const uint32_t* FaceBegin(size_t f) const { return indices.data() + face_start[f]; }
    size_t TriangleCount() const;  // triangles after fan triangulation: sum (size - 2)

    // Appends a polygon; corners index into positions.
    void AddFace(std::initializer_list<uint32_t> corners);
    void AddFace(const uint32_t* corners, size_t count);
};

// Face normal by Newell's method: robust for non-planar and non-convex polygons. Returns the
// unnormalized vector (its length is twice the projected area); zero for degenerate polygons.
Vec3 NewellNormal(const Mesh& mesh, size_t face);
// The unit face normal flat shading takes: face_normals[face] when the mesh has them, else
// Newell's normal normalized (zero for a degenerate polygon).
Vec3 FaceNormal(const Mesh& mesh, size_t face);

// Recomputes face_normals (unit; zero for degenerate faces).
void ComputeFaceNormals(Mesh& mesh);

// The mesh with each polygon fanned into triangles from its first corner (corners 0, k, k + 1),
// as a GL rasterizer draws it: the same vertices and vertex normals; each triangle's face
// normal its own.
Mesh FanTriangulate(const Mesh& mesh);

// Recomputes per-vertex normals from the face normals. [Eq 14-37] for Unweighted.
// A vertex with no non-degenerate face gets (0, 0, 1).
void ComputeVertexNormals(Mesh& mesh, NormalWeighting weighting = NormalWeighting::Unweighted);

// Axis-aligned bounds.
struct Bounds {
    Vec3 min{0.0f}, max{0.0f};
    Vec3 Center() const { return 0.5f * (min + max); }
};
Bounds ComputeBounds(const Mesh& mesh);

// Checks the mesh's invariants (indices in range, finite positions, sizes consistent); throws
// InputError naming `what` when broken.
void ValidateMesh(const Mesh& mesh, const std::string& what);

}  // namespace shadelab
