// Micro-benchmarks (Google Benchmark): the inner loops the shading methods are made of.
//
//  - span loops: Gouraud direct (Eq 14-39 as written, vectorizable) against incremental
//    (Eq 14-41 style, a loop-carried add chain); Phong per pixel (normal lerp, normalize, the
//    illumination model; the rasterizer's shader on a batch, and its in-place span); fast Phong
//    forward differences (Eq 14-48, two additions per pixel)
//  - edge set-up: the textbook's per-edge x, dx/dy, I, dI/dy for a triangle's three edges
//  - fast-Phong set-up: SetupFastPhong for each form (the rasterizer's own code)
//  - BVH: build, closest-hit and any-hit traversal (the ray tracer's own code)
//
// The span and edge kernels are written here as the lecture states them (they are what the
// lecture's operation counts are about); the set-up and BVH benchmarks call the library.
// With SHADELAB_BENCH_SMOKE set every benchmark runs one iteration (ctest's smoke run).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "raster/pixel_shader.h"
#include "raster/fast_phong.h"
#include "raster/scan.h"
#include "ray/bvh.h"
#include "render/render.h"
#include "scene/scene_loader.h"
#include "shade/illumination.h"

namespace shadelab {
namespace {

bool Smoke() { return std::getenv("SHADELAB_BENCH_SMOKE") != nullptr; }
void Configure(benchmark::internal::Benchmark* b) {
    if (Smoke()) b->Iterations(1);
}

// ---------------------------------------------------------------------------------------------
// Span loops
// ---------------------------------------------------------------------------------------------

void BM_GouraudSpanDirect(benchmark::State& state) {
    const int n = int(state.range(0));
    std::vector<Color> out(static_cast<size_t>(n));
    const Color I4(0.1f, 0.2f, 0.3f), I5(0.9f, 0.8f, 0.7f);
    const Color dI = (I5 - I4) / float(n);
    for (auto _ : state) {
        for (int x = 0; x < n; ++x) out[size_t(x)] = I4 + float(x) * dI;  // [Eq 14-39] directly
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_GouraudSpanIncremental(benchmark::State& state) {
    const int n = int(state.range(0));
    std::vector<Color> out(static_cast<size_t>(n));
    const Color I4(0.1f, 0.2f, 0.3f), I5(0.9f, 0.8f, 0.7f);
    const Color dI = (I5 - I4) / float(n);
    for (auto _ : state) {
        Color I = I4;
        for (int x = 0; x < n; ++x) {
            out[size_t(x)] = I;
            I += dI;  // [Eq 14-41 style] one addition per pixel, loop-carried
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_PhongSpanInline(benchmark::State& state) {
    // Per pixel: N = N4 + x dN, normalize, diffuse and Phong specular for one point light with
    // L and V held constant (the cheapest honest Phong pixel).
    const int n = int(state.range(0));
    std::vector<Color> out(static_cast<size_t>(n));
    const Vec3 N4 = glm::normalize(Vec3(-0.5f, 0.2f, 0.8f)), N5 = glm::normalize(Vec3(0.5f, 0.1f, 0.9f));
    const Vec3 dN = (N5 - N4) / float(n);
    const Vec3 L = glm::normalize(Vec3(2, 2, 3)), V(0, 0, 1);
    const float ka = 0.1f, kd = 0.7f, ks = 0.5f;
    for (auto _ : state) {
        for (int x = 0; x < n; ++x) {
            const Vec3 N = glm::normalize(N4 + float(x) * dN);  // [Eq 14-42] then normalize
            const float NdotL = glm::dot(N, L);
            float I = ka;
            if (NdotL > 0.0f) {
                const Vec3 R = 2.0f * NdotL * N - L;
                const float RdotV = std::max(glm::dot(R, V), 0.0f);
                const float r2 = RdotV * RdotV, r4 = r2 * r2, r8 = r4 * r4, r16 = r8 * r8;
                I += kd * NdotL + ks * r16 * r16;  // n = 32 by squaring
            }
            out[size_t(x)] = Color(I);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_PhongShaderBatch(benchmark::State& state) {
    // The rasterizer's Phong shader (raster/pixel_shader.h) on one batch of `lanes` pixels of
    // bench-sphere's light and material: eight lanes (a short span on its own) leave the
    // processor little independent work; the rasterizer queues pixels into batches of kChunk.
    const int lanes = int(state.range(0));
    const Scene scene = BenchSphere(8);
    const raster::PixelShader shader(scene, scene.objects[0].material);
    constexpr int C = raster::PixelShader::kChunk;
    alignas(32) float attr[6][C], Nu[3][C], c[3][C];
    for (int j = 0; j < C; ++j) {
        const Vec3 N = glm::normalize(Vec3(0.3f + 0.1f * float(j) / C, 0.4f, 0.8f - 0.1f * float(j) / C));
        for (int k = 0; k < 3; ++k) attr[k][j] = attr[k + 3][j] = N[k];  // on the unit sphere: P = N
    }
    raster::PixelShader::Input in;
    for (int k = 0; k < 6; ++k) in.attr[k] = attr[k];
    for (auto _ : state) {
        shader.ShadeChunk(lanes, in, Nu[0], Nu[1], Nu[2], c[0], c[1], c[2]);
        benchmark::DoNotOptimize(c[0][0]);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * lanes);
}

void BM_PhongSpanInPlace(benchmark::State& state) {
    // The rasterizer's plain Phong span on AVX-512 or AVX2 (raster/scan.h, PhongSpanInPlace): the
    // depth test, N and P interpolated ([Eq 14-39]), the illumination model and the colour stores,
    // group by group in registers, on a span of n pixels of bench-sphere's light and material.
    // Each iteration first resets the span's depths (so every pixel passes again): n floats.
    // Against BM_PhongShaderBatch: the shader alone on a full queued batch.
    const int n = int(state.range(0));
    const Scene scene = BenchSphere(8);
    const raster::PixelShader shader(scene, scene.objects[0].material);
    if (!(shader.avx512 || shader.avx2)) {
        state.SkipWithError("no AVX2 or AVX-512 on this processor: spans are queued instead");
        return;
    }
    raster::Span sp;
    const Vec3 N4 = glm::normalize(Vec3(-0.5f, 0.2f, 0.8f)), N5 = glm::normalize(Vec3(0.5f, 0.1f, 0.9f));
    for (int k = 0; k < 3; ++k) {
        sp.a0[k] = sp.a0[k + 3] = N4[k];  // on the unit sphere: P = N
        sp.dadx[k] = sp.dadx[k + 3] = (N5[k] - N4[k]) / float(n);
    }
    sp.z0 = 0.5f;
    sp.dzdx = 1e-5f;
    std::vector<float> depth(static_cast<size_t>(n));
    std::vector<int32_t> ids(static_cast<size_t>(n));
    std::vector<Color> rgb(static_cast<size_t>(n));
    for (auto _ : state) {
        std::fill(depth.begin(), depth.end(), 1.0f);
        benchmark::DoNotOptimize(raster::PhongSpanInPlace<false>(sp, n, 7, depth.data(), ids.data(), &rgb[0].x, shader));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_PhongSpanIlluminate(benchmark::State& state) {
    // The same with the library's illumination model (lib/shade), as the rasterizer calls it.
    const int n = int(state.range(0));
    const Scene scene = BenchSphere(8);
    const Material& m = scene.objects[0].material;
    std::vector<Color> out(static_cast<size_t>(n));
    const Vec3 N4 = glm::normalize(Vec3(-0.5f, 0.2f, 0.8f)), N5 = glm::normalize(Vec3(0.5f, 0.1f, 0.9f));
    const Vec3 dN = (N5 - N4) / float(n);
    const Vec3 P4(-0.5f, 0.2f, 0.8f), dP = Vec3(1.0f, 0.0f, 0.1f) / float(n);
    for (auto _ : state) {
        for (int x = 0; x < n; ++x) {
            const Vec3 N = glm::normalize(N4 + float(x) * dN);
            const Vec3 P = P4 + float(x) * dP;
            out[size_t(x)] = Illuminate(scene, m, P, N, scene.camera.ToEye(P));
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

template <class T>
void BM_FastPhongSpanForwardDiff(benchmark::State& state) {
    // [Eq 14-48] along a span: f += d; d += 2 T5 (per channel: three such pairs).
    const int n = int(state.range(0));
    std::vector<Color> out(static_cast<size_t>(n));
    const T T5 = T(-3.2) / (T(n) * T(n)), T2 = T(3.2) / T(n);
    for (auto _ : state) {
        T f[3] = {T(0.1), T(0.12), T(0.14)}, d[3] = {T2 + T5, T2 + T5, T2 + T5};
        const T dd = T(2) * T5;
        for (int x = 0; x < n; ++x) {
            out[size_t(x)] = Color(float(f[0]), float(f[1]), float(f[2]));
            for (int c = 0; c < 3; ++c) {
                f[c] += d[c];
                d[c] += dd;
            }
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

void BM_FastPhongSpanDirect(benchmark::State& state) {
    // The same quadratic evaluated directly per pixel (Horner, vectorizable).
    const int n = int(state.range(0));
    std::vector<Color> out(static_cast<size_t>(n));
    const float T5 = -3.2f / (float(n) * float(n)), T2 = 3.2f / float(n);
    const Color T0(0.1f, 0.12f, 0.14f);
    for (auto _ : state) {
        for (int x = 0; x < n; ++x) {
            const float fx = float(x);
            out[size_t(x)] = T0 + Color(fx * (T2 + fx * T5));
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * n);
}

// ---------------------------------------------------------------------------------------------
// Edge set-up
// ---------------------------------------------------------------------------------------------

struct Edge {
    int y_start, y_end;   // first and last scanline (pixel-centre rows)
    float x, dxdy;        // x at the first scanline centre, step per scanline
    Color I, dIdy;        // [Eq 14-38] at the first scanline, [Eq 14-41] step
};

void BM_EdgeSetup(benchmark::State& state) {
    // The textbook's edge table entry for each of a triangle's three edges, for 4096 random
    // screen triangles with vertex intensities.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(0.0f, 1024.0f), val(0.0f, 1.0f);
    struct Tri {
        Vec2 p[3];
        Color I[3];
    };
    std::vector<Tri> tris(4096);
    for (Tri& t : tris)
        for (int k = 0; k < 3; ++k) {
            t.p[k] = Vec2(pos(rng), pos(rng));
            t.I[k] = Color(val(rng), val(rng), val(rng));
        }
    std::vector<Edge> edges(tris.size() * 3);
    for (auto _ : state) {
        size_t e = 0;
        for (const Tri& t : tris) {
            for (int k = 0; k < 3; ++k) {
                Vec2 a = t.p[k], b = t.p[(k + 1) % 3];
                Color Ia = t.I[k], Ib = t.I[(k + 1) % 3];
                if (a.y > b.y) {
                    std::swap(a, b);
                    std::swap(Ia, Ib);
                }
                Edge& E = edges[e++];
                E.y_start = int(std::ceil(a.y - 0.5f));
                E.y_end = int(std::ceil(b.y - 0.5f)) - 1;
                const float dy = b.y - a.y;
                const float inv = dy > 0.0f ? 1.0f / dy : 0.0f;
                E.dxdy = (b.x - a.x) * inv;
                const float y0 = float(E.y_start) + 0.5f - a.y;  // first scanline centre
                E.x = a.x + y0 * E.dxdy;
                E.dIdy = (Ib - Ia) * inv;
                E.I = Ia + y0 * E.dIdy;
            }
        }
        benchmark::DoNotOptimize(edges.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * int64_t(tris.size()));
}

// ---------------------------------------------------------------------------------------------
// Fast-Phong set-up (lib/raster/fast_phong)
// ---------------------------------------------------------------------------------------------

void BM_FastPhongSetup(benchmark::State& state) {
    const FastPhongForm form = FastPhongForm(state.range(0));
    Scene scene;
    Material m;
    FastPhongVertex v[3];
    MakeSpreadTriangle(10.0, v, scene, m);  // a 10 degree spread: accepted without subdivision
    size_t accepted = 0;
    for (auto _ : state) {
        const FastPhongTriangle t = SetupFastPhong(v, scene, m, form, 1.0f / 255.0f, 0);
        accepted += t.decision == FastPhongDecision::Accept;
        benchmark::DoNotOptimize(t);
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["accepted"] = double(accepted) / double(std::max<int64_t>(1, state.iterations()));
}

// ---------------------------------------------------------------------------------------------
// BVH (lib/ray/bvh)
// ---------------------------------------------------------------------------------------------

std::vector<BvhTriangle> SphereTriangles(int slices) {
    const Scene scene = BenchSphere(slices);
    const Mesh& mesh = scene.objects[0].mesh;
    std::vector<BvhTriangle> tris;
    for (size_t f = 0; f < mesh.FaceCount(); ++f) {
        const uint32_t* c = mesh.FaceBegin(f);
        for (uint32_t k = 1; k + 1 < mesh.FaceSize(f); ++k)
            tris.push_back({mesh.positions[c[0]], mesh.positions[c[k]], mesh.positions[c[k + 1]]});
    }
    return tris;
}

// Primary rays of bench-sphere's camera through `n` random pixels of a 1024 x 1024 image.
std::vector<Ray> PrimaryRays(size_t n) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1024.0f);
    const float t = std::tan(0.5f * 45.0f * 3.14159265f / 180.0f);
    std::vector<Ray> rays(n);
    for (Ray& r : rays) {
        const float x = (2.0f * u(rng) / 1024.0f - 1.0f) * t, y = (1.0f - 2.0f * u(rng) / 1024.0f) * t;
        r.origin = Vec3(0, 0, 3);
        r.direction = glm::normalize(Vec3(x, y, -1.0f));
    }
    return rays;
}

void BM_BvhBuild(benchmark::State& state) {
    const std::vector<BvhTriangle> tris = SphereTriangles(int(state.range(0)));
    for (auto _ : state) {
        Bvh bvh;
        bvh.Build(tris);
        benchmark::DoNotOptimize(bvh.nodes().data());
    }
    state.SetItemsProcessed(state.iterations() * int64_t(tris.size()));
}

void BM_BvhClosest(benchmark::State& state) {
    Bvh bvh;
    bvh.Build(SphereTriangles(int(state.range(0))));
    const std::vector<Ray> rays = PrimaryRays(4096);
    size_t hits = 0;
    for (auto _ : state) {
        for (const Ray& r : rays) {
            TriangleHit h;
            uint32_t index = 0;
            hits += bvh.Closest(r, h, index);
        }
    }
    benchmark::DoNotOptimize(hits);
    state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));  // rays per second
}

void BM_BvhAnyShadow(benchmark::State& state) {
    // Shadow rays from points on the sphere towards bench-sphere's light (2, 2, 3).
    Bvh bvh;
    bvh.Build(SphereTriangles(int(state.range(0))));
    std::mt19937 rng(13);
    std::normal_distribution<float> g;
    std::vector<Ray> rays(4096);
    for (Ray& r : rays) {
        const Vec3 p = glm::normalize(Vec3(g(rng), g(rng), g(rng))) * 1.001f;
        r.origin = p;
        r.direction = glm::normalize(Vec3(2, 2, 3) - p);
        r.t_max = glm::length(Vec3(2, 2, 3) - p);
    }
    size_t blocked = 0;
    for (auto _ : state)
        for (const Ray& r : rays) blocked += bvh.Any(r);
    benchmark::DoNotOptimize(blocked);
    state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
}

// ---------------------------------------------------------------------------------------------
// Whole frames, small (the full-size numbers are `shadelab bench`'s)
// ---------------------------------------------------------------------------------------------

void BM_RenderFrame256(benchmark::State& state) {
    const Scene scene = BenchSphere(64);
    RenderOptions o;
    o.shading = Shading(state.range(0));
    o.width = o.height = 256;
    for (auto _ : state) {
        try {
            RenderResult r = Render(scene, o);
            benchmark::DoNotOptimize(r.framebuffer.color.pixels.data());
        } catch (const std::exception& e) {
            state.SkipWithError(e.what());
            break;
        }
    }
    state.SetLabel(std::string(ShadingName(o.shading)));
}

BENCHMARK(BM_GouraudSpanDirect)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_GouraudSpanIncremental)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_PhongSpanInline)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_PhongSpanIlluminate)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_PhongShaderBatch)->Arg(8)->Arg(16)->Arg(raster::PixelShader::kChunk)->Apply(Configure);
BENCHMARK(BM_PhongSpanInPlace)->Arg(8)->Arg(25)->Arg(128)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_FastPhongSpanForwardDiff<float>)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_FastPhongSpanForwardDiff<double>)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_FastPhongSpanDirect)->Arg(64)->Arg(1024)->Apply(Configure);
BENCHMARK(BM_EdgeSetup)->Apply(Configure);
BENCHMARK(BM_FastPhongSetup)
    ->Arg(int(FastPhongForm::Vertex))
    ->Arg(int(FastPhongForm::Centroid))
    ->Arg(int(FastPhongForm::Quadratic))
    ->Apply(Configure);
BENCHMARK(BM_BvhBuild)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->Apply(Configure);
BENCHMARK(BM_BvhClosest)->Arg(64)->Arg(256)->Apply(Configure);
BENCHMARK(BM_BvhAnyShadow)->Arg(256)->Apply(Configure);
BENCHMARK(BM_RenderFrame256)
    ->DenseRange(int(Shading::Flat), int(Shading::Reference))
    ->Unit(benchmark::kMillisecond)
    ->Apply(Configure);

}  // namespace
}  // namespace shadelab

BENCHMARK_MAIN();
