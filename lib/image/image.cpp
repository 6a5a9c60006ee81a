#include "image/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace shadelab {

namespace {
std::string Lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}
bool EndsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && Lower(s.substr(s.size() - suffix.size())) == suffix;
}
void AppendToString(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
}
uint8_t ToByte(float v, float inv_gamma) {
    if (!(v > 0.0f)) return 0;  // also NaN -> 0
    if (v >= 1.0f) return 255;
    if (inv_gamma != 1.0f) v = std::pow(v, inv_gamma);
    return static_cast<uint8_t>(std::lround(v * 255.0f));
}
}  // namespace

void CheckImageSize(int width, int height, const std::string& what) {
    if (width <= 0 || height <= 0)
        throw InputError(what, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                   " is not positive");
    if (int64_t(width) * height > 64ll * 1024 * 1024 || width > 16384 || height > 16384)
        throw InputError(what, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                   " is too large (at most 16384 on a side and 64 megapixels)");
}

std::string EncodePng(const Image& image, float gamma) {
    std::vector<uint8_t> bytes(size_t(image.width) * image.height * 3);
    float inv_gamma = gamma > 0.0f ? 1.0f / gamma : 1.0f;
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) bytes[3 * i + c] = ToByte(image.pixels[i][c], inv_gamma);
    std::string out;
    if (!stbi_write_png_to_func(AppendToString, &out, image.width, image.height, 3, bytes.data(),
                                image.width * 3))
        throw std::runtime_error("PNG encoding failed");
    return out;
}

void WritePng(const Image& image, const std::string& path, float gamma) {
    WriteFileAtomically(path, EncodePng(image, gamma));
}

void WritePngRgba8(const std::string& path, int width, int height, const uint8_t* rgba, bool flip_y) {
    std::vector<uint8_t> rows(size_t(width) * height * 4);
    for (int y = 0; y < height; ++y) {
        int src = flip_y ? height - 1 - y : y;
        std::memcpy(&rows[size_t(y) * width * 4], rgba + size_t(src) * width * 4, size_t(width) * 4);
    }
    std::string out;
    if (!stbi_write_png_to_func(AppendToString, &out, width, height, 4, rows.data(), width * 4))
        throw std::runtime_error("PNG encoding failed");
    WriteFileAtomically(path, out);
}

void WritePfm(const Image& image, const std::string& path) {
    WriteFileAtomically(path, [&](std::ostream& out) {
        out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";  // -1: little-endian
        std::vector<float> row(size_t(image.width) * 3);
        for (int y = image.height - 1; y >= 0; --y) {  // PFM stores the bottom row first
            for (int x = 0; x < image.width; ++x)
                for (int c = 0; c < 3; ++c) row[3 * x + c] = image.at(x, y)[c];
            out.write(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(float));
        }
    });
}

void WriteImage(const Image& image, const std::string& path, float gamma) {
    if (EndsWith(path, ".png")) return WritePng(image, path, gamma);
    if (EndsWith(path, ".pfm")) return WritePfm(image, path);
    throw InputError(path, "unknown image format (use .png or .pfm)");
}

Image ReadPng(const std::string& path) {
    std::string bytes = ReadWholeFile(path);
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                                int(bytes.size()), &w, &h, &n, 3);
    if (!data) throw InputError(path, std::string("not a readable PNG: ") + stbi_failure_reason());
    Image img(w, h);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = Color(data[3 * i], data[3 * i + 1], data[3 * i + 2]) / 255.0f;
    stbi_image_free(data);
    return img;
}

Image ReadPfm(const std::string& path) {
    std::string bytes = ReadWholeFile(path);
    std::istringstream in(bytes);
    std::string magic;
    long w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    if (!in || magic != "PF") throw InputError(path, "not a colour PFM file (header must start PF)");
    if (w <= 0 || h <= 0 || w > 16384 || h > 16384) throw InputError(path, "PFM size out of range");
    in.get();  // the single whitespace after the scale
    size_t need = size_t(w) * h * 3 * sizeof(float);
    size_t offset = size_t(in.tellg());
    if (bytes.size() < offset + need) throw InputError(path, "PFM data truncated");
    bool little = scale < 0;
    Image img{int(w), int(h)};
    const char* p = bytes.data() + offset;
    for (long y = h - 1; y >= 0; --y)
        for (long x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                uint32_t u;
                std::memcpy(&u, p, 4);
                p += 4;
                if (!little) u = __builtin_bswap32(u);
                float f;
                std::memcpy(&f, &u, 4);
                img.at(int(x), int(y))[c] = f;
            }
    return img;
}

Image ReadImage(const std::string& path) {
    if (EndsWith(path, ".png")) return ReadPng(path);
    if (EndsWith(path, ".pfm")) return ReadPfm(path);
    throw InputError(path, "unknown image format (use .png or .pfm)");
}

ErrorStats CompareImages(const Image& a, const Image& b, const Mask* mask_a, const Mask* mask_b) {
    if (a.width != b.width || a.height != b.height)
        throw std::invalid_argument("CompareImages: sizes differ");
    ErrorStats s;
    double sum_sq = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        bool ca = !mask_a || (*mask_a)[i];
        bool cb = !mask_b || (*mask_b)[i];
        if (ca != cb) {
            (ca ? s.only_a : s.only_b)++;
            continue;
        }
        if (!ca) continue;
        ++s.pixels;
        for (int c = 0; c < 3; ++c) {
            double d = double(a.pixels[i][c]) - double(b.pixels[i][c]);
            sum_sq += d * d;
            if (std::fabs(d) > s.max_abs || std::isnan(d)) {
                s.max_abs = std::isnan(d) ? std::numeric_limits<double>::infinity() : std::fabs(d);
                s.max_x = int(i % a.width);
                s.max_y = int(i / a.width);
            }
        }
    }
    s.rms = s.pixels ? std::sqrt(sum_sq / (3.0 * s.pixels)) : 0.0;
    s.psnr = s.rms > 0 ? 20.0 * std::log10(1.0 / s.rms) : std::numeric_limits<double>::infinity();
    return s;
}

Image ErrorHeatMap(const Image& a, const Image& b, float scale) {
    Image out(a.width, a.height);
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        Color d = glm::abs(a.pixels[i] - b.pixels[i]);
        float t = std::clamp(std::max({d.r, d.g, d.b}) / (scale > 0 ? scale : 1.0f), 0.0f, 1.0f);
        // black -> red -> yellow -> white
        out.pixels[i] = Color(std::min(1.0f, 3 * t), std::clamp(3 * t - 1, 0.0f, 1.0f),
                              std::clamp(3 * t - 2, 0.0f, 1.0f));
    }
    return out;
}

Framebuffer::Framebuffer(int w, int h, Color background)
    : color(w, h, background), depth(size_t(w) * h, 1.0f), polygon(size_t(w) * h, -1) {}

Framebuffer Framebuffer::Uninitialized(int w, int h) {
    Framebuffer fb;
    fb.color = Image::Uninitialized(w, h);
    fb.depth.resize(size_t(w) * h);
    fb.polygon.resize(size_t(w) * h);
    return fb;
}

Framebuffer Framebuffer::Uninitialized(int w, int h, Framebuffer&& reuse) {
    const size_t n = size_t(w) * size_t(h);
    if (reuse.color.pixels.size() != n || reuse.depth.size() != n || reuse.polygon.size() != n)
        return Uninitialized(w, h);  // (resizing would copy the old pixels)
    Framebuffer fb = std::move(reuse);
    fb.color.width = w;
    fb.color.height = h;
    return fb;
}

Mask Framebuffer::CoverageMask() const {
    Mask m(polygon.size());
    for (size_t i = 0; i < polygon.size(); ++i) m[i] = polygon[i] >= 0;
    return m;
}

}  // namespace shadelab
