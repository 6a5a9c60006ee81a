#include "llvmpipe/llvmpipe.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "shade/illumination.h"

namespace shadelab::llvmpipe {

namespace {

constexpr int kMaxLights = 8;  // a shader of reasonable length

[[noreturn]] void Fail(const std::string& what) { throw std::runtime_error("llvmpipe: " + what); }

// A float as a GLSL literal that reads back as the same float.
std::string Lit(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9e", double(v));
    return buf;
}
std::string Lit(const Vec3& v) { return "vec3(" + Lit(v.x) + ", " + Lit(v.y) + ", " + Lit(v.z) + ")"; }

// The illumination model of shade/illumination.cpp (Illuminate, SampleLight, DirectTerms,
// AttenuationFactor) in GLSL, written out for this scene: its constants are literals and each
// light is its own block, as a GL application would specialize its shader (no uniform loop, no
// branch on the kind of light or on k_s = 0 for the shader compiler to keep).
std::string Model(const Scene& scene, const Material& m) {
    const Color ambient = AmbientTerm(m, scene.ambient);
    std::string s = "vec3 Unit(vec3 v) { float l = length(v); return l > 0.0 ? v / l : v; }\n"
                    "vec3 Illuminate(vec3 P, vec3 N) {\n";
    s += "    vec3 d = " + Lit(scene.camera.eye) + " - P;\n"
         "    float dl = length(d);\n"
         "    vec3 V = dl > 0.0 ? d / dl : " + Lit(glm::normalize(scene.camera.eye - scene.camera.target)) + ";\n"
         "    vec3 I = " + Lit(Vec3(ambient)) + ";\n";
    for (const Light& l : scene.lights) {
        s += "    {\n";
        if (l.kind == LightKind::Directional) {
            s += "        vec3 L = " + Lit(-l.direction) + ";\n        vec3 Il = " + Lit(Vec3(l.intensity)) + ";\n";
        } else {
            Vec3 pos = l.position;
            if (l.kind == LightKind::Area) pos += 0.5f * (l.edge_u + l.edge_v);  // as the rasterizer: its centre
            s += "        vec3 toLight = " + Lit(pos) + " - P;\n"
                 "        float dist = length(toLight);\n"
                 "        vec3 L = dist > 0.0 ? toLight / dist : vec3(0.0);\n"
                 "        vec3 Il = " + Lit(Vec3(l.intensity)) + ";\n";
            if (l.attenuation.enabled)
                s += "        float denom = " + Lit(l.attenuation.a0) + " + dist * (" + Lit(l.attenuation.a1) +
                     " + dist * " + Lit(l.attenuation.a2) + ");\n"
                     "        Il *= denom <= 1.0 ? 1.0 : 1.0 / denom;\n";
        }
        s += "        float NdotL = dot(N, L);\n"
             "        if (NdotL > 0.0) {\n"
             "            I += Il * (" + Lit(m.k_d) + " * NdotL) * " + Lit(Vec3(m.color)) + ";\n";
        if (m.k_s != 0.0f) {
            if (scene.specular == SpecularModel::Phong) {
                s += "            float base = max(dot(V, 2.0 * NdotL * N - L), 0.0);\n";
            } else {
                s += "            vec3 H = L + V;\n            float hl = length(H);\n"
                     "            float base = max(hl > 0.0 ? dot(N, H) / hl : 0.0, 0.0);\n";
            }
            s += "            float spec = " + (m.n == 0.0f ? std::string("1.0") : "pow(base, " + Lit(m.n) + ")") + ";\n"
                 "            I += Il * (" + Lit(m.k_s) + " * spec) * " + Lit(Vec3(m.specular_color)) + ";\n";
        }
        s += "        }\n    }\n";
    }
    s += "    return I;\n}\n";
    return s;
}

std::string VertexShader(Shading shading, bool screen_space, const std::string& model) {
    const std::string interp = screen_space ? "noperspective " : "";
    std::string s = "#version 330 core\nlayout(location = 0) in vec3 a_position;\n"
                    "layout(location = 1) in vec3 a_normal;\nuniform mat4 u_vp;\n";
    if (shading == Shading::Flat) {
        // a_position: the vertex; a_normal: the face normal; a_centroid: the face's centroid.
        s += model + "layout(location = 2) in vec3 a_centroid;\nflat out vec3 v_colour;\n"
             "void main() { v_colour = Illuminate(a_centroid, a_normal);"
             " gl_Position = u_vp * vec4(a_position, 1.0); }\n";
    } else if (shading == Shading::Gouraud) {
        s += model + interp + "out vec3 v_colour;\n"
             "void main() { v_colour = Illuminate(a_position, Unit(a_normal));"
             " gl_Position = u_vp * vec4(a_position, 1.0); }\n";
    } else {
        s += interp + "out vec3 v_P;\n" + interp + "out vec3 v_N;\n"
             "void main() { v_P = a_position; v_N = a_normal; gl_Position = u_vp * vec4(a_position, 1.0); }\n";
    }
    return s;
}

std::string FragmentShader(Shading shading, bool screen_space, const std::string& model) {
    const std::string interp = screen_space ? "noperspective " : "";
    std::string s = "#version 330 core\nout vec4 o_colour;\n";
    if (shading == Shading::Flat) {
        s += "flat in vec3 v_colour;\nvoid main() { o_colour = vec4(v_colour, 1.0); }\n";
    } else if (shading == Shading::Gouraud) {
        s += interp + "in vec3 v_colour;\nvoid main() { o_colour = vec4(v_colour, 1.0); }\n";
    } else {
        s += model + interp + "in vec3 v_P;\n" + interp + "in vec3 v_N;\n"
             "void main() { o_colour = vec4(Illuminate(v_P, Unit(v_N)), 1.0); }\n";
    }
    return s;
}

GLuint Compile(GLenum type, const std::string& source) {
    const GLuint sh = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(sh, 1, &text, nullptr);
    glCompileShader(sh);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {};
        glGetShaderInfoLog(sh, sizeof log, nullptr, log);
        glDeleteShader(sh);
        Fail(std::string("shader does not compile: ") + log);
    }
    return sh;
}

}  // namespace

struct Renderer::Impl {
    int width = 0, height = 0;
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    GLuint fbo = 0, colour = 0, depth = 0;
    GLuint fbo8 = 0, colour8 = 0, depth8 = 0;  // the 8-bit target
    GLuint program = 0, vao = 0;
    std::vector<GLuint> buffers;
    GLsizei vertex_count = 0;
    bool indexed = false;
    std::string threads;

    void ReleaseScene() {
        if (program) glDeleteProgram(program);
        if (vao) glDeleteVertexArrays(1, &vao);
        if (!buffers.empty()) glDeleteBuffers(GLsizei(buffers.size()), buffers.data());
        program = 0;
        vao = 0;
        buffers.clear();
    }
};

Renderer::Renderer(int width, int height) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.width = width;
    m.height = height;
    // One thread, and llvmpipe whatever else Mesa could pick: set before the driver loads.
    if (const char* t = std::getenv("LP_NUM_THREADS")) {
        m.threads = std::string("LP_NUM_THREADS=") + t + " (set by the caller)";
    } else {
        setenv("LP_NUM_THREADS", "0", 1);
        m.threads = "LP_NUM_THREADS=0 (one thread: llvmpipe rasterizes in the calling thread)";
    }
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);

    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) Fail("EGL has no eglGetPlatformDisplayEXT (is libegl-mesa0 installed?)");
    m.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (m.display == EGL_NO_DISPLAY || !eglInitialize(m.display, &major, &minor))
        Fail("no EGL surfaceless display (is libegl-mesa0 installed?)");
    if (!eglBindAPI(EGL_OPENGL_API)) Fail("EGL cannot bind desktop OpenGL");
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    m.context = eglCreateContext(m.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (m.context == EGL_NO_CONTEXT) Fail("EGL cannot create an OpenGL 3.3 core context");
    if (!eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, m.context))
        Fail("EGL cannot make the context current without a surface");
    const std::string name = renderer_name();
    if (name.find("llvmpipe") == std::string::npos) Fail("the OpenGL renderer is '" + name + "', not llvmpipe");

    auto target = [&](GLuint& fbo, GLuint& colour, GLuint& depth, GLenum format) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &colour);
        glBindRenderbuffer(GL_RENDERBUFFER, colour);
        glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            Fail("a framebuffer of " + std::to_string(width) + "x" + std::to_string(height) + " is not complete");
    };
    target(m.fbo8, m.colour8, m.depth8, GL_RGBA8);
    target(m.fbo, m.colour, m.depth, GL_RGBA32F);
    glViewport(0, 0, width, height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);  // shadelab's z-buffer: nearer than what is there
    glClearDepth(1.0);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
}

Renderer::~Renderer() {
    Impl& m = *impl_;
    if (m.context != EGL_NO_CONTEXT) {
        m.ReleaseScene();
        if (m.fbo) glDeleteFramebuffers(1, &m.fbo);
        if (m.colour) glDeleteRenderbuffers(1, &m.colour);
        if (m.depth) glDeleteRenderbuffers(1, &m.depth);
        if (m.fbo8) glDeleteFramebuffers(1, &m.fbo8);
        if (m.colour8) glDeleteRenderbuffers(1, &m.colour8);
        if (m.depth8) glDeleteRenderbuffers(1, &m.depth8);
        eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(m.display, m.context);
    }
    if (m.display != EGL_NO_DISPLAY) eglTerminate(m.display);
}

std::string Renderer::renderer_name() const {
    const GLubyte* s = glGetString(GL_RENDERER);
    return s ? reinterpret_cast<const char*>(s) : "unknown";
}

std::string Renderer::threads_note() const { return impl_->threads; }

size_t Renderer::triangles() const { return size_t(impl_->vertex_count / 3); }

void Renderer::Load(const Scene& scene, Shading shading, bool screen_space) {
    Impl& m = *impl_;
    if (shading != Shading::Flat && shading != Shading::Gouraud && shading != Shading::Phong)
        throw InputError("--llvmpipe", "llvmpipe draws flat, gouraud and phong, not " + std::string(ShadingName(shading)));
    if (scene.camera.projection != Projection::Perspective)
        throw InputError(scene.name, "the llvmpipe comparison takes perspective cameras only");
    if (scene.lights.size() > size_t(kMaxLights))
        throw InputError(scene.name, "the llvmpipe comparison takes at most 8 lights");
    if (scene.objects.size() != 1) throw InputError(scene.name, "the llvmpipe comparison takes one object");
    const Object& obj = scene.objects[0];
    if (obj.material.checker) throw InputError(scene.name, "the llvmpipe comparison has no checkerboard materials");
    const Mesh& mesh = obj.mesh;
    m.ReleaseScene();

    // Geometry: flat gets every triangle's own vertices (its face's normal and centroid on each);
    // Gouraud and Phong share vertices, with the fan triangles as indices.
    std::vector<float> position, normal, centroid;
    std::vector<uint32_t> index;
    const bool has_normals = mesh.normals.size() == mesh.positions.size();
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        const uint32_t* c = mesh.FaceBegin(f);
        const uint32_t n = mesh.FaceSize(f);
        if (shading == Shading::Flat) {
            Vec3 mid(0.0f);
            for (uint32_t i = 0; i < n; ++i) mid += mesh.positions[c[i]];
            mid /= float(n);
            const Vec3 N = FaceNormal(mesh, f);  // the rasterizer's flat normal
            for (uint32_t i = 1; i + 1 < n; ++i)
                for (uint32_t k : {c[0], c[i], c[i + 1]}) {
                    const Vec3& p = mesh.positions[k];
                    position.insert(position.end(), {p.x, p.y, p.z});
                    normal.insert(normal.end(), {N.x, N.y, N.z});
                    centroid.insert(centroid.end(), {mid.x, mid.y, mid.z});
                }
        } else {
            for (uint32_t i = 1; i + 1 < n; ++i) index.insert(index.end(), {c[0], c[i], c[i + 1]});
        }
    }
    if (shading != Shading::Flat) {
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const Vec3& p = mesh.positions[v];
            const Vec3 N = has_normals ? mesh.normals[v] : Vec3(0.0f);
            position.insert(position.end(), {p.x, p.y, p.z});
            normal.insert(normal.end(), {N.x, N.y, N.z});
        }
    }
    glGenVertexArrays(1, &m.vao);
    glBindVertexArray(m.vao);
    auto attribute = [&](GLuint location, const std::vector<float>& data) {
        GLuint b = 0;
        glGenBuffers(1, &b);
        m.buffers.push_back(b);
        glBindBuffer(GL_ARRAY_BUFFER, b);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
        glEnableVertexAttribArray(location);
        glVertexAttribPointer(location, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    };
    attribute(0, position);
    attribute(1, normal);
    if (shading == Shading::Flat) attribute(2, centroid);
    m.indexed = shading != Shading::Flat;
    if (m.indexed) {
        GLuint b = 0;
        glGenBuffers(1, &b);
        m.buffers.push_back(b);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(index.size() * sizeof(uint32_t)), index.data(),
                     GL_STATIC_DRAW);
        m.vertex_count = GLsizei(index.size());
    } else {
        m.vertex_count = GLsizei(position.size() / 3);
    }

    const std::string model = Model(scene, obj.material);
    const GLuint vs = Compile(GL_VERTEX_SHADER, VertexShader(shading, screen_space, model));
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, FragmentShader(shading, screen_space, model));
    m.program = glCreateProgram();
    glAttachShader(m.program, vs);
    glAttachShader(m.program, fs);
    glLinkProgram(m.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(m.program, GL_LINK_STATUS, &ok);
    if (!ok) Fail("shader program does not link");
    glUseProgram(m.program);

    // The camera (the model's constants are in the shader's text).
    const float aspect = float(m.width) / float(m.height);
    const Mat4 vp = scene.camera.ProjectionMatrix(aspect) * scene.camera.ViewMatrix();
    glUniformMatrix4fv(glGetUniformLocation(m.program, "u_vp"), 1, GL_FALSE, &vp[0][0]);
    if (obj.closed) glEnable(GL_CULL_FACE);  // where the rasterizer culls by default
    else glDisable(GL_CULL_FACE);
    glClearColor(scene.background.r, scene.background.g, scene.background.b, 0.0f);  // alpha 0: not covered
    if (glGetError() != GL_NO_ERROR) Fail("OpenGL reported an error while loading the scene");
}

double Renderer::DrawFrame(bool rgba8) {
    Impl& m = *impl_;
    glBindFramebuffer(GL_FRAMEBUFFER, rgba8 ? m.fbo8 : m.fbo);
    const auto start = std::chrono::steady_clock::now();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (m.indexed) glDrawElements(GL_TRIANGLES, m.vertex_count, GL_UNSIGNED_INT, nullptr);
    else glDrawArrays(GL_TRIANGLES, 0, m.vertex_count);
    glFinish();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Framebuffer Renderer::ReadBack() const {
    const Impl& m = *impl_;
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    std::vector<float> rgba(size_t(m.width) * size_t(m.height) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_FLOAT, rgba.data());
    Framebuffer fb(m.width, m.height, Color(0.0f));
    for (int y = 0; y < m.height; ++y) {
        const float* row = rgba.data() + size_t(m.height - 1 - y) * size_t(m.width) * 4;  // GL: bottom row first
        for (int x = 0; x < m.width; ++x) {
            const size_t i = size_t(y) * size_t(m.width) + size_t(x);
            fb.color.pixels[i] = Color(row[4 * x], row[4 * x + 1], row[4 * x + 2]);
            fb.polygon[i] = row[4 * x + 3] > 0.5f ? 0 : -1;
        }
    }
    return fb;
}

}  // namespace shadelab::llvmpipe
