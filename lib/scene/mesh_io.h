// Reading and writing mesh files. Readers are strict parsers of our own (OpenMesh's readers are
// not safe on untrusted files, see docs/), reporting "file:line: problem" as InputError; the
// writers go through OpenMesh and write atomically (temporary file + rename).
#pragma once

#include <array>
#include <map>
#include <string>

#include "scene/mesh.h"

namespace shadelab {

enum class MeshFormat { Obj, Off, Ply, Stl };

// The format from the file name's extension (case-insensitive); InputError if none fits.
MeshFormat MeshFormatFromPath(const std::string& path);
bool LooksLikeMeshPath(const std::string& path);

// Loads OBJ, OFF, PLY (ascii, binary little and big endian) or STL (ascii, binary). Normals in
// the file are kept when every vertex has one; otherwise computed by Eq 14-37. Face normals are
// always computed (Newell). Rejects NaN/Inf, out-of-range, zero and repeated indices, faces
// with fewer than three corners, lying or absurd counts, truncation.
Mesh LoadMesh(const std::string& path);
Mesh ParseMesh(const std::string& bytes, MeshFormat format, const std::string& name_for_errors);

// Writes by extension. PLY is written binary unless ascii is asked for.
void SaveMesh(const Mesh& mesh, const std::string& path, bool ascii_ply = false);

// Statistics and validation for `shadelab info`.
struct MeshInfo {
    size_t vertices = 0, faces = 0, triangles = 0;
    std::map<uint32_t, size_t> polygon_sizes;  // corners -> count
    size_t degenerate_faces = 0;               // zero-area (Newell normal ~ 0)
    size_t boundary_edges = 0, non_manifold_edges = 0;
    size_t isolated_vertices = 0, duplicate_vertices = 0;
    bool closed = false;                       // no boundary and no non-manifold edge
    Bounds bounds;
    bool has_file_normals = false;
};
MeshInfo AnalyzeMesh(const Mesh& mesh);

}  // namespace shadelab
