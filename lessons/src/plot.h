// Line plots on linear or logarithmic axes, drawn into a Drawing (so they come out as true
// SVG vectors with text labels, and as PNG). Ticks are chosen deterministically: 1-2-5 steps on
// linear axes, decades on log axes.
#pragma once

#include <string>
#include <vector>

#include "svg.h"

namespace shadelab::lessons {

struct PlotSeries {
    std::string name;
    Color color{0.0f};
    std::vector<double> x, y;
    bool dashed = false;
    float width = 1.5f;
    bool markers = false;                 // a dot at each point
    std::vector<std::string> point_labels;  // optional, one per point (drawn beside the dot)
};

struct PlotAxes {
    Vec2 lo, hi;               // the plot area in figure pixels (lo = top-left)
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range
    bool log_x = false, log_y = false;
    std::string x_label, y_label, title;

    Vec2 Map(double x, double y) const;
};

// Data range over the series (with 5% padding on linear axes, whole decades on log axes).
void FitAxes(PlotAxes& axes, const std::vector<PlotSeries>& series, bool include_zero_y = false);
// Frame, grid lines, ticks with labels, axis labels and title.
void DrawAxes(Drawing& d, const PlotAxes& axes);
// The series, clipped to the plot area (points outside are dropped; log axes skip values <= 0).
void DrawSeries(Drawing& d, const PlotAxes& axes, const std::vector<PlotSeries>& series);
// A legend box in the plot's top-right (or top-left) corner.
void DrawLegend(Drawing& d, const PlotAxes& axes, const std::vector<PlotSeries>& series, bool left = false);
// A vertical marker line at data x with a label, in text row `row` from the top (markers close
// to each other put their labels in different rows).
void DrawVMarker(Drawing& d, const PlotAxes& axes, double x, const std::string& label, Color color,
                 bool dashed = true, int row = 0);

std::vector<double> NiceTicks(double lo, double hi, int target);

}  // namespace shadelab::lessons
