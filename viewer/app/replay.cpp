#include "app/replay.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>

namespace shadelab::app {

namespace {
constexpr const char* kUnitNames[] = {"event", "pixel", "span", "scanline", "polygon"};

// The event kind that starts each unit (Scanline is handled by the app: it re-records).
EventKind UnitKind(StepUnit unit) {
    switch (unit) {
        case StepUnit::Span: return EventKind::SpanSetup;
        case StepUnit::Polygon: return EventKind::PolygonBegin;
        default: return EventKind::Count;
    }
}
}  // namespace

const char* StepUnitName(StepUnit unit) { return kUnitNames[int(unit)]; }

std::optional<StepUnit> StepUnitFromName(const std::string& name) {
    for (int i = 0; i < 5; ++i)
        if (name == kUnitNames[i]) return StepUnit(i);
    if (name == "event" || name == "events") return StepUnit::Event;
    if (name == "pixels") return StepUnit::Pixel;
    if (name == "spans") return StepUnit::Span;
    if (name == "scanlines") return StepUnit::Scanline;
    if (name == "polygons") return StepUnit::Polygon;
    return std::nullopt;
}

void Replay::Reset(const Trace* trace) {
    trace_ = trace;
    cursor_ = empty() ? -1 : 0;
    Recompute();
}

const Event* Replay::current() const {
    return (trace_ && cursor_ >= 0 && cursor_ < size()) ? &trace_->events[cursor_] : nullptr;
}

void Replay::Seek(int index) {
    if (empty()) return;
    cursor_ = std::clamp(index, 0, size() - 1);
    Recompute();
}

bool Replay::Step(StepUnit unit, int count) {
    if (empty() || count == 0) return !empty();
    const auto& ev = trace_->events;
    const int dir = count > 0 ? 1 : -1;
    int c = cursor_;
    bool ok = true;
    for (int n = 0; n < std::abs(count); ++n) {
        int i = c + dir;
        if (unit == StepUnit::Pixel) {
            while (i >= 0 && i < size() && !IsPixelEvent(ev[i])) i += dir;
        } else if (unit != StepUnit::Event) {
            const EventKind kind = UnitKind(unit);
            while (i >= 0 && i < size() && ev[i].kind != kind) i += dir;
        }
        if (i < 0 || i >= size()) {  // ran out: stop at the first or the last event
            c = dir > 0 ? size() - 1 : 0;
            ok = false;
            break;
        }
        c = i;
    }
    cursor_ = c;
    Recompute();
    return ok;
}

int32_t Replay::CurrentPolygon() const {
    if (empty()) return -1;
    for (int i = cursor_; i >= 0; --i)
        if (trace_->events[i].polygon >= 0) return trace_->events[i].polygon;
    return -1;
}

const Event* Replay::LatestOfKind(EventKind kind) const {
    if (empty()) return nullptr;
    for (int i = cursor_; i >= 0; --i)
        if (trace_->events[i].kind == kind) return &trace_->events[i];
    return nullptr;
}

const Event* Replay::CurrentSpan() const {
    if (empty()) return nullptr;
    const int32_t poly = CurrentPolygon();
    for (int i = cursor_; i >= 0; --i) {
        const Event& e = trace_->events[i];
        if (e.polygon != poly && e.polygon >= 0) return nullptr;
        if (e.kind == EventKind::PolygonBegin) return nullptr;
        if (e.kind == EventKind::SpanSetup) return &e;
    }
    return nullptr;
}

std::vector<ActiveEdge> Replay::ActiveEdges() const {
    std::vector<ActiveEdge> out;
    if (empty()) return out;
    std::map<std::pair<int32_t, int32_t>, size_t> index;
    const Event* cur = current();
    for (int i = 0; i <= cursor_; ++i) {
        const Event& e = trace_->events[i];
        if (e.kind != EventKind::EdgeSetup && e.kind != EventKind::EdgeStep) continue;
        auto key = std::make_pair(e.polygon, e.edge);
        auto it = index.find(key);
        if (it == index.end()) {
            it = index.emplace(key, out.size()).first;
            out.push_back(ActiveEdge{e.polygon, e.edge});
        }
        ActiveEdge& a = out[it->second];
        if (e.kind == EventKind::EdgeSetup) a.setup = &e;
        else if (!e.label.empty() && e.label[0] == 'x') a.x_step = &e;
        else a.step = &e;
    }
    for (ActiveEdge& a : out)
        a.current = cur && cur->edge >= 0 && cur->polygon == a.polygon && cur->edge == a.edge;
    return out;
}

int Replay::FindPixel(int x, int y) const {
    if (!trace_) return -1;
    for (int i = 0; i < size(); ++i) {
        const Event& e = trace_->events[i];
        if (IsPixelEvent(e) && e.x == x && e.y == y) return i;
    }
    return -1;
}

void Replay::Recompute() {
    row_.assign(trace_ ? size_t(std::max(trace_->width, 0)) : 0, nullptr);
    if (empty()) return;
    for (int i = 0; i <= cursor_; ++i) {
        const Event& e = trace_->events[i];
        if (!IsPixelEvent(e) || e.x < 0 || e.x >= int(row_.size())) continue;
        if (PixelWritten(e) || !row_[e.x]) row_[e.x] = &e;
    }
}

bool IsPixelEvent(const Event& e) {
    return e.kind == EventKind::Pixel || (e.kind == EventKind::FastPhongStep && e.Find("colour"));
}

bool PixelWritten(const Event& e) {
    if (const Operand* o = e.Find("depth_pass")) return o->value[0] != 0.0;
    if (const Operand* o = e.Find("written")) return o->value[0] != 0.0;
    return e.note.find("fail") == std::string::npos && e.note.find("hidden") == std::string::npos;
}

std::optional<Color> PixelColor(const Event& e) {
    for (const char* name : {"color", "colour", "rgb", "I_rgb"})
        if (const Operand* o = e.Find(name); o && o->value.dim == 3) return o->value.vec3();
    if (e.result.dim == 3) return e.result.vec3();
    if (e.result.dim == 1) return Color(float(e.result[0]));
    return std::nullopt;
}

}  // namespace shadelab::app
