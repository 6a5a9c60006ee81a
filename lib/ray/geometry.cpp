#include "ray/geometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace shadelab {

namespace {

bool UsesExactShape(const Object& o, GeometryMode mode) {
    if (!o.exact_sphere && !o.exact_plane) return false;
    return mode == GeometryMode::Reference || o.trace_exact;
}

}  // namespace

bool IsConvexClosedMesh(const Mesh& mesh) {
    const size_t F = mesh.FaceCount(), Vn = mesh.VertexCount();
    if (F < 4 || mesh.face_normals.size() != F) return false;
    // Vertex -> faces (compressed rows).
    std::vector<uint32_t> start(Vn + 1, 0), faces;
    for (size_t f = 0; f < F; ++f)
        for (uint32_t k = 0; k < mesh.FaceSize(f); ++k) start[mesh.FaceBegin(f)[k] + 1]++;
    for (size_t v = 0; v < Vn; ++v) start[v + 1] += start[v];
    faces.resize(start[Vn]);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t f = 0; f < F; ++f)
        for (uint32_t k = 0; k < mesh.FaceSize(f); ++k)
            faces[fill[mesh.FaceBegin(f)[k]]++] = uint32_t(f);
    // Tolerance relative to the mesh's size.
    Bounds b = ComputeBounds(mesh);
    const float tol = 1e-5f * glm::length(b.max - b.min);

    std::vector<uint32_t> component(F, ~0u);  // connectivity by flood fill over edges
    std::vector<uint32_t> queue;
    for (size_t f = 0; f < F; ++f) {
        const Vec3& n = mesh.face_normals[f];
        if (glm::dot(n, n) == 0.0f) return false;  // degenerate face: do not claim anything
        const Vec3& p = mesh.positions[mesh.FaceBegin(f)[0]];
        const uint32_t size = mesh.FaceSize(f);
        for (uint32_t k = 0; k < size; ++k) {
            uint32_t a = mesh.FaceBegin(f)[k], c = mesh.FaceBegin(f)[(k + 1) % size];
            // The twin edge c -> a in another face, found among the faces around a.
            int twins = 0;
            for (uint32_t j = start[a]; j < start[a + 1]; ++j) {
                uint32_t g = faces[j];
                if (g == f) continue;
                const uint32_t* gc = mesh.FaceBegin(g);
                const uint32_t gs = mesh.FaceSize(g);
                for (uint32_t m = 0; m < gs; ++m) {
                    if (gc[m] != c || gc[(m + 1) % gs] != a) continue;
                    ++twins;
                    for (uint32_t q = 0; q < gs; ++q)  // g's corners on or behind f's plane
                        if (glm::dot(n, mesh.positions[gc[q]] - p) > tol) return false;
                }
            }
            if (twins != 1) return false;  // open or non-manifold edge, or inconsistent winding
        }
    }
    // Connected: flood fill through shared vertices (enough once every edge has its twin).
    component[0] = 0;
    queue.push_back(0);
    size_t reached = 1;
    while (!queue.empty()) {
        uint32_t f = queue.back();
        queue.pop_back();
        for (uint32_t k = 0; k < mesh.FaceSize(f); ++k) {
            uint32_t v = mesh.FaceBegin(f)[k];
            for (uint32_t j = start[v]; j < start[v + 1]; ++j)
                if (component[faces[j]] == ~0u) {
                    component[faces[j]] = 0;
                    queue.push_back(faces[j]);
                    ++reached;
                }
        }
    }
    return reached == F;
}

TraceGeometry::TraceGeometry(const Scene& scene, GeometryMode mode) : scene_(scene) {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<BvhTriangle> tris;
    std::vector<TriInfo> info;
    float extent = 0.0f;
    auto grow = [&](const Vec3& p) {
        extent = std::max({extent, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    };
    int32_t polygon_base = 0;
    for (size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Object& o = scene.objects[oi];
        const Mesh& m = o.mesh;
        const int32_t base = polygon_base;
        polygon_base += int32_t(m.FaceCount());
        for (const Vec3& p : m.positions) grow(p);
        if (UsesExactShape(o, mode)) {
            Shape s{};
            s.object = int32_t(oi);
            s.polygon = base;
            s.sphere = bool(o.exact_sphere);
            if (o.exact_sphere) {
                s.center_or_point = o.exact_sphere->center;
                s.radius = o.exact_sphere->radius;
                grow(s.center_or_point + Vec3(s.radius));
                grow(s.center_or_point - Vec3(s.radius));
            } else {
                s.center_or_point = o.exact_plane->point;
                s.normal = glm::normalize(o.exact_plane->normal);
                grow(s.center_or_point);
            }
            shapes_.push_back(s);
            continue;
        }
        // Fan-triangulate every polygon: (c0, c_k, c_k+1).
        for (size_t f = 0; f < m.FaceCount(); ++f) {
            const uint32_t* c = m.FaceBegin(f);
            for (uint32_t k = 1; k + 1 < m.FaceSize(f); ++k) {
                BvhTriangle t{m.positions[c[0]], m.positions[c[k]], m.positions[c[k + 1]]};
                Vec3 cr = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
                const float area2 = glm::dot(cr, cr);
                if (!(area2 > 0.0f) ||
                    !IsFinite(area2)) {  // zero (or unrepresentable) area: skip it
                    ++degenerate_;
                    continue;
                }
                tris.push_back(t);
                info.push_back({int32_t(oi), int32_t(f), base + int32_t(f), c[0], c[k], c[k + 1]});
            }
        }
    }
    scale_ = std::max(extent, 1e-6f);
    bvh_.Build(std::move(tris));
    info_.resize(info.size());
    for (size_t i = 0; i < info.size(); ++i) info_[i] = info[bvh_.order()[i]];

    if (scene.objects.size() == 1) {
        const Object& o = scene.objects[0];
        single_convex_ = UsesExactShape(o, mode) || (o.closed && IsConvexClosedMesh(o.mesh));
    }
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool TraceGeometry::Intersect(const Ray& ray, SurfaceHit& hit) const {
    bool found = false;
    Ray r = ray;
    uint32_t index = 0;
    TriangleHit th;
    if (bvh_.Closest(r, th, index)) {
        const TriInfo& ti = info_[index];
        hit.t = th.t;
        hit.object = ti.object;
        hit.face = ti.face;
        hit.polygon = ti.polygon;
        hit.shape = -1;
        hit.triangle = index;
        hit.bary = th;
        r.t_max = th.t;
        found = true;
    }
    for (size_t i = 0; i < shapes_.size(); ++i) {
        const Shape& s = shapes_[i];
        float t;
        bool h = s.sphere ? IntersectSphere(r, s.center_or_point, s.radius, r.t_min, r.t_max, t)
                          : IntersectPlane(r, s.center_or_point, s.normal, r.t_min, r.t_max, t);
        if (!h) continue;
        hit.t = t;
        hit.object = s.object;
        hit.face = -1;
        hit.polygon = s.polygon;
        hit.shape = int32_t(i);
        r.t_max = t;
        found = true;
    }
    return found;
}

bool TraceGeometry::Occluded(const Ray& ray) const {
    for (const Shape& s : shapes_) {
        float t;
        if (s.sphere ? IntersectSphere(ray, s.center_or_point, s.radius, ray.t_min, ray.t_max, t)
                     : IntersectPlane(ray, s.center_or_point, s.normal, ray.t_min, ray.t_max, t))
            return true;
    }
    return bvh_.Any(ray);
}

SurfacePoint TraceGeometry::Surface(const Ray& ray, const SurfaceHit& hit) const {
    SurfacePoint s;
    if (hit.shape >= 0) {
        const Shape& sh = shapes_[hit.shape];
        if (sh.sphere) {
            Vec3 P = ray.At(hit.t);
            s.Ng = glm::normalize(P - sh.center_or_point);  // the true normal
            s.P = sh.center_or_point + sh.radius * s.Ng;    // back onto the sphere
        } else {
            s.P = ray.At(hit.t);
            s.Ng = sh.normal;
        }
        s.N = s.Ng;
    } else {
        const BvhTriangle& tri = bvh_.triangles()[hit.triangle];
        const TriInfo& ti = info_[hit.triangle];
        const TriangleHit& b = hit.bary;
        // The point from the barycentric coordinates: on the triangle, whatever t's rounding.
        s.P = b.b0 * tri.p0 + b.b1 * tri.p1 + b.b2 * tri.p2;
        s.Ng = glm::normalize(glm::cross(tri.p1 - tri.p0, tri.p2 - tri.p0));
        const Mesh& m = scene_.objects[ti.object].mesh;
        s.N = s.Ng;
        if (m.normals.size() == m.positions.size()) {
            // Interpolated vertex normal (barycentric), as Phong shading does across a triangle.
            Vec3 N = b.b0 * m.normals[ti.v0] + b.b1 * m.normals[ti.v1] + b.b2 * m.normals[ti.v2];
            float len = glm::length(N);
            if (len > 0.0f) s.N = N / len;
        }
    }
    // Turn both normals toward the side the ray came from (two-sided surfaces).
    s.front = glm::dot(s.Ng, ray.direction) < 0.0f;
    if (!s.front) {
        s.Ng = -s.Ng;
        s.N = -s.N;
    }
    return s;
}

}  // namespace shadelab
