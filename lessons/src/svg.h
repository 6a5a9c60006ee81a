// Figures as drawings: one list of primitives (lines, polygons, circles, text, embedded
// images) written two ways, as a true-vector SVG with text labels and as a PNG rasterized here
// (3x3 supersampled, text in stb_easy_font's stroke font), so both files show the same figure.
// Output is deterministic: coordinates are printed with fixed decimals, no timestamps, no ids
// that depend on memory addresses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "image/image.h"

namespace shadelab::lessons {

struct Style {
    Color stroke{0.0f};
    float stroke_width = 1.0f;  // 0: no stroke
    Color fill{0.0f};
    bool filled = false;
    float opacity = 1.0f;       // of stroke and fill
    bool dashed = false;
};
Style Stroke(Color c, float width = 1.0f, bool dashed = false);
Style Fill(Color c, float opacity = 1.0f);

enum class Anchor { Start, Middle, End };

struct TextStyle {
    float size = 12.0f;  // font size in pixels (cap height about 0.7 of it)
    Color color{0.0f};
    Anchor anchor = Anchor::Start;
    bool bold = false;
    bool mono = false;   // monospace in the SVG (tables)
};

struct Primitive {
    enum class Kind { Polyline, Polygon, Circle, Text, Picture } kind = Kind::Polyline;
    std::vector<Vec2> points;  // polyline / polygon corners; circle centre; text baseline origin; picture top-left
    float radius = 0.0f;
    Style style;
    std::string text;
    TextStyle text_style;
    std::shared_ptr<const Image> image;  // picture
    float width = 0.0f, height = 0.0f;   // picture size in figure pixels
};

class Drawing {
public:
    Drawing(int width, int height, Color background = Color(1.0f));

    int width() const { return width_; }
    int height() const { return height_; }
    Color background() const { return background_; }
    const std::vector<Primitive>& primitives() const { return prims_; }

    void Line(Vec2 a, Vec2 b, const Style& style);
    void Polyline(std::vector<Vec2> points, const Style& style);
    void Polygon(std::vector<Vec2> points, const Style& style);
    void Rect(Vec2 min, Vec2 max, const Style& style);
    void Circle(Vec2 centre, float radius, const Style& style);
    // A line with a filled arrow head at b.
    void Arrow(Vec2 a, Vec2 b, const Style& style, float head = 8.0f);
    void Text(Vec2 baseline, const std::string& text, const TextStyle& style = {});
    // An image scaled into the rectangle at `top_left` (nearest neighbour: pixels stay pixels).
    void Picture(Vec2 top_left, float width, float height, std::shared_ptr<const Image> image);

private:
    int width_, height_;
    Color background_;
    std::vector<Primitive> prims_;
};

// The SVG document (UTF-8). `title` goes into <title> (may be empty). Pictures are embedded as
// base64 PNG data URIs.
std::string ToSvg(const Drawing& drawing, const std::string& title = "");
// The drawing rasterized at `scale` times its own size (1 to kMaxPngScale: 2 for slides on a
// high-resolution projector); everything, text and line widths included, scaled alike.
inline constexpr int kMaxPngScale = 4;
Image Rasterize(const Drawing& drawing, int scale = 1);

// Helpers shared by the figure code.
std::string Base64(const std::string& bytes);
std::string SvgColor(Color c);        // "#rrggbb"
std::string XmlEscape(const std::string& text);
// Width in pixels of `text` at `size`, as the PNG font draws it (the SVG's is close to it).
float TextWidth(const std::string& text, float size);

}  // namespace shadelab::lessons
