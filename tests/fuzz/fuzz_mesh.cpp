// libFuzzer target: one mesh format through ParseMesh, the parser LoadMesh uses for user files.
// Compiled once per format with SHADELAB_FUZZ_FORMAT = OBJ, OFF, PLY or STL. A mesh that loads
// must satisfy the mesh invariants (ValidateMesh) and survive AnalyzeMesh (shadelab info).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "fuzz_common.h"
#include "scene/mesh_io.h"

namespace {
constexpr shadelab::MeshFormat kFormat = []() {
    using F = shadelab::MeshFormat;
    enum { OBJ, OFF, PLY, STL };
    switch (SHADELAB_FUZZ_FORMAT) {
        case OBJ: return F::Obj;
        case OFF: return F::Off;
        case PLY: return F::Ply;
        default: return F::Stl;
    }
}();
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    shadelab::Mesh mesh;
    try {
        mesh = shadelab::ParseMesh(bytes, kFormat, "fuzz");
    } catch (const shadelab::InputError& e) {
        shadelab::fuzz::Refused(e.what());
        return 0;  // refused: fine
    }
    try {
        shadelab::ValidateMesh(mesh, "fuzz");  // a mesh the parser accepted must be valid
    } catch (const shadelab::InputError& e) {
        std::fprintf(stderr, "accepted mesh breaks an invariant: %s\n", e.what());
        std::abort();
    }
    shadelab::MeshInfo info = shadelab::AnalyzeMesh(mesh);
    shadelab::fuzz::Accepted(std::to_string(info.vertices) + " vertices, " + std::to_string(info.faces) + " faces");
    return 0;
}
