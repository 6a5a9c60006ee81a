// The ray tracer and the reference shading: hand-computed pixels, optics (Snell, total internal
// reflection, a glass slab), depth limit, shadows without acne, the shadow-skipping rule, ray
// trees that sum to their pixel, determinism across threads, and agreement with the rasterizer.
#include "ray/ray_tracer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "ray/geometry.h"
#include "scene/generators.h"
#include "scene/scene_loader.h"

namespace shadelab {
namespace {

RenderOptions Options(Shading shading, int w, int h, int threads = 1) {
    RenderOptions o;
    o.shading = shading;
    o.width = w;
    o.height = h;
    o.threads = threads;
    return o;
}

Color Pixel(const RenderResult& r, int x, int y) { return r.framebuffer.color.at(x, y); }

// A plane object traced exactly (no mesh needed by the tracer).
Object PlaneObject(Vec3 point, Vec3 normal, Material m) {
    Object o;
    o.name = "plane";
    o.exact_plane = Plane{point, glm::normalize(normal)};
    o.trace_exact = true;
    o.material = m;
    return o;
}

Material Black() {  // no local shading: only what reflection and refraction bring
    Material m;
    m.k_a = m.k_d = m.k_s = 0.0f;
    return m;
}

Camera Ortho(Vec3 eye, Vec3 target, Vec3 up = Vec3(0, 1, 0)) {
    Camera c;
    c.projection = Projection::Orthographic;
    c.eye = eye;
    c.target = target;
    c.up = up;
    c.ortho_height = 0.5f;
    return c;
}

// ---------------------------------------------------------------------------------------------
// The reference shading of bench-sphere, by hand
// ---------------------------------------------------------------------------------------------

TEST(RayReference, BenchSphereCentrePixelByHand) {
    // 101 x 101 pixels: pixel (50, 50) has its centre at (50.5, 50.5), the image centre, so its
    // ray runs along -z from the eye (0, 0, 3) and hits the unit sphere at P = (0, 0, 1).
    //   N = (0, 0, 1); L = ((2, 2, 3) - P) / |.| = (2, 2, 2) / sqrt(12) = (1, 1, 1) / sqrt(3)
    //   N.L = 1 / sqrt(3) = 0.5773503
    //   V = (0, 0, 1) (toward the eye); R = 2 (N.L) N - L = (-1, -1, 1) / sqrt(3); V.R = 0.5773503
    //   spec = 0.5773503^32 = exp(32 ln 0.5773503) = exp(-17.57780) = 2.32e-8
    //   I = k_a I_a + k_d N.L + k_s spec = 0.1 + 0.7 * 0.5773503 + 0.5 * 2.32e-8 = 0.5041452
    // Window depth: view depth 2, n = 0.1, f = 100:
    //   z_ndc = (f + n)/(f - n) - 2 f n / ((f - n) * 2) = 1.0020020 - 0.1001001 = 0.9019019
    //   z_window = (z_ndc + 1) / 2 = 0.9509510
    Scene s = BenchSphere(64);
    RenderResult r = RayRender(s, Options(Shading::Reference, 101, 101));
    Color c = Pixel(r, 50, 50);
    EXPECT_NEAR(c.r, 0.5041452f, 2e-6f);
    EXPECT_EQ(c.r, c.g);
    EXPECT_EQ(c.r, c.b);
    EXPECT_NEAR(r.framebuffer.depth[50 * 101 + 50], 0.9509510f, 1e-6f);
    EXPECT_GE(r.framebuffer.polygon[50 * 101 + 50], 0);
    // The corner pixel looks past the sphere: background, no polygon, far depth.
    EXPECT_EQ(Pixel(r, 0, 0), Color(0.0f));
    EXPECT_EQ(r.framebuffer.polygon[0], -1);
    EXPECT_EQ(r.framebuffer.depth[0], 1.0f);
    // One primary ray per pixel, no shadow rays (one object), nothing else.
    EXPECT_EQ(r.stats.primary_rays, 101u * 101u);
    EXPECT_EQ(r.stats.shadow_rays, 0u);
    EXPECT_EQ(r.stats.secondary_rays, 0u);
}

TEST(RayReference, BenchSphereOnAxisSilhouette) {
    // Along the horizontal centre line the sphere's silhouette is where the ray is tangent:
    // sin(a) = 1/3 from the eye at distance 3, so tan(a) = 1/sqrt(8) = 0.3535534 against
    // tan(22.5 deg) = 0.4142136 at the image edge: ndc x = 0.8535534. In a 1000 px row that is
    // x = 500 (1 + 0.8535534) = 926.78: pixel centres up to 926.5 hit, from 927.5 miss.
    Scene s = BenchSphere(64);
    RenderResult r = RayRender(s, Options(Shading::Reference, 1000, 1000));
    // Row 500 has its centre at y = 500.5, slightly below the axis; the tangent point moves by
    // far less than a pixel.
    EXPECT_GE(r.framebuffer.polygon[500 * 1000 + 926], 0);
    EXPECT_EQ(r.framebuffer.polygon[500 * 1000 + 927], -1);
    EXPECT_GE(r.framebuffer.polygon[500 * 1000 + 73], 0);  // 1000 - 1 - 926: symmetric
    EXPECT_EQ(r.framebuffer.polygon[500 * 1000 + 72], -1);
}

// ---------------------------------------------------------------------------------------------
// Optics
// ---------------------------------------------------------------------------------------------

TEST(Refraction, SnellByHand) {
    // 45 deg into glass (eta = 1/1.5): sin t = sin 45 / 1.5 = 0.4714045, cos t = 0.8819171.
    const Vec3 D = glm::normalize(Vec3(1, -1, 0)), N(0, 1, 0);
    std::optional<Vec3> T = Refract(D, N, 1.0f / 1.5f);
    ASSERT_TRUE(T);
    EXPECT_NEAR(T->x, 0.4714045f, 1e-6f);
    EXPECT_NEAR(T->y, -0.8819171f, 1e-6f);
    EXPECT_NEAR(glm::length(*T), 1.0f, 1e-6f);
    // Leaving glass at 60 deg: 1.5 sin 60 = 1.299 > 1, total internal reflection.
    const Vec3 D60(std::sin(glm::radians(60.0f)), -std::cos(glm::radians(60.0f)), 0.0f);
    EXPECT_FALSE(Refract(D60, N, 1.5f));
    // Schlick at normal incidence: F0 = ((1 - 1.5) / 2.5)^2 = 0.04; at grazing incidence 1.
    EXPECT_NEAR(SchlickFresnel(1.0f, 1.0f, 1.5f), 0.04f, 1e-7f);
    EXPECT_NEAR(SchlickFresnel(0.0f, 1.0f, 1.5f), 1.0f, 1e-6f);
    EXPECT_EQ(SchlickFresnel(std::cos(glm::radians(60.0f)), 1.5f, 1.0f), 1.0f);  // TIR
}

// A slab of glass between the exact planes y = 0 (normal +y) and y = -1 (normal -y), seen by
// an orthographic camera at `angle` degrees from the vertical.
Scene GlassSlab(float angle) {
    Scene s;
    s.name = "glass slab";
    s.source = "glass slab";
    float a = glm::radians(angle);
    s.camera = Ortho(Vec3(0.0f, 3.0f * std::cos(a), 3.0f * std::sin(a)), Vec3(0.0f), Vec3(1, 0, 0));
    Material glass = Black();
    glass.transparency = 1.0f;
    glass.ior = 1.5f;
    s.objects.push_back(PlaneObject(Vec3(0, 0, 0), Vec3(0, 1, 0), glass));
    s.objects.push_back(PlaneObject(Vec3(0, -1, 0), Vec3(0, -1, 0), glass));
    s.max_depth = 5;
    return s;
}

TEST(Refraction, GlassSlabExitRayIsParallelToIncoming) {
    for (float angle : {0.0f, 20.0f, 50.0f, 80.0f}) {
        Scene s = GlassSlab(angle);
        RenderResult r;
        Trace t = RayTraceRecord(s, Options(Shading::Raytrace, 9, 9), Selection::Pixel(4, 4), &r);
        ASSERT_EQ(t.rays.size(), 1u);
        const std::vector<RayNode>& n = t.rays[0].nodes;
        ASSERT_GE(n.size(), 3u);
        const RayNode& in = n[0];
        const RayNode* inside = nullptr;
        const RayNode* out = nullptr;
        for (const RayNode& node : n) {
            if (node.kind == RayKind::Refraction && node.parent == 0) inside = &node;
            if (inside && node.kind == RayKind::Refraction && node.parent == inside->id)
                out = &node;
        }
        ASSERT_TRUE(inside && out) << "angle " << angle;
        // Snell inside: sin t = sin i / 1.5.
        const float sin_i = glm::length(glm::cross(in.direction, Vec3(0, 1, 0)));
        const float sin_t = glm::length(glm::cross(inside->direction, Vec3(0, 1, 0)));
        EXPECT_NEAR(sin_t, sin_i / 1.5f, 2e-6f) << "angle " << angle;
        // Leaving through the parallel face restores the direction.
        EXPECT_NEAR(out->direction.x, in.direction.x, 2e-6f) << "angle " << angle;
        EXPECT_NEAR(out->direction.y, in.direction.y, 2e-6f) << "angle " << angle;
        EXPECT_NEAR(out->direction.z, in.direction.z, 2e-6f) << "angle " << angle;
        EXPECT_FALSE(out->hit);  // and it leaves the scene
    }
}

TEST(Refraction, FresnelOptionWeightsReflectionBySchlick) {
    // Straight down onto the slab: cos = 1, F = F0 = 0.04 (k_r = 0, k_t = 1):
    // reflection weight k_r + k_t F = 0.04, refraction weight k_t (1 - F) = 0.96.
    RayOptions ro;
    ro.fresnel = true;
    Trace t = RayTraceRecord(GlassSlab(0.0f), Options(Shading::Raytrace, 9, 9),
                             Selection::Pixel(4, 4), nullptr, ro);
    float reflect = -1.0f, refract = -1.0f;
    for (const RayNode& n : t.rays[0].nodes) {
        if (n.parent != 0) continue;
        if (n.kind == RayKind::Reflection) reflect = n.weight.r;
        if (n.kind == RayKind::Refraction) refract = n.weight.r;
    }
    EXPECT_NEAR(reflect, 0.04f, 1e-6f);
    EXPECT_NEAR(refract, 0.96f, 1e-6f);
    // Off (the default): no reflection ray at all, the whole weight refracts.
    Trace plain = RayTraceRecord(GlassSlab(0.0f), Options(Shading::Raytrace, 9, 9),
                                 Selection::Pixel(4, 4), nullptr);
    for (const RayNode& n : plain.rays[0].nodes) EXPECT_NE(n.kind, RayKind::Reflection);
}

// An exact glass plane y = 0 seen from below, from inside the glass, at `angle` from the normal.
Scene InsideGlass(float angle) {
    Scene s;
    s.name = "inside glass";
    s.source = "inside glass";
    float a = glm::radians(angle);
    s.camera =
        Ortho(Vec3(0.0f, -3.0f * std::cos(a), -3.0f * std::sin(a)), Vec3(0.0f), Vec3(1, 0, 0));
    Material glass = Black();
    glass.transparency = 0.8f;
    glass.reflectivity = 0.1f;
    glass.ior = 1.5f;
    s.objects.push_back(PlaneObject(Vec3(0, 0, 0), Vec3(0, 1, 0), glass));
    return s;
}

TEST(Refraction, TotalInternalReflectionPastTheCriticalAngle) {
    // Critical angle asin(1 / 1.5) = 41.81 deg.
    for (float angle : {30.0f, 41.0f, 42.5f, 60.0f}) {
        Trace t = RayTraceRecord(InsideGlass(angle), Options(Shading::Raytrace, 5, 5),
                                 Selection::Pixel(2, 2), nullptr);
        ASSERT_EQ(t.rays.size(), 1u);
        const std::vector<RayNode>& n = t.rays[0].nodes;
        int refracted = 0, reflected = 0;
        float reflect_weight = 0.0f;
        for (const RayNode& node : n) {
            if (node.parent != 0) continue;
            if (node.kind == RayKind::Refraction) ++refracted;
            if (node.kind == RayKind::Reflection) {
                ++reflected;
                reflect_weight = node.weight.r;
            }
        }
        EXPECT_EQ(reflected, 1) << "angle " << angle;
        if (angle < 41.81f) {
            EXPECT_EQ(refracted, 1) << "angle " << angle;
            EXPECT_FLOAT_EQ(reflect_weight, 0.1f);
        } else {
            EXPECT_EQ(refracted, 0) << "angle " << angle << ": past the critical angle";
            EXPECT_FLOAT_EQ(reflect_weight, 0.9f);  // k_r + k_t: everything is reflected
            EXPECT_NE(n[0].note.find("total internal reflection"), std::string::npos);
        }
    }
}

TEST(RayTracer, DepthLimitHonoured) {
    // Two facing mirrors z = -1 and z = 1; the camera between them looks at one: the ray
    // bounces until Scene::max_depth.
    for (int max_depth : {0, 1, 3, 7}) {
        Scene s;
        s.name = s.source = "mirrors";
        s.camera = Ortho(Vec3(0, 0, 0.5f), Vec3(0, 0, -1));
        Material mirror = Black();
        mirror.reflectivity = 1.0f;
        mirror.k_a = 0.1f;
        s.objects.push_back(PlaneObject(Vec3(0, 0, -1), Vec3(0, 0, 1), mirror));
        s.objects.push_back(PlaneObject(Vec3(0, 0, 1), Vec3(0, 0, -1), mirror));
        s.max_depth = max_depth;
        RenderResult r;
        Trace t = RayTraceRecord(s, Options(Shading::Raytrace, 4, 4), Selection::Pixel(1, 1), &r);
        EXPECT_EQ(r.stats.secondary_rays, size_t(16 * max_depth));
        int deepest = 0, reflections = 0;
        for (const RayNode& n : t.rays[0].nodes) {
            if (n.kind == RayKind::Shadow) continue;
            deepest = std::max(deepest, int(n.depth));
            reflections += n.kind == RayKind::Reflection;
            EXPECT_TRUE(n.hit);
        }
        EXPECT_EQ(deepest, max_depth);
        EXPECT_EQ(reflections, max_depth);
        // Each surface adds k_a I_a = 0.1 (ambient 1), once per hit: (max_depth + 1) * 0.1.
        EXPECT_NEAR(Pixel(r, 1, 1).r, 0.1f * float(max_depth + 1), 1e-6f);
    }
}

// ---------------------------------------------------------------------------------------------
// Shadows
// ---------------------------------------------------------------------------------------------

// A lit sphere and a small second object far off to one side (so no shadow ray is skipped).
Scene LitSphere(bool exact) {
    Scene s = BenchSphere(256);
    s.objects[0].trace_exact = exact;
    Material m;
    s.objects.push_back(PlaneObject(Vec3(0, -50, 0), Vec3(0, 1, 0), m));
    s.lights.push_back(Light{});
    s.lights.back().position = Vec3(-4, 1, 1);  // a second light, grazing the other side
    return s;
}

TEST(RayShadows, NoAcneOnALitSphere) {
    for (bool exact : {true, false}) {
        Scene s = LitSphere(exact);
        RayOptions ro;
        ro.skip_unblockable_shadows = false;
        Trace t = RayTraceRecord(s, Options(Shading::Raytrace, 64, 64),
                                 Selection::Rect(0, 0, 63, 63), nullptr, ro);
        int tested = 0;
        for (const RayTree& tree : t.rays) {
            const RayNode& p = tree.nodes[0];
            if (!p.hit || p.object != 0) continue;
            for (const RayNode& n : tree.nodes) {
                if (n.kind != RayKind::Shadow || n.parent != 0) continue;
                const Vec3 L = glm::normalize(s.lights[size_t(n.light)].position - p.point);
                if (glm::dot(p.normal, L) <= 0.05f) continue;
                ++tested;
                EXPECT_EQ(n.visibility, 1.0f)
                    << (exact ? "exact" : "mesh") << " sphere, pixel " << tree.x << "," << tree.y
                    << " light " << n.light << ": self-shadowed (acne)";
            }
        }
        EXPECT_GT(tested, 2000);
    }
}

TEST(RayShadows, SkippingRuleChangesNothing) {
    // bench-sphere: one closed convex mesh, so shadow rays with Ng.L > 0 are skipped. Tracing
    // them all must give the same image, bit for bit.
    Scene s = BenchSphere(48);
    RayOptions all;
    all.skip_unblockable_shadows = false;
    RenderResult skip = RayRender(s, Options(Shading::Raytrace, 120, 120));
    RenderResult full = RayRender(s, Options(Shading::Raytrace, 120, 120), all);
    EXPECT_EQ(skip.framebuffer.color.pixels, full.framebuffer.color.pixels);
    EXPECT_GT(skip.stats.shadow_rays_skipped, 5000u);
    EXPECT_EQ(full.stats.shadow_rays_skipped, 0u);
    EXPECT_EQ(skip.stats.shadow_rays + skip.stats.shadow_rays_skipped, full.stats.shadow_rays);
    // A second object ends the rule.
    s.objects.push_back(PlaneObject(Vec3(0, -5, 0), Vec3(0, 1, 0), Material{}));
    EXPECT_EQ(RayRender(s, Options(Shading::Raytrace, 32, 32)).stats.shadow_rays_skipped, 0u);
}

TEST(RayShadows, ConvexityTest) {
    EXPECT_TRUE(IsConvexClosedMesh(UvSphere(32, 16)));
    EXPECT_TRUE(IsConvexClosedMesh(Icosphere(2)));
    EXPECT_TRUE(IsConvexClosedMesh(Cube()));
    EXPECT_FALSE(IsConvexClosedMesh(Torus(24, 12)));    // closed, not convex
    EXPECT_FALSE(IsConvexClosedMesh(PlaneGrid(4, 4)));  // open
    Mesh two = UvSphere(16, 8);                         // two disjoint spheres
    Mesh other = UvSphere(16, 8, 1.0f, Vec3(5, 0, 0));
    const uint32_t base = uint32_t(two.positions.size());
    for (const Vec3& p : other.positions) two.positions.push_back(p);
    for (const Vec3& n : other.normals) two.normals.push_back(n);
    for (size_t f = 0; f < other.FaceCount(); ++f) {
        std::vector<uint32_t> c(other.FaceBegin(f), other.FaceBegin(f) + other.FaceSize(f));
        for (uint32_t& i : c) i += base;
        two.AddFace(c.data(), c.size());
    }
    ComputeFaceNormals(two);
    EXPECT_FALSE(IsConvexClosedMesh(two));
}

TEST(RayShadows, AreaLightGivesAPenumbra) {
    Scene s = LoadScene("soft-shadow");
    // The floor point under the sphere's edge: a row of pixels through the shadow's middle.
    RenderResult r;
    Trace t = RayTraceRecord(s, Options(Shading::Raytrace, 160, 120),
                             Selection::Rect(0, 85, 159, 85), &r);
    int umbra = 0, penumbra = 0, lit = 0;
    for (const RayTree& tree : t.rays) {
        if (!tree.nodes[0].hit || tree.nodes[0].object != 0) continue;  // the floor
        float seen = 0.0f;
        int samples = 0;
        for (const RayNode& n : tree.nodes)
            if (n.kind == RayKind::Shadow && n.parent == 0) {
                seen += n.visibility;
                ++samples;
            }
        EXPECT_EQ(samples, 36);  // 6 x 6 stratified samples
        if (seen == 0.0f)
            ++umbra;
        else if (seen == float(samples))
            ++lit;
        else
            ++penumbra;
    }
    EXPECT_GT(umbra, 0);
    EXPECT_GT(penumbra, 4);
    EXPECT_GT(lit, 0);
}

// ---------------------------------------------------------------------------------------------
// Ray trees, determinism, robustness
// ---------------------------------------------------------------------------------------------

TEST(RayTree, ContributionsSumToThePixel) {
    struct Case {
        const char* scene;
        int supersample;
    };
    for (const Case& c :
         {Case{"glass-sphere", 1}, Case{"mirror-sphere", 1}, Case{"soft-shadow", 1},
          Case{"shadows-two-lights", 1}, Case{"glass-sphere", 2}, Case{"bench-sphere", 3}}) {
        Scene s = LoadScene(c.scene);
        RenderOptions o = Options(Shading::Raytrace, 80, 60);
        o.supersample = c.supersample;
        RenderResult r;
        Trace t = RayTraceRecord(s, o, Selection::Rect(30, 20, 49, 39), &r);
        ASSERT_EQ(t.rays.size(), 400u);
        EXPECT_EQ(t.shading, "raytrace");
        EXPECT_EQ(t.width, 80);
        EXPECT_EQ(t.height, 60);
        EXPECT_TRUE(t.y_down);
        for (const RayTree& tree : t.rays) {
            // The recorded pixel is the rendered one, bit for bit.
            ASSERT_EQ(tree.pixel, Pixel(r, tree.x, tree.y))
                << c.scene << " " << tree.x << "," << tree.y;
            glm::dvec3 sum(0.0);
            for (const RayNode& n : tree.nodes) sum += glm::dvec3(n.contribution);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(sum[k], tree.pixel[k], 2e-6 * (1.0 + tree.pixel[k]))
                    << c.scene << " pixel " << tree.x << "," << tree.y << " channel " << k;
            for (size_t i = 0; i < tree.nodes.size(); ++i) {
                EXPECT_EQ(tree.nodes[i].id, int(i));
                EXPECT_LT(tree.nodes[i].parent, int(i));
            }
        }
    }
}

// Whitted's recursion read off the tree at the glass sphere's centre pixel: local + k_r I_r +
// k_t I_t is the pixel, k_r and k_t are the glass's reflectivity 0.1 and transparency 0.9 (no
// Fresnel weighting in this scene), the local part is the primary's own contribution and its two
// shadow rays', and every node lands in exactly one part.
TEST(RayTree, WhittedSplitAtThePrimaryHit) {
    Scene s = LoadScene("glass-sphere");
    RenderOptions o = Options(Shading::Raytrace, 80, 60);
    RenderResult r;
    const Trace t = RayTraceRecord(s, o, Selection::Pixel(40, 30), &r);
    ASSERT_EQ(t.rays.size(), 1u);
    const RayTree& tree = t.rays[0];
    ASSERT_EQ(tree.nodes[0].kind, RayKind::Primary);
    ASSERT_TRUE(tree.nodes[0].hit);
    ASSERT_EQ(s.objects[size_t(tree.nodes[0].object)].material.transparency, 0.9f) << "the primary ray hits the glass";
    const WhittedSplit w = SplitAtPrimaryHit(tree);
    EXPECT_EQ(w.primaries, 1);
    EXPECT_EQ(w.local_rays + w.reflected_rays + w.refracted_rays, int(tree.nodes.size()));
    ASSERT_GE(w.reflection, 0);
    ASSERT_GE(w.refraction, 0);
    EXPECT_EQ(tree.nodes[size_t(w.reflection)].kind, RayKind::Reflection);
    EXPECT_EQ(tree.nodes[size_t(w.refraction)].kind, RayKind::Refraction);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(w.k_r[c], 0.1f, 1e-6f);
        EXPECT_NEAR(w.k_t[c], 0.9f, 1e-6f);
        EXPECT_NEAR(w.Sum()[c], tree.pixel[c], 2e-6f * (1.0f + tree.pixel[c])) << "channel " << c;
        EXPECT_GT(w.refracted[c], 0.0f) << "light comes through the glass";
        EXPECT_NEAR(w.k_r[c] * w.I_r[c], w.reflected[c], 1e-7f) << "channel " << c;
        EXPECT_NEAR(w.k_t[c] * w.I_t[c], w.refracted[c], 1e-7f) << "channel " << c;
    }
    // The local part by hand: the primary's own term and its shadow rays' (its direct children).
    Color local = tree.nodes[0].contribution;
    int shadow_children = 0;
    for (const RayNode& n : tree.nodes)
        if (n.parent == 0 && n.kind == RayKind::Shadow) local += n.contribution, ++shadow_children;
    EXPECT_EQ(w.local_rays, 1 + shadow_children);
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(w.local[c], local[c]);
    // Supersampled: the parts still sum to the pixel, and k_r, k_t are left at zero.
    o.supersample = 2;
    const Trace t2 = RayTraceRecord(s, o, Selection::Pixel(40, 30), &r);
    const WhittedSplit w2 = SplitAtPrimaryHit(t2.rays[0]);
    EXPECT_EQ(w2.primaries, 4);
    EXPECT_EQ(w2.k_t, Color(0.0f));
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(w2.Sum()[c], t2.rays[0].pixel[c], 2e-6f * (1.0f + t2.rays[0].pixel[c])) << "channel " << c;
}

TEST(RayTracer, BitIdenticalForAnyThreadCount) {
    for (const char* name : {"mirror-sphere", "soft-shadow"}) {
        Scene s = LoadScene(name);
        RenderOptions o = Options(Shading::Raytrace, 100, 75, 1);
        o.supersample = 2;
        RenderResult one = RayRender(s, o);
        for (int threads : {2, 3, 8}) {
            o.threads = threads;
            RenderResult many = RayRender(s, o);
            EXPECT_EQ(one.framebuffer.color.pixels, many.framebuffer.color.pixels)
                << name << " threads " << threads;
            EXPECT_EQ(one.framebuffer.depth, many.framebuffer.depth);
            EXPECT_EQ(one.framebuffer.polygon, many.framebuffer.polygon);
            EXPECT_EQ(one.stats.shadow_rays, many.stats.shadow_rays);
            EXPECT_EQ(one.stats.secondary_rays, many.stats.secondary_rays);
        }
    }
}

TEST(RayTracer, NoNaNOrInfinitePixelInAnyBuiltinScene) {
    for (const BuiltinScene& b : BuiltinScenes()) {
        Scene s = LoadScene(b.name);
        for (Shading sh : {Shading::Raytrace, Shading::Reference}) {
            RenderOptions o = Options(sh, 64, 48, 2);
            o.supersample = sh == Shading::Raytrace ? 2 : 1;
            RenderResult r = RayRender(s, o);
            size_t covered = 0;
            for (size_t i = 0; i < r.framebuffer.color.pixels.size(); ++i) {
                ASSERT_TRUE(IsFinite(r.framebuffer.color.pixels[i]))
                    << b.name << " " << ShadingName(sh) << " pixel " << i;
                ASSERT_GE(r.framebuffer.color.pixels[i].r, 0.0f);
                if (r.framebuffer.polygon[i] >= 0) {
                    ++covered;
                    ASSERT_GT(r.framebuffer.depth[i], 0.0f);
                    ASSERT_LT(r.framebuffer.depth[i], 1.0f);
                    ASSERT_LT(size_t(r.framebuffer.polygon[i]),
                              std::max<size_t>(1, s.PolygonCount()));
                }
            }
            EXPECT_EQ(covered, r.stats.pixels_shaded);
            EXPECT_GT(covered, 0u) << b.name;
        }
    }
}

TEST(RayTracer, DegenerateRaysAndGeometryStayFinite) {
    // A mesh with a zero-area triangle and a sliver, seen edge-on and face-on.
    Scene s = BenchSphere(16);
    Mesh& m = s.objects[0].mesh;
    uint32_t b = uint32_t(m.positions.size());
    m.positions.push_back(Vec3(0, 0, 1.5f));
    m.positions.push_back(Vec3(0, 0, 1.5f));
    m.positions.push_back(Vec3(1e-7f, 0, 1.5f));
    m.normals.push_back(Vec3(0, 0, 1));
    m.normals.push_back(Vec3(0, 0, -1));  // opposite normals: interpolation may cancel
    m.normals.push_back(Vec3(0, 0, 1));
    m.AddFace({b, b + 1, b + 2});
    m.AddFace({b, b + 2, b + 1});
    ComputeFaceNormals(m);
    s.objects[0].closed = false;
    RenderResult r = RayRender(s, Options(Shading::Raytrace, 33, 33));
    for (const Color& c : r.framebuffer.color.pixels) ASSERT_TRUE(IsFinite(c));
}

TEST(RayTracer, NoHolesInBenchSphere256) {
    // Embree with default flags leaks 2 pixels of bench-sphere 256 at 1024 x 1024 through
    // shared edges. Here: no background pixel whose four neighbours are all covered.
    Scene s = BenchSphere(256);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(SHADELAB_SANITIZED)
    const int n = 512;  // slow under a sanitizer
#else
    const int n = 1024;
#endif
    RenderResult r = RayRender(s, Options(Shading::Raytrace, n, n, 2));
    const auto& id = r.framebuffer.polygon;
    int holes = 0;
    for (int y = 1; y + 1 < n; ++y)
        for (int x = 1; x + 1 < n; ++x) {
            const size_t i = size_t(y) * n + size_t(x);
            holes +=
                id[i] < 0 && id[i - 1] >= 0 && id[i + 1] >= 0 && id[i - n] >= 0 && id[i + n] >= 0;
        }
    EXPECT_EQ(holes, 0);
    // A disc of radius 0.8536 n/2 px: 599 900 px at n = 1024.
    EXPECT_GT(double(r.stats.pixels_shaded), 0.98 * 3.14159 * 0.25 * 0.8536 * 0.8536 * n * n);
}

TEST(RayTracer, RejectsScanlineShadings) {
    Scene s = BenchSphere(8);
    EXPECT_THROW(RayRender(s, Options(Shading::Gouraud, 8, 8)), InputError);
}

// ---------------------------------------------------------------------------------------------
// Against the rasterizer
// ---------------------------------------------------------------------------------------------

TEST(RayTracer, AgreesWithRasterPhongWhereBothCover) {
    // bench-sphere's mesh with the light at the eye (so no pixel is in a shadow the rasterizer
    // cannot draw), Phong shading with perspective-correct normal interpolation against the
    // tracer's barycentric interpolation at the exact hit point. Both interpolate the same
    // vertex normals linearly over each triangle and evaluate the same illumination model, so
    // they differ by rounding only.
    // Stated tolerance: every commonly covered pixel within 1e-4 (1/40 of an 8-bit step), the
    // same polygon id on 99.9% of them, coverage different on at most 0.1% (silhouette samples).
    Scene s = BenchSphere(64);
    s.lights[0].position = s.camera.eye;
    RenderOptions o = Options(Shading::Phong, 256, 256);
    o.interpolation = Interpolation::Perspective;
    RenderResult raster;
    try {
        raster = RasterRender(s, o);
    } catch (const std::exception& e) {
        GTEST_SKIP() << "rasterizer not available yet: " << e.what();
    }
    o.shading = Shading::Raytrace;
    RenderResult ray = RayRender(s, o);
    Mask ma = raster.framebuffer.CoverageMask(), mb = ray.framebuffer.CoverageMask();
    ErrorStats e = CompareImages(raster.framebuffer.color, ray.framebuffer.color, &ma, &mb);
    EXPECT_GT(e.pixels, 30000u);
    EXPECT_LT(e.max_abs, 1e-4) << "at " << e.max_x << "," << e.max_y << " rms " << e.rms;
    size_t same_polygon = 0;
    for (size_t i = 0; i < ma.size(); ++i)
        same_polygon +=
            ma[i] && mb[i] && raster.framebuffer.polygon[i] == ray.framebuffer.polygon[i];
    EXPECT_GE(double(same_polygon), 0.999 * double(e.pixels));
    EXPECT_LE(double(e.only_a + e.only_b), 0.001 * double(e.pixels));
}

}  // namespace
}  // namespace shadelab
