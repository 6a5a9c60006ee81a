// Active edge table at the traced scanline: every edge the replay has set up or stepped so far,
// with its x, its increment, its interpolated value and that value's increment; the edge being
// stepped is highlighted.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/equation_text.h"
#include "app/panels.h"
#include "app/view_image.h"

namespace shadelab::app {

namespace {
// The operands of an event as "name value" pairs on one line.
std::string Compact(const Event& e, size_t max_ops = 8) {
    std::string out;
    const std::vector<Operand> ops = e.AllOperands();
    for (size_t i = 0; i < ops.size() && i < max_ops; ++i) {
        if (i) out += "  ";
        out += ops[i].name + " " + FormatValue(ops[i].value, 4);
    }
    if (ops.size() > max_ops) out += "  ...";
    return out;
}
std::string Num(const Event* e, std::initializer_list<const char*> names, int digits = 5) {
    if (!e) return "";
    for (const char* n : names)
        if (const Operand* o = e->Find(n)) return FormatValueCompact(o->value, digits);
    return "";
}
}  // namespace

void DrawEdgeTable(AppState& s) {
    const std::vector<ActiveEdge> edges = s.replay.ActiveEdges();
    const int32_t poly = s.replay.CurrentPolygon();
    ImGui::Text("Scanline %d: %zu edges so far, polygon %d current", s.scanline, edges.size(), poly);
    HelpMarker("An edge enters the edge table when its polygon is set up (EdgeSetup) and is stepped to each "
               "scanline it spans (EdgeStep, Eq 14-41: x += 1/m, I += dI/dy). The row of the edge being "
               "stepped now is highlighted.");
    if (edges.empty()) {
        ImGui::TextDisabled("No edges recorded yet at this step.");
        return;
    }
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY |
                                  ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollX;
    if (!ImGui::BeginTable("aet", 7, flags, ImVec2(0, ImGui::GetContentRegionAvail().y * 0.62f))) return;
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* h : {"poly.edge", "y1 .. y2", "x", "dx/dy", "value", "d/dy", "incr-direct"})
        ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    ImGui::PushFont(UiFonts().mono);
    const ActiveEdge* current = nullptr;
    for (const ActiveEdge& a : edges) {
        ImGui::TableNextRow();
        if (a.current) {
            ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(90, 75, 20, 255));
            current = &a;
        } else if (a.polygon == poly) {
            ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(40, 48, 62, 255));
        } else {
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.6f, 0.6f, 0.6f, 1.0f));
        }
        ImGui::TableNextColumn();
        ImGui::Text("%d.%d", a.polygon, a.edge);
        ImGui::TableNextColumn();
        const Event* geo = a.setup ? a.setup : a.x_step;
        if (geo) ImGui::TextUnformatted((Num(geo, {"y1"}, 4) + ".." + Num(geo, {"y2"}, 4)).c_str());
        ImGui::TableNextColumn();
        if (a.x_step) ImGui::Text("%s %s", a.x_step->label.c_str(), FormatValue(a.x_step->result, 6).c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(Num(a.setup, {"dxdy"}, 4).c_str());
        ImGui::TableNextColumn();
        if (a.step) ImGui::Text("%s %s", a.step->label.c_str(), FormatValueCompact(a.step->result, 3).c_str());
        ImGui::TableNextColumn();
        std::string d = Num(a.setup, {"dIdy", "dNdy"}, 3);
        if (d.empty()) d = Num(a.step, {"dIdy", "dNdy", "dPdy"}, 3);
        ImGui::TextUnformatted(d.c_str());
        ImGui::TableNextColumn();
        if (a.step && a.step->has_direct) {
            double diff = 0.0;
            for (int c = 0; c < a.step->result.dim; ++c)
                diff = std::max(diff, std::fabs(a.step->result[c] - a.step->direct[c]));
            ImGui::Text("%.2g", diff);
        }
        if (!a.current && a.polygon != poly) ImGui::PopStyleColor();
    }
    ImGui::PopFont();
    ImGui::EndTable();
    // The whole record of the highlighted edge
    const ActiveEdge* show = current;
    if (!show)
        for (const ActiveEdge& a : edges)
            if (a.polygon == poly) show = &a;
    if (show) {
        ImGui::Text("Polygon %d edge %d", show->polygon, show->edge);
        ImGui::PushTextWrapPos(0.0f);
        ImGui::PushFont(UiFonts().mono);
        if (show->setup) ImGui::Text("setup: %s", Compact(*show->setup).c_str());
        for (const Event* st : {show->x_step, show->step})
            if (st) ImGui::Text("at y %d: %s = %s   %s", st->y, st->label.c_str(), FormatValue(st->result).c_str(),
                                Compact(*st).c_str());
        ImGui::PopFont();
        ImGui::PopTextWrapPos();
    }
}

}  // namespace shadelab::app
