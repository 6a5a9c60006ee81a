// The few GL calls the viewer makes itself (OpenGL 1.1 entry points, so no loader is needed):
// texture uploads and reading the window back for screenshots.
#pragma once

#include <cstdint>
#include <vector>

#include "app/app_state.h"

namespace shadelab::app {

// (Re)creates or updates `tex` with width x height RGBA8 pixels, top row first; nearest
// filtering so single pixels stay sharp when zoomed.
void UploadTexture(Texture& tex, int width, int height, const uint8_t* rgba);
// Replaces row y of `tex` (same size) with `width` RGBA8 pixels.
void UploadTextureRow(Texture& tex, int y, const uint8_t* rgba_row);
void DeleteTexture(Texture& tex);
// The back buffer as RGBA8, bottom row first (glReadPixels order), alpha forced to 255.
std::vector<uint8_t> ReadBackBuffer(int width, int height);

}  // namespace shadelab::app
