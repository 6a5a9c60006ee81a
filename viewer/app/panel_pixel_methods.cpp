// One pixel, every method: the picked pixel's value under flat, Gouraud, Phong, fast Phong,
// ray tracing and the exact reference, with the differences; which polygon owns the pixel and
// the fill-rule decision when it lies on a shared edge.
#include <algorithm>
#include <cmath>

#include "app/actions.h"
#include "app/equation_text.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {
float MaxAbs(const Color& a, const Color& b) {
    const Color d = glm::abs(a - b);
    return std::max({d.x, d.y, d.z});
}
}  // namespace

void DrawPixelMethods(AppState& s) {
    if (s.pick_x < 0) {
        ImGui::TextDisabled("Click a pixel in the raster view to compare the methods there.");
        return;
    }
    ImGui::Text("Pixel (%d, %d), centre (%.1f, %.1f)", s.pick_x, s.pick_y, s.pick_x + 0.5, s.pick_y + 0.5);
    const auto ref = MethodColor(s, Shading::Reference);
    const auto ray = MethodColor(s, Shading::Raytrace);
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit;
    if (ImGui::BeginTable("methods", 5, flags)) {
        for (const char* h : {"method", "", "colour (r g b)", "|- exact|", "ms"}) ImGui::TableSetupColumn(h);
        ImGui::TableHeadersRow();
        for (Shading m : AllMethods()) {
            ImGui::TableNextRow();
            if (m == s.options.shading) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(40, 60, 90, 255));
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(std::string(ShadingName(m)).c_str());
            auto it = s.methods.find(m);
            const auto c = MethodColor(s, m);
            ImGui::TableNextColumn();
            if (c) ColorSwatch(ShadingName(m).data(), *c, ImGui::GetTextLineHeight());
            ImGui::TableNextColumn();
            ImGui::PushFont(UiFonts().mono);
            if (c) ImGui::TextUnformatted(FormatColor(*c).c_str());
            else if (it != s.methods.end() && !it->second.error.empty()) ImGui::TextColored(ImVec4(1, .5f, .4f, 1), "failed");
            else ImGui::TextDisabled("...");
            ImGui::TableNextColumn();
            if (c && ref) ImGui::Text("%.4f", MaxAbs(*c, *ref));
            ImGui::TableNextColumn();
            if (it != s.methods.end() && c) ImGui::Text("%.1f", it->second.stats.ms);
            ImGui::PopFont();
            if (it != s.methods.end() && !it->second.error.empty() && ImGui::IsItemHovered())
                ImGui::SetTooltip("%s", it->second.error.c_str());
        }
        ImGui::EndTable();
    }
    if (const auto raster = PickedRasterColor(s); raster && ray) {
        ImGui::Text("%s vs ray traced: difference %.4f (max channel)", std::string(ShadingName(s.options.shading)).c_str(),
                    MaxAbs(*raster, *ray));
    }

    // Who owns the pixel, and why
    SectionTitle("Which polygon owns it");
    if (s.frame && s.frame->framebuffer) {
        const Framebuffer& fb = *s.frame->framebuffer;
        const size_t i = size_t(s.pick_y) * fb.width() + s.pick_x;
        const int32_t owner = fb.polygon[i];
        if (owner < 0) ImGui::TextUnformatted("Background: no polygon covers the pixel centre.");
        else ImGui::Text("Polygon %d (depth %.6f)", owner, fb.depth[i]);
    }
    // The fill-rule and depth-test events recorded at this pixel
    ImGui::PushTextWrapPos(0.0f);
    int shown = 0;
    auto list = [&](const Trace* t) {
        if (!t) return;
        for (const Event& e : t->events) {
            if (e.x != s.pick_x || e.y != s.pick_y) continue;
            if (e.eq != Eq::FillRule && e.eq != Eq::DepthTest && !IsPixelEvent(e)) continue;
            ImGui::Bullet();
            ImGui::TextWrapped("polygon %d, %s: %s = %s%s%s", e.polygon, std::string(EqName(e.eq)).c_str(),
                               e.label.c_str(), FormatValueCompact(e.result).c_str(), e.note.empty() ? "" : "; ",
                               e.note.c_str());
            ++shown;
        }
    };
    auto it = s.methods.find(s.options.shading);
    list(it != s.methods.end() ? it->second.trace.get() : (s.frame ? s.frame->trace.get() : nullptr));
    if (shown == 0)
        ImGui::TextDisabled("No polygon recorded a sample here.");
    ImGui::TextDisabled("A pixel belongs to a polygon when its centre (x + 0.5, y + 0.5) is inside; a centre exactly "
                        "on a shared edge goes to the polygon for which that edge is a left or top edge (top-left rule), "
                        "so it is drawn exactly once.");
    ImGui::PopTextWrapPos();
}

}  // namespace shadelab::app
