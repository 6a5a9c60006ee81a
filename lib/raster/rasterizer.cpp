// The instrumented scanline rasterizer (issue 3): flat, Gouraud, Phong and fast Phong shading.
//
// How a polygon becomes pixels:
//  1. Transform   world -> clip by the camera (model = identity: meshes are in world space).
//  2. Clip        against the near plane in clip space (Sutherland-Hodgman); polygons wholly
//                 outside one frustum plane are rejected before any set-up.
//  3. Viewport    pixel (x, y) has its centre at (x + 0.5, y + 0.5); y = 0 is the top row.
//  4. Set-up      back-face culling, the per-vertex values (Gouraud: [Eq 14-37] normal and the
//                 illumination model at each vertex; Phong: normal and world position), and the
//                 polygon's edge table: its non-horizontal edges sorted by their top y.
//                 (raster/setup.cpp; fast Phong's per-triangle set-up in raster/fast_phong.cpp)
//  5. Scan        scanline by scanline inside a band of rows: the active edge list gives the
//                 edge intersections x4, x5 and the edge values ([Eq 14-38] / [Eq 14-40], or
//                 stepped by [Eq 14-41]); spans between pairs of intersections (even-odd); in
//                 each span the values by [Eq 14-39]; z-buffer test in the same walk.
//                 (raster/scan.h; the Phong pixel in raster/pixel_shader.h)
//  6. The frame   this file: the bands, the threads and the clear.
//
// Fill rule: a pixel centre is inside when x4 <= xc < x5 on a scanline whose centre yc has
// y_top <= yc < y_bot for both edges (top-left rule: samples on left and top edges belong to the
// polygon, samples on right and bottom edges do not). Every edge's x at a scanline is computed
// directly from its upper end point, so two polygons sharing an edge compute the same x: no
// cracks, no double hits.
//
// Bands are fixed blocks of kBandRows scanlines, whatever the thread count; incremental
// stepping restarts exactly at the top of each band, so the image is bit-identical for any
// number of threads. Each thread takes its own contiguous share of the bands (and of the vertex
// and face blocks of the set-up), then whatever is left (core/worker_pool.h, SharedPieces), so
// that a band's rows stay in one core's cache from frame to frame. Recording is a template policy
// (trace/recorder.h): with NullRecorder every `if constexpr (Rec::kEnabled)` vanishes; with a
// TraceRecorder only the selected spans take the recording instantiation of the same span code.
#include "raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/memory.h"
#include "core/worker_pool.h"
#include "raster/raster_internal.h"
#include "raster/scan.h"
#include "raster/setup.h"
#include "shade/illumination.h"
#include "trace/recorder.h"

namespace shadelab {

namespace {

using namespace raster;

// ---------------------------------------------------------------------------------------------
// The frame
// ---------------------------------------------------------------------------------------------

// A band's rows before its polygons: depth 1 (far), no polygon, the background colour (which
// the coverage count adds to). Spans then overwrite the pixels they cover. Clearing with the
// processor's string fill (Fill32, memcpy) puts the band's rows in the cache without reading them
// from memory first, so the spans' writes hit the cache: 15% of a Gouraud frame faster than
// writing each colour once, spans first and the background after them, which made every colour
// write wait for its line to come from memory (docs/bench.md).
void ClearBand(Framebuffer& fb, int y0, int y1, Color background) {
    const size_t w = size_t(fb.width());
    const size_t b = size_t(y0) * w, e = size_t(y1) * w;
    Fill32(fb.depth.data() + b, std::bit_cast<uint32_t>(1.0f), e - b);
    Fill32(fb.polygon.data() + b, std::bit_cast<uint32_t>(int32_t(-1)), e - b);
    // Colour: the first row, then copies of it (a Color is 12 bytes, not one repeated word).
    Color* colour = fb.color.pixels.data();
    std::fill(colour + b, colour + b + w, background);
    for (size_t row = b + w; row < e; row += w) std::memcpy(colour + row, colour + b, w * sizeof(Color));
}

// Reorders items so that owner[] (one per item) ascends; items with the same owner keep their
// order.
template <class T>
void StableSortByOwner(std::vector<T>& items, const std::vector<int64_t>& owner) {
    std::vector<size_t> order(items.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return owner[a] < owner[b]; });
    std::vector<T> sorted;
    sorted.reserve(items.size());
    for (size_t i : order) sorted.push_back(std::move(items[i]));
    items.swap(sorted);
}

template <class Rec>
RenderResult RasterFrame(const Scene& scene, const RenderOptions& options, Rec& rec,
                         const Selection* selection, Framebuffer&& reuse) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    FrameData f;
    f.scene = &scene;
    f.options = options;
    f.width = options.width;
    f.height = options.height;
    f.incremental = options.span_eval == SpanEval::Incremental;
    f.perspective = options.interpolation == Interpolation::Perspective;
    if (options.shading == Shading::FastPhong) f.perspective = false;  // fast Phong is screen-space
    f.selection = selection;
    f.avx512 = ProcessorHasAvx512();
    const int threads = Rec::kEnabled ? 1 : std::max(1, options.threads);

    {
        const glm::dmat4 vp = glm::dmat4(scene.camera.ProjectionMatrix(float(f.width) / float(f.height))) *
                              glm::dmat4(scene.camera.ViewMatrix());
        for (int i = 0; i < 4; ++i) f.vp[i] = vp[i];
    }

    RenderResult result;
    Framebuffer& fb = result.framebuffer;
    // The framebuffer (20 MB: colour, depth, polygon id) is allocated unwritten; each band's
    // rows are cleared by the thread that renders the band, just before it does, so the clear
    // is parallel and the band's pixels are still in the cache when its polygons write them.
    // In the last frame's memory when the caller hands it back (RenderInto): most of it is
    // still in the cache.
    fb = Framebuffer::Uninitialized(f.width, f.height, std::move(reuse));

    // Per-object tables; per-vertex transform and Gouraud vertex intensities.
    const size_t objects = scene.objects.size();
    f.first_id.resize(objects);
    f.clip.resize(objects);
    f.vertex_code.resize(objects);
    f.vertex_I.resize(objects);
    int32_t next_id = 0;
    size_t total_vertices = 0, total_faces = 0;
    for (size_t o = 0; o < objects; ++o) {
        const Object& obj = scene.objects[o];
        f.first_id[o] = next_id;
        next_id += int32_t(obj.mesh.FaceCount());
        f.clip[o].resize(obj.mesh.VertexCount());
        f.vertex_code[o].resize(obj.mesh.VertexCount());
        if (options.shading == Shading::Gouraud || options.shading == Shading::FastPhong)
            f.vertex_I[o].resize(obj.mesh.VertexCount());
        f.shaders.push_back(std::make_unique<PixelShader>(scene, obj.material));
        f.spec_powers.push_back(options.shading == Shading::FastPhong ? SpecPower::For(obj.material.n) : SpecPower{});
        total_vertices += obj.mesh.VertexCount();
        total_faces += obj.mesh.FaceCount();
    }

    // Each phase's work is claimed block by block (atomic counters) rather than split in equal
    // parts: a thread that starts late (woken from the pool) or is preempted on these shared
    // machines takes fewer blocks, and the next phase waits for the blocks, not for it. Set-up
    // blocks keep their own output (SetupChunk), gathered in block order: the frame is the same
    // whatever the thread count and whoever took which block.
    struct VertexBlock {
        size_t object, begin, end;
    };
    std::vector<VertexBlock> vertex_blocks;
    for (size_t o = 0; o < objects; ++o)
        for (size_t v = 0, n = scene.objects[o].mesh.VertexCount(); v < n; v += kVertexBlock)
            vertex_blocks.push_back({o, v, std::min(n, v + kVertexBlock)});
    const size_t face_block = std::max(kMinFaceBlock, total_faces / kFaceBlocksPerFrame + 1);
    std::vector<SetupChunk> chunks(std::max<size_t>(1, (total_faces + face_block - 1) / face_block));
    const size_t n_face_blocks = chunks.size();
    const int nbands = (f.height + kBandRows - 1) / kBandRows;
    // Each phase's pieces are claimed through SharedPieces (core/worker_pool.h), so that each
    // thread runs the same vertex blocks, face blocks and bands from frame to frame, while their
    // memory is in its core's cache.
    SharedPieces vertex_pieces(vertex_blocks.size()), face_pieces(n_face_blocks), list_pieces(n_face_blocks),
        band_pieces(static_cast<size_t>(nbands));
    std::vector<Counters> band_counters(static_cast<size_t>(threads));
    // Phase times (RenderStats::setup_ms, clear_ms, scan_ms): per thread, in the bands.
    struct PhaseTime {
        double clear = 0.0, bands = 0.0;
    };
    std::vector<PhaseTime> phase_time(static_cast<size_t>(threads));
    // Per thread, what it took part in (RenderStats::threads_used, threads_in_setup): a pool
    // thread that comes late takes no set-up block, or nothing at all (core/worker_pool.h).
    constexpr uint8_t kInSetup = 1, kInBands = 2;
    std::vector<uint8_t> took_part(static_cast<size_t>(threads), 0);
    auto ms_since = [](Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); };
    Clock::time_point bands_start;
    auto vertices_phase = [&](int t) {
        vertex_pieces.Run(t, threads, [&](size_t blk) {
            took_part[size_t(t)] |= kInSetup;
            const size_t o = vertex_blocks[blk].object;
            const Object& obj = scene.objects[o];
            const Mesh& mesh = obj.mesh;
            const size_t b = vertex_blocks[blk].begin, e = vertex_blocks[blk].end;
            const PixelShader& shader = *f.shaders[o];
            const bool gouraud_lanes = options.shading == Shading::Gouraud && shader.vectorizable();
            // Fast Phong's exact samples at the mesh vertices (SetupFastPhong's vertex_I), the same way.
            const bool fast_lanes = options.shading == Shading::FastPhong && !mesh.normals.empty() && shader.vectorizable();
            if (gouraud_lanes || fast_lanes) {
                // Gouraud step 2: the illumination model at each vertex, with its [Eq 14-37] unit
                // vertex normal, kChunk vertices at a time by the Phong pixels' lane shader (the
                // same model; at 1024 slices a million vertices, 8% of the frame one at a time).
                constexpr int C = PixelShader::kChunk;
                alignas(64) float attr[6][C], r[C], g[C], bl[C];
                bool finite[C];
                PixelShader::Input in;
                for (int k = 0; k < 6; ++k) in.attr[k] = attr[k];
                for (size_t v0 = b; v0 < e; v0 += C) {
                    const int count = int(std::min<size_t>(C, e - v0));
                    for (int j = 0; j < C; ++j) {
                        Vec3 P(0.0f), N(0.0f);
                        finite[j] = false;
                        if (j < count) {
                            P = mesh.positions[v0 + size_t(j)];
                            if (!mesh.normals.empty()) N = mesh.normals[v0 + size_t(j)];
                            finite[j] = IsFinite(P) && IsFinite(N);
                            if (!finite[j]) P = N = Vec3(0.0f);
                        }
                        attr[0][j] = N.x; attr[1][j] = N.y; attr[2][j] = N.z;  // renormalized by the shader
                        attr[3][j] = P.x; attr[4][j] = P.y; attr[5][j] = P.z;
                    }
                    shader.ShadeChunk(shader.RoundToLanes(count), in, nullptr, nullptr, nullptr, r, g, bl);
                    for (int j = 0; j < count; ++j)
                        f.vertex_I[o][v0 + size_t(j)] = finite[j] ? Color(r[j], g[j], bl[j]) : Color(0.0f);
                }
            }
            for (size_t v = b; v < e; ++v) {
                f.clip[o][v] = Transform(f.vp, mesh.positions[v]);
                f.vertex_code[o][v] = VertexCode(f.clip[o][v], mesh.normals.empty() ? nullptr : &mesh.normals[v]);
                if (options.shading == Shading::Gouraud && !gouraud_lanes) {
                    // Gouraud step 2: the illumination model at each vertex, with its
                    // [Eq 14-37] unit vertex normal.
                    const Vec3& P = mesh.positions[v];
                    Vec3 N = mesh.normals.empty() ? Vec3(0.0f) : mesh.normals[v];
                    const float len = glm::length(N);
                    if (len > 0.0f && len != 1.0f) N /= len;  // normals from files need not be unit
                    f.vertex_I[o][v] = IsFinite(P) && IsFinite(N)
                                           ? Illuminate(scene, obj.material, P, N, scene.camera.ToEye(P))
                                           : Color(0.0f);
                } else if (options.shading == Shading::FastPhong && !mesh.normals.empty() && !fast_lanes) {
                    // Fast Phong's exact samples at the mesh vertices, once per vertex instead of
                    // once per triangle corner (SetupFastPhong's vertex_I).
                    const FastPhongVertex fv{Vec2(0.0f), mesh.normals[v], mesh.positions[v]};
                    f.vertex_I[o][v] = IsFinite(fv.P) && IsFinite(fv.N) ? ExactPhongAtVertex(fv, scene, obj.material)
                                                                       : Color(0.0f);
                }
            }
        });
    };
    auto faces_phase = [&](int t) {
        std::vector<ClipVertex> poly, scratch;  // scratch buffers, from block to block
        std::vector<ScreenVertex> screen;
        face_pieces.Run(t, threads, [&](size_t blk) {
            took_part[size_t(t)] |= kInSetup;
            SetupChunk& out = chunks[blk];
            Setup block{f, out, std::move(poly), std::move(scratch), std::move(screen), Rec::kEnabled};
            const size_t b = blk * face_block, e = std::min(total_faces, b + face_block);
            out.polygons.reserve(e - b);
            out.vertices.reserve(4 * (e - b));
            out.edges.reserve(4 * (e - b));
            size_t base = 0;
            for (size_t o = 0; o < objects; ++o) {
                const size_t nf = scene.objects[o].mesh.FaceCount();
                const size_t lo = std::max(b, base), hi = std::min(e, base + nf);
                for (size_t g = lo; g < hi; ++g) {
                    const size_t face = g - base;
                    block.Face(o, face, Rec::kEnabled && rec.WantsPolygon(f.first_id[o] + int32_t(face)));
                }
                base += nf;
            }
            // The block's polygons are final: point them at their vertices, edges and fast-Phong
            // set-ups (the block's arrays stay where they are from now on), and count them by band.
            out.band_count.assign(size_t(nbands), 0);
            for (RasterPolygon& p : out.polygons) {
                p.vertices = out.vertices.data() + p.first_vertex;
                p.edges = out.edges.data() + p.first_edge;
                if (p.fast >= 0) {
                    p.quads = &out.fast[size_t(p.fast)];
                    if (p.info >= 0) p.fast_info = &out.fast_info[size_t(p.info)];
                }
                for (int b = FirstBand(p); b <= LastBand(p); ++b) ++out.band_count[size_t(b)];
            }
            poly = std::move(block.poly);
            scratch = std::move(block.scratch);
            screen = std::move(block.screen);
        });
    };
    // Per band: clear its rows, then scan its polygons in polygon order. Trace mode (one thread)
    // also notes, per polygon, whether its header was recorded, how many pixels it wrote, and
    // which events it made, so that the trace can list each polygon's events together afterwards.
    std::vector<uint8_t> header_done;
    std::vector<size_t> polygon_pixels;
    std::vector<int64_t> event_owner;  // trace mode: per event, the polygon index (-1: none)
    std::vector<int64_t> polygon_owner;  // trace mode: per TracePolygon, the polygon index
    std::vector<int64_t> end_event;      // trace mode: per polygon, its PolygonEnd event (-1: none yet)
    auto band_phase = [&](int t) {
        Target target{fb.color.pixels.data(), fb.depth.data(), fb.polygon.data(), f.width};
        Counters& counters_t = band_counters[size_t(t)];
        Scanner<Rec> scanner{f, target, counters_t, rec};
        NullRecorder no_recorder;
        Scanner<NullRecorder> plain{f, target, counters_t, no_recorder};
        PhaseTime& phase = phase_time[size_t(t)];
        const auto band_phase_start = Clock::now();
        auto scan_band = [&](int band) {
            took_part[size_t(t)] |= kInBands;
            const int y0 = band * kBandRows, y1 = std::min(f.height, y0 + kBandRows);
            const auto clear_start = Clock::now();
            ClearBand(fb, y0, y1, scene.background);
            phase.clear += ms_since(clear_start);
            // Trace mode: a band with no selected row has nothing to record; it runs the plain
            // scanner, the very code of a frame without a recorder.
            const bool recorded_band = rec.WantsRows(y0, y1);
            for (uint32_t pi : f.bands[size_t(band)]) {
                if constexpr (Rec::kEnabled) {
                    const size_t pixels_before = counters_t.pixels_shaded;
                    if (recorded_band) {
                        // With direct span values every row is computed on its own, so the rows
                        // around the selected ones can take the plain scanner too; incremental
                        // values are stepped from the band's top row, so that band runs whole.
                        int r0 = y0, r1 = y1;
                        if (!f.incremental) {
                            r0 = std::clamp(selection->scanline_min, y0, y1);
                            r1 = std::clamp(selection->scanline_max + 1, r0, y1);
                        }
                        bool header = header_done[pi] != 0, plain_header = true;
                        if (r0 > y0) plain.Polygon(*f.polygons[pi], y0, r0, plain_header);
                        scanner.Polygon(*f.polygons[pi], r0, r1, header);
                        if (r1 < y1) plain.Polygon(*f.polygons[pi], r1, y1, plain_header);
                        header_done[pi] = header;
                        // The polygon's last recorded band closes it with a PolygonEnd (its pixel
                        // count, of the whole polygon, is filled in when the frame is done).
                        const RasterPolygon& rp = *f.polygons[pi];
                        const int last_band =
                            std::min(rp.y_end - 1, std::min(f.height - 1, selection->scanline_max)) / kBandRows;
                        if (header && end_event[pi] < 0 && band >= last_band) {
                            Event& e = rec.NewEvent();
                            e.kind = EventKind::PolygonEnd;
                            e.polygon = rp.id;
                            e.label = "pixels";
                            e.note = "pixels written by this polygon (whole polygon)";
                            end_event[pi] = int64_t(rec.trace().events.size()) - 1;
                        }
                        event_owner.resize(rec.trace().events.size(), int64_t(pi));
                        polygon_owner.resize(rec.trace().polygons.size(), int64_t(pi));
                    } else {
                        bool header = true;
                        plain.Polygon(*f.polygons[pi], y0, y1, header);
                    }
                    // (The pixels it wrote: its packed spans too. Only Phong polygons leave
                    // pixels waiting, and the two scanners' waiting pixels never share a row, so
                    // either may wait while the other writes.)
                    if (f.polygons[pi]->kind == Kind::Phong) {
                        scanner.FlushAll();
                        plain.FlushAll();
                    }
                    polygon_pixels[pi] += counters_t.pixels_shaded - pixels_before;
                } else {
                    bool header = true;
                    scanner.Polygon(*f.polygons[pi], y0, y1, header);
                }
            }
            // The band's last deferred Phong pixels and packed spans. (In trace mode the two scanners keep their
            // own queues; they never hold the same pixel: each row of the band goes to the same
            // one of them for every polygon.)
            scanner.FlushAll();
            if constexpr (Rec::kEnabled) plain.FlushAll();
        };
        band_pieces.Run(t, threads, [&](size_t band) { scan_band(int(band)); });
        phase.bands = ms_since(band_phase_start);
    };

    // The blocks' polygons in face order: they stay in their blocks, given pointers to their
    // vertices, edges and fast-Phong set-ups there (by the face phase), and the frame lists them
    // (a million polygons at 1024 slices: copying them together took 4 ms), bucketed by band.
    // One thread plans where each block's polygons go, from the blocks' counts (a few thousand
    // additions); then the threads write the lists, block by block (at 1024 slices one thread
    // listing them took 3.8 ms, 10% of a two-thread frame). Each band lists its polygons in face
    // order, whoever wrote which block.
    Counters counters;
    auto plan = [&] {
        size_t np = 0;
        std::vector<size_t> band_total(size_t(nbands), 0);
        for (SetupChunk& c : chunks) {
            c.first_polygon = np;
            np += c.polygons.size();
            c.band_at.resize(size_t(nbands));
            for (size_t b = 0; b < size_t(nbands); ++b) {
                c.band_at[b] = uint32_t(band_total[b]);
                band_total[b] += c.band_count[b];
            }
            if constexpr (Rec::kEnabled)
                for (Event& e : c.events) rec.Add(std::move(e));
            counters.Add(c.counters);
        }
        f.polygons.resize(np);
        f.bands.resize(size_t(nbands));
        for (size_t b = 0; b < size_t(nbands); ++b) f.bands[b].resize(band_total[b]);
    };
    auto list_phase = [&](int t) {
        list_pieces.Run(t, threads, [&](size_t blk) {
            SetupChunk& c = chunks[blk];
            uint32_t* at = c.band_at.data();  // (this block's own cursors)
            uint32_t i = uint32_t(c.first_polygon);
            for (const RasterPolygon& p : c.polygons) {
                f.polygons[i] = &p;
                for (int b = FirstBand(p); b <= LastBand(p); ++b) f.bands[size_t(b)][at[b]++] = i;
                ++i;
            }
        });
    };

    if constexpr (Rec::kEnabled) {
        vertices_phase(0);
        faces_phase(0);
        plan();
        list_phase(0);
        // Trace mode: the same bands in the same order on one thread; then each polygon's events
        // are brought together (in polygon order, each polygon's scanlines top to bottom) and
        // closed by its pixel count. The image is the banded render's.
        header_done.assign(f.polygons.size(), 0);
        polygon_pixels.assign(f.polygons.size(), 0);
        event_owner.assign(rec.trace().events.size(), -1);  // set-up events (skipped polygons) first
        end_event.assign(f.polygons.size(), -1);
        bands_start = Clock::now();
        band_phase(0);
        for (size_t pi = 0; pi < f.polygons.size(); ++pi)
            if (end_event[pi] >= 0) rec.trace().events[size_t(end_event[pi])].result = double(polygon_pixels[pi]);
        // Each polygon's events together, and the polygons' headers in the same order as their
        // PolygonBegin events (a selection within one band is in that order already).
        if (!std::is_sorted(event_owner.begin(), event_owner.end())) StableSortByOwner(rec.trace().events, event_owner);
        if (!std::is_sorted(polygon_owner.begin(), polygon_owner.end()))
            StableSortByOwner(rec.trace().polygons, polygon_owner);
    } else {
        // One parallel region: transform and vertex shading, polygon set-up, (one thread) the
        // plan of the polygon lists, the lists, then the bands. Each phase waits for the pieces of
        // the one before to be finished, not for the threads: a pool thread that wakes late
        // (30-100 us on these machines) finds the blocks taken and does not hold the frame up
        // (core/worker_pool.h).
        std::atomic<int> plan_state{0};  // 0: not started, 1: a thread is planning, 2: planned
        std::atomic<bool> listed{false};
        ShareWork(threads, [&](int t) {
            vertices_phase(t);
            vertex_pieces.WaitAll();
            faces_phase(t);
            face_pieces.WaitAll();
            int idle = 0;
            if (plan_state.compare_exchange_strong(idle, 1, std::memory_order_acq_rel)) {
                plan();
                plan_state.store(2, std::memory_order_release);
            } else {
                SpinUntil([&] { return plan_state.load(std::memory_order_acquire) == 2; });
            }
            list_phase(t);
            list_pieces.WaitAll();
            // (The first thread through notes when the bands began.)
            bool no = false;
            if (listed.compare_exchange_strong(no, true, std::memory_order_acq_rel)) bands_start = Clock::now();
            band_phase(t);
        });
    }
    for (const Counters& c : band_counters) counters.Add(c);

    RenderStats& st = result.stats;
    st.ms = ms_since(start);
    st.setup_ms = std::chrono::duration<double, std::milli>(bands_start - start).count();
    for (const PhaseTime& p : phase_time) {
        st.clear_ms += p.clear;
        st.scan_ms += p.bands - p.clear;
    }
    st.shading = std::string(ShadingName(options.shading));
    st.width = f.width;
    st.height = f.height;
    st.threads = threads;
    for (uint8_t part : took_part) {
        st.threads_used += part != 0;
        st.threads_in_setup += (part & kInSetup) != 0;
    }
    st.triangles = scene.TriangleCount();
    st.polygons = scene.PolygonCount();
    st.pixels_shaded = counters.pixels_shaded;
    st.pixels_tested = counters.pixels_tested;
    st.polygons_culled = counters.culled;
    st.polygons_outside = counters.outside;
    st.polygons_clipped = counters.clipped;
    st.degenerate_skipped = counters.degenerate;
    st.fast_phong_accepted = counters.fp_accept;
    st.fast_phong_quads = counters.fp_quads;
    st.fast_phong_subdivided = counters.fp_subdivide;
    st.fast_phong_fallback = counters.fp_fallback;
    st.fast_phong_small = counters.fp_small;
    st.fast_phong_unsplit = counters.fp_unsplit;
    st.fast_phong_clamped = counters.fp_clamped;
    st.fast_phong_highlight = counters.fp_highlight;
    (void)total_vertices;
    return result;
}

void CheckOptions(const Scene& scene, const RenderOptions& o) {
    if (!IsScanline(o.shading))
        throw InputError(scene.source, "the rasterizer cannot render '" + std::string(ShadingName(o.shading)) + "'");
    if (o.width <= 0 || o.height <= 0) throw InputError(scene.source, "image size not resolved");
}

}  // namespace

RenderResult RasterRender(const Scene& scene, const RenderOptions& options, Framebuffer&& reuse) {
    CheckOptions(scene, options);
    NullRecorder rec;
    return RasterFrame(scene, options, rec, nullptr, std::move(reuse));
}

Trace RasterTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                  RenderResult* result) {
    CheckOptions(scene, options);
    TraceRecorder rec(selection);
    rec.trace().events.reserve(4096);  // no reallocation (and moving) of events for a scanline
    rec.trace().polygons.reserve(64);  // nor of the polygons it crosses
    RenderResult r = RasterFrame(scene, options, rec, &selection,
                                 result ? std::move(result->framebuffer) : Framebuffer{});
    Trace trace = rec.Take();
    trace.scene = scene.source.empty() ? scene.name : scene.source;
    trace.shading = std::string(ShadingName(options.shading));
    trace.width = options.width;
    trace.height = options.height;
    trace.y_down = true;
    trace.interpolation = std::string(InterpolationName(  // (fast Phong is screen-space)
        options.shading == Shading::FastPhong ? Interpolation::Screen : options.interpolation));
    trace.selection = selection;
    if (result) *result = std::move(r);
    return trace;
}

}  // namespace shadelab
