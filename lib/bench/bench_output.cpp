// The benchmark's text tables, target checks and the SVG plot of time against error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "bench/bench.h"
#include "image/label_layout.h"

namespace shadelab {

namespace {

std::string Format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string Pad(const std::string& s, size_t width, bool right = true) {
    if (s.size() >= width) return s;
    return right ? std::string(width - s.size(), ' ') + s : s + std::string(width - s.size(), ' ');
}

std::string Err(double v) { return std::isnan(v) ? "-" : Format("%.2e", v); }
std::string Ms(double v) { return Format(v < 100 ? "%.2f" : "%.1f", v); }

std::string SceneLabel(const BenchRecord& r) {
    return r.slices ? r.scene + " " + std::to_string(r.slices) : r.scene;
}

// The record of `method` on the same scene as `like`, or null.
const BenchRecord* Find(const std::vector<BenchRecord>& records, const std::string& scene, int slices,
                        const std::string& method) {
    for (const BenchRecord& r : records)
        if (r.scene == scene && r.slices == slices && r.method == method && r.available) return &r;
    return nullptr;
}

const SkipRecord* FindSkip(const std::vector<SkipRecord>& skips, const std::string& name) {
    for (const SkipRecord& s : skips)
        if (s.skip == name && s.available) return &s;
    return nullptr;
}

std::string XmlEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Tables
// ---------------------------------------------------------------------------------------------

std::string FormatBenchTable(const std::vector<BenchRecord>& records) {
    std::ostringstream out;
    out << Pad("scene", 18, false) << Pad("triangles", 10) << "  " << Pad("method", 10, false)
        << Pad("ms_med", 9) << Pad("ms_min", 9) << Pad("ms_max", 9) << Pad("cpu_med", 9) << Pad("runs", 5)
        << Pad("pixels", 9) << Pad("rms_err", 10) << Pad("max_err", 10) << Pad("only m/r", 11) << "\n";
    std::string last_scene;
    for (const BenchRecord& r : records) {
        const std::string scene = SceneLabel(r);
        if (!last_scene.empty() && scene != last_scene) out << "\n";
        last_scene = scene;
        out << Pad(scene, 18, false) << Pad(std::to_string(r.triangles), 10) << "  "
            << Pad(r.method, 10, false);
        if (!r.available) {
            out << "  unavailable: " << r.note << "\n";
            continue;
        }
        out << Pad(Ms(r.timing.median), 9) << Pad(Ms(r.timing.min), 9) << Pad(Ms(r.timing.max), 9)
            << Pad(r.cpu.runs ? Ms(r.cpu.median) : "-", 9) << Pad(std::to_string(r.timing.runs), 5) << Pad(std::to_string(r.pixels_shaded), 9)
            << Pad(Err(r.rms_error), 10) << Pad(Err(r.max_error), 10)
            << Pad(std::isnan(r.rms_error)
                       ? std::string("-")
                       : std::to_string(r.only_method) + "/" + std::to_string(r.only_reference),
                   11);
        if (!std::isnan(r.max_vs_phong))
            out << "  vs phong: max " << Format("%.4f", r.max_vs_phong) << " ("
                << Format("%.2f", r.max_vs_phong * 255.0) << "/255 at " << r.max_vs_phong_x << ","
                << r.max_vs_phong_y << ")";
        out << "\n";
    }
    return out.str();
}

std::string FormatRatioTable(const std::vector<BenchRecord>& records) {
    const std::vector<std::string> methods = {"flat", "phong", "fast-phong", "raytrace"};
    std::ostringstream out;
    out << "Time over Gouraud's, same scene, same run: wall-clock medians (RenderStats::ms), and in\n"
           "brackets CPU-time medians (what the code costs when other processes share the cores):\n";
    out << Pad("scene", 18, false) << Pad("gouraud ms", 11);
    for (const auto& m : methods) out << Pad(m, 17);
    out << "\n";
    std::vector<std::pair<std::string, int>> scenes;
    for (const BenchRecord& r : records)
        if (std::find(scenes.begin(), scenes.end(), std::make_pair(r.scene, r.slices)) == scenes.end())
            scenes.emplace_back(r.scene, r.slices);
    for (const auto& [scene, slices] : scenes) {
        const BenchRecord* g = Find(records, scene, slices, "gouraud");
        out << Pad(slices ? scene + " " + std::to_string(slices) : scene, 18, false)
            << Pad(g ? Ms(g->timing.median) : "-", 11);
        for (const auto& m : methods) {
            const BenchRecord* r = Find(records, scene, slices, m);
            out << Pad(g && r && g->timing.median > 0 && g->cpu.median > 0
                           ? Format("%.2fx", r->timing.median / g->timing.median) +
                                 Format(" (%.2f)", r->cpu.median / g->cpu.median)
                           : "-",
                       17);
        }
        out << "\n";
    }
    out << Pad("lecture's claim", 29, false) << Pad("-", 17) << Pad("6-7x", 17) << Pad("~2x", 17)
        << Pad("-", 17) << "\n";
    out << Pad("target (issue 7)", 29, false) << Pad("<= 0.8x", 17) << Pad("<= 2x", 17)
        << Pad("<= 1.3x", 17) << Pad("-", 17) << "\n";
    return out.str();
}

std::string FormatPhaseTable(const std::vector<BenchRecord>& records, const std::string& scene, int slices) {
    const BenchRecord* g = Find(records, scene, slices, "gouraud");
    if (!g || !(g->timing.median > 0)) return "";
    std::ostringstream out;
    out << "Where the frame goes, " << scene << " " << slices
        << " (medians of the same runs; set-up: transform, vertex shading, polygon set-up;\n"
           "clear: the framebuffer's rows; scan: edges, spans and pixels), and each part less Gouraud's:\n";
    out << Pad("method", 12, false) << Pad("ms", 8) << Pad("set-up", 9) << Pad("clear", 9) << Pad("scan", 9)
        << "   " << Pad("- gouraud:", 11, false) << Pad("set-up", 9) << Pad("clear", 9) << Pad("scan", 9) << "\n";
    for (const std::string m : {"flat", "gouraud", "phong", "fast-phong"}) {
        const BenchRecord* r = Find(records, scene, slices, m);
        if (!r || !r->available || std::isnan(r->setup_ms)) continue;
        out << Pad(m, 12, false) << Pad(Ms(r->timing.median), 8) << Pad(Ms(r->setup_ms), 9) << Pad(Ms(r->clear_ms), 9)
            << Pad(Ms(r->scan_ms), 9) << "   " << Pad("", 11, false) << Pad(Format("%+.2f", r->setup_ms - g->setup_ms), 9)
            << Pad(Format("%+.2f", r->clear_ms - g->clear_ms), 9) << Pad(Format("%+.2f", r->scan_ms - g->scan_ms), 9)
            << "\n";
    }
    return out.str();
}

std::string FormatSkipTable(const std::vector<SkipRecord>& skips) {
    std::ostringstream out;
    out << "Each skip: median wall ms doing the work (before) and skipping it (after), same run,\n"
           "interleaved; ratio = before / after on wall-clock medians, cpu = the same on CPU time.\n";
    out << Pad("skip", 46, false) << Pad("before", 30, false) << Pad("ms", 8) << "   "
        << Pad("after", 30, false) << Pad("ms", 8) << Pad("ratio", 8) << Pad("cpu", 8) << "\n";
    for (const SkipRecord& s : skips) {
        out << Pad(s.skip, 46, false) << Pad(s.before, 30, false);
        if (!s.available) {
            out << "  unavailable: " << s.note << "\n";
            continue;
        }
        out << Pad(Ms(s.before_ms.median), 8) << "   " << Pad(s.after, 30, false)
            << Pad(Ms(s.after_ms.median), 8) << Pad(Format("%.2fx", s.ratio()), 8)
            << Pad(s.cpu_meaningful ? Format("%.2fx", s.cpu_ratio()) : std::string("-"), 8);
        if (!s.note.empty()) out << "  " << s.note;
        out << "\n";
    }
    return out.str();
}

std::string FormatRayThroughput(const std::vector<RayThroughput>& rows) {
    std::ostringstream out;
    out << "Ray tracer (raytrace, one shadow ray per light per hit): rays per second of frame time\n";
    out << Pad("scene", 18, false) << Pad("triangles", 10) << Pad("threads", 8) << Pad("frame ms", 10)
        << Pad("bvh ms", 9) << Pad("primary", 10) << Pad("shadow", 10) << Pad("skipped", 10)
        << Pad("M rays/s", 10) << "\n";
    for (const RayThroughput& r : rows) {
        out << Pad(r.slices ? r.scene + " " + std::to_string(r.slices) : r.scene, 18, false)
            << Pad(std::to_string(r.triangles), 10) << Pad(std::to_string(r.threads), 8);
        if (!r.available) {
            out << "  unavailable: " << r.note << "\n";
            continue;
        }
        const double rays = double(r.stats.primary_rays + r.stats.shadow_rays);
        out << Pad(Ms(r.timing.median), 10) << Pad(Format("%.1f", r.stats.bvh_build_ms), 9)
            << Pad(std::to_string(r.stats.primary_rays), 10) << Pad(std::to_string(r.stats.shadow_rays), 10)
            << Pad(std::to_string(r.stats.shadow_rays_skipped), 10)
            << Pad(r.timing.median > 0 ? Format("%.2f", rays / (r.timing.median * 1e3)) : "-", 10) << "\n";
    }
    return out.str();
}

std::vector<TargetCheck> CheckTargets(const std::vector<BenchRecord>& records,
                                      const std::vector<SkipRecord>& skips) {
    std::vector<TargetCheck> checks;
    const BenchRecord* g = Find(records, "bench-sphere", 64, "gouraud");
    auto ratio = [&](const std::string& method, double limit, const std::string& text) {
        const BenchRecord* r = Find(records, "bench-sphere", 64, method);
        TargetCheck c{text + " (bench-sphere 64)", "-", std::nullopt, std::nullopt};
        if (g && r && g->timing.median > 0) {
            const double x = r->timing.median / g->timing.median;
            c.measured = Format("%.2fx", x);
            c.met = x <= limit;
            if (g->cpu.median > 0) {
                const double xc = r->cpu.median / g->cpu.median;
                c.measured += Format(" (cpu %.2fx)", xc);
                c.met_cpu = xc <= limit;
            }
        }
        checks.push_back(c);
    };
    ratio("phong", 2.0, "phong <= 2x gouraud");
    ratio("fast-phong", 1.3, "fast-phong <= 1.3x gouraud");
    {
        const BenchRecord* f = Find(records, "bench-sphere", 64, "fast-phong");
        TargetCheck c{"fast-phong max error <= 2/255 vs exact phong (bench-sphere 64)", "-", std::nullopt,
                      std::nullopt};
        if (f && !std::isnan(f->max_vs_phong)) {
            c.measured = Format("%.2f/255", f->max_vs_phong * 255.0);
            c.met = c.met_cpu = f->max_vs_phong <= 2.0 / 255.0;
        }
        checks.push_back(c);
    }
    ratio("flat", 0.8, "flat <= 0.8x gouraud");
    auto skip = [&](const std::string& name, const std::string& text, auto pass, auto show, bool cpu,
                    double cpu_limit = 0.0) {
        const SkipRecord* s = FindSkip(skips, name);
        TargetCheck c{text, "-", std::nullopt, std::nullopt};
        if (s) {
            c.measured = show(*s);
            c.met = pass(*s);
            if (cpu && s->cpu_ratio() > 0) c.met_cpu = s->cpu_ratio() <= cpu_limit;
        }
        checks.push_back(c);
    };
    for (const char* m : {"gouraud", "phong", "raytrace"}) {
        skip(std::string("2 threads (") + m + ")", std::string("2 threads >= 1.7x 1 thread (") + m + ")",
             [](const SkipRecord& s) { return s.ratio() >= 1.7; },
             [](const SkipRecord& s) { return Format("%.2fx", s.ratio()) + Format(" (min %.2fx)", s.min_ratio()); },
             false);
    }
    skip("recorder present, nothing selected (gouraud)", "recording off within 2% of compiled out",
         [](const SkipRecord& s) { return s.ratio() <= 1.02; },
         [](const SkipRecord& s) {
             return Format("%+.1f%%", (s.ratio() - 1.0) * 100.0) + Format(" (cpu %+.1f%%)", (s.cpu_ratio() - 1.0) * 100.0);
         },
         true, 1.02);
    for (const char* m : {"flat", "gouraud", "phong", "fast-phong"}) {
        skip(std::string("one recorded scanline (") + m + ")",
             std::string("one recorded scanline <= 5% over a plain frame (") + m + ")",
             [](const SkipRecord& s) { return s.ratio() <= 1.05; },
             [](const SkipRecord& s) {
                 return Format("%+.1f%%", (s.ratio() - 1.0) * 100.0) +
                        Format(" (cpu %+.1f%%)", (s.cpu_ratio() - 1.0) * 100.0);
             },
             true, 1.05);
    }
    return checks;
}

std::string FormatTargets(const std::vector<TargetCheck>& checks) {
    std::ostringstream out;
    out << "Targets (first column on wall-clock medians, second on CPU time where that applies):\n";
    auto word = [](const std::optional<bool>& m) { return m ? (*m ? "PASS" : "MISS") : "n/a"; };
    for (const TargetCheck& c : checks) {
        out << "  " << Pad(word(c.met), 4, false) << " " << Pad(word(c.met_cpu), 4, false) << "  "
            << Pad(c.target, 66, false) << " " << c.measured << "\n";
    }
    return out.str();
}

// ---------------------------------------------------------------------------------------------
// The plot
// ---------------------------------------------------------------------------------------------

std::string BenchPlotSvg(const std::vector<BenchRecord>& records) {
    constexpr double W = 1200, H = 800, left = 130, right = 250, top = 80, bottom = 110;
    constexpr double pw = W - left - right, ph = H - top - bottom;
    constexpr double kFloor = 1e-6;  // errors below this sit on the axis floor

    struct Point {
        double ms, err;
        int slices;
    };
    const std::vector<std::pair<std::string, std::string>> methods = {
        {"flat", "#1f77b4"},  {"gouraud", "#ff7f0e"},  {"phong", "#2ca02c"},
        {"fast-phong", "#d62728"}, {"raytrace", "#9467bd"}};
    std::map<std::string, std::vector<Point>> lines;
    double xmin = 1e300, xmax = 0, ymin = 1e300, ymax = 0;
    int smin = 1 << 30, smax = 0;
    for (const BenchRecord& r : records) {
        if (r.scene != "bench-sphere" || !r.available || std::isnan(r.rms_error) || r.timing.median <= 0)
            continue;
        const double err = std::max(r.rms_error, kFloor);
        lines[r.method].push_back({r.timing.median, err, r.slices});
        xmin = std::min(xmin, r.timing.median);
        xmax = std::max(xmax, r.timing.median);
        ymin = std::min(ymin, err);
        ymax = std::max(ymax, err);
        smin = std::min(smin, r.slices);
        smax = std::max(smax, r.slices);
    }
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"44\" font-size=\"30\" text-anchor=\"middle\">"
      << "Run time against error, bench-sphere"
      << (lines.empty() ? std::string() : " " + std::to_string(smin) + " to " + std::to_string(smax) + " slices")
      << "</text>\n";
    if (lines.empty()) {
        s << "<text x=\"" << W / 2 << "\" y=\"" << H / 2
          << "\" font-size=\"26\" text-anchor=\"middle\">no measured records with an error yet</text>\n"
          << "</svg>\n";
        return s.str();
    }
    // Axes span whole decades around the data.
    // The data's range with a little room (0.08 decades) so no point sits on the frame, at least
    // one decade wide; grid lines at 1, 2 and 5 times the powers of ten, all labelled.
    double lx0 = std::log10(xmin) - 0.08, lx1 = std::log10(xmax) + 0.08;
    double ly0 = std::log10(ymin) - 0.08, ly1 = std::log10(ymax) + 0.08;
    if (lx1 - lx0 < 1) lx0 = lx1 - 1;
    if (ly1 - ly0 < 1) ly0 = ly1 - 1;
    auto X = [&](double ms) { return left + (std::log10(ms) - lx0) / (lx1 - lx0) * pw; };
    auto Y = [&](double e) { return top + ph - (std::log10(e) - ly0) / (ly1 - ly0) * ph; };
    auto label = [](double v) {
        char buf[32];
        if (v >= 1e-3 && v < 1e5) std::snprintf(buf, sizeof buf, "%g", v);
        else std::snprintf(buf, sizeof buf, "%.0e", v);
        return std::string(buf);
    };
    auto ticks = [](double l0, double l1) {
        std::vector<std::pair<double, bool>> t;  // value, is a power of ten
        for (double p = std::floor(l0); p <= std::ceil(l1); p += 1)
            for (int m : {1, 2, 5}) {
                const double v = m * std::pow(10.0, p);
                if (std::log10(v) >= l0 && std::log10(v) <= l1) t.emplace_back(v, m == 1);
            }
        return t;
    };
    for (const auto& [v, decade] : ticks(lx0, lx1)) {
        const double x = X(v);
        s << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + ph
          << "\" stroke=\"#ccc\" stroke-width=\"1\"" << (decade ? "" : " stroke-dasharray=\"3,4\"") << "/>\n";
        s << "<text x=\"" << x << "\" y=\"" << top + ph + 32 << "\" font-size=\"" << (decade ? 22 : 16)
          << "\" text-anchor=\"middle\">" << label(v) << "</text>\n";
    }
    for (const auto& [v, decade] : ticks(ly0, ly1)) {
        const double y = Y(v);
        s << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + pw << "\" y2=\"" << y
          << "\" stroke=\"#ccc\" stroke-width=\"1\"" << (decade ? "" : " stroke-dasharray=\"3,4\"") << "/>\n";
        s << "<text x=\"" << left - 12 << "\" y=\"" << y + 7 << "\" font-size=\"" << (decade ? 22 : 16)
          << "\" text-anchor=\"end\">" << label(v) << "</text>\n";
    }
    s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
    const BenchRecord* any = nullptr;
    for (const BenchRecord& r : records)
        if (r.available) {
            any = &r;
            break;
        }
    s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 40
      << "\" font-size=\"24\" text-anchor=\"middle\">time per frame, ms (log; "
      << (any ? std::to_string(any->width) + "x" + std::to_string(any->height) + ", " +
                    std::to_string(any->threads) + " thread" + (any->threads == 1 ? "" : "s")
              : std::string())
      << ")</text>\n";
    s << "<text transform=\"translate(36," << top + ph / 2
      << ") rotate(-90)\" font-size=\"24\" text-anchor=\"middle\">RMS error against the exact sphere (log)</text>\n";

    // One line per method, then the points' labels (their slices), each where it covers no point
    // and no label placed before it (PlaceLabels), with a white halo over the lines.
    std::vector<LabelBox> points;
    std::vector<LabelSegment> segments;
    std::vector<PlotLabel> labels;
    std::vector<std::pair<int, std::string>> label_text;  // slices, colour
    double legend_y = top + 20;
    for (const auto& [method, colour] : methods) {
        auto it = lines.find(method);
        if (it == lines.end()) continue;
        std::vector<Point> pts = it->second;
        std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.slices < b.slices; });
        s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"3\" points=\"";
        for (const Point& p : pts) s << X(p.ms) << "," << Y(p.err) << " ";
        s << "\"/>\n";
        for (size_t i = 1; i < pts.size(); ++i)
            segments.push_back({X(pts[i - 1].ms), Y(pts[i - 1].err), X(pts[i].ms), Y(pts[i].err)});
        for (const Point& p : pts) {
            s << "<circle cx=\"" << X(p.ms) << "\" cy=\"" << Y(p.err) << "\" r=\"6\" fill=\"" << colour
              << "\"/>\n";
            points.push_back({X(p.ms) - 6, Y(p.err) - 6, X(p.ms) + 6, Y(p.err) + 6});
            constexpr double kDigit = 9;  // 15 px DejaVu Sans digits are about 0.6 em wide
            labels.push_back({X(p.ms), Y(p.err), kDigit * double(std::to_string(p.slices).size())});
            label_text.emplace_back(p.slices, colour);
        }
        const double lx = left + pw + 24;
        s << "<line x1=\"" << lx << "\" y1=\"" << legend_y << "\" x2=\"" << lx + 40 << "\" y2=\"" << legend_y
          << "\" stroke=\"" << colour << "\" stroke-width=\"4\"/>\n"
          << "<circle cx=\"" << lx + 20 << "\" cy=\"" << legend_y << "\" r=\"6\" fill=\"" << colour << "\"/>\n"
          << "<text x=\"" << lx + 52 << "\" y=\"" << legend_y + 8 << "\" font-size=\"22\">"
          << XmlEscape(method) << "</text>\n";
        legend_y += 40;
    }
    constexpr double kFont = 15;
    const std::vector<LabelPlace> places = DefaultLabelPlaces(kFont, 8);
    const std::vector<int> at = PlaceLabels(labels, kFont, places, points, {left, top, left + pw, top + ph}, segments);
    for (size_t i = 0; i < labels.size(); ++i) {
        const LabelPlace& pl = places[size_t(at[i])];
        s << "<text x=\"" << labels[i].x + pl.dx << "\" y=\"" << labels[i].y + pl.dy << "\" font-size=\"" << kFont
          << "\" fill=\"" << label_text[i].second << "\" text-anchor=\""
          << (pl.anchor == LabelAnchor::Start ? "start" : pl.anchor == LabelAnchor::End ? "end" : "middle")
          << "\" stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\">" << label_text[i].first << "</text>\n";
    }
    s << "<text x=\"" << left + pw + 24 << "\" y=\"" << legend_y + 10
      << "\" font-size=\"16\" fill=\"#444\">labels: slices</text>\n";
    s << "</svg>\n";
    return s.str();
}

}  // namespace shadelab
