// Small hand-made scenes for the rasterizer tests: an orthographic camera that maps world units
// to pixels exactly, so test polygons are written in pixel coordinates.
#pragma once

#include <cmath>
#include <cstring>
#include <vector>

#include "image/image.h"
#include "render/render.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace shadelab::testing {

// World (x, y, 0) appears at pixel (x + W/2, H/2 - y); PixelToWorld inverts that.
inline Vec3 PixelToWorld(float px, float py, int W, int H, float z = 0.0f) {
    return Vec3(px - 0.5f * float(W), 0.5f * float(H) - py, z);
}

// An empty scene W x H with the pixel-exact orthographic camera, a directional light straight
// along -z (so N.L = N.z), ambient off, k_d = 1, k_s = 0: a vertex with normal N has intensity
// N.z.
inline Scene PixelScene(int W, int H) {
    Scene s;
    s.name = s.source = "pixel-scene";
    s.width = W;
    s.height = H;
    s.camera.projection = Projection::Orthographic;
    s.camera.eye = Vec3(0.0f, 0.0f, 10.0f);
    s.camera.target = Vec3(0.0f);
    s.camera.up = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.ortho_height = float(H);
    s.camera.near_plane = 1.0f;
    s.camera.far_plane = 100.0f;
    s.ambient = Color(0.0f);
    s.background = Color(0.0f);
    Light l;
    l.kind = LightKind::Directional;
    l.direction = Vec3(0.0f, 0.0f, -1.0f);
    l.intensity = Color(1.0f);
    s.lights.push_back(l);
    return s;
}

inline Material DiffuseOnly() {
    Material m;
    m.k_a = 0.0f;
    m.k_d = 1.0f;
    m.k_s = 0.0f;
    return m;
}

// A unit normal whose z component is I (intensity under PixelScene's light), tilted in x.
inline Vec3 NormalForIntensity(float I) {
    return Vec3(std::sqrt(std::max(0.0f, 1.0f - I * I)), 0.0f, I);
}

// Appends a polygon given in pixel coordinates with per-vertex normals; face normal by Newell.
inline void AddPixelPolygon(Mesh& mesh, int W, int H, const std::vector<Vec2>& px,
                            const std::vector<Vec3>& normals, float z = 0.0f) {
    std::vector<uint32_t> idx;
    for (size_t i = 0; i < px.size(); ++i) {
        idx.push_back(uint32_t(mesh.positions.size()));
        mesh.positions.push_back(PixelToWorld(px[i].x, px[i].y, W, H, z));
        mesh.normals.push_back(normals[i]);
    }
    mesh.AddFace(idx.data(), idx.size());
}

inline Object MeshObjectOf(Mesh mesh, const Material& m, bool closed = false) {
    ComputeFaceNormals(mesh);
    Object o;
    o.name = "test";
    o.mesh = std::move(mesh);
    o.material = m;
    o.closed = closed;
    return o;
}

inline bool SameFramebuffer(const Framebuffer& a, const Framebuffer& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.color.pixels.data(), b.color.pixels.data(), a.color.pixels.size() * sizeof(Color)) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0 &&
           std::memcmp(a.polygon.data(), b.polygon.data(), a.polygon.size() * sizeof(int32_t)) == 0;
}

inline bool AnyNaN(const Image& img) {
    for (const Color& c : img.pixels)
        if (!(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b))) return true;
    return false;
}

}  // namespace shadelab::testing
