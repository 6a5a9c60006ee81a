// The raster view's picture, composed on the CPU before upload: the framebuffer with the
// replay's progress on it. Pixels the replay has already produced are shown as rendered; the
// rest are dimmed, so the replay is visible as it advances. No GL or ImGui here.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "app/app_state.h"

namespace shadelab::app {

// RGBA8 bytes, top row first, width x height of the framebuffer (empty when nothing rendered).
void ComposeViewImage(const AppState& s, std::vector<uint8_t>& rgba);
// While the replay stays on one polygon only the traced row changes: recomposes that row in an
// image from ComposeViewImage and returns its y (-1 when a full compose is needed).
int ComposeViewRow(const AppState& s, std::vector<uint8_t>& rgba);
// What the picture outside the traced row depends on.
struct ViewImageKey {
    const void* framebuffer = nullptr;
    const void* trace = nullptr;
    int32_t polygon = -1;
    bool dim = false;
    bool operator==(const ViewImageKey&) const = default;
};
ViewImageKey ViewKey(const AppState& s);
// The heat map |current - reference| (max channel) at s.heat_scale; empty without a reference.
void ComposeHeatImage(const AppState& s, std::vector<uint8_t>& rgba, int& width, int& height);

uint8_t ToByte(float v);
// The first operand among `names` with a scalar value.
std::optional<double> OperandNumber(const Event& e, std::initializer_list<const char*> names);

}  // namespace shadelab::app
