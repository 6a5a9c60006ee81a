// `shadelab info FILE`: statistics and validation of a mesh file, a scene JSON or a built-in
// scene. A mesh that loads is valid; its oddities (holes, non-manifold edges, degenerate faces,
// isolated or duplicate vertices) are counted, not rejected.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "core/error.h"
#include "scene/mesh_io.h"
#include "scene/mesh_topology.h"
#include "scene/scene_loader.h"

namespace shadelab::cli {
namespace {

std::string V3(const Vec3& v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
    return buf;
}

// The format and, for PLY and STL, the encoding (the file has already loaded, so it is valid).
std::string FormatName(const std::string& path) {
    const MeshFormat f = MeshFormatFromPath(path);
    std::string head(512, '\0');
    std::ifstream in(path, std::ios::binary);
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(size_t(in.gcount()));
    switch (f) {
        case MeshFormat::Obj: return "OBJ";
        case MeshFormat::Off: return "OFF";
        case MeshFormat::Ply:
            for (const char* enc : {"binary_little_endian", "binary_big_endian", "ascii"})
                if (head.find(std::string("format ") + enc) != std::string::npos) return std::string("PLY (") + enc + ")";
            return "PLY";
        case MeshFormat::Stl: {
            std::error_code ec;
            const uintmax_t size = std::filesystem::file_size(path, ec);
            uint32_t n = 0;
            if (head.size() >= 84) std::memcpy(&n, head.data() + 80, 4);
            return !ec && head.size() >= 84 && size == 84 + 50 * uintmax_t(n) ? "STL (binary)" : "STL (ascii)";
        }
    }
    return "?";
}

// Faces with the same set of corners as an earlier face (in any order or orientation).
size_t DuplicateFaces(const Mesh& m) {
    std::vector<std::vector<uint32_t>> keys(m.FaceCount());
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        keys[f].assign(m.FaceBegin(f), m.FaceBegin(f) + m.FaceSize(f));
        std::sort(keys[f].begin(), keys[f].end());
    }
    std::sort(keys.begin(), keys.end());
    size_t n = 0;
    for (size_t f = 1; f < keys.size(); ++f)
        if (keys[f] == keys[f - 1]) ++n;
    return n;
}

void PrintMeshStats(const Mesh& mesh, const std::string& indent) {
    const MeshInfo in = AnalyzeMesh(mesh);
    std::printf("%svertices: %zu\n", indent.c_str(), in.vertices);
    std::printf("%sfaces: %zu\n", indent.c_str(), in.faces);
    std::printf("%striangles: %zu\n", indent.c_str(), in.triangles);
    std::string hist;
    size_t corners = 0;
    for (const auto& [size, count] : in.polygon_sizes) {
        if (!hist.empty()) hist += ", ";
        hist += std::to_string(size) + "-gons: " + std::to_string(count);
        corners += size * count;
    }
    std::printf("%spolygon sizes: %s\n", indent.c_str(), hist.empty() ? "none" : hist.c_str());
    if (in.faces > 0)
        std::printf("%spolygon size min/mean/max: %u / %.3f / %u\n", indent.c_str(),
                    in.polygon_sizes.begin()->first, double(corners) / double(in.faces),
                    in.polygon_sizes.rbegin()->first);
    std::printf("%sbounds: min %s max %s\n", indent.c_str(), V3(in.bounds.min).c_str(), V3(in.bounds.max).c_str());
    std::printf("%sclosed: %s\n", indent.c_str(), in.closed ? "yes" : "no");
    std::printf("%sboundary edges: %zu\n", indent.c_str(), in.boundary_edges);
    std::printf("%snon-manifold edges: %zu\n", indent.c_str(), in.non_manifold_edges);
    std::printf("%sdegenerate faces: %zu\n", indent.c_str(), in.degenerate_faces);
    std::printf("%sduplicate faces: %zu\n", indent.c_str(), DuplicateFaces(mesh));
    std::printf("%sisolated vertices: %zu\n", indent.c_str(), in.isolated_vertices);
    std::printf("%sduplicate vertices: %zu\n", indent.c_str(), in.duplicate_vertices);
    const HalfEdgeReport he = AnalyzeHalfEdges(mesh);
    std::printf("%shalf-edge mesh (OpenMesh): %zu faces kept, %zu rejected, %zu edges, %zu holes, "
                "%zu non-manifold vertices, Euler characteristic %ld\n",
                indent.c_str(), he.faces_kept, he.faces_rejected, he.edges, he.boundary_loops,
                he.non_manifold_vertices, he.euler);
    std::printf("%snormals: %s\n", indent.c_str(),
                mesh.normals.empty()      ? "none"
                : in.has_file_normals     ? "given (from the file or analytic; they differ from Eq 14-37)"
                                          : "Eq 14-37 (unweighted average of face normals, or equal to it)");
}

const char* LightKindName(LightKind k) {
    switch (k) {
        case LightKind::Point: return "point";
        case LightKind::Directional: return "directional";
        case LightKind::Area: return "area";
    }
    return "?";
}

void PrintScene(const Scene& s) {
    std::printf("scene: %s\n", s.name.c_str());
    std::printf("source: %s\n", s.source.c_str());
    std::printf("image: %dx%d\n", s.width, s.height);
    const Camera& c = s.camera;
    std::printf("camera: %s eye %s target %s up %s", c.projection == Projection::Perspective ? "perspective" : "orthographic",
                V3(c.eye).c_str(), V3(c.target).c_str(), V3(c.up).c_str());
    if (c.projection == Projection::Perspective) std::printf(" fovy %.6g deg", c.fovy_degrees);
    else std::printf(" height %.6g", c.ortho_height);
    std::printf(" near %.6g far %.6g\n", c.near_plane, c.far_plane);
    std::printf("ambient Ia: %s\n", V3(s.ambient).c_str());
    std::printf("specular: %s\n", s.specular == SpecularModel::Phong ? "phong (V.R)" : "blinn (N.H)");
    std::printf("lights: %zu\n", s.lights.size());
    for (size_t i = 0; i < s.lights.size(); ++i) {
        const Light& l = s.lights[i];
        std::printf("  light %zu%s%s: %s", i, l.name.empty() ? "" : " ", l.name.c_str(), LightKindName(l.kind));
        if (l.kind == LightKind::Directional) std::printf(" direction %s", V3(l.direction).c_str());
        else std::printf(" position %s", V3(l.position).c_str());
        std::printf(" intensity %s", V3(l.intensity).c_str());
        if (l.kind == LightKind::Area) std::printf(" edges %s %s samples %d", V3(l.edge_u).c_str(), V3(l.edge_v).c_str(), l.samples);
        if (l.attenuation.enabled)
            std::printf(" attenuation a0 %.6g a1 %.6g a2 %.6g", l.attenuation.a0, l.attenuation.a1, l.attenuation.a2);
        std::printf("\n");
    }
    std::printf("objects: %zu\n", s.objects.size());
    size_t v = 0;
    for (size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        const Material& m = o.material;
        std::printf("  object %zu: %s\n", i, o.name.c_str());
        std::printf("    material: color %s ka %.6g kd %.6g ks %.6g n %.6g", V3(m.color).c_str(), m.k_a, m.k_d, m.k_s, m.n);
        if (m.reflectivity > 0 || m.transparency > 0)
            std::printf(" reflectivity %.6g transparency %.6g ior %.6g", m.reflectivity, m.transparency, m.ior);
        std::printf("\n");
        if (o.exact_sphere)
            std::printf("    exact sphere: center %s radius %.6g%s\n", V3(o.exact_sphere->center).c_str(),
                        o.exact_sphere->radius, o.trace_exact ? " (ray traced exactly)" : "");
        if (o.exact_plane)
            std::printf("    exact plane: point %s normal %s%s\n", V3(o.exact_plane->point).c_str(),
                        V3(o.exact_plane->normal).c_str(), o.trace_exact ? " (ray traced exactly)" : "");
        PrintMeshStats(o.mesh, "    ");
        v += o.mesh.VertexCount();
    }
    std::printf("total: %zu vertices, %zu polygons, %zu triangles\n", v, s.PolygonCount(), s.TriangleCount());
}

}  // namespace

int RunInfo(const InfoArgs& args) {
    if (LooksLikeMeshPath(args.file)) {
        Mesh mesh = LoadMesh(args.file);
        std::printf("file: %s\n", args.file.c_str());
        std::printf("format: %s\n", FormatName(args.file).c_str());
        PrintMeshStats(mesh, "");
        return 0;
    }
    PrintScene(LoadScene(args.file));
    return 0;
}

}  // namespace shadelab::cli
