// Recorders: the policy the rasterizer and the ray tracer are templated on.
//
// NullRecorder is the default: kEnabled is false, so every `if constexpr (Rec::kEnabled)` in
// the hot loops compiles to nothing. TraceRecorder records only what its Selection asks for;
// the rasterizer asks it once per band of rows (bands with no selected row run the plain
// NullRecorder scanner), then once per polygon and once per span (never per pixel) whether to
// take the recording path, so the rest of the frame runs the plain loop.
#pragma once

#include <memory>
#include <memory_resource>
#include <span>
#include <utility>

#include "trace/trace.h"

namespace shadelab {

struct NullRecorder {
    static constexpr bool kEnabled = false;
    bool WantsPolygon(int32_t) const { return false; }
    bool WantsScanline(int) const { return false; }
    bool WantsRows(int, int) const { return false; }
    bool WantsPixel(int, int) const { return false; }
    void Add(Event&&) {}
    void AddPolygon(TracePolygon&&) {}
    void AddRayTree(RayTree&&) {}
};

class TraceRecorder {
public:
    static constexpr bool kEnabled = true;

    explicit TraceRecorder(Selection selection)
        : arena_(std::make_shared<std::pmr::monotonic_buffer_resource>(kArenaFirstBlock)) {
        trace_.selection = std::move(selection);
        trace_.arena = arena_;
    }

    bool WantsPolygon(int32_t id) const { return trace_.selection.WantsPolygon(id); }
    bool WantsScanline(int y) const { return trace_.selection.WantsScanline(y); }
    bool WantsRows(int y0, int y1) const { return trace_.selection.WantsRows(y0, y1); }
    bool WantsPixel(int x, int y) const { return trace_.selection.WantsPixel(x, y); }

    void Add(Event&& e) { trace_.events.push_back(std::move(e)); }
    // A new event at the end of the trace, to be filled in place (no copy, no move). The
    // reference holds until the next event is added.
    // Its operands go to the trace's arena.
    Event& NewEvent() { return trace_.events.emplace_back(arena_.get()); }
    // Operands several events have in common (Event::shared), laid out once in the arena.
    std::span<const Operand> Share(std::span<const Operand> ops) {
        auto* p = static_cast<Operand*>(arena_->allocate(ops.size() * sizeof(Operand), alignof(Operand)));
        std::uninitialized_copy(ops.begin(), ops.end(), p);
        return {p, ops.size()};
    }
    void AddPolygon(TracePolygon&& p) { trace_.polygons.push_back(std::move(p)); }
    void AddRayTree(RayTree&& t) { trace_.rays.push_back(std::move(t)); }

    Trace& trace() { return trace_; }
    Trace Take() { return std::move(trace_); }

private:
    // A recorded Gouraud scanline of bench-sphere is about 600 KB of operands; the arena's
    // blocks double from this one (memory not touched is not committed).
    static constexpr size_t kArenaFirstBlock = size_t(1) << 20;
    std::shared_ptr<std::pmr::monotonic_buffer_resource> arena_;
    Trace trace_;
};

}  // namespace shadelab
