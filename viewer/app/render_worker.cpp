#include "app/render_worker.h"

#include <exception>

namespace shadelab::app {

namespace {
double MsSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

const std::vector<Shading>& AllMethods() {
    static const std::vector<Shading> kAll = {Shading::Flat,      Shading::Gouraud,
                                              Shading::Phong,     Shading::FastPhong,
                                              Shading::Raytrace,  Shading::Reference};
    return kAll;
}

RenderWorker::RenderWorker(std::function<void()> notify)
    : notify_(std::move(notify)), main_thread_([this] { MainLoop(); }), methods_thread_([this] { MethodsLoop(); }) {}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    cv_.notify_all();
    main_thread_.join();
    methods_thread_.join();
}

void RenderWorker::Submit(RenderRequest request) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_ = std::move(request);
    }
    cv_.notify_all();
}

void RenderWorker::SubmitMethods(RenderRequest request) {
    if (request.pick_x < 0) return;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_methods_ = std::move(request);
    }
    cv_.notify_all();
}

std::vector<WorkerOutput> RenderWorker::Drain() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<WorkerOutput> out;
    out.swap(outputs_);
    return out;
}

bool RenderWorker::HasOutput() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !outputs_.empty();
}

bool RenderWorker::Idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !pending_ && !pending_methods_ && !running_ && !running_methods_ && outputs_.empty();
}

std::string RenderWorker::Progress() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!progress_.empty() && !methods_progress_.empty()) return progress_ + "; " + methods_progress_;
    return progress_.empty() ? methods_progress_ : progress_;
}

bool RenderWorker::MethodsSuperseded() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return pending_methods_.has_value() || quit_;
}

// The current method, recording the scanline the replay steps through.
void RenderWorker::MainLoop() {
    for (;;) {
        RenderRequest req;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait(lock, [this] { return quit_ || pending_.has_value(); });
            if (quit_) return;
            req = std::move(*pending_);
            pending_.reset();
            running_ = true;
            progress_ = "rendering " + std::string(ShadingName(req.options.shading)) + " " +
                        std::to_string(req.options.width) + "x" + std::to_string(req.options.height);
        }
        MainResult main;
        main.id = req.id;
        main.submitted = req.submitted;
        const Clock::time_point t0 = Clock::now();
        try {
            RenderResult rr;
            Trace trace = RenderTrace(*req.scene, req.options, Selection::Scanline(req.scanline), &rr);
            main.framebuffer = std::make_shared<Framebuffer>(std::move(rr.framebuffer));
            main.stats = rr.stats;
            main.trace = std::make_shared<Trace>(std::move(trace));
        } catch (const std::exception& e) {
            main.error = e.what();
        }
        main.job_ms = MsSince(t0);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            outputs_.push_back(WorkerOutput{std::move(main), std::nullopt});
            running_ = false;
            progress_.clear();
        }
        if (notify_) notify_();
    }
}

// Every method at the picked pixel, one after another, until a newer request arrives.
void RenderWorker::MethodsLoop() {
    for (;;) {
        RenderRequest req;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait(lock, [this] { return quit_ || pending_methods_.has_value(); });
            if (quit_) return;
            req = std::move(*pending_methods_);
            pending_methods_.reset();
            running_methods_ = true;
        }
        const auto& methods = AllMethods();
        for (size_t i = 0; i < methods.size(); ++i) {
            if (MethodsSuperseded()) break;
            {
                std::lock_guard<std::mutex> lock(mutex_);
                methods_progress_ = "every method at (" + std::to_string(req.pick_x) + ", " +
                                    std::to_string(req.pick_y) + "): " + std::string(ShadingName(methods[i])) +
                                    " (" + std::to_string(i + 1) + "/" + std::to_string(methods.size()) + ")";
            }
            progress_fraction_ = float(i) / float(methods.size());
            MethodResult m;
            m.id = req.id;
            m.shading = methods[i];
            try {
                RenderOptions o = req.options;
                o.shading = methods[i];
                RenderResult rr;
                Trace trace = RenderTrace(*req.scene, o, Selection::Pixel(req.pick_x, req.pick_y), &rr);
                m.framebuffer = std::make_shared<Framebuffer>(std::move(rr.framebuffer));
                m.stats = rr.stats;
                m.trace = std::make_shared<Trace>(std::move(trace));
            } catch (const std::exception& e) {
                m.error = e.what();
            }
            {
                std::lock_guard<std::mutex> lock(mutex_);
                outputs_.push_back(WorkerOutput{std::nullopt, std::move(m)});
            }
            if (notify_) notify_();
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            running_methods_ = false;
            methods_progress_.clear();
            progress_fraction_ = 1.0f;
        }
        if (notify_) notify_();
    }
}

}  // namespace shadelab::app
