// shadelab: the command. With no arguments, or `shadelab view [LESSON|SCENE]`, it opens the
// viewer; every other subcommand is headless (no window, no display needed).
//
// This file only parses the command line (CLI11 stays in this one translation unit, it is
// slow to compile) and hands a plain struct to the subcommand's Run* in commands/.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "commands/commands.h"
#include "core/error.h"
#include "core/memory.h"
#include "scene/scene_loader.h"

using namespace shadelab;
using namespace shadelab::cli;

namespace {

std::string BuiltinList() {
    std::string s = "Built-in scenes:\n";
    for (const BuiltinScene& b : BuiltinScenes()) s += "  " + b.name + "  " + b.description + "\n";
    return s;
}

void AddSceneOptions(CLI::App* cmd, SceneArgs& a) {
    cmd->add_option("SCENE", a.scene, "Scene JSON file, mesh file (OBJ/OFF/PLY/STL) or built-in name")
        ->required();
    cmd->add_option("--slices", a.options.slices, "Built-in scenes: tessellation (slices)");
    cmd->add_option("--mesh", a.options.mesh, "bench-sphere: replace the sphere by this mesh file");
    cmd->add_option("--weighting", a.weighting, "Vertex normals: unweighted (Eq 14-37), area, angle");
}

const char* kShadings = "flat|gouraud|phong|fast-phong|raytrace|reference";

}  // namespace

int main(int argc, char** argv) {
    shadelab::KeepFreedMemoryForReuse();
    CLI::App app{"shadelab: step through the shading models of classic computer graphics"};
    app.require_subcommand(0, 1);
    app.footer("With no subcommand: opens the viewer on the default lesson.");

    // render
    RenderArgs render;
    CLI::App* c_render = app.add_subcommand("render", "Render a scene to PNG or PFM");
    AddSceneOptions(c_render, render.scene);
    c_render->add_option("--shading", render.shading, kShadings)->required();
    c_render->add_option("--size", render.size, "Image size WxH (default: the scene's)");
    c_render->add_option("--threads", render.threads, "Worker threads (0: all cores)");
    c_render->add_option("--out", render.out, "Output FILE.png or FILE.pfm")->required();
    c_render->add_option("--stats", render.stats, "Write render statistics to FILE.json");
    c_render->add_option("--gamma", render.gamma, "PNG only: encode v^(1/gamma) (default 1: linear)");
    c_render->add_option("--interpolation", render.interpolation, "screen (textbook) or perspective");
    c_render->add_option("--span", render.span_eval, "direct (Eq 14-39) or incremental (Eq 14-41 style)");
    c_render->add_option("--fast-phong", render.fast_phong, "vertex (textbook), centroid or quadratic");
    c_render->add_option("--guard-tolerance", render.guard_tolerance,
                         "Fast Phong: the guard's tolerance in 8-bit levels (default 1 = 1/255)");
    c_render->add_option("--supersample", render.supersample, "Ray tracer: n x n samples per pixel");
    c_render->add_flag("--coverage", render.coverage, "Scanline: write hit counts per pixel instead of colour");
    c_render->add_flag("--no-progress", render.no_progress, "No progress bar");
    c_render->footer(BuiltinList());

    // trace
    TraceArgs trace;
    CLI::App* c_trace = app.add_subcommand("trace", "Record the steps of one scanline, pixel or rectangle");
    AddSceneOptions(c_trace, trace.scene);
    c_trace->add_option("--shading", trace.shading, kShadings)->required();
    c_trace->add_option("--size", trace.size, "Image size WxH");
    auto* o_scan = c_trace->add_option("--scanline", trace.scanline, "Record scanline Y (y = 0 at the top)");
    auto* o_pix = c_trace->add_option("--pixel", trace.pixel, "Record pixel X,Y");
    auto* o_rect = c_trace->add_option("--rect", trace.rect, "Record rectangle X0,Y0,X1,Y1 (inclusive)");
    o_scan->excludes(o_pix)->excludes(o_rect);
    o_pix->excludes(o_rect);
    c_trace->add_option("--polygon", trace.polygons, "Only these polygon ids (repeatable)");
    c_trace->add_option("--interpolation", trace.interpolation, "screen or perspective");
    c_trace->add_option("--span", trace.span_eval, "direct or incremental");
    c_trace->add_option("--fast-phong", trace.fast_phong, "vertex, centroid or quadratic");
    c_trace->add_option("--guard-tolerance", trace.guard_tolerance,
                        "Fast Phong: the guard's tolerance in 8-bit levels (default 1 = 1/255)");
    c_trace->add_option("--out", trace.out, "Output FILE.json")->required();
    c_trace->footer(BuiltinList());

    // export
    ExportArgs exp;
    CLI::App* c_export = app.add_subcommand("export", "Write every figure of the lessons (PNG and SVG)");
    c_export->add_option("LESSON", exp.lessons, "Lesson files (lessons/*.json) or names")->required();
    c_export->add_option("--out", exp.out, "Output folder")->required();
    c_export->add_flag("--quick", exp.quick, "Smaller renders");
    c_export->add_option("--scale", exp.scale, "PNGs at 1 to 4 times the figures' size, for slides (SVGs are vectors)");

    // bench
    BenchArgs bench;
    CLI::App* c_bench = app.add_subcommand("bench", "Run time against error for every shading method");
    c_bench->add_flag("--quick", bench.quick, "A short run (under a minute)");
    c_bench->add_flag("--stress", bench.stress, "Print the numerical stress summary instead");
    c_bench->add_option("--json", bench.json, "Write the records to FILE.json");
    c_bench->add_option("--plot", bench.plot, "Write time against error to FILE.svg");
    c_bench->add_option("--large-mesh", bench.mesh, "The large mesh (default: generated, 100k+ triangles)");
    c_bench->add_option("--threads", bench.threads, "Threads for the main table");
    c_bench->add_option("--repeats", bench.repeats, "Timed runs per record (after a warm-up)");
    c_bench->add_flag("--no-progress", bench.no_progress, "No progress bar");
    c_bench->add_flag("--llvmpipe", bench.llvmpipe,
                      "Instead: shadelab against Mesa's llvmpipe (OpenGL), same mesh, size and shading, one thread each");
    c_bench->add_option("--slices", bench.slices, "With --llvmpipe: bench-sphere slices (default 16 64 256; --quick 64)")
        ->delimiter(',');

    // mesh
    MeshArgs mesh;
    CLI::App* c_mesh = app.add_subcommand("mesh", "Write the scene's geometry to a mesh file");
    AddSceneOptions(c_mesh, mesh.scene);
    c_mesh->add_option("--out", mesh.out, "FILE.obj|.off|.ply|.stl")->required();
    c_mesh->add_flag("--ascii", mesh.ascii, "PLY: write ascii instead of binary");
    c_mesh->footer(BuiltinList());

    // info
    InfoArgs info;
    CLI::App* c_info = app.add_subcommand("info", "Mesh or scene statistics and validation");
    c_info->add_option("FILE", info.file, "Mesh file, scene JSON or built-in scene name")->required();

    // diff
    DiffArgs diff;
    CLI::App* c_diff = app.add_subcommand("diff", "Compare two trace files event by event");
    c_diff->add_option("A", diff.a, "Trace JSON")->required();
    c_diff->add_option("B", diff.b, "Trace JSON")->required();
    c_diff->add_option("--tolerance", diff.tolerance, "Largest difference taken as equal");

    // view
    ViewArgs view;
    CLI::App* c_view = app.add_subcommand("view", "Open the viewer (the default with no subcommand)");
    c_view->add_option("TARGET", view.target, "Lesson, scene or mesh file, or built-in scene");
    c_view->add_option("--slices", view.scene_options.slices, "Built-in scenes: tessellation");
    c_view->add_option("--screenshot", view.screenshot, "Render frames, write the window to FILE.png, exit");
    c_view->add_option("--frames", view.frames, "Frames to run before the screenshot / exit");
    c_view->add_option("--script", view.script, "Play a list of actions from FILE");
    c_view->add_option("--dump-state", view.dump_state, "Write what the panels show to FILE.json at exit");
    c_view->add_option("--size", view.size, "Window size WxH");
    c_view->add_option("--text-size", view.text_size, "Text size, 0.5 to 3 (1 = 100%; 1.5 or 2 for a projector)");
    c_view->add_flag("--headless-fallback", view.headless_fallback,
                     "With no display, export the lesson's figures to ./figures instead");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    try {
        if (c_render->parsed()) return RunRender(render);
        if (c_trace->parsed()) return RunTrace(trace);
        if (c_export->parsed()) return RunExport(exp);
        if (c_bench->parsed()) return RunBench(bench);
        if (c_mesh->parsed()) return RunMesh(mesh);
        if (c_info->parsed()) return RunInfo(info);
        if (c_diff->parsed()) return RunDiff(diff);
        if (!c_view->parsed()) view.headless_fallback = true;  // bare `shadelab`
        return RunView(view);
    } catch (const InputError& e) {
        return ReportError(e.what());
    } catch (const std::exception& e) {
        return ReportError(std::string("internal error: ") + e.what());
    }
}
