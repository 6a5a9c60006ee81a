// Helpers shared by figures.cpp (renders, grids, plots) and diagrams.cpp (vector diagrams).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "figures.h"
#include "plot.h"

namespace shadelab::lessons::detail {

// One render of a figure: the framebuffer, or the wireframe edges for shading "wireframe".
struct Panel {
    PanelSetup setup;
    int width = 0, height = 0;
    std::shared_ptr<Image> image;  // the colour buffer (wireframe: background only)
    Framebuffer framebuffer;       // empty for wireframe
    RenderStats stats;
    std::vector<std::pair<Vec2, Vec2>> wire;  // wireframe edges, screen pixels
};

Panel RenderPanel(const FigureSpec& spec, const Params& params, int width, int height);
// Draws the panel's image (or wireframe) with its top-left at `origin`.
void DrawPanel(Drawing& d, const Panel& p, Vec2 origin);
// The visible (front-facing) polygon edges of the scene's meshes, in screen pixels.
std::vector<std::pair<Vec2, Vec2>> WireframeEdges(const Scene& scene, int width, int height);

// Mean of the channel means over covered pixels (all pixels when nothing is covered).
double MeanBrightness(const Framebuffer& fb);
double ChannelMean(const Color& c);

int Scaled(int v, const FigureOptions& o);      // a size: v * scale, at least 16
int ScaledCoord(int v, const FigureOptions& o); // a coordinate: floor(v * scale)

// "0.4125" with 4 decimals, as every diagram prints trace values.
std::string Num(double v);
std::string Vec(const Vec3& v, int digits = 3);  // "(0.12, -0.5, 0.86)"

// Colours used across figures.
inline const Color kInk{0.1f, 0.1f, 0.12f};
inline const Color kBlue{0.12f, 0.35f, 0.75f};
inline const Color kRed{0.8f, 0.15f, 0.1f};
inline const Color kGreen{0.1f, 0.55f, 0.2f};
inline const Color kOrange{0.9f, 0.5f, 0.05f};
inline const Color kPurple{0.5f, 0.2f, 0.65f};
inline const Color kGrey{0.55f};

// A text style in one call.
inline TextStyle Label(float size = 11.0f, Color color = kInk, Anchor anchor = Anchor::Start, bool bold = false) {
    TextStyle t;
    t.size = size;
    t.color = color;
    t.anchor = anchor;
    t.bold = bold;
    return t;
}
Color SeriesColor(size_t i);

FigureResult BuildDiagram(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& options);

// Resolves a path relative to the lesson file's folder.
std::string RelativeToLesson(const Lesson& lesson, const std::string& path);

}  // namespace shadelab::lessons::detail
