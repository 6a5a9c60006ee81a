// Mesh files: every format loads with the right counts, round trips keep every position and
// polygon, and every bad input of the corpus (tests/data/meshes/bad) is an InputError naming
// the file, never a crash or a hang.
#include "scene/mesh_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/generators.h"

namespace shadelab {
namespace {
namespace fs = std::filesystem;

const std::string kData = std::string(SHADELAB_TEST_DATA) + "/meshes/";

// The corpus cube: [-1,1]^3, vertex i has x from bit 0, y from bit 1, z from bit 2.
Vec3 CubeCorner(int i) { return Vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1); }

std::string ErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

class TempDir {
public:
    TempDir() {
        std::string t = (fs::temp_directory_path() / "shadelab_mesh_io_XXXXXX").string();
        path_ = mkdtemp(t.data());
    }
    ~TempDir() { fs::remove_all(path_); }
    std::string operator/(const std::string& name) const { return (fs::path(path_) / name).string(); }
    size_t FileCount() const { return size_t(std::distance(fs::directory_iterator(path_), fs::directory_iterator())); }

private:
    std::string path_;
};

// ----------------------------------------------------------------------------- valid files

TEST(MeshIo, CubeInEveryFormat) {
    for (const char* name : {"cube.obj", "cube.off", "cube_noff.off", "cube_ascii.ply", "cube_binary_le.ply",
                             "cube_binary_be.ply", "cube_double_int.ply", "cube_short_coords.ply",
                             "cube_normals.obj"}) {
        Mesh m = LoadMesh(kData + name);
        ASSERT_EQ(m.VertexCount(), 8u) << name;
        ASSERT_EQ(m.FaceCount(), 6u) << name;
        EXPECT_EQ(m.TriangleCount(), 12u) << name;
        for (int i = 0; i < 8; ++i) EXPECT_EQ(m.positions[i], CubeCorner(i)) << name << " vertex " << i;
        EXPECT_EQ(m.FaceSize(5), 4u);
        EXPECT_EQ(std::vector<uint32_t>(m.FaceBegin(5), m.FaceBegin(5) + 4), (std::vector<uint32_t>{4, 5, 7, 6})) << name;
        MeshInfo in = AnalyzeMesh(m);
        EXPECT_TRUE(in.closed) << name;
        EXPECT_EQ(in.polygon_sizes.at(4), 6u) << name;
        ASSERT_EQ(m.normals.size(), 8u);
        ASSERT_EQ(m.face_normals.size(), 6u);
        EXPECT_EQ(m.face_normals[5], Vec3(0, 0, 1)) << name;  // +z face, counter-clockwise outside
    }
}

TEST(MeshIo, CubeStlMergesVertices) {
    // 12 triangles with 36 corners; identical corners merge to the 8 cube vertices. The corpus
    // fans each quad (a,b,c,d) into (a,b,c), (a,c,d), so [Eq 14-37] sees
    //   (1,1,1):   in both triangles of +x, +y, +z  -> (2,2,2)/|.| = (1,1,1)/sqrt3
    //   (1,-1,-1): both of +x (1,3,7,5), one of -y (0,1,5,4), one of -z (0,2,3,1)
    //              -> 2(1,0,0) + (0,-1,0) + (0,0,-1) = (2,-1,-1)/sqrt6.
    for (const char* name : {"cube_ascii.stl", "cube_binary.stl"}) {
        Mesh m = LoadMesh(kData + name);
        EXPECT_EQ(m.VertexCount(), 8u) << name;
        EXPECT_EQ(m.FaceCount(), 12u) << name;
        EXPECT_TRUE(AnalyzeMesh(m).closed) << name;
        auto normal_at = [&](Vec3 p) {
            for (size_t v = 0; v < m.VertexCount(); ++v)
                if (m.positions[v] == p) return m.normals[v];
            ADD_FAILURE() << "no vertex at " << p.x << " " << p.y << " " << p.z;
            return Vec3(0.0f);
        };
        const float s3 = 1.0f / std::sqrt(3.0f), s6 = 1.0f / std::sqrt(6.0f);
        EXPECT_NEAR(glm::length(normal_at({1, 1, 1}) - Vec3(s3)), 0.0f, 1e-6f) << name;
        EXPECT_NEAR(glm::length(normal_at({-1, -1, -1}) + Vec3(s3)), 0.0f, 1e-6f) << name;
        EXPECT_NEAR(glm::length(normal_at({1, -1, -1}) - Vec3(2 * s6, -s6, -s6)), 0.0f, 1e-6f) << name;
    }
}

TEST(MeshIo, FileNormalsKept) {
    // cube_normals.obj gives (x, 2y, z) at each corner: kept, normalized by 1/sqrt6.
    Mesh m = LoadMesh(kData + "cube_normals.obj");
    const float s = 1.0f / std::sqrt(6.0f);
    for (int i = 0; i < 8; ++i) {
        Vec3 p = CubeCorner(i);
        EXPECT_NEAR(glm::length(m.normals[i] - Vec3(p.x, 2 * p.y, p.z) * s), 0.0f, 1e-6f) << i;
    }
    EXPECT_TRUE(AnalyzeMesh(m).has_file_normals);
    // NOFF gives (x,y,z)/sqrt3 (which happens to equal Eq 14-37 for the cube).
    Mesh n = LoadMesh(kData + "cube_noff.off");
    EXPECT_NEAR(glm::length(n.normals[7] - Vec3(1.0f / std::sqrt(3.0f))), 0.0f, 1e-6f);
    EXPECT_FALSE(AnalyzeMesh(LoadMesh(kData + "cube.obj")).has_file_normals);
}

TEST(MeshIo, PyramidMixedPolygons) {
    for (const char* name : {"pyramid.obj", "pyramid.off", "pyramid_extra_props.ply"}) {
        Mesh m = LoadMesh(kData + name);
        EXPECT_EQ(m.VertexCount(), 5u) << name;
        EXPECT_EQ(m.FaceCount(), 5u) << name;
        EXPECT_EQ(m.TriangleCount(), 6u) << name;  // 2 + 4 * 1
        MeshInfo in = AnalyzeMesh(m);
        EXPECT_EQ(in.polygon_sizes.at(3), 4u);
        EXPECT_EQ(in.polygon_sizes.at(4), 1u);
        EXPECT_TRUE(in.closed) << name;
        EXPECT_EQ(m.positions[4], Vec3(0, 1, 0)) << name;
        EXPECT_EQ(m.face_normals[0], Vec3(0, -1, 0)) << name;  // base faces down
    }
}

TEST(MeshIo, ObjNegativeIndicesAreRelative) {
    // Each face of pyramid_relative.obj follows its own vertices and names them -n .. -1.
    Mesh rel = LoadMesh(kData + "pyramid_relative.obj");
    Mesh abs = LoadMesh(kData + "pyramid.obj");
    ASSERT_EQ(rel.FaceCount(), abs.FaceCount());
    for (size_t f = 0; f < rel.FaceCount(); ++f) {
        ASSERT_EQ(rel.FaceSize(f), abs.FaceSize(f));
        for (uint32_t k = 0; k < rel.FaceSize(f); ++k)
            EXPECT_EQ(rel.positions[rel.FaceBegin(f)[k]], abs.positions[abs.FaceBegin(f)[k]]) << f << " " << k;
    }
    Mesh m = ParseMesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf -4 -3 -2\n", MeshFormat::Obj, "mem.obj");
    EXPECT_EQ(std::vector<uint32_t>(m.indices), (std::vector<uint32_t>{0, 1, 2}));
}

TEST(MeshIo, OddButLegalMeshesLoad) {
    MeshInfo nm = AnalyzeMesh(LoadMesh(kData + "odd/nonmanifold.obj"));
    EXPECT_EQ(nm.non_manifold_edges, 1u);  // edge 0-1 in three triangles
    EXPECT_FALSE(nm.closed);
    MeshInfo box = AnalyzeMesh(LoadMesh(kData + "odd/open_box.obj"));
    EXPECT_EQ(box.boundary_edges, 4u);
    EXPECT_FALSE(box.closed);
    EXPECT_EQ(AnalyzeMesh(LoadMesh(kData + "odd/isolated_vertices.obj")).isolated_vertices, 2u);
    MeshInfo dup = AnalyzeMesh(LoadMesh(kData + "odd/duplicate_vertices.obj"));
    EXPECT_EQ(dup.duplicate_vertices, 1u);
    EXPECT_EQ(dup.isolated_vertices, 1u);
    MeshInfo df = AnalyzeMesh(LoadMesh(kData + "odd/duplicate_faces.obj"));
    EXPECT_EQ(df.faces, 7u);
    EXPECT_EQ(df.non_manifold_edges, 4u);  // the doubled quad's 4 edges are used 3 times
    Mesh zero = LoadMesh(kData + "odd/zero_area.obj");
    EXPECT_EQ(zero.FaceCount(), 2u);  // zero-area faces are data: kept
    EXPECT_EQ(AnalyzeMesh(zero).degenerate_faces, 1u);
    EXPECT_EQ(zero.face_normals[0], Vec3(0.0f));
}

// ----------------------------------------------------------------------------- round trips

void ExpectSameMesh(const Mesh& a, const Mesh& b, const std::string& what) {
    ASSERT_EQ(a.VertexCount(), b.VertexCount()) << what;
    for (size_t v = 0; v < a.VertexCount(); ++v) ASSERT_EQ(a.positions[v], b.positions[v]) << what << " vertex " << v;
    EXPECT_EQ(a.face_start, b.face_start) << what;
    EXPECT_EQ(a.indices, b.indices) << what;
}

Mesh MixedMesh() {
    // Pentagons, hexagons and quads, a non-convex polygon, awkward float values, an isolated
    // vertex and a zero-area face: everything must come back exactly.
    Mesh m = Polyhedron("dodecahedron", 1.2345678f, Vec3(0.1f, -3.3f, 1e-7f));
    Mesh p = Polyhedron("prism", 0.3f, Vec3(5, 0, 0));
    uint32_t base = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    for (size_t f = 0; f < p.FaceCount(); ++f) {
        std::vector<uint32_t> c(p.FaceBegin(f), p.FaceBegin(f) + p.FaceSize(f));
        for (uint32_t& i : c) i += base;
        m.AddFace(c.data(), c.size());
    }
    base = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {{0, 0, 9}, {2, 0, 9}, {2, 1, 9}, {1, 1, 9}, {1, 2, 9}, {0, 2, 9}});
    m.AddFace({base, base + 1, base + 2, base + 3, base + 4, base + 5});  // L shape
    m.positions.insert(m.positions.end(), {{7, 7, 7}, {8, 7, 7}, {9, 7, 7}, {1e-30f, -0.0f, 3.4e14f}});
    m.AddFace({base + 6, base + 7, base + 8});  // collinear: zero area
    ComputeFaceNormals(m);
    ComputeVertexNormals(m);
    return m;
}

TEST(MeshIo, RoundTripPolygonFormats) {
    TempDir dir;
    const Mesh m = MixedMesh();
    for (const char* name : {"m.obj", "m.off", "m.ply"}) {
        SaveMesh(m, dir / name);
        ExpectSameMesh(m, LoadMesh(dir / name), name);
    }
    SaveMesh(m, dir / "a.ply", /*ascii_ply=*/true);
    EXPECT_EQ(ReadWholeFile(dir / "a.ply").find("format ascii 1.0"), 4u);  // right after "ply\n"
    ExpectSameMesh(m, LoadMesh(dir / "a.ply"), "ascii ply");
    EXPECT_NE(ReadWholeFile(dir / "m.ply").find("format binary_little_endian 1.0"), std::string::npos);
    // OBJ and PLY carry the normals; they come back as written.
    for (const char* name : {"m.obj", "m.ply", "a.ply"}) {
        Mesh r = LoadMesh(dir / name);
        for (size_t v = 0; v < m.VertexCount(); ++v) ASSERT_EQ(r.normals[v], glm::normalize(m.normals[v])) << name << v;
    }
    EXPECT_EQ(dir.FileCount(), 4u);  // no temporary files left behind
}

TEST(MeshIo, RoundTripGeneratedSphereNormals) {
    TempDir dir;
    Mesh s = UvSphere(12, 6);
    SaveMesh(s, dir / "s.obj");
    Mesh r = LoadMesh(dir / "s.obj");
    ExpectSameMesh(s, r, "sphere obj");
    for (size_t v = 0; v < s.VertexCount(); ++v) EXPECT_NEAR(glm::length(r.normals[v] - s.normals[v]), 0.0f, 1e-7f);
}

TEST(MeshIo, RoundTripStlTriangles) {
    // STL holds triangles only: polygons are fan-triangulated; the positions come back exactly
    // and the triangles are the fans (merging may renumber vertices, so compare positions).
    TempDir dir;
    Mesh m = Polyhedron("prism", 1.0f);
    SaveMesh(m, dir / "m.stl");
    EXPECT_EQ(fs::file_size(dir / "m.stl"), 84u + 50u * m.TriangleCount());
    Mesh r = LoadMesh(dir / "m.stl");
    EXPECT_EQ(r.VertexCount(), m.VertexCount());
    ASSERT_EQ(r.FaceCount(), m.TriangleCount());
    size_t t = 0;
    for (size_t f = 0; f < m.FaceCount(); ++f) {
        const uint32_t* c = m.FaceBegin(f);
        for (uint32_t k = 1; k + 1 < m.FaceSize(f); ++k, ++t) {
            const uint32_t* rc = r.FaceBegin(t);
            EXPECT_EQ(r.positions[rc[0]], m.positions[c[0]]);
            EXPECT_EQ(r.positions[rc[1]], m.positions[c[k]]);
            EXPECT_EQ(r.positions[rc[2]], m.positions[c[k + 1]]);
        }
    }
    EXPECT_TRUE(AnalyzeMesh(r).closed);
}

TEST(MeshIo, SaveFailuresLeaveTargetUntouched) {
    TempDir dir;
    const std::string target = dir / "keep.obj";
    WriteFileAtomically(target, std::string("old contents\n"));
    Mesh bad = Cube();
    bad.indices[0] = 1000;
    EXPECT_NE(ErrorOf([&] { SaveMesh(bad, target); }).find(target), std::string::npos);
    EXPECT_EQ(ReadWholeFile(target), "old contents\n");
    EXPECT_NE(ErrorOf([&] { SaveMesh(Cube(), dir / "x.xyz"); }).find("unknown mesh format"), std::string::npos);
    EXPECT_NE(ErrorOf([&] { SaveMesh(Cube(), dir / "no/such/dir/x.obj"); }), "");
    Mesh huge = Cube();
    huge.positions[3].y = 3.4e37f;  // the readers refuse |x| > 1e15, so the writers do too
    EXPECT_NE(ErrorOf([&] { SaveMesh(huge, dir / "huge.ply"); }).find("too large"), std::string::npos);
    EXPECT_EQ(dir.FileCount(), 1u);
}

// ----------------------------------------------------------------------------- bad input

TEST(MeshIo, EveryBadCorpusFileIsAnInputErrorNamingIt) {
    size_t n = 0;
    for (const auto& entry : fs::directory_iterator(kData + "bad")) {
        const std::string path = entry.path().string();
        std::string e = ErrorOf([&] { LoadMesh(path); });
        ASSERT_NE(e, "") << path << " was accepted";
        EXPECT_EQ(e.rfind(path + ":", 0), 0u) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
        ++n;
    }
    EXPECT_GE(n, 45u);
}

struct BadCase {
    const char* file;
    const char* message;  // expected in the error (with the line for text formats)
};

TEST(MeshIo, BadCorpusMessages) {
    const BadCase cases[] = {
        {"empty.obj", "empty.obj: empty file"},
        {"garbage.ply", "garbage.ply:1: not a PLY file"},
        {"truncated_binary.ply", "truncated_binary.ply: byte 365: face 4: file ends early"},
        {"ply_lies_more_vertices.ply", "ply_lies_more_vertices.ply:18: vertex 8"},
        {"ply_lies_fewer_faces.ply", "ply_lies_fewer_faces.ply:23: data after the last element"},
        {"ply_binary_big_count.ply", "only 198 bytes follow the header"},
        {"ply_2gb_count.ply", "2147483648 vertex elements is more than the limit of 50 million"},
        {"ply_nan.ply", "byte 200: vertex 0: coordinate is NaN"},
        {"obj_index_zero.obj", "obj_index_zero.obj:10: vertex index 0"},
        {"obj_index_negative_out_of_range.obj", ":10: vertex index -9 is out of range (8 defined so far)"},
        {"obj_index_out_of_range.obj", ":10: vertex index 9 is out of range"},
        {"obj_face_two_vertices.obj", ":10: face has 2 corners"},
        {"obj_repeated_corner.obj", ":10: face uses vertex 1 twice"},
        {"obj_nan.obj", "obj_nan.obj:1: coordinate is NaN"},
        {"obj_inf.obj", "obj_inf.obj:2: coordinate is infinite"},
        {"obj_1e30.obj", ":2: coordinate 1e+30 is too large"},
        {"off_2gb_count.off", ":2: 2147483648 vertices is more than the limit"},
        {"off_999999999.off", ":2: 999999999 vertices is more than the limit"},
        {"off_negative_valence.off", ":6: face 0: negative vertex count -3"},
        {"off_header_lies_more.off", ":16: file ends after 6 of 7 faces"},
        {"off_header_lies_fewer.off", ":16: data after the last face"},
        {"off_valence_exceeds_line.off", ":6: face 0 says 1000000 corners"},
        {"stl_binary_count_lies.stl", "byte 80: binary STL header says 13 triangles"},
        {"stl_binary_inf.stl", "byte 84: triangle 0: coordinate is infinite"},
        {"stl_truncated.stl", "stl_truncated.stl:18:"},
        {"directory.obj", "directory.obj: is a directory"},
        {"points_only.off", "points_only.off: contains no faces"},
    };
    for (const BadCase& c : cases) {
        std::string e = ErrorOf([&] { LoadMesh(kData + "bad/" + c.file); });
        EXPECT_NE(e.find(c.message), std::string::npos) << c.file << ": " << e;
    }
}

TEST(MeshIo, MissingAndUnreadableFiles) {
    EXPECT_EQ(ErrorOf([] { LoadMesh("/no/such/file.obj"); }), "/no/such/file.obj: no such file");
    EXPECT_NE(ErrorOf([] { LoadMesh(kData + "cube.xyz"); }), "");
    if (geteuid() == 0) GTEST_SKIP() << "root can read a chmod 000 file";
    TempDir dir;
    const std::string p = dir / "locked.obj";
    WriteFileAtomically(p, ReadWholeFile(kData + "cube.obj"));
    chmod(p.c_str(), 0);
    EXPECT_NE(ErrorOf([&] { LoadMesh(p); }).find(p), std::string::npos);
}

TEST(MeshIo, EveryPrefixOfABinaryFileIsRefused) {
    // Cutting a binary PLY or STL anywhere must give an error, never a crash or a short mesh.
    for (const char* name : {"cube_binary_le.ply", "cube_binary_be.ply", "pyramid_extra_props.ply", "cube_binary.stl"}) {
        const std::string full = ReadWholeFile(kData + name);
        const MeshFormat f = MeshFormatFromPath(name);
        for (size_t n = 0; n < full.size(); ++n)
            EXPECT_NE(ErrorOf([&] { ParseMesh(full.substr(0, n), f, name); }), "") << name << " cut at " << n;
        EXPECT_NO_THROW(ParseMesh(full, f, name));
    }
}

TEST(MeshIo, RandomMutationsNeverCrash) {
    // Byte mutations of every valid file: either a valid mesh or an InputError, nothing else.
    std::mt19937 rng(20261214);
    const char* names[] = {"cube.obj", "cube_normals.obj", "pyramid.off", "cube_noff.off", "cube_ascii.ply",
                           "cube_binary_le.ply", "cube_binary_be.ply", "pyramid_extra_props.ply",
                           "cube_ascii.stl", "cube_binary.stl"};
    const char interesting[] = {'0', '9', '-', ' ', '\n', '/', '.', 'e', 'n', '\0', '\xff', '#', 'f', 'v'};
    size_t accepted = 0, refused = 0;
    for (const char* name : names) {
        const std::string orig = ReadWholeFile(kData + name);
        const MeshFormat f = MeshFormatFromPath(name);
        for (int trial = 0; trial < 400; ++trial) {
            std::string s = orig;
            int edits = 1 + int(rng() % 4);
            for (int e = 0; e < edits; ++e) {
                size_t at = rng() % s.size();
                switch (rng() % 4) {
                    case 0: s[at] = char(rng()); break;
                    case 1: s[at] = interesting[rng() % sizeof interesting]; break;
                    case 2: s.erase(at, 1 + rng() % 8); break;
                    case 3: s.insert(at, 1, interesting[rng() % sizeof interesting]); break;
                }
                if (s.empty()) s = "x";
            }
            try {
                Mesh m = ParseMesh(s, f, name);
                ValidateMesh(m, name);
                ASSERT_EQ(m.normals.size(), m.VertexCount());
                ASSERT_EQ(m.face_normals.size(), m.FaceCount());
                for (const Vec3& p : m.positions) ASSERT_LE(std::fabs(p.x) + std::fabs(p.y) + std::fabs(p.z), 3e15f);
                ++accepted;
            } catch (const InputError&) {
                ++refused;
            }
        }
    }
    EXPECT_GT(refused, 0u);
    EXPECT_GT(accepted, 0u);
}

TEST(MeshIo, InMemoryErrorsCarryLineNumbers) {
    auto err = [](const std::string& text, MeshFormat f) { return ErrorOf([&] { ParseMesh(text, f, "t"); }); };
    EXPECT_EQ(err("v 0 0 0\nv 1 0 0\n\n# c\nv 0 1 0\nf 1 2 0\n", MeshFormat::Obj), "t:6: vertex index 0 (OBJ indices start at 1)");
    EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n", MeshFormat::Obj),
              "t:4: texture coordinate index 1 is out of range (0 defined so far)");
    EXPECT_EQ(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nbogus 1 2\n", MeshFormat::Obj),
              "t:5: unknown statement 'bogus' (not an OBJ file?)");
    EXPECT_EQ(err("v 0 0 0\nv 1 0 x\n", MeshFormat::Obj), "t:2: 'x' is not a number");
    EXPECT_EQ(err("# only a comment\n", MeshFormat::Obj), "t: contains no vertices");
    EXPECT_EQ(err("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", MeshFormat::Off), "t:6: face 0: face uses vertex 1 twice");
    EXPECT_EQ(err("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::Off), "");
    EXPECT_EQ(err("PLY\n", MeshFormat::Ply), "t:1: not a PLY file (it does not start with 'ply')");
    EXPECT_EQ(err("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n0 0\n1 0\n0 1\n",
                  MeshFormat::Ply), "t:3: vertex element lacks x, y or z");
    EXPECT_EQ(err("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", MeshFormat::Ply),
              "t:4: unknown type 'quad'");
    EXPECT_EQ(err("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n",
                  MeshFormat::Stl), "t:8: file ends inside a solid (truncated: no 'endsolid')");
}

TEST(MeshIo, ObjDisagreeingNormalsFallBackToEq14_37) {
    // Vertex 1 is given normal 1 in one face and normal 2 in the next (then normal 1 again, the
    // case that once read out of bounds): per-vertex normals cannot hold that, so all normals
    // are computed by Eq 14-37 instead. The square z = 0 split in two: every normal is +z.
    Mesh m = ParseMesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvn 1 0 0\n"
                       "f 1//1 2//1 3//1\nf 1//2 3//1 4//1\nf 1//1 3//1 4//1\n", MeshFormat::Obj, "t.obj");
    for (const Vec3& n : m.normals) EXPECT_EQ(n, Vec3(0, 0, 1));
    EXPECT_FALSE(AnalyzeMesh(m).has_file_normals);
}

TEST(MeshIo, StlCollapsedCornersKeepTheirFacet) {
    // A facet with two identical corners is a zero-area polygon: kept, with its own vertex copy
    // so no polygon repeats a vertex.
    Mesh m = ParseMesh("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 0\n"
                       "endloop\nendfacet\nendsolid x\n", MeshFormat::Stl, "t.stl");
    EXPECT_EQ(m.FaceCount(), 1u);
    EXPECT_EQ(m.VertexCount(), 3u);
    EXPECT_EQ(AnalyzeMesh(m).degenerate_faces, 1u);
    EXPECT_EQ(AnalyzeMesh(m).duplicate_vertices, 1u);
}

TEST(MeshIo, FormatFromPath) {
    EXPECT_EQ(MeshFormatFromPath("a/b.OBJ"), MeshFormat::Obj);
    EXPECT_EQ(MeshFormatFromPath("x.off"), MeshFormat::Off);
    EXPECT_EQ(MeshFormatFromPath("x.Ply"), MeshFormat::Ply);
    EXPECT_EQ(MeshFormatFromPath("x.stl"), MeshFormat::Stl);
    EXPECT_FALSE(LooksLikeMeshPath("scene.json"));
    EXPECT_FALSE(LooksLikeMeshPath("dir.obj/file"));
    EXPECT_FALSE(LooksLikeMeshPath("bench-sphere"));
}

}  // namespace
}  // namespace shadelab
