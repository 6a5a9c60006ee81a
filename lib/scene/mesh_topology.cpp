#include "scene/mesh_topology.h"

#include <OpenMesh/Core/IO/Options.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <vector>

namespace shadelab {

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

HalfEdgeReport AnalyzeHalfEdges(const Mesh& mesh) {
    HalfEdgeReport r;
    PolyMesh pm;
    std::vector<PolyMesh::VertexHandle> vh;
    vh.reserve(mesh.VertexCount());
    for (const Vec3& p : mesh.positions) vh.push_back(pm.add_vertex(PolyMesh::Point(p.x, p.y, p.z)));
    // add_face reports refused faces on omerr(); we count them instead.
    const bool was_enabled = omerr().is_enabled();
    omerr().disable();
    std::vector<PolyMesh::VertexHandle> corners;
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        corners.clear();
        for (uint32_t k = 0; k < mesh.FaceSize(f); ++k) corners.push_back(vh[mesh.FaceBegin(f)[k]]);
        if (pm.add_face(corners).is_valid()) ++r.faces_kept;
        else ++r.faces_rejected;
    }
    if (was_enabled) omerr().enable();
    r.edges = pm.n_edges();
    r.euler = long(pm.n_vertices()) - long(pm.n_edges()) + long(pm.n_faces());
    for (auto v : pm.vertices())
        if (!pm.is_manifold(v)) ++r.non_manifold_vertices;
    // Holes: walk each chain of boundary half-edges once.
    std::vector<bool> seen(pm.n_halfedges(), false);
    for (auto h : pm.halfedges()) {
        if (!pm.is_boundary(h) || seen[h.idx()]) continue;
        if (pm.is_isolated(pm.from_vertex_handle(h))) continue;
        ++r.boundary_loops;
        for (auto cur = h; !seen[cur.idx()]; cur = pm.next_halfedge_handle(cur)) seen[cur.idx()] = true;
    }
    return r;
}

}  // namespace shadelab
