// The viewer's panels, one file each (Tracy's rule), all drawing one AppState. The layout is
// fixed (no docking in Debian's ImGui 1.86): menu bar on top, scene controls on the left, the
// raster view with the step controls below it in the middle, the equation panel and a tabbed
// panel (edge table, one pixel every method, ray paths, error, classroom) on the right.
#pragma once

#include <imgui.h>

#include <string>

#include "app/app_state.h"

namespace shadelab::app {

struct PanelRect {
    float x = 0, y = 0, w = 0, h = 0;
};

// Fixed-position window for a panel (no move, resize or collapse).
bool BeginPanel(const char* title, const PanelRect& r, ImGuiWindowFlags extra = 0);

void DrawMenuBar(AppState& s);                        // panel_menu.cpp
void DrawScenePanel(AppState& s, const PanelRect& r); // panel_scene.cpp (lesson steps on top)
void DrawRasterView(AppState& s, const PanelRect& r); // panel_raster_view.cpp
void DrawTimeline(AppState& s, const PanelRect& r);   // panel_timeline.cpp
void DrawEquationPanel(AppState& s, const PanelRect& r);  // panel_equation.cpp
void DrawSidePanel(AppState& s, const PanelRect& r);  // panel_side.cpp: the tabs below
void DrawEdgeTable(AppState& s);                      // panel_edge_table.cpp
void DrawPixelMethods(AppState& s);                   // panel_pixel_methods.cpp
void DrawRayPath(AppState& s);                        // panel_ray_path.cpp
void DrawErrorView(AppState& s);                      // panel_error.cpp
void DrawClassroom(AppState& s);                      // panel_classroom.cpp
void DrawStatusBar(AppState& s, const PanelRect& r, const std::string& progress, float fraction);  // panel_status.cpp
void DrawHelpOverlay(AppState& s);                    // panel_help.cpp
void HandleShortcuts(AppState& s);                    // panel_help.cpp (the keys it lists)
void RevealStep(AppState& s);                         // panel_classroom.cpp

// Shared drawing helpers (ui_common.cpp).
struct Fonts {
    ImFont* ui = nullptr;
    ImFont* mono = nullptr;
    ImFont* big = nullptr;
    float scale = 0.0f;  // what the atlas was built for: the display's scale times the text size
};
Fonts& UiFonts();
// The fonts at `scale` times their base sizes (15 px text) into ImGui's atlas, replacing what was
// there (between frames: the caller rebuilds the renderer's font texture).
void LoadFonts(AppState& s, float scale);
// The viewer's style, its sizes (padding, spacing, rounding) times `scale`.
void ApplyStyle(float scale);
// A layout length given at text size 100% (a field's width, a column's), at the current size.
inline float Px(float v) { return v * UiFonts().scale; }
// Text with the non-ASCII symbols replaced when the font lacks them.
std::string U(const AppState& s, const std::string& text);
void ColorSwatch(const char* id, const Color& c, float size = 0.0f);
ImU32 ToU32(const Color& c, float alpha = 1.0f);
std::string FormatColor(const Color& c);
void HelpMarker(const char* text);
// A title with a rule under it (ImGui 1.86 has no SeparatorText).
void SectionTitle(const char* text);

}  // namespace shadelab::app
