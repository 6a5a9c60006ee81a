// Error view: the heat map of |current method - exact reference| and, for the current scene,
// each method's render time against its error (RMS over covered pixels).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/panels.h"

namespace shadelab::app {

void DrawErrorView(AppState& s) {
    auto ref = s.methods.find(Shading::Reference);
    if (ref == s.methods.end() || !ref->second.framebuffer || !s.frame || !s.frame->framebuffer) {
        ImGui::TextDisabled("The exact reference render is on its way (rendered after every method at the pick).");
        return;
    }
    const Framebuffer& ref_fb = *ref->second.framebuffer;
    const Framebuffer& cur_fb = *s.frame->framebuffer;
    const Mask ma = cur_fb.CoverageMask(), mb = ref_fb.CoverageMask();
    const ErrorStats st = CompareImages(cur_fb.color, ref_fb.color, &ma, &mb);
    ImGui::Text("%s against the exact reference", std::string(ShadingName(s.options.shading)).c_str());
    ImGui::PushFont(UiFonts().mono);
    ImGui::Text("RMS %.5f  max %.4f at (%d, %d)  PSNR %.1f dB", st.rms, st.max_abs, st.max_x, st.max_y, st.psnr);
    ImGui::Text("covered by one only: %zu here, %zu in the reference", st.only_a, st.only_b);
    ImGui::PopFont();
    if (ImGui::Checkbox("show the heat map in the raster view", &s.view_error)) s.image_dirty = true;
    ImGui::SetNextItemWidth(Px(200));
    if (ImGui::SliderFloat("white at", &s.heat_scale, 0.005f, 0.5f, "%.3f", ImGuiSliderFlags_Logarithmic))
        s.heat_dirty = true;
    // Thumbnail of the heat map
    if (s.heat_tex.id) {
        const float w = std::min(ImGui::GetContentRegionAvail().x * 0.45f, Px(120.0f));
        const float h = w * float(s.heat_tex.height) / float(std::max(1, s.heat_tex.width));
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(s.heat_tex.id)), ImVec2(w, h));
        ImGui::SameLine();
        ImGui::TextDisabled("black: 0\nred, yellow\nwhite: %.3f", s.heat_scale);
    }

    // Time against error for every method rendered at this scene
    SectionTitle("Time against error (this scene, this size)");
    struct Point {
        Shading m;
        double ms, rms;
    };
    std::vector<Point> pts;
    for (const auto& [m, r] : s.methods) {
        if (m == Shading::Reference || !r.framebuffer || r.framebuffer->width() != ref_fb.width()) continue;
        const Mask mm = r.framebuffer->CoverageMask();
        const ErrorStats e = CompareImages(r.framebuffer->color, ref_fb.color, &mm, &mb);
        pts.push_back({m, std::max(r.stats.ms, 0.01), std::max(e.rms, 1e-6)});
    }
    if (pts.empty()) return;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size(ImGui::GetContentRegionAvail().x, Px(170.0f));
    ImGui::Dummy(size);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(60, 66, 78, 255));
    double t0 = 1e30, t1 = 0, e0 = 1e30, e1 = 0;
    for (const Point& p : pts) {
        t0 = std::min(t0, p.ms); t1 = std::max(t1, p.ms);
        e0 = std::min(e0, p.rms); e1 = std::max(e1, p.rms);
    }
    const double lt0 = std::log10(t0) - 0.3, lt1 = std::log10(t1) + 0.3;
    const double le0 = std::log10(e0) - 0.3, le1 = std::log10(e1) + 0.3;
    const float L = Px(46), B = Px(22), T = Px(8), R = Px(10);
    auto px = [&](double ms) { return float(p0.x + L + (std::log10(ms) - lt0) / (lt1 - lt0) * (size.x - L - R)); };
    auto py = [&](double e) { return float(p0.y + T + (1.0 - (std::log10(e) - le0) / (le1 - le0)) * (size.y - T - B)); };
    dl->AddLine(ImVec2(p0.x + L, p0.y + T), ImVec2(p0.x + L, p0.y + size.y - B), IM_COL32(120, 120, 120, 255));
    dl->AddLine(ImVec2(p0.x + L, p0.y + size.y - B), ImVec2(p0.x + size.x - R, p0.y + size.y - B), IM_COL32(120, 120, 120, 255));
    dl->AddText(ImVec2(p0.x + size.x - ImGui::CalcTextSize("render ms (log)").x - R, p0.y + size.y - ImGui::GetTextLineHeight()), IM_COL32(160, 160, 160, 255), "render ms (log)");
    dl->AddText(ImVec2(p0.x + 4, p0.y + T), IM_COL32(160, 160, 160, 255), "RMS");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2g", std::pow(10.0, le1 - 0.3));
    dl->AddText(ImVec2(p0.x + 4, py(std::pow(10.0, le1 - 0.3)) - 0.5f * ImGui::GetTextLineHeight()), IM_COL32(140, 140, 140, 255), buf);
    std::snprintf(buf, sizeof buf, "%.2g", std::pow(10.0, le0 + 0.3));
    dl->AddText(ImVec2(p0.x + 4, py(std::pow(10.0, le0 + 0.3)) - 0.5f * ImGui::GetTextLineHeight()), IM_COL32(140, 140, 140, 255), buf);
    for (const Point& p : pts) {
        const ImVec2 c(px(p.ms), py(p.rms));
        const bool cur = p.m == s.options.shading;
        dl->AddCircleFilled(c, cur ? Px(6.0f) : Px(4.5f), cur ? IM_COL32(255, 210, 60, 255) : IM_COL32(90, 200, 255, 255));
        std::snprintf(buf, sizeof buf, "%s %.1f ms", std::string(ShadingName(p.m)).c_str(), p.ms);
        dl->AddText(ImVec2(c.x + Px(8), c.y - 0.5f * ImGui::GetTextLineHeight()), IM_COL32(220, 220, 220, 255), buf);
    }
}

}  // namespace shadelab::app
