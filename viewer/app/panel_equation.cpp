// Equation panel: the current event's equation with its symbols, then with this step's numbers
// and its result; for incremental steps the direct value beside it with their difference; for
// fast Phong the T0..T5 coefficients and the forward-difference state next to exact Phong.
// In classroom mode the result stays hidden until the class's prediction is revealed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "app/actions.h"
#include "app/equation_text.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {

void OperandTable(const Event& e, bool hide_result) {
    if (!ImGui::BeginTable("operands", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                              ImGuiTableFlags_SizingStretchProp))
        return;
    ImGui::TableSetupColumn("operand", ImGuiTableColumnFlags_WidthFixed, Px(90.0f));
    ImGui::TableSetupColumn("value");
    ImGui::PushFont(UiFonts().mono);
    for (const Operand& o : e.AllOperands()) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(o.name.data(), o.name.data() + o.name.size());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(FormatValue(o.value, 7).c_str());
    }
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", e.label.empty() ? "result" : e.label.c_str());
    ImGui::TableNextColumn();
    ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "%s", hide_result ? "?" : FormatValue(e.result, 7).c_str());
    ImGui::PopFont();
    ImGui::EndTable();
}

// For slides and handouts: the equation as text or LaTeX (without the result while the class is
// to predict it).
void CopyButtons(AppState& s) {
    if (ImGui::SmallButton("copy")) CopyEquation(s, false);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the equation, its numbers and its result as plain text (Ctrl+C)");
    ImGui::SameLine();
    if (ImGui::SmallButton("copy LaTeX")) CopyEquation(s, true);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the same as LaTeX display math, for slides (Ctrl+Shift+C)");
}

// Ray tracing has no scanline steps: for the picked pixel, Whitted's recursion at the primary
// ray's hit, I = I_local + k_r I_r + k_t I_t, with the ray tree's numbers (SplitAtPrimaryHit).
void WhittedEquation(AppState& s, const RayTree& tree) {
    const WhittedSplit w = SplitAtPrimaryHit(tree);
    const EquationText t = FormatWhitted(tree, w);
    ImGui::PushFont(UiFonts().big);
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "%s", t.title.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopFont();
    ImGui::Separator();
    ImGui::PushTextWrapPos(0.0f);
    if (w.primaries != 1) {
        ImGui::TextUnformatted(U(s, "I = sum over the " + std::to_string(w.primaries) +
                                        " primary rays of their local terms and what their reflected and "
                                        "refracted rays bring back, each weighted along its path")
                                   .c_str());
    } else {
        const RayNode& primary = tree.nodes[0];
        std::string hit = primary.hit && primary.object >= 0 && size_t(primary.object) < s.scene->objects.size()
                              ? "the primary ray hits " + s.scene->objects[size_t(primary.object)].name
                              : "the primary ray misses: the background";
        ImGui::TextDisabled("%s", hit.c_str());
        ImGui::PushFont(UiFonts().big);
        ImGui::TextUnformatted(U(s, t.symbolic).c_str());
        ImGui::PopFont();
        ImGui::PushFont(UiFonts().mono);
        ImGui::TextUnformatted(U(s, "  " + t.numeric).c_str());
        ImGui::PopFont();
    }
    const bool hidden = RayAnswerHidden(s, tree);  // classroom mode: the class adds the parts first
    ImGui::PushFont(UiFonts().big);
    if (hidden)
        ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "  = ?   (classroom: predict, then reveal with R)");
    else
        ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "  = %s", t.value.c_str());
    ImGui::PopFont();
    ImGui::PopTextWrapPos();
    if (w.primaries == 1) CopyButtons(s);
    if (!hidden) {
        ImGui::PushFont(UiFonts().mono);
        const Color d = w.Sum() - tree.pixel;
        ImGui::Text("rendered    %s", FormatValueCompact(Value(tree.pixel), 7).c_str());
        ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "difference  %.3g", std::max({std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)}));
        ImGui::PopFont();
    }
    if (!ImGui::BeginTable("whitted", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                             ImGuiTableFlags_SizingStretchProp))
        return;
    ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthFixed, Px(90.0f));
    ImGui::TableSetupColumn("rays", ImGuiTableColumnFlags_WidthFixed, Px(40.0f));
    ImGui::TableSetupColumn("adds to the pixel");
    ImGui::TableHeadersRow();
    ImGui::PushFont(UiFonts().mono);
    const struct { const char* name; int rays; Color value; } rows[] = {
        {"I_local", w.local_rays, w.local}, {"k_r\u00b7I_r", w.reflected_rays, w.reflected},
        {"k_t\u00b7I_t", w.refracted_rays, w.refracted}};
    for (const auto& row : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(U(s, row.name).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%d", row.rays);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(FormatValueCompact(Value(row.value), 7).c_str());
    }
    ImGui::PopFont();
    ImGui::EndTable();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("I_local: the ambient term and the lights the shadow rays reach at the hit; "
                        "each ray's share in the Ray paths tab.");
    ImGui::PopTextWrapPos();
}

}  // namespace

void DrawEquationPanel(AppState& s, const PanelRect& r) {
    if (!BeginPanel("Equation", r)) {
        ImGui::End();
        return;
    }
    const Event* e = s.replay.current();
    if (!e) {
        ImGui::PushTextWrapPos(0.0f);
        if (const RayTree* tree = RayQuestion(s)) {  // (no step: e is null)
            ImGui::PopTextWrapPos();
            WhittedEquation(s, *tree);
            ImGui::End();
            return;
        }
        if (s.frame && s.frame->trace && !IsScanline(s.options.shading))
            ImGui::TextDisabled("%s is not a scanline method: there are no scanline steps. Pick a pixel and see its "
                                "rays in the Ray paths tab.",
                                std::string(ShadingName(s.options.shading)).c_str());
        else if (s.frame && s.frame->trace)
            ImGui::TextDisabled("Scanline %d crosses no polygon: nothing was recorded. Pick a pixel on the surface.",
                                s.scanline);
        else
            ImGui::TextDisabled("No step yet: the trace of scanline %d is on its way.", s.scanline);
        ImGui::PopTextWrapPos();
        ImGui::End();
        return;
    }
    const bool hide = StepAnswerHidden(s);
    const EquationText t = FormatEquation(*e);
    ImGui::PushFont(UiFonts().big);
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "%s", U(s, t.title).c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopFont();
    if (!s.equation_focus.empty() && std::string(EqName(e->eq)) == s.equation_focus)
        ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "this lesson step's equation");
    ImGui::Separator();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::PushFont(UiFonts().big);
    ImGui::TextUnformatted(U(s, t.symbolic).c_str());
    ImGui::PopFont();
    if (!t.numeric.empty()) {
        ImGui::PushFont(UiFonts().mono);
        ImGui::TextUnformatted(U(s, "  " + t.numeric).c_str());
        ImGui::PopFont();
    }
    ImGui::PushFont(UiFonts().big);
    if (t.narrative)
        ;  // the sentence above already says it
    else if (hide)
        ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "%s = ?   (classroom: predict, then reveal with R)",
                           e->label.c_str());
    else
        ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "  = %s%s", t.value.c_str(),
                           e->result.dim == 3 && e->result[0] == e->result[1] && e->result[1] == e->result[2]
                               ? "  (r = g = b)"
                               : "");
    ImGui::PopFont();
    ImGui::PopTextWrapPos();
    CopyButtons(s);

    // Incremental against direct [Eq 14-41 vs 14-38/14-39]
    if (e->has_direct && !hide) {
        const double d = e->result.dim == 3
                             ? std::max({std::fabs(e->result[0] - e->direct[0]), std::fabs(e->result[1] - e->direct[1]),
                                         std::fabs(e->result[2] - e->direct[2])})
                             : std::fabs(e->result[0] - e->direct[0]);
        ImGui::PushFont(UiFonts().mono);
        ImGui::Text("incremental %s", FormatValue(e->result, 9).c_str());
        ImGui::Text("direct      %s", FormatValue(e->direct, 9).c_str());
        ImGui::TextColored(d > 1e-4 ? ImVec4(1, 0.4f, 0.4f, 1) : ImVec4(0.5f, 0.9f, 0.5f, 1), "difference  %.3g",
                           d);
        ImGui::PopFont();
    }
    // Fast Phong: the exact Phong value beside the forward difference (from the trace when it
    // carries one, else from the Phong render of the same scene at this pixel)
    if (e->kind == EventKind::FastPhongStep && !hide) {
        std::optional<Value> exact;
        for (const char* name : {"exact", "phong", "I_exact", "exact_phong"})
            if (const Operand* ex = e->Find(name); ex && !exact) exact = ex->value;
        const char* source = "trace";
        if (!exact && e->x >= 0 && e->y >= 0) {
            auto it = s.methods.find(Shading::Phong);
            if (it != s.methods.end() && it->second.framebuffer && e->x < it->second.framebuffer->width() &&
                e->y < it->second.framebuffer->height()) {
                exact = Value(it->second.framebuffer->color.at(e->x, e->y));
                source = "Phong render";
            }
        }
        if (exact) {
            double err = 0.0;
            for (int c = 0; c < e->result.dim; ++c) err = std::max(err, std::fabs(e->result[c] - (*exact)[c]));
            ImGui::PushFont(UiFonts().mono);
            ImGui::Text("fast Phong  %s", FormatValueCompact(e->result, 7).c_str());
            ImGui::Text("exact Phong %s  (%s)", FormatValueCompact(*exact, 7).c_str(), source);
            ImGui::TextColored(err > 1.0 / 255.0 ? ImVec4(1, 0.4f, 0.4f, 1) : ImVec4(0.5f, 0.9f, 0.5f, 1),
                               "error       %.3g", err);
            ImGui::PopFont();
        } else {
            ImGui::TextDisabled("exact Phong: rendered with every method after the scene settles");
        }
    }
    if (!e->note.empty()) ImGui::TextDisabled("%s", e->note.c_str());
    ImGui::Spacing();
    OperandTable(*e, hide);
    ImGui::End();
}

}  // namespace shadelab::app
