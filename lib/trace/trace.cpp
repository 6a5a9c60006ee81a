#include "trace/trace.h"

#include <algorithm>
#include <vector>

namespace shadelab {

namespace {
constexpr std::string_view kEqNames[] = {
    "none",  "14-37", "14-38", "14-39", "14-40", "14-41", "14-42",        "14-43",
    "14-44", "14-45", "14-46", "14-47", "14-48", "illumination", "depth-test", "fill-rule"};
static_assert(std::size(kEqNames) == size_t(Eq::Count));

constexpr std::string_view kKindNames[] = {
    "polygon-begin", "vertex-shade",     "edge-setup",     "edge-step",    "span-setup",
    "pixel",         "fast-phong-setup", "fast-phong-step", "guard-decision", "polygon-end"};
static_assert(std::size(kKindNames) == size_t(EventKind::Count));

constexpr std::string_view kRayKindNames[] = {"primary", "shadow", "reflection", "refraction"};
}  // namespace

Event::Event(const Event& o) { *this = o; }

Event& Event::operator=(const Event& o) {
    if (this == &o) return *this;
    kind = o.kind; eq = o.eq; polygon = o.polygon; edge = o.edge; x = o.x; y = o.y;
    label = o.label;
    // All of o's operands, shared first (AllOperands' order), into this event's own list. (o's
    // shared operands live in its trace's arena, never in this event's list.)
    operands.clear();
    operands.reserve(o.OperandCount());
    operands.insert(operands.end(), o.shared.begin(), o.shared.end());
    operands.insert(operands.end(), o.operands.begin(), o.operands.end());
    shared = {};
    result = o.result; has_direct = o.has_direct; direct = o.direct;
    note = o.note;
    return *this;
}

std::string_view EqName(Eq eq) { return kEqNames[size_t(eq) < size_t(Eq::Count) ? size_t(eq) : 0]; }

Eq EqFromName(std::string_view name) {
    for (size_t i = 0; i < size_t(Eq::Count); ++i)
        if (kEqNames[i] == name) return Eq(i);
    return Eq::Count;
}

std::string_view EventKindName(EventKind kind) {
    return size_t(kind) < size_t(EventKind::Count) ? kKindNames[size_t(kind)] : "unknown";
}

EventKind EventKindFromName(std::string_view name) {
    for (size_t i = 0; i < size_t(EventKind::Count); ++i)
        if (kKindNames[i] == name) return EventKind(i);
    return EventKind::Count;
}

std::string_view RayKindName(RayKind kind) { return kRayKindNames[size_t(kind) & 3]; }

WhittedSplit SplitAtPrimaryHit(const RayTree& tree) {
    WhittedSplit w;
    const std::vector<RayNode>& nodes = tree.nodes;
    // Each node's part, in one pass (parents come first): a primary ray and its shadow rays are
    // local; a primary's reflected or refracted ray starts that part; any other node is in its
    // parent's part.
    enum Part : uint8_t { kLocal, kReflected, kRefracted };
    std::vector<Part> part(nodes.size(), kLocal);
    auto earlier = [&](size_t i) { return nodes[i].parent >= 0 && size_t(nodes[i].parent) < i; };
    for (size_t i = 0; i < nodes.size(); ++i) {
        const RayNode& n = nodes[i];
        if (n.kind == RayKind::Primary) {
            ++w.primaries;
        } else if (earlier(i)) {
            const RayNode& parent = nodes[size_t(n.parent)];
            part[i] = parent.kind != RayKind::Primary ? part[size_t(n.parent)]
                      : n.kind == RayKind::Reflection ? kReflected
                      : n.kind == RayKind::Refraction ? kRefracted
                                                      : kLocal;
        }
        (part[i] == kReflected ? w.reflected : part[i] == kRefracted ? w.refracted : w.local) += n.contribution;
        ++(part[i] == kReflected ? w.reflected_rays : part[i] == kRefracted ? w.refracted_rays : w.local_rays);
    }
    if (w.primaries != 1) return w;
    // k: the ray's weight over the primary's, per channel; I = the part over k.
    auto ratio = [](const Color& a, const Color& b) {
        return Color(b.r > 0.0f ? a.r / b.r : 0.0f, b.g > 0.0f ? a.g / b.g : 0.0f, b.b > 0.0f ? a.b / b.b : 0.0f);
    };
    for (size_t i = 0; i < nodes.size(); ++i) {
        const RayNode& n = nodes[i];
        if (!earlier(i) || nodes[size_t(n.parent)].kind != RayKind::Primary) continue;
        const Color k = ratio(n.weight, nodes[size_t(n.parent)].weight);
        if (n.kind == RayKind::Reflection) { w.k_r = k; w.I_r = ratio(w.reflected, k); w.reflection = n.id; }
        if (n.kind == RayKind::Refraction) { w.k_t = k; w.I_t = ratio(w.refracted, k); w.refraction = n.id; }
    }
    return w;
}

}  // namespace shadelab
