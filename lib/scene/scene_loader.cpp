// Scenes from built-in names, scene JSON files (docs/scene-format.md) and bare mesh files.
#include "scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/generators.h"
#include "scene/mesh_io.h"

namespace shadelab {

namespace fs = std::filesystem;
using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Built-in scenes
// ---------------------------------------------------------------------------------------------
namespace {

Light PointLight(Vec3 position, Color intensity = Color(1.0f), std::string name = "") {
    Light l;
    l.kind = LightKind::Point;
    l.position = position;
    l.intensity = intensity;
    l.name = std::move(name);
    return l;
}

Object MeshObject(std::string name, Mesh mesh, Material m, bool closed) {
    Object o;
    o.name = std::move(name);
    o.mesh = std::move(mesh);
    o.material = m;
    o.closed = closed;
    return o;
}

// An analytic sphere: tessellated for the rasterizer, exact for the tracer and the reference.
Object SphereObject(std::string name, Vec3 c, float r, Material m, int slices = 64, bool trace_exact = true) {
    Object o = MeshObject(std::move(name), UvSphere(slices, std::max(2, slices / 2), r, c), m, true);
    o.exact_sphere = Sphere{c, r};
    o.trace_exact = trace_exact;
    return o;
}

Object FloorObject(float y, float size, Material m, int cells = 8) {
    Object o = MeshObject("floor", PlaneGrid(cells, cells, size, Vec3(0, y, 0)), m, false);
    o.exact_plane = Plane{Vec3(0, y, 0), Vec3(0, 1, 0)};
    return o;
}

Material Matte(Color c, float k_d = 0.7f, float k_s = 0.0f) {
    Material m;
    m.color = c;
    m.k_d = k_d;
    m.k_s = k_s;
    return m;
}

Camera LookAt(Vec3 eye, Vec3 target, float fovy = 45.0f) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.fovy_degrees = fovy;
    return c;
}

Scene Base(const std::string& name, Camera cam, int w = 1024, int h = 1024) {
    Scene s;
    s.name = name;
    s.source = name;
    s.camera = cam;
    s.width = w;
    s.height = h;
    return s;
}

Scene ShadowsTwoLights(const SceneOptions& o) {
    Scene s = Base("shadows-two-lights", LookAt(Vec3(0, 2.2f, 5.5f), Vec3(0, 0.3f, 0)), 800, 600);
    s.ambient = Color(0.6f);
    Material floor = Matte(Color(0.9f));
    floor.k_a = 0.15f;
    s.objects.push_back(FloorObject(-1.0f, 10.0f, floor));
    Material red = Matte(Color(0.9f, 0.25f, 0.2f), 0.7f, 0.4f);
    s.objects.push_back(SphereObject("sphere", Vec3(0, 0, 0), 1.0f, red, o.slices.value_or(64), false));
    s.lights.push_back(PointLight(Vec3(-3, 4, 2), Color(0.7f, 0.7f, 0.6f), "key"));
    s.lights.push_back(PointLight(Vec3(3, 3, 1), Color(0.35f, 0.4f, 0.6f), "fill"));
    return s;
}

Scene MirrorSphere(const SceneOptions& o) {
    Scene s = Base("mirror-sphere", LookAt(Vec3(0, 1.6f, 5.0f), Vec3(0, 0.2f, 0)), 800, 600);
    s.ambient = Color(0.5f);
    Material floor = Matte(Color(0.9f));
    floor.checker = true;
    floor.checker_color = Color(0.15f, 0.2f, 0.5f);
    floor.checker_size = 0.75f;
    s.objects.push_back(FloorObject(-1.0f, 12.0f, floor));
    Material mirror = Matte(Color(0.8f), 0.15f, 0.8f);
    mirror.k_a = 0.02f;
    mirror.n = 200.0f;
    mirror.reflectivity = 0.85f;
    s.objects.push_back(SphereObject("mirror", Vec3(0, 0, 0), 1.0f, mirror, o.slices.value_or(64), true));
    s.objects.push_back(SphereObject("red", Vec3(-2.0f, -0.5f, 0.8f), 0.5f,
                                     Matte(Color(0.9f, 0.2f, 0.15f), 0.8f, 0.3f), 32, true));
    s.objects.push_back(SphereObject("green", Vec3(1.9f, -0.6f, 1.2f), 0.4f,
                                     Matte(Color(0.2f, 0.8f, 0.3f), 0.8f, 0.3f), 32, true));
    s.lights.push_back(PointLight(Vec3(-2, 5, 4), Color(0.9f)));
    return s;
}

Scene GlassSphere(const SceneOptions& o) {
    Scene s = Base("glass-sphere", LookAt(Vec3(0, 1.5f, 4.5f), Vec3(0, -0.1f, 0)), 800, 600);
    s.ambient = Color(0.5f);
    Material floor = Matte(Color(0.95f));
    floor.checker = true;
    floor.checker_color = Color(0.1f);
    floor.checker_size = 0.5f;
    s.objects.push_back(FloorObject(-1.0f, 12.0f, floor));
    Material glass = Matte(Color(1.0f), 0.05f, 0.6f);
    glass.k_a = 0.0f;
    glass.n = 300.0f;
    glass.transparency = 0.9f;
    glass.reflectivity = 0.1f;
    glass.ior = 1.5f;
    s.objects.push_back(SphereObject("glass", Vec3(0, 0, 0), 1.0f, glass, o.slices.value_or(64), true));
    s.lights.push_back(PointLight(Vec3(2, 5, 3), Color(0.9f)));
    s.max_depth = 6;
    return s;
}

Scene SoftShadow(const SceneOptions& o) {
    Scene s = Base("soft-shadow", LookAt(Vec3(0, 2.5f, 5.5f), Vec3(0, -0.2f, 0)), 800, 600);
    s.ambient = Color(0.4f);
    Material floor = Matte(Color(0.9f));
    floor.k_a = 0.2f;
    s.objects.push_back(FloorObject(-1.0f, 10.0f, floor));
    s.objects.push_back(SphereObject("sphere", Vec3(0, 0, 0), 0.8f,
                                     Matte(Color(0.3f, 0.5f, 0.9f), 0.7f, 0.3f), o.slices.value_or(64), true));
    Light area;
    area.kind = LightKind::Area;
    area.position = Vec3(-1.0f, 4.0f, -0.5f);
    area.edge_u = Vec3(2.0f, 0, 0);
    area.edge_v = Vec3(0, 0, 1.5f);
    area.samples = 6;
    area.intensity = Color(0.9f);
    area.name = "area";
    s.lights.push_back(area);
    return s;
}

Scene PolyhedronScene(const SceneOptions& o) {
    Scene s = Base("polyhedron", LookAt(Vec3(1.2f, 1.4f, 3.6f), Vec3(0)), 512, 512);
    Material m = Matte(Color(0.85f, 0.75f, 0.45f), 0.7f, 0.3f);
    m.n = 20.0f;
    Object poly = MeshObject("dodecahedron", Polyhedron("dodecahedron"), m, true);
    (void)o;
    s.objects.push_back(std::move(poly));
    s.lights.push_back(PointLight(Vec3(3, 4, 5)));
    return s;
}

// A few large polygons, for stepping through scanlines: a triangle, a quad and a non-convex
// pentagon in the z = 0 plane, with vertex normals bent so Gouraud and Phong differ visibly.
Scene GouraudDemo(const SceneOptions&) {
    Scene s = Base("gouraud-demo", LookAt(Vec3(0, 0, 3.2f), Vec3(0)), 256, 256);
    Mesh m;
    m.positions = {{-1.0f, -0.8f, 0.0f}, {0.1f, 0.95f, 0.0f}, {0.9f, -0.5f, 0.0f}};
    m.normals = {glm::normalize(Vec3(-0.6f, -0.4f, 1.0f)), glm::normalize(Vec3(0.1f, 0.7f, 1.0f)),
                 glm::normalize(Vec3(0.7f, -0.3f, 1.0f))};
    m.AddFace({0, 2, 1});
    ComputeFaceNormals(m);
    Material mat = Matte(Color(0.9f, 0.8f, 0.6f), 0.75f, 0.4f);
    mat.n = 16.0f;
    s.objects.push_back(MeshObject("triangle", std::move(m), mat, false));
    s.lights.push_back(PointLight(Vec3(1.5f, 1.5f, 3.0f)));
    return s;
}

// A coarse cylinder lit from the side: Gouraud's kinks in the intensity gradient show Mach bands.
Scene MachBands(const SceneOptions& o) {
    Scene s = Base("mach-bands", LookAt(Vec3(0, 0, 4.2f), Vec3(0)), 512, 512);
    Material m = Matte(Color(0.9f), 0.8f, 0.0f);
    m.k_a = 0.05f;
    s.objects.push_back(MeshObject("cylinder", Cylinder(o.slices.value_or(12), 1.0f, 2.4f), m, true));
    Light l;
    l.kind = LightKind::Directional;
    l.direction = glm::normalize(Vec3(-1.0f, 0.0f, -0.6f));
    s.lights.push_back(l);
    return s;
}

struct BuiltinEntry {
    BuiltinScene info;
    std::function<Scene(const SceneOptions&)> make;
};

const std::vector<BuiltinEntry>& Entries() {
    static const std::vector<BuiltinEntry> entries = {
        {{"bench-sphere", "the standard benchmark: unit UV sphere, --slices N (default 64), --mesh FILE"},
         [](const SceneOptions& o) {
             if (o.mesh) {
                 Scene s = BenchSphere(64);
                 Mesh mesh = LoadMesh(*o.mesh);
                 s.objects[0].mesh = std::move(mesh);
                 s.objects[0].exact_sphere.reset();
                 s.objects[0].closed = false;
                 s.name = "bench-sphere --mesh " + *o.mesh;
                 return s;
             }
             return BenchSphere(o.slices.value_or(64));
         }},
        {{"shadows-two-lights", "a sphere on a floor lit by two point lights (two shadows)"}, ShadowsTwoLights},
        {{"mirror-sphere", "a mirror sphere on a checkered floor with two small spheres"}, MirrorSphere},
        {{"glass-sphere", "a glass sphere over a checkered plane (refraction)"}, GlassSphere},
        {{"soft-shadow", "a sphere under an area light (distributed source, soft shadow)"}, SoftShadow},
        {{"polyhedron", "a dodecahedron: a true polyhedron, exact under flat shading"}, PolyhedronScene},
        {{"gouraud-demo", "one large triangle with bent vertex normals, for scanline stepping"}, GouraudDemo},
        {{"mach-bands", "a coarse cylinder lit from the side (--slices N, default 12): Mach bands"}, MachBands},
    };
    return entries;
}

}  // namespace

Scene BenchSphere(int slices) {
    if (slices < 3 || slices > 8192)
        throw InputError("bench-sphere", "--slices " + std::to_string(slices) + " is out of range (3..8192)");
    // Exactly ../shared/DESIGN.md: unit UV sphere, N slices, N/2 stacks, analytic normals.
    Scene s = Base("bench-sphere", LookAt(Vec3(0, 0, 3), Vec3(0)), 1024, 1024);
    s.name = "bench-sphere --slices " + std::to_string(slices);
    s.ambient = Color(1.0f);
    s.background = Color(0.0f);
    s.specular = SpecularModel::Phong;
    Material m;
    m.color = Color(1.0f);
    m.k_a = 0.1f;
    m.k_d = 0.7f;
    m.k_s = 0.5f;
    m.n = 32.0f;
    Object o = MeshObject("sphere", UvSphere(slices, std::max(2, slices / 2), 1.0f, Vec3(0)), m, true);
    o.exact_sphere = Sphere{Vec3(0), 1.0f};
    s.objects.push_back(std::move(o));
    s.lights.push_back(PointLight(Vec3(2, 2, 3), Color(1.0f), "light"));
    return s;
}

const std::vector<BuiltinScene>& BuiltinScenes() {
    static const std::vector<BuiltinScene> list = [] {
        std::vector<BuiltinScene> v;
        for (const auto& e : Entries()) v.push_back(e.info);
        return v;
    }();
    return list;
}

bool IsBuiltinScene(const std::string& name) {
    for (const auto& e : Entries())
        if (e.info.name == name) return true;
    return false;
}

Scene MakeBuiltinScene(const std::string& name, const SceneOptions& options) {
    for (const auto& e : Entries())
        if (e.info.name == name) {
            if (options.slices && (*options.slices < 3 || *options.slices > 8192))
                throw InputError(name, "--slices " + std::to_string(*options.slices) + " is out of range (3..8192)");
            Scene s = e.make(options);
            if (options.weighting != NormalWeighting::Unweighted)
                for (Object& o : s.objects) ComputeVertexNormals(o.mesh, options.weighting);
            return s;
        }
    throw InputError(name, "no such built-in scene");
}

// ---------------------------------------------------------------------------------------------
// Framing a bare mesh
// ---------------------------------------------------------------------------------------------
Scene FrameMesh(Mesh mesh, const std::string& name) {
    Scene s = Base(name, Camera(), 1024, 1024);
    if (mesh.FaceCount() == 0) throw InputError(name, "the mesh has no faces");
    Bounds b = ComputeBounds(mesh);
    Vec3 c = b.Center();
    float r = 0.0f;
    for (Vec3& p : mesh.positions) {
        p -= c;  // centred at the origin
        r = std::max(r, glm::length(p));
    }
    if (!(r > 0.0f) || !std::isfinite(r)) throw InputError(name, "the mesh has no extent (all vertices coincide)");
    // Camera fitted to the bounding sphere: distance so the sphere fills the 45 degree view.
    float dist = r / std::sin(glm::radians(22.5f)) * 1.05f;
    s.camera = LookAt(Vec3(0, 0, dist), Vec3(0));
    s.camera.near_plane = std::max(1e-4f * dist, dist - 2.0f * r);
    s.camera.far_plane = dist + 2.0f * r;
    if (s.camera.near_plane >= s.camera.far_plane) s.camera.near_plane = 0.01f * s.camera.far_plane;
    s.lights.push_back(PointLight(Vec3(2, 2, 3) * (dist / 3.0f)));
    Object o = MeshObject(fs::path(name).filename().string(), std::move(mesh), Material(), false);
    s.objects.push_back(std::move(o));
    return s;
}

// ---------------------------------------------------------------------------------------------
// Scene JSON
// ---------------------------------------------------------------------------------------------
namespace {

// Strict reading of a JSON object: every key must be known, types are checked, and errors
// name the file and the key path ("scene.json: objects[1].material.kd: expected a number").
class Reader {
public:
    Reader(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
        if (!j_.is_object()) Fail(path_.empty() ? "expected a JSON object at the top level" : "expected an object");
    }
    ~Reader() = default;

    [[noreturn]] void Fail(const std::string& what) const {
        throw InputError(file_, path_.empty() ? what : path_ + ": " + what);
    }
    [[noreturn]] void FailKey(const std::string& key, const std::string& what) const {
        throw InputError(file_, Join(key) + ": " + what);
    }
    std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

    void Known(std::initializer_list<const char*> keys) const {
        std::set<std::string> ok(keys.begin(), keys.end());
        for (auto it = j_.begin(); it != j_.end(); ++it)
            if (!ok.count(it.key())) FailKey(it.key(), "unknown key");
    }
    bool Has(const char* key) const { return j_.contains(key); }
    const json& Raw(const char* key) const { return j_.at(key); }

    double Number(const char* key, double fallback, double lo, double hi) const {
        if (!Has(key)) return fallback;
        return NumberValue(j_.at(key), Join(key), lo, hi);
    }
    double NumberValue(const json& v, const std::string& where, double lo, double hi) const {
        if (!v.is_number()) throw InputError(file_, where + ": expected a number");
        double d = v.get<double>();
        if (!std::isfinite(d)) throw InputError(file_, where + ": not finite");
        if (d < lo || d > hi)
            throw InputError(file_, where + ": " + Fmt(d) + " is out of range [" + Fmt(lo) + ", " + Fmt(hi) + "]");
        return d;
    }
    int Int(const char* key, int fallback, int lo, int hi) const {
        if (!Has(key)) return fallback;
        const json& v = j_.at(key);
        if (!v.is_number_integer()) FailKey(key, "expected a whole number");
        long long x = v.get<long long>();
        if (x < lo || x > hi)
            FailKey(key, std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return int(x);
    }
    bool Bool(const char* key, bool fallback) const {
        if (!Has(key)) return fallback;
        if (!j_.at(key).is_boolean()) FailKey(key, "expected true or false");
        return j_.at(key).get<bool>();
    }
    std::string String(const char* key, const std::string& fallback) const {
        if (!Has(key)) return fallback;
        if (!j_.at(key).is_string()) FailKey(key, "expected a string");
        return j_.at(key).get<std::string>();
    }
    std::string Choice(const char* key, const std::string& fallback, std::initializer_list<const char*> options) const {
        std::string s = String(key, fallback);
        for (const char* o : options)
            if (s == o) return s;
        std::string list;
        for (const char* o : options) list += std::string(list.empty() ? "" : ", ") + o;
        FailKey(key, "'" + s + "' is not one of " + list);
    }
    Vec3 Vector(const char* key, Vec3 fallback, double lo = -1e9, double hi = 1e9) const {
        if (!Has(key)) return fallback;
        const json& v = j_.at(key);
        if (!v.is_array() || v.size() != 3) FailKey(key, "expected an array of 3 numbers");
        Vec3 out;
        for (int i = 0; i < 3; ++i) out[i] = float(NumberValue(v[i], Join(key) + "[" + std::to_string(i) + "]", lo, hi));
        return out;
    }
    // A colour: one number (grey) or [r, g, b].
    Color Colour(const char* key, Color fallback, double hi = 1e6) const {
        if (!Has(key)) return fallback;
        if (j_.at(key).is_number()) return Color(float(Number(key, 0, 0, hi)));
        return Vector(key, fallback, 0, hi);
    }
    Reader Child(const char* key) const { return Reader(j_.at(key), Join(key), file_); }

    static std::string Fmt(double d) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", d);
        return buf;
    }

private:
    const json& j_;
    std::string path_;
    const std::string& file_;
};

Material ReadMaterial(const Reader& r) {
    r.Known({"color", "specular_color", "ka", "kd", "ks", "n", "reflectivity", "transparency", "ior",
             "checker", "checker_color", "checker_size"});
    Material m;
    m.color = r.Colour("color", m.color, 1.0);
    m.specular_color = r.Colour("specular_color", m.specular_color, 1.0);
    m.k_a = float(r.Number("ka", m.k_a, 0, 1));
    m.k_d = float(r.Number("kd", m.k_d, 0, 1));
    m.k_s = float(r.Number("ks", m.k_s, 0, 1));
    m.n = float(r.Number("n", m.n, 0, 100000));
    m.reflectivity = float(r.Number("reflectivity", 0, 0, 1));
    m.transparency = float(r.Number("transparency", 0, 0, 1));
    m.ior = float(r.Number("ior", m.ior, 0.1, 10));
    m.checker = r.Bool("checker", false);
    m.checker_color = r.Colour("checker_color", m.checker_color, 1.0);
    m.checker_size = float(r.Number("checker_size", m.checker_size, 1e-6, 1e6));
    return m;
}

// How much geometry a scene file may ask for, counted before it is generated, so a file cannot
// exhaust memory (found by fuzz_scene_json: 64 tori of 1024 x 512 went past 2 GB).
constexpr double kMaxGeneratedFaces = 1048576;  // generators, spheres, planes (1024 x 1024), whole scene
constexpr double kMaxSceneFaces = 20e6;     // everything, mesh files included

struct FaceBudget {
    double generated = 0, total = 0;
    void ChargeGenerated(const Reader& r, const char* key, double faces) {
        generated += faces;
        if (generated > kMaxGeneratedFaces)
            r.FailKey(key, "too much generated geometry: the scene would have " + Count(generated) +
                               " generated polygons (at most " + Count(kMaxGeneratedFaces) + ")");
    }
    void ChargeTotal(const Reader& r, const char* key, double faces) {
        total += faces;
        if (total > kMaxSceneFaces)
            r.FailKey(key, "the scene has more than " + Count(kMaxSceneFaces) + " polygons");
    }
    static std::string Count(double n) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.0f", n);
        return buf;
    }
};

Mesh ReadGenerator(const Reader& g, FaceBudget& budget) {
    g.Known({"type", "slices", "stacks", "level", "radius", "center", "size", "height", "major_radius",
             "minor_radius", "rings", "nx", "nz", "kind"});
    std::string type = g.Choice("type", "", {"uv-sphere", "icosphere", "cube", "cylinder", "torus", "plane-grid", "polyhedron"});
    Vec3 c = g.Vector("center", Vec3(0));
    float radius = float(g.Number("radius", 1.0, 1e-6, 1e6));
    if (type == "uv-sphere") {
        int slices = g.Int("slices", 32, 3, 8192);
        int stacks = g.Int("stacks", std::max(2, slices / 2), 2, 8192);
        budget.ChargeGenerated(g, "slices", double(slices) * stacks);
        return UvSphere(slices, stacks, radius, c);
    }
    if (type == "icosphere") {
        int level = g.Int("level", 2, 0, 8);
        budget.ChargeGenerated(g, "level", 20.0 * std::pow(4.0, level));
        return Icosphere(level, radius, c);
    }
    if (type == "cube") return Cube(float(g.Number("size", 1.0, 1e-6, 1e6)), c);
    if (type == "cylinder") {
        int slices = g.Int("slices", 16, 3, 8192);
        budget.ChargeGenerated(g, "slices", slices + 2.0);
        return Cylinder(slices, radius, float(g.Number("height", 2.0, 1e-6, 1e6)), c);
    }
    if (type == "torus") {
        int slices = g.Int("slices", 32, 3, 8192), rings = g.Int("rings", 16, 3, 8192);
        budget.ChargeGenerated(g, "slices", double(slices) * rings);
        return Torus(slices, rings, float(g.Number("major_radius", 1.0, 1e-6, 1e6)),
                     float(g.Number("minor_radius", 0.35, 1e-6, 1e6)), c);
    }
    if (type == "plane-grid") {
        int nx = g.Int("nx", 8, 1, 4096), nz = g.Int("nz", 8, 1, 4096);
        budget.ChargeGenerated(g, "nx", double(nx) * nz);
        return PlaneGrid(nx, nz, float(g.Number("size", 2.0, 1e-6, 1e6)), c);
    }
    budget.ChargeGenerated(g, "kind", 32);
    return Polyhedron(g.Choice("kind", "dodecahedron", {"dodecahedron", "octahedron", "icosahedron", "prism"}), radius, c);
}

Light ReadLight(const Reader& r) {
    r.Known({"type", "name", "position", "direction", "intensity", "attenuation", "edge_u", "edge_v", "samples"});
    Light l;
    std::string type = r.Choice("type", "point", {"point", "directional", "area"});
    l.kind = type == "point" ? LightKind::Point : type == "directional" ? LightKind::Directional : LightKind::Area;
    l.name = r.String("name", "");
    l.position = r.Vector("position", l.position);
    if (l.kind == LightKind::Directional) {
        if (!r.Has("direction")) r.FailKey("direction", "required for a directional light");
        Vec3 d = r.Vector("direction", Vec3(0));
        if (glm::length(d) < 1e-12f) r.FailKey("direction", "must not be zero");
        l.direction = glm::normalize(d);
    } else if (!r.Has("position")) {
        r.FailKey("position", "required for a " + type + " light");
    }
    l.intensity = r.Colour("intensity", l.intensity);
    if (r.Has("attenuation")) {
        const json& a = r.Raw("attenuation");
        if (!a.is_array() || a.size() != 3) r.FailKey("attenuation", "expected [a0, a1, a2]");
        l.attenuation.enabled = true;
        l.attenuation.a0 = float(r.NumberValue(a[0], r.Join("attenuation[0]"), 0, 1e9));
        l.attenuation.a1 = float(r.NumberValue(a[1], r.Join("attenuation[1]"), 0, 1e9));
        l.attenuation.a2 = float(r.NumberValue(a[2], r.Join("attenuation[2]"), 0, 1e9));
    }
    if (l.kind == LightKind::Area) {
        if (!r.Has("edge_u") || !r.Has("edge_v")) r.Fail("an area light needs edge_u and edge_v");
        l.edge_u = r.Vector("edge_u", Vec3(0));
        l.edge_v = r.Vector("edge_v", Vec3(0));
        l.samples = r.Int("samples", 4, 1, 64);
        if (glm::length(glm::cross(l.edge_u, l.edge_v)) < 1e-12f) r.Fail("area light edges are parallel or zero");
    }
    return l;
}

Object ReadObject(const Reader& r, const std::string& base_dir, const std::string& file,
                  const std::map<std::string, Material>& materials, FaceBudget& budget) {
    r.Known({"name", "mesh", "generator", "sphere", "plane", "material", "trace_exact", "closed", "weighting",
             "translate", "scale"});
    Object o;
    o.name = r.String("name", "object");
    int sources = int(r.Has("mesh")) + int(r.Has("generator")) + int(r.Has("sphere")) + int(r.Has("plane"));
    if (sources != 1) r.Fail("needs exactly one of mesh, generator, sphere or plane");
    if (r.Has("mesh")) {
        std::string rel = r.String("mesh", "");
        fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
        std::error_code ec;
        if (!fs::exists(p, ec)) r.FailKey("mesh", "mesh file " + p.string() + " does not exist");
        try {
            o.mesh = LoadMesh(p.string());
        } catch (const InputError& e) {
            r.FailKey("mesh", e.what());  // "scene.json: objects[0].mesh: bunny.obj:12: ..." names both files
        }
    } else if (r.Has("generator")) {
        try {
            o.mesh = ReadGenerator(r.Child("generator"), budget);
        } catch (const InputError& e) {
            // The generators' own refusals do not name the file: prefix it and the key path.
            std::string what = e.what();
            if (what.rfind(file + ":", 0) == 0) throw;
            r.FailKey("generator", what);
        }
        o.closed = true;
    } else if (r.Has("sphere")) {
        Reader s = r.Child("sphere");
        s.Known({"center", "radius", "slices"});
        Sphere sp{s.Vector("center", Vec3(0)), float(s.Number("radius", 1.0, 1e-6, 1e6))};
        int slices = s.Int("slices", 48, 3, 8192);
        budget.ChargeGenerated(s, "slices", double(slices) * std::max(2, slices / 2));
        o.mesh = UvSphere(slices, std::max(2, slices / 2), sp.radius, sp.center);
        o.exact_sphere = sp;
        o.trace_exact = true;
        o.closed = true;
    } else {
        Reader s = r.Child("plane");
        s.Known({"point", "normal", "size", "cells"});
        Vec3 n = s.Vector("normal", Vec3(0, 1, 0));
        if (glm::length(n) < 1e-12f) s.FailKey("normal", "must not be zero");
        n = glm::normalize(n);
        Vec3 pt = s.Vector("point", Vec3(0));
        if (std::fabs(n.y) < 0.999f) s.FailKey("normal", "only horizontal planes (normal [0, 1, 0]) are supported");
        int cells = s.Int("cells", 8, 1, 4096);
        budget.ChargeGenerated(s, "cells", double(cells) * cells);
        o.mesh = PlaneGrid(cells, cells, float(s.Number("size", 10.0, 1e-6, 1e6)), pt);
        o.exact_plane = Plane{pt, n};
    }
    budget.ChargeTotal(r, r.Has("mesh") ? "mesh" : "generator", double(o.mesh.FaceCount()));
    if (r.Has("material")) {
        const json& mj = r.Raw("material");
        if (mj.is_string()) {
            auto it = materials.find(mj.get<std::string>());
            if (it == materials.end()) r.FailKey("material", "no material named '" + mj.get<std::string>() + "'");
            o.material = it->second;
        } else {
            o.material = ReadMaterial(r.Child("material"));
        }
    }
    o.trace_exact = r.Bool("trace_exact", o.trace_exact);
    o.closed = r.Bool("closed", o.closed);
    float scale = float(r.Number("scale", 1.0, 1e-9, 1e9));
    Vec3 t = r.Vector("translate", Vec3(0));
    if (scale != 1.0f || t != Vec3(0)) {
        for (Vec3& p : o.mesh.positions) p = p * scale + t;
        if (o.exact_sphere) o.exact_sphere = Sphere{o.exact_sphere->center * scale + t, o.exact_sphere->radius * scale};
        if (o.exact_plane) o.exact_plane->point = o.exact_plane->point * scale + t;
    }
    std::string w = r.Choice("weighting", "", {"", "unweighted", "area", "angle"});
    if (!w.empty())
        ComputeVertexNormals(o.mesh, w == "area"    ? NormalWeighting::AreaWeighted
                                     : w == "angle" ? NormalWeighting::AngleWeighted
                                                    : NormalWeighting::Unweighted);
    (void)file;
    return o;
}

}  // namespace

double EstimateRayCount(const Scene& s, int width, int height, int supersample) {
    // Upper bound for the Whitted tracer: every pixel sample spawns a ray tree whose nodes are
    // hits; a node has up to one reflected and one refracted child, down to max_depth; every node
    // sends one shadow ray per point or directional light and samples^2 per area light.
    bool reflects = false, refracts = false;
    for (const Object& o : s.objects) {
        reflects |= o.material.reflectivity > 0.0f;
        refracts |= o.material.transparency > 0.0f;
    }
    int branching = int(reflects) + int(refracts);
    double depth = std::max(0, s.max_depth);
    double nodes = branching == 0 ? 1.0 : branching == 1 ? depth + 1.0 : std::pow(2.0, depth + 1.0) - 1.0;
    double shadow = 0.0;
    for (const Light& l : s.lights)
        shadow += l.kind == LightKind::Area ? double(l.samples) * l.samples : 1.0;
    double samples = double(std::max(1, supersample)) * std::max(1, supersample);
    return double(std::max(0, width)) * std::max(0, height) * samples * nodes * (1.0 + shadow);
}

void CheckRayBudget(const Scene& s, int width, int height, int supersample, const std::string& what) {
    double rays = EstimateRayCount(s, width, height, supersample);
    if (rays > kMaxRays)
        throw InputError(what, "ray tracing this scene at " + std::to_string(width) + "x" + std::to_string(height) +
                                   " could need " + Reader::Fmt(rays) + " rays (at most " + Reader::Fmt(kMaxRays) +
                                   ", hours of work): lower max_depth, the area lights' samples or the image size");
}

Scene ParseSceneJson(const std::string& text, const std::string& file, const std::string& base_dir) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        // e.byte is the offset of the error: turn it into a line number.
        size_t line = 1 + std::count(text.begin(), text.begin() + std::min(text.size(), size_t(e.byte)), '\n');
        std::string what = e.what();
        auto pos = what.find("syntax error");
        throw InputError(file, long(line), "invalid JSON: " + (pos != std::string::npos ? what.substr(pos) : what));
    } catch (const json::exception& e) {
        // e.g. out_of_range.406 "number overflow parsing '1e999'" (found by fuzz_scene_json).
        std::string what = e.what();
        auto pos = what.find("] ");
        throw InputError(file, "invalid JSON: " + (pos != std::string::npos ? what.substr(pos + 2) : what));
    }
    Reader r(j, "", file);
    r.Known({"name", "image", "camera", "ambient", "background", "specular", "max_depth", "lights", "materials", "objects"});
    Scene s;
    s.source = file;
    s.name = r.String("name", fs::path(file).stem().string());
    if (r.Has("image")) {
        Reader im = r.Child("image");
        im.Known({"width", "height"});
        s.width = im.Int("width", s.width, -1000000000, 1000000000);
        s.height = im.Int("height", s.height, -1000000000, 1000000000);
        if (s.width <= 0 || s.height <= 0) im.Fail("width and height must be positive");
        if (s.width > 16384 || s.height > 16384 || int64_t(s.width) * s.height > 64ll * 1024 * 1024)
            im.Fail(std::to_string(s.width) + "x" + std::to_string(s.height) +
                    " is too large (at most 16384 on a side and 64 megapixels)");
    }
    if (r.Has("camera")) {
        Reader c = r.Child("camera");
        c.Known({"projection", "eye", "target", "up", "fov", "ortho_height", "near", "far"});
        s.camera.projection = c.Choice("projection", "perspective", {"perspective", "orthographic"}) == "perspective"
                                  ? Projection::Perspective : Projection::Orthographic;
        s.camera.eye = c.Vector("eye", s.camera.eye);
        s.camera.target = c.Vector("target", s.camera.target);
        s.camera.up = c.Vector("up", s.camera.up);
        s.camera.fovy_degrees = float(c.Number("fov", s.camera.fovy_degrees, 0.01, 179));
        s.camera.ortho_height = float(c.Number("ortho_height", s.camera.ortho_height, 1e-6, 1e9));
        s.camera.near_plane = float(c.Number("near", s.camera.near_plane, 1e-9, 1e9));
        s.camera.far_plane = float(c.Number("far", s.camera.far_plane, 1e-9, 1e12));
    }
    s.ambient = r.Colour("ambient", s.ambient);
    s.background = r.Colour("background", s.background);
    s.specular = r.Choice("specular", "phong", {"phong", "blinn"}) == "phong" ? SpecularModel::Phong : SpecularModel::Blinn;
    s.max_depth = r.Int("max_depth", s.max_depth, 0, 16);
    std::map<std::string, Material> materials;
    if (r.Has("materials")) {
        const json& mj = r.Raw("materials");
        if (!mj.is_object()) r.FailKey("materials", "expected an object of named materials");
        for (auto it = mj.begin(); it != mj.end(); ++it)
            materials[it.key()] = ReadMaterial(Reader(it.value(), "materials." + it.key(), file));
    }
    if (r.Has("lights")) {
        const json& lj = r.Raw("lights");
        if (!lj.is_array()) r.FailKey("lights", "expected an array");
        if (lj.size() > 64) r.FailKey("lights", "at most 64 lights");
        for (size_t i = 0; i < lj.size(); ++i) s.lights.push_back(ReadLight(Reader(lj[i], "lights[" + std::to_string(i) + "]", file)));
    }
    if (!r.Has("objects")) r.FailKey("objects", "required (a list of objects)");
    const json& oj = r.Raw("objects");
    if (!oj.is_array() || oj.empty()) r.FailKey("objects", "expected a non-empty array");
    if (oj.size() > 10000) r.FailKey("objects", "at most 10000 objects");
    FaceBudget budget;
    for (size_t i = 0; i < oj.size(); ++i)
        s.objects.push_back(
            ReadObject(Reader(oj[i], "objects[" + std::to_string(i) + "]", file), base_dir, file, materials, budget));
    ValidateScene(s);
    CheckRayBudget(s, s.width, s.height, 1, file);
    return s;
}

Scene LoadScene(const std::string& spec, const SceneOptions& options) {
    if (IsBuiltinScene(spec)) return MakeBuiltinScene(spec, options);
    std::error_code ec;
    if (!fs::exists(spec, ec)) {
        if (spec.find('/') == std::string::npos && spec.find('.') == std::string::npos)
            throw InputError(spec, "no such built-in scene or file (see `shadelab render --help`)");
        throw InputError(spec, "no such file");
    }
    if (fs::is_directory(spec, ec)) throw InputError(spec, "is a directory, not a scene or mesh file");
    std::string ext = fs::path(spec).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".json") {
        if (options.slices || options.mesh) throw InputError(spec, "--slices and --mesh apply to built-in scenes only");
        std::string base = fs::path(spec).has_parent_path() ? fs::path(spec).parent_path().string() : ".";
        Scene s = ParseSceneJson(ReadWholeFile(spec), spec, base);
        if (options.weighting != NormalWeighting::Unweighted)
            for (Object& o : s.objects) ComputeVertexNormals(o.mesh, options.weighting);
        return s;
    }
    if (!LooksLikeMeshPath(spec))
        throw InputError(spec, "unknown file type '" + ext + "' (scene .json, or mesh .obj .off .ply .stl)");
    Mesh mesh = LoadMesh(spec);
    if (options.weighting != NormalWeighting::Unweighted) ComputeVertexNormals(mesh, options.weighting);
    Scene s = FrameMesh(std::move(mesh), spec);
    s.source = spec;
    return s;
}

}  // namespace shadelab
