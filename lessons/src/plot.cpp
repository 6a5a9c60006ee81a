#include "plot.h"

#include <algorithm>
#include <cmath>

#include "image/label_layout.h"
#include "lesson.h"

namespace shadelab::lessons {
namespace {

double Tx(double v, bool log) { return log ? std::log10(v) : v; }

const Color kAxis(0.15f), kGrid(0.88f);

std::string TickLabel(double v, bool log) {
    if (log) {
        double e = std::round(std::log10(v));
        if (e >= 0 && e <= 4) return FormatNumber(std::pow(10.0, e), 0);
        if (e < 0 && e >= -3) return FormatNumber(std::pow(10.0, e), int(-e));
        return "1e" + FormatNumber(e, 0);
    }
    if (v != 0.0 && (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1e", v);
        return buf;
    }
    return FormatNumber(v, 4);
}

}  // namespace

Vec2 PlotAxes::Map(double x, double y) const {
    double tx0 = Tx(x0, log_x), tx1 = Tx(x1, log_x), ty0 = Tx(y0, log_y), ty1 = Tx(y1, log_y);
    double fx = (Tx(x, log_x) - tx0) / (tx1 - tx0);
    double fy = (Tx(y, log_y) - ty0) / (ty1 - ty0);
    return Vec2(float(lo.x + fx * (hi.x - lo.x)), float(hi.y - fy * (hi.y - lo.y)));
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!(hi > lo)) return {lo};
    double raw = (hi - lo) / std::max(1, target);
    double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    double start = std::ceil(lo / step - 1e-9) * step;
    for (int i = 0; i < 100; ++i) {
        double v = start + i * step;
        if (v > hi + step * 1e-9) break;
        ticks.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
    }
    return ticks;
}

void FitAxes(PlotAxes& a, const std::vector<PlotSeries>& series, bool include_zero_y) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const PlotSeries& s : series)
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
            if (a.log_x && s.x[i] <= 0) continue;
            if (a.log_y && s.y[i] <= 0) continue;
            xmin = std::min(xmin, s.x[i]);
            xmax = std::max(xmax, s.x[i]);
            ymin = std::min(ymin, s.y[i]);
            ymax = std::max(ymax, s.y[i]);
        }
    if (xmin > xmax) xmin = a.log_x ? 1 : 0, xmax = a.log_x ? 10 : 1;
    if (ymin > ymax) ymin = a.log_y ? 1 : 0, ymax = a.log_y ? 10 : 1;
    if (include_zero_y && !a.log_y) ymin = std::min(ymin, 0.0), ymax = std::max(ymax, 0.0);
    auto fit = [](double& lo, double& hi, bool log, bool pad) {
        const double data_lo = lo, data_hi = hi;
        if (log) {
            lo = std::pow(10.0, std::floor(std::log10(lo) + 1e-9));
            hi = std::pow(10.0, std::ceil(std::log10(hi) - 1e-9));
            // Padded (the y axis): a point within 5% of the bounding decade would sit on the
            // frame, so that bound moves half a decade out (to 5 below it, or 2 above).
            if (pad && lo * 1.05 > data_lo) lo *= 0.5;
            if (pad && hi / 1.05 < data_hi) hi *= 2.0;
            if (hi <= lo) hi = lo * 10;
        } else {
            if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
            if (pad) {
                double p = 0.05 * (hi - lo);
                lo -= p;
                hi += p;
            }
        }
    };
    fit(xmin, xmax, a.log_x, false);
    fit(ymin, ymax, a.log_y, true);
    a.x0 = xmin, a.x1 = xmax, a.y0 = ymin, a.y1 = ymax;
}

void DrawAxes(Drawing& d, const PlotAxes& a) {
    TextStyle tick;
    tick.size = 10.0f;
    tick.color = kAxis;
    // Grid and ticks
    auto ticks = [&](double lo, double hi, bool log, int target) {
        std::vector<double> t;
        if (log) {
            for (double e = std::ceil(std::log10(lo) - 1e-9); e <= std::log10(hi) + 1e-9; e += 1.0)
                t.push_back(std::pow(10.0, e));
        } else {
            t = NiceTicks(lo, hi, target);
        }
        return t;
    };
    int nx = std::max(2, int((a.hi.x - a.lo.x) / 70.0f));
    int ny = std::max(2, int((a.hi.y - a.lo.y) / 28.0f));
    for (double x : ticks(a.x0, a.x1, a.log_x, nx)) {
        Vec2 p = a.Map(x, a.y0);
        d.Line(Vec2(p.x, a.lo.y), Vec2(p.x, a.hi.y), Stroke(kGrid, 1.0f));
        d.Line(Vec2(p.x, a.hi.y), Vec2(p.x, a.hi.y + 4), Stroke(kAxis, 1.0f));
        tick.anchor = Anchor::Middle;
        d.Text(Vec2(p.x, a.hi.y + 15), TickLabel(x, a.log_x), tick);
    }
    for (double y : ticks(a.y0, a.y1, a.log_y, ny)) {
        Vec2 p = a.Map(a.x0, y);
        d.Line(Vec2(a.lo.x, p.y), Vec2(a.hi.x, p.y), Stroke(kGrid, 1.0f));
        d.Line(Vec2(a.lo.x - 4, p.y), Vec2(a.lo.x, p.y), Stroke(kAxis, 1.0f));
        tick.anchor = Anchor::End;
        d.Text(Vec2(a.lo.x - 6, p.y + 3.5f), TickLabel(y, a.log_y), tick);
    }
    if (a.log_x)  // minor ticks 2..9 per decade
        for (double e = std::floor(std::log10(a.x0)); e < std::log10(a.x1); e += 1.0)
            for (int m = 2; m <= 9; ++m) {
                double x = m * std::pow(10.0, e);
                if (x <= a.x0 || x >= a.x1) continue;
                Vec2 p = a.Map(x, a.y0);
                d.Line(Vec2(p.x, a.hi.y), Vec2(p.x, a.hi.y + 2), Stroke(kAxis, 0.8f));
            }
    if (a.log_y)
        for (double e = std::floor(std::log10(a.y0)); e < std::log10(a.y1); e += 1.0)
            for (int m = 2; m <= 9; ++m) {
                double y = m * std::pow(10.0, e);
                if (y <= a.y0 || y >= a.y1) continue;
                Vec2 p = a.Map(a.x0, y);
                d.Line(Vec2(a.lo.x - 2, p.y), Vec2(a.lo.x, p.y), Stroke(kAxis, 0.8f));
            }
    // Zero line on linear y axes that straddle 0
    if (!a.log_y && a.y0 < 0 && a.y1 > 0) {
        Vec2 p = a.Map(a.x0, 0.0);
        d.Line(Vec2(a.lo.x, p.y), Vec2(a.hi.x, p.y), Stroke(Color(0.6f), 1.0f));
    }
    Style frame = Stroke(kAxis, 1.0f);
    d.Polygon({a.lo, Vec2(a.hi.x, a.lo.y), a.hi, Vec2(a.lo.x, a.hi.y)}, frame);
    TextStyle label;
    label.size = 11.0f;
    label.color = kAxis;
    label.anchor = Anchor::Middle;
    if (!a.x_label.empty()) d.Text(Vec2(0.5f * (a.lo.x + a.hi.x), a.hi.y + 30), a.x_label, label);
    if (!a.y_label.empty()) {
        label.anchor = Anchor::Start;
        d.Text(Vec2(a.lo.x, a.lo.y - 6), a.y_label, label);
    }
    if (!a.title.empty()) {
        TextStyle t;
        t.size = 12.0f;
        t.bold = true;
        t.anchor = Anchor::Middle;
        d.Text(Vec2(0.5f * (a.lo.x + a.hi.x), a.lo.y - (a.y_label.empty() ? 8 : 22)), a.title, t);
    }
}

void DrawSeries(Drawing& d, const PlotAxes& a, const std::vector<PlotSeries>& series) {
    auto inside = [&](double x, double y) {
        if (!std::isfinite(x) || !std::isfinite(y)) return false;
        if ((a.log_x && x <= 0) || (a.log_y && y <= 0)) return false;
        double lx = std::min(a.x0, a.x1), hx = std::max(a.x0, a.x1);
        double ly = std::min(a.y0, a.y1), hy = std::max(a.y0, a.y1);
        double ex = (hx - lx) * 1e-9, ey = (hy - ly) * 1e-9;
        return x >= lx - ex && x <= hx + ex && y >= ly - ey && y <= hy + ey;
    };
    // Point labels are drawn after every series, each where it covers no marker and no label
    // placed before it, inside the frame (PlaceLabels): two series that meet (fast Phong and
    // Phong at fine tessellations) would otherwise print their labels over each other.
    struct Label {
        std::string text;
        Color color;
    };
    std::vector<LabelBox> markers;
    std::vector<LabelSegment> segments;
    std::vector<PlotLabel> labels;
    std::vector<Label> text;
    constexpr float kSize = 9.0f;
    for (const PlotSeries& s : series) {
        std::vector<Vec2> run;
        auto flush = [&] {
            if (run.size() >= 2) d.Polyline(run, Stroke(s.color, s.width, s.dashed));
            for (size_t i = 1; i < run.size(); ++i) segments.push_back({run[i - 1].x, run[i - 1].y, run[i].x, run[i].y});
            run.clear();
        };
        for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
            if (inside(s.x[i], s.y[i])) run.push_back(a.Map(s.x[i], s.y[i]));
            else flush();
        }
        flush();
        if (s.markers || !s.point_labels.empty())
            for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
                if (!inside(s.x[i], s.y[i])) continue;
                Vec2 p = a.Map(s.x[i], s.y[i]);
                d.Circle(p, 3.0f, Fill(s.color));
                markers.push_back({p.x - 3.0, p.y - 3.0, p.x + 3.0, p.y + 3.0});
                if (i < s.point_labels.size() && !s.point_labels[i].empty()) {
                    labels.push_back({p.x, p.y, TextWidth(s.point_labels[i], kSize)});
                    text.push_back({s.point_labels[i], s.color * 0.8f});
                }
            }
    }
    const std::vector<LabelPlace> places = DefaultLabelPlaces(kSize, 4);
    const std::vector<int> at = PlaceLabels(labels, kSize, places, markers, {a.lo.x, a.lo.y, a.hi.x, a.hi.y}, segments);
    for (size_t i = 0; i < labels.size(); ++i) {
        const LabelPlace& pl = places[size_t(at[i])];
        TextStyle t;
        t.size = kSize;
        t.color = text[i].color;
        t.anchor = pl.anchor == LabelAnchor::Start ? Anchor::Start : pl.anchor == LabelAnchor::End ? Anchor::End : Anchor::Middle;
        d.Text(Vec2(float(labels[i].x + pl.dx), float(labels[i].y + pl.dy)), text[i].text, t);
    }
}

void DrawLegend(Drawing& d, const PlotAxes& a, const std::vector<PlotSeries>& series, bool left) {
    float w = 0.0f;
    for (const PlotSeries& s : series) w = std::max(w, TextWidth(s.name, 10.0f));
    w += 34.0f;
    float h = 6.0f + 14.0f * float(series.size());
    Vec2 lo = left ? Vec2(a.lo.x + 8, a.lo.y + 8) : Vec2(a.hi.x - 8 - w, a.lo.y + 8);
    Style box = Fill(Color(1.0f), 0.9f);
    box.stroke = Color(0.7f);
    box.stroke_width = 1.0f;
    d.Rect(lo, lo + Vec2(w, h), box);
    TextStyle t;
    t.size = 10.0f;
    for (size_t i = 0; i < series.size(); ++i) {
        float y = lo.y + 13.0f + 14.0f * float(i);
        d.Line(Vec2(lo.x + 6, y - 3.5f), Vec2(lo.x + 24, y - 3.5f), Stroke(series[i].color, 2.0f, series[i].dashed));
        d.Text(Vec2(lo.x + 28, y), series[i].name, t);
    }
}

void DrawVMarker(Drawing& d, const PlotAxes& a, double x, const std::string& label, Color color, bool dashed, int row) {
    if (x < std::min(a.x0, a.x1) || x > std::max(a.x0, a.x1)) return;
    Vec2 p = a.Map(x, a.y0);
    d.Line(Vec2(p.x, a.lo.y), Vec2(p.x, a.hi.y), Stroke(color, 1.0f, dashed));
    if (!label.empty()) {
        TextStyle t;
        t.size = 9.0f;
        t.color = color;
        d.Text(Vec2(p.x + 3, a.lo.y + 12 + 12 * float(row)), label, t);
    }
}

}  // namespace shadelab::lessons
