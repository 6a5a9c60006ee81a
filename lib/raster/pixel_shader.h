// The illumination model per pixel for Phong spans (raster/rasterizer.cpp): the arithmetic of
// Illuminate() (shade/illumination.cpp) with the per-light constants hoisted out of the span,
// once per pixel (operator()) or for a chunk of pixels in lanes (ShadeChunk).
#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "raster/lanes.h"
#include "scene/scene.h"
#include "shade/illumination.h"

namespace shadelab::raster {

struct PixelShader {
    struct PointLight {
        bool directional;
        Vec3 position, L_dir;   // L_dir: directional lights' constant L
        Color I_l;
        Attenuation att;
    };
    Color ambient{0.0f};
    std::vector<PointLight> lights;
    Color kd_Od{0.0f}, ks_Os{0.0f};
    float k_d = 0.0f, k_s = 0.0f, n = 1.0f;
    int int_n = 0;
    // Specular bases below this have base^n below the smallest normal float: their term is 0
    // (it could not change a colour of at least one ulp of 1e-38), and no power goes through
    // the processor's slow subnormal arithmetic (docs/hardening.md).
    float min_base = 0.0f;
    bool blinn = false, ortho = false;
    bool avx2 = false;  // ShadeChunk takes the eight-lane AVX2 path
    Vec3 eye{0.0f}, ortho_V{0.0f}, fallback_V{0.0f};
    // Checkerboard materials: O_d varies with P (DiffuseColorAt), so no constant folding.
    bool checker = false;
    Material material;
    Color I_a{0.0f};

    PixelShader(const Scene& scene, const Material& m) {
        ambient = AmbientTerm(m, scene.ambient);
        checker = m.checker;
        material = m;
        I_a = scene.ambient;
        for (const Light& l : scene.lights) {
            PointLight p;
            p.directional = l.kind == LightKind::Directional;
            p.position = l.position;
            if (l.kind == LightKind::Area) p.position += 0.5f * (l.edge_u + l.edge_v);
            p.L_dir = -l.direction;
            p.I_l = l.intensity;
            p.att = l.attenuation;
            lights.push_back(p);
        }
        k_d = m.k_d; k_s = m.k_s; n = m.n;
        // Integer exponents by repeated squaring (a few ulp from std::pow, many times faster).
        int_n = (n >= 1.0f && n <= 1024.0f && n == std::floor(n)) ? int(n) : 0;
        if (int_n > 0) {
            min_base = float(std::pow(double(std::numeric_limits<float>::min()), 1.0 / int_n));
            while (PowInt(min_base, unsigned(int_n)) < std::numeric_limits<float>::min())
                min_base = std::nextafter(min_base, 1.0f);
        }
        kd_Od = m.color; ks_Os = m.specular_color;
        blinn = scene.specular == SpecularModel::Blinn;
        ortho = scene.camera.projection == Projection::Orthographic;
#if SHADELAB_HAS_AVX2_PATH
        avx2 = ProcessorHasAvx2();
#endif
        eye = scene.camera.eye;
        fallback_V = glm::normalize(scene.camera.eye - scene.camera.target);
        ortho_V = fallback_V;
    }

    Vec3 ToEye(const Vec3& P) const {  // Camera::ToEye
        if (ortho) return ortho_V;
        Vec3 d = eye - P;
        float len = glm::length(d);
        return len > 0.0f ? d / len : fallback_V;
    }

    // The same model for up to kChunk pixels at once, in passes over the chunk, eight lanes at a
    // time with AVX2 where the processor has it, else four (raster/lanes.h; GCC vector
    // extensions: the compiler would not vectorize float compares under -ftrapping-math). One
    // pixel's model is a long chain of dependent divisions and square roots; in passes, the
    // groups of a chunk are independent work the processor overlaps, so the chunk should be
    // full: 16 or 32 pixels cost 2.9 ns each, 8 pixels 3.3 ns (BM_PhongShaderBatch; the rasterizer queues pixels from
    // many spans into one chunk: PhongQueue in raster/scan.h). Every division and square root
    // is unconditional on a safe operand, selects come after; the arithmetic is Illuminate()'s, lane by lane,
    // except that unit vectors are formed with one reciprocal and three products (within an ulp
    // of Illuminate's three divisions). N is renormalized here (a zero normal stays zero) and the
    // unit normals are returned in Nu. `lanes` is a multiple of kLanes, at most kChunk.
    static constexpr int kChunk = 32;
    static constexpr int kLanes = 8;
    bool vectorizable() const { return !checker && (n == 0.0f || int_n > 0); }
    //
    // The chunk's N and P (interpolated, not yet renormalized) as arrays: N x, y, z, P x, y, z.
    struct Input {
        const float* attr[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    };
    void ShadeChunk(int lanes, const Input& in, float* Nux, float* Nuy, float* Nuz, float* r, float* g,
                    float* b) const {
#if SHADELAB_HAS_AVX2_PATH
        if (avx2) {
            ShadeChunkAvx2(lanes, in, Nux, Nuy, Nuz, r, g, b);
            return;
        }
#endif
        ShadeChunkLanes<F4>(lanes, in, Nux, Nuy, Nuz, r, g, b);
    }
#if SHADELAB_HAS_AVX2_PATH
    // The eight-lane instantiations, compiled for AVX2 (flatten: every call inside is inlined,
    // so all of it is AVX2 code).
    SHADELAB_AVX2 __attribute__((flatten)) void ShadeChunkAvx2(int lanes, const Input& in, float* Nux, float* Nuy,
                                                               float* Nuz, float* r, float* g, float* b) const {
        ShadeChunkLanes<F8>(lanes, in, Nux, Nuy, Nuz, r, g, b);
    }
#endif
    template <class F4>  // F4 or F8: four or eight lanes
    void ShadeChunkLanes(int lanes, const Input& in, float* Nux, float* Nuy, float* Nuz, float* r, float* g,
                         float* b) const {
        using L = LaneOps<F4>;
        using I4 = typename L::I;
        constexpr int W = int(sizeof(F4) / sizeof(float));
        // (lambdas, not function pointers: they are inlined in the four-lane build too)
        auto Splat = [](float v) { return L::Splat(v); };
        auto Load = [](const float* p) { return L::Load(p); };
        auto Store = [](float* p, F4 v) { L::Store(p, v); };
        auto Select = [](I4 mask, F4 a, F4 b) { return L::Select(mask, a, b); };
        auto Sqrt = [](F4 v) { return L::Sqrt(v); };
        const F4 one = Splat(1.0f), zero = Splat(0.0f);
        // The interpolated attribute k (0-2: N, 3-5: P) of the lanes from pixel j of the chunk.
        auto Attr = [&](int k, int j) -> F4 { return Load(in.attr[k] + j); };
        float Vx[kChunk], Vy[kChunk], Vz[kChunk];
        // 1. The renormalized interpolated normal; V toward the eye (Camera::ToEye); ambient.
        for (int j = 0; j < lanes; j += W) {
            const F4 nx = Attr(0, j), ny = Attr(1, j), nz = Attr(2, j);
            const F4 len2 = nx * nx + ny * ny + nz * nz;
            const F4 inv = one / Sqrt(Select(len2 > zero, len2, one));
            Store(Nux + j, nx * inv); Store(Nuy + j, ny * inv); Store(Nuz + j, nz * inv);
            F4 vx = Splat(ortho_V.x), vy = Splat(ortho_V.y), vz = Splat(ortho_V.z);
            if (!ortho) {
                const F4 dx = Splat(eye.x) - Attr(3, j), dy = Splat(eye.y) - Attr(4, j),
                         dz = Splat(eye.z) - Attr(5, j);
                const F4 d2 = dx * dx + dy * dy + dz * dz;
                const I4 ok = d2 > zero;
                const F4 vinv = one / Sqrt(Select(ok, d2, one));  // one division, three products
                vx = Select(ok, dx * vinv, vx); vy = Select(ok, dy * vinv, vy); vz = Select(ok, dz * vinv, vz);
            }
            Store(Vx + j, vx); Store(Vy + j, vy); Store(Vz + j, vz);
            Store(r + j, Splat(ambient.r)); Store(g + j, Splat(ambient.g)); Store(b + j, Splat(ambient.b));
        }
        for (const PointLight& l : lights) {
            float Fa[kChunk], Base[kChunk], Lit[kChunk];
            I4 highlight = I4{} != I4{};  // some lit lane has a positive specular base
            // 2. L and the attenuation f; N.L and the diffuse term; the specular base.
            for (int j = 0; j < lanes; j += W) {
                const F4 nx = Load(Nux + j), ny = Load(Nuy + j), nz = Load(Nuz + j);
                F4 lx = Splat(l.L_dir.x), ly = Splat(l.L_dir.y), lz = Splat(l.L_dir.z), f = one;
                if (!l.directional) {
                    const F4 dx = Splat(l.position.x) - Attr(3, j), dy = Splat(l.position.y) - Attr(4, j),
                             dz = Splat(l.position.z) - Attr(5, j);
                    const F4 d2 = dx * dx + dy * dy + dz * dz;
                    const I4 ok = d2 > zero;
                    const F4 d = Sqrt(Select(ok, d2, one));
                    const F4 inv = one / d;
                    lx = Select(ok, dx * inv, zero);  // a light exactly on the surface lights nothing
                    ly = Select(ok, dy * inv, zero);
                    lz = Select(ok, dz * inv, zero);
                    if (l.att.enabled) {  // f(d) = min(1, 1/(a0 + a1 d + a2 d^2))
                        const F4 dd = Select(ok, d, zero);
                        const F4 denom = Splat(l.att.a0) + dd * (Splat(l.att.a1) + dd * Splat(l.att.a2));
                        f = Select(denom <= one, one, one / Select(denom <= one, one, denom));
                    }
                }
                const F4 NdotL = nx * lx + ny * ly + nz * lz;
                const I4 lit = NdotL > zero;  // light behind the surface: no diffuse, no specular
                const F4 Ir = Splat(l.I_l.r) * f, Ig = Splat(l.I_l.g) * f, Ib = Splat(l.I_l.b) * f;
                const F4 diff = Select(lit, Splat(k_d) * NdotL, zero);
                Store(r + j, Load(r + j) + Ir * diff * Splat(kd_Od.r));
                Store(g + j, Load(g + j) + Ig * diff * Splat(kd_Od.g));
                Store(b + j, Load(b + j) + Ib * diff * Splat(kd_Od.b));
                if (k_s == 0.0f) continue;
                const F4 vx = Load(Vx + j), vy = Load(Vy + j), vz = Load(Vz + j);
                F4 base;
                if (!blinn) {  // V.R, R = 2 (N.L) N - L
                    const F4 two = Splat(2.0f);
                    const F4 rx = two * NdotL * nx - lx, ry = two * NdotL * ny - ly, rz = two * NdotL * nz - lz;
                    base = vx * rx + vy * ry + vz * rz;
                } else {  // N.H, H = (L + V)/|L + V|
                    const F4 hx = lx + vx, hy = ly + vy, hz = lz + vz;
                    const F4 len2 = hx * hx + hy * hy + hz * hz;
                    const I4 ok = len2 > zero;
                    base = Select(ok, (nx * hx + ny * hy + nz * hz) / Sqrt(Select(ok, len2, one)), zero);
                }
                const I4 visible = (base >= Splat(min_base)) & (base > zero);
                Store(Base + j, Select(visible, base, zero));
                Store(Fa + j, f);
                Store(Lit + j, Select(lit, one, zero));
                highlight |= visible & lit;
            }
            if (k_s == 0.0f) continue;
            // No highlight in the chunk: every specular term is 0 (for n >= 1; 0^0 = 1), so
            // adding them would change nothing.
            if (int_n > 0 && !L::Any(highlight)) continue;
            // 3. base^n by repeated squaring, every group of the chunk at each step (in
            // registers: G independent chains).
            constexpr int G = kChunk / W;
            F4 power[G], square[G];
            for (int k = 0; k < G; ++k) {
                square[k] = k * W < lanes ? Load(Base + k * W) : zero;
                power[k] = one;
            }
            for (unsigned e = unsigned(int_n); e;) {  // (no square beyond base^n: it could be subnormal)
                if (e & 1u)
                    for (int k = 0; k < G; ++k) power[k] *= square[k];
                e >>= 1u;
                if (e)
                    for (int k = 0; k < G; ++k) square[k] *= square[k];
            }
            float Spec[kChunk];
            for (int k = 0; k < G; ++k)
                if (k * W < lanes) Store(Spec + k * W, power[k]);
            // 4. The specular term.
            for (int j = 0; j < lanes; j += W) {
                const F4 f = Load(Fa + j);
                const F4 Ir = Splat(l.I_l.r) * f, Ig = Splat(l.I_l.g) * f, Ib = Splat(l.I_l.b) * f;
                const F4 ks = Select(Load(Lit + j) > zero, Splat(k_s) * Load(Spec + j), zero);
                Store(r + j, Load(r + j) + Ir * ks * Splat(ks_Os.r));
                Store(g + j, Load(g + j) + Ig * ks * Splat(ks_Os.g));
                Store(b + j, Load(b + j) + Ib * ks * Splat(ks_Os.b));
            }
        }
    }

    // Illuminate(scene, m, P, N, V): ambient + per light diffuse and specular.
    Color operator()(const Vec3& P, const Vec3& N) const {
        const Vec3 V = ToEye(P);
        const Color Od = checker ? DiffuseColorAt(material, P) : kd_Od;
        Color I = checker ? material.k_a * I_a * Od : ambient;
        for (const PointLight& l : lights) {
            Vec3 L;
            Color I_l = l.I_l;
            if (l.directional) {
                L = l.L_dir;
            } else {
                Vec3 toLight = l.position - P;
                float d = glm::length(toLight);
                L = d > 0.0f ? toLight / d : Vec3(0.0f);
                I_l = l.I_l * AttenuationFactor(l.att, d);
            }
            float NdotL = glm::dot(N, L);
            if (!(NdotL > 0.0f)) continue;  // light behind the surface
            I += I_l * (k_d * NdotL) * Od;
            if (k_s == 0.0f) continue;
            float base;
            if (!blinn) {
                Vec3 R = 2.0f * NdotL * N - L;  // R = 2(N.L)N - L
                base = glm::dot(V, R);
            } else {
                Vec3 H = L + V;
                float len = glm::length(H);
                base = len > 0.0f ? glm::dot(N, H) / len : 0.0f;
            }
            base = base > 0.0f && base >= min_base ? base : 0.0f;
            float spec = n == 0.0f ? 1.0f : int_n > 0 ? PowInt(base, unsigned(int_n)) : std::pow(base, n);
            I += I_l * (k_s * spec) * ks_Os;
        }
        return I;
    }
};

}  // namespace shadelab::raster
