#include "llvmpipe/side_by_side.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "llvmpipe/llvmpipe.h"
#include "scene/scene_loader.h"

namespace shadelab::llvmpipe {

namespace {
constexpr int kBlock = 7;  // timed frames of one renderer in a row

// The scene with its mesh's polygons fanned into the triangles llvmpipe draws (llvmpipe.cpp).
Scene FanTriangles(const Scene& scene) {
    Scene out = scene;
    out.objects[0].mesh = FanTriangulate(scene.objects[0].mesh);
    return out;
}
}  // namespace

SideBySide RunSideBySide(const SideBySideConfig& config, const Progress& progress) {
    SideBySide out;
    Renderer gl(config.width, config.height);
    out.renderer = gl.renderer_name();
    out.threads = gl.threads_note();
    const size_t total = config.slices.size() * config.methods.size();
    size_t done = 0;
    for (int slices : config.slices) {
        Scene scene = BenchSphere(slices);
        const std::string label = "bench-sphere " + std::to_string(slices);
        if (progress) progress(double(done) / double(total), label + ": reference");
        RenderOptions ref_options;
        ref_options.shading = Shading::Reference;
        ref_options.width = config.width;
        ref_options.height = config.height;
        ref_options.threads = 1;
        const Framebuffer reference = Render(scene, ref_options).framebuffer;
        const Scene triangles = FanTriangles(scene);
        for (Shading method : config.methods) {
            if (progress)
                progress(double(done) / double(total), label + ": " + std::string(ShadingName(method)));
            SideBySideRow row;
            row.slices = slices;
            row.method = method;
            RenderOptions o;
            o.shading = method;
            o.width = config.width;
            o.height = config.height;
            o.threads = 1;
            // The variants for the error columns, each drawn once.
            if (method != Shading::Flat) {
                gl.Load(scene, method, /*screen_space=*/true);
                gl.DrawFrame();
                row.gl_screen_error = CompareToReference(gl.ReadBack(), reference, scene.background);
            }
            RenderOptions persp = o;
            persp.interpolation = Interpolation::Perspective;
            const RenderResult ours_persp = Render(scene, persp);
            row.ours_perspective_error = CompareToReference(ours_persp.framebuffer, reference, scene.background);
            if (method != Shading::Flat) {
                row.has_triangles = true;
                row.ours_triangles_error = CompareToReference(Render(triangles, o).framebuffer, reference, scene.background);
                row.ours_triangles_perspective_error =
                    CompareToReference(Render(triangles, persp).framebuffer, reference, scene.background);
            }

            // The timed pairs: shadelab's default against llvmpipe's default, frame by frame.
            gl.Load(scene, method);
            row.triangles = gl.triangles();
            std::vector<double> ours_ms, gl_ms, gl8_ms;
            RenderResult last;
            // Blocks of frames of each renderer in turn, the first two of a block untimed: within
            // a block each renderer runs as it does alone, its caches warm with its own frame
            // (frame by frame alternation measured both a third slower: each evicts the other's
            // framebuffers), and the blocks' turns spread slow drifts of the machine's speed over
            // all three. shadelab's frames reuse one framebuffer's memory, as llvmpipe reuses its
            // framebuffer.
            const int blocks = std::max(1, (config.repeats + kBlock - 1) / kBlock);
            for (int block = 0; block < blocks; ++block) {
                const int timed = std::min(kBlock, config.repeats - block * kBlock);
                for (int i = 0; i < 2 + timed; ++i) {
                    RenderResult r = Render(scene, o);
                    if (i < 2) continue;
                    ours_ms.push_back(r.stats.ms);
                    if (block == blocks - 1 && i == 1 + timed) last = std::move(r);
                }
                for (int i = 0; i < 2 + timed; ++i) {
                    const double g8 = gl.DrawFrame(/*rgba8=*/true);
                    if (i >= 2) gl8_ms.push_back(g8);
                }
                for (int i = 0; i < 2 + timed; ++i) {
                    const double g = gl.DrawFrame();
                    if (i >= 2) gl_ms.push_back(g);
                }
            }
            row.ours = SummarizeTimes(ours_ms);
            row.gl = SummarizeTimes(gl_ms);
            row.gl8 = SummarizeTimes(gl8_ms);
            const Framebuffer gl_image = gl.ReadBack();
            row.ours_error = CompareToReference(last.framebuffer, reference, scene.background);
            row.gl_error = CompareToReference(gl_image, reference, scene.background);
            if (method == Shading::Flat) row.gl_screen_error = row.gl_error;
            {
                const Mask a = gl_image.CoverageMask(), b = ours_persp.framebuffer.CoverageMask();
                row.gl_vs_ours = CompareImages(gl_image.color, ours_persp.framebuffer.color, &a, &b);
            }
            out.rows.push_back(row);
            ++done;
        }
    }
    if (progress) progress(1.0, "done");
    return out;
}

std::string FormatSideBySide(const SideBySide& r, const SideBySideConfig& config) {
    std::string s;
    char line[1024];
    s += "Side by side with Mesa llvmpipe: " + r.renderer + ", " + r.threads + "\n";
    std::snprintf(line, sizeof line,
                  "bench-sphere %dx%d, one thread each; %d timed frames of each renderer, in blocks of %d after 2 untimed "
                  "frames,\nthe renderers' blocks in turn; ms = min (median) per frame.\n", config.width, config.height, config.repeats, kBlock);
    s += line;
    s += "shadelab: RenderStats::ms. llvmpipe: glClear + draw + glFinish into an RGBA32F framebuffer (the image\n"
         "compared) and into an RGBA8 one (timed only). RMS against --shading reference over the pixels both\n"
         "cover; shadelab screen-space (its default) | perspective-correct; llvmpipe perspective-correct (GL's\n"
         "default) | noperspective; gl-ours: llvmpipe against shadelab, both perspective-correct; on GL's\n"
         "triangles: shadelab's RMS when it draws llvmpipe's fan triangles instead of the polygons (screen |\n"
         "perspective; not timed).\n\n";
    std::snprintf(line, sizeof line, "%6s  %-8s %9s  %15s  %15s  %15s  %9s  %21s  %21s  %9s  %21s\n", "slices",
                  "method", "triangles", "shadelab ms", "llvmpipe f32", "llvmpipe rgba8", "rgba8/ours",
                  "RMS shadelab", "RMS llvmpipe", "gl-ours", "on GL's triangles");
    s += line;
    for (const SideBySideRow& row : r.rows) {
        char ours[64], gl[64], gl8[64], rs[64], rg[64], rt[64] = "-";
        std::snprintf(ours, sizeof ours, "%.2f (%.2f)", row.ours.min, row.ours.median);
        std::snprintf(gl, sizeof gl, "%.2f (%.2f)", row.gl.min, row.gl.median);
        std::snprintf(gl8, sizeof gl8, "%.2f (%.2f)", row.gl8.min, row.gl8.median);
        std::snprintf(rs, sizeof rs, "%.4g | %.4g", row.ours_error.rms, row.ours_perspective_error.rms);
        std::snprintf(rg, sizeof rg, "%.4g | %.4g", row.gl_error.rms, row.gl_screen_error.rms);
        if (row.has_triangles)
            std::snprintf(rt, sizeof rt, "%.4g | %.4g", row.ours_triangles_error.rms,
                          row.ours_triangles_perspective_error.rms);
        std::snprintf(line, sizeof line, "%6d  %-8s %9zu  %15s  %15s  %15s  %8.2fx  %21s  %21s  %9.3g  %21s\n",
                      row.slices, std::string(ShadingName(row.method)).c_str(), row.triangles, ours, gl, gl8,
                      row.ours.min > 0 ? row.gl8.min / row.ours.min : 0.0, rs, rg, row.gl_vs_ours.rms, rt);
        s += line;
    }
    return s;
}

std::vector<BenchRecord> SideBySideRecords(const SideBySide& r, const SideBySideConfig& config) {
    std::vector<BenchRecord> records;
    for (const SideBySideRow& row : r.rows) {
        for (int who = 0; who < 2; ++who) {
            BenchRecord rec;
            rec.scene = "bench-sphere";
            rec.slices = row.slices;
            rec.triangles = row.triangles;
            rec.method = (who ? "llvmpipe-" : "") + std::string(ShadingName(row.method));
            rec.width = config.width;
            rec.height = config.height;
            rec.threads = 1;
            rec.available = true;
            rec.timing = who ? row.gl8 : row.ours;
            rec.SetError(who ? row.gl_error : row.ours_error);
            rec.note = who ? r.renderer + ", " + r.threads + ", perspective-correct; ms into RGBA8, error from RGBA32F"
                           : std::string("shadelab, screen-space interpolation, interleaved with llvmpipe");
            records.push_back(rec);
        }
    }
    return records;
}

}  // namespace shadelab::llvmpipe
