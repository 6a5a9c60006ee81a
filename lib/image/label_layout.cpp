#include "image/label_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shadelab {

double LabelBox::OverlapArea(const LabelBox& o) const {
    if (!Overlaps(o)) return 0.0;
    return (std::min(x1, o.x1) - std::max(x0, o.x0)) * (std::min(y1, o.y1) - std::max(y0, o.y0));
}

std::vector<LabelPlace> DefaultLabelPlaces(double size, double gap) {
    const double above = -gap, below = gap + 0.75 * size;  // baselines (cap height about 0.75 em)
    return {{gap, above, LabelAnchor::Start}, {gap, below, LabelAnchor::Start},
            {-gap, above, LabelAnchor::End},  {-gap, below, LabelAnchor::End},
            {0, above - 2, LabelAnchor::Middle}, {0, below + 3, LabelAnchor::Middle},
            {gap + 2, 0.375 * size, LabelAnchor::Start}, {-gap - 2, 0.375 * size, LabelAnchor::End}};
}

LabelBox LabelBoxAt(double x, double y, double width, double size, const LabelPlace& pl) {
    const double bx = x + pl.dx, by = y + pl.dy;
    const double left = bx - (pl.anchor == LabelAnchor::End ? width : pl.anchor == LabelAnchor::Middle ? width / 2 : 0.0);
    return {left - 1, by - 0.75 * size - 1, left + width + 1, by + 2};
}

double ClippedLength(const LabelSegment& s, const LabelBox& b) {
    // Liang-Barsky: the parameter interval [t0, t1] of s inside the box.
    const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    double t0 = 0.0, t1 = 1.0;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {s.x0 - b.x0, b.x1 - s.x0, s.y0 - b.y0, b.y1 - s.y0};
    for (int k = 0; k < 4; ++k) {
        if (p[k] == 0.0) {
            if (q[k] < 0.0) return 0.0;  // parallel to this side and outside it
            continue;
        }
        const double t = q[k] / p[k];
        if (p[k] < 0.0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 > t1) return 0.0;
    }
    return (t1 - t0) * std::hypot(dx, dy);
}

std::vector<int> PlaceLabels(const std::vector<PlotLabel>& labels, double size, const std::vector<LabelPlace>& places,
                             std::vector<LabelBox> taken, const LabelBox& frame, const std::vector<LabelSegment>& lines) {
    std::vector<int> chosen;
    chosen.reserve(labels.size());
    for (const PlotLabel& l : labels) {
        int best = 0;
        double best_cost = std::numeric_limits<double>::infinity();
        for (int k = 0; k < int(places.size()); ++k) {
            const LabelBox b = LabelBoxAt(l.x, l.y, l.width, size, places[size_t(k)]);
            double cost = 0.0;
            for (const LabelBox& o : taken) cost += b.OverlapArea(o);
            for (const LabelSegment& sg : lines) cost += kLineCost * ClippedLength(sg, b);
            if (b.x0 < frame.x0 || b.x1 > frame.x1 || b.y0 < frame.y0 || b.y1 > frame.y1) cost += 1e6;  // outside
            if (cost < best_cost) {
                best_cost = cost;
                best = k;
            }
            if (cost == 0.0) break;
        }
        taken.push_back(LabelBoxAt(l.x, l.y, l.width, size, places[size_t(best)]));
        chosen.push_back(best);
    }
    return chosen;
}

}  // namespace shadelab
