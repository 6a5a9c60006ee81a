#include "app/gl_util.h"

#include <GLFW/glfw3.h>  // includes GL/gl.h

namespace shadelab::app {

void UploadTexture(Texture& tex, int width, int height, const uint8_t* rgba) {
    const bool fresh = tex.id == 0 || tex.width != width || tex.height != height;
    if (tex.id == 0) {
        GLuint id = 0;
        glGenTextures(1, &id);
        tex.id = id;
    }
    glBindTexture(GL_TEXTURE_2D, tex.id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (fresh) {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        tex.width = width;
        tex.height = height;
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
}

void UploadTextureRow(Texture& tex, int y, const uint8_t* rgba_row) {
    if (!tex.id || y < 0 || y >= tex.height) return;
    glBindTexture(GL_TEXTURE_2D, tex.id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, y, tex.width, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba_row);
}

void DeleteTexture(Texture& tex) {
    if (tex.id) {
        GLuint id = tex.id;
        glDeleteTextures(1, &id);
    }
    tex = Texture{};
}

std::vector<uint8_t> ReadBackBuffer(int width, int height) {
    std::vector<uint8_t> px(size_t(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    for (size_t i = 3; i < px.size(); i += 4) px[i] = 255;
    return px;
}

}  // namespace shadelab::app
