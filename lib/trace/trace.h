// The event model shared by the rasterizer, the ray tracer, the viewer, the lessons and `diff`.
//
// A Trace is what a recorder captured of one render: a header, the polygons touched (their
// screen-space vertices, for overlays), a flat list of Events in the order they were computed,
// and for ray-traced pixels their RayTrees. Every Event names the equation it evaluates, its
// operands (by the lecture's symbols: "y4", "y1", "I1", ...) and its result, so the viewer can
// print "I4 = (y4 - y2)/(y1 - y2)*I1 + (y1 - y4)/(y1 - y2)*I2 = 0.4125" and a test can
// recompute every equation from its operands.
//
// lib/ knows nothing of playback: the viewer owns the replay cursor over `events`.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/math.h"

namespace shadelab {

// The equations of ../shared/seed/shading-models.md, plus the steps around them.
enum class Eq : uint8_t {
    None,
    Eq14_37,  // vertex normal: normalized sum of adjacent face normals
    Eq14_38,  // edge intensity at a scanline from I1, I2
    Eq14_39,  // span intensity at x from I4, I5
    Eq14_40,  // edge intensity at y (general form)
    Eq14_41,  // incremental step to the next scanline
    Eq14_42,  // normal interpolation along an edge
    Eq14_43,  // N = Ax + By + C over a triangle
    Eq14_44,  // the three vertex conditions that give A, B, C
    Eq14_45,  // diffuse from the interpolated normal
    Eq14_46,  // (ax + by + c) / sqrt(dx^2 + exy + fy^2 + gx + hy + i)
    Eq14_47,  // a = L.A/|L| and the other dot products
    Eq14_48,  // T5 x^2 + T4 xy + T3 y^2 + T2 x + T1 y + T0
    Illumination,  // I = k_a I_a + sum f(d) I_l (k_d N.L + k_s spec)
    DepthTest,     // z < zbuffer(x, y)
    FillRule,      // pixel-centre sample and the top-left rule
    Count
};
// "14-38", "illumination", ... (stable strings used in the JSON files).
std::string_view EqName(Eq eq);
Eq EqFromName(std::string_view name);  // Eq::Count when unknown

enum class EventKind : uint8_t {
    PolygonBegin,    // a polygon starts: its id, vertex count
    VertexShade,     // Gouraud: illumination at a vertex (Eq 14-37 normal, then the model)
    EdgeSetup,       // an edge enters the edge table: end points, values, increments
    EdgeStep,        // an active edge at scanline y: x, its value (incremental and direct)
    SpanSetup,       // a span on scanline y: x4, x5, I4/I5 or N4/N5, increments
    Pixel,           // a pixel: x, y, interpolated value, colour, depth, depth-test outcome
    FastPhongSetup,  // A, B, C, a..i, T0..T5, the frame origin, the guard's estimate
    FastPhongStep,   // a forward-difference step: f, delta, exact value beside it
    GuardDecision,   // fast Phong: accepted, subdivided or fell back to exact Phong
    PolygonEnd,      // a polygon is done (pixels written, skipped as degenerate, culled)
    Count
};
std::string_view EventKindName(EventKind kind);
EventKind EventKindFromName(std::string_view name);  // EventKind::Count when unknown

// A scalar or an RGB / xyz triple.
struct Value {
    std::array<double, 3> v{0.0, 0.0, 0.0};
    uint8_t dim = 1;  // 1 or 3

    Value() = default;
    Value(double s) : v{s, 0.0, 0.0}, dim(1) {}  // NOLINT: implicit on purpose
    Value(const Vec3& c) : v{c.x, c.y, c.z}, dim(3) {}  // NOLINT
    Value(const DVec3& c) : v{c.x, c.y, c.z}, dim(3) {}  // NOLINT
    double operator[](int i) const { return v[i]; }
    Vec3 vec3() const { return Vec3(float(v[0]), float(v[1]), float(v[2])); }
};

// A short name kept inline, without an allocation: the lecture's symbols ("y4", "dIdx",
// "zbuffer"). A pixel event has a dozen operands and a recorded scanline a thousand events, so
// std::string's construction was a third of the cost of recording (docs/hardening.md).
class Symbol {
public:
    static constexpr size_t kCapacity = 15;

    constexpr Symbol() = default;
    // Always inlined, so that a literal's length is known where it is recorded and its name
    // becomes two stores (out of line, with strlen, it was a quarter of a recorded pixel's cost).
    [[gnu::always_inline]] constexpr Symbol(const char* s) : Symbol(std::string_view(s)) {}  // NOLINT: implicit on purpose
    Symbol(const std::string& s) : Symbol(std::string_view(s)) {}  // NOLINT
    [[gnu::always_inline]] constexpr Symbol(std::string_view s) {  // NOLINT
        if (s.size() > kCapacity) [[unlikely]] TooLong(s);
        size_ = uint8_t(s.size());
        std::copy_n(s.data(), s.size(), chars_);
    }
    operator std::string_view() const { return {chars_, size_}; }  // NOLINT
    std::string_view view() const { return {chars_, size_}; }
    const char* data() const { return chars_; }  // not NUL-terminated: use size()
    std::string str() const { return std::string(chars_, size_); }
    size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    friend bool operator==(const Symbol& a, const Symbol& b) { return a.view() == b.view(); }
    friend bool operator==(const Symbol& a, std::string_view b) { return a.view() == b; }
    friend bool operator==(const Symbol& a, const char* b) { return a.view() == std::string_view(b); }
    friend bool operator==(const Symbol& a, const std::string& b) { return a.view() == std::string_view(b); }
    friend std::string operator+(const std::string& a, const Symbol& b) { return a + std::string(b.view()); }
    friend std::string operator+(const Symbol& a, const std::string& b) { return a.str() + b; }
    friend std::string operator+(const char* a, const Symbol& b) { return std::string(a) + b.str(); }
    friend std::string operator+(const Symbol& a, const char* b) { return a.str() + b; }

private:
    [[noreturn, gnu::cold, gnu::noinline]] static void TooLong(std::string_view s) {
        throw std::length_error("a name longer than 15 characters: " + std::string(s));
    }
    char chars_[kCapacity] = {};
    uint8_t size_ = 0;
};

struct Operand {
    Symbol name;  // the lecture's symbol: "y4", "I1", "x5", "dIdx", "N1", "T0" ...
    Value value;

    Operand() = default;
    // Each member made from its argument, so that emplace_back("z", z) builds the operand in place
    // (C++20's parenthesized aggregate initialization would do it, but clang 14, which builds the
    // fuzz targets, lacks it).
    template <class N, class V>
    Operand(N&& n, V&& v) : name(std::forward<N>(n)), value(std::forward<V>(v)) {}  // NOLINT: implicit on purpose
};

// An event's operands. A recorder puts them in its trace's arena (Trace::arena): a recorded
// scanline is a thousand events, and with one allocation from the heap for each, recording
// bench-sphere's row 512 took 150-170 us of a Gouraud frame; from the arena, 110 (docs/bench.md).
// Events made elsewhere (read from JSON, built by a test) use the heap as a std::vector would; a
// copy of an event always does.
using OperandList = std::pmr::vector<Operand>;

struct Event {
    Event() = default;
    // An event whose operands live in `arena` (which must outlive the event: see Trace::arena).
    explicit Event(std::pmr::memory_resource* arena) : operands(arena), note(arena) {}
    // A copy owns all its operands: the shared ones are copied into its own list, before the
    // others (`shared` is empty in a copy, so it can outlive the trace it came from).
    Event(const Event& o);
    Event& operator=(const Event& o);
    Event(Event&&) noexcept = default;
    Event& operator=(Event&&) noexcept = default;
    ~Event() = default;

    EventKind kind = EventKind::Pixel;
    Eq eq = Eq::None;
    int32_t polygon = -1;  // global polygon id (see Trace::polygons)
    int32_t edge = -1;     // edge id within the polygon, where it applies
    int32_t x = -1, y = -1;  // pixel column / scanline, where they apply
    std::string label;     // what the result is: "I4", "Ip", "x4", "N", "pixel" ...
    // The operands, in two parts: `shared` are those this event has in common with others, laid
    // out once in the trace's arena (a recorded pixel's span: x4, x5, I4, I5, dI/dx, I0 ...), and
    // `operands` its own (the pixel's xp, z, colour ...). Find() looks in both; AllOperands()
    // lists them, shared first.
    std::span<const Operand> shared;
    OperandList operands;
    Value result;
    // Incremental steps also carry the direct formula's value, so their difference shows.
    bool has_direct = false;
    Value direct;
    std::pmr::string note; // short free text: "z test failed", "subdivided: spread 31 deg"
                           // (up to 15 characters inline; longer ones in the arena, as operands)

    const Operand* Find(std::string_view name) const {
        for (const Operand& o : operands)
            if (o.name == name) return &o;
        for (const Operand& o : shared)
            if (o.name == name) return &o;
        return nullptr;
    }
    size_t OperandCount() const { return shared.size() + operands.size(); }
    // All operands, shared first (a copy, for printing and writing).
    std::vector<Operand> AllOperands() const {
        std::vector<Operand> all(shared.begin(), shared.end());
        all.insert(all.end(), operands.begin(), operands.end());
        return all;
    }
};

// A polygon as the rasterizer saw it after transform, clipping and viewport mapping.
struct TracePolygon {
    int32_t id = -1;          // global polygon id: faces of all objects numbered in order
    int32_t object = -1;
    int32_t face = -1;        // face index within the object's mesh
    std::vector<Vec3> screen; // (x, y, z) per vertex, pixels, y as in Trace::y_down
    std::vector<Vec3> values; // per vertex: intensity (Gouraud) or normal (Phong), if any
};

// Ray tracing: the tree of rays behind one pixel.
enum class RayKind : uint8_t { Primary, Shadow, Reflection, Refraction };
std::string_view RayKindName(RayKind kind);

struct RayNode {
    int32_t id = 0, parent = -1;
    RayKind kind = RayKind::Primary;
    int32_t depth = 0;
    Vec3 origin{0.0f}, direction{0.0f};
    bool hit = false;
    float t = 0.0f;
    int32_t object = -1, primitive = -1;  // object index, and polygon / shape within it
    Vec3 point{0.0f}, normal{0.0f};
    int32_t light = -1;          // shadow rays: which light (and sample)
    int32_t light_sample = -1;
    float visibility = 1.0f;     // shadow rays: 1 reached the light, 0 blocked
    Color weight{1.0f};          // throughput from the eye to this ray
    Color contribution{0.0f};    // what this node adds to the pixel (already times weight)
    std::string note;            // "ambient + 2 lights", "total internal reflection" ...
};

struct RayTree {
    int32_t x = -1, y = -1;
    Color pixel{0.0f};           // the rendered value: the sum of the contributions
    std::vector<RayNode> nodes;  // nodes[0] is the primary ray (or the first of the subsamples)
};

// Whitted's recursion at the primary hit, read off a recorded ray tree: the pixel is the local
// illumination there (its ambient term and the lights its shadow rays reach) plus k_r times what
// the reflected ray brings back plus k_t times what the refracted ray brings back. Each part is
// the sum of its subtree's contributions, which the ray tracer has already weighted by the
// reflectivities and transparencies along the path (RayNode::weight), so local + reflected +
// refracted is the pixel. With several primary rays (supersampling) the parts sum over all of
// them and k_r, k_t stay zero (each primary has its own). Node parents are indices into
// tree.nodes, parents before children (as the ray tracer records them); a node whose parent is
// not an earlier node counts as local.
struct WhittedSplit {
    Color local{0.0f}, reflected{0.0f}, refracted{0.0f};  // each as it adds to the pixel
    Color k_r{0.0f}, k_t{0.0f};  // the reflected and refracted rays' weights over the primary's
    Color I_r{0.0f}, I_t{0.0f};  // what those rays bring back, before k_r and k_t (0 where k is)
    int reflection = -1, refraction = -1;  // the primary's reflected and refracted rays (node ids)
    int local_rays = 0, reflected_rays = 0, refracted_rays = 0;  // nodes in each part
    int primaries = 0;
    Color Sum() const { return local + reflected + refracted; }
};
WhittedSplit SplitAtPrimaryHit(const RayTree& tree);

// What a recorder selects. Empty selection means nothing; the fields combine with AND.
struct Selection {
    int scanline_min = 0, scanline_max = -1;   // inclusive range; empty when max < min
    int rect_x0 = 0, rect_y0 = 0, rect_x1 = -1, rect_y1 = -1;  // inclusive pixel rectangle
    std::vector<int32_t> polygons;             // empty = all polygons

    static Selection Scanline(int y) { Selection s; s.scanline_min = s.scanline_max = y; return s; }
    static Selection Pixel(int x, int y) { return Rect(x, y, x, y); }
    static Selection Rect(int x0, int y0, int x1, int y1) {
        Selection s;
        s.scanline_min = y0; s.scanline_max = y1;
        s.rect_x0 = x0; s.rect_y0 = y0; s.rect_x1 = x1; s.rect_y1 = y1;
        return s;
    }
    bool HasRect() const { return rect_x1 >= rect_x0; }
    bool WantsScanline(int y) const { return y >= scanline_min && y <= scanline_max; }
    // Whether any scanline of [y0, y1) is wanted.
    bool WantsRows(int y0, int y1) const {
        return scanline_max >= scanline_min && scanline_max >= y0 && scanline_min < y1;
    }
    bool WantsPixel(int x, int y) const {
        return WantsScanline(y) && (!HasRect() || (x >= rect_x0 && x <= rect_x1));
    }
    bool WantsPolygon(int32_t id) const {  // (inline: the set-up asks it of every face)
        return polygons.empty() || std::find(polygons.begin(), polygons.end(), id) != polygons.end();
    }
};

struct Trace {
    // The memory recorded events keep their operands in (null for a trace read from a file).
    // Declared first so that it outlives `events`; an event moved out of a trace must not outlive
    // the trace (copy it instead).
    std::shared_ptr<std::pmr::memory_resource> arena;
    // Header
    int format_version = 1;
    std::string scene;        // scene name or file
    std::string shading;      // "gouraud", "raytrace", ...
    int width = 0, height = 0;
    bool y_down = true;       // y = 0 is the top row (the image files' convention)
    std::string interpolation = "screen";  // "screen" or "perspective"
    Selection selection;
    // Body
    std::vector<TracePolygon> polygons;
    std::vector<Event> events;
    std::vector<RayTree> rays;
};

}  // namespace shadelab
