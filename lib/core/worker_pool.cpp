#include "core/worker_pool.h"

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace shadelab {

namespace {

class WorkerPool {
public:
    ~WorkerPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : threads_) t.join();
    }

    // False when the pool is in use: the caller then makes its own threads.
    bool TryRun(int threads, const std::function<void(int)>& work) {
        std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
        if (!busy.owns_lock()) return false;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            while (int(threads_.size()) < threads - 1) {
                const int index = int(threads_.size()) + 1;
                threads_.emplace_back([this, index] { Loop(index); });
            }
            work_ = &work;
            active_ = threads;
            pending_ = threads - 1;
            ++generation_;
        }
        wake_.notify_all();
        work(0);
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return pending_ == 0; });
        work_ = nullptr;
        return true;
    }

private:
    void Loop(int index) {
        unsigned long seen = 0;
        for (;;) {
            const std::function<void(int)>* work = nullptr;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
                if (index >= active_) continue;  // this generation needs fewer threads
                work = work_;
            }
            (*work)(index);
            std::lock_guard<std::mutex> lock(mutex_);
            if (--pending_ == 0) done_.notify_one();
        }
    }

    std::mutex busy_;   // held for a whole TryRun
    std::mutex mutex_;  // guards everything below
    std::condition_variable wake_, done_;
    std::vector<std::thread> threads_;
    const std::function<void(int)>* work_ = nullptr;
    int active_ = 0, pending_ = 0;
    unsigned long generation_ = 0;
    bool stop_ = false;
};

}  // namespace

void RunOnThreads(int threads, const std::function<void(int)>& work) {
    if (threads <= 1) {
        work(0);
        return;
    }
    static WorkerPool pool;
    if (pool.TryRun(threads, work)) return;
    std::vector<std::thread> own;
    for (int t = 1; t < threads; ++t) own.emplace_back(work, t);
    work(0);
    for (std::thread& th : own) th.join();
}

}  // namespace shadelab
