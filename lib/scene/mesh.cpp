#include "scene/mesh.h"

#include <cmath>

#include "core/error.h"

namespace shadelab {

size_t Mesh::TriangleCount() const {
    size_t n = 0;
    for (size_t f = 0; f < FaceCount(); ++f) n += FaceSize(f) >= 3 ? FaceSize(f) - 2 : 0;
    return n;
}

void Mesh::AddFace(std::initializer_list<uint32_t> corners) { AddFace(corners.begin(), corners.size()); }

void Mesh::AddFace(const uint32_t* corners, size_t count) {
    if (face_start.empty()) face_start.push_back(0);
    indices.insert(indices.end(), corners, corners + count);
    face_start.push_back(static_cast<uint32_t>(indices.size()));
}

namespace {

// Newell's sum in double: N = sum over edges (i, j) of
// ((y_i - y_j)(z_i + z_j), (z_i - z_j)(x_i + x_j), (x_i - x_j)(y_i + y_j)).
DVec3 NewellD(const Mesh& mesh, size_t face) {
    const uint32_t* c = mesh.FaceBegin(face);
    uint32_t n = mesh.FaceSize(face);
    DVec3 sum(0.0);
    for (uint32_t k = 0; k < n; ++k) {
        DVec3 a(mesh.positions[c[k]]);
        DVec3 b(mesh.positions[c[(k + 1) % n]]);
        sum.x += (a.y - b.y) * (a.z + b.z);
        sum.y += (a.z - b.z) * (a.x + b.x);
        sum.z += (a.x - b.x) * (a.y + b.y);
    }
    return sum;
}

// Sum of squared edge lengths: the scale against which a Newell vector counts as zero.
double PerimeterScale(const Mesh& mesh, size_t face) {
    const uint32_t* c = mesh.FaceBegin(face);
    uint32_t n = mesh.FaceSize(face);
    double s = 0.0;
    for (uint32_t k = 0; k < n; ++k) {
        DVec3 d = DVec3(mesh.positions[c[(k + 1) % n]]) - DVec3(mesh.positions[c[k]]);
        s += glm::dot(d, d);
    }
    return s;
}

// Unit normal in double, or zero when the polygon has (numerically) no area.
DVec3 UnitNewell(const Mesh& mesh, size_t face, double* twice_area) {
    DVec3 n = NewellD(mesh, face);
    double len = glm::length(n);
    if (twice_area) *twice_area = len;
    double scale = PerimeterScale(mesh, face);
    if (!(len > 0.0) || !std::isfinite(len) || len <= 1e-12 * scale) {
        if (twice_area) *twice_area = 0.0;
        return DVec3(0.0);
    }
    return n / len;
}

}  // namespace

Vec3 NewellNormal(const Mesh& mesh, size_t face) { return Vec3(NewellD(mesh, face)); }

Vec3 FaceNormal(const Mesh& mesh, size_t face) {
    if (face < mesh.face_normals.size()) return mesh.face_normals[face];
    const Vec3 n = NewellNormal(mesh, face);
    const float len = glm::length(n);
    return len > 0.0f ? n / len : Vec3(0.0f);
}

Mesh FanTriangulate(const Mesh& mesh) {
    Mesh t;
    t.positions = mesh.positions;
    t.face_start.push_back(0);
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        const uint32_t* c = mesh.FaceBegin(f);
        for (uint32_t k = 1; k + 1 < mesh.FaceSize(f); ++k) t.AddFace({c[0], c[k], c[k + 1]});
    }
    ComputeFaceNormals(t);
    t.normals = mesh.normals;
    return t;
}

void ComputeFaceNormals(Mesh& mesh) {
    mesh.face_normals.assign(mesh.FaceCount(), Vec3(0.0f));
    for (size_t f = 0; f < mesh.FaceCount(); ++f)
        mesh.face_normals[f] = Vec3(UnitNewell(mesh, f, nullptr));
}

void ComputeVertexNormals(Mesh& mesh, NormalWeighting weighting) {
    std::vector<DVec3> sum(mesh.VertexCount(), DVec3(0.0));
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        double twice_area = 0.0;
        DVec3 Nk = UnitNewell(mesh, f, &twice_area);
        if (twice_area == 0.0) continue;  // degenerate faces have no direction to give
        const uint32_t* c = mesh.FaceBegin(f);
        uint32_t n = mesh.FaceSize(f);
        for (uint32_t k = 0; k < n; ++k) {
            switch (weighting) {
                case NormalWeighting::Unweighted:
                    sum[c[k]] += Nk;  // [Eq 14-37] N_V = sum_k N_k / |sum_k N_k|
                    break;
                case NormalWeighting::AreaWeighted:
                    sum[c[k]] += 0.5 * twice_area * Nk;  // weight = polygon area
                    break;
                case NormalWeighting::AngleWeighted: {
                    // Interior angle at corner k between the edges to the next and previous
                    // corners, signed about Nk so reflex corners of non-convex polygons count
                    // as more than pi.
                    DVec3 p(mesh.positions[c[k]]);
                    DVec3 e1 = DVec3(mesh.positions[c[(k + 1) % n]]) - p;
                    DVec3 e2 = DVec3(mesh.positions[c[(k + n - 1) % n]]) - p;
                    double angle = std::atan2(glm::dot(glm::cross(e1, e2), Nk), glm::dot(e1, e2));
                    if (angle < 0.0) angle += 2.0 * M_PI;
                    sum[c[k]] += angle * Nk;
                    break;
                }
            }
        }
    }
    mesh.normals.assign(mesh.VertexCount(), Vec3(0.0f, 0.0f, 1.0f));
    for (size_t v = 0; v < sum.size(); ++v) {
        double len = glm::length(sum[v]);
        if (len > 1e-12 && std::isfinite(len)) mesh.normals[v] = Vec3(sum[v] / len);
    }
}

Bounds ComputeBounds(const Mesh& mesh) {
    Bounds b;
    if (mesh.positions.empty()) return b;
    b.min = b.max = mesh.positions[0];
    for (const Vec3& p : mesh.positions) {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

void ValidateMesh(const Mesh& mesh, const std::string& what) {
    const size_t nv = mesh.positions.size();
    for (size_t v = 0; v < nv; ++v)
        if (!IsFinite(mesh.positions[v]))
            throw InputError(what, "vertex " + std::to_string(v) + " is not finite (NaN or infinity)");
    if (!mesh.normals.empty() && mesh.normals.size() != nv)
        throw InputError(what, std::to_string(mesh.normals.size()) + " normals for " +
                                   std::to_string(nv) + " vertices");
    for (size_t v = 0; v < mesh.normals.size(); ++v)
        if (!IsFinite(mesh.normals[v]))
            throw InputError(what, "normal " + std::to_string(v) + " is not finite (NaN or infinity)");
    if (mesh.face_start.empty()) {
        if (!mesh.indices.empty()) throw InputError(what, "corner indices without faces");
    } else {
        if (mesh.face_start.front() != 0 || mesh.face_start.back() != mesh.indices.size())
            throw InputError(what, "face table does not cover the corner list");
        for (size_t f = 0; f + 1 < mesh.face_start.size(); ++f) {
            if (mesh.face_start[f + 1] < mesh.face_start[f] + 3)
                throw InputError(what, "face " + std::to_string(f) + " has fewer than 3 corners");
        }
    }
    for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= nv)
            throw InputError(what, "corner " + std::to_string(i) + " refers to vertex " +
                                       std::to_string(mesh.indices[i]) + " of " + std::to_string(nv));
    if (!mesh.face_normals.empty() && mesh.face_normals.size() != mesh.FaceCount())
        throw InputError(what, std::to_string(mesh.face_normals.size()) + " face normals for " +
                                   std::to_string(mesh.FaceCount()) + " faces");
}

}  // namespace shadelab
