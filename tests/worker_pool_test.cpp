// The shared pool (core/worker_pool.h): work shared by claiming pieces, late threads not waited
// for, sleeping threads woken. Named *Thread* so that scripts/tsan.sh runs them under
// ThreadSanitizer.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "core/worker_pool.h"

namespace shadelab {
namespace {

// One job: `pieces` pieces claimed from a counter by whoever runs; returns how many times each
// piece ran and which indices took part.
struct JobResult {
    std::vector<int> runs;
    std::set<int> indices;
    bool caller_was_zero = false;
};

JobResult RunJob(int threads, int pieces) {
    JobResult r;
    std::vector<std::atomic<int>> runs(static_cast<size_t>(pieces));
    std::atomic<int> next{0};
    std::mutex m;
    const auto caller = std::this_thread::get_id();
    ShareWork(threads, [&](int t) {
        {
            std::lock_guard<std::mutex> lock(m);
            r.indices.insert(t);
            if (t == 0) r.caller_was_zero = std::this_thread::get_id() == caller;
        }
        for (int p = next.fetch_add(1); p < pieces; p = next.fetch_add(1)) runs[size_t(p)].fetch_add(1);
    });
    for (auto& n : runs) r.runs.push_back(n.load());
    return r;
}

TEST(WorkerPoolThread, EveryPieceRunsOnceWhoeverTakesPart) {
    for (int threads : {1, 2, 3, 4}) {
        for (int job = 0; job < 300; ++job) {
            const int pieces = 1 + job % 37;
            const JobResult r = RunJob(threads, pieces);
            ASSERT_TRUE(r.caller_was_zero) << threads << " threads, job " << job;
            for (int p = 0; p < pieces; ++p) ASSERT_EQ(r.runs[size_t(p)], 1) << "piece " << p << " of job " << job;
            ASSERT_EQ(*r.indices.begin(), 0);
            ASSERT_LT(*r.indices.rbegin(), threads);          // distinct (a set) and below `threads`
            ASSERT_LE(int(r.indices.size()), threads);
        }
    }
}

// A pool thread that comes late (still waking when the caller has finished) must not run the
// work at all: the work may be gone by then. Rounds alternate between a helper that is spinning
// and one asleep (past kPoolSpin), whose wake-up is slower than the caller's one-piece job; the
// works are kept alive, so that a late run is seen here rather than being undefined behaviour.
TEST(WorkerPoolThread, NoThreadRunsTheWorkAfterShareWorkReturned) {
    constexpr int kRounds = 40;
    std::vector<std::atomic<bool>> returned(kRounds);
    std::atomic<int> late_runs{0}, helper_runs{0};
    std::vector<std::function<void(int)>> works;
    for (int i = 0; i < kRounds; ++i)
        works.emplace_back([&, i](int t) {
            if (t == 0) return;
            helper_runs.fetch_add(1);
            if (returned[size_t(i)].load()) late_runs.fetch_add(1);
        });
    for (int i = 0; i < kRounds; ++i) {
        if (i % 2) std::this_thread::sleep_for(kPoolSpin + std::chrono::milliseconds(2));
        ShareWork(2, works[size_t(i)]);
        returned[size_t(i)] = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // time for a stray helper to show
    EXPECT_EQ(late_runs.load(), 0) << helper_runs.load() << " helper runs in " << kRounds << " rounds";
}

// A sleeping pool thread is woken by new work: a job that cannot finish without a second thread
// (work(0) waits for work(1) to have run) completes.
TEST(WorkerPoolThread, ASleepingHelperIsWokenByNewWork) {
    for (int i = 0; i < 5; ++i) {
        std::this_thread::sleep_for(kPoolSpin + std::chrono::milliseconds(2));
        std::atomic<bool> helper_ran{false};
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        ShareWork(2, [&](int t) {
            if (t != 0) {
                helper_ran = true;
                return;
            }
            SpinUntil([&] { return helper_ran.load() || std::chrono::steady_clock::now() > deadline; });
        });
        EXPECT_TRUE(helper_ran.load()) << "round " << i;
    }
}

// Work that itself shares work (the pool is busy) runs on threads of its own, all of which run.
TEST(WorkerPoolThread, NestedWorkRunsOnItsOwnThreads) {
    std::atomic<int> inner_calls{0};
    ShareWork(2, [&](int) {
        std::vector<int> seen(3, 0);
        std::mutex m;
        ShareWork(3, [&](int t) {
            std::lock_guard<std::mutex> lock(m);
            ++seen[size_t(t)];
        });
        EXPECT_EQ(seen, (std::vector<int>{1, 1, 1}));
        inner_calls.fetch_add(1);
    });
    EXPECT_GE(inner_calls.load(), 1);
    EXPECT_LE(inner_calls.load(), 2);
}

// SharedPieces: thread t of T first runs its own contiguous share, the pieces
// [t n / T, (t + 1) n / T) in order; then, from the last piece back, whatever nobody has claimed.
// The pieces thread t of `threads` runs, in the order it runs them.
std::vector<size_t> RunAs(SharedPieces& pieces, int t, int threads) {
    std::vector<size_t> order;
    pieces.Run(t, threads, [&](size_t i) { order.push_back(i); });
    return order;
}

TEST(WorkerPoolThread, SharedPiecesRunsEachThreadsOwnShareFirst) {
    // Threads called one after another (no concurrency): thread 0 of 2 runs its share [0, 5), then
    // the rest from the end back; thread 1, coming after, finds nothing left.
    SharedPieces two(10);
    EXPECT_EQ(RunAs(two, 0, 2), (std::vector<size_t>{0, 1, 2, 3, 4, 9, 8, 7, 6, 5}));
    EXPECT_TRUE(RunAs(two, 1, 2).empty());
    two.WaitAll();  // (every piece run: returns at once)
    // Thread 2 of 3 first: its share of 10 is [6, 10), then the rest from the end back.
    SharedPieces three(10);
    EXPECT_EQ(RunAs(three, 2, 3), (std::vector<size_t>{6, 7, 8, 9, 5, 4, 3, 2, 1, 0}));
    EXPECT_TRUE(RunAs(three, 0, 3).empty());
    // One thread: the pieces in order (the trace's single-threaded frame relies on it).
    SharedPieces one(5);
    EXPECT_EQ(RunAs(one, 0, 1), (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(WorkerPoolThread, SharedPiecesRunsEveryPieceOnceWhoeverTakesPart) {
    for (int threads : {1, 2, 3, 4}) {
        for (int job = 0; job < 200; ++job) {
            const size_t n = size_t(job % 41);  // none, fewer pieces than threads, many
            SharedPieces pieces(n);
            std::vector<std::atomic<int>> runs(n);
            ShareWork(threads, [&](int t) {
                pieces.Run(t, threads, [&](size_t i) { runs[i].fetch_add(1); });
                pieces.WaitAll();  // every thread that took part returns only when all are done
            });
            for (size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << threads << " threads, piece " << i << " of " << n;
        }
    }
}

}  // namespace
}  // namespace shadelab
