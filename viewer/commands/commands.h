// The subcommands of `shadelab`. main.cpp parses the command line (CLI11, kept in that one
// file) into these structs; each Run* lives in its own file here and returns the exit code.
// Exit codes: 0 success, 1 bad input (one line on stderr naming the file and the problem),
// 2 usage error (CLI11 reports those before Run* is called).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene_loader.h"

namespace shadelab::cli {

struct SceneArgs {
    std::string scene;         // built-in name, scene JSON or mesh file
    SceneOptions options;      // --slices, --mesh, --weighting
    std::string weighting = "unweighted";
};

struct RenderArgs {
    SceneArgs scene;
    std::string shading = "gouraud";
    std::string size;          // "WxH"; empty: the scene's
    int threads = 1;
    std::string out;
    std::string stats;         // --stats FILE.json
    float gamma = 1.0f;
    std::string interpolation = "screen";
    std::string span_eval = "direct";
    std::string fast_phong = "quadratic";
    double guard_tolerance = 1.0;  // fast Phong's guard, 8-bit levels
    int supersample = 1;
    bool coverage = false;
    bool no_progress = false;
};

struct TraceArgs {
    SceneArgs scene;
    std::string shading = "gouraud";
    std::string size;
    std::optional<int> scanline;
    std::string pixel;         // "X,Y"
    std::string rect;          // "X0,Y0,X1,Y1"
    std::vector<int> polygons; // --polygon ID (repeatable)
    std::string interpolation = "screen";
    std::string span_eval = "direct";
    std::string fast_phong = "quadratic";
    double guard_tolerance = 1.0;  // fast Phong's guard, 8-bit levels
    std::string out;
};

struct ExportArgs {
    std::vector<std::string> lessons;
    std::string out = "figures";
    bool quick = false;        // smaller renders (tests)
    int scale = 1;             // PNGs at this many times the figures' size (slides)
};

struct BenchArgs {
    bool quick = false;
    bool stress = false;
    std::string json;
    std::string plot;
    std::string mesh;          // the large mesh (default: a generated one)
    int threads = 1;
    int repeats = 0;           // 0: default for the mode
    bool no_progress = false;
    bool llvmpipe = false;     // side by side with Mesa's llvmpipe instead of the full run
    std::vector<int> slices;   // --llvmpipe: bench-sphere tessellations (empty: the default)
};

struct MeshArgs {
    SceneArgs scene;
    std::string out;
    bool ascii = false;
};

struct InfoArgs {
    std::string file;
};

struct DiffArgs {
    std::string a, b;
    double tolerance = 1e-6;
};

struct ViewArgs {
    std::string target;        // lesson, scene or mesh; empty: the default lesson
    SceneOptions scene_options;
    std::string screenshot;
    int frames = 0;            // with --screenshot: frames before the shot (0: 3)
    std::string script;
    std::string dump_state;
    std::string size = "1280x800";
    float text_size = 1.0f;    // 1 = 100% (15 px text); larger for a projector
    bool headless_fallback = false;  // no display: export the lesson's figures instead
};

int RunRender(const RenderArgs& args);
int RunTrace(const TraceArgs& args);
int RunExport(const ExportArgs& args);
int RunBench(const BenchArgs& args);
int RunMesh(const MeshArgs& args);
int RunInfo(const InfoArgs& args);
int RunDiff(const DiffArgs& args);
int RunView(const ViewArgs& args);

// Shared helpers (common.cpp).
Scene LoadSceneArgs(const SceneArgs& args);
// "WxH" -> width, height; InputError naming the option on a bad value.
void ParseSize(const std::string& text, const std::string& option, int& width, int& height);
// Prints "shadelab: <message>" on stderr and returns 1.
int ReportError(const std::string& message);

}  // namespace shadelab::cli
