// Fast Phong (Eqs 14-43 .. 14-48): coefficients against finite differences of the exact rational
// form, the normal plane against the vertex normals, each form against the exact function where
// it must be exact, forward differences against direct evaluation, the error curve against
// ../shared/RESEARCH.md's measured table, and the guard's decisions.
#include "raster/fast_phong.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "shade/illumination.h"

namespace shadelab {
namespace {

// A screen triangle about 20 px across with a sphere-like patch of normals (~8 deg spread).
void MakeTriangle(FastPhongVertex v[3]) {
    v[0] = {Vec2(500.25f, 400.5f), glm::normalize(Vec3(0.10f, 0.20f, 1.0f)), Vec3(0.10f, 0.20f, 0.95f)};
    v[1] = {Vec2(521.75f, 404.0f), glm::normalize(Vec3(0.22f, 0.18f, 1.0f)), Vec3(0.21f, 0.18f, 0.93f)};
    v[2] = {Vec2(508.5f, 423.25f), glm::normalize(Vec3(0.14f, 0.05f, 1.0f)), Vec3(0.14f, 0.05f, 0.96f)};
}

Scene TwoLightScene(bool perspective, SpecularModel model) {
    Scene s;
    s.camera.projection = perspective ? Projection::Perspective : Projection::Orthographic;
    s.ambient = Color(1.0f);
    s.specular = model;
    Light point;
    point.position = Vec3(2.0f, 2.0f, 3.0f);
    point.intensity = Color(1.0f, 0.9f, 0.8f);
    Light sun;
    sun.kind = LightKind::Directional;
    sun.direction = glm::normalize(Vec3(0.3f, -0.2f, -1.0f));
    sun.intensity = Color(0.3f, 0.4f, 0.5f);
    s.lights = {point, sun};
    return s;
}

Scene DirectionalScene(SpecularModel model) {
    Scene s;
    s.camera.projection = Projection::Orthographic;  // V constant: the Taylor forms' assumption
    s.ambient = Color(1.0f);
    s.specular = model;
    Light sun;
    sun.kind = LightKind::Directional;
    sun.direction = glm::normalize(Vec3(-0.4f, -0.3f, -1.0f));
    sun.intensity = Color(1.0f);
    s.lights = {sun};
    return s;
}

Material Shiny() {
    Material m;
    m.color = Color(0.9f, 0.6f, 0.3f);
    m.k_a = 0.1f;
    m.k_d = 0.7f;
    m.k_s = 0.5f;
    m.n = 32.0f;
    return m;
}

double MaxDiff(const Color& a, const Color& b) {
    return std::max({std::abs(double(a.r) - b.r), std::abs(double(a.g) - b.g),
                     std::abs(double(a.b) - b.b)});
}

TEST(FastPhongTaylor, CoefficientsMatchFiniteDifferencesOfEq14_46) {
    FastPhongVertex v[3];
    MakeTriangle(v);
    const Vec2 o = (v[0].p + v[1].p + v[2].p) / 3.0f;
    DVec3 A, B, C;
    ASSERT_TRUE(SolveNormalPlane(v, o.x, o.y, A, B, C));
    for (const DVec3& Lraw : {DVec3(0.3, 0.4, 1.0), DVec3(-0.6, 0.2, 0.7), DVec3(0.9, -0.5, 0.2)}) {
        const RationalCoeffs k = DotProducts(glm::normalize(Lraw), A, B, C);
        double T[6];
        TaylorCoefficients(k, T);
        // Central differences of the exact Eq 14-46 at the origin. N turns on a scale of ~300 px,
        // so with h = 0.02 px the truncation is ~ (h/300)^2 ~ 1e-8 relative, the rounding of the
        // second differences ~ 1e-16 / h^2 ~ 3e-13 absolute.
        const double h = 0.02;
        auto f = [&](double x, double y) { return RationalDiffuse(k, x, y); };
        const double f0 = f(0, 0);
        const double fx = (f(h, 0) - f(-h, 0)) / (2 * h), fy = (f(0, h) - f(0, -h)) / (2 * h);
        const double fxx = (f(h, 0) - 2 * f0 + f(-h, 0)) / (h * h);
        const double fyy = (f(0, h) - 2 * f0 + f(0, -h)) / (h * h);
        const double fxy = (f(h, h) - f(h, -h) - f(-h, h) + f(-h, -h)) / (4 * h * h);
        EXPECT_NEAR(T[0], f0, 1e-15);
        EXPECT_NEAR(T[1], fy, 1e-7 * std::abs(fy) + 1e-12) << "T1 = df/dy";
        EXPECT_NEAR(T[2], fx, 1e-7 * std::abs(fx) + 1e-12) << "T2 = df/dx";
        EXPECT_NEAR(T[3], fyy / 2, 1e-5 * std::abs(fyy) + 1e-11) << "T3 = f_yy / 2";
        EXPECT_NEAR(T[4], fxy, 1e-5 * std::abs(fxy) + 1e-11) << "T4 = f_xy";
        EXPECT_NEAR(T[5], fxx / 2, 1e-5 * std::abs(fxx) + 1e-11) << "T5 = f_xx / 2";
    }
}

TEST(FastPhongTaylor, DotProductsEq14_47ByHand) {
    // [Eq 14-47] L = (0, 0, 1), A = (1, 2, 3), B = (0, 1, 0), C = (0, 0, 2):
    // a = L.A = 3, b = L.B = 0, c = L.C = 2, d = A.A = 1 + 4 + 9 = 14, e = 2 A.B = 4,
    // f = B.B = 1, g = 2 A.C = 12, h = 2 B.C = 0, i = C.C = 4.
    const RationalCoeffs k = DotProducts(DVec3(0, 0, 1), DVec3(1, 2, 3), DVec3(0, 1, 0), DVec3(0, 0, 2));
    EXPECT_DOUBLE_EQ(k.a, 3.0);
    EXPECT_DOUBLE_EQ(k.b, 0.0);
    EXPECT_DOUBLE_EQ(k.c, 2.0);
    EXPECT_DOUBLE_EQ(k.d, 14.0);
    EXPECT_DOUBLE_EQ(k.e, 4.0);
    EXPECT_DOUBLE_EQ(k.f, 1.0);
    EXPECT_DOUBLE_EQ(k.g, 12.0);
    EXPECT_DOUBLE_EQ(k.h, 0.0);
    EXPECT_DOUBLE_EQ(k.i, 4.0);
    // [Eq 14-46] at (x, y) = (1, 0): (3 + 2) / sqrt(14 + 12 + 4) = 5 / sqrt(30), which is
    // [Eq 14-45] L.N / |N| for N = A + C = (1, 2, 5): 5 / sqrt(1 + 4 + 25).
    EXPECT_DOUBLE_EQ(RationalDiffuse(k, 1.0, 0.0), 5.0 / std::sqrt(30.0));
}

TEST(FastPhongTaylor, HandComputedCoefficients) {
    // a = 0, b = 0, c = 1, d = 0, e = 0, f = 0, g = 2, h = 0, i = 1: f(x) = 1 / sqrt(1 + 2x)
    // = 1 - x + 3/2 x^2 - ...: T0 = 1, T2 = -1, T5 = 3/2 (from 3cg^2/8 = 12/8), the rest 0.
    const RationalCoeffs k{0, 0, 1, 0, 0, 0, 2, 0, 1};
    double T[6];
    TaylorCoefficients(k, T);
    EXPECT_DOUBLE_EQ(T[0], 1.0);
    EXPECT_DOUBLE_EQ(T[1], 0.0);
    EXPECT_DOUBLE_EQ(T[2], -1.0);
    EXPECT_DOUBLE_EQ(T[3], 0.0);
    EXPECT_DOUBLE_EQ(T[4], 0.0);
    EXPECT_DOUBLE_EQ(T[5], 1.5);
    // c = 1, g = 2, i = 4: f = (4 + 2x)^(-1/2) = 1/2 (1 + x/2)^(-1/2) = 1/2 - x/8 + 3/64 x^2 ...
    // T5 = 3 c g^2 / (8 i^2 sqrt i) = 12 / 256 = 3/64; the misprint "3 i g^2" would give 48/256.
    TaylorCoefficients(RationalCoeffs{0, 0, 1, 0, 0, 0, 2, 0, 4}, T);
    EXPECT_DOUBLE_EQ(T[0], 0.5);
    EXPECT_DOUBLE_EQ(T[2], -0.125);
    EXPECT_DOUBLE_EQ(T[5], 3.0 / 64.0);
}

TEST(FastPhongNormalPlane, ReproducesTheThreeVertexNormals) {
    FastPhongVertex v[3];
    MakeTriangle(v);
    // [Eq 14-44] N_k = A (x_k - ox) + B (y_k - oy) + C, for several origins (far ones too).
    for (const Vec2 o : {v[0].p, (v[0].p + v[1].p + v[2].p) / 3.0f, Vec2(0.0f), Vec2(4000.0f, -3000.0f)}) {
        DVec3 A, B, C;
        ASSERT_TRUE(SolveNormalPlane(v, o.x, o.y, A, B, C));
        for (int k = 0; k < 3; ++k) {
            const DVec3 N = A * (double(v[k].p.x) - o.x) + B * (double(v[k].p.y) - o.y) + C;
            const double err = glm::length(N - DVec3(v[k].N));
            EXPECT_LT(err, 1e-12 * (1.0 + glm::length(C))) << "vertex " << k << " origin " << o.x;
        }
    }
    // Collinear screen points: no plane.
    FastPhongVertex d[3];
    MakeTriangle(d);
    d[2].p = 0.5f * (d[0].p + d[1].p);
    DVec3 A, B, C;
    EXPECT_FALSE(SolveNormalPlane(d, 0, 0, A, B, C));
}

TEST(FastPhongForms, ValueAtTheExpansionOriginIsExact) {
    FastPhongVertex v[3];
    MakeTriangle(v);
    const Material m = Shiny();
    for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
        // Vertex form: exact at vertex 0 when L and V are constant (directional light,
        // orthographic camera), the textbook's setting.
        const Scene dir = DirectionalScene(model);
        const FastPhongTriangle tv = SetupFastPhong(v, dir, m, FastPhongForm::Vertex, 1.0f, 0);
        EXPECT_EQ(tv.info.origin, v[0].p);
        EXPECT_TRUE(tv.has_spec);
        EXPECT_LT(MaxDiff(tv.Evaluate(v[0].p.x, v[0].p.y), ExactPhongAt(v, dir, m, v[0].p.x, v[0].p.y)), 2e-6);
        // Centroid form: exact at the centroid even with a point light and a perspective camera
        // (L and V are taken there).
        const Scene two = TwoLightScene(true, model);
        const FastPhongTriangle tc = SetupFastPhong(v, two, m, FastPhongForm::Centroid, 1.0f, 0);
        const Vec2 c = tc.info.origin;
        EXPECT_LT(MaxDiff(tc.Evaluate(c.x, c.y), ExactPhongAt(v, two, m, c.x, c.y)), 2e-6);
        // And not trivially: away from the origin the form differs from the exact function.
        EXPECT_GT(MaxDiff(tv.Evaluate(v[1].p.x, v[1].p.y), ExactPhongAt(v, dir, m, v[1].p.x, v[1].p.y)), 0.0);
    }
}

TEST(FastPhongForms, QuadraticIsExactAtItsSixSamples) {
    FastPhongVertex v[3];
    MakeTriangle(v);
    const Material m = Shiny();
    for (bool perspective : {true, false}) {
        const Scene s = TwoLightScene(perspective, SpecularModel::Phong);
        const FastPhongTriangle t = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, 1.0f, 0);
        EXPECT_FALSE(t.has_spec);  // the whole intensity is in I[c]
        for (int k = 0; k < 6; ++k) {
            const Vec2 p = t.info.sample_p[k];
            const Color exact = ExactPhongAt(v, s, m, p.x, p.y);
            EXPECT_LT(MaxDiff(t.Evaluate(p.x, p.y), exact), 2e-6) << "sample " << k;
            EXPECT_LT(MaxDiff(t.info.sample_I[k], exact), 2e-6) << "sample " << k;
        }
        // Vertex intensities handed in give the same triangle.
        Color vi[3];
        for (int k = 0; k < 3; ++k) vi[k] = ExactPhongAtVertex(v[k], s, m);
        const FastPhongTriangle t2 = SetupFastPhong(v, vi, s, m, FastPhongForm::Quadratic, 1.0f, 0);
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j < 6; ++j) EXPECT_NEAR(t2.I[c].T[j], t.I[c].T[j], 1e-9);
    }
}

TEST(FastPhongForms, ExactFunctionIsBarycentricPhong) {
    // At a vertex ExactPhongAt is the illumination model with that vertex's normal and position.
    FastPhongVertex v[3];
    MakeTriangle(v);
    const Scene s = TwoLightScene(true, SpecularModel::Phong);
    const Material m = Shiny();
    for (int k = 0; k < 3; ++k) {
        const Color direct = Illuminate(s, m, v[k].P, glm::normalize(v[k].N), s.camera.ToEye(v[k].P));
        EXPECT_LT(MaxDiff(ExactPhongAt(v, s, m, v[k].p.x, v[k].p.y), direct), 1e-6);
    }
}

TEST(FastPhongForwardDiff, MatchesDirectEvaluationOver4096Pixels) {
    // A quadratic that stays O(1) over a 4096 px span: T5 4096^2 ~ 2, T2 4096 ~ 1.
    Quadratic q;
    q.T[0] = 0.4, q.T[1] = -2e-4, q.T[2] = 2.5e-4, q.T[3] = -3e-8, q.T[4] = 5e-8, q.T[5] = -1.2e-7;
    q.ox = 17.5, q.oy = 300.5;
    const double y = 310.5, x0 = 0.5;
    ForwardDiff fd = SpanStart(q, x0, y);
    double worst = 0.0;
    for (int k = 0; k < 4096; ++k) {
        worst = std::max(worst, std::abs(fd.f - q(x0 + k, y)));
        fd.Step();
    }
    // Bound: each step rounds f and d by ~eps |value|; the d error accumulates k eps |d| and
    // f sums it: ~ n^2/2 eps |d| + n eps |f| ~ 8e6 * 1.1e-16 * 1e-3 + 4096 * 1.1e-16 * 2 < 1e-11.
    EXPECT_LT(worst, 1e-11) << "forward differences drift " << worst;
    // The direct span form agrees with the quadratic too (no accumulation: rounding only).
    const SpanPoly sp = SpanPolynomial(q, x0, y);
    double worst_direct = 0.0;
    for (int k = 0; k < 4096; ++k) worst_direct = std::max(worst_direct, std::abs(sp(k) - q(x0 + k, y)));
    EXPECT_LT(worst_direct, 1e-13);
    // The first step is exactly q(x0 + 1) - q(x0) in exact arithmetic.
    const ForwardDiff s = SpanStart(q, x0, y);
    EXPECT_NEAR(s.f + s.d, q(x0 + 1, y), 1e-15);
    EXPECT_DOUBLE_EQ(s.dd, 2.0 * q.T[5]);
}

TEST(FastPhongPowTable, WithinItsStatedBound) {
    const PowTable table(32.0f);
    double worst = 0.0;
    for (int k = 0; k <= 100000; ++k) {
        const double x = k / 100000.0;
        worst = std::max(worst, std::abs(double(table(float(x))) - std::pow(x, 32.0)));
    }
    // n (n - 1) / (8 kSize^2) = 992 / 8388608 = 1.18e-4, plus float rounding.
    EXPECT_LT(worst, 1.19e-4);
    EXPECT_EQ(table(0.0f), 0.0f);
    EXPECT_EQ(table(1.0f), 1.0f);
    EXPECT_EQ(table(-0.5f), 0.0f);
}

// ../shared/RESEARCH.md's measured max errors at spreads 8.7, 17.3, 25.9, 34.5, 51.3 degrees.
struct ResearchRow {
    double half_angle, spread, gouraud, vertex, centroid, quadratic;
};
constexpr ResearchRow kResearch[] = {{5, 8.7, 0.0038, 0.0016, 0.0003, 0.0001},
                                     {10, 17.3, 0.015, 0.013, 0.0025, 0.0006},
                                     {15, 25.9, 0.034, 0.043, 0.0087, 0.0021},
                                     {20, 34.5, 0.060, 0.099, 0.022, 0.0050},
                                     {30, 51.3, 0.134, 0.301, 0.083, 0.017}};

TEST(FastPhongErrorCurve, MonotonicAndMatchesResearchTable) {
    // Our measurement: the worst over 13 light directions of the max error over a 60-step
    // barycentric grid. Stated agreement with the table: within a factor 1.5 either way
    // (the table's light directions are not documented; values of 1e-4 are rounded there,
    // so the smallest row gets a factor 2).
    FastPhongErrorPoint prev;
    for (const ResearchRow& row : kResearch) {
        const FastPhongErrorPoint e = MeasureFastPhongErrorWorst(row.half_angle);
        EXPECT_NEAR(e.spread_deg, row.spread, 0.06);
        const double factor = row.quadratic < 0.0002 ? 2.0 : 1.5;
        auto within = [&](double ours, double theirs, const char* what) {
            EXPECT_LT(ours, theirs * factor) << what << " at spread " << row.spread;
            EXPECT_GT(ours, theirs / factor) << what << " at spread " << row.spread;
        };
        within(e.gouraud, row.gouraud, "gouraud");
        within(e.vertex, row.vertex, "vertex");
        within(e.centroid, row.centroid, "centroid");
        within(e.quadratic, row.quadratic, "quadratic");
        EXPECT_GT(e.gouraud, prev.gouraud);
        EXPECT_GT(e.vertex, prev.vertex);
        EXPECT_GT(e.centroid, prev.centroid);
        EXPECT_GT(e.quadratic, prev.quadratic);
        EXPECT_LT(e.quadratic, e.centroid);
        EXPECT_LT(e.centroid, e.vertex);
        prev = e;
    }
    // Where each stays under 1/255 (RESEARCH: vertex 12, centroid 20, quadratic 32 degrees).
    EXPECT_LT(MeasureFastPhongErrorWorst(10.0).centroid, 1.0 / 255);  // 17.3 deg
    EXPECT_GT(MeasureFastPhongErrorWorst(10.0).vertex, 1.0 / 255);
    EXPECT_LT(MeasureFastPhongErrorWorst(18.0).quadratic, 1.0 / 255);  // 31.1 deg
    EXPECT_GT(MeasureFastPhongErrorWorst(20.0).quadratic, 1.0 / 255);  // 34.5 deg
}

TEST(FastPhongErrorCurve, Print) {
    // The table docs/fast-phong.md quotes (run: shadelab_tests --gtest_filter=*Print).
    std::printf("spread_deg gouraud vertex centroid quadratic | guard: vertex centroid quadratic\n");
    for (double r = 3.0; r <= 30.0; r += 3.0) {
        const FastPhongErrorPoint e = MeasureFastPhongErrorWorst(r);
        std::printf("%6.2f  %.5f %.5f %.5f %.6f | %.5f %.5f %.6f\n", e.spread_deg, e.gouraud,
                    e.vertex, e.centroid, e.quadratic, e.guard_vertex, e.guard_centroid,
                    e.guard_quadratic);
        EXPECT_LE(e.guard_quadratic, e.quadratic * 1.0001);  // check points are on the grid's span
    }
}

TEST(FastPhongGuard, SubdividesAboveToleranceAndAcceptsBelow) {
    const float tol = 1.0f / 255.0f;
    FastPhongVertex v[3];
    Scene s;
    Material m;
    // 8.7 deg spread: every form is under 1/255 (max 0.0014, RESEARCH 0.0016).
    MakeSpreadTriangle(5.0, v, s, m, 40.0, 270.0);
    for (FastPhongForm form : {FastPhongForm::Vertex, FastPhongForm::Centroid, FastPhongForm::Quadratic}) {
        const FastPhongTriangle t = SetupFastPhong(v, s, m, form, tol, 0);
        EXPECT_EQ(t.decision, FastPhongDecision::Accept) << int(form) << " est " << t.info.est_error;
        EXPECT_LE(t.info.est_error, tol);
        EXPECT_EQ(t.info.decision, t.decision);
    }
    // 34.5 deg: vertex and centroid forms are well above (0.08, 0.019), the quadratic is at 0.0035.
    MakeSpreadTriangle(20.0, v, s, m, 40.0, 270.0);
    for (FastPhongForm form : {FastPhongForm::Vertex, FastPhongForm::Centroid}) {
        const FastPhongTriangle t = SetupFastPhong(v, s, m, form, tol, 0);
        EXPECT_EQ(t.decision, FastPhongDecision::Subdivide) << int(form);
        EXPECT_GT(t.info.est_error, tol);
        EXPECT_EQ(SetupFastPhong(v, s, m, form, tol, kFastPhongMaxDepth).decision,
                  FastPhongDecision::Fallback);
        EXPECT_EQ(SetupFastPhong(v, s, m, form, tol, kFastPhongMaxDepth - 1).decision,
                  FastPhongDecision::Subdivide);
    }
    EXPECT_EQ(SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0).decision,
              FastPhongDecision::Accept);
    // 51.3 deg: the quadratic too; subdividing at the edge midpoints (normals averaged, not
    // renormalized) cuts its error by about 2^3 per level.
    MakeSpreadTriangle(30.0, v, s, m, 40.0, 270.0);
    const FastPhongTriangle parent = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0);
    EXPECT_EQ(parent.decision, FastPhongDecision::Subdivide);
    auto mid = [&](int a, int b) {
        return FastPhongVertex{0.5f * (v[a].p + v[b].p), 0.5f * (v[a].N + v[b].N), 0.5f * (v[a].P + v[b].P)};
    };
    const FastPhongVertex m01 = mid(0, 1), m12 = mid(1, 2), m20 = mid(2, 0);
    const FastPhongVertex kids[4][3] = {{v[0], m01, m20}, {m01, v[1], m12}, {m20, m12, v[2]}, {m01, m12, m20}};
    for (const auto& kid : kids) {
        const FastPhongTriangle t = SetupFastPhong(kid, s, m, FastPhongForm::Quadratic, tol, 1);
        EXPECT_EQ(t.decision, FastPhongDecision::Accept) << t.info.est_error;
        EXPECT_LT(t.info.est_error, parent.info.est_error / 4);
        // The child's exact function is the parent's (same linear N and P field).
        const Vec2 c = (kid[0].p + kid[1].p + kid[2].p) / 3.0f;
        EXPECT_LT(MaxDiff(ExactPhongAt(kid, s, m, c.x, c.y), ExactPhongAt(v, s, m, c.x, c.y)), 1e-6);
    }
}

TEST(FastPhongGuard, DegenerateTrianglesFallBack) {
    FastPhongVertex v[3];
    MakeTriangle(v);
    const Scene s = TwoLightScene(true, SpecularModel::Phong);
    const Material m = Shiny();
    FastPhongVertex d[3] = {v[0], v[1], v[2]};
    d[2].p = d[1].p;  // zero area
    FastPhongTriangle t = SetupFastPhong(d, s, m, FastPhongForm::Quadratic, 1.0f / 255, 0);
    EXPECT_EQ(t.decision, FastPhongDecision::Fallback);
    EXPECT_TRUE(std::isinf(t.info.est_error));
    d[2] = v[2];
    d[1].p.x = std::nanf("");
    t = SetupFastPhong(d, s, m, FastPhongForm::Centroid, 1.0f / 255, 0);
    EXPECT_EQ(t.decision, FastPhongDecision::Fallback);
    EXPECT_EQ(std::string(FastPhongDecisionName(t.decision)), "fallback");
}

}  // namespace
}  // namespace shadelab

namespace shadelab {
namespace {

TEST(FastPhongGuard, SeesTheTerminatorKink) {
    // Light tilted 80 deg from the cone's axis, half-angle 25 deg: N.L runs from cos 55 = 0.57 to
    // cos 105 = -0.26 across the triangle, so max(N.L, 0) has a kink inside it. The estimate
    // (which checks where N.L crosses 0 on the edges) must see most of the true maximum.
    FastPhongVertex v[3];
    Scene s;
    Material m;
    MakeSpreadTriangle(25.0, v, s, m, 80.0, 90.0);
    const FastPhongTriangle t = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, 1.0f / 255, 0);
    double truth = 0.0;
    const int G = 60;
    for (int i = 0; i <= G; ++i) {
        for (int j = 0; i + j <= G; ++j) {
            const float l1 = float(i) / G, l2 = float(j) / G, l0 = 1.0f - l1 - l2;
            const Vec2 p = l0 * v[0].p + l1 * v[1].p + l2 * v[2].p;
            truth = std::max(truth, MaxDiff(t.Evaluate(p.x, p.y), ExactPhongAt(v, s, m, p.x, p.y)));
        }
    }
    EXPECT_GT(truth, 1.0 / 255) << "the kink should matter at this size";
    EXPECT_GT(t.info.est_error, 0.8 * truth) << "true " << truth;
    EXPECT_LE(t.info.est_error, truth * 1.05);  // the kink itself lies between grid points
    EXPECT_GT(t.info.checks, 7);  // the crossing checks were made
    EXPECT_EQ(t.decision, FastPhongDecision::Subdivide);
}

// A split triangle (one light's term per pixel) is exact at its six samples (vertices, edge
// midpoints): R and F are their P2 interpolants.
void ExpectExactAtTheSixSamples(const FastPhongVertex v[3], const Scene& s, const Material& m,
                                const FastPhongTriangle& t) {
    const float nodes[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0}, {0, 0.5f, 0.5f}, {0.5f, 0, 0.5f}};
    for (const auto& w : nodes) {
        const Vec2 p = w[0] * v[0].p + w[1] * v[1].p + w[2] * v[2].p;
        EXPECT_LT(MaxDiff(t.Evaluate(p.x, p.y), ExactPhongAt(v, s, m, p.x, p.y)), 2e-6) << p.x << ", " << p.y;
    }
}

// The largest error against exact Phong over a 60-step barycentric grid of t's form (`split`)
// and of the plain P2 interpolant of its six samples (`plain`: what one quadratic through them
// would draw).
struct GridErrors {
    double split = 0.0, plain = 0.0;
};
GridErrors SplitAndPlainErrors(const FastPhongVertex v[3], const Scene& s, const Material& m,
                               const FastPhongTriangle& t) {
    const Color* f = t.info.sample_I;
    GridErrors e;
    const int G = 60;
    for (int i = 0; i <= G; ++i) {
        for (int j = 0; i + j <= G; ++j) {
            const float l1 = float(i) / G, l2 = float(j) / G, l0 = 1.0f - l1 - l2;
            const Vec2 p = l0 * v[0].p + l1 * v[1].p + l2 * v[2].p;
            const Color exact = ExactPhongAt(v, s, m, p.x, p.y);
            const Color p2 = f[0] * (l0 * (2 * l0 - 1)) + f[1] * (l1 * (2 * l1 - 1)) + f[2] * (l2 * (2 * l2 - 1)) +
                             f[3] * (4 * l0 * l1) + f[4] * (4 * l1 * l2) + f[5] * (4 * l2 * l0);
            e.split = std::max(e.split, MaxDiff(t.Evaluate(p.x, p.y), exact));
            e.plain = std::max(e.plain, MaxDiff(p2, exact));
        }
    }
    return e;
}

// A smaller triangle across the terminator (half-angle 15 deg, the light 85 deg off the axis: N.L
// from about cos 70 = 0.34 to cos 100 = -0.17). One quadratic through the six samples misses the kink by
// more than the tolerance; with the light's diffuse split off and clamped per pixel,
// I = R + I_l k_d O_d max(D, 0), the form is exact at the six samples, within the tolerance
// everywhere, and the guard's estimate bounds its true error.
TEST(FastPhongGuard, ClampsTheDiffuseAtTheTerminatorInsteadOfSubdividing) {
    FastPhongVertex v[3];
    Scene s;
    Material m;
    MakeSpreadTriangle(15.0, v, s, m, 85.0, 0.0);
    const float tol = 1.0f / 255;
    const FastPhongTriangle t = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0);
    ASSERT_EQ(t.info.clamped_light, 0);
    EXPECT_EQ(t.decision, FastPhongDecision::Accept);
    EXPECT_TRUE(t.has_spec);
    EXPECT_EQ(t.n, 1.0f);
    const Color scale = s.lights[0].intensity * m.k_d * m.color;  // I_l k_d O_d (k_a = k_s = 0 here)
    EXPECT_LT(MaxDiff(t.spec_scale, scale), 1e-7);
    ExpectExactAtTheSixSamples(v, s, m, t);
    // N.L takes both signs at the vertices; over a dense grid the clamped form stays within the
    // tolerance and its estimate, and the plain P2 interpolant of the same samples does not.
    const Vec3 L = -s.lights[0].direction;
    double min_NL = 1.0, max_NL = -1.0;
    for (int k = 0; k < 3; ++k) {
        const double NL = glm::dot(glm::normalize(v[k].N), L);
        min_NL = std::min(min_NL, NL);
        max_NL = std::max(max_NL, NL);
    }
    EXPECT_LT(min_NL, -0.05);
    EXPECT_GT(max_NL, 0.2);
    const GridErrors e = SplitAndPlainErrors(v, s, m, t);
    EXPECT_GT(e.plain, tol) << "one quadratic would have been refused";
    EXPECT_LE(e.split, tol);
    EXPECT_GE(t.info.est_error * 1.05 + 1e-6, e.split) << "estimate " << t.info.est_error << " true " << e.split;
    // Without a terminator on the triangle nothing is clamped.
    MakeSpreadTriangle(15.0, v, s, m, 40.0, 0.0);
    const FastPhongTriangle lit = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0);
    EXPECT_EQ(lit.info.clamped_light, -1);
    EXPECT_FALSE(lit.has_spec);
}

// A highlight inside the triangle (half-angle 5 deg, light and eye on the cone's axis, Phong V.R
// with n = 32): (V.R)^32 is too curved for one quadratic, V.R is not. With the specular base
// split off and raised to n per pixel, I = R + I_l k_s O_s max(S, 0)^n (the lecture's
// specular term "by the same approach"), the form is exact at the six samples, within the
// tolerance and its estimate everywhere.
TEST(FastPhongGuard, RaisesTheHighlightsBaseToNPerPixelInsteadOfSubdividing) {
    FastPhongVertex v[3];
    Scene s;
    Material m;
    MakeSpreadTriangle(5.0, v, s, m, 0.0, 0.0);
    s.camera.projection = Projection::Orthographic;  // V = +z, the cone's axis
    m.k_d = 0.3f;
    m.k_s = 0.5f;
    m.n = 32.0f;
    const float tol = 1.0f / 255;
    const FastPhongTriangle t = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0);
    ASSERT_EQ(t.info.highlight_light, 0);
    EXPECT_EQ(t.info.clamped_light, -1);
    EXPECT_EQ(t.decision, FastPhongDecision::Accept);
    EXPECT_TRUE(t.has_spec);
    EXPECT_EQ(t.n, 32.0f);
    EXPECT_LT(MaxDiff(t.spec_scale, s.lights[0].intensity * m.k_s * m.specular_color), 1e-7);
    ExpectExactAtTheSixSamples(v, s, m, t);
    const GridErrors e = SplitAndPlainErrors(v, s, m, t);
    EXPECT_GT(e.plain, tol) << "one quadratic would have been refused";
    EXPECT_LE(e.split, tol);
    EXPECT_GE(t.info.est_error * 1.05 + 1e-6, e.split) << "estimate " << t.info.est_error << " true " << e.split;
    // Without a specular term there is nothing to raise: k_s = 0 keeps the plain quadratic
    // (accepted here: the diffuse alone is smooth enough).
    m.k_s = 0.0f;
    const FastPhongTriangle matte = SetupFastPhong(v, s, m, FastPhongForm::Quadratic, tol, 0);
    EXPECT_EQ(matte.info.highlight_light, -1);
    EXPECT_FALSE(matte.has_spec);
    EXPECT_EQ(matte.decision, FastPhongDecision::Accept);
}

}  // namespace
}  // namespace shadelab

namespace shadelab {
namespace {

TEST(FastPhongErrorCurve, SpecularPrintAndOrdering) {
    // The specular term alone (k_s = 1): printed for docs/fast-phong.md.
    std::printf("specular  spread_deg gouraud vertex centroid quadratic\n");
    for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
        for (float n : {10.0f, 32.0f, 50.0f}) {
            for (double r : {2.5, 5.0, 10.0}) {
                const FastPhongErrorPoint e = MeasureFastPhongSpecularError(r, n, model);
                std::printf("%s n=%2.0f %6.2f  %.4f %.4f %.4f %.4f\n",
                            model == SpecularModel::Phong ? "phong" : "blinn", n, e.spread_deg,
                            e.gouraud, e.vertex, e.centroid, e.quadratic);
            }
        }
    }
    // A sharp highlight: the Taylor polynomial of the base with a per-pixel power (centroid form)
    // beats fitting the whole s^n with one quadratic; both beat Gouraud. Phong V.R, n = 32,
    // 8.7 deg spread (bench-sphere 64 has ~5-8 deg).
    const FastPhongErrorPoint e = MeasureFastPhongSpecularError(5.0, 32.0f, SpecularModel::Phong);
    EXPECT_LT(e.centroid, e.quadratic);
    EXPECT_LT(e.quadratic, e.gouraud);
    EXPECT_GT(e.quadratic, 1.0 / 255);  // so the guard has work to do near highlights
    // Error grows with n at a fixed spread (RESEARCH: the power magnifies the base's error).
    EXPECT_LT(MeasureFastPhongSpecularError(5.0, 10.0f, SpecularModel::Blinn).centroid,
              MeasureFastPhongSpecularError(5.0, 50.0f, SpecularModel::Blinn).centroid);
}

}  // namespace
}  // namespace shadelab

namespace shadelab {
namespace {

bool AllFinite(const FastPhongTriangle& t) {
    for (const Quadratic& q : t.I)
        for (double c : q.T)
            if (!std::isfinite(c)) return false;
    return true;
}

TEST(FastPhongGuard, HostileInputNeverAcceptsNonFiniteQuadratics) {
    const Scene s = TwoLightScene(true, SpecularModel::Phong);
    const Material m = Shiny();
    for (FastPhongForm form : {FastPhongForm::Vertex, FastPhongForm::Centroid, FastPhongForm::Quadratic}) {
        FastPhongVertex v[3];
        MakeTriangle(v);
        // Zero vertex normal: Eq 14-46's denominator vanishes there.
        v[1].N = Vec3(0.0f);
        FastPhongTriangle t = SetupFastPhong(v, s, m, form, 1.0f / 255, 0);
        EXPECT_TRUE(t.decision != FastPhongDecision::Accept || AllFinite(t)) << int(form);
        // Infinite normal component.
        MakeTriangle(v);
        v[2].N.x = std::numeric_limits<float>::infinity();
        t = SetupFastPhong(v, s, m, form, 1.0f / 255, 0);
        EXPECT_EQ(t.decision, FastPhongDecision::Fallback) << int(form);
        // Far from the origin (1e7 px): the frame is relative to the triangle, values stay sane.
        MakeTriangle(v);
        for (auto& c : v) c.p += Vec2(1e7f, -1e7f);
        t = SetupFastPhong(v, s, m, form, 1.0f / 255, 0);
        EXPECT_TRUE(AllFinite(t)) << int(form);
        if (t.decision == FastPhongDecision::Accept) {
            const Vec2 c = (v[0].p + v[1].p + v[2].p) / 3.0f;
            EXPECT_LT(MaxDiff(t.Evaluate(c.x, c.y), ExactPhongAt(v, s, m, c.x, c.y)), 1.0 / 255);
        }
    }
}

// A quad about 22 px across continuing MakeTriangle's patch of normals (corners 0, 1, 2 are
// MakeTriangle's; corner 3 closes it on the far side of diagonal 02).
void MakeQuad(FastPhongVertex q[4]) {
    MakeTriangle(q);
    std::swap(q[1], q[2]);  // 0, 2, 1 -> counter-clockwise order 0, 1, 2 below
    q[3] = {Vec2(487.5f, 418.0f), glm::normalize(Vec3(0.02f, 0.08f, 1.0f)), Vec3(0.02f, 0.08f, 0.97f)};
    std::swap(q[1], q[3]);
    std::swap(q[2], q[3]);
}

void QuadFan(const FastPhongVertex q[4], FastPhongVertex a[3], FastPhongVertex b[3]) {
    a[0] = q[0]; a[1] = q[1]; a[2] = q[2];
    b[0] = q[0]; b[1] = q[2]; b[2] = q[3];
}

// The least-squares quadratic through nine points reproduces any quadratic exactly: T0..T5 set by
// hand, sampled at a quad's corners and midpoints, come back to 1e-9.
TEST(FastPhongQuad, LeastSquaresReproducesAQuadratic) {
    const double T[3][6] = {{0.5, 0.01, -0.02, 3e-4, -2e-4, 1e-4},
                            {0.25, -0.004, 0.006, -1e-4, 5e-5, 2e-4},
                            {1.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
    const Vec2 p[9] = {{10, 10}, {40, 12}, {42, 38}, {8, 35}, {25, 11}, {41, 25}, {25, 24}, {25, 36.5}, {9, 22.5}};
    Color I[9];
    for (int k = 0; k < 9; ++k) {
        float v[3];
        for (int c = 0; c < 3; ++c) {
            const double dx = p[k].x - 20.0, dy = p[k].y - 30.0;
            v[c] = float(T[c][0] + T[c][1] * dy + T[c][2] * dx + T[c][3] * dy * dy + T[c][4] * dx * dy + T[c][5] * dx * dx);
        }
        I[k] = Color(v[0], v[1], v[2]);
    }
    Quadratic q[3];
    ASSERT_TRUE(FitQuadratic(p, I, 9, 20.0, 30.0, q));
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 6; ++k) EXPECT_NEAR(q[c].T[k], T[c][k], 2e-7 * (1.0 + std::abs(T[c][k]) * 1e3)) << c << " " << k;
    // Points on one line do not determine a quadratic.
    const Vec2 line[6] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}};
    EXPECT_FALSE(FitQuadratic(line, I, 6, 0.0, 0.0, q));
    EXPECT_FALSE(FitQuadratic(p, I, 5, 20.0, 30.0, q));
}

// kP2Lebesgue is the maximum of the summed |P2 basis| over the triangle (5/3, at the centroid).
TEST(FastPhongQuad, LebesgueConstantOfP2Interpolation) {
    double worst = 0.0;
    const int n = 120;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
            const double l0 = double(i) / n, l1 = double(j) / n, l2 = 1.0 - l0 - l1;
            const double s = std::abs(l0 * (2 * l0 - 1)) + std::abs(l1 * (2 * l1 - 1)) + std::abs(l2 * (2 * l2 - 1)) +
                             4 * (l0 * l1 + l1 * l2 + l2 * l0);
            worst = std::max(worst, s);
        }
    EXPECT_NEAR(worst, kP2Lebesgue, 1e-12);
}

// FitFastPhongQuad's 3 x 3 form of the least squares gives the normal equations' quadratic, its
// residuals are those of the nine samples, and its error bound holds over the whole quad.
TEST(FastPhongQuad, FitIsTheLeastSquaresQuadraticAndItsBoundHolds) {
    FastPhongVertex q[4], a[3], b[3];
    MakeQuad(q);
    QuadFan(q, a, b);
    const Material m = Shiny();
    for (bool perspective : {true, false}) {
        const Scene s = TwoLightScene(perspective, SpecularModel::Phong);
        // (A tolerance the plain quadratics pass: a refused triangle would split off a term per
        // pixel, and a split triangle is not fitted into a quad.)
        const float tol = 0.05f;
        const FastPhongTriangle ta = SetupFastPhong(a, s, m, FastPhongForm::Quadratic, tol, 0);
        const FastPhongTriangle tb = SetupFastPhong(b, s, m, FastPhongForm::Quadratic, tol, 0);
        const FastPhongTriangle fit = FitFastPhongQuad(q, ta, tb);
        ASSERT_EQ(fit.info.samples, 9);
        EXPECT_EQ(fit.info.corners, 4);
        // The nine samples are exact: corners, then midpoints 01, 12, 20, 23, 30.
        const Vec2 expect_p[9] = {q[0].p, q[1].p, q[2].p, q[3].p, 0.5f * (q[0].p + q[1].p), 0.5f * (q[1].p + q[2].p),
                                  0.5f * (q[2].p + q[0].p), 0.5f * (q[2].p + q[3].p), 0.5f * (q[3].p + q[0].p)};
        for (int k = 0; k < 9; ++k) {
            EXPECT_LT(glm::length(fit.info.sample_p[k] - expect_p[k]), 1e-4f) << k;
            const FastPhongVertex* tri = k == 3 || k >= 7 ? b : a;
            const Vec2 p = fit.info.sample_p[k];
            EXPECT_LT(MaxDiff(fit.info.sample_I[k], ExactPhongAt(tri, s, m, p.x, p.y)), 2e-6) << k;
        }
        Quadratic ls[3];
        ASSERT_TRUE(FitQuadratic(fit.info.sample_p, fit.info.sample_I, 9, fit.I[0].ox, fit.I[0].oy, ls));
        double resid = 0.0;
        for (int k = 0; k < 9; ++k) {
            const Vec2 p = fit.info.sample_p[k];
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(fit.I[c](p.x, p.y), ls[c](p.x, p.y), 1e-7) << "sample " << k << " channel " << c;
                resid = std::max(resid, std::abs(fit.I[c](p.x, p.y) - double(fit.info.sample_I[k][c])));
            }
        }
        EXPECT_NEAR(fit.info.fit_residual, resid, 1e-8);
        EXPECT_GT(resid, 0.0);  // nine samples of a non-quadratic: the fit is not exact
        // The bound: est_error >= |Q - exact| over a dense grid of both triangles (the triangles'
        // own estimates are estimates, checked the same way in SubdividesAboveToleranceAndAcceptsBelow).
        double truth = 0.0;
        for (const FastPhongVertex* tri : {a, b}) {
            const int n = 40;
            for (int i = 0; i <= n; ++i)
                for (int j = 0; i + j <= n; ++j) {
                    const float l0 = float(i) / n, l1 = float(j) / n, l2 = 1.0f - l0 - l1;
                    const Vec2 p = l0 * tri[0].p + l1 * tri[1].p + l2 * tri[2].p;
                    truth = std::max(truth, MaxDiff(fit.Evaluate(p.x, p.y), ExactPhongAt(tri, s, m, p.x, p.y)));
                }
        }
        EXPECT_GE(fit.info.est_error * 1.05, truth) << "bound " << fit.info.est_error << " true " << truth;
        EXPECT_LE(fit.info.est_error, std::max(ta.info.est_error, tb.info.est_error) + kP2Lebesgue * resid + 1e-12);
        EXPECT_EQ(fit.decision, fit.info.est_error <= tol ? FastPhongDecision::Accept : FastPhongDecision::Fallback);
    }
}

// MakeSpreadTriangle's triangle and its mirror image across edge 20: a parallelogram.
void MakeSpreadQuad(double half_angle_deg, FastPhongVertex q[4], Scene& s, Material& m) {
    FastPhongVertex tri[3];
    MakeSpreadTriangle(half_angle_deg, tri, s, m, 40.0, 270.0);
    q[0] = tri[0];
    q[1] = tri[1];
    q[2] = tri[2];
    q[3].p = q[0].p + q[2].p - q[1].p;
    q[3].N = q[0].N + q[2].N - q[1].N;  // the linear field continued (FastPhongVertex::N need not be unit)
    q[3].P = q[0].P + q[2].P - q[1].P;
}

// A quad whose normals spread too far for one quadratic is refused (its triangles then go their
// own way), and a triangle set-up that failed makes the quad fail.
TEST(FastPhongQuad, RefusesWhatOneQuadraticCannotFit) {
    FastPhongVertex q[4], a[3], b[3];
    Scene s;
    Material m;
    const float tol = 1.0f / 255.0f;
    // 8.7 deg of spread over each triangle: one quadratic fits the whole quad.
    MakeSpreadQuad(5.0, q, s, m);
    QuadFan(q, a, b);
    const FastPhongTriangle easy = FitFastPhongQuad(q, SetupFastPhong(a, s, m, FastPhongForm::Quadratic, tol, 0),
                                                    SetupFastPhong(b, s, m, FastPhongForm::Quadratic, tol, 0));
    EXPECT_EQ(easy.decision, FastPhongDecision::Accept) << easy.info.est_error * 255 << "/255";
    EXPECT_GT(easy.info.est_error, 0.0);
    // 34.5 deg: its triangles are still accepted one by one (0.0035), the quad is not.
    MakeSpreadQuad(20.0, q, s, m);
    QuadFan(q, a, b);
    const FastPhongTriangle ta = SetupFastPhong(a, s, m, FastPhongForm::Quadratic, tol, 0);
    const FastPhongTriangle tb = SetupFastPhong(b, s, m, FastPhongForm::Quadratic, tol, 0);
    EXPECT_EQ(ta.decision, FastPhongDecision::Accept);
    const FastPhongTriangle fit = FitFastPhongQuad(q, ta, tb);
    EXPECT_GT(fit.info.est_error, tol);
    EXPECT_EQ(fit.decision, FastPhongDecision::Fallback);
    FastPhongTriangle broken = tb;
    broken.info.est_error = std::numeric_limits<double>::infinity();
    EXPECT_EQ(FitFastPhongQuad(q, ta, broken).decision, FastPhongDecision::Fallback);
    const FastPhongTriangle vertex_form = SetupFastPhong(a, s, m, FastPhongForm::Vertex, tol, 0);
    EXPECT_EQ(FitFastPhongQuad(q, vertex_form, tb).decision, FastPhongDecision::Fallback);
}

}  // namespace
}  // namespace shadelab
