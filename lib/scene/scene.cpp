#include "scene/scene.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"

namespace shadelab {

Mat4 Camera::ViewMatrix() const { return glm::lookAt(eye, target, up); }

Mat4 Camera::ProjectionMatrix(float aspect) const {
    if (projection == Projection::Orthographic) {
        float h = 0.5f * ortho_height, w = h * aspect;
        return glm::ortho(-w, w, -h, h, near_plane, far_plane);
    }
    return glm::perspective(glm::radians(fovy_degrees), aspect, near_plane, far_plane);
}

Vec3 Camera::ToEye(const Vec3& p) const {
    if (projection == Projection::Orthographic) return glm::normalize(eye - target);
    Vec3 d = eye - p;
    float len = glm::length(d);
    return len > 0.0f ? d / len : glm::normalize(eye - target);
}

size_t Scene::TriangleCount() const {
    size_t n = 0;
    for (const Object& o : objects) n += o.mesh.TriangleCount();
    return n;
}

size_t Scene::PolygonCount() const {
    size_t n = 0;
    for (const Object& o : objects) n += o.mesh.FaceCount();
    return n;
}

namespace {
void CheckFinite(const Vec3& v, const std::string& src, const std::string& what) {
    if (!IsFinite(v)) throw InputError(src, what + " is not finite (NaN or infinity)");
}
void CheckFinite(float v, const std::string& src, const std::string& what) {
    if (!IsFinite(v)) throw InputError(src, what + " is not finite (NaN or infinity)");
}
void CheckRange(float v, float lo, float hi, const std::string& src, const std::string& what) {
    CheckFinite(v, src, what);
    if (v < lo || v > hi)
        throw InputError(src, what + " = " + std::to_string(v) + " is out of range [" +
                                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
}  // namespace

void ValidateScene(const Scene& s) {
    const std::string& src = s.source.empty() ? s.name : s.source;
    const Camera& c = s.camera;
    CheckFinite(c.eye, src, "camera eye");
    CheckFinite(c.target, src, "camera target");
    CheckFinite(c.up, src, "camera up");
    Vec3 dir = c.target - c.eye;
    if (glm::length(dir) < 1e-12f) throw InputError(src, "camera eye and target are the same point");
    if (glm::length(c.up) < 1e-12f) throw InputError(src, "camera up vector is zero");
    if (glm::length(glm::cross(glm::normalize(dir), glm::normalize(c.up))) < 1e-6f)
        throw InputError(src, "camera looks along its up vector (up must not be parallel to target - eye)");
    if (c.projection == Projection::Perspective)
        CheckRange(c.fovy_degrees, 0.01f, 179.0f, src, "camera fov");
    else
        CheckRange(c.ortho_height, 1e-6f, 1e9f, src, "camera ortho_height");
    CheckFinite(c.near_plane, src, "camera near");
    CheckFinite(c.far_plane, src, "camera far");
    if (!(c.near_plane > 0.0f) || !(c.far_plane > c.near_plane))
        throw InputError(src, "camera needs 0 < near < far");
    CheckFinite(s.ambient, src, "ambient");
    CheckFinite(s.background, src, "background");
    if (s.max_depth < 0 || s.max_depth > 32)
        throw InputError(src, "max_depth " + std::to_string(s.max_depth) + " is out of range (0..32)");
    if (s.objects.empty()) throw InputError(src, "the scene has no objects");
    for (size_t i = 0; i < s.lights.size(); ++i) {
        const Light& l = s.lights[i];
        std::string name = "light " + std::to_string(i);
        CheckFinite(l.position, src, name + " position");
        CheckFinite(l.direction, src, name + " direction");
        CheckFinite(l.intensity, src, name + " intensity");
        if (l.kind == LightKind::Directional && glm::length(l.direction) < 1e-12f)
            throw InputError(src, name + ": directional light needs a nonzero direction");
        if (l.kind == LightKind::Area) {
            if (l.samples < 1 || l.samples > 64)
                throw InputError(src, name + ": samples " + std::to_string(l.samples) +
                                          " is out of range (1..64 per side)");
            if (glm::length(glm::cross(l.edge_u, l.edge_v)) < 1e-12f)
                throw InputError(src, name + ": area light edges are parallel or zero");
        }
        if (l.attenuation.enabled) {
            CheckRange(l.attenuation.a0, 0, 1e9f, src, name + " attenuation a0");
            CheckRange(l.attenuation.a1, 0, 1e9f, src, name + " attenuation a1");
            CheckRange(l.attenuation.a2, 0, 1e9f, src, name + " attenuation a2");
        }
    }
    for (const Object& o : s.objects) {
        const Material& m = o.material;
        std::string name = "object '" + o.name + "'";
        CheckRange(m.k_a, 0, 1, src, name + " ka");
        CheckRange(m.k_d, 0, 1, src, name + " kd");
        CheckRange(m.k_s, 0, 1, src, name + " ks");
        CheckRange(m.n, 0, 100000, src, name + " n");
        CheckRange(m.reflectivity, 0, 1, src, name + " reflectivity");
        CheckRange(m.transparency, 0, 1, src, name + " transparency");
        CheckRange(m.ior, 0.1f, 10, src, name + " ior");
        CheckFinite(m.color, src, name + " color");
        ValidateMesh(o.mesh, src + ": " + name);
    }
}

}  // namespace shadelab
