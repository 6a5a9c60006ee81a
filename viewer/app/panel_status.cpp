// Status bar: the background render's progress, the last render's time, the UI frame time and
// the last message.
#include <cstdio>
#include <numeric>

#include "app/panels.h"

namespace shadelab::app {

void DrawStatusBar(AppState& s, const PanelRect& r, const std::string& progress, float fraction) {
    if (!BeginPanel("##status", r, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
        ImGui::End();
        return;
    }
    if (!progress.empty()) {
        ImGui::SetNextItemWidth(Px(140));
        ImGui::ProgressBar(fraction, ImVec2(Px(140), 0), "");
        ImGui::SameLine();
        ImGui::TextUnformatted(progress.c_str());
    } else if (s.frame && s.render_error.empty()) {
        ImGui::TextDisabled("rendered %s %dx%d in %.1f ms", s.frame->stats.shading.c_str(), s.frame->stats.width,
                            s.frame->stats.height, s.frame->stats.ms);
    }
    if (!s.render_error.empty()) {
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "render failed: %s", s.render_error.c_str());
    }
    if (!s.status.empty()) {
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(0.9f, 0.8f, 0.5f, 1), "  %s", s.status.c_str());
    }
    const auto& rec = s.timing.recent;
    const double avg = rec.empty() ? 0.0 : std::accumulate(rec.begin(), rec.end(), 0.0) / double(rec.size());
    char buf[64];
    std::snprintf(buf, sizeof buf, "UI %.1f ms/frame   F1: help", avg);
    ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(buf).x - 12);
    ImGui::TextDisabled("%s", buf);
    ImGui::End();
}

}  // namespace shadelab::app
