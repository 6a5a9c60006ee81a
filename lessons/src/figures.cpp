#include "figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "figures_internal.h"
#include "plot.h"
#include "scene/scene_loader.h"

namespace shadelab::lessons {

using namespace detail;

namespace detail {

int Scaled(int v, const FigureOptions& o) { return std::max(16, int(std::lround(v * o.Scale()))); }
int ScaledCoord(int v, const FigureOptions& o) { return int(std::floor(v * o.Scale())); }

std::string Num(double v) { return FormatNumber(v, 4); }

std::string Vec(const Vec3& v, int digits) {
    return "(" + FormatNumber(v.x, digits) + ", " + FormatNumber(v.y, digits) + ", " + FormatNumber(v.z, digits) + ")";
}

Color SeriesColor(size_t i) {
    static const Color colors[] = {kBlue, kRed, kGreen, kOrange, kPurple, Color(0.2f, 0.6f, 0.65f),
                                   Color(0.55f, 0.35f, 0.2f), kGrey};
    return colors[i % (sizeof colors / sizeof colors[0])];
}

double ChannelMean(const Color& c) { return (double(c.x) + double(c.y) + double(c.z)) / 3.0; }

double MeanBrightness(const Framebuffer& fb) {
    double sum = 0.0, all = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < fb.color.pixels.size(); ++i) {
        double v = ChannelMean(fb.color.pixels[i]);
        all += v;
        if (i < fb.polygon.size() && fb.polygon[i] >= 0) {
            sum += v;
            ++n;
        }
    }
    if (n == 0) return fb.color.pixels.empty() ? 0.0 : all / double(fb.color.pixels.size());
    return sum / double(n);
}

std::string RelativeToLesson(const Lesson& lesson, const std::string& path) {
    std::filesystem::path p(path);
    if (p.is_relative()) p = std::filesystem::path(lesson.path).parent_path() / p;
    return p.lexically_normal().string();
}

}  // namespace detail

Vec3 ProjectToScreen(const Camera& camera, int width, int height, const Vec3& p) {
    Mat4 m = camera.ProjectionMatrix(float(width) / float(height)) * camera.ViewMatrix();
    Vec4 c = m * Vec4(p, 1.0f);
    float w = c.w;
    if (std::fabs(w) < 1e-12f) w = 1e-12f;
    return Vec3((c.x / w * 0.5f + 0.5f) * float(width), (0.5f - c.y / w * 0.5f) * float(height), c.w);
}

std::string ParamLabel(const std::string& param, const ParamValue& v) {
    if (param == "shading" || param == "specular" || param == "fast_phong") return v.text;
    if (param == "slices") return v.text + " slices";
    if (param == "light") return v.text + " light";
    if (param == "weighting") return v.text + " normals";
    return param + " = " + v.text;
}

namespace {

const ParamValue* Get(const Params& p, const char* name) {
    auto it = p.find(name);
    return it == p.end() ? nullptr : &it->second;
}

Shading ToShading(const std::string& name) {
    auto s = ShadingFromName(name);
    SHADELAB_CHECK(s.has_value());
    return *s;
}

// An orthonormal pair perpendicular to d.
void Perpendiculars(const Vec3& d, Vec3& u, Vec3& v) {
    Vec3 a = std::fabs(d.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    u = glm::normalize(glm::cross(a, d));
    v = glm::normalize(glm::cross(d, u));
}

}  // namespace

PanelSetup SetupPanel(const FigureSpec& spec, const Params& params, int width, int height) {
    PanelSetup out;
    SceneOptions so = spec.scene_options;
    if (const ParamValue* v = Get(params, "slices")) so.slices = int(v->number);
    if (const ParamValue* v = Get(params, "weighting"))
        so.weighting = v->text == "area"    ? NormalWeighting::AreaWeighted
                       : v->text == "angle" ? NormalWeighting::AngleWeighted
                                            : NormalWeighting::Unweighted;
    out.scene = LoadScene(spec.scene, so);
    Scene& s = out.scene;
    for (Object& o : s.objects) {
        if (const ParamValue* v = Get(params, "ka")) o.material.k_a = float(v->number);
        if (const ParamValue* v = Get(params, "kd")) o.material.k_d = float(v->number);
        if (const ParamValue* v = Get(params, "ks")) o.material.k_s = float(v->number);
        if (const ParamValue* v = Get(params, "n")) o.material.n = float(v->number);
        if (const ParamValue* v = Get(params, "color")) o.material.color = Color(float(v->number));
    }
    if (const ParamValue* v = Get(params, "ambient")) s.ambient = Color(float(v->number));
    if (const ParamValue* v = Get(params, "specular"))
        s.specular = v->text == "blinn" ? SpecularModel::Blinn : SpecularModel::Phong;
    const Vec3 centre = s.camera.target;
    if (const ParamValue* v = Get(params, "light")) {
        float size = 1.0f;
        if (const ParamValue* sz = Get(params, "light_size")) size = float(sz->number);
        int samples = 4;
        if (const ParamValue* n = Get(params, "light_samples")) samples = int(n->number);
        for (Light& l : s.lights) {
            if (v->text == "area" && l.kind == LightKind::Point) {
                Vec3 d = glm::normalize(centre - l.position), u, w;
                Perpendiculars(d, u, w);
                l.kind = LightKind::Area;
                l.position = l.position - 0.5f * size * (u + w);
                l.edge_u = u * size;
                l.edge_v = w * size;
                l.samples = samples;
            } else if (v->text == "point" && l.kind == LightKind::Area) {
                l.position = l.position + 0.5f * (l.edge_u + l.edge_v);
                l.kind = LightKind::Point;
            } else if (v->text == "area" && l.kind == LightKind::Area) {
                l.samples = samples;
            }
        }
    }
    if (const ParamValue* v = Get(params, "light_distance")) {
        for (Light& l : s.lights) {
            if (l.kind == LightKind::Directional) continue;
            Vec3 c = l.kind == LightKind::Area ? l.position + 0.5f * (l.edge_u + l.edge_v) : l.position;
            Vec3 dir = glm::normalize(c - centre);
            Vec3 moved = centre + dir * float(v->number);
            l.position += moved - c;
        }
    }
    if (const ParamValue* v = Get(params, "eye_distance")) {
        Camera& cam = s.camera;
        float d0 = glm::length(cam.eye - cam.target), d = float(v->number);
        cam.eye = cam.target + glm::normalize(cam.eye - cam.target) * d;
        if (cam.projection == Projection::Perspective) {
            // Keep the framing: the same size at the target plane.
            double half = std::atan(std::tan(glm::radians(double(cam.fovy_degrees)) * 0.5) * d0 / d);
            cam.fovy_degrees = float(glm::degrees(2.0 * half));
        }
        cam.near_plane = std::min(cam.near_plane, 0.05f * d);
        cam.far_plane = std::max(cam.far_plane, 2.0f * d + 10.0f);
    }
    out.options.width = width;
    out.options.height = height;
    out.options.threads = 0;
    out.shading = spec.shading;
    if (const ParamValue* v = Get(params, "shading")) out.shading = v->text;
    if (const ParamValue* v = Get(params, "supersample")) out.options.supersample = int(v->number);
    // (Words checked against the parameter rules when the lesson was read.)
    if (const ParamValue* v = Get(params, "span_eval")) out.options.span_eval = *SpanEvalFromName(v->text);
    if (const ParamValue* v = Get(params, "interpolation")) out.options.interpolation = *InterpolationFromName(v->text);
    if (const ParamValue* v = Get(params, "guard_tolerance")) out.options.fast_phong_tolerance = float(v->number);
    if (const ParamValue* v = Get(params, "fast_phong_quads")) out.options.fast_phong_quads = v->text == "on";
    if (const ParamValue* v = Get(params, "fast_phong"))
        out.options.fast_phong = FastPhongFormFromName(v->text).value_or(FastPhongForm::Quadratic);  // (checked when read)
    if (out.shading != "wireframe") out.options.shading = ToShading(out.shading);
    s.width = width;
    s.height = height;
    return out;
}

namespace detail {

std::vector<std::pair<Vec2, Vec2>> WireframeEdges(const Scene& scene, int width, int height) {
    std::vector<std::pair<Vec2, Vec2>> edges;
    std::set<std::pair<uint64_t, uint64_t>> seen;
    for (size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Mesh& m = scene.objects[oi].mesh;
        for (size_t f = 0; f < m.FaceCount(); ++f) {
            const uint32_t* c = m.FaceBegin(f);
            uint32_t n = m.FaceSize(f);
            Vec3 centroid(0.0f);
            for (uint32_t k = 0; k < n; ++k) centroid += m.positions[c[k]];
            centroid /= float(n);
            Vec3 N = f < m.face_normals.size() ? m.face_normals[f] : Vec3(0.0f);
            Vec3 toEye = scene.camera.projection == Projection::Orthographic
                             ? scene.camera.eye - scene.camera.target
                             : scene.camera.eye - centroid;
            if (glm::dot(N, toEye) <= 0.0f) continue;  // back face: hidden on a closed mesh
            for (uint32_t k = 0; k < n; ++k) {
                uint32_t a = c[k], b = c[(k + 1) % n];
                auto key = std::make_pair((uint64_t(oi) << 32) | std::min(a, b), (uint64_t(oi) << 32) | std::max(a, b));
                if (!seen.insert(key).second) continue;
                Vec3 pa = ProjectToScreen(scene.camera, width, height, m.positions[a]);
                Vec3 pb = ProjectToScreen(scene.camera, width, height, m.positions[b]);
                if (pa.z <= scene.camera.near_plane || pb.z <= scene.camera.near_plane) continue;
                edges.push_back({Vec2(pa.x, pa.y), Vec2(pb.x, pb.y)});
            }
        }
    }
    return edges;
}

Panel RenderPanel(const FigureSpec& spec, const Params& params, int width, int height) {
    Panel p;
    p.setup = SetupPanel(spec, params, width, height);
    p.width = width;
    p.height = height;
    if (p.setup.shading == "wireframe") {
        p.image = std::make_shared<Image>(width, height, p.setup.scene.background);
        p.wire = WireframeEdges(p.setup.scene, width, height);
        return p;
    }
    RenderResult r = Render(p.setup.scene, p.setup.options);
    p.framebuffer = std::move(r.framebuffer);
    p.stats = r.stats;
    p.image = std::make_shared<Image>(p.framebuffer.color);
    return p;
}

void DrawPanel(Drawing& d, const Panel& p, Vec2 origin) {
    d.Picture(origin, float(p.width), float(p.height), p.image);
    if (!p.wire.empty()) {
        Color bg = p.setup.scene.background;
        Color ink = ChannelMean(bg) < 0.5 ? Color(0.92f) : kInk;
        for (const auto& [a, b] : p.wire) d.Line(origin + a, origin + b, Stroke(ink, 1.0f));
    }
}

}  // namespace detail

namespace {

Params BaseParams(const FigureSpec& spec) { return spec.set; }

// -------------------------------------------------------------------------------------------
// render
// -------------------------------------------------------------------------------------------

void DrawScanlineOverlay(Drawing& d, Vec2 origin, int width, int y, Color color) {
    float sy = origin.y + float(y) + 0.5f;
    d.Line(Vec2(origin.x, sy), Vec2(origin.x + float(width), sy), Stroke(color, 1.0f, true));
    TextStyle t;
    t.size = 10.0f;
    t.color = color;
    d.Text(Vec2(origin.x + 4.0f, sy - 4.0f), "scanline " + std::to_string(y), t);
}

void DrawPixelOverlay(Drawing& d, Vec2 origin, std::array<int, 2> px, Color color) {
    Vec2 c = origin + Vec2(float(px[0]) + 0.5f, float(px[1]) + 0.5f);
    d.Rect(c - Vec2(4.0f), c + Vec2(4.0f), Stroke(color, 1.5f));
    TextStyle t;
    t.size = 10.0f;
    t.color = color;
    std::string label = "(" + std::to_string(px[0]) + ", " + std::to_string(px[1]) + ")";
    if (c.x + 7.0f + TextWidth(label, t.size) > float(d.width()) - 2.0f) {  // keep it inside the figure
        t.anchor = Anchor::End;
        d.Text(c + Vec2(-7.0f, -6.0f), label, t);
    } else {
        d.Text(c + Vec2(7.0f, -6.0f), label, t);
    }
}

// Fast Phong's guard, polygon by polygon: from a trace of every scanline each
// polygon's guard decision drawn over the render (the trace records every polygon the
// scanlines touch; a pixel rectangle would drop the polygons outside it).
void DrawGuardOverlay(FigureResult& out, const FigureSpec& spec, int w, int h) {
    Params params = spec.set;
    params["shading"] = ParamValue{false, 0.0, "fast-phong"};
    PanelSetup ps = SetupPanel(spec, params, w, h);
    Selection sel;
    sel.scanline_min = 0;
    sel.scanline_max = h - 1;
    Trace t = RenderTrace(ps.scene, ps.options, sel);
    int counts[3] = {0, 0, 0};  // accepted as is, accepted after subdivision, fell back
    int too_small = 0;          // of the fallbacks: refused, but its pieces would not pay for their set-ups
    int per_pixel = 0;          // of the accepted: one light's term per pixel (terminator, highlight)
    bool split = false;         // the current polygon's set-up has a term per pixel
    size_t poly = 0;
    for (size_t i = 0; i < t.events.size(); ++i) {
        const Event& e = t.events[i];
        if (e.kind == EventKind::PolygonBegin) ++poly;
        if (e.kind == EventKind::PolygonBegin || e.kind == EventKind::FastPhongSetup)
            split = e.kind == EventKind::FastPhongSetup && (e.Find("clamped_light") || e.Find("highlight_light"));
        if (e.kind != EventKind::GuardDecision || poly == 0 || poly > t.polygons.size()) continue;
        const TracePolygon& tp = t.polygons[poly - 1];
        const Operand* depth = e.Find("depth");
        int cls = e.label == "fallback" ? 2 : (depth && depth->value[0] > 0) ? 1 : 0;
        if (e.label == "subdivide") continue;
        ++counts[cls];
        const Operand* unsplit = e.Find("unsplit");
        if (cls == 2 && unsplit && unsplit->value[0] > 0.0) ++too_small;
        const Color colors[3] = {Color(0.1f, 0.75f, 0.25f), Color(0.2f, 0.45f, 1.0f), Color(1.0f, 0.2f, 0.15f)};
        std::vector<Vec2> q;
        for (const Vec3& v : tp.screen) q.push_back(Vec2(v.x, v.y));
        Style st = Fill(colors[cls], 0.22f);
        out.drawing.Polygon(q, st);
        out.drawing.Polygon(q, Stroke(colors[cls], 0.7f));
        if (split && cls < 2) {  // accepted with a term per pixel: an amber outline inside
            ++per_pixel;
            Vec2 c(0.0f);
            for (const Vec2& v : q) c += v;
            c /= float(q.size());
            for (Vec2& v : q) v = c + 0.85f * (v - c);
            out.drawing.Polygon(q, Stroke(Color(1.0f, 0.75f, 0.1f), 1.2f));
        }
    }
    TextStyle ts;
    ts.size = 10.0f;
    ts.color = Color(1.0f);
    const char* names[3] = {"accepted", "accepted after subdividing", "fell back to exact Phong"};
    const Color colors[3] = {Color(0.3f, 0.9f, 0.4f), Color(0.5f, 0.7f, 1.0f), Color(1.0f, 0.45f, 0.4f)};
    for (int k = 0; k < 3; ++k) {
        ts.color = colors[k];
        std::string text = std::to_string(counts[k]) + " " + names[k];
        if (k == 2 && too_small > 0) text += " (" + std::to_string(too_small) + " too small to subdivide)";
        out.drawing.Text(Vec2(6.0f, float(h) - 8.0f - 13.0f * float(2 - k)), text, ts);
    }
    if (per_pixel > 0) {
        ts.color = Color(1.0f, 0.8f, 0.25f);
        out.drawing.Text(Vec2(6.0f, float(h) - 8.0f - 13.0f * 3.0f),
                         "amber: " + std::to_string(per_pixel) + " of those accepted, with a term per pixel", ts);
    }
    out.values.push_back({"guard_accepted", counts[0]});
    out.values.push_back({"guard_accepted_subdivided", counts[1]});
    out.values.push_back({"guard_fallback", counts[2]});
    out.values.push_back({"guard_fallback_too_small", too_small});
    out.values.push_back({"guard_accepted_per_pixel_term", per_pixel});
}

FigureResult BuildRender(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int w = Scaled(spec.width, o), h = Scaled(spec.height, o);
    Panel p = RenderPanel(spec, BaseParams(spec), w, h);
    int legend = spec.compare.empty() ? 0 : 70;
    out.drawing = Drawing(w + legend, h, Color(1.0f));
    if (!spec.compare.empty()) {
        Params other = BaseParams(spec);
        other["shading"] = ParamValue{false, 0.0, spec.compare};
        Panel q = RenderPanel(spec, other, w, h);
        Mask ma = p.framebuffer.CoverageMask(), mb = q.framebuffer.CoverageMask();
        ErrorStats es = CompareImages(p.framebuffer.color, q.framebuffer.color, &ma, &mb);
        Image heat = ErrorHeatMap(p.framebuffer.color, q.framebuffer.color, float(spec.heat_scale));
        out.panels.push_back(p.framebuffer.color);
        out.panels.push_back(q.framebuffer.color);
        p.image = std::make_shared<Image>(heat);
        out.values.push_back({"rms_error", es.rms});
        out.values.push_back({"max_error", es.max_abs});
        out.values.push_back({"max_error_x", es.max_x});
        out.values.push_back({"max_error_y", es.max_y});
        out.values.push_back({"heat_scale", spec.heat_scale});
        // Colour bar: the same heat map ramp, 0 at the bottom, heat_scale at the top.
        const int bar_h = h - 40;
        Image ramp_a(1, bar_h), ramp_b(1, bar_h, Color(0.0f));
        for (int y = 0; y < bar_h; ++y) ramp_a.at(0, y) = Color(float(spec.heat_scale) * float(bar_h - 1 - y) / float(bar_h - 1));
        auto bar = std::make_shared<Image>(ErrorHeatMap(ramp_a, ramp_b, float(spec.heat_scale)));
        float bx = float(w) + 12.0f;
        out.drawing.Picture(Vec2(bx, 20.0f), 14.0f, float(bar_h), bar);
        out.drawing.Rect(Vec2(bx, 20.0f), Vec2(bx + 14.0f, 20.0f + float(bar_h)), Stroke(kInk, 1.0f));
        TextStyle t;
        t.size = 10.0f;
        out.drawing.Text(Vec2(bx + 18.0f, 24.0f), Num(spec.heat_scale), t);
        out.drawing.Text(Vec2(bx + 18.0f, 20.0f + float(bar_h)), "0", t);
        out.drawing.Text(Vec2(bx - 4.0f, 14.0f), "|error|", t);
    } else {
        out.panels.push_back(*p.image);
        if (!p.framebuffer.color.pixels.empty()) out.values.push_back({"mean", MeanBrightness(p.framebuffer)});
    }
    DrawPanel(out.drawing, p, Vec2(0.0f));
    for (const std::string& ov : spec.overlays) {
        if (ov == "wireframe") {
            for (const auto& [a, b] : WireframeEdges(p.setup.scene, w, h))
                out.drawing.Line(a, b, Stroke(Color(0.2f, 0.9f, 0.3f), 0.8f));
        } else if (ov == "scanline" && spec.scanline) {
            DrawScanlineOverlay(out.drawing, Vec2(0.0f), w, ScaledCoord(*spec.scanline, o), kOrange);
        } else if (ov == "pixel" && spec.pixel) {
            DrawPixelOverlay(out.drawing, Vec2(0.0f),
                             {ScaledCoord((*spec.pixel)[0], o), ScaledCoord((*spec.pixel)[1], o)}, kOrange);
        } else if (ov == "guard") {
            DrawGuardOverlay(out, spec, w, h);
            out.values.push_back({"fast_phong_accepted", double(p.stats.fast_phong_accepted)});
            out.values.push_back({"fast_phong_subdivided", double(p.stats.fast_phong_subdivided)});
            out.values.push_back({"fast_phong_fallback", double(p.stats.fast_phong_fallback)});
        }
    }
    return out;
}

// -------------------------------------------------------------------------------------------
// grid
// -------------------------------------------------------------------------------------------

FigureResult BuildGrid(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int pw = Scaled(spec.width, o), ph = Scaled(spec.height, o);
    size_t rows = spec.rows ? spec.rows->values.size() : 1;
    size_t cols = spec.cols ? spec.cols->values.size() : 1;
    const float gap = 6.0f, top = spec.cols ? 24.0f : 6.0f, bottom = 6.0f;
    float left = 6.0f;
    if (spec.rows)
        for (const ParamValue& v : spec.rows->values)
            left = std::max(left, TextWidth(ParamLabel(spec.rows->param, v), 11.0f) + 14.0f);
    int W = int(std::ceil(left + cols * pw + (cols - 1) * gap + 6.0f));
    int H = int(std::ceil(top + rows * ph + (rows - 1) * gap + bottom));
    out.drawing = Drawing(W, H, Color(1.0f));
    TextStyle label;
    label.size = 11.0f;
    label.color = kInk;
    bool letters = spec.cols && !spec.rows && spec.cols->param == "shading";
    for (size_t r = 0; r < rows; ++r)
        for (size_t c = 0; c < cols; ++c) {
            Params params = BaseParams(spec);
            if (spec.rows) params[spec.rows->param] = spec.rows->values[r];
            if (spec.cols) params[spec.cols->param] = spec.cols->values[c];
            Panel p = RenderPanel(spec, params, pw, ph);
            Vec2 origin(left + float(c) * (pw + gap), top + float(r) * (ph + gap));
            DrawPanel(out.drawing, p, origin);
            out.panels.push_back(*p.image);
            std::string key = "panel[" + std::to_string(r) + "][" + std::to_string(c) + "].mean";
            out.values.push_back({key, p.wire.empty() ? MeanBrightness(p.framebuffer) : 0.0});
            if (spec.scanline)
                DrawScanlineOverlay(out.drawing, origin, pw, ScaledCoord(*spec.scanline, o), kOrange);
        }
    if (spec.cols)
        for (size_t c = 0; c < cols; ++c) {
            std::string text = ParamLabel(spec.cols->param, spec.cols->values[c]);
            if (letters) text = "(" + std::string(1, char('a' + c)) + ") " + text;
            label.anchor = Anchor::Middle;
            out.drawing.Text(Vec2(left + float(c) * (pw + gap) + 0.5f * pw, top - 8.0f), text, label);
        }
    if (spec.rows)
        for (size_t r = 0; r < rows; ++r) {
            label.anchor = Anchor::End;
            out.drawing.Text(Vec2(left - 8.0f, top + float(r) * (ph + gap) + 0.5f * ph + 4.0f),
                             ParamLabel(spec.rows->param, spec.rows->values[r]), label);
        }
    return out;
}

// -------------------------------------------------------------------------------------------
// plot: profile along a scanline (Mach bands)
// -------------------------------------------------------------------------------------------

// A difference-of-Gaussians "perceived" curve: the signal plus its lateral-inhibition
// response, I + k (I - G_sigma * I), which overshoots at kinks of the gradient as the eye does.
std::vector<double> Perceived(const std::vector<double>& I, double sigma, double k) {
    int r = int(std::ceil(3 * sigma));
    std::vector<double> w(size_t(2 * r + 1));
    double sum = 0.0;
    for (int i = -r; i <= r; ++i) sum += (w[size_t(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma)));
    std::vector<double> out(I.size());
    for (size_t x = 0; x < I.size(); ++x) {
        double blur = 0.0;
        for (int i = -r; i <= r; ++i) {
            long j = std::clamp(long(x) + i, 0L, long(I.size()) - 1);
            blur += w[size_t(i + r)] * I[size_t(j)];
        }
        blur /= sum;
        out[x] = I[x] + k * (I[x] - blur);
    }
    return out;
}

FigureResult BuildProfile(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int w = Scaled(spec.width, o), h = Scaled(spec.height, o);
    int y = ScaledCoord(*spec.scanline, o);
    std::vector<std::string> series = spec.series.empty() ? std::vector<std::string>{spec.shading} : spec.series;
    std::vector<PlotSeries> curves, slopes;
    std::vector<int> crossings;
    int x0 = 0, x1 = w - 1;
    bool have_range = false;
    for (size_t si = 0; si < series.size(); ++si) {
        Params params = BaseParams(spec);
        params["shading"] = ParamValue{false, 0.0, series[si]};
        Panel p = RenderPanel(spec, params, w, h);
        const Framebuffer& fb = p.framebuffer;
        if (si == 0) {
            out.panels.push_back(fb.color);
            if (spec.x_range) {
                x0 = ScaledCoord((*spec.x_range)[0], o);
                x1 = std::min(w - 1, ScaledCoord((*spec.x_range)[1], o));
            } else {
                int lo = w, hi = -1;
                for (int x = 0; x < w; ++x)
                    if (fb.polygon[size_t(y) * w + x] >= 0) lo = std::min(lo, x), hi = std::max(hi, x);
                if (hi >= lo) x0 = lo, x1 = hi;
            }
            have_range = x1 > x0;
            for (int x = x0; x < x1; ++x)
                if (fb.polygon[size_t(y) * w + x] != fb.polygon[size_t(y) * w + x + 1]) crossings.push_back(x);
        }
        PlotSeries s, ds;
        s.name = series[si];
        s.color = SeriesColor(si);
        ds.name = "d/dx " + series[si];
        ds.color = s.color;
        for (int x = x0; x <= x1; ++x) {
            s.x.push_back(x + 0.5);
            s.y.push_back(ChannelMean(fb.color.at(x, y)));
        }
        for (size_t i = 0; i + 1 < s.y.size(); ++i) {
            ds.x.push_back(s.x[i] + 0.5);
            ds.y.push_back(s.y[i + 1] - s.y[i]);
        }
        for (size_t i = 0; i < s.x.size(); ++i)
            out.values.push_back({series[si] + ".I[" + std::to_string(int(s.x[i])) + "]", s.y[i]});
        if (si == 0 && s.y.size() > 8) {
            PlotSeries perceived;
            perceived.name = series[si] + ", lateral-inhibition model (DoG)";
            perceived.color = SeriesColor(si) * 0.6f + Color(0.4f);
            perceived.dashed = true;
            perceived.width = 1.0f;
            perceived.x = s.x;
            perceived.y = Perceived(s.y, std::max(2.0, 0.015 * w), 3.0);
            curves.push_back(s);
            curves.push_back(perceived);
        } else {
            curves.push_back(s);
        }
        slopes.push_back(ds);
    }
    for (int x : crossings) out.values.push_back({"edge_crossing_x", x + 1.0});
    (void)have_range;

    // Layout: intensity on top, slope below.
    int W = std::max(w, 320), H = std::max(h, 260);
    out.drawing = Drawing(W, H, Color(1.0f));
    PlotAxes top, bot;
    float split = spec.derivative ? 0.58f : 1.0f;
    top.lo = Vec2(52.0f, 24.0f);
    top.hi = Vec2(float(W) - 12.0f, spec.derivative ? float(H) * split - 22.0f : float(H) - 44.0f);
    top.y_label = "intensity I(x) on scanline " + std::to_string(y);
    top.x_label = spec.derivative ? "" : "x (pixel centre)";
    FitAxes(top, curves);
    top.x0 = x0;
    top.x1 = x1 + 1;
    DrawAxes(out.drawing, top);
    for (int x : crossings) DrawVMarker(out.drawing, top, x + 1.0, "", Color(0.75f), true);
    DrawSeries(out.drawing, top, curves);
    DrawLegend(out.drawing, top, curves, true);
    if (spec.derivative) {
        bot.lo = Vec2(52.0f, float(H) * split + 8.0f);
        bot.hi = Vec2(float(W) - 12.0f, float(H) - 40.0f);
        bot.y_label = "slope dI/dx (per pixel)";
        bot.x_label = "x (pixel centre); dashed: polygon edges";
        // Fit the slope axis without the silhouette pixels at the ends, which would dwarf the kinks.
        std::vector<PlotSeries> trimmed = slopes;
        for (PlotSeries& ts : trimmed)
            if (ts.y.size() > 8) {
                ts.x = std::vector<double>(ts.x.begin() + 2, ts.x.end() - 2);
                ts.y = std::vector<double>(ts.y.begin() + 2, ts.y.end() - 2);
            }
        FitAxes(bot, trimmed, true);
        bot.x0 = top.x0;
        bot.x1 = top.x1;
        DrawAxes(out.drawing, bot);
        for (int x : crossings) DrawVMarker(out.drawing, bot, x + 1.0, "", Color(0.75f), true);
        DrawSeries(out.drawing, bot, slopes);
    }
    return out;
}

// -------------------------------------------------------------------------------------------
// plot: time against error (bench JSON)
// -------------------------------------------------------------------------------------------

// A plot figure's `shadelab bench --json` records (its `bench` file, relative to the lesson).
nlohmann::json ReadBenchRecords(const Lesson& lesson, const FigureSpec& spec, std::string& path) {
    if (spec.bench.empty())
        throw InputError(lesson.path, spec.name + ": bench: a `shadelab bench --json` file is required");
    path = RelativeToLesson(lesson, spec.bench);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(ReadWholeFile(path));
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path, std::string("not a bench JSON file: ") + e.what());
    }
    if (!j.is_array()) throw InputError(path, "expected a list of bench records");
    return j;
}

// plot: where each scanline method's frame goes (bench JSON: set-up, clear, scan medians), one
// stacked bar a method, on bench-sphere at the figure's slices (default 64).
FigureResult BuildFramePhases(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    std::string path;
    const nlohmann::json j = ReadBenchRecords(lesson, spec, path);
    const int slices = spec.scene_options.slices.value_or(64);
    struct Bar {
        std::string method;
        double part[3];  // set-up, clear, scan
    };
    std::vector<Bar> bars;
    for (const std::string m : {"flat", "gouraud", "phong", "fast-phong"}) {
        if (!spec.series.empty() && std::find(spec.series.begin(), spec.series.end(), m) == spec.series.end()) continue;
        for (const auto& r : j) {
            if (r.value("scene", "") != "bench-sphere" || r.value("method", "") != m || r.value("slices", 0) != slices)
                continue;
            const char* keys[3] = {"setup_ms_median", "clear_ms_median", "scan_ms_median"};
            Bar b{m, {0, 0, 0}};
            bool ok = true;
            for (int k = 0; k < 3; ++k) {
                auto it = r.find(keys[k]);
                ok = ok && it != r.end() && it->is_number() && it->get<double>() >= 0.0;
                if (ok) b.part[k] = it->get<double>();
            }
            if (ok) bars.push_back(b);
        }
    }
    if (bars.empty())
        throw InputError(path, "no bench-sphere " + std::to_string(slices) +
                                   " records with setup_ms_median, clear_ms_median and scan_ms_median (a bench run"
                                   " from before the phases were measured?)");
    double longest = 0.0;
    for (const Bar& b : bars) longest = std::max(longest, b.part[0] + b.part[1] + b.part[2]);
    const int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    const float left = 78.0f, right = float(W) - 60.0f, top = 34.0f, bottom = float(H) - 40.0f;
    const float row = (bottom - top) / float(bars.size());
    const float scale = float((right - left) / longest);
    const Color colors[3] = {Color(0.95f, 0.6f, 0.15f), Color(0.6f, 0.6f, 0.65f), Color(0.2f, 0.45f, 0.85f)};
    const char* names[3] = {"set-up", "clear", "scan"};
    TextStyle label = Label(10.0f, kInk, Anchor::End, true), value = Label(9.0f, Color(1.0f), Anchor::Middle, false),
              total = Label(9.5f, kInk, Anchor::Start, false);
    for (size_t i = 0; i < bars.size(); ++i) {
        const Bar& b = bars[i];
        const float y0 = top + row * float(i) + row * 0.2f, y1 = top + row * float(i + 1) - row * 0.2f;
        d.Text(Vec2(left - 6.0f, 0.5f * (y0 + y1) + 3.5f), b.method, label);
        float x = left;
        for (int k = 0; k < 3; ++k) {
            const float w = float(b.part[k]) * scale;
            d.Rect(Vec2(x, y0), Vec2(x + w, y1), Fill(colors[k]));
            if (w > 30.0f) d.Text(Vec2(x + 0.5f * w, 0.5f * (y0 + y1) + 3.0f), FormatNumber(b.part[k], 2), value);
            x += w;
            out.values.push_back({b.method + "." + std::string(k == 0 ? "setup" : k == 1 ? "clear" : "scan") + "_ms", b.part[k]});
        }
        d.Text(Vec2(x + 4.0f, 0.5f * (y0 + y1) + 3.5f), FormatNumber(b.part[0] + b.part[1] + b.part[2], 2) + " ms", total);
    }
    // Legend along the top, axis note along the bottom.
    float lx = left;
    for (int k = 0; k < 3; ++k) {
        d.Rect(Vec2(lx, 12.0f), Vec2(lx + 12.0f, 22.0f), Fill(colors[k]));
        d.Text(Vec2(lx + 16.0f, 21.0f), names[k], Label(10.0f, kInk, Anchor::Start, false));
        lx += 16.0f + TextWidth(names[k], 10.0f) + 18.0f;
    }
    d.Text(Vec2(left, float(H) - 16.0f),
           "ms per frame, medians, bench-sphere " + std::to_string(slices) + " (shadelab bench --json)",
           Label(9.0f, kGrey, Anchor::Start, false));
    return out;
}

FigureResult BuildTimeError(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    std::string path;
    const nlohmann::json j = ReadBenchRecords(lesson, spec, path);
    struct Pt {
        int slices;
        double ms, err;
    };
    std::map<std::string, std::vector<Pt>> by_method;
    std::map<int, double> gouraud_ms;
    for (size_t i = 0; i < j.size(); ++i) {
        const auto& r = j[i];
        auto num = [&](const char* k) -> double {
            auto it = r.find(k);
            return it != r.end() && it->is_number() ? it->get<double>() : std::nan("");
        };
        std::string scene = r.value("scene", "");
        std::string method = r.value("method", "");
        if (scene != "bench-sphere" || method.empty()) continue;
        if (!spec.series.empty() && std::find(spec.series.begin(), spec.series.end(), method) == spec.series.end())
            continue;
        int slices = int(num("slices"));
        double ms = num("ms_median"), err = num("rms_error");
        if (method == "gouraud" && std::isfinite(ms)) gouraud_ms[slices] = ms;
        if (!std::isfinite(ms) || !std::isfinite(err) || ms <= 0 || err <= 0) continue;
        by_method[method].push_back({slices, ms, err});
    }
    if (by_method.empty()) throw InputError(path, "no bench-sphere records with a time and an error");
    std::vector<PlotSeries> series;
    size_t ci = 0;
    for (auto& [method, pts] : by_method) {
        std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.slices < b.slices; });
        PlotSeries s;
        s.name = method;
        s.color = SeriesColor(ci++);
        s.markers = true;
        for (const Pt& p : pts) {
            s.x.push_back(p.ms);
            s.y.push_back(p.err);
            s.point_labels.push_back(std::to_string(p.slices));
            out.values.push_back({method + "@" + std::to_string(p.slices) + ".ms", p.ms});
            out.values.push_back({method + "@" + std::to_string(p.slices) + ".rms", p.err});
        }
        series.push_back(std::move(s));
    }
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    out.drawing = Drawing(W, H, Color(1.0f));
    PlotAxes a;
    a.log_x = true;
    a.log_y = true;
    a.lo = Vec2(60.0f, 30.0f);
    a.hi = Vec2(float(W) - 16.0f, float(H) - 46.0f);
    a.x_label = "time per frame (ms, median; log)";
    a.y_label = "RMS error against the exact sphere (log); labels: slices";
    FitAxes(a, series);
    DrawAxes(out.drawing, a);
    // The lecture's ratios, against Gouraud at the reference tessellation (64 slices if measured).
    int ref = gouraud_ms.count(64) ? 64 : gouraud_ms.empty() ? 0 : gouraud_ms.begin()->first;
    if (ref) {
        double g = gouraud_ms[ref];
        out.values.push_back({"gouraud_ref_ms", g});
        DrawVMarker(out.drawing, a, g, "gouraud @" + std::to_string(ref), kGrey, false);
        DrawVMarker(out.drawing, a, 2.0 * g, "lecture: fast Phong ~2x", kOrange, true, 1);  // below Gouraud's
        Vec2 p6 = a.Map(6.0 * g, a.y0), p7 = a.Map(7.0 * g, a.y0);
        if (6.0 * g >= a.x0 && 7.0 * g <= a.x1) {
            out.drawing.Rect(Vec2(p6.x, a.lo.y), Vec2(p7.x, a.hi.y), Fill(kRed, 0.12f));
            TextStyle t;
            t.size = 9.0f;
            t.color = kRed;
            out.drawing.Text(Vec2(p7.x + 3.0f, a.lo.y + 36.0f), "lecture: Phong 6-7x", t);  // the third row
        }
    }
    DrawSeries(out.drawing, a, series);
    DrawLegend(out.drawing, a, series);
    return out;
}

}  // namespace

FigureResult BuildFigure(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& options) {
    FigureResult r;
    if (spec.kind == "render") r = BuildRender(spec, options);
    else if (spec.kind == "grid") r = BuildGrid(spec, options);
    else if (spec.kind == "plot" && spec.plot == "profile") r = BuildProfile(spec, options);
    else if (spec.kind == "plot" && spec.plot == "frame-phases") r = BuildFramePhases(lesson, spec, options);
    else if (spec.kind == "plot") r = BuildTimeError(lesson, spec, options);
    else r = BuildDiagram(lesson, spec, options);
    r.title = spec.title;
    return r;
}

}  // namespace shadelab::lessons
