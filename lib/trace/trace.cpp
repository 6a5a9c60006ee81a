#include "trace/trace.h"

#include <algorithm>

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

}  // namespace shadelab
