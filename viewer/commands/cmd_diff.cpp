// `shadelab diff A.json B.json`: compares two trace files event by event and reports the first
// divergence ("scanline 37, span start x4: 12.5 against 12"), so a lecturer can check a
// student's renderer that writes the documented trace format against shadelab's.
// Exit 0 when the traces agree within --tolerance, 1 when they differ (or a file is bad).
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "commands/commands.h"
#include "core/error.h"
#include "trace/trace_json.h"

namespace shadelab::cli {
namespace {

std::string Number(double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string ValueText(const Value& v) {
    if (v.dim == 1) return Number(v[0]);
    return "(" + Number(v[0]) + ", " + Number(v[1]) + ", " + Number(v[2]) + ")";
}

bool Same(const Value& a, const Value& b, double tol) {
    if (a.dim != b.dim) return false;
    for (int i = 0; i < a.dim; ++i) {
        if (std::isnan(a[i]) && std::isnan(b[i])) continue;
        if (a[i] == b[i]) continue;  // equal infinities
        if (!(std::fabs(a[i] - b[i]) <= tol)) return false;
    }
    return true;
}

std::string KindWords(EventKind k) {
    switch (k) {
        case EventKind::PolygonBegin: return "polygon start";
        case EventKind::VertexShade: return "vertex shade";
        case EventKind::EdgeSetup: return "edge set-up";
        case EventKind::EdgeStep: return "edge step";
        case EventKind::SpanSetup: return "span start";
        case EventKind::Pixel: return "pixel";
        case EventKind::FastPhongSetup: return "fast Phong set-up";
        case EventKind::FastPhongStep: return "fast Phong step";
        case EventKind::GuardDecision: return "guard";
        case EventKind::PolygonEnd: return "polygon end";
        default: return "event";
    }
}

// "scanline 37", "pixel (12, 37)", "polygon 4": where an event happens.
std::string Where(const Event& e) {
    if (e.x >= 0 && e.y >= 0 && e.kind != EventKind::SpanSetup)
        return "pixel (" + std::to_string(e.x) + ", " + std::to_string(e.y) + ")";
    if (e.y >= 0) return "scanline " + std::to_string(e.y);
    if (e.polygon >= 0) return "polygon " + std::to_string(e.polygon) + (e.edge >= 0 ? " edge " + std::to_string(e.edge) : "");
    return "header";
}

std::string What(const Event& e) { return Where(e) + ", " + KindWords(e.kind) + " " + e.label; }

// The first difference between two events, or nothing.
std::optional<std::string> CompareEvents(const Event& a, const Event& b, double tol) {
    if (a.kind != b.kind || a.label != b.label)
        return Where(a) + ": " + KindWords(a.kind) + " " + a.label + " against " + KindWords(b.kind) + " " + b.label;
    if (a.polygon != b.polygon) return What(a) + ": polygon " + std::to_string(a.polygon) + " against " + std::to_string(b.polygon);
    if (a.y != b.y) return What(a) + ": scanline " + std::to_string(a.y) + " against " + std::to_string(b.y);
    if (a.x != b.x) return What(a) + ": x " + std::to_string(a.x) + " against " + std::to_string(b.x);
    if (a.edge != b.edge) return What(a) + ": edge " + std::to_string(a.edge) + " against " + std::to_string(b.edge);
    if (a.eq != b.eq)
        return What(a) + ": equation " + std::string(EqName(a.eq)) + " against " + std::string(EqName(b.eq));
    // Operands first (they explain the result), by name.
    for (const Operand& oa : a.AllOperands()) {
        const Operand* ob = b.Find(oa.name);
        if (!ob) return What(a) + ": operand " + oa.name + " missing in B";
        if (!Same(oa.value, ob->value, tol))
            return Where(a) + ", " + KindWords(a.kind) + " " + oa.name + ": " + ValueText(oa.value) + " against " +
                   ValueText(ob->value) + " (operand of " + a.label + ")";
    }
    for (const Operand& ob : b.AllOperands())
        if (!a.Find(ob.name)) return What(a) + ": operand " + ob.name + " missing in A";
    if (!Same(a.result, b.result, tol)) return What(a) + ": " + ValueText(a.result) + " against " + ValueText(b.result);
    if (a.has_direct && b.has_direct && !Same(a.direct, b.direct, tol))
        return What(a) + " (direct): " + ValueText(a.direct) + " against " + ValueText(b.direct);
    return std::nullopt;
}

}  // namespace

int RunDiff(const DiffArgs& args) {
    try {
        Trace a = ReadTraceJson(args.a);
        Trace b = ReadTraceJson(args.b);
        const double tol = args.tolerance;
        auto differ = [&](size_t index, const std::string& what) {
            std::printf("shadelab: traces differ at event %zu: %s\n", index, what.c_str());
            return 1;
        };
        if (a.width != b.width || a.height != b.height)
            return differ(0, "image size " + std::to_string(a.width) + "x" + std::to_string(a.height) + " against " +
                                 std::to_string(b.width) + "x" + std::to_string(b.height));
        if (a.y_down != b.y_down) return differ(0, "y direction (y_down) differs");
        size_t n = std::min(a.events.size(), b.events.size());
        for (size_t i = 0; i < n; ++i)
            if (auto d = CompareEvents(a.events[i], b.events[i], tol)) return differ(i, *d);
        if (a.events.size() != b.events.size()) {
            const Trace& longer = a.events.size() > b.events.size() ? a : b;
            return differ(n, std::string(a.events.size() > b.events.size() ? "B" : "A") + " ends after " +
                                 std::to_string(n) + " events; the other goes on with " + What(longer.events[n]));
        }
        // Ray trees: pixel by pixel, node by node.
        if (a.rays.size() != b.rays.size())
            return differ(n, std::to_string(a.rays.size()) + " ray trees against " + std::to_string(b.rays.size()));
        for (size_t i = 0; i < a.rays.size(); ++i) {
            const RayTree &ta = a.rays[i], &tb = b.rays[i];
            std::string px = "ray tree of pixel (" + std::to_string(ta.x) + ", " + std::to_string(ta.y) + ")";
            if (ta.x != tb.x || ta.y != tb.y || ta.nodes.size() != tb.nodes.size())
                return differ(n, px + ": " + std::to_string(ta.nodes.size()) + " rays against " + std::to_string(tb.nodes.size()) +
                                     " (pixel (" + std::to_string(tb.x) + ", " + std::to_string(tb.y) + "))");
            if (!Same(Value(ta.pixel), Value(tb.pixel), tol))
                return differ(n, px + ": " + ValueText(Value(ta.pixel)) + " against " + ValueText(Value(tb.pixel)));
            for (size_t k = 0; k < ta.nodes.size(); ++k) {
                const RayNode &ra = ta.nodes[k], &rb = tb.nodes[k];
                std::string ray = px + ", ray " + std::to_string(k) + " (" + std::string(RayKindName(ra.kind)) + ")";
                if (ra.kind != rb.kind || ra.hit != rb.hit || ra.object != rb.object)
                    return differ(n, ray + ": " + std::string(RayKindName(ra.kind)) + (ra.hit ? " hit object " + std::to_string(ra.object) : " missed") +
                                         " against " + std::string(RayKindName(rb.kind)) + (rb.hit ? " hit object " + std::to_string(rb.object) : " missed"));
                if (!Same(Value(double(ra.t)), Value(double(rb.t)), tol))
                    return differ(n, ray + " t: " + Number(ra.t) + " against " + Number(rb.t));
                if (!Same(Value(ra.contribution), Value(rb.contribution), tol))
                    return differ(n, ray + " contribution: " + ValueText(Value(ra.contribution)) + " against " +
                                         ValueText(Value(rb.contribution)));
            }
        }
        std::printf("shadelab: traces agree: %zu events and %zu ray trees within %s\n", a.events.size(), a.rays.size(),
                    Number(tol).c_str());
        return 0;
    } catch (const InputError& e) {
        return ReportError(e.what());
    }
}

}  // namespace shadelab::cli
