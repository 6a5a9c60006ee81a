#include "lesson.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "trace/trace.h"

namespace shadelab::lessons {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Reads JSON values strictly, naming "file: field: problem" on any mistake.
class Reader {
public:
    Reader(std::string file, std::string base_dir) : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

    [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
        throw InputError(file_, (field.empty() ? std::string() : field + ": ") + problem);
    }

    static std::string TypeName(const json& j) { return j.type_name(); }

    void RequireObject(const json& j, const std::string& field) const {
        if (!j.is_object()) Fail(field, "expected an object, found " + TypeName(j));
    }

    void CheckKeys(const json& j, const std::string& field, std::initializer_list<const char*> allowed) const {
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool ok = false;
            for (const char* a : allowed) ok = ok || it.key() == a;
            if (!ok) {
                std::string list;
                for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
                Fail(Join(field, it.key()), "unknown key (expected one of: " + list + ")");
            }
        }
    }

    static std::string Join(const std::string& field, const std::string& key) {
        return field.empty() ? key : field + "." + key;
    }

    const json* Find(const json& j, const char* key) const {
        auto it = j.find(key);
        return it == j.end() ? nullptr : &*it;
    }

    std::string String(const json& j, const char* key, const std::string& field, bool required,
                       const std::string& fallback = "") const {
        const json* v = Find(j, key);
        if (!v) {
            if (required) Fail(Join(field, key), "missing (required)");
            return fallback;
        }
        if (!v->is_string()) Fail(Join(field, key), "expected a string, found " + TypeName(*v));
        return v->get<std::string>();
    }

    double Number(const json& v, const std::string& field, double lo, double hi) const {
        if (!v.is_number()) Fail(field, "expected a number, found " + TypeName(v));
        double d = v.get<double>();
        if (!std::isfinite(d) || d < lo || d > hi)
            Fail(field, FormatNumber(d, 6) + " is out of range [" + FormatNumber(lo, 6) + ", " +
                            FormatNumber(hi, 6) + "]");
        return d;
    }

    int Int(const json& v, const std::string& field, int lo, int hi) const {
        if (!v.is_number_integer()) Fail(field, "expected an integer, found " + TypeName(v));
        long long d = v.get<long long>();
        if (d < lo || d > hi)
            Fail(field, std::to_string(d) + " is out of range [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
        return int(d);
    }

    std::optional<int> OptInt(const json& j, const char* key, const std::string& field, int lo, int hi) const {
        const json* v = Find(j, key);
        if (!v) return std::nullopt;
        return Int(*v, Join(field, key), lo, hi);
    }

    bool Bool(const json& j, const char* key, const std::string& field, bool fallback) const {
        const json* v = Find(j, key);
        if (!v) return fallback;
        if (!v->is_boolean()) Fail(Join(field, key), "expected true or false, found " + TypeName(*v));
        return v->get<bool>();
    }

    std::optional<std::array<int, 2>> IntPair(const json& j, const char* key, const std::string& field,
                                              int lo, int hi) const {
        const json* v = Find(j, key);
        if (!v) return std::nullopt;
        std::string f = Join(field, key);
        if (!v->is_array() || v->size() != 2) Fail(f, "expected an array of two integers [x, y]");
        return std::array<int, 2>{Int((*v)[0], f + "[0]", lo, hi), Int((*v)[1], f + "[1]", lo, hi)};
    }

    std::vector<std::string> Words(const json& j, const char* key, const std::string& field,
                                   std::initializer_list<const char*> allowed) const {
        std::vector<std::string> out;
        const json* v = Find(j, key);
        if (!v) return out;
        std::string f = Join(field, key);
        if (!v->is_array()) Fail(f, "expected an array of strings, found " + TypeName(*v));
        for (size_t i = 0; i < v->size(); ++i) {
            std::string fi = f + "[" + std::to_string(i) + "]";
            if (!(*v)[i].is_string()) Fail(fi, "expected a string, found " + TypeName((*v)[i]));
            out.push_back(OneOf((*v)[i].get<std::string>(), fi, allowed));
        }
        return out;
    }

    std::string OneOf(const std::string& word, const std::string& field,
                      std::initializer_list<const char*> allowed, const char* what = "value") const {
        return OneOf(word, field, std::vector<const char*>(allowed), what);
    }
    std::string OneOf(const std::string& word, const std::string& field, const std::vector<const char*>& allowed,
                      const char* what = "value") const {
        std::string list;
        for (const char* a : allowed) {
            if (word == a) return word;
            list += (list.empty() ? "" : ", ") + std::string(a);
        }
        Fail(field, "unknown " + std::string(what) + " '" + word + "' (" + list + ")");
    }

    // A scene: a built-in name or a file relative to the lesson; it must exist.
    std::string Scene(const json& j, const std::string& field, bool required) const {
        std::string spec = String(j, "scene", field, required);
        if (spec.empty()) {
            if (required) Fail(Join(field, "scene"), "empty scene name");
            return spec;
        }
        if (IsBuiltinScene(spec)) return spec;
        fs::path p(spec);
        if (p.is_relative() && !base_dir_.empty()) p = fs::path(base_dir_) / p;
        std::error_code ec;
        if (!fs::is_regular_file(p, ec))
            Fail(Join(field, "scene"), "'" + spec + "' is neither a built-in scene nor a file");
        return p.lexically_normal().string();
    }

    SceneOptions Options(const json& j, const std::string& field) const {
        SceneOptions o;
        if (auto s = OptInt(j, "slices", field, 3, 1024)) o.slices = *s;
        if (const json* w = Find(j, "weighting")) {
            std::string f = Join(field, "weighting");
            if (!w->is_string()) Fail(f, "expected a string, found " + TypeName(*w));
            std::string word = OneOf(w->get<std::string>(), f, {"unweighted", "area", "angle"}, "weighting");
            o.weighting = word == "area"    ? NormalWeighting::AreaWeighted
                          : word == "angle" ? NormalWeighting::AngleWeighted
                                            : NormalWeighting::Unweighted;
        }
        return o;
    }

    std::string Shading(const json& j, const std::string& field, const std::string& fallback,
                        bool allow_wireframe) const {
        const json* v = Find(j, "shading");
        if (!v) return fallback;
        std::string f = Join(field, "shading");
        if (!v->is_string()) Fail(f, "expected a string, found " + TypeName(*v));
        if (allow_wireframe)
            return OneOf(v->get<std::string>(), f,
                         {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference", "wireframe"},
                         "shading");
        return OneOf(v->get<std::string>(), f,
                     {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference"}, "shading");
    }

    ParamValue Param(const std::string& name, const json& v, const std::string& field) const;

    const std::string& file() const { return file_; }

private:
    std::string file_, base_dir_;
};

struct ParamRule {
    const char* name;
    bool numeric;
    double lo, hi;
    std::vector<const char*> words;
};

const std::vector<ParamRule>& ParamRules() {
    static const std::vector<ParamRule> rules = {
        {"ka", true, 0.0, 1.0, {}},
        {"kd", true, 0.0, 1.0, {}},
        {"ks", true, 0.0, 1.0, {}},
        {"n", true, 0.1, 10000.0, {}},
        {"ambient", true, 0.0, 10.0, {}},
        {"color", true, 0.0, 1.0, {}},
        {"slices", true, 3.0, 1024.0, {}},
        {"light_distance", true, 0.05, 1000.0, {}},
        {"eye_distance", true, 0.05, 1000.0, {}},
        {"light_size", true, 0.0, 100.0, {}},
        {"light_samples", true, 1.0, 32.0, {}},
        {"supersample", true, 1.0, 8.0, {}},
        {"guard_tolerance", true, 1e-6, 1.0, {}},
        {"shading", false, 0, 0, {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference", "wireframe"}},
        {"specular", false, 0, 0, {"phong", "blinn"}},
        {"light", false, 0, 0, {"point", "area"}},
        {"fast_phong", false, 0, 0, {"vertex", "centroid", "quadratic"}},
        {"fast_phong_quads", false, 0, 0, {"on", "off"}},
        {"span_eval", false, 0, 0, {"direct", "incremental"}},
        {"interpolation", false, 0, 0, {"screen", "perspective"}},
        {"weighting", false, 0, 0, {"unweighted", "area", "angle"}},
    };
    return rules;
}

const ParamRule* FindRule(const std::string& name) {
    for (const ParamRule& r : ParamRules())
        if (name == r.name) return &r;
    return nullptr;
}

std::string ParamList() {
    std::string s;
    for (const ParamRule& r : ParamRules()) s += (s.empty() ? "" : ", ") + std::string(r.name);
    return s;
}

ParamValue Reader::Param(const std::string& name, const json& v, const std::string& field) const {
    const ParamRule* rule = FindRule(name);
    if (!rule) Fail(field, "unknown parameter '" + name + "' (" + ParamList() + ")");
    ParamValue p;
    if (rule->numeric) {
        if (name == "slices" || name == "light_samples" || name == "supersample") {
            p.number = Int(v, field, int(rule->lo), int(rule->hi));
        } else {
            p.number = Number(v, field, rule->lo, rule->hi);
        }
        p.is_number = true;
        p.text = FormatNumber(p.number);
    } else {
        if (!v.is_string()) Fail(field, "expected a string, found " + TypeName(v));
        p.text = OneOf(v.get<std::string>(), field, rule->words);
    }
    return p;
}

std::map<std::string, ParamValue> ReadSet(const Reader& r, const json& j, const std::string& field) {
    std::map<std::string, ParamValue> out;
    const json* v = r.Find(j, "set");
    if (!v) return out;
    std::string f = Reader::Join(field, "set");
    r.RequireObject(*v, f);
    for (auto it = v->begin(); it != v->end(); ++it)
        out[it.key()] = r.Param(it.key(), it.value(), Reader::Join(f, it.key()));
    return out;
}

std::optional<GridAxis> ReadAxis(const Reader& r, const json& j, const char* key, const std::string& field) {
    const json* v = r.Find(j, key);
    if (!v) return std::nullopt;
    std::string f = Reader::Join(field, key);
    r.RequireObject(*v, f);
    r.CheckKeys(*v, f, {"param", "values"});
    GridAxis axis;
    axis.param = r.String(*v, "param", f, true);
    if (!FindRule(axis.param))
        r.Fail(Reader::Join(f, "param"), "unknown parameter '" + axis.param + "' (" + ParamList() + ")");
    const json* vals = r.Find(*v, "values");
    if (!vals) r.Fail(Reader::Join(f, "values"), "missing (required)");
    if (!vals->is_array() || vals->empty() || vals->size() > 12)
        r.Fail(Reader::Join(f, "values"), "expected an array of 1 to 12 values");
    for (size_t i = 0; i < vals->size(); ++i)
        axis.values.push_back(
            r.Param(axis.param, (*vals)[i], Reader::Join(f, "values") + "[" + std::to_string(i) + "]"));
    return axis;
}

LessonStep ReadStep(const Reader& r, const json& j, const std::string& field) {
    r.RequireObject(j, field);
    r.CheckKeys(j, field, {"title", "text", "scene", "slices", "weighting", "shading", "scanline", "pixel",
                           "equation", "width", "height", "figure", "fast_phong", "guard_tolerance", "span_eval",
                           "interpolation", "tab"});
    LessonStep s;
    s.title = r.String(j, "title", field, true);
    s.text = r.String(j, "text", field, true);
    s.scene = r.Scene(j, field, false);
    s.scene_options = r.Options(j, field);
    s.shading = r.Shading(j, field, s.scene.empty() ? "" : "gouraud", false);
    s.scanline = r.OptInt(j, "scanline", field, 0, 8191);
    s.pixel = r.IntPair(j, "pixel", field, 0, 8191);
    s.equation = r.String(j, "equation", field, false);
    if (!s.equation.empty() && EqFromName(s.equation) == Eq::Count)
        r.Fail(Reader::Join(field, "equation"),
               "unknown equation '" + s.equation + "' (14-37 .. 14-48, illumination, depth-test, fill-rule)");
    if (auto w = r.OptInt(j, "width", field, 16, 4096)) s.width = *w;
    if (auto h = r.OptInt(j, "height", field, 16, 4096)) s.height = *h;
    s.figure = r.String(j, "figure", field, false);
    if (const std::string form = r.String(j, "fast_phong", field, false); !form.empty()) {
        s.fast_phong = FastPhongFormFromName(form);
        if (!s.fast_phong)
            r.Fail(Reader::Join(field, "fast_phong"), "unknown form '" + form + "' (vertex, centroid, quadratic)");
    }
    // (The figures' guard_tolerance, span_eval and interpolation parameters: the same ranges and
    // messages.)
    if (const json* g = r.Find(j, "guard_tolerance"))
        s.guard_tolerance = r.Param("guard_tolerance", *g, Reader::Join(field, "guard_tolerance")).number;
    if (const json* e = r.Find(j, "span_eval"))
        s.span_eval = SpanEvalFromName(r.Param("span_eval", *e, Reader::Join(field, "span_eval")).text);
    if (const json* e = r.Find(j, "interpolation"))
        s.interpolation = InterpolationFromName(r.Param("interpolation", *e, Reader::Join(field, "interpolation")).text);
    s.tab = r.String(j, "tab", field, false);
    if (!s.tab.empty())
        r.OneOf(s.tab, Reader::Join(field, "tab"), std::vector<const char*>(kLessonTabs.begin(), kLessonTabs.end()),
                "panel");
    if (s.scanline && s.height && *s.scanline >= s.height)
        r.Fail(Reader::Join(field, "scanline"), std::to_string(*s.scanline) + " is outside the image (height " +
                                                    std::to_string(s.height) + ")");
    if (s.pixel && s.width && ((*s.pixel)[0] >= s.width || (*s.pixel)[1] >= s.height))
        r.Fail(Reader::Join(field, "pixel"), "outside the image");
    return s;
}

FigureSpec ReadFigure(const Reader& r, const json& j, const std::string& field) {
    r.RequireObject(j, field);
    FigureSpec f;
    f.kind = r.String(j, "kind", field, true);
    r.OneOf(f.kind, Reader::Join(field, "kind"), {"render", "grid", "diagram", "plot"}, "figure kind");
    r.CheckKeys(j, field, {"name", "kind", "width", "height", "formats", "title", "caption", "scene", "slices",
                           "weighting", "shading", "set", "overlays", "compare", "heat_scale", "rows", "cols",
                           "diagram", "plot", "scanline", "pixel", "frame", "polygon", "vertex", "x_range", "series",
                           "derivative", "log_x", "log_y", "bench", "tessellations", "steps"});
    f.name = r.String(j, "name", field, true);
    if (f.name.empty() || f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") != std::string::npos)
        r.Fail(Reader::Join(field, "name"), "'" + f.name + "' must be lower-case letters, digits, '-' or '_'");
    const json* w = r.Find(j, "width");
    const json* h = r.Find(j, "height");
    if (!w) r.Fail(Reader::Join(field, "width"), "missing (required)");
    if (!h) r.Fail(Reader::Join(field, "height"), "missing (required)");
    f.width = r.Int(*w, Reader::Join(field, "width"), 16, 4096);
    f.height = r.Int(*h, Reader::Join(field, "height"), 16, 4096);
    f.formats = r.Words(j, "formats", field, {"png", "svg"});
    if (r.Find(j, "formats") && f.formats.empty()) r.Fail(Reader::Join(field, "formats"), "empty list");
    if (f.formats.empty()) f.formats = {"png", "svg"};
    f.title = r.String(j, "title", field, false);
    f.caption = r.String(j, "caption", field, false);

    bool needs_scene = f.kind != "plot" || r.String(j, "plot", field, false) == "profile";
    f.scene = r.Scene(j, field, needs_scene);
    f.scene_options = r.Options(j, field);
    f.shading = r.Shading(j, field, "gouraud", true);
    f.set = ReadSet(r, j, field);
    f.overlays = r.Words(j, "overlays", field, {"wireframe", "scanline", "pixel", "guard"});
    if (const json* c = r.Find(j, "compare")) {
        std::string cf = Reader::Join(field, "compare");
        if (!c->is_string()) r.Fail(cf, "expected a string, found " + Reader::TypeName(*c));
        f.compare = r.OneOf(c->get<std::string>(), cf,
                            {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference"}, "shading");
    }
    if (const json* hs = r.Find(j, "heat_scale")) f.heat_scale = r.Number(*hs, Reader::Join(field, "heat_scale"), 1e-6, 10.0);
    f.rows = ReadAxis(r, j, "rows", field);
    f.cols = ReadAxis(r, j, "cols", field);
    if (f.kind == "grid" && !f.rows && !f.cols) r.Fail(Reader::Join(field, "rows"), "a grid needs rows or cols");
    if (f.kind != "grid" && (f.rows || f.cols))
        r.Fail(Reader::Join(field, f.rows ? "rows" : "cols"), "only grid figures have rows and cols");

    f.diagram = r.String(j, "diagram", field, f.kind == "diagram");
    if (f.kind == "diagram")
        r.OneOf(f.diagram, Reader::Join(field, "diagram"),
                {"vertex-normals", "scanline-interpolation", "incremental-step", "normal-interpolation",
                 "forward-differences", "ray-paths", "ray-tree", "raster-vs-ray"},
                "diagram");
    else if (!f.diagram.empty())
        r.Fail(Reader::Join(field, "diagram"), "only diagram figures have a diagram");
    f.plot = r.String(j, "plot", field, f.kind == "plot");
    if (f.kind == "plot")
        r.OneOf(f.plot, Reader::Join(field, "plot"), {"profile", "time-vs-error", "frame-phases"}, "plot");
    else if (!f.plot.empty())
        r.Fail(Reader::Join(field, "plot"), "only plot figures have a plot");

    f.scanline = r.OptInt(j, "scanline", field, 0, 8191);
    if (f.scanline && *f.scanline >= f.height)
        r.Fail(Reader::Join(field, "scanline"),
               std::to_string(*f.scanline) + " is outside the image (height " + std::to_string(f.height) + ")");
    f.frame = r.IntPair(j, "frame", field, 16, 4096);
    if (f.frame && !(f.diagram == "ray-paths" || f.diagram == "ray-tree"))
        r.Fail(Reader::Join(field, "frame"), "only ray-paths and ray-tree diagrams have a frame");
    const auto [frame_w, frame_h] = f.PixelFrame();
    f.pixel = r.IntPair(j, "pixel", field, 0, 8191);
    if (f.pixel && ((*f.pixel)[0] >= frame_w || (*f.pixel)[1] >= frame_h))
        r.Fail(Reader::Join(field, "pixel"), "[" + std::to_string((*f.pixel)[0]) + ", " +
                                                 std::to_string((*f.pixel)[1]) + "] is outside the " +
                                                 std::to_string(frame_w) + "x" + std::to_string(frame_h) + " image");
    f.polygon = r.OptInt(j, "polygon", field, 0, 1 << 30);
    f.vertex = r.OptInt(j, "vertex", field, 0, 1 << 30);
    f.x_range = r.IntPair(j, "x_range", field, 0, 8191);
    if (f.x_range && ((*f.x_range)[0] >= (*f.x_range)[1] || (*f.x_range)[1] >= f.width))
        r.Fail(Reader::Join(field, "x_range"), "expected [x0, x1] with x0 < x1 < width");
    f.series = r.Words(j, "series", field,
                       {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference", "fast-phong-vertex",
                        "fast-phong-centroid", "fast-phong-quadratic"});
    f.derivative = r.Bool(j, "derivative", field, true);
    f.log_x = r.Bool(j, "log_x", field, false);
    f.log_y = r.Bool(j, "log_y", field, false);
    f.bench = r.String(j, "bench", field, false);
    if (const json* t = r.Find(j, "tessellations")) {
        std::string tf = Reader::Join(field, "tessellations");
        if (!t->is_array() || t->empty() || t->size() > 16) r.Fail(tf, "expected an array of 1 to 16 integers");
        for (size_t i = 0; i < t->size(); ++i)
            f.tessellations.push_back(r.Int((*t)[i], tf + "[" + std::to_string(i) + "]", 4, 512));
    }
    if (const json* s = r.Find(j, "steps")) f.steps = r.Int(*s, Reader::Join(field, "steps"), 1, 32);
    if ((f.diagram == "scanline-interpolation" || f.diagram == "incremental-step" ||
         f.diagram == "normal-interpolation" || f.diagram == "forward-differences" || f.plot == "profile") &&
        !f.scanline)
        r.Fail(Reader::Join(field, "scanline"), "missing (required for " + (f.plot.empty() ? f.diagram : f.plot) + ")");
    if ((f.diagram == "ray-tree" || f.diagram == "raster-vs-ray" || f.diagram == "ray-paths") && !f.pixel)
        r.Fail(Reader::Join(field, "pixel"), "missing (required for " + f.diagram + ")");
    return f;
}

// Line and column of a byte offset, for JSON syntax errors.
std::string LineOf(const std::string& text, size_t byte) {
    long line = 1;
    for (size_t i = 0; i < byte && i < text.size(); ++i)
        if (text[i] == '\n') ++line;
    return std::to_string(line);
}

}  // namespace

bool IsKnownParam(const std::string& name) { return FindRule(name) != nullptr; }

std::string FormatNumber(double value, int digits) {
    if (!std::isfinite(value)) return value > 0 ? "inf" : value < 0 ? "-inf" : "nan";
    char buf[64];
    if (std::fabs(value) >= 1e15) {  // fixed notation would not fit: 1e+300 and the like
        std::snprintf(buf, sizeof buf, "%.6g", value);
        return buf;
    }
    std::snprintf(buf, sizeof buf, "%.*f", std::clamp(digits, 0, 12), value);
    std::string s = buf;
    if (s.find('.') != std::string::npos) {
        while (!s.empty() && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
}

Lesson ParseLesson(const std::string& text, const std::string& path) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        std::string what = e.what();
        // "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
        size_t at = what.find("parse error");
        if (at != std::string::npos) what = what.substr(at);
        size_t last = what.find("; last read");
        if (last != std::string::npos) what = what.substr(0, last);
        throw InputError(path + ":" + LineOf(text, e.byte) + ": not valid JSON: " + what);
    } catch (const json::exception& e) {
        // e.g. out_of_range.406 "number overflow parsing '1e999'": not a number we can hold.
        std::string what = e.what();
        size_t at = what.find("] ");
        throw InputError(path + ": not valid JSON: " + (at != std::string::npos ? what.substr(at + 2) : what));
    }
    Reader r(path, fs::path(path).parent_path().string());
    r.RequireObject(j, "");
    r.CheckKeys(j, "", {"title", "summary", "steps", "figures", "format_version"});
    Lesson lesson;
    lesson.path = path;
    lesson.id = fs::path(path).stem().string();
    if (const json* v = r.Find(j, "format_version")) r.Int(*v, "format_version", 1, 1);
    lesson.title = r.String(j, "title", "", true);
    lesson.summary = r.String(j, "summary", "", false);
    const json* steps = r.Find(j, "steps");
    if (!steps) r.Fail("steps", "missing (required)");
    if (!steps->is_array()) r.Fail("steps", "expected an array, found " + Reader::TypeName(*steps));
    for (size_t i = 0; i < steps->size(); ++i)
        lesson.steps.push_back(ReadStep(r, (*steps)[i], "steps[" + std::to_string(i) + "]"));
    if (const json* figures = r.Find(j, "figures")) {
        if (!figures->is_array()) r.Fail("figures", "expected an array, found " + Reader::TypeName(*figures));
        std::set<std::string> names;
        for (size_t i = 0; i < figures->size(); ++i) {
            std::string field = "figures[" + std::to_string(i) + "]";
            lesson.figures.push_back(ReadFigure(r, (*figures)[i], field));
            if (!names.insert(lesson.figures.back().name).second)
                r.Fail(field + ".name", "duplicate figure name '" + lesson.figures.back().name + "'");
        }
    }
    for (size_t i = 0; i < lesson.steps.size(); ++i) {
        const std::string& fig = lesson.steps[i].figure;
        bool found = std::any_of(lesson.figures.begin(), lesson.figures.end(),
                                 [&](const FigureSpec& f) { return f.name == fig; });
        if (!fig.empty() && !found)
            r.Fail("steps[" + std::to_string(i) + "].figure", "no figure named '" + fig + "' in this lesson");
    }
    return lesson;
}

std::string LessonsDir() {
    if (const char* env = std::getenv("SHADELAB_LESSONS"); env && *env) return env;
    return SHADELAB_LESSONS_DIR;
}

std::string DefaultLessonPath() { return (fs::path(LessonsDir()) / "03-gouraud.json").string(); }

std::vector<std::string> ListLessons() {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(LessonsDir(), ec))
        if (entry.is_regular_file() && entry.path().extension() == ".json") out.push_back(entry.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

Lesson LoadLesson(const std::string& path_or_name) {
    std::string path = path_or_name;
    std::error_code ec;
    // A bare name ("03-gouraud" or "03-gouraud.json") that is not a file here is looked up in
    // the lessons folder.
    bool bare = path.find('/') == std::string::npos;
    if (bare && !fs::is_regular_file(path, ec)) {
        std::string file = fs::path(path).extension() == ".json" ? path_or_name : path_or_name + ".json";
        path = (fs::path(LessonsDir()) / file).string();
        if (!fs::is_regular_file(path, ec)) {
            std::string names;
            for (const std::string& p : ListLessons()) names += (names.empty() ? "" : ", ") + fs::path(p).stem().string();
            throw InputError(path_or_name, "no such lesson file or lesson name (lessons: " + names + ")");
        }
    }
    return ParseLesson(ReadWholeFile(path), path);
}

}  // namespace shadelab::lessons
