#include "scene/generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.h"

namespace shadelab {
namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckCount(int value, int lo, int hi, const char* shape, const char* what) {
    if (value < lo || value > hi)
        throw InputError(shape, std::string(what) + " = " + std::to_string(value) +
                                    " is out of range [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
}

void CheckSize(float value, const char* shape, const char* what) {
    if (!(value > 0.0f) || !IsFinite(value) || value > 1e15f)
        throw InputError(shape, std::string(what) + " must be a positive finite number");
}

// Appends a polygon, reversing its corners if its Newell normal points against `outward`, so
// every generated polygon winds counter-clockwise seen from outside.
void AddOriented(Mesh& mesh, std::vector<uint32_t> corners, const Vec3& outward) {
    mesh.AddFace(corners.data(), corners.size());
    size_t f = mesh.FaceCount() - 1;
    if (glm::dot(NewellNormal(mesh, f), outward) < 0.0f) {
        std::reverse(corners.begin(), corners.end());
        std::copy(corners.begin(), corners.end(), mesh.indices.begin() + mesh.face_start[f]);
    }
}

// Outward direction of a face of a convex solid centred at `center`: from the centre to the
// face's centroid.
Vec3 CentroidDirection(const Mesh& mesh, const std::vector<uint32_t>& corners, const Vec3& center) {
    Vec3 c(0.0f);
    for (uint32_t i : corners) c += mesh.positions[i];
    return c / float(corners.size()) - center;
}

void AddConvexFace(Mesh& mesh, std::vector<uint32_t> corners, const Vec3& center) {
    Vec3 out = CentroidDirection(mesh, corners, center);
    AddOriented(mesh, std::move(corners), out);
}

// Normals set from the analytic direction (p - center) / |p - center|.
void RadialNormals(Mesh& mesh, const Vec3& center) {
    mesh.normals.resize(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v)
        mesh.normals[v] = glm::normalize(mesh.positions[v] - center);
}

// The 12 vertices and 20 faces of the unit-circumradius icosahedron.
void UnitIcosahedron(std::vector<DVec3>& verts, std::vector<std::array<uint32_t, 3>>& faces) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    verts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (DVec3& v : verts) v = glm::normalize(v);
    // Counter-clockwise seen from outside.
    faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
}

// Orders the corners of a planar convex face counter-clockwise about `normal`.
void SortAround(std::vector<uint32_t>& corners, const std::vector<DVec3>& pos, const DVec3& normal) {
    DVec3 c(0.0);
    for (uint32_t i : corners) c += pos[i];
    c /= double(corners.size());
    DVec3 u = glm::normalize(pos[corners[0]] - c);
    DVec3 w = glm::cross(normal, u);
    std::sort(corners.begin(), corners.end(), [&](uint32_t a, uint32_t b) {
        DVec3 da = pos[a] - c, db = pos[b] - c;
        return std::atan2(glm::dot(da, w), glm::dot(da, u)) <
               std::atan2(glm::dot(db, w), glm::dot(db, u));
    });
}

Mesh FromConvex(const std::vector<DVec3>& unit_verts, const std::vector<std::vector<uint32_t>>& faces,
                float radius, const Vec3& center) {
    Mesh m;
    for (const DVec3& v : unit_verts) m.positions.push_back(center + radius * Vec3(v));
    for (const auto& f : faces) AddConvexFace(m, f, center);
    ComputeFaceNormals(m);
    ComputeVertexNormals(m, NormalWeighting::Unweighted);  // [Eq 14-37]
    return m;
}

}  // namespace

Mesh UvSphere(int slices, int stacks, float radius, Vec3 center) {
    CheckCount(slices, 3, 100000, "uv sphere", "slices");
    CheckCount(stacks, 2, 100000, "uv sphere", "stacks");
    CheckSize(radius, "uv sphere", "radius");
    if (double(slices) * double(stacks) > 50e6) throw InputError("uv sphere", "more than 50 million faces");
    Mesh m;
    // Point at polar angle theta (from +y) and azimuth phi; phi grows counter-clockwise seen
    // from +y (x toward -z).
    auto point = [&](double theta, double phi) {
        DVec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
        return d;
    };
    std::vector<DVec3> dirs;
    dirs.push_back({0.0, 1.0, 0.0});  // north pole: vertex 0
    for (int i = 1; i < stacks; ++i)
        for (int j = 0; j < slices; ++j)
            dirs.push_back(point(kPi * i / stacks, 2.0 * kPi * j / slices));
    dirs.push_back({0.0, -1.0, 0.0});  // south pole: last vertex
    for (const DVec3& d : dirs) {
        m.positions.push_back(center + radius * Vec3(d));
        m.normals.push_back(Vec3(d));  // analytic: (p - c) / r
    }
    const uint32_t south = uint32_t(dirs.size() - 1);
    auto ring = [&](int i, int j) { return uint32_t(1 + (i - 1) * slices + (j % slices)); };
    for (int j = 0; j < slices; ++j) m.AddFace({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j)
            m.AddFace({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)});
    for (int j = 0; j < slices; ++j) m.AddFace({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    ComputeFaceNormals(m);
    return m;
}

Mesh Icosphere(int level, float radius, Vec3 center) {
    CheckCount(level, 0, 8, "icosphere", "subdivision level");
    CheckSize(radius, "icosphere", "radius");
    std::vector<DVec3> verts;
    std::vector<std::array<uint32_t, 3>> faces;
    UnitIcosahedron(verts, faces);
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
        auto mid = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = midpoint.find(key);
            if (it != midpoint.end()) return it->second;
            verts.push_back(glm::normalize(verts[a] + verts[b]));
            uint32_t id = uint32_t(verts.size() - 1);
            midpoint.emplace(key, id);
            return id;
        };
        std::vector<std::array<uint32_t, 3>> next;
        next.reserve(faces.size() * 4);
        for (const auto& f : faces) {
            uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
            next.push_back({f[0], ab, ca});
            next.push_back({f[1], bc, ab});
            next.push_back({f[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        faces.swap(next);
    }
    Mesh m;
    for (const DVec3& v : verts) m.positions.push_back(center + radius * Vec3(v));
    for (const auto& f : faces) AddConvexFace(m, {f[0], f[1], f[2]}, center);
    ComputeFaceNormals(m);
    RadialNormals(m, center);
    return m;
}

Mesh Cube(float size, Vec3 center) {
    CheckSize(size, "cube", "size");
    Mesh m;
    const float h = 0.5f * size;
    for (int i = 0; i < 8; ++i)  // vertex i: bit 0 -> x, bit 1 -> y, bit 2 -> z
        m.positions.push_back(center + Vec3((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? h : -h));
    // Counter-clockwise seen from outside.
    m.AddFace({0, 4, 6, 2});  // -x
    m.AddFace({1, 3, 7, 5});  // +x
    m.AddFace({0, 1, 5, 4});  // -y
    m.AddFace({2, 6, 7, 3});  // +y
    m.AddFace({0, 2, 3, 1});  // -z
    m.AddFace({4, 5, 7, 6});  // +z
    ComputeFaceNormals(m);
    ComputeVertexNormals(m, NormalWeighting::Unweighted);  // [Eq 14-37]
    return m;
}

Mesh Cylinder(int slices, float radius, float height, Vec3 center) {
    CheckCount(slices, 3, 1000000, "cylinder", "slices");
    CheckSize(radius, "cylinder", "radius");
    CheckSize(height, "cylinder", "height");
    Mesh m;
    const float h = 0.5f * height;
    std::vector<uint32_t> top, bottom;
    // Side: ring vertices with analytic normals (cos phi, 0, -sin phi).
    for (int j = 0; j < slices; ++j) {
        double phi = 2.0 * kPi * j / slices;
        Vec3 d(float(std::cos(phi)), 0.0f, float(-std::sin(phi)));
        m.positions.push_back(center + Vec3(radius * d.x, h, radius * d.z));
        m.normals.push_back(d);
        m.positions.push_back(center + Vec3(radius * d.x, -h, radius * d.z));
        m.normals.push_back(d);
    }
    for (int j = 0; j < slices; ++j) {
        uint32_t t0 = 2 * j, b0 = 2 * j + 1, t1 = 2 * ((j + 1) % slices), b1 = t1 + 1;
        Vec3 out = m.normals[t0] + m.normals[t1];
        AddOriented(m, {t0, b0, b1, t1}, out);
    }
    // Caps: one flat polygon each, own vertices so their normals are the cap's.
    for (int cap = 0; cap < 2; ++cap) {
        float y = cap == 0 ? h : -h;
        Vec3 n(0.0f, cap == 0 ? 1.0f : -1.0f, 0.0f);
        std::vector<uint32_t> corners;
        for (int j = 0; j < slices; ++j) {
            double phi = 2.0 * kPi * j / slices;
            corners.push_back(uint32_t(m.positions.size()));
            m.positions.push_back(center + Vec3(float(radius * std::cos(phi)), y, float(-radius * std::sin(phi))));
            m.normals.push_back(n);
        }
        AddOriented(m, corners, n);
    }
    ComputeFaceNormals(m);
    return m;
}

Mesh Torus(int slices, int rings, float R, float r, Vec3 center) {
    CheckCount(slices, 3, 100000, "torus", "slices");
    CheckCount(rings, 3, 100000, "torus", "rings");
    CheckSize(R, "torus", "major radius");
    CheckSize(r, "torus", "minor radius");
    if (double(slices) * double(rings) > 50e6) throw InputError("torus", "more than 50 million faces");
    Mesh m;
    for (int i = 0; i < slices; ++i) {
        double u = 2.0 * kPi * i / slices;
        for (int j = 0; j < rings; ++j) {
            double v = 2.0 * kPi * j / rings;
            DVec3 n(std::cos(v) * std::cos(u), std::sin(v), -std::cos(v) * std::sin(u));  // analytic
            DVec3 axis(std::cos(u), 0.0, -std::sin(u));
            m.positions.push_back(center + Vec3(double(R) * axis + double(r) * n));
            m.normals.push_back(Vec3(n));
        }
    }
    auto id = [&](int i, int j) { return uint32_t((i % slices) * rings + (j % rings)); };
    for (int i = 0; i < slices; ++i)
        for (int j = 0; j < rings; ++j) {
            std::vector<uint32_t> q = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
            Vec3 out = m.normals[q[0]] + m.normals[q[1]] + m.normals[q[2]] + m.normals[q[3]];
            AddOriented(m, q, out);
        }
    ComputeFaceNormals(m);
    return m;
}

Mesh PlaneGrid(int nx, int nz, float size, Vec3 center) {
    CheckCount(nx, 1, 10000, "plane grid", "nx");
    CheckCount(nz, 1, 10000, "plane grid", "nz");
    CheckSize(size, "plane grid", "size");
    if (double(nx) * double(nz) > 50e6) throw InputError("plane grid", "more than 50 million faces");
    Mesh m;
    for (int k = 0; k <= nz; ++k)
        for (int i = 0; i <= nx; ++i) {
            m.positions.push_back(center + Vec3(size * (float(i) / nx - 0.5f), 0.0f,
                                                size * (float(k) / nz - 0.5f)));
            m.normals.push_back(Vec3(0.0f, 1.0f, 0.0f));
        }
    auto id = [&](int i, int k) { return uint32_t(k * (nx + 1) + i); };
    // Counter-clockwise seen from +y: (i,k) -> (i,k+1) -> (i+1,k+1) -> (i+1,k).
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) m.AddFace({id(i, k), id(i, k + 1), id(i + 1, k + 1), id(i + 1, k)});
    ComputeFaceNormals(m);
    return m;
}

Mesh Polyhedron(const std::string& kind, float radius, Vec3 center) {
    CheckSize(radius, "polyhedron", "radius");
    std::vector<DVec3> verts;
    std::vector<std::vector<uint32_t>> faces;
    if (kind == "icosahedron") {
        std::vector<std::array<uint32_t, 3>> tri;
        UnitIcosahedron(verts, tri);
        for (const auto& t : tri) faces.push_back({t[0], t[1], t[2]});
    } else if (kind == "octahedron") {
        verts = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (uint32_t x : {0u, 1u})
            for (uint32_t y : {2u, 3u})
                for (uint32_t z : {4u, 5u}) faces.push_back({x, y, z});  // oriented below
    } else if (kind == "dodecahedron") {
        // The dual of the icosahedron: a vertex at each icosahedron face's centroid, a pentagon
        // around each icosahedron vertex.
        std::vector<DVec3> ico;
        std::vector<std::array<uint32_t, 3>> tri;
        UnitIcosahedron(ico, tri);
        for (const auto& t : tri) verts.push_back(glm::normalize(ico[t[0]] + ico[t[1]] + ico[t[2]]));
        for (uint32_t v = 0; v < ico.size(); ++v) {
            std::vector<uint32_t> ring;
            for (uint32_t f = 0; f < tri.size(); ++f)
                if (tri[f][0] == v || tri[f][1] == v || tri[f][2] == v) ring.push_back(f);
            SortAround(ring, verts, ico[v]);
            faces.push_back(ring);
        }
    } else if (kind == "prism") {
        // Hexagonal prism inscribed in the sphere of `radius`: half-height = ring radius.
        const double a = 1.0 / std::sqrt(2.0);
        for (int j = 0; j < 6; ++j) {
            double phi = 2.0 * kPi * j / 6;
            verts.push_back({a * std::cos(phi), a, -a * std::sin(phi)});
            verts.push_back({a * std::cos(phi), -a, -a * std::sin(phi)});
        }
        std::vector<uint32_t> top, bottom;
        for (uint32_t j = 0; j < 6; ++j) {
            uint32_t j1 = (j + 1) % 6;
            faces.push_back({2 * j, 2 * j + 1, 2 * j1 + 1, 2 * j1});
            top.push_back(2 * j);
            bottom.push_back(2 * j + 1);
        }
        faces.push_back(top);
        faces.push_back(bottom);
    } else {
        throw InputError("polyhedron", "unknown kind '" + kind +
                                           "' (dodecahedron, octahedron, icosahedron, prism)");
    }
    return FromConvex(verts, faces, radius, center);
}

}  // namespace shadelab
