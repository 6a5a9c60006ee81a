// Fast Phong shading (Bishop & Weimer 1986; the lecture's Eqs 14-43 .. 14-48): per triangle, the
// Phong intensity is replaced by a quadratic in screen (x, y), so a span costs two additions per
// pixel per quadratic (forward differences).
//
// Three forms (FastPhongForm, render.h), documented with measured error curves in
// docs/fast-phong.md:
//  - Vertex:    the textbook. N = Ax + By + C (Eq 14-43/14-44), each light's diffuse as the
//               rational Eq 14-46 with a..i from Eq 14-47, expanded to second order (Eq 14-48)
//               about vertex 0, with L and V held constant over the triangle (taken at the
//               centroid; directional lights exactly). Specular "by the same approach": the
//               Taylor polynomial of the specular base (N.H/|N| for Blinn; for Phong's V.R =
//               2 (N.L)(N.V)/|N|^2 - L.V the truncated product of two Eq 14-48 polynomials),
//               raised to n per pixel (has_spec) for the brightest specular light; the other
//               lights' specular terms are folded into I by the Taylor polynomial of s^n.
//  - Centroid:  the same expanded about the centroid.
//  - Quadratic: the quadratic through six exact samples (vertices and edge midpoints) of the
//               whole intensity per channel (ExactPhongAt: ambient, every light's diffuse and
//               specular with the true per-point L and V). No per-pixel pow. Where one light's
//               terminator (N.L = 0) crosses the triangle and the guard refuses the quadratic,
//               that light's diffuse is split off and clamped per pixel: I = R + s max(D, 0),
//               R and D quadratics through the same six samples (info.clamped_light); in a
//               highlight, the brightest light's specular base S the same way, raised to n per
//               pixel: I = R + s max(S, 0)^n (info.highlight_light).
// A guard compares the chosen form against ExactPhongAt at a few points that are not fit points
// and asks for subdivision (or, at kFastPhongMaxDepth, the exact per-pixel fallback) when the
// estimated maximum error exceeds the tolerance.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "core/math.h"
#include "render/render.h"
#include "scene/scene.h"

namespace shadelab {

// A triangle corner as the rasterizer hands it over. N need not be unit: sub-triangles made by
// splitting at edge midpoints should pass the plain average (N_i + N_j) / 2, so that their
// linear normal field is exactly the parent's (every function here divides by |N|).
struct FastPhongVertex {
    Vec2 p;  // screen x, y in pixels
    Vec3 N;  // vertex normal (world)
    Vec3 P;  // world position
};

// [Eq 14-48] T5 dx^2 + T4 dx dy + T3 dy^2 + T2 dx + T1 dy + T0, dx = x - ox, dy = y - oy.
struct Quadratic {
    double T[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double ox = 0.0, oy = 0.0;
    double operator()(double x, double y) const {
        const double dx = x - ox, dy = y - oy;
        return T[0] + T[1] * dy + T[2] * dx + T[3] * dy * dy + T[4] * dx * dy + T[5] * dx * dx;
    }
};

enum class FastPhongDecision { Accept, Subdivide, Fallback };
const char* FastPhongDecisionName(FastPhongDecision d);  // "accept", "subdivide", "fallback"

// Depth at which the guard stops asking for subdivision and falls back to exact Phong.
inline constexpr int kFastPhongMaxDepth = 3;
struct FastPhongSetupInfo {
    FastPhongForm form = FastPhongForm::Quadratic;
    DVec3 A{0.0}, B{0.0}, C{0.0};  // [Eq 14-43] N = A dx + B dy + C about `origin`
    // [Eq 14-47] of the first light (zero when there is none).
    double a = 0, b = 0, c = 0, d = 0, e = 0, f = 0, g = 0, h = 0, i = 0;
    double T[6] = {0, 0, 0, 0, 0, 0};  // [Eq 14-48] of the first light's N.L/|N|
    Vec2 origin{0.0f};          // the expansion origin (vertex 0 or the centroid)
    double est_error = 0.0;     // guard: max |approx - exact| over the check points, any channel
    Vec2 worst_point{0.0f};     // where that maximum was found
    int checks = 0;             // exact evaluations the guard made
    double spread_deg = 0.0;    // largest angle between two vertex normals
    FastPhongDecision decision = FastPhongDecision::Accept;
    int depth = 0;
    bool unsplit = false;       // refused, but its four pieces would be too small to pay for their
                                // set-ups: exact Phong instead (set by the rasterizer)
    float tolerance = 0.0f;
    // Quadratic: the exact samples. A triangle's six: vertices 0, 1, 2, then midpoints 01, 12, 20.
    // A quad's nine (FitFastPhongQuad): vertices 0, 1, 2, 3, then midpoints 01, 12, 20, 23, 30.
    int corners = 3;            // 3: a triangle; 4: a quad fitted as one (FitFastPhongQuad)
    int samples = 6;
    Vec2 sample_p[9];
    Color sample_I[9];
    double fit_residual = 0.0;  // quad: max |quadratic - sample| over the nine samples
    // Quadratic form: the light whose N.L changes sign over the triangle (the terminator) and
    // whose diffuse term is clamped per pixel, I = R + scale max(D, 0) (FastPhongTriangle's
    // has_spec term with n = 1); -1: none.
    int clamped_light = -1;
    // Quadratic form: the light whose specular power is raised per pixel in a highlight,
    // I = R + scale max(S, 0)^n, S its specular base (V.R or N.H); -1: none.
    int highlight_light = -1;
};

struct FastPhongTriangle {
    FastPhongDecision decision = FastPhongDecision::Fallback;
    Quadratic I[3];             // per channel r, g, b
    bool has_spec = false;
    Quadratic spec_base;
    Color spec_scale{0.0f};
    float n = 1.0f;
    FastPhongSetupInfo info;
    // pixel(x,y)[c] = I[c](x,y) + (has_spec ? spec_scale[c] * pow(max(spec_base(x,y), 0), n) : 0)
    Color Evaluate(double x, double y) const;
    // The quadratics' values v (per channel, in double) plus, with has_spec, the term per pixel
    // spec_scale max(base, 0)^n for the specular base's value `base`: the pixel's colour.
    Color WithSpecular(const double v[3], double base) const;
};

// The exact function at many points at once: out[k] = the illumination model at world point P[k]
// with normal N[k] (renormalized here; the eye direction from P[k]). The rasterizer hands in its
// Phong pixel shader's lanes, so that fast Phong fits and checks against the very values Phong
// shading puts on the screen, sixteen points per instruction; without one, each point goes
// through Illuminate (ExactPhongAt).
struct ExactSampler {
    virtual ~ExactSampler() = default;
    virtual void Shade(int count, const Vec3* N, const Vec3* P, Color* out) const = 0;
};

// Sets up one triangle (screen-space linear interpolation). Degenerate (zero-area or non-finite)
// triangles come back as Fallback with est_error = infinity.
FastPhongTriangle SetupFastPhong(const FastPhongVertex v[3], const Scene& scene, const Material& m,
                                 FastPhongForm form, float tolerance, int depth);

// The same, with the exact intensities at the three vertices already known (the rasterizer shades
// each mesh vertex once; sub-triangles reuse their parent's info.sample_I). They must be
// ExactPhongAtVertex's values. Saves three of the Quadratic form's 10 to 13 exact evaluations.
// sampler: evaluates the Quadratic form's samples and checks (null: Illuminate). describe = false
// skips what only the trace shows (spread_deg and the first light's Eq 14-47/14-48 values).
// monomials = false leaves the Quadratic form's T0..T5 (t.I) unset, for FitFastPhongMonomials to
// fill if they are needed: a quad's fan triangles, which the quad's own fit usually replaces (the
// guard works from the samples alone).
FastPhongTriangle SetupFastPhong(const FastPhongVertex v[3], const Color vertex_I[3],
                                 const Scene& scene, const Material& m, FastPhongForm form,
                                 float tolerance, int depth, const ExactSampler* sampler = nullptr,
                                 bool describe = true, bool monomials = true);
// The Quadratic form's T0..T5 of a set-up made with monomials = false: the P2 interpolant of its
// six samples, about its origin.
void FitFastPhongMonomials(const FastPhongVertex v[3], FastPhongTriangle& t);
// Least squares: per channel, the quadratic in T order about (ox, oy) that best fits `count`
// (>= 6) samples I at screen points p. False when the points do not determine a quadratic
// (fewer than six, or all on one conic such as a line).
bool FitQuadratic(const Vec2* p, const Color* I, int count, double ox, double oy, Quadratic out[3]);

// The Lebesgue constant of quadratic interpolation through a triangle's vertices and edge
// midpoints: max over the triangle of the sum of |P2 basis|. A quadratic whose values at the six
// nodes are within r of zero stays within (5/3) r over the whole triangle.
inline constexpr double kP2Lebesgue = 5.0 / 3.0;

// Fast Phong for a convex quad as one polygon (the Quadratic form): one quadratic per channel,
// fitted by least squares to the nine exact samples of its fan triangles (0, 1, 2) and (0, 2, 3)
// (their corners and edge midpoints), which must be SetupFastPhong's Quadratic set-ups of
// v[0], v[1], v[2] and v[0], v[2], v[3]. The guard's bound: on each triangle T,
//   |Q - exact| <= |Q - P2_T| + |P2_T - exact| <= (5/3) max |Q - sample| over T's six nodes
//                                                 + T's own guard estimate,
// because Q - P2_T is a quadratic whose node values are Q's residuals (kP2Lebesgue). Accepted
// when the larger of the two bounds is within the tolerance; otherwise Fallback, and the caller
// shades the two triangles by their own set-ups.
FastPhongTriangle FitFastPhongQuad(const FastPhongVertex v[4], const FastPhongTriangle& t012,
                                   const FastPhongTriangle& t023);

// ExactPhongAt at a vertex: Illuminate(P, N/|N|, camera.ToEye(P)).
Color ExactPhongAtVertex(const FastPhongVertex& v, const Scene& scene, const Material& m);

// The exact function fast Phong approximates: N and P linear in screen (x, y) over the triangle
// (barycentric in screen space), N renormalized, Illuminate(scene, m, P, N, camera.ToEye(P)).
Color ExactPhongAt(const FastPhongVertex v[3], const Scene& scene, const Material& m, double x,
                   double y);

// [Eq 14-44] solved relative to (ox, oy): N_k = A (x_k - ox) + B (y_k - oy) + C, k = 0, 1, 2.
// False when the screen triangle is degenerate.
bool SolveNormalPlane(const FastPhongVertex v[3], double ox, double oy, DVec3& A, DVec3& B,
                      DVec3& C);

// [Eq 14-47] for unit L: a = L.A, b = L.B, c = L.C, d = A.A, e = 2A.B, f = B.B, g = 2A.C,
// h = 2B.C, i = C.C.
struct RationalCoeffs {
    double a, b, c, d, e, f, g, h, i;
};
RationalCoeffs DotProducts(const DVec3& L, const DVec3& A, const DVec3& B, const DVec3& C);
// [Eq 14-46] (a x + b y + c) / sqrt(d x^2 + e x y + f y^2 + g x + h y + i), x, y about the origin.
double RationalDiffuse(const RationalCoeffs& k, double x, double y);
// [Eq 14-48] T0..T5 of Eq 14-46's second-order Taylor expansion about the origin.
void TaylorCoefficients(const RationalCoeffs& k, double T[6]);

// Forward differences along a span: start at (x0, y), then step x by 1.
struct ForwardDiff {
    double f, d, dd;
    void Step() {
        f += d;   // [Eq 14-48] by forward differences: two additions per pixel
        d += dd;
    }
};
// (Inline: the rasterizer calls these once per span and channel.)
inline ForwardDiff SpanStart(const Quadratic& q, double x0, double y) {
    const double dx = x0 - q.ox, dy = y - q.oy;
    ForwardDiff fd;
    fd.f = q(x0, y);
    // q(x+1) - q(x) = T2 + T4 dy + T5 (2 dx + 1); second difference 2 T5.
    fd.d = q.T[2] + q.T[4] * dy + q.T[5] * (2.0 * dx + 1.0);
    fd.dd = 2.0 * q.T[5];
    return fd;
}
// The same span evaluated directly (no loop-carried chain, so it vectorizes):
// q(x0 + i, y) = a + i (b + i c).
struct SpanPoly {
    double a, b, c;
    double operator()(double i) const { return a + i * (b + i * c); }
};
inline SpanPoly SpanPolynomial(const Quadratic& q, double x0, double y) {
    const double dx = x0 - q.ox, dy = y - q.oy;
    // [Eq 14-48] on scanline y about x0: T5 (dx + i)^2 + T4 (dx + i) dy + T2 (dx + i) + ...
    return {q(x0, y), q.T[2] + q.T[4] * dy + 2.0 * q.T[5] * dx, q.T[5]};
}

// A triangle's value along one scanline from the pixel centre (xc, yc), in double, the quadratics
// restricted to it once (SpanPolynomial) and evaluated at the pixel index i: what Evaluate gives
// at (xc + i, yc), without six monomials a channel at every pixel. (The trace's direct value beside
// a direct-mode span's forward differences.)
struct FastPhongAlongSpan {
    const FastPhongTriangle& t;
    SpanPoly I[3];
    SpanPoly S;
    FastPhongAlongSpan(const FastPhongTriangle& tri, double xc, double yc)
        : t(tri),
          I{SpanPolynomial(tri.I[0], xc, yc), SpanPolynomial(tri.I[1], xc, yc), SpanPolynomial(tri.I[2], xc, yc)},
          S(tri.has_spec ? SpanPolynomial(tri.spec_base, xc, yc) : SpanPoly{0.0, 0.0, 0.0}) {}
    Color operator()(int i) const {
        const double di = double(i);
        const double v[3] = {I[0](di), I[1](di), I[2](di)};
        return t.WithSpecular(v, S(di));
    }
};

// x^n for x in [0, 1] by a table with linear interpolation (Bishop & Weimer's "one memory
// reference"), for the per-pixel specular power of has_spec triangles when n is not an integer
// (raster's SpecPower raises integer n by repeated squaring). Absolute error below
// n (n - 1) / (8 * kSize^2) (1.2e-4 for n = 32), exact at 0 and 1.
class PowTable {
public:
    static constexpr int kSize = 1024;
    explicit PowTable(float n);
    // The table for exponent n, built on the first call and kept for the next frames (one per
    // frame cost 1026 calls to pow, about 20 us of a fast-Phong frame). Thread-safe.
    static std::shared_ptr<const PowTable> Shared(float n);
    float n() const { return n_; }
    const float* data() const { return table_.data(); }  // kSize + 2 entries: (k / kSize)^n
    float operator()(float x) const {
        if (!(x > 0.0f)) return 0.0f;
        if (x >= 1.0f) return x == 1.0f ? 1.0f : std::pow(x, n_);
        const float s = x * float(kSize);
        const int k = int(s);
        const float t = s - float(k);
        return table_[k] + t * (table_[k + 1] - table_[k]);
    }

private:
    float n_;
    std::vector<float> table_;
};

// The error curve for docs/fast-phong.md and the tests: an equilateral screen triangle whose unit
// vertex normals lie on a cone of half-angle r about the light (directional, I_l = 1, k_d = 1,
// k_a = k_s = 0), so the pairwise spread is acos(cos^2 r - sin^2 r / 2). Max error of each form
// (and of Gouraud) against ExactPhongAt over a dense barycentric grid.
struct FastPhongErrorPoint {
    double half_angle_deg = 0, spread_deg = 0;
    double gouraud = 0, vertex = 0, centroid = 0, quadratic = 0;
    double guard_vertex = 0, guard_centroid = 0, guard_quadratic = 0;  // the guard's estimates
};
FastPhongErrorPoint MeasureFastPhongError(double half_angle_deg, int grid = 60,
                                          double light_tilt_deg = 0.0, double light_azimuth_deg = 0.0);
// The maximum of each column over light directions tilted 0, 20, 40, 60 degrees from the cone's
// axis at azimuths 0, 90, 180, 270 degrees (all lights keep N.L > 0 up to half-angle 30).
FastPhongErrorPoint MeasureFastPhongErrorWorst(double half_angle_deg, int grid = 60);
// The same for the specular term alone (k_d = 0, k_s = 1, exponent n, `model`), orthographic
// camera along the cone's axis, the light tilted 0, 10, 20 degrees at 4 azimuths so the
// highlight moves across the triangle.
FastPhongErrorPoint MeasureFastPhongSpecularError(double half_angle_deg, float n,
                                                  SpecularModel model, int grid = 60);
// The sample triangle itself (the scene has the one light and the material above).
void MakeSpreadTriangle(double half_angle_deg, FastPhongVertex v[3], Scene& scene, Material& m,
                        double light_tilt_deg = 0.0, double light_azimuth_deg = 0.0);

}  // namespace shadelab
