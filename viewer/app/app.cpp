// The viewer's main loop, in the phases of the Dear ImGui examples: set-up (state, window,
// ImGui), the loop (input, background results, panels, render, screenshot, frame cap) and
// clean-up. The app owns its state (AppState); the panels only draw and edit it.
#include "app/app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <time.h>

#include <cfloat>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "app/actions.h"
#include "app/gl_util.h"
#include "app/panels.h"
#include "app/script_runner.h"
#include "app/state_dump.h"
#include "app/view_image.h"
#include "core/error.h"

namespace shadelab::app {

namespace {

constexpr double kInteractiveFps = 60.0;
constexpr double kBatchFps = 120.0;     // scripted runs: frame-count driven, so only faster
constexpr int kMaxBatchFrames = 36000;  // a scripted run that never settles ends here (5 min)

// CPU time of this thread (with LP_NUM_THREADS=0 llvmpipe rasterizes in it too).
double ThreadCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

double MsBetween(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

void ParseWindowSize(const std::string& text, int& w, int& h) {
    char x = 0;
    if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 320 || h < 240 ||
        w > 8192 || h > 8192)
        throw InputError("--size", "'" + text + "' is not a window size WxH between 320x240 and 8192x8192");
}

void GlfwError(int code, const char* what) {
    // Reported once by RunView when the window cannot be made; keep GLFW quiet otherwise.
    (void)code;
    (void)what;
}

// Playback: `speed` events per second at 60 frames per second, counted in frames.
void AdvancePlayback(AppState& s, bool worker_idle) {
    if (!s.playing || s.replay.empty() || s.render_dirty || !worker_idle) return;
    s.play_accum += s.speed / kInteractiveFps;
    int steps = 0;
    while (s.play_accum >= 1.0 && steps < 4096) {
        s.play_accum -= 1.0;
        ++steps;
        if (s.replay.AtEnd()) {  // the scanline is done: on to the next one
            if (s.scanline + 1 >= s.options.height) {
                s.playing = false;
                break;
            }
            StepReplay(s, StepUnit::Scanline, 1);
            s.play_accum = 0.0;
            break;
        }
        StepReplay(s, s.play_unit == StepUnit::Scanline ? StepUnit::Event : s.play_unit, 1);
    }
}

// A request to the render worker for the scene and options as they are now.
RenderRequest RequestFor(const AppState& s, uint64_t id, Clock::time_point submitted) {
    RenderRequest req;
    req.id = id;
    req.scene = std::make_shared<const Scene>(*s.scene);
    req.options = s.options;
    req.options.threads = 1;
    req.scanline = s.scanline;
    req.pick_x = s.pick_x;
    req.pick_y = s.pick_y;
    req.submitted = submitted;
    return req;
}

// The fixed layout for a display of w x h, the text at `scale` (the side panels' least widths
// and the bars' heights grow with it).
struct Layout {
    PanelRect scene, raster, timeline, equation, side, status;
};
Layout ComputeLayout(float w, float h, float menu, float scale) {
    Layout l;
    const float status = std::round(30.0f * scale);
    float left = std::max(std::round(260.0f * scale), std::round(w * 0.219f));
    float right = std::max(std::round(380.0f * scale), std::round(w * 0.328f));
    // A large text size on a small window: the image keeps at least 38% of the width (200 px at
    // least), the two side panels share the rest.
    const float sides = std::max(0.0f, w - std::max(200.0f, std::round(0.38f * w)));
    if (left + right > sides) {
        const float k = sides / (left + right);
        left = std::round(left * k);
        right = std::round(right * k);
    }
    const float centre = std::max(200.0f, w - left - right);
    const float body = h - menu - status;
    const float timeline = std::min(std::round(150.0f * scale), std::round(0.35f * body));  // (the image first)
    const float equation = std::round(body * 0.43f);
    l.scene = {0, menu, left, body};
    l.raster = {left, menu, centre, body - timeline};
    l.timeline = {left, menu + body - timeline, centre, timeline};
    l.equation = {left + centre, menu, w - left - centre, equation};
    l.side = {left + centre, menu + equation, w - left - centre, body - equation};
    l.status = {0, h - status, w, status};
    return l;
}

}  // namespace

int RunViewerWindow(const cli::ViewArgs& args) {
    // ---- Set-up: everything that can fail on bad input comes before the window. ----
    int win_w = 1280, win_h = 800;
    ParseWindowSize(args.size, win_w, win_h);
    std::optional<ScriptRunner> runner;
    if (!args.script.empty()) runner.emplace(LoadScript(args.script));
    const bool batch = !args.screenshot.empty() || !args.script.empty() || args.frames > 0;
    const int min_frames = args.frames > 0 ? args.frames : (args.screenshot.empty() ? 0 : 3);

    AppState s;
    SetTextSize(s, args.text_size, "--text-size");
    s.status.clear();  // (the opened target says what is on screen)
    if (args.scene_options.slices) s.scene_options.slices = args.scene_options.slices;
    if (!args.target.empty()) {
        OpenTarget(s, args.target);  // InputError: the command reports it and exits 1
    } else {
        try {
            OpenTarget(s, lessons::DefaultLessonPath());
        } catch (const std::exception& e) {
            OpenTarget(s, "bench-sphere");
            SetStatus(s, std::string("default lesson unavailable (") + e.what() + "): showing bench-sphere");
        }
    }

    glfwSetErrorCallback(GlfwError);
    if (!glfwInit()) return kNoDisplay;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, batch ? GL_FALSE : GL_TRUE);
    GLFWwindow* window = glfwCreateWindow(win_w, win_h, "shadelab", nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        return kNoDisplay;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);  // not honoured under Xvfb: the loop caps the frame rate itself

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is fixed; nothing to save (and tests stay deterministic)
    float xscale = 1.0f, yscale = 1.0f;
    glfwGetWindowContentScale(window, &xscale, &yscale);
    s.display_scale = std::max(1.0f, xscale);
    LoadFonts(s, s.display_scale * s.text_size);
    ApplyStyle(UiFonts().scale);
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    auto worker = std::make_unique<RenderWorker>([] { glfwPostEmptyEvent(); });
    int quiet_frames = 0;  // frames in a row in which nothing moved
    std::vector<uint8_t> view_rgba, heat_rgba;  // the raster view's picture and the heat map, as uploaded
    ViewImageKey view_key;
    int exit_code = 0;
    bool final_frame = false;
    uint64_t latency_watch = 0;  // a request whose image reaches the screen this frame
    Clock::time_point latency_start{};
    const double frame_budget_ms = 1000.0 / (batch ? kBatchFps : kInteractiveFps);

    // ---- Loop ----
    while (!glfwWindowShouldClose(window)) {
        // Interactive and nothing moving: sleep until an event (input, or a worker's result)
        if (!batch && quiet_frames >= 3) glfwWaitEventsTimeout(0.5);
        else glfwPollEvents();
        const Clock::time_point t0 = Clock::now();
        const double cpu0 = ThreadCpuMs();

        // Results from the background renders
        for (WorkerOutput& out : worker->Drain()) {
            if (out.main) {
                const uint64_t id = out.main->id;
                ApplyMainResult(s, std::move(*out.main));
                if (id == s.latency_request) latency_watch = id;
            }
            if (out.method) ApplyMethodResult(s, std::move(*out.method));
        }
        const bool idle = worker->Idle();

        // Script, then playback
        if (runner && !final_frame) {
            try {
                runner->Tick(s, idle && !s.render_dirty && !s.methods_dirty);
            } catch (const InputError& e) {
                std::fprintf(stderr, "shadelab: %s\n", e.what());
                exit_code = 1;
                final_frame = true;
            }
        }
        AdvancePlayback(s, idle);

        // Batch runs end when everything asked for is on screen
        if (batch && !final_frame) {
            const bool settled = (!runner || runner->Done()) && worker->Idle() && !s.render_dirty && !s.methods_dirty &&
                                 s.frame_index >= min_frames && s.frame_index - s.last_change_frame >= 3 &&
                                 s.pending_screenshot.empty();
            if (settled || s.quit || s.frame_index >= kMaxBatchFrames) {
                if (s.frame_index >= kMaxBatchFrames) {
                    std::fprintf(stderr, "shadelab: the scripted run did not settle in %d frames\n", kMaxBatchFrames);
                    exit_code = 1;
                }
                final_frame = true;
                if (!args.screenshot.empty()) s.pending_screenshot = args.screenshot;
            }
        } else if (!batch && s.quit) {
            break;
        }

        const Clock::time_point t_tex = Clock::now();
        // Textures
        if (s.image_dirty) {
            const ViewImageKey key = ViewKey(s);
            const int row = (key == view_key && s.image_tex.id) ? ComposeViewRow(s, view_rgba) : -1;
            if (row >= 0) {  // same polygon, same trace: only the traced row moved on
                UploadTextureRow(s.image_tex, row, &view_rgba[size_t(row) * s.image_tex.width * 4]);
            } else {
                ComposeViewImage(s, view_rgba);
                if (!view_rgba.empty())
                    UploadTexture(s.image_tex, s.frame->framebuffer->width(), s.frame->framebuffer->height(),
                                  view_rgba.data());
            }
            view_key = key;
            s.image_dirty = false;
        }
        if (s.heat_dirty) {
            int hw = 0, hh = 0;
            ComposeHeatImage(s, heat_rgba, hw, hh);
            if (!heat_rgba.empty()) UploadTexture(s.heat_tex, hw, hh, heat_rgba.data());
            else DeleteTexture(s.heat_tex);
            s.heat_dirty = false;
        }

        const Clock::time_point t_ui = Clock::now();
        // A new text size: the fonts again at their new size (between frames, as ImGui asks), the
        // renderer's font texture from them, the style's sizes to match.
        if (const float scale = s.display_scale * s.text_size; scale != UiFonts().scale) {
            ImGui_ImplOpenGL3_DestroyFontsTexture();
            LoadFonts(s, scale);
            ImGui_ImplOpenGL3_CreateFontsTexture();
            ApplyStyle(scale);
        }
        if (s.clipboard_pending) {  // (GLFW's clipboard: the X selection under Xvfb)
            ImGui::SetClipboardText(s.clipboard.c_str());
            s.clipboard_pending = false;
        }
        // The frame
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        if (batch) io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);  // no stray hover from the X cursor
        if (runner) runner->InjectInput(io);
        ImGui::NewFrame();
        if (!final_frame) {
            try {
                HandleShortcuts(s);
            } catch (const InputError& e) {
                SetStatus(s, e.what());
            }
        }
        DrawMenuBar(s);
        const Layout l = ComputeLayout(io.DisplaySize.x, io.DisplaySize.y, ImGui::GetFrameHeight(), UiFonts().scale);
        DrawScenePanel(s, l.scene);
        DrawRasterView(s, l.raster);
        DrawTimeline(s, l.timeline);
        DrawEquationPanel(s, l.equation);
        DrawSidePanel(s, l.side);
        DrawStatusBar(s, l.status, worker->Progress(), worker->ProgressFraction());
        DrawHelpOverlay(s);
        ImGui::Render();
        const Clock::time_point t_gl = Clock::now();

        int fb_w = 0, fb_h = 0;
        glfwGetFramebufferSize(window, &fb_w, &fb_h);
        glViewport(0, 0, fb_w, fb_h);
        glClearColor(0.11f, 0.12f, 0.14f, 1.0f);  // the panels' background (see ApplyStyle)
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (!s.pending_screenshot.empty()) {
            const std::vector<uint8_t> px = ReadBackBuffer(fb_w, fb_h);
            try {
                WritePngRgba8(s.pending_screenshot, fb_w, fb_h, px.data(), true);
                s.screenshot_written = s.pending_screenshot;
                SetStatus(s, "wrote " + s.pending_screenshot);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "shadelab: %s\n", e.what());
                exit_code = 1;
            }
            s.pending_screenshot.clear();
        }
        const Clock::time_point t_swap = Clock::now();
        glfwSwapBuffers(window);
        const Clock::time_point t_end = Clock::now();
        s.timing.phase_ms[0] += MsBetween(t0, t_tex);
        s.timing.phase_ms[1] += MsBetween(t_tex, t_ui);
        s.timing.phase_ms[2] += MsBetween(t_ui, t_gl);
        s.timing.phase_ms[3] += MsBetween(t_gl, t_swap);
        s.timing.phase_ms[4] += MsBetween(t_swap, t_end);
        if (runner) runner->AfterFrame(io);

        // The new state goes to the worker (coalesced: one request per frame at most)
        if (s.render_dirty && s.scene) {
            RenderRequest req = RequestFor(s, s.next_request++,
                                           s.dirty_since == Clock::time_point{} ? Clock::now() : s.dirty_since);
            s.latency_request = req.id;
            latency_start = req.submitted;
            worker->Submit(std::move(req));
            s.render_dirty = false;
            s.dirty_since = Clock::time_point{};
        }
        // Every method at the pick, once the scene has been still for a few frames (so dragging a
        // slider never queues ray-traced images behind it)
        if (s.methods_dirty && !s.render_dirty && s.scene && s.frame_index - s.methods_change_frame >= s.methods_quiet_frames) {
            // The same id as the last main request: the same scene.
            RenderRequest req = RequestFor(s, s.next_request - 1, Clock::now());
            worker->SubmitMethods(std::move(req));
            s.methods_dirty = false;
        }

        // Timing: the frame's work (not the cap's sleep); latency: change -> its image swapped
        const Clock::time_point t1 = Clock::now();
        const double ms = MsBetween(t0, t1);
        s.timing.frames += 1;
        s.timing.sum_ms += ms;
        s.timing.sum_cpu_ms += ThreadCpuMs() - cpu0;
        s.timing.max_ms = std::max(s.timing.max_ms, ms);
        s.timing.recent.push_back(ms);
        if (s.timing.recent.size() > 60) s.timing.recent.erase(s.timing.recent.begin());
        if (latency_watch != 0) {
            s.timing.latencies_ms.push_back(MsBetween(latency_start, t1));
            latency_watch = 0;
        }
        ++s.frame_index;
        ++s.status_frames;
        {
            bool input = io.MouseWheel != 0.0f || io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f ||
                         !io.InputQueueCharacters.empty();
            for (bool down : io.MouseDown) input |= down;
            for (bool down : io.KeysDown) input |= down;
            const bool moving = input || s.playing || !worker->Idle() || s.render_dirty || s.methods_dirty ||
                                s.image_dirty || s.frame_index - s.last_change_frame < 3 || ImGui::IsAnyItemActive();
            quiet_frames = moving ? 0 : quiet_frames + 1;
        }
        if (final_frame) break;
        // Frame cap; a worker's result (glfwPostEmptyEvent) ends the wait early
        for (double left = frame_budget_ms - MsBetween(t0, Clock::now()); left > 0.5 && !worker->HasOutput();
             left = frame_budget_ms - MsBetween(t0, Clock::now()))
            glfwWaitEventsTimeout(left / 1000.0);
    }

    // ---- Clean-up ----
    if (!args.dump_state.empty()) {
        try {
            WriteStateFile(s, args.dump_state);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "shadelab: %s\n", e.what());
            exit_code = 1;
        }
        std::printf("shadelab: %d frames, average UI frame %.2f ms (max %.2f ms, UI thread CPU %.2f ms)\n",
                    s.timing.frames, s.timing.frames ? s.timing.sum_ms / s.timing.frames : 0.0, s.timing.max_ms,
                    s.timing.frames ? s.timing.sum_cpu_ms / s.timing.frames : 0.0);
    }
    worker.reset();
    DeleteTexture(s.image_tex);
    DeleteTexture(s.heat_tex);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return exit_code;
}

}  // namespace shadelab::app
