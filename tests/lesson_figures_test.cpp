// Lesson figures: numbers in the diagrams come from the trace, the lecture's sphere figures
// behave as the illumination model says, the Mach-band profile is piecewise linear where
// Gouraud's theory says, and exports are byte-identical from run to run.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "numeric_line.h"
#include "export.h"
#include "figures.h"
#include "lesson.h"
#include "render/render.h"
#include "scene/scene_loader.h"
#include "svg.h"

namespace shadelab::lessons {
namespace {

const FigureSpec& Figure(const Lesson& l, const std::string& name) {
    for (const FigureSpec& f : l.figures)
        if (f.name == name) return f;
    throw std::runtime_error("no figure " + name + " in " + l.path);
}

double ValueOf(const FigureResult& r, const std::string& key) {
    for (const auto& [k, v] : r.values)
        if (k == key) return v;
    ADD_FAILURE() << "figure has no value " << key;
    return std::nan("");
}

// A lesson figure built at the tests' quick size, and the values it records by name.
std::map<std::string, double> QuickFigureValues(const std::string& lesson, const std::string& figure) {
    const Lesson l = LoadLesson(lesson);
    FigureOptions o;
    o.quick = true;
    const FigureResult fig = BuildFigure(l, Figure(l, figure), o);
    return {fig.values.begin(), fig.values.end()};
}

double MeanOf(const Image& img) {
    double s = 0.0;
    for (const Color& c : img.pixels) s += (double(c.x) + c.y + c.z) / 3.0;
    return s / double(img.pixels.size());
}

const Event* Find(const Trace& t, EventKind kind, const std::string& label, int y) {
    for (const Event& e : t.events)
        if (e.kind == kind && e.label == label && e.y == y) return &e;
    return nullptr;
}

// Fig 14-45: I1..I5, Ip, x4, x5 in the diagram are the trace's own numbers, and the printed
// equations hold with the printed operands.
TEST(LessonFigures, ScanlineDiagramShowsTheTracesValues) {
    Lesson l = LoadLesson("03-gouraud");
    const FigureSpec& spec = Figure(l, "scanline-interpolation");
    FigureOptions o;
    o.quick = true;
    FigureResult fig = BuildFigure(l, spec, o);

    // The same render traced independently of the figure code.
    int W = int(std::lround(spec.width * 0.5)), H = int(std::lround(spec.height * 0.5));
    int y = int(std::floor(*spec.scanline * 0.5));
    PanelSetup ps = SetupPanel(spec, spec.set, W, H);
    Trace t = RenderTrace(ps.scene, ps.options, Selection::Scanline(y));
    const Event* i4 = Find(t, EventKind::EdgeStep, "I4", y);
    const Event* i5 = Find(t, EventKind::EdgeStep, "I5", y);
    const Event* x4 = Find(t, EventKind::EdgeStep, "x4", y);
    const Event* x5 = Find(t, EventKind::EdgeStep, "x5", y);
    ASSERT_TRUE(i4 && i5 && x4 && x5);
    EXPECT_EQ(ValueOf(fig, "I4"), i4->result[0]);  // grey material: one number per intensity
    EXPECT_EQ(ValueOf(fig, "I5"), i5->result[0]);
    EXPECT_EQ(ValueOf(fig, "x4"), x4->result[0]);
    EXPECT_EQ(ValueOf(fig, "x5"), x5->result[0]);
    EXPECT_EQ(ValueOf(fig, "y4"), i4->Find("y4")->value[0]);
    int px = int(ValueOf(fig, "pixel_x"));
    const Event* pe = nullptr;
    for (const Event& e : t.events)
        if (e.kind == EventKind::Pixel && e.y == y && e.x == px) pe = &e;
    ASSERT_TRUE(pe);
    EXPECT_EQ(ValueOf(fig, "Ip"), pe->result[0]);

    // The SVG prints them with 4 decimals.
    std::string svg = ToSvg(fig.drawing, fig.title);
    for (const char* k : {"I1", "I2", "I3", "I4", "I5", "Ip"})
        EXPECT_NE(svg.find(std::string(k) + " = " + FormatNumber(ValueOf(fig, k), 4)), std::string::npos) << k;

    // [Eq 14-38] with the diagram's labels: I4 = (y4 - y2)/(y1 - y2) I1 + (y1 - y4)/(y1 - y2) I2.
    double y1 = ValueOf(fig, "y1"), y2 = ValueOf(fig, "y2"), y3 = ValueOf(fig, "y3"), y4 = ValueOf(fig, "y4");
    double I1 = ValueOf(fig, "I1"), I2 = ValueOf(fig, "I2"), I3 = ValueOf(fig, "I3");
    EXPECT_NEAR((y4 - y2) / (y1 - y2) * I1 + (y1 - y4) / (y1 - y2) * I2, ValueOf(fig, "I4"), 1e-5);
    EXPECT_NEAR((y4 - y3) / (y2 - y3) * I2 + (y2 - y4) / (y2 - y3) * I3, ValueOf(fig, "I5"), 1e-5);
    // [Eq 14-39] Ip = (x5 - xp)/(x5 - x4) I4 + (xp - x4)/(x5 - x4) I5.
    double xa = ValueOf(fig, "x4"), xb = ValueOf(fig, "x5"), xp = ValueOf(fig, "xp");
    EXPECT_NEAR((xb - xp) / (xb - xa) * ValueOf(fig, "I4") + (xp - xa) / (xb - xa) * ValueOf(fig, "I5"),
                ValueOf(fig, "Ip"), 1e-5);
}

// Fig 14-46: I' is the rasterizer's own incremental step, I + dI/dy added in float (the figure
// renders incremental spans), and "incremental - direct" is that value against Eq 14-40.
TEST(LessonFigures, IncrementalStepIsTheRasterizersAddition) {
    Lesson l = LoadLesson("03-gouraud");
    const FigureSpec& spec = Figure(l, "incremental-step");
    for (bool quick : {true, false}) {
        FigureOptions o;
        o.quick = quick;
        FigureResult fig = BuildFigure(l, spec, o);
        // (A grey material gives one number per value, a coloured one .r, .g and .b.)
        bool grey = false;
        for (const auto& kv : fig.values) grey = grey || kv.first == "I";
        for (const char* c : grey ? std::vector<const char*>{""} : std::vector<const char*>{".r", ".g", ".b"}) {
            auto v = [&](const std::string& k) { return ValueOf(fig, k + c); };
            EXPECT_EQ(float(v("I_next")), float(v("I")) + float(v("dIdy"))) << c << (quick ? " quick" : "");
            EXPECT_NE(v("I_next"), v("I_next_direct")) << "the float step and the textbook formula in double";
            EXPECT_NEAR(v("I_next"), v("I_next_direct"), 1e-6);
        }
        const std::string svg = ToSvg(fig.drawing, fig.title);
        EXPECT_NE(svg.find("rasterizer made it"), std::string::npos) << (quick ? "quick" : "full");
    }
}

// Every equation a lesson figure prints with its numbers ("= (300.5 − 73.65)/(416.9 − 73.65) ×
// 0.1779 + … = 0.3696") adds up at the digits it prints: each side evaluated in interval
// arithmetic (tests/numeric_line.h), the two must meet. All figures of all lessons, quick size.
TEST(LessonFigures, EveryPrintedEquationAddsUp) {
    int evaluated = 0;
    for (const char* name : {"01-illumination", "02-flat-shading", "03-gouraud", "04-phong", "05-fast-phong",
                             "06-ray-tracing", "07-speed-vs-error"}) {
        const Lesson l = LoadLesson(name);
        FigureOptions o;
        o.quick = true;
        for (const FigureSpec& spec : l.figures) {
            const FigureResult fig = BuildFigure(l, spec, o);
            // The printed lines, a wrapped line's continuations (indented) joined to it.
            std::vector<std::string> lines;
            for (const Primitive& p : fig.drawing.primitives()) {
                if (p.kind != Primitive::Kind::Text || p.text.empty()) continue;
                const size_t indent = p.text.find_first_not_of(' ');
                if (!lines.empty() && indent >= 4 && indent != std::string::npos)
                    lines.back() += " " + p.text.substr(indent);
                else
                    lines.push_back(p.text);
            }
            for (const std::string& line : lines) {
                const auto sides = shadelab::testing::NumericLine(line).Sides();
                if (!sides) continue;
                ++evaluated;
                for (int k = 0; k < 3; ++k)
                    EXPECT_TRUE(sides->first.Meets(sides->second, k))
                        << name << " " << spec.name << ": \"" << line << "\" gives [" << sides->first.lo[k] << ", "
                        << sides->first.hi[k] << "] (channel " << k << ")";
            }
        }
    }
    EXPECT_GE(evaluated, 4);  // at least Fig 14-45's three equations and Fig 14-46's step
}

// The lecture's kd figure: ka = 0, so kd = 0 is black and brightness rises with kd.
TEST(LessonFigures, KdRowBrightnessRisesWithKd) {
    Lesson l = LoadLesson("01-illumination");
    FigureOptions o;
    o.quick = true;
    FigureResult fig = BuildFigure(l, Figure(l, "kd-row"), o);
    ASSERT_EQ(fig.panels.size(), 6u);
    EXPECT_EQ(MeanOf(fig.panels[0]), 0.0);  // kd = 0 and ka = 0, ks = 0: nothing reflected
    for (size_t i = 1; i < fig.panels.size(); ++i)
        EXPECT_GT(MeanOf(fig.panels[i]), MeanOf(fig.panels[i - 1]) + 1e-3) << "kd column " << i;
    // Diffuse only: the mean scales linearly with kd (I = kd Il max(N.L, 0)), 0.2 -> 1.0 is x5.
    EXPECT_NEAR(MeanOf(fig.panels[5]) / MeanOf(fig.panels[1]), 5.0, 0.05);
}

// The ka x kd grid: brighter down the rows (ka) and along the columns (kd).
TEST(LessonFigures, KaKdGridIsMonotonicBothWays) {
    Lesson l = LoadLesson("01-illumination");
    const FigureSpec& spec = Figure(l, "ka-kd-grid");
    FigureOptions o;
    o.quick = true;
    FigureResult fig = BuildFigure(l, spec, o);
    size_t rows = spec.rows->values.size(), cols = spec.cols->values.size();
    ASSERT_EQ(fig.panels.size(), rows * cols);
    for (size_t r = 0; r < rows; ++r)
        for (size_t c = 0; c < cols; ++c) {
            double m = ValueOf(fig, "panel[" + std::to_string(r) + "][" + std::to_string(c) + "].mean");
            if (c > 0) {
                EXPECT_GT(m, ValueOf(fig, "panel[" + std::to_string(r) + "][" + std::to_string(c - 1) + "].mean"))
                    << r << "," << c;
            }
            if (r > 0) {
                EXPECT_GT(m, ValueOf(fig, "panel[" + std::to_string(r - 1) + "][" + std::to_string(c) + "].mean"))
                    << r << "," << c;
            }
        }
}

// Mach bands: along the scanline, Gouraud's intensity is linear inside each polygon (Eq 14-39)
// and its slope jumps at the polygon edges.
TEST(LessonFigures, MachBandProfileIsPiecewiseLinear) {
    Lesson l = LoadLesson("03-gouraud");
    const FigureSpec& spec = Figure(l, "mach-profile");
    FigureOptions o;
    o.quick = true;
    FigureResult fig = BuildFigure(l, spec, o);
    std::map<int, double> I;
    std::vector<int> edges;
    for (const auto& [k, v] : fig.values) {
        if (k.rfind("gouraud.I[", 0) == 0) I[std::stoi(k.substr(10))] = v;
        if (k == "edge_crossing_x") edges.push_back(int(v));
    }
    ASSERT_GT(I.size(), 40u);
    ASSERT_GE(edges.size(), 2u) << "the coarse cylinder should show several polygons along the scanline";
    auto near_edge = [&](int x) {
        for (int e : edges)
            if (x >= e - 1 && x <= e + 1) return true;
        return false;
    };
    int kinks = 0;
    for (auto it = std::next(I.begin()); std::next(it) != I.end(); ++it) {
        int x = it->first;
        if (!I.count(x - 1) || !I.count(x + 1)) continue;
        double second = I[x + 1] - 2.0 * I[x] + I[x - 1];
        if (x == I.begin()->first + 1 || x == std::prev(I.end())->first - 1) continue;  // silhouette pixels
        if (near_edge(x)) {
            kinks += std::fabs(second) > 1e-4;
        } else {
            EXPECT_NEAR(second, 0.0, 2e-6) << "not linear inside a polygon at x = " << x;
        }
    }
    EXPECT_GE(kinks, 2) << "the slope should jump at the polygon edges";
}

// Fast Phong's table: each row follows from the one above by two additions (Eq 14-48 by forward
// differences), and the values stay close to exact Phong.
TEST(LessonFigures, ForwardDifferenceTableAddsUp) {
    std::map<std::string, double> v = QuickFigureValues("05-fast-phong", "forward-differences");
    int rows = 0;
    while (v.count("step[" + std::to_string(rows) + "].f")) ++rows;
    ASSERT_GE(rows, 3);
    for (int r = 0; r + 1 < rows; ++r) {
        std::string a = "step[" + std::to_string(r) + "].", b = "step[" + std::to_string(r + 1) + "].";
        EXPECT_EQ(v[b + "x"], v[a + "x"] + 1.0);
        // float32 accumulation in the rasterizer: agree to a few ULP of values near 0.1 .. 1
        EXPECT_NEAR(v[b + "f"], v[a + "f"] + v[a + "delta"], 1e-6) << "row " << r;
        EXPECT_NEAR(v[b + "delta"], v[a + "delta"] + v[a + "2T5"], 1e-7) << "row " << r;
    }
    for (int r = 0; r < rows; ++r) EXPECT_NEAR(v["step[" + std::to_string(r) + "].f"], v["step[" + std::to_string(r) + "].exact"], 0.05);
}

// Lesson 06's ray tree prints Whitted's split at the primary hit (the glass ball: k_r 0.1 and
// k_t 0.9, its material's), and the three parts add up to the pixel it names.
TEST(LessonFigures, RayTreeGivesWhittedsSplit) {
    std::map<std::string, double> v = QuickFigureValues("06-ray-tracing", "ray-tree");
    ASSERT_TRUE(v.count("k_t")) << "no Whitted split in the figure";
    EXPECT_NEAR(v["k_r"], 0.1, 1e-6);
    EXPECT_NEAR(v["k_t"], 0.9, 1e-6);
    for (const char* c : {".r", ".g", ".b"}) {
        const std::string ch(c);
        const double sum = v["whitted_local" + ch] + v["whitted_reflected" + ch] + v["whitted_refracted" + ch];
        EXPECT_NEAR(sum, v["pixel" + ch], 2e-6) << ch;
        EXPECT_GT(v["whitted_refracted" + ch], v["whitted_reflected" + ch]) << "the glass passes more than it reflects";
    }
}

// Lesson 06's ray diagrams explain the pixel its steps show: the same pixel of the same render
// (480 x 360, the steps' size, in the figures' `frame`), whatever their own layout's size. Both
// give that pixel's value, and it is the ray tracer's value there (rendered here on its own).
TEST(LessonFigures, RayDiagramsShowTheStepsPixel) {
    const Lesson l = LoadLesson("06-ray-tracing");
    const LessonStep* step = nullptr;
    for (const LessonStep& s : l.steps)
        if (s.title == "The ray tree") step = &s;
    ASSERT_NE(step, nullptr);
    ASSERT_TRUE(step->pixel);
    std::map<std::string, double> paths = QuickFigureValues("06-ray-tracing", "ray-paths");
    std::map<std::string, double> tree = QuickFigureValues("06-ray-tracing", "ray-tree");
    // The quick figures are half size: the step's pixel and size halved.
    const FigureSpec& spec = Figure(l, "ray-tree");
    ASSERT_TRUE(spec.frame);
    EXPECT_EQ((*spec.frame)[0], step->width);
    EXPECT_EQ((*spec.frame)[1], step->height);
    EXPECT_EQ((*spec.pixel)[0], (*step->pixel)[0]);
    EXPECT_EQ((*spec.pixel)[1], (*step->pixel)[1]);
    Scene scene = LoadScene(spec.scene, spec.scene_options);
    RenderOptions o;
    o.shading = Shading::Raytrace;
    o.width = step->width / 2;
    o.height = step->height / 2;
    o = ResolveOptions(scene, o, spec.scene);
    const RenderResult r = Render(scene, o);
    const Color& c = r.framebuffer.color.at((*step->pixel)[0] / 2, (*step->pixel)[1] / 2);
    const char* ch[3] = {"pixel.r", "pixel.g", "pixel.b"};
    for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(paths.count(ch[k]) && tree.count(ch[k])) << ch[k];
        EXPECT_EQ(paths[ch[k]], tree[ch[k]]) << ch[k];
        EXPECT_NEAR(tree[ch[k]], double(c[k]), 1e-6) << ch[k];
    }
}

// Lesson 07's frame-phases bars carry the bench file's own medians, and a bench file from before
// the phases were measured is refused with a one-line error naming it.
TEST(LessonFigures, FramePhasesAreTheBenchFilesMedians) {
    Lesson l = LoadLesson("07-speed-vs-error");
    const FigureSpec& spec = Figure(l, "frame-phases");
    FigureOptions o;
    o.quick = true;
    const FigureResult fig = BuildFigure(l, spec, o);
    const std::string path = (std::filesystem::path(l.path).parent_path() / spec.bench).string();
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
    int checked = 0;
    for (const auto& r : j) {
        if (r.value("scene", "") != "bench-sphere" || r.value("slices", 0) != 64 || !r.contains("setup_ms_median")) continue;
        const std::string m = r["method"];
        EXPECT_DOUBLE_EQ(ValueOf(fig, m + ".setup_ms"), r["setup_ms_median"].get<double>()) << m;
        EXPECT_DOUBLE_EQ(ValueOf(fig, m + ".clear_ms"), r["clear_ms_median"].get<double>()) << m;
        EXPECT_DOUBLE_EQ(ValueOf(fig, m + ".scan_ms"), r["scan_ms_median"].get<double>()) << m;
        ++checked;
    }
    EXPECT_EQ(checked, 4);  // flat, gouraud, phong, fast-phong
    // A file without the phases.
    const std::string old = (std::filesystem::temp_directory_path() / "shadelab_bench_no_phases.json").string();
    {
        std::ofstream out(old);
        out << R"([{"scene": "bench-sphere", "slices": 64, "method": "gouraud", "ms_median": 2.0, "rms_error": 0.01}])";
    }
    FigureSpec s = spec;
    s.bench = old;
    try {
        BuildFigure(l, s, o);
        ADD_FAILURE() << "a bench file without phases was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(old + ": ", 0), 0u) << what;
        EXPECT_NE(what.find("setup_ms_median"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    std::filesystem::remove(old);
}

// Every figure of every lesson builds, and twice gives the same bytes (PNG and SVG).
class LessonExport : public ::testing::TestWithParam<std::string> {};

TEST_P(LessonExport, FiguresAreDeterministic) {
    FigureOptions o;
    o.quick = true;
    Lesson l = LoadLesson(GetParam());
    for (const FigureSpec& spec : l.figures) {
        auto a = EncodeFigure(l, spec, BuildFigure(l, spec, o));
        auto b = EncodeFigure(l, spec, BuildFigure(l, spec, o));
        ASSERT_EQ(a.size(), b.size());
        for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].first, b[i].first);
            EXPECT_TRUE(a[i].second == b[i].second) << a[i].first << " differs between two builds";
            EXPECT_GT(a[i].second.size(), 100u) << a[i].first;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllLessons, LessonExport,
                         ::testing::Values("01-illumination", "02-flat-shading", "03-gouraud", "04-phong",
                                           "05-fast-phong", "06-ray-tracing", "07-speed-vs-error"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return "L" + n;
                         });

}  // namespace
}  // namespace shadelab::lessons
