#include "shade/illumination.h"

#include <cmath>
#include <limits>

namespace shadelab {

float AttenuationFactor(const Attenuation& att, float d) {
    if (!att.enabled) return 1.0f;  // skip: no attenuation arithmetic when it is off
    float denom = att.a0 + d * (att.a1 + d * att.a2);
    return denom <= 1.0f ? 1.0f : 1.0f / denom;  // f(d) = min(1, 1/(a0 + a1 d + a2 d^2))
}

LightSample SampleLight(const Light& light, const Vec3& P) {
    LightSample s;
    if (light.kind == LightKind::Directional) {
        s.L = -light.direction;
        s.distance = std::numeric_limits<float>::infinity();
        s.I_l = light.intensity;
        return s;
    }
    Vec3 pos = light.position;
    if (light.kind == LightKind::Area) pos += 0.5f * (light.edge_u + light.edge_v);
    Vec3 toLight = pos - P;
    float d = glm::length(toLight);
    s.distance = d;
    s.L = d > 0.0f ? toLight / d : Vec3(0.0f);  // a light exactly on the surface lights nothing
    s.I_l = light.intensity * AttenuationFactor(light.attenuation, d);
    return s;
}

LightTerms DirectTerms(const Material& m, const LightSample& s, const Vec3& N, const Vec3& V,
                       SpecularModel model) {
    LightTerms t;
    float NdotL = glm::dot(N, s.L);
    t.NdotL = NdotL;
    if (!(NdotL > 0.0f)) return t;  // light behind the surface: no diffuse, no specular
    t.diffuse = s.I_l * (m.k_d * NdotL) * m.color;
    if (m.k_s == 0.0f) return t;  // skip: no specular arithmetic when k_s = 0
    float base;
    if (model == SpecularModel::Phong) {
        Vec3 R = 2.0f * NdotL * N - s.L;  // R = 2(N.L)N - L
        base = glm::dot(V, R);
    } else {
        Vec3 H = s.L + V;
        float len = glm::length(H);
        base = len > 0.0f ? glm::dot(N, H) / len : 0.0f;
    }
    base = base > 0.0f ? base : 0.0f;
    t.spec_base = base;
    t.spec = m.n == 0.0f ? 1.0f : std::pow(base, m.n);
    t.specular = s.I_l * (m.k_s * t.spec) * m.specular_color;
    return t;
}

Color DiffuseColorAt(const Material& m, const Vec3& P) {
    if (!m.checker) return m.color;
    float s = m.checker_size > 0.0f ? m.checker_size : 1.0f;
    long cx = static_cast<long>(std::floor(P.x / s));
    long cz = static_cast<long>(std::floor(P.z / s));
    return ((cx + cz) & 1) ? m.checker_color : m.color;
}

Color Illuminate(const Scene& scene, const Material& m, const Vec3& P, const Vec3& N,
                 const Vec3& V) {
    if (m.checker) {  // O_d varies over the surface: evaluate with the colour at P
        Material at_P = m;
        at_P.checker = false;
        at_P.color = DiffuseColorAt(m, P);
        return Illuminate(scene, at_P, P, N, V);
    }
    Color I = AmbientTerm(m, scene.ambient);
    for (const Light& light : scene.lights) {
        LightTerms t = DirectTerms(m, SampleLight(light, P), N, V, scene.specular);
        I += t.diffuse + t.specular;
    }
    return I;
}

IlluminationTerms IlluminateTerms(const Scene& scene, const Material& m, const Vec3& P,
                                  const Vec3& N, const Vec3& V) {
    if (m.checker) {
        Material at_P = m;
        at_P.checker = false;
        at_P.color = DiffuseColorAt(m, P);
        return IlluminateTerms(scene, at_P, P, N, V);
    }
    IlluminationTerms out;
    out.ambient = AmbientTerm(m, scene.ambient);
    out.total = out.ambient;
    for (const Light& light : scene.lights) {
        out.lights.push_back(DirectTerms(m, SampleLight(light, P), N, V, scene.specular));
        out.total += out.lights.back().diffuse + out.lights.back().specular;
    }
    return out;
}

}  // namespace shadelab
