// The replay cursor over a Trace: which recorded event is "now", and stepping by event, pixel,
// span or polygon, forward and back. lib/ knows nothing of playback; this is the viewer's.
// Plain data and logic (no ImGui), so the script runner and the state dump use it too.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "trace/trace.h"

namespace shadelab::app {

enum class StepUnit { Event, Pixel, Span, Scanline, Polygon };
const char* StepUnitName(StepUnit unit);
std::optional<StepUnit> StepUnitFromName(const std::string& name);

// One active edge as the replay has seen it so far at the traced scanline.
struct ActiveEdge {
    int32_t polygon = -1, edge = -1;
    const Event* setup = nullptr;  // its EdgeSetup event, when recorded
    const Event* x_step = nullptr; // its latest EdgeStep of x (label x4, x5, x) at or before the cursor
    const Event* step = nullptr;   // its latest EdgeStep of the interpolated value (I4, N5 ...)
    bool current = false;          // the event under the cursor belongs to this edge
};

class Replay {
public:
    // Starts over on `trace` (not owned; must outlive the replay or the next Reset).
    void Reset(const Trace* trace);
    bool empty() const { return !trace_ || trace_->events.empty(); }
    int size() const { return trace_ ? int(trace_->events.size()) : 0; }
    int cursor() const { return cursor_; }   // index of the current event; -1 when empty
    const Trace* trace() const { return trace_; }
    const Event* current() const;

    void Seek(int index);  // clamped
    // Moves to the next (count > 0) or previous (count < 0) event of `unit`, |count| times.
    // Returns false when it ran out of events before finishing (cursor then at the first/last).
    bool Step(StepUnit unit, int count);
    bool AtEnd() const { return cursor_ >= size() - 1; }

    // Derived state at the cursor.
    int32_t CurrentPolygon() const;          // -1 before the first polygon
    const Event* CurrentSpan() const;        // the latest SpanSetup of the current polygon
    const Event* LatestOfKind(EventKind kind) const;  // the latest event of `kind` <= cursor
    // Pixel events at or before the cursor, by column of the traced scanline (nullptr: none).
    // Where several polygons wrote a column the latest that passed the depth test wins.
    const std::vector<const Event*>& ReplayedRow() const { return row_; }
    std::vector<ActiveEdge> ActiveEdges() const;
    // The Pixel event at (x, y), if recorded.
    int FindPixel(int x, int y) const;

private:
    void Recompute();

    const Trace* trace_ = nullptr;
    int cursor_ = -1;
    std::vector<const Event*> row_;
};

// Whether a Pixel event wrote its pixel (its note or operands say when the depth test failed).
// Whether event e is one pixel's value and depth test: a Pixel event, or a fast-Phong step in
// direct mode, which carries the pixel's colour and depth itself (in incremental mode a Pixel
// event follows each step, and the step alone is not one).
bool IsPixelEvent(const Event& e);
bool PixelWritten(const Event& e);
// The colour a Pixel event wrote (operand "color"/"colour"/"rgb", else a 3-vector result).
std::optional<Color> PixelColor(const Event& e);

}  // namespace shadelab::app
