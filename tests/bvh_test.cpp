// The BVH against brute force: the same nearest hit (distance, and triangle up to exact ties)
// and the same any-hit answer for every ray, on random scenes; and its structural invariants.
#include "ray/bvh.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace shadelab {
namespace {

std::vector<BvhTriangle> RandomTriangles(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> pos(-10.0f, 10.0f), size(0.01f, 3.0f), unit(-1.0f, 1.0f);
    std::vector<BvhTriangle> tris;
    for (int i = 0; i < count; ++i) {
        Vec3 c(pos(rng), pos(rng), pos(rng));
        float s = size(rng);
        tris.push_back({c + s * Vec3(unit(rng), unit(rng), unit(rng)),
                        c + s * Vec3(unit(rng), unit(rng), unit(rng)),
                        c + s * Vec3(unit(rng), unit(rng), unit(rng))});
    }
    // A few clusters of equal centroids and exact duplicates: the build must cope.
    for (int i = 0; i < 20; ++i) tris.push_back(tris[size_t(i)]);
    return tris;
}

Ray RandomRay(std::mt19937& rng) {
    std::uniform_real_distribution<float> pos(-14.0f, 14.0f), unit(-1.0f, 1.0f);
    Ray r;
    r.origin = Vec3(pos(rng), pos(rng), pos(rng));
    Vec3 d;
    do d = Vec3(unit(rng), unit(rng), unit(rng));
    while (glm::length(d) < 0.1f);
    // Some rays along the axes (zero direction components: infinite inverse directions).
    switch (rng() % 8) {
        case 0:
            d = Vec3(d.x, 0.0f, 0.0f);
            break;
        case 1:
            d = Vec3(0.0f, d.y, d.z);
            break;
        default:
            break;
    }
    if (glm::length(d) == 0.0f) d = Vec3(0, 0, 1);
    r.direction = glm::normalize(d);
    if (rng() % 4 == 0) r.t_max = 8.0f;  // a bounded segment, like a shadow ray
    return r;
}

TEST(Bvh, NearestHitMatchesBruteForceOnRandomScenes) {
    std::mt19937 rng(12345);
    for (int scene = 0; scene < 6; ++scene) {
        const int count = scene == 0 ? 1 : 50 * (1 << scene);  // 1 .. 1600 triangles
        std::vector<BvhTriangle> tris = RandomTriangles(rng, count);
        Bvh bvh;
        bvh.Build(tris);
        int hits = 0;
        for (int i = 0; i < 4000; ++i) {
            const Ray ray = RandomRay(rng);
            const PreparedRay pr(ray);
            // Brute force: every triangle.
            bool bf_found = false;
            float bf_t = ray.t_max;
            std::vector<uint32_t> at_best;
            for (uint32_t k = 0; k < tris.size(); ++k) {
                TriangleHit h;
                if (IntersectTriangle(pr, tris[k].p0, tris[k].p1, tris[k].p2, ray.t_min, ray.t_max,
                                      h) &&
                    h.t <= bf_t) {
                    if (h.t < bf_t) at_best.clear();
                    bf_t = h.t;
                    bf_found = true;
                    at_best.push_back(k);
                }
            }
            TriangleHit hit;
            uint32_t index = 0;
            const bool found = bvh.Closest(ray, hit, index);
            ASSERT_EQ(found, bf_found) << "scene " << scene << " ray " << i;
            ASSERT_EQ(bvh.Any(ray), bf_found) << "scene " << scene << " ray " << i;
            // The binary traversal (the readable one) agrees with the wide one.
            TriangleHit hit2;
            uint32_t index2 = 0;
            ASSERT_EQ(bvh.ClosestBinary(ray, hit2, index2), bf_found)
                << "scene " << scene << " ray " << i;
            ASSERT_EQ(bvh.AnyBinary(ray), bf_found) << "scene " << scene << " ray " << i;
            if (bf_found) {
                ASSERT_EQ(hit2.t, bf_t) << "scene " << scene << " ray " << i;
            }
            if (!found) continue;
            ++hits;
            ASSERT_EQ(hit.t, bf_t) << "scene " << scene << " ray " << i;
            const uint32_t input = bvh.order()[index];
            EXPECT_NE(std::find(at_best.begin(), at_best.end(), input), at_best.end())
                << "scene " << scene << " ray " << i << ": triangle " << input
                << " is not among the nearest";
        }
        if (count > 100) {
            EXPECT_GT(hits, 100) << "scene " << scene << ": too few hits to mean anything";
        }
    }
}

TEST(Bvh, TreeInvariants) {
    std::mt19937 rng(7);
    std::vector<BvhTriangle> tris = RandomTriangles(rng, 3000);
    Bvh bvh;
    bvh.Build(tris);
    const auto& nodes = bvh.nodes();
    std::vector<int> seen(tris.size(), 0);
    for (const BvhNode& n : nodes) {
        if (n.count > 0) {
            EXPECT_LE(n.count, Bvh::kMaxLeaf);
            for (uint32_t i = n.first; i < n.first + n.count; ++i) {
                seen[bvh.order()[i]]++;
                const BvhTriangle& t = bvh.triangles()[i];
                for (const Vec3& p : {t.p0, t.p1, t.p2})
                    EXPECT_TRUE(glm::all(glm::lessThanEqual(n.bmin, p)) &&
                                glm::all(glm::lessThanEqual(p, n.bmax)));
            }
        } else {
            for (uint32_t c : {n.first, n.first + 1}) {
                ASSERT_LT(c, nodes.size());
                EXPECT_TRUE(glm::all(glm::lessThanEqual(n.bmin, nodes[c].bmin)) &&
                            glm::all(glm::lessThanEqual(nodes[c].bmax, n.bmax)));
            }
        }
    }
    for (size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], 1) << "triangle " << i;
    // The wide tree holds every triangle once too.
    std::vector<int> seen4(tris.size(), 0);
    for (const Bvh4Node& n : bvh.nodes4())
        for (int lane = 0; lane < 4; ++lane)
            for (uint32_t i = 0; i < n.count[lane]; ++i) seen4[bvh.order()[n.child[lane] + i]]++;
    for (size_t i = 0; i < seen4.size(); ++i)
        ASSERT_EQ(seen4[i], 1) << "triangle " << i << " (wide tree)";
    // Stored triangles are the input ones in leaf order.
    for (size_t i = 0; i < tris.size(); ++i)
        EXPECT_EQ(bvh.triangles()[i].p0, tris[bvh.order()[i]].p0);
    EXPECT_LE(bvh.build_stats().max_depth, size_t(Bvh::kStackSize - 1));
}

TEST(Bvh, BuildIsDeterministic) {
    std::mt19937 rng(99);
    std::vector<BvhTriangle> tris = RandomTriangles(rng, 2000);
    Bvh a, b;
    a.Build(tris);
    b.Build(tris);
    ASSERT_EQ(a.nodes().size(), b.nodes().size());
    EXPECT_EQ(a.order(), b.order());
}

TEST(Bvh, EmptyAndAllEqualCentroids) {
    Bvh empty;
    empty.Build({});
    TriangleHit h;
    uint32_t i;
    EXPECT_FALSE(empty.Closest(Ray{}, h, i));
    EXPECT_FALSE(empty.Any(Ray{}));
    // 100 copies of one triangle: no SAH split exists; the build must still bound leaf sizes.
    std::vector<BvhTriangle> same(100, BvhTriangle{Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)});
    Bvh bvh;
    bvh.Build(same);
    EXPECT_LE(bvh.build_stats().max_leaf, size_t(Bvh::kMaxLeaf));
    Ray r;
    r.origin = Vec3(0, 0, 5);
    r.direction = Vec3(0, 0, -1);
    ASSERT_TRUE(bvh.Closest(r, h, i));
    EXPECT_FLOAT_EQ(h.t, 5.0f);  // the plane z = 0 from z = 5
}

}  // namespace
}  // namespace shadelab
