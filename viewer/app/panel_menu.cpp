// The menu bar: open a lesson, a built-in scene or a file; export; view toggles; help.
#include <cmath>
#include <filesystem>
#include <string>

#include "app/actions.h"
#include "app/panels.h"
#include "core/error.h"

namespace shadelab::app {

namespace {
void TryOpen(AppState& s, const std::string& target) {
    try {
        OpenTarget(s, target);
    } catch (const std::exception& e) {
        SetStatus(s, std::string("cannot open: ") + e.what());
    }
}
}  // namespace

void DrawMenuBar(AppState& s) {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::BeginMenu("Open lesson")) {
            try {
                for (const std::string& path : lessons::ListLessons())
                    if (ImGui::MenuItem(std::filesystem::path(path).stem().string().c_str())) TryOpen(s, path);
            } catch (const std::exception& e) {
                ImGui::TextDisabled("%s", e.what());
            }
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Open built-in scene")) {
            for (const BuiltinScene& b : BuiltinScenes()) {
                if (ImGui::MenuItem(b.name.c_str())) TryOpen(s, b.name);
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", b.description.c_str());
            }
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Open file")) {
            ImGui::TextDisabled("lesson .json, scene .json, or OBJ / OFF / PLY / STL mesh");
            ImGui::SetNextItemWidth(Px(320));
            const bool enter = ImGui::InputText("##path", s.open_path, sizeof s.open_path,
                                                ImGuiInputTextFlags_EnterReturnsTrue);
            ImGui::SameLine();
            if ((ImGui::Button("Open") || enter) && s.open_path[0]) {
                TryOpen(s, s.open_path);
                ImGui::CloseCurrentPopup();
            }
            ImGui::EndMenu();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Export view as PNG", "E")) s.pending_screenshot = "shadelab-view.png";
        if (ImGui::MenuItem("Export image as PNG")) {
            try {
                ExportImagePng(s, "shadelab-image.png");
                SetStatus(s, "wrote shadelab-image.png");
            } catch (const InputError& e) {
                SetStatus(s, e.what());
            }
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) s.quit = true;
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Pixel grid", "G", &s.show_grid);
        ImGui::MenuItem("Polygon edges", nullptr, &s.show_edges);
        ImGui::MenuItem("Wireframe", "W", &s.show_wireframe);
        if (ImGui::MenuItem("Dim unreplayed pixels", nullptr, &s.dim_unreplayed)) s.image_dirty = true;
        ImGui::MenuItem("Error heat map", "H", &s.view_error);
        if (ImGui::MenuItem("Fit image", "F")) s.fit_pending = true;
        ImGui::Separator();
        if (ImGui::BeginMenu("Text size")) {  // for a projector
            for (float v : {0.75f, 1.0f, 1.25f, 1.5f, 2.0f, 2.5f}) {
                const std::string label = TextSizePercent(v);
                if (ImGui::MenuItem(label.c_str(), v == 1.0f ? "Ctrl+0" : nullptr, std::fabs(s.text_size - v) < 1e-3f))
                    SetTextSize(s, v);
            }
            ImGui::Separator();
            if (ImGui::MenuItem("Larger", "Ctrl+=")) StepTextSize(s, +1);
            if (ImGui::MenuItem("Smaller", "Ctrl+-")) StepTextSize(s, -1);
            ImGui::EndMenu();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Classroom mode", "C", &s.classroom.enabled)) ClassroomStartsHere(s);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
        if (ImGui::MenuItem("Keyboard shortcuts", "F1 / ?")) s.show_help = true;
        ImGui::EndMenu();
    }
    // Where we are, on the right of the menu bar
    const std::string where = s.lesson ? s.lesson->title : s.target;
    ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(where.c_str()).x - 16);
    ImGui::TextDisabled("%s", where.c_str());
    ImGui::EndMainMenuBar();
}

}  // namespace shadelab::app
