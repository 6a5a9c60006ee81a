// The lesson model: a lesson file (JSON, documented in docs/lesson-format.md) is a titled
// sequence of narrative steps, which the viewer plays as a guided demo, and a list of figures,
// which `shadelab export` turns into PNG and SVG files.
//
// Parsing is strict: an unknown key, a wrong type, a missing required field, an unknown figure
// kind or a parameter out of range throws InputError("file: field: problem"), for example
// "lessons/03-gouraud.json: figures[2].kind: unknown figure kind 'pie' (render, grid, diagram, plot)".
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/render.h"
#include "scene/scene_loader.h"

namespace shadelab::lessons {

// The viewer's side panels a lesson step may open (LessonStep::tab), in the viewer's order: the
// one list the lesson reader checks against and the viewer's SideTab names are.
inline constexpr std::array<const char*, 5> kLessonTabs = {"edges", "pixel", "rays", "error", "classroom"};

// One narrative step: what the viewer shows while the lecturer talks about `text`.
struct LessonStep {
    std::string title, text;
    std::string scene;            // loadable by LoadScene (relative paths already resolved)
    SceneOptions scene_options;   // "slices", "weighting"
    std::string shading;          // "flat", "gouraud", "phong", "fast-phong", "raytrace", "reference"
    std::optional<int> scanline;  // the scanline to step through
    std::optional<std::array<int, 2>> pixel;  // the pixel to inspect (x, y)
    std::string equation;         // the equation to highlight: "14-38", "illumination", ... or ""
    int width = 0, height = 0;    // render size; 0: the scene's
    std::string figure;           // name of a figure of this lesson shown beside the step, or ""
    // Fast Phong, for the live view: the form and the guard's tolerance (1e-6..1; 1 lets every
    // triangle through). Unset: the defaults (quadratic, 1/255).
    std::optional<FastPhongForm> fast_phong;
    std::optional<double> guard_tolerance;
    // Span values for the live view: Eq 14-39 at each pixel (direct) or one addition per pixel
    // and per scanline (incremental, Eq 14-41). Unset: direct, the default renderer.
    std::optional<SpanEval> span_eval;
    // Screen-space interpolation as in the textbook, or perspective-correct. Unset: screen.
    std::optional<Interpolation> interpolation;
    // The viewer's side panel the step opens, one of kLessonTabs (the script's `set tab` words
    // too): "edges" (the edge table), "pixel" (one pixel by every method), "rays" (the ray paths),
    // "error", "classroom"; "": the panel the user has open stays (a lesson opens on the edge
    // table).
    std::string tab;
};

// A parameter value: a number or a word ("blinn", "area", "gouraud").
struct ParamValue {
    bool is_number = false;
    double number = 0.0;
    std::string text;  // the word, or the number as written by FormatParam
};

// A grid axis: one parameter and its values (one row or column per value).
struct GridAxis {
    std::string param;
    std::vector<ParamValue> values;
};

// The parameters a figure can set or vary (see docs/lesson-format.md):
//   numbers: ka, kd, ks (0..1), n (0.1..10000), ambient (0..10, the ambient intensity I_a),
//            color (0..1: every material grey at that level, so intensities are one number),
//            slices (3..1024), light_distance (0.05..1000, the light moved along its direction
//            from the scene's centre), eye_distance (0.05..1000, the eye likewise),
//            light_size (0..100, area light edge), light_samples (1..32), supersample (1..8),
//            guard_tolerance (1e-6..1: fast Phong's guard; 1 lets every triangle through)
//   words:   shading (flat, gouraud, phong, fast-phong, raytrace, reference, wireframe),
//            specular (phong, blinn), light (point, area), fast_phong (vertex, centroid,
//            quadratic), fast_phong_quads (on, off: quads fitted as one), weighting (unweighted,
//            area, angle), span_eval (direct: Eq 14-39 as written; incremental: one addition per
//            pixel), interpolation (screen, as the textbook; perspective: perspective-correct)
bool IsKnownParam(const std::string& name);

struct FigureSpec {
    std::string name;              // file stem: <lesson id>/<name>.png, .svg
    std::string kind;              // "render", "grid", "diagram", "plot"
    int width = 0, height = 0;     // render / panel size in pixels (required)
    std::vector<std::string> formats;  // "png", "svg" (default both)
    std::string title, caption;

    // What is rendered (render, grid, most diagrams and plots)
    std::string scene;             // loadable by LoadScene (relative paths resolved)
    SceneOptions scene_options;
    std::string shading = "gouraud";
    std::map<std::string, ParamValue> set;  // parameters applied to every panel

    // render
    std::vector<std::string> overlays;  // "wireframe", "scanline", "pixel", "guard"
    std::string compare;           // render the error heat map against this shading instead
    double heat_scale = 0.05;      // the heat map's white point

    // grid: one panel per (row value, column value); a missing axis counts as one value
    std::optional<GridAxis> rows, cols;

    // diagram: "vertex-normals" (Fig 14-44), "scanline-interpolation" (Fig 14-45),
    // "incremental-step" (Fig 14-46), "normal-interpolation" (Fig 14-48),
    // "forward-differences" (fast Phong's table), "ray-paths", "ray-tree", "raster-vs-ray"
    std::string diagram;
    // plot: "profile" (intensity along a scanline, with its derivative), "time-vs-error",
    // "frame-phases" (each method's frame as set-up, clear and scan, from a bench JSON file)
    std::string plot;

    std::optional<int> scanline;   // diagrams and profile plots: the scanline
    std::optional<std::array<int, 2>> pixel;  // the pixel (ray diagrams, raster-vs-ray)
    // Ray diagrams: the size of the render `pixel` is a pixel of, when it is not the figure's own
    // (a ray-paths or ray-tree layout is wider than the image whose pixel it explains): the same
    // pixel as a lesson step's at that step's width and height.
    std::optional<std::array<int, 2>> frame;
    // The size of the render `pixel` is in: `frame`, or the figure's own.
    std::array<int, 2> PixelFrame() const { return frame ? *frame : std::array<int, 2>{width, height}; }
    std::optional<int> polygon;    // the polygon a diagram shows (default: the one under the scanline's middle)
    std::optional<int> vertex;     // vertex-normals: the mesh vertex (default: the one nearest the view centre)
    std::optional<std::array<int, 2>> x_range;  // profile plots: columns [x0, x1]
    std::vector<std::string> series;  // profile: shadings plotted; time-vs-error: methods
    bool derivative = true;        // profile: also plot dI/dx
    bool log_x = false, log_y = false;
    std::string bench;             // time-vs-error: a `shadelab bench --json` file; "" = measure in process
    std::vector<int> tessellations;  // time-vs-error: slices measured in process
    int steps = 8;                 // forward-differences: pixels tabulated
};

struct Lesson {
    std::string path;              // the file it was read from
    std::string id;                // file stem, e.g. "03-gouraud"
    std::string title, summary;
    std::vector<LessonStep> steps;
    std::vector<FigureSpec> figures;
};

// Reads a lesson: a path to a .json file, or a name such as "03-gouraud" looked up in the
// lessons folder. Throws InputError("file: field: problem").
Lesson LoadLesson(const std::string& path_or_name);
// Parses lesson JSON text; `path` names the file in errors and resolves relative scene paths.
Lesson ParseLesson(const std::string& text, const std::string& path);
// The lesson the viewer opens by default (lessons/03-gouraud.json).
std::string DefaultLessonPath();
// Every lesson file in the lessons folder, sorted by name.
std::vector<std::string> ListLessons();
// The lessons folder (SHADELAB_LESSONS_DIR, or $SHADELAB_LESSONS when set).
std::string LessonsDir();

// A number formatted for files and labels: fixed, shortest of up to `digits` decimals with
// trailing zeros removed ("0.5", "12", "-0.0417"); identical on every run.
std::string FormatNumber(double value, int digits = 4);

}  // namespace shadelab::lessons
