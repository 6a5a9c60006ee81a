// Ray paths: the picked pixel's ray tree in a small 3D view of the scene (orbit camera, drawn
// with ImGui draw lists: the segments are projected here), primary, shadow, reflection and
// refraction rays in distinct colours, blocked shadow rays marked; then every ray listed with
// its contribution, and the ray-traced colour beside the rasterized one.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "app/actions.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {

ImU32 RayColor(RayKind k) {
    switch (k) {
        case RayKind::Primary: return IM_COL32(255, 255, 255, 255);
        case RayKind::Shadow: return IM_COL32(255, 220, 80, 255);
        case RayKind::Reflection: return IM_COL32(90, 200, 255, 255);
        case RayKind::Refraction: return IM_COL32(230, 110, 255, 255);
    }
    return IM_COL32(200, 200, 200, 255);
}

void OrbitView(AppState& s, const RayTree* tree) {
    const Scene& sc = *s.scene;
    Bounds b;
    bool first = true;
    for (const Object& o : sc.objects) {
        if (o.mesh.positions.empty()) continue;
        const Bounds ob = ComputeBounds(o.mesh);
        if (first) b = ob;
        else { b.min = glm::min(b.min, ob.min); b.max = glm::max(b.max, ob.max); }
        first = false;
    }
    Vec3 centre = b.Center();
    float radius = std::max(0.5f * glm::length(b.max - b.min), 0.5f);
    // The whole scene: fit the eye and the lights too, so the primary and shadow rays are seen
    // whole. The rays: fit where the tree's rays start and hit beyond the primary's origin (the
    // eye), so that a glass ball's refractions are not a speck in a scene-sized view; the eye,
    // the lights and escaping rays run out of the view.
    float reach = glm::length(sc.camera.eye - centre);
    for (const Light& l : sc.lights)
        if (l.kind != LightKind::Directional) reach = std::max(reach, glm::length(l.position - centre));
    const bool on_rays = s.orbit.frame_rays && tree && tree->nodes.size() > 0 && tree->nodes[0].hit;
    if (on_rays) {
        Bounds rb;
        rb.min = rb.max = tree->nodes[0].point;
        for (const RayNode& n : tree->nodes) {
            if (n.kind != RayKind::Primary) { rb.min = glm::min(rb.min, n.origin); rb.max = glm::max(rb.max, n.origin); }
            if (n.hit && n.kind != RayKind::Shadow) { rb.min = glm::min(rb.min, n.point); rb.max = glm::max(rb.max, n.point); }
        }
        centre = rb.Center();
        radius = std::max(0.5f * glm::length(rb.max - rb.min), 0.05f * radius);
        reach = 0.0f;
        if (s.orbit.framed_x != tree->x || s.orbit.framed_y != tree->y) s.orbit.distance = 0.0f;  // a new pick
        s.orbit.framed_x = tree->x;
        s.orbit.framed_y = tree->y;
    }
    if (s.orbit.distance <= 0.0f) {
        s.orbit.distance = std::max(3.2f * radius, reach * 2.3f);
        const Vec3 d = glm::normalize(sc.camera.eye - centre);
        s.orbit.yaw = std::atan2(d.x, d.z) + 0.7f;
        s.orbit.pitch = std::asin(std::clamp(d.y, -1.0f, 1.0f)) + 0.35f;
    }

    ImGui::TextDisabled("frame:");
    ImGui::SameLine();
    if (ImGui::RadioButton("rays", s.orbit.frame_rays)) { s.orbit.frame_rays = true; s.orbit.distance = 0.0f; }
    ImGui::SameLine();
    if (ImGui::RadioButton("scene", !s.orbit.frame_rays)) { s.orbit.frame_rays = false; s.orbit.distance = 0.0f; }
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size(ImGui::GetContentRegionAvail().x, Px(240.0f));
    ImGui::InvisibleButton("orbit", size);
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(0, 1.0f)) {
        s.orbit.yaw -= io.MouseDelta.x * 0.01f;
        s.orbit.pitch = std::clamp(s.orbit.pitch + io.MouseDelta.y * 0.01f, -1.5f, 1.5f);
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f)
        s.orbit.distance = std::clamp(s.orbit.distance * std::pow(0.88f, io.MouseWheel), 0.2f * radius, 50.0f * radius);

    const Vec3 eye = centre + s.orbit.distance * Vec3(std::cos(s.orbit.pitch) * std::sin(s.orbit.yaw),
                                                     std::sin(s.orbit.pitch),
                                                     std::cos(s.orbit.pitch) * std::cos(s.orbit.yaw));
    const Mat4 vp = glm::perspective(glm::radians(40.0f), size.x / size.y, 0.01f, 1000.0f) *
                    glm::lookAt(eye, centre, Vec3(0, 1, 0));
    auto project = [&](const Vec3& p, ImVec2& out) {
        const Vec4 c = vp * Vec4(p, 1.0f);
        if (c.w <= 1e-4f) return false;
        out = ImVec2(p0.x + (c.x / c.w * 0.5f + 0.5f) * size.x, p0.y + (0.5f - c.y / c.w * 0.5f) * size.y);
        return true;
    };
    auto segment = [&](const Vec3& a, const Vec3& c, ImU32 col, float thick) {
        ImVec2 pa, pc;
        if (project(a, pa) && project(c, pc)) ImGui::GetWindowDrawList()->AddLine(pa, pc, col, thick);
    };

    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), true);
    dl->AddRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(60, 66, 78, 255));
    // The scene as a light wireframe (at most ~3000 polygons drawn)
    size_t faces = 0;
    for (const Object& o : sc.objects) faces += o.mesh.FaceCount();
    const size_t stride = std::max<size_t>(1, faces / 3000);
    for (const Object& o : sc.objects) {
        const ImU32 wc = ToU32(0.6f * o.material.color + Color(0.1f), 0.28f);
        for (size_t f = 0; f < o.mesh.FaceCount(); f += stride) {
            const uint32_t* c = o.mesh.FaceBegin(f);
            const uint32_t n = o.mesh.FaceSize(f);
            for (uint32_t k = 0; k < n; ++k) segment(o.mesh.positions[c[k]], o.mesh.positions[c[(k + 1) % n]], wc, 1.0f);
        }
    }
    // Eye and lights
    ImVec2 q;
    if (project(sc.camera.eye, q)) {
        dl->AddCircleFilled(q, Px(4.0f), IM_COL32(255, 255, 255, 255));
        dl->AddText(ImVec2(q.x + Px(6), q.y - Px(8)), IM_COL32(230, 230, 230, 255), "eye");
    }
    for (size_t i = 0; i < sc.lights.size(); ++i) {
        if (sc.lights[i].kind == LightKind::Directional) continue;
        if (project(sc.lights[i].position, q)) {
            dl->AddCircleFilled(q, Px(5.0f), IM_COL32(255, 220, 80, 255));
            dl->AddText(ImVec2(q.x + Px(6), q.y - Px(8)), IM_COL32(255, 220, 80, 255), ("light " + std::to_string(i)).c_str());
        }
    }
    // The ray tree
    if (tree) {
        for (const RayNode& n : tree->nodes) {
            float len = n.hit ? n.t : radius * 1.5f;
            if (n.kind == RayKind::Shadow && n.light >= 0 && n.light < int(sc.lights.size()) && !n.hit)
                len = glm::length(sc.lights[size_t(n.light)].position - n.origin);
            const Vec3 end = n.hit ? n.point : n.origin + glm::normalize(n.direction) * len;
            const bool blocked = n.kind == RayKind::Shadow && n.visibility < 0.5f;
            segment(n.origin, end, blocked ? IM_COL32(255, 70, 70, 255) : RayColor(n.kind),
                    n.kind == RayKind::Primary ? 2.0f : 1.5f);
            if (n.hit && project(n.point, q)) dl->AddCircleFilled(q, Px(3.0f), RayColor(n.kind));
            if (blocked && n.hit && project(n.point, q)) {  // an X where the shadow ray is blocked
                const float r = Px(5.0f);
                dl->AddLine(ImVec2(q.x - r, q.y - r), ImVec2(q.x + r, q.y + r), IM_COL32(255, 70, 70, 255), Px(2.0f));
                dl->AddLine(ImVec2(q.x - r, q.y + r), ImVec2(q.x + r, q.y - r), IM_COL32(255, 70, 70, 255), Px(2.0f));
            }
        }
    }
    // Legend
    float lx = p0.x + Px(8);
    const float line_h = ImGui::GetTextLineHeight(), legend_y = p0.y + size.y - line_h - Px(2);
    const std::pair<ImU32, const char*> legend[] = {{RayColor(RayKind::Primary), "primary"},
                                                    {RayColor(RayKind::Shadow), "shadow"},
                                                    {RayColor(RayKind::Reflection), "reflect"},
                                                    {RayColor(RayKind::Refraction), "refract"},
                                                    {IM_COL32(255, 70, 70, 255), "blocked"}};
    for (const auto& [col, name] : legend) {
        const float mid = legend_y + 0.5f * line_h;
        dl->AddLine(ImVec2(lx, mid), ImVec2(lx + Px(12), mid), col, Px(2.0f));
        dl->AddText(ImVec2(lx + Px(15), legend_y), IM_COL32(200, 200, 200, 255), name);
        lx += Px(26) + ImGui::CalcTextSize(name).x;
    }
    {  // the hint on a dark plate, legible over the wireframe behind it
        const char* hint = "drag: orbit   wheel: zoom";
        const ImVec2 at(p0.x + 8, p0.y + 6), ts = ImGui::CalcTextSize(hint);
        dl->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + ts.x + 3, at.y + ts.y + 1), IM_COL32(20, 22, 28, 200));
        dl->AddText(at, IM_COL32(150, 150, 150, 255), hint);
    }
    dl->PopClipRect();
}

}  // namespace

void DrawRayPath(AppState& s) {
    if (!s.scene) return;
    const RayTree* tree = PickedRayTree(s);
    const auto raster = PickedRasterColor(s);
    const auto ray = MethodColor(s, Shading::Raytrace);
    if (raster) {
        ColorSwatch("raster", *raster);
        ImGui::SameLine();
        ImGui::Text("%s %s", std::string(ShadingName(s.options.shading)).c_str(), FormatColor(*raster).c_str());
    }
    if (ray && s.options.shading != Shading::Raytrace) {
        ColorSwatch("ray", *ray);
        ImGui::SameLine();
        ImGui::Text("raytrace %s", FormatColor(*ray).c_str());
        if (raster) {
            const Color d = *raster - *ray;
            ImGui::SameLine();
            ImGui::TextDisabled("diff %+.4f %+.4f %+.4f", d.x, d.y, d.z);
        }
    }
    OrbitView(s, tree);
    if (!tree) {
        ImGui::TextDisabled(s.pick_x < 0 ? "Pick a pixel to see its rays." : "The ray tree of this pixel is on its way "
                                                                            "(or the ray tracer has not recorded it).");
        return;
    }
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY |
                                  ImGuiTableFlags_SizingFixedFit;
    if (!ImGui::BeginTable("rays", 6, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) return;
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* h : {"#", "ray", "hit", "t", "contribution", "note"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    ImGui::PushFont(UiFonts().mono);
    for (const RayNode& n : tree->nodes) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%*s%d", n.depth * 2, "", n.id);
        ImGui::TableNextColumn();
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(RayColor(n.kind)));
        ImGui::TextUnformatted(std::string(RayKindName(n.kind)).c_str());
        ImGui::PopStyleColor();
        ImGui::TableNextColumn();
        if (n.kind == RayKind::Shadow) ImGui::TextUnformatted(n.visibility >= 0.5f ? "light" : "blocked");
        else if (n.hit) ImGui::Text("obj %d", n.object);
        else ImGui::TextUnformatted("miss");
        ImGui::TableNextColumn();
        if (n.hit) ImGui::Text("%.3f", n.t);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(FormatColor(n.contribution).c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(n.note.c_str());
    }
    ImGui::PopFont();
    ImGui::EndTable();
}

}  // namespace shadelab::app
