// Every value the rasterizer records equals its equation recomputed from the recorded
// operands, and incremental values stay within documented bounds of the direct formulas.
//
// Tolerances (docs/trace-format.md):
//  - x4, x5 (double):                       1e-9 px of x1 + (y4 - y1)(x2 - x1)/(y2 - y1)
//  - I4/N4 direct (float, [Eq 14-40] from the upper vertex): 2e-6 of Eq 14-38 as written
//  - I4/N4 incremental ([Eq 14-41] from the band's first row, <= 32 steps): 1e-5
//  - Ip direct (float):                     2e-6 of Eq 14-39 as written
//  - Ip incremental along a span of n pixels: 1e-7 * n + 2e-6
// and what was computed, to the last bit in float: I1 + (y4 - y1) dI/dy and I0 + i dI/dx (direct,
// and where incremental values start), I_prev + dI/dy or dI/dx (each incremental step, [Eq 14-41]).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "core/error.h"
#include "raster/fast_phong.h"
#include "raster_test_scenes.h"
#include "scene/scene_loader.h"
#include "shade/illumination.h"
#include "trace/trace_json.h"

namespace shadelab {
namespace {

using testing::PixelScene;

double Scalar(const Event& e, const char* name) {
    const Operand* o = e.Find(name);
    EXPECT_NE(o, nullptr) << EventKindName(e.kind) << " " << e.label << " lacks operand " << name;
    return o ? o->value[0] : 0.0;
}
DVec3 Vector(const Event& e, const std::string& name) {
    const Operand* o = e.Find(name);
    EXPECT_NE(o, nullptr) << EventKindName(e.kind) << " " << e.label << " lacks operand " << name;
    if (!o) return DVec3(0.0);
    EXPECT_EQ(o->value.dim, 3) << name;
    return DVec3(o->value[0], o->value[1], o->value[2]);
}
DVec3 AsVec(const Value& v) { return DVec3(v[0], v[1], v[2]); }
double MaxDiff(const DVec3& a, const DVec3& b) {
    return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

struct Checked {
    size_t edge_x = 0, edge_values = 0, edge_setups = 0, spans = 0, pixels = 0, vertices = 0, fast = 0;
    size_t edge_steps = 0, pixel_steps = 0;  // incremental: [Eq 14-41] from the previous value
    size_t fast_terms = 0, fast_steps = 0;   // fast Phong: pixels with a term per pixel; incremental steps
};

// An incremental step [Eq 14-41] as the rasterizer computes it, in float: result = prev + delta,
// channel by channel, to the last bit.
void ExpectFloatSum(const Event& e, const DVec3& prev, const DVec3& delta) {
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(float(e.result[c]), float(prev[c]) + float(delta[c]))
            << EventKindName(e.kind) << " " << e.label << " at (" << e.x << ", " << e.y << ") channel " << c;
}

// Recomputes every recorded equation of `t` (a Gouraud or Phong trace).
Checked CheckTrace(const Trace& t, const Scene& scene, const Framebuffer& fb, bool incremental) {
    Checked n;
    // Fast Phong: the current triangle's set-up (a face's triangles share its id; each one's
    // events follow its own PolygonBegin and set-up), and the last step.
    const Event* fast_setup = nullptr;
    const Event* last_fast = nullptr;
    for (const Event& e : t.events) {
        switch (e.kind) {
            case EventKind::EdgeStep: {
                const double y4 = Scalar(e, "y4"), y1 = Scalar(e, "y1"), y2 = Scalar(e, "y2");
                EXPECT_DOUBLE_EQ(y4, e.y + 0.5);
                if (e.label == "x4" || e.label == "x5") {
                    const double x1 = Scalar(e, "x1"), x2 = Scalar(e, "x2");
                    const double x = x1 + (y4 - y1) * (x2 - x1) / (y2 - y1);
                    EXPECT_NEAR(e.result[0], x, 1e-9) << e.label << " at y " << e.y;
                    EXPECT_TRUE(y1 <= y4 && y4 < y2) << "an active edge spans its scanline centre";
                    ++n.edge_x;
                } else {
                    // [Eq 14-38] I4 = (y4 - y2)/(y1 - y2) I1 + (y1 - y4)/(y1 - y2) I2
                    const std::string sym = e.label.substr(0, 1);
                    const DVec3 a1 = Vector(e, sym + "1"), a2 = Vector(e, sym + "2");
                    const DVec3 eq = (y4 - y2) / (y1 - y2) * a1 + (y1 - y4) / (y1 - y2) * a2;
                    EXPECT_LT(MaxDiff(AsVec(e.direct), eq), 1e-12) << e.label;
                    EXPECT_LT(MaxDiff(AsVec(e.result), eq), incremental ? 1e-5 : 2e-6)
                        << e.label << " at y " << e.y << ": recorded " << e.result[0] << " Eq 14-38 " << eq.x;
                    if (e.eq == Eq::Eq14_41) {  // stepped from the previous scanline: I' = I + dI/dy
                        EXPECT_TRUE(incremental) << "a direct trace steps nothing";
                        ExpectFloatSum(e, Vector(e, sym + "_prev"), Vector(e, "d" + sym + "dy"));
                        ++n.edge_steps;
                    } else {
                        EXPECT_EQ(e.Find(sym + "_prev"), nullptr);
                        // What the rasterizer computed, in float: [Eq 14-40] from the upper end point,
                        // I1 + (y4 - y1) dI/dy (direct mode; incremental, where the edge is seeded).
                        const DVec3 d = Vector(e, "d" + sym + "dy");
                        const float dy = float(y4 - y1);
                        for (int c = 0; c < 3; ++c)
                            EXPECT_EQ(float(e.result[c]), float(a1[c]) + dy * float(d[c])) << e.label << " at y " << e.y;
                    }
                    ++n.edge_values;
                }
                break;
            }
            case EventKind::EdgeSetup: {
                const double y1 = Scalar(e, "y1"), y2 = Scalar(e, "y2"), x1 = Scalar(e, "x1"), x2 = Scalar(e, "x2");
                EXPECT_LT(y1, y2) << "edges run top to bottom";
                EXPECT_NEAR(Scalar(e, "dxdy"), (x2 - x1) / (y2 - y1), 1e-12);
                if (e.label == "dIdy") {
                    // [Eq 14-41] with y down: dI/dy = (I2 - I1) / (y2 - y1)
                    const DVec3 d = (Vector(e, "I2") - Vector(e, "I1")) / (y2 - y1);
                    EXPECT_LT(MaxDiff(AsVec(e.result), d), 1e-6 * std::max(1.0, 1.0 / (y2 - y1)));
                }
                ++n.edge_setups;
                break;
            }
            case EventKind::SpanSetup: {
                const double x4 = Scalar(e, "x4"), x5 = Scalar(e, "x5");
                EXPECT_LE(x4, x5);
                const double xb = Scalar(e, "x_begin"), xe = Scalar(e, "x_end");
                // Fill rule: the first and last pixel centres lie in [x4, x5).
                EXPECT_GE(xb + 0.5, x4);
                EXPECT_LT(xe - 0.5, x5);
                if (e.label == "dIdx" || e.label == "dNdx") {
                    const std::string sym = e.label.substr(1, 1);
                    const DVec3 d = (Vector(e, sym + "5") - Vector(e, sym + "4")) / (x5 - x4);
                    if (x5 - x4 > 0.5) {
                        EXPECT_LT(MaxDiff(AsVec(e.result), d), 1e-6 / (x5 - x4) + 1e-6);
                    }
                }
                ++n.spans;
                break;
            }
            case EventKind::Pixel: {
                if (e.label != "Ip" && e.label != "Np") break;
                const double xp = Scalar(e, "xp"), x4 = Scalar(e, "x4"), x5 = Scalar(e, "x5");
                EXPECT_DOUBLE_EQ(xp, e.x + 0.5);
                EXPECT_TRUE(x4 <= xp && xp < x5) << "pixel centre inside its span";
                const std::string sym = e.label.substr(0, 1);
                const DVec3 a4 = Vector(e, sym + "4"), a5 = Vector(e, sym + "5");
                // [Eq 14-39] Ip = (x5 - xp)/(x5 - x4) I4 + (xp - x4)/(x5 - x4) I5
                const DVec3 eq = x5 - x4 > 1e-9 ? (x5 - xp) / (x5 - x4) * a4 + (xp - x4) / (x5 - x4) * a5 : a4;
                EXPECT_LT(MaxDiff(AsVec(e.direct), eq), 1e-12);
                const double i = Scalar(e, "i");
                const double tol = incremental ? 1e-7 * i + 2e-6 : 2e-6;
                EXPECT_LT(MaxDiff(AsVec(e.result), eq), tol) << e.label << " at (" << e.x << ", " << e.y << ")";
                if (e.eq == Eq::Eq14_41) {  // the previous pixel's value plus dI/dx
                    EXPECT_TRUE(incremental && i > 0) << "(" << e.x << ", " << e.y << ")";
                    ExpectFloatSum(e, Vector(e, sym + "_prev"), Vector(e, "d" + sym + "dx"));
                    ++n.pixel_steps;
                } else {
                    // The span's first pixel (every pixel, direct): I0, Eq 14-39 at the first centre,
                    // and along the span what the rasterizer computed in float, I0 + i dI/dx.
                    EXPECT_EQ(e.eq, Eq::Eq14_39);
                    if (incremental) {
                        EXPECT_EQ(i, 0.0) << "(" << e.x << ", " << e.y << ")";
                    }
                    const DVec3 I0 = Vector(e, sym + "0"), d = Vector(e, "d" + sym + "dx");
                    for (int c = 0; c < 3; ++c)
                        EXPECT_EQ(float(e.result[c]), float(I0[c]) + float(i) * float(d[c]))
                            << e.label << " at (" << e.x << ", " << e.y << ") channel " << c;
                }
                const DVec3 colour = Vector(e, "colour");
                if (e.label == "Ip" && t.interpolation == "screen") {
                    EXPECT_LT(MaxDiff(colour, AsVec(e.result)), 1e-7);  // Gouraud: the colour is Ip
                }
                if (e.label == "Np" && t.interpolation == "screen") {
                    // Phong: the model at the renormalized normal.
                    const DVec3 Nu = Vector(e, "N_unit");
                    EXPECT_NEAR(glm::length(Nu), 1.0, 1e-6);
                    EXPECT_LT(MaxDiff(Nu, glm::normalize(AsVec(e.result))), 1e-6);
                    const Vec3 P = Vector(e, "P");
                    const Object& obj = scene.objects[0];
                    const Color I = Illuminate(scene, obj.material, P, Vec3(Nu), scene.camera.ToEye(P));
                    EXPECT_LT(MaxDiff(colour, DVec3(I)), 2e-5) << "Phong pixel (" << e.x << ", " << e.y << ")";
                }
                // The depth test's outcome, and the framebuffer holds the colour when it passed and
                // this polygon is the visible one.
                const double z = Scalar(e, "z"), zbuf = Scalar(e, "zbuffer");
                EXPECT_EQ(e.note == "z test passed", z < zbuf);
                const size_t at = size_t(e.y) * size_t(fb.width()) + size_t(e.x);
                if (fb.polygon[at] == e.polygon) {
                    EXPECT_LT(MaxDiff(colour, DVec3(fb.color.pixels[at])), 1e-7);
                    EXPECT_EQ(float(z), fb.depth[at]);
                }
                ++n.pixels;
                break;
            }
            case EventKind::VertexShade: {
                const Vec3 N = Vector(e, "N"), P = Vector(e, "P"), V = Vector(e, "V");
                const Color I = Illuminate(scene, scene.objects[0].material, P, N, V);
                EXPECT_LT(MaxDiff(AsVec(e.result), DVec3(I)), 1e-6);
                EXPECT_LT(MaxDiff(DVec3(V), DVec3(scene.camera.ToEye(P))), 1e-6);
                ++n.vertices;
                break;
            }
            case EventKind::PolygonBegin: fast_setup = nullptr; break;
            case EventKind::FastPhongSetup: fast_setup = &e; break;
            case EventKind::FastPhongStep: {
                // The forward-difference value against the quadratic evaluated directly.
                EXPECT_TRUE(e.has_direct);
                EXPECT_LT(MaxDiff(AsVec(e.result), AsVec(e.direct)), 1e-4) << "(" << e.x << ", " << e.y << ")";
                // And what was computed, in float, to the last bit.
                const DVec3 f = Vector(e, "f"), delta = Vector(e, "delta"), dd = Vector(e, "2T5");
                const float i = float(Scalar(e, "i"));
                if (e.Find("a")) {  // direct: [Eq 14-48] along the span, f = a + i (b + i c)
                    const DVec3 a = Vector(e, "a"), b = Vector(e, "b"), c = Vector(e, "c"), colour = Vector(e, "colour");
                    const Event* setup = fast_setup;
                    EXPECT_NE(setup, nullptr) << "fast-phong step before its polygon's set-up";
                    if (!setup) break;
                    // `direct`: the set-up's quadratics [Eq 14-48] at the pixel centre (xp, yp),
                    // from the set-up event's own T0..T5, plus its per-pixel term if it has one.
                    {
                        const double dx = Scalar(e, "xp") - Scalar(*setup, "ox"), dy = Scalar(e, "yp") - Scalar(*setup, "oy");
                        const double m[6] = {1.0, dy, dx, dy * dy, dx * dy, dx * dx};
                        auto quadratic = [&](const char* stem) {
                            double q = 0.0;
                            for (int k = 0; k < 6; ++k) q += Scalar(*setup, (stem + std::to_string(k)).c_str()) * m[k];
                            return q;
                        };
                        DVec3 want(quadratic("Ir_T"), quadratic("Ig_T"), quadratic("Ib_T"));
                        if (setup->Find("S_T0")) {
                            const double g = std::pow(std::max(quadratic("S_T"), 0.0), Scalar(*setup, "n"));
                            want += Vector(*setup, "spec_scale") * g;
                        }
                        EXPECT_LT(MaxDiff(AsVec(e.direct), want), 1e-6) << "(" << e.x << ", " << e.y << ")";
                    }
                    for (int k = 0; k < 3; ++k) {
                        EXPECT_EQ(float(f[k]), float(a[k]) + i * (float(b[k]) + i * float(c[k])));
                        float want = float(f[k]);
                        if (e.Find("spec")) want += float(Vector(*setup, "spec_scale")[k]) * float(Scalar(e, "spec"));
                        EXPECT_EQ(float(colour[k]), want) << "(" << e.x << ", " << e.y << ") channel " << k;
                        EXPECT_EQ(float(e.result[k]), float(colour[k]));
                    }
                    if (e.Find("spec")) {  // the term per pixel: spec_scale max(spec_base, 0)^n
                        const float sb = float(Scalar(e, "spec_base"));
                        EXPECT_EQ(sb, float(Scalar(e, "spec_a")) +
                                          i * (float(Scalar(e, "spec_b")) + i * float(Scalar(e, "spec_c"))));
                        const double want = std::pow(std::max(double(sb), 0.0), Scalar(*setup, "n"));
                        EXPECT_NEAR(Scalar(e, "spec"), want, 2e-5 * std::max(1.0, want));
                        ++n.fast_terms;
                    }
                } else if (last_fast && last_fast->polygon == e.polygon && last_fast->y == e.y && last_fast->x + 1 == e.x) {
                    // incremental: two additions per pixel, f' = f + delta, delta' = delta + 2T5
                    const DVec3 f0 = Vector(*last_fast, "f"), d0 = Vector(*last_fast, "delta"), dd0 = Vector(*last_fast, "2T5");
                    for (int k = 0; k < 3; ++k) {
                        EXPECT_EQ(float(f[k]), float(f0[k]) + float(d0[k])) << "(" << e.x << ", " << e.y << ")";
                        EXPECT_EQ(float(delta[k]), float(d0[k]) + float(dd0[k])) << "(" << e.x << ", " << e.y << ")";
                        EXPECT_EQ(dd[k], dd0[k]);
                    }
                    ++n.fast_steps;
                }
                last_fast = &e;
                ++n.fast;
                break;
            }
            default: break;
        }
    }
    return n;
}

class RasterTraceEquations : public ::testing::TestWithParam<std::tuple<Shading, SpanEval, Interpolation>> {};

TEST_P(RasterTraceEquations, EveryRecordedValueMatchesItsEquation) {
    const auto [shading, span, interp] = GetParam();
    Scene scene = BenchSphere(12);
    RenderOptions o;
    o.shading = shading;
    o.span_eval = span;
    o.interpolation = interp;
    o.width = o.height = 160;
    RenderResult r;
    Trace t = RenderTrace(scene, o, Selection::Rect(30, 40, 130, 100), &r);
    Checked n = CheckTrace(t, scene, r.framebuffer, span == SpanEval::Incremental);
    EXPECT_GT(n.edge_x, 50u);
    EXPECT_GT(n.spans, 50u);
    if (shading == Shading::FastPhong) {
        EXPECT_GT(n.fast, 1000u);
        if (span == SpanEval::Incremental) {
            EXPECT_GT(n.fast_steps, 900u);
        }
    } else {
        EXPECT_GT(n.edge_values, 50u);
        EXPECT_GT(n.pixels, 2000u);
        EXPECT_GT(n.edge_setups, 20u);
    }
    if (shading == Shading::Gouraud) {
        EXPECT_GT(n.vertices, 20u);
    }
    if (span == SpanEval::Incremental && shading != Shading::FastPhong) {
        EXPECT_GT(n.pixel_steps, 1500u);  // most pixels are a step from their left neighbour
        EXPECT_GT(n.edge_steps, 40u);     // most edges a step from the scanline above
    }
    EXPECT_FALSE(t.polygons.empty());
    for (const TracePolygon& p : t.polygons) EXPECT_GE(p.screen.size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(
    All, RasterTraceEquations,
    ::testing::Values(std::make_tuple(Shading::Gouraud, SpanEval::Direct, Interpolation::Screen),
                      std::make_tuple(Shading::Gouraud, SpanEval::Incremental, Interpolation::Screen),
                      std::make_tuple(Shading::Gouraud, SpanEval::Direct, Interpolation::Perspective),
                      std::make_tuple(Shading::Gouraud, SpanEval::Incremental, Interpolation::Perspective),
                      std::make_tuple(Shading::Phong, SpanEval::Direct, Interpolation::Perspective),
                      std::make_tuple(Shading::Phong, SpanEval::Incremental, Interpolation::Perspective),
                      std::make_tuple(Shading::Phong, SpanEval::Direct, Interpolation::Screen),
                      std::make_tuple(Shading::Phong, SpanEval::Incremental, Interpolation::Screen),
                      std::make_tuple(Shading::FastPhong, SpanEval::Direct, Interpolation::Screen),
                      std::make_tuple(Shading::FastPhong, SpanEval::Incremental, Interpolation::Screen)));

// The viewer's line "I4 = (y4 - y2)/(y1 - y2)*I1 + (y1 - y4)/(y1 - y2)*I2 = ..." can be printed
// from one EdgeStep event, and the selection records only what it asks for.
TEST(RasterTrace, ScanlineSelectionRecordsOnlyThatScanline) {
    Scene scene = BenchSphere(16);
    RenderOptions o;
    o.shading = Shading::Gouraud;
    o.width = o.height = 128;
    Trace t = RenderTrace(scene, o, Selection::Scanline(64));
    size_t i4 = 0;
    for (const Event& e : t.events) {
        if (e.kind == EventKind::EdgeStep || e.kind == EventKind::SpanSetup || e.kind == EventKind::Pixel) {
            EXPECT_EQ(e.y, 64);
        }
        if (e.kind == EventKind::EdgeStep && e.label == "I4") {
            ++i4;
            EXPECT_EQ(e.eq, Eq::Eq14_38);
            for (const char* name : {"y4", "y1", "y2", "I1", "I2"}) EXPECT_NE(e.Find(name), nullptr) << name;
        }
    }
    EXPECT_GT(i4, 3u);
    // Only polygons crossing scanline 64 are recorded.
    for (const TracePolygon& p : t.polygons) {
        float lo = 1e9f, hi = -1e9f;
        for (const Vec3& v : p.screen) { lo = std::min(lo, v.y); hi = std::max(hi, v.y); }
        EXPECT_LE(lo, 64.5f);
        EXPECT_GT(hi, 64.5f);
    }
    EXPECT_EQ(t.shading, "gouraud");
    EXPECT_EQ(t.width, 128);
    EXPECT_TRUE(t.y_down);
}

TEST(RasterTrace, PolygonSelection) {
    Scene scene = BenchSphere(16);
    RenderOptions o;
    o.shading = Shading::Phong;
    o.width = o.height = 128;
    Selection sel = Selection::Rect(0, 0, 127, 127);
    RenderResult full;
    Trace all = RenderTrace(scene, o, sel, &full);
    ASSERT_FALSE(all.polygons.empty());
    const int32_t id = all.polygons[all.polygons.size() / 2].id;
    sel.polygons = {id};
    Trace one = RenderTrace(scene, o, sel);
    ASSERT_EQ(one.polygons.size(), 1u);
    EXPECT_EQ(one.polygons[0].id, id);
    for (const Event& e : one.events) EXPECT_EQ(e.polygon, id);
}

// The trace lists each polygon's events together, opened by PolygonBegin, and Trace::polygons
// in the same order (the viewer and the fast-Phong guard figure pair them up by position). With
// fast Phong's subdivision several triangles share one polygon id, so the check is geometric:
// every pixel a polygon's events record lies inside the screen triangle listed for it.
// Fast Phong on bench-sphere 8 (coarse: the guard subdivides), every scanline of a size x size
// frame recorded.
Trace TraceCoarseFastPhong(int size, RenderResult& r) {
    Scene scene = BenchSphere(8);
    RenderOptions o;
    o.shading = Shading::FastPhong;
    o.width = o.height = size;
    Selection sel;
    sel.scanline_min = 0;
    sel.scanline_max = size - 1;
    return RenderTrace(scene, o, sel, &r);
}

TEST(RasterTrace, PolygonsAndTheirEventsComeInTheSameOrder) {
    RenderResult r;
    const Trace t = TraceCoarseFastPhong(160, r);
    ASSERT_GT(r.stats.fast_phong_subdivided, 0u);
    size_t begins = 0, pixels = 0, outside = 0;
    const TracePolygon* current = nullptr;
    auto inside = [](const std::vector<Vec3>& q, double x, double y) {
        // Inside or within 1e-3 px of the convex polygon q (either winding).
        int pos = 0, neg = 0;
        for (size_t i = 0; i < q.size(); ++i) {
            const Vec3& a = q[i];
            const Vec3& b = q[(i + 1) % q.size()];
            const double cross = (double(b.x) - a.x) * (y - a.y) - (double(b.y) - a.y) * (x - a.x);
            const double len = std::hypot(double(b.x) - a.x, double(b.y) - a.y);
            if (cross > 1e-3 * len) ++pos;
            if (cross < -1e-3 * len) ++neg;
        }
        return pos == 0 || neg == 0;
    };
    for (const Event& e : t.events) {
        if (e.kind == EventKind::PolygonBegin) {
            ASSERT_LT(begins, t.polygons.size());
            current = &t.polygons[begins++];
            EXPECT_EQ(current->id, e.polygon);
            continue;
        }
        if (e.kind != EventKind::FastPhongStep && e.kind != EventKind::Pixel) continue;
        ASSERT_NE(current, nullptr);
        ASSERT_EQ(current->id, e.polygon);
        ++pixels;
        outside += !inside(current->screen, e.x + 0.5, e.y + 0.5);
    }
    EXPECT_EQ(begins, t.polygons.size());
    EXPECT_GT(pixels, 5000u);
    EXPECT_EQ(outside, 0u) << "pixel events recorded under the wrong triangle";
}

// The guard subdivides only where the four pieces would each be at least 160 px² (below that
// their set-ups cost more than exact Phong on the whole triangle): every triangle made by a
// subdivision is at least that large, and every triangle refused before the depth limit that
// was not subdivided is too small to be, and says so in its guard decision's note.
TEST(RasterTrace, TheGuardSubdividesOnlyWhereThePiecesPayForTheirSetUps) {
    RenderResult r;
    const Trace t = TraceCoarseFastPhong(320, r);
    ASSERT_GT(r.stats.fast_phong_subdivided, 0u);
    auto area = [](const std::vector<Vec3>& q) {
        double a2 = 0.0;
        for (size_t i = 0; i < q.size(); ++i)
            a2 += double(q[i].x) * q[(i + 1) % q.size()].y - double(q[(i + 1) % q.size()].x) * q[i].y;
        return 0.5 * std::fabs(a2);
    };
    size_t begins = 0, children = 0, small_refused = 0;
    const TracePolygon* current = nullptr;
    for (const Event& e : t.events) {
        if (e.kind == EventKind::PolygonBegin) current = &t.polygons[begins++];
        if (e.kind != EventKind::GuardDecision) continue;
        ASSERT_NE(current, nullptr);
        if (current->screen.size() == 4) {  // a quad fitted as one: only ever accepted
            EXPECT_EQ(e.label, "accept");
            continue;
        }
        ASSERT_EQ(current->screen.size(), 3u);
        const double a = area(current->screen), depth = e.Find("depth")->value[0];
        const bool refused = e.Find("est_error")->value[0] > e.Find("tolerance")->value[0];
        if (depth >= 1.0) {
            ++children;
            EXPECT_GE(a, 159.9) << "a piece of a subdivision under 160 px²";
        }
        const bool is_unsplit = refused && depth < double(kFastPhongMaxDepth);
        if (!is_unsplit) {
            EXPECT_EQ(e.Find("unsplit")->value[0], 0.0) << e.label;
        } else {
            EXPECT_EQ(e.label, "fallback");
            EXPECT_LT(a / 4.0, 160.0) << "refused, large enough to subdivide, and not subdivided";
            EXPECT_NE(std::string(e.note).find("too small to subdivide"), std::string::npos) << e.note;
            EXPECT_EQ(e.Find("unsplit")->value[0], 1.0);
            ++small_refused;
        }
    }
    EXPECT_GT(children, 0u);
    EXPECT_GT(small_refused, 0u);
    EXPECT_EQ(small_refused, r.stats.fast_phong_unsplit);  // the stats count the same triangles
    EXPECT_LE(r.stats.fast_phong_small + r.stats.fast_phong_unsplit, r.stats.fast_phong_fallback);
}

// bench-sphere's terminator and its highlight lie in the visible half: triangles there take one
// light's term per pixel (clamped at the terminator, or the highlight's power) instead of being
// subdivided. Each recorded pixel of such a triangle is its set-up's form recomputed from the
// recorded operands, I_c = R_c(dx, dy) + spec_scale_c max(S(dx, dy), 0)^n, and stays within the
// guard's tolerance of exact Phong's pixel. (n = 1: exact; n = 32: by repeated squaring, a few
// ulp from std::pow; a non-integer n would go through PowTable, within n (n - 1) / (8 kSize^2).)
TEST(RasterTrace, TrianglesWithATermPerPixelRecordTheirFormAndStayNearPhong) {
    Scene scene = BenchSphere(64);
    RenderOptions o;
    o.width = o.height = 1024;
    o.shading = Shading::Phong;
    const RenderResult phong = Render(scene, o);
    o.shading = Shading::FastPhong;
    size_t clamped = 0, highlight = 0, pixels = 0;
    for (int y : {340, 380, 700, 900}) {
        RenderResult r;
        const Trace t = RenderTrace(scene, o, Selection::Scanline(y), &r);
        // Every step's arithmetic, the term per pixel's too (spec_base and spec).
        EXPECT_GT(CheckTrace(t, scene, r.framebuffer, false).fast_terms, 0u) << "scanline " << y;
        EXPECT_GT(r.stats.fast_phong_clamped, 0u);
        EXPECT_GT(r.stats.fast_phong_highlight, 0u);
        EXPECT_LE(r.stats.fast_phong_clamped + r.stats.fast_phong_highlight, r.stats.fast_phong_accepted);
        // A face's triangles share its polygon id; each one's events follow its own header
        // (PolygonBegin, then its FastPhongSetup).
        const Event* form = nullptr;  // the current triangle's set-up, when it has a term per pixel
        for (const Event& e : t.events) {
            if (e.kind == EventKind::PolygonBegin || e.kind == EventKind::FastPhongSetup) form = nullptr;
            if (e.kind == EventKind::FastPhongSetup && (e.Find("clamped_light") || e.Find("highlight_light"))) {
                const bool clamp = e.Find("clamped_light") != nullptr;
                EXPECT_EQ(Scalar(e, clamp ? "clamped_light" : "highlight_light"), 0.0);  // the one light
                EXPECT_EQ(Scalar(e, "n"), clamp ? 1.0 : 32.0);
                EXPECT_LE(e.result[0], double(o.fast_phong_tolerance));
                EXPECT_NE(std::string(e.note).find(clamp ? "clamped" : "highlight"), std::string::npos) << e.note;
                form = &e;
                ++(clamp ? clamped : highlight);
            }
            if (e.kind != EventKind::FastPhongStep || !form) continue;
            const Event& f = *form;
            const double dx = e.x + 0.5 - Scalar(f, "ox"), dy = e.y + 0.5 - Scalar(f, "oy");
            const double m[6] = {1.0, dy, dx, dy * dy, dx * dy, dx * dx};
            auto quadratic = [&](const std::string& stem) {
                double v = 0.0;
                for (int k = 0; k < 6; ++k) v += Scalar(f, (stem + std::to_string(k)).c_str()) * m[k];
                return v;
            };
            const double n = Scalar(f, "n");
            const double g = std::pow(std::max(quadratic("S_T"), 0.0), n);
            const DVec3 scale = Vector(f, "spec_scale");
            const DVec3 expect(quadratic("Ir_T") + scale.x * g, quadratic("Ig_T") + scale.y * g,
                               quadratic("Ib_T") + scale.z * g);
            const double table = n == std::floor(n) ? 0.0 : n * (n - 1.0) / (8.0 * PowTable::kSize * PowTable::kSize);
            EXPECT_LT(MaxDiff(AsVec(e.result), expect), 2e-5 + table * scale.x) << "(" << e.x << ", " << e.y << ")";
            const Color exact = phong.framebuffer.color.at(e.x, e.y);
            EXPECT_LT(MaxDiff(AsVec(e.result), DVec3(exact)), double(o.fast_phong_tolerance) + 1e-5)
                << "(" << e.x << ", " << e.y << ")";
            ++pixels;
        }
    }
    EXPECT_GT(clamped, 0u);
    EXPECT_GT(highlight, 0u);
    EXPECT_GT(pixels, 40u);
}

// Each recorded depth test names the depth the pixel held when the test ran: replaying the
// events in order (per pixel they come in drawing order) must give the same z-buffer. Culling is
// off, so back faces are drawn and every covered pixel is tested more than once.
TEST(RasterTrace, RecordedZBufferIsTheDepthBeforeTheTest) {
    Scene scene = BenchSphere(12);
    scene.objects[0].closed = false;
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        for (SpanEval se : {SpanEval::Direct, SpanEval::Incremental}) {
            RenderOptions o;
            o.shading = s;
            o.span_eval = se;
            o.cull_backfaces = false;
            o.width = o.height = 96;
            const Trace t = RenderTrace(scene, o, Selection::Scanline(40));
            std::map<int, double> depth;  // x -> what the z-buffer holds
            size_t tests = 0, retests = 0;
            for (const Event& e : t.events) {
                const Operand* z = e.Find("z");
                const Operand* zbuf = e.Find("zbuffer");
                if (!z || !zbuf || e.y != 40) continue;
                const auto it = depth.find(e.x);
                const double before = it == depth.end() ? 1.0 : it->second;
                retests += it != depth.end();
                EXPECT_EQ(zbuf->value[0], before) << ShadingName(s) << " x " << e.x;
                if (e.note == "z test passed") depth[e.x] = z->value[0];
                ++tests;
            }
            EXPECT_GT(tests, 60u) << ShadingName(s);
            EXPECT_GT(retests, 30u) << ShadingName(s);
        }
    }
}

// Float drift of incremental span evaluation over a 16384-pixel span: I += dI/dx accumulates
// one rounding per pixel. Documented bound: 5e-4 (measured about 1.5e-4 in RESEARCH.md); the
// direct form I0 + i dI/dx stays within 2e-6 of Eq 14-39.
TEST(RasterSpanEval, DriftOver16384PixelSpan) {
    const int W = 16384, H = 2;
    Scene scene = PixelScene(W, H);
    Mesh mesh;
    // One quad across the whole image, intensity 0.05 on the left, 0.95 on the right.
    const Vec3 Nl = testing::NormalForIntensity(0.05f), Nr = testing::NormalForIntensity(0.95f);
    testing::AddPixelPolygon(mesh, W, H, {{0, 0}, {0, 2}, {float(W), 2}, {float(W), 0}}, {Nl, Nl, Nr, Nr});
    scene.objects.push_back(testing::MeshObjectOf(mesh, testing::DiffuseOnly()));
    for (SpanEval se : {SpanEval::Direct, SpanEval::Incremental}) {
        RenderOptions o;
        o.shading = Shading::Gouraud;
        o.span_eval = se;
        RenderResult r;
        Trace t = RenderTrace(scene, o, Selection::Rect(W - 4, 1, W - 1, 1), &r);
        double worst = 0.0;
        size_t pixels = 0;
        for (const Event& e : t.events) {
            if (e.kind != EventKind::Pixel) continue;
            worst = std::max(worst, std::abs(e.result[0] - e.direct[0]));
            ++pixels;
        }
        EXPECT_EQ(pixels, 4u);
        // Also over the whole row against Eq 14-39 evaluated in double.
        double row = 0.0;
        for (int x = 0; x < W; ++x) {
            const double t01 = (x + 0.5) / W;
            const double I0 = Nl.z, I1 = Nr.z;
            row = std::max(row, std::abs(double(r.framebuffer.color.at(x, 1).r) - (I0 + t01 * (I1 - I0))));
        }
        if (se == SpanEval::Direct) {
            EXPECT_LT(worst, 2e-6);
            EXPECT_LT(row, 2e-6);
        } else {
            EXPECT_LT(worst, 5e-4);
            EXPECT_LT(row, 5e-4);
        }
        std::printf("[ drift  ] %s: last pixels %.3g, whole row %.3g\n",
                    se == SpanEval::Direct ? "direct" : "incremental", worst, row);
    }
}

// Trace files: writing then reading gives the same trace (and the same JSON text again).
TEST(TraceJson, RoundTrip) {
    Scene scene = BenchSphere(12);
    RenderOptions o;
    o.shading = Shading::Gouraud;
    o.width = o.height = 96;
    Trace t = RenderTrace(scene, o, Selection::Pixel(48, 40));
    RayTree tree;
    tree.x = 48; tree.y = 40; tree.pixel = Color(0.25f, 0.5f, 1.0f);
    RayNode root;
    root.kind = RayKind::Primary; root.hit = true; root.t = 2.5f; root.note = "ambient + 1 light";
    RayNode shadow;
    shadow.id = 1; shadow.parent = 0; shadow.kind = RayKind::Shadow; shadow.light = 0; shadow.visibility = 0.0f;
    shadow.t = std::numeric_limits<float>::infinity();
    tree.nodes = {root, shadow};
    t.rays.push_back(tree);
    t.selection.polygons = {3, 7};
    const std::string json = TraceToJson(t);
    Trace back = ParseTraceJson(json, "mem.json");
    EXPECT_EQ(TraceToJson(back), json);
    ASSERT_EQ(back.events.size(), t.events.size());
    for (size_t i = 0; i < t.events.size(); ++i) {
        const Event &a = t.events[i], &b = back.events[i];
        EXPECT_EQ(a.kind, b.kind);
        EXPECT_EQ(a.eq, b.eq);
        EXPECT_EQ(a.label, b.label);
        EXPECT_EQ(a.OperandCount(), b.OperandCount());
        for (const Operand& o : a.AllOperands()) {
            const Operand* ob = b.Find(o.name);
            ASSERT_NE(ob, nullptr) << o.name.view();
            EXPECT_EQ(o.value.v, ob->value.v) << o.name.view();
        }
        EXPECT_EQ(a.result.v, b.result.v);  // round-trip precision: exact
        EXPECT_EQ(a.has_direct, b.has_direct);
    }
    ASSERT_EQ(back.rays.size(), 1u);
    EXPECT_TRUE(std::isinf(back.rays[0].nodes[1].t));
    EXPECT_EQ(back.rays[0].nodes[0].note, "ambient + 1 light");
    EXPECT_EQ(back.selection.polygons, (std::vector<int32_t>{3, 7}));
    EXPECT_EQ(back.polygons.size(), t.polygons.size());
}

TEST(TraceJson, RejectsMalformedFiles) {
    Scene scene = BenchSphere(8);
    RenderOptions o;
    o.width = o.height = 32;
    const std::string good = TraceToJson(RenderTrace(scene, o, Selection::Scanline(16)));
    auto rejects = [](const std::string& text, const std::string& expect) {
        try {
            ParseTraceJson(text, "bad.json");
            ADD_FAILURE() << "accepted: " << text.substr(0, 80);
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind("bad.json: ", 0), 0u) << msg;
            EXPECT_NE(msg.find(expect), std::string::npos) << msg;
        }
    };
    rejects("", "not valid JSON");
    rejects("{\"format\": \"shadelab-trace\"", "not valid JSON");
    rejects("[]", "expected an object");
    rejects("{\"format\": \"other\"}", "format");
    auto mutate = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        const size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    rejects(mutate("\"format_version\": 1", "\"format_version\": 9"), "unsupported version");
    rejects(mutate("\"kind\": \"polygon-begin\"", "\"kind\": \"polygon-start\""), "unknown event kind");
    rejects(mutate("\"eq\": \"14-38\"", "\"eq\": \"14-99\""), "unknown equation");
    rejects(mutate("\"width\": 32", "\"width\": \"32\""), "width: expected an integer");
    rejects(mutate("\"y_down\": true", "\"y_down\": 1"), "y_down");
    rejects(mutate("\"events\": [", "\"events\": {\"a\": 1}, \"x\": ["), "events");
    // Operand names are the lecture's short symbols, kept inline (Symbol): a longer one is an
    // error naming the operand, not a truncation.
    rejects(mutate("\"y4\",", "\"y4_and_then_some\","), "longer than 15 characters");
    EXPECT_THROW(ReadTraceJson("/nonexistent/trace.json"), InputError);
}

// A recorded pixel keeps its span's operands once, in the trace (Event::shared); each of them
// is still found by name, they equal the span set-up's, and a copy of the event owns them all,
// so it outlives the trace (ASan would catch a copy that still pointed into it).
TEST(TraceEvent, PixelsShareTheirSpansOperandsAndCopiesOwnThem) {
    Scene scene = BenchSphere(16);
    RenderOptions o;
    o.shading = Shading::Gouraud;
    o.width = o.height = 128;
    std::vector<Event> copies;
    size_t pixels = 0;
    {
        const Trace t = RenderTrace(scene, o, Selection::Scanline(64));
        ASSERT_NE(t.arena, nullptr);
        const Event* span = nullptr;
        for (const Event& e : t.events) {
            if (e.kind == EventKind::SpanSetup) span = &e;
            if (e.kind != EventKind::Pixel) continue;
            ASSERT_NE(span, nullptr);
            ++pixels;
            EXPECT_EQ(e.shared.size(), 7u);  // x4 x5 t0 I4 I5 dIdx I0
            EXPECT_EQ(e.operands.size(), 5u);  // xp i z zbuffer colour
            ASSERT_NE(e.Find("dIdx"), nullptr);
            for (const char* name : {"x4", "x5", "I4", "I5", "I0"}) {
                const Operand* mine = e.Find(name);
                const Operand* its = span->Find(name);
                ASSERT_NE(mine, nullptr) << name;
                ASSERT_NE(its, nullptr) << name;
                EXPECT_EQ(mine->value.v, its->value.v) << name;
            }
            copies.push_back(e);
        }
    }
    ASSERT_GT(pixels, 10u);
    for (const Event& c : copies) {
        EXPECT_TRUE(c.shared.empty());
        ASSERT_EQ(c.operands.size(), 12u);
        EXPECT_EQ(c.operands[0].name, "x4");  // shared first, as AllOperands() lists them
        const Operand* x4 = c.Find("x4");
        const Operand* xp = c.Find("xp");
        ASSERT_TRUE(x4 && xp);
        EXPECT_GE(xp->value[0], x4->value[0]);  // the pixel centre is inside its span
    }
}

TEST(TraceSymbol, ComparesAndConvertsLikeAString) {
    const Symbol s("dIdx");
    EXPECT_EQ(s, "dIdx");
    EXPECT_EQ(s, std::string("dIdx"));
    EXPECT_EQ(s, std::string_view("dIdx"));
    EXPECT_FALSE(s == "dId");
    EXPECT_FALSE(s == "dIdxx");
    EXPECT_EQ(s.size(), 4u);
    EXPECT_EQ(std::string("I4 ") + s + " x", "I4 dIdx x");
    EXPECT_EQ(Symbol("fifteen_chars__").size(), 15u);
    EXPECT_THROW(Symbol("sixteen_chars___"), std::length_error);
    EXPECT_TRUE(Symbol().empty());
    static_assert(std::is_trivially_copyable_v<Operand>, "pixel events copy their span's operands as one block");
}

}  // namespace
}  // namespace shadelab
