// Mesa's llvmpipe, the production software OpenGL rasterizer, drawing the same scene as
// shadelab's scanline rasterizer, for `shadelab bench --llvmpipe` (issue 3: "measured side by side
// against llvmpipe rendering the same mesh at the same size with the same shading, one thread
// each").
//
// The context is EGL's surfaceless platform (no X server, no window): a 3.3 core context on
// llvmpipe, drawing into a float framebuffer (RGBA32F colour, 32-bit float depth) of the scene's
// size. The shaders evaluate shadelab's illumination model (shade/illumination.cpp) in GLSL,
// written out for the scene (its constants as literals, one block per light: the specialized
// shader a GL application would compile; a loop over uniform arrays made llvmpipe's Phong 3.7x
// slower):
//   flat     the model at each polygon's centroid with its face normal (the same as ours),
//            passed as `flat` attributes and evaluated in the vertex shader;
//   gouraud  the model at each vertex in the vertex shader, the colour interpolated (GL's
//            default: perspective-correct; `screen_space` asks for `noperspective`);
//   phong    world position and normal interpolated, the model per fragment.
// Polygons are fan-triangulated, back faces culled where shadelab culls them (closed meshes).
#pragma once

#include <memory>
#include <string>

#include "image/image.h"
#include "render/render.h"
#include "scene/scene.h"

namespace shadelab::llvmpipe {

class Renderer {
public:
    // Opens the context; one thread unless the caller set LP_NUM_THREADS (LP_NUM_THREADS=0:
    // llvmpipe rasterizes in the calling thread). Throws shadelab::Error with a one-line reason
    // when there is no EGL, no surfaceless platform or the driver is not llvmpipe.
    Renderer(int width, int height);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Uploads the scene's geometry for `shading` (flat, gouraud or phong) and compiles the
    // scene's shaders. Throws InputError for what the GLSL model does not cover (checkerboard materials,
    // orthographic cameras, more than 8 lights).
    void Load(const Scene& scene, Shading shading, bool screen_space = false);
    // One frame: clear, draw, glFinish. Returns its wall-clock milliseconds. The frame goes to
    // the float framebuffer (the one ReadBack reads), or with `rgba8` to an 8-bit RGBA one of the
    // same size (llvmpipe's fast path, for timing only).
    double DrawFrame(bool rgba8 = false);
    // The last frame read back: colour, and polygon 0 where a fragment was written (-1 elsewhere),
    // rows top first like shadelab's images. Depth is not read back (left at 1).
    Framebuffer ReadBack() const;

    std::string renderer_name() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string threads_note() const;   // "LP_NUM_THREADS=0 (one thread)" or what the user set
    size_t triangles() const;           // triangles drawn per frame

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace shadelab::llvmpipe
