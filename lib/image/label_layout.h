// Where to put a plot's point labels so that they do not cover each other or the points: the
// benchmark's SVG plot (bench/bench_output.cpp) and the lessons' plots (lessons/src/plot.cpp)
// label each point of a time-against-error line with its tessellation, and two methods that
// meet (fast Phong and Phong at fine tessellations) would otherwise print their labels on top
// of each other.
#pragma once

#include <vector>

namespace shadelab {

// An axis-aligned box in drawing coordinates (y down).
struct LabelBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool Overlaps(const LabelBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
    double OverlapArea(const LabelBox& o) const;
};

enum class LabelAnchor { Start, End, Middle };  // as SVG's text-anchor

// One place a label may take: its baseline's anchor point relative to the point it labels.
struct LabelPlace {
    double dx, dy;
    LabelAnchor anchor;
};

// The places tried, in order of preference: right above, right below, left above, left below,
// above, below, then right and left of the point, for a font of `size` whose labels keep `gap`
// from the point.
std::vector<LabelPlace> DefaultLabelPlaces(double size, double gap);

// The box a label of `width` and font `size` covers at place `pl` from point (x, y).
LabelBox LabelBoxAt(double x, double y, double width, double size, const LabelPlace& pl);

struct PlotLabel {
    double x, y;   // the point labelled
    double width;  // the label's text width
};

// A piece of a plotted line, which a label should not cross where it can help it.
struct LabelSegment {
    double x0, y0, x1, y1;
};
// The length of segment `s` inside box `b` (0 when it misses it).
double ClippedLength(const LabelSegment& s, const LabelBox& b);

// For each label in turn, the index in `places` of the first place whose box covers nothing
// already taken (the `obstacles`, then the labels placed before it), crosses none of the
// `lines` and lies inside `frame`; where none is free, the one that covers the least (a line
// crossing the box counts kLineCost per unit of its length inside, a fraction of covering
// another label). Labels are placed in the order given.
inline constexpr double kLineCost = 3.0;
std::vector<int> PlaceLabels(const std::vector<PlotLabel>& labels, double size, const std::vector<LabelPlace>& places,
                             std::vector<LabelBox> obstacles, const LabelBox& frame,
                             const std::vector<LabelSegment>& lines = {});

}  // namespace shadelab
