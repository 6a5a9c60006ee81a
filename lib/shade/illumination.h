// The basic illumination model of the lecture, per colour channel, intensities linear:
//
//   I = k_a I_a O_d + sum_l f(d_l) I_l ( k_d O_d max(N.L, 0) + k_s O_s spec ),
//   spec = max(V.R, 0)^n (Phong) or max(N.H, 0)^n (Blinn), and no specular where N.L <= 0,
//   f(d) = min(1, 1 / (a0 + a1 d + a2 d^2)).
//
// Work a term does not need is skipped: no specular arithmetic when k_s = 0, no attenuation
// arithmetic when it is off, nothing at all for a light behind the surface.
#pragma once

#include <vector>

#include "core/math.h"
#include "scene/scene.h"

namespace shadelab {

// f(d) = min(1, 1 / (a0 + a1 d + a2 d^2)); 1 when attenuation is off.
float AttenuationFactor(const Attenuation& att, float d);

// The light arriving at a surface point from one light (or one sample of an area light).
struct LightSample {
    Vec3 L{0.0f};          // unit vector from the point toward the light
    float distance = 0.0f; // to the light (infinity for directional lights)
    Color I_l{0.0f};       // intensity arriving: I_l * f(d) (times visibility, for the tracer)
};

// The sample of `light` seen from `P`. Area lights: the sample at the light's centre (the
// ray tracer samples them itself). Includes attenuation.
LightSample SampleLight(const Light& light, const Vec3& P);

// The terms of one light's contribution, kept apart for traces and figures.
struct LightTerms {
    float NdotL = 0.0f;
    float spec_base = 0.0f;  // V.R or N.H, clamped at 0
    float spec = 0.0f;       // spec_base^n
    Color diffuse{0.0f};     // I_l k_d O_d max(N.L, 0)
    Color specular{0.0f};    // I_l k_s O_s spec
};

// One light's contribution. N and V unit; V points from the surface toward the eye.
LightTerms DirectTerms(const Material& m, const LightSample& s, const Vec3& N, const Vec3& V,
                       SpecularModel model);

// The diffuse colour O_d at P: the material's colour, or its checkerboard (on x and z).
Color DiffuseColorAt(const Material& m, const Vec3& P);

inline Color AmbientTerm(const Material& m, const Color& I_a) { return m.k_a * I_a * m.color; }

// The whole model at a point with every light unshadowed (what the rasterizer evaluates).
Color Illuminate(const Scene& scene, const Material& m, const Vec3& P, const Vec3& N,
                 const Vec3& V);

// The same with each term reported, for traces: ambient, then one entry per light.
struct IlluminationTerms {
    Color ambient{0.0f};
    std::vector<LightTerms> lights;
    Color total{0.0f};
};
IlluminationTerms IlluminateTerms(const Scene& scene, const Material& m, const Vec3& P,
                                  const Vec3& N, const Vec3& V);

// Reflection of L about N: R = 2 (N.L) N - L.
inline Vec3 Reflect(const Vec3& L, const Vec3& N) { return 2.0f * glm::dot(N, L) * N - L; }

}  // namespace shadelab
