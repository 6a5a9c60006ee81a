#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#include "lesson.h"

namespace shadelab::lessons {
namespace {

constexpr int kSuper = 3;  // supersampling factor of the PNG rasterizer

std::string F(double v) { return FormatNumber(v, 2); }

// The PNG font only has printable ASCII: map the few other characters labels use.
std::string ToAscii(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size();) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            out += (c >= 32 && c < 127) ? char(c) : ' ';
            ++i;
            continue;
        }
        size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
        std::string u = s.substr(i, len);
        i += len;
        if (u == "\u00b7" || u == "\u22c5") out += '*';
        else if (u == "\u2212" || u == "\u2013" || u == "\u2014") out += '-';
        else if (u == "\u00d7") out += 'x';
        else if (u == "\u2248") out += '~';
        else if (u == "\u00b0") out += " deg";
        else if (u == "\u0394") out += 'd';
        else if (u == "\u03a3") out += "sum ";
        else if (u == "\u2264") out += "<=";
        else if (u == "\u2265") out += ">=";
        else if (u == "\u2192") out += "->";
        else if (u == "\u2080" || u == "\u2081" || u == "\u2082" || u == "\u2083" || u == "\u2084" ||
                 u == "\u2085" || u == "\u2086" || u == "\u2087" || u == "\u2088" || u == "\u2089")
            out += char('0' + (static_cast<unsigned char>(u[2]) - 0x80));
        else out += '?';
    }
    return out;
}

// A coverage mask over the supersampled canvas, restricted to a bounding box.
struct Mask {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // sample bounds, half-open
    std::vector<uint8_t> bits;
    Mask(int X0, int Y0, int X1, int Y1) : x0(X0), y0(Y0), x1(std::max(X0, X1)), y1(std::max(Y0, Y1)) {
        bits.assign(size_t(x1 - x0) * size_t(y1 - y0), 0);
    }
    uint8_t& at(int x, int y) { return bits[size_t(y - y0) * size_t(x1 - x0) + size_t(x - x0)]; }
};

// Even-odd fill of a polygon (sample coordinates) into the mask, sampling at sample centres.
void FillPolygon(Mask& m, const std::vector<Vec2>& pts) {
    if (pts.size() < 3) return;
    std::vector<float> xs;
    for (int y = m.y0; y < m.y1; ++y) {
        float sy = float(y) + 0.5f;
        xs.clear();
        for (size_t i = 0; i < pts.size(); ++i) {
            Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
            if ((a.y <= sy && b.y > sy) || (b.y <= sy && a.y > sy))
                xs.push_back(a.x + (sy - a.y) / (b.y - a.y) * (b.x - a.x));
        }
        std::sort(xs.begin(), xs.end());
        for (size_t i = 0; i + 1 < xs.size(); i += 2) {
            int xa = std::max(m.x0, int(std::ceil(xs[i] - 0.5f)));
            int xb = std::min(m.x1 - 1, int(std::ceil(xs[i + 1] - 0.5f)) - 1);
            for (int x = xa; x <= xb; ++x) m.at(x, y) = 1;
        }
    }
}

void StrokeSegment(Mask& m, Vec2 a, Vec2 b, float w) {
    Vec2 d = b - a;
    float len = std::sqrt(d.x * d.x + d.y * d.y);
    if (len < 1e-6f) return;
    Vec2 n = Vec2(-d.y, d.x) * (0.5f * w / len);
    FillPolygon(m, {a + n, b + n, b - n, a - n});
}

void FillDisc(Mask& m, Vec2 c, float r) {
    std::vector<Vec2> pts;
    int n = std::clamp(int(r * 1.5f), 12, 96);
    for (int i = 0; i < n; ++i) {
        double a = 2.0 * M_PI * i / n;
        pts.push_back(c + Vec2(float(r * std::cos(a)), float(r * std::sin(a))));
    }
    FillPolygon(m, pts);
}

// Dashes of 6 on, 4 off (in figure pixels) along a polyline.
std::vector<std::pair<Vec2, Vec2>> Dashes(const std::vector<Vec2>& pts, float on, float off) {
    std::vector<std::pair<Vec2, Vec2>> out;
    float phase = 0.0f;  // distance into the current on+off period
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
        Vec2 a = pts[i], b = pts[i + 1];
        float len = glm::length(b - a);
        float s = 0.0f;
        while (s < len) {
            float period_left = phase < on ? on - phase : on + off - phase;
            float step = std::min(period_left, len - s);
            if (phase < on) out.push_back({a + (b - a) * (s / len), a + (b - a) * ((s + step) / len)});
            s += step;
            phase += step;
            if (phase >= on + off) phase = 0.0f;
        }
    }
    return out;
}

struct Canvas {
    int w, h;  // samples
    float k;   // samples per figure pixel: kSuper times the PNG's scale
    std::vector<Color> c;
    Canvas(int W, int H, float K, Color bg) : w(W), h(H), k(K), c(size_t(W) * H, bg) {}
    void Blend(const Mask& m, Color color, float alpha) {
        for (int y = std::max(0, m.y0); y < std::min(h, m.y1); ++y)
            for (int x = std::max(0, m.x0); x < std::min(w, m.x1); ++x)
                if (m.bits[size_t(y - m.y0) * size_t(m.x1 - m.x0) + size_t(x - m.x0)]) {
                    Color& d = c[size_t(y) * w + x];
                    d = alpha >= 1.0f ? color : d + (color - d) * alpha;
                }
    }
};

Mask MaskFor(const Canvas& cv, Vec2 lo, Vec2 hi, float pad) {
    int x0 = std::max(0, int(std::floor(lo.x - pad)));
    int y0 = std::max(0, int(std::floor(lo.y - pad)));
    int x1 = std::min(cv.w, int(std::ceil(hi.x + pad)) + 1);
    int y1 = std::min(cv.h, int(std::ceil(hi.y + pad)) + 1);
    return Mask(x0, y0, x1, y1);
}

void Bounds(const std::vector<Vec2>& pts, Vec2& lo, Vec2& hi) {
    lo = Vec2(1e30f);
    hi = Vec2(-1e30f);
    for (Vec2 p : pts) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
}

void DrawStroke(Canvas& cv, const std::vector<Vec2>& pts_in, bool closed, const Style& s) {
    if (s.stroke_width <= 0.0f || pts_in.size() < 2) return;
    std::vector<Vec2> pts;
    for (Vec2 p : pts_in) pts.push_back(p * cv.k);
    if (closed) pts.push_back(pts.front());
    float w = std::max(1.0f, s.stroke_width * cv.k);
    Vec2 lo, hi;
    Bounds(pts, lo, hi);
    Mask m = MaskFor(cv, lo, hi, w);
    if (s.dashed) {
        for (auto [a, b] : Dashes(pts, 6.0f * cv.k, 4.0f * cv.k)) StrokeSegment(m, a, b, w);
    } else {
        for (size_t i = 0; i + 1 < pts.size(); ++i) {
            StrokeSegment(m, pts[i], pts[i + 1], w);
            if (w > 2.5f) FillDisc(m, pts[i + 1], 0.5f * w);  // round joins
        }
        if (w > 2.5f) FillDisc(m, pts[0], 0.5f * w);
    }
    cv.Blend(m, s.stroke, s.opacity);
}

void DrawFill(Canvas& cv, const std::vector<Vec2>& pts_in, const Style& s) {
    if (!s.filled || pts_in.size() < 3) return;
    std::vector<Vec2> pts;
    for (Vec2 p : pts_in) pts.push_back(p * cv.k);
    Vec2 lo, hi;
    Bounds(pts, lo, hi);
    Mask m = MaskFor(cv, lo, hi, 1.0f);
    FillPolygon(m, pts);
    cv.Blend(m, s.fill, s.opacity);
}

float FontScale(float size) { return size / 10.0f; }

void DrawText(Canvas& cv, const Primitive& p) {
    std::string text = ToAscii(p.text);
    if (text.empty()) return;
    float scale = FontScale(p.text_style.size);
    float width = TextWidth(p.text, p.text_style.size);
    Vec2 o = p.points[0];
    if (p.text_style.anchor == Anchor::Middle) o.x -= 0.5f * width;
    if (p.text_style.anchor == Anchor::End) o.x -= width;
    o.y -= 7.0f * scale;  // easy_font draws from the top of the capitals
    std::vector<char> buf(text.size() * 1024 + 64);
    std::vector<char> str(text.begin(), text.end());
    str.push_back('\0');
    int quads = stb_easy_font_print(0.0f, 0.0f, str.data(), nullptr, buf.data(), int(buf.size()));
    float k = scale * cv.k;
    Vec2 origin = o * cv.k;
    Mask m = MaskFor(cv, origin - Vec2(2.0f), origin + Vec2(width * cv.k + 4.0f, 14.0f * k), 2.0f);
    float bold = p.text_style.bold ? 0.45f * k : 0.0f;
    for (int q = 0; q < quads; ++q) {
        float v[16];  // the quad's four vertices: x, y, z and a packed colour, 16 bytes each
        std::memcpy(v, buf.data() + size_t(q) * 64, sizeof v);
        float qx0 = v[0], qy0 = v[1], qx1 = v[8], qy1 = v[9];  // vertices 0 and 2
        Vec2 a = origin + Vec2(qx0, qy0) * k, b = origin + Vec2(qx1, qy1) * k;
        FillPolygon(m, {a, Vec2(b.x + bold, a.y), Vec2(b.x + bold, b.y), Vec2(a.x, b.y)});
    }
    cv.Blend(m, p.text_style.color, 1.0f);
}

void DrawPicture(Canvas& cv, const Primitive& p) {
    const Image& img = *p.image;
    if (img.width <= 0 || img.height <= 0) return;
    int x0 = int(std::lround(p.points[0].x * cv.k)), y0 = int(std::lround(p.points[0].y * cv.k));
    int w = int(std::lround(p.width * cv.k)), h = int(std::lround(p.height * cv.k));
    for (int y = std::max(0, y0); y < std::min(cv.h, y0 + h); ++y) {
        int sy = std::min(img.height - 1, int((int64_t(y - y0) * img.height) / h));
        for (int x = std::max(0, x0); x < std::min(cv.w, x0 + w); ++x) {
            int sx = std::min(img.width - 1, int((int64_t(x - x0) * img.width) / w));
            Color c = glm::clamp(img.at(sx, sy), Color(0.0f), Color(1.0f));
            cv.c[size_t(y) * cv.w + x] = c;
        }
    }
}

}  // namespace

Style Stroke(Color c, float width, bool dashed) {
    Style s;
    s.stroke = c;
    s.stroke_width = width;
    s.dashed = dashed;
    return s;
}

Style Fill(Color c, float opacity) {
    Style s;
    s.fill = c;
    s.filled = true;
    s.stroke_width = 0.0f;
    s.opacity = opacity;
    return s;
}

Drawing::Drawing(int width, int height, Color background)
    : width_(width), height_(height), background_(background) {}

void Drawing::Line(Vec2 a, Vec2 b, const Style& style) { Polyline({a, b}, style); }

void Drawing::Polyline(std::vector<Vec2> points, const Style& style) {
    Primitive p;
    p.kind = Primitive::Kind::Polyline;
    p.points = std::move(points);
    p.style = style;
    p.style.filled = false;
    prims_.push_back(std::move(p));
}

void Drawing::Polygon(std::vector<Vec2> points, const Style& style) {
    Primitive p;
    p.kind = Primitive::Kind::Polygon;
    p.points = std::move(points);
    p.style = style;
    prims_.push_back(std::move(p));
}

void Drawing::Rect(Vec2 lo, Vec2 hi, const Style& style) {
    Polygon({lo, Vec2(hi.x, lo.y), hi, Vec2(lo.x, hi.y)}, style);
}

void Drawing::Circle(Vec2 centre, float radius, const Style& style) {
    Primitive p;
    p.kind = Primitive::Kind::Circle;
    p.points = {centre};
    p.radius = radius;
    p.style = style;
    prims_.push_back(std::move(p));
}

void Drawing::Arrow(Vec2 a, Vec2 b, const Style& style, float head) {
    Vec2 d = b - a;
    float len = std::sqrt(d.x * d.x + d.y * d.y);
    if (len < 1e-4f) return;
    Vec2 u = d / len, n(-u.y, u.x);
    float hl = std::min(head, 0.6f * len);
    Vec2 base = b - u * hl;
    Line(a, base + u * 0.5f, style);
    Style head_style = Fill(style.stroke, style.opacity);
    Polygon({b, base + n * (0.45f * hl), base - n * (0.45f * hl)}, head_style);
}

void Drawing::Text(Vec2 baseline, const std::string& text, const TextStyle& style) {
    Primitive p;
    p.kind = Primitive::Kind::Text;
    p.points = {baseline};
    p.text = text;
    p.text_style = style;
    prims_.push_back(std::move(p));
}

void Drawing::Picture(Vec2 top_left, float width, float height, std::shared_ptr<const Image> image) {
    Primitive p;
    p.kind = Primitive::Kind::Picture;
    p.points = {top_left};
    p.width = width;
    p.height = height;
    p.image = std::move(image);
    prims_.push_back(std::move(p));
}

std::string Base64(const std::string& bytes) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += kAlphabet[v & 63];
    }
    if (i + 1 == bytes.size()) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

std::string SvgColor(Color c) {
    auto q = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    char buf[16];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", q(c.x), q(c.y), q(c.z));
    return buf;
}

std::string XmlEscape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

float TextWidth(const std::string& text, float size) {
    std::string a = ToAscii(text);
    std::vector<char> str(a.begin(), a.end());
    str.push_back('\0');
    return float(stb_easy_font_width(str.data())) * FontScale(size);
}

namespace {

std::string StyleAttrs(const Style& s, bool allow_fill) {
    std::string out;
    if (allow_fill && s.filled) out += " fill=\"" + SvgColor(s.fill) + "\"";
    else out += " fill=\"none\"";
    if (s.stroke_width > 0.0f) {
        out += " stroke=\"" + SvgColor(s.stroke) + "\" stroke-width=\"" + F(s.stroke_width) + "\"";
        out += " stroke-linejoin=\"round\" stroke-linecap=\"butt\"";
        if (s.dashed) out += " stroke-dasharray=\"6 4\"";
    }
    if (s.opacity < 1.0f) out += " opacity=\"" + F(s.opacity) + "\"";
    return out;
}

std::string Points(const std::vector<Vec2>& pts) {
    std::string out;
    for (size_t i = 0; i < pts.size(); ++i) {
        if (i) out += ' ';
        out += F(pts[i].x);
        out += ',';
        out += F(pts[i].y);
    }
    return out;
}

}  // namespace

std::string ToSvg(const Drawing& d, const std::string& title) {
    std::string s;
    s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(d.width()) + "\" height=\"" +
         std::to_string(d.height()) + "\" viewBox=\"0 0 " + std::to_string(d.width()) + " " +
         std::to_string(d.height()) + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
    if (!title.empty()) s += "<title>" + XmlEscape(title) + "</title>\n";
    s += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(d.width()) + "\" height=\"" + std::to_string(d.height()) +
         "\" fill=\"" + SvgColor(d.background()) + "\"/>\n";
    for (const Primitive& p : d.primitives()) {
        switch (p.kind) {
            case Primitive::Kind::Polyline:
                if (p.points.size() == 2)
                    s += "<line x1=\"" + F(p.points[0].x) + "\" y1=\"" + F(p.points[0].y) + "\" x2=\"" +
                         F(p.points[1].x) + "\" y2=\"" + F(p.points[1].y) + "\"" + StyleAttrs(p.style, false) + "/>\n";
                else
                    s += "<polyline points=\"" + Points(p.points) + "\"" + StyleAttrs(p.style, false) + "/>\n";
                break;
            case Primitive::Kind::Polygon:
                s += "<polygon points=\"" + Points(p.points) + "\"" + StyleAttrs(p.style, true) + "/>\n";
                break;
            case Primitive::Kind::Circle:
                s += "<circle cx=\"" + F(p.points[0].x) + "\" cy=\"" + F(p.points[0].y) + "\" r=\"" + F(p.radius) +
                     "\"" + StyleAttrs(p.style, true) + "/>\n";
                break;
            case Primitive::Kind::Text: {
                const TextStyle& t = p.text_style;
                s += "<text x=\"" + F(p.points[0].x) + "\" y=\"" + F(p.points[0].y) + "\" font-size=\"" + F(t.size) +
                     "\" fill=\"" + SvgColor(t.color) + "\"";
                if (t.anchor == Anchor::Middle) s += " text-anchor=\"middle\"";
                if (t.anchor == Anchor::End) s += " text-anchor=\"end\"";
                if (t.bold) s += " font-weight=\"bold\"";
                if (t.mono) s += " font-family=\"DejaVu Sans Mono, Menlo, Consolas, monospace\"";
                s += '>';
                s += XmlEscape(p.text);
                s += "</text>\n";
                break;
            }
            case Primitive::Kind::Picture:
                s += "<image x=\"" + F(p.points[0].x) + "\" y=\"" + F(p.points[0].y) + "\" width=\"" + F(p.width) +
                     "\" height=\"" + F(p.height) +
                     "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" href=\"data:image/png;base64," +
                     Base64(EncodePng(*p.image)) + "\"/>\n";
                break;
        }
    }
    s += "</svg>\n";
    return s;
}

Image Rasterize(const Drawing& d, int scale) {
    if (scale < 1 || scale > kMaxPngScale) throw std::invalid_argument("Rasterize: scale out of range");
    const int W = d.width() * scale, H = d.height() * scale;
    Canvas cv(W * kSuper, H * kSuper, float(kSuper * scale), d.background());
    for (const Primitive& p : d.primitives()) {
        switch (p.kind) {
            case Primitive::Kind::Polyline: DrawStroke(cv, p.points, false, p.style); break;
            case Primitive::Kind::Polygon:
                DrawFill(cv, p.points, p.style);
                DrawStroke(cv, p.points, true, p.style);
                break;
            case Primitive::Kind::Circle: {
                std::vector<Vec2> pts;
                int n = std::clamp(int(p.radius * 2.0f * float(scale)), 16, 128);
                for (int i = 0; i < n; ++i) {
                    double a = 2.0 * M_PI * i / n;
                    pts.push_back(p.points[0] + Vec2(float(p.radius * std::cos(a)), float(p.radius * std::sin(a))));
                }
                DrawFill(cv, pts, p.style);
                DrawStroke(cv, pts, true, p.style);
                break;
            }
            case Primitive::Kind::Text: DrawText(cv, p); break;
            case Primitive::Kind::Picture: DrawPicture(cv, p); break;
        }
    }
    // Box filter down; a pixel whose samples are all equal keeps that exact value, so a render
    // drawn 1:1 reaches the PNG unchanged (at scale s, each of its pixels as s x s equal pixels).
    Image out(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const Color first = cv.c[size_t(y * kSuper) * cv.w + size_t(x * kSuper)];
            bool same = true;
            DVec3 sum(0.0);
            for (int j = 0; j < kSuper; ++j)
                for (int i = 0; i < kSuper; ++i) {
                    const Color& c = cv.c[size_t(y * kSuper + j) * cv.w + size_t(x * kSuper + i)];
                    same = same && c == first;
                    sum += DVec3(c);
                }
            out.at(x, y) = same ? first : Color(sum / double(kSuper * kSuper));
        }
    return out;
}

}  // namespace shadelab::lessons
