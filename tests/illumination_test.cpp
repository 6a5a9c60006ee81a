// The illumination model against values computed by hand.
#include "shade/illumination.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shadelab {
namespace {

Scene OneLight(Vec3 light_pos, Color I_l = Color(1.0f)) {
    Scene s;
    s.ambient = Color(1.0f);
    Light l;
    l.position = light_pos;
    l.intensity = I_l;
    s.lights.push_back(l);
    return s;
}

Material Diffuse(float k_a, float k_d) {
    Material m;
    m.k_a = k_a;
    m.k_d = k_d;
    m.k_s = 0.0f;
    return m;
}

TEST(Illumination, AmbientOnly) {
    // I = k_a I_a = 0.25 * 0.8 = 0.2 with no lights.
    Scene s;
    s.ambient = Color(0.8f);
    Color I = Illuminate(s, Diffuse(0.25f, 0.7f), Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(I.r, 0.2f);
    EXPECT_FLOAT_EQ(I.g, 0.2f);
    EXPECT_FLOAT_EQ(I.b, 0.2f);
}

TEST(Illumination, HandComputedDiffuseAtSeveralAngles) {
    // Light at distance 10 in direction theta from the normal: I = k_d cos(theta), k_a = 0.
    const float k_d = 0.6f;
    for (float deg : {0.0f, 30.0f, 60.0f, 89.0f}) {
        float th = glm::radians(deg);
        Scene s = OneLight(10.0f * Vec3(std::sin(th), 0, std::cos(th)));
        Color I = Illuminate(s, Diffuse(0.0f, k_d), Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1));
        EXPECT_NEAR(I.r, k_d * std::cos(th), 1e-6) << "theta " << deg;
    }
    // cos 60 = 0.5 exactly: I = 0.6 * 0.5 = 0.3.
    Scene s = OneLight(Vec3(std::sqrt(3.0f), 0, 1));
    EXPECT_NEAR(Illuminate(s, Diffuse(0, k_d), Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1)).g, 0.3f, 1e-6);
}

TEST(Illumination, LightBehindSurfaceGivesAmbientOnly) {
    Scene s = OneLight(Vec3(0, 0, -5));
    Material m = Diffuse(0.1f, 0.7f);
    m.k_s = 0.9f;
    Color I = Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(I.r, 0.1f);  // k_a I_a only: no diffuse, no specular behind the surface
}

TEST(Illumination, HandComputedPhongSpecular) {
    // N = z, L at 45 deg in the xz plane: L = (1,0,1)/sqrt2, R = 2(N.L)N - L = (-1,0,1)/sqrt2.
    // V at 45 deg on the other side, 15 deg off R: V = (-sin 30, 0, cos 30).
    // V.R = cos(15 deg) = 0.965926; spec = 0.965926^8 (by hand: 0.965926^2 = 0.933013,
    // ^4 = 0.870513, ^8 = 0.757792). I = k_d N.L + k_s spec = 0.5*0.707107 + 0.4*0.757792.
    Scene s = OneLight(Vec3(1, 0, 1) * 100.0f);
    Material m = Diffuse(0.0f, 0.5f);
    m.k_s = 0.4f;
    m.n = 8.0f;
    Vec3 V(-std::sin(glm::radians(30.0f)), 0, std::cos(glm::radians(30.0f)));
    Color I = Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), V);
    EXPECT_NEAR(I.r, 0.5 * 0.707107 + 0.4 * 0.757792, 2e-5);
}

TEST(Illumination, HandComputedBlinnSpecular) {
    // Same geometry with Blinn: H = (L + V)/|L + V|; L at +45 deg, V at -30 deg, so H is at
    // +7.5 deg from N and N.H = cos 7.5 deg = 0.991445; ^8 = exp(8 ln 0.991445) = exp(-0.068735) = 0.933574.
    Scene s = OneLight(Vec3(1, 0, 1) * 100.0f);
    s.specular = SpecularModel::Blinn;
    Material m = Diffuse(0.0f, 0.0f);
    m.k_s = 1.0f;
    m.n = 8.0f;
    Vec3 V(-std::sin(glm::radians(30.0f)), 0, std::cos(glm::radians(30.0f)));
    Color I = Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), V);
    EXPECT_NEAR(I.b, std::pow(std::cos(glm::radians(7.5)), 8.0), 2e-5);
    EXPECT_NEAR(I.b, 0.933574, 2e-5);
}

TEST(Illumination, Attenuation) {
    // f(d) = min(1, 1/(a0 + a1 d + a2 d^2)); a = (1, 0.5, 0.25) at d = 2: 1/(1 + 1 + 1) = 1/3.
    Attenuation att{true, 1.0f, 0.5f, 0.25f};
    EXPECT_FLOAT_EQ(AttenuationFactor(att, 2.0f), 1.0f / 3.0f);
    EXPECT_FLOAT_EQ(AttenuationFactor(att, 0.0f), 1.0f);           // 1/1
    EXPECT_FLOAT_EQ(AttenuationFactor({true, 0.5f, 0, 0}, 3.0f), 1.0f);  // min(1, 2)
    EXPECT_FLOAT_EQ(AttenuationFactor({false, 9, 9, 9}, 3.0f), 1.0f);   // off
    // Diffuse with attenuation: light straight above at d = 2, k_d = 0.9 -> 0.9/3 = 0.3.
    Scene s = OneLight(Vec3(0, 0, 2));
    s.lights[0].attenuation = att;
    EXPECT_NEAR(Illuminate(s, Diffuse(0, 0.9f), Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1)).r, 0.3f, 1e-6);
}

TEST(Illumination, ColouredLightAndMaterial) {
    // Red light (1, 0.5, 0) on a cyan-ish surface (0.2, 1, 1), straight on, k_d = 1, k_a = 0.5,
    // I_a = 0.2: I = 0.5*0.2*O_d + I_l*O_d = (0.02+0.2, 0.1+0.5, 0.1+0) = (0.22, 0.6, 0.1).
    Scene s = OneLight(Vec3(0, 0, 4), Color(1.0f, 0.5f, 0.0f));
    s.ambient = Color(0.2f);
    Material m = Diffuse(0.5f, 1.0f);
    m.color = Color(0.2f, 1.0f, 1.0f);
    Color I = Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1));
    EXPECT_NEAR(I.r, 0.22f, 1e-6);
    EXPECT_NEAR(I.g, 0.6f, 1e-6);
    EXPECT_NEAR(I.b, 0.1f, 1e-6);
}

TEST(Illumination, TwoLightsAdd) {
    // Lights at +60 and -60 degrees: each gives k_d cos 60 = 0.4 * 0.5 = 0.2; total 0.4.
    Scene s = OneLight(Vec3(std::sqrt(3.0f), 0, 1));
    Light l2 = s.lights[0];
    l2.position = Vec3(-std::sqrt(3.0f), 0, 1);
    s.lights.push_back(l2);
    IlluminationTerms t = IlluminateTerms(s, Diffuse(0, 0.4f), Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1));
    ASSERT_EQ(t.lights.size(), 2u);
    EXPECT_NEAR(t.lights[0].diffuse.r, 0.2f, 1e-6);
    EXPECT_NEAR(t.lights[1].diffuse.r, 0.2f, 1e-6);
    EXPECT_NEAR(t.total.r, 0.4f, 1e-6);
}

TEST(Illumination, DirectionalLight) {
    // Light travelling along -z (from +z): N.L = 1, I = k_d.
    Scene s;
    s.ambient = Color(0.0f);
    Light l;
    l.kind = LightKind::Directional;
    l.direction = Vec3(0, 0, -1);
    s.lights.push_back(l);
    EXPECT_NEAR(Illuminate(s, Diffuse(0.3f, 0.8f), Vec3(5), Vec3(0, 0, 1), Vec3(0, 0, 1)).r, 0.8f, 1e-6);
}

TEST(Illumination, ExponentZeroAndHuge) {
    // n = 0: spec = 1 wherever N.L > 0, even when V.R < 0 would clamp... base^0 = 1 by our rule.
    Scene s = OneLight(Vec3(0, 0, 10));
    Material m = Diffuse(0, 0);
    m.k_s = 1.0f;
    m.n = 0.0f;
    EXPECT_FLOAT_EQ(Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1)).r, 1.0f);
    m.n = 10000.0f;  // exactly on the mirror direction: 1^10000 = 1; 10 deg off: ~0
    EXPECT_FLOAT_EQ(Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1)).r, 1.0f);
    Vec3 V(std::sin(0.17f), 0, std::cos(0.17f));
    Color I = Illuminate(s, m, Vec3(0), Vec3(0, 0, 1), V);
    EXPECT_TRUE(std::isfinite(I.r));
    EXPECT_LT(I.r, 1e-30f);
}

}  // namespace
}  // namespace shadelab
