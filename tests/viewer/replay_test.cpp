// The viewer's logic without a window: the replay cursor, the equation text and the script
// parser (viewer/app, which includes no GL in these parts).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>

#include "../numeric_line.h"
#include "app/actions.h"
#include "app/equation_text.h"
#include "app/replay.h"
#include "app/script.h"
#include "core/error.h"
#include "render/render.h"
#include "scene/scene_loader.h"

using namespace shadelab;
using namespace shadelab::app;

namespace {

Event Ev(EventKind kind, int32_t polygon, int x = -1, int y = -1) {
    Event e;
    e.kind = kind;
    e.polygon = polygon;
    e.x = x;
    e.y = y;
    return e;
}

// Two polygons on scanline 5: begin, edge, span, two pixels, end; then the second with one pixel.
Trace TwoPolygons() {
    Trace t;
    t.width = 8;
    t.height = 8;
    t.selection = Selection::Scanline(5);
    t.events = {Ev(EventKind::PolygonBegin, 0),     Ev(EventKind::EdgeStep, 0, -1, 5),
                Ev(EventKind::SpanSetup, 0, 1, 5),  Ev(EventKind::Pixel, 0, 1, 5),
                Ev(EventKind::Pixel, 0, 2, 5),      Ev(EventKind::PolygonEnd, 0),
                Ev(EventKind::PolygonBegin, 1),     Ev(EventKind::SpanSetup, 1, 2, 5),
                Ev(EventKind::Pixel, 1, 2, 5),      Ev(EventKind::PolygonEnd, 1)};
    t.events[1].edge = 0;
    t.events[1].label = "x4";
    t.events[1].result = 1.25;
    t.events[8].note = "z test failed";
    return t;
}

}  // namespace

TEST(Replay, StepsByUnitForwardAndBack) {
    const Trace t = TwoPolygons();
    Replay r;
    r.Reset(&t);
    EXPECT_EQ(r.cursor(), 0);
    EXPECT_TRUE(r.Step(StepUnit::Pixel, 1));
    EXPECT_EQ(r.cursor(), 3);  // the first Pixel event
    EXPECT_TRUE(r.Step(StepUnit::Pixel, 2));
    EXPECT_EQ(r.cursor(), 8);  // pixels at 3, 4, 8
    EXPECT_TRUE(r.Step(StepUnit::Polygon, -1));
    EXPECT_EQ(r.cursor(), 6);
    EXPECT_TRUE(r.Step(StepUnit::Span, -1));
    EXPECT_EQ(r.cursor(), 2);
    EXPECT_FALSE(r.Step(StepUnit::Polygon, 5));  // runs out: stops at the last event
    EXPECT_EQ(r.cursor(), 9);
    EXPECT_TRUE(r.AtEnd());
    r.Seek(-4);
    EXPECT_EQ(r.cursor(), 0);
}

// Fast Phong in direct mode records one FastPhongStep per pixel, carrying its colour and depth:
// those are the pixels to step by and to find. In incremental mode a Pixel event follows each
// step, and the step (no colour) is not a pixel of its own.
TEST(Replay, FastPhongStepsArePixelsInDirectMode) {
    Trace t;
    t.width = 8;
    t.height = 8;
    t.selection = Selection::Scanline(5);
    Event direct[2] = {Ev(EventKind::FastPhongStep, 0, 3, 5), Ev(EventKind::FastPhongStep, 0, 4, 5)};
    for (Event& e : direct) e.operands = {{"f", Vec3(0.5f)}, {"colour", Vec3(0.5f)}};
    Event incremental = Ev(EventKind::FastPhongStep, 0, 5, 5);
    incremental.operands = {{"f", Vec3(0.5f)}, {"delta", Vec3(0.0f)}};
    t.events = {Ev(EventKind::PolygonBegin, 0), Ev(EventKind::SpanSetup, 0, 3, 5), direct[0], direct[1],
                incremental, Ev(EventKind::Pixel, 0, 5, 5), Ev(EventKind::PolygonEnd, 0)};
    Replay r;
    r.Reset(&t);
    EXPECT_TRUE(r.Step(StepUnit::Pixel, 1));
    EXPECT_EQ(r.cursor(), 2);
    EXPECT_TRUE(r.Step(StepUnit::Pixel, 1));
    EXPECT_EQ(r.cursor(), 3);
    EXPECT_TRUE(r.Step(StepUnit::Pixel, 1));
    EXPECT_EQ(r.cursor(), 5);  // the incremental step at 4 is passed over: its Pixel event counts
    EXPECT_EQ(r.FindPixel(4, 5), 3);
    EXPECT_EQ(r.FindPixel(5, 5), 5);
    EXPECT_TRUE(IsPixelEvent(t.events[2]));
    EXPECT_FALSE(IsPixelEvent(t.events[4]));
}

TEST(Replay, DerivedStateAtTheCursor) {
    const Trace t = TwoPolygons();
    Replay r;
    r.Reset(&t);
    r.Seek(4);
    EXPECT_EQ(r.CurrentPolygon(), 0);
    ASSERT_NE(r.CurrentSpan(), nullptr);
    EXPECT_EQ(r.CurrentSpan(), &t.events[2]);
    const auto edges = r.ActiveEdges();
    ASSERT_EQ(edges.size(), 1u);
    EXPECT_EQ(edges[0].x_step, &t.events[1]);  // label x4: the x of the edge
    // Columns 1 and 2 replayed; the second polygon's pixel at 2 failed its depth test, so the
    // first polygon's stays the one shown there.
    r.Seek(9);
    EXPECT_EQ(r.ReplayedRow()[1], &t.events[3]);
    EXPECT_EQ(r.ReplayedRow()[2], &t.events[4]);
    EXPECT_EQ(r.ReplayedRow()[0], nullptr);
    EXPECT_EQ(r.FindPixel(2, 5), 4);
}

// I4 = (y4 - y2)/(y1 - y2) I1 + (y1 - y4)/(y1 - y2) I2 with y4 = 2.5, y1 = 0, y2 = 10, I1 = 0.2,
// I2 = 0.6: (-7.5/-10) 0.2 + (-2.5/-10) 0.6 = 0.15 + 0.15 = 0.3
Event Eq1438Step() {
    Event e;
    e.kind = EventKind::EdgeStep;
    e.eq = Eq::Eq14_38;
    e.label = "I4";
    e.operands = {{"y4", 2.5}, {"y1", 0.0}, {"y2", 10.0}, {"I1", 0.2}, {"I2", 0.6}};
    e.result = 0.3;
    return e;
}

TEST(EquationText, Eq1438WithTheStepsNumbers) {
    const EquationText t = FormatEquation(Eq1438Step());
    EXPECT_TRUE(t.templated);
    EXPECT_EQ(t.symbolic, "I4 = (y4 − y2)/(y1 − y2)·I1 + (y1 − y4)/(y1 − y2)·I2");
    EXPECT_EQ(t.numeric, "= (2.5 − 10)/(0 − 10)·0.2 + (0 − 2.5)/(0 − 10)·0.6");
    EXPECT_EQ(t.result, "I4 = 0.3");
    EXPECT_EQ(AsciiFallback(t.symbolic), "I4 = (y4 - y2)/(y1 - y2)*I1 + (y1 - y4)/(y1 - y2)*I2");
}

// The equation panel's "copy LaTeX": the lecture's symbols as LaTeX math, written out by hand.
TEST(EquationText, LatexForSlides) {
    EXPECT_EQ(ToLatex("I4 = (y4 − y2)/(y1 − y2)·I1 + (y1 − y4)/(y1 − y2)·I2"),
              "I_{4} = (y_{4} - y_{2})/(y_{1} - y_{2}) \\cdot I_{1} + (y_{1} - y_{4})/(y_{1} - y_{2}) \\cdot I_{2}");
    EXPECT_EQ(ToLatex("Ip = I_prev + dIdx"), "I_{p} = I_{\\mathrm{prev}} + \\frac{dI}{dx}");
    EXPECT_EQ(ToLatex("= (2.5 − 10)/(0 − 10)·0.2 + 1.5e-07"), "= (2.5 - 10)/(0 - 10) \\cdot 0.2 + 1.5e-07");
    EXPECT_EQ(ToLatex("D = (a·x) / √(d·x² + i)"), "D = (a \\cdot x) / \\sqrt{d \\cdot x^{2} + i}");
    EXPECT_EQ(ToLatex("I = f + s·max(spec_base, 0)ⁿ"), "I = f + s \\cdot \\max (\\mathrm{spec}_{\\mathrm{base}}, 0)^{n}");
    EXPECT_EQ(ToLatex("I = k_a·I_a + I_l·(k_d·N·L)"),
              "I = k_{a} \\cdot I_{a} + I_{l} \\cdot (k_{d} \\cdot N \\cdot L)");
    EXPECT_EQ(ToLatex("z < z-buffer: 0.5 < 1"), "z < \\text{z-buffer}: 0.5 < 1");
    EXPECT_EQ(ToLatex("pixels 3 … 9: the centres"), "\\text{pixels }3 \\dots  9: \\text{the }\\text{centres}");
}

// What the copy buttons put on the clipboard: title, symbols, numbers and result; no result
// while classroom mode hides it.
TEST(EquationText, ClipboardTextAndLatex) {
    const Event e = Eq1438Step();
    const std::string title = FormatEquation(e).title;
    EXPECT_EQ(ClipboardText(FormatEquation(e), true, false), title + "\n" +
                                                    "I4 = (y4 − y2)/(y1 − y2)·I1 + (y1 − y4)/(y1 − y2)·I2\n"
                                                    "  = (2.5 − 10)/(0 − 10)·0.2 + (0 − 2.5)/(0 − 10)·0.6\n"
                                                    "  = 0.3\n");
    EXPECT_EQ(ClipboardText(FormatEquation(e), false, true),
              "% " + title + "\n" +
                  "\\[ I_{4} = (y_{4} - y_{2})/(y_{1} - y_{2}) \\cdot I_{1} + (y_{1} - y_{4})/(y_{1} - y_{2}) \\cdot I_{2} \\]\n"
                  "\\[ = (2.5 - 10)/(0 - 10) \\cdot 0.2 + (0 - 2.5)/(0 - 10) \\cdot 0.6 \\]\n");
}

TEST(EquationText, MissingOperandFallsBackToTheOperandList) {
    Event e;
    e.eq = Eq::Eq14_39;
    e.label = "Ip";
    e.operands = {{"q", 1.0}};
    const EquationText t = FormatEquation(e);
    EXPECT_FALSE(t.templated);
    EXPECT_EQ(t.symbolic, "Ip = 14-39(q)");
}

// A fast-Phong pixel with a term per pixel shows it beside the quadratic; without one, in direct
// mode the span's polynomial in the pixel index, in incremental mode the value the forward
// differences reached (f) and the two additions that take it to the next pixel.
TEST(EquationText, FastPhongStepShowsItsTermPerPixel) {
    Event e;
    e.kind = EventKind::FastPhongStep;
    e.eq = Eq::Eq14_48;
    e.label = "I";
    e.operands = {{"f", Vec3(0.25f)}, {"delta", Vec3(0.5f)}, {"2T5", Vec3(0.0f)}, {"spec_base", 0.5}, {"spec", 0.125}};
    e.result = Vec3(0.3f);
    EquationText t = FormatEquation(e);
    EXPECT_TRUE(t.templated);
    EXPECT_EQ(t.symbolic, "I = f + s·max(spec_base, 0)ⁿ = f + s·spec");
    EXPECT_EQ(t.numeric, "= 0.25 + s·0.125");
    e.operands = {{"f", Vec3(0.25f)}, {"delta", Vec3(0.5f)}, {"2T5", Vec3(0.0f)}};
    t = FormatEquation(e);
    EXPECT_EQ(t.symbolic, "I = f;  then f += delta, Δ += 2T5");
    EXPECT_EQ(t.numeric, "= 0.25;  then f += 0.5, Δ += 0");
    // Direct mode: f = a + i (b + i c), here 0.25 = 0.1 + 3 (0.02 + 3 * (-0.0033...)) read off the
    // operands as the rasterizer records them (the span's constants shared, the pixel's own).
    e.operands = {{"i", 3.0}, {"f", Vec3(0.25f)}, {"delta", Vec3(0.5f)}, {"a", Vec3(0.1f)}, {"b", Vec3(0.02f)},
                  {"c", Vec3(-0.005f)}, {"2T5", Vec3(-0.01f)}};
    t = FormatEquation(e);
    EXPECT_EQ(t.symbolic, "I = a + i·(b + i·c)");
    EXPECT_EQ(t.numeric, "= 0.1 + 3·(0.02 + 3·-0.005)");
}

// In a real fast-Phong trace every direct-mode step reads as the polynomial it evaluated, and the
// numbers in the text give its value: a + i (b + i c) = the recorded f, in float, per channel.
TEST(EquationText, FastPhongDirectStepsReadAsTheirPolynomial) {
    const Scene scene = BenchSphere(16);
    RenderOptions o;
    o.shading = Shading::FastPhong;
    o.width = o.height = 400;
    const Trace t = RenderTrace(scene, o, Selection::Scanline(200));
    int steps = 0;
    for (const Event& e : t.events) {
        if (e.kind != EventKind::FastPhongStep || e.Find("spec")) continue;
        const EquationText text = FormatEquation(e);
        EXPECT_EQ(text.symbolic, "I = a + i·(b + i·c)");
        const float i = float(e.Find("i")->value[0]);
        for (int k = 0; k < 3; ++k) {
            const float a = float(e.Find("a")->value[k]), b = float(e.Find("b")->value[k]), c = float(e.Find("c")->value[k]);
            EXPECT_EQ(a + i * (b + i * c), float(e.result[k])) << "(" << e.x << ", " << e.y << ")";
        }
        ++steps;
    }
    EXPECT_GT(steps, 50);
}

// Incremental spans: a recorded edge value past the band's first scanline, and a pixel past the
// span's first, read as the addition the rasterizer made (Eq 14-41), from a real trace.
TEST(EquationText, IncrementalStepsShowTheAdditionTheyMade) {
    const Scene scene = BenchSphere(12);
    for (Shading shading : {Shading::Gouraud, Shading::Phong}) {
        RenderOptions o;
        o.shading = shading;
        o.span_eval = SpanEval::Incremental;
        o.width = o.height = 160;
        const Trace t = RenderTrace(scene, o, Selection::Scanline(85));  // (not a band's first row)
        const bool g = shading == Shading::Gouraud;
        std::set<std::string> texts;
        for (const Event& e : t.events) {
            if (e.eq != Eq::Eq14_41 || (e.kind != EventKind::Pixel && e.kind != EventKind::EdgeStep)) continue;
            const EquationText text = FormatEquation(e);
            EXPECT_TRUE(text.templated) << e.label;
            texts.insert(text.symbolic);
            // "= a + b" with the previous value and the increment.
            const Operand* prev = e.Find(e.label.substr(0, 1) + "_prev");
            ASSERT_NE(prev, nullptr) << e.label;
            EXPECT_EQ(text.numeric.rfind("= " + FormatValueCompact(prev->value) + " + ", 0), 0u) << text.numeric;
        }
        if (g) {
            EXPECT_EQ(texts, (std::set<std::string>{"I4 = I_prev + dIdy", "I5 = I_prev + dIdy", "Ip = I_prev + dIdx"}));
        } else {
            EXPECT_EQ(texts, (std::set<std::string>{"N4 = N_prev + dNdy", "N5 = N_prev + dNdy", "P4 = P_prev + dPdy",
                                                    "P5 = P_prev + dPdy", "Np = N_prev + dNdx"}));
        }
    }
}

TEST(EquationText, NumbersAreShortAndStable) {
    EXPECT_EQ(FormatNumber(0.41250000001), "0.4125");
    EXPECT_EQ(FormatNumber(-3.5), "-3.5");
    EXPECT_EQ(FormatNumber(0.0), "0");
    EXPECT_EQ(FormatValueCompact(Value(Vec3(0.5f))), "0.5");
    EXPECT_EQ(FormatValue(Value(Vec3(0.5f, 0.25f, 1.0f))), "(0.5, 0.25, 1)");
}

TEST(Script, ParsesActionsAndRejectsBadLinesWithTheirNumber) {
    const Script s = ParseScript("# a comment\nopen bench-sphere\n\npick 3 4  # the pixel\nstep pixel -2\n", "s.txt");
    ASSERT_EQ(s.actions.size(), 3u);
    EXPECT_EQ(s.actions[1].verb, "pick");
    EXPECT_EQ(s.actions[1].line, 4);
    EXPECT_EQ(s.actions[1].args, (std::vector<std::string>{"3", "4"}));
    try {
        ParseScript("open x\nfly away\n", "s.txt");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "s.txt:2: unknown action 'fly'");
    }
    EXPECT_THROW(ParseScript("pick 1\n", "s.txt"), InputError);
}

// The side tabs' words (the script's `set tab`, a lesson step's "tab") name each tab both ways,
// and a wrong one is a one-line error naming it.
TEST(Script, TabWordsRoundTripAndABadOneIsNamed) {
    for (SideTab t : {SideTab::EdgeTable, SideTab::PixelMethods, SideTab::RayPath, SideTab::Error, SideTab::Classroom})
        EXPECT_EQ(SideTabFromName(SideTabName(t)), t) << SideTabName(t);
    EXPECT_FALSE(SideTabFromName("").has_value());
    AppState s;
    SetParam(s, "tab", {"rays"});
    EXPECT_EQ(s.tab, SideTab::RayPath);
    try {
        SetParam(s, "tab", {"nope"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "set tab: unknown tab 'nope' (edges, pixel, rays, error, classroom)");
    }
    EXPECT_EQ(s.tab, SideTab::RayPath) << "a bad word changes nothing";
}

// What the ray view frames: the picked pixel's rays by default, the scene when asked; a wrong
// word is named and changes nothing.
TEST(Script, RayFrameWords) {
    AppState s;
    EXPECT_TRUE(s.orbit.frame_rays);
    SetParam(s, "ray-frame", {"scene"});
    EXPECT_FALSE(s.orbit.frame_rays);
    try {
        SetParam(s, "ray-frame", {"pixel"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "set ray-frame: unknown frame 'pixel' (rays, scene)");
    }
    EXPECT_FALSE(s.orbit.frame_rays) << "a bad word changes nothing";
    SetParam(s, "ray-frame", {"rays"});
    EXPECT_TRUE(s.orbit.frame_rays);
}

// The equation panel's promise: each equation written out with the step's numbers, and those
// numbers give the step's result. Every event of real traces (four scanline shadings, direct and
// incremental spans, screen-space and perspective-correct, two scenes) whose numeric line is
// plain arithmetic is evaluated here and compared with the recorded result (the numbers are
// printed to five significant digits: within 2e-4 relative, or 2e-5 near zero).
TEST(EquationText, EveryNumericLineEvaluatesToItsResult) {
    std::map<std::string, int> evaluated;  // per equation
    int mismatched = 0;
    for (const char* scene_name : {"bench-sphere", "gouraud-demo"}) {
        SceneOptions so;
        so.slices = 12;
        const Scene scene = LoadScene(scene_name, so);
        for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong})
            for (SpanEval se : {SpanEval::Direct, SpanEval::Incremental})
                for (Interpolation in : {Interpolation::Screen, Interpolation::Perspective}) {
                    if (s == Shading::FastPhong && in == Interpolation::Perspective) continue;
                    RenderOptions o;
                    o.shading = s;
                    o.span_eval = se;
                    o.interpolation = in;
                    o.width = o.height = 240;
                    const Trace t = RenderTrace(scene, o, Selection::Scanline(121));
                    for (const Event& e : t.events) {
                        const EquationText text = FormatEquation(e);
                        if (!text.templated || text.numeric.empty()) continue;
                        const std::optional<shadelab::testing::Span3> v = shadelab::testing::NumericLine(text.numeric).Evaluate();
                        if (!v) continue;
                        ++evaluated[std::string(EqName(e.eq)) + " " + e.label.substr(0, 1)];
                        for (int k = 0; k < e.result.dim; ++k) {
                            const double want = e.result[k];
                            const double slack = 1e-9 * std::max(1.0, std::abs(want));
                            if (!v->Contains(k, want, slack) && ++mismatched <= 10)
                                ADD_FAILURE() << scene_name << " " << ShadingName(s) << ": " << text.symbolic << "  "
                                              << text.numeric << "  gives [" << v->lo[k] << ", " << v->hi[k]
                                              << "], recorded " << want << " (channel " << k << ")";
                        }
                    }
                }
    }
    EXPECT_EQ(mismatched, 0);
    std::string seen;
    for (const auto& [eq, n] : evaluated) seen += eq + ": " + std::to_string(n) + "; ";
    // The interpolations themselves must be among those checked.
    for (const char* eq : {"14-38 I", "14-39 I", "14-39 N", "14-41 I", "14-48 I"})
        EXPECT_GT(evaluated[eq], 0) << eq << " never evaluated; evaluated: " << seen;
}
