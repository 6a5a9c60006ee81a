// Mesa's llvmpipe drawing bench-sphere (viewer/llvmpipe): the comparison in `shadelab bench
// --llvmpipe` is only fair if llvmpipe evaluates the same illumination model on the same
// geometry. Flat colours are the same model at the same point, so the two images agree to float
// rounding; perspective-correct Phong interpolates the same normals and positions (over triangles
// there, over the polygon's scanlines here) and agrees to a few 1e-6. Coverage follows the same
// pixel centres: only pixels on the silhouette may differ.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/error.h"
#include "llvmpipe/llvmpipe.h"
#include "render/render.h"
#include "scene/scene_loader.h"

namespace shadelab {
namespace {

constexpr int kW = 200, kH = 160;

RenderOptions Opts(Shading s, Interpolation in) {
    RenderOptions o;
    o.shading = s;
    o.width = kW;
    o.height = kH;
    o.interpolation = in;
    return o;
}

struct Agreement {
    size_t both = 0, only_one = 0;
    double max_diff = 0.0, rms = 0.0;
    bool finite = true;
};

Agreement Compare(const Framebuffer& gl, const Framebuffer& ours) {
    Agreement a;
    double sum = 0.0;
    for (size_t i = 0; i < gl.polygon.size(); ++i) {
        const bool g = gl.polygon[i] >= 0, o = ours.polygon[i] >= 0;
        if (g != o) ++a.only_one;
        if (!(g && o)) continue;
        ++a.both;
        for (int c = 0; c < 3; ++c) {
            const double d = double(gl.color.pixels[i][c]) - double(ours.color.pixels[i][c]);
            if (!std::isfinite(d)) a.finite = false;
            a.max_diff = std::max(a.max_diff, std::fabs(d));
            sum += d * d;
        }
    }
    a.rms = a.both ? std::sqrt(sum / double(3 * a.both)) : 0.0;
    return a;
}

class Llvmpipe : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        try {
            gl_ = new llvmpipe::Renderer(kW, kH);
        } catch (const std::runtime_error& e) {
            why_ = e.what();
        }
    }
    static void TearDownTestSuite() {
        delete gl_;
        gl_ = nullptr;
    }
    void SetUp() override {
        if (!gl_) GTEST_SKIP() << why_;
    }
    static llvmpipe::Renderer* gl_;
    static std::string why_;
};
llvmpipe::Renderer* Llvmpipe::gl_ = nullptr;
std::string Llvmpipe::why_;

TEST_F(Llvmpipe, IsLlvmpipeOnOneThread) {
    EXPECT_NE(gl_->renderer_name().find("llvmpipe"), std::string::npos) << gl_->renderer_name();
    EXPECT_NE(gl_->threads_note().find("LP_NUM_THREADS"), std::string::npos);
}

TEST_F(Llvmpipe, FlatIsShadelabsFlatToFloatRounding) {
    const Scene scene = BenchSphere(24);
    gl_->Load(scene, Shading::Flat);
    EXPECT_EQ(gl_->triangles(), scene.TriangleCount());
    gl_->DrawFrame();
    const Agreement a = Compare(gl_->ReadBack(), Render(scene, Opts(Shading::Flat, Interpolation::Screen)).framebuffer);
    EXPECT_TRUE(a.finite);
    EXPECT_GT(a.both, 10000u);                 // the sphere covers about a third of the image
    EXPECT_LT(a.only_one, a.both / 100);       // silhouette pixels only
    EXPECT_LT(a.max_diff, 1e-5);               // the same model at the same centroid
}

TEST_F(Llvmpipe, PerspectiveCorrectPhongIsShadelabsToFloatRounding) {
    const Scene scene = BenchSphere(24);
    gl_->Load(scene, Shading::Phong);
    gl_->DrawFrame();
    const Agreement a =
        Compare(gl_->ReadBack(), Render(scene, Opts(Shading::Phong, Interpolation::Perspective)).framebuffer);
    EXPECT_TRUE(a.finite);
    EXPECT_GT(a.both, 10000u);
    EXPECT_LT(a.only_one, a.both / 100);
    // Perspective-correct N and P are affine over each planar polygon in the world, whichever
    // way it is cut: the two images differ by float rounding (and llvmpipe's pow).
    EXPECT_LT(a.rms, 2e-5);
    EXPECT_LT(a.max_diff, 1e-3);
}

// Screen-space (textbook) interpolation of N and P over a quad's scanlines is not the same as
// over its two triangles (the quad is not a parallelogram on the screen): close, not equal.
TEST_F(Llvmpipe, ScreenSpacePhongIsCloseToShadelabs) {
    const Scene scene = BenchSphere(24);
    gl_->Load(scene, Shading::Phong, /*screen_space=*/true);
    gl_->DrawFrame();
    const Agreement a = Compare(gl_->ReadBack(), Render(scene, Opts(Shading::Phong, Interpolation::Screen)).framebuffer);
    EXPECT_TRUE(a.finite);
    EXPECT_LT(a.only_one, a.both / 100);
    EXPECT_LT(a.rms, 2e-3);
    EXPECT_GT(a.rms, 2e-5);  // more than rounding: the interpolation differs
}

// Gouraud interpolates intensities, which do not vary linearly over a quad: over its two
// triangles (llvmpipe) and over its scanlines (shadelab, Eqs 14-38/14-39) they differ inside the
// quad, but agree at the vertices, so the images are close and the same in coverage.
TEST_F(Llvmpipe, GouraudIsCloseToShadelabsAndTheSameInCoverage) {
    const Scene scene = BenchSphere(24);
    gl_->Load(scene, Shading::Gouraud);
    gl_->DrawFrame();
    const Agreement a =
        Compare(gl_->ReadBack(), Render(scene, Opts(Shading::Gouraud, Interpolation::Perspective)).framebuffer);
    EXPECT_TRUE(a.finite);
    EXPECT_LT(a.only_one, a.both / 100);
    EXPECT_LT(a.rms, 0.02);
    EXPECT_GT(a.rms, 1e-5);  // triangles are not the polygon's scanlines
}

// Drawing llvmpipe's own triangles (the polygons fanned, as it gets them), shadelab interpolates
// over the same triangles: Gouraud perspective-correct and Phong screen-space then agree with
// llvmpipe to float rounding, so the differences above are the polygon's scanlines against its
// triangles, not precision (the bench's "on GL's triangles" column, docs/bench.md).
TEST_F(Llvmpipe, OnItsOwnTrianglesShadelabDrawsLlvmpipesImage) {
    Scene scene = BenchSphere(24);
    Scene triangles = scene;
    triangles.objects[0].mesh = FanTriangulate(scene.objects[0].mesh);
    gl_->Load(scene, Shading::Gouraud);
    gl_->DrawFrame();
    const Agreement g = Compare(gl_->ReadBack(),
                                Render(triangles, Opts(Shading::Gouraud, Interpolation::Perspective)).framebuffer);
    gl_->Load(scene, Shading::Phong, /*screen_space=*/true);
    gl_->DrawFrame();
    const Agreement p = Compare(gl_->ReadBack(), Render(triangles, Opts(Shading::Phong, Interpolation::Screen)).framebuffer);
    for (const Agreement& a : {g, p}) {
        EXPECT_TRUE(a.finite);
        EXPECT_GT(a.both, 10000u);
        EXPECT_LT(a.only_one, a.both / 100);
        EXPECT_LT(a.rms, 2e-5);
        EXPECT_LT(a.max_diff, 1e-3);
    }
    // (Against the polygons the same comparisons are far apart: see the two tests above.)
    const Agreement quads =
        Compare(gl_->ReadBack(), Render(scene, Opts(Shading::Phong, Interpolation::Screen)).framebuffer);
    EXPECT_GT(quads.rms, 10.0 * p.rms);
}

TEST_F(Llvmpipe, RefusesWhatItsModelDoesNotCover) {
    Scene scene = BenchSphere(12);
    EXPECT_THROW(gl_->Load(scene, Shading::FastPhong), InputError);
    scene.objects[0].material.checker = true;
    EXPECT_THROW(gl_->Load(scene, Shading::Phong), InputError);
}

}  // namespace
}  // namespace shadelab
