#include "core/worker_pool.h"

#include <condition_variable>
#include <mutex>
#include <vector>

namespace shadelab {

namespace {

// One job at a time (busy_). A job is announced by a new generation_; each pool thread that sees
// it takes a seat (seats_) if one is left, runs the work with the next index, and leaves. The
// caller, once its own work(0) has returned, takes back the seats nobody took and waits for the
// threads inside (running_): a thread counts itself in running_ before it looks for a seat, so
// the caller never returns while a thread may still reach for this job's work.
class WorkerPool {
public:
    // 256 pauses take 10-40 us; a gap longer than this between two looks at the clock means the
    // spinning thread was not running.
    static constexpr std::chrono::microseconds kPreempted{300};

    ~WorkerPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_.store(true);
        }
        wake_.notify_all();
        for (std::thread& t : threads_) t.join();
    }

    // False when the pool is in use: the caller then makes its own threads.
    bool TryRun(int threads, const std::function<void(int)>& work) {
        std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
        if (!busy.owns_lock()) return false;
        // A new thread starts from the generation before this job's, so that it sees this job
        // however late it starts.
        const uint64_t before = generation_.load(std::memory_order_relaxed);
        while (int(threads_.size()) < threads - 1) threads_.emplace_back([this, before] { Loop(before); });

        work_.store(&work, std::memory_order_relaxed);
        next_index_.store(1, std::memory_order_relaxed);
        seats_.store(threads - 1, std::memory_order_release);  // publishes work_ to the seat takers
        generation_.fetch_add(1, std::memory_order_seq_cst);
        if (sleepers_.load(std::memory_order_seq_cst) > 0) {
            // Taking the lock orders this against a thread between its last look at
            // generation_ and its wait (see Loop).
            { std::lock_guard<std::mutex> lock(mutex_); }
            wake_.notify_all();
        }

        work(0);

        seats_.exchange(0, std::memory_order_acq_rel);  // late threads stay out
        SpinUntil([this] { return running_.load(std::memory_order_acquire) == 0; });
        return true;
    }

private:
    void Loop(uint64_t seen) {
        for (;;) {
            // Spin for the next job, then sleep. Sleep at once when the spin was preempted (a
            // look at the clock finds much more time gone than 256 pauses take): the cores are
            // oversubscribed, and spinning would only take turns from the thread with the work.
            using Clock = std::chrono::steady_clock;
            const auto spin_end = Clock::now() + kPoolSpin;
            auto last = Clock::now();
            for (int i = 0; generation_.load(std::memory_order_acquire) == seen && !stop_.load(); ++i) {
                CpuRelax();
                if ((i & 255) != 255) continue;
                const auto now = Clock::now();
                const bool preempted = now - last > kPreempted;
                last = now;
                if (preempted || now > spin_end) {
                    std::unique_lock<std::mutex> lock(mutex_);
                    sleepers_.fetch_add(1, std::memory_order_seq_cst);
                    wake_.wait(lock, [&] {
                        return stop_.load() || generation_.load(std::memory_order_seq_cst) != seen;
                    });
                    sleepers_.fetch_sub(1, std::memory_order_relaxed);
                    break;
                }
            }
            if (stop_.load()) return;
            seen = generation_.load(std::memory_order_acquire);

            running_.fetch_add(1, std::memory_order_acq_rel);
            int seats = seats_.load(std::memory_order_acquire);
            while (seats > 0 && !seats_.compare_exchange_weak(seats, seats - 1, std::memory_order_acq_rel))
                ;
            if (seats > 0) {
                const int index = next_index_.fetch_add(1, std::memory_order_relaxed);
                (*work_.load(std::memory_order_relaxed))(index);
            }
            running_.fetch_sub(1, std::memory_order_release);
        }
    }

    std::mutex busy_;   // held for a whole TryRun
    std::mutex mutex_;  // for sleeping and waking only
    std::condition_variable wake_;
    std::vector<std::thread> threads_;  // grown by the TryRun that holds busy_
    std::atomic<const std::function<void(int)>*> work_{nullptr};
    std::atomic<uint64_t> generation_{0};
    std::atomic<int> seats_{0}, running_{0}, next_index_{1}, sleepers_{0};
    std::atomic<bool> stop_{false};
};

}  // namespace

void ShareWork(int threads, const std::function<void(int)>& work) {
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
