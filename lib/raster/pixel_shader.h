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
    // The lane shader takes two reciprocals from one division where their product lies in this
    // range (far from float's denormals and overflow), and divides twice elsewhere.
    static constexpr float kMinReciprocalProduct = 1e-30f, kMaxReciprocalProduct = 1e30f;
    bool blinn = false, ortho = false;
    bool fused = false;   // Phong's V.R from unnormalized dot products, at most two lights (lanes .inc)
    // ... and with no specular or an integer exponent the passes run as one, lane group by lane
    // group in registers (ShadeChunk, and the rasterizer's in-place Phong spans).
    bool one_pass = false;
    bool avx2 = false;    // ShadeChunk takes the eight-lane AVX2 path
    bool avx512 = false;  // ... or the sixteen-lane AVX-512 path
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
        int_n = IntegerExponent(n);
        if (int_n > 0) min_base = MinPowerBase(int_n);
        kd_Od = m.color; ks_Os = m.specular_color;
        blinn = scene.specular == SpecularModel::Blinn;
        ortho = scene.camera.projection == Projection::Orthographic;
        fused = !blinn && lights.size() <= 2;
        one_pass = fused && (k_s == 0.0f || int_n > 0);
#if SHADELAB_HAS_AVX2_PATH
        avx2 = ProcessorHasAvx2();
        avx512 = ProcessorHasAvx512();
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

    // The same model for up to kChunk pixels at once, in passes over the chunk, sixteen lanes at
    // a time with AVX-512 where the processor has it, eight with AVX2, else four (raster/lanes.h;
    // GCC vector extensions: the compiler would not vectorize float compares under
    // -ftrapping-math; the passes are in raster/pixel_shader_lanes.inc). One pixel's model is a
    // long chain of dependent divisions and square roots; in passes, the groups of a chunk are
    // independent work the processor overlaps, so the chunk should be full (on SSE2 and for
    // incremental spans the rasterizer queues pixels from many spans into one chunk: PhongQueue
    // in raster/scan.h; on AVX2 and AVX-512 it shades each span in place by the same lane groups,
    // Group and GeneralGroup, which measured faster there). 32 pixels cost
    // 88 ns on eight AVX2 lanes and 60-63 ns on sixteen AVX-512 lanes (BM_PhongShaderBatch/32).
    // Every division and square root is unconditional on a safe operand, selects come after;
    // the arithmetic is Illuminate()'s, lane by lane, except that unit vectors are formed with
    // one reciprocal and three products (within an ulp of Illuminate's three divisions), and N's
    // and V's reciprocals come from one division (within two ulp; pixel_shader_lanes.inc). N is
    // renormalized here (a zero normal stays zero) and the unit normals are returned in Nu.
    // With Phong's V.R and at most two lights (`fused`) N, V and L are not normalized one by one:
    // N.L and V.R come from dot products of the unnormalized vectors, two square roots and one
    // division a pixel and a light instead of three and two (within 1.5e-5 of the general passes
    // on bench-sphere; Phong frame 3% faster). With one such light, an integer exponent and no
    // unit normals asked for (bench-sphere's case) the passes run as one, group by group in
    // registers, instead of keeping a dozen arrays of the chunk in memory between them: the same
    // operations, the same bits (BM_PhongShaderBatch/128 264 -> 230 ns; Phong frame 3% faster).
    // `lanes` is a multiple of LaneGroup(), at most kChunk; every array holds kChunk floats.
    // 128: the Phong queue (raster/scan.h) is shaded when it cannot take sixteen more pixels, so
    // with 32 a quarter of the shader's lanes idled and every batch of about 24 pixels paid the
    // per-chunk set-up; 128 made a Phong frame 8% faster (64: 5%, 256: the same as 128).
    static constexpr int kChunk = 128;
    int LaneGroup() const { return avx512 ? 16 : 8; }
    // `pixels` rounded up to whole lane groups.
    int RoundToLanes(int pixels) const { return (pixels + LaneGroup() - 1) & ~(LaneGroup() - 1); }
    bool vectorizable() const { return !checker && (n == 0.0f || int_n > 0); }
    //
    // The chunk's N and P (interpolated, not yet renormalized) as arrays: N x, y, z, P x, y, z.
    struct Input {
        const float* attr[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    };
    // `rgb`, when not null, also receives the colours interleaved (3 * kChunk floats, the layout
    // of a row of Colors), so that contiguous pixels are copied into the frame in one piece.
    // Nux, Nuy, Nuz receive the unit normals, or are null when the caller does not want them.
    void ShadeChunk(int lanes, const Input& in, float* Nux, float* Nuy, float* Nuz, float* r, float* g,
                    float* b, float* rgb = nullptr) const {
#if SHADELAB_HAS_AVX2_PATH
        if (avx512) {
            ShadeChunkLanesAvx512<F16>(lanes, in, Nux, Nuy, Nuz, r, g, b, rgb);
            return;
        }
        if (avx2) {
            ShadeChunkLanesAvx2<F8>(lanes, in, Nux, Nuy, Nuz, r, g, b, rgb);
            return;
        }
#endif
        ShadeChunkLanes<F4>(lanes, in, Nux, Nuy, Nuz, r, g, b, rgb);
    }
    // What the fused passes compute per lane group (pixel_shader_lanes.inc's View and Light
    // helpers, shared by the passes and the one-pass path, so that the two do the same arithmetic).
    template <class F4>
    struct FusedView {
        F4 n2, vx, vy, vz, v2, nv;  // n.n, v (unnormalized), v.v, n.v
    };
    template <class F4>
    struct FusedLight {
        F4 f, Ir, Ig, Ib;    // attenuation, and I_l f per channel
        F4 dr, dg, db;       // the diffuse term, per channel
        F4 base;             // the specular base V.R where visible, else 0
        typename LaneOps<F4>::I lit, visible;
    };
    // What the general passes compute per lane group and light (GeneralLight): the attenuation
    // f, I_l f per channel, the diffuse factor k_d N.L where lit, and (k_s > 0) the specular base
    // where visible, else 0.
    template <class F4>
    struct GeneralLightTerms {
        F4 f, I[3], diff, base;
        typename LaneOps<F4>::I lit, visible;
    };
#define SHADELAB_LANES_CAT_(a, b) a##b
#define SHADELAB_LANES_CAT(a, b) SHADELAB_LANES_CAT_(a, b)
    // ShadeChunkLanes<F4>, ShadeChunkLanesAvx2<F8>, ShadeChunkLanesAvx512<F16>: the same passes.
#define SHADELAB_LANES_NAME ShadeChunkLanes
#define SHADELAB_LANES_TARGET
#include "raster/pixel_shader_lanes.inc"
#undef SHADELAB_LANES_NAME
#undef SHADELAB_LANES_TARGET
#if SHADELAB_HAS_AVX2_PATH
#define SHADELAB_LANES_NAME ShadeChunkLanesAvx2
#define SHADELAB_LANES_TARGET SHADELAB_AVX2
#include "raster/pixel_shader_lanes.inc"
#undef SHADELAB_LANES_NAME
#undef SHADELAB_LANES_TARGET
#define SHADELAB_LANES_NAME ShadeChunkLanesAvx512
#define SHADELAB_LANES_TARGET SHADELAB_AVX512
#include "raster/pixel_shader_lanes.inc"
#undef SHADELAB_LANES_NAME
#undef SHADELAB_LANES_TARGET
#endif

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
