// The drawing model's two outputs: SVG text with fixed number formatting, and the PNG rasterizer.
#include <string>

#include <gtest/gtest.h>

#include "svg.h"

namespace shadelab::lessons {
namespace {

TEST(Svg, Base64KnownVectors) {
    // RFC 4648 section 10.
    EXPECT_EQ(Base64(""), "");
    EXPECT_EQ(Base64("f"), "Zg==");
    EXPECT_EQ(Base64("fo"), "Zm8=");
    EXPECT_EQ(Base64("foo"), "Zm9v");
    EXPECT_EQ(Base64("foob"), "Zm9vYg==");
    EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
}

TEST(Svg, FixedNumbersAndEscapedText) {
    Drawing d(100, 50);
    d.Line(Vec2(1.0f / 3.0f, 0.0f), Vec2(10.0f, 2.0f / 3.0f), Stroke(Color(1.0f, 0.0f, 0.0f), 1.5f));
    d.Text(Vec2(5.0f, 20.0f), "I4 < I5 & \"p\"");
    std::string s = ToSvg(d, "t");
    EXPECT_NE(s.find("x1=\"0.33\" y1=\"0\" x2=\"10\" y2=\"0.67\""), std::string::npos) << s;
    EXPECT_NE(s.find("stroke=\"#ff0000\" stroke-width=\"1.5\""), std::string::npos) << s;
    EXPECT_NE(s.find(">I4 &lt; I5 &amp; &quot;p&quot;</text>"), std::string::npos) << s;
    EXPECT_NE(s.find("<title>t</title>"), std::string::npos);
    EXPECT_EQ(s, ToSvg(d, "t"));  // no timestamps, no addresses
}

TEST(Svg, SvgColorRounds) {
    EXPECT_EQ(SvgColor(Color(0.0f, 0.5f, 1.0f)), "#0080ff");  // 0.5 * 255 = 127.5 -> 128
    EXPECT_EQ(SvgColor(Color(-1.0f, 2.0f, 0.2f)), "#00ff33");  // clamped; 0.2 * 255 = 51
}

TEST(Rasterize, FilledRectangleCoversWholePixels) {
    Drawing d(10, 10, Color(1.0f));
    d.Rect(Vec2(2.0f), Vec2(6.0f), Fill(Color(1.0f, 0.0f, 0.0f)));
    Image img = Rasterize(d);
    // Pixels 2..5 lie wholly inside [2, 6]: exactly red; outside exactly white.
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) {
            bool in = x >= 2 && x <= 5 && y >= 2 && y <= 5;
            EXPECT_EQ(img.at(x, y), in ? Color(1.0f, 0.0f, 0.0f) : Color(1.0f)) << x << "," << y;
        }
}

TEST(Rasterize, HalfCoveredPixelIsAveraged) {
    Drawing d(4, 1, Color(0.0f));
    d.Rect(Vec2(0.0f), Vec2(1.5f, 1.0f), Fill(Color(1.0f)));
    Image img = Rasterize(d);
    EXPECT_EQ(img.at(0, 0).x, 1.0f);
    // 3x3 samples per pixel at x = 1 + (0.5 + i)/3: samples at 1.17 and 1.5 (centre 1.5 not < 1.5)...
    // the edge at 1.5 covers the first column of samples (1.167) only -> 3 of 9 samples.
    EXPECT_NEAR(img.at(1, 0).x, 3.0 / 9.0, 1e-6);
    EXPECT_EQ(img.at(2, 0).x, 0.0f);
}

TEST(Rasterize, PictureDrawnOneToOneKeepsPixelValues) {
    auto src = std::make_shared<Image>(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) src->at(x, y) = Color(0.1f * float(x), 0.123f, 0.3f * float(y));
    Drawing d(3, 2);
    d.Picture(Vec2(0.0f), 3.0f, 2.0f, src);
    Image img = Rasterize(d);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) EXPECT_EQ(img.at(x, y), src->at(x, y)) << x << "," << y;
}

TEST(Rasterize, TextLeavesInk) {
    Drawing d(60, 20, Color(1.0f));
    d.Text(Vec2(2.0f, 15.0f), "I4 = 0.5");
    Image img = Rasterize(d);
    int dark = 0;
    for (const Color& c : img.pixels) dark += c.x < 0.5f;
    EXPECT_GT(dark, 20);
    EXPECT_NEAR(TextWidth("I4", 10.0f), 12.0f, 6.0f);  // two 6-unit glyph advances at scale 1
}

// `shadelab export --scale 2`: the same figure at twice the size, for slides. A render drawn 1:1
// becomes 2x2 blocks of its exact pixel values, a rectangle on whole pixels covers exactly the
// doubled pixels, a half-covered pixel becomes one covered and one uncovered pixel, and text
// leaves about four times the ink.
TEST(Rasterize, ScaledTwiceIsTheSameFigureAtTwiceTheSize) {
    auto src = std::make_shared<Image>(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) src->at(x, y) = Color(0.1f * float(x), 0.123f, 0.3f * float(y));
    Drawing d(40, 20, Color(1.0f));
    d.Picture(Vec2(0.0f), 3.0f, 2.0f, src);
    d.Rect(Vec2(4.0f, 0.0f), Vec2(6.5f, 2.0f), Fill(Color(1.0f, 0.0f, 0.0f)));
    const Image one = Rasterize(d), two = Rasterize(d, 2);
    ASSERT_EQ(two.width, 80);
    ASSERT_EQ(two.height, 40);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) EXPECT_EQ(two.at(x, y), src->at(x / 2, y / 2)) << x << "," << y;
    for (int y = 0; y < 4; ++y) {
        for (int x = 8; x < 13; ++x) EXPECT_EQ(two.at(x, y), Color(1.0f, 0.0f, 0.0f)) << x << "," << y;
        // Pixel 6 of the 1x figure is half red: at 2x its halves are pixels 12 (red, above) and 13
        // (white); at 1x it averages its 3 x 3 samples, one column of which (x = 6.17) is red.
        EXPECT_EQ(two.at(13, y), Color(1.0f)) << y;
        EXPECT_NEAR(one.at(6, y / 2).y, 2.0 / 3.0, 1e-6);
    }
    Drawing t(60, 20, Color(1.0f));
    t.Text(Vec2(2.0f, 15.0f), "I4 = 0.5");
    auto ink = [](const Image& img) {
        double sum = 0.0;
        for (const Color& c : img.pixels) sum += 1.0 - c.x;
        return sum;
    };
    const double ink1 = ink(Rasterize(t)), ink2 = ink(Rasterize(t, 2));
    EXPECT_GT(ink1, 10.0);
    EXPECT_NEAR(ink2 / ink1, 4.0, 0.4);
    EXPECT_THROW(Rasterize(t, 0), std::invalid_argument);
    EXPECT_THROW(Rasterize(t, kMaxPngScale + 1), std::invalid_argument);
}

}  // namespace
}  // namespace shadelab::lessons
