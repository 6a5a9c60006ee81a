// Numerical stress tests (ctest label `stress`). Each states its bound at the assertion. Tests
// that need a renderer which has not landed skip with the renderer's own message.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/stress.h"
#include "core/error.h"
#include "image/image.h"
#include "render/render.h"
#include "scene/scene_loader.h"

namespace shadelab {
namespace {

const Shading kAllMethods[] = {Shading::Flat, Shading::Gouraud, Shading::Phong,
                               Shading::FastPhong, Shading::Raytrace, Shading::Reference};

// Renders or skips the test when the method is not implemented yet.
#define RENDER_OR_SKIP(result, scene, options)                                     \
    RenderResult result;                                                           \
    try {                                                                          \
        result = Render(scene, options);                                           \
    } catch (const InputError& e) {                                                \
        if (std::string(e.what()).find("not implemented") != std::string::npos)    \
            GTEST_SKIP() << e.what();                                              \
        throw;                                                                     \
    }

size_t NonFinite(const Image& im) {
    size_t n = 0;
    for (const Color& c : im.pixels)
        for (int k = 0; k < 3; ++k) n += !std::isfinite(c[k]);
    return n;
}

// ---------------------------------------------------------------------------------------------
// Drift: incremental against direct, spans of 16 .. 65536 pixels
// ---------------------------------------------------------------------------------------------

TEST(Drift, LinearFloatIncrementalWithinLengthTimesUlp) {
    for (int L = 16; L <= 65536; L *= 2) {
        const DriftResult r = LinearSpanDrift<float>(L);
        // Bound: 2 L 2^-24 (each addition rounds by half an ulp of a value < 1, and the rounded
        // step adds at most as much again per pixel).
        EXPECT_LE(r.incremental, 2.0 * L * std::ldexp(1.0, -24)) << "L " << L;
        // Direct I0 + x dI: three roundings of values < 1, whatever the length: 4 half-ulps.
        EXPECT_LE(r.direct, 4.0 * std::ldexp(1.0, -24)) << "L " << L;
    }
    // The drift is real: at 16384 px the incremental form is far worse than the direct one
    // (RESEARCH.md measured 1.5e-4 against 6e-8).
    const DriftResult r = LinearSpanDrift<float>(16384);
    EXPECT_GT(r.incremental, 10.0 * r.direct) << "incremental " << r.incremental << " direct " << r.direct;
    EXPECT_GT(r.incremental, 1e-5);
}

TEST(Drift, LinearDoubleIncrementalBelowHalfAnEightBitStepEverywhere) {
    for (int L = 16; L <= 65536; L *= 2) {
        const DriftResult r = LinearSpanDrift<double>(L);
        EXPECT_LE(r.incremental, 2.0 * L * std::ldexp(1.0, -53)) << "L " << L;  // ~7e-12 at 65536
        EXPECT_LE(r.direct, 4.0 * std::ldexp(1.0, -53)) << "L " << L;
    }
}

TEST(Drift, QuadraticForwardDifferencesWithinAccumulatedBound) {
    for (int L = 16; L <= 65536; L *= 2) {
        const DriftResult f = QuadraticSpanDrift<float>(L);
        const DriftResult d = QuadraticSpanDrift<double>(L);
        // Bound (stress.h): 2 (L^2 ulp(max|d|) + L ulp(1)) + 4 ulp(1).
        EXPECT_LE(f.incremental, f.bound) << "float L " << L;
        EXPECT_LE(d.incremental, d.bound) << "double L " << L;
        EXPECT_LE(f.direct, 8.0 * std::ldexp(1.0, -24)) << "float direct L " << L;
    }
    // Half an 8-bit step (1/510) holds in float up to 1024 px (RESEARCH.md: 1.5e-6 at 1024).
    EXPECT_LT(QuadraticSpanDrift<float>(1024).incremental, 1.0 / 510.0);
}

// ---------------------------------------------------------------------------------------------
// Hand-checked sub-pixel coverage
// ---------------------------------------------------------------------------------------------

TEST(SubPixel, TriangleAroundOneCentreCoversExactlyThatPixel) {
    // A(10.2, 10.2) B(10.8, 10.3) C(10.4, 10.9) contains the centre (10.5, 10.5):
    // AB x AP = 0.6*0.3 - 0.1*0.3 = 0.15, BC x BP = -0.4*0.2 + 0.6*0.3 = 0.10,
    // CA x CP = -0.2*-0.4 + 0.7*0.1 = 0.15, all positive. No other centre is within 0.7 px.
    // The second triangle (20.1, 20.1) (20.4, 20.1) (20.1, 20.4) contains none: its points have
    // x + y <= 40.5, and the nearest centre (20.5, 20.5) has x + y = 41.
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        Scene scene = PixelScene(32, 32);
        PixelTriangle a, b;
        a.p[0] = {10.2f, 10.2f}, a.p[1] = {10.8f, 10.3f}, a.p[2] = {10.4f, 10.9f};
        b.p[0] = {20.1f, 20.1f}, b.p[1] = {20.4f, 20.1f}, b.p[2] = {20.1f, 20.4f};
        AddPixelMesh(scene, {a, b}, "tiny");
        RenderOptions o;
        o.shading = s;
        o.coverage_count = true;
        RENDER_OR_SKIP(r, scene, o);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x)
                EXPECT_EQ(int(std::lround(r.framebuffer.color.at(x, y).r)), (x == 10 && y == 10) ? 1 : 0)
                    << ShadingName(s) << " pixel " << x << "," << y;
    }
}

// ---------------------------------------------------------------------------------------------
// The stress cases through every method
// ---------------------------------------------------------------------------------------------

class StressCaseTest : public ::testing::TestWithParam<std::tuple<int, Shading>> {};

TEST_P(StressCaseTest, FiniteInRangeNoCracks) {
    static const std::vector<StressCase> cases = StressCases();
    const StressCase& c = cases[size_t(std::get<0>(GetParam()))];
    const Shading s = std::get<1>(GetParam());
    if (s == Shading::Reference && !c.scene.objects[0].exact_sphere)
        GTEST_SKIP() << "the reference needs an exact surface";
    const StressOutcome o = RunStressCase(c, s);
    if (!o.available) GTEST_SKIP() << o.note;
    SCOPED_TRACE(c.name + " / " + std::string(ShadingName(s)) + ": " + c.what);
    EXPECT_EQ(o.nonfinite, 0u);          // no NaN or infinite channel
    EXPECT_EQ(o.negative, 0u);           // intensities are sums of non-negative terms
    EXPECT_EQ(o.above_max, 0u) << "max " << c.max_value;  // k_a I_a + sum I_l (k_d + k_s)
    EXPECT_GT(o.covered, 0u);
    if (c.exact_region) {
        EXPECT_EQ(o.cracks, 0u);         // every pixel centre inside the tiling is covered
        EXPECT_EQ(o.overlaps, 0u);       // ... and only once (shared edges drawn once)
        if (c.exact_total && IsScanline(s)) {
            EXPECT_EQ(o.covered, *c.exact_total) << "fill rule";
        }
    }
    if (c.name.rfind("n=", 0) == 0 || c.name == "light-on-sphere" || c.name.rfind("coords", 0) == 0) {
        EXPECT_EQ(o.overlaps, 0u);       // a convex closed mesh, back faces culled: never twice
    }
}

INSTANTIATE_TEST_SUITE_P(
    All, StressCaseTest,
    ::testing::Combine(::testing::Range(0, int(StressCases().size())), ::testing::ValuesIn(kAllMethods)),
    [](const auto& info) {
        static const std::vector<StressCase> cases = StressCases();
        std::string name = cases[size_t(std::get<0>(info.param))].name + "_" +
                           std::string(ShadingName(std::get<1>(info.param)));
        for (char& ch : name)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return name;
    });

// ---------------------------------------------------------------------------------------------
// Scale: coordinates near 1e6 and 1e-6 give the unit scene's image
// ---------------------------------------------------------------------------------------------

class ScaleTest : public ::testing::TestWithParam<Shading> {};

TEST_P(ScaleTest, HugeAndTinyCoordinatesMatchTheUnitScene) {
    const Shading s = GetParam();
    RenderOptions o;
    o.shading = s;
    o.width = o.height = 256;
    const Scene unit = BenchSphere(64);
    RENDER_OR_SKIP(base, unit, o);
    for (const StressCase& c : StressCases()) {
        if (c.name.rfind("coords", 0) != 0) continue;
        const RenderResult r = Render(c.scene, o);
        const Mask ma = r.framebuffer.CoverageMask(), mb = base.framebuffer.CoverageMask();
        const ErrorStats e = CompareImages(r.framebuffer.color, base.framebuffer.color, &ma, &mb);
        // Everything scales (eye, light, clip planes), so only float rounding differs: a few
        // silhouette pixels (of ~650) may flip, and shading differs in the 4th decimal at most.
        EXPECT_LE(e.only_a + e.only_b, 32u) << c.name;
        EXPECT_LE(e.max_abs, 2e-3) << c.name << " at " << e.max_x << "," << e.max_y;
        EXPECT_LE(e.rms, 1e-4) << c.name;
        EXPECT_EQ(NonFinite(r.framebuffer.color), 0u) << c.name;
    }
}

INSTANTIATE_TEST_SUITE_P(All, ScaleTest, ::testing::ValuesIn(kAllMethods),
                         [](const auto& info) {
                             std::string n(ShadingName(info.param));
                             for (char& ch : n)
                                 if (ch == '-') ch = '_';
                             return n;
                         });

// ---------------------------------------------------------------------------------------------
// Normals
// ---------------------------------------------------------------------------------------------

class NormalTest : public ::testing::TestWithParam<Shading> {};

TEST_P(NormalTest, UniformlyScaledNormalsShadeLikeUnitNormals) {
    // Scaling every vertex normal by the same k leaves every interpolated direction unchanged,
    // so a renderer that normalizes where the model needs unit vectors gives the same image.
    const Shading s = GetParam();
    RenderOptions o;
    o.shading = s;
    o.width = o.height = 256;
    const Scene unit = BenchSphere(32);
    RENDER_OR_SKIP(base, unit, o);
    for (float k : {1e-3f, 1e3f}) {
        Scene scaled = unit;
        for (Vec3& n : scaled.objects[0].mesh.normals) n *= k;
        const RenderResult r = Render(scaled, o);
        const ErrorStats e = CompareImages(r.framebuffer.color, base.framebuffer.color);
        EXPECT_LE(e.max_abs, 1e-4) << "k " << k << " at " << e.max_x << "," << e.max_y;
    }
}

TEST_P(NormalTest, CancellingNormalsGiveAFiniteAmbientOrBetterPixel) {
    // Vertex normals n and -n across a quad from x = 32.5 to 224.5: the interpolated normal is
    // exactly 0 at the pixel centres of column 128. Whatever direction the renderer picks there,
    // the pixel must be finite and at least the ambient term k_a I_a = 0.1.
    const Shading s = GetParam();
    if (s == Shading::Reference) GTEST_SKIP() << "no exact surface in this scene";
    for (const StressCase& c : StressCases()) {
        if (c.name != "cancelling-normals") continue;
        RenderOptions o;
        o.shading = s;
        o.width = o.height = 256;
        RENDER_OR_SKIP(r, c.scene, o);
        for (int y = 97; y < 159; ++y) {
            const Color p = r.framebuffer.color.at(128, y);
            ASSERT_TRUE(IsFinite(p)) << "y " << y;
            EXPECT_GE(p.r, 0.1f - 1e-5f) << "y " << y;
            EXPECT_LE(p.r, 1.3f + 1e-4f) << "y " << y;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(All, NormalTest, ::testing::ValuesIn(kAllMethods),
                         [](const auto& info) {
                             std::string n(ShadingName(info.param));
                             for (char& ch : n)
                                 if (ch == '-') ch = '_';
                             return n;
                         });

// ---------------------------------------------------------------------------------------------
// Fast Phong over growing normal spread, and the guard's switch point
// ---------------------------------------------------------------------------------------------

TEST(FastPhongSpread, ErrorStaysWithinTwoLevelsAndTheGuardSwitches) {
    bool first = true;
    size_t accepted_small = 0, not_accepted_large = 0;
    for (double spread : {2.0, 10.0, 20.0, 30.0, 45.0, 60.0, 90.0}) {
        const SpreadPoint p = MeasureSpread(spread);
        if (!p.available) GTEST_SKIP() << p.note;
        EXPECT_EQ(p.nonfinite, 0u) << spread;
        // The guard's tolerance is 1/255; allow a second level for what the guard's check
        // points miss between them (issue 7: fast Phong max error <= 2/255 vs exact Phong).
        EXPECT_LE(p.max_error, 2.0 / 255.0) << "spread " << spread << " deg";
        if (first) accepted_small = p.accepted;
        first = false;
        if (spread == 90.0) not_accepted_large = p.subdivided + p.fallback;
        // Beyond ~10 deg Gouraud is visibly worse than the guarded quadratic (RESEARCH.md:
        // Gouraud 0.015 at 17 deg, the 6-sample quadratic 0.0006).
        if (spread >= 20.0) {
            EXPECT_GT(p.gouraud_max_error, p.max_error) << spread;
        }
    }
    EXPECT_GT(accepted_small, 0u) << "2 deg: one quadratic is exact enough";
    EXPECT_GT(not_accepted_large, 0u) << "90 deg: the guard must subdivide or fall back";
}

}  // namespace
}  // namespace shadelab
