// The Whitted-style ray tracer on the same scene model, and the exact reference shading.
//
//   Shading::Raytrace   the meshes (interpolated vertex normals; exact shapes where trace_exact),
//                       shadow rays to every light (area lights: stratified samples), mirror
//                       reflection, refraction, up to Scene::max_depth bounces.
//   Shading::Reference  the exact analytic per-pixel shading: objects with an exact sphere or
//                       plane are hit exactly with the true normal, one ray per pixel centre, no
//                       secondary rays, shadow rays only when the scene has more than one object.
//
// See docs/ray-tracer.md for the conventions (pixel centres, offsets, the shadow-skipping rule).
#pragma once

#include <optional>

#include "render/render.h"

namespace shadelab {

// Settings of the tracer that RenderOptions does not carry.
struct RayOptions {
    // Skip shadow rays that cannot be blocked (one convex object and Ng.L > 0). Off: trace them
    // all (the benchmark measures shadow rays that way).
    bool skip_unblockable_shadows = true;
    // Weight reflection against refraction by Schlick's Fresnel approximation (off: the
    // material's reflectivity and transparency as given, the textbook's constant weights).
    bool fresnel = false;
};

RenderResult RayRender(const Scene& scene, const RenderOptions& options);
RenderResult RayRender(const Scene& scene, const RenderOptions& options, const RayOptions& ray);
Trace RayTraceRecord(const Scene& scene, const RenderOptions& options, const Selection& selection,
                     RenderResult* result);
Trace RayTraceRecord(const Scene& scene, const RenderOptions& options, const Selection& selection,
                     RenderResult* result, const RayOptions& ray);

// [Snell] eta_i sin(theta_i) = eta_t sin(theta_t). D: unit incident direction; N: unit normal
// on the incident side (N.D < 0); eta = eta_i / eta_t. Empty on total internal reflection.
std::optional<Vec3> Refract(const Vec3& D, const Vec3& N, float eta);

// Schlick's approximation of the Fresnel reflectance, F = F0 + (1 - F0)(1 - cos)^5, with
// F0 = ((eta_i - eta_t) / (eta_i + eta_t))^2 and cos the cosine on the optically thinner side.
float SchlickFresnel(float cos_i, float eta_i, float eta_t);

}  // namespace shadelab
