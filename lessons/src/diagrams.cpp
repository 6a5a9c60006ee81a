// Vector diagrams built from real data: the scene's mesh (Fig 14-44) and RenderTrace's events
// (Figs 14-45, 14-46, 14-48, fast Phong's forward differences) and ray trees (ray tracing).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "core/error.h"
#include "figures_internal.h"

namespace shadelab::lessons::detail {
namespace {

// Maps a set of screen points into a target rectangle, uniform scale, centred.
struct Fit {
    Vec2 src_lo{0.0f}, dst_lo{0.0f};
    float scale = 1.0f;
    Vec2 offset{0.0f};
    Fit(const std::vector<Vec2>& pts, Vec2 lo, Vec2 hi, float margin) {
        Vec2 a(1e30f), b(-1e30f);
        for (Vec2 p : pts) a = glm::min(a, p), b = glm::max(b, p);
        Vec2 size = glm::max(b - a, Vec2(1e-3f));
        Vec2 room = (hi - lo) - Vec2(2.0f * margin);
        scale = std::min(room.x / size.x, room.y / size.y);
        src_lo = a;
        offset = lo + Vec2(margin) + 0.5f * (room - size * scale);
    }
    Vec2 operator()(Vec2 p) const { return offset + (p - src_lo) * scale; }
};


// A column of text lines drawn at the largest size (up to `max_size`) at which the widest fits.
struct Lines {
    struct L {
        std::string text;
        Color color;
        bool bold;
        float gap;  // extra space before, in line heights
    };
    std::vector<L> lines;
    void Add(const std::string& t, Color c = kInk, bool bold = false, float gap = 0.0f) {
        lines.push_back({t, c, bold, gap});
    }
    // Draws at the largest size (8 .. max_size) at which the widest line fits; lines still too
    // wide are wrapped at spaces. Returns the y below the last line.
    float Draw(Drawing& d, Vec2 at, float width, float max_size, bool mono = false) const {
        float wmax = 1.0f;
        for (const L& l : lines) wmax = std::max(wmax, TextWidth(l.text, 10.0f) * (l.bold ? 1.06f : 1.0f));
        float size = std::clamp(10.0f * width / wmax, 8.0f, max_size);
        float y = at.y + size;
        for (const L& l : lines) {
            y += l.gap * size * 1.35f;
            TextStyle t = Label(size, l.color, Anchor::Start, l.bold);
            t.mono = mono;
            std::vector<std::string> parts;
            std::string cur, word;
            auto fits = [&](const std::string& s) { return TextWidth(s, size) * (l.bold ? 1.06f : 1.0f) <= width; };
            size_t i = 0;
            while (i <= l.text.size()) {
                size_t j = l.text.find(' ', i);
                if (j == std::string::npos) j = l.text.size();
                word = l.text.substr(i, j - i);
                std::string next = cur.empty() ? word : cur + " " + word;
                if (!cur.empty() && !fits(next)) {
                    parts.push_back(cur);
                    cur = "      " + word;
                } else {
                    cur = next;
                }
                i = j + 1;
            }
            parts.push_back(cur);
            for (const std::string& part : parts) {
                d.Text(Vec2(at.x, y), part, t);
                y += size * 1.35f;
            }
        }
        return y;
    }
};

// -------------------------------------------------------------------------------------------
// Fig 14-44: the normal at a vertex from the polygons around it [Eq 14-37]
// -------------------------------------------------------------------------------------------

FigureResult VertexNormals(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    PanelSetup ps = SetupPanel(spec, spec.set, W, H);
    const Scene& scene = ps.scene;
    size_t oi = 0;
    while (oi < scene.objects.size() && scene.objects[oi].mesh.FaceCount() == 0) ++oi;
    if (oi == scene.objects.size()) throw InputError(spec.scene, "the scene has no polygon mesh");
    const Mesh& m = scene.objects[oi].mesh;

    // Vertices equal in position are one vertex (UV spheres repeat the seam).
    auto same = [&](uint32_t a, uint32_t b) { return glm::length(m.positions[a] - m.positions[b]) < 1e-6f; };
    auto faces_of = [&](uint32_t v) {
        std::vector<size_t> fs;
        for (size_t f = 0; f < m.FaceCount(); ++f)
            for (uint32_t k = 0; k < m.FaceSize(f); ++k)
                if (same(m.FaceBegin(f)[k], v)) {
                    fs.push_back(f);
                    break;
                }
        return fs;
    };
    uint32_t vertex = 0;
    if (spec.vertex) {
        if (*spec.vertex >= int(m.VertexCount()))
            throw InputError(spec.scene, "vertex " + std::to_string(*spec.vertex) + " is out of range (the mesh has " +
                                             std::to_string(m.VertexCount()) + " vertices)");
        vertex = uint32_t(*spec.vertex);
    } else {
        // The front-facing vertex nearest the middle of the view, not on the silhouette.
        float best = 1e30f;
        for (uint32_t v = 0; v < m.VertexCount(); ++v) {
            Vec3 toEye = glm::normalize(scene.camera.eye - m.positions[v]);
            Vec3 n = v < m.normals.size() ? m.normals[v] : Vec3(0.0f);
            if (glm::dot(n, toEye) < 0.5f) continue;
            Vec3 s = ProjectToScreen(scene.camera, W, H, m.positions[v]);
            float d = glm::length(Vec2(s.x - 0.45f * W, s.y - 0.45f * H));
            if (d < best - 1e-3f) best = d, vertex = v;
        }
    }
    std::vector<size_t> faces = faces_of(vertex);
    // [Eq 14-37] N_V = sum_k N_k / |sum_k N_k|
    Vec3 sum(0.0f);
    for (size_t f : faces) sum += m.face_normals[f];
    Vec3 NV = glm::length(sum) > 0 ? sum / glm::length(sum) : Vec3(0.0f);
    Vec3 stored = vertex < m.normals.size() ? m.normals[vertex] : Vec3(0.0f);

    // The neighbourhood seen obliquely (orthographic), so the normals show as arrows: the view
    // direction is N_V tilted 55 degrees toward the camera's down direction.
    const Vec3 P = m.positions[vertex];
    Vec3 camUp = glm::normalize(scene.camera.up - glm::dot(scene.camera.up, NV) * NV);
    if (!IsFinite(camUp) || glm::length(camUp) < 0.5f) camUp = glm::normalize(glm::cross(NV, Vec3(1, 0, 0)));
    const float tilt = glm::radians(55.0f);
    Vec3 viewDir = glm::normalize(std::cos(tilt) * NV - std::sin(tilt) * camUp);  // from P toward the viewer
    Vec3 right = glm::normalize(glm::cross(camUp, viewDir));
    Vec3 upv = glm::normalize(glm::cross(viewDir, right));
    auto screen = [&](Vec3 p) { return Vec2(glm::dot(p - P, right), -glm::dot(p - P, upv)); };
    float edge = 0.0f;
    int edges = 0;
    std::vector<Vec2> all;
    std::vector<std::vector<Vec2>> polys;
    std::vector<Vec3> centroids;
    for (size_t f : faces) {
        std::vector<Vec2> poly;
        Vec3 c(0.0f);
        uint32_t n = m.FaceSize(f);
        for (uint32_t k = 0; k < n; ++k) {
            Vec3 a = m.positions[m.FaceBegin(f)[k]], b = m.positions[m.FaceBegin(f)[(k + 1) % n]];
            c += a;
            edge += glm::length(b - a);
            ++edges;
            poly.push_back(screen(a));
            all.push_back(poly.back());
        }
        centroids.push_back(c / float(n));
        polys.push_back(poly);
    }
    float arrow = 0.7f * edge / float(std::max(edges, 1));
    for (size_t i = 0; i < faces.size(); ++i) all.push_back(screen(centroids[i] + arrow * m.face_normals[faces[i]]));
    all.push_back(screen(P + 1.3f * arrow * NV));

    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    float split = 0.5f * float(W);
    Fit fit(all, Vec2(0.0f, 0.0f), Vec2(split, float(H)), 26.0f);
    // Back-to-front: faces whose centroid is farther from the viewer first.
    std::vector<size_t> order(faces.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return glm::dot(centroids[a] - P, viewDir) < glm::dot(centroids[b] - P, viewDir);
    });
    for (size_t i : order) {
        std::vector<Vec2> q;
        for (Vec2 p : polys[i]) q.push_back(fit(p));
        Style s = Fill(Color(0.86f, 0.9f, 0.97f), 0.85f);
        s.stroke = kBlue;
        s.stroke_width = 1.2f;
        d.Polygon(q, s);
    }
    for (size_t i = 0; i < faces.size(); ++i) {
        Vec2 a = fit(screen(centroids[i])), b = fit(screen(centroids[i] + arrow * m.face_normals[faces[i]]));
        d.Circle(a, 2.0f, Fill(kBlue));
        d.Arrow(a, b, Stroke(kBlue, 1.5f), 9.0f);
        d.Text(b + Vec2(4.0f, -3.0f), std::string("N").append(std::to_string(i + 1)), Label(12.0f, kBlue, Anchor::Start, true));
    }
    Vec2 pv = fit(screen(P));
    d.Circle(pv, 3.5f, Fill(kRed));
    Vec2 tip = fit(screen(P + 1.3f * arrow * NV));
    d.Arrow(pv, tip, Stroke(kRed, 2.5f), 12.0f);
    d.Text(tip + Vec2(5.0f, -4.0f), "N_V", Label(13.0f, kRed, Anchor::Start, true));
    d.Text(pv + Vec2(6.0f, 14.0f), "V", Label(12.0f, kRed, Anchor::Start, true));
    // The numbers: every N_k, the sum, N_V, against the mesh's stored normal.
    Lines t;
    t.Add("[Eq 14-37]  N_V = sum N_k / |sum N_k|", kInk, true);
    t.Add("vertex " + std::to_string(vertex) + " at " + Vec(P), kInk, false, 0.4f);
    for (size_t i = 0; i < faces.size(); ++i) {
        std::string k = std::string("N").append(std::to_string(i + 1));
        t.Add(k + " = " + Vec(m.face_normals[faces[i]]) + "   (face " + std::to_string(faces[i]) + ")", kBlue);
        out.values.push_back({k + ".x", m.face_normals[faces[i]].x});
        out.values.push_back({k + ".y", m.face_normals[faces[i]].y});
        out.values.push_back({k + ".z", m.face_normals[faces[i]].z});
    }
    t.Add("sum N_k = " + Vec(sum), kInk, false, 0.3f);
    t.Add("|sum N_k| = " + Num(glm::length(sum)));
    t.Add("N_V = " + Vec(NV, 4), kRed, true);
    double angle = glm::degrees(std::acos(std::clamp(double(glm::dot(NV, stored)), -1.0, 1.0)));
    t.Add("the mesh's own normal: " + Vec(stored, 4), kGrey, false, 0.6f);
    t.Add("angle between them: " + FormatNumber(angle, 2) + " deg", kGrey);
    t.Draw(d, Vec2(split + 6.0f, 14.0f), float(W) - split - 12.0f, 12.0f);
    out.values.push_back({"vertex", double(vertex)});
    out.values.push_back({"faces", double(faces.size())});
    out.values.push_back({"NV.x", NV.x});
    out.values.push_back({"NV.y", NV.y});
    out.values.push_back({"NV.z", NV.z});
    out.values.push_back({"angle_to_mesh_normal_deg", angle});
    return out;
}

// -------------------------------------------------------------------------------------------
// Trace helpers
// -------------------------------------------------------------------------------------------

struct Traced {
    PanelSetup setup;
    Trace trace;
    RenderResult render;
};

Traced TraceFigure(const FigureSpec& spec, const Params& params, int W, int H, const Selection& sel) {
    Traced t;
    t.setup = SetupPanel(spec, params, W, H);
    t.trace = RenderTrace(t.setup.scene, t.setup.options, sel, &t.render);
    return t;
}

const Event* FindEvent(const Trace& t, EventKind kind, const std::string& label, int y = -1, int polygon = -1,
                       size_t from = 0) {
    for (size_t i = from; i < t.events.size(); ++i) {
        const Event& e = t.events[i];
        if (e.kind == kind && e.label == label && (y < 0 || e.y == y) && (polygon < 0 || e.polygon == polygon)) return &e;
    }
    return nullptr;
}

Value Op(const Event& e, const char* name) {
    const Operand* o = e.Find(name);
    if (!o) throw std::runtime_error("trace event '" + e.label + "' has no operand '" + name + "'");
    return o->value;
}
double OpS(const Event& e, const char* name) { return Op(e, name)[0]; }

bool IsGrey(const Value& v) {
    return v.dim == 1 || (std::fabs(v[0] - v[1]) < 1e-6 && std::fabs(v[0] - v[2]) < 1e-6);
}
// An intensity as the diagrams print it: one number when the channels agree, else (r, g, b).
std::string IStr(const Value& v) {
    if (IsGrey(v)) return Num(v[0]);
    return "(" + FormatNumber(v[0], 3) + ", " + FormatNumber(v[1], 3) + ", " + FormatNumber(v[2], 3) + ")";
}
std::string VStr(const Value& v) { return Vec(v.vec3(), 3); }

void PushValue(FigureResult& r, const std::string& name, const Value& v) {
    if (v.dim == 1 || IsGrey(v)) {
        r.values.push_back({name, v[0]});
    } else {
        r.values.push_back({name + ".r", v[0]});
        r.values.push_back({name + ".g", v[1]});
        r.values.push_back({name + ".b", v[2]});
    }
}

const TracePolygon* PolygonOf(const Trace& t, int id) {
    for (const TracePolygon& p : t.polygons)
        if (p.id == id) return &p;
    return nullptr;
}

void Dot(Drawing& d, Vec2 p, Color c, float r = 3.5f) { d.Circle(p, r, Fill(c)); }

// Labels point `p` with `text`, offset by `off`.
// Kept inside the figure: a label that would run off one side is put on the other side.
void Tag(Drawing& d, Vec2 p, Vec2 off, const std::string& text, Color c, float size = 12.0f, bool bold = true) {
    float w = TextWidth(text, size) * (bold ? 1.06f : 1.0f);
    if (off.x >= 0 && p.x + off.x + w > float(d.width()) - 4.0f) off.x = -off.x;
    else if (off.x < 0 && p.x + off.x - w < 4.0f) off.x = -off.x;
    Vec2 q = p + off;
    q.y = std::clamp(q.y, size + 2.0f, float(d.height()) - 4.0f);
    d.Text(q, text, Label(size, c, off.x < 0 ? Anchor::End : Anchor::Start, bold));
}

// The edge endpoints (screen) of an edge-step event: (x1, y1) top, (x2, y2) bottom as the trace names them.
void EdgeEnds(const Event& x_event, Vec2& top, Vec2& bottom) {
    top = Vec2(float(OpS(x_event, "x1")), float(OpS(x_event, "y1")));
    bottom = Vec2(float(OpS(x_event, "x2")), float(OpS(x_event, "y2")));
}

bool Near(Vec2 a, Vec2 b) { return glm::length(a - b) < 1e-3f; }

// -------------------------------------------------------------------------------------------
// Fig 14-45: I4 from I1 and I2, I5 from I2 and I3, Ip from I4 and I5 [Eqs 14-38, 14-39]
// -------------------------------------------------------------------------------------------

FigureResult ScanlineInterpolation(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    int y = ScaledCoord(*spec.scanline, o);
    Params params = spec.set;
    if (!params.count("shading")) params["shading"] = ParamValue{false, 0.0, "gouraud"};
    Traced tr = TraceFigure(spec, params, W, H, Selection::Scanline(y));
    const Trace& t = tr.trace;
    const Event* span = FindEvent(t, EventKind::SpanSetup, "dIdx", y, spec.polygon.value_or(-1));
    if (!span)
        throw InputError(spec.scene, "scanline " + std::to_string(y) + " crosses no Gouraud-shaded polygon" +
                                         (spec.polygon ? " " + std::to_string(*spec.polygon) : std::string()));
    int poly = span->polygon;
    const Event* x4e = FindEvent(t, EventKind::EdgeStep, "x4", y, poly);
    const Event* x5e = FindEvent(t, EventKind::EdgeStep, "x5", y, poly);
    const Event* i4e = FindEvent(t, EventKind::EdgeStep, "I4", y, poly);
    const Event* i5e = FindEvent(t, EventKind::EdgeStep, "I5", y, poly);
    if (!x4e || !x5e || !i4e || !i5e) throw std::runtime_error("the trace lacks the edge steps of scanline " + std::to_string(y));
    // The pixel p: the spec's, or the middle of the span.
    int xb = int(OpS(*span, "x_begin")), xe = int(OpS(*span, "x_end"));
    int xp = spec.pixel ? ScaledCoord((*spec.pixel)[0], o) : (xb + xe - 1) / 2;
    xp = std::clamp(xp, xb, std::max(xb, xe - 1));
    const Event* pe = nullptr;
    for (const Event& e : t.events)
        if (e.kind == EventKind::Pixel && e.y == y && e.x == xp && e.polygon == poly) pe = &e;
    if (!pe) throw std::runtime_error("the trace has no pixel " + std::to_string(xp) + " on scanline " + std::to_string(y));

    // Lecture labels: the vertex the two crossed edges share is 2, the left edge's other end 1,
    // the right edge's other end 3.
    Vec2 lt, lb, rt, rb;
    EdgeEnds(*x4e, lt, lb);
    EdgeEnds(*x5e, rt, rb);
    Value lI1 = Op(*i4e, "I1"), lI2 = Op(*i4e, "I2"), rI1 = Op(*i5e, "I1"), rI2 = Op(*i5e, "I2");
    Vec2 v1, v2, v3;
    Value I1, I2, I3;
    if (Near(lt, rt)) {  // shared top
        v2 = lt, I2 = lI1, v1 = lb, I1 = lI2, v3 = rb, I3 = rI2;
    } else {  // shared bottom
        v2 = lb, I2 = lI2, v1 = lt, I1 = lI1, v3 = rt, I3 = rI1;
    }
    double y4 = OpS(*i4e, "y4");
    double x4 = x4e->result[0], x5 = x5e->result[0];
    Value I4 = i4e->result, I5 = i5e->result, Ip = pe->result;
    double xpc = OpS(*pe, "xp");

    // Geometry, fitted to the top part.
    const TracePolygon* tp = PolygonOf(t, poly);
    std::vector<Vec2> pts;
    if (tp)
        for (const Vec3& v : tp->screen) pts.push_back(Vec2(v.x, v.y));
    for (Vec2 v : {v1, v2, v3}) pts.push_back(v);
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    float geo_h = 0.56f * float(H);
    Fit fit(pts, Vec2(0.0f), Vec2(float(W), geo_h), 30.0f);
    if (tp) {
        std::vector<Vec2> q;
        for (const Vec3& v : tp->screen) q.push_back(fit(Vec2(v.x, v.y)));
        Style s = Fill(Color(0.9f, 0.93f, 0.98f));
        s.stroke = kBlue;
        s.stroke_width = 1.5f;
        d.Polygon(q, s);
    }
    Vec2 sy0 = fit(Vec2(float(x4), float(y4))), sy1 = fit(Vec2(float(x5), float(y4)));
    d.Line(Vec2(8.0f, sy0.y), Vec2(float(W) - 8.0f, sy0.y), Stroke(kOrange, 1.2f, true));
    d.Text(Vec2(float(W) - 10.0f, sy0.y - 5.0f), "scan line y = " + FormatNumber(y4, 2), Label(10.0f, kOrange, Anchor::End));
    Vec2 c = (fit(v1) + fit(v2) + fit(v3)) / 3.0f;
    auto away = [&](Vec2 p) {
        Vec2 dir = p - c;
        float len = glm::length(dir);
        return len > 0 ? dir / len : Vec2(0, -1);
    };
    const Vec2 verts[3] = {v1, v2, v3};
    const Value vals[3] = {I1, I2, I3};
    for (int k = 0; k < 3; ++k) {
        Vec2 p = fit(verts[k]);
        Dot(d, p, kBlue, 4.0f);
        Vec2 a = away(p);
        Vec2 off(a.x < 0 ? -8.0f : 8.0f, a.y < 0 ? -6.0f : 16.0f);
        Tag(d, p, off, std::to_string(k + 1) + "   I" + std::to_string(k + 1) + " = " + IStr(vals[k]), kBlue, 11.0f);
    }
    Dot(d, sy0, kRed);
    Dot(d, sy1, kRed);
    Vec2 pp = fit(Vec2(float(xpc), float(y4)));
    Dot(d, pp, kGreen);
    Tag(d, sy0, Vec2(-8.0f, -7.0f), "4  I4 = " + IStr(I4), kRed, 11.0f);
    Tag(d, sy1, Vec2(8.0f, -7.0f), "5  I5 = " + IStr(I5), kRed, 11.0f);
    Tag(d, pp, Vec2(4.0f, 16.0f), "p  Ip = " + IStr(Ip), kGreen, 11.0f);

    // The equations, with the trace's operands and results.
    const std::string y1s = Num(v1.y), y2s = Num(v2.y), y3s = Num(v3.y), y4s = Num(y4);
    Lines L;
    L.Add("scan line " + std::to_string(y) + ", sampled at y = " + y4s + " (pixel centres); polygon " +
          std::to_string(poly) + "; y grows downward", kGrey);
    L.Add("[Eq 14-38]  I4 = (y4 - y2)/(y1 - y2) I1 + (y1 - y4)/(y1 - y2) I2", kRed, true, 0.3f);
    L.Add("   = (" + y4s + " - " + y2s + ")/(" + y1s + " - " + y2s + ") * " + IStr(I1) + " + (" + y1s + " - " + y4s +
          ")/(" + y1s + " - " + y2s + ") * " + IStr(I2) + " = " + IStr(I4), kRed);
    L.Add("I5 = (y5 - y3)/(y2 - y3) I2 + (y2 - y5)/(y2 - y3) I3,  y5 = y4", kRed, true, 0.3f);
    L.Add("   = (" + y4s + " - " + y3s + ")/(" + y2s + " - " + y3s + ") * " + IStr(I2) + " + (" + y2s + " - " + y4s +
          ")/(" + y2s + " - " + y3s + ") * " + IStr(I3) + " = " + IStr(I5), kRed);
    L.Add("[Eq 14-39]  Ip = (x5 - xp)/(x5 - x4) I4 + (xp - x4)/(x5 - x4) I5", kGreen, true, 0.3f);
    L.Add("   = (" + Num(x5) + " - " + Num(xpc) + ")/(" + Num(x5) + " - " + Num(x4) + ") * " + IStr(I4) + " + (" +
          Num(xpc) + " - " + Num(x4) + ")/(" + Num(x5) + " - " + Num(x4) + ") * " + IStr(I5) + " = " + IStr(Ip),
          kGreen);
    L.Add("pixel " + std::to_string(xp) + ": the framebuffer holds " + IStr(Value(tr.render.framebuffer.color.at(xp, y))),
          kGrey, false, 0.3f);
    L.Draw(d, Vec2(10.0f, geo_h), float(W) - 20.0f, 12.0f);

    for (auto [name, v] : std::vector<std::pair<std::string, Value>>{
             {"I1", I1}, {"I2", I2}, {"I3", I3}, {"I4", I4}, {"I5", I5}, {"Ip", Ip}})
        PushValue(out, name, v);
    out.values.push_back({"y1", v1.y});
    out.values.push_back({"y2", v2.y});
    out.values.push_back({"y3", v3.y});
    out.values.push_back({"y4", y4});
    out.values.push_back({"x4", x4});
    out.values.push_back({"x5", x5});
    out.values.push_back({"xp", xpc});
    out.values.push_back({"pixel_x", xp});
    out.values.push_back({"scanline", y});
    out.values.push_back({"polygon", poly});
    return out;
}

// -------------------------------------------------------------------------------------------
// Fig 14-46: from one scanline to the next along an edge [Eqs 14-40, 14-41]
// -------------------------------------------------------------------------------------------

FigureResult IncrementalStep(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    int y = ScaledCoord(*spec.scanline, o);
    Params params = spec.set;
    if (!params.count("shading")) params["shading"] = ParamValue{false, 0.0, "gouraud"};
    // Incremental spans (unless the figure says otherwise), so that I' is the addition the
    // rasterizer made, recorded with the value before it (Eq 14-41), not a direct value.
    if (!params.count("span_eval")) params["span_eval"] = ParamValue{false, 0.0, "incremental"};
    Selection sel;
    sel.scanline_min = y;
    sel.scanline_max = y + 1;
    Traced tr = TraceFigure(spec, params, W, H, sel);
    const Trace& t = tr.trace;
    const Event* a = FindEvent(t, EventKind::EdgeStep, "I4", y, spec.polygon.value_or(-1));
    if (!a) throw InputError(spec.scene, "scanline " + std::to_string(y) + " crosses no Gouraud-shaded polygon");
    const Event* b = nullptr;
    for (const Event& e : t.events)
        if (e.kind == EventKind::EdgeStep && e.label == "I4" && e.y == y + 1 && e.polygon == a->polygon && e.edge == a->edge)
            b = &e;
    const Event* xa = FindEvent(t, EventKind::EdgeStep, "x4", y, a->polygon);
    const Event* xb = FindEvent(t, EventKind::EdgeStep, "x4", y + 1, a->polygon);
    if (!b || !xa || !xb) throw InputError(spec.scene, "the edge crossing scanline " + std::to_string(y) + " ends there; choose another scanline");
    Vec2 top, bottom;
    EdgeEnds(*xa, top, bottom);
    Value I1 = Op(*a, "I1"), I2 = Op(*a, "I2"), dI = Op(*a, "dIdy");
    double ya = OpS(*a, "y4"), yb = OpS(*b, "y4");
    double xA = xa->result[0], xB = xb->result[0];
    double dxdy = (OpS(*xa, "x2") - OpS(*xa, "x1")) / (OpS(*xa, "y2") - OpS(*xa, "y1"));

    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    // Left: the whole edge; right: a zoom of the two scanlines around it.
    float geo_h = 0.56f * float(H), half = 0.42f * float(W);
    Fit whole({top, bottom}, Vec2(0.0f), Vec2(half, geo_h), 28.0f);
    d.Line(whole(top), whole(bottom), Stroke(kBlue, 2.0f));
    Dot(d, whole(top), kBlue, 4.0f);
    Dot(d, whole(bottom), kBlue, 4.0f);
    Tag(d, whole(top), Vec2(8.0f, 4.0f), "1   I1 = " + IStr(I1), kBlue, 11.0f);
    Tag(d, whole(bottom), Vec2(8.0f, 4.0f), "2   I2 = " + IStr(I2), kBlue, 11.0f);
    Vec2 pa = whole(Vec2(float(xA), float(ya)));
    d.Rect(pa - Vec2(12.0f), pa + Vec2(12.0f), Stroke(kOrange, 1.0f));
    // Zoom: 6 x 4 pixels around the crossing.
    Vec2 zlo(half + 20.0f, 20.0f), zhi(float(W) - 12.0f, geo_h - 10.0f);
    // The pixel grid: 6 columns around the crossing, scan lines y - 1 .. y + 2.
    const float gx0 = float(std::floor(xA)) - 3.0f, gx1 = gx0 + 6.0f, gy0 = float(y) - 1.0f, gy1 = float(y) + 3.0f;
    float cx = 0.5f * (gx0 + gx1), cy = 0.5f * (gy0 + gy1);
    float span_x = gx1 - gx0, span_y = gy1 - gy0;
    float k = std::min((zhi.x - zlo.x) / span_x, (zhi.y - zlo.y) / span_y);
    Vec2 zc = 0.5f * (zlo + zhi);
    auto Z = [&](Vec2 p) { return zc + (p - Vec2(cx, cy)) * k; };
    for (float gx = gx0; gx <= gx1 + 0.01f; gx += 1.0f)
        d.Line(Z(Vec2(gx, gy0)), Z(Vec2(gx, gy1)), Stroke(Color(0.85f), 1.0f));
    for (float gy = gy0; gy <= gy1 + 0.01f; gy += 1.0f)
        d.Line(Z(Vec2(gx0, gy)), Z(Vec2(gx1, gy)), Stroke(Color(0.85f), 1.0f));
    // The edge through the zoom window.
    float ytop = gy0, ybot = gy1;
    Vec2 e0(float(xA + dxdy * (ytop - ya)), ytop), e1(float(xA + dxdy * (ybot - ya)), ybot);
    d.Line(Z(e0), Z(e1), Stroke(kBlue, 2.0f));
    for (double yy : {ya, yb})
        d.Line(Z(Vec2(gx0, float(yy))), Z(Vec2(gx1, float(yy))), Stroke(kOrange, 1.0f, true));
    Vec2 qa = Z(Vec2(float(xA), float(ya))), qb = Z(Vec2(float(xB), float(yb)));
    Dot(d, qa, kRed, 4.5f);
    Dot(d, qb, kRed, 4.5f);
    Tag(d, qa, Vec2(8.0f, -6.0f), "(x, y)  I = " + IStr(a->result), kRed, 11.0f);
    Tag(d, qb, Vec2(8.0f, 16.0f), "(x + 1/m, y + 1)  I' = " + IStr(b->result), kRed, 11.0f);
    d.Text(Vec2(zlo.x, zlo.y - 6.0f), "zoom: pixel grid around the edge", Label(9.0f, kGrey));

    Lines L;
    L.Add("edge 1-2 of polygon " + std::to_string(a->polygon) + ", scan lines " + std::to_string(y) + " and " +
          std::to_string(y + 1) + " (y grows downward: the next scan line is y + 1)", kGrey);
    L.Add("[Eq 14-40]  I = (y - y2)/(y1 - y2) I1 + (y1 - y)/(y1 - y2) I2 = " + IStr(a->direct), kInk, true, 0.3f);
    L.Add("[Eq 14-41]  I' = I + (I2 - I1)/(y2 - y1)  (the lecture's (I2 - I1)/(y1 - y2) with y up)", kRed, true, 0.3f);
    // Stepped: b is the rasterizer's float addition of its recorded I_prev (a's value) and dI/dy.
    // Otherwise (direct spans, or y + 1 begins a 32-row band, where values are seeded by
    // Eq 14-40) the figure shows the addition in its own arithmetic and says so.
    const Operand* prev = b->eq == Eq::Eq14_41 ? b->Find("I_prev") : nullptr;
    if (prev) {
        L.Add("   = " + IStr(prev->value) + " + " + IStr(dI) + " = " + IStr(b->result) +
                  "   (one addition per scan line, as the rasterizer made it)", kRed);
        L.Add("direct Eq 14-40 at y + 1: " + IStr(b->direct) + ";  incremental - direct = " +
                  FormatNumber(b->result[0] - b->direct[0], 9),
              kGrey);
    } else {
        const Value sum = Value(DVec3(a->result[0] + dI[0], a->result[1] + dI[1], a->result[2] + dI[2]));
        L.Add("   = " + IStr(a->result) + " + " + IStr(dI) + " = " + IStr(sum) + "   (one addition per scan line)", kRed);
        L.Add("the rasterizer's value at y + 1, by Eq 14-40 directly: " + IStr(b->result) + ";  difference " +
                  FormatNumber(sum[0] - b->result[0], 9),
              kGrey);
    }
    L.Add("x' = x + 1/m = " + Num(xA) + " + " + Num(dxdy) + " = " + Num(xB), kBlue, false, 0.3f);
    L.Draw(d, Vec2(10.0f, geo_h), float(W) - 20.0f, 12.0f);

    PushValue(out, "I", a->result);
    PushValue(out, "I_next", b->result);
    PushValue(out, "I_next_direct", b->direct);
    PushValue(out, "dIdy", dI);
    out.values.push_back({"x", xA});
    out.values.push_back({"x_next", xB});
    out.values.push_back({"dxdy", dxdy});
    return out;
}

// -------------------------------------------------------------------------------------------
// Fig 14-48: normals interpolated along an edge, then along the span [Eq 14-42]
// -------------------------------------------------------------------------------------------

FigureResult NormalInterpolation(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    int y = ScaledCoord(*spec.scanline, o);
    Params params = spec.set;
    params["shading"] = ParamValue{false, 0.0, "phong"};
    Traced tr = TraceFigure(spec, params, W, H, Selection::Scanline(y));
    const Trace& t = tr.trace;
    const Event* n4 = FindEvent(t, EventKind::EdgeStep, "N4", y, spec.polygon.value_or(-1));
    if (!n4) throw InputError(spec.scene, "scanline " + std::to_string(y) + " crosses no Phong-shaded polygon");
    int poly = n4->polygon;
    const Event* n5 = FindEvent(t, EventKind::EdgeStep, "N5", y, poly);
    const Event* p4 = FindEvent(t, EventKind::EdgeStep, "P4", y, poly);
    const Event* p5 = FindEvent(t, EventKind::EdgeStep, "P5", y, poly);
    const Event* x4e = FindEvent(t, EventKind::EdgeStep, "x4", y, poly);
    if (!n5 || !p4 || !p5 || !x4e) throw std::runtime_error("the trace lacks the edge steps of scanline " + std::to_string(y));
    // World positions: the polygon's corners from its edge set-ups, the edge 1-2 from P4's operands.
    std::vector<Vec3> corners;
    for (const Event& e : t.events)
        if (e.kind == EventKind::EdgeSetup && e.polygon == poly && e.Find("P1")) {
            for (const char* k : {"P1", "P2"}) {
                Vec3 p = Op(e, k).vec3();
                bool seen = false;
                for (const Vec3& c : corners) seen = seen || glm::length(c - p) < 1e-6f;
                if (!seen) corners.push_back(p);
            }
        }
    Vec3 P1 = Op(*p4, "P1").vec3(), P2 = Op(*p4, "P2").vec3();
    Value N1 = Op(*n4, "N1"), N2 = Op(*n4, "N2");
    Vec3 P4 = p4->result.vec3(), P5 = p5->result.vec3();
    double yv = OpS(*n4, "y4");
    const Camera& cam = tr.setup.scene.camera;
    // Seen obliquely (orthographic): the polygon's normal tilted 60 degrees down, so normals show.
    Vec3 Nf = glm::normalize(glm::cross(P2 - P1, P5 - P1));
    if (glm::dot(Nf, cam.eye - P1) < 0) Nf = -Nf;
    Vec3 up = glm::normalize(cam.up - glm::dot(cam.up, Nf) * Nf);
    const float tilt = glm::radians(60.0f);
    Vec3 view = glm::normalize(std::cos(tilt) * Nf - std::sin(tilt) * up);
    Vec3 right = glm::normalize(glm::cross(up, view));
    Vec3 upv = glm::normalize(glm::cross(view, right));
    auto S = [&](Vec3 p) { return Vec2(glm::dot(p, right), -glm::dot(p, upv)); };
    float edge_len = glm::length(P2 - P1);
    float L = 0.3f * edge_len;
    std::vector<Vec2> pts;
    for (const Vec3& c : corners) pts.push_back(S(c));
    for (auto [p, n] : {std::pair{P1, N1}, std::pair{P2, N2}, std::pair{P4, n4->result}, std::pair{P5, n5->result}})
        pts.push_back(S(p + L * n.vec3()));
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    float geo_h = 0.6f * float(H);
    Fit fit(pts, Vec2(0.0f), Vec2(float(W), geo_h), 30.0f);
    auto F = [&](Vec3 p) { return fit(S(p)); };
    if (!corners.empty()) {
        std::vector<Vec2> q;
        for (const Vec3& c : corners) q.push_back(F(c));
        Style s = Fill(Color(0.92f, 0.94f, 0.98f));
        s.stroke = Color(0.65f);
        s.stroke_width = 1.0f;
        d.Polygon(q, s);
    }
    d.Line(F(P1), F(P2), Stroke(kBlue, 2.2f));
    Vec3 dir = glm::normalize(P5 - P4);
    float ext = 0.15f * glm::length(P5 - P4);
    d.Line(F(P4 - dir * ext), F(P5 + dir * ext), Stroke(kOrange, 1.2f, true));
    auto arrow = [&](Vec3 at, const Value& n, Color c, float w) { d.Arrow(F(at), F(at + L * n.vec3()), Stroke(c, w), 9.0f); };
    // Normals along the span, from the pixel events (every few pixels): unnormalized, as interpolated.
    std::vector<const Event*> px;
    for (const Event& e : t.events)
        if (e.kind == EventKind::Pixel && e.y == y && e.polygon == poly && e.label == "Np" && e.Find("P")) px.push_back(&e);
    size_t stride = std::max<size_t>(1, px.size() / 7);
    for (size_t i = stride / 2; i < px.size(); i += stride) arrow(Op(*px[i], "P").vec3(), px[i]->result, kGreen, 1.0f);
    arrow(P1, N1, kBlue, 2.0f);
    arrow(P2, N2, kBlue, 2.0f);
    arrow(P4, n4->result, kRed, 2.4f);
    arrow(P5, n5->result, kRed, 1.6f);
    Dot(d, F(P1), kBlue, 4.0f);
    Dot(d, F(P2), kBlue, 4.0f);
    Dot(d, F(P4), kRed, 4.0f);
    Dot(d, F(P5), kRed, 3.0f);
    Tag(d, F(P1), Vec2(9.0f, 14.0f), "1", kBlue, 12.0f);
    Tag(d, F(P2), Vec2(-10.0f, 14.0f), "2", kBlue, 12.0f);
    Tag(d, F(P1 + L * N1.vec3()), Vec2(6.0f, -2.0f), "N1", kBlue, 12.0f);
    Tag(d, F(P2 + L * N2.vec3()), Vec2(6.0f, -2.0f), "N2", kBlue, 12.0f);
    Tag(d, F(P4 + L * n4->result.vec3()), Vec2(-6.0f, -4.0f), "N", kRed, 13.0f);
    // (At the dashed line's right end: below point 4 it crossed edge 1-2 on its way to vertex 2.)
    Tag(d, F(P5 + dir * ext), Vec2(6.0f, 4.0f), "scan line y", kOrange, 10.0f, false);
    Tag(d, F(P5 + L * n5->result.vec3()), Vec2(6.0f, -2.0f), "N5", kRed, 10.0f, false);

    Lines Lt;
    Lt.Add("Phong shading, polygon " + std::to_string(poly) + ", scan line y = " + Num(yv) +
           " (screen y = " + Num(OpS(*x4e, "y1")) + " at 1, " + Num(OpS(*x4e, "y2")) + " at 2); seen obliquely", kGrey);
    Lt.Add("[Eq 14-42]  N = (y - y2)/(y1 - y2) N1 + (y1 - y)/(y1 - y2) N2", kRed, true, 0.3f);
    Lt.Add("N1 = " + VStr(N1) + "    N2 = " + VStr(N2), kBlue);
    Lt.Add("N = " + VStr(n4->result) + "   (incremental; the direct formula gives " + VStr(n4->direct) + ")", kRed);
    Lt.Add("normalized before the illumination model: N/|N| = " + Vec(glm::normalize(n4->result.vec3()), 4) +
           ",  |N| = " + Num(glm::length(n4->result.vec3())), kGrey);
    Lt.Add("green: the normal interpolated along the span from N to N5 = " + VStr(n5->result) +
           "; the model is applied at every pixel", kGreen, false, 0.3f);
    Lt.Draw(d, Vec2(10.0f, geo_h), float(W) - 20.0f, 12.0f);
    PushValue(out, "N1", N1);
    PushValue(out, "N2", N2);
    PushValue(out, "N", n4->result);
    PushValue(out, "N5", n5->result);
    out.values.push_back({"y", yv});
    return out;
}

// -------------------------------------------------------------------------------------------
// Fast Phong: the forward-difference table of the first pixels of a span [Eq 14-48]
// -------------------------------------------------------------------------------------------

FigureResult ForwardDifferences(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    int y = ScaledCoord(*spec.scanline, o);
    Params params = spec.set;
    params["shading"] = ParamValue{false, 0.0, "fast-phong"};
    params["span_eval"] = ParamValue{false, 0.0, "incremental"};  // the forward differences themselves
    Traced tr = TraceFigure(spec, params, W, H, Selection::Scanline(y));
    Params exact = params;
    exact["shading"] = ParamValue{false, 0.0, "phong"};
    Traced ex = TraceFigure(spec, exact, W, H, Selection::Scanline(y));
    // The first span evaluated by forward differences, and its set-up event.
    const Trace& t = tr.trace;
    size_t first = t.events.size();
    for (size_t i = 0; i < t.events.size(); ++i)
        if (t.events[i].kind == EventKind::FastPhongStep && t.events[i].y == y) {
            first = i;
            break;
        }
    if (first == t.events.size())
        throw InputError(spec.scene, "no fast-Phong span on scanline " + std::to_string(y) + " (every triangle fell back?)");
    const Event* setup = nullptr;
    for (size_t i = 0; i < first; ++i)
        if (t.events[i].kind == EventKind::FastPhongSetup) setup = &t.events[i];
    // Every run of consecutive forward-difference steps; the table shows the one whose value
    // changes fastest (a span on the lit side), from its first pixel.
    std::vector<std::vector<const Event*>> runs;
    for (size_t i = first; i < t.events.size(); ++i) {
        const Event& e = t.events[i];
        if (e.kind != EventKind::FastPhongStep || e.y != y) continue;
        if (runs.empty() || e.x != runs.back().back()->x + 1 || OpS(e, "i") == 0.0) runs.emplace_back();
        runs.back().push_back(&e);
    }
    // Among the runs long enough to fill the table (or the longest there are).
    size_t longest = 0;
    for (const auto& r : runs) longest = std::max(longest, r.size());
    const size_t enough = std::max<size_t>(3, std::min(longest, size_t(spec.steps)));
    size_t best = 0;
    double best_slope = -1.0;
    for (size_t r = 0; r < runs.size(); ++r) {
        double slope = std::fabs(OpS(*runs[r].front(), "delta"));
        if (runs[r].size() >= enough && slope > best_slope + 1e-12) best_slope = slope, best = r;
    }
    std::vector<const Event*> steps(runs[best].begin(),
                                    runs[best].begin() + std::min<size_t>(runs[best].size(), size_t(spec.steps)));
    setup = nullptr;
    for (size_t i = 0; i < t.events.size() && &t.events[i] != steps.front(); ++i)
        if (t.events[i].kind == EventKind::FastPhongSetup) setup = &t.events[i];
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    Lines head;
    head.Add("Fast Phong, scan line " + std::to_string(y) + ": Eq 14-48 by forward differences, two additions per pixel", kInk, true);
    head.Add("f(x+1) = f(x) + delta,   delta(x+1) = delta(x) + 2 T5   (red channel; exact: Phong with the normalized interpolated normal)", kGrey);
    if (setup) {
        auto T = [&](const char* n) { return setup->Find(n) ? FormatNumber(OpS(*setup, n), 7) : std::string("?"); };
        head.Add("T0 = " + T("Ir_T0") + "  T1 = " + T("Ir_T1") + "  T2 = " + T("Ir_T2") + "  T3 = " + T("Ir_T3") +
                     "  T4 = " + T("Ir_T4") + "  T5 = " + T("Ir_T5") + "   origin (" + T("ox") + ", " + T("oy") + ")",
                 kBlue);
    }
    float ty = head.Draw(d, Vec2(10.0f, 4.0f), float(W) - 20.0f, 12.0f);
    // The table.
    const char* cols[] = {"x", "f (fwd diff)", "delta", "2 T5", "direct 14-48", "exact Phong", "f - exact"};
    const int ncol = 7;
    float x0 = 10.0f, x1 = float(W) - 10.0f, cw = (x1 - x0) / ncol;
    float row_h = std::min(22.0f, (float(H) - ty - 10.0f) / float(steps.size() + 1));
    float size = std::min(11.0f, row_h * 0.6f);
    size = std::min(size, 10.0f * cw / std::max(1.0f, TextWidth("-0.0000000", 10.0f)) * 0.95f);
    d.Rect(Vec2(x0, ty), Vec2(x1, ty + row_h), Fill(Color(0.9f, 0.92f, 0.96f)));
    for (int c = 0; c < ncol; ++c) {
        TextStyle ts = Label(size, kInk, Anchor::Middle, true);
        d.Text(Vec2(x0 + cw * (float(c) + 0.5f), ty + row_h * 0.68f), cols[c], ts);
    }
    double max_err = 0.0;
    for (size_t r = 0; r < steps.size(); ++r) {
        const Event& e = *steps[r];
        float ry = ty + row_h * float(r + 1);
        if (r % 2) d.Rect(Vec2(x0, ry), Vec2(x1, ry + row_h), Fill(Color(0.97f)));
        double exact_v = std::nan("");
        for (const Event& pe : ex.trace.events)
            if (pe.kind == EventKind::Pixel && pe.y == y && pe.x == e.x && pe.Find("colour")) exact_v = OpS(pe, "colour");
        double f = OpS(e, "f"), delta = OpS(e, "delta"), t5 = OpS(e, "2T5");
        double err = f - exact_v;
        if (std::isfinite(err)) max_err = std::max(max_err, std::fabs(err));
        std::string cells[] = {std::to_string(e.x), FormatNumber(f, 6), FormatNumber(delta, 7), FormatNumber(t5, 8),
                               e.has_direct ? FormatNumber(e.direct[0], 6) : "-", std::isfinite(exact_v) ? FormatNumber(exact_v, 6) : "-",
                               std::isfinite(err) ? FormatNumber(err, 6) : "-"};
        for (int c = 0; c < ncol; ++c) {
            TextStyle ts = Label(size, c == 6 ? kRed : kInk, Anchor::Middle);
            ts.mono = true;
            d.Text(Vec2(x0 + cw * (float(c) + 0.5f), ry + row_h * 0.68f), cells[c], ts);
        }
        std::string k = "step[" + std::to_string(r) + "]";
        out.values.push_back({k + ".x", e.x});
        out.values.push_back({k + ".f", f});
        out.values.push_back({k + ".delta", delta});
        out.values.push_back({k + ".2T5", t5});
        out.values.push_back({k + ".exact", exact_v});
    }
    for (int c = 0; c <= ncol; ++c)
        d.Line(Vec2(x0 + cw * float(c), ty), Vec2(x0 + cw * float(c), ty + row_h * float(steps.size() + 1)), Stroke(Color(0.75f), 0.8f));
    d.Rect(Vec2(x0, ty), Vec2(x1, ty + row_h * float(steps.size() + 1)), Stroke(kInk, 1.0f));
    out.values.push_back({"max_error", max_err});
    return out;
}

// -------------------------------------------------------------------------------------------
// Ray tracing: the rays behind one pixel, from above; the ray tree; raster against ray
// -------------------------------------------------------------------------------------------

struct RayData {
    Traced traced;
    const RayTree* tree = nullptr;
    std::vector<bool> keep;  // nodes worth drawing (weight large enough)
};

// The ray tree of spec.pixel, traced in a render of the figure's size or of its `frame`.
RayData TraceRays(const FigureSpec& spec, const FigureOptions& o) {
    const int W = Scaled(spec.PixelFrame()[0], o), H = Scaled(spec.PixelFrame()[1], o);
    RayData r;
    Params params = spec.set;
    params["shading"] = ParamValue{false, 0.0, "raytrace"};
    int px = ScaledCoord((*spec.pixel)[0], o), py = ScaledCoord((*spec.pixel)[1], o);
    r.traced = TraceFigure(spec, params, W, H, Selection::Pixel(px, py));
    if (r.traced.trace.rays.empty()) throw std::runtime_error("the ray tracer recorded no ray tree");
    r.tree = &r.traced.trace.rays.front();
    const auto& nodes = r.tree->nodes;
    r.keep.assign(nodes.size(), false);
    for (size_t i = 0; i < nodes.size(); ++i) {
        const RayNode& n = nodes[i];
        float w = std::max({n.weight.x, n.weight.y, n.weight.z});
        bool parent_kept = n.parent < 0 || (size_t(n.parent) < i && r.keep[size_t(n.parent)]);
        r.keep[i] = parent_kept && (n.depth <= 1 || w >= 0.05f) && n.depth <= 4;
    }
    return r;
}

Color RayColor(RayKind k) {
    switch (k) {
        case RayKind::Primary: return kInk;
        case RayKind::Shadow: return kOrange;
        case RayKind::Reflection: return kBlue;
        case RayKind::Refraction: return kGreen;
    }
    return kInk;
}

std::string ObjectName(const Scene& s, int i) {
    if (i < 0 || i >= int(s.objects.size())) return "-";
    return s.objects[size_t(i)].name.empty() ? "object " + std::to_string(i) : s.objects[size_t(i)].name;
}

Vec3 LightPos(const Light& l) { return l.kind == LightKind::Area ? l.position + 0.5f * (l.edge_u + l.edge_v) : l.position; }

void RayLegend(Drawing& d, Vec2 at) {
    const std::pair<const char*, RayKind> items[] = {{"primary", RayKind::Primary},
                                                     {"shadow", RayKind::Shadow},
                                                     {"reflection", RayKind::Reflection},
                                                     {"refraction", RayKind::Refraction}};
    float x = at.x;
    for (const auto& [name, kind] : items) {
        d.Line(Vec2(x, at.y - 3.5f), Vec2(x + 18.0f, at.y - 3.5f), Stroke(RayColor(kind), 2.0f, kind == RayKind::Shadow));
        d.Text(Vec2(x + 22.0f, at.y), name, Label(10.0f));
        x += 30.0f + TextWidth(name, 10.0f);
    }
}

FigureResult RayPaths(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    RayData rd = TraceRays(spec, o);
    const Scene& s = rd.traced.setup.scene;
    const RayTree& tree = *rd.tree;
    // Two orthographic views: from above (camera right, camera forward) and from the side
    // (camera forward, world up).
    Vec3 fwd = s.camera.target - s.camera.eye;
    fwd.y = 0.0f;
    fwd = glm::length(fwd) > 1e-6f ? glm::normalize(fwd) : Vec3(0, 0, -1);
    Vec3 right = glm::normalize(glm::cross(fwd, Vec3(0, 1, 0)));
    const Vec3 eye = s.camera.eye;
    auto above = [&](Vec3 p) { return Vec2(glm::dot(p - eye, right), -glm::dot(p - eye, fwd)); };
    auto side = [&](Vec3 p) { return Vec2(glm::dot(p - eye, fwd), -(p.y - eye.y)); };
    float reach = 0.0f;
    for (const Object& ob : s.objects)
        if (ob.exact_sphere) reach = std::max(reach, glm::length(ob.exact_sphere->center - eye) + ob.exact_sphere->radius);
    for (const Light& l : s.lights) reach = std::max(reach, glm::length(LightPos(l) - eye));
    auto end_of = [&](const RayNode& n) -> Vec3 {
        if (n.hit) return n.point;
        if (n.kind == RayKind::Shadow && n.light >= 0 && n.light < int(s.lights.size())) return LightPos(s.lights[size_t(n.light)]);
        return n.origin + n.direction * (0.3f * reach);
    };
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    d.Text(Vec2(10.0f, 16.0f), "The rays behind pixel (" + std::to_string(tree.x) + ", " + std::to_string(tree.y) + ")",
           Label(11.0f, kInk, Anchor::Start, true));
    auto view = [&](const std::function<Vec2(Vec3)>& P, Vec2 lo, Vec2 hi, const std::string& title, bool is_side) {
        d.Rect(lo, hi, Fill(Color(0.95f, 0.96f, 0.98f)));
        d.Text(lo + Vec2(6.0f, 13.0f), title, Label(10.0f, kGrey));
        std::vector<Vec2> pts = {P(eye)};
        for (const Object& ob : s.objects)
            if (ob.exact_sphere) {
                Vec2 c = P(ob.exact_sphere->center);
                pts.push_back(c + Vec2(ob.exact_sphere->radius));
                pts.push_back(c - Vec2(ob.exact_sphere->radius));
            }
        for (const Light& l : s.lights) pts.push_back(P(LightPos(l)));
        for (size_t i = 0; i < tree.nodes.size(); ++i)
            if (rd.keep[i]) pts.push_back(P(end_of(tree.nodes[i])));
        Fit fit(pts, lo + Vec2(0.0f, 16.0f), hi, 18.0f);
        if (is_side)  // planes seen edge-on
            for (const Object& ob : s.objects)
                if (ob.exact_plane && std::fabs(ob.exact_plane->normal.y) > 0.99f) {
                    float fy = fit(P(ob.exact_plane->point)).y;
                    d.Line(Vec2(lo.x, fy), Vec2(hi.x, fy), Stroke(Color(0.55f), 2.0f));
                    d.Text(Vec2(hi.x - 6.0f, fy + 12.0f), ob.name.empty() ? "floor" : ob.name, Label(9.0f, kGrey, Anchor::End));
                }
        // Surfaces, farthest first in this view's depth
        for (size_t i = 0; i < s.objects.size(); ++i) {
            const Object& ob = s.objects[i];
            if (!ob.exact_sphere) continue;
            Vec2 c = fit(P(ob.exact_sphere->center));
            float r = ob.exact_sphere->radius * fit.scale;
            Color col = glm::clamp(ob.material.color, Color(0.0f), Color(1.0f));
            Style st = Fill(col * 0.45f + Color(0.55f), 0.75f);
            st.stroke = col * 0.6f;
            st.stroke_width = 1.2f;
            d.Circle(c, r, st);
        }
        for (size_t i = 0; i < tree.nodes.size(); ++i) {
            if (!rd.keep[i]) continue;
            const RayNode& n = tree.nodes[i];
            bool shadow = n.kind == RayKind::Shadow;
            if (shadow && !n.hit && n.visibility <= 0.0f) continue;  // not traced: light behind the surface
            Vec2 a = fit(P(n.origin)), b = fit(P(end_of(n)));
            d.Arrow(a, b, Stroke(RayColor(n.kind), n.kind == RayKind::Primary ? 1.8f : 1.3f, shadow), 7.0f);
            if (shadow && n.hit) {
                d.Line(b + Vec2(-4, -4), b + Vec2(4, 4), Stroke(kRed, 2.0f));
                d.Line(b + Vec2(-4, 4), b + Vec2(4, -4), Stroke(kRed, 2.0f));
            }
            if (!shadow && n.hit) d.Circle(b, 2.5f, Fill(RayColor(n.kind)));
        }
        for (size_t i = 0; i < s.objects.size(); ++i) {
            const Object& ob = s.objects[i];
            if (!ob.exact_sphere) continue;
            Vec2 c = fit(P(ob.exact_sphere->center));
            float r = ob.exact_sphere->radius * fit.scale;
            std::string what = ob.material.transparency > 0 ? "glass" : ob.material.reflectivity > 0 ? "mirror" : "";
            std::string name = ob.name.empty() ? "object " + std::to_string(i) : ob.name;
            d.Text(c + Vec2(0.0f, -r - 4.0f), name, Label(9.0f, kInk, Anchor::Middle));
            (void)what;
        }
        Vec2 e = fit(P(eye));
        d.Circle(e, 5.0f, Fill(kInk));
        Tag(d, e, Vec2(8.0f, 4.0f), "eye", kInk, 11.0f);
        for (size_t i = 0; i < s.lights.size(); ++i) {
            Vec2 p = fit(P(LightPos(s.lights[i])));
            Style st = Fill(Color(1.0f, 0.85f, 0.2f));
            st.stroke = kOrange;
            st.stroke_width = 1.0f;
            std::vector<Vec2> star;
            for (int k = 0; k < 10; ++k) {
                double ang = M_PI / 2 + k * M_PI / 5;
                float rr = k % 2 ? 4.0f : 9.0f;
                star.push_back(p + Vec2(float(rr * std::cos(ang)), float(-rr * std::sin(ang))));
            }
            d.Polygon(star, st);
            Tag(d, p, Vec2(10.0f, 4.0f), "light " + std::to_string(i), kOrange, 10.0f, false);
        }
    };
    float top = 24.0f, bottom = float(H) - 34.0f, mid = 0.5f * float(W);
    view(above, Vec2(6.0f, top), Vec2(mid - 3.0f, bottom), "from above", false);
    view(side, Vec2(mid + 3.0f, top), Vec2(float(W) - 6.0f, bottom), "from the side (eye at left)", true);
    RayLegend(d, Vec2(10.0f, float(H) - 18.0f));
    int drawn = 0;
    for (bool k : rd.keep) drawn += k;
    d.Text(Vec2(10.0f, float(H) - 5.0f),
           std::to_string(drawn) + " of " + std::to_string(tree.nodes.size()) +
               " rays drawn (weight >= 0.05); x = shadow ray blocked; pixel = " + IStr(Value(tree.pixel)),
           Label(9.0f, kGrey));
    PushValue(out, "pixel", Value(tree.pixel));
    out.values.push_back({"rays", double(tree.nodes.size())});
    out.values.push_back({"rays_drawn", double(drawn)});
    return out;
}

FigureResult RayTreeDiagram(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    RayData rd = TraceRays(spec, o);
    const Scene& s = rd.traced.setup.scene;
    const RayTree& tree = *rd.tree;
    const auto& nodes = tree.nodes;
    // Tidy layout: leaves in depth-first order, parents centred over their children.
    std::vector<std::vector<size_t>> kids(nodes.size());
    for (size_t i = 1; i < nodes.size(); ++i)
        if (rd.keep[i] && nodes[i].parent >= 0) kids[size_t(nodes[i].parent)].push_back(i);
    std::vector<float> x(nodes.size(), 0.0f);
    int leaves = 0, max_depth = 0;
    std::function<void(size_t)> place = [&](size_t i) {
        max_depth = std::max(max_depth, nodes[i].depth);
        if (kids[i].empty()) {
            x[i] = float(leaves++);
            return;
        }
        for (size_t c : kids[i]) place(c);
        x[i] = 0.5f * (x[kids[i].front()] + x[kids[i].back()]);
    };
    place(0);
    out.drawing = Drawing(W, H, Color(1.0f));
    Drawing& d = out.drawing;
    d.Text(Vec2(10.0f, 18.0f), "Ray tree of pixel (" + std::to_string(tree.x) + ", " + std::to_string(tree.y) + "): pixel = " +
                                   IStr(Value(tree.pixel)) + " = sum of the contributions",
           Label(11.0f, kInk, Anchor::Start, true));
    // Whitted's recursion at the primary hit, as the viewer's equation panel reads it: the same
    // sum grouped into the local term and the weighted reflected and refracted parts.
    const WhittedSplit w = SplitAtPrimaryHit(tree);
    float top = 40.0f;
    if (w.primaries == 1) {
        auto k_times = [](const Color& k, const Color& I) {
            return (IsGrey(Value(k)) ? FormatNumber(k.r, 3) : IStr(Value(k))) + "\u00b7" + IStr(Value(I));
        };
        d.Text(Vec2(10.0f, 34.0f),
               "Whitted at the primary hit: I = I_local + k_r\u00b7I_r + k_t\u00b7I_t = " + IStr(Value(w.local)) + " + " +
                   k_times(w.k_r, w.I_r) + " + " + k_times(w.k_t, w.I_t),
               Label(10.0f, kInk, Anchor::Start));
        top = 52.0f;
        PushValue(out, "whitted_local", Value(w.local));
        PushValue(out, "whitted_reflected", Value(w.reflected));
        PushValue(out, "whitted_refracted", Value(w.refracted));
        PushValue(out, "k_r", Value(w.k_r));
        PushValue(out, "k_t", Value(w.k_t));
    }
    float bottom = float(H) - 30.0f;
    float row = (bottom - top) / float(std::max(1, max_depth + 1));
    float col = (float(W) - 20.0f) / float(std::max(1, leaves));
    float bw = std::min(150.0f, col - 6.0f), bh = std::min(54.0f, row - 14.0f);
    float fs = std::clamp(std::min(bw / 13.0f, bh / 4.2f), 6.5f, 11.0f);
    auto centre = [&](size_t i) { return Vec2(10.0f + col * (x[i] + 0.5f), top + row * float(nodes[i].depth) + 0.5f * bh); };
    for (size_t i = 1; i < nodes.size(); ++i)
        if (rd.keep[i] && nodes[i].parent >= 0)
            d.Line(centre(size_t(nodes[i].parent)) + Vec2(0, 0.5f * bh), centre(i) - Vec2(0, 0.5f * bh),
                   Stroke(RayColor(nodes[i].kind), 1.3f, nodes[i].kind == RayKind::Shadow));
    for (size_t i = 0; i < nodes.size(); ++i) {
        if (!rd.keep[i]) continue;
        const RayNode& n = nodes[i];
        Vec2 c = centre(i);
        Style st = Fill(Color(1.0f));
        st.stroke = RayColor(n.kind);
        st.stroke_width = 1.5f;
        d.Rect(c - Vec2(0.5f * bw, 0.5f * bh), c + Vec2(0.5f * bw, 0.5f * bh), st);
        std::string l1 = std::string(RayKindName(n.kind));
        if (n.kind == RayKind::Shadow) l1 += " to light " + std::to_string(n.light);
        std::string l2 = n.kind == RayKind::Shadow ? (n.hit ? "blocked by " + ObjectName(s, n.object) : n.visibility > 0 ? "reached the light" : "light behind")
                         : n.hit ? "hit " + ObjectName(s, n.object) + " t=" + FormatNumber(n.t, 2)
                                 : "miss: background";
        const Color& cc = n.contribution;
        std::string l3 = "adds " + (IsGrey(Value(cc)) ? Num(cc.x)
                                                      : "(" + FormatNumber(cc.x, 2) + ", " + FormatNumber(cc.y, 2) + ", " +
                                                            FormatNumber(cc.z, 2) + ")");
        float y0 = c.y - 0.5f * bh + fs * 1.2f;
        d.Text(Vec2(c.x, y0), l1, Label(fs, RayColor(n.kind), Anchor::Middle, true));
        d.Text(Vec2(c.x, y0 + fs * 1.25f), l2, Label(fs * 0.92f, kInk, Anchor::Middle));
        d.Text(Vec2(c.x, y0 + fs * 2.5f), l3, Label(fs * 0.92f, kGrey, Anchor::Middle));
    }
    Color sum(0.0f);
    for (const RayNode& n : nodes) sum += n.contribution;
    int drawn = 0;
    for (bool k : rd.keep) drawn += k;
    RayLegend(d, Vec2(10.0f, float(H) - 10.0f));
    d.Text(Vec2(float(W) - 10.0f, float(H) - 10.0f),
           std::to_string(drawn) + " of " + std::to_string(nodes.size()) + " rays shown; all contributions sum to " +
               IStr(Value(sum)),
           Label(9.0f, kGrey, Anchor::End));
    PushValue(out, "pixel", Value(tree.pixel));
    PushValue(out, "sum_of_contributions", Value(sum));
    out.values.push_back({"rays", double(nodes.size())});
    return out;
}

FigureResult RasterVsRay(const FigureSpec& spec, const FigureOptions& o) {
    FigureResult out;
    int W = Scaled(spec.width, o), H = Scaled(spec.height, o);
    int px = ScaledCoord((*spec.pixel)[0], o), py = ScaledCoord((*spec.pixel)[1], o);
    std::string raster = IsScanline(*ShadingFromName(spec.shading == "wireframe" ? "gouraud" : spec.shading)) ? spec.shading : "phong";
    Params pa = spec.set, pb = spec.set;
    pa["shading"] = ParamValue{false, 0.0, raster};
    pb["shading"] = ParamValue{false, 0.0, "raytrace"};
    Panel a = RenderPanel(spec, pa, W, H), b = RenderPanel(spec, pb, W, H);
    out.panels = {*a.image, *b.image};
    int DW = W + 30, DH = H / 2 + 260;
    out.drawing = Drawing(DW, DH, Color(1.0f));
    Drawing& d = out.drawing;
    float half = 0.5f * float(W);
    const Panel* panels[2] = {&a, &b};
    const std::string names[2] = {raster + " (rasterized)", "raytrace"};
    for (int k = 0; k < 2; ++k) {
        Vec2 at(10.0f + float(k) * (half + 10.0f), 24.0f);
        d.Picture(at, half, 0.5f * float(H), panels[k]->image);
        d.Text(at + Vec2(0.0f, -8.0f), names[k], Label(11.0f, kInk, Anchor::Start, true));
        Vec2 m = at + Vec2((float(px) + 0.5f) * 0.5f, (float(py) + 0.5f) * 0.5f);
        d.Rect(m - Vec2(5.0f), m + Vec2(5.0f), Stroke(kOrange, 1.5f));
        // 9 x 9 crop, magnified
        const int R = 4;
        auto crop = std::make_shared<Image>(2 * R + 1, 2 * R + 1);
        for (int j = -R; j <= R; ++j)
            for (int i = -R; i <= R; ++i) {
                int sx = std::clamp(px + i, 0, W - 1), sy = std::clamp(py + j, 0, H - 1);
                crop->at(i + R, j + R) = panels[k]->image->at(sx, sy);
            }
        float cs = 150.0f;
        Vec2 ca(at.x + 0.5f * (half - cs), 24.0f + 0.5f * float(H) + 18.0f);
        d.Picture(ca, cs, cs, crop);
        float cell = cs / float(2 * R + 1);
        d.Rect(ca + Vec2(cell * R), ca + Vec2(cell * (R + 1)), Stroke(kOrange, 2.0f));
        Color v = panels[k]->image->at(px, py);
        d.Text(Vec2(ca.x + 0.5f * cs, ca.y + cs + 16.0f), "pixel (" + std::to_string(px) + ", " + std::to_string(py) + ") = " + IStr(Value(v)),
               Label(10.0f, kInk, Anchor::Middle));
        PushValue(out, k == 0 ? "raster" : "ray", Value(v));
    }
    Color va = a.image->at(px, py), vb = b.image->at(px, py);
    Color diff = va - vb;
    Lines L;
    L.Add("difference raster - ray = " + IStr(Value(diff)), kRed, true);
    L.Add("the same illumination model; the ray tracer adds shadows, reflection and refraction", kGrey);
    L.Draw(d, Vec2(10.0f, float(DH) - 44.0f), float(DW) - 20.0f, 11.0f);
    PushValue(out, "difference", Value(diff));
    return out;
}

}  // namespace

FigureResult BuildDiagram(const Lesson& lesson, const FigureSpec& spec, const FigureOptions& o) {
    (void)lesson;
    if (spec.diagram == "vertex-normals") return VertexNormals(spec, o);
    if (spec.diagram == "scanline-interpolation") return ScanlineInterpolation(spec, o);
    if (spec.diagram == "incremental-step") return IncrementalStep(spec, o);
    if (spec.diagram == "normal-interpolation") return NormalInterpolation(spec, o);
    if (spec.diagram == "forward-differences") return ForwardDifferences(spec, o);
    if (spec.diagram == "ray-paths") return RayPaths(spec, o);
    if (spec.diagram == "ray-tree") return RayTreeDiagram(spec, o);
    if (spec.diagram == "raster-vs-ray") return RasterVsRay(spec, o);
    throw std::runtime_error("diagram '" + spec.diagram + "' is not built yet");
}

}  // namespace shadelab::lessons::detail
