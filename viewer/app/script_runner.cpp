#include "app/script_runner.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "app/actions.h"
#include "app/state_dump.h"
#include "core/error.h"

namespace shadelab::app {

namespace {
int ToInt(const ScriptAction& a, const std::string& path, size_t i) {
    size_t used = 0;
    int v = 0;
    try {
        v = std::stoi(a.args[i], &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != a.args[i].size()) throw InputError(path, a.line, "'" + a.args[i] + "' is not an integer");
    return v;
}
float ToFloat(const ScriptAction& a, const std::string& path, size_t i) {
    size_t used = 0;
    float v = 0;
    try {
        v = std::stof(a.args[i], &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != a.args[i].size()) throw InputError(path, a.line, "'" + a.args[i] + "' is not a number");
    return v;
}
}  // namespace

int KeyFromName(const std::string& name_in, bool& shift, bool& ctrl) {
    std::string name = name_in;
    shift = ctrl = false;
    for (;;) {
        if (name.rfind("shift+", 0) == 0) { shift = true; name = name.substr(6); continue; }
        if (name.rfind("ctrl+", 0) == 0) { ctrl = true; name = name.substr(5); continue; }
        break;
    }
    struct Named { const char* name; int key; };
    static const Named kKeys[] = {
        {"right", GLFW_KEY_RIGHT}, {"left", GLFW_KEY_LEFT}, {"up", GLFW_KEY_UP}, {"down", GLFW_KEY_DOWN},
        {"space", GLFW_KEY_SPACE}, {"home", GLFW_KEY_HOME}, {"end", GLFW_KEY_END},
        {"pageup", GLFW_KEY_PAGE_UP}, {"pagedown", GLFW_KEY_PAGE_DOWN}, {"escape", GLFW_KEY_ESCAPE},
        {"enter", GLFW_KEY_ENTER}, {"tab", GLFW_KEY_TAB}, {"f1", GLFW_KEY_F1}, {"slash", GLFW_KEY_SLASH},
        {"?", GLFW_KEY_SLASH}, {"plus", GLFW_KEY_EQUAL}, {"=", GLFW_KEY_EQUAL}, {"minus", GLFW_KEY_MINUS},
    };
    for (const Named& k : kKeys)
        if (name == k.name) {
            if (name == "?") shift = true;
            return k.key;
        }
    if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
    if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
    return -1;
}

void ScriptRunner::Tick(AppState& s, bool worker_idle) {
    if (input_phase_ > 0) return;  // input still being played
    if (wait_ > 0) {
        --wait_;
        return;
    }
    // Run actions until one needs frames to pass (wait, input, screenshot, or a render).
    while (next_ < script_.actions.size()) {
        if (!worker_idle || s.render_dirty) return;  // the last change's render has not arrived yet
        const ScriptAction& a = script_.actions[next_++];
        Run(s, a);
        if (wait_ > 0 || input_phase_ > 0 || !s.pending_screenshot.empty() || s.render_dirty) return;
    }
}

void ScriptRunner::Run(AppState& s, const ScriptAction& a) {
    const std::string& path = script_.path;
    try {
        if (a.verb == "open") {
            OpenTarget(s, a.args[0]);
        } else if (a.verb == "lesson-step") {
            if (!s.lesson) throw InputError("lesson-step", "no lesson is open");
            ApplyLessonStep(s, ToInt(a, path, 0));
        } else if (a.verb == "pick") {
            Pick(s, ToInt(a, path, 0), ToInt(a, path, 1));
        } else if (a.verb == "step") {
            auto unit = StepUnitFromName(a.args[0]);
            if (!unit) throw InputError("step", "unknown unit '" + a.args[0] + "' (event, pixel, span, scanline, polygon)");
            const int n = a.args.size() > 1 ? ToInt(a, path, 1) : 1;
            if (*unit == StepUnit::Scanline) StepReplay(s, *unit, n);
            else StepReplay(s, *unit, n);
        } else if (a.verb == "seek") {
            SeekReplay(s, ToInt(a, path, 0));
        } else if (a.verb == "set") {
            SetParam(s, a.args[0], std::vector<std::string>(a.args.begin() + 1, a.args.end()));
            if (s.render_dirty) s.measuring_latency = true;
        } else if (a.verb == "add-light") {
            AddLight(s, Vec3(ToFloat(a, path, 0), ToFloat(a, path, 1), ToFloat(a, path, 2)));
        } else if (a.verb == "remove-light") {
            RemoveLight(s, ToInt(a, path, 0));
        } else if (a.verb == "play") {
            s.playing = true;
        } else if (a.verb == "pause") {
            s.playing = false;
        } else if (a.verb == "key") {
            key_ = KeyFromName(a.args[0], key_shift_, key_ctrl_);
            if (key_ < 0) throw InputError("key", "unknown key '" + a.args[0] + "'");
            input_ = Input::Key;
            input_phase_ = 2;  // a down frame, then an up frame ImGui sees (so repeats register)
        } else if (a.verb == "click") {
            mouse_x_ = ToFloat(a, path, 0);
            mouse_y_ = ToFloat(a, path, 1);
            mouse_override_ = true;
            input_ = Input::Click;
            input_phase_ = 3;  // hover, down, up
        } else if (a.verb == "scroll") {
            mouse_x_ = ToFloat(a, path, 0);
            mouse_y_ = ToFloat(a, path, 1);
            wheel_ = ToFloat(a, path, 2);
            mouse_override_ = true;
            input_ = Input::Scroll;
            input_phase_ = 2;  // hover, wheel
        } else if (a.verb == "wait") {
            wait_ = std::max(0, ToInt(a, path, 0));
        } else if (a.verb == "screenshot") {
            s.pending_screenshot = a.args[0];
        } else if (a.verb == "export") {
            ExportImagePng(s, a.args[0]);
        } else if (a.verb == "copy-equation") {  // copy-equation [text|latex]
            const std::string form = a.args.empty() ? "text" : a.args[0];
            if (form != "text" && form != "latex") throw InputError("copy-equation", "text or latex, not '" + form + "'");
            CopyEquation(s, form == "latex");
        } else if (a.verb == "dump") {
            WriteStateFile(s, a.args[0]);
        } else if (a.verb == "quit") {
            s.quit = true;
            next_ = script_.actions.size();
        }
    } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.rfind(path + ":", 0) == 0) throw;
        throw InputError(path, a.line, what);
    }
    s.last_change_frame = s.frame_index;
}

void ScriptRunner::InjectInput(ImGuiIO& io) {
    if (mouse_override_) io.MousePos = ImVec2(mouse_x_, mouse_y_);
    if (input_phase_ == 0) return;
    switch (input_) {
        case Input::Key:
            io.KeysDown[key_] = input_phase_ == 2;
            io.KeyShift = input_phase_ == 2 && key_shift_;
            io.KeyCtrl = input_phase_ == 2 && key_ctrl_;
            break;
        case Input::Click:
            io.MouseDown[0] = input_phase_ == 2;  // phase 3: hover, 2: down, 1: up
            break;
        case Input::Scroll:
            if (input_phase_ == 1) io.MouseWheel += wheel_;
            break;
        case Input::None: break;
    }
}

void ScriptRunner::AfterFrame(ImGuiIO& io) {
    if (input_phase_ == 0) return;
    if (input_ == Input::Key) {
        io.KeysDown[key_] = false;
        io.KeyShift = io.KeyCtrl = false;
    }
    if (--input_phase_ == 0) input_ = Input::None;
}

}  // namespace shadelab::app
