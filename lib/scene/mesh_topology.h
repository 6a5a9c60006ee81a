// The mesh's topology as OpenMesh's half-edge structure (PolyMesh) sees it. The flat Mesh holds
// any polygon soup the readers accept; a half-edge mesh holds only faces that keep every edge
// manifold, so this also tells which faces other half-edge tools would refuse.
#pragma once

#include <cstddef>

#include "scene/mesh.h"

namespace shadelab {

struct HalfEdgeReport {
    size_t faces_kept = 0;        // faces OpenMesh's add_face accepted
    size_t faces_rejected = 0;    // refused: complex (non-manifold) edge or vertex, or a flipped neighbour
    size_t edges = 0;             // edges of the half-edge mesh
    size_t boundary_loops = 0;    // holes: closed chains of boundary half-edges
    size_t non_manifold_vertices = 0;
    long euler = 0;               // V - E + F of the half-edge mesh (2 for a closed sphere, 0 for a torus)
};

// Builds an OpenMesh PolyMesh from the mesh with add_vertex / add_face, in face order.
HalfEdgeReport AnalyzeHalfEdges(const Mesh& mesh);

}  // namespace shadelab
