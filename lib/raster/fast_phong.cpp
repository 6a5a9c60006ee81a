#include "raster/fast_phong.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <vector>

#include "shade/illumination.h"

namespace shadelab {
namespace {

// A polynomial c0 + c1 dy + c2 dx + c3 dy^2 + c4 dx dy + c5 dx^2 (the T0..T5 order of Eq 14-48).
using Poly = double[6];

// (alpha + beta dx + gamma dy) for a barycentric coordinate as a function of the screen point.
struct Linear {
    double alpha, beta, gamma;
};

// Product of two linear forms as a quadratic in T order.
void LinearProduct(const Linear& p, const Linear& q, double scale, Poly out) {
    out[0] += scale * p.alpha * q.alpha;
    out[1] += scale * (p.alpha * q.gamma + p.gamma * q.alpha);
    out[2] += scale * (p.alpha * q.beta + p.beta * q.alpha);
    out[3] += scale * p.gamma * q.gamma;
    out[4] += scale * (p.beta * q.gamma + p.gamma * q.beta);
    out[5] += scale * p.beta * q.beta;
}

// Second-order truncation of the product of two quadratics (both in T order about one origin).
void TruncatedProduct(const double p[6], const double q[6], double out[6]) {
    out[0] = p[0] * q[0];
    out[1] = p[0] * q[1] + p[1] * q[0];
    out[2] = p[0] * q[2] + p[2] * q[0];
    out[3] = p[0] * q[3] + p[3] * q[0] + p[1] * q[1];
    out[4] = p[0] * q[4] + p[4] * q[0] + p[1] * q[2] + p[2] * q[1];
    out[5] = p[0] * q[5] + p[5] * q[0] + p[2] * q[2];
}

// Second-order Taylor polynomial of g(s(x, y)) from g(s0), g'(s0), g''(s0) and s's polynomial.
void Compose(const double s[6], double g0, double g1, double g2, double out[6]) {
    out[0] = g0;
    out[1] = g1 * s[1];
    out[2] = g1 * s[2];
    out[3] = g1 * s[3] + 0.5 * g2 * s[1] * s[1];
    out[4] = g1 * s[4] + g2 * s[1] * s[2];
    out[5] = g1 * s[5] + 0.5 * g2 * s[2] * s[2];
}

bool Finite(const FastPhongVertex& v) {
    return IsFinite(v.p.x) && IsFinite(v.p.y) && IsFinite(v.N) && IsFinite(v.P);
}

// Integer powers by squaring (n = 32: five multiplications), else std::pow; s >= 0.
double PowN(double s, float n) {
    if (n == 0.0f) return 1.0;
    const int k = n > 0.0f && n <= 256.0f ? int(n) : 0;  // no float->int overflow
    if (k > 0 && float(k) == n) {
        double r = 1.0, b = s;
        for (int e = k; e; e >>= 1) {
            if (e & 1) r *= b;
            b *= b;
        }
        return r;
    }
    return std::pow(s, double(n));
}

// The screen triangle's barycentric frame: l_k as linear functions of (dx, dy) about (ox, oy).
struct Barycentric {
    Linear l[3];
    bool ok = false;
};
Barycentric MakeBarycentric(const FastPhongVertex v[3], double ox, double oy) {
    Barycentric b;
    const double e1x = double(v[1].p.x) - v[0].p.x, e1y = double(v[1].p.y) - v[0].p.y;
    const double e2x = double(v[2].p.x) - v[0].p.x, e2y = double(v[2].p.y) - v[0].p.y;
    const double det = e1x * e2y - e2x * e1y;
    const double scale = std::max(e1x * e1x + e1y * e1y, e2x * e2x + e2y * e2y);
    if (!(std::abs(det) > 1e-12 * scale) || !std::isfinite(det)) return b;
    const double qx = ox - v[0].p.x, qy = oy - v[0].p.y;
    // l1 = (q x e2) / det, l2 = (e1 x q) / det, l0 = 1 - l1 - l2 with q = p - p0.
    b.l[1] = {(qx * e2y - qy * e2x) / det, e2y / det, -e2x / det};
    b.l[2] = {(e1x * qy - e1y * qx) / det, -e1y / det, e1x / det};
    b.l[0] = {1.0 - b.l[1].alpha - b.l[2].alpha, -b.l[1].beta - b.l[2].beta,
              -b.l[1].gamma - b.l[2].gamma};
    b.ok = true;
    return b;
}

// The exact function at barycentric (l0, l1, l2): the heart of ExactPhongAt and of the guard.
Color ExactAtBary(const FastPhongVertex v[3], const Scene& scene, const Material& m, float l0,
                  float l1, float l2) {
    // [Eq 14-45] the interpolated normal, renormalized: Illuminate's diffuse is L.N / (|L| |N|).
    Vec3 N = l0 * v[0].N + l1 * v[1].N + l2 * v[2].N;
    const float len = glm::length(N);
    N = len > 0.0f ? N / len : Vec3(0.0f, 0.0f, 1.0f);
    const Vec3 P = l0 * v[0].P + l1 * v[1].P + l2 * v[2].P;
    return Illuminate(scene, m, P, N, scene.camera.ToEye(P));
}

double MaxAbsDiff(const Color& a, const Color& b) {
    return std::max({std::abs(double(a.r) - b.r), std::abs(double(a.g) - b.g),
                     std::abs(double(a.b) - b.b)});
}

double SpreadDegrees(const FastPhongVertex v[3]) {
    double min_cos = 1.0;
    for (int k = 0; k < 3; ++k) {
        const DVec3 a(v[k].N), b(v[(k + 1) % 3].N);
        const double denom = std::sqrt(glm::dot(a, a) * glm::dot(b, b));
        if (denom > 0.0) min_cos = std::min(min_cos, glm::dot(a, b) / denom);
    }
    return glm::degrees(std::acos(std::clamp(min_cos, -1.0, 1.0)));
}

void SetQuadratic(Quadratic& q, const double T[6], double ox, double oy) {
    std::copy(T, T + 6, q.T);
    q.ox = ox;
    q.oy = oy;
}

// Folds scale * s^n into I by the Taylor polynomial of s^n about the origin (s's own polynomial
// S). Nothing when s <= 0 at the origin (the highlight is negligible there).
void FoldSpecular(const double S[6], const Color& scale, float n, double I[3][6]) {
    if (!(S[0] > 0.0)) return;
    double F[6];
    Compose(S, PowN(S[0], n), n * PowN(S[0], n - 1.0f), n * (n - 1.0) * PowN(S[0], n - 2.0f), F);
    for (int c = 0; c < 3; ++c)
        for (int j = 0; j < 6; ++j) I[c][j] += double(scale[c]) * F[j];
}

// Vertex and Centroid forms: per light, Eq 14-46 expanded by Eq 14-48 about the origin.
void SetupTaylor(const FastPhongVertex v[3], const Scene& scene, const Material& m,
                 FastPhongTriangle& t) {
    FastPhongSetupInfo& info = t.info;
    const double ox = info.origin.x, oy = info.origin.y;
    const Vec3 Pc = (v[0].P + v[1].P + v[2].P) / 3.0f;  // L and V are taken at the centroid
    const DVec3& A = info.A;
    const DVec3& B = info.B;
    const DVec3& C = info.C;

    double I[3][6] = {};
    const Color ambient = AmbientTerm(m, scene.ambient);
    for (int c = 0; c < 3; ++c) I[c][0] = ambient[c];

    const bool specular = m.k_s != 0.0f;
    const DVec3 V(scene.camera.ToEye(Pc));  // toward the eye, held constant over the triangle
    int best_spec = -1;
    double best_spec_weight = -1.0;
    double spec_S[6] = {};
    Color spec_scale(0.0f);

    for (size_t li = 0; li < scene.lights.size(); ++li) {
        const LightSample s = SampleLight(scene.lights[li], Pc);
        const DVec3 L(s.L);  // unit, toward the light, held constant over the triangle
        // A light behind all three vertex normals contributes nothing anywhere on the triangle.
        if (!(glm::dot(DVec3(v[0].N), L) > 0.0 || glm::dot(DVec3(v[1].N), L) > 0.0 ||
              glm::dot(DVec3(v[2].N), L) > 0.0))
            continue;
        const RationalCoeffs k = DotProducts(L, A, B, C);  // [Eq 14-47]
        double T[6];
        TaylorCoefficients(k, T);  // [Eq 14-48] N.L/|N|
        if (li == 0) {  // (the trace shows the first light's)
            info.a = k.a, info.b = k.b, info.c = k.c, info.d = k.d, info.e = k.e;
            info.f = k.f, info.g = k.g, info.h = k.h, info.i = k.i;
            std::copy(T, T + 6, info.T);
        }
        const Color diffuse_scale = s.I_l * m.k_d * m.color;  // diffuse = diffuse_scale (N.L/|N|)
        for (int c = 0; c < 3; ++c)
            for (int j = 0; j < 6; ++j) I[c][j] += double(diffuse_scale[c]) * T[j];

        if (!specular) continue;
        // The specular base "by the same approach" (the lecture): its Taylor polynomial.
        double S[6];
        if (scene.specular == SpecularModel::Blinn) {
            const DVec3 H = glm::normalize(L + V);
            TaylorCoefficients(DotProducts(H, A, B, C), S);  // N.H/|N|
        } else {
            // V.R = 2 (N.L)(N.V)/|N|^2 - L.V: the product of two Eq 14-48 polynomials.
            double nv[6];
            TaylorCoefficients(DotProducts(V, A, B, C), nv);
            TruncatedProduct(T, nv, S);
            for (double& x : S) x *= 2.0;
            S[0] -= glm::dot(L, V);
        }
        const Color light_spec_scale = s.I_l * m.k_s * m.specular_color;
        const double weight = double(light_spec_scale.r + light_spec_scale.g + light_spec_scale.b) *
                              PowN(std::max(S[0], 0.0), m.n);
        if (weight > best_spec_weight) {
            // Keep the brightest for the per-pixel pow; the previous one is folded into I.
            if (best_spec >= 0) FoldSpecular(spec_S, spec_scale, m.n, I);
            best_spec = int(li);
            best_spec_weight = weight;
            std::copy(S, S + 6, spec_S);
            spec_scale = light_spec_scale;
        } else {
            FoldSpecular(S, light_spec_scale, m.n, I);
        }
    }
    for (int c = 0; c < 3; ++c) SetQuadratic(t.I[c], I[c], ox, oy);
    if (best_spec >= 0) {
        t.has_spec = true;
        SetQuadratic(t.spec_base, spec_S, ox, oy);
        t.spec_scale = spec_scale;
    }
}

// The P2 interpolant of six samples (vertices 0, 1, 2, midpoints 01, 12, 20) at barycentric l.
Color P2At(const Color f[6], const float l[3]) {
    return f[0] * (l[0] * (2.0f * l[0] - 1.0f)) + f[1] * (l[1] * (2.0f * l[1] - 1.0f)) +
           f[2] * (l[2] * (2.0f * l[2] - 1.0f)) + f[3] * (4.0f * l[0] * l[1]) +
           f[4] * (4.0f * l[1] * l[2]) + f[5] * (4.0f * l[2] * l[0]);
}

// The six samples of the Quadratic form: vertices 0, 1, 2, then edge midpoints 01, 12, 20.
constexpr float kSampleBary[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0.5, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}};

// The P2 basis of a triangle as polynomials in T order about its barycentric frame's origin:
// vertex k: l_k (2 l_k - 1); midpoint jk: 4 l_j l_k (nodes 3, 4, 5: 01, 12, 20).
void P2Basis(const Linear l[3], double basis[6][6]) {
    for (int s = 0; s < 6; ++s)
        for (int j = 0; j < 6; ++j) basis[s][j] = 0.0;
    for (int k = 0; k < 3; ++k) {
        LinearProduct(l[k], l[k], 2.0, basis[k]);
        basis[k][0] -= l[k].alpha;
        basis[k][1] -= l[k].gamma;
        basis[k][2] -= l[k].beta;
    }
    LinearProduct(l[0], l[1], 4.0, basis[3]);
    LinearProduct(l[1], l[2], 4.0, basis[4]);
    LinearProduct(l[2], l[0], 4.0, basis[5]);
}

// Per channel c, the quadratic sum_s value[c][s] basis[s]: the P2 interpolant of those node values.
void P2Combine(const double basis[6][6], const double value[3][6], double ox, double oy, Quadratic out[3]) {
    for (int c = 0; c < 3; ++c) {
        double T[6] = {};
        for (int s = 0; s < 6; ++s)
            for (int j = 0; j < 6; ++j) T[j] += value[c][s] * basis[s][j];
        SetQuadratic(out[c], T, ox, oy);
    }
}

// Quadratic form: the P2 interpolant through the six exact samples (info.sample_I), per channel.
void FitSixSample(const Barycentric& bary, FastPhongTriangle& t) {
    const FastPhongSetupInfo& info = t.info;
    double basis[6][6], value[3][6];
    P2Basis(bary.l, basis);
    for (int s = 0; s < 6; ++s)
        for (int c = 0; c < 3; ++c) value[c][s] = info.sample_I[s][c];
    P2Combine(basis, value, info.origin.x, info.origin.y, t.I);
}

// The exact function at `count` barycentric points of triangle v: by the sampler's lanes, or
// one at a time (ExactAtBary).
void ExactAtMany(const FastPhongVertex v[3], const Scene& scene, const Material& m, const ExactSampler* sampler,
                 int count, const float (*w)[3], Color* out) {
    if (!sampler) {
        for (int k = 0; k < count; ++k) out[k] = ExactAtBary(v, scene, m, w[k][0], w[k][1], w[k][2]);
        return;
    }
    constexpr int kMax = 32;
    Vec3 N[kMax], P[kMax];
    for (int k0 = 0; k0 < count; k0 += kMax) {
        const int n = std::min(kMax, count - k0);
        for (int k = 0; k < n; ++k) {
            const float* l = w[k0 + k];
            N[k] = l[0] * v[0].N + l[1] * v[1].N + l[2] * v[2].N;  // [Eq 14-45], renormalized by the sampler
            P[k] = l[0] * v[0].P + l[1] * v[1].P + l[2] * v[2].P;
        }
        sampler->Shade(n, N, P, out + k0);
    }
}

// The Quadratic form's guard checks: one per edge where a P2 interpolant's residual is largest
// (t = 1/2 +- 1/(2 sqrt 3)), the centroid, then the mirror points (see SetupFastPhong).
constexpr float kQ = 0.78867513f;  // 1/2 + 1/(2 sqrt 3)
constexpr float kQuadraticChecks[7][3] = {
    {kQ, 1 - kQ, 0}, {0, kQ, 1 - kQ}, {1 - kQ, 0, kQ}, {1.0f / 3, 1.0f / 3, 1.0f / 3},
    {1 - kQ, kQ, 0}, {0, 1 - kQ, kQ}, {kQ, 0, 1 - kQ}};
// The cubic t (t - 1/2) (t - 1) at the first check of an edge.
constexpr double kEdge = double(kQ) * (1.0 - kQ) * (2.0 * kQ - 1.0);

// The cubic part of a P2 interpolant's residual, from its residuals r at the seven checks:
// c01 l0 l1 (l0 - l1) + c12 l1 l2 (l1 - l2) + c20 l2 l0 (l2 - l0) + cb l0 l1 l2, at (l0, l1).
struct CubicResidual {
    Color c[3], cb;
    explicit CubicResidual(const Color r[7]) : cb(r[3] * 27.0f) {
        for (int e = 0; e < 3; ++e) c[e] = (r[e] - r[e + 4]) / float(2.0 * kEdge);
    }
    Color At(float l0, float l1) const {
        const float l2 = 1.0f - l0 - l1;
        return c[0] * (l0 * l1 * (l0 - l1)) + c[1] * (l1 * l2 * (l1 - l2)) + c[2] * (l2 * l0 * (l2 - l0)) +
               cb * (l0 * l1 * l2);
    }
};

// One light's diffuse factor D = f(d) (N.L) / |N| at barycentric w (N and P interpolated as the
// exact function's are), so that its diffuse term is I_l k_d O_d max(D, 0).
float DiffuseFactorAt(const FastPhongVertex v[3], const Light& light, const float w[3]) {
    const Vec3 N = w[0] * v[0].N + w[1] * v[1].N + w[2] * v[2].N;
    const Vec3 P = w[0] * v[0].P + w[1] * v[1].P + w[2] * v[2].P;
    const float len = glm::length(N);
    if (!(len > 0.0f)) return 0.0f;
    const LightSample s = SampleLight(light, P);
    const float att = light.kind == LightKind::Directional ? 1.0f : AttenuationFactor(light.attenuation, s.distance);
    return att * (glm::dot(N, s.L) / len);
}

// One light's specular base at barycentric w: V.R (Phong) or N.H / |H| (Blinn) with N, P
// interpolated as the exact function's are and L, V from P (as DirectTerms computes it).
float SpecularBaseAt(const FastPhongVertex v[3], const Scene& scene, const Light& light, const float w[3]) {
    const Vec3 Nw = w[0] * v[0].N + w[1] * v[1].N + w[2] * v[2].N;
    const Vec3 P = w[0] * v[0].P + w[1] * v[1].P + w[2] * v[2].P;
    const float len = glm::length(Nw);
    const Vec3 N = len > 0.0f ? Nw / len : Vec3(0.0f, 0.0f, 1.0f);
    const LightSample s = SampleLight(light, P);
    const Vec3 V = scene.camera.ToEye(P);
    if (scene.specular == SpecularModel::Phong) return glm::dot(V, 2.0f * glm::dot(N, s.L) * N - s.L);
    const Vec3 H = s.L + V;
    const float h = glm::length(H);
    return h > 0.0f ? glm::dot(N, H) / h : 0.0f;
}

// The Quadratic form with one light's term split off and evaluated per pixel:
// I = R + scale g(F), g(F) = max(F, 0)^n, F and R each the P2 interpolant of its six node values.
//  - Clamped at the terminator (n = 1, F = D = f(d) N.L / |N|). Where one light's N.L changes sign
//    over the triangle the exact function has a kink, I_l k_d O_d max(D, 0), that no quadratic
//    follows (its error shrinks only linearly with the triangle); D itself is smooth, and so is
//    the rest R = exact - scale max(D, 0) where that light's specular vanishes at the terminator
//    (as it does for a light on the viewer's side).
//  - The highlight (n = the material's, F = the specular base V.R or N.H): (F)^n varies too fast
//    for a quadratic near a highlight, F itself does not; the lecture's specular term "by the
//    same approach", raised to n per pixel (as the Taylor forms do, PowTable).
// The guard's estimate: the form against the exact values at the seven checks and at the kink
// points, and inside, the cubic models of R's and F's residuals, F's times g's largest slope over
// the values F takes (1 for the clamp, n F_max^(n-1) for the power), added in magnitude.
struct SplitFit {
    double est = std::numeric_limits<double>::infinity();
    Vec2 worst_point{0.0f};
    Quadratic R[3], F;
};
// F at the six samples (kSampleBary).
template <class FactorAt>
std::array<float, 6> AtTheSamples(const FactorAt& factor_at) {
    std::array<float, 6> f;
    for (int s = 0; s < 6; ++s) f[size_t(s)] = factor_at(kSampleBary[s]);
    return f;
}
// (factor_nodes: F at the six samples, AtTheSamples(factor_at).)
template <class FactorAt>
SplitFit FitSplit(const FastPhongVertex v[3], const Barycentric& bary, const FastPhongSetupInfo& info,
                  const FactorAt& factor_at, const std::array<float, 6>& factor_nodes, const Color& scale, float n,
                  const float (*kink_w)[3], const Color* kink_exact, int kinks, const Color check_exact[7]) {
    SplitFit out;
    auto g = [&](float x) { return x > 0.0f ? (n == 1.0f ? x : float(PowN(double(x), n))) : 0.0f; };
    Color Fn[6], Rn[6];  // node values (F in all three channels)
    float f_max = 0.0f;
    for (int s = 0; s < 6; ++s) {
        const float f = factor_nodes[size_t(s)];
        Fn[s] = Color(f);
        Rn[s] = info.sample_I[s] - scale * g(f);
        f_max = std::max(f_max, f);
    }
    auto point = [&](const float w[3]) { return w[0] * v[0].p + w[1] * v[1].p + w[2] * v[2].p; };
    double worst = 0.0;
    auto note = [&](double err, Vec2 where) {
        if (std::isnan(err) || err > worst) {
            if (!std::isnan(worst)) worst = err;
            out.worst_point = where;
        }
    };
    auto form_at = [&](const float w[3]) { return P2At(Rn, w) + scale * g(P2At(Fn, w).r); };
    for (int k = 0; k < kinks; ++k) note(MaxAbsDiff(form_at(kink_w[k]), kink_exact[k]), point(kink_w[k]));
    Color rR[7], rF[7];
    for (int k = 0; k < 7; ++k) {
        const float* w = kQuadraticChecks[k];
        const float f = factor_at(w);
        rR[k] = P2At(Rn, w) - (check_exact[k] - scale * g(f));
        rF[k] = P2At(Fn, w) - Color(f);
        f_max = std::max(f_max, f);
        note(MaxAbsDiff(form_at(w), check_exact[k]), point(w));
    }
    // The interior points (i, j, k) / 6, i, j, k >= 1, and the cubic models' values there.
    const CubicResidual modelR(rR), modelF(rF);
    struct Interior {
        float l0, l1;
        Color eR;
        double eF;
    };
    Interior pts[10];
    int np = 0;
    double model_F_max = 0.0;
    for (int i = 1; i <= 4; ++i)
        for (int j = 1; i + j <= 5; ++j) {
            Interior& q = pts[np++];
            q.l0 = i / 6.0f;
            q.l1 = j / 6.0f;
            q.eR = modelR.At(q.l0, q.l1);
            q.eF = std::abs(double(modelF.At(q.l0, q.l1).r));
            model_F_max = std::max(model_F_max, q.eF);
        }
    // g's largest slope over [0, F_max + the model's largest miss]
    const double slope = n == 1.0f ? 1.0 : double(n) * PowN(double(f_max) + model_F_max, n - 1.0f);
    for (const Interior& q : pts) {
        const double eF = q.eF * slope;
        double err = 0.0;
        for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(double(q.eR[c])) + std::abs(double(scale[c])) * eF);
        note(err, q.l0 * v[0].p + q.l1 * v[1].p + (1.0f - q.l0 - q.l1) * v[2].p);
    }
    out.est = std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
    double basis[6][6], value[3][6], fvalue[3][6];
    P2Basis(bary.l, basis);
    for (int s = 0; s < 6; ++s)
        for (int c = 0; c < 3; ++c) {
            value[c][s] = Rn[s][c];
            fvalue[c][s] = Fn[s].r;
        }
    P2Combine(basis, value, info.origin.x, info.origin.y, out.R);
    Quadratic f3[3];
    P2Combine(basis, fvalue, info.origin.x, info.origin.y, f3);
    out.F = f3[0];
    return out;
}

}  // namespace

const char* FastPhongDecisionName(FastPhongDecision d) {
    switch (d) {
        case FastPhongDecision::Accept: return "accept";
        case FastPhongDecision::Subdivide: return "subdivide";
        case FastPhongDecision::Fallback: return "fallback";
    }
    return "?";
}

Color FastPhongTriangle::Evaluate(double x, double y) const {
    double v[3];
    if (I[1].ox == I[0].ox && I[2].ox == I[0].ox && I[1].oy == I[0].oy && I[2].oy == I[0].oy) {
        // One origin for the three channels (as SetupFastPhong makes them): shared monomials.
        const double dx = x - I[0].ox, dy = y - I[0].oy;
        const double m[6] = {1.0, dy, dx, dy * dy, dx * dy, dx * dx};
        for (int c = 0; c < 3; ++c) {
            const double* T = I[c].T;
            v[c] = T[0] + T[1] * m[1] + T[2] * m[2] + T[3] * m[3] + T[4] * m[4] + T[5] * m[5];
        }
    } else {
        for (int c = 0; c < 3; ++c) v[c] = I[c](x, y);
    }
    return WithSpecular(v, has_spec ? spec_base(x, y) : 0.0);
}

Color FastPhongTriangle::WithSpecular(const double v[3], double base) const {
    double w[3] = {v[0], v[1], v[2]};
    if (has_spec) {
        const double spec = std::pow(std::max(base, 0.0), double(n));
        w[0] += spec_scale.r * spec;
        w[1] += spec_scale.g * spec;
        w[2] += spec_scale.b * spec;
    }
    return Color(float(w[0]), float(w[1]), float(w[2]));
}

bool SolveNormalPlane(const FastPhongVertex v[3], double ox, double oy, DVec3& A, DVec3& B,
                      DVec3& C) {
    // [Eq 14-44] relative to vertex 0: N_k - N_0 = A (x_k - x_0) + B (y_k - y_0), k = 1, 2.
    const double e1x = double(v[1].p.x) - v[0].p.x, e1y = double(v[1].p.y) - v[0].p.y;
    const double e2x = double(v[2].p.x) - v[0].p.x, e2y = double(v[2].p.y) - v[0].p.y;
    const double det = e1x * e2y - e2x * e1y;
    const double scale = std::max(e1x * e1x + e1y * e1y, e2x * e2x + e2y * e2y);
    if (!(std::abs(det) > 1e-12 * scale) || !std::isfinite(det)) return false;
    const DVec3 N0(v[0].N), dN1 = DVec3(v[1].N) - N0, dN2 = DVec3(v[2].N) - N0;
    A = (dN1 * e2y - dN2 * e1y) / det;  // Cramer's rule
    B = (dN2 * e1x - dN1 * e2x) / det;
    C = N0 + A * (ox - v[0].p.x) + B * (oy - v[0].p.y);  // [Eq 14-43] N at the origin
    return true;
}

RationalCoeffs DotProducts(const DVec3& L, const DVec3& A, const DVec3& B, const DVec3& C) {
    // [Eq 14-47] with |L| = 1
    return {glm::dot(L, A),        glm::dot(L, B),        glm::dot(L, C),
            glm::dot(A, A),        2.0 * glm::dot(A, B),  glm::dot(B, B),
            2.0 * glm::dot(A, C),  2.0 * glm::dot(B, C),  glm::dot(C, C)};
}

double RationalDiffuse(const RationalCoeffs& k, double x, double y) {
    // [Eq 14-46] (ax + by + c) / sqrt(dx^2 + exy + fy^2 + gx + hy + i)
    return (k.a * x + k.b * y + k.c) /
           std::sqrt(k.d * x * x + k.e * x * y + k.f * y * y + k.g * x + k.h * y + k.i);
}

void TaylorCoefficients(const RationalCoeffs& k, double T[6]) {
    // [Eq 14-48] second order about the origin (RESEARCH.md; T5 has 3cg^2, not 3ig^2).
    const double a = k.a, b = k.b, c = k.c, d = k.d, e = k.e, f = k.f, g = k.g, h = k.h, i = k.i;
    const double si = std::sqrt(i);
    const double i1 = 1.0 / (2.0 * i * si), i2 = 1.0 / (8.0 * i * i * si);
    T[0] = c / si;
    T[1] = (2.0 * b * i - c * h) * i1;
    T[2] = (2.0 * a * i - c * g) * i1;
    T[3] = (3.0 * c * h * h - 4.0 * c * f * i - 4.0 * b * h * i) * i2;
    T[4] = (3.0 * c * g * h - 2.0 * c * e * i - 2.0 * b * g * i - 2.0 * a * h * i) * 2.0 * i2;
    T[5] = (3.0 * c * g * g - 4.0 * c * d * i - 4.0 * a * g * i) * i2;
}

Color ExactPhongAt(const FastPhongVertex v[3], const Scene& scene, const Material& m, double x,
                   double y) {
    const Barycentric b = MakeBarycentric(v, x, y);
    if (!b.ok) return ExactAtBary(v, scene, m, 1.0f, 0.0f, 0.0f);  // degenerate: vertex 0
    return ExactAtBary(v, scene, m, float(b.l[0].alpha), float(b.l[1].alpha),
                       float(b.l[2].alpha));
}

Color ExactPhongAtVertex(const FastPhongVertex& v, const Scene& scene, const Material& m) {
    const FastPhongVertex tri[3] = {v, v, v};
    return ExactAtBary(tri, scene, m, 1.0f, 0.0f, 0.0f);
}

FastPhongTriangle SetupFastPhong(const FastPhongVertex v[3], const Scene& scene, const Material& m,
                                 FastPhongForm form, float tolerance, int depth) {
    return SetupFastPhong(v, nullptr, scene, m, form, tolerance, depth);
}

FastPhongTriangle SetupFastPhong(const FastPhongVertex v[3], const Color vertex_I[3],
                                 const Scene& scene, const Material& m, FastPhongForm form,
                                 float tolerance, int depth, const ExactSampler* sampler, bool describe,
                                 bool monomials) {
    FastPhongTriangle t;
    t.n = m.n;
    FastPhongSetupInfo& info = t.info;
    info.form = form;
    info.depth = depth;
    info.tolerance = tolerance;
    info.corners = 3;
    info.samples = form == FastPhongForm::Quadratic ? 6 : 0;
    info.decision = FastPhongDecision::Fallback;
    info.est_error = std::numeric_limits<double>::infinity();
    if (!Finite(v[0]) || !Finite(v[1]) || !Finite(v[2])) return t;

    // The expansion origin: vertex 0 (the textbook) or the centroid (also the Quadratic form's
    // frame, for precision).
    const Vec2 centroid = (v[0].p + v[1].p + v[2].p) / 3.0f;
    info.origin = form == FastPhongForm::Vertex ? v[0].p : centroid;
    const double ox = info.origin.x, oy = info.origin.y;
    const Barycentric bary = MakeBarycentric(v, ox, oy);
    if (!bary.ok) return t;
    // [Eq 14-43] A, B, C: the Taylor forms' normal field; the Quadratic form shows them in the trace only.
    if ((form != FastPhongForm::Quadratic || describe) && !SolveNormalPlane(v, ox, oy, info.A, info.B, info.C)) return t;
    if (describe) info.spread_deg = SpreadDegrees(v);

    if (form == FastPhongForm::Quadratic) {
        // (The samples themselves are evaluated with the guard's first checks, below.)
        for (int s = 0; s < 6; ++s) {
            const float* w = kSampleBary[s];
            info.sample_p[s] = w[0] * v[0].p + w[1] * v[1].p + w[2] * v[2].p;
        }
        // First light's Eq 14-47 / 14-48 values for the trace, as the Taylor forms record them.
        if (describe && !scene.lights.empty()) {
            const Vec3 Pc = (v[0].P + v[1].P + v[2].P) / 3.0f;
            const RationalCoeffs k =
                DotProducts(DVec3(SampleLight(scene.lights[0], Pc).L), info.A, info.B, info.C);
            info.a = k.a, info.b = k.b, info.c = k.c, info.d = k.d, info.e = k.e;
            info.f = k.f, info.g = k.g, info.h = k.h, info.i = k.i;
            TaylorCoefficients(k, info.T);
        }
    } else {
        SetupTaylor(v, scene, m, t);
    }

    // Guard: the form against the exact function at points that are not fit points.
    //  Vertex: the three vertices (L and V are held at the centroid, so vertex 0 is not exact
    //  either) and the far edge's midpoint. Centroid: the three vertices and the centroid is the
    //  origin, so the vertices alone.
    //  Quadratic (exact at the six fit points): the residual of a P2 fit vanishes at the six
    //  nodes; along an edge it is t (t - 1/2) (t - 1) (alpha + beta t) to leading orders, largest
    //  near t = 1/2 +- 1/(2 sqrt 3). First one check per edge there and one at the centroid; unless
    //  all four are far below the tolerance, a second check per edge at the mirror point. The
    //  cubic part of the residual, c01 l0 l1 (l0 - l1) + c12 ... + cb l0 l1 l2, is then known and
    //  its maximum over interior points is added without further exact evaluations. Where a
    //  light's N.L changes sign along an edge (the terminator) the exact function has a kink,
    //  max(N.L, 0), that no quadratic follows and whose error shrinks only linearly with the
    //  triangle: one check at each such crossing (N.L taken as linear along the edge).
    static constexpr float kVertexChecks[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0.5f, 0.5f}};
    static constexpr float kCentroidChecks[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    // The second round is skipped when the first four residuals are below this fraction of the
    // tolerance (measured on bench-sphere: the true maximum stays within 2x of the first
    // round's estimate there, so such triangles are far inside the tolerance).
    static constexpr double kEarlyAccept = 0.25;
    double worst = 0.0;
    int count = 0;
    // One check: the form against the exact value at barycentric w.
    auto take = [&](const float w[3], const Color& exact) {
        const Vec2 p = w[0] * v[0].p + w[1] * v[1].p + w[2] * v[2].p;
        // The Quadratic form's value straight from its Lagrange form (the same quadratic as
        // T0..T5, without the monomials); the Taylor forms through Evaluate.
        const Color approx = form == FastPhongForm::Quadratic ? P2At(info.sample_I, w)
                                                               : t.Evaluate(p.x, p.y);
        const Color r = approx - exact;
        ++count;
        const double err =
            std::max({std::abs(double(r.r)), std::abs(double(r.g)), std::abs(double(r.b))});
        if (std::isnan(err) || err > worst) {  // NaN counts as the worst, and stays
            if (!std::isnan(worst)) worst = err;
            info.worst_point = p;
        }
        return r;
    };
    auto check = [&](const float w[3]) { return take(w, ExactAtBary(v, scene, m, w[0], w[1], w[2])); };
    if (form == FastPhongForm::Vertex) {
        for (const auto& w : kVertexChecks) check(w);
    } else if (form == FastPhongForm::Centroid) {
        for (const auto& w : kCentroidChecks) check(w);
    } else {
        // First round, evaluated together: the samples not handed in, the terminator crossings,
        // and the first four checks.
        // At most 6 samples, 2 crossings per light (N.L is linear along the edges) and 4 checks.
        constexpr int kStack = 32;
        const size_t need = 10 + 2 * scene.lights.size();
        float stack_pts[kStack][3];
        Color stack_exact[kStack];
        std::vector<std::array<float, 3>> heap_pts;
        std::vector<Color> heap_exact;
        float (*pts)[3] = stack_pts;
        Color* exact = stack_exact;
        if (need > size_t(kStack)) {
            heap_pts.resize(need);
            heap_exact.resize(need);
            pts = reinterpret_cast<float (*)[3]>(heap_pts.data());
            exact = heap_exact.data();
        }
        int np = 0;
        const int first_sample = vertex_I ? 3 : 0;
        for (int s = first_sample; s < 6; ++s) std::copy(kSampleBary[s], kSampleBary[s] + 3, pts[np++]);
        const int first_kink = np;
        int kinked_lights = 0, kink_light = -1;  // lights whose N.L changes sign over the triangle
        for (size_t li = 0; li < scene.lights.size(); ++li) {
            const Light& light = scene.lights[li];
            const int np_before = np;
            float NL[3];
            for (int k = 0; k < 3; ++k) {
                const float len = glm::length(v[k].N);
                NL[k] = len > 0.0f ? glm::dot(v[k].N, SampleLight(light, v[k].P).L) / len : 0.0f;
            }
            for (int a = 0; a < 3; ++a) {
                const int b = (a + 1) % 3;
                if ((NL[a] > 0.0f) == (NL[b] > 0.0f)) continue;
                const float s = NL[a] / (NL[a] - NL[b]);
                float* w = pts[np++];
                w[0] = w[1] = w[2] = 0.0f;
                w[a] = 1.0f - s;
                w[b] = s;
            }
            if (np > np_before) {
                ++kinked_lights;
                kink_light = int(li);
            }
        }
        const int first_check = np;
        for (int k = 0; k < 4; ++k) std::copy(kQuadraticChecks[k], kQuadraticChecks[k] + 3, pts[np++]);
        ExactAtMany(v, scene, m, sampler, np, pts, exact);
        for (int s = 0; s < 6; ++s) info.sample_I[s] = s < first_sample ? vertex_I[s] : exact[s - first_sample];
        if (monomials) FitSixSample(bary, t);
        for (int k = first_kink; k < first_check; ++k) take(pts[k], exact[k]);
        Color r[7], check_exact[7];
        for (int k = 0; k < 4; ++k) {
            check_exact[k] = exact[first_check + k];
            r[k] = take(pts[first_check + k], check_exact[k]);
        }
        // Edge ij's cubic coefficient: from its one check, or the antisymmetric part of two.
        if (kinked_lights > 0 || !(worst <= kEarlyAccept * tolerance)) {
            // (Into the samples' slots 0..2, which info.sample_I holds now: the kink points and
            // the first checks stay where they are.)
            ExactAtMany(v, scene, m, sampler, 3, kQuadraticChecks + 4, exact);
            for (int k = 4; k < 7; ++k) {
                check_exact[k] = exact[k - 4];
                r[k] = take(kQuadraticChecks[k], check_exact[k]);
            }
        } else {
            for (int k = 4; k < 7; ++k) r[k] = -r[k - 4];  // one check per edge: c_e = r_e / kEdge
        }
        // Interior points (i, j, k) / 6 with i, j, k >= 1: the cubic model's values there.
        const CubicResidual model(r);
        for (int i = 1; i <= 4; ++i) {
            for (int j = 1; i + j <= 5; ++j) {
                const float l0 = i / 6.0f, l1 = j / 6.0f;
                const Color e = model.At(l0, l1);
                const double err = std::max(
                    {std::abs(double(e.r)), std::abs(double(e.g)), std::abs(double(e.b))});
                if (err > worst) {
                    worst = err;
                    info.worst_point = l0 * v[0].p + l1 * v[1].p + (1.0f - l0 - l1) * v[2].p;
                }
            }
        }
        // Refused: one light's term split off and evaluated per pixel (FitSplit), when that is
        // within the tolerance. At one light's terminator, its diffuse clamped; else, in a
        // highlight, the brightest specular light's power. (Not for a checkered material, whose
        // O_d is not one colour over the triangle; the power only for a light whose f(d) is 1.)
        auto adopt = [&](const SplitFit& sf, const Color& scale, float n) {
            worst = sf.est;
            info.worst_point = sf.worst_point;
            for (int c = 0; c < 3; ++c) t.I[c] = sf.R[c];
            t.has_spec = true;
            t.spec_base = sf.F;
            t.spec_scale = scale;
            t.n = n;
        };
        if (!(worst <= tolerance) && kinked_lights == 1 && !m.checker) {
            const Light& light = scene.lights[size_t(kink_light)];
            const Color scale = light.intensity * m.k_d * m.color;
            const auto D = [&](const float w[3]) { return DiffuseFactorAt(v, light, w); };
            const SplitFit sf = FitSplit(v, bary, info, D, AtTheSamples(D), scale, 1.0f, pts + first_kink,
                                         exact + first_kink, first_check - first_kink, check_exact);
            if (sf.est <= tolerance) {
                adopt(sf, scale, 1.0f);
                info.clamped_light = kink_light;
            }
        }
        if (!(worst <= tolerance) && kinked_lights == 0 && m.k_s != 0.0f && m.n >= 1.0f && !m.checker) {
            // The light whose specular term is largest at the six samples (its bases kept for the fit).
            int best = -1;
            float best_term = 0.0f;
            std::array<float, 6> best_bases{};
            for (size_t li = 0; li < scene.lights.size(); ++li) {
                const Light& light = scene.lights[li];
                if (light.kind != LightKind::Directional && light.attenuation.enabled) continue;
                const float I = light.intensity.r + light.intensity.g + light.intensity.b;
                const std::array<float, 6> bases =
                    AtTheSamples([&](const float w[3]) { return SpecularBaseAt(v, scene, light, w); });
                for (const float f : bases) {
                    const float term = f > 0.0f ? I * float(PowN(double(f), m.n)) : 0.0f;
                    if (term > best_term) {
                        best_term = term;
                        best = int(li);
                        best_bases = bases;
                    }
                }
            }
            if (best >= 0) {
                const Light& light = scene.lights[size_t(best)];
                const Color scale = light.intensity * m.k_s * m.specular_color;
                const SplitFit sf = FitSplit(
                    v, bary, info, [&](const float w[3]) { return SpecularBaseAt(v, scene, light, w); }, best_bases,
                    scale, m.n, nullptr, nullptr, 0, check_exact);
                if (sf.est <= tolerance) {
                    adopt(sf, scale, m.n);
                    info.highlight_light = best;
                }
            }
        }
    }
    info.checks = count;
    info.est_error = worst;
    if (worst <= tolerance)
        info.decision = FastPhongDecision::Accept;
    else if (depth < kFastPhongMaxDepth)
        info.decision = FastPhongDecision::Subdivide;
    else
        info.decision = FastPhongDecision::Fallback;
    t.decision = info.decision;
    return t;
}

bool FitQuadratic(const Vec2* p, const Color* I, int count, double ox, double oy, Quadratic out[3]) {
    if (count < 6) return false;
    // Scaled coordinates u = (x - ox) s, w = (y - oy) s in [-1, 1] keep the normal equations well
    // conditioned whatever the polygon's size.
    double extent = 0.0;
    for (int k = 0; k < count; ++k)
        extent = std::max({extent, std::abs(p[k].x - ox), std::abs(p[k].y - oy)});
    if (!(extent > 0.0) || !std::isfinite(extent)) return false;
    const double s = 1.0 / extent;
    // Normal equations M c = r (M = sum of phi phi^T over the samples, phi the six monomials).
    double M[6][6] = {}, r[3][6] = {};
    for (int k = 0; k < count; ++k) {
        const double u = (p[k].x - ox) * s, w = (p[k].y - oy) * s;
        const double phi[6] = {1.0, w, u, w * w, u * w, u * u};
        const double v[3] = {I[k].r, I[k].g, I[k].b};
        for (int i = 0; i < 6; ++i) {
            for (int j = 0; j <= i; ++j) M[i][j] += phi[i] * phi[j];
            for (int c = 0; c < 3; ++c) r[c][i] += phi[i] * v[c];
        }
    }
    // Cholesky, M = L L^T (lower triangle in place).
    for (int j = 0; j < 6; ++j) {
        double d = M[j][j];
        for (int k = 0; k < j; ++k) d -= M[j][k] * M[j][k];
        if (!(d > 1e-12 * double(count))) return false;  // the samples do not pin this monomial
        M[j][j] = std::sqrt(d);
        for (int i = j + 1; i < 6; ++i) {
            double e = M[i][j];
            for (int k = 0; k < j; ++k) e -= M[i][k] * M[j][k];
            M[i][j] = e / M[j][j];
        }
    }
    const double unscale[6] = {1.0, s, s, s * s, s * s, s * s};
    for (int c = 0; c < 3; ++c) {
        double y[6], x[6];
        for (int i = 0; i < 6; ++i) {  // L y = r
            double e = r[c][i];
            for (int k = 0; k < i; ++k) e -= M[i][k] * y[k];
            y[i] = e / M[i][i];
        }
        for (int i = 5; i >= 0; --i) {  // L^T x = y
            double e = y[i];
            for (int k = i + 1; k < 6; ++k) e -= M[k][i] * x[k];
            x[i] = e / M[i][i];
        }
        double T[6];
        for (int i = 0; i < 6; ++i) T[i] = x[i] * unscale[i];
        SetQuadratic(out[c], T, ox, oy);
    }
    return true;
}

FastPhongTriangle FitFastPhongQuad(const FastPhongVertex v[4], const FastPhongTriangle& t012,
                                   const FastPhongTriangle& t023) {
    FastPhongTriangle q;
    q.n = t012.n;
    FastPhongSetupInfo& info = q.info;
    info = t012.info;  // A, B, C and the first light's Eq 14-47 values: those of triangle 012
    info.corners = 4;
    info.decision = FastPhongDecision::Fallback;
    info.est_error = std::numeric_limits<double>::infinity();
    const FastPhongSetupInfo& a = t012.info;
    const FastPhongSetupInfo& b = t023.info;
    // (A triangle with a term per pixel is not one quadratic: no quad fit either.)
    if (a.form != FastPhongForm::Quadratic || b.form != FastPhongForm::Quadratic || a.samples != 6 ||
        b.samples != 6 || !std::isfinite(a.est_error) || !std::isfinite(b.est_error) || t012.has_spec ||
        t023.has_spec)
        return q;
    // The nine distinct samples: 012's six (v0, v1, v2, m01, m12, m20), then 023's v3, m23, m30
    // (its v0, v2 and m02 are 012's nodes 0, 2 and 5).
    static constexpr int kExtra[3] = {2, 4, 5};     // in 023's samples
    static constexpr int kShared[3] = {0, 2, 5};    // 023's nodes 0, 1, 3 among 012's
    info.samples = 9;
    for (int k = 0; k < 6; ++k) {
        info.sample_p[k < 3 ? k : k + 1] = a.sample_p[k];
        info.sample_I[k < 3 ? k : k + 1] = a.sample_I[k];
    }
    info.sample_p[3] = b.sample_p[2];
    info.sample_I[3] = b.sample_I[2];
    for (int k = 1; k < 3; ++k) {
        info.sample_p[6 + k] = b.sample_p[kExtra[k]];
        info.sample_I[6 + k] = b.sample_I[kExtra[k]];
    }
    const Vec2 centre = (v[0].p + v[1].p + v[2].p + v[3].p) / 4.0f;
    info.origin = centre;
    const double ox = centre.x, oy = centre.y;
    const Barycentric bary = MakeBarycentric(v, ox, oy);  // of triangle 012
    if (!bary.ok) return q;
    const Linear* l = bary.l;

    // Least squares over the nine samples, written as 012's P2 interpolant with corrected node
    // values: Q = sum_j (I_j + d_j) phi_j (phi_j the P2 basis of triangle 012). Q's residuals are
    // d_j at 012's six nodes and (Phi d - e)_s at the three others, where e_s = I_s - P2(p_s) is
    // the interpolant's miss there and Phi[s][j] = phi_j(p_s). Minimizing |d|^2 + |Phi d - e|^2
    // gives d = Phi^T (I + Phi Phi^T)^-1 e: a 3 x 3 system instead of the 6 x 6 normal equations.
    auto basis_at = [&](const Vec2& p, double phi[6]) {
        double m[3];
        for (int k = 0; k < 3; ++k) m[k] = l[k].alpha + l[k].beta * (p.x - ox) + l[k].gamma * (p.y - oy);
        for (int k = 0; k < 3; ++k) phi[k] = m[k] * (2.0 * m[k] - 1.0);
        phi[3] = 4.0 * m[0] * m[1];
        phi[4] = 4.0 * m[1] * m[2];
        phi[5] = 4.0 * m[2] * m[0];
    };
    double Phi[3][6];
    for (int s = 0; s < 3; ++s) basis_at(b.sample_p[kExtra[s]], Phi[s]);
    double G[3][3];  // I + Phi Phi^T
    for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s) {
            double g = r == s ? 1.0 : 0.0;
            for (int j = 0; j < 6; ++j) g += Phi[r][j] * Phi[s][j];
            G[r][s] = g;
        }
    const double det = G[0][0] * (G[1][1] * G[2][2] - G[1][2] * G[2][1]) -
                       G[0][1] * (G[1][0] * G[2][2] - G[1][2] * G[2][0]) +
                       G[0][2] * (G[1][0] * G[2][1] - G[1][1] * G[2][0]);
    if (!(det >= 1.0) || !std::isfinite(det)) return q;  // I + Phi Phi^T has eigenvalues >= 1
    double Gi[3][3];
    for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s) {
            const int r1 = (s + 1) % 3, r2 = (s + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
            Gi[r][s] = (G[r1][c1] * G[r2][c2] - G[r1][c2] * G[r2][c1]) / det;
        }
    double node[3][6], d[3][6], miss[3][3];  // per channel: corrected node values, d, Phi d - e
    for (int c = 0; c < 3; ++c) {
        double I[6], e[3], w[3];
        for (int j = 0; j < 6; ++j) I[j] = a.sample_I[j][c];
        for (int s = 0; s < 3; ++s) {
            double p2 = 0.0;
            for (int j = 0; j < 6; ++j) p2 += Phi[s][j] * I[j];
            e[s] = double(b.sample_I[kExtra[s]][c]) - p2;
        }
        for (int r = 0; r < 3; ++r) w[r] = Gi[r][0] * e[0] + Gi[r][1] * e[1] + Gi[r][2] * e[2];
        for (int j = 0; j < 6; ++j) {
            d[c][j] = Phi[0][j] * w[0] + Phi[1][j] * w[1] + Phi[2][j] * w[2];
            node[c][j] = I[j] + d[c][j];
        }
        for (int s = 0; s < 3; ++s) {
            double pd = 0.0;
            for (int j = 0; j < 6; ++j) pd += Phi[s][j] * d[c][j];
            miss[c][s] = pd - e[s];
        }
    }
    // Q's monomials: 012's P2 basis about the centre, weighted by the corrected node values.
    double basis[6][6];
    P2Basis(l, basis);
    P2Combine(basis, node, ox, oy, q.I);
    // The guard's bound on each triangle: its own estimate plus (5/3) its nodes' residuals.
    double r012 = 0.0, r023 = 0.0;
    for (int c = 0; c < 3; ++c) {
        for (int j = 0; j < 6; ++j) r012 = std::max(r012, std::abs(d[c][j]));
        for (int j : kShared) r023 = std::max(r023, std::abs(d[c][j]));
        for (int s = 0; s < 3; ++s) r023 = std::max(r023, std::abs(miss[c][s]));
    }
    info.fit_residual = std::max(r012, r023);
    const double bound012 = a.est_error + kP2Lebesgue * r012, bound023 = b.est_error + kP2Lebesgue * r023;
    double worst = std::max(bound012, bound023);
    if (!std::isfinite(worst)) worst = std::numeric_limits<double>::infinity();
    info.worst_point = bound012 >= bound023 ? a.worst_point : b.worst_point;
    info.est_error = worst;
    info.checks = a.checks + b.checks;
    info.spread_deg = std::max(a.spread_deg, b.spread_deg);
    info.decision = worst <= info.tolerance ? FastPhongDecision::Accept : FastPhongDecision::Fallback;
    q.decision = info.decision;
    return q;
}

void FitFastPhongMonomials(const FastPhongVertex v[3], FastPhongTriangle& t) {
    // (A split triangle's R and F are made by its set-up, whatever `monomials` asked.)
    if (t.info.form != FastPhongForm::Quadratic || t.info.samples != 6 || t.has_spec) return;
    const Barycentric bary = MakeBarycentric(v, t.info.origin.x, t.info.origin.y);
    if (bary.ok) FitSixSample(bary, t);
}

PowTable::PowTable(float n) : n_(n), table_(kSize + 2) {
    for (int k = 0; k <= kSize + 1; ++k) table_[k] = float(std::pow(double(k) / kSize, double(n)));
}

std::shared_ptr<const PowTable> PowTable::Shared(float n) {
    static std::mutex mutex;
    static std::vector<std::shared_ptr<const PowTable>> recent;  // the last few exponents asked for
    constexpr size_t kKept = 8;
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& t : recent)
        if (std::bit_cast<uint32_t>(t->n()) == std::bit_cast<uint32_t>(n)) return t;
    if (recent.size() >= kKept) recent.erase(recent.begin());
    recent.push_back(std::make_shared<const PowTable>(n));
    return recent.back();
}

void MakeSpreadTriangle(double half_angle_deg, FastPhongVertex v[3], Scene& scene, Material& m,
                        double light_tilt_deg, double light_azimuth_deg) {
    scene = Scene();
    scene.ambient = Color(0.0f);
    Light light;
    light.kind = LightKind::Directional;
    // L = +z (the cone's axis) tilted by light_tilt_deg toward azimuth light_azimuth_deg.
    const double tilt = glm::radians(light_tilt_deg), az = glm::radians(light_azimuth_deg);
    light.direction = -Vec3(float(std::sin(tilt) * std::cos(az)), float(std::sin(tilt) * std::sin(az)),
                            float(std::cos(tilt)));
    light.intensity = Color(1.0f);
    scene.lights = {light};
    m = Material();
    m.k_a = 0.0f;
    m.k_d = 1.0f;
    m.k_s = 0.0f;
    m.color = Color(1.0f);
    const double r = glm::radians(half_angle_deg);
    for (int k = 0; k < 3; ++k) {
        const double phi = glm::radians(90.0 + 120.0 * k);
        // Equilateral screen triangle of circumradius 20 px about (100, 100).
        v[k].p = Vec2(float(100.0 + 20.0 * std::cos(phi)), float(100.0 + 20.0 * std::sin(phi)));
        v[k].N = Vec3(float(std::sin(r) * std::cos(phi)), float(std::sin(r) * std::sin(phi)),
                      float(std::cos(r)));
        v[k].P = Vec3(v[k].p.x / 100.0f, v[k].p.y / 100.0f, 0.0f);
    }
}

namespace {

// Max error of each form (and Gouraud) against the exact function over a barycentric grid.
FastPhongErrorPoint MeasureOn(const FastPhongVertex v[3], const Scene& scene, const Material& m,
                              int grid) {
    FastPhongErrorPoint out;
    out.spread_deg = SpreadDegrees(v);
    const float big = 1e9f;  // no subdivision decisions matter here, only the estimates
    const FastPhongTriangle tv = SetupFastPhong(v, scene, m, FastPhongForm::Vertex, big, 0);
    const FastPhongTriangle tc = SetupFastPhong(v, scene, m, FastPhongForm::Centroid, big, 0);
    const FastPhongTriangle tq = SetupFastPhong(v, scene, m, FastPhongForm::Quadratic, big, 0);
    out.guard_vertex = tv.info.est_error;
    out.guard_centroid = tc.info.est_error;
    out.guard_quadratic = tq.info.est_error;
    Color Iv[3];
    for (int k = 0; k < 3; ++k) Iv[k] = ExactAtBary(v, scene, m, k == 0, k == 1, k == 2);
    for (int i = 0; i <= grid; ++i) {
        for (int j = 0; i + j <= grid; ++j) {
            const float l1 = float(i) / grid, l2 = float(j) / grid, l0 = 1.0f - l1 - l2;
            const Vec2 p = l0 * v[0].p + l1 * v[1].p + l2 * v[2].p;
            const Color exact = ExactAtBary(v, scene, m, l0, l1, l2);
            const Color gouraud = l0 * Iv[0] + l1 * Iv[1] + l2 * Iv[2];
            out.gouraud = std::max(out.gouraud, MaxAbsDiff(gouraud, exact));
            out.vertex = std::max(out.vertex, MaxAbsDiff(tv.Evaluate(p.x, p.y), exact));
            out.centroid = std::max(out.centroid, MaxAbsDiff(tc.Evaluate(p.x, p.y), exact));
            out.quadratic = std::max(out.quadratic, MaxAbsDiff(tq.Evaluate(p.x, p.y), exact));
        }
    }
    return out;
}

void TakeMax(FastPhongErrorPoint& worst, const FastPhongErrorPoint& e) {
    worst.half_angle_deg = e.half_angle_deg;
    worst.spread_deg = e.spread_deg;
    worst.gouraud = std::max(worst.gouraud, e.gouraud);
    worst.vertex = std::max(worst.vertex, e.vertex);
    worst.centroid = std::max(worst.centroid, e.centroid);
    worst.quadratic = std::max(worst.quadratic, e.quadratic);
    worst.guard_vertex = std::max(worst.guard_vertex, e.guard_vertex);
    worst.guard_centroid = std::max(worst.guard_centroid, e.guard_centroid);
    worst.guard_quadratic = std::max(worst.guard_quadratic, e.guard_quadratic);
}

}  // namespace

FastPhongErrorPoint MeasureFastPhongError(double half_angle_deg, int grid, double light_tilt_deg,
                                          double light_azimuth_deg) {
    FastPhongVertex v[3];
    Scene scene;
    Material m;
    MakeSpreadTriangle(half_angle_deg, v, scene, m, light_tilt_deg, light_azimuth_deg);
    FastPhongErrorPoint out = MeasureOn(v, scene, m, grid);
    out.half_angle_deg = half_angle_deg;
    return out;
}

FastPhongErrorPoint MeasureFastPhongSpecularError(double half_angle_deg, float n,
                                                  SpecularModel model, int grid) {
    FastPhongErrorPoint worst;
    for (double tilt : {0.0, 10.0, 20.0}) {
        for (double az : {0.0, 90.0, 180.0, 270.0}) {
            FastPhongVertex v[3];
            Scene scene;
            Material m;
            MakeSpreadTriangle(half_angle_deg, v, scene, m, tilt, az);
            scene.specular = model;
            scene.camera.projection = Projection::Orthographic;  // V = +z, the cone's axis
            m.k_d = 0.0f;
            m.k_s = 1.0f;
            m.n = n;
            FastPhongErrorPoint e = MeasureOn(v, scene, m, grid);
            e.half_angle_deg = half_angle_deg;
            TakeMax(worst, e);
            if (tilt == 0.0) break;
        }
    }
    return worst;
}

FastPhongErrorPoint MeasureFastPhongErrorWorst(double half_angle_deg, int grid) {
    FastPhongErrorPoint worst;
    for (double tilt : {0.0, 20.0, 40.0, 60.0}) {
        for (double az : {0.0, 90.0, 180.0, 270.0}) {
            TakeMax(worst, MeasureFastPhongError(half_angle_deg, grid, tilt, az));
            if (tilt == 0.0) break;  // the azimuth does not matter on the axis
        }
    }
    return worst;
}

}  // namespace shadelab
