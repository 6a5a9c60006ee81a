// Step controls and the timeline over the trace's events: step by pixel, span, scanline or
// polygon, forward and back; seek; play and pause at a chosen speed.
#include <algorithm>
#include <cstdio>
#include <string>

#include "app/actions.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {

ImU32 KindColor(EventKind k) {
    switch (k) {
        case EventKind::PolygonBegin: return IM_COL32(255, 210, 60, 255);
        case EventKind::PolygonEnd: return IM_COL32(150, 120, 40, 255);
        case EventKind::VertexShade: return IM_COL32(240, 140, 80, 255);
        case EventKind::EdgeSetup: return IM_COL32(120, 220, 120, 255);
        case EventKind::EdgeStep: return IM_COL32(80, 180, 90, 255);
        case EventKind::SpanSetup: return IM_COL32(80, 220, 255, 255);
        case EventKind::Pixel: return IM_COL32(150, 160, 190, 255);
        case EventKind::FastPhongSetup: return IM_COL32(220, 120, 255, 255);
        case EventKind::FastPhongStep: return IM_COL32(170, 100, 220, 255);
        case EventKind::GuardDecision: return IM_COL32(255, 90, 90, 255);
        default: return IM_COL32(128, 128, 128, 255);
    }
}

// A step button on the row, or on the next one when the row is full (a large text size in a
// narrow window).
bool StepButton(const char* label, const char* tip) {
    const float w = ImGui::CalcTextSize(label).x + 2.0f * ImGui::GetStyle().FramePadding.x;
    if (w > ImGui::GetContentRegionAvail().x) ImGui::NewLine();
    const bool pressed = ImGui::Button(label);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
    ImGui::SameLine();
    return pressed;
}

}  // namespace

void DrawTimeline(AppState& s, const PanelRect& r) {
    if (!BeginPanel("Step through the scanline", r, ImGuiWindowFlags_NoScrollbar)) {
        ImGui::End();
        return;
    }
    const int n = s.replay.size();
    const int cur = s.replay.cursor();

    // Row 1: the step buttons, back on the left, forward on the right of play.
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(Px(5), Px(3)));
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(Px(4), Px(5)));
    if (StepButton("|<", "first event (Home)")) SeekReplay(s, 0);
    if (StepButton("<poly", "previous polygon (Shift+PgUp)")) StepReplay(s, StepUnit::Polygon, -1);
    if (StepButton("<span", "previous span (Ctrl+Left)")) StepReplay(s, StepUnit::Span, -1);
    if (StepButton("<px", "previous pixel (Left)")) StepReplay(s, StepUnit::Pixel, -1);
    if (StepButton("<ev", "previous event (Shift+Left)")) StepReplay(s, StepUnit::Event, -1);
    if (StepButton(s.playing ? "pause" : " play ", "play / pause (Space)")) s.playing = !s.playing;
    if (StepButton("ev>", "next event (Shift+Right)")) StepReplay(s, StepUnit::Event, 1);
    if (StepButton("px>", "next pixel (Right)")) StepReplay(s, StepUnit::Pixel, 1);
    if (StepButton("span>", "next span (Ctrl+Right)")) StepReplay(s, StepUnit::Span, 1);
    if (StepButton("poly>", "next polygon (Shift+PgDn)")) StepReplay(s, StepUnit::Polygon, 1);
    if (StepButton(">|", "last event (End)")) SeekReplay(s, n - 1);
    ImGui::PopStyleVar(2);
    ImGui::NewLine();

    // Row 2: scanline and speed
    ImGui::SetNextItemWidth(Px(110));
    int y = s.scanline;
    if (ImGui::InputInt("scanline", &y, 1, 10)) {
        s.after_trace = AppState::AfterTrace::Start;
        SetScanline(s, y);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Up / Down: previous / next scanline");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(Px(150));
    ImGui::SliderFloat("events/s", &s.speed, 1.0f, 2000.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
    ImGui::SameLine();
    const char* units[] = {"event", "pixel", "span", "scanline", "polygon"};
    int u = int(s.play_unit);
    ImGui::SetNextItemWidth(Px(90));
    if (ImGui::Combo("play by", &u, units, 5)) s.play_unit = StepUnit(u);

    // Row 3: the seek slider, and the event strip coloured by kind under it
    if (n > 0) {
        int seek = cur;
        ImGui::SetNextItemWidth(-1);
        char fmt[64];
        std::snprintf(fmt, sizeof fmt, "event %%d of %d", n);
        if (ImGui::SliderInt("##seek", &seek, 0, n - 1, fmt)) SeekReplay(s, seek);
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 a = ImGui::GetCursorScreenPos();
        const float w = ImGui::GetContentRegionAvail().x, h = Px(14.0f);
        dl->AddRectFilled(a, ImVec2(a.x + w, a.y + h), IM_COL32(30, 33, 40, 255));
        const Trace& t = *s.replay.trace();
        for (int i = 0; i < n; ++i) {  // one column per event, the most important kind wins
            const float x = a.x + (n > 1 ? w * float(i) / float(n - 1) : 0.0f);
            const EventKind k = t.events[size_t(i)].kind;
            const float top = (k == EventKind::Pixel) ? a.y + h * 0.45f : a.y;
            dl->AddLine(ImVec2(x, top), ImVec2(x, a.y + h), KindColor(k));
        }
        const float cx = a.x + (n > 1 ? w * float(cur) / float(n - 1) : 0.0f);
        dl->AddTriangleFilled(ImVec2(cx - Px(5), a.y + h + Px(7)), ImVec2(cx + Px(5), a.y + h + Px(7)), ImVec2(cx, a.y + h),
                              IM_COL32(255, 255, 255, 255));
        ImGui::Dummy(ImVec2(w, h + Px(8)));
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("One tick per event: yellow polygon, orange vertex shading, green edges,\n"
                              "cyan spans, grey pixels, violet fast Phong, red guard decisions.");
        // Where we are
        if (const Event* e = s.replay.current()) {
            ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.3f, 1.0f), "%s", std::string(EventKindName(e->kind)).c_str());
            ImGui::SameLine();
            std::string where = "polygon " + std::to_string(e->polygon);
            if (e->edge >= 0) where += ", edge " + std::to_string(e->edge);
            if (e->x >= 0) where += ", pixel (" + std::to_string(e->x) + ", " + std::to_string(e->y) + ")";
            else if (e->y >= 0) where += ", scanline " + std::to_string(e->y);
            ImGui::TextUnformatted(where.c_str());
        }
    } else if (!s.render_error.empty()) {
        ImGui::TextDisabled("no trace: the render failed");
    } else if (s.frame && s.frame->trace && !IsScanline(s.options.shading)) {
        // (The ray tracer records ray trees, no scanline events: nothing will arrive here.)
        ImGui::TextDisabled("%s has no scanline steps: the picked pixel's rays are in the Ray paths tab",
                            std::string(ShadingName(s.options.shading)).c_str());
    } else if (s.frame && s.frame->trace) {
        ImGui::TextDisabled("scanline %d crosses no polygon: nothing to step through", s.scanline);
    } else {
        ImGui::TextDisabled("waiting for the trace...");
    }
    ImGui::End();
}

}  // namespace shadelab::app
