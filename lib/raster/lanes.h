// Lanes for the span loops and the Phong pixel shader (GCC/Clang vector extensions).
//
// F4 is four floats (SSE2, which every x86-64 has). F8 is eight floats for code compiled for
// AVX2 (SHADELAB_AVX2 functions), F16 sixteen for AVX-512 (SHADELAB_AVX512), each chosen at run
// time where the processor has it (PixelShader::ShadeChunk). Every lane does exactly the scalar
// arithmetic it replaces (IEEE additions, products, divisions and square roots, never fused
// multiply-adds: the project builds without -march, AVX2 code is compiled without FMA, and
// lib/ is compiled with -ffp-contract=off because AVX-512 code could fuse), so four, eight and
// sixteen lanes and the scalar loop the trace records give the same bits.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SHADELAB_X86 1
#else
#define SHADELAB_X86 0
#endif
// The eight-lane path needs GCC: it relies on GCC inlining default-target helpers into the
// `flatten` AVX2 function, where Clang rejects any default-target function that takes or returns
// a 256-bit vector. Clang builds (the fuzzers) take the four-lane path everywhere.
#if SHADELAB_X86 && !defined(__clang__)
#define SHADELAB_HAS_AVX2_PATH 1
#define SHADELAB_AVX2 __attribute__((target("avx2")))
// With DQ (mask <-> vector moves) GCC keeps the vector extensions' compares and selects in mask
// registers; with AVX-512F alone it takes them apart lane by lane.
#define SHADELAB_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw")))
#else
#define SHADELAB_HAS_AVX2_PATH 0
#define SHADELAB_AVX2
#define SHADELAB_AVX512
#endif

#include "core/math.h"

namespace shadelab::raster {

// Whether to take the AVX2 code paths: the processor has AVX2 and SHADELAB_NO_AVX2 is not set.
bool ProcessorHasAvx2();
// The same for the AVX-512 paths (F, DQ, VL and BW; SHADELAB_NO_AVX512 turns them off, and so
// does SHADELAB_NO_AVX2: then only SSE2 is left).
bool ProcessorHasAvx512();

// base^e by repeated squaring (no square beyond the last bit of e).
inline float PowInt(float base, unsigned e) {
    float result = 1.0f;
    while (e) {
        if (e & 1u) result *= base;
        e >>= 1u;
        if (e) base *= base;
    }
    return result;
}

// n as the exponent PowInt takes: n itself when it is a whole number from 1 to 1024, else 0
// (then std::pow or PowTable).
inline int IntegerExponent(float n) { return (n >= 1.0f && n <= 1024.0f && n == std::floor(n)) ? int(n) : 0; }

// The smallest base whose e-th power (PowInt) is a normal float: below it the power is 0 to
// every colour's precision, and computing it would go through slow subnormal arithmetic.
inline float MinPowerBase(int e) {
    float b = float(std::pow(double(std::numeric_limits<float>::min()), 1.0 / e));
    while (PowInt(b, unsigned(e)) < std::numeric_limits<float>::min()) b = std::nextafter(b, 1.0f);
    return b;
}

typedef float F4 __attribute__((vector_size(16)));
typedef int32_t I4 __attribute__((vector_size(16)));
typedef float F8 __attribute__((vector_size(32)));
typedef int32_t I8 __attribute__((vector_size(32)));
typedef float F16 __attribute__((vector_size(64)));
typedef int32_t I16 __attribute__((vector_size(64)));

// Lane shuffles: GCC and Clang spell them differently.
#if defined(__clang__)
#define SHADELAB_SHUFFLE2(a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#define SHADELAB_SHUFFLE1(a, ...) __builtin_shufflevector(a, a, __VA_ARGS__)
#else
#define SHADELAB_SHUFFLE2(a, b, ...) __builtin_shuffle(a, b, I4{__VA_ARGS__})
#define SHADELAB_SHUFFLE1(a, ...) __builtin_shuffle(a, I4{__VA_ARGS__})
#endif

inline F4 Splat(float v) { return F4{v, v, v, v}; }
inline F4 Load(const float* p) { F4 v; std::memcpy(&v, p, sizeof v); return v; }
inline void Store(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline I4 LoadI(const int32_t* p) { I4 v; std::memcpy(&v, p, sizeof v); return v; }
inline void StoreI(int32_t* p, I4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 Select(I4 mask, F4 a, F4 b) { return mask ? a : b; }
inline I4 SelectI(I4 mask, I4 a, I4 b) { return mask ? a : b; }
inline bool AnyLane(I4 mask) {  // some lane of a comparison's result is set
#if SHADELAB_X86
    return _mm_movemask_ps(_mm_castsi128_ps(__m128i(mask))) != 0;
#else
    return (mask[0] | mask[1] | mask[2] | mask[3]) != 0;
#endif
}
inline bool AllLanes(I4 mask) {  // every lane of a comparison's result is set
#if SHADELAB_X86
    return _mm_movemask_ps(_mm_castsi128_ps(__m128i(mask))) == 0xF;
#else
    return (mask[0] & mask[1] & mask[2] & mask[3]) != 0;
#endif
}
inline F4 Sqrt(F4 v) {
#if SHADELAB_X86
    return _mm_sqrt_ps(v);
#else
    return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

// The three 16-byte words of four consecutive pixels' colours in a row of Colors
// (r0 g0 b0 r1 | g1 b1 r2 g2 | b2 r3 g3 b3).
struct ColorWords4 {
    F4 w[3];
};
inline ColorWords4 InterleaveColors4(F4 r, F4 g, F4 b) {
    static_assert(sizeof(Color) == 3 * sizeof(float));
    return {{SHADELAB_SHUFFLE2(SHADELAB_SHUFFLE2(r, g, 0, 4, 0, 1), b, 0, 1, 4, 3),
             SHADELAB_SHUFFLE2(SHADELAB_SHUFFLE2(g, b, 1, 5, 2, 2), r, 0, 1, 6, 3),
             SHADELAB_SHUFFLE2(SHADELAB_SHUFFLE2(b, r, 2, 7, 3, 3), g, 0, 1, 7, 2)}};
}
// Those words into the row, each pixel only where its `write` lane is set.
inline void StoreColorWords4(Color* dst, const ColorWords4& c, I4 write) {
    float* p = &dst[0].x;
    if (AllLanes(write)) {  // the common case: no need to read what is there
        for (int k = 0; k < 3; ++k) Store(p + 4 * k, c.w[k]);
        return;
    }
    const I4 mask[3] = {SHADELAB_SHUFFLE1(write, 0, 0, 0, 1), SHADELAB_SHUFFLE1(write, 1, 1, 2, 2),
                        SHADELAB_SHUFFLE1(write, 2, 3, 3, 3)};
    for (int k = 0; k < 3; ++k) Store(p + 4 * k, Select(mask[k], c.w[k], Load(p + 4 * k)));
}

// Four pixels' r, g, b lanes as twelve floats r0 g0 b0 r1 ... b3 (a row of Colors).
inline void InterleaveRGB(F4 r, F4 g, F4 b, float* out) {
    const ColorWords4 w = InterleaveColors4(r, g, b);
    for (int k = 0; k < 3; ++k) Store(out + 4 * k, w.w[k]);
}
#if SHADELAB_HAS_AVX2_PATH
// The same for eight and sixteen pixels. Output word k (W floats) holds floats kW .. kW + W - 1 of
// the interleaved row, float i being channel i % 3 of pixel i / 3: two two-input shuffles a word,
// r and g first (indices W.. pick from g; b's places take anything), then b into b's places
// (indices W.. pick from b, the others keep the first shuffle's float). Generated from that rule.
SHADELAB_AVX2 inline void InterleaveRGB(F8 r, F8 g, F8 b, float* out) {
    const I8 rg[3] = {{0, 8, 0, 1, 9, 0, 2, 10}, {0, 3, 11, 0, 4, 12, 0, 5}, {13, 0, 6, 14, 0, 7, 15, 0}};
    const I8 rgb[3] = {{0, 1, 8, 3, 4, 9, 6, 7}, {10, 1, 2, 11, 4, 5, 12, 7}, {0, 13, 2, 3, 14, 5, 6, 15}};
    for (int k = 0; k < 3; ++k) {
        const F8 w = __builtin_shuffle(__builtin_shuffle(r, g, rg[k]), b, rgb[k]);
        std::memcpy(out + 8 * k, &w, sizeof w);
    }
}
SHADELAB_AVX512 inline void InterleaveRGBWords(F16 r, F16 g, F16 b, F16 w[3]) {
    const I16 rg[3] = {{0, 16, 0, 1, 17, 0, 2, 18, 0, 3, 19, 0, 4, 20, 0, 5},
                       {21, 0, 6, 22, 0, 7, 23, 0, 8, 24, 0, 9, 25, 0, 10, 26},
                       {0, 11, 27, 0, 12, 28, 0, 13, 29, 0, 14, 30, 0, 15, 31, 0}};
    const I16 rgb[3] = {{0, 1, 16, 3, 4, 17, 6, 7, 18, 9, 10, 19, 12, 13, 20, 15},
                        {0, 21, 2, 3, 22, 5, 6, 23, 8, 9, 24, 11, 12, 25, 14, 15},
                        {26, 1, 2, 27, 4, 5, 28, 7, 8, 29, 10, 11, 30, 13, 14, 31}};
    for (int k = 0; k < 3; ++k) w[k] = __builtin_shuffle(__builtin_shuffle(r, g, rg[k]), b, rgb[k]);
}
SHADELAB_AVX512 inline void InterleaveRGB(F16 r, F16 g, F16 b, float* out) {
    F16 w[3];
    InterleaveRGBWords(r, g, b, w);
    std::memcpy(out, w, sizeof w);
}
#endif

// The same operations on any lane type, for code written once for F4, F8 and F16.
template <class F>
struct LaneOps;
template <>
struct LaneOps<F4> {
    using I = I4;
    static F4 Splat(float v) { return raster::Splat(v); }
    static F4 Load(const float* p) { return raster::Load(p); }
    static void Store(float* p, F4 v) { raster::Store(p, v); }
    static F4 Select(I4 mask, F4 a, F4 b) { return mask ? a : b; }
    static F4 Sqrt(F4 v) { return raster::Sqrt(v); }
    static bool Any(I4 mask) { return AnyLane(mask); }
};
#if SHADELAB_HAS_AVX2_PATH
// Only ever inlined into SHADELAB_AVX2 functions.
template <>
struct LaneOps<F8> {
    using I = I8;
    SHADELAB_AVX2 static F8 Splat(float v) { return F8{v, v, v, v, v, v, v, v}; }
    SHADELAB_AVX2 static F8 Load(const float* p) { F8 v; std::memcpy(&v, p, sizeof v); return v; }
    SHADELAB_AVX2 static void Store(float* p, F8 v) { std::memcpy(p, &v, sizeof v); }
    SHADELAB_AVX2 static F8 Select(I8 mask, F8 a, F8 b) { return mask ? a : b; }
    SHADELAB_AVX2 static F8 Sqrt(F8 v) { return _mm256_sqrt_ps(v); }
    SHADELAB_AVX2 static bool Any(I8 mask) { return _mm256_movemask_ps(_mm256_castsi256_ps(__m256i(mask))) != 0; }
};
// Only ever inlined into SHADELAB_AVX512 functions.
template <>
struct LaneOps<F16> {
    using I = I16;
    SHADELAB_AVX512 static F16 Splat(float v) { return F16{v, v, v, v, v, v, v, v, v, v, v, v, v, v, v, v}; }
    SHADELAB_AVX512 static F16 Load(const float* p) { F16 v; std::memcpy(&v, p, sizeof v); return v; }
    SHADELAB_AVX512 static void Store(float* p, F16 v) { std::memcpy(p, &v, sizeof v); }
    SHADELAB_AVX512 static F16 Select(I16 mask, F16 a, F16 b) { return mask ? a : b; }
    // (as _mm512_sqrt_ps, without its "undefined" pass-through operand, which GCC 12 warns about)
    SHADELAB_AVX512 static F16 Sqrt(F16 v) {
        return __builtin_ia32_sqrtps512_mask(v, v, __mmask16(-1), _MM_FROUND_CUR_DIRECTION);
    }
    SHADELAB_AVX512 static bool Any(I16 mask) { return _mm512_movepi32_mask(__m512i(mask)) != 0; }
};
#endif

}  // namespace shadelab::raster
