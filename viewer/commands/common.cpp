#include <cstdio>
#include <regex>

#include "commands/commands.h"
#include "core/error.h"
#include "image/image.h"

namespace shadelab::cli {

Scene LoadSceneArgs(const SceneArgs& args) {
    SceneOptions options = args.options;
    if (args.weighting == "unweighted") options.weighting = NormalWeighting::Unweighted;
    else if (args.weighting == "area") options.weighting = NormalWeighting::AreaWeighted;
    else if (args.weighting == "angle") options.weighting = NormalWeighting::AngleWeighted;
    else throw InputError("--weighting", "unknown weighting '" + args.weighting + "' (unweighted, area, angle)");
    return LoadScene(args.scene, options);
}

void ParseSize(const std::string& text, const std::string& option, int& width, int& height) {
    static const std::regex re(R"(^\s*(-?\d{1,9})\s*[xX]\s*(-?\d{1,9})\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re))
        throw InputError(option, "'" + text + "' is not a size WxH such as 1024x1024");
    width = std::stoi(m[1]);
    height = std::stoi(m[2]);
    CheckImageSize(width, height, option);
}

int ReportError(const std::string& message) {
    std::fprintf(stderr, "shadelab: %s\n", message.c_str());
    return 1;
}

}  // namespace shadelab::cli
