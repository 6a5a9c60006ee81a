// Shading properties of the rasterizer: flat is constant per polygon, Gouraud reproduces the
// vertex intensities, Phong on a plane with one normal is flat, screen-space and
// perspective-correct interpolation agree under an orthographic camera, degenerate input is
// skipped and counted, and the image is bit-identical for any thread count and with the
// recorder on.
#include <gtest/gtest.h>

#include <cstring>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

#include "core/error.h"
#include "raster/pixel_shader.h"
#include "raster/raster_internal.h"  // SpecPower
#include "raster_test_scenes.h"
#include "scene/generators.h"
#include "scene/scene_loader.h"
#include "shade/illumination.h"

namespace shadelab {
namespace {

using testing::AddPixelPolygon;
using testing::DiffuseOnly;
using testing::MeshObjectOf;
using testing::NormalForIntensity;
using testing::PixelScene;
using testing::SameFramebuffer;

RenderOptions Opts(Shading s, int w = 0, int h = 0) {
    RenderOptions o;
    o.shading = s;
    o.width = w;
    o.height = h;
    return o;
}

TEST(RasterFlat, ConstantOverEachPolygon) {
    Scene scene = BenchSphere(16);
    RenderResult r = Render(scene, Opts(Shading::Flat, 160, 160));
    std::map<int32_t, Color> seen;
    size_t pixels = 0, mismatched = 0;
    for (size_t i = 0; i < r.framebuffer.polygon.size(); ++i) {
        const int32_t id = r.framebuffer.polygon[i];
        if (id < 0) continue;
        ++pixels;
        auto [it, fresh] = seen.emplace(id, r.framebuffer.color.pixels[i]);
        if (!fresh && it->second != r.framebuffer.color.pixels[i]) ++mismatched;
    }
    EXPECT_GT(pixels, 5000u);
    EXPECT_GT(seen.size(), 25u);  // about a third of the 128 faces face a camera at distance 3
    EXPECT_EQ(mismatched, 0u);
}

TEST(RasterFlat, IntensityIsTheModelAtTheCentroid) {
    // One square, the light straight on: I = k_d N.L with the face normal (0, 0, 1) = 1.
    Scene scene = PixelScene(64, 64);
    Mesh mesh;
    AddPixelPolygon(mesh, 64, 64, {{8, 8}, {8, 40}, {40, 40}, {40, 8}}, std::vector<Vec3>(4, NormalForIntensity(0.3f)));
    scene.objects.push_back(MeshObjectOf(mesh, DiffuseOnly()));
    RenderResult r = Render(scene, Opts(Shading::Flat));
    // Pixel centres 8.5 .. 39.5 are inside: 32 x 32 pixels.
    EXPECT_EQ(r.stats.pixels_shaded, 32u * 32u);
    EXPECT_FLOAT_EQ(r.framebuffer.color.at(20, 20).r, 1.0f);  // face normal, not vertex normals
}

// Gouraud at a pixel whose centre is exactly a vertex (the top-left vertex of a triangle with
// a horizontal top edge and a vertical left edge, so the sample belongs to it by the top-left
// rule) equals that vertex's intensity; the other pixels lie between the vertex values.
TEST(RasterGouraud, EqualsVertexIntensitiesAtVertexPixels) {
    Scene scene = PixelScene(128, 128);
    Mesh mesh;
    const float I[3][3] = {{0.9f, 0.2f, 0.5f}, {0.35f, 0.8f, 0.1f}, {0.6f, 0.45f, 0.95f}};
    // Three separate triangles; in each, the vertex whose intensity we test sits at a pixel
    // centre with the triangle to its lower right.
    const Vec2 corner[3] = {{10.5f, 10.5f}, {60.5f, 20.5f}, {20.5f, 70.5f}};
    for (int t = 0; t < 3; ++t) {
        const Vec2 a = corner[t], b = a + Vec2(40.0f, 0.0f), c = a + Vec2(0.0f, 40.0f);
        AddPixelPolygon(mesh, 128, 128, {a, c, b},
                        {NormalForIntensity(I[t][0]), NormalForIntensity(I[t][2]), NormalForIntensity(I[t][1])});
    }
    scene.objects.push_back(MeshObjectOf(mesh, DiffuseOnly()));
    RenderResult r = Render(scene, Opts(Shading::Gouraud));
    for (int t = 0; t < 3; ++t) {
        const int x = int(corner[t].x), y = int(corner[t].y);
        // The vertex intensity is the model at that vertex: N.z (within the normal's rounding).
        EXPECT_NEAR(r.framebuffer.color.at(x, y).r, I[t][0], 1e-6) << "triangle " << t;
        // Along the top edge (y = vertex row) Eq 14-39 interpolates I_a -> I_b linearly:
        // at x = a + 20 (pixel centre a.x + 20): I = I_a + 20/40 (I_b - I_a).
        EXPECT_NEAR(r.framebuffer.color.at(x + 20, y).r, I[t][0] + 0.5f * (I[t][1] - I[t][0]), 1e-5);
        // Down the left edge: I = I_a + 20/40 (I_c - I_a).
        EXPECT_NEAR(r.framebuffer.color.at(x, y + 20).r, I[t][0] + 0.5f * (I[t][2] - I[t][0]), 1e-5);
    }
}

// Phong with k_s = 0 on a planar polygon whose vertex normals all equal the face normal, under
// a directional light, is flat: N.L is the same everywhere.
TEST(RasterPhong, PlanarEqualNormalsWithoutSpecularIsFlat) {
    Scene scene = PixelScene(96, 96);
    scene.ambient = Color(0.2f);
    scene.lights[0].direction = glm::normalize(Vec3(0.3f, -0.4f, -1.0f));
    Material m = DiffuseOnly();
    m.k_a = 0.3f;
    m.color = Color(0.9f, 0.6f, 0.3f);
    Mesh mesh;
    // A tilted planar pentagon: z varies with x, its normal is the face normal.
    std::vector<Vec2> px = {{10, 30}, {50, 8}, {88, 30}, {70, 85}, {25, 85}};
    std::vector<Vec3> normals(px.size(), glm::normalize(Vec3(-0.5f, 0.0f, 1.0f)));
    std::vector<uint32_t> idx;
    for (size_t i = 0; i < px.size(); ++i) {
        Vec3 p = testing::PixelToWorld(px[i].x, px[i].y, 96, 96);
        p.z = 0.5f * p.x / 48.0f;  // plane z = x/96: normal (-1/96, 0, 1) ~ direction of (-0.5, 0, 48)
        idx.push_back(uint32_t(mesh.positions.size()));
        mesh.positions.push_back(p);
    }
    mesh.AddFace(idx.data(), idx.size());
    ComputeFaceNormals(mesh);
    const Vec3 face_N = mesh.face_normals[0];
    mesh.normals.assign(px.size(), face_N);
    Object o = MeshObjectOf(mesh, m);
    scene.objects.push_back(o);
    RenderResult flat = Render(scene, Opts(Shading::Flat));
    RenderResult phong = Render(scene, Opts(Shading::Phong));
    ASSERT_GT(flat.stats.pixels_shaded, 2000u);
    EXPECT_EQ(flat.stats.pixels_shaded, phong.stats.pixels_shaded);
    double max_diff = 0.0;
    for (size_t i = 0; i < flat.framebuffer.color.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            max_diff = std::max(max_diff, double(std::abs(flat.framebuffer.color.pixels[i][c] -
                                                          phong.framebuffer.color.pixels[i][c])));
    // Renormalizing an interpolated unit normal: a few float ulps.
    EXPECT_LT(max_diff, 1e-6);
}

// Under an orthographic camera w = 1 everywhere, so perspective-correct interpolation (a/w over
// 1/w) is the screen-space interpolation: agreement to float rounding.
TEST(RasterInterpolation, ScreenAndPerspectiveAgreeUnderOrthographic) {
    Scene scene = BenchSphere(24);
    scene.camera.projection = Projection::Orthographic;
    scene.camera.ortho_height = 2.4f;
    for (Shading s : {Shading::Gouraud, Shading::Phong}) {
        RenderOptions o = Opts(s, 128, 128);
        RenderResult screen = Render(scene, o);
        o.interpolation = Interpolation::Perspective;
        RenderResult persp = Render(scene, o);
        ErrorStats e = CompareImages(screen.framebuffer.color, persp.framebuffer.color);
        EXPECT_LT(e.max_abs, 2e-6) << ShadingName(s);
        EXPECT_EQ(screen.framebuffer.polygon, persp.framebuffer.polygon);
    }
}

// Perspective-correct interpolation differs from screen-space under perspective (the point
// of the switch), but both stay close on a finely tessellated sphere.
TEST(RasterInterpolation, PerspectiveDiffersUnderPerspective) {
    Scene scene = BenchSphere(16);
    RenderOptions o = Opts(Shading::Gouraud, 128, 128);
    RenderResult screen = Render(scene, o);
    o.interpolation = Interpolation::Perspective;
    RenderResult persp = Render(scene, o);
    ErrorStats e = CompareImages(screen.framebuffer.color, persp.framebuffer.color);
    EXPECT_GT(e.max_abs, 1e-5);
    EXPECT_LT(e.max_abs, 0.05);
}

TEST(RasterDegenerate, NeverCrashesNeverNaNAndCounts) {
    const int W = 64, H = 64;
    Scene scene = PixelScene(W, H);
    Mesh mesh;
    const Vec3 N(0, 0, 1);
    const std::vector<Vec3> n3(3, N);
    auto add = [&](std::vector<Vec3> world) {
        std::vector<uint32_t> idx;
        for (const Vec3& p : world) {
            idx.push_back(uint32_t(mesh.positions.size()));
            mesh.positions.push_back(p);
            mesh.normals.push_back(N);
        }
        mesh.AddFace(idx.data(), idx.size());
    };
    auto W3 = [&](float x, float y) { return testing::PixelToWorld(x, y, W, H); };
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    add({W3(10, 10), W3(10, 10), W3(10, 10)});              // zero area: one point      -> degenerate
    add({W3(5, 5), W3(20, 20), W3(35, 35)});                // collinear                 -> degenerate
    add({W3(5, 50), W3(30, 50), W3(60, 50)});               // horizontal line           -> degenerate
    add({W3(40.2f, 40.2f), W3(40.8f, 40.3f), W3(40.4f, 40.9f)});  // inside one pixel: 1 sample
    add({W3(2, 2), W3(30, 2), W3(2, 30)});                  // horizontal edge y1 = y2 (Eq 14-38)
    add({W3(-500, -500), W3(-400, -500), W3(-450, -400)});  // off-screen               -> outside
    add({W3(-1e7f, -1e7f), W3(1e7f, -1e7f), W3(0, 1e7f)});  // coordinates of 1e7: covers all
    add({Vec3(nan, 0, 0), W3(1, 1), W3(5, 9)});             // NaN vertex                -> degenerate
    add({Vec3(inf, 0, 0), W3(1, 1), W3(5, 9)});             // infinite vertex           -> degenerate
    add({Vec3(0, -inf, 0), W3(1, 1), W3(5, 9)});
    ComputeFaceNormals(mesh);
    scene.objects.push_back(MeshObjectOf(mesh, DiffuseOnly()));
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        for (Interpolation interp : {Interpolation::Screen, Interpolation::Perspective}) {
            RenderOptions o = Opts(s);
            o.interpolation = interp;
            o.cull_backfaces = false;
            RenderResult r = Render(scene, o);
            EXPECT_FALSE(testing::AnyNaN(r.framebuffer.color)) << ShadingName(s);
            EXPECT_EQ(r.stats.degenerate_skipped, 6u) << ShadingName(s);
            EXPECT_EQ(r.stats.polygons_outside, 1u) << ShadingName(s);
            // The 1e7 triangle covers every pixel (the others are drawn first and nearer or
            // equal in depth: all z = 0, first wins).
            for (float d : r.framebuffer.depth) ASSERT_LT(d, 1.0f);
        }
    }
}

TEST(RasterDegenerate, HugeCoordinatesNearTheEye) {
    // A triangle crossing the near plane with far-away corners: clipped, finite, drawn.
    Scene scene = BenchSphere(8);
    Mesh mesh;
    for (Vec3 p : {Vec3(-1e7f, -1.0f, 2.95f), Vec3(1e7f, -1.0f, 2.95f), Vec3(0.0f, -1.0f, -1e7f)}) {
        mesh.positions.push_back(p);
        mesh.normals.push_back(Vec3(0, 1, 0));
    }
    mesh.AddFace({0, 1, 2});
    scene.objects.push_back(MeshObjectOf(mesh, DiffuseOnly()));
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        RenderOptions o = Opts(s, 64, 64);
        o.cull_backfaces = false;
        RenderResult r = Render(scene, o);
        EXPECT_FALSE(testing::AnyNaN(r.framebuffer.color)) << ShadingName(s);
        EXPECT_GE(r.stats.polygons_clipped, 1u);
        EXPECT_GT(r.stats.pixels_shaded, 500u);
    }
}

TEST(RasterDeterminism, BitIdenticalForAnyThreadCountAndWithRecorder) {
    Scene scene = BenchSphere(20);
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        for (SpanEval se : {SpanEval::Direct, SpanEval::Incremental}) {
            for (Interpolation in : {Interpolation::Screen, Interpolation::Perspective}) {
                RenderOptions o = Opts(s, 200, 150);
                o.span_eval = se;
                o.interpolation = in;
                o.threads = 1;
                RenderResult one = Render(scene, o);
                o.threads = 2;
                RenderResult two = Render(scene, o);
                o.threads = 3;
                RenderResult three = Render(scene, o);
                RenderResult traced;
                o.threads = 2;
                Trace t = RenderTrace(scene, o, Selection::Rect(20, 30, 150, 120), &traced);
                const std::string what = std::string(ShadingName(s)) + (se == SpanEval::Direct ? " direct" : " incremental") +
                                         (in == Interpolation::Screen ? " screen" : " perspective");
                EXPECT_TRUE(SameFramebuffer(one.framebuffer, two.framebuffer)) << what;
                EXPECT_TRUE(SameFramebuffer(one.framebuffer, three.framebuffer)) << what;
                EXPECT_TRUE(SameFramebuffer(one.framebuffer, traced.framebuffer)) << what;
                EXPECT_GT(t.events.size(), 100u) << what;
                EXPECT_EQ(one.stats.pixels_shaded, two.stats.pixels_shaded);
            }
        }
    }
}

// RenderInto renders in the memory of the frame it is given when the size matches, and the image
// is a fresh Render's whatever that memory held: here the last frame of another scene under
// another shading (different colours, depths and polygon ids everywhere), and a frame of another
// size (fresh memory). RenderTrace does the same with its result.
TEST(RasterDeterminism, RenderIntoReusesTheFramebufferAndDrawsTheSameImage) {
    const Scene sphere = BenchSphere(20);
    const Scene other = LoadScene("polyhedron", SceneOptions{});
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        const std::string what(ShadingName(s));
        const RenderResult fresh = Render(sphere, Opts(s, 200, 150));
        RenderResult frame;
        RenderInto(other, Opts(s == Shading::Flat ? Shading::Phong : Shading::Flat, 200, 150), frame);
        ASSERT_FALSE(SameFramebuffer(frame.framebuffer, fresh.framebuffer)) << what;
        const Color* memory = frame.framebuffer.color.pixels.data();
        const float* depth = frame.framebuffer.depth.data();
        RenderInto(sphere, Opts(s, 200, 150), frame);
        EXPECT_EQ(frame.framebuffer.color.pixels.data(), memory) << what;  // the same memory
        EXPECT_EQ(frame.framebuffer.depth.data(), depth) << what;
        EXPECT_TRUE(SameFramebuffer(frame.framebuffer, fresh.framebuffer)) << what;
        EXPECT_EQ(frame.stats.pixels_shaded, fresh.stats.pixels_shaded) << what;
        // Another size: fresh memory, the right image.
        RenderInto(sphere, Opts(s, 120, 90), frame);
        EXPECT_EQ(frame.framebuffer.width(), 120);
        EXPECT_EQ(frame.framebuffer.height(), 90);
        EXPECT_TRUE(SameFramebuffer(frame.framebuffer, Render(sphere, Opts(s, 120, 90)).framebuffer)) << what;
        // RenderTrace into a frame that holds another scene's image.
        RenderInto(other, Opts(Shading::Gouraud, 200, 150), frame);
        memory = frame.framebuffer.color.pixels.data();
        const Trace t = RenderTrace(sphere, Opts(s, 200, 150), Selection::Scanline(75), &frame);
        EXPECT_EQ(frame.framebuffer.color.pixels.data(), memory) << what;
        EXPECT_TRUE(SameFramebuffer(frame.framebuffer, fresh.framebuffer)) << what;
        EXPECT_GT(t.events.size(), 50u) << what;
    }
    // Bad options: the one-line InputError Render gives, and the frame is left as it was.
    {
        RenderResult kept;
        RenderInto(sphere, Opts(Shading::Gouraud, 64, 48), kept);
        const Color* memory = kept.framebuffer.color.pixels.data();
        RenderOptions bad = Opts(Shading::Gouraud, 64, 48);
        bad.threads = 1000;
        EXPECT_THROW(RenderInto(sphere, bad, kept), InputError);
        EXPECT_EQ(kept.framebuffer.color.pixels.data(), memory);
        EXPECT_TRUE(SameFramebuffer(kept.framebuffer, Render(sphere, Opts(Shading::Gouraud, 64, 48)).framebuffer));
    }
    // The ray tracer makes its own framebuffer: RenderInto gives Render's image all the same.
    RenderResult frame;
    RenderInto(sphere, Opts(Shading::Gouraud, 64, 48), frame);
    RenderInto(sphere, Opts(Shading::Raytrace, 64, 48), frame);
    EXPECT_TRUE(SameFramebuffer(frame.framebuffer, Render(sphere, Opts(Shading::Raytrace, 64, 48)).framebuffer));
}

// RenderStats::threads_used / threads_in_setup: the caller's thread always takes part; a pool
// thread only if it comes in time (core/worker_pool.h), so with two threads it is one or two. The
// second thread must take part in some of many back-to-back frames (each long enough for it to
// wake even on a loaded machine), or the two-thread frames would be one thread's.
TEST(RasterThreads, TheStatsSayWhichThreadsTookPart) {
    Scene scene = BenchSphere(16);
    RenderOptions o = Opts(Shading::Gouraud, 1024, 1024);
    o.threads = 1;
    RenderResult one = Render(scene, o);
    EXPECT_EQ(one.stats.threads, 1);
    EXPECT_EQ(one.stats.threads_used, 1);
    EXPECT_EQ(one.stats.threads_in_setup, 1);
    o.threads = 2;
    int both = 0;
    for (int i = 0; i < 50; ++i) {
        const RenderResult two = Render(scene, o);
        EXPECT_EQ(two.stats.threads, 2);
        EXPECT_GE(two.stats.threads_used, 1);
        EXPECT_LE(two.stats.threads_used, 2);
        EXPECT_GE(two.stats.threads_in_setup, 1);
        EXPECT_LE(two.stats.threads_in_setup, two.stats.threads_used);
        both += two.stats.threads_used == 2;
        if (i == 0) {
            EXPECT_TRUE(SameFramebuffer(one.framebuffer, two.framebuffer));
        }
    }
    EXPECT_GT(both, 0) << "the second thread took part in none of 50 frames";
    RenderResult traced;
    RenderTrace(scene, o, Selection::Scanline(512), &traced);  // trace mode runs on one thread
    EXPECT_EQ(traced.stats.threads_used, 1);
    o.shading = Shading::Raytrace;
    o.width = o.height = 64;
    const RenderResult rays = Render(scene, o);
    EXPECT_EQ(rays.stats.threads_used, 2);
    EXPECT_EQ(rays.stats.threads_in_setup, 2);
}

// The plain render takes the lane loops (four pixels at a time, the Phong shader on four or eight
// lanes) and a recorded pixel the scalar loop: recording every pixel of the frame must give the
// same bits. The sphere overfills an odd-sized frame, so spans end at the right edge (where the
// last group of four falls back to the scalar loop) and everywhere in between.
TEST(RasterDeterminism, LaneLoopsEqualTheRecordedScalarLoop) {
    Scene scene = BenchSphere(12);
    scene.camera.eye = Vec3(0.3f, 0.2f, 1.9f);  // the sphere fills the frame
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        for (Interpolation in : {Interpolation::Screen, Interpolation::Perspective}) {
            RenderOptions o = Opts(s, 61, 47);
            o.interpolation = in;
            RenderResult plain = Render(scene, o);
            RenderResult traced;
            Trace t = RenderTrace(scene, o, Selection::Rect(0, 0, 60, 46), &traced);
            const std::string what = std::string(ShadingName(s)) + (in == Interpolation::Screen ? " screen" : " perspective");
            EXPECT_TRUE(SameFramebuffer(plain.framebuffer, traced.framebuffer)) << what;
            EXPECT_GT(plain.stats.pixels_shaded, 61u * 47u * 9u / 10u) << what;  // the sphere fills the frame
            size_t pixel_events = 0;
            for (const Event& e : t.events) pixel_events += e.kind == EventKind::Pixel || e.kind == EventKind::FastPhongStep;
            EXPECT_GE(pixel_events, plain.stats.pixels_tested) << what;  // every pixel took the scalar loop
        }
    }
}

// The Phong shader's sixteen AVX-512 lanes, eight AVX2 lanes and four SSE2 lanes do the same
// arithmetic: the same image whichever the processor takes (SHADELAB_NO_AVX512 turns the
// AVX-512 path off, SHADELAB_NO_AVX2 both). On a processor without them the paths coincide and
// the test compares a path with itself.
// With AVX-512 or AVX2 each span is shaded in place by the shader's lane groups (two lights with
// Phong's V.R: the fused group; Blinn's N.H or four lights: the general one), on SSE2 queued for
// the passes: the same bits.
TEST(RasterDeterminism, Avx512Avx2AndSse2PhongLanesAgreeBitForBit) {
    Scene scene = BenchSphere(24);
    scene.lights.push_back(scene.lights[0]);
    scene.lights[1].position = Vec3(-3.0f, 1.0f, 2.0f);
    scene.lights[1].intensity = Color(0.3f, 0.5f, 0.9f);
    scene.lights[1].attenuation.enabled = true;
    scene.lights[1].attenuation.a1 = 0.2f;
    for (int variant = 0; variant < 3; ++variant) {
        const SpecularModel model = variant == 1 ? SpecularModel::Blinn : SpecularModel::Phong;
        scene.specular = model;
        if (variant == 2) {  // four lights, one of them directional: past the fused shader's two
            scene.lights.push_back(scene.lights[0]);
            scene.lights[2].position = Vec3(2.0f, -2.5f, 1.5f);
            scene.lights[2].intensity = Color(0.1f, 0.7f, 0.2f);
            Light sun;
            sun.kind = LightKind::Directional;
            sun.direction = glm::normalize(Vec3(0.3f, -1.0f, -0.5f));
            sun.intensity = Color(0.4f, 0.3f, 0.2f);
            scene.lights.push_back(sun);
        }
        RenderOptions o = Opts(Shading::Phong, 160, 120);
        unsetenv("SHADELAB_NO_AVX2");
        unsetenv("SHADELAB_NO_AVX512");
        RenderResult lanes16 = Render(scene, o);
        setenv("SHADELAB_NO_AVX512", "1", 1);
        RenderResult lanes8 = Render(scene, o);
        setenv("SHADELAB_NO_AVX2", "1", 1);
        RenderResult lanes4 = Render(scene, o);
        unsetenv("SHADELAB_NO_AVX2");
        unsetenv("SHADELAB_NO_AVX512");
        EXPECT_TRUE(SameFramebuffer(lanes16.framebuffer, lanes8.framebuffer)) << "variant " << variant;
        EXPECT_TRUE(SameFramebuffer(lanes8.framebuffer, lanes4.framebuffer)) << "variant " << variant;
        EXPECT_GT(lanes8.stats.pixels_shaded, 5000u);
        const raster::PixelShader shader(scene, scene.objects[0].material);
        EXPECT_EQ(shader.fused, variant == 0) << "variant " << variant;  // the fused group, or the general one
        EXPECT_TRUE(shader.vectorizable());
    }
}

// Flat, screen-space Gouraud and fast Phong spans take sixteen AVX-512 lanes where the processor
// has them, four SSE2 lanes otherwise: the same image either way, also where spans end at the
// row's end (the sphere pushed half out of the picture, odd widths) and where later polygons fail
// the depth test (back faces drawn too), and the same pixel counts. Phong with bench-sphere's one
// light is shaded in place on sixteen lanes (PhongSpanInPlaceAvx512) and on eight (AVX2,
// PhongSpanInPlaceAvx2), and queued in batches on four: the same image on all three,
// screen-space and perspective-correct.
TEST(RasterDeterminism, SixteenAndFourLaneSpansAgreeBitForBit) {
    Scene scene = BenchSphere(24);
    for (Vec3& P : scene.objects[0].mesh.positions) P.x += 0.9f;  // half out on the right
    const std::pair<Shading, Interpolation> cases[] = {
        {Shading::Flat, Interpolation::Screen},  {Shading::Gouraud, Interpolation::Screen},
        {Shading::FastPhong, Interpolation::Screen}, {Shading::Phong, Interpolation::Screen},
        {Shading::Phong, Interpolation::Perspective}};
    for (const auto& [s, interpolation] : cases) {
        for (bool cull : {true, false}) {
            RenderOptions o = Opts(s, 203, 157);
            o.cull_backfaces = cull;
            o.interpolation = interpolation;
            unsetenv("SHADELAB_NO_AVX512");
            RenderResult wide = Render(scene, o);
            setenv("SHADELAB_NO_AVX512", "1", 1);
            RenderResult narrow = Render(scene, o);
            setenv("SHADELAB_NO_AVX2", "1", 1);
            RenderResult four = Render(scene, o);  // (Phong: the four-lane queue; the others: as narrow)
            unsetenv("SHADELAB_NO_AVX2");
            unsetenv("SHADELAB_NO_AVX512");
            EXPECT_TRUE(SameFramebuffer(wide.framebuffer, narrow.framebuffer)) << ShadingName(s) << " cull " << cull;
            EXPECT_TRUE(SameFramebuffer(narrow.framebuffer, four.framebuffer)) << ShadingName(s) << " cull " << cull;
            EXPECT_EQ(narrow.stats.pixels_shaded, four.stats.pixels_shaded) << ShadingName(s);
            EXPECT_EQ(wide.stats.pixels_shaded, narrow.stats.pixels_shaded) << ShadingName(s);
            EXPECT_EQ(wide.stats.pixels_tested, narrow.stats.pixels_tested) << ShadingName(s);
            EXPECT_GT(wide.stats.pixels_shaded, 3000u);
            // The sphere reaches the right edge: some span ends in the row's last pixel.
            size_t last_column = 0;
            for (int y = 0; y < o.height; ++y) last_column += wide.framebuffer.polygon[size_t(y) * o.width + o.width - 1] >= 0;
            EXPECT_GT(last_column, 10u) << ShadingName(s);
            if (!cull) {
                EXPECT_GT(wide.stats.pixels_tested, wide.stats.pixels_shaded) << "back faces fail the z test";
            }
        }
    }
}

// A framebuffer's arrays start on 128-byte boundaries (two cache lines), whatever the size: the
// ray tracer's threads write neighbouring bands of rows, and a line holding pixels of two bands
// would pass between them (docs/bench.md, the sixteenth session).
TEST(RasterDeterminism, FramebufferArraysAreCacheLineAligned) {
    for (const auto& [w, h] : {std::pair{1024, 1024}, std::pair{33, 17}, std::pair{1, 1}}) {
        const Framebuffer fb = Framebuffer::Uninitialized(w, h);
        EXPECT_EQ(reinterpret_cast<uintptr_t>(fb.color.pixels.data()) % 128, 0u) << w << "x" << h;
        EXPECT_EQ(reinterpret_cast<uintptr_t>(fb.depth.data()) % 128, 0u) << w << "x" << h;
        EXPECT_EQ(reinterpret_cast<uintptr_t>(fb.polygon.data()) % 128, 0u) << w << "x" << h;
    }
}

// Short Phong spans are shaded sixteen lanes at a time together on AVX-512 (PhongPack: a pack
// of spans from one polygon or several, each on its own lanes), where AVX2 shades each on its own
// and SSE2 queues them: the same image and the same pixel counts. The hard case for a pack is
// two waiting spans on one pixel: here two finely tessellated spheres overlap (different
// materials, so different shaders) and back faces are drawn too, so that spans of later polygons
// cover pixels of spans still waiting, and depth tests must come in the polygons' order. In trace
// mode the pixels a polygon wrote (its PolygonEnd event) count its packed spans. (Dropping the
// pack's overlap test fails it.)
TEST(RasterDeterminism, PackedShortPhongSpansAgreeWithSpansShadedOneByOne) {
    Scene scene = BenchSphere(160);
    Object second = scene.objects[0];
    for (Vec3& P : second.mesh.positions) P = 0.7f * P + Vec3(0.35f, 0.2f, 0.3f);
    second.material.color = Color(0.3f, 0.8f, 0.4f);
    second.material.n = 7.0f;
    scene.objects.push_back(second);
    for (Interpolation in : {Interpolation::Screen, Interpolation::Perspective}) {
        for (bool cull : {true, false}) {
            RenderOptions o = Opts(Shading::Phong, 190, 150);
            o.cull_backfaces = cull;
            o.interpolation = in;
            const std::string what = std::string(InterpolationName(in)) + (cull ? " culled" : " back faces drawn");
            unsetenv("SHADELAB_NO_AVX2");
            unsetenv("SHADELAB_NO_AVX512");
            RenderResult packed = Render(scene, o);
            RenderResult traced;
            Trace t = RenderTrace(scene, o, Selection::Scanline(75), &traced);
            setenv("SHADELAB_NO_AVX512", "1", 1);
            RenderResult eight = Render(scene, o);
            setenv("SHADELAB_NO_AVX2", "1", 1);
            RenderResult queued = Render(scene, o);
            Trace t4 = RenderTrace(scene, o, Selection::Scanline(75));
            unsetenv("SHADELAB_NO_AVX2");
            unsetenv("SHADELAB_NO_AVX512");
            EXPECT_TRUE(SameFramebuffer(packed.framebuffer, eight.framebuffer)) << what;
            EXPECT_TRUE(SameFramebuffer(packed.framebuffer, queued.framebuffer)) << what;
            EXPECT_TRUE(SameFramebuffer(packed.framebuffer, traced.framebuffer)) << what;
            EXPECT_EQ(packed.stats.pixels_shaded, eight.stats.pixels_shaded) << what;
            EXPECT_EQ(packed.stats.pixels_shaded, queued.stats.pixels_shaded) << what;
            EXPECT_EQ(packed.stats.pixels_tested, eight.stats.pixels_tested) << what;
            if (!cull) {
                EXPECT_GT(packed.stats.pixels_tested, packed.stats.pixels_shaded + 2000) << "spans must overlap";
            }
            // Each polygon's pixel count, with its packed spans, as the four-lane queue counts it.
            std::map<int32_t, double> pixels, pixels4;
            for (const Event& e : t.events)
                if (e.kind == EventKind::PolygonEnd) pixels[e.polygon] = e.result[0];
            for (const Event& e : t4.events)
                if (e.kind == EventKind::PolygonEnd) pixels4[e.polygon] = e.result[0];
            EXPECT_GT(pixels.size(), 20u) << what;
            EXPECT_EQ(pixels, pixels4) << what;
        }
    }
}

// Fast Phong's per-pixel power for an exponent that is not an integer comes from PowTable: on
// sixteen lanes by two gathers from the table, on four lanes (and in the scalar loop) by
// PowTable::operator(). The two must give the table's bits. bench-sphere's n = 32 takes repeated
// squaring, so this test asks for other exponents, in the Taylor forms (whose specular term is
// raised per pixel on every triangle) and in the Quadratic form (where it is the highlight's
// split term: some triangles must have been split so for the test to mean anything). Without
// AVX-512 the two paths coincide. (Perturbing the gathers' interpolation by 1e-4 fails it.)
TEST(RasterDeterminism, FastPhongTablePowerAgreesOnSixteenAndFourLanes) {
    for (float n : {2.5f, 7.5f, 40.3f}) {
        Scene scene = BenchSphere(64);
        scene.objects[0].material.n = n;
        for (FastPhongForm form : {FastPhongForm::Vertex, FastPhongForm::Centroid, FastPhongForm::Quadratic}) {
            RenderOptions o = Opts(Shading::FastPhong, 512, 512);
            o.fast_phong = form;
            const std::string what = "n = " + std::to_string(n) + ", form " + std::string(FastPhongFormName(form));
            unsetenv("SHADELAB_NO_AVX512");
            RenderResult wide = Render(scene, o);
            setenv("SHADELAB_NO_AVX512", "1", 1);
            RenderResult narrow = Render(scene, o);
            unsetenv("SHADELAB_NO_AVX512");
            EXPECT_TRUE(SameFramebuffer(wide.framebuffer, narrow.framebuffer)) << what;
            EXPECT_EQ(wide.stats.fast_phong_accepted, narrow.stats.fast_phong_accepted) << what;
            EXPECT_GT(wide.stats.fast_phong_accepted, 50u) << what;
            if (form == FastPhongForm::Quadratic && n > 5.0f) {
                EXPECT_GT(wide.stats.fast_phong_highlight, 0u) << what << ": no triangle took the power per pixel";
            }
        }
    }
}

// The Phong shader's one-pass path (fused, at most two lights, no specular or an integer
// exponent, no unit normals asked for: bench-sphere's case) does the passes' arithmetic group by
// group in registers: the same bits as the passes (taken when the caller asks for the unit
// normals), on every lane width, for a point light with and without attenuation, a directional
// light, an orthographic view, two lights (the second attenuated) and k_s = 0, with lanes whose
// normal is zero, whose point is on the light or on the eye, and lanes in highlight.
TEST(RasterDeterminism, PhongOnePassEqualsThePassesBitForBit) {
    constexpr int n = raster::PixelShader::kChunk;
    for (int variant = 0; variant < 6; ++variant) {
        Scene scene = BenchSphere(8);
        if (variant == 1) scene.lights[0].attenuation = Attenuation{true, 0.5f, 0.3f, 0.1f};
        if (variant == 2) {
            scene.lights[0].kind = LightKind::Directional;
            scene.lights[0].direction = -glm::normalize(scene.lights[0].position);
        }
        if (variant == 3) {
            scene.camera.projection = Projection::Orthographic;
            scene.camera.ortho_height = 2.5f;
        }
        if (variant == 4) {
            Light second = scene.lights[0];
            second.position = Vec3(-2.0f, 1.5f, 2.5f);
            second.intensity = Color(0.4f, 0.3f, 0.8f);
            second.attenuation = Attenuation{true, 0.6f, 0.2f, 0.05f};
            scene.lights.push_back(second);
        }
        if (variant == 5) scene.objects[0].material.k_s = 0.0f;
        const raster::PixelShader base(scene, scene.objects[0].material);
        ASSERT_TRUE(base.one_pass && base.fused) << "variant " << variant << " must take the one-pass path";
        ASSERT_EQ(base.lights.size(), variant == 4 ? 2u : 1u);
        ASSERT_EQ(base.k_s == 0.0f, variant == 5);
        alignas(64) float attr[6][n];
        for (int j = 0; j < n; ++j) {
            const float t = float(j) / n;
            Vec3 N = glm::normalize(Vec3(std::cos(5.0f * t), std::sin(5.0f * t), 0.3f + t));
            Vec3 P = 0.97f * N;
            if (j % 16 == 3) N = Vec3(0.0f);                       // a zero normal stays zero
            if (j % 16 == 7) P = scene.lights[0].position;         // on the light: it lights nothing
            if (j % 16 == 11) P = scene.camera.eye;                // on the eye: V falls back
            if (j % 16 == 13) N = 3.0f * glm::normalize(scene.lights[0].position + scene.camera.eye);  // highlight, not unit
            attr[0][j] = N.x; attr[1][j] = N.y; attr[2][j] = N.z;
            attr[3][j] = P.x; attr[4][j] = P.y; attr[5][j] = P.z;
        }
        raster::PixelShader::Input in;
        for (int k = 0; k < 6; ++k) in.attr[k] = attr[k];
        for (int width : {16, 8, 4}) {
            raster::PixelShader s = base;
            s.avx512 = width == 16 && base.avx512;
            s.avx2 = width == 8 && base.avx2;
            if ((width == 16 && !base.avx512) || (width == 8 && !base.avx2)) continue;
            alignas(64) float r1[n], g1[n], b1[n], rgb1[3 * n], r2[n], g2[n], b2[n], rgb2[3 * n], nx[n], ny[n], nz[n];
            s.ShadeChunk(n, in, nullptr, nullptr, nullptr, r1, g1, b1, rgb1);  // one pass
            s.ShadeChunk(n, in, nx, ny, nz, r2, g2, b2, rgb2);                 // the passes
            EXPECT_EQ(std::memcmp(r1, r2, sizeof r1), 0) << "variant " << variant << ", " << width << " lanes";
            EXPECT_EQ(std::memcmp(g1, g2, sizeof g1), 0) << "variant " << variant << ", " << width << " lanes";
            EXPECT_EQ(std::memcmp(b1, b2, sizeof b1), 0) << "variant " << variant << ", " << width << " lanes";
            EXPECT_EQ(std::memcmp(rgb1, rgb2, sizeof rgb1), 0) << "variant " << variant << ", " << width << " lanes";
            int lit = 0;
            for (int j = 0; j < n; ++j) {
                EXPECT_TRUE(std::isfinite(r1[j]) && std::isfinite(g1[j]) && std::isfinite(b1[j])) << j;
                lit += r1[j] > base.ambient.r + 0.05f;
            }
            EXPECT_GT(lit, n / 4) << "the light reaches a quarter of the lanes";
        }
    }
}

// The lane shader takes its reciprocals from one division of their product (1/|N| and
// 1/|eye - P|; fused: 1/(|N||L|), 1/(|L||V|) and 1/|N|^2), and divides each where that product
// is near float's limits: lanes with a normal of length 1e-20 or 1e18,
// a point 1e18 or 1e-22 from the eye or on it, beside ordinary ones. Each lane's colour is finite, equal
// on the four-, eight- and sixteen-lane paths, and near Illuminate's (its three divisions).
TEST(RasterDeterminism, PhongLanesNearFloatLimitsAgreeAndStayFinite) {
    Scene scene = BenchSphere(8);
    scene.camera.eye = Vec3(0.0f);  // at the origin, so that a point can lie 1e-22 from it
    const raster::PixelShader base(scene, scene.objects[0].material);
    constexpr int n = raster::PixelShader::kChunk;
    alignas(64) float attr[6][n];
    std::vector<std::pair<Vec3, Vec3>> lane(n);  // (N, P)
    for (int j = 0; j < n; ++j) {
        const float t = float(j) / n;
        Vec3 N = glm::normalize(Vec3(std::cos(6.0f * t), std::sin(6.0f * t), 0.5f + t));
        Vec3 P = 0.9f * N;
        if (j % 8 == 1) N *= 1e-20f;                  // product near the denormals
        if (j % 8 == 2) N *= 1e18f;                   // product near overflow
        if (j % 8 == 3) P = scene.camera.eye + Vec3(1e18f, 0.0f, 0.0f);
        if (j % 8 == 4) P = scene.camera.eye;         // |eye - P| = 0: V falls back
        if (j % 8 == 5) {  // |N| |eye - P| = 1e-42, a denormal: 1/(that) would overflow
            P = scene.camera.eye + Vec3(1e-22f, 0.0f, 0.0f);
            N = 1e-20f * glm::normalize(scene.lights[0].position - P);  // facing the light
        }
        lane[size_t(j)] = {N, P};
        attr[0][j] = N.x; attr[1][j] = N.y; attr[2][j] = N.z;
        attr[3][j] = P.x; attr[4][j] = P.y; attr[5][j] = P.z;
    }
    raster::PixelShader::Input in;
    for (int k = 0; k < 6; ++k) in.attr[k] = attr[k];
    // Both the fused passes (Phong's V.R, one light: the default here) and the general ones.
    ASSERT_TRUE(base.fused);
    for (bool fused : {true, false}) {
        auto shade = [&](bool avx2, bool avx512, std::vector<float>& out) {
            raster::PixelShader s = base;
            s.avx2 = avx2 && base.avx2;
            s.avx512 = avx512 && base.avx512;
            s.fused = fused;
            alignas(64) float nx[n], ny[n], nz[n], r[n], g[n], b[n];
            s.ShadeChunk(n, in, nx, ny, nz, r, g, b);
            out.assign(r, r + n);
            out.insert(out.end(), g, g + n);
            out.insert(out.end(), b, b + n);
            for (int j = 0; j < n; ++j) {  // the unit normals asked for
                const auto& N = lane[size_t(j)].first;
                const Vec3 want = glm::length(N) > 0.0f ? glm::normalize(N) : Vec3(0.0f);
                EXPECT_NEAR(nx[j], want.x, 1e-6f) << "lane " << j << " fused " << fused;
            }
        };
        std::vector<float> four, eight, sixteen;
        shade(false, false, four);
        shade(true, false, eight);
        shade(true, true, sixteen);
        EXPECT_EQ(four, eight) << "fused " << fused;
        EXPECT_EQ(eight, sixteen) << "fused " << fused;
        const Material& m = scene.objects[0].material;
        for (int j = 0; j < n; ++j) {
            const auto& [N, P] = lane[size_t(j)];
            const Color got(four[size_t(j)], four[size_t(n + j)], four[size_t(2 * n + j)]);
            ASSERT_TRUE(std::isfinite(got.r) && std::isfinite(got.g) && std::isfinite(got.b)) << "lane " << j;
            const Color want = Illuminate(scene, m, P, glm::normalize(N), scene.camera.ToEye(P));
            EXPECT_NEAR(got.r, want.r, 1e-5f) << "lane " << j << " fused " << fused;
            EXPECT_NEAR(got.g, want.g, 1e-5f) << "lane " << j << " fused " << fused;
            EXPECT_NEAR(got.b, want.b, 1e-5f) << "lane " << j << " fused " << fused;
        }
    }
}

// Plain Phong spans queue their pixels and shade them in batches of 32 from any spans and
// polygons (raster/scan.h, PhongQueue); a recorded span shades and writes its pixels at once.
// Three overlapping spheres of three materials (the third a checkerboard, which the batched
// shader does not take) make the queue change shaders and give way to immediate writes in
// the middle of rows: the frame must still be the same bits as recording every pixel.
TEST(RasterDeterminism, BatchedPhongEqualsSpanBySpanAcrossMaterials) {
    Scene scene = BenchSphere(24);
    Object second = scene.objects[0];
    second.mesh = UvSphere(24, 12, 0.6f, Vec3(0.5f, 0.2f, 0.4f));
    second.material.color = Color(0.9f, 0.3f, 0.2f);
    second.material.n = 8.0f;
    Object third = second;
    third.mesh = UvSphere(16, 8, 0.5f, Vec3(-0.5f, -0.3f, 0.5f));
    third.material.checker = true;
    scene.objects.push_back(second);
    scene.objects.push_back(third);
    for (Interpolation in : {Interpolation::Screen, Interpolation::Perspective}) {
        RenderOptions o = Opts(Shading::Phong, 123, 97);
        o.interpolation = in;
        RenderResult plain = Render(scene, o);
        o.threads = 2;
        RenderResult two = Render(scene, o);
        RenderResult traced;
        Trace t = RenderTrace(scene, o, Selection::Rect(0, 0, 122, 96), &traced);
        EXPECT_TRUE(SameFramebuffer(plain.framebuffer, traced.framebuffer));
        EXPECT_TRUE(SameFramebuffer(plain.framebuffer, two.framebuffer));
        std::map<int32_t, int> per_object;
        const int32_t second_first = int32_t(scene.objects[0].mesh.FaceCount());
        const int32_t third_first = second_first + int32_t(scene.objects[1].mesh.FaceCount());
        for (int32_t id : plain.framebuffer.polygon) per_object[id < 0 ? -1 : id < second_first ? 0 : id < third_first ? 1 : 2]++;
        EXPECT_GT(per_object[0], 500);  // all three are in view
        EXPECT_GT(per_object[1], 500);
        EXPECT_GT(per_object[2], 500);
    }
    // A checkerboard quad in front of a Phong quad, both filling the frame: in every band the
    // Phong quad's last pixels are still queued when the checkerboard overwrites them. They
    // must be shaded and written first, or they would land on top at the end of the band.
    const int W = 70, H = 64;
    Scene quads = PixelScene(W, H);
    Material shiny = DiffuseOnly();
    shiny.k_s = 0.5f;
    shiny.n = 8.0f;
    Material board = shiny;
    board.checker = true;
    const std::vector<Vec2> frame = {{0, 0}, {float(W), 0}, {float(W), float(H)}, {0, float(H)}};
    const std::vector<Vec3> n4(4, Vec3(0.0f, 0.0f, 1.0f));
    Mesh back, front;
    AddPixelPolygon(back, W, H, frame, n4, 0.0f);
    AddPixelPolygon(front, W, H, frame, n4, 1.0f);
    quads.objects.push_back(MeshObjectOf(back, shiny));
    quads.objects.push_back(MeshObjectOf(front, board));
    RenderOptions o = Opts(Shading::Phong, W, H);
    RenderResult plain = Render(quads, o);
    RenderResult traced;
    RenderTrace(quads, o, Selection::Rect(0, 0, W - 1, H - 1), &traced);
    EXPECT_TRUE(SameFramebuffer(plain.framebuffer, traced.framebuffer));
    for (int32_t id : plain.framebuffer.polygon) EXPECT_EQ(id, 1);  // the front quad everywhere
}

// The batched shader's specular power: a base whose n-th power would be subnormal gives no
// specular term (the term is below 1e-38: no colour changes by it), every other base gives
// base^n by repeated squaring, within n float roundings of std::pow (each squaring doubles
// the relative error before it).
TEST(RasterPhong, SpecularPowerIsNeverSubnormal) {
    for (float n : {1.0f, 2.0f, 5.0f, 32.0f, 100.0f, 1000.0f}) {
        Scene scene = BenchSphere(8);
        scene.objects[0].material.n = n;
        const raster::PixelShader shader(scene, scene.objects[0].material);
        const float fmin = std::numeric_limits<float>::min();
        EXPECT_GE(raster::PowInt(shader.min_base, unsigned(n)), fmin) << n;
        EXPECT_LT(raster::PowInt(std::nextafter(shader.min_base, 0.0f), unsigned(n)), fmin) << n;
        for (float b : {shader.min_base, 0.1f, 0.5f, 0.9f, 1.0f}) {
            if (b < shader.min_base) continue;
            EXPECT_NEAR(raster::PowInt(b, unsigned(n)), std::pow(double(b), double(n)),
                        1.2e-7 * n * std::pow(double(b), double(n))) << b << "^" << n;
        }
    }
    EXPECT_EQ(raster::PowInt(0.5f, 10), 1.0f / 1024.0f);
    EXPECT_EQ(raster::PowInt(0.7f, 1), 0.7f);
    EXPECT_EQ(raster::PowInt(0.7f, 0), 1.0f);
}

// Direct (Eq 14-39 as I4 + (xp - x4) dI/dx) and incremental (I += dI/dx, Eq 14-41 along edges)
// span evaluation agree on a whole frame within 2e-5 (documented in docs/trace-format.md).
TEST(RasterSpanEval, IncrementalAgreesWithDirect) {
    Scene scene = BenchSphere(32);
    for (Shading s : {Shading::Gouraud, Shading::Phong}) {
        RenderOptions o = Opts(s, 256, 256);
        RenderResult d = Render(scene, o);
        o.span_eval = SpanEval::Incremental;
        RenderResult inc = Render(scene, o);
        ErrorStats e = CompareImages(d.framebuffer.color, inc.framebuffer.color);
        EXPECT_LT(e.max_abs, 2e-5) << ShadingName(s);
        EXPECT_GT(e.max_abs, 0.0) << "the two forms are computed differently";
    }
}

// Fast Phong approximates exactly this Phong: on bench-sphere 64 the difference stays under
// the guard's tolerance (1/255) nearly everywhere. (512 x 512: at 256 x 256 every triangle is
// under kFastPhongMinArea and shaded by exact Phong.)
TEST(RasterFastPhong, CloseToPhong) {
    Scene scene = BenchSphere(64);
    for (FastPhongForm form : {FastPhongForm::Quadratic, FastPhongForm::Centroid, FastPhongForm::Vertex}) {
        RenderOptions o = Opts(Shading::Phong, 512, 512);
        RenderResult phong = Render(scene, o);
        o.shading = Shading::FastPhong;
        o.fast_phong = form;
        RenderResult fast = Render(scene, o);
        ErrorStats e = CompareImages(phong.framebuffer.color, fast.framebuffer.color);
        EXPECT_LT(e.rms, 2.0 / 255.0) << int(form);
        EXPECT_GT(fast.stats.fast_phong_accepted, 100u);
        EXPECT_EQ(phong.framebuffer.polygon, fast.framebuffer.polygon);
    }
}

// RenderStats' phases are nested parts of the frame's own time (one thread: set-up, then each
// band's clear and scan), whatever their sizes; a structural check, not a timing one.
TEST(RasterStats, PhasesArePartsOfTheFrame) {
    Scene scene = BenchSphere(16);
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        const RenderStats st = Render(scene, Opts(s, 256, 256)).stats;
        EXPECT_GE(st.setup_ms, 0.0);
        EXPECT_GE(st.clear_ms, 0.0);
        EXPECT_GE(st.scan_ms, 0.0);
        EXPECT_LE(st.setup_ms + st.clear_ms + st.scan_ms, st.ms * (1.0 + 1e-9)) << ShadingName(s);
        EXPECT_GT(st.setup_ms + st.clear_ms + st.scan_ms, 0.0);
    }
}

// Where fast Phong makes no set-up or does not subdivide, by screen area (setup.cpp,
// kFastPhongMinArea = 160 px^2): one right triangle at a time, legs in pixels.
TEST(RasterFastPhong, SetUpAndSubdivisionOnlyWhereTheyPay) {
    auto render = [](float leg, bool spread) {
        Scene scene = PixelScene(256, 256);
        Mesh mesh;
        // Equal normals: the quadratic is exact. Spread ones (far apart around +z): refused.
        const std::vector<Vec3> n = spread ? std::vector<Vec3>{glm::normalize(Vec3(1.0f, 0.0f, 0.3f)),
                                                               glm::normalize(Vec3(-1.0f, 0.0f, 0.3f)),
                                                               glm::normalize(Vec3(0.0f, 1.0f, 0.3f))}
                                           : std::vector<Vec3>(3, NormalForIntensity(0.6f));
        AddPixelPolygon(mesh, 256, 256, {{100, 100}, {100 + leg, 100}, {100, 100 + leg}}, n);
        scene.objects.push_back(MeshObjectOf(mesh, DiffuseOnly()));
        return Render(scene, Opts(Shading::FastPhong)).stats;
    };
    // 16 x 16 / 2 = 128 px^2: exact Phong without a set-up.
    RenderStats s = render(16.0f, false);
    EXPECT_EQ(s.fast_phong_small, 1u);
    EXPECT_EQ(s.fast_phong_fallback, 1u);
    EXPECT_EQ(s.fast_phong_accepted, 0u);
    // 20 x 20 / 2 = 200 px^2: set up and accepted.
    s = render(20.0f, false);
    EXPECT_EQ(s.fast_phong_small, 0u);
    EXPECT_EQ(s.fast_phong_accepted, 1u);
    // 30 x 30 / 2 = 450 px^2, refused: its pieces would be 112.5 px^2, so exact Phong, unsplit.
    s = render(30.0f, true);
    EXPECT_EQ(s.fast_phong_subdivided, 0u);
    EXPECT_EQ(s.fast_phong_unsplit, 1u);
    EXPECT_EQ(s.fast_phong_fallback, 1u);
    EXPECT_EQ(s.fast_phong_accepted, 0u);
    // 40 x 40 / 2 = 800 px^2, refused: four pieces of 200 px^2 are set up (and, refused in turn,
    // not split again: theirs would be 50 px^2).
    s = render(40.0f, true);
    EXPECT_EQ(s.fast_phong_subdivided, 1u);
    EXPECT_EQ(s.fast_phong_accepted + s.fast_phong_fallback, 4u);
    EXPECT_EQ(s.fast_phong_unsplit, s.fast_phong_fallback);
    EXPECT_EQ(s.fast_phong_small, 0u);
}

// Quads big enough for fast Phong are fitted as one polygon (FitFastPhongQuad) where one
// quadratic meets the tolerance: on bench-sphere 64 at 1024 x 1024 most of them are, the picture
// stays within 2/255 of exact Phong, and every pixel keeps its polygon.
TEST(RasterFastPhong, QuadsFittedAsOneStayCloseToPhong) {
    Scene scene = BenchSphere(64);
    RenderOptions o = Opts(Shading::Phong, 1024, 1024);
    RenderResult phong = Render(scene, o);
    o.shading = Shading::FastPhong;
    RenderResult fast = Render(scene, o);
    EXPECT_GT(fast.stats.fast_phong_quads, 300u);  // of 464 large enough to try (docs/fast-phong.md)
    EXPECT_LE(fast.stats.fast_phong_quads, fast.stats.fast_phong_accepted);
    ErrorStats e = CompareImages(phong.framebuffer.color, fast.framebuffer.color);
    EXPECT_LT(e.max_abs, 2.0 / 255.0);
    EXPECT_LT(e.rms, 0.5 / 255.0);
    EXPECT_EQ(phong.framebuffer.polygon, fast.framebuffer.polygon);
    // Bit-identical reruns, and with two threads.
    EXPECT_TRUE(SameFramebuffer(fast.framebuffer, Render(scene, o).framebuffer));
    o.threads = 2;
    EXPECT_TRUE(SameFramebuffer(fast.framebuffer, Render(scene, o).framebuffer));
    // fast_phong_quads = false: every quad as its two triangles, as close to Phong, more polygons.
    o.threads = 1;
    o.fast_phong_quads = false;
    RenderResult tri = Render(scene, o);
    EXPECT_EQ(tri.stats.fast_phong_quads, 0u);
    EXPECT_GT(tri.stats.fast_phong_accepted, fast.stats.fast_phong_accepted);
    EXPECT_LT(CompareImages(phong.framebuffer.color, tri.framebuffer.color).max_abs, 2.0 / 255.0);
    EXPECT_FALSE(SameFramebuffer(fast.framebuffer, tri.framebuffer));
}

TEST(RasterStats, CountsAndCulling) {
    Scene scene = BenchSphere(16);  // 16 x 8: 32 pole triangles + 96 quads
    RenderResult r = Render(scene, Opts(Shading::Gouraud, 128, 128));
    EXPECT_EQ(r.stats.polygons, 128u);
    EXPECT_EQ(r.stats.triangles, 32u + 2u * 96u);
    // From distance 3 the visible cap is (1 - 1/3)/2 = 1/3 of the sphere: about 2/3 culled.
    EXPECT_GT(r.stats.polygons_culled, 70u);
    EXPECT_LT(r.stats.polygons_culled, 100u);
    EXPECT_EQ(r.stats.pixels_shaded, r.stats.pixels_tested);  // convex closed mesh, back faces culled
    RenderOptions o = Opts(Shading::Gouraud, 128, 128);
    o.cull_backfaces = false;
    RenderResult all = Render(scene, o);
    EXPECT_EQ(all.stats.polygons_culled, 0u);
    EXPECT_TRUE(SameFramebuffer(r.framebuffer, all.framebuffer) ||
                CompareImages(r.framebuffer.color, all.framebuffer.color).max_abs == 0.0);
}

}  // namespace
}  // namespace shadelab

namespace shadelab {
namespace {

// Fast Phong's per-pixel power: an integer n by repeated squaring, within a few ulp of std::pow,
// 0 at and below 0 and below min_base (whose power is below the smallest normal float); n = 1
// is exactly max(x, 0); any other n is PowTable's.
TEST(RasterSpecPower, IntegerByRepeatedSquaringOthersByTheTable) {
    using raster::SpecPower;
    const SpecPower p32 = SpecPower::For(32.0f);
    EXPECT_EQ(p32.int_n, 32);
    EXPECT_EQ(p32.table, nullptr);
    for (float x : {0.001f, 0.2f, 0.5f, 0.93f, 0.999f, 1.0f, 1.5f}) {
        const double exact = std::pow(double(x), 32.0);
        if (exact < double(std::numeric_limits<float>::min())) continue;
        EXPECT_NEAR(p32(x), exact, 8.0 * exact * std::numeric_limits<float>::epsilon()) << x;
    }
    EXPECT_EQ(p32(0.0f), 0.0f);
    EXPECT_EQ(p32(-0.5f), 0.0f);
    EXPECT_EQ(p32(std::numeric_limits<float>::quiet_NaN()), 0.0f);
    // min_base is the smallest base whose 32nd power is a normal float (about 0.0647).
    EXPECT_GE(raster::PowInt(p32.min_base, 32), std::numeric_limits<float>::min());
    EXPECT_LT(raster::PowInt(std::nextafter(p32.min_base, 0.0f), 32), std::numeric_limits<float>::min());
    EXPECT_NEAR(p32.min_base, std::pow(double(std::numeric_limits<float>::min()), 1.0 / 32.0), 1e-6);
    EXPECT_EQ(p32(std::nextafter(p32.min_base, 0.0f)), 0.0f);
    EXPECT_GT(p32(p32.min_base), 0.0f);
    // n = 1: the terminator's clamp, exactly max(x, 0), subnormal x too.
    const SpecPower p1 = SpecPower::For(1.0f);
    EXPECT_EQ(p1.min_base, 0.0f);
    for (float x : {1e-40f, 0.3f, 1.0f, 7.0f}) EXPECT_EQ(p1(x), x);
    EXPECT_EQ(p1(-0.3f), 0.0f);
    // A non-integer exponent: the table.
    const SpecPower p25 = SpecPower::For(2.5f);
    EXPECT_EQ(p25.int_n, 0);
    ASSERT_NE(p25.table, nullptr);
    for (float x : {0.1f, 0.45f, 0.8f}) EXPECT_EQ(p25(x), (*PowTable::Shared(2.5f))(x));
}

}  // namespace
}  // namespace shadelab
