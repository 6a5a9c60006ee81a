// Everything the viewer knows, in one struct the app owns; ImGui only draws it (Dear ImGui
// examples' rule). Panels read and edit it and call the actions in actions.h; the main loop in
// app.cpp turns "dirty" flags into background renders and texture uploads.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "app/render_worker.h"
#include "app/replay.h"
#include "image/image.h"
#include "lesson.h"
#include "render/render.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "trace/trace.h"

namespace shadelab::app {

enum class SideTab { EdgeTable, PixelMethods, RayPath, Error, Classroom };
const char* SideTabName(SideTab tab);
std::optional<SideTab> SideTabFromName(std::string_view name);  // the script's and lessons' words
std::string SideTabWords();  // "edges, pixel, rays, error, classroom"

// A GL texture the app uploads images into (the id is a GLuint; 0 = none).
struct Texture {
    unsigned id = 0;
    int width = 0, height = 0;
};

struct ClassroomState {
    bool enabled = false;
    int revealed_upto = -1;      // events up to this index have been revealed
    // Under ray tracing there are no steps: the question is the picked pixel's I (red), from
    // Whitted's parts; revealed for the pixel (x, y) here.
    int ray_revealed_x = -1, ray_revealed_y = -1;
    double guess = 0.0;
    bool has_guess = false;
    // The last reveal: what was asked, the guess, the truth.
    std::string last_label;
    double last_guess = 0.0, last_truth = 0.0;
    bool has_last = false;
    int predictions = 0;
    double sum_abs_error = 0.0;
};

struct OrbitCamera {
    float yaw = 0.6f, pitch = 0.35f, distance = 0.0f;  // distance 0: fit on first use
    // What the ray view frames: the picked pixel's rays (their hit points and origins; refitted
    // when another pixel is picked) or the whole scene with the eye and the lights.
    bool frame_rays = true;
    int framed_x = -1, framed_y = -1;  // the pixel whose rays were framed
};

struct FrameTiming {
    int frames = 0;
    double sum_ms = 0.0, max_ms = 0.0;
    double sum_cpu_ms = 0.0;  // the UI thread's CPU time (wall time includes waiting for a busy machine)
    std::vector<double> recent;  // last frames, for the status bar
    std::vector<double> latencies_ms;  // request submitted -> its image on screen
    // Summed per phase: events+results, textures, panels (ImGui), GL draw, swap.
    double phase_ms[5] = {0, 0, 0, 0, 0};
};

struct AppState {
    // What is open
    std::string target;                      // as given: lesson, scene file, mesh or built-in
    std::optional<lessons::Lesson> lesson;
    int lesson_step = -1;
    std::string scene_spec;                  // what LoadScene was called with
    SceneOptions scene_options;
    std::shared_ptr<Scene> scene;            // edited in place by the scene panel
    std::string equation_focus;              // the lesson step's equation ("14-38"), or ""
    RenderOptions options;                   // shading, size, interpolation, span evaluation
    int scanline = 0;
    int pick_x = -1, pick_y = -1;            // the selected pixel (-1: none)

    // Results (the latest that arrived from the worker)
    uint64_t next_request = 1;
    uint64_t shown_request = 0;
    std::optional<MainResult> frame;
    std::map<Shading, MethodResult> methods; // of the request `methods_request`
    uint64_t methods_request = 0;
    std::string render_error;

    // Replay
    Replay replay;
    bool playing = false;
    float speed = 30.0f;                     // events per second while playing (at 60 frames/s)
    double play_accum = 0.0;
    StepUnit play_unit = StepUnit::Event;
    enum class AfterTrace { Start, End, Pixel } after_trace = AfterTrace::Start;  // where a new trace's cursor goes

    // Raster view
    float zoom = 1.0f, pan_x = 0.0f, pan_y = 0.0f;
    bool fit_pending = true;
    // The last fit: the panel's size then and the zoom and pan it gave. While the view is as the
    // fit left it, a panel of another size (a new text size, a resized window) is fitted again.
    float fit_w = 0.0f, fit_h = 0.0f, fit_zoom = 0.0f, fit_pan_x = 0.0f, fit_pan_y = 0.0f;
    bool show_grid = true, show_edges = true, show_wireframe = false, dim_unreplayed = true;
    bool view_error = false;                 // show the error heat map instead of the image
    float heat_scale = 0.02f;
    std::vector<std::vector<Vec2>> wire;     // every polygon projected (for the wireframe)

    // Panels
    // Text size: 1 = 15 px text. Larger for a projector at the back of a lecture hall (View > Text
    // size, Ctrl+= / Ctrl+- / Ctrl+0, `set text-size`, --text-size); the panels' widths follow.
    float text_size = 1.0f;
    float display_scale = 1.0f;              // the monitor's content scale (HiDPI), from GLFW
    SideTab tab = SideTab::EdgeTable;
    bool show_help = false;
    ClassroomState classroom;
    OrbitCamera orbit;
    char open_path[512] = "";
    int selected_object = 0;

    // Textures (uploaded by app.cpp)
    Texture image_tex, heat_tex;
    bool image_dirty = true, heat_dirty = true;

    // Work to do (set by panels and actions, done by the main loop)
    bool render_dirty = true;                // submit a new render request
    bool methods_dirty = true;               // render every method at the pick (once the changes settle)
    int methods_quiet_frames = 10;           // frames without a change before they are rendered
    Clock::time_point dirty_since{};         // when the first change since the last submit was made
    bool measuring_latency = false;
    uint64_t latency_request = 0;

    // Status
    std::string status;                      // the last action's message
    int status_frames = 0;
    bool unicode_font = false;
    bool quit = false;
    std::string pending_screenshot;          // written after this frame is drawn
    std::string clipboard;                   // the last text copied (CopyEquation)
    bool clipboard_pending = false;          // not yet handed to the system clipboard
    std::string screenshot_written;
    FrameTiming timing;
    int frame_index = 0;
    int last_change_frame = 0;               // the frame of the last state change (scripts wait)
    int methods_change_frame = 0;            // the frame of the last scene or pick change
};

}  // namespace shadelab::app
