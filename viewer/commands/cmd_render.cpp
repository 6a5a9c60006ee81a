// `shadelab render SCENE --shading ... --out FILE.png|.pfm [--stats FILE.json]`
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>

#include "commands/commands.h"
#include "commands/render_options.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "image/image.h"
#include "render/render.h"

namespace shadelab::cli {

namespace {

std::string JsonEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\') { out += '\\'; out += c; }
        else if (static_cast<unsigned char>(c) < 0x20) { char buf[8]; std::snprintf(buf, sizeof buf, "\\u%04x", c); out += buf; }
        else out += c;
    }
    return out;
}

std::string StatsJson(const RenderStats& s, const std::string& scene, const RenderOptions& o) {
    auto num = [](double v) { char buf[64]; std::snprintf(buf, sizeof buf, "%.6g", v); return std::string(buf); };
    std::string j = "{\n";
    auto field = [&](const char* name, const std::string& value, bool last = false) {
        j += "  \"" + std::string(name) + "\": " + value + (last ? "\n" : ",\n");
    };
    field("scene", "\"" + JsonEscape(scene) + "\"");
    field("shading", "\"" + JsonEscape(s.shading) + "\"");
    field("width", std::to_string(s.width));
    field("height", std::to_string(s.height));
    field("threads", std::to_string(s.threads));
    field("threads_used", std::to_string(s.threads_used));
    field("threads_in_setup", std::to_string(s.threads_in_setup));
    field("interpolation", o.interpolation == Interpolation::Perspective ? "\"perspective\"" : "\"screen\"");
    field("span", o.span_eval == SpanEval::Incremental ? "\"incremental\"" : "\"direct\"");
    field("triangles", std::to_string(s.triangles));
    field("polygons", std::to_string(s.polygons));
    field("pixels_shaded", std::to_string(s.pixels_shaded));
    field("pixels_tested", std::to_string(s.pixels_tested));
    field("ms", num(s.ms));
    field("setup_ms", num(s.setup_ms));
    field("clear_ms", num(s.clear_ms));
    field("scan_ms", num(s.scan_ms));
    field("polygons_culled", std::to_string(s.polygons_culled));
    field("polygons_outside", std::to_string(s.polygons_outside));
    field("polygons_clipped", std::to_string(s.polygons_clipped));
    field("degenerate_skipped", std::to_string(s.degenerate_skipped));
    field("fast_phong_accepted", std::to_string(s.fast_phong_accepted));
    field("fast_phong_quads", std::to_string(s.fast_phong_quads));
    field("fast_phong_subdivided", std::to_string(s.fast_phong_subdivided));
    field("fast_phong_fallback", std::to_string(s.fast_phong_fallback));
    field("fast_phong_small", std::to_string(s.fast_phong_small));
    field("fast_phong_unsplit", std::to_string(s.fast_phong_unsplit));
    field("fast_phong_clamped", std::to_string(s.fast_phong_clamped));
    field("fast_phong_highlight", std::to_string(s.fast_phong_highlight));
    field("bvh_build_ms", num(s.bvh_build_ms));
    field("primary_rays", std::to_string(s.primary_rays));
    field("shadow_rays", std::to_string(s.shadow_rays));
    field("secondary_rays", std::to_string(s.secondary_rays));
    field("shadow_rays_skipped", std::to_string(s.shadow_rays_skipped), true);
    return j + "}\n";
}

}  // namespace

int RunRender(const RenderArgs& args) {
    try {
        RenderOptions o;
        o.shading = ParseShading(args.shading);
        o.interpolation = ParseInterpolation(args.interpolation);
        o.span_eval = ParseSpanEval(args.span_eval);
        o.fast_phong = ParseFastPhongForm(args.fast_phong);
        o.fast_phong_tolerance = GuardToleranceFromLevels(args.guard_tolerance, "--guard-tolerance");
        if (!args.size.empty()) ParseSize(args.size, "--size", o.width, o.height);
        o.threads = args.threads;
        o.supersample = args.supersample;
        o.coverage_count = args.coverage;
        o.progress = !args.no_progress && isatty(STDERR_FILENO);
        if (!(args.gamma > 0.0f) || args.gamma > 10.0f)
            throw InputError("--gamma", "must be in (0, 10]");
        const std::string ext = args.out.size() >= 4 ? args.out.substr(args.out.size() - 4) : "";
        if (ext != ".png" && ext != ".pfm")
            throw InputError(args.out, "output must end in .png or .pfm");
        Scene scene = LoadSceneArgs(args.scene);
        RenderResult r = Render(scene, o);
        WriteImage(r.framebuffer.color, args.out, args.gamma);
        if (!args.stats.empty()) {
            RenderOptions resolved = ResolveOptions(scene, o, scene.source);
            WriteFileAtomically(args.stats, StatsJson(r.stats, scene.source.empty() ? scene.name : scene.source, resolved));
        }
        return 0;
    } catch (const std::exception& e) {
        return ReportError(e.what());
    }
}

}  // namespace shadelab::cli
