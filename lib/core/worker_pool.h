// A few threads kept for the whole run, so that a frame's parallel phases do not pay for
// creating threads (about 0.1 ms each on the project's machines, 5% of a Gouraud frame).
#pragma once

#include <functional>

namespace shadelab {

// Runs work(t) for t = 0 .. threads - 1 and returns when every call has returned: t = 0 on the
// calling thread, the others on the shared pool's threads (created on first use). A call made
// while the pool is busy (another thread's frame, or work that itself calls RunOnThreads) runs on
// threads of its own instead, so calls never wait for each other. `work` must not throw.
void RunOnThreads(int threads, const std::function<void(int)>& work);

}  // namespace shadelab
