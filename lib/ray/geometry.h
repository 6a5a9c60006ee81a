// The scene as the ray tracer sees it: every polygon of every mesh, fan-triangulated into one
// BVH, plus the analytic spheres and planes of objects traced exactly (tested one by one: a
// scene has few of them, and a plane is unbounded).
#pragma once

#include <cstdint>
#include <vector>

#include "ray/bvh.h"
#include "scene/scene.h"

namespace shadelab {

// Where a ray met the scene.
struct SurfaceHit {
    float t = 0.0f;
    int32_t object = -1;
    int32_t face = -1;      // mesh: face index within the object's mesh; analytic: -1
    int32_t polygon = -1;   // global polygon id (faces of all objects numbered in order);
                            // analytic shapes: the object's first polygon id (>= 0)
    int32_t shape = -1;     // analytic shape index, or -1 for a triangle
    uint32_t triangle = 0;  // stored BVH triangle, when shape < 0
    TriangleHit bary;       // barycentric coordinates on that triangle
};

// The surface at a hit: point, normals and which side the ray came from.
struct SurfacePoint {
    Vec3 P{0.0f};
    Vec3 N{0.0f};       // shading normal (interpolated on meshes, true on analytic shapes), unit,
                        // turned to the side the ray came from
    Vec3 Ng{0.0f};      // geometric normal (of the triangle, or the true one), unit, same side as N
    bool front = true;  // the ray hit the outward side (Ng before turning faced the ray)
};

enum class GeometryMode {
    Raytrace,  // meshes, except objects with trace_exact and an exact shape
    Reference  // every object with an exact shape is traced as that shape
};

class TraceGeometry {
public:
    TraceGeometry(const Scene& scene, GeometryMode mode);

    bool Intersect(const Ray& ray, SurfaceHit& hit) const;
    bool Occluded(const Ray& ray) const;  // anything in (t_min, t_max)?
    SurfacePoint Surface(const Ray& ray, const SurfaceHit& hit) const;

    // About the scene, for offsets and the shadow-ray skipping rule.
    float scale() const { return scale_; }  // size of the scene: bounds' largest |coordinate|
    // True when no shadow ray can be blocked if it leaves the surface on the front of the
    // geometric normal: the scene is one object and it is convex (a sphere or plane traced
    // exactly, or a closed mesh whose every face has all neighbouring faces behind its plane).
    bool single_convex() const { return single_convex_; }

    size_t triangle_count() const { return bvh_.triangles().size(); }
    size_t degenerate_skipped() const { return degenerate_; }
    const Bvh& bvh() const { return bvh_; }
    double build_ms() const { return build_ms_; }

private:
    struct TriInfo {  // per stored BVH triangle
        int32_t object, face, polygon;
        uint32_t v0, v1, v2;  // vertex indices into the object's mesh
    };
    struct Shape {
        int32_t object, polygon;
        bool sphere;
        Vec3 center_or_point, normal;
        float radius;
    };
    const Scene& scene_;
    Bvh bvh_;
    std::vector<TriInfo> info_;
    std::vector<Shape> shapes_;
    float scale_ = 1.0f;
    bool single_convex_ = false;
    size_t degenerate_ = 0;
    double build_ms_ = 0.0;
};

// Local convexity of a closed mesh: every face has the vertices of its edge-neighbours on or
// behind its plane (relative tolerance), and every edge has exactly one neighbour. A closed,
// connected, locally convex surface bounds a convex solid.
bool IsConvexClosedMesh(const Mesh& mesh);

}  // namespace shadelab
