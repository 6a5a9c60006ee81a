// Rays, and the watertight ray-triangle test of Woop, Benthin & Wald (JCGT 2013).
//
// The test moves the ray to the origin, permutes the axes so that the ray's largest direction
// component is z, and shears the triangle so the ray runs along +z. The hit is then a 2D
// point-in-triangle test at (0, 0) with three edge functions U, V, W. Every edge function is
// evaluated from the same sheared vertices whichever triangle the edge belongs to, so two
// triangles sharing an edge see the same value on it, with opposite sign: a ray through the
// edge hits at least one of them. When a value is exactly zero the edge function is redone in
// double precision (the products of floats are exact there), so the sign is never lost.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "core/math.h"

namespace shadelab {

struct Ray {
    Vec3 origin{0.0f};
    Vec3 direction{0.0f, 0.0f, -1.0f};  // unit for shading rays; any nonzero length in tests
    float t_min = 0.0f;
    float t_max = std::numeric_limits<float>::infinity();

    Vec3 At(float t) const { return origin + t * direction; }
};

// What the triangle and box tests need of one ray, computed once per ray.
struct PreparedRay {
    Vec3 origin{0.0f};
    Vec3 inv_dir{0.0f};  // 1 / direction (infinite for a zero component)
    int near_x = 0, near_y = 0,
        near_z = 0;              // box test: which bound (0 min, 1 max) is entered first
    int kx = 0, ky = 1, kz = 2;  // axis permutation: kz is the largest |direction| component
    float Sx = 0.0f, Sy = 0.0f, Sz = 1.0f;  // shear that makes the ray run along +z
    // The shear as three rows, so a vertex is transformed without indexing by kx, ky, kz:
    // row_x . A = A[kx] - Sx A[kz], row_y . A = A[ky] - Sy A[kz], row_z . A = Sz A[kz] exactly
    // (the other products are exact zeros).
    Vec3 row_x{0.0f}, row_y{0.0f}, row_z{0.0f};

    explicit PreparedRay(const Ray& ray) : origin(ray.origin) {
        const Vec3& d = ray.direction;
        inv_dir = Vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
        near_x = std::signbit(inv_dir.x);
        near_y = std::signbit(inv_dir.y);
        near_z = std::signbit(inv_dir.z);
        Vec3 a = glm::abs(d);
        kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        if (d[kz] < 0.0f) std::swap(kx, ky);  // keep the triangle's winding
        Sx = d[kx] / d[kz];
        Sy = d[ky] / d[kz];
        Sz = 1.0f / d[kz];
        row_x[kx] = 1.0f;
        row_x[kz] = -Sx;
        row_y[ky] = 1.0f;
        row_y[kz] = -Sy;
        row_z[kz] = Sz;
    }
};

// Barycentric coordinates b0, b1, b2 weight p0, p1, p2.
struct TriangleHit {
    float t = 0.0f;
    float b0 = 0.0f, b1 = 0.0f, b2 = 0.0f;
};

// Watertight test, two-sided, for t in the open interval (t_min, t_max).
inline bool IntersectTriangle(const PreparedRay& r, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                              float t_min, float t_max, TriangleHit& hit) {
    // Vertices relative to the ray origin.
    const Vec3 A = p0 - r.origin, B = p1 - r.origin, C = p2 - r.origin;
    // Shear and scale so the ray is the +z axis: Ax = A[kx] - Sx A[kz], Ay = A[ky] - Sy A[kz].
    const float Ax = glm::dot(r.row_x, A), Ay = glm::dot(r.row_y, A);
    const float Bx = glm::dot(r.row_x, B), By = glm::dot(r.row_y, B);
    const float Cx = glm::dot(r.row_x, C), Cy = glm::dot(r.row_y, C);
    // Scaled barycentric coordinates: the 2D edge functions at (0, 0).
    float U = Cx * By - Cy * Bx;
    float V = Ax * Cy - Ay * Cx;
    float W = Bx * Ay - By * Ax;
    if (U == 0.0f || V == 0.0f || W == 0.0f) {  // on an edge in float: decide it in double
        U = float(double(Cx) * double(By) - double(Cy) * double(Bx));
        V = float(double(Ax) * double(Cy) - double(Ay) * double(Cx));
        W = float(double(Bx) * double(Ay) - double(By) * double(Ax));
    }
    if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f))
        return false;  // (0, 0) outside the triangle: mixed signs
    const float det = U + V + W;
    if (det == 0.0f) return false;  // the ray lies in the triangle's plane (or it is degenerate)
    // Distance along the ray, scaled by det.
    const float Az = glm::dot(r.row_z, A), Bz = glm::dot(r.row_z, B), Cz = glm::dot(r.row_z, C);
    const float T = U * Az + V * Bz + W * Cz;
    // Compare T / det with (t_min, t_max) without dividing: flip signs when det < 0.
    const float sT = det < 0.0f ? -T : T, sDet = std::fabs(det);
    if (!(sT > t_min * sDet) || !(sT < t_max * sDet)) return false;
    const float inv = 1.0f / det;
    hit.t = T * inv;
    hit.b0 = U * inv;
    hit.b1 = V * inv;
    hit.b2 = W * inv;
    return true;
}

// Sphere |P - c| = r: nearest t in (t_min, t_max). The discriminant is formed as
// r^2 - |f - (f.d) d|^2 (Ray Tracing Gems ch. 7), which keeps its precision for small spheres far
// away; the two roots come from the numerically stable pair q / a, c / q.
inline bool IntersectSphere(const Ray& ray, const Vec3& center, float radius, float t_min,
                            float t_max, float& t_hit) {
    const Vec3 f = ray.origin - center;
    const Vec3& d = ray.direction;
    const float a = glm::dot(d, d);
    const float b = -glm::dot(f, d);  // half of -B
    const Vec3 l = f + (b / a) * d;   // f - (f.d/a) d: the closest approach, exactly
    const float disc = a * (radius * radius - glm::dot(l, l));
    if (disc < 0.0f) return false;
    const float c = glm::dot(f, f) - radius * radius;
    const float q = b + std::copysign(std::sqrt(disc), b);
    float t0 = c / q, t1 = q / a;
    if (q == 0.0f) t0 = t1 = 0.0f;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_min && t0 < t_max) {
        t_hit = t0;
        return true;
    }
    if (t1 > t_min && t1 < t_max) {
        t_hit = t1;
        return true;
    }
    return false;
}

// Plane (P - p).n = 0, two-sided.
inline bool IntersectPlane(const Ray& ray, const Vec3& point, const Vec3& normal, float t_min,
                           float t_max, float& t_hit) {
    const float denom = glm::dot(ray.direction, normal);
    if (denom == 0.0f) return false;  // parallel
    const float t = glm::dot(point - ray.origin, normal) / denom;
    if (!(t > t_min && t < t_max)) return false;
    t_hit = t;
    return true;
}

}  // namespace shadelab
