// Float RGB images, the framebuffer (colour + depth + which polygon covers each pixel), file
// input/output and error metrics. Pixel (x, y) has its centre at (x + 0.5, y + 0.5); y = 0 is
// the top row, as in the image files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/default_init.h"
#include "core/math.h"

namespace shadelab {

struct Image {
    int width = 0, height = 0;
    AlignedUninitVector<Color> pixels;  // row-major, top row first (128-byte aligned)

    Image() = default;
    Image(int w, int h, Color fill = Color(0.0f)) : width(w), height(h), pixels(size_t(w) * h, fill) {}
    // Every pixel unwritten: for a writer that writes every pixel itself (the rasterizer).
    static Image Uninitialized(int w, int h) {
        Image im;
        im.width = w;
        im.height = h;
        im.pixels.resize(size_t(w) * h);
        return im;
    }
    Color& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    const Color& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

// Refuses sizes that are not positive or whose pixel count is too large to render sensibly
// (over 64 megapixels), naming `what`.
void CheckImageSize(int width, int height, const std::string& what);

// PNG: values clamped to [0, 1], 8 bits, linear unless gamma != 1 (then v^(1/gamma)).
void WritePng(const Image& image, const std::string& path, float gamma = 1.0f);
std::string EncodePng(const Image& image, float gamma = 1.0f);  // PNG bytes
// 8-bit RGBA PNG straight from bytes (the viewer's screenshots).
void WritePngRgba8(const std::string& path, int width, int height, const uint8_t* rgba, bool flip_y);
// PFM: linear float RGB exactly as computed (little-endian, bottom row first as the format says).
void WritePfm(const Image& image, const std::string& path);
// Chooses PNG or PFM by extension; InputError for other extensions.
void WriteImage(const Image& image, const std::string& path, float gamma = 1.0f);
Image ReadPng(const std::string& path);  // 8-bit values / 255, no gamma undone
Image ReadPfm(const std::string& path);
Image ReadImage(const std::string& path);

// A per-pixel coverage mask: nonzero where the image has a surface.
using Mask = std::vector<uint8_t>;

struct ErrorStats {
    double rms = 0.0;       // over channels of pixels counted (both covered, or all if no masks)
    double max_abs = 0.0;   // largest channel difference
    double psnr = 0.0;      // 20 log10(1 / rms); infinity when rms = 0
    size_t pixels = 0;      // pixels compared
    size_t only_a = 0;      // covered in a and not in b
    size_t only_b = 0;      // covered in b and not in a
    int max_x = -1, max_y = -1;  // where max_abs occurs
};
// Compares a and b (same size). With masks, only pixels covered by both are compared, and the
// pixels covered by one only are counted. Without masks every pixel is compared.
ErrorStats CompareImages(const Image& a, const Image& b, const Mask* mask_a = nullptr,
                         const Mask* mask_b = nullptr);

// Heat map of max-channel |a - b|: black at 0 through red and yellow to white at `scale`.
Image ErrorHeatMap(const Image& a, const Image& b, float scale);

// Colour + depth + the polygon covering each pixel (-1: none). What the rasterizer writes.
struct Framebuffer {
    Image color;
    AlignedUninitVector<float> depth;      // window-space z in [0, 1]; 1 = far (cleared)
    AlignedUninitVector<int32_t> polygon;  // global polygon id of the visible surface, -1 = background

    Framebuffer() = default;
    Framebuffer(int w, int h, Color background);
    // Nothing written: the caller clears (the rasterizer clears each band on its own thread).
    static Framebuffer Uninitialized(int w, int h);
    // The same in `reuse`'s memory when it holds w x h pixels (otherwise fresh memory): a frame
    // rendered after another keeps the last one's 20 MB (at 1024 x 1024) in the cache, where a
    // fresh block elsewhere in the heap is not (docs/bench.md, "A frame's framebuffer").
    static Framebuffer Uninitialized(int w, int h, Framebuffer&& reuse);
    int width() const { return color.width; }
    int height() const { return color.height; }
    Mask CoverageMask() const;
};

}  // namespace shadelab
