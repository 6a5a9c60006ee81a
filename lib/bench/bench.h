// The benchmark harness behind `shadelab bench`, kept in lib/ so the viewer's error view and the
// lessons' speed plot can reuse it: the benchmark scenes, timed runs (median / min / max of
// RenderStats::ms after a warm-up), error against the exact reference (masked to the pixels both
// images cover), the skip table (what each skip saves, measured as a before/after ratio in one
// run), and the outputs: a text table, the ratio table against Gouraud, JSON records
// (../shared/DESIGN.md "Bench JSON") and an SVG plot of time against error.
//
// Nothing here prints: progress goes through a callback the command turns into a bar.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/render.h"
#include "scene/scene.h"

namespace shadelab {

// ---------------------------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------------------------

// bench-sphere (DESIGN.md) with its white light dimmed to 0.5 and three coloured point lights
// added (red upper left, green lower right, blue from above), so several lights and channels
// that differ are exercised. The exact sphere stays, so `--shading reference` still applies.
Scene BenchMultiLight(int slices = 64);

// A torus of 2 * slices * rings triangles (analytic normals) in bench-sphere's camera, light and
// material. BenchLargeMesh() gives 2 * 400 * 128 = 102 400 triangles.
Scene BenchTorus(int slices, int rings);
Scene BenchLargeMesh();

// One scene of the benchmark: what the tables call it and how it is built.
struct BenchCase {
    std::string scene;      // "bench-sphere", "multi-light", "torus", or a mesh file
    int slices = 0;         // the tessellation shown in the tables (0 where it does not apply)
    std::function<Scene()> make;
};

// bench-sphere at 8..512 slices (quick: 16, 64, 256), the multi-light scene at 64 slices and the
// large mesh (`large_mesh` a file for bench-sphere --mesh, empty for the generated torus).
std::vector<BenchCase> DefaultBenchCases(bool quick, const std::string& large_mesh = "");

// ---------------------------------------------------------------------------------------------
// Runs
// ---------------------------------------------------------------------------------------------

// Progress: fraction done in [0, 1] and what is running.
using BenchProgress = std::function<void(double fraction, const std::string& what)>;

struct BenchConfig {
    int width = 1024, height = 1024;
    int threads = 1;
    int repeats = 5;         // timed runs per record, after the warm-up
    int warmups = 1;
    int ray_repeats = 3;     // raytrace / reference are slower: fewer runs
    bool quick = false;
    std::vector<Shading> methods = {Shading::Flat, Shading::Gouraud, Shading::Phong,
                                    Shading::FastPhong, Shading::Raytrace};
};

struct Timing {
    double median = 0.0, min = 0.0, max = 0.0;
    int runs = 0;
};
// Median (mean of the middle two for an even count), min and max of `ms`. Empty -> zeros.
Timing SummarizeTimes(std::vector<double> ms);

// Renders `warmups` times untimed, then `repeats` times, collecting RenderStats::ms (the render
// alone). `last` receives the final render when not null. Throws what Render throws.
Timing TimeRender(const Scene& scene, const RenderOptions& options, int repeats, int warmups,
                  RenderResult* last = nullptr);

// The same for RenderTrace with `selection` (the recorder's cost).
Timing TimeRenderTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                       int repeats, int warmups);

// Error of `image` against `reference`, masked to the pixels both cover (their polygon ids; a
// reference without ids falls back to "not background").
ErrorStats CompareToReference(const Framebuffer& image, const Framebuffer& reference,
                              const Color& background);

// One line of the table / one JSON record.
struct BenchRecord {
    std::string scene;
    int slices = 0;
    size_t triangles = 0;
    std::string method;                 // ShadingName
    int width = 0, height = 0, threads = 1;
    bool available = false;             // false: the method threw (note says why)
    std::string note;
    Timing timing;                      // ms per frame (RenderStats::ms, wall clock)
    Timing cpu;                         // process CPU ms per Render() call (robust under load
                                        // for 1 thread; includes the result's allocation)
    size_t pixels_shaded = 0;
    // Against `--shading reference` (NaN when there is no reference).
    double rms_error = 0.0, max_error = 0.0, psnr = 0.0;
    size_t pixels_compared = 0, only_method = 0, only_reference = 0;
    // fast-phong only: against exact Phong from the same run (NaN otherwise).
    double rms_vs_phong = 0.0, max_vs_phong = 0.0;
    int max_vs_phong_x = -1, max_vs_phong_y = -1;  // where that maximum is
    RenderStats stats;                  // the last timed run's statistics
    // Scanline methods: medians over the timed runs of the frame's phases (RenderStats::setup_ms,
    // clear_ms, scan_ms; NaN for the ray methods).
    double setup_ms = 0.0, clear_ms = 0.0, scan_ms = 0.0;

    // rms_error ... only_reference from a comparison against the reference.
    void SetError(const ErrorStats& e) {
        rms_error = e.rms;
        max_error = e.max_abs;
        psnr = e.psnr;
        pixels_compared = e.pixels;
        only_method = e.only_a;
        only_reference = e.only_b;
    }
};

// Every method of config.methods on every case, each with its error against the reference of
// the same case. Methods that throw are recorded as unavailable and the run goes on.
std::vector<BenchRecord> RunBench(const std::vector<BenchCase>& cases, const BenchConfig& config,
                                  const BenchProgress& progress = {});

// ---------------------------------------------------------------------------------------------
// Skips: what each skip saves, before (doing the work) against after (skipping it)
// ---------------------------------------------------------------------------------------------

struct SkipRecord {
    std::string skip;                   // what is skipped
    std::string before, after;          // the two configurations
    bool available = false;
    std::string note;                   // why unavailable, or counts that show the skip worked
    Timing before_ms, after_ms;         // RenderStats::ms (wall clock)
    Timing before_cpu, after_cpu;       // process CPU ms per call
    bool cpu_meaningful = true;         // false where threads differ (CPU time adds up)
    double ratio() const { return after_ms.median > 0 ? before_ms.median / after_ms.median : 0.0; }
    double min_ratio() const { return after_ms.min > 0 ? before_ms.min / after_ms.min : 0.0; }
    double cpu_ratio() const { return after_cpu.median > 0 ? before_cpu.median / after_cpu.median : 0.0; }
};

// The skip table on bench-sphere 64 slices (quick: fewer repeats): ks = 0 vs ks > 0, attenuation
// off vs on-but-neutral, back-face culling, off-screen rejection, recording (Render's
// NullRecorder, RenderTrace selecting nothing, one recorded scanline), 1 vs 2 threads,
// directional vs point light, a light behind the object, shadow rays for a lone convex object.
std::vector<SkipRecord> RunSkips(const BenchConfig& config, const BenchProgress& progress = {});

// The ray tracer's throughput (issue 4): bench-sphere 256 and the large mesh, 1 and 2 threads.
struct RayThroughput {
    std::string scene;
    int slices = 0;
    size_t triangles = 0;
    int threads = 1;
    bool available = false;
    std::string note;
    Timing timing;         // whole frame (BVH build, primary and shadow rays, shading)
    RenderStats stats;     // bvh_build_ms, primary_rays, shadow_rays of the last run
};
std::vector<RayThroughput> RunRayThroughput(const BenchConfig& config, const std::string& large_mesh = "",
                                            const BenchProgress& progress = {});
std::string FormatRayThroughput(const std::vector<RayThroughput>& rows);

// ---------------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------------

// The main table: one row per record.
std::string FormatBenchTable(const std::vector<BenchRecord>& records);
// Each method's median time over Gouraud's on the same scene, next to the lecture's claims.
std::string FormatRatioTable(const std::vector<BenchRecord>& records);
// Where each scanline method's frame goes on one scene (set-up, clear, scan: medians), beside
// Gouraud's, from the same run.
std::string FormatPhaseTable(const std::vector<BenchRecord>& records, const std::string& scene, int slices);
std::string FormatSkipTable(const std::vector<SkipRecord>& skips);

// The targets of issue 7, checked against the records and skips (PASS / MISS / n/a per line).
struct TargetCheck {
    std::string target;   // "phong <= 2x gouraud (bench-sphere 64)"
    std::string measured; // "1.62x"
    std::optional<bool> met;      // on wall-clock medians; empty: not measurable in this run
    std::optional<bool> met_cpu;  // on CPU-time medians, where that means the same thing
};

// Process CPU time in ms (all threads), for timing single-threaded work on a loaded machine.
double ProcessCpuMs();
std::vector<TargetCheck> CheckTargets(const std::vector<BenchRecord>& records,
                                      const std::vector<SkipRecord>& skips);
std::string FormatTargets(const std::vector<TargetCheck>& checks);

// DESIGN.md's bench JSON: a list of records with scene, slices, triangles, method, width,
// height, threads, ms_median, ms_min, ms_max, rms_error, max_error, and extras (psnr, repeats,
// pixels_shaded, pixels_compared, only_method, only_reference, available, note, rms/max error
// against exact Phong for fast-phong). Unknown values (no reference, method unavailable) are null.
std::string BenchJson(const std::vector<BenchRecord>& records);
// The skip table as a JSON list (skip, before, after, before/after ms, ratio, note); the command
// writes it beside --json as FILE-skips.json.
std::string SkipJson(const std::vector<SkipRecord>& skips);

// Time (x) against RMS error (y), both log axes, one line per method across the bench-sphere
// tessellations (points labelled with their slices), legend, axis labels in text. A slide-sized
// true SVG (1200 x 800). Records without an error or unavailable are left out.
std::string BenchPlotSvg(const std::vector<BenchRecord>& records);

}  // namespace shadelab
