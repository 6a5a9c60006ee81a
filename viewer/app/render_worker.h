// Renders in a background std::thread so the interface never freezes. The app submits a
// request (the scene, options, scanline and picked pixel); the worker renders the current method
// while recording the scanline's trace, then, when asked, every other method at the picked pixel
// (and the exact reference for the error view). A newer request replaces a pending one and
// cancels the remaining method renders of a running one. Results come back through Drain().
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/render.h"
#include "scene/scene.h"
#include "trace/trace.h"

namespace shadelab::app {

using Clock = std::chrono::steady_clock;

struct RenderRequest {
    uint64_t id = 0;
    std::shared_ptr<const Scene> scene;
    RenderOptions options;       // options.shading is the current method
    int scanline = 0;            // recorded for the replay
    int pick_x = -1, pick_y = -1;
    bool methods = false;        // also render every method (pixel traces) and the reference
    Clock::time_point submitted;
};

// The current method's render and the recorded scanline.
struct MainResult {
    uint64_t id = 0;
    std::shared_ptr<const Framebuffer> framebuffer;
    RenderStats stats;
    std::shared_ptr<const Trace> trace;
    double job_ms = 0.0;         // render + trace recording, wall clock
    std::string error;           // non-empty: the render failed (the message)
    Clock::time_point submitted;
};

// One method at the picked pixel (its full image too: the error view compares them).
struct MethodResult {
    uint64_t id = 0;
    Shading shading = Shading::Flat;
    std::shared_ptr<const Framebuffer> framebuffer;
    RenderStats stats;
    std::shared_ptr<const Trace> trace;  // the picked pixel's events / ray tree
    std::string error;
};

struct WorkerOutput {
    std::optional<MainResult> main;
    std::optional<MethodResult> method;
};

class RenderWorker {
public:
    RenderWorker();
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    void Submit(RenderRequest request);
    std::vector<WorkerOutput> Drain();
    // Nothing pending, nothing running, nothing left to drain.
    bool Idle() const;
    // "rendering gouraud 512x512", "every method: phong (3/6)", or "".
    std::string Progress() const;
    float ProgressFraction() const { return progress_fraction_.load(); }

private:
    void Loop();
    bool Superseded() const;  // a newer request is waiting

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::optional<RenderRequest> pending_;
    bool running_ = false;
    bool quit_ = false;
    std::vector<WorkerOutput> outputs_;
    std::string progress_;
    std::atomic<float> progress_fraction_{0.0f};
    std::thread thread_;
};

// The methods of the "one pixel, every method" panel, in display order.
const std::vector<Shading>& AllMethods();

}  // namespace shadelab::app
