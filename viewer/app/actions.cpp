#include "app/actions.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/equation_text.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab::app {

namespace {

constexpr int kMaxViewerSize = 512;  // default render size cap (pixels stay visible when zoomed)

bool EndsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool LooksLikeLesson(const std::string& target) {
    namespace fs = std::filesystem;
    if (EndsWith(target, ".json")) {
        std::error_code ec;
        if (!fs::exists(target, ec)) return false;
        const std::string text = ReadWholeFile(target);
        return text.find("\"steps\"") != std::string::npos || text.find("\"figures\"") != std::string::npos;
    }
    if (target.find('/') != std::string::npos || IsBuiltinScene(target)) return false;
    for (const std::string& path : lessons::ListLessons())
        if (fs::path(path).stem().string() == target) return true;
    return false;
}

float ParseFloat(const std::string& key, const std::string& text) {
    size_t used = 0;
    float v = 0.0f;
    try {
        v = std::stof(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(v))
        throw InputError("set " + key, "'" + text + "' is not a number");
    return v;
}

int ParseInt(const std::string& key, const std::string& text) {
    size_t used = 0;
    int v = 0;
    try {
        v = std::stoi(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size()) throw InputError("set " + key, "'" + text + "' is not an integer");
    return v;
}

bool ParseBool(const std::string& key, const std::string& text) {
    if (text == "on" || text == "1" || text == "true" || text == "yes") return true;
    if (text == "off" || text == "0" || text == "false" || text == "no") return false;
    throw InputError("set " + key, "'" + text + "' is not on/off");
}

void NeedValues(const std::string& key, const std::vector<std::string>& v, size_t n) {
    if (v.size() != n)
        throw InputError("set " + key, "takes " + std::to_string(n) + " value" + (n == 1 ? "" : "s"));
}

Material* SelectedMaterial(AppState& s) {
    if (!s.scene || s.scene->objects.empty()) return nullptr;
    s.selected_object = std::clamp(s.selected_object, 0, int(s.scene->objects.size()) - 1);
    return &s.scene->objects[size_t(s.selected_object)].material;
}

// Picks the viewer's render size: the lesson's, else the scene's capped at kMaxViewerSize.
void DefaultSize(AppState& s, int width, int height) {
    if (width > 0 && height > 0) {
        s.options.width = width;
        s.options.height = height;
        return;
    }
    const int w = s.scene->width, h = s.scene->height;
    const float k = std::min(1.0f, float(kMaxViewerSize) / float(std::max(w, h)));
    s.options.width = std::max(1, int(std::lround(w * k)));
    s.options.height = std::max(1, int(std::lround(h * k)));
}

void LoadSceneInto(AppState& s, const std::string& spec, const SceneOptions& options) {
    auto scene = std::make_shared<Scene>(LoadScene(spec, options));
    s.scene = std::move(scene);
    s.scene_spec = spec;
    s.scene_options = options;
    s.selected_object = 0;
    s.orbit = OrbitCamera{};
    s.fit_pending = true;
}

void ResetResults(AppState& s) {
    s.frame.reset();
    s.methods.clear();
    s.replay.Reset(nullptr);
    s.render_error.clear();
}

}  // namespace

// The tabs' words are the lesson format's (lessons::kLessonTabs), in SideTab's order.
static_assert(size_t(SideTab::Classroom) + 1 == lessons::kLessonTabs.size(), "one word per side tab");

const char* SideTabName(SideTab tab) { return lessons::kLessonTabs[size_t(tab)]; }

std::optional<SideTab> SideTabFromName(std::string_view name) {
    for (size_t i = 0; i < lessons::kLessonTabs.size(); ++i)
        if (name == lessons::kLessonTabs[i]) return SideTab(i);
    return std::nullopt;
}

std::string SideTabWords() {
    std::string words;
    for (const char* w : lessons::kLessonTabs) words += (words.empty() ? "" : ", ") + std::string(w);
    return words;
}

void SetStatus(AppState& s, const std::string& message) {
    s.status = message;
    s.status_frames = 0;
}

void SetTextSize(AppState& s, float size, const std::string& what) {
    if (!(size >= kMinTextSize && size <= kMaxTextSize))
        throw InputError(what, "must be in [" + FormatNumber(kMinTextSize) + ", " + FormatNumber(kMaxTextSize) +
                                   "] (1 = 100%)");
    s.text_size = size;
    s.last_change_frame = s.frame_index;  // (a script waits for the frame drawn at the new size)
    SetStatus(s, "text size " + TextSizePercent(size));
}

std::string TextSizePercent(float size) { return std::to_string(int(std::lround(size * 100.0f))) + "%"; }

void StepTextSize(AppState& s, int direction) {
    // The steps a browser's zoom takes: 50% ... 100%, 110%, 125%, 150%, 175%, 200%, 250%, 300%.
    static constexpr float kSteps[] = {0.5f, 0.67f, 0.75f, 0.8f, 0.9f, 1.0f, 1.1f, 1.25f,
                                       1.5f, 1.75f, 2.0f, 2.5f, 3.0f};
    float next = s.text_size;
    if (direction > 0) {
        for (float v : kSteps)
            if (v > s.text_size + 1e-3f) { next = v; break; }
    } else {
        for (float v : kSteps)
            if (v < s.text_size - 1e-3f) next = v;
    }
    SetTextSize(s, next);
}

void CopyEquation(AppState& s, bool latex) {
    const Event* e = s.replay.current();
    if (const RayTree* tree = e ? nullptr : RayQuestion(s)) {  // ray traced: Whitted's sum at the pick
        const EquationText t = FormatWhitted(*tree);
        if (!t.templated) throw InputError("copy-equation", "the pixel has more than one primary ray (supersampled)");
        s.clipboard = ClipboardText(t, !RayAnswerHidden(s, *tree), latex);
    } else if (e) {
        s.clipboard = ClipboardText(FormatEquation(*e), !StepAnswerHidden(s), latex);
    } else {
        throw InputError("copy-equation", "no step to copy (no trace on screen)");
    }
    s.clipboard_pending = true;
    SetStatus(s, latex ? "copied the equation as LaTeX" : "copied the equation");
}

void MarkSceneChanged(AppState& s) {
    MarkTraceChanged(s);
    s.methods_dirty = true;
    s.methods_change_frame = s.frame_index;
}

void MarkTraceChanged(AppState& s) {
    if (!s.render_dirty) s.dirty_since = Clock::now();
    s.render_dirty = true;
    s.last_change_frame = s.frame_index;
}

void OpenTarget(AppState& s, const std::string& target) {
    if (LooksLikeLesson(target)) {
        lessons::Lesson lesson = lessons::LoadLesson(target);
        if (lesson.steps.empty()) throw InputError(lesson.path, "the lesson has no steps to show");
        s.lesson = std::move(lesson);
        s.target = target;
        // A lesson starts on the edge table (not on a panel the last lesson's steps opened),
        // unless its first step opens another.
        s.tab = SideTab::EdgeTable;
        ApplyLessonStep(s, 0);
        SetStatus(s, "opened lesson " + s.lesson->title);
        return;
    }
    LoadSceneInto(s, target, s.scene_options);
    s.lesson.reset();
    s.lesson_step = -1;
    s.target = target;
    s.equation_focus.clear();
    DefaultSize(s, 0, 0);
    ResetResults(s);
    s.scanline = s.options.height / 2;
    s.pick_x = s.options.width / 2;
    s.pick_y = s.scanline;
    s.after_trace = AppState::AfterTrace::Start;
    s.image_dirty = s.heat_dirty = true;
    MarkSceneChanged(s);
    SetStatus(s, "opened " + target);
}

void ApplyLessonStep(AppState& s, int step) {
    if (!s.lesson || s.lesson->steps.empty()) return;
    step = std::clamp(step, 0, int(s.lesson->steps.size()) - 1);
    const lessons::LessonStep& st = s.lesson->steps[size_t(step)];
    const bool same_scene = s.scene && st.scene == s.scene_spec &&
                            st.scene_options.slices == s.scene_options.slices &&
                            st.scene_options.weighting == s.scene_options.weighting &&
                            st.scene_options.mesh == s.scene_options.mesh;
    if (!same_scene) LoadSceneInto(s, st.scene, st.scene_options);
    s.lesson_step = step;
    if (!st.shading.empty()) {
        auto sh = ShadingFromName(st.shading);
        if (!sh) throw InputError(s.lesson->path, "step " + std::to_string(step) + ": unknown shading '" + st.shading + "'");
        s.options.shading = *sh;
    }
    DefaultSize(s, st.width, st.height);
    // Fast Phong's form and guard as the step says (the defaults where it says nothing), so that
    // the live view is the one its text describes.
    s.options.fast_phong = st.fast_phong.value_or(RenderOptions{}.fast_phong);
    s.options.fast_phong_tolerance = float(st.guard_tolerance.value_or(RenderOptions{}.fast_phong_tolerance));
    s.options.span_eval = st.span_eval.value_or(RenderOptions{}.span_eval);
    s.options.interpolation = st.interpolation.value_or(RenderOptions{}.interpolation);
    s.equation_focus = st.equation;
    if (auto tab = SideTabFromName(st.tab)) s.tab = *tab;  // (checked when the lesson was read; "": unchanged)
    s.scanline = std::clamp(st.scanline.value_or(st.pixel ? (*st.pixel)[1] : s.options.height / 2), 0,
                            s.options.height - 1);
    if (st.pixel) {
        s.pick_x = std::clamp((*st.pixel)[0], 0, s.options.width - 1);
        s.pick_y = std::clamp((*st.pixel)[1], 0, s.options.height - 1);
        s.scanline = s.pick_y;
        s.after_trace = AppState::AfterTrace::Pixel;
    } else {
        s.pick_x = s.options.width / 2;
        s.pick_y = s.scanline;
        s.after_trace = AppState::AfterTrace::Start;
    }
    ResetResults(s);
    s.image_dirty = s.heat_dirty = true;
    MarkSceneChanged(s);
}

void Pick(AppState& s, int x, int y) {
    if (s.options.width <= 0) return;
    x = std::clamp(x, 0, s.options.width - 1);
    y = std::clamp(y, 0, s.options.height - 1);
    s.pick_x = x;
    s.pick_y = y;
    if (y != s.scanline || !s.frame) {
        s.scanline = y;
        s.after_trace = AppState::AfterTrace::Pixel;
        MarkSceneChanged(s);
    } else {
        // Same scanline: the trace is already here; only the other methods need the new pixel.
        const int i = s.replay.FindPixel(x, y);
        if (i >= 0) s.replay.Seek(i);
        s.image_dirty = true;
        s.after_trace = AppState::AfterTrace::Pixel;
        MarkSceneChanged(s);
    }
    s.last_change_frame = s.frame_index;
}

void SetScanline(AppState& s, int y) {
    if (s.options.height <= 0) return;
    y = std::clamp(y, 0, s.options.height - 1);
    if (y == s.scanline && s.frame) return;
    s.scanline = y;
    MarkTraceChanged(s);  // the same image; only the recorded scanline moves
}

void StepReplay(AppState& s, StepUnit unit, int count) {
    s.last_change_frame = s.frame_index;
    if (unit == StepUnit::Scanline) {
        s.after_trace = count > 0 ? AppState::AfterTrace::Start : AppState::AfterTrace::End;
        SetScanline(s, s.scanline + count);
        return;
    }
    s.replay.Step(unit, count);
    s.image_dirty = true;
}

void SeekReplay(AppState& s, int index) {
    s.replay.Seek(index);
    s.image_dirty = true;
    s.last_change_frame = s.frame_index;
}

void AddLight(AppState& s, Vec3 position) {
    if (!s.scene) return;
    Light l;
    l.position = position;
    l.name = "light " + std::to_string(s.scene->lights.size());
    s.scene->lights.push_back(l);
    MarkSceneChanged(s);
}

void RemoveLight(AppState& s, int index) {
    if (!s.scene || index < 0 || index >= int(s.scene->lights.size())) return;
    s.scene->lights.erase(s.scene->lights.begin() + index);
    MarkSceneChanged(s);
}

void SetParam(AppState& s, const std::string& key, const std::vector<std::string>& v) {
    auto one = [&] { NeedValues(key, v, 1); return v[0]; };
    if (key == "shading") {
        auto sh = ShadingFromName(one());
        if (!sh) throw InputError("set shading", "unknown shading '" + v[0] + "' (flat, gouraud, phong, fast-phong, raytrace, reference)");
        s.options.shading = *sh;
        s.after_trace = AppState::AfterTrace::Start;
        MarkSceneChanged(s);
    } else if (key == "size") {
        int w = 0, h = 0;
        const std::string t = one();
        const size_t xpos = t.find_first_of("xX");
        if (xpos == std::string::npos) w = h = ParseInt(key, t);
        else { w = ParseInt(key, t.substr(0, xpos)); h = ParseInt(key, t.substr(xpos + 1)); }
        CheckImageSize(w, h, "set size");
        s.options.width = w;
        s.options.height = h;
        s.scanline = std::min(s.scanline, h - 1);
        s.pick_x = std::min(s.pick_x, w - 1);
        s.pick_y = std::min(s.pick_y, h - 1);
        s.fit_pending = true;
        MarkSceneChanged(s);
    } else if (key == "slices") {
        const int n = ParseInt(key, one());
        if (n < 3 || n > 1024) throw InputError("set slices", "must be in 3..1024");
        SceneOptions o = s.scene_options;
        o.slices = n;
        auto keep = s.scene;
        LoadSceneInto(s, s.scene_spec, o);
        // Keep the edited materials and lights.
        if (keep && keep->objects.size() == s.scene->objects.size())
            for (size_t i = 0; i < keep->objects.size(); ++i) s.scene->objects[i].material = keep->objects[i].material;
        if (keep) { s.scene->lights = keep->lights; s.scene->specular = keep->specular; }
        s.fit_pending = false;
        MarkSceneChanged(s);
    } else if (key == "weighting") {
        const std::string w = one();
        SceneOptions o = s.scene_options;
        if (w == "unweighted") o.weighting = NormalWeighting::Unweighted;
        else if (w == "area") o.weighting = NormalWeighting::AreaWeighted;
        else if (w == "angle") o.weighting = NormalWeighting::AngleWeighted;
        else throw InputError("set weighting", "unknown weighting '" + w + "' (unweighted, area, angle)");
        auto keep = s.scene;
        LoadSceneInto(s, s.scene_spec, o);
        if (keep && keep->objects.size() == s.scene->objects.size())
            for (size_t i = 0; i < keep->objects.size(); ++i) s.scene->objects[i].material = keep->objects[i].material;
        if (keep) { s.scene->lights = keep->lights; s.scene->specular = keep->specular; }
        s.fit_pending = false;
        MarkSceneChanged(s);
    } else if (key == "object") {
        s.selected_object = ParseInt(key, one());
    } else if (key == "ka" || key == "kd" || key == "ks" || key == "n") {
        Material* m = SelectedMaterial(s);
        if (!m) throw InputError("set " + key, "no scene is open");
        const float x = ParseFloat(key, one());
        if (key == "n" ? !(x > 0.0f && x <= 10000.0f) : !(x >= 0.0f && x <= 1.0f))
            throw InputError("set " + key, key == "n" ? "must be in (0, 10000]" : "must be in [0, 1]");
        (key == "ka" ? m->k_a : key == "kd" ? m->k_d : key == "ks" ? m->k_s : m->n) = x;
        MarkSceneChanged(s);
    } else if (key == "color") {
        NeedValues(key, v, 3);
        Material* m = SelectedMaterial(s);
        if (!m) throw InputError("set color", "no scene is open");
        m->color = Color(ParseFloat(key, v[0]), ParseFloat(key, v[1]), ParseFloat(key, v[2]));
        MarkSceneChanged(s);
    } else if (key == "specular") {
        const std::string t = one();
        if (t == "phong") s.scene->specular = SpecularModel::Phong;
        else if (t == "blinn") s.scene->specular = SpecularModel::Blinn;
        else throw InputError("set specular", "phong or blinn");
        MarkSceneChanged(s);
    } else if (key == "interpolation") {
        const std::optional<Interpolation> i = InterpolationFromName(one());
        if (!i) throw InputError("set interpolation", "screen or perspective");
        s.options.interpolation = *i;
        MarkSceneChanged(s);
    } else if (key == "span") {
        const std::optional<SpanEval> e = SpanEvalFromName(one());
        if (!e) throw InputError("set span", "direct or incremental");
        s.options.span_eval = *e;
        MarkSceneChanged(s);
    } else if (key == "fast-phong") {
        const std::string t = one();
        const std::optional<FastPhongForm> form = FastPhongFormFromName(t);
        if (!form) throw InputError("set fast-phong", "vertex, centroid or quadratic");
        s.options.fast_phong = *form;
        MarkSceneChanged(s);
    } else if (key == "guard-tolerance") {  // set guard-tolerance LEVELS (1 = 1/255)
        s.options.fast_phong_tolerance = GuardToleranceFromLevels(ParseFloat(key, one()), "set guard-tolerance");
        MarkSceneChanged(s);
    } else if (key == "light") {  // set light I X Y Z
        NeedValues(key, v, 4);
        const int i = ParseInt(key, v[0]);
        if (!s.scene || i < 0 || i >= int(s.scene->lights.size())) throw InputError("set light", "no light " + v[0]);
        s.scene->lights[size_t(i)].position = Vec3(ParseFloat(key, v[1]), ParseFloat(key, v[2]), ParseFloat(key, v[3]));
        MarkSceneChanged(s);
    } else if (key == "intensity") {  // set intensity I V
        NeedValues(key, v, 2);
        const int i = ParseInt(key, v[0]);
        if (!s.scene || i < 0 || i >= int(s.scene->lights.size())) throw InputError("set intensity", "no light " + v[0]);
        const float x = ParseFloat(key, v[1]);
        if (!(x >= 0.0f && x <= 100.0f)) throw InputError("set intensity", "must be in [0, 100]");
        s.scene->lights[size_t(i)].intensity = Color(x);
        MarkSceneChanged(s);
    } else if (key == "scanline") {
        s.after_trace = AppState::AfterTrace::Start;
        SetScanline(s, ParseInt(key, one()));
    } else if (key == "zoom") {
        const float z = ParseFloat(key, one());
        if (!(z >= 0.1f && z <= 128.0f)) throw InputError("set zoom", "must be in [0.1, 128]");
        // Zoom about the picked pixel: the panel centres it on the next frame.
        s.zoom = z;
        s.fit_pending = false;
        s.pan_x = s.pan_y = std::nanf("");  // centre on the pick
    } else if (key == "text-size") {  // set text-size 1.5 (150%)
        SetTextSize(s, ParseFloat(key, one()));
    } else if (key == "speed") {
        const float x = ParseFloat(key, one());
        if (!(x > 0.0f && x <= 10000.0f)) throw InputError("set speed", "must be in (0, 10000] events per second");
        s.speed = x;
    } else if (key == "tab") {
        const std::string word = one();
        const auto tab = SideTabFromName(word);
        if (!tab) throw InputError("set tab", "unknown tab '" + word + "' (" + SideTabWords() + ")");
        s.tab = *tab;
    } else if (key == "ray-frame") {  // what the ray view frames: rays (the picked pixel's) or scene
        const std::string word = one();
        if (word != "rays" && word != "scene") throw InputError("set ray-frame", "unknown frame '" + word + "' (rays, scene)");
        s.orbit.frame_rays = word == "rays";
        s.orbit.distance = 0.0f;
    } else if (key == "classroom") {
        s.classroom.enabled = ParseBool(key, one());
        ClassroomStartsHere(s);
    } else if (key == "grid") {
        s.show_grid = ParseBool(key, one());
    } else if (key == "edges") {
        s.show_edges = ParseBool(key, one());
    } else if (key == "wireframe") {
        s.show_wireframe = ParseBool(key, one());
    } else if (key == "dim") {
        s.dim_unreplayed = ParseBool(key, one());
        s.image_dirty = true;
    } else if (key == "error-view") {
        s.view_error = ParseBool(key, one());
        s.image_dirty = true;
    } else if (key == "heat-scale") {
        const float x = ParseFloat(key, one());
        if (!(x > 0.0f && x <= 1.0f)) throw InputError("set heat-scale", "must be in (0, 1]");
        s.heat_scale = x;
        s.heat_dirty = true;
    } else if (key == "timing") {  // set timing reset: measure from here on
        if (one() != "reset") throw InputError("set timing", "only 'reset'");
        s.timing = FrameTiming{};
    } else if (key == "help") {
        s.show_help = ParseBool(key, one());
    } else {
        throw InputError("set " + key, "unknown parameter");
    }
    s.last_change_frame = s.frame_index;
}

void ExportImagePng(const AppState& s, const std::string& path) {
    if (!s.frame || !s.frame->framebuffer) throw InputError(path, "nothing rendered yet");
    WritePng(s.frame->framebuffer->color, path);
}

void ApplyMainResult(AppState& s, MainResult result) {
    s.shown_request = result.id;
    if (!result.error.empty()) {
        s.render_error = result.error;
        s.frame = std::move(result);
        s.replay.Reset(nullptr);
        s.image_dirty = true;
        return;
    }
    s.render_error.clear();
    s.frame = std::move(result);
    s.replay.Reset(s.frame->trace.get());
    switch (s.after_trace) {
        case AppState::AfterTrace::Start:
            // A lesson step that names an equation starts at its first evaluation.
            if (!s.equation_focus.empty()) {
                for (int i = 0; i < s.replay.size(); ++i)
                    if (EqName(s.replay.trace()->events[size_t(i)].eq) == s.equation_focus) {
                        s.replay.Seek(i);
                        break;
                    }
            }
            break;
        case AppState::AfterTrace::End: s.replay.Seek(s.replay.size() - 1); break;
        case AppState::AfterTrace::Pixel: {
            const int i = s.replay.FindPixel(s.pick_x, s.pick_y);
            if (i >= 0) s.replay.Seek(i);
            break;
        }
    }
    s.classroom.revealed_upto = s.replay.cursor();
    s.image_dirty = s.heat_dirty = true;
    // Every polygon projected, for the wireframe overlay (same camera as the renderer).
    s.wire.clear();
    if (s.scene) {
        const Scene& sc = *s.scene;
        const float W = float(s.options.width), H = float(s.options.height);
        const Mat4 vp = sc.camera.ProjectionMatrix(W / H) * sc.camera.ViewMatrix();
        for (const Object& o : sc.objects) {
            for (size_t f = 0; f < o.mesh.FaceCount(); ++f) {
                std::vector<Vec2> poly;
                bool ok = true;
                for (uint32_t k = 0; k < o.mesh.FaceSize(f); ++k) {
                    const Vec4 c = vp * Vec4(o.mesh.positions[o.mesh.FaceBegin(f)[k]], 1.0f);
                    if (c.w <= 1e-6f) { ok = false; break; }
                    poly.emplace_back((c.x / c.w * 0.5f + 0.5f) * W, (0.5f - c.y / c.w * 0.5f) * H);
                }
                if (ok) s.wire.push_back(std::move(poly));
            }
        }
    }
}

void ApplyMethodResult(AppState& s, MethodResult result) {
    if (result.id < s.methods_request) return;  // an older request's, arriving late
    if (result.id != s.methods_request) {
        s.methods.clear();
        s.methods_request = result.id;
    }
    if (result.shading == Shading::Reference) s.heat_dirty = true;
    s.methods[result.shading] = std::move(result);
}

std::optional<Color> PickedRasterColor(const AppState& s) {
    if (!s.frame || !s.frame->framebuffer || s.pick_x < 0) return std::nullopt;
    const Framebuffer& fb = *s.frame->framebuffer;
    if (s.pick_x >= fb.width() || s.pick_y >= fb.height() || s.pick_y < 0) return std::nullopt;
    return fb.color.at(s.pick_x, s.pick_y);
}

std::optional<Color> MethodColor(const AppState& s, Shading shading) {
    auto it = s.methods.find(shading);
    if (it == s.methods.end() || !it->second.framebuffer || s.pick_x < 0) return std::nullopt;
    const Framebuffer& fb = *it->second.framebuffer;
    if (s.pick_x >= fb.width() || s.pick_y >= fb.height()) return std::nullopt;
    return fb.color.at(s.pick_x, s.pick_y);
}

const RayTree* PickedRayTree(const AppState& s) {
    auto find = [&](const Trace* t) -> const RayTree* {
        if (!t) return nullptr;
        for (const RayTree& r : t->rays)
            if (r.x == s.pick_x && r.y == s.pick_y) return &r;
        return nullptr;
    };
    if (s.frame && s.frame->trace)
        if (const RayTree* r = find(s.frame->trace.get())) return r;
    auto it = s.methods.find(Shading::Raytrace);
    if (it != s.methods.end()) return find(it->second.trace.get());
    return nullptr;
}

const RayTree* RayTracedPick(const AppState& s) {
    return IsScanline(s.options.shading) ? nullptr : PickedRayTree(s);
}

const RayTree* RayQuestion(const AppState& s) { return s.replay.current() ? nullptr : RayTracedPick(s); }

bool StepAnswerHidden(const AppState& s) {
    return s.classroom.enabled && s.replay.current() && s.replay.cursor() > s.classroom.revealed_upto;
}

void ClassroomStartsHere(AppState& s) {
    s.classroom.revealed_upto = s.replay.cursor();
    s.classroom.ray_revealed_x = s.pick_x;
    s.classroom.ray_revealed_y = s.pick_y;
}

bool RayAnswerHidden(const AppState& s, const RayTree& tree) {
    const ClassroomState& c = s.classroom;
    return c.enabled && !(c.ray_revealed_x == tree.x && c.ray_revealed_y == tree.y);
}

}  // namespace shadelab::app
