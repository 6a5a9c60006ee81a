// Temporary stand-in: the strict parsers and writers land next.
#include "scene/mesh_io.h"

#include <algorithm>
#include <cctype>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab {

MeshFormat MeshFormatFromPath(const std::string& path) {
    std::string ext;
    size_t dot = path.find_last_of('.');
    if (dot != std::string::npos && path.find('/', dot) == std::string::npos) ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == "obj") return MeshFormat::Obj;
    if (ext == "off") return MeshFormat::Off;
    if (ext == "ply") return MeshFormat::Ply;
    if (ext == "stl") return MeshFormat::Stl;
    throw InputError(path, "unknown mesh format (expected .obj, .off, .ply or .stl)");
}

bool LooksLikeMeshPath(const std::string& path) {
    try {
        MeshFormatFromPath(path);
        return true;
    } catch (const InputError&) {
        return false;
    }
}

Mesh ParseMesh(const std::string&, MeshFormat, const std::string& name_for_errors) {
    throw InputError(name_for_errors, "mesh loading not implemented yet");
}

Mesh LoadMesh(const std::string& path) {
    MeshFormat format = MeshFormatFromPath(path);
    return ParseMesh(ReadWholeFile(path), format, path);
}

void SaveMesh(const Mesh&, const std::string& path, bool) {
    MeshFormatFromPath(path);
    throw InputError(path, "mesh writing not implemented yet");
}

MeshInfo AnalyzeMesh(const Mesh& mesh) {
    MeshInfo info;
    info.vertices = mesh.VertexCount();
    info.faces = mesh.FaceCount();
    info.triangles = mesh.TriangleCount();
    for (size_t f = 0; f < mesh.FaceCount(); ++f) ++info.polygon_sizes[mesh.FaceSize(f)];
    info.bounds = ComputeBounds(mesh);
    return info;
}

}  // namespace shadelab
