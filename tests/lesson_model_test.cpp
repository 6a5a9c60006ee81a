// The lesson model: every lesson file parses, and malformed files give one clear line naming the
// file and the field.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "lesson.h"

namespace shadelab::lessons {
namespace {

namespace fs = std::filesystem;

// A minimal valid lesson with one render figure; tests break one thing at a time.
std::string Minimal(const std::string& figure_body) {
    return R"({"title": "t", "steps": [{"title": "s", "text": "x"}], "figures": [{)" + figure_body + "}]}";
}
const char* kGoodFigure = R"("name": "f", "kind": "render", "scene": "bench-sphere", "width": 64, "height": 64)";

std::string ErrorOf(const std::string& text, const std::string& path = "/tmp/shadelab-lesson-test/bad.json") {
    try {
        ParseLesson(text, path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(LessonModel, EveryLessonFileParses) {
    std::vector<std::string> files = ListLessons();
    ASSERT_GE(files.size(), 7u) << "lessons 01..07 expected in " << LessonsDir();
    for (const std::string& f : files) {
        Lesson l = LoadLesson(f);
        EXPECT_FALSE(l.title.empty()) << f;
        EXPECT_FALSE(l.steps.empty()) << f;
        EXPECT_FALSE(l.figures.empty()) << f;
        for (const LessonStep& s : l.steps)
            if (!s.figure.empty()) {
                bool found = false;
                for (const FigureSpec& fig : l.figures) found = found || fig.name == s.figure;
                EXPECT_TRUE(found) << f << ": step figure " << s.figure;
            }
    }
}

TEST(LessonModel, NamesResolveInTheLessonsFolder) {
    Lesson a = LoadLesson("03-gouraud");
    Lesson b = LoadLesson(DefaultLessonPath());
    EXPECT_EQ(a.id, "03-gouraud");
    EXPECT_EQ(a.title, b.title);
    EXPECT_EQ(a.steps.size(), b.steps.size());
    // The default lesson demonstrates one scanline of a Gouraud-shaded polygon.
    bool scanline_step = false;
    for (const LessonStep& s : a.steps) scanline_step = scanline_step || (s.scanline && s.shading == "gouraud");
    EXPECT_TRUE(scanline_step);
}

TEST(LessonModel, GoodMinimalLesson) {
    Lesson l = ParseLesson(Minimal(kGoodFigure), "x.json");
    ASSERT_EQ(l.figures.size(), 1u);
    EXPECT_EQ(l.figures[0].formats, (std::vector<std::string>{"png", "svg"}));
    EXPECT_EQ(l.figures[0].shading, "gouraud");
}

// A step's fast-Phong form and guard tolerance (for the live view): read when given, checked, and
// unset otherwise (the viewer then applies the defaults).
TEST(LessonModel, StepFastPhongFormAndGuard) {
    auto step = [](const std::string& keys) {
        return R"({"title": "t", "steps": [{"title": "s", "text": "x")" + keys + R"(}], "figures": [{)" +
               std::string(kGoodFigure) + "}]}";
    };
    Lesson l = ParseLesson(step(R"(, "fast_phong": "vertex", "guard_tolerance": 1)"), "x.json");
    EXPECT_EQ(l.steps[0].fast_phong, FastPhongForm::Vertex);
    ASSERT_TRUE(l.steps[0].guard_tolerance.has_value());
    EXPECT_EQ(*l.steps[0].guard_tolerance, 1.0);
    Lesson d = ParseLesson(step(""), "x.json");
    EXPECT_FALSE(d.steps[0].fast_phong.has_value());
    EXPECT_FALSE(d.steps[0].guard_tolerance.has_value());
    EXPECT_EQ(ErrorOf(step(R"(, "fast_phong": "cubic")"), "a.json"),
              "a.json: steps[0].fast_phong: unknown form 'cubic' (vertex, centroid, quadratic)");
    EXPECT_EQ(ErrorOf(step(R"(, "guard_tolerance": 2)"), "a.json"),
              "a.json: steps[0].guard_tolerance: 2 is out of range [0.000001, 1]");
    EXPECT_EQ(ErrorOf(step(R"(, "guard_tolerance": "loose")"), "a.json"),
              "a.json: steps[0].guard_tolerance: expected a number, found string");
}

// A step's span values and interpolation (for the live view): as given, unset otherwise; a bad
// word is one line naming the field and the choices.
TEST(LessonModel, StepSpanEvalAndInterpolation) {
    auto step = [](const std::string& keys) {
        return R"({"title": "t", "steps": [{"title": "s", "text": "x")" + keys + R"(}], "figures": [{)" +
               std::string(kGoodFigure) + "}]}";
    };
    EXPECT_EQ(ParseLesson(step(R"(, "span_eval": "incremental")"), "x.json").steps[0].span_eval, SpanEval::Incremental);
    EXPECT_EQ(ParseLesson(step(R"(, "span_eval": "direct")"), "x.json").steps[0].span_eval, SpanEval::Direct);
    EXPECT_FALSE(ParseLesson(step(""), "x.json").steps[0].span_eval.has_value());
    const std::string e = ErrorOf(step(R"(, "span_eval": "sideways")"), "a.json");
    EXPECT_EQ(e.rfind("a.json: steps[0].span_eval: ", 0), 0u) << e;
    EXPECT_NE(e.find("incremental"), std::string::npos) << e;
    // And the interpolation, likewise (screen, the textbook's, when unset).
    EXPECT_EQ(ParseLesson(step(R"(, "interpolation": "perspective")"), "x.json").steps[0].interpolation,
              Interpolation::Perspective);
    EXPECT_FALSE(ParseLesson(step(""), "x.json").steps[0].interpolation.has_value());
    const std::string ei = ErrorOf(step(R"(, "interpolation": "hyperbolic")"), "a.json");
    EXPECT_EQ(ei.rfind("a.json: steps[0].interpolation: ", 0), 0u) << ei;
    EXPECT_NE(ei.find("perspective"), std::string::npos) << ei;
    // The side panel a step opens: one of the viewer's five, or unset.
    EXPECT_EQ(ParseLesson(step(R"(, "tab": "rays")"), "x.json").steps[0].tab, "rays");
    EXPECT_EQ(ParseLesson(step(""), "x.json").steps[0].tab, "");
    EXPECT_EQ(ErrorOf(step(R"(, "tab": "rayz")"), "a.json"),
              "a.json: steps[0].tab: unknown panel 'rayz' (edges, pixel, rays, error, classroom)");
    EXPECT_EQ(ErrorOf(step(R"(, "tab": 3)"), "a.json").rfind("a.json: steps[0].tab: ", 0), 0u);
    // As a figure's parameter too.
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "set": {"interpolation": "sideways"})"), "f.json"),
              "f.json: figures[0].set.interpolation: unknown value 'sideways' (screen, perspective)");
    EXPECT_EQ(ParseLesson(Minimal(std::string(kGoodFigure) + R"(, "set": {"interpolation": "perspective"})"), "f.json")
                  .figures[0].set.at("interpolation").text,
              "perspective");
    // The default lesson's incremental step asks for it.
    bool incremental_step = false;
    for (const LessonStep& s : LoadLesson("03-gouraud").steps)
        incremental_step = incremental_step || (s.equation == "14-41" && s.span_eval == SpanEval::Incremental);
    EXPECT_TRUE(incremental_step);
}

TEST(LessonModel, BadJsonNamesFileAndLine) {
    std::string e = ErrorOf("{\n  \"title\": \"t\",\n  \"steps\": [\n", "/x/bad.json");
    EXPECT_EQ(e.rfind("/x/bad.json:4: not valid JSON", 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(LessonModel, UnknownFigureKind) {
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "pie", "width": 64, "height": 64)"), "a.json"),
              "a.json: figures[0].kind: unknown figure kind 'pie' (render, grid, diagram, plot)");
}

TEST(LessonModel, MissingScene) {
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "render", "width": 64, "height": 64)"), "a.json"),
              "a.json: figures[0].scene: missing (required)");
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "render", "scene": "no-such-scene", "width": 64, "height": 64)"),
                      "/nowhere/a.json"),
              "/nowhere/a.json: figures[0].scene: 'no-such-scene' is neither a built-in scene nor a file");
}

TEST(LessonModel, OutOfRangeParameter) {
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "set": {"kd": 1.5})"), "a.json"),
              "a.json: figures[0].set.kd: 1.5 is out of range [0, 1]");
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "set": {"n": 1e300})"), "a.json"),
              "a.json: figures[0].set.n: 1e+300 is out of range [0.1, 10000]");
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "render", "scene": "bench-sphere", "width": 8, "height": 64)"),
                      "a.json"),
              "a.json: figures[0].width: 8 is out of range [16, 4096]");
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "scanline": 64)"), "a.json"),
              "a.json: figures[0].scanline: 64 is outside the image (height 64)");
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "grid", "scene": "bench-sphere", "width": 64, "height": 64,
                                 "cols": {"param": "slices", "values": [8, 2]})"),
                      "a.json"),
              "a.json: figures[0].cols.values[1]: 2 is out of range [3, 1024]");
    // A word parameter outside its words (fast_phong_quads: on or off).
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "set": {"fast_phong_quads": "maybe"})"), "a.json"),
              "a.json: figures[0].set.fast_phong_quads: unknown value 'maybe' (on, off)");
}

TEST(LessonModel, UnknownKeysAndWrongTypes) {
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "colour": 1)"), "a.json").rfind(
                  "a.json: figures[0].colour: unknown key (expected one of: ", 0),
              0u);
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "render", "scene": "bench-sphere", "width": "64", "height": 64)"),
                      "a.json"),
              "a.json: figures[0].width: expected an integer, found string");
    EXPECT_EQ(ErrorOf(Minimal(std::string(kGoodFigure) + R"(, "set": {"shininess": 3})"), "a.json").rfind(
                  "a.json: figures[0].set.shininess: unknown parameter 'shininess'", 0),
              0u);
    EXPECT_EQ(ErrorOf(R"({"title": "t", "steps": [{"text": "x"}]})", "a.json"), "a.json: steps[0].title: missing (required)");
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "diagram", "diagram": "scanline-interpolation",
                                 "scene": "gouraud-demo", "width": 64, "height": 64)"),
                      "a.json"),
              "a.json: figures[0].scanline: missing (required for scanline-interpolation)");
}

// A ray diagram's `frame`: the render its pixel belongs to, which the pixel must lie in; only ray
// diagrams have one.
TEST(LessonModel, RayDiagramFrameHoldsItsPixel) {
    const std::string ray = R"("name": "f", "kind": "diagram", "diagram": "ray-tree", "scene": "glass-sphere", )";
    const Lesson l = ParseLesson(Minimal(ray + R"("width": 960, "height": 420, "pixel": [398, 245], "frame": [480, 360])"), "a.json");
    ASSERT_TRUE(l.figures[0].frame);
    EXPECT_EQ((*l.figures[0].frame)[0], 480);
    EXPECT_EQ((*l.figures[0].frame)[1], 360);
    // Inside the 960 x 420 layout, outside the 480 x 360 frame.
    EXPECT_EQ(ErrorOf(Minimal(ray + R"("width": 960, "height": 420, "pixel": [500, 245], "frame": [480, 360])"), "a.json"),
              "a.json: figures[0].pixel: [500, 245] is outside the 480x360 image");
    EXPECT_EQ(ErrorOf(Minimal(ray + R"("width": 960, "height": 420, "pixel": [1, 1], "frame": [480])"), "a.json"),
              "a.json: figures[0].frame: expected an array of two integers [x, y]");
    EXPECT_EQ(ErrorOf(Minimal(R"("name": "f", "kind": "diagram", "diagram": "raster-vs-ray", "scene": "glass-sphere", "width": 64, "height": 64, "pixel": [1, 1], "frame": [64, 64])"),
                      "a.json"),
              "a.json: figures[0].frame: only ray-paths and ray-tree diagrams have a frame");
}

TEST(LessonModel, ErrorsAreOneLine) {
    for (const std::string& text :
         {std::string("not json"), Minimal(R"("name": "f", "kind": "pie", "width": 64, "height": 64)"),
          Minimal(std::string(kGoodFigure) + R"(, "set": {"kd": -1})")}) {
        std::string e = ErrorOf(text, "a.json");
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
        EXPECT_EQ(e.rfind("a.json", 0), 0u) << e;
    }
}

TEST(LessonModel, SceneFilesResolveRelativeToTheLesson) {
    fs::path dir = fs::temp_directory_path() / "shadelab-lesson-model-test";
    fs::create_directories(dir / "scenes");
    { std::ofstream(dir / "scenes" / "s.json") << "{}"; }
    Lesson l = ParseLesson(
        Minimal(R"("name": "f", "kind": "render", "scene": "scenes/s.json", "width": 64, "height": 64)"),
        (dir / "lesson.json").string());
    EXPECT_EQ(l.figures[0].scene, (dir / "scenes" / "s.json").string());
    fs::remove_all(dir);
}

TEST(LessonFormat, NumbersAreFixed) {
    EXPECT_EQ(FormatNumber(0.5), "0.5");
    EXPECT_EQ(FormatNumber(12.0), "12");
    EXPECT_EQ(FormatNumber(-0.00001), "0");
    EXPECT_EQ(FormatNumber(0.123456, 4), "0.1235");
    EXPECT_EQ(FormatNumber(-2.25, 1), "-2.2");
    EXPECT_EQ(FormatNumber(1e300), "1e+300");  // %.1f rounds half to even in binary: 2.25 is exact
}

}  // namespace
}  // namespace shadelab::lessons
