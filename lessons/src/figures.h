// Figures: a FigureSpec of a lesson turned into a Drawing (then SVG and PNG), made from real
// renders (Render) and real traces (RenderTrace) of the scene, never from numbers typed in by
// hand. Each figure also reports the numbers it shows (`values`), which go into index.json and
// let tests check them against the trace.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "image/image.h"
#include "lesson.h"
#include "render/render.h"
#include "scene/scene.h"
#include "svg.h"

namespace shadelab::lessons {

struct FigureOptions {
    bool quick = false;  // half-size renders (tests)
    double Scale() const { return quick ? 0.5 : 1.0; }
};

struct FigureResult {
    Drawing drawing{16, 16};
    std::string title;
    std::vector<std::pair<std::string, double>> values;  // "I4" -> 0.4125 ..., in drawing order
    std::vector<std::string> notes;                       // what the figure could not show, and why
    std::vector<Image> panels;                            // the renders it used (grid: row-major)
};

FigureResult BuildFigure(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& options = {});

// The parameters of one panel: the figure's `set`, then the grid axes' values.
using Params = std::map<std::string, ParamValue>;

// The scene and render options of one panel, parameters applied (exposed for tests).
struct PanelSetup {
    Scene scene;
    RenderOptions options;
    std::string shading;  // may be "wireframe"
};
PanelSetup SetupPanel(const FigureSpec& spec, const Params& params, int width, int height);

// Screen position (pixels, y down, pixel centres at +0.5) of a world point as the rasterizer's
// viewport maps it; z is the clip-space w (depth in front of the eye). 
Vec3 ProjectToScreen(const Camera& camera, int width, int height, const Vec3& p);

// Labels for a grid axis value: "kd = 0.4", "8 slices", "gouraud".
std::string ParamLabel(const std::string& param, const ParamValue& value);

}  // namespace shadelab::lessons
