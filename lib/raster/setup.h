// Steps 1 to 4 of raster/rasterizer.cpp for one polygon: transform, clip, viewport, set-up.
#pragma once

#include <cstddef>
#include <vector>

#include "raster/raster_internal.h"

namespace shadelab::raster {

// 1. World -> clip coordinates by the view-projection matrix m (columns, double).
inline DVec4 Transform(const DVec4 m[4], const Vec3& p) {
    return m[0] * double(p.x) + m[1] * double(p.y) + m[2] * double(p.z) + m[3];
}

// What a face needs to know of each of its corners before any per-face work, computed once per
// mesh vertex (a vertex of a quad mesh is a corner of four faces; per corner, these tests were a
// fifth of the set-up at 1024 slices): the frustum planes the vertex is outside of (bits 0-5, the
// outcode), whether its clip coordinates or its normal are not finite, and whether it is behind
// the near plane (the polygon must be clipped).
inline constexpr uint8_t kOutsideBits = 63, kNotFinite = 64, kBehindNear = 128;
uint8_t VertexCode(const DVec4& clip, const Vec3* normal);

// Sets polygons up into a SetupChunk (one per worker, over a contiguous range of faces).
struct Setup {
    const FrameData& f;
    SetupChunk& out;
    std::vector<ClipVertex> poly, scratch;
    std::vector<ScreenVertex> screen;
    bool keep_info = false;  // trace mode
    // Trace mode and the current face may be recorded (wanted, and its screen bounds reach the
    // selection's rows and rectangle): keep its fast-Phong set-ups whole. Recording one scanline
    // so sets up in full the few dozen polygons on it, not every polygon of the frame.
    bool keep_this = false;
    // Sets up face `face` of object `object` (wanted: the recorder wants this polygon).
    void Face(size_t object, size_t face, bool wanted);
    void AddPolygon(const RasterPolygon& proto, const ScreenVertex* v, int n);
    // vertex_I: the exact intensities at the corners when known (else null).
    void FastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                   int depth, const Color* vertex_I);
    // The triangle by its set-up t: accepted, subdivided (depth + 1) or shaded by exact Phong.
    void PlaceFastPhong(const RasterPolygon& proto, const FastPhongVertex tri[3], const ScreenVertex sv[3],
                        int depth, FastPhongTriangle& t);
    // Corner k of the current polygon (screen position, N and P after clipping) for fast Phong.
    FastPhongVertex FastPhongCorner(int k) const;
    // The current polygon (poly, screen: four corners) as one fast-Phong quad; see setup.cpp.
    bool FastPhongQuad(const RasterPolygon& proto, const uint32_t* idx, bool clipped, size_t object);
};

}  // namespace shadelab::raster
