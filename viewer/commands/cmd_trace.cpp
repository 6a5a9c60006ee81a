// `shadelab trace SCENE --shading ... (--scanline Y | --pixel X,Y | --rect X0,Y0,X1,Y1) --out FILE.json`
#include <cstdio>
#include <exception>
#include <regex>
#include <string>

#include "commands/commands.h"
#include "commands/render_options.h"
#include "core/error.h"
#include "render/render.h"
#include "trace/trace_json.h"

namespace shadelab::cli {

namespace {

// "X,Y" or "X0,Y0,X1,Y1": `count` integers separated by commas.
std::vector<int> ParseInts(const std::string& text, size_t count, const std::string& option) {
    static const std::regex re(R"(^\s*-?\d{1,9}\s*(,\s*-?\d{1,9}\s*)*$)");
    if (!std::regex_match(text, re))
        throw InputError(option, "'" + text + "' is not a list of " + std::to_string(count) + " integers");
    std::vector<int> v;
    size_t pos = 0;
    while (pos < text.size()) {
        size_t comma = text.find(',', pos);
        if (comma == std::string::npos) comma = text.size();
        v.push_back(std::stoi(text.substr(pos, comma - pos)));
        pos = comma + 1;
    }
    if (v.size() != count)
        throw InputError(option, "'" + text + "' needs " + std::to_string(count) + " integers");
    return v;
}

}  // namespace

int RunTrace(const TraceArgs& args) {
    try {
        RenderOptions o;
        o.shading = ParseShading(args.shading);
        o.interpolation = ParseInterpolation(args.interpolation);
        o.span_eval = ParseSpanEval(args.span_eval);
        o.fast_phong = ParseFastPhongForm(args.fast_phong);
        o.fast_phong_tolerance = GuardToleranceFromLevels(args.guard_tolerance, "--guard-tolerance");
        if (!args.size.empty()) ParseSize(args.size, "--size", o.width, o.height);
        const int chosen = int(args.scanline.has_value()) + int(!args.pixel.empty()) + int(!args.rect.empty());
        if (chosen != 1) throw InputError("trace", "give exactly one of --scanline, --pixel, --rect");
        Scene scene = LoadSceneArgs(args.scene);
        const RenderOptions resolved = ResolveOptions(scene, o, scene.source);
        const int W = resolved.width, H = resolved.height;
        Selection sel;
        if (args.scanline) {
            if (*args.scanline < 0 || *args.scanline >= H)
                throw InputError("--scanline", std::to_string(*args.scanline) + " is outside the image (0.." +
                                                   std::to_string(H - 1) + ")");
            sel = Selection::Scanline(*args.scanline);
        } else if (!args.pixel.empty()) {
            std::vector<int> p = ParseInts(args.pixel, 2, "--pixel");
            if (p[0] < 0 || p[0] >= W || p[1] < 0 || p[1] >= H)
                throw InputError("--pixel", args.pixel + " is outside the " + std::to_string(W) + "x" +
                                                std::to_string(H) + " image");
            sel = Selection::Pixel(p[0], p[1]);
        } else {
            std::vector<int> r = ParseInts(args.rect, 4, "--rect");
            if (r[0] > r[2] || r[1] > r[3]) throw InputError("--rect", "needs X0 <= X1 and Y0 <= Y1");
            if (r[0] < 0 || r[1] < 0 || r[2] >= W || r[3] >= H)
                throw InputError("--rect", args.rect + " is outside the " + std::to_string(W) + "x" +
                                               std::to_string(H) + " image");
            sel = Selection::Rect(r[0], r[1], r[2], r[3]);
        }
        sel.polygons = args.polygons;
        Trace trace = RenderTrace(scene, o, sel);
        WriteTraceJson(trace, args.out);
        std::fprintf(stdout, "%s: %zu events, %zu polygons, %zu ray trees\n", args.out.c_str(),
                     trace.events.size(), trace.polygons.size(), trace.rays.size());
        return 0;
    } catch (const std::exception& e) {
        return ReportError(e.what());
    }
}

}  // namespace shadelab::cli
