// Renders in background std::threads so the interface never freezes. The app submits a request
// (the scene, options, scanline and picked pixel). One thread renders the current method while
// recording the scanline's trace; a second renders, when asked, every method at the picked pixel
// (and the exact reference for the error view), so a slow ray-traced image never delays the
// current method's re-render after a slider moves. A newer request replaces a pending one and
// cancels the remaining method renders of a running one. Results come back through Drain().
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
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
    // `notify` is called from a worker thread whenever a result is ready (it wakes the UI).
    explicit RenderWorker(std::function<void()> notify = {});
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    void Submit(RenderRequest request);         // the current method and the scanline's trace
    void SubmitMethods(RenderRequest request);  // every method at the picked pixel
    std::vector<WorkerOutput> Drain();
    bool HasOutput() const;  // something is waiting to be drained
    // Nothing pending, nothing running, nothing left to drain.
    bool Idle() const;
    // "rendering gouraud 512x512", "every method: phong (3/6)", or "".
    std::string Progress() const;
    float ProgressFraction() const { return progress_fraction_.load(); }

private:
    void MainLoop();
    void MethodsLoop();
    bool MethodsSuperseded() const;  // a newer methods request is waiting

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::optional<RenderRequest> pending_, pending_methods_;
    bool running_ = false, running_methods_ = false;
    bool quit_ = false;
    std::vector<WorkerOutput> outputs_;
    std::string progress_, methods_progress_;
    std::atomic<float> progress_fraction_{0.0f};
    std::function<void()> notify_;
    std::thread main_thread_, methods_thread_;
};

// The methods of the "one pixel, every method" panel, in display order.
const std::vector<Shading>& AllMethods();

}  // namespace shadelab::app
