#include "trace/trace_json.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab {

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "shadelab-trace";

// ----- writing --------------------------------------------------------------------------------

Json Num(double v) {
    if (std::isfinite(v)) return v;
    if (std::isnan(v)) return "nan";
    return v > 0 ? "inf" : "-inf";
}

Json Vec(double x, double y, double z) { return Json::array({Num(x), Num(y), Num(z)}); }
Json Vec(const Vec3& v) { return Vec(v.x, v.y, v.z); }

Json ValueJson(const Value& v) {
    if (v.dim == 3) return Vec(v.v[0], v.v[1], v.v[2]);
    return Num(v.v[0]);
}

Json EventJson(const Event& e) {
    Json j;
    j["kind"] = std::string(EventKindName(e.kind));
    j["eq"] = std::string(EqName(e.eq));
    j["polygon"] = e.polygon;
    j["edge"] = e.edge;
    j["x"] = e.x;
    j["y"] = e.y;
    j["label"] = e.label;
    Json ops = Json::array();
    for (const Operand& o : e.AllOperands()) ops.push_back(Json::array({o.name, ValueJson(o.value)}));
    j["operands"] = std::move(ops);
    j["result"] = ValueJson(e.result);
    if (e.has_direct) j["direct"] = ValueJson(e.direct);
    if (!e.note.empty()) j["note"] = e.note;
    return j;
}

Json RayNodeJson(const RayNode& n) {
    Json j;
    j["id"] = n.id;
    j["parent"] = n.parent;
    j["kind"] = std::string(RayKindName(n.kind));
    j["depth"] = n.depth;
    j["origin"] = Vec(n.origin);
    j["direction"] = Vec(n.direction);
    j["hit"] = n.hit;
    j["t"] = Num(n.t);
    j["object"] = n.object;
    j["primitive"] = n.primitive;
    j["point"] = Vec(n.point);
    j["normal"] = Vec(n.normal);
    j["light"] = n.light;
    j["light_sample"] = n.light_sample;
    j["visibility"] = Num(n.visibility);
    j["weight"] = Vec(n.weight);
    j["contribution"] = Vec(n.contribution);
    if (!n.note.empty()) j["note"] = n.note;
    return j;
}

// ----- reading --------------------------------------------------------------------------------

// Reads one JSON node with a path for messages ("events[3].kind").
class Reader {
public:
    Reader(const std::string& file) : file_(file) {}

    [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
        throw InputError(file_, where + ": " + what);
    }

    const Json& Field(const Json& obj, const std::string& where, const char* name) const {
        if (!obj.is_object()) Fail(where, "expected an object");
        auto it = obj.find(name);
        if (it == obj.end()) Fail(where, std::string("missing field '") + name + "'");
        return *it;
    }
    const Json* Optional(const Json& obj, const char* name) const {
        auto it = obj.find(name);
        return it == obj.end() ? nullptr : &*it;
    }

    double Number(const Json& j, const std::string& where) const {
        if (j.is_number()) return j.get<double>();
        if (j.is_string()) {
            const std::string s = j.get<std::string>();
            if (s == "inf") return std::numeric_limits<double>::infinity();
            if (s == "-inf") return -std::numeric_limits<double>::infinity();
            if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
        }
        Fail(where, "expected a number");
    }
    int Int(const Json& j, const std::string& where) const {
        if (!j.is_number_integer()) Fail(where, "expected an integer");
        const long long v = j.get<long long>();
        if (v < std::numeric_limits<int32_t>::min() || v > std::numeric_limits<int32_t>::max())
            Fail(where, "integer out of range");
        return int(v);
    }
    bool Bool(const Json& j, const std::string& where) const {
        if (!j.is_boolean()) Fail(where, "expected true or false");
        return j.get<bool>();
    }
    std::string String(const Json& j, const std::string& where) const {
        if (!j.is_string()) Fail(where, "expected a string");
        return j.get<std::string>();
    }
    Vec3 Vector(const Json& j, const std::string& where) const {
        if (!j.is_array() || j.size() != 3) Fail(where, "expected [x, y, z]");
        return Vec3(float(Number(j[0], where + "[0]")), float(Number(j[1], where + "[1]")),
                    float(Number(j[2], where + "[2]")));
    }
    Value ValueOf(const Json& j, const std::string& where) const {
        if (j.is_array()) {
            if (j.size() != 3) Fail(where, "expected a number or [x, y, z]");
            Value v;
            v.dim = 3;
            for (int i = 0; i < 3; ++i) v.v[size_t(i)] = Number(j[size_t(i)], where + "[" + std::to_string(i) + "]");
            return v;
        }
        return Value(Number(j, where));
    }
    const Json& Array(const Json& j, const std::string& where) const {
        if (!j.is_array()) Fail(where, "expected an array");
        return j;
    }

    Event EventOf(const Json& j, const std::string& w) const {
        Event e;
        const std::string kind = String(Field(j, w, "kind"), w + ".kind");
        e.kind = EventKindFromName(kind);
        if (e.kind == EventKind::Count) Fail(w + ".kind", "unknown event kind '" + kind + "'");
        const std::string eq = String(Field(j, w, "eq"), w + ".eq");
        e.eq = EqFromName(eq);
        if (e.eq == Eq::Count) Fail(w + ".eq", "unknown equation '" + eq + "'");
        e.polygon = Int(Field(j, w, "polygon"), w + ".polygon");
        e.edge = Int(Field(j, w, "edge"), w + ".edge");
        e.x = Int(Field(j, w, "x"), w + ".x");
        e.y = Int(Field(j, w, "y"), w + ".y");
        e.label = String(Field(j, w, "label"), w + ".label");
        const Json& ops = Array(Field(j, w, "operands"), w + ".operands");
        for (size_t i = 0; i < ops.size(); ++i) {
            const std::string wo = w + ".operands[" + std::to_string(i) + "]";
            if (!ops[i].is_array() || ops[i].size() != 2) Fail(wo, "expected [name, value]");
            const std::string name = String(ops[i][0], wo + "[0]");
            if (name.size() > Symbol::kCapacity)
                Fail(wo + "[0]", "operand name '" + name + "' is longer than 15 characters");
            e.operands.push_back({name, ValueOf(ops[i][1], wo + "[1]")});
        }
        e.result = ValueOf(Field(j, w, "result"), w + ".result");
        if (const Json* d = Optional(j, "direct")) {
            e.has_direct = true;
            e.direct = ValueOf(*d, w + ".direct");
        }
        if (const Json* n = Optional(j, "note")) e.note = String(*n, w + ".note");
        return e;
    }

    RayNode NodeOf(const Json& j, const std::string& w) const {
        RayNode n;
        n.id = Int(Field(j, w, "id"), w + ".id");
        n.parent = Int(Field(j, w, "parent"), w + ".parent");
        const std::string kind = String(Field(j, w, "kind"), w + ".kind");
        bool known = false;
        for (RayKind k : {RayKind::Primary, RayKind::Shadow, RayKind::Reflection, RayKind::Refraction})
            if (RayKindName(k) == kind) { n.kind = k; known = true; }
        if (!known) Fail(w + ".kind", "unknown ray kind '" + kind + "'");
        n.depth = Int(Field(j, w, "depth"), w + ".depth");
        n.origin = Vector(Field(j, w, "origin"), w + ".origin");
        n.direction = Vector(Field(j, w, "direction"), w + ".direction");
        n.hit = Bool(Field(j, w, "hit"), w + ".hit");
        n.t = float(Number(Field(j, w, "t"), w + ".t"));
        n.object = Int(Field(j, w, "object"), w + ".object");
        n.primitive = Int(Field(j, w, "primitive"), w + ".primitive");
        n.point = Vector(Field(j, w, "point"), w + ".point");
        n.normal = Vector(Field(j, w, "normal"), w + ".normal");
        n.light = Int(Field(j, w, "light"), w + ".light");
        n.light_sample = Int(Field(j, w, "light_sample"), w + ".light_sample");
        n.visibility = float(Number(Field(j, w, "visibility"), w + ".visibility"));
        n.weight = Vector(Field(j, w, "weight"), w + ".weight");
        n.contribution = Vector(Field(j, w, "contribution"), w + ".contribution");
        if (const Json* note = Optional(j, "note")) n.note = String(*note, w + ".note");
        return n;
    }

private:
    std::string file_;
};

}  // namespace

std::string TraceToJson(const Trace& t) {
    Json j;
    j["format"] = kFormat;
    j["format_version"] = t.format_version;
    j["scene"] = t.scene;
    j["shading"] = t.shading;
    j["width"] = t.width;
    j["height"] = t.height;
    j["y_down"] = t.y_down;
    j["interpolation"] = t.interpolation;
    Json sel;
    sel["scanline_min"] = t.selection.scanline_min;
    sel["scanline_max"] = t.selection.scanline_max;
    sel["rect"] = Json::array({t.selection.rect_x0, t.selection.rect_y0, t.selection.rect_x1, t.selection.rect_y1});
    sel["polygons"] = t.selection.polygons;
    j["selection"] = std::move(sel);
    Json polys = Json::array();
    for (const TracePolygon& p : t.polygons) {
        Json pj;
        pj["id"] = p.id;
        pj["object"] = p.object;
        pj["face"] = p.face;
        Json s = Json::array(), v = Json::array();
        for (const Vec3& q : p.screen) s.push_back(Vec(q));
        for (const Vec3& q : p.values) v.push_back(Vec(q));
        pj["screen"] = std::move(s);
        pj["values"] = std::move(v);
        polys.push_back(std::move(pj));
    }
    j["polygons"] = std::move(polys);
    Json events = Json::array();
    for (const Event& e : t.events) events.push_back(EventJson(e));
    j["events"] = std::move(events);
    Json rays = Json::array();
    for (const RayTree& r : t.rays) {
        Json rj;
        rj["x"] = r.x;
        rj["y"] = r.y;
        rj["pixel"] = Vec(r.pixel);
        Json nodes = Json::array();
        for (const RayNode& n : r.nodes) nodes.push_back(RayNodeJson(n));
        rj["nodes"] = std::move(nodes);
        rays.push_back(std::move(rj));
    }
    j["rays"] = std::move(rays);
    return j.dump(1) + "\n";
}

void WriteTraceJson(const Trace& trace, const std::string& path) {
    WriteFileAtomically(path, TraceToJson(trace));
}

Trace ParseTraceJson(const std::string& text, const std::string& file) {
    Json j;
    try {
        j = Json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(file, std::string("not valid JSON: ") + e.what());
    } catch (const nlohmann::json::exception& e) {
        // e.g. out_of_range.406 "number overflow parsing '3e333'" (found by fuzz_trace_json)
        throw InputError(file, std::string("not valid JSON: ") + e.what());
    }
    Reader r(file);
    if (!j.is_object()) r.Fail("(top level)", "expected an object");
    Trace t;
    const std::string format = r.String(r.Field(j, "(top level)", "format"), "format");
    if (format != kFormat) r.Fail("format", "expected \"" + std::string(kFormat) + "\", found \"" + format + "\"");
    t.format_version = r.Int(r.Field(j, "(top level)", "format_version"), "format_version");
    if (t.format_version != 1) r.Fail("format_version", "unsupported version " + std::to_string(t.format_version));
    t.scene = r.String(r.Field(j, "(top level)", "scene"), "scene");
    t.shading = r.String(r.Field(j, "(top level)", "shading"), "shading");
    t.width = r.Int(r.Field(j, "(top level)", "width"), "width");
    t.height = r.Int(r.Field(j, "(top level)", "height"), "height");
    if (t.width < 0 || t.height < 0) r.Fail("width", "negative image size");
    t.y_down = r.Bool(r.Field(j, "(top level)", "y_down"), "y_down");
    t.interpolation = r.String(r.Field(j, "(top level)", "interpolation"), "interpolation");
    if (t.interpolation != "screen" && t.interpolation != "perspective")
        r.Fail("interpolation", "expected \"screen\" or \"perspective\"");
    const Json& sel = r.Field(j, "(top level)", "selection");
    t.selection.scanline_min = r.Int(r.Field(sel, "selection", "scanline_min"), "selection.scanline_min");
    t.selection.scanline_max = r.Int(r.Field(sel, "selection", "scanline_max"), "selection.scanline_max");
    const Json& rect = r.Array(r.Field(sel, "selection", "rect"), "selection.rect");
    if (rect.size() != 4) r.Fail("selection.rect", "expected [x0, y0, x1, y1]");
    t.selection.rect_x0 = r.Int(rect[0], "selection.rect[0]");
    t.selection.rect_y0 = r.Int(rect[1], "selection.rect[1]");
    t.selection.rect_x1 = r.Int(rect[2], "selection.rect[2]");
    t.selection.rect_y1 = r.Int(rect[3], "selection.rect[3]");
    const Json& sp = r.Array(r.Field(sel, "selection", "polygons"), "selection.polygons");
    for (size_t i = 0; i < sp.size(); ++i)
        t.selection.polygons.push_back(r.Int(sp[i], "selection.polygons[" + std::to_string(i) + "]"));

    const Json& polys = r.Array(r.Field(j, "(top level)", "polygons"), "polygons");
    for (size_t i = 0; i < polys.size(); ++i) {
        const std::string w = "polygons[" + std::to_string(i) + "]";
        TracePolygon p;
        p.id = r.Int(r.Field(polys[i], w, "id"), w + ".id");
        p.object = r.Int(r.Field(polys[i], w, "object"), w + ".object");
        p.face = r.Int(r.Field(polys[i], w, "face"), w + ".face");
        const Json& s = r.Array(r.Field(polys[i], w, "screen"), w + ".screen");
        for (size_t k = 0; k < s.size(); ++k) p.screen.push_back(r.Vector(s[k], w + ".screen[" + std::to_string(k) + "]"));
        const Json& v = r.Array(r.Field(polys[i], w, "values"), w + ".values");
        for (size_t k = 0; k < v.size(); ++k) p.values.push_back(r.Vector(v[k], w + ".values[" + std::to_string(k) + "]"));
        if (!p.values.empty() && p.values.size() != p.screen.size())
            r.Fail(w + ".values", "expected one value per vertex");
        t.polygons.push_back(std::move(p));
    }
    const Json& events = r.Array(r.Field(j, "(top level)", "events"), "events");
    t.events.reserve(events.size());
    for (size_t i = 0; i < events.size(); ++i) t.events.push_back(r.EventOf(events[i], "events[" + std::to_string(i) + "]"));
    const Json& rays = r.Array(r.Field(j, "(top level)", "rays"), "rays");
    for (size_t i = 0; i < rays.size(); ++i) {
        const std::string w = "rays[" + std::to_string(i) + "]";
        RayTree tree;
        tree.x = r.Int(r.Field(rays[i], w, "x"), w + ".x");
        tree.y = r.Int(r.Field(rays[i], w, "y"), w + ".y");
        tree.pixel = r.Vector(r.Field(rays[i], w, "pixel"), w + ".pixel");
        const Json& nodes = r.Array(r.Field(rays[i], w, "nodes"), w + ".nodes");
        for (size_t k = 0; k < nodes.size(); ++k) {
            RayNode n = r.NodeOf(nodes[k], w + ".nodes[" + std::to_string(k) + "]");
            if (n.parent < -1 || n.parent >= int(nodes.size()) || n.parent == int(k))
                r.Fail(w + ".nodes[" + std::to_string(k) + "].parent", "must name another node of the tree or be -1");
            tree.nodes.push_back(std::move(n));
        }
        t.rays.push_back(std::move(tree));
    }
    return t;
}

Trace ReadTraceJson(const std::string& path) { return ParseTraceJson(ReadWholeFile(path), path); }

}  // namespace shadelab
