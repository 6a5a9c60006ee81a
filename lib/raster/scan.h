// Step 5 of the rasterizer (raster/rasterizer.cpp has the overview): scan conversion of one set-up
// polygon over the scanlines of a band, its spans and their pixel loops, and (in the recording
// instantiation) the trace events of the selected scanlines and pixels.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <unordered_map>
#include <string>
#include <vector>

#include "raster/lanes.h"
#include "raster/raster_internal.h"
#include "shade/illumination.h"
#include "trace/recorder.h"

// [[gnu::flatten]] for the recorder's helpers (Scanner::RecordPixel and the others). It costs
// compile time (rasterizer.cpp 16 -> 25 s at -O3, 27 -> 47 s under ThreadSanitizer), so the
// sanitizer builds, which check behaviour rather than speed, leave it out.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SHADELAB_FLATTEN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SHADELAB_FLATTEN
#endif
#endif
#ifndef SHADELAB_FLATTEN
#define SHADELAB_FLATTEN [[gnu::flatten]]
#endif

namespace shadelab::raster {

// ---------------------------------------------------------------------------------------------
// 5. Scan conversion
// ---------------------------------------------------------------------------------------------

// One span, ready for the pixel loop: values at the first pixel centre and per-pixel steps.
struct Span {
    int y = 0, x_begin = 0, x_end = 0;  // pixels [x_begin, x_end)
    double x4 = 0, x5 = 0;              // edge intersections
    float z4 = 0, z5 = 0, dzdx = 0, z0 = 0;
    float a4[kMaxAttr], a5[kMaxAttr];   // values at x4 and x5
    float dadx[kMaxAttr];               // increments along x
    float a0[kMaxAttr];                 // values at the first pixel centre
};

struct ActiveEdge {
    const Edge* e;
    int index;       // within the polygon's edge table
    double x;        // intersection with the current scanline
    float a[kMaxAttr];  // values at the intersection (direct, or stepped by Eq 14-41)
    float z;
};

constexpr int kMaxSorted = 64;  // active edges sorted through an index array

// Three consecutive attributes from o on (an RGB intensity, a normal or a position) as a Vec3.
inline Vec3 Vec3At(const float* v, int o) { return Vec3(v[o], v[o + 1], v[o + 2]); }

// Two floats and two doubles, for a span's set-up two attributes at a time.
typedef float F2 __attribute__((vector_size(8)));
typedef double D2 __attribute__((vector_size(16)));

// Left-to-right order of intersections; on a tie the edge leaning left below comes first.
inline bool Less(const ActiveEdge& a, const ActiveEdge& b) {
    return a.x < b.x || (a.x == b.x && a.e->dxdy < b.e->dxdy);
}

// ceil(v) clamped to [0, hi] (std::ceil is a library call on baseline x86-64, which has no
// rounding instruction; this is the same value).
inline int CeilClamped(double v, int hi) {
    if (!(v > 0.0)) return 0;
    if (v >= double(hi)) return hi;
    const int c = int(v);  // 0 < v < hi: truncation is floor
    return c + (double(c) < v ? 1 : 0);
}

// A band worker's view of the framebuffer.
struct Target {
    Color* color;
    float* depth;
    int32_t* polygon;
    int width;
};

inline Vec3 Normalized(Vec3 N) {
    const float len2 = glm::dot(N, N);
    return len2 > 0.0f ? N * (1.0f / std::sqrt(len2)) : N;  // a zero normal stays zero (no NaN)
}

// "NdotL0", "T3", "Ir_T5": a symbol and a number after it, without a std::string on the way.
inline Symbol Indexed(std::string_view stem, size_t k) {
    char buf[Symbol::kCapacity];
    const size_t n = std::min(stem.size(), sizeof buf);
    std::copy_n(stem.data(), n, buf);
    const auto end = std::to_chars(buf + n, buf + sizeof buf, k).ptr;
    return Symbol(std::string_view(buf, size_t(end - buf)));
}

// Sets an event's operands, with room for the `more` operands pushed after them (one allocation
// from the trace's arena per event).
inline void SetOps(OperandList& out, std::initializer_list<Operand> list, size_t more = 0) {
    out.reserve(list.size() + more);
    out.assign(list);
}

// The z-buffer test for the four pixels x .. x + 3 of a row, and the depth and polygon id
// written where the lane is `inside` the span and z is nearer than what is there. Lanes outside
// the span are read and written back unchanged, so the four pixels must lie in the row
// (x + 4 <= width: the row belongs to this thread's band). Returns the mask of pixels written
// (lanes -1). Deferred Phong calls this alone (its colours come later, from PhongQueue).
inline I4 DepthTestAndWriteDepth4(float* drow, int32_t* prow, int x, I4 inside, F4 z, I4 ids) {
    const F4 zbuf = Load(drow + x);
    const I4 pass = (z < zbuf) & inside;  // z-buffer: nearer than what is there
    Store(drow + x, Select(pass, z, zbuf));
    StoreI(prow + x, AllLanes(pass) ? ids : SelectI(pass, ids, LoadI(prow + x)));
    return pass;
}
// The same, and the colour (the row's three words) where the pixel was written.
inline I4 DepthTestAndWrite4(float* drow, int32_t* prow, Color* crow, int x, I4 inside, F4 z, I4 ids,
                             const ColorWords4& colour) {
    const I4 pass = DepthTestAndWriteDepth4(drow, prow, x, inside, z, ids);
    StoreColorWords4(crow + x, colour, pass);
    return pass;
}
// One pixel of the scalar loops: its depth, colour and polygon id when it passed the depth test.
// Returns the number of pixels written (0 or 1).
inline size_t WriteIfPassed(bool pass, float* drow, Color* crow, int32_t* prow, int x, float z, const Color& c,
                            int32_t id) {
    if (!pass) return 0;
    drow[x] = z;
    crow[x] = c;
    prow[x] = id;
    return 1;
}

inline I4 LaneIndex(int i) { return I4{i, i + 1, i + 2, i + 3}; }
// Which of four consecutive pixels each float of their three colour words belongs to
// (r0 g0 b0 r1 | g1 b1 r2 g2 | b2 r3 g3 b3).
inline constexpr F4 kWordPixel[3] = {{0, 0, 0, 1}, {1, 1, 2, 2}, {2, 3, 3, 3}};
inline I4 SplatI(int v) { return I4{v, v, v, v}; }

// Fast Phong in direct mode: the four quadratics (lanes r, g, b and the specular base) along the
// span from pixel centre (xc, yc) as polynomials in the pixel index i, q(i) = a + i (b + i c):
// a = q(xc, yc), b = T2 + T4 dy + 2 T5 dx, c = T5, with dx, dy from the quadratics' origin.
struct SpanQuadratics {
    F4 a, b, c;
};
inline SpanQuadratics SpanQuadraticsAt(const FastQuads& ft, double xc, double yc) {
    const F4* T = ft.T;
    const float dx = float(xc - ft.ox), dy = float(yc - ft.oy);
    return {T[0] + Splat(dy) * (T[1] + T[3] * Splat(dy)) + Splat(dx) * (T[2] + T[4] * Splat(dy) + T[5] * Splat(dx)),
            T[2] + T[4] * Splat(dy) + Splat(2.0f * dx) * T[5], T[5]};
}
// The r, g, b lanes of v laid out as a row's three words (r g b r | g b r g | b r g b).
inline ColorWords4 RgbWords(F4 v) {
    return ColorWords4{{SHADELAB_SHUFFLE1(v, 0, 1, 2, 0), SHADELAB_SHUFFLE1(v, 1, 2, 0, 1), SHADELAB_SHUFFLE1(v, 2, 0, 1, 2)}};
}
// [Eq 14-48] along the span for the four pixels i .. i + 3 as the row's words: each float of word
// k is pixel i + o's (o from kWordPixel) channel, a + (i + o) (b + (i + o) c).
inline ColorWords4 QuadraticWords4(const ColorWords4& a, const ColorWords4& b, const ColorWords4& c, int i) {
    ColorWords4 w;
    const F4 first = Splat(float(i));
    for (int k = 0; k < 3; ++k) {
        const F4 fo = first + kWordPixel[k];
        w.w[k] = a.w[k] + fo * (b.w[k] + fo * c.w[k]);
    }
    return w;
}
// How many of a span's n pixels from x the four-lane loop takes: all of them when the last
// group of four stays in the row, else the whole groups (the scalar loop does the rest).
inline int VectorPixels(int x, int n, int width) { return x + ((n + 3) & ~3) <= width ? n : n & ~3; }

inline size_t CountLanes(I4 passed) {  // `passed` holds minus the number of writes per lane
    return size_t(-(passed[0] + passed[1] + passed[2] + passed[3]));
}

// Phong pixels that passed the depth test, waiting for the illumination model: their N and P
// (interpolated, [Eq 14-39]) and where their colour goes. The model runs on a full batch of
// kChunk pixels at a time, whichever spans and polygons they came from: a span of 20 pixels shaded
// on its own leaves lanes idle and gives the processor too little independent work (on eight AVX2
// lanes, a batch of 8 cost 3.3 ns a pixel, of 16 or 32 2.9 ns: BM_PhongShaderBatch). Each pixel's
// arithmetic is the same whatever batch it is in, so the image is the same bits as shading span
// by span. (Measured again on AVX-512 and AVX2 in the fourteenth session, shading each span in
// place won over the queue: PhongSpanInPlace below. The queue is the SSE2 path's and the
// incremental spans'.)
struct PhongQueue {
    static constexpr int kCapacity = PixelShader::kChunk;
    alignas(32) float attr[6][kCapacity];
    // Where the colours go: runs of neighbouring pixels (run k covers the frame's pixels
    // run_at[k] .. run_at[k] + run_n[k] - 1), in queue order; a span's passing pixels make one.
    uint32_t run_at[kCapacity];
    uint32_t run_n[kCapacity];
    int runs = 0;
    const PixelShader* shader = nullptr;
    int n = 0;
    // The next `count` queued pixels are the frame's at .. at + count - 1.
    void AddRun(uint32_t at, int count) {
        if (runs > 0 && run_at[runs - 1] + run_n[runs - 1] == at) {
            run_n[runs - 1] += uint32_t(count);
        } else {
            run_at[runs] = at;
            run_n[runs] = uint32_t(count);
            ++runs;
        }
    }
    PhongQueue() {
        for (int k = 0; k < 6; ++k)
            for (int j = 0; j < kCapacity; ++j) attr[k][j] = k == 2 ? 1.0f : 0.0f;  // idle lanes: N = z
    }
};

#if SHADELAB_HAS_AVX2_PATH
// The z-buffer test of sixteen pixels of a span, the first `left` of them in it (all sixteen
// when left >= 16; masked loads and stores, so the row may end there): z = z0 + idx dz/dx, linear
// in screen space; depth and polygon id written where it passes. Returns the passing lanes.
SHADELAB_AVX512 inline __mmask16 DepthTestAndWrite16(int left, F16 idx, F16 z0, F16 dzdx, float* d, int32_t* pid,
                                                     __m512i ids) {
    const __mmask16 inside = __mmask16(left >= 16 ? 0xFFFFu : (1u << left) - 1u);
    const F16 z = z0 + idx * dzdx;
    const __mmask16 pass = _mm512_mask_cmp_ps_mask(inside, z, _mm512_maskz_loadu_ps(inside, d), _CMP_LT_OS);
    if (pass) {
        _mm512_mask_storeu_ps(d, pass, z);
        _mm512_mask_storeu_epi32(pid, pass, ids);
    }
    return pass;
}
// Sixteen pixels' colours (channels ch[0..2]) into a row of Colors from `out` on, where `pass`
// has the pixel's bit: three whole stores when all sixteen passed, else each float masked by its
// pixel's bit (float f of colour word k belongs to pixel (16 k + f) / 3).
SHADELAB_AVX512 inline void StoreColours16(float* out, __mmask16 pass, const F16 ch[3]) {
    const I16 pixel_of_float[3] = {{0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5},
                                   {5, 5, 6, 6, 6, 7, 7, 7, 8, 8, 8, 9, 9, 9, 10, 10},
                                   {10, 11, 11, 11, 12, 12, 12, 13, 13, 13, 14, 14, 14, 15, 15, 15}};
    F16 w[3];
    InterleaveRGBWords(ch[0], ch[1], ch[2], w);
    if (pass == 0xFFFFu) {
        for (int k = 0; k < 3; ++k) _mm512_storeu_ps(out + 16 * k, w[k]);
    } else {
        const I16 passed = I16(_mm512_movm_epi32(pass));  // -1 in the lanes that passed
        for (int k = 0; k < 3; ++k) {
            const I16 floats = __builtin_shuffle(passed, pixel_of_float[k]);  // each float its pixel's
            _mm512_mask_storeu_ps(out + 16 * k, _mm512_movepi32_mask(__m512i(floats)), w[k]);
        }
    }
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// Flat, screen-space Gouraud and fast Phong's plain spans sixteen pixels at a time: the four-lane
// loops' arithmetic lane for lane (so the same bits). Channel c of pixel i of the span is
// a[c] (Degree 0: flat), a[c] + i b[c] (Degree 1: Gouraud, [Eq 14-39] as I0 + i dI/dx) or
// a[c] + i (b[c] + i c2[c]) (Degree 2: fast Phong, [Eq 14-48] as a polynomial in i). Masked loads
// and stores take the last pixels, at the row's end too. d, pid and rgb point at the span's first
// pixel's depth, polygon id and colour. Returns the pixels written.
// A fast-Phong triangle with a term per pixel (Term, `term`: FastQuads::has_spec) adds
// term->scale[c] g(F(i)), F(i) = term->a + i (term->b + i term->c), to each channel: g(F) =
// SpecPower's max(F, 0)^n (term->power, its operator() lane for lane: the same bits).
struct PixelTerm {
    float a, b, c;
    float scale[3];
    const SpecPower* power = nullptr;
};
template <int Degree, bool Term = false>
SHADELAB_AVX512 size_t ColourSpanAvx512(int n, int32_t id, float z0, float dzdx, const float a[3], const float b[3],
                                        const float c2[3], float* d, int32_t* pid, float* rgb,
                                        const PixelTerm* term = nullptr) {
    using L = LaneOps<F16>;
    const F16 lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    const __m512i ids = _mm512_set1_epi32(id);
    F16 A[3], B[3], C[3];
    for (int k = 0; k < 3; ++k) {
        A[k] = L::Splat(a[k]);
        B[k] = L::Splat(Degree >= 1 ? b[k] : 0.0f);
        C[k] = L::Splat(Degree >= 2 ? c2[k] : 0.0f);
    }
    const F16 Z0 = L::Splat(z0), DZ = L::Splat(dzdx);
    size_t written = 0;
    for (int i = 0; i < n; i += 16) {
        const F16 idx = L::Splat(float(i)) + lane;  // i .. i + 15 (exact)
        const __mmask16 pass = DepthTestAndWrite16(n - i, idx, Z0, DZ, d + i, pid + i, ids);
        if (!pass) continue;
        F16 ch[3];
        for (int k = 0; k < 3; ++k) {
            if constexpr (Degree == 0) ch[k] = A[k];
            else if constexpr (Degree == 1) ch[k] = A[k] + idx * B[k];
            else ch[k] = A[k] + idx * (B[k] + idx * C[k]);
        }
        if constexpr (Degree == 2 && Term) {
            {  // (as ShadeSpan's has_spec term: the same bits)
                const F16 F = L::Splat(term->a) + idx * (L::Splat(term->b) + idx * L::Splat(term->c));
                const SpecPower& power = *term->power;
                const __mmask16 positive = _mm512_cmp_ps_mask(F, L::Splat(0.0f), _CMP_GT_OQ);
                F16 w = _mm512_maskz_mov_ps(positive, F);  // max(F, 0): the clamp, exponent 1
                if (power.int_n > 1) {  // PowInt lane for lane, on the bases at or above min_base
                    const __mmask16 powered = _mm512_mask_cmp_ps_mask(positive, F, L::Splat(power.min_base), _CMP_GE_OQ);
                    F16 base = _mm512_mask_mov_ps(L::Splat(1.0f), powered, F), result = L::Splat(1.0f);
                    for (unsigned e = unsigned(power.int_n); e;) {
                        if (e & 1u) result = result * base;
                        e >>= 1u;
                        if (e) base = base * base;
                    }
                    w = _mm512_maskz_mov_ps(powered, result);
                } else if (power.int_n == 0) {  // F^n from the table: x = F in (0, 1), s = x kSize, k = int(s)
                    const __mmask16 below1 = _mm512_mask_cmp_ps_mask(positive, F, L::Splat(1.0f), _CMP_LT_OQ);
                    const F16 sx = F * L::Splat(float(PowTable::kSize));
                    const __m512i k = _mm512_maskz_cvttps_epi32(below1, sx);
                    const F16 t = sx - __builtin_convertvector(I16(k), F16);
                    const float* table = power.table->data();
                    const F16 t0 = F16(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), below1, k, table, 4));
                    const F16 t1 = F16(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), below1, _mm512_add_epi32(k, _mm512_set1_epi32(1)), table, 4));
                    w = _mm512_maskz_mov_ps(below1, t0 + t * (t1 - t0));
                    // F >= 1 (rare: the quadratic past the highlight's peak): the table's own pow.
                    if (const __mmask16 above = positive & ~below1 & pass) {
                        alignas(64) float lanes[16], out[16];
                        L::Store(lanes, F);
                        L::Store(out, w);
                        for (int l = 0; l < 16; ++l)
                            if (above >> l & 1u) out[l] = power(lanes[l]);
                        w = L::Load(out);
                    }
                }
                for (int k = 0; k < 3; ++k) ch[k] = ch[k] + L::Splat(term->scale[k]) * w;
            }
        }
        StoreColours16(rgb + 3 * i, pass, ch);
        written += size_t(__builtin_popcount(unsigned(pass)));
    }
    return written;
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// Which of the shader's lane groups an in-place Phong span calls, chosen once per span: the
// one-pass group (PixelShader::one_pass: Phong's V.R fused, at most two lights; bench-sphere's
// case, with one light) or the general one (Blinn's N.H, more than two lights).
enum class LaneModel { OnePassOneLight, OnePass, General };
inline LaneModel LaneModelOf(const PixelShader& s) {
    return s.one_pass ? (s.lights.size() == 1 ? LaneModel::OnePassOneLight : LaneModel::OnePass) : LaneModel::General;
}

// Sixteen Phong pixels' colours from their spans' values: N and P by [Eq 14-39] at each lane's
// index idx in its span (I0 + i dI/dx; divided by q when perspective-correct, as the queue's),
// then the illumination model by the shader's lane group. (PhongSpanInPlaceAvx512's and
// PhongPackShadeAvx512's groups.)
template <bool Persp, LaneModel M>
SHADELAB_AVX512 [[gnu::always_inline]] inline void PhongGroupAvx512(const F16* a0, const F16* dadx, F16 idx,
                                                                    const PixelShader& shader, F16 ch[3]) {
    constexpr int NA = 6 + (Persp ? 1 : 0);
    F16 a[NA];
    for (int k = 0; k < NA; ++k) a[k] = a0[k] + idx * dadx[k];
    if constexpr (Persp) {  // (a/w) / (1/w)
        const F16 w = F16(_mm512_div_ps(_mm512_set1_ps(1.0f), __m512(a[NA - 1])));
        for (int k = 0; k < 6; ++k) a[k] = a[k] * w;
    }
    if constexpr (M == LaneModel::General)
        shader.ShadeChunkLanesAvx512GeneralGroup<F16>(a[0], a[1], a[2], a[3], a[4], a[5], ch[0], ch[1], ch[2]);
    else
        shader.ShadeChunkLanesAvx512Group<F16, M == LaneModel::OnePassOneLight>(a[0], a[1], a[2], a[3], a[4], a[5],
                                                                              ch[0], ch[1], ch[2]);
}

// A plain Phong span shaded in place, sixteen pixels at a time on AVX-512: the depth test and the
// depth and id writes where it passes, N and P ([Eq 14-39], divided by q when perspective-correct)
// in registers, the illumination model on them in registers (the shader's lane groups: the same
// arithmetic as its passes over a chunk, so the same bits as the four-lane queue) and the colours
// stored into the row as ColourSpanAvx512 stores Gouraud's. Against queueing the pixels for
// batches of 128 (PhongQueue: how every Phong span was shaded until the fourteenth session, and
// still is on SSE2 and for incremental spans) this leaves idle the lanes past a span's end (a
// 25-pixel span shades 32 lanes) but spares each pixel six queued floats stored and loaded again,
// its run and its colour copied twice: a Phong frame of bench-sphere 64 at 1024 x 1024 went from
// 2.61 to 2.22 ms (one thread, the frame harness). Returns the number of pixels written.
template <bool Persp, LaneModel M>
SHADELAB_AVX512 inline size_t PhongSpanInPlaceAvx512(const Span& s, int n, int32_t id, float* d, int32_t* pid,
                                                     float* rgb, const PixelShader& shader) {
    constexpr int NA = 6 + (Persp ? 1 : 0);
    using L = LaneOps<F16>;
    const F16 lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    const __m512i ids = _mm512_set1_epi32(id);
    F16 a0[NA], dadx[NA];
    for (int k = 0; k < NA; ++k) { a0[k] = L::Splat(s.a0[k]); dadx[k] = L::Splat(s.dadx[k]); }
    const F16 Z0 = L::Splat(s.z0), DZ = L::Splat(s.dzdx);
    size_t written = 0;
    for (int i = 0; i < n; i += 16) {
        const F16 idx = L::Splat(float(i)) + lane;  // i .. i + 15 (exact)
        const __mmask16 pass = DepthTestAndWrite16(n - i, idx, Z0, DZ, d + i, pid + i, ids);
        if (!pass) continue;
        F16 ch[3];
        PhongGroupAvx512<Persp, M>(a0, dadx, idx, shader, ch);
        StoreColours16(rgb + 3 * i, pass, ch);
        written += size_t(__builtin_popcount(unsigned(pass)));
    }
    return written;
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// Short Phong spans shaded together, on AVX-512. A span of 5 pixels shaded in place
// leaves 11 of its 16 lanes idle, and a polygon a few pixels wide (a sliver at a silhouette, the
// small triangles fast Phong hands to exact Phong, every polygon of a finely tessellated mesh)
// is made of such spans: on bench-sphere 256 the spans average 7 pixels, 46% of the lanes
// working. PhongPack takes plain Phong spans shorter than sixteen pixels, one after another on
// consecutive lanes (span j on lanes o_j .. o_j + n_j - 1), and shades a full group at once: each
// lane with its own span's values, so every pixel gets the arithmetic it gets in place, lane for
// lane (the same bits). Their depth tests run together, so no two waiting spans may share a
// pixel: a span that overlaps a waiting one, any other kind of span and the band's end empty the
// pack first (Scanner::FlushPack), and the image is the one the spans make one by one.
struct PhongPack {
    static constexpr int kLanes = 16;
    struct Item {
        float* d;       // the span's first pixel's depth, polygon id and colour
        int32_t* pid;
        float* rgb;
        int n, first;   // its pixels, and the lane its first pixel is on
        int y, x0;      // where it is
        int32_t id;     // its polygon
        float z0, dzdx;
        float a0[7], dadx[7];
    };
    Item item[kLanes];
    int items = 0, lanes = 0;
    const PixelShader* shader = nullptr;  // every waiting span's (one lane group shades them all)
    bool persp = false;                   // perspective-correct spans (seven values, q last)
    // Whether a span of n pixels of row y from x0, shaded by `sh`, may wait with the others: it
    // fits in the lanes left, takes the same lane group, and covers no waiting pixel.
    bool Takes(const PixelShader* sh, bool p, int y, int x0, int n) const {
        return lanes + n <= kLanes && (items == 0 || (sh == shader && p == persp)) && !Overlaps(y, x0, n);
    }
    // Whether pixels x0 .. x0 + n - 1 of row y are in a waiting span: a span that covers one of
    // them must wait until the pack is shaded (its depth test comes after theirs).
    bool Overlaps(int y, int x0, int n) const {
        for (int j = 0; j < items; ++j)
            if (item[j].y == y && item[j].x0 < x0 + n && x0 < item[j].x0 + item[j].n) return true;
        return false;
    }
    void Add(const PixelShader* sh, bool p, const Span& s, int nattr, int n, int32_t id, float* d, int32_t* pid,
             float* rgb) {
        shader = sh;
        persp = p;
        Item& it = item[items++];
        it.d = d, it.pid = pid, it.rgb = rgb;
        it.n = n, it.first = lanes;
        it.y = s.y, it.x0 = s.x_begin;
        it.id = id;
        it.z0 = s.z0, it.dzdx = s.dzdx;
        for (int k = 0; k < nattr; ++k) { it.a0[k] = s.a0[k]; it.dadx[k] = s.dadx[k]; }
        lanes += n;
    }
};

// The pack's spans as one group of sixteen lanes: PhongSpanInPlaceAvx512's steps with each lane's
// span values (a0, dI/dx, z0, dz/dx) and its index in its span; the depth buffer read into each
// span's lanes (expand-load) and every result written back from them (compress, masked store).
// Returns the pixels written.
template <bool Persp, LaneModel M>
SHADELAB_AVX512 inline size_t PhongPackShadeAvx512(const PhongPack& pk, const PixelShader& shader) {
    constexpr int NA = 6 + (Persp ? 1 : 0);
    using L = LaneOps<F16>;
    const F16 lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    __mmask16 mask[PhongPack::kLanes];
    const PhongPack::Item& i0 = pk.item[0];
    F16 a0[NA], dadx[NA], Z0 = L::Splat(i0.z0), DZ = L::Splat(i0.dzdx), first = L::Splat(0.0f);
    for (int k = 0; k < NA; ++k) { a0[k] = L::Splat(i0.a0[k]); dadx[k] = L::Splat(i0.dadx[k]); }
    F16 zbuf = L::Splat(0.0f);
    for (int j = 0; j < pk.items; ++j) {
        const PhongPack::Item& it = pk.item[j];
        const __mmask16 m = mask[j] = __mmask16(((1u << it.n) - 1u) << it.first);
        zbuf = _mm512_mask_expandloadu_ps(zbuf, m, it.d);
        if (j == 0) continue;
        Z0 = _mm512_mask_mov_ps(Z0, m, L::Splat(it.z0));
        DZ = _mm512_mask_mov_ps(DZ, m, L::Splat(it.dzdx));
        first = _mm512_mask_mov_ps(first, m, L::Splat(float(it.first)));
        for (int k = 0; k < NA; ++k) {
            a0[k] = _mm512_mask_mov_ps(a0[k], m, L::Splat(it.a0[k]));
            dadx[k] = _mm512_mask_mov_ps(dadx[k], m, L::Splat(it.dadx[k]));
        }
    }
    const F16 idx = lane - first;  // each pixel's index in its span (exact)
    const __mmask16 inside = __mmask16(pk.lanes >= 16 ? 0xFFFFu : (1u << pk.lanes) - 1u);
    const F16 z = Z0 + idx * DZ;
    const __mmask16 pass = _mm512_mask_cmp_ps_mask(inside, z, zbuf, _CMP_LT_OS);
    if (!pass) return 0;
    F16 ch[3];
    PhongGroupAvx512<Persp, M>(a0, dadx, idx, shader, ch);
    for (int j = 0; j < pk.items; ++j) {
        const PhongPack::Item& it = pk.item[j];
        const __mmask16 written = __mmask16((pass & mask[j]) >> it.first);  // on the span's own lanes 0 .. n - 1
        if (!written) continue;
        _mm512_mask_storeu_ps(it.d, written, _mm512_maskz_compress_ps(mask[j], z));
        _mm512_mask_storeu_epi32(it.pid, written, _mm512_set1_epi32(it.id));
        const F16 c[3] = {F16(_mm512_maskz_compress_ps(mask[j], ch[0])), F16(_mm512_maskz_compress_ps(mask[j], ch[1])),
                          F16(_mm512_maskz_compress_ps(mask[j], ch[2]))};
        StoreColours16(it.rgb, written, c);
    }
    return size_t(__builtin_popcount(unsigned(pass)));
}
// The pack with its shader's lane model (as PhongSpanInPlace chooses it for a span).
template <bool Persp>
inline size_t PhongPackShade(const PhongPack& pk) {
    const PixelShader& sh = *pk.shader;
    switch (LaneModelOf(sh)) {
        case LaneModel::OnePassOneLight: return PhongPackShadeAvx512<Persp, LaneModel::OnePassOneLight>(pk, sh);
        case LaneModel::OnePass: return PhongPackShadeAvx512<Persp, LaneModel::OnePass>(pk, sh);
        case LaneModel::General: break;
    }
    return PhongPackShadeAvx512<Persp, LaneModel::General>(pk, sh);
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// The same eight pixels at a time on AVX2 (processors without AVX-512): masked loads and stores
// (vmaskmov) at the span's end, the four-lane queue's arithmetic lane for lane, so the same bits.
// bench-sphere 64 at 1024 x 1024 with SHADELAB_NO_AVX512 (the frame harness): Phong 3.75 -> 3.08 ms.
template <bool Persp, LaneModel M>
SHADELAB_AVX2 inline size_t PhongSpanInPlaceAvx2(const Span& s, int n, int32_t id, float* d, int32_t* pid, float* rgb,
                                                 const PixelShader& shader) {
    constexpr int NA = 6 + (Persp ? 1 : 0);
    using L = LaneOps<F8>;
    const F8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    const I8 lane_i = {0, 1, 2, 3, 4, 5, 6, 7};
    // Float f of colour word k belongs to pixel (8 k + f) / 3.
    const I8 pixel_of_float[3] = {{0, 0, 0, 1, 1, 1, 2, 2}, {2, 3, 3, 3, 4, 4, 4, 5}, {5, 5, 6, 6, 6, 7, 7, 7}};
    const I8 ids = {id, id, id, id, id, id, id, id};
    F8 a0[NA], dadx[NA];
    for (int k = 0; k < NA; ++k) { a0[k] = L::Splat(s.a0[k]); dadx[k] = L::Splat(s.dadx[k]); }
    const F8 Z0 = L::Splat(s.z0), DZ = L::Splat(s.dzdx);
    size_t written = 0;
    for (int i = 0; i < n; i += 8) {
        const int m = n - i;
        const I8 inside = lane_i < I8{m, m, m, m, m, m, m, m};
        const F8 idx = L::Splat(float(i)) + lane;  // i .. i + 7 (exact)
        const F8 z = Z0 + idx * DZ;                 // depth: linear in screen space
        const F8 zbuf = F8(_mm256_maskload_ps(d + i, __m256i(inside)));
        const I8 pass = inside & (z < zbuf);
        const int bits = _mm256_movemask_ps(__m256(pass));
        if (!bits) continue;
        _mm256_maskstore_ps(d + i, __m256i(pass), __m256(z));
        _mm256_maskstore_epi32(pid + i, __m256i(pass), __m256i(ids));
        F8 a[NA];
        for (int k = 0; k < NA; ++k) a[k] = a0[k] + idx * dadx[k];  // I0 + i dI/dx
        if constexpr (Persp) {  // (a/w) / (1/w), as the queue's
            const F8 w = L::Splat(1.0f) / a[NA - 1];
            for (int k = 0; k < 6; ++k) a[k] = a[k] * w;
        }
        F8 ch[3];
        if constexpr (M == LaneModel::General)
            shader.ShadeChunkLanesAvx2GeneralGroup<F8>(a[0], a[1], a[2], a[3], a[4], a[5], ch[0], ch[1], ch[2]);
        else
            shader.ShadeChunkLanesAvx2Group<F8, M == LaneModel::OnePassOneLight>(a[0], a[1], a[2], a[3], a[4], a[5], ch[0],
                                                                               ch[1], ch[2]);
        alignas(32) float out[24];
        InterleaveRGB(ch[0], ch[1], ch[2], out);
        float* row = rgb + 3 * i;
        if (bits == 0xFF) {
            std::memcpy(row, out, sizeof out);
        } else {
            for (int k = 0; k < 3; ++k) {
                const I8 floats = __builtin_shuffle(pass, pixel_of_float[k]);  // each float its pixel's
                _mm256_maskstore_ps(row + 8 * k, __m256i(floats), _mm256_load_ps(out + 8 * k));
            }
        }
        written += size_t(__builtin_popcount(unsigned(bits)));
    }
    return written;
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// A plain Phong span in place on the widest lanes the shader has, with its lane model.
template <bool Persp, LaneModel M>
inline size_t PhongSpanInPlaceLanes(const Span& s, int n, int32_t id, float* d, int32_t* pid, float* rgb,
                                    const PixelShader& shader) {
    return shader.avx512 ? PhongSpanInPlaceAvx512<Persp, M>(s, n, id, d, pid, rgb, shader)
                         : PhongSpanInPlaceAvx2<Persp, M>(s, n, id, d, pid, rgb, shader);
}
template <bool Persp>
inline size_t PhongSpanInPlace(const Span& s, int n, int32_t id, float* d, int32_t* pid, float* rgb,
                               const PixelShader& shader) {
    switch (LaneModelOf(shader)) {
        case LaneModel::OnePassOneLight:
            return PhongSpanInPlaceLanes<Persp, LaneModel::OnePassOneLight>(s, n, id, d, pid, rgb, shader);
        case LaneModel::OnePass: return PhongSpanInPlaceLanes<Persp, LaneModel::OnePass>(s, n, id, d, pid, rgb, shader);
        case LaneModel::General: break;
    }
    return PhongSpanInPlaceLanes<Persp, LaneModel::General>(s, n, id, d, pid, rgb, shader);
}
#endif

#if SHADELAB_HAS_AVX2_PATH
// The Phong queue's colours (rgb: three floats a pixel, in queue order) into the frame, a run of
// neighbouring pixels at a time, by whole and masked 16-float moves (a span's 27 pixels are 81
// floats: no call a run).
SHADELAB_AVX512 inline void CopyRunsAvx512(const uint32_t* run_at, const uint32_t* run_n, int runs, const float* rgb,
                                           float* colour) {
    for (int r = 0; r < runs; ++r) {
        float* dst = colour + 3 * size_t(run_at[r]);
        const int floats = 3 * int(run_n[r]);
        int k = 0;
        for (; k + 16 <= floats; k += 16) _mm512_storeu_ps(dst + k, _mm512_loadu_ps(rgb + k));
        if (k < floats) {
            const __mmask16 m = __mmask16((1u << (floats - k)) - 1u);
            _mm512_mask_storeu_ps(dst + k, m, _mm512_maskz_loadu_ps(m, rgb + k));
        }
        rgb += floats;
    }
}
#endif

template <class Rec>
struct Scanner {
    const FrameData& f;
    Target t;
    Counters& counters;
    Rec& rec;
    PhongQueue phong{};
#if SHADELAB_HAS_AVX2_PATH
    PhongPack pack{};  // short Phong spans waiting to be shaded together (AVX-512)
    // The pack's spans shaded and written (PhongPackShadeAvx512): before any span that is not
    // packed writes a pixel one of them may cover, when the next one does not fit or has another
    // shader, and at the band's end.
    void FlushPack() {
        if (pack.items == 0) return;
        counters.pixels_shaded += pack.persp ? PhongPackShade<true>(pack) : PhongPackShade<false>(pack);
        pack.items = pack.lanes = 0;
    }
#endif
    // Every waiting pixel written: the Phong queue's, then the pack's (a packed span came after
    // the queued pixels it may cover). Before a span that is neither writes, and at a band's end.
    void FlushAll() {
        FlushPhong();
#if SHADELAB_HAS_AVX2_PATH
        FlushPack();
#endif
    }

    // The waiting Phong pixels: shaded, and their colours written. Called before any other colour
    // write (so a later polygon's colour is never overwritten by an earlier one's) and at the
    // end of each band.
    void FlushPhong() {
        PhongQueue& q = phong;
        if (q.n == 0) return;
        constexpr int C = PixelShader::kChunk;
        const int lanes = q.shader->RoundToLanes(q.n);
        PixelShader::Input in;
        for (int k = 0; k < 6; ++k) in.attr[k] = q.attr[k];
        float col[3][C];
        alignas(64) float rgb[3 * C];  // the colours as a row of Colors
        q.shader->ShadeChunk(lanes, in, nullptr, nullptr, nullptr, col[0], col[1], col[2], rgb);
#if SHADELAB_HAS_AVX2_PATH
        if (f.avx512) {
            CopyRunsAvx512(q.run_at, q.run_n, q.runs, rgb, &t.color[0].x);
            q.n = 0;
            q.runs = 0;
            return;
        }
#endif
        // Each run of neighbouring pixels is one copy.
        const float* src = rgb;
        for (int r = 0; r < q.runs; ++r) {
            std::memcpy(t.color + q.run_at[r], src, q.run_n[r] * sizeof(Color));
            src += 3 * q.run_n[r];
        }
        q.runs = 0;
        q.n = 0;
    }

    // ----- the pixel loop of one span --------------------------------------------------------
    // Record = false is the fast path; Record = true is the same code emitting Pixel events.
    template <Kind K, bool Persp, bool Incr, bool Record>
    void ShadeSpan(const RasterPolygon& p, const Span& s) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        const int y = s.y;
        Color* crow = t.color + size_t(y) * t.width;
        float* drow = t.depth + size_t(y) * t.width;
        int32_t* prow = t.polygon + size_t(y) * t.width;
        const int n = s.x_end - s.x_begin;
        const int x0 = s.x_begin;
        const int32_t id = p.id;
        size_t shaded = 0;

        [[maybe_unused]] const PixelShader* shader = nullptr;
        if constexpr (K == Kind::Phong) shader = f.shaders[size_t(p.object)].get();
        // Deferred Phong: a plain Phong span queues its pixels (below); any other span writes
        // colours now, so the queue goes first.
        bool queued = false;
        if constexpr (K == Kind::Phong && !Record) queued = shader->vectorizable();
        if (!queued) {
            FlushPhong();
#if SHADELAB_HAS_AVX2_PATH
            // (Only Phong and fast-Phong frames have Phong polygons, whose spans the pack holds.)
            if constexpr (K == Kind::Phong || K == Kind::Quadratic) FlushPack();
#endif
        }

        if (f.options.coverage_count) {  // watertightness test: count every covered sample
            for (int i = 0; i < n; ++i) crow[x0 + i].r += 1.0f;
            counters.pixels_tested += size_t(n);
            counters.pixels_shaded += size_t(n);
            return;
        }

        [[maybe_unused]] float inc[kMaxAttr];  // Incremental: running values
        if constexpr (Incr) for (int k = 0; k < NA; ++k) inc[k] = s.a0[k];

        if constexpr (K == Kind::Quadratic) {
            // Fast Phong: each channel's quadratic (Eq 14-48) along the span, from the quadratic at
            // the span's first pixel centre: by forward differences in incremental mode, as a
            // polynomial in the pixel index in direct mode.
            const FastQuads& ft = *p.quads;
            const double yc = y + 0.5, xc = x0 + 0.5;
            float fr = 0, dr = 0, fg = 0, dg = 0, fb = 0, db = 0, fs = 0, ds = 0;
            const float ddr = float(2.0 * ft.I[0].T[5]), ddg = float(2.0 * ft.I[1].T[5]),
                        ddb = float(2.0 * ft.I[2].T[5]), dds = float(2.0 * ft.spec_base.T[5]);
            const SpecPower& spec_power = PowerOf(p);
            const Color sc = ft.spec_scale;
            if constexpr (Incr) {
                ForwardDiff r = SpanStart(ft.I[0], xc, yc), g = SpanStart(ft.I[1], xc, yc),
                            b = SpanStart(ft.I[2], xc, yc);
                fr = float(r.f); dr = float(r.d); fg = float(g.f); dg = float(g.d);
                fb = float(b.f); db = float(b.d);
                if (ft.has_spec) {
                    ForwardDiff sp = SpanStart(ft.spec_base, xc, yc);
                    fs = float(sp.f); ds = float(sp.d);
                }
            }
            if constexpr (!Incr) {
                // Direct mode: the same quadratic as a polynomial in the pixel index i,
                // q(x0 + i, y) = a + i (b + i c) with a = q(x0, y), b = T2 + T4 dy + 2 T5 dx0,
                // c = T5: no loop-carried additions (Incremental mode below keeps the lecture's
                // two additions per pixel). Specular triangles add spec_scale (spec_base)^n, the
                // base by its own polynomial and the power from the table.
                // The four polynomials at once in float lanes (r, g, b, specular base), from the
                // span's first pixel centre relative to the origin: a = q(x0, y), b = T2 + T4 dy +
                // 2 T5 dx, c = T5.
                const SpanQuadratics sq = SpanQuadraticsAt(ft, xc, yc);
                const F4 Aq = sq.a, Bq = sq.b, Cq = sq.c;
                [[maybe_unused]] const float A[3] = {Aq[0], Aq[1], Aq[2]}, Bc[3] = {Bq[0], Bq[1], Bq[2]},
                                             Cc[3] = {Cq[0], Cq[1], Cq[2]};
                const float As = Aq[3], Bs = Bq[3], Cs = Cq[3];
                [[maybe_unused]] std::span<const Operand> fast_span_ops;  // trace: the span's constants
                [[maybe_unused]] std::optional<FastPhongAlongSpan> direct;  // trace: the quadratics along it
                int i = 0;
                if constexpr (!Record) {  // four pixels at a time, the same arithmetic per lane
                    const I4 ids = I4{id, id, id, id};
                    I4 passed = I4{0, 0, 0, 0};
                    F4 fi = F4{0.0f, 1.0f, 2.0f, 3.0f};
                    const ColorWords4 Aw = RgbWords(Aq), Bw = RgbWords(Bq), Cw = RgbWords(Cq);
                    for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, fi += Splat(4.0f)) {
                        const F4 z = Splat(s.z0) + fi * Splat(s.dzdx);
                        ColorWords4 c = QuadraticWords4(Aw, Bw, Cw, i);  // [Eq 14-48] along the span
                        if (ft.has_spec) {
                            alignas(16) float sb[4], pw[4];
                            Store(sb, Splat(As) + fi * (Splat(Bs) + fi * Splat(Cs)));
                            for (int l = 0; l < 4; ++l) pw[l] = spec_power(sb[l]);
                            const F4 w = Load(pw);
                            const ColorWords4 spec = InterleaveColors4(Splat(sc.r) * w, Splat(sc.g) * w, Splat(sc.b) * w);
                            for (int k = 0; k < 3; ++k) c.w[k] = c.w[k] + spec.w[k];
                        }
                        passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, LaneIndex(i) < SplatI(n), z,
                                                     ids, c);
                    }
                    shaded += CountLanes(passed);
                }
                for (; i < n; ++i) {
                    const float fi = float(i);
                    const float z = s.z0 + fi * s.dzdx;
                    const float zbuf = drow[x0 + i];
                    const bool pass = z < zbuf;
                    // [Eq 14-48] along the span
                    const Color f_i(A[0] + fi * (Bc[0] + fi * Cc[0]), A[1] + fi * (Bc[1] + fi * Cc[1]),
                                    A[2] + fi * (Bc[2] + fi * Cc[2]));
                    Color c = f_i;
                    float sb = 0.0f, pw = 0.0f;
                    if (ft.has_spec) {
                        sb = As + fi * (Bs + fi * Cs);
                        pw = spec_power(sb);
                        c = Color(c.r + sc.r * pw, c.g + sc.g * pw, c.b + sc.b * pw);
                    }
                    shaded += WriteIfPassed(pass, drow, crow, prow, x0 + i, z, c, id);
                    if constexpr (Record) {
                        const int x = x0 + i;
                        if (rec.WantsPixel(x, y)) {
                            // The span's constants (2T5, the polynomial's coefficients actually
                            // used, the scanline centre) laid out once in the trace's arena and
                            // shared by its pixels' events (Event::shared), as a Gouraud span's
                            // are: each pixel writes its own seven operands instead of twelve.
                            if (fast_span_ops.empty()) {
                                const Operand ops[] = {{"2T5", Vec3(2.0f * Cc[0], 2.0f * Cc[1], 2.0f * Cc[2])},
                                                       {"a", Vec3(A[0], A[1], A[2])},
                                                       {"b", Vec3(Bc[0], Bc[1], Bc[2])},
                                                       {"c", Vec3(Cc[0], Cc[1], Cc[2])},
                                                       {"yp", yc},
                                                       {"spec_a", double(As)},
                                                       {"spec_b", double(Bs)},
                                                       {"spec_c", double(Cs)}};
                                fast_span_ops = rec.Share(std::span(ops, ft.has_spec ? 8 : 5));
                                direct.emplace(*p.fast_info, xc, yc);
                            }
                            // The forward-difference state this pixel would have (f, delta).
                            const Vec3 delta(Bc[0] + Cc[0] * (2.0f * fi + 1.0f), Bc[1] + Cc[1] * (2.0f * fi + 1.0f),
                                             Bc[2] + Cc[2] * (2.0f * fi + 1.0f));
                            Event& step = RecordFastPhongStep(p, x, y, c, pass, ft.has_spec ? 9 : 7, (*direct)(i));
                            step.shared = fast_span_ops;
                            step.operands.emplace_back("i", double(i));
                            step.operands.emplace_back("f", f_i);
                            step.operands.emplace_back("delta", delta);
                            step.operands.emplace_back("xp", x + 0.5);
                            step.operands.emplace_back("z", double(z));
                            step.operands.emplace_back("zbuffer", double(zbuf));
                            step.operands.emplace_back("colour", c);
                            if (ft.has_spec) {
                                step.operands.emplace_back("spec_base", double(sb));
                                step.operands.emplace_back("spec", double(pw));
                            }
                        }
                    }
                }
                counters.pixels_tested += size_t(n);
                counters.pixels_shaded += shaded;
                return;
            }
            for (int i = 0; i < n; ++i) {
                const float z = s.z0 + float(i) * s.dzdx;
                const float zbuf = drow[x0 + i];
                const bool pass = z < zbuf;
                Color c(fr, fg, fb);
                [[maybe_unused]] float pw = 0.0f;  // the per-pixel term's power, max(spec_base, 0)^n
                if (ft.has_spec) {
                    pw = spec_power(fs);
                    c += sc * pw;
                }
                shaded += WriteIfPassed(pass, drow, crow, prow, x0 + i, z, c, id);
                if constexpr (Record) {
                    if (rec.WantsPixel(x0 + i, y)) {
                        Event& step = RecordFastPhongStep(p, x0 + i, y, c, pass, ft.has_spec ? 8 : 6);
                        step.operands.emplace_back("i", double(i));
                        step.operands.emplace_back("f", Vec3(fr, fg, fb));
                        step.operands.emplace_back("delta", Vec3(dr, dg, db));
                        step.operands.emplace_back("2T5", Vec3(ddr, ddg, ddb));
                        step.operands.emplace_back("xp", x0 + i + 0.5);
                        step.operands.emplace_back("yp", yc);
                        if (ft.has_spec) {
                            step.operands.emplace_back("spec_base", double(fs));
                            step.operands.emplace_back("spec", double(pw));
                        }
                        Event& px = rec.NewEvent();
                        px.kind = EventKind::Pixel;
                        px.eq = Eq::DepthTest;
                        px.polygon = id; px.x = x0 + i; px.y = y;
                        px.label = "pixel";
                        SetOps(px.operands, {{"z", double(z)}, {"zbuffer", double(zbuf)},
                                       {"colour", c}});
                        px.result = c;
                        px.note = pass ? "z test passed" : "z test failed";
                    }
                }
                fr += dr; dr += ddr;  // [Eq 14-48] forward differences: two additions
                fg += dg; dg += ddg;
                fb += db; db += ddb;
                fs += ds; ds += dds;
            }
            counters.pixels_tested += size_t(n);
            counters.pixels_shaded += shaded;
            return;
        }

        if constexpr (K == Kind::Phong && !Record) {
            if (queued) {
                // Phong, plain span: the depth test and the depth and id writes now, four pixels at
                // a time; N and P ([Eq 14-39] for each component, or stepped by [Eq 14-41]; divided
                // by q when perspective-correct) of the pixels that passed go to the queue, whose
                // batches the shader renormalizes and lights (FlushPhong). On AVX-512 and AVX2 a
                // direct span is shaded in place instead (PhongSpanInPlace).
#if SHADELAB_HAS_AVX2_PATH
                if constexpr (!Incr) {
                    if (shader->avx512 || shader->avx2) {  // shaded in place, sixteen or eight pixels at a time
                        FlushPhong();  // (the queue's pixels are older: their colours go first)
                        if (shader->avx512 && n < PhongPack::kLanes) {  // short: with other short spans
                            if (!pack.Takes(shader, Persp, y, x0, n)) FlushPack();
                            pack.Add(shader, Persp, s, NA, n, id, drow + x0, prow + x0, &crow[x0].x);
                            counters.pixels_tested += size_t(n);
                            return;
                        }
                        if (pack.Overlaps(y, x0, n)) FlushPack();
                        shaded += PhongSpanInPlace<Persp>(s, n, id, drow + x0, prow + x0, &crow[x0].x, *shader);
                        counters.pixels_tested += size_t(n);
                        counters.pixels_shaded += shaded;
                        return;
                    }
                }
#endif
#if SHADELAB_HAS_AVX2_PATH
                FlushPack();  // (the pack's spans are older: they go first)
#endif
                PhongQueue& q = phong;
                if (q.shader != shader) FlushPhong();
                q.shader = shader;
                const uint32_t row = uint32_t(size_t(y) * size_t(t.width));
                const I4 ids = I4{id, id, id, id};
                I4 passed = I4{0, 0, 0, 0};
                // The span's constants in registers, and the queue's fill in a local (stores to
                // the queue could alias them as far as the compiler knows).
                F4 a0[kMaxAttr], dadx[kMaxAttr];
                for (int k = 0; k < NA; ++k) { a0[k] = Splat(s.a0[k]); dadx[k] = Splat(s.dadx[k]); }
                const F4 z0 = Splat(s.z0), dzdx = Splat(s.dzdx);
                int qn = q.n;
                auto flush_if_full = [&] {
                    if (qn > PhongQueue::kCapacity - 4) {
                        q.n = qn;
                        FlushPhong();
                        qn = 0;
                    }
                };
                int i = 0;
                F4 idx = F4{0.0f, 1.0f, 2.0f, 3.0f};  // i .. i + 3 (exact: spans are short of 2^24)
                for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, idx += Splat(4.0f)) {
                    const F4 z = z0 + idx * dzdx;  // depth: linear in screen space
                    const I4 pass = DepthTestAndWriteDepth4(drow, prow, x0 + i, LaneIndex(i) < SplatI(n), z, ids);
                    passed += pass;
                    F4 a[kMaxAttr];
                    if constexpr (Incr) {  // [Eq 14-41] along x, pixel after pixel: I += dI/dx
                        for (int k = 0; k < NA; ++k) {
                            float v[4];
                            for (int l = 0; l < 4; ++l) { v[l] = inc[k]; inc[k] += s.dadx[k]; }
                            a[k] = F4{v[0], v[1], v[2], v[3]};
                        }
                    }
                    if (!AnyLane(pass)) continue;
                    if constexpr (!Incr)
                        for (int k = 0; k < NA; ++k) a[k] = a0[k] + idx * dadx[k];  // [Eq 14-39] I0 + i dI/dx
                    if constexpr (Persp) {
                        const F4 w = Splat(1.0f) / a[NA - 1];  // (a/w) / (1/w)
                        for (int k = 0; k < 6; ++k) a[k] *= w;
                    }
                    const uint32_t at = row + uint32_t(x0 + i);
                    if (AllLanes(pass)) {
                        for (int k = 0; k < 6; ++k) Store(q.attr[k] + qn, a[k]);
                        q.AddRun(at, 4);
                        qn += 4;
                    } else {
                        for (int l = 0; l < 4; ++l) {
                            if (!pass[l]) continue;
                            for (int k = 0; k < 6; ++k) q.attr[k][qn] = a[k][l];
                            q.AddRun(at + uint32_t(l), 1);
                            ++qn;
                        }
                    }
                    flush_if_full();
                }
                shaded += CountLanes(passed);
                for (; i < n; ++i) {  // the last pixels of a span at the row's end
                    const float fi = float(i);
                    const float z = s.z0 + fi * s.dzdx;
                    float a[kMaxAttr];
                    for (int k = 0; k < NA; ++k) {
                        if constexpr (Incr) { a[k] = inc[k]; inc[k] += s.dadx[k]; }  // [Eq 14-41]
                        else a[k] = s.a0[k] + fi * s.dadx[k];  // [Eq 14-39]
                    }
                    if (!(z < drow[x0 + i])) continue;
                    drow[x0 + i] = z;
                    prow[x0 + i] = id;
                    ++shaded;
                    if constexpr (Persp) {
                        const float w = 1.0f / a[NA - 1];
                        for (int k = 0; k < 6; ++k) a[k] *= w;
                    }
                    for (int k = 0; k < 6; ++k) q.attr[k][qn] = a[k];
                    q.AddRun(row + uint32_t(x0 + i), 1);
                    ++qn;
                    flush_if_full();
                }
                q.n = qn;
                counters.pixels_tested += size_t(n);
                counters.pixels_shaded += shaded;
                return;
            }
        }
        if constexpr (K == Kind::Phong && Record) {
            if (shader->vectorizable()) {
                // Phong, recorded spans, kChunk pixels at a time: interpolate N
                // and P ([Eq 14-39] for each component, or stepped by [Eq 14-41]), renormalize N,
                // the illumination model per pixel (the same lanes as the queue's batches); then
                // the depth test and the writes.
                constexpr int C = PixelShader::kChunk;
                [[maybe_unused]] float last[kMaxAttr] = {};  // Incremental: the previous chunk's last raw values
                for (int i0 = 0; i0 < n; i0 += C) {
                    const int m = std::min(C, n - i0);
                    const int lanes = shader->RoundToLanes(m);  // whole groups
                    float raw[kMaxAttr][C], z[C];
                    [[maybe_unused]] float divided[Persp ? 6 : 1][C];  // perspective: raw / q
                    float (*a)[C] = Persp ? divided : raw;  // the N and P the shader gets
                    if constexpr (Incr) {
                        for (int k = 0; k < NA; ++k) {
                            float v = inc[k];
                            for (int j = 0; j < lanes; ++j) { raw[k][j] = v; v += s.dadx[k]; }  // I += dI/dx
                            inc[k] = m < lanes ? raw[k][m] : v;
                        }
                    }
                    for (int j = 0; j < lanes; j += 4) {
                        const F4 idx = F4{float(i0 + j), float(i0 + j + 1), float(i0 + j + 2), float(i0 + j + 3)};
                        Store(z + j, Splat(s.z0) + idx * Splat(s.dzdx));  // depth: linear in screen space
                        if constexpr (!Incr)
                            for (int k = 0; k < NA; ++k)  // [Eq 14-39] I0 + i dI/dx, I0 at the first centre
                                Store(raw[k] + j, Splat(s.a0[k]) + idx * Splat(s.dadx[k]));
                        if constexpr (Persp) {
                            const F4 w = Splat(1.0f) / Load(raw[NA - 1] + j);  // (a/w) / (1/w)
                            for (int k = 0; k < 6; ++k) Store(a[k] + j, Load(raw[k] + j) * w);
                        }
                    }
                    float Nu[3][C], col[3][C];
                    PixelShader::Input in;
                    for (int k = 0; k < 6; ++k) in.attr[k] = a[k];
                    shader->ShadeChunk(lanes, in, Nu[0], Nu[1], Nu[2], col[0], col[1], col[2]);
                    for (int j = 0; j < m; ++j) {
                        const int x = x0 + i0 + j;
                        const float zbuf = drow[x];
                        const bool pass = z[j] < zbuf;  // z-buffer
                        const Color c(col[0][j], col[1][j], col[2][j]);
                        shaded += WriteIfPassed(pass, drow, crow, prow, x, z[j], c, id);
                        if (rec.WantsPixel(x, y)) {
                            float rv[kMaxAttr], av[kMaxAttr], pv[kMaxAttr];
                            for (int k = 0; k < NA; ++k) rv[k] = raw[k][j];
                            for (int k = 0; k < 6; ++k) av[k] = a[k][j];
                            if constexpr (Incr)
                                for (int k = 0; k < NA; ++k) pv[k] = j > 0 ? raw[k][j - 1] : last[k];
                            RecordPixel<K, Persp>(p, s, i0 + j, rv, av, Vec3(Nu[0][j], Nu[1][j], Nu[2][j]), c,
                                                  z[j], zbuf, pass, Incr && i0 + j > 0 ? pv : nullptr);
                        }
                    }
                    if constexpr (Incr)
                        for (int k = 0; k < NA; ++k) last[k] = raw[k][m - 1];
                }
                counters.pixels_tested += size_t(n);
                counters.pixels_shaded += shaded;
                return;
            }
        }

        int i = 0;
#if SHADELAB_HAS_AVX2_PATH
        if constexpr ((K == Kind::Flat || (K == Kind::Gouraud && !Persp)) && !Incr && !Record) {
            if (f.avx512) {  // the same loop sixteen pixels at a time
                const float flat[3] = {p.flat.r, p.flat.g, p.flat.b};
                shaded = K == Kind::Flat
                             ? ColourSpanAvx512<0>(n, id, s.z0, s.dzdx, flat, flat, flat, drow + x0, prow + x0, &crow[x0].x)
                             : ColourSpanAvx512<1>(n, id, s.z0, s.dzdx, s.a0, s.dadx, s.dadx, drow + x0, prow + x0,
                                                   &crow[x0].x);
                counters.pixels_tested += size_t(n);
                counters.pixels_shaded += shaded;
                return;
            }
        }
#endif
        if constexpr ((K == Kind::Flat || K == Kind::Gouraud) && !Incr && !Record) {
            // Four pixels at a time: the same arithmetic as the loop below, lane by lane (so the
            // same bits), with the depth test as a mask; the last group masks the lanes past the
            // span's end, unless it would run past the row's end (then the loop below takes the
            // last n % 4 pixels).
            const I4 ids = I4{id, id, id, id};
            F4 fi = F4{0.0f, 1.0f, 2.0f, 3.0f};
            I4 passed = I4{0, 0, 0, 0};
            // The span's constants laid out as the row's three words (r g b r | g b r g | b r g b):
            // flat, its one colour; screen-space Gouraud, I0 and dI/dx.
            [[maybe_unused]] ColorWords4 base_words{}, step_words{};
            if constexpr (K == Kind::Flat) {
                base_words = InterleaveColors4(Splat(p.flat.r), Splat(p.flat.g), Splat(p.flat.b));
            } else if constexpr (!Persp) {
                base_words = InterleaveColors4(Splat(s.a0[0]), Splat(s.a0[1]), Splat(s.a0[2]));
                step_words = InterleaveColors4(Splat(s.dadx[0]), Splat(s.dadx[1]), Splat(s.dadx[2]));
            }
            for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, fi += Splat(4.0f)) {
                const I4 inside = LaneIndex(i) < SplatI(n);
                const F4 z = Splat(s.z0) + fi * Splat(s.dzdx);  // depth: linear in screen space
                if constexpr (K == Kind::Gouraud && !Persp) {
                    // [Eq 14-39] straight into the row's layout: each float of word k is that of
                    // pixel i + o (o from kWordPixel) of its channel: I = I0 + (i + o) dI/dx.
                    ColorWords4 c;
                    const F4 first = Splat(float(i));  // the group's first pixel
                    for (int k = 0; k < 3; ++k) c.w[k] = base_words.w[k] + (first + kWordPixel[k]) * step_words.w[k];
                    passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, inside, z, ids, c);
                } else if constexpr (K == Kind::Gouraud) {
                    F4 a[NA];
                    for (int k = 0; k < NA; ++k) a[k] = Splat(s.a0[k]) + fi * Splat(s.dadx[k]);  // [Eq 14-39]
                    if constexpr (Persp) {
                        const F4 w = Splat(1.0f) / a[NA - 1];  // perspective-correct: (a/w) / (1/w)
                        for (int k = 0; k < NA - 1; ++k) a[k] *= w;
                    }
                    passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, inside, z, ids,
                                                 InterleaveColors4(a[0], a[1], a[2]));
                } else {  // flat: the polygon's one colour, interleaved once per span
                    passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, inside, z, ids, base_words);
                }
            }
            shaded += CountLanes(passed);
        }
        // Recorded incremental spans: the previous pixel's raw values. (A recorded span takes this
        // loop from its first pixel: the lane loops above are for plain spans.)
        [[maybe_unused]] float prev[kMaxAttr];
        for (; i < n; ++i) {
            const float fi = float(i);
            const float z = s.z0 + fi * s.dzdx;  // depth: linear in screen space
            const float zbuf = drow[x0 + i];
            const bool pass = z < zbuf;  // z-buffer: nearer than what is there
            float raw[kMaxAttr], a[kMaxAttr];
            for (int k = 0; k < NA; ++k) {
                if constexpr (Incr) raw[k] = inc[k];
                else raw[k] = s.a0[k] + fi * s.dadx[k];  // [Eq 14-39] I4 + (xp - x4) dI/dx
                a[k] = raw[k];
            }
            if constexpr (Persp) {
                if constexpr (NA > 0) {
                    const float w = 1.0f / a[NA - 1];  // perspective-correct: (a/w) / (1/w)
                    for (int k = 0; k < NA - 1; ++k) a[k] *= w;
                }
            }
            Color c = p.flat;
            Vec3 N(0.0f);
            if constexpr (K == Kind::Gouraud) c = Color(a[0], a[1], a[2]);
            if constexpr (K == Kind::Phong) {
                if (pass || Record) {
                    N = Normalized(Vec3(a[0], a[1], a[2]));  // renormalized interpolated normal
                    c = (*shader)(Vec3(a[3], a[4], a[5]), N);  // the illumination model per pixel
                }
            }
            shaded += WriteIfPassed(pass, drow, crow, prow, x0 + i, z, c, id);
            if constexpr (Record) {
                // (Incremental: raw is the previous pixel's plus dI/dx, so the event records that
                // addition, with the previous values, rather than Eq 14-39.)
                if (rec.WantsPixel(x0 + i, y))
                    RecordPixel<K, Persp>(p, s, i, raw, a, N, c, z, zbuf, pass, Incr && i > 0 ? prev : nullptr);
                if constexpr (Incr) std::copy(raw, raw + NA, prev);
            }
            if constexpr (Incr)
                for (int k = 0; k < NA; ++k) inc[k] += s.dadx[k];  // [Eq 14-41] along x: I += dI/dx
        }
        counters.pixels_tested += size_t(n);
        counters.pixels_shaded += shaded;
    }

    // [Eq 14-48] at pixel (x, y) of fast-Phong polygon p: the result c and, beside it, `direct`:
    // the triangle's quadratic evaluated directly there. Returns the event (valid until the next
    // one), with room for `operands` operands, which the caller adds in place.
    SHADELAB_FLATTEN Event& RecordFastPhongStep(const RasterPolygon& p, int x, int y, const Color& c, bool pass,
                                                size_t operands, const Color& direct) {
        Event& e = rec.NewEvent();
        e.kind = EventKind::FastPhongStep;
        e.eq = Eq::Eq14_48;
        e.polygon = p.id;
        e.x = x;
        e.y = y;
        e.label = "I";
        e.operands.reserve(operands);
        e.result = c;
        e.has_direct = true;
        e.direct = direct;
        e.note = pass ? "z test passed" : "z test failed";
        return e;
    }
    // The same with the direct value from the set-up at the pixel centre (incremental spans;
    // along a direct-mode span, FastPhongAlongSpan gives it without six monomials a channel).
    Event& RecordFastPhongStep(const RasterPolygon& p, int x, int y, const Color& c, bool pass, size_t operands) {
        return RecordFastPhongStep(p, x, y, c, pass, operands, p.fast_info->Evaluate(x + 0.5, y + 0.5));
    }

    // A recorded span's pixel events share most of their operands (x4, x5, I4, I5, dI/dx, I0 ...):
    // they are laid out once per span in the trace's arena (Event::shared), and each pixel's event
    // has only its own (xp, i, z, zbuffer, colour ...). That halves what a recorded pixel writes.
    struct SpanOperands {
        int32_t polygon = -1;
        int y = -1, x_begin = -1;
        std::span<const Operand> ops;
    };
    SpanOperands span_ops{};
    // Trace mode: each recorded mesh vertex's shading terms, by (object, vertex), laid out once.
    std::unordered_map<uint64_t, std::span<const Operand>> vertex_ops{};
    std::vector<Operand> vertex_scratch{};

    template <Kind K>
    void ShareSpanOperands(const RasterPolygon& p, const Span& s) {
        const double t0 = (s.x_begin + 0.5) - s.x4;
        span_ops.polygon = p.id;
        span_ops.y = s.y;
        span_ops.x_begin = s.x_begin;
        if constexpr (K == Kind::Gouraud) {
            const Operand ops[] = {{"x4", s.x4}, {"x5", s.x5}, {"t0", t0}, {"I4", Vec3At(s.a4, 0)},
                                   {"I5", Vec3At(s.a5, 0)}, {"dIdx", Vec3At(s.dadx, 0)}, {"I0", Vec3At(s.a0, 0)}};
            span_ops.ops = rec.Share(ops);
        } else if constexpr (K == Kind::Phong) {
            const Operand ops[] = {{"x4", s.x4},          {"x5", s.x5},          {"t0", t0},
                                   {"N4", Vec3At(s.a4, 0)},  {"N5", Vec3At(s.a5, 0)},  {"dNdx", Vec3At(s.dadx, 0)},
                                   {"N0", Vec3At(s.a0, 0)},  {"P4", Vec3At(s.a4, 3)},  {"P5", Vec3At(s.a5, 3)}};
            span_ops.ops = rec.Share(ops);
        } else {
            const Operand ops[] = {{"x4", s.x4}, {"x5", s.x5}, {"t0", t0}};
            span_ops.ops = rec.Share(ops);
        }
    }

    // The recording helpers are flattened (SHADELAB_FLATTEN): everything they call (the operand
    // lists' reserve and growth, the names, the strings) is inlined into them, and each operand
    // is built in place. A recorded Gouraud scanline of bench-sphere 64 (row 512) went from 1.28 to
    // 0.56 million instructions (callgrind), its frame overhead from about 9% to 5-8%.
    template <Kind K, bool Persp>
    SHADELAB_FLATTEN void RecordPixel(const RasterPolygon& p, const Span& s, int i, const float* raw,
                                      const float* a, const Vec3& N, const Color& c, float z, float zbuf,
                                      bool pass, const float* prev = nullptr) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        if (span_ops.polygon != p.id || span_ops.y != s.y || span_ops.x_begin != s.x_begin)
            ShareSpanOperands<K>(p, s);
        const int x = s.x_begin + i;
        const double xp = x + 0.5;
        // prev: an incremental span's previous pixel (its raw values): this pixel's value is
        // [Eq 14-41] along x, I_prev + dI/dx, exactly in float; the first pixel's is I0, Eq 14-39
        // at the first centre (the span's set-up).
        const bool stepped = prev && (K == Kind::Gouraud || K == Kind::Phong);
        Event& e = rec.NewEvent();
        e.kind = EventKind::Pixel;
        e.eq = stepped ? Eq::Eq14_41 : K == Kind::Gouraud || K == Kind::Phong ? Eq::Eq14_39 : Eq::DepthTest;
        e.polygon = p.id;
        e.x = x;
        e.y = s.y;
        e.label = K == Kind::Gouraud ? "Ip" : K == Kind::Phong ? "Np" : "pixel";
        e.shared = span_ops.ops;
        // The pixel's own operands: xp, i, (incremental, after the first pixel) I_prev or N_prev,
        // (Phong) P, N_unit, (perspective) q, value, then z, zbuffer, colour.
        constexpr size_t own = 5 + (K == Kind::Phong ? 2 : 0) + (Persp && NA > 0 ? 2 : 0);
        // (In place: an Operand assembled on the stack and copied in stalls on reading back, as
        // one 16-byte load, what was stored there in pieces.)
        e.operands.reserve(own + (stepped ? 1 : 0));
        e.operands.emplace_back("xp", xp);
        e.operands.emplace_back("i", double(i));
        if (stepped) e.operands.emplace_back(K == Kind::Gouraud ? "I_prev" : "N_prev", Vec3At(prev, 0));
        if constexpr (K == Kind::Phong) {
            e.operands.emplace_back("P", Vec3At(a, 3));
            e.operands.emplace_back("N_unit", N);
        }
        if constexpr (Persp && NA > 0) {
            e.operands.emplace_back("q", double(raw[NA - 1]));
            e.operands.emplace_back("value", Vec3At(a, 0));
        }
        e.operands.emplace_back("z", double(z));
        e.operands.emplace_back("zbuffer", double(zbuf));
        e.operands.emplace_back("colour", c);
        if constexpr (K == Kind::Gouraud || K == Kind::Phong) {
            // The interpolated value (before any perspective division), and Eq 14-39 as written.
            e.result = Vec3At(raw, 0);
            e.has_direct = true;
            const double w = s.x5 - s.x4;
            const DVec3 a4(s.a4[0], s.a4[1], s.a4[2]), a5(s.a5[0], s.a5[1], s.a5[2]);
            e.direct = w >= kMinSpanWidth ? (s.x5 - xp) / w * a4 + (xp - s.x4) / w * a5  // [Eq 14-39]
                                          : a4;
        } else {
            e.result = c;
        }
        e.note = pass ? "z test passed" : "z test failed";
    }

    // ----- span set-up -------------------------------------------------------------------------
    // The span between edges L and R on scanline y: its pixels and the values at the first pixel
    // centre. False when it covers no pixel centre.
    template <Kind K, bool Persp>
    bool SetUpSpan(int y, const ActiveEdge& L, const ActiveEdge& R, Span& s) const {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        s.y = y;
        s.x4 = L.x;
        s.x5 = R.x;
        // Samples x + 0.5 in [x4, x5): the left edge's samples are in, the right edge's out.
        s.x_begin = CeilClamped(s.x4 - 0.5, t.width);
        s.x_end = CeilClamped(s.x5 - 0.5, t.width);
        if (s.x_begin >= s.x_end) return false;
        const double width = s.x5 - s.x4;
        const double inv = width >= kMinSpanWidth ? 1.0 / width : 0.0;
        const float t0 = float((s.x_begin + 0.5) - s.x4);  // first pixel centre, relative to x4
        s.z4 = L.z;
        s.z5 = R.z;
        s.dzdx = float((double(R.z) - L.z) * inv);
        s.z0 = s.z4 + t0 * s.dzdx;
        // Two attributes at a time (the same IEEE operations as one at a time, so the same bits):
        // dI/dx = (I5 - I4) / (x5 - x4) in double, and [Eq 14-39] at the first pixel centre.
        int k = 0;
        for (; k + 2 <= NA; k += 2) {
            F2 l, r;
            std::memcpy(&l, L.a + k, sizeof l);
            std::memcpy(&r, R.a + k, sizeof r);
            const F2 d = __builtin_convertvector((__builtin_convertvector(r, D2) - __builtin_convertvector(l, D2)) * inv, F2);
            const F2 a0 = l + t0 * d;
            std::memcpy(s.a4 + k, &l, sizeof l);
            std::memcpy(s.a5 + k, &r, sizeof r);
            std::memcpy(s.dadx + k, &d, sizeof d);
            std::memcpy(s.a0 + k, &a0, sizeof a0);
        }
        for (; k < NA; ++k) {
            s.a4[k] = L.a[k];
            s.a5[k] = R.a[k];
            s.dadx[k] = float((double(R.a[k]) - L.a[k]) * inv);  // (I5 - I4) / (x5 - x4)
            s.a0[k] = s.a4[k] + t0 * s.dadx[k];  // [Eq 14-39] at the first pixel centre
        }
        return true;
    }

    template <Kind K, bool Persp, bool Incr>
    void DoSpan(const RasterPolygon& p, int y, const ActiveEdge& L, const ActiveEdge& R, bool record) {
        Span s;
        if (!SetUpSpan<K, Persp>(y, L, R, s)) return;
        if constexpr (Rec::kEnabled) {
            if (record) {
                RecordSpanSetup<K, Persp>(p, s);
                ShadeSpan<K, Persp, Incr, true>(p, s);
                return;
            }
        }
        if constexpr (K == Kind::Quadratic && !Incr) {
            // (On AVX-512 a triangle with a term per pixel takes the sixteen-lane loop too.)
            const FastQuads& q = *p.quads;
            if ((!q.has_spec || f.avx512) && !f.options.coverage_count) {
                QuadraticSpan(p, s);
                return;
            }
        }
        ShadeSpan<K, Persp, Incr, false>(p, s);
    }

    // Fast Phong's plain span (direct mode, no per-pixel power, not recorded): ShadeSpan's
    // Quadratic loop alone, small enough to be inlined into the scanline loop as Gouraud's is.
    // [Eq 14-48] along the span as a + i (b + i c) per channel, sixteen pixels at a time on
    // AVX-512 (ColourSpanAvx512), four otherwise. On AVX-512 also the triangles with a term per
    // pixel (clamped at the terminator, or a highlight's power), + scale g(F) with F's own
    // a + i (b + i c) (the fourth lane of `sq`).
    // The power of fast-Phong polygon p's has_spec term: exponent 1 when clamped at the
    // terminator, else its material's n.
    const SpecPower& PowerOf(const RasterPolygon& p) const {
        return p.quads->clamped ? f.linear_power : f.spec_powers[size_t(p.object)];
    }

    void QuadraticSpan(const RasterPolygon& p, const Span& s) {
        FlushAll();
        const FastQuads& ft = *p.quads;
        const int y = s.y, x0 = s.x_begin, n = s.x_end - s.x_begin;
        Color* crow = t.color + size_t(y) * t.width;
        float* drow = t.depth + size_t(y) * t.width;
        int32_t* prow = t.polygon + size_t(y) * t.width;
        const SpanQuadratics sq = SpanQuadraticsAt(ft, x0 + 0.5, y + 0.5);
        const F4 Aq = sq.a, Bq = sq.b, Cq = sq.c;
#if SHADELAB_HAS_AVX2_PATH
        if (f.avx512) {  // the same loop sixteen pixels at a time
            const float a[3] = {Aq[0], Aq[1], Aq[2]}, b[3] = {Bq[0], Bq[1], Bq[2]}, c[3] = {Cq[0], Cq[1], Cq[2]};
            const PixelTerm term{Aq[3], Bq[3], Cq[3], {ft.spec_scale.r, ft.spec_scale.g, ft.spec_scale.b},
                                 &PowerOf(p)};
            counters.pixels_tested += size_t(n);
            // (The term as a template argument: the plain quadratics' loop has no branch for it.)
            counters.pixels_shaded +=
                ft.has_spec ? ColourSpanAvx512<2, true>(n, p.id, s.z0, s.dzdx, a, b, c, drow + x0, prow + x0, &crow[x0].x, &term)
                            : ColourSpanAvx512<2>(n, p.id, s.z0, s.dzdx, a, b, c, drow + x0, prow + x0, &crow[x0].x);
            return;
        }
#endif
        const ColorWords4 Aw = RgbWords(Aq), Bw = RgbWords(Bq), Cw = RgbWords(Cq);
        const I4 ids = SplatI(p.id);
        I4 passed = SplatI(0);
        F4 fi = F4{0.0f, 1.0f, 2.0f, 3.0f};
        int i = 0;
        for (const int nv = VectorPixels(x0, n, t.width); i < nv; i += 4, fi += Splat(4.0f)) {
            const F4 z = Splat(s.z0) + fi * Splat(s.dzdx);
            passed += DepthTestAndWrite4(drow, prow, crow, x0 + i, LaneIndex(i) < SplatI(n), z, ids,
                                         QuadraticWords4(Aw, Bw, Cw, i));
        }
        size_t shaded = CountLanes(passed);
        for (; i < n; ++i) {  // the last pixels of a span at the row's end
            const float fi1 = float(i);
            const float z = s.z0 + fi1 * s.dzdx;
            const Color c(Aq[0] + fi1 * (Bq[0] + fi1 * Cq[0]), Aq[1] + fi1 * (Bq[1] + fi1 * Cq[1]),
                          Aq[2] + fi1 * (Bq[2] + fi1 * Cq[2]));
            shaded += WriteIfPassed(z < drow[x0 + i], drow, crow, prow, x0 + i, z, c, p.id);
        }
        counters.pixels_tested += size_t(n);
        counters.pixels_shaded += shaded;
    }

    template <Kind K, bool Persp>
    SHADELAB_FLATTEN void RecordSpanSetup(const RasterPolygon& p, const Span& s) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        Event& e = rec.NewEvent();
        e.kind = EventKind::SpanSetup;
        e.eq = K == Kind::Gouraud || K == Kind::Phong ? Eq::Eq14_39 : Eq::None;
        e.polygon = p.id;
        e.y = s.y;
        e.x = s.x_begin;
        e.operands.reserve(17);
        e.operands.emplace_back("y", s.y + 0.5);
        e.operands.emplace_back("x4", s.x4);
        e.operands.emplace_back("x5", s.x5);
        e.operands.emplace_back("x_begin", double(s.x_begin));
        e.operands.emplace_back("x_end", double(s.x_end));
        e.operands.emplace_back("z4", double(s.z4));
        e.operands.emplace_back("z5", double(s.z5));
        e.operands.emplace_back("dzdx", double(s.dzdx));
        if constexpr (K == Kind::Gouraud) {
            e.label = "dIdx";
            e.operands.emplace_back("I4", Vec3At(s.a4, 0));
            e.operands.emplace_back("I5", Vec3At(s.a5, 0));
            e.operands.emplace_back("I0", Vec3At(s.a0, 0));
            e.result = Vec3At(s.dadx, 0);  // (I5 - I4) / (x5 - x4)
        } else if constexpr (K == Kind::Phong) {
            e.label = "dNdx";
            e.operands.emplace_back("N4", Vec3At(s.a4, 0));
            e.operands.emplace_back("N5", Vec3At(s.a5, 0));
            e.operands.emplace_back("P4", Vec3At(s.a4, 3));
            e.operands.emplace_back("P5", Vec3At(s.a5, 3));
            e.operands.emplace_back("dPdx", Vec3At(s.dadx, 3));
            e.operands.emplace_back("N0", Vec3At(s.a0, 0));
            e.result = Vec3At(s.dadx, 0);
        } else {
            e.label = "span";
            e.result = double(s.x_end - s.x_begin);
        }
        if constexpr (Persp && NA > 0) {
            e.operands.emplace_back("q4", double(s.a4[NA - 1]));
            e.operands.emplace_back("q5", double(s.a5[NA - 1]));
            e.operands.emplace_back("dqdx", double(s.dadx[NA - 1]));
            e.note = "perspective-correct: values are a/w, q = 1/w";
        }
    }

    // Trace mode, incremental: on a recorded scanline, the active edges' values before this
    // scanline's step (by edge index), for their events' [Eq 14-41]. Edges taken in at this
    // scanline are seeded by [Eq 14-40] instead, and have no previous value.
    std::vector<float> edge_prev{};
    std::vector<uint8_t> edge_stepped{};
    void KeepEdgeValuesBeforeTheStep(const RasterPolygon& p, const ActiveEdge* ael, int active, int attrs) {
        edge_stepped.assign(p.edge_count, 0);
        edge_prev.resize(size_t(p.edge_count) * kMaxAttr);
        for (int i = 0; i < active; ++i) {
            edge_stepped[size_t(ael[i].index)] = 1;
            std::copy(ael[i].a, ael[i].a + attrs, edge_prev.begin() + ptrdiff_t(ael[i].index) * kMaxAttr);
        }
    }

    SHADELAB_FLATTEN void RecordEdgeStep(const RasterPolygon& p, const ActiveEdge& ae, int y, int attrs,
                                         bool left, bool incr) {
        const Edge& e = *ae.e;
        // Incremental and stepped at this scanline: the value before the step (else null).
        const float* prev = incr && size_t(ae.index) < edge_stepped.size() && edge_stepped[size_t(ae.index)]
                                ? edge_prev.data() + ptrdiff_t(ae.index) * kMaxAttr
                                : nullptr;
        const ScreenVertex* v = p.vertices;
        const ScreenVertex& v1 = v[e.v_top];
        const ScreenVertex& v2 = v[e.v_bot];
        const double y4 = y + 0.5;
        // x of the intersection (always direct).
        Event& ex = rec.NewEvent();
        ex.kind = EventKind::EdgeStep;
        ex.eq = Eq::None;
        ex.polygon = p.id; ex.edge = ae.index; ex.y = y;
        ex.label = left ? "x4" : "x5";
        ex.operands.reserve(5);
        ex.operands.emplace_back("y4", y4);
        ex.operands.emplace_back("x1", v1.x);
        ex.operands.emplace_back("y1", v1.y);
        ex.operands.emplace_back("x2", v2.x);
        ex.operands.emplace_back("y2", v2.y);
        ex.result = ae.x;
        ex.has_direct = true;
        ex.direct = v1.x + (y4 - v1.y) * (v2.x - v1.x) / (v2.y - v1.y);
        ex.note = "x = x1 + (y4 - y1)(x2 - x1)/(y2 - y1)";
        if (attrs == 0 || p.kind == Kind::Quadratic) return;
        auto lerp = [&](int o) {  // [Eq 14-38] / [Eq 14-40] / [Eq 14-42] as written
            DVec3 a1(v1.a[o], v1.a[o + 1], v1.a[o + 2]), a2(v2.a[o], v2.a[o + 1], v2.a[o + 2]);
            return (y4 - v2.y) / (v1.y - v2.y) * a1 + (v1.y - y4) / (v1.y - v2.y) * a2;
        };
        const int groups = p.kind == Kind::Phong ? 2 : 1;
        for (int g = 0; g < groups; ++g) {
            Event& ev = rec.NewEvent();
            ev.kind = EventKind::EdgeStep;
            const char* sym = p.kind == Kind::Gouraud ? "I" : g == 0 ? "N" : "P";
            ev.eq = prev ? Eq::Eq14_41 : p.kind == Kind::Gouraud ? Eq::Eq14_38 : Eq::Eq14_42;
            ev.polygon = p.id; ev.edge = ae.index; ev.y = y;
            ev.label = std::string(sym) + (left ? "4" : "5");
            ev.operands.reserve(prev ? 7 : 6);
            ev.operands.emplace_back("y4", y4);
            ev.operands.emplace_back("y1", v1.y);
            ev.operands.emplace_back("y2", v2.y);
            ev.operands.emplace_back(std::string(sym) + "1", Vec3At(v1.a, 3 * g));
            ev.operands.emplace_back(std::string(sym) + "2", Vec3At(v2.a, 3 * g));
            ev.operands.emplace_back(std::string("d") + sym + "dy", Vec3At(e.dady, 3 * g));
            if (prev) ev.operands.emplace_back(std::string(sym) + "_prev", Vec3At(prev, 3 * g));
            ev.result = Vec3At(ae.a, 3 * g);
            ev.has_direct = true;
            ev.direct = lerp(3 * g);
            ev.note = prev   ? "incremental: [Eq 14-41] the previous scanline's value plus dIdy"
                      : incr ? "incremental: seeded by [Eq 14-40] where the edge enters the band"
                             : "direct: a_top + (y4 - y1) dIdy";
        }
    }

    // ----- one polygon over the scanlines [y0, y1) of a band -----------------------------------
    template <Kind K, bool Persp, bool Incr>
    void ScanPolygon(const RasterPolygon& p, int y0, int y1, bool& header_done) {
        constexpr int NA = AttrCount(K) + (Persp && AttrCount(K) > 0 ? 1 : 0);
        const Edge* table = p.edges;
        const int ne = int(p.edge_count);
        ActiveEdge stack_ael[16];
        std::vector<ActiveEdge> heap_ael;
        ActiveEdge* ael = stack_ael;
        if (ne > 16) { heap_ael.resize(size_t(ne)); ael = heap_ael.data(); }
        int active = 0, next = 0;
        for (int y = std::max(y0, p.y_begin); y < std::min(y1, p.y_end); ++y) {
            const double yc = y + 0.5;
            // Trace mode: whether this scanline of this polygon may be recorded (the selection's
            // rectangle decides below).
            [[maybe_unused]] bool wanted_row = false;
            if constexpr (Rec::kEnabled) wanted_row = p.wanted && rec.WantsScanline(y);
            // Active edge list: drop edges that ended above this scanline centre...
            int w = 0;
            for (int i = 0; i < active; ++i)
                if (ael[i].e->y_bot > yc) ael[w++] = ael[i];
            active = w;
            // ... step the survivors ([Eq 14-41], incremental mode) ...
            if constexpr (Incr) {
                if constexpr (Rec::kEnabled)
                    if (wanted_row) KeepEdgeValuesBeforeTheStep(p, ael, active, NA);
                for (int i = 0; i < active; ++i)
                    for (int k = 0; k < NA; ++k) ael[i].a[k] += ael[i].e->dady[k];  // I' = I + dI/dy
            }
            // ... and take in the edge table's edges that start at or above it.
            while (next < ne && table[next].y_top <= yc) {
                const Edge& e = table[next];
                if (e.y_bot > yc) {
                    ActiveEdge& ae = ael[active++];
                    ae.e = &e;
                    ae.index = next;
                    if constexpr (Incr) {  // seeded exactly where the edge enters the band
                        const float dy = float(yc - e.y_top);
                        for (int k = 0; k < NA; ++k) ae.a[k] = e.a_top[k] + dy * e.dady[k];  // [Eq 14-40]
                    }
                }
                ++next;
            }
            // Intersections x = x_top + (yc - y_top) dx/dy, computed directly (watertight), the
            // depth, and in direct mode the values:
            // [Eq 14-40] I = I1 + (y - y1)(I2 - I1)/(y2 - y1), relative to the upper end point.
            // Phong: the same line interpolates the normal, [Eq 14-42] N = (y - y2)/(y1 - y2) N1 +
            // (y1 - y)/(y1 - y2) N2, and the world position, component by component.
            for (int i = 0; i < active; ++i) {
                ActiveEdge& ae = ael[i];
                const Edge& e = *ae.e;
                ae.x = e.x_top + (yc - e.y_top) * e.dxdy;
                const float dy = float(yc - e.y_top);
                ae.z = e.z_top + dy * e.dzdy;
                if constexpr (!Incr)
                    for (int k = 0; k < NA; ++k) ae.a[k] = e.a_top[k] + dy * e.dady[k];
            }
            // Sort by x (insertion sort on indices: the list is short and nearly sorted).
            int order[kMaxSorted];
            const bool small = active <= kMaxSorted;
            if (small) {
                for (int i = 0; i < active; ++i) {
                    int j = i;
                    while (j > 0 && Less(ael[i], ael[order[j - 1]])) { order[j] = order[j - 1]; --j; }
                    order[j] = i;
                }
            } else {
                std::sort(ael, ael + active, [](const ActiveEdge& a, const ActiveEdge& b) { return Less(a, b); });
            }
            auto edge_at = [&](int i) -> const ActiveEdge& { return small ? ael[order[i]] : ael[i]; };
            bool record = false;
            if constexpr (Rec::kEnabled) {
                if (wanted_row) {
                    const Selection* sel = f.selection;
                    record = !sel || !sel->HasRect() ||
                             (p.x_max >= sel->rect_x0 && p.x_min <= sel->rect_x1 + 1);
                    if (record) {
                        if (!header_done) { RecordHeader(p); header_done = true; }
                        for (int i = 0; i + 1 < active; i += 2) {
                            RecordEdgeStep(p, edge_at(i), y, NA, true, Incr);
                            RecordEdgeStep(p, edge_at(i + 1), y, NA, false, Incr);
                        }
                    }
                }
            }
            // Spans between pairs of intersections (even-odd rule).
            for (int i = 0; i + 1 < active; i += 2) DoSpan<K, Persp, Incr>(p, y, edge_at(i), edge_at(i + 1), record);
        }
    }

    SHADELAB_FLATTEN void RecordHeader(const RasterPolygon& p) {
        const Scene& scene = *f.scene;
        const Object& obj = scene.objects[size_t(p.object)];
        const Mesh& mesh = obj.mesh;
        TracePolygon tp;
        tp.id = p.id;
        tp.object = p.object;
        tp.face = p.face;
        const ScreenVertex* v = p.vertices;
        tp.screen.reserve(p.vertex_count);
        if (p.kind == Kind::Gouraud || p.kind == Kind::Phong) tp.values.reserve(p.vertex_count);
        for (uint32_t i = 0; i < p.vertex_count; ++i) {
            tp.screen.push_back(Vec3(float(v[i].x), float(v[i].y), v[i].z));
            if (p.kind == Kind::Gouraud || p.kind == Kind::Phong)
                tp.values.push_back(Vec3(v[i].a[0], v[i].a[1], v[i].a[2]));
        }
        rec.AddPolygon(std::move(tp));
        Event& b = rec.NewEvent();
        b.kind = EventKind::PolygonBegin;
        b.polygon = p.id;
        b.label = "polygon";
        b.result = double(p.vertex_count);
        SetOps(b.operands, {{"object", double(p.object)}, {"face", double(p.face)},
                      {"vertices", double(p.vertex_count)}, {"edges", double(p.edge_count)}});
        b.note = std::string(p.kind == Kind::Flat      ? "flat"
                             : p.kind == Kind::Gouraud ? "gouraud"
                             : p.kind == Kind::Phong   ? (p.fast >= 0 ? "fast-phong fallback: exact phong" : "phong")
                                                       : "fast-phong");
        if (p.kind == Kind::Flat) b.operands.emplace_back("I", p.flat);
        // Vertex shading: the model at the mesh vertices of this face (Gouraud).
        if (p.kind == Kind::Gouraud) {
            const uint32_t* idx = mesh.FaceBegin(size_t(p.face));
            for (uint32_t i = 0; i < mesh.FaceSize(size_t(p.face)); ++i) {
                // A mesh vertex's terms are laid out once in the trace (Event::shared) for every
                // recorded polygon around it: four quads share each vertex of a sphere.
                const uint64_t key = (uint64_t(uint32_t(p.object)) << 32) | idx[i];
                auto [it, fresh] = vertex_ops.try_emplace(key);
                if (fresh) {
                    const Vec3& P = mesh.positions[idx[i]];
                    const Vec3 N = mesh.normals[idx[i]];
                    const Vec3 V = scene.camera.ToEye(P);
                    const IlluminationTerms terms = IlluminateTerms(scene, obj.material, P, N, V);
                    std::vector<Operand>& ops = vertex_scratch;
                    ops.clear();
                    ops.insert(ops.end(), {{"N", N}, {"P", P}, {"V", V}, {"ambient", terms.ambient}});
                    for (size_t l = 0; l < terms.lights.size(); ++l) {
                        ops.emplace_back(Indexed("NdotL", l), double(terms.lights[l].NdotL));
                        ops.emplace_back(Indexed("diffuse", l), terms.lights[l].diffuse);
                        ops.emplace_back(Indexed("specular", l), terms.lights[l].specular);
                    }
                    it->second = rec.Share(ops);
                }
                Event& e = rec.NewEvent();
                e.kind = EventKind::VertexShade;
                e.eq = Eq::Illumination;
                e.polygon = p.id;
                e.edge = int32_t(i);
                e.label = Indexed("Iv", i);  // the face's corner i (before clipping)
                e.shared = it->second;
                e.result = f.vertex_I[size_t(p.object)][idx[i]];
                e.note = "[Eq 14-37] vertex normal from the mesh";
            }
        }
        // Fast Phong: the set-up and the guard's decision.
        if (p.fast >= 0 && p.fast_info) {
            const FastPhongTriangle& ft = *p.fast_info;
            const FastPhongSetupInfo& in = ft.info;
            Event& e = rec.NewEvent();
            e.kind = EventKind::FastPhongSetup;
            e.eq = in.form == FastPhongForm::Quadratic ? Eq::Eq14_48 : Eq::Eq14_47;
            e.polygon = p.id;
            e.label = "T";
            SetOps(e.operands, {{"A", in.A}, {"B", in.B}, {"C", in.C}, {"a", in.a}, {"b", in.b}, {"c", in.c},
                          {"d", in.d}, {"e", in.e}, {"f", in.f}, {"g", in.g}, {"h", in.h}, {"i", in.i}}, 40);
            for (size_t k = 0; k < 6; ++k) e.operands.emplace_back(Indexed("T", k), in.T[k]);
            for (int c = 0; c < 3; ++c)
                for (size_t k = 0; k < 6; ++k)
                    e.operands.emplace_back(Indexed(c == 0 ? "Ir_T" : c == 1 ? "Ig_T" : "Ib_T", k), ft.I[c].T[k]);
            e.operands.emplace_back("ox", ft.I[0].ox);
            e.operands.emplace_back("oy", ft.I[0].oy);
            e.operands.emplace_back("est_error", in.est_error);
            e.operands.emplace_back("spread_deg", in.spread_deg);
            e.operands.emplace_back("depth", double(p.fast_depth));
            e.result = in.est_error;
            if (in.corners == 4) e.operands.emplace_back("fit_residual", in.fit_residual);
            if (ft.has_spec) {  // + spec_scale max(S, 0)^n per pixel (n = 1: clamped at the terminator)
                for (size_t k = 0; k < 6; ++k) e.operands.emplace_back(Indexed("S_T", k), ft.spec_base.T[k]);
                e.operands.emplace_back("spec_scale", ft.spec_scale);
                e.operands.emplace_back("n", double(ft.n));
            }
            if (in.clamped_light >= 0) e.operands.emplace_back("clamped_light", double(in.clamped_light));
            if (in.highlight_light >= 0) e.operands.emplace_back("highlight_light", double(in.highlight_light));
            e.note = in.form == FastPhongForm::Vertex     ? "form: vertex (textbook)"
                     : in.form == FastPhongForm::Centroid ? "form: centroid"
                     : in.corners == 4 ? "form: quad, least-squares quadratic through 9 exact samples"
                     : in.clamped_light >= 0
                         ? "form: quadratics through 6 exact samples, the terminator's diffuse clamped per pixel"
                     : in.highlight_light >= 0
                         ? "form: quadratics through 6 exact samples, the highlight's specular base raised to n per pixel"
                         : "form: quadratic through 6 exact samples";
            Event& g = rec.NewEvent();
            g.kind = EventKind::GuardDecision;
            g.polygon = p.id;
            g.label = FastPhongDecisionName(ft.decision);
            SetOps(g.operands, {{"est_error", in.est_error}, {"tolerance", double(in.tolerance)},
                          {"spread_deg", in.spread_deg}, {"depth", double(p.fast_depth)}});
            g.result = in.est_error;
            g.note = std::string(FastPhongDecisionName(ft.decision)) + ": estimated error " +
                     std::to_string(in.est_error);
            g.operands.emplace_back("unsplit", in.unsplit ? 1.0 : 0.0);
            if (in.unsplit) g.note += " (too small to subdivide)";
        }
        // The edge table.
        const Edge* table = p.edges;
        for (uint32_t i = 0; i < p.edge_count; ++i) {
            const Edge& ed = table[i];
            const ScreenVertex& v1 = v[ed.v_top];
            const ScreenVertex& v2 = v[ed.v_bot];
            Event& e = rec.NewEvent();
            e.kind = EventKind::EdgeSetup;
            e.eq = p.kind == Kind::Gouraud ? Eq::Eq14_41 : p.kind == Kind::Phong ? Eq::Eq14_42 : Eq::None;
            e.polygon = p.id;
            e.edge = int32_t(i);
            e.label = "edge";
            SetOps(e.operands, {{"x1", v1.x}, {"y1", v1.y}, {"x2", v2.x}, {"y2", v2.y}, {"z1", double(v1.z)},
                          {"z2", double(v2.z)}, {"dxdy", ed.dxdy}, {"dzdy", double(ed.dzdy)}}, 8);
            if (p.kind == Kind::Gouraud) {
                e.operands.emplace_back("I1", Vec3At(v1.a, 0));
                e.operands.emplace_back("I2", Vec3At(v2.a, 0));
                e.operands.emplace_back("dIdy", Vec3At(ed.dady, 0));
                e.result = Vec3At(ed.dady, 0);  // [Eq 14-41] (I2 - I1) / (y2 - y1), y down
                e.label = "dIdy";
            } else if (p.kind == Kind::Phong) {
                e.operands.emplace_back("N1", Vec3At(v1.a, 0));
                e.operands.emplace_back("N2", Vec3At(v2.a, 0));
                e.operands.emplace_back("dNdy", Vec3At(ed.dady, 0));
                e.operands.emplace_back("P1", Vec3At(v1.a, 3));
                e.operands.emplace_back("P2", Vec3At(v2.a, 3));
                e.operands.emplace_back("dPdy", Vec3At(ed.dady, 3));
                e.result = Vec3At(ed.dady, 0);
                e.label = "dNdy";
            } else {
                e.result = ed.dxdy;
                e.label = "dxdy";
            }
            if (p.attrs > AttrCount(p.kind) && AttrCount(p.kind) > 0) {
                e.operands.emplace_back("q1", double(v1.a[p.attrs - 1]));
                e.operands.emplace_back("q2", double(v2.a[p.attrs - 1]));
                e.note = "perspective-correct: values are a/w, q = 1/w";
            }
        }
    }

    void Polygon(const RasterPolygon& p, int y0, int y1, bool& header_done) {
        const bool persp = p.attrs > AttrCount(p.kind);
        const bool incr = f.incremental;
#define SHADELAB_SCAN(KIND)                                                              \
    if (persp) { if (incr) ScanPolygon<KIND, true, true>(p, y0, y1, header_done);        \
                 else ScanPolygon<KIND, true, false>(p, y0, y1, header_done); }          \
    else { if (incr) ScanPolygon<KIND, false, true>(p, y0, y1, header_done);             \
           else ScanPolygon<KIND, false, false>(p, y0, y1, header_done); }
        switch (p.kind) {
            case Kind::Flat: ScanPolygon<Kind::Flat, false, false>(p, y0, y1, header_done); break;
            case Kind::Gouraud: SHADELAB_SCAN(Kind::Gouraud) break;
            case Kind::Phong: SHADELAB_SCAN(Kind::Phong) break;
            case Kind::Quadratic:
                if (incr) ScanPolygon<Kind::Quadratic, false, true>(p, y0, y1, header_done);
                else ScanPolygon<Kind::Quadratic, false, false>(p, y0, y1, header_done);
                break;
        }
#undef SHADELAB_SCAN
    }
};


}  // namespace shadelab::raster
