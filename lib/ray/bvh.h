// A bounding volume hierarchy over triangles: binned SAH build, flattened node array, ordered
// closest-hit traversal and any-hit traversal for shadow rays.
//
// Build (Wald 2007, "On fast construction of SAH-based BVHs"): at each node the triangles'
// centroids are dropped into kBins bins along each axis; the split between two bins with the
// lowest surface area heuristic cost  C = 1 + (A_left N_left + A_right N_right) / A  is taken if
// it beats the leaf cost N. Nodes are stored in one array; an inner node's two children are
// adjacent (first, first + 1), a leaf names its run of triangles, which are stored in leaf order.
//
// For speed the binary tree is then collapsed into a 4-wide one (each node keeps up to four
// children's boxes side by side, "structure of arrays", so one SSE instruction tests four boxes;
// Dammertz et al. 2008, Wald et al. 2008). The binary traversal is kept beside it: it is the one
// to read first, and the tests check both against brute force.
//
// Traversal visits the nearer child first and skips nodes whose entry lies beyond the nearest
// hit so far. The box test follows Ize (JCGT 2013, "Robust BVH ray traversal"): the exit
// distance is enlarged by 2 gamma(3) so rounding never rejects a box the ray truly touches, which
// together with the watertight triangle test keeps rays from slipping between triangles.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "ray/ray.h"

namespace shadelab {

struct BvhTriangle {
    Vec3 p0, p1, p2;
};

struct BvhNode {
    Vec3 bmin;
    uint32_t first;  // inner: index of the first child; leaf: first triangle
    Vec3 bmax;
    uint32_t count;  // 0: inner node; otherwise the number of triangles in the leaf
};
static_assert(sizeof(BvhNode) == 32);

// Four children's boxes, lane i for child i. child[i] is a node index (count[i] == 0), a run of
// count[i] triangles starting at child[i], or empty (count[i] == 0 and child[i] == kEmpty,
// with an inverted box that no ray enters).
struct alignas(64) Bvh4Node {
    static constexpr uint32_t kEmpty = ~0u;
    float min_x[4], min_y[4], min_z[4];
    float max_x[4], max_y[4], max_z[4];
    uint32_t child[4];
    uint32_t count[4];
};
static_assert(sizeof(Bvh4Node) == 128);

struct BvhBuildStats {
    size_t nodes = 0, leaves = 0, max_depth = 0, max_leaf = 0;
};

class Bvh {
public:
    static constexpr int kBins = 16;
    static constexpr uint32_t kMaxLeaf = 8;  // leaves never hold more than this
    static constexpr int kMaxSahDepth = 56;  // deeper: median splits, so depth stays bounded
    static constexpr int kStackSize = 128;

    // Builds the tree over `triangles`. They are kept in leaf order: stored triangle i is input
    // triangle order()[i].
    void Build(std::vector<BvhTriangle> triangles);

    // Nearest hit with t in (ray.t_min, ray.t_max); `index` is the stored triangle index.
    // (4-wide traversal.)
    bool Closest(const Ray& ray, TriangleHit& hit, uint32_t& index) const;
    // Whether anything is hit with t in (ray.t_min, ray.t_max). (4-wide traversal.)
    bool Any(const Ray& ray) const;
    // The same over the binary tree: the readable version, same answers.
    bool ClosestBinary(const Ray& ray, TriangleHit& hit, uint32_t& index) const;
    bool AnyBinary(const Ray& ray) const;

    const std::vector<uint32_t>& order() const { return order_; }
    const std::vector<BvhTriangle>& triangles() const { return tris_; }
    const std::vector<BvhNode>& nodes() const { return nodes_; }
    const std::vector<Bvh4Node>& nodes4() const { return nodes4_; }
    const BvhBuildStats& build_stats() const { return stats_; }
    bool empty() const { return tris_.empty(); }

private:
    void Collapse();  // nodes_ -> nodes4_
    std::vector<BvhNode> nodes_;
    std::vector<Bvh4Node> nodes4_;
    std::vector<BvhTriangle> tris_;
    std::vector<uint32_t> order_;
    BvhBuildStats stats_;
};

}  // namespace shadelab
