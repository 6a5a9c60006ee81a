// A few threads kept for the whole run, so that a frame's parallel phases pay neither for
// creating threads (about 0.1 ms each on the project's machines, 5% of a Gouraud frame) nor for
// waking one that sleeps: on these virtual machines waking an idle core takes 30-100 us, and a
// frame that waited for it at each of its phases lost a quarter of its second thread
// (docs/bench.md, "Two threads"). So a pool thread spins for a while after its work before it
// sleeps (as OpenMP runtimes do), and work is shared rather than assigned: the pool threads join
// the calling thread's work if they come in time, and are not waited for if they do not.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <chrono>
#include <functional>
#include <thread>
#include <vector>

namespace shadelab {

// How long a pool thread spins, looking for the next piece of shared work, before it sleeps.
// Long enough to span the single-thread frames the benchmark runs between two-thread ones.
inline constexpr std::chrono::microseconds kPoolSpin{5000};

// Runs work(0) on the calling thread and work(1), work(2), ... on up to threads - 1 of the
// shared pool's threads (created on first use) that start before work(0) returns; returns when
// every call that started has returned. A pool thread that is late (still waking, or busy with
// another caller's work) does not run at all: `work` must claim its pieces (an atomic counter
// over blocks) and never count on a given t doing one, and must wait only for pieces that have
// been claimed (SpinUntil on a count of finished pieces), never for a thread. Each t that runs is
// distinct and below `threads`. A call made while the pool is busy runs on threads of its own,
// all of which run. `work` must not throw.
void ShareWork(int threads, const std::function<void(int)>& work);

// One step of a busy wait: the processor's pause hint.
inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
}

// Waits until done() is true: a short spin, then yielding the core (the other thread may have
// been preempted on a shared machine).
template <class Done>
void SpinUntil(Done done) {
    for (int i = 0; !done(); ++i) {
        if (i < 4096)
            CpuRelax();
        else
            std::this_thread::yield();
    }
}

// Pieces of shared work (blocks of vertices, blocks of faces, bands of rows), each run once, by
// the first thread to claim it. Thread t of T first claims its own share, a contiguous run of
// pieces (the t-th T-th of them), so that from frame to frame the same thread runs the same
// pieces and finds the memory they write (a band's rows, a block's set-ups) in its own core's
// cache from the frame before; and since meshes list neighbouring faces together, the faces a
// thread sets up are mostly those its bands scan. On these machines the other core's cache is as
// far away as memory: with the pieces handed out in turn, a two-thread Gouraud frame of
// bench-sphere took 0.88 ms against one thread's 1.15 (1.3x), its set-up took longer on two
// threads than on one, and each thread cleared and scanned its rows 1.4x slower than one thread
// alone; with its own share, 0.57 ms (2.0x; docs/bench.md, "Two threads, steady"). A thread done
// with its share takes any piece still unclaimed, from the last one back: a pool thread that comes
// late (or not at all), or an uneven scene, holds nobody up. WaitAll() waits until every piece
// has been run (by whichever thread claimed it), the barrier between two phases.
class SharedPieces {
public:
    explicit SharedPieces(size_t count) : taken_(count) {}
    // Runs work(i) for each piece i that thread t of `threads` claims.
    template <class Work>
    void Run(int t, int threads, Work&& work) {
        const size_t n = taken_.size();
        for (size_t i = n * size_t(t) / size_t(threads), e = n * size_t(t + 1) / size_t(threads); i < e; ++i)
            if (Claim(i)) Finish(work, i);
        for (size_t i = n; i-- > 0;)
            if (Claim(i)) Finish(work, i);
    }
    // Returns when every piece has been run; what the pieces wrote is visible to the caller.
    void WaitAll() const {
        SpinUntil([&] { return done_.load(std::memory_order_acquire) == taken_.size(); });
    }

private:
    bool Claim(size_t i) {
        return taken_[i].load(std::memory_order_relaxed) == 0 &&
               taken_[i].exchange(1, std::memory_order_acq_rel) == 0;
    }
    template <class Work>
    void Finish(Work& work, size_t i) {
        work(i);
        done_.fetch_add(1, std::memory_order_release);
    }
    std::vector<std::atomic<uint8_t>> taken_;
    std::atomic<size_t> done_{0};
};

}  // namespace shadelab
