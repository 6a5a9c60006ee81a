// `shadelab export LESSON... --out DIR`: every figure of the lessons as PNG and SVG, and an index.
#include <cstdio>

#include "commands/commands.h"
#include "core/error.h"
#include "export.h"

namespace shadelab::cli {

int RunExport(const ExportArgs& args) {
    try {
        lessons::ExportOptions options;
        options.out_dir = args.out;
        options.quick = args.quick;
        options.png_scale = args.scale;
        lessons::ExportResult r = lessons::ExportLessons(args.lessons, options);
        std::printf("shadelab: wrote %zu figures (%zu files) of %zu lesson%s to %s/ (index.md, index.json)\n",
                    r.figures.size(), r.files.size(), args.lessons.size(), args.lessons.size() == 1 ? "" : "s",
                    args.out.c_str());
        return 0;
    } catch (const InputError& e) {
        return ReportError(e.what());
    }
}

}  // namespace shadelab::cli
