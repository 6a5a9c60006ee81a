#include "app/view_image.h"

#include <algorithm>
#include <cmath>

namespace shadelab::app {

uint8_t ToByte(float v) {
    if (!(v > 0.0f)) return 0;  // also NaN
    return v >= 1.0f ? 255 : uint8_t(v * 255.0f + 0.5f);  // the PNG writer's rounding
}

std::optional<double> OperandNumber(const Event& e, std::initializer_list<const char*> names) {
    for (const char* n : names)
        if (const Operand* o = e.Find(n); o && o->value.dim == 1) return o->value[0];
    return std::nullopt;
}

namespace {
// Composes rows [y0, y1) into rgba (the whole image's buffer).
void ComposeRows(const AppState& s, std::vector<uint8_t>& rgba, int y0, int y1) {
    const Framebuffer& fb = *s.frame->framebuffer;
    const int W = fb.width();
    const Trace* trace = s.replay.trace();
    const bool dim = s.dim_unreplayed && trace && !s.replay.empty() && !s.replay.AtEnd();
    const int y_traced = trace ? trace->selection.scanline_min : -1;
    const int32_t cur_poly = s.replay.CurrentPolygon();
    const auto& row = s.replay.ReplayedRow();
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            Color c = fb.color.pixels[i];
            bool shown = true;
            if (dim) {
                if (y == y_traced) {
                    const Event* e = x < int(row.size()) ? row[size_t(x)] : nullptr;
                    shown = e != nullptr;
                    if (e && PixelWritten(*e))
                        if (auto pc = PixelColor(*e); pc && pc->x == pc->x) c = *pc;
                } else {
                    // Polygons are scanned in id order, each top to bottom.
                    const int32_t owner = fb.polygon[i];
                    shown = owner < 0 || owner < cur_poly || (owner == cur_poly && y < y_traced);
                }
            }
            if (!shown) c = 0.22f * c + Color(0.035f, 0.04f, 0.05f);
            uint8_t* p = &rgba[i * 4];
            p[0] = ToByte(c.x);
            p[1] = ToByte(c.y);
            p[2] = ToByte(c.z);
            p[3] = 255;
        }
    }
}
}  // namespace

ViewImageKey ViewKey(const AppState& s) {
    ViewImageKey k;
    k.framebuffer = s.frame ? s.frame->framebuffer.get() : nullptr;
    k.trace = s.replay.trace();
    k.polygon = s.replay.CurrentPolygon();
    k.dim = s.dim_unreplayed && k.trace && !s.replay.empty() && !s.replay.AtEnd();
    return k;
}

void ComposeViewImage(const AppState& s, std::vector<uint8_t>& rgba) {
    rgba.clear();
    if (!s.frame || !s.frame->framebuffer) return;
    const Framebuffer& fb = *s.frame->framebuffer;
    rgba.resize(size_t(fb.width()) * fb.height() * 4);
    ComposeRows(s, rgba, 0, fb.height());
}

int ComposeViewRow(const AppState& s, std::vector<uint8_t>& rgba) {
    const Trace* trace = s.replay.trace();
    if (!s.frame || !s.frame->framebuffer || !trace) return -1;
    const int y = trace->selection.scanline_min;
    if (y < 0 || y >= s.frame->framebuffer->height() ||
        rgba.size() != size_t(s.frame->framebuffer->width()) * s.frame->framebuffer->height() * 4)
        return -1;
    ComposeRows(s, rgba, y, y + 1);
    return y;
}

void ComposeHeatImage(const AppState& s, std::vector<uint8_t>& rgba, int& width, int& height) {
    rgba.clear();
    width = height = 0;
    auto ref = s.methods.find(Shading::Reference);
    if (!s.frame || !s.frame->framebuffer || ref == s.methods.end() || !ref->second.framebuffer) return;
    const Image& a = s.frame->framebuffer->color;
    const Image& b = ref->second.framebuffer->color;
    if (a.width != b.width || a.height != b.height) return;
    const Image heat = ErrorHeatMap(a, b, s.heat_scale);
    width = heat.width;
    height = heat.height;
    rgba.resize(size_t(width) * height * 4);
    for (size_t i = 0; i < heat.pixels.size(); ++i) {
        rgba[i * 4 + 0] = ToByte(heat.pixels[i].x);
        rgba[i * 4 + 1] = ToByte(heat.pixels[i].y);
        rgba[i * 4 + 2] = ToByte(heat.pixels[i].z);
        rgba[i * 4 + 3] = 255;
    }
}

}  // namespace shadelab::app
