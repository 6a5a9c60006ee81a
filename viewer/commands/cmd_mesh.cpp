// `shadelab mesh SCENE --out FILE`: the scene's geometry after generation, every object merged
// into one mesh, written by extension (OBJ, OFF, PLY binary or --ascii, binary STL).
#include <cstdio>

#include "commands/commands.h"
#include "core/error.h"
#include "scene/mesh_io.h"

namespace shadelab::cli {

int RunMesh(const MeshArgs& args) {
    MeshFormatFromPath(args.out);  // a bad extension fails before any work
    const Scene scene = LoadSceneArgs(args.scene);
    Mesh merged;
    bool all_normals = true;
    for (const Object& o : scene.objects) {
        if (o.mesh.normals.size() != o.mesh.positions.size()) all_normals = false;
        const uint32_t base = uint32_t(merged.positions.size());
        merged.positions.insert(merged.positions.end(), o.mesh.positions.begin(), o.mesh.positions.end());
        merged.normals.insert(merged.normals.end(), o.mesh.normals.begin(), o.mesh.normals.end());
        for (size_t f = 0; f < o.mesh.FaceCount(); ++f) {
            std::vector<uint32_t> c(o.mesh.FaceBegin(f), o.mesh.FaceBegin(f) + o.mesh.FaceSize(f));
            for (uint32_t& i : c) i += base;
            merged.AddFace(c.data(), c.size());
        }
    }
    if (merged.positions.empty()) throw InputError(scene.source, "the scene has no geometry to write");
    if (merged.face_start.empty()) merged.face_start.push_back(0);
    ComputeFaceNormals(merged);
    if (!all_normals) ComputeVertexNormals(merged, args.scene.options.weighting);
    SaveMesh(merged, args.out, args.ascii);
    std::printf("wrote %s: %zu vertices, %zu faces (%zu triangles) from %zu object%s\n", args.out.c_str(),
                merged.VertexCount(), merged.FaceCount(), merged.TriangleCount(), scene.objects.size(),
                scene.objects.size() == 1 ? "" : "s");
    return 0;
}

}  // namespace shadelab::cli
