// The scene model shared by the rasterizer and the ray tracer: meshes with materials, analytic
// shapes, lights, camera. One scene feeds both, so their pixels can be compared.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/math.h"
#include "scene/mesh.h"

namespace shadelab {

struct Material {
    Color color{1.0f};           // diffuse (and ambient) colour O_d, per channel
    Color specular_color{1.0f};  // specular colour O_s (white: highlights take the light's colour)
    float k_a = 0.1f;            // ambient reflection coefficient
    float k_d = 0.7f;            // diffuse reflectivity
    float k_s = 0.5f;            // specular reflection coefficient
    float n = 32.0f;             // specular exponent
    // For the ray tracer:
    float reflectivity = 0.0f;   // mirror reflection weight
    float transparency = 0.0f;   // refracted transmission weight
    float ior = 1.5f;            // index of refraction
    // Checkerboard (used by planes and plane grids): colour alternates with checker_color.
    bool checker = false;
    Color checker_color{0.1f};
    float checker_size = 1.0f;
};

enum class SpecularModel { Phong, Blinn };  // max(V.R,0)^n or max(N.H,0)^n

// f(d) = min(1, 1 / (a0 + a1 d + a2 d^2)); off means f = 1 with no arithmetic at all.
struct Attenuation {
    bool enabled = false;
    float a0 = 1.0f, a1 = 0.0f, a2 = 0.0f;
};

enum class LightKind { Point, Directional, Area };

struct Light {
    LightKind kind = LightKind::Point;
    Vec3 position{0.0f};           // point and area lights (area: one corner)
    Vec3 direction{0.0f, -1.0f, 0.0f};  // directional: the way the light travels (unit)
    Color intensity{1.0f};         // I_l per channel
    Attenuation attenuation;
    // Area (distributed) light: the parallelogram position + s*edge_u + t*edge_v, s,t in [0,1],
    // sampled on a samples x samples stratified grid for soft shadows.
    Vec3 edge_u{0.0f}, edge_v{0.0f};
    int samples = 4;
    std::string name;
};

enum class Projection { Perspective, Orthographic };

struct Camera {
    Projection projection = Projection::Perspective;
    Vec3 eye{0.0f, 0.0f, 3.0f};
    Vec3 target{0.0f};
    Vec3 up{0.0f, 1.0f, 0.0f};
    float fovy_degrees = 45.0f;   // perspective: vertical field of view
    float ortho_height = 2.0f;    // orthographic: height of the view volume in world units
    float near_plane = 0.1f, far_plane = 100.0f;

    Mat4 ViewMatrix() const;
    Mat4 ProjectionMatrix(float aspect) const;  // OpenGL convention, clip z in [-w, w]
    // Unit vector from a world point toward the eye (orthographic: the constant view direction).
    Vec3 ToEye(const Vec3& p) const;
};

// Analytic shapes: the ray tracer hits them exactly; the rasterizer draws their tessellation.
struct Sphere {
    Vec3 center{0.0f};
    float radius = 1.0f;
};
struct Plane {
    Vec3 point{0.0f};
    Vec3 normal{0.0f, 1.0f, 0.0f};  // unit
};

struct Object {
    std::string name;
    Mesh mesh;                     // what the rasterizer draws (and the tracer, unless trace_exact)
    Material material;
    std::optional<Sphere> exact_sphere;  // the true surface `mesh` approximates, if any
    std::optional<Plane> exact_plane;
    bool trace_exact = false;      // ray tracer: hit the exact shape instead of the mesh
    bool closed = false;           // closed 2-manifold: back faces can never be seen
};

struct Scene {
    std::string name;
    std::string source;            // file or built-in name it came from (for messages)
    Camera camera;
    Color ambient{1.0f};           // I_a
    Color background{0.0f};
    SpecularModel specular = SpecularModel::Phong;
    std::vector<Light> lights;
    std::vector<Object> objects;
    int width = 1024, height = 1024;  // default image size
    int max_depth = 5;                // ray tracer recursion limit

    size_t TriangleCount() const;
    size_t PolygonCount() const;
};

// Checks the scene as a whole (finite numbers, camera not looking along up, at least one
// object, sizes and counts in range); throws InputError naming scene.source.
void ValidateScene(const Scene& scene);

}  // namespace shadelab
