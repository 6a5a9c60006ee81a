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
    // Which part each node's contribution belongs to: the primary's own (and its shadow rays'),
    // or the subtree of its reflected or refracted ray. A node is placed by its ancestor one
    // level below a primary ray; nodes are found by id (parents before children, but an id is
    // not assumed to be the index).
    enum Part : int8_t { kLocal, kReflected, kRefracted };
    auto index_of = [&](int32_t id) -> int {
        if (id >= 0 && size_t(id) < nodes.size() && nodes[size_t(id)].id == id) return id;
        for (size_t i = 0; i < nodes.size(); ++i)
            if (nodes[i].id == id) return int(i);
        return -1;
    };
    for (size_t i = 0; i < nodes.size(); ++i) {
        // Up the chain to the node whose parent is a primary ray (at most the tree's depth).
        int at = int(i);
        int8_t p = kLocal;
        for (int guard = 0; at >= 0 && guard <= int(nodes.size()); ++guard) {
            const RayNode& n = nodes[size_t(at)];
            if (n.kind == RayKind::Primary || n.parent < 0) { p = kLocal; break; }
            const int parent = index_of(n.parent);
            if (parent < 0) { p = kLocal; break; }
            if (nodes[size_t(parent)].kind == RayKind::Primary) {
                p = n.kind == RayKind::Reflection ? kReflected : n.kind == RayKind::Refraction ? kRefracted : kLocal;
                break;
            }
            at = parent;
        }
        const RayNode& n = nodes[i];
        if (n.kind == RayKind::Primary) ++w.primaries;
        Color& sum = p == kReflected ? w.reflected : p == kRefracted ? w.refracted : w.local;
        int& count = p == kReflected ? w.reflected_rays : p == kRefracted ? w.refracted_rays : w.local_rays;
        sum += n.contribution;
        ++count;
    }
    if (w.primaries != 1) return w;
    for (const RayNode& n : nodes) {
        const int parent = n.parent >= 0 ? index_of(n.parent) : -1;
        if (parent < 0 || nodes[size_t(parent)].kind != RayKind::Primary) continue;
        const Color pw = nodes[size_t(parent)].weight;
        const Color k(pw.r > 0.0f ? n.weight.r / pw.r : 0.0f, pw.g > 0.0f ? n.weight.g / pw.g : 0.0f,
                      pw.b > 0.0f ? n.weight.b / pw.b : 0.0f);
        if (n.kind == RayKind::Reflection) { w.k_r = k; w.reflection = n.id; }
        if (n.kind == RayKind::Refraction) { w.k_t = k; w.refraction = n.id; }
    }
    return w;
}

}  // namespace shadelab
