#include "app/state_dump.h"

#include <nlohmann/json.hpp>

#include "app/actions.h"
#include "app/equation_text.h"
#include "app/panels.h"
#include "core/atomic_file.h"

namespace shadelab::app {

namespace {
using nlohmann::json;

json ToJson(const Value& v) {
    if (v.dim != 3) return v[0];
    return json::array({v[0], v[1], v[2]});
}
json ToJson(const Color& c) { return json::array({c.x, c.y, c.z}); }
}  // namespace

std::string DumpState(const AppState& s) {
    json j;
    j["target"] = s.target;
    j["scene"] = s.scene ? s.scene->name : "";
    j["lesson"] = s.lesson ? s.lesson->id : "";
    j["lesson_step"] = s.lesson_step;
    j["shading"] = std::string(ShadingName(s.options.shading));
    j["width"] = s.options.width;
    j["height"] = s.options.height;
    j["span_eval"] = std::string(SpanEvalName(s.options.span_eval));
    j["interpolation"] = std::string(InterpolationName(s.options.interpolation));
    j["tab"] = SideTabName(s.tab);
    j["text_size"] = s.text_size;
    j["clipboard"] = s.clipboard;
    j["font_px"] = UiFonts().ui ? double(UiFonts().ui->FontSize) : 0.0;  // the text's height in pixels
    j["ray_frame"] = s.orbit.frame_rays ? "rays" : "scene";
    j["scanline"] = s.scanline;
    j["render_error"] = s.render_error;
    {
        // Fast Phong's form and guard, and what the guard decided in the frame on screen.
        json fp;
        fp["form"] = std::string(FastPhongFormName(s.options.fast_phong));
        fp["guard_tolerance_levels"] = double(s.options.fast_phong_tolerance) * 255.0;
        if (s.frame && s.frame->stats.shading == "fast-phong") {
            const RenderStats& st = s.frame->stats;
            fp["accepted"] = st.fast_phong_accepted;
            fp["quads"] = st.fast_phong_quads;
            fp["subdivided"] = st.fast_phong_subdivided;
            fp["fallback"] = st.fast_phong_fallback;
            fp["small"] = st.fast_phong_small;
            fp["unsplit"] = st.fast_phong_unsplit;
            fp["clamped"] = st.fast_phong_clamped;
            fp["highlight"] = st.fast_phong_highlight;
        }
        j["fast_phong"] = fp;
    }

    if (const Event* e = s.replay.current()) {
        json st;
        st["index"] = s.replay.cursor();
        st["count"] = s.replay.size();
        st["kind"] = std::string(EventKindName(e->kind));
        st["eq"] = std::string(EqName(e->eq));
        st["label"] = e->label;
        st["polygon"] = e->polygon;
        st["edge"] = e->edge;
        st["x"] = e->x;
        st["y"] = e->y;
        json ops = json::array();
        for (const Operand& o : e->AllOperands()) ops.push_back({{"name", o.name}, {"value", ToJson(o.value)}});
        st["operands"] = ops;
        st["result"] = ToJson(e->result);
        st["has_direct"] = e->has_direct;
        if (e->has_direct) st["direct"] = ToJson(e->direct);
        st["note"] = e->note;
        const EquationText t = FormatEquation(*e);
        st["symbolic"] = t.symbolic;
        st["numeric"] = t.numeric;
        j["step"] = st;
    } else {
        j["step"] = nullptr;
    }

    json px;
    px["x"] = s.pick_x;
    px["y"] = s.pick_y;
    if (auto c = PickedRasterColor(s)) px["raster_color"] = ToJson(*c);
    else px["raster_color"] = nullptr;
    if (s.frame && s.frame->framebuffer && s.pick_x >= 0 && s.pick_x < s.frame->framebuffer->width() &&
        s.pick_y >= 0 && s.pick_y < s.frame->framebuffer->height())
        px["polygon"] = s.frame->framebuffer->polygon[size_t(s.pick_y) * s.frame->framebuffer->width() + s.pick_x];
    else
        px["polygon"] = nullptr;
    if (auto c = MethodColor(s, Shading::Raytrace)) px["ray_color"] = ToJson(*c);
    else px["ray_color"] = nullptr;
    json methods = json::object();
    for (Shading m : AllMethods())
        if (auto c = MethodColor(s, m)) methods[std::string(ShadingName(m))] = ToJson(*c);
    px["methods"] = methods;
    // Under ray tracing, what the equation panel shows: Whitted's I = I_local + k_r I_r + k_t I_t
    // at the primary hit, each part as it adds to the pixel.
    const RayTree* tree = RayTracedPick(s);
    if (tree) {
        const WhittedSplit w = SplitAtPrimaryHit(*tree);
        px["whitted"] = {{"local", ToJson(w.local)},         {"reflected", ToJson(w.reflected)},
                         {"refracted", ToJson(w.refracted)}, {"k_r", ToJson(w.k_r)},
                         {"k_t", ToJson(w.k_t)},             {"sum", ToJson(w.Sum())},
                         {"rendered", ToJson(tree->pixel)},  {"primaries", w.primaries},
                         {"rays", {w.local_rays, w.reflected_rays, w.refracted_rays}}};
    } else {
        px["whitted"] = nullptr;
    }
    j["pixel"] = px;

    // Classroom mode: the open question (a step's label, or under ray tracing the picked pixel's
    // I), whether its answer is hidden, and the last reveal.
    const ClassroomState& c = s.classroom;
    json cl;
    cl["enabled"] = c.enabled;
    const Event* step = s.replay.current();
    const RayTree* question = RayQuestion(s);
    cl["question"] = question ? json("I") : step ? json(step->label) : json(nullptr);
    cl["hidden"] = question ? RayAnswerHidden(s, *question) : StepAnswerHidden(s);
    cl["last_label"] = c.last_label.empty() ? json(nullptr) : json(c.last_label);
    cl["last_truth"] = c.last_truth;
    cl["last_guess"] = c.has_last ? json(c.last_guess) : json(nullptr);
    cl["predictions"] = c.predictions;
    j["classroom"] = cl;

    json t;
    t["frames"] = s.timing.frames;
    t["ui_frame_ms_avg"] = s.timing.frames ? s.timing.sum_ms / s.timing.frames : 0.0;
    t["ui_frame_ms_max"] = s.timing.max_ms;
    t["ui_frame_cpu_ms_avg"] = s.timing.frames ? s.timing.sum_cpu_ms / s.timing.frames : 0.0;
    t["render_ms"] = s.frame ? s.frame->stats.ms : 0.0;
    t["render_job_ms"] = s.frame ? s.frame->job_ms : 0.0;
    t["render_latency_ms"] = s.timing.latencies_ms;
    json phases;
    const char* names[] = {"input_and_results", "textures", "panels", "gl_draw", "swap"};
    for (int i = 0; i < 5; ++i) phases[names[i]] = s.timing.frames ? s.timing.phase_ms[i] / s.timing.frames : 0.0;
    t["phase_ms_avg"] = phases;
    j["timing"] = t;
    return j.dump(2) + "\n";
}

void WriteStateFile(const AppState& s, const std::string& path) {
    WriteFileAtomically(path, DumpState(s));
}

}  // namespace shadelab::app
