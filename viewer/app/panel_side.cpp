// The tabbed panel under the equation: edge table, one pixel every method, ray paths, error
// view and classroom mode. The active tab lives in AppState (scripts and shortcuts set it).
#include "app/panels.h"

namespace shadelab::app {

void DrawSidePanel(AppState& s, const PanelRect& r) {
    if (!BeginPanel("##side", r, ImGuiWindowFlags_NoTitleBar)) {
        ImGui::End();
        return;
    }
    struct TabInfo {
        SideTab tab;
        const char* title;
        void (*draw)(AppState&);
    };
    static const TabInfo kTabs[] = {
        {SideTab::EdgeTable, "Active edges", DrawEdgeTable},
        {SideTab::PixelMethods, "Every method", DrawPixelMethods},
        {SideTab::RayPath, "Ray paths", DrawRayPath},
        {SideTab::Error, "Error", DrawErrorView},
        {SideTab::Classroom, "Classroom", DrawClassroom},
    };
    static SideTab last_forced = SideTab(-1);
    if (ImGui::BeginTabBar("tabs")) {
        for (const TabInfo& t : kTabs) {
            // Select the state's tab when it was changed from outside (script, shortcut).
            const ImGuiTabItemFlags flags = (s.tab == t.tab && last_forced != s.tab) ? ImGuiTabItemFlags_SetSelected : 0;
            if (ImGui::BeginTabItem(t.title, nullptr, flags)) {
                if (last_forced == s.tab) s.tab = t.tab;  // the user clicked this tab
                ImGui::BeginChild("tab", ImVec2(0, 0), false);
                t.draw(s);
                ImGui::EndChild();
                ImGui::EndTabItem();
            }
        }
        last_forced = s.tab;
        ImGui::EndTabBar();
    }
    ImGui::End();
}

}  // namespace shadelab::app
