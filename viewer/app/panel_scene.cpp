// Scene controls (left column): the lesson's steps when a lesson is open, then shading, size,
// tessellation, material, lights, specular form, interpolation and normal weighting. Every
// change re-renders in the background.
#include <algorithm>
#include <cstdio>
#include <string>

#include "app/actions.h"
#include "app/panels.h"
#include "core/error.h"

namespace shadelab::app {

namespace {

void TrySet(AppState& s, const std::string& key, const std::vector<std::string>& values) {
    try {
        SetParam(s, key, values);
    } catch (const InputError& e) {
        SetStatus(s, e.what());
    }
}

void LessonBox(AppState& s) {
    const lessons::Lesson& l = *s.lesson;
    ImGui::PushFont(UiFonts().big);
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(l.title.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopFont();
    const int n = int(l.steps.size());
    if (ImGui::ArrowButton("prev_step", ImGuiDir_Left) && s.lesson_step > 0) ApplyLessonStep(s, s.lesson_step - 1);
    ImGui::SameLine();
    ImGui::Text("step %d of %d", s.lesson_step + 1, n);
    ImGui::SameLine();
    if (ImGui::ArrowButton("next_step", ImGuiDir_Right) && s.lesson_step + 1 < n) ApplyLessonStep(s, s.lesson_step + 1);
    if (s.lesson_step >= 0 && s.lesson_step < n) {
        const lessons::LessonStep& st = l.steps[size_t(s.lesson_step)];
        ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", st.title.c_str());
        // As tall as the text (the lecturer reads it whole), up to 260 px; longer texts scroll.
        const std::string text = U(s, st.text);
        const ImGuiStyle& style = ImGui::GetStyle();
        const float wrap = std::max(40.0f, ImGui::GetContentRegionAvail().x - 2.0f * style.WindowPadding.x - style.ScrollbarSize);
        const float height = ImGui::CalcTextSize(text.c_str(), nullptr, false, wrap).y + 2.0f * style.WindowPadding.y + 4.0f;
        ImGui::BeginChild("lesson_text", ImVec2(0, std::clamp(height, Px(60.0f), Px(260.0f))), true);
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextUnformatted(text.c_str());
        ImGui::PopTextWrapPos();
        ImGui::EndChild();
    }
}

}  // namespace

void DrawScenePanel(AppState& s, const PanelRect& r) {
    if (!BeginPanel("Scene", r)) {
        ImGui::End();
        return;
    }
    if (s.lesson) LessonBox(s);
    if (!s.scene) {
        ImGui::TextDisabled("Nothing open: File > Open.");
        ImGui::End();
        return;
    }
    Scene& sc = *s.scene;
    ImGui::TextDisabled("%s  (%zu polygons)", sc.name.c_str(), sc.PolygonCount());

    // Method
    SectionTitle("Shading");
    const char* shadings[] = {"flat", "gouraud", "phong", "fast-phong", "raytrace", "reference"};
    int sh = int(s.options.shading);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::Combo("##shading", &sh, shadings, 6)) TrySet(s, "shading", {shadings[sh]});
    int interp = int(s.options.interpolation);
    if (ImGui::RadioButton("screen", &interp, 0)) TrySet(s, "interpolation", {"screen"});
    ImGui::SameLine();
    if (ImGui::RadioButton("perspective-correct", &interp, 1)) TrySet(s, "interpolation", {"perspective"});
    int span = int(s.options.span_eval);
    if (ImGui::RadioButton("direct span", &span, 0)) TrySet(s, "span", {"direct"});
    ImGui::SameLine();
    if (ImGui::RadioButton("incremental", &span, 1)) TrySet(s, "span", {"incremental"});
    int spec = int(sc.specular);
    if (ImGui::RadioButton("Phong V.R", &spec, 0)) TrySet(s, "specular", {"phong"});
    ImGui::SameLine();
    if (ImGui::RadioButton("Blinn N.H", &spec, 1)) TrySet(s, "specular", {"blinn"});
    if (s.options.shading == Shading::FastPhong) {
        // Fast Phong: the form of the quadratic (Eq 14-48) and the guard that refuses it.
        const char* form_labels[] = {"vertex (textbook)", "centroid", "quadratic"};  // FastPhongForm order
        int form = int(s.options.fast_phong);
        ImGui::SetNextItemWidth(Px(150));
        if (ImGui::Combo("form", &form, form_labels, 3))
            TrySet(s, "fast-phong", {std::string(FastPhongFormName(FastPhongForm(form)))});
        HelpMarker("Where the Taylor series of Eq 14-46 is expanded: about vertex 0 (the textbook) or the "
                   "centroid; or the quadratic through six exact samples (vertices and edge midpoints).");
        float levels = s.options.fast_phong_tolerance * 255.0f;
        ImGui::SetNextItemWidth(Px(150));
        if (ImGui::SliderFloat("guard", &levels, 0.25f, 255.0f, "%.2f / 255", ImGuiSliderFlags_Logarithmic))
            TrySet(s, "guard-tolerance", {std::to_string(levels)});
        HelpMarker("The guard's tolerance: a triangle whose quadratic it estimates to be further than this from "
                   "exact Phong is subdivided, or shaded by exact Phong (the trace's guard events say why). "
                   "255 / 255 lets every triangle through: the raw approximation error.");
        if (s.frame && s.frame->stats.shading == "fast-phong") {
            // What the guard decided in the frame on screen (RenderStats).
            const RenderStats& st = s.frame->stats;
            ImGui::TextDisabled("accepted %zu (%zu quads;", st.fast_phong_accepted, st.fast_phong_quads);
            ImGui::TextDisabled("  a term per pixel: %zu clamped,", st.fast_phong_clamped);
            ImGui::TextDisabled("  %zu highlight), subdivided %zu,", st.fast_phong_highlight, st.fast_phong_subdivided);
            ImGui::TextDisabled("exact Phong %zu (%zu small, %zu unsplit)", st.fast_phong_fallback, st.fast_phong_small,
                                st.fast_phong_unsplit);
        }
    }

    // Geometry
    SectionTitle("Mesh");
    const char* sizes[] = {"64", "128", "256", "512", "1024"};
    int size_idx = -1;
    for (int i = 0; i < 5; ++i)
        if (std::to_string(s.options.width) == sizes[i] && s.options.width == s.options.height) size_idx = i;
    ImGui::SetNextItemWidth(Px(120));
    char size_label[32];
    std::snprintf(size_label, sizeof size_label, "%dx%d", s.options.width, s.options.height);
    if (ImGui::BeginCombo("image size", size_label)) {
        for (int i = 0; i < 5; ++i)
            if (ImGui::Selectable(sizes[i], i == size_idx)) TrySet(s, "size", {sizes[i]});
        ImGui::EndCombo();
    }
    if (IsBuiltinScene(s.scene_spec)) {
        int slices = s.scene_options.slices.value_or(64);
        ImGui::SetNextItemWidth(Px(120));
        if (ImGui::SliderInt("slices", &slices, 3, 256) ) TrySet(s, "slices", {std::to_string(slices)});
    }
    const char* weights[] = {"unweighted", "area", "angle"};
    int w = int(s.scene_options.weighting);
    ImGui::SetNextItemWidth(Px(120));
    if (ImGui::Combo("normals", &w, weights, 3)) TrySet(s, "weighting", {weights[w]});
    HelpMarker("Vertex normals: unweighted is Eq 14-37 (the normalized sum of the face normals); area and angle "
               "weight each face normal. Built-in spheres keep their analytic normals unless you change this.");

    // Material
    SectionTitle("Material");
    if (sc.objects.size() > 1) {
        s.selected_object = std::clamp(s.selected_object, 0, int(sc.objects.size()) - 1);
        ImGui::SetNextItemWidth(-1);
        if (ImGui::BeginCombo("##object", sc.objects[size_t(s.selected_object)].name.c_str())) {
            for (size_t i = 0; i < sc.objects.size(); ++i)
                if (ImGui::Selectable((sc.objects[i].name + "##" + std::to_string(i)).c_str(), int(i) == s.selected_object))
                    s.selected_object = int(i);
            ImGui::EndCombo();
        }
    }
    if (!sc.objects.empty()) {
        Material& m = sc.objects[size_t(std::clamp(s.selected_object, 0, int(sc.objects.size()) - 1))].material;
        bool changed = false;
        ImGui::PushItemWidth(Px(150));
        changed |= ImGui::SliderFloat("k_a ambient", &m.k_a, 0.0f, 1.0f, "%.3f");
        changed |= ImGui::SliderFloat("k_d diffuse", &m.k_d, 0.0f, 1.0f, "%.3f");
        changed |= ImGui::SliderFloat("k_s specular", &m.k_s, 0.0f, 1.0f, "%.3f");
        changed |= ImGui::SliderFloat("n exponent", &m.n, 1.0f, 1000.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
        changed |= ImGui::ColorEdit3("colour", &m.color.x, ImGuiColorEditFlags_Float);
        ImGui::PopItemWidth();
        if (changed) MarkSceneChanged(s);
    }

    // Lights
    SectionTitle("Lights");
    int remove = -1;
    for (size_t i = 0; i < sc.lights.size(); ++i) {
        Light& l = sc.lights[i];
        ImGui::PushID(int(i));
        bool changed = false;
        ImGui::Text("%zu", i);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(Px(170));
        if (l.kind == LightKind::Directional) changed |= ImGui::DragFloat3("dir", &l.direction.x, 0.02f, -1.0f, 1.0f, "%.2f");
        else changed |= ImGui::DragFloat3("pos", &l.position.x, 0.05f, -50.0f, 50.0f, "%.2f");
        ImGui::SameLine();
        if (ImGui::SmallButton("x")) remove = int(i);
        float I = (l.intensity.x + l.intensity.y + l.intensity.z) / 3.0f;
        ImGui::SetNextItemWidth(Px(170));
        ImGui::Indent(16);
        if (ImGui::SliderFloat("I_l", &I, 0.0f, 2.0f, "%.3f")) {
            l.intensity = Color(I);
            changed = true;
        }
        ImGui::Unindent(16);
        if (changed) MarkSceneChanged(s);
        ImGui::PopID();
    }
    if (remove >= 0) RemoveLight(s, remove);
    if (ImGui::Button("add light")) AddLight(s, sc.camera.eye + Vec3(-1.5f, 1.5f, 0.0f));

    SectionTitle("Export");
    if (ImGui::Button("view as PNG")) s.pending_screenshot = "shadelab-view.png";
    ImGui::SameLine();
    if (ImGui::Button("image as PNG")) {
        try {
            ExportImagePng(s, "shadelab-image.png");
            SetStatus(s, "wrote shadelab-image.png");
        } catch (const InputError& e) {
            SetStatus(s, e.what());
        }
    }
    ImGui::End();
}

}  // namespace shadelab::app
