// Keyboard shortcuts and the help overlay that lists them (F1 or ?).
#include <GLFW/glfw3.h>

#include <algorithm>

#include "app/actions.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {
struct Shortcut {
    const char* keys;
    const char* what;
};
constexpr Shortcut kShortcuts[] = {
    {"Right / Left", "next / previous pixel"},
    {"Shift+Right / Shift+Left", "next / previous event"},
    {"Ctrl+Right / Ctrl+Left", "next / previous span"},
    {"Down / Up", "next / previous scanline"},
    {"Shift+PgDn / Shift+PgUp", "next / previous polygon"},
    {"Home / End", "first / last event of the scanline"},
    {"Space", "play / pause"},
    {"+ / -", "faster / slower playback"},
    {"Ctrl+= / Ctrl+- / Ctrl+0", "larger / smaller / 100% text (for a projector)"},
    {"Ctrl+C / Ctrl+Shift+C", "copy the equation as text / as LaTeX"},
    {"F", "fit the image in the view"},
    {"G / W / H", "pixel grid / wireframe / error heat map"},
    {"1 ... 6", "flat, gouraud, phong, fast-phong, raytrace, reference"},
    {"C / R", "classroom mode / reveal the predicted value"},
    {"E", "export the view as shadelab-view.png"},
    {"F1 or ?", "this help; Esc closes it"},
    {"mouse", "click: pick a pixel; wheel: zoom; drag: pan"},
    {"mouse in the ray view", "drag: orbit; wheel: closer / farther"},
};
}  // namespace

void HandleShortcuts(AppState& s) {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    auto pressed = [](int key) { return ImGui::IsKeyPressed(key, true); };
    const bool shift = io.KeyShift, ctrl = io.KeyCtrl;
    if (pressed(GLFW_KEY_F1) || (pressed(GLFW_KEY_SLASH) && shift)) s.show_help = !s.show_help;
    if (pressed(GLFW_KEY_ESCAPE)) s.show_help = false;
    if (ctrl && pressed(GLFW_KEY_Q)) s.quit = true;
    if (pressed(GLFW_KEY_RIGHT)) StepReplay(s, ctrl ? StepUnit::Span : shift ? StepUnit::Event : StepUnit::Pixel, 1);
    if (pressed(GLFW_KEY_LEFT)) StepReplay(s, ctrl ? StepUnit::Span : shift ? StepUnit::Event : StepUnit::Pixel, -1);
    if (pressed(GLFW_KEY_DOWN)) StepReplay(s, StepUnit::Scanline, 1);
    if (pressed(GLFW_KEY_UP)) StepReplay(s, StepUnit::Scanline, -1);
    if (pressed(GLFW_KEY_PAGE_DOWN)) StepReplay(s, shift ? StepUnit::Polygon : StepUnit::Span, 1);
    if (pressed(GLFW_KEY_PAGE_UP)) StepReplay(s, shift ? StepUnit::Polygon : StepUnit::Span, -1);
    if (pressed(GLFW_KEY_HOME)) SeekReplay(s, 0);
    if (pressed(GLFW_KEY_END)) SeekReplay(s, s.replay.size() - 1);
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) s.playing = !s.playing;
    const bool larger = pressed(GLFW_KEY_EQUAL) || pressed(GLFW_KEY_KP_ADD);
    const bool smaller = pressed(GLFW_KEY_MINUS) || pressed(GLFW_KEY_KP_SUBTRACT);
    if (ctrl) {  // the text size, as in a browser
        if (larger) StepTextSize(s, +1);
        if (smaller) StepTextSize(s, -1);
        if (pressed(GLFW_KEY_0) || pressed(GLFW_KEY_KP_0)) SetTextSize(s, 1.0f);
        if (ImGui::IsKeyPressed(GLFW_KEY_C, false)) CopyEquation(s, shift);  // (Shift: as LaTeX)
        return;
    }
    if (larger) s.speed = std::min(s.speed * 1.5f, 2000.0f);
    if (smaller) s.speed = std::max(s.speed / 1.5f, 1.0f);
    if (pressed(GLFW_KEY_F)) s.fit_pending = true;
    if (pressed(GLFW_KEY_G)) s.show_grid = !s.show_grid;
    if (pressed(GLFW_KEY_W)) s.show_wireframe = !s.show_wireframe;
    if (pressed(GLFW_KEY_H)) s.view_error = !s.view_error;
    if (pressed(GLFW_KEY_C)) {
        s.classroom.enabled = !s.classroom.enabled;
        ClassroomStartsHere(s);
        if (s.classroom.enabled) s.tab = SideTab::Classroom;
    }
    if (pressed(GLFW_KEY_R)) RevealStep(s);
    if (pressed(GLFW_KEY_E)) s.pending_screenshot = "shadelab-view.png";
    const char* shadings[] = {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference"};
    for (int i = 0; i < 6; ++i)
        if (pressed(GLFW_KEY_1 + i)) SetParam(s, "shading", {shadings[i]});
}

void DrawHelpOverlay(AppState& s) {
    if (!s.show_help) return;
    const ImVec2 ds = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(Px(640), ds.x - 20.0f), 0), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.96f);
    if (ImGui::Begin("Keyboard shortcuts", &s.show_help,
                     ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                         ImGuiWindowFlags_NoSavedSettings)) {
        if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
            ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthFixed, Px(230.0f));
            ImGui::TableSetupColumn("what", ImGuiTableColumnFlags_WidthStretch);
            for (const Shortcut& k : kShortcuts) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", k.keys);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(k.what);
            }
            ImGui::EndTable();
        }
        ImGui::Separator();
        ImGui::TextDisabled("The replay steps through the events the rasterizer recorded on the current scanline.");
    }
    ImGui::End();
}

}  // namespace shadelab::app
