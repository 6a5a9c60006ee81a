#include "ray/bvh.h"

#include <algorithm>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace shadelab {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// 1 + 2 gamma(3), gamma(n) = n u / (1 - n u), u = 2^-24 (Ize 2013; pbrt 4.3.2).
constexpr float kExitPad = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

struct Aabb {
    Vec3 lo{kInf}, hi{-kInf};
    void Grow(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void Grow(const Aabb& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    float HalfArea() const {
        if (lo.x > hi.x) return 0.0f;
        Vec3 e = hi - lo;
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

struct BuildTask {
    uint32_t node, begin, end, depth;
};

// Entry distance of the ray into the node's box, or infinity when it misses it within
// [t_min, t_max]. Per axis the ray enters through the bound on the side its direction comes
// from (near_x: the max bound when the direction is negative). NaN from 0 * inf (origin on a
// slab plane of a zero-direction axis) drops out: every min/max keeps its first (running)
// operand when the second is NaN.
[[gnu::always_inline]] inline float BoxEntry(const BvhNode& n, const PreparedRay& r, float t_min, float t_max) {
    const float tx0 = ((r.near_x ? n.bmax.x : n.bmin.x) - r.origin.x) * r.inv_dir.x;
    const float tx1 = ((r.near_x ? n.bmin.x : n.bmax.x) - r.origin.x) * r.inv_dir.x;
    const float ty0 = ((r.near_y ? n.bmax.y : n.bmin.y) - r.origin.y) * r.inv_dir.y;
    const float ty1 = ((r.near_y ? n.bmin.y : n.bmax.y) - r.origin.y) * r.inv_dir.y;
    const float tz0 = ((r.near_z ? n.bmax.z : n.bmin.z) - r.origin.z) * r.inv_dir.z;
    const float tz1 = ((r.near_z ? n.bmin.z : n.bmax.z) - r.origin.z) * r.inv_dir.z;
    const float t_near = std::max(std::max(std::max(t_min, tx0), ty0), tz0);
    const float t_far = std::min(std::min(std::min(t_max, tx1), ty1), tz1);
    return t_near <= t_far * kExitPad ? t_near : kInf;
}

}  // namespace

void Bvh::Build(std::vector<BvhTriangle> input) {
    nodes_.clear();
    tris_.clear();
    order_.clear();
    stats_ = {};
    const uint32_t n = uint32_t(input.size());
    if (n == 0) return;

    // Per-triangle bounds and centroids, in the array the build partitions (kept together so
    // every pass over a node reads memory in order).
    struct Prim {
        Aabb box;
        Vec3 c;          // centroid of the box
        uint32_t index;  // input triangle
    };
    std::vector<Prim> prims(n);
    for (uint32_t i = 0; i < n; ++i) {
        prims[i].box.Grow(input[i].p0);
        prims[i].box.Grow(input[i].p1);
        prims[i].box.Grow(input[i].p2);
        prims[i].c = 0.5f * (prims[i].box.lo + prims[i].box.hi);
        prims[i].index = i;
    }

    nodes_.reserve(2 * size_t(n));
    nodes_.push_back({});
    std::vector<BuildTask> stack{{0, 0, n, 0}};
    while (!stack.empty()) {
        BuildTask task = stack.back();
        stack.pop_back();
        const uint32_t count = task.end - task.begin;
        stats_.max_depth = std::max<size_t>(stats_.max_depth, task.depth);

        // Bounds of the node and of its centroids.
        Aabb box, cbox;
        for (uint32_t i = task.begin; i < task.end; ++i) {
            box.Grow(prims[i].box);
            cbox.Grow(prims[i].c);
        }
        BvhNode& node = nodes_[task.node];
        node.bmin = box.lo;
        node.bmax = box.hi;
        auto make_leaf = [&] {
            BvhNode& leaf = nodes_[task.node];
            leaf.first = task.begin;
            leaf.count = count;
            stats_.leaves++;
            stats_.max_leaf = std::max<size_t>(stats_.max_leaf, count);
        };
        if (count <= 1) {
            make_leaf();
            continue;
        }

        // Find the best binned SAH split over the three axes (one pass fills all three).
        uint32_t mid = task.begin;
        const Vec3 extent = cbox.hi - cbox.lo;
        int best_axis = -1, best_bin = -1;
        float best_cost = kInf;
        if (task.depth < uint32_t(kMaxSahDepth)) {
            Vec3 scale(0.0f);
            for (int axis = 0; axis < 3; ++axis)
                scale[axis] = extent[axis] > 0.0f ? float(kBins) / extent[axis] : 0.0f;
            Aabb bin_box[3][kBins];
            uint32_t bin_count[3][kBins] = {};
            for (uint32_t i = task.begin; i < task.end; ++i) {
                const Prim& p = prims[i];
                for (int axis = 0; axis < 3; ++axis) {
                    int b = std::min(kBins - 1, int((p.c[axis] - cbox.lo[axis]) * scale[axis]));
                    bin_count[axis][b]++;
                    bin_box[axis][b].Grow(p.box);
                }
            }
            for (int axis = 0; axis < 3; ++axis) {
                if (!(extent[axis] > 0.0f)) continue;
                // Sweep from the right, then from the left: cost of splitting after bin b.
                float right_area[kBins];
                uint32_t right_count[kBins];
                Aabb acc;
                uint32_t cnt = 0;
                for (int b = kBins - 1; b > 0; --b) {
                    acc.Grow(bin_box[axis][b]);
                    cnt += bin_count[axis][b];
                    right_area[b] = acc.HalfArea();
                    right_count[b] = cnt;
                }
                acc = Aabb{};
                cnt = 0;
                for (int b = 0; b < kBins - 1; ++b) {
                    acc.Grow(bin_box[axis][b]);
                    cnt += bin_count[axis][b];
                    if (cnt == 0 || right_count[b + 1] == 0) continue;
                    float cost =
                        acc.HalfArea() * float(cnt) + right_area[b + 1] * float(right_count[b + 1]);
                    if (cost < best_cost) {
                        best_cost = cost;
                        best_axis = axis;
                        best_bin = b;
                    }
                }
            }
        }
        const float area = box.HalfArea();
        // SAH: traversal cost 1 against the leaf cost `count` (one per triangle test).
        const float split_cost = best_axis >= 0 && area > 0.0f ? 1.0f + best_cost / area : kInf;
        if (best_axis >= 0 && (split_cost < float(count) || count > kMaxLeaf)) {
            const float scale = float(kBins) / extent[best_axis];
            const float lo = cbox.lo[best_axis];
            auto it = std::partition(prims.begin() + task.begin, prims.begin() + task.end,
                                     [&](const Prim& p) {
                                         return std::min(kBins - 1,
                                                         int((p.c[best_axis] - lo) * scale)) <=
                                                best_bin;
                                     });
            mid = uint32_t(it - prims.begin());
        } else if (count <= kMaxLeaf) {
            make_leaf();
            continue;
        }
        if (mid == task.begin || mid == task.end) {
            // No useful SAH split (deep node or equal centroids): median on the widest axis.
            int axis =
                extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
            mid = task.begin + count / 2;
            std::nth_element(prims.begin() + task.begin, prims.begin() + mid,
                             prims.begin() + task.end, [&](const Prim& a, const Prim& b) {
                                 return a.c[axis] < b.c[axis] ||
                                        (a.c[axis] == b.c[axis] && a.index < b.index);
                             });
        }
        const uint32_t left = uint32_t(nodes_.size());
        nodes_[task.node].first = left;
        nodes_[task.node].count = 0;
        nodes_.push_back({});
        nodes_.push_back({});
        // Push right first so the left subtree is built (and laid out) first.
        stack.push_back({left + 1, mid, task.end, task.depth + 1});
        stack.push_back({left, task.begin, mid, task.depth + 1});
    }

    std::vector<uint32_t> idx(n);
    for (uint32_t i = 0; i < n; ++i) idx[i] = prims[i].index;
    tris_.resize(n);
    order_ = std::move(idx);
    for (uint32_t i = 0; i < n; ++i) tris_[i] = input[order_[i]];
    stats_.nodes = nodes_.size();
    Collapse();
}

void Bvh::Collapse() {
    nodes4_.clear();
    if (nodes_.empty()) return;
    // Each wide node takes a binary node's children, then keeps replacing its largest inner
    // child by that child's two children until it has four (or only leaves are left).
    struct Work {
        uint32_t binary, wide;
    };
    std::vector<Work> work{{0, 0}};
    nodes4_.push_back({});
    while (!work.empty()) {
        const Work w = work.back();
        work.pop_back();
        std::vector<uint32_t> kids;
        const BvhNode& root = nodes_[w.binary];
        if (root.count > 0) {
            kids.push_back(w.binary);  // a lone leaf (a tree of one leaf)
        } else {
            kids = {root.first, root.first + 1};
            for (;;) {
                if (kids.size() >= 4) break;
                int best = -1;
                float best_area = -1.0f;
                for (size_t i = 0; i < kids.size(); ++i) {
                    const BvhNode& k = nodes_[kids[i]];
                    if (k.count > 0) continue;
                    Aabb b;
                    b.Grow(k.bmin);
                    b.Grow(k.bmax);
                    if (b.HalfArea() > best_area) {
                        best_area = b.HalfArea();
                        best = int(i);
                    }
                }
                if (best < 0) break;
                const uint32_t first = nodes_[kids[size_t(best)]].first;
                kids[size_t(best)] = first;
                kids.insert(kids.begin() + best + 1, first + 1);
            }
        }
        for (int lane = 0; lane < 4; ++lane) {
            Bvh4Node& n = nodes4_[w.wide];
            if (size_t(lane) >= kids.size()) {
                n.min_x[lane] = n.min_y[lane] = n.min_z[lane] = kInf;
                n.max_x[lane] = n.max_y[lane] = n.max_z[lane] = -kInf;
                n.child[lane] = Bvh4Node::kEmpty;
                n.count[lane] = 0;
                continue;
            }
            const BvhNode& k = nodes_[kids[size_t(lane)]];
            n.min_x[lane] = k.bmin.x;
            n.min_y[lane] = k.bmin.y;
            n.min_z[lane] = k.bmin.z;
            n.max_x[lane] = k.bmax.x;
            n.max_y[lane] = k.bmax.y;
            n.max_z[lane] = k.bmax.z;
            if (k.count > 0) {
                n.child[lane] = k.first;
                n.count[lane] = k.count;
            } else {
                const uint32_t index = uint32_t(nodes4_.size());
                n.child[lane] = index;  // (n may move when nodes4_ grows: written before that)
                n.count[lane] = 0;
                nodes4_.push_back({});
                work.push_back({kids[size_t(lane)], index});
            }
        }
    }
}

bool Bvh::ClosestBinary(const Ray& ray, TriangleHit& hit, uint32_t& index) const {
    if (nodes_.empty()) return false;
    const PreparedRay r(ray);
    float t_best = ray.t_max;
    bool found = false;
    struct Entry {
        uint32_t node;
        float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    if (BoxEntry(nodes_[0], r, ray.t_min, t_best) == kInf) return false;
    uint32_t ni = 0;
    for (;;) {
        const BvhNode& node = nodes_[ni];
        if (node.count > 0) {
            // Leaf: test its triangles, shrinking t_best as hits are found.
            TriangleHit h;
            for (uint32_t i = node.first, e = node.first + node.count; i < e; ++i) {
                const BvhTriangle& tri = tris_[i];
                if (IntersectTriangle(r, tri.p0, tri.p1, tri.p2, ray.t_min, t_best, h)) {
                    t_best = h.t;
                    hit = h;
                    index = i;
                    found = true;
                }
            }
        } else {
            // Inner node: go to the nearer child, keep the farther one for later.
            uint32_t a = node.first, b = a + 1;
            float ta = BoxEntry(nodes_[a], r, ray.t_min, t_best);
            float tb = BoxEntry(nodes_[b], r, ray.t_min, t_best);
            if (tb < ta) {
                std::swap(a, b);
                std::swap(ta, tb);
            }
            if (ta != kInf) {
                if (tb != kInf) stack[sp++] = {b, tb};
                ni = a;
                continue;
            }
        }
        // Pop the next node that may still hold something nearer than t_best.
        for (;;) {
            if (sp == 0) return found;
            const Entry& e = stack[--sp];
            if (e.t <= t_best * kExitPad) {
                ni = e.node;
                break;
            }
        }
    }
}

bool Bvh::AnyBinary(const Ray& ray) const {
    if (nodes_.empty()) return false;
    const PreparedRay r(ray);
    uint32_t stack[kStackSize];
    int sp = 0;
    if (BoxEntry(nodes_[0], r, ray.t_min, ray.t_max) == kInf) return false;
    uint32_t ni = 0;
    for (;;) {
        const BvhNode& node = nodes_[ni];
        if (node.count > 0) {
            TriangleHit h;
            for (uint32_t i = node.first, e = node.first + node.count; i < e; ++i) {
                const BvhTriangle& tri = tris_[i];
                if (IntersectTriangle(r, tri.p0, tri.p1, tri.p2, ray.t_min, ray.t_max, h))
                    return true;
            }
        } else {
            uint32_t a = node.first, b = a + 1;
            bool hit_a = BoxEntry(nodes_[a], r, ray.t_min, ray.t_max) != kInf;
            bool hit_b = BoxEntry(nodes_[b], r, ray.t_min, ray.t_max) != kInf;
            if (hit_a) {
                if (hit_b) stack[sp++] = b;
                ni = a;
                continue;
            }
            if (hit_b) {
                ni = b;
                continue;
            }
        }
        if (sp == 0) return false;
        ni = stack[--sp];
    }
}

namespace {

// The entry distances of the ray into a wide node's four boxes: as BoxEntry, four lanes at a
// time. Returns a bit mask of the boxes entered within [t_min, t_max]; t_near gets the distances.
[[gnu::always_inline]] inline int BoxEntry4(const Bvh4Node& n, const PreparedRay& r, float t_min, float t_max, float t_near[4]) {
#if defined(__SSE2__)
    const float* lo_x = r.near_x ? n.max_x : n.min_x;
    const float* hi_x = r.near_x ? n.min_x : n.max_x;
    const float* lo_y = r.near_y ? n.max_y : n.min_y;
    const float* hi_y = r.near_y ? n.min_y : n.max_y;
    const float* lo_z = r.near_z ? n.max_z : n.min_z;
    const float* hi_z = r.near_z ? n.min_z : n.max_z;
    const __m128 ox = _mm_set1_ps(r.origin.x), oy = _mm_set1_ps(r.origin.y),
                 oz = _mm_set1_ps(r.origin.z);
    const __m128 ix = _mm_set1_ps(r.inv_dir.x), iy = _mm_set1_ps(r.inv_dir.y),
                 iz = _mm_set1_ps(r.inv_dir.z);
    const __m128 tx0 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(lo_x), ox), ix);
    const __m128 tx1 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(hi_x), ox), ix);
    const __m128 ty0 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(lo_y), oy), iy);
    const __m128 ty1 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(hi_y), oy), iy);
    const __m128 tz0 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(lo_z), oz), iz);
    const __m128 tz1 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(hi_z), oz), iz);
    // _mm_max_ps(a, b) returns b when either is NaN: the slab value goes first so a NaN slab
    // leaves the running value, exactly as std::max(running, slab) in BoxEntry.
    __m128 tn = _mm_max_ps(tx0, _mm_set1_ps(t_min));
    tn = _mm_max_ps(ty0, tn);
    tn = _mm_max_ps(tz0, tn);
    __m128 tf = _mm_min_ps(tx1, _mm_set1_ps(t_max));
    tf = _mm_min_ps(ty1, tf);
    tf = _mm_min_ps(tz1, tf);
    _mm_storeu_ps(t_near, tn);
    return _mm_movemask_ps(_mm_cmple_ps(tn, _mm_mul_ps(tf, _mm_set1_ps(kExitPad))));
#else
    int mask = 0;
    for (int i = 0; i < 4; ++i) {
        BvhNode b{Vec3(n.min_x[i], n.min_y[i], n.min_z[i]), 0,
                  Vec3(n.max_x[i], n.max_y[i], n.max_z[i]), 0};
        t_near[i] = BoxEntry(b, r, t_min, t_max);
        if (t_near[i] != kInf) mask |= 1 << i;
    }
    return mask;
#endif
}

struct WideEntry {
    uint32_t child, count;  // count > 0: a leaf's triangles
    float t;
};
}  // namespace

bool Bvh::Closest(const Ray& ray, TriangleHit& hit, uint32_t& index) const {
    if (nodes4_.empty()) return false;
    const PreparedRay r(ray);
    float t_best = ray.t_max;
    bool found = false;
    WideEntry stack[kStackSize * 3];
    int sp = 0;
    uint32_t child = 0, count = 0;  // the current node (count 0) or leaf (count > 0)
    for (;;) {
        if (count == 0) {
            const Bvh4Node& n = nodes4_[child];
            float t_near[4];
            int mask = BoxEntry4(n, r, ray.t_min, t_best, t_near);
            if (mask != 0) {
                int lane = __builtin_ctz(unsigned(mask));
                mask &= mask - 1;
                if (mask == 0) {  // one child entered: go straight there
                    child = n.child[lane];
                    count = n.count[lane];
                    continue;
                }
                // Several: push them sorted farthest first (insertion sort on the stack top),
                // then continue with the nearest.
                const int base = sp;
                for (mask |= 1 << lane; mask; mask &= mask - 1) {
                    lane = __builtin_ctz(unsigned(mask));
                    const float t = t_near[lane];
                    int j = sp++;
                    while (j > base && stack[j - 1].t < t) {
                        stack[j] = stack[j - 1];
                        --j;
                    }
                    stack[j] = {n.child[lane], n.count[lane], t};
                }
                --sp;
                child = stack[sp].child;
                count = stack[sp].count;
                continue;
            }
        } else {
            TriangleHit h;
            for (uint32_t i = child, end = child + count; i < end; ++i) {
                const BvhTriangle& tri = tris_[i];
                if (IntersectTriangle(r, tri.p0, tri.p1, tri.p2, ray.t_min, t_best, h)) {
                    t_best = h.t;
                    hit = h;
                    index = i;
                    found = true;
                }
            }
        }
        // Pop the next entry that may still hold something nearer than t_best.
        for (;;) {
            if (sp == 0) return found;
            --sp;
            if (stack[sp].t <= t_best * kExitPad) break;
        }
        child = stack[sp].child;
        count = stack[sp].count;
    }
}

bool Bvh::Any(const Ray& ray) const {
    if (nodes4_.empty()) return false;
    const PreparedRay r(ray);
    uint32_t stack[kStackSize * 3];
    int sp = 0;
    uint32_t node = 0;
    for (;;) {
        const Bvh4Node& n = nodes4_[node];
        float t_near[4];
        int next = -1;
        for (int mask = BoxEntry4(n, r, ray.t_min, ray.t_max, t_near); mask; mask &= mask - 1) {
            const int lane = __builtin_ctz(unsigned(mask));
            if (n.count[lane] > 0) {  // a leaf: test it now, any hit ends the search
                TriangleHit h;
                for (uint32_t i = n.child[lane], end = i + n.count[lane]; i < end; ++i) {
                    const BvhTriangle& tri = tris_[i];
                    if (IntersectTriangle(r, tri.p0, tri.p1, tri.p2, ray.t_min, ray.t_max, h))
                        return true;
                }
            } else if (next < 0) {
                next = int(n.child[lane]);
            } else {
                stack[sp++] = n.child[lane];
            }
        }
        if (next >= 0) {
            node = uint32_t(next);
        } else {
            if (sp == 0) return false;
            node = stack[--sp];
        }
    }
}

}  // namespace shadelab
