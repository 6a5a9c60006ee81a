// The benchmark harness (lib/bench): statistics, records, JSON, tables, targets and the plot.
// No timing is asserted here: only what the harness computes from given numbers.
#include "bench/bench.h"
#include "image/label_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>

#include "scene/scene_loader.h"

namespace shadelab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

BenchRecord Rec(const std::string& scene, int slices, const std::string& method, double ms, double rms,
                double max_err) {
    BenchRecord r;
    r.scene = scene;
    r.slices = slices;
    r.triangles = 1000;
    r.method = method;
    r.width = r.height = 1024;
    r.threads = 1;
    r.available = true;
    r.timing = Timing{ms, ms * 0.9, ms * 1.2, 5};
    r.cpu = r.timing;
    r.rms_error = rms;
    r.max_error = max_err;
    r.psnr = 20 * std::log10(1 / rms);
    r.rms_vs_phong = r.max_vs_phong = kNaN;
    return r;
}

TEST(BenchTiming, MedianMinMaxOdd) {
    const Timing t = SummarizeTimes({5.0, 1.0, 3.0});
    EXPECT_EQ(t.median, 3.0);
    EXPECT_EQ(t.min, 1.0);
    EXPECT_EQ(t.max, 5.0);
    EXPECT_EQ(t.runs, 3);
}

TEST(BenchTiming, MedianOfEvenCountIsMeanOfMiddleTwo) {
    const Timing t = SummarizeTimes({4.0, 1.0, 3.0, 2.0});  // sorted 1 2 3 4: (2 + 3) / 2
    EXPECT_EQ(t.median, 2.5);
    EXPECT_EQ(t.runs, 4);
    EXPECT_EQ(SummarizeTimes({}).runs, 0);
}

TEST(BenchError, MaskedToPixelsBothCoverAndCountsMismatch) {
    // 2x2: the image covers pixels 0 and 1, the reference 1 and 2. Only pixel 1 is compared:
    // image 0.75 against reference 0.25 in every channel -> rms = max = 0.5.
    Framebuffer a(2, 2, Color(0.0f)), b(2, 2, Color(0.0f));
    a.polygon = {0, 0, -1, -1};
    b.polygon = {-1, 3, 3, -1};
    a.color.pixels[0] = Color(9.0f);  // not compared: the reference does not cover it
    a.color.pixels[1] = Color(0.75f);
    b.color.pixels[1] = Color(0.25f);
    b.color.pixels[2] = Color(9.0f);
    const ErrorStats e = CompareToReference(a, b, Color(0.0f));
    EXPECT_EQ(e.pixels, 1u);
    EXPECT_DOUBLE_EQ(e.rms, 0.5);
    EXPECT_DOUBLE_EQ(e.max_abs, 0.5);
    EXPECT_EQ(e.only_a, 1u);
    EXPECT_EQ(e.only_b, 1u);
}

TEST(BenchError, ReferenceWithoutPolygonIdsFallsBackToNonBackground) {
    Framebuffer a(2, 1, Color(0.0f)), b(2, 1, Color(0.0f));
    a.polygon = {0, 0};
    b.polygon = {-1, -1};
    b.color.pixels[0] = Color(0.5f);  // covered (not background); pixel 1 is background
    a.color.pixels[0] = Color(0.5f);
    const ErrorStats e = CompareToReference(a, b, Color(0.0f));
    EXPECT_EQ(e.pixels, 1u);
    EXPECT_EQ(e.only_a, 1u);
    EXPECT_EQ(e.rms, 0.0);
}

TEST(BenchJson, RecordsCarryTheDesignFields) {
    std::vector<BenchRecord> recs{Rec("bench-sphere", 64, "gouraud", 4.0, 0.01, 0.1)};
    BenchRecord missing = Rec("bench-sphere", 64, "raytrace", 0, kNaN, kNaN);
    missing.available = false;
    missing.note = "ray tracing is not implemented yet";
    recs.push_back(missing);
    BenchRecord fast = Rec("bench-sphere", 64, "fast-phong", 5.0, 0.02, 0.2);
    fast.rms_vs_phong = 0.001;
    fast.max_vs_phong = 0.004;
    fast.setup_ms = 1.5, fast.clear_ms = 1.0, fast.scan_ms = 2.25;
    recs.push_back(fast);

    const auto j = nlohmann::json::parse(BenchJson(recs));
    ASSERT_TRUE(j.is_array());
    ASSERT_EQ(j.size(), 3u);
    for (const char* field : {"scene", "slices", "triangles", "method", "width", "height", "threads",
                              "ms_median", "ms_min", "ms_max", "rms_error", "max_error"})
        for (const auto& r : j) EXPECT_TRUE(r.contains(field)) << field;
    EXPECT_EQ(j[0]["scene"], "bench-sphere");
    EXPECT_EQ(j[0]["slices"], 64);
    EXPECT_EQ(j[0]["method"], "gouraud");
    EXPECT_EQ(j[0]["width"], 1024);
    EXPECT_DOUBLE_EQ(j[0]["ms_median"].get<double>(), 4.0);
    EXPECT_DOUBLE_EQ(j[0]["ms_min"].get<double>(), 3.6);
    EXPECT_DOUBLE_EQ(j[0]["ms_max"].get<double>(), 4.8);
    EXPECT_DOUBLE_EQ(j[0]["rms_error"].get<double>(), 0.01);
    EXPECT_EQ(j[0]["repeats"], 5);
    // Unavailable: no times, no errors (null, not NaN, which JSON cannot hold), and the reason.
    EXPECT_TRUE(j[1]["ms_median"].is_null());
    EXPECT_TRUE(j[1]["rms_error"].is_null());
    EXPECT_EQ(j[1]["available"], false);
    EXPECT_EQ(j[1]["note"], "ray tracing is not implemented yet");
    EXPECT_DOUBLE_EQ(j[2]["max_error_vs_phong"].get<double>(), 0.004);
    // The frame's phases, for the scanline methods.
    EXPECT_DOUBLE_EQ(j[2]["setup_ms_median"].get<double>(), 1.5);
    EXPECT_DOUBLE_EQ(j[2]["clear_ms_median"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j[2]["scan_ms_median"].get<double>(), 2.25);
    EXPECT_FALSE(j[1].contains("setup_ms_median"));
}

// The phase table: each method's set-up, clear and scan beside Gouraud's, differences by hand.
TEST(BenchPhases, TableGivesEachPartAndItsDifferenceFromGouraud) {
    BenchRecord g = Rec("bench-sphere", 64, "gouraud", 2.0, 0.01, 0.1);
    g.setup_ms = 0.25, g.clear_ms = 0.75, g.scan_ms = 1.0;
    BenchRecord f = Rec("bench-sphere", 64, "fast-phong", 3.0, 0.001, 0.01);
    f.setup_ms = 0.75, f.clear_ms = 0.75, f.scan_ms = 1.5;
    const std::string t = FormatPhaseTable({g, f}, "bench-sphere", 64);
    EXPECT_NE(t.find("bench-sphere 64"), std::string::npos) << t;
    const size_t row = t.find("fast-phong");
    ASSERT_NE(row, std::string::npos) << t;
    const std::string line = t.substr(row, t.find('\n', row) - row);
    for (const char* cell : {"3.00", "0.75", "1.50", "+0.50", "+0.00"})
        EXPECT_NE(line.find(cell), std::string::npos) << cell << " in: " << line;
    EXPECT_EQ(FormatPhaseTable({f}, "bench-sphere", 64), "");  // no Gouraud to compare with
}

TEST(BenchJson, SkipsCarryBothSidesAndTheRatio) {
    SkipRecord s;
    s.skip = "specular (phong)";
    s.before = "k_s = 0.5";
    s.after = "k_s = 0";
    s.available = true;
    s.before_ms = Timing{12.0, 11.0, 13.0, 5};
    s.after_ms = Timing{8.0, 7.5, 9.0, 5};
    const auto j = nlohmann::json::parse(SkipJson({s}));
    ASSERT_EQ(j.size(), 1u);
    EXPECT_DOUBLE_EQ(j[0]["ratio"].get<double>(), 1.5);  // 12 / 8
    EXPECT_EQ(j[0]["before"], "k_s = 0.5");
}

TEST(BenchTable, RowsForEveryRecordAndUnavailableMarked) {
    std::vector<BenchRecord> recs{Rec("bench-sphere", 64, "gouraud", 4.0, 0.01, 0.1)};
    BenchRecord missing = Rec("bench-sphere", 64, "phong", 0, kNaN, kNaN);
    missing.available = false;
    missing.note = "scanline shading is not implemented yet";
    recs.push_back(missing);
    const std::string t = FormatBenchTable(recs);
    EXPECT_NE(t.find("gouraud"), std::string::npos);
    EXPECT_NE(t.find("4.00"), std::string::npos);
    EXPECT_NE(t.find("1.00e-02"), std::string::npos);
    EXPECT_NE(t.find("unavailable: scanline shading is not implemented yet"), std::string::npos);
}

TEST(BenchTable, RatiosAgainstGouraudOfTheSameScene) {
    const std::vector<BenchRecord> recs{Rec("bench-sphere", 64, "gouraud", 4.0, 0.01, 0.1),
                                        Rec("bench-sphere", 64, "phong", 6.0, 0.001, 0.01),
                                        Rec("bench-sphere", 64, "flat", 3.0, 0.05, 0.3),
                                        Rec("bench-sphere", 8, "gouraud", 1.0, 0.1, 0.5),
                                        Rec("bench-sphere", 8, "phong", 4.0, 0.01, 0.1)};
    const std::string t = FormatRatioTable(recs);
    EXPECT_NE(t.find("1.50x"), std::string::npos) << t;  // 6 / 4
    EXPECT_NE(t.find("0.75x"), std::string::npos) << t;  // 3 / 4
    EXPECT_NE(t.find("4.00x"), std::string::npos) << t;  // 4 / 1 at 8 slices
    EXPECT_NE(t.find("6-7x"), std::string::npos);        // the lecture's claim beside them
}

TEST(BenchTargets, RatiosAndErrorChecked) {
    std::vector<BenchRecord> recs{Rec("bench-sphere", 64, "gouraud", 4.0, 0.01, 0.1),
                                  Rec("bench-sphere", 64, "phong", 7.6, 0.001, 0.01),   // 1.9x: pass
                                  Rec("bench-sphere", 64, "fast-phong", 5.6, 0.002, 0.02),  // 1.4x: miss
                                  Rec("bench-sphere", 64, "flat", 3.0, 0.05, 0.3)};     // 0.75x: pass
    recs[2].max_vs_phong = 1.5 / 255.0;
    SkipRecord threads;
    threads.skip = "2 threads (phong)";
    threads.available = true;
    threads.before_ms = Timing{10, 10, 10, 1};
    threads.after_ms = Timing{6.25, 6.25, 6.25, 1};  // 1.6x: miss
    const auto checks = CheckTargets(recs, {threads});
    auto find = [&](const std::string& prefix) -> const TargetCheck& {
        for (const auto& c : checks)
            if (c.target.rfind(prefix, 0) == 0) return c;
        ADD_FAILURE() << prefix;
        return checks.front();
    };
    EXPECT_EQ(find("phong <= 2x").met, std::optional<bool>(true));
    EXPECT_EQ(find("fast-phong <= 1.3x").met, std::optional<bool>(false));
    EXPECT_EQ(find("fast-phong max error").met, std::optional<bool>(true));
    EXPECT_EQ(find("flat <= 0.8x").met, std::optional<bool>(true));
    EXPECT_EQ(find("2 threads >= 1.7x 1 thread (phong)").met, std::optional<bool>(false));
    EXPECT_FALSE(find("2 threads >= 1.7x 1 thread (gouraud)").met.has_value());  // not measured
    EXPECT_NE(FormatTargets(checks).find("MISS"), std::string::npos);
}

TEST(BenchPlot, OneLinePerMethodOnLogAxes) {
    // Gouraud: 1.5 ms at error 5e-2, 15 ms at 5e-3; Phong: 3 ms at 5e-3, 30 ms at 5e-4.
    const std::vector<BenchRecord> recs{Rec("bench-sphere", 8, "gouraud", 1.5, 5e-2, 0.5),
                                        Rec("bench-sphere", 64, "gouraud", 15.0, 5e-3, 0.1),
                                        Rec("bench-sphere", 8, "phong", 3.0, 5e-3, 0.1),
                                        Rec("bench-sphere", 64, "phong", 30.0, 5e-4, 0.01),
                                        Rec("multi-light", 64, "phong", 30.0, 1e-3, 0.01)};
    const std::string svg = BenchPlotSvg(recs);
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
    EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    const std::regex polyline("<polyline");
    EXPECT_EQ(std::distance(std::sregex_iterator(svg.begin(), svg.end(), polyline), std::sregex_iterator()), 2);
    const std::regex circle("<circle cx=\"([0-9.]+)\" cy=\"([0-9.]+)\" r=\"6\"");
    std::vector<std::pair<double, double>> pts;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator(); ++it)
        pts.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
    // 4 data points (multi-light is not on the tessellation lines) + 2 legend markers.
    ASSERT_EQ(pts.size(), 6u);
    // Gouraud's two points are one decade apart in x and in y. The axes span the data's range
    // plus 0.08 decades each side: time log10(30 / 1.5) + 0.16 = 1.461 decades, error
    // log10(5e-2 / 5e-4) + 0.16 = 2.16 decades. Lower error is lower on the page (y grows down).
    const double dx = pts[1].first - pts[0].first, dy = pts[1].second - pts[0].second;
    EXPECT_NEAR(dx, (1200.0 - 130 - 250) / (std::log10(20.0) + 0.16), 1e-2);
    EXPECT_NEAR(dy, (800.0 - 80 - 110) / 2.16, 1e-2);
    EXPECT_NE(svg.find("bench-sphere 8 to 64 slices"), std::string::npos);
    EXPECT_NE(svg.find(">gouraud</text>"), std::string::npos);
    EXPECT_NE(svg.find("time per frame, ms"), std::string::npos);
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(BenchPlot, LabelsOfCoincidentPointsDoNotOverlap) {
    // Phong and fast Phong at the same time and error (as at 256 and 512 slices, where the two
    // methods meet): their "256" labels must sit apart, and neither on a point.
    const std::vector<BenchRecord> recs{Rec("bench-sphere", 64, "phong", 4.0, 1.3e-3, 0.1),
                                        Rec("bench-sphere", 256, "phong", 11.0, 1e-4, 0.01),
                                        Rec("bench-sphere", 64, "fast-phong", 3.0, 1.3e-3, 0.1),
                                        Rec("bench-sphere", 256, "fast-phong", 11.0, 1e-4, 0.01)};
    const std::string svg = BenchPlotSvg(recs);
    const std::regex text("<text x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" font-size=\"15\" fill=\"[^\"]+\" "
                          "text-anchor=\"(start|end|middle)\"[^>]*>([0-9]+)</text>");
    struct Box {
        double x0, y0, x1, y1;
    };
    std::vector<Box> boxes;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator(); ++it) {
        const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
        const double w = 9.0 * double((*it)[4].length());  // 15 px digits are about 9 px wide
        const std::string anchor = (*it)[3];
        const double x0 = anchor == "start" ? x : anchor == "end" ? x - w : x - w / 2;
        boxes.push_back({x0, y - 12, x0 + w, y + 2});
    }
    ASSERT_EQ(boxes.size(), 4u);
    for (size_t i = 0; i < boxes.size(); ++i)
        for (size_t j = i + 1; j < boxes.size(); ++j) {
            const Box &a = boxes[i], &b = boxes[j];
            EXPECT_FALSE(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) << "labels " << i << " and " << j;
        }
}

TEST(LabelLayout, CoincidentPointsAndTheFrameEdge) {
    const std::vector<LabelPlace> places = DefaultLabelPlaces(10, 4);
    ASSERT_EQ(places.size(), 8u);
    const LabelBox frame{0, 0, 100, 100};
    // Two labels 20 wide at the same point: the first takes the first place (right, above), the
    // second the next free one (right, below: the same x, a baseline 4 + 7.5 below the point).
    std::vector<int> at = PlaceLabels({{50, 50, 20}, {50, 50, 20}}, 10, places, {}, frame);
    ASSERT_EQ(at.size(), 2u);
    EXPECT_EQ(at[0], 0);
    EXPECT_EQ(at[1], 1);
    EXPECT_FALSE(LabelBoxAt(50, 50, 20, 10, places[0]).Overlaps(LabelBoxAt(50, 50, 20, 10, places[1])));
    // At the right edge the right-hand places leave the frame: the label goes left (anchor end).
    at = PlaceLabels({{95, 50, 20}}, 10, places, {}, frame);
    EXPECT_EQ(places[size_t(at[0])].anchor, LabelAnchor::End);
    // A marker where the first place would be pushes the label to the next.
    at = PlaceLabels({{50, 50, 20}}, 10, places, {LabelBoxAt(50, 50, 20, 10, places[0])}, frame);
    EXPECT_EQ(at[0], 1);
}

// A plotted line through the first place's box sends the label to the next place it does not
// cross; the clipped length is the part of a segment inside a box, by hand.
TEST(LabelLayout, LinesAreAvoidedWhereTheyCanBe) {
    const LabelBox box{0, 0, 10, 4};
    EXPECT_DOUBLE_EQ(ClippedLength({-5, 2, 15, 2}, box), 10.0);   // straight across
    EXPECT_DOUBLE_EQ(ClippedLength({0, 0, 3, 4}, box), 5.0);      // a 3-4-5 diagonal, wholly inside
    EXPECT_DOUBLE_EQ(ClippedLength({-6, -8, 3, 4}, box), 5.0);    // the same line from outside: its inner 5
    EXPECT_DOUBLE_EQ(ClippedLength({20, 0, 30, 4}, box), 0.0);    // beside it
    EXPECT_DOUBLE_EQ(ClippedLength({-5, 6, 15, 6}, box), 0.0);    // below it, parallel
    const std::vector<LabelPlace> places = DefaultLabelPlaces(10, 4);
    const LabelBox frame{0, 0, 100, 100};
    // A line leaving the point up and to the right crosses the first place (right, above).
    const LabelBox first = LabelBoxAt(50, 50, 20, 10, places[0]);
    const LabelSegment up_right{50, 50, 80, 40};
    ASSERT_GT(ClippedLength(up_right, first), 0.0);
    std::vector<int> at = PlaceLabels({{50, 50, 20}}, 10, places, {}, frame, {up_right});
    EXPECT_EQ(at[0], 1);  // right, below
    EXPECT_EQ(ClippedLength(up_right, LabelBoxAt(50, 50, 20, 10, places[size_t(at[0])])), 0.0);
    // With every place crossed by some line, a crossing is still preferred to covering a label.
    std::vector<LabelSegment> many;
    for (const LabelPlace& pl : places) {
        const LabelBox b = LabelBoxAt(50, 50, 20, 10, pl);
        many.push_back({b.x0, (b.y0 + b.y1) / 2, b.x1, (b.y0 + b.y1) / 2});
    }
    at = PlaceLabels({{50, 50, 20}}, 10, places, {first}, frame, many);
    EXPECT_NE(at[0], 0);
}

TEST(BenchPlot, EmptyRunStillAValidSvg) {
    const std::string svg = BenchPlotSvg({});
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(BenchScenes, MultiLightHasColouredLightsAndTheExactSphere) {
    const Scene s = BenchMultiLight(32);
    ASSERT_EQ(s.lights.size(), 4u);
    int coloured = 0;
    for (const Light& l : s.lights) coloured += l.intensity.r != l.intensity.g || l.intensity.g != l.intensity.b;
    EXPECT_EQ(coloured, 3);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_TRUE(s.objects[0].exact_sphere.has_value());
}

TEST(BenchScenes, LargeMeshHasAtLeast100kTriangles) {
    const Scene s = BenchLargeMesh();
    EXPECT_EQ(s.TriangleCount(), size_t(2 * 400 * 128));  // quads of the torus, two triangles each
    EXPECT_GE(s.TriangleCount(), 100000u);
}

TEST(BenchScenes, DefaultCasesTessellations) {
    const auto full = DefaultBenchCases(false);
    std::vector<int> slices;
    for (const auto& c : full)
        if (c.scene == "bench-sphere") slices.push_back(c.slices);
    EXPECT_EQ(slices, (std::vector<int>{8, 16, 32, 64, 128, 256, 512}));
    EXPECT_EQ(full.size(), 9u);
    EXPECT_LT(DefaultBenchCases(true).size(), full.size());
}

TEST(BenchRun, EveryMethodRecordedAvailableOrWithAReason) {
    BenchConfig config;
    config.width = config.height = 64;
    config.repeats = 2;
    config.ray_repeats = 1;
    const std::vector<BenchCase> cases{{"bench-sphere", 16, [] { return BenchSphere(16); }}};
    const auto recs = RunBench(cases, config);
    ASSERT_EQ(recs.size(), config.methods.size() + 1);  // + the reference
    for (const BenchRecord& r : recs) {
        EXPECT_EQ(r.width, 64);
        EXPECT_EQ(r.triangles, BenchSphere(16).TriangleCount());
        if (r.available) {
            EXPECT_GT(r.timing.runs, 0) << r.method;
            EXPECT_GE(r.timing.max, r.timing.median);
            EXPECT_GE(r.timing.median, r.timing.min);
        } else {
            EXPECT_FALSE(r.note.empty()) << r.method;
        }
    }
}

}  // namespace
}  // namespace shadelab
