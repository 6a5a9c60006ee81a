#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "app/equation_text.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {
constexpr const char* kSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr const char* kSansBold = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
constexpr const char* kMono = "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";
}  // namespace

Fonts& UiFonts() {
    static Fonts fonts;
    return fonts;
}

bool BeginPanel(const char* title, const PanelRect& r, ImGuiWindowFlags extra) {
    ImGui::SetNextWindowPos(ImVec2(r.x, r.y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(r.w, r.h), ImGuiCond_Always);
    return ImGui::Begin(title, nullptr,
                        ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                            ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus | extra);
}

void LoadFonts(AppState& s, float scale) {
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    Fonts& f = UiFonts();
    f = Fonts{};
    f.scale = scale;
    // Latin-1, Greek, punctuation, super/subscripts, arrows and the math operators.
    static const ImWchar kRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x206F, 0x2070, 0x209F,
                                      0x2190, 0x21FF, 0x2200, 0x22FF, 0x25A0, 0x25FF, 0};
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(kSans, ec) && fs::exists(kMono, ec)) {
        f.ui = io.Fonts->AddFontFromFileTTF(kSans, 15.0f * scale, nullptr, kRanges);
        f.mono = io.Fonts->AddFontFromFileTTF(kMono, 14.0f * scale, nullptr, kRanges);
        f.big = io.Fonts->AddFontFromFileTTF(fs::exists(kSansBold, ec) ? kSansBold : kSans, 18.0f * scale,
                                             nullptr, kRanges);
    }
    if (f.ui && f.mono && f.big) {
        s.unicode_font = true;
    } else {
        ImFontConfig cfg;
        cfg.SizePixels = 13.0f * scale;
        f.ui = f.mono = f.big = io.Fonts->AddFontDefault(&cfg);
        s.unicode_font = false;
    }
    io.FontDefault = f.ui;
}

void ApplyStyle(float scale) {
    ImGuiStyle& st = ImGui::GetStyle();
    st = ImGuiStyle();
    ImGui::StyleColorsDark();
    st.WindowRounding = 0.0f;
    st.FrameRounding = 3.0f;
    st.GrabRounding = 3.0f;
    st.TabRounding = 3.0f;
    st.WindowBorderSize = 1.0f;
    st.FramePadding = ImVec2(6, 3);
    st.ItemSpacing = ImVec2(7, 5);
    st.WindowPadding = ImVec2(8, 6);
    st.ScrollbarSize = 12.0f;
    ImVec4* c = st.Colors;
    // Panels tile the whole window, so their background is the cleared framebuffer (kClearColor in
    // app.cpp): with alpha 0 ImGui draws no background quads, and llvmpipe is spared ~1M blended
    // pixels a frame (measured: a full-window background costs ~9 ms of CPU per frame).
    c[ImGuiCol_WindowBg] = ImVec4(0.11f, 0.12f, 0.14f, 0.0f);
    c[ImGuiCol_ChildBg] = ImVec4(0.09f, 0.10f, 0.12f, 0.0f);
    c[ImGuiCol_PopupBg] = ImVec4(0.13f, 0.14f, 0.17f, 0.97f);
    c[ImGuiCol_TitleBg] = ImVec4(0.16f, 0.18f, 0.22f, 1.0f);
    c[ImGuiCol_TitleBgActive] = ImVec4(0.18f, 0.24f, 0.34f, 1.0f);
    c[ImGuiCol_MenuBarBg] = ImVec4(0.14f, 0.15f, 0.18f, 1.0f);
    c[ImGuiCol_Header] = ImVec4(0.22f, 0.30f, 0.42f, 1.0f);
    c[ImGuiCol_HeaderHovered] = ImVec4(0.28f, 0.38f, 0.52f, 1.0f);
    c[ImGuiCol_Button] = ImVec4(0.20f, 0.26f, 0.36f, 1.0f);
    c[ImGuiCol_ButtonHovered] = ImVec4(0.28f, 0.38f, 0.52f, 1.0f);
    c[ImGuiCol_FrameBg] = ImVec4(0.17f, 0.19f, 0.23f, 1.0f);
    c[ImGuiCol_Tab] = ImVec4(0.16f, 0.20f, 0.27f, 1.0f);
    c[ImGuiCol_TabActive] = ImVec4(0.25f, 0.36f, 0.52f, 1.0f);
    c[ImGuiCol_TabHovered] = ImVec4(0.30f, 0.42f, 0.58f, 1.0f);
    c[ImGuiCol_PlotHistogram] = ImVec4(0.35f, 0.62f, 0.90f, 1.0f);
    st.ScaleAllSizes(scale);
}

std::string U(const AppState& s, const std::string& text) {
    return s.unicode_font ? text : AsciiFallback(text);
}

ImU32 ToU32(const Color& c, float alpha) {
    auto b = [](float v) { return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    return IM_COL32(b(c.x), b(c.y), b(c.z), b(alpha));
}

void ColorSwatch(const char* id, const Color& c, float size) {
    if (size <= 0.0f) size = ImGui::GetFrameHeight();
    ImGui::ColorButton(id, ImVec4(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f),
                                  std::clamp(c.z, 0.0f, 1.0f), 1.0f),
                       ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoAlpha, ImVec2(size, size));
}

std::string FormatColor(const Color& c) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", c.x, c.y, c.z);
    return buf;
}

void HelpMarker(const char* text) {
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
        ImGui::TextUnformatted(text);
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

void SectionTitle(const char* text) {
    ImGui::Spacing();
    ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1.0f), "%s", text);
    ImGui::Separator();
}

}  // namespace shadelab::app
