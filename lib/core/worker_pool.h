// A few threads kept for the whole run, so that a frame's parallel phases pay neither for
// creating threads (about 0.1 ms each on the project's machines, 5% of a Gouraud frame) nor for
// waking one that sleeps: on these virtual machines waking an idle core takes 30-100 us, and a
// frame that waited for it at each of its phases lost a quarter of its second thread
// (docs/bench.md, "Two threads"). So a pool thread spins for a while after its work before it
// sleeps (as OpenMP runtimes do), and work is shared rather than assigned: the pool threads join
// the calling thread's work if they come in time, and are not waited for if they do not.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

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

}  // namespace shadelab
