// Raster view: the software framebuffer as a texture, zoom (wheel) and pan (drag) down to single
// pixels with a pixel grid at high zoom, the polygon edges, the current scanline with its edge
// intersections (the lecture's points 4 and 5) and the current pixel p. Click picks a pixel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "app/actions.h"
#include "app/panels.h"
#include "app/view_image.h"

namespace shadelab::app {

namespace {

constexpr float kMinZoom = 0.25f, kMaxZoom = 96.0f;

struct Mapping {
    ImVec2 origin;  // screen position of image coordinate (0, 0)
    float zoom;
    ImVec2 operator()(float x, float y) const { return ImVec2(origin.x + x * zoom, origin.y + y * zoom); }
};

// The intersections of the traced scanline with the current polygon's edges, named as in the
// lecture ("4", "5"): from the edge steps replayed so far, else from the current span.
std::vector<std::pair<double, std::string>> SpanEnds(const AppState& s) {
    std::vector<std::pair<double, std::string>> pts;
    const int32_t poly = s.replay.CurrentPolygon();
    for (const ActiveEdge& a : s.replay.ActiveEdges()) {
        if (a.polygon != poly || !a.x_step || a.x_step->result.dim != 1) continue;
        const std::string& l = a.x_step->label;
        pts.emplace_back(a.x_step->result[0], l.size() > 1 ? l.substr(1) : l);
    }
    if (pts.empty())
        if (const Event* span = s.replay.CurrentSpan()) {
            if (auto x4 = OperandNumber(*span, {"x4"})) pts.emplace_back(*x4, "4");
            if (auto x5 = OperandNumber(*span, {"x5"})) pts.emplace_back(*x5, "5");
        }
    return pts;
}

}  // namespace

void DrawRasterView(AppState& s, const PanelRect& r) {
    char title[160];
    std::snprintf(title, sizeof title, "Raster view: %s %dx%d###raster",
                  std::string(ShadingName(s.options.shading)).c_str(), s.options.width, s.options.height);
    if (!BeginPanel(title, r, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
        ImGui::End();
        return;
    }
    // Overlay toggles
    ImGui::Checkbox("grid", &s.show_grid);
    ImGui::SameLine();
    ImGui::Checkbox("edges", &s.show_edges);
    ImGui::SameLine();
    ImGui::Checkbox("wireframe", &s.show_wireframe);
    ImGui::SameLine();
    if (ImGui::Checkbox("dim unreplayed", &s.dim_unreplayed)) s.image_dirty = true;
    ImGui::SameLine();
    ImGui::Checkbox("error", &s.view_error);
    ImGui::SameLine();
    ImGui::TextDisabled("zoom %.3gx", s.zoom);
    ImGui::SameLine();
    if (ImGui::SmallButton("fit")) s.fit_pending = true;

    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImVec2 size = ImGui::GetContentRegionAvail();
    size.x = std::max(size.x, 16.0f);
    size.y = std::max(size.y, 16.0f);
    ImGui::InvisibleButton("canvas", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                               ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    const int W = s.options.width, H = s.options.height;
    ImGuiIO& io = ImGui::GetIO();

    // Fit: the largest zoom that shows the whole image (whole pixels when >= 1). Again when the
    // panel changed size and the view is still the last fit's.
    const bool still_fitted = s.zoom == s.fit_zoom && s.pan_x == s.fit_pan_x && s.pan_y == s.fit_pan_y;
    if (still_fitted && (size.x != s.fit_w || size.y != s.fit_h)) s.fit_pending = true;
    if (s.fit_pending && W > 0 && H > 0) {
        float z = std::min(size.x / W, size.y / H);
        if (z >= 1.0f) z = std::floor(z);
        s.zoom = std::clamp(z, kMinZoom, kMaxZoom);
        s.pan_x = std::floor((size.x - W * s.zoom) * 0.5f);
        s.pan_y = std::floor((size.y - H * s.zoom) * 0.5f);
        s.fit_pending = false;
        s.fit_w = size.x;
        s.fit_h = size.y;
        s.fit_zoom = s.zoom;
        s.fit_pan_x = s.pan_x;
        s.fit_pan_y = s.pan_y;
    }
    if (std::isnan(s.pan_x) || std::isnan(s.pan_y)) {  // centre on the picked pixel
        const float cx = s.pick_x >= 0 ? s.pick_x + 0.5f : W * 0.5f;
        const float cy = s.pick_y >= 0 ? s.pick_y + 0.5f : H * 0.5f;
        s.pan_x = std::floor(size.x * 0.5f - cx * s.zoom);
        s.pan_y = std::floor(size.y * 0.5f - cy * s.zoom);
    }

    // Interaction: wheel zooms about the mouse; right/middle drag (or left drag) pans; click picks.
    const ImVec2 m = io.MousePos;
    if (hovered && io.MouseWheel != 0.0f) {
        const float ix = (m.x - p0.x - s.pan_x) / s.zoom, iy = (m.y - p0.y - s.pan_y) / s.zoom;
        const float z = std::clamp(s.zoom * std::pow(1.25f, io.MouseWheel), kMinZoom, kMaxZoom);
        s.zoom = z;
        s.pan_x = m.x - p0.x - ix * z;
        s.pan_y = m.y - p0.y - iy * z;
    }
    if (ImGui::IsItemActive()) {
        for (int b : {0, 1, 2}) {
            if (ImGui::IsMouseDragging(b, b == 0 ? 4.0f : 1.0f)) {
                s.pan_x += io.MouseDelta.x;
                s.pan_y += io.MouseDelta.y;
                break;
            }
        }
    }
    const Mapping map{ImVec2(p0.x + s.pan_x, p0.y + s.pan_y), s.zoom};
    int hover_x = -1, hover_y = -1;
    if (hovered) {
        hover_x = int(std::floor((m.x - map.origin.x) / s.zoom));
        hover_y = int(std::floor((m.y - map.origin.y) / s.zoom));
        if (hover_x < 0 || hover_y < 0 || hover_x >= W || hover_y >= H) hover_x = hover_y = -1;
    }
    if (hovered && ImGui::IsMouseReleased(0) && hover_x >= 0) {
        const ImVec2 drag = ImGui::GetMouseDragDelta(0, 0.0f);
        if (std::fabs(drag.x) < 4.0f && std::fabs(drag.y) < 4.0f) Pick(s, hover_x, hover_y);
    }

    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), true);
    const ImVec2 i0 = map(0, 0), i1 = map(float(W), float(H));
    const Texture& tex = (s.view_error && s.heat_tex.id) ? s.heat_tex : s.image_tex;
    if (tex.id) {
        dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex.id)), i0, i1);
    } else {
        const char* msg = s.render_error.empty() ? "rendering..." : "render failed (see the status bar)";
        dl->AddText(ImVec2(p0.x + 12, p0.y + 12), IM_COL32(200, 200, 200, 255), msg);
    }
    dl->AddRect(ImVec2(i0.x - 1, i0.y - 1), ImVec2(i1.x + 1, i1.y + 1), IM_COL32(70, 76, 88, 255));

    // Visible pixel range
    const int vx0 = std::max(0, int(std::floor((p0.x - map.origin.x) / s.zoom)));
    const int vy0 = std::max(0, int(std::floor((p0.y - map.origin.y) / s.zoom)));
    const int vx1 = std::min(W, int(std::ceil((p0.x + size.x - map.origin.x) / s.zoom)));
    const int vy1 = std::min(H, int(std::ceil((p0.y + size.y - map.origin.y) / s.zoom)));

    // Pixel grid at high zoom
    if (s.show_grid && s.zoom >= 6.0f) {
        const ImU32 gc = IM_COL32(255, 255, 255, s.zoom >= 16.0f ? 46 : 26);
        for (int x = vx0; x <= vx1; ++x) dl->AddLine(map(float(x), float(vy0)), map(float(x), float(vy1)), gc);
        for (int y = vy0; y <= vy1; ++y) dl->AddLine(map(float(vx0), float(y)), map(float(vx1), float(y)), gc);
    }

    // The geometry overlays (wireframe, the traced polygons, the current edge) are clipped to the
    // image: a polygon partly off screen has vertices outside it, and its outline drawn into the
    // panel's margin showed edges the rasterizer never scanned.
    dl->PushClipRect(ImVec2(std::floor(i0.x), std::floor(i0.y)), ImVec2(std::ceil(i1.x), std::ceil(i1.y)), true);
    // Wireframe of every polygon (projected by the app with the renderer's camera)
    if (s.show_wireframe) {
        const ImU32 wc = IM_COL32(120, 170, 255, 70);
        for (const auto& poly : s.wire) {
            for (size_t k = 0; k < poly.size(); ++k) {
                const Vec2& a = poly[k];
                const Vec2& b = poly[(k + 1) % poly.size()];
                dl->AddLine(map(a.x, a.y), map(b.x, b.y), wc);
            }
        }
    }

    const Trace* trace = s.replay.trace();
    const int32_t cur_poly = s.replay.CurrentPolygon();
    // The polygons the traced scanline crosses, the current one highlighted
    if (s.show_edges && trace) {
        for (const TracePolygon& tp : trace->polygons) {
            const bool cur = tp.id == cur_poly;
            const ImU32 c = cur ? IM_COL32(255, 210, 60, 255) : IM_COL32(190, 200, 220, 90);
            const size_t n = tp.screen.size();
            for (size_t k = 0; k < n; ++k) {
                const Vec3& a = tp.screen[k];
                const Vec3& b = tp.screen[(k + 1) % n];
                dl->AddLine(map(a.x, a.y), map(b.x, b.y), c, cur ? Px(2.0f) : Px(1.0f));
            }
            if (cur)
                for (size_t k = 0; k < n; ++k) dl->AddCircleFilled(map(tp.screen[k].x, tp.screen[k].y), Px(3.5f), c);
        }
    }

    // The edge the current event works on, its end points named 1 and 2 as in its equation
    std::vector<std::pair<ImVec2, const char*>> end_names;
    if (const Event* e = s.replay.current(); s.show_edges && e && e->edge >= 0) {
        for (const ActiveEdge& a : s.replay.ActiveEdges()) {
            if (!a.current) continue;
            const Event* geo = a.setup ? a.setup : a.x_step;
            if (!geo) break;
            auto x1 = OperandNumber(*geo, {"x1"}), y1 = OperandNumber(*geo, {"y1"});
            auto x2 = OperandNumber(*geo, {"x2"}), y2 = OperandNumber(*geo, {"y2"});
            if (!(x1 && y1 && x2 && y2)) break;
            const ImVec2 v1 = map(float(*x1), float(*y1)), v2 = map(float(*x2), float(*y2));
            dl->AddLine(v1, v2, IM_COL32(255, 140, 60, 255), Px(3.0f));
            for (const auto& [v, name] : {std::pair{v1, "1"}, std::pair{v2, "2"}}) {
                dl->AddCircleFilled(v, Px(5.0f), IM_COL32(255, 140, 60, 255));
                // (The name beside an end point inside the image, drawn past the image's clip.)
                if (v.x >= i0.x && v.x <= i1.x && v.y >= i0.y && v.y <= i1.y) end_names.push_back({v, name});
            }
            break;
        }
    }

    dl->PopClipRect();
    for (const auto& [v, name] : end_names) {  // above the end point, or below it at the view's top
        const float above = v.y - Px(20), y = above >= p0.y ? above : v.y + Px(4);
        dl->AddText(UiFonts().big, UiFonts().big->FontSize, ImVec2(v.x + Px(7), y), IM_COL32(255, 180, 110, 255), name);
    }

    // Current scanline (through the pixel centres) and points 4, 5
    if (trace && !s.replay.empty()) {
        const float yc = float(s.scanline) + 0.5f;
        dl->AddLine(ImVec2(p0.x, map(0, yc).y), ImVec2(p0.x + size.x, map(0, yc).y), IM_COL32(80, 220, 255, 150), Px(1.0f));
        char lbl[48];
        std::snprintf(lbl, sizeof lbl, "scanline y = %d", s.scanline);
        // At the panel's left end, or its right end when the current pixel (and its "p") or a
        // span end is under the label there.
        const float label_w = ImGui::CalcTextSize(lbl).x;
        float label_x = p0.x + 6;
        auto under_label = [&](float x) { return x > label_x - Px(12) && x < label_x + label_w + Px(24); };
        bool covered = false;
        if (const Event* e = s.replay.current(); e && e->x >= 0) covered = under_label(map(float(e->x), yc).x);
        for (const auto& [x, name] : SpanEnds(s)) covered = covered || under_label(map(float(x), yc).x);
        if (covered) label_x = p0.x + size.x - label_w - 6;
        dl->AddText(ImVec2(label_x, map(0, yc).y - Px(17)), IM_COL32(120, 230, 255, 255), lbl);
        auto point = [&](double x, const char* name) {
            const ImVec2 c = map(float(x), yc);
            dl->AddCircleFilled(c, Px(5.0f), IM_COL32(80, 220, 255, 255));
            dl->AddCircle(c, Px(5.0f), IM_COL32(0, 0, 0, 255));
            dl->AddText(UiFonts().big, UiFonts().big->FontSize, ImVec2(c.x - Px(5), c.y + Px(6)),
                        IM_COL32(120, 230, 255, 255), name);
        };
        for (const auto& [x, name] : SpanEnds(s)) point(x, name.c_str());
    }
    // Current pixel p (the event under the cursor) and the picked pixel
    auto mark = [&](int x, int y, ImU32 c, const char* name, float thick) {
        const ImVec2 a = map(float(x), float(y)), b = map(float(x + 1), float(y + 1));
        const float pad = s.zoom < 6.0f ? Px(3.0f) : 0.0f;
        dl->AddRect(ImVec2(a.x - pad, a.y - pad), ImVec2(b.x + pad, b.y + pad), c, 0.0f, 0, thick);
        if (name) dl->AddText(ImVec2(b.x + pad + Px(2), a.y - pad - Px(16)), c, name);
    };
    if (s.pick_x >= 0) mark(s.pick_x, s.pick_y, IM_COL32(255, 80, 200, 255), nullptr, Px(1.5f));
    if (const Event* e = s.replay.current(); e && e->x >= 0 && e->y >= 0)
        mark(e->x, e->y, IM_COL32(255, 255, 255, 255), "p", Px(2.0f));
    dl->PopClipRect();

    // Hover read-out
    if (hover_x >= 0 && s.frame && s.frame->framebuffer) {
        const Framebuffer& fb = *s.frame->framebuffer;
        const Color c = fb.color.at(hover_x, hover_y);
        ImGui::BeginTooltip();
        ImGui::Text("pixel (%d, %d)  centre (%.1f, %.1f)", hover_x, hover_y, hover_x + 0.5, hover_y + 0.5);
        ImGui::Text("colour %s", FormatColor(c).c_str());
        ImGui::Text("polygon %d   depth %.5f", fb.polygon[size_t(hover_y) * fb.width() + hover_x],
                    fb.depth[size_t(hover_y) * fb.width() + hover_x]);
        ImGui::TextDisabled("click: pick   wheel: zoom   drag: pan");
        ImGui::EndTooltip();
    }
    ImGui::End();
}

}  // namespace shadelab::app
