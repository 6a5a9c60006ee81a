// `shadelab bench`: run time against error for every shading method (lib/bench does the work).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <string>

#include "bench/bench.h"
#include "bench/stress.h"
#include "commands/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/memory.h"
#if SHADELAB_HAVE_LLVMPIPE
#include "llvmpipe/side_by_side.h"
#endif

namespace shadelab::cli {

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A one-line bar on stderr, redrawn in place; only when stderr is a terminal.
class ProgressBar {
public:
    explicit ProgressBar(bool enabled) : enabled_(enabled) {}
    ~ProgressBar() { Clear(); }
    void Update(double fraction, const std::string& what) {
        if (!enabled_) return;
        constexpr int kWidth = 30;
        const int filled = int(fraction * kWidth + 0.5);
        std::string bar(size_t(std::max(0, std::min(kWidth, filled))), '#');
        bar.resize(kWidth, '.');
        std::string text = what.substr(0, 48);
        std::fprintf(stderr, "\r[%s] %3d%%  %-48s", bar.c_str(), int(fraction * 100 + 0.5), text.c_str());
        std::fflush(stderr);
        drawn_ = true;
    }
    void Clear() {
        if (!drawn_) return;
        std::fprintf(stderr, "\r%88s\r", "");
        std::fflush(stderr);
        drawn_ = false;
    }

private:
    bool enabled_;
    bool drawn_ = false;
};

// `shadelab bench --llvmpipe`: bench-sphere at 16, 64 and 256 slices (--quick: 64), flat,
// Gouraud and Phong, shadelab and llvmpipe frame by frame (llvmpipe/side_by_side.h).
int RunLlvmpipeSideBySide(const BenchArgs& args) {
#if SHADELAB_HAVE_LLVMPIPE
    if (args.threads != 1) throw InputError("--threads", "the llvmpipe comparison runs one thread each");
    llvmpipe::SideBySideConfig config;
    if (args.quick) config.slices = {64};
    if (!args.slices.empty()) config.slices = args.slices;
    config.repeats = args.repeats > 0 ? args.repeats : args.quick ? 11 : 21;
    ProgressBar bar(!args.no_progress && isatty(fileno(stderr)));
    llvmpipe::SideBySide result;
    try {
        result = llvmpipe::RunSideBySide(config, [&](double f, const std::string& what) { bar.Update(f, what); });
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {
        bar.Clear();
        return ReportError(e.what());  // no EGL, no surfaceless platform, not llvmpipe
    }
    bar.Clear();
    std::fputs(llvmpipe::FormatSideBySide(result, config).c_str(), stdout);
    if (!args.json.empty()) WriteFileAtomically(args.json, BenchJson(llvmpipe::SideBySideRecords(result, config)));
    return 0;
#else
    (void)args;
    return ReportError("--llvmpipe: this build has no OpenGL (configured with SHADELAB_VIEWER=OFF)");
#endif
}

}  // namespace

int RunBench(const BenchArgs& args) {
    if (args.threads < 1 || args.threads > 256)
        throw InputError("--threads", std::to_string(args.threads) + " is out of range (1..256)");
    if (args.repeats < 0 || args.repeats > 1000)
        throw InputError("--repeats", std::to_string(args.repeats) + " is out of range (1..1000)");
    if (!args.slices.empty() && !args.llvmpipe)
        throw InputError("--slices", "chooses the tessellations of --llvmpipe; the full run has its own");
    for (int s : args.slices)
        if (s < 3 || s > 2048) throw InputError("--slices", std::to_string(s) + " is out of range (3..2048)");
    if (!args.plot.empty() && !EndsWith(args.plot, ".svg"))
        throw InputError("--plot", "'" + args.plot + "' must end in .svg");

    // Refuse an output folder that does not exist now, not after minutes of measuring.
    for (const std::string* path : {&args.json, &args.plot}) {
        if (path->empty()) continue;
        const std::filesystem::path dir = std::filesystem::path(*path).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir))
            throw InputError(*path, "folder '" + dir.string() + "' does not exist");
    }

    if (args.stress) {
        std::fputs(StressSummary().c_str(), stdout);
        return 0;
    }

    // Freed framebuffers and set-up tables stay in the heap, so each render reuses pages instead
    // of faulting fresh ones in: the timings then measure rendering, not the kernel. (main() has
    // done it already; the bench must not depend on that.)
    KeepFreedMemoryForReuse();

    if (args.llvmpipe) return RunLlvmpipeSideBySide(args);

    BenchConfig config;
    config.quick = args.quick;
    config.threads = args.threads;
    config.warmups = 1;
    config.repeats = args.quick ? 11 : 21;  // scanline frames take milliseconds: many runs
    config.ray_repeats = args.quick ? 1 : 3;
    if (args.repeats > 0) {
        config.repeats = args.repeats;
        config.ray_repeats = std::max(1, std::min(args.repeats, 3));
    }
    const auto cases = DefaultBenchCases(args.quick, args.mesh);

    ProgressBar bar(!args.no_progress && isatty(fileno(stderr)));
    const auto start = std::chrono::steady_clock::now();
    std::printf("shadelab bench%s: %dx%d, %d thread%s, %d timed runs per record after %d warm-up "
                "(raytrace %d), ms = RenderStats::ms (the render alone)\n\n",
                args.quick ? " --quick" : "", config.width, config.height, config.threads,
                config.threads == 1 ? "" : "s", config.repeats, config.warmups, config.ray_repeats);
    std::fflush(stdout);

    const std::vector<BenchRecord> records = RunBench(cases, config, [&](double f, const std::string& what) {
        bar.Update(0.8 * f, what);
    });
    bar.Clear();
    std::fputs(FormatBenchTable(records).c_str(), stdout);
    std::printf("\n%s\n", FormatRatioTable(records).c_str());
    if (const std::string phases = FormatPhaseTable(records, "bench-sphere", 64); !phases.empty())
        std::printf("%s\n", phases.c_str());
    std::fflush(stdout);

    const std::vector<SkipRecord> skips =
        RunSkips(config, [&](double f, const std::string& what) { bar.Update(0.8 + 0.15 * f, what); });
    bar.Clear();
    std::printf("%s\n", FormatSkipTable(skips).c_str());
    std::fflush(stdout);
    if (!args.quick) {
        const auto rays = RunRayThroughput(config, args.mesh, [&](double f, const std::string& what) {
            bar.Update(0.95 + 0.05 * f, what);
        });
        bar.Clear();
        std::printf("%s\n", FormatRayThroughput(rays).c_str());
    }
    std::printf("%s", FormatTargets(CheckTargets(records, skips)).c_str());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("\ntotal %.1f s\n", seconds);

    if (!args.json.empty()) {
        WriteFileAtomically(args.json, BenchJson(records));
        std::string skips_path = args.json;
        if (EndsWith(skips_path, ".json")) skips_path.resize(skips_path.size() - 5);
        WriteFileAtomically(skips_path + "-skips.json", SkipJson(skips));
    }
    if (!args.plot.empty()) WriteFileAtomically(args.plot, BenchPlotSvg(records));
    return 0;
}

}  // namespace shadelab::cli
