#include "export.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab::lessons {
namespace {

namespace fs = std::filesystem;

std::string Caption(const FigureSpec& s) { return s.caption.empty() ? s.title : s.caption; }

// index.json numbers: FormatNumber's fixed decimals, so reruns give the same bytes.
nlohmann::ordered_json NumberJson(double v) {
    if (!std::isfinite(v)) return nullptr;
    std::string s = FormatNumber(v, 6);
    return nlohmann::ordered_json::parse(s);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> EncodeFigure(const Lesson& lesson, const FigureSpec& spec,
                                                             const FigureResult& result, int png_scale) {
    std::vector<std::pair<std::string, std::string>> files;
    for (const std::string& fmt : spec.formats) {
        std::string rel = lesson.id + "/" + spec.name + "." + fmt;
        if (fmt == "png") files.push_back({rel, EncodePng(Rasterize(result.drawing, png_scale))});
        else files.push_back({rel, ToSvg(result.drawing, result.title)});
    }
    return files;
}

ExportResult ExportLessons(const std::vector<std::string>& names, const ExportOptions& options) {
    if (options.png_scale < 1 || options.png_scale > kMaxPngScale)
        throw InputError("--scale", std::to_string(options.png_scale) + " is out of range [1, " +
                                        std::to_string(kMaxPngScale) + "]");
    // 1. Read every lesson: a malformed one stops the export before anything is written.
    std::vector<Lesson> lessons;
    for (const std::string& n : names) lessons.push_back(LoadLesson(n));
    FigureOptions fo;
    fo.quick = options.quick;

    // 2. Build every figure in memory.
    ExportResult result;
    std::vector<std::pair<std::string, std::string>> files;
    for (const Lesson& lesson : lessons) {
        for (size_t i = 0; i < lesson.figures.size(); ++i) {
            const FigureSpec& spec = lesson.figures[i];
            FigureResult fr;
            try {
                fr = BuildFigure(lesson, spec, fo);
            } catch (const InputError& e) {
                throw InputError(lesson.path, "figures[" + std::to_string(i) + "] '" + spec.name + "': " + e.what());
            } catch (const std::exception& e) {
                throw InputError(lesson.path, "figures[" + std::to_string(i) + "] '" + spec.name +
                                                  "': cannot be made: " + e.what());
            }
            ExportedFigure ef;
            ef.lesson = lesson.id;
            ef.name = spec.name;
            ef.kind = spec.kind + (spec.diagram.empty() ? "" : ":" + spec.diagram) + (spec.plot.empty() ? "" : ":" + spec.plot);
            ef.title = spec.title;
            ef.caption = Caption(spec);
            ef.width = fr.drawing.width();
            ef.height = fr.drawing.height();
            ef.values = fr.values;
            ef.notes = fr.notes;
            for (auto& f : EncodeFigure(lesson, spec, fr, options.png_scale)) {
                ef.files.push_back(f.first);
                files.push_back(std::move(f));
            }
            result.figures.push_back(std::move(ef));
        }
    }

    // 3. The index.
    nlohmann::ordered_json index;
    index["format_version"] = 1;
    index["quick"] = options.quick;
    index["png_scale"] = options.png_scale;
    nlohmann::ordered_json jl = nlohmann::ordered_json::array();
    std::string md = "# shadelab lesson figures\n\nMade by `shadelab export`" +
                     std::string(options.quick ? " --quick" : "") +
                     (options.png_scale > 1 ? " --scale " + std::to_string(options.png_scale) : std::string()) +
                     " from the lesson files; every number in them comes from a render or a trace.\n";
    for (const Lesson& lesson : lessons) {
        nlohmann::ordered_json l;
        l["id"] = lesson.id;
        l["title"] = lesson.title;
        l["file"] = fs::path(lesson.path).filename().string();
        l["summary"] = lesson.summary;
        md += "\n## " + lesson.title + " (`" + lesson.id + "`)\n\n" + lesson.summary + "\n";
        // The steps the viewer plays, as a handout: each one's text and the figure beside it.
        nlohmann::ordered_json steps = nlohmann::ordered_json::array();
        if (!lesson.steps.empty()) md += "\nSteps (`shadelab view " + l["file"].get<std::string>() + "` plays them):\n\n";
        for (size_t i = 0; i < lesson.steps.size(); ++i) {
            const LessonStep& st = lesson.steps[i];
            steps.push_back({{"title", st.title}, {"text", st.text}, {"figure", st.figure}});
            md += std::to_string(i + 1) + ". **" + st.title + ".** " + st.text;
            if (!st.figure.empty()) md += " (Figure: " + st.figure + ".)";
            md += "\n";
        }
        l["steps"] = steps;
        nlohmann::ordered_json figs = nlohmann::ordered_json::array();
        for (const ExportedFigure& f : result.figures) {
            if (f.lesson != lesson.id) continue;
            nlohmann::ordered_json jf;
            jf["name"] = f.name;
            jf["kind"] = f.kind;
            jf["title"] = f.title;
            jf["caption"] = f.caption;
            jf["width"] = f.width;
            jf["height"] = f.height;
            jf["files"] = f.files;
            nlohmann::ordered_json vals = nlohmann::ordered_json::object();
            for (const auto& [k, v] : f.values) vals[k] = NumberJson(v);
            jf["values"] = vals;
            jf["notes"] = f.notes;
            figs.push_back(jf);
            md += "\n### " + f.name + "\n\n" + (f.caption.empty() ? "" : f.caption + "\n\n");
            std::string png, svg;
            for (const std::string& file : f.files) (fs::path(file).extension() == ".png" ? png : svg) = file;
            if (!png.empty()) md += "![" + f.name + "](" + png + ")\n\n";
            if (!svg.empty()) md += "Vector: [" + svg + "](" + svg + ")\n";
            for (const std::string& n : f.notes) md += "\n> " + n + "\n";
        }
        l["figures"] = figs;
        jl.push_back(l);
    }
    index["lessons"] = jl;
    files.push_back({"index.json", index.dump(2) + "\n"});
    files.push_back({"index.md", md});

    // 4. Write.
    std::error_code ec;
    for (const auto& [rel, bytes] : files) {
        fs::path p = fs::path(options.out_dir) / rel;
        fs::create_directories(p.parent_path(), ec);
        if (ec) throw InputError(p.parent_path().string(), "cannot create folder: " + ec.message());
        WriteFileAtomically(p.string(), bytes);
        result.files.push_back(rel);
    }
    return result;
}

}  // namespace shadelab::lessons
