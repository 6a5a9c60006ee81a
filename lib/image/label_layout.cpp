#include "image/label_layout.h"

#include <algorithm>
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
            {0, above - 2, LabelAnchor::Middle}, {0, below + 3, LabelAnchor::Middle}};
}

LabelBox LabelBoxAt(double x, double y, double width, double size, const LabelPlace& pl) {
    const double bx = x + pl.dx, by = y + pl.dy;
    const double left = bx - (pl.anchor == LabelAnchor::End ? width : pl.anchor == LabelAnchor::Middle ? width / 2 : 0.0);
    return {left - 1, by - 0.75 * size - 1, left + width + 1, by + 2};
}

std::vector<int> PlaceLabels(const std::vector<PlotLabel>& labels, double size, const std::vector<LabelPlace>& places,
                             std::vector<LabelBox> taken, const LabelBox& frame) {
    std::vector<int> chosen;
    chosen.reserve(labels.size());
    for (const PlotLabel& l : labels) {
        int best = 0;
        double best_cost = std::numeric_limits<double>::infinity();
        for (int k = 0; k < int(places.size()); ++k) {
            const LabelBox b = LabelBoxAt(l.x, l.y, l.width, size, places[size_t(k)]);
            double cost = 0.0;
            for (const LabelBox& o : taken) cost += b.OverlapArea(o);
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
