#include "app/script.h"

#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab::app {

namespace {
struct Arity {
    const char* verb;
    int min, max;
};
constexpr Arity kVerbs[] = {
    {"open", 1, 1},   {"lesson-step", 1, 1}, {"pick", 2, 2},   {"step", 1, 2},
    {"seek", 1, 1},   {"set", 2, 5},         {"add-light", 3, 3}, {"remove-light", 1, 1},
    {"play", 0, 0},   {"pause", 0, 0},       {"key", 1, 1},    {"click", 2, 2},
    {"scroll", 3, 3}, {"wait", 1, 1},        {"screenshot", 1, 1}, {"export", 1, 1},
    {"dump", 1, 1},   {"quit", 0, 0},        {"copy-equation", 0, 1},
};
}  // namespace

Script ParseScript(const std::string& text, const std::string& path) {
    Script script;
    script.path = path;
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        ScriptAction a;
        a.line = number;
        if (!(words >> a.verb)) continue;
        for (std::string w; words >> w;) a.args.push_back(w);
        const Arity* arity = nullptr;
        for (const Arity& v : kVerbs)
            if (a.verb == v.verb) arity = &v;
        if (!arity) throw InputError(path, number, "unknown action '" + a.verb + "'");
        if (int(a.args.size()) < arity->min || int(a.args.size()) > arity->max)
            throw InputError(path, number, "'" + a.verb + "' takes " + std::to_string(arity->min) +
                                               (arity->max != arity->min ? ".." + std::to_string(arity->max) : "") +
                                               " argument(s)");
        script.actions.push_back(std::move(a));
    }
    return script;
}

Script LoadScript(const std::string& path) { return ParseScript(ReadWholeFile(path), path); }

}  // namespace shadelab::app
