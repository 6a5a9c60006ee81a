// Plays a Script inside the app, driven by frame count: an action runs only when the previous
// one's background render has arrived (the worker is idle) and its `wait` frames have passed.
// Input actions (key, click, scroll) write ImGui's io after the GLFW backend's NewFrame and
// before ImGui::NewFrame, as ImGui 1.86 needs (it has no AddKeyEvent).
#pragma once

#include <string>

#include "app/app_state.h"
#include "app/script.h"

struct ImGuiIO;

namespace shadelab::app {

class ScriptRunner {
public:
    explicit ScriptRunner(Script script) : script_(std::move(script)) {}
    bool Done() const { return next_ >= script_.actions.size() && input_phase_ == 0 && wait_ == 0; }
    // Runs due actions; `worker_idle` says every requested render has arrived.
    // Throws InputError("file:line: problem") when an action fails.
    void Tick(AppState& s, bool worker_idle);
    // Injects the pending input into io (between the backend's NewFrame and ImGui::NewFrame).
    void InjectInput(ImGuiIO& io);
    // After the frame: releases keys pressed this frame.
    void AfterFrame(ImGuiIO& io);

private:
    void Run(AppState& s, const ScriptAction& a);

    Script script_;
    size_t next_ = 0;
    int wait_ = 0;
    // Input being played: 0 none; a key is a down and an up frame; a click is a hover frame, a
    // down frame and an up frame.
    int input_phase_ = 0;
    enum class Input { None, Key, Click, Scroll } input_ = Input::None;
    int key_ = -1;
    bool key_shift_ = false, key_ctrl_ = false;
    float mouse_x_ = -1.0f, mouse_y_ = -1.0f, wheel_ = 0.0f;
    bool mouse_override_ = false;
};

// GLFW key code for a script key name ("right", "space", "f1", "a", "shift+right"), -1 if unknown.
int KeyFromName(const std::string& name, bool& shift, bool& ctrl);

}  // namespace shadelab::app
