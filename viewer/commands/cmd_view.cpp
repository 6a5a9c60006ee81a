// `shadelab view [TARGET]` and bare `shadelab`: the viewer. Without a display, bare `shadelab`
// exports the default lesson's figures instead; `shadelab view` says why it cannot open.
#include <cstdio>
#include <filesystem>

#include "commands/commands.h"
#include "lesson.h"
#ifdef SHADELAB_HAVE_VIEWER
#include "app/app.h"
#endif

namespace shadelab::cli {

namespace {
int HeadlessFallback() {
    std::printf("shadelab: no display; exporting the default lesson's figures to ./figures/ instead\n");
    std::fflush(stdout);
    ExportArgs exp;
    exp.lessons = {lessons::DefaultLessonPath()};
    exp.out = "figures";
    const int code = RunExport(exp);
    if (code == 0)
        std::printf("shadelab: figures written to %s\n",
                    std::filesystem::absolute(exp.out).lexically_normal().string().c_str());
    return code;
}
}  // namespace

int RunView(const ViewArgs& args) {
#ifdef SHADELAB_HAVE_VIEWER
    const int code = app::RunViewerWindow(args);
    if (code != app::kNoDisplay) return code;
    if (args.headless_fallback) return HeadlessFallback();
    return ReportError("cannot open a window (no display: is DISPLAY set? try xvfb-run -a shadelab view ...)");
#else
    if (args.headless_fallback) return HeadlessFallback();
    return ReportError("this shadelab was built without the viewer (SHADELAB_VIEWER=OFF)");
#endif
}

}  // namespace shadelab::cli
