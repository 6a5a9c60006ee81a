// Strict parsing of the render options shared by `shadelab render` and `shadelab trace`
// (--shading, --size, --interpolation, --span, --fast-phong). Bad values throw InputError
// naming the option; the commands turn that into "shadelab: ..." and exit 1.
#pragma once

#include <string>

#include "commands/commands.h"
#include "core/error.h"
#include "render/render.h"

namespace shadelab::cli {

inline Shading ParseShading(const std::string& text) {
    if (auto s = ShadingFromName(text)) return *s;
    throw InputError("--shading", "unknown shading '" + text +
                                      "' (flat, gouraud, phong, fast-phong, raytrace, reference)");
}

inline Interpolation ParseInterpolation(const std::string& text) {
    if (auto i = InterpolationFromName(text)) return *i;
    throw InputError("--interpolation", "unknown interpolation '" + text + "' (screen, perspective)");
}

inline SpanEval ParseSpanEval(const std::string& text) {
    if (auto e = SpanEvalFromName(text)) return *e;
    throw InputError("--span", "unknown span evaluation '" + text + "' (direct, incremental)");
}

inline FastPhongForm ParseFastPhongForm(const std::string& text) {
    if (auto f = FastPhongFormFromName(text)) return *f;
    throw InputError("--fast-phong", "unknown fast-phong form '" + text + "' (vertex, centroid, quadratic)");
}

}  // namespace shadelab::cli
