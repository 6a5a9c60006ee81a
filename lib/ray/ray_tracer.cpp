// The ray tracer: primary rays through pixel centres, the illumination model at the exact hit
// point, shadow rays, reflection and refraction (Whitted 1980; Hearn & Baker ch. 14 end).
//
// Reading order: CameraRays (the rasterizer's camera, backwards), PixelTracer::TraceRay (the
// readable recursive "ray colour"), then RenderImage (bands of rows over threads) and the two entry points.
#include "ray/ray_tracer.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "ray/geometry.h"
#include "shade/illumination.h"
#include "trace/recorder.h"

namespace shadelab {

std::optional<Vec3> Refract(const Vec3& D, const Vec3& N, float eta) {
    const float cos_i = -glm::dot(D, N);
    const float k = 1.0f - eta * eta * (1.0f - cos_i * cos_i);  // cos^2 of the refracted angle
    if (k < 0.0f) return std::nullopt;                          // total internal reflection
    return eta * D + (eta * cos_i - std::sqrt(k)) * N;
}

float SchlickFresnel(float cos_i, float eta_i, float eta_t) {
    float r0 = (eta_i - eta_t) / (eta_i + eta_t);
    r0 *= r0;
    float c = cos_i;
    if (eta_i > eta_t) {  // leaving the denser medium: use the transmitted angle's cosine
        const float eta = eta_i / eta_t;
        const float k = 1.0f - eta * eta * (1.0f - cos_i * cos_i);
        if (k < 0.0f) return 1.0f;
        c = std::sqrt(k);
    }
    const float m = 1.0f - c;
    return r0 + (1.0f - r0) * m * m * m * m * m;
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Threads take the image in bands of kBandRows whole rows. (In 32 x 32 tiles two threads wrote
// neighbouring tiles of the same rows, and each one's prefetched lines were the other's: on two
// threads a bench-sphere frame took 89-90 ms in tiles, 82-85 in bands, against 152-158 on one;
// docs/bench.md, the sixteenth session.)
constexpr int kBandRows = 8;
// Offset of secondary and shadow ray origins along the geometric normal, relative to the size
// of the scene: far above float rounding of the hit point (~1e-7 relative), far below any
// feature the scenes have.
constexpr float kOffsetRelative = 1e-4f;

// Primary rays of the rasterizer's camera: glm::lookAt's basis and glm::perspective's (or
// glm::ortho's) extents, so pixel (x, y) of both renderers is the same ray. y = 0 is the top row.
struct CameraRays {
    Vec3 eye, f, s, u;
    bool ortho = false;
    float half_w = 1.0f, half_h = 1.0f;  // perspective: tan(fovy/2)*aspect, tan(fovy/2)
    float near_plane = 0.1f, far_plane = 100.0f;
    float width = 1.0f, height = 1.0f;
    Mat4 PV{1.0f};

    CameraRays(const Camera& c, int w, int h) {
        eye = c.eye;
        f = glm::normalize(c.target - c.eye);  // as glm::lookAt
        s = glm::normalize(glm::cross(f, c.up));
        u = glm::cross(s, f);
        ortho = c.projection == Projection::Orthographic;
        const float aspect = float(w) / float(h);
        if (ortho) {
            half_h = 0.5f * c.ortho_height;
            half_w = half_h * aspect;
        } else {
            half_h = std::tan(0.5f * glm::radians(c.fovy_degrees));
            half_w = half_h * aspect;
        }
        near_plane = c.near_plane;
        far_plane = c.far_plane;
        width = float(w);
        height = float(h);
        PV = c.ProjectionMatrix(aspect) * c.ViewMatrix();
    }

    // The ray through image point (px, py) in pixels (a pixel centre is (x + 0.5, y + 0.5)),
    // limited to the view volume between the near and far planes as the rasterizer clips it.
    Ray Primary(float px, float py) const {
        const float ndc_x = 2.0f * px / width - 1.0f;
        const float ndc_y = 1.0f - 2.0f * py / height;  // y down in the image, up in NDC
        Ray r;
        if (ortho) {
            r.origin = eye + (ndc_x * half_w) * s + (ndc_y * half_h) * u;
            r.direction = f;
            r.t_min = near_plane;
            r.t_max = far_plane;
        } else {
            const Vec3 d = f + (ndc_x * half_w) * s + (ndc_y * half_h) * u;  // d.f = 1
            const float len = glm::length(d);
            r.origin = eye;
            r.direction = d / len;
            r.t_min = near_plane * len;  // view depth t / len between near and far
            r.t_max = far_plane * len;
        }
        return r;
    }

    // Window-space z in [0, 1] of a world point, as the rasterizer's depth buffer holds it.
    float WindowDepth(const Vec3& P) const {
        const Vec4 clip = PV * Vec4(P, 1.0f);
        return 0.5f * (clip.z / clip.w) + 0.5f;
    }
};

// A small deterministic random stream per pixel (PCG hash), for area-light jitter: the same
// pixel gets the same samples whatever thread renders it.
struct PixelRng {
    uint32_t state;
    PixelRng(int x, int y)
        : state(uint32_t(x) * 0x9E3779B1u ^ (uint32_t(y) * 0x85EBCA77u + 0x27d4eb2fu)) {}
    float Next() {
        state = state * 747796405u + 2891336453u;
        uint32_t w = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
        w = (w >> 22u) ^ w;
        return float(w >> 8) * 0x1p-24f;  // [0, 1)
    }
};

struct RayCounters {
    size_t primary = 0, shadow = 0, secondary = 0, skipped = 0;
    void Add(const RayCounters& o) {
        primary += o.primary;
        shadow += o.shadow;
        secondary += o.secondary;
        skipped += o.skipped;
    }
};

// Everything fixed for one frame.
struct Frame {
    const Scene& scene;
    const TraceGeometry& geo;
    CameraRays camera;
    bool reference = false;
    bool shadows = true;  // trace shadow rays at all
    bool skip_unblockable = true;
    bool fresnel = false;
    int max_depth = 0;  // secondary bounces allowed
    int supersample = 1;
    float eps = 1e-4f;  // ray origin offset
};

// The recorder a pixel is traced with: NullRecorder (nothing, compiled away) or RayTreeBuilder.
struct RayTreeBuilder {
    static constexpr bool kEnabled = true;
    RayTree tree;
    int Add(RayNode node) {
        node.id = int32_t(tree.nodes.size());
        tree.nodes.push_back(std::move(node));
        return int(tree.nodes.size()) - 1;
    }
    RayNode& at(int id) { return tree.nodes[size_t(id)]; }
};

// One pixel's rays. Rec::kEnabled false: plain tracing; true: every ray becomes a RayNode.
template <class Rec>
class PixelTracer {
public:
    PixelTracer(const Frame& f, int x, int y, RayCounters& counters, Rec& rec)
        : f_(f), rng_(x, y), n_(counters), rec_(rec) {}

    // The colour seen along `ray` (the recursive "ray colour" of Whitted's tracer). `weight` is
    // the throughput from the eye, used only for the recorded contributions.
    Color TraceRay(const Ray& ray, RayKind kind, int depth, Color weight, int parent,
                   SurfaceHit* primary_hit = nullptr, bool* primary_found = nullptr) {
        SurfaceHit hit;
        const bool found = f_.geo.Intersect(ray, hit);
        if (primary_hit) *primary_hit = hit;
        if (primary_found) *primary_found = found;
        int node = -1;
        if constexpr (Rec::kEnabled) {
            RayNode rn;
            rn.parent = parent;
            rn.kind = kind;
            rn.depth = depth;
            rn.origin = ray.origin;
            rn.direction = ray.direction;
            rn.weight = weight;
            rn.hit = found;
            node = rec_.Add(std::move(rn));
        }
        if (!found) {
            if constexpr (Rec::kEnabled) {
                rec_.at(node).contribution = weight * f_.scene.background;
                rec_.at(node).note = "miss: background";
            }
            return f_.scene.background;
        }
        const SurfacePoint s = f_.geo.Surface(ray, hit);
        if constexpr (Rec::kEnabled) {
            RayNode& rn = rec_.at(node);
            rn.t = hit.t;
            rn.object = hit.object;
            rn.primitive = hit.shape >= 0 ? 0 : hit.face;
            rn.point = s.P;
            rn.normal = s.N;
            if (hit.shape >= 0) rn.note = "exact shape";
        }
        return Shade(ray, s, f_.scene.objects[size_t(hit.object)].material, depth, weight, node);
    }

private:
    // The illumination model at the hit, then the reflected and refracted rays.
    Color Shade(const Ray& ray, const SurfacePoint& s, const Material& material, int depth,
                Color weight, int node) {
        // O_d at P: the material colour or its checkerboard.
        Material checkered;
        const Material* mp = &material;
        if (material.checker) {
            checkered = material;
            checkered.color = DiffuseColorAt(material, s.P);
            mp = &checkered;
        }
        const Material& m = *mp;
        const Vec3 V = -ray.direction;  // toward the ray's origin (the eye for primary rays)

        // [illumination] I = k_a I_a O_d + sum_l f(d) I_l (k_d O_d N.L + k_s O_s spec) * visibility
        Color I = AmbientTerm(m, f_.scene.ambient);
        if constexpr (Rec::kEnabled) rec_.at(node).contribution = weight * I;
        for (size_t li = 0; li < f_.scene.lights.size(); ++li)
            I += LightTerm(int(li), m, s, V, depth, weight, node);

        if (depth >= f_.max_depth) return I;  // depth limit: no further bounces
        float k_r = m.reflectivity, k_t = m.transparency;
        if (k_r <= 0.0f && k_t <= 0.0f) return I;
        Vec3 T(0.0f);
        if (k_t > 0.0f) {
            // Entering through the outward side: eta = 1 / ior; leaving: eta = ior.
            const float eta_i = s.front ? 1.0f : material.ior,
                        eta_t = s.front ? material.ior : 1.0f;
            std::optional<Vec3> t = Refract(ray.direction, s.N, eta_i / eta_t);
            if (!t) {
                k_r += k_t;  // total internal reflection: all of it is reflected
                k_t = 0.0f;
                if constexpr (Rec::kEnabled)
                    rec_.at(node).note += rec_.at(node).note.empty()
                                              ? "total internal reflection"
                                              : "; total internal reflection";
            } else {
                T = glm::normalize(*t);
                if (f_.fresnel) {
                    const float F = SchlickFresnel(-glm::dot(ray.direction, s.N), eta_i, eta_t);
                    k_r += k_t * F;
                    k_t *= 1.0f - F;
                }
            }
        }
        if (k_t > 0.0f) {
            Ray rt;
            rt.origin = s.P - f_.eps * s.Ng;  // start just past the surface
            rt.direction = T;
            ++n_.secondary;
            I += k_t * TraceRay(rt, RayKind::Refraction, depth + 1, weight * k_t, node);
        }
        if (k_r > 0.0f) {
            Ray rr;
            rr.origin = s.P + f_.eps * s.Ng;
            rr.direction =
                glm::normalize(ray.direction - 2.0f * glm::dot(ray.direction, s.N) * s.N);
            ++n_.secondary;
            I += k_r * TraceRay(rr, RayKind::Reflection, depth + 1, weight * k_r, node);
        }
        return I;
    }

    // One light's diffuse and specular terms, times its visibility. Area lights: the sum over a
    // samples x samples stratified grid, each sample carrying 1 / samples^2 of the intensity.
    Color LightTerm(int li, const Material& m, const SurfacePoint& s, const Vec3& V, int depth,
                    Color weight, int node) {
        const Light& light = f_.scene.lights[size_t(li)];
        if (light.kind != LightKind::Area)
            return LightSampleTerm(li, -1, m, s, V, SampleLight(light, s.P), depth, weight, node);
        const int n = light.samples;
        const float share = 1.0f / float(n * n);
        Color sum(0.0f);
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                // A jittered point in cell (i, j) of the light's parallelogram.
                const float su = (float(i) + rng_.Next()) / float(n);
                const float sv = (float(j) + rng_.Next()) / float(n);
                const Vec3 q = light.position + su * light.edge_u + sv * light.edge_v;
                LightSample ls;
                const Vec3 to_light = q - s.P;
                ls.distance = glm::length(to_light);
                ls.L = ls.distance > 0.0f ? to_light / ls.distance : Vec3(0.0f);
                ls.I_l =
                    light.intensity * (AttenuationFactor(light.attenuation, ls.distance) * share);
                sum += LightSampleTerm(li, j * n + i, m, s, V, ls, depth, weight, node);
            }
        }
        return sum;
    }

    Color LightSampleTerm(int li, int sample, const Material& m, const SurfacePoint& s,
                          const Vec3& V, const LightSample& ls, int depth, Color weight, int node) {
        const LightTerms t = DirectTerms(m, ls, s.N, V, f_.scene.specular);
        const bool lit = t.NdotL > 0.0f;  // N.L <= 0: the light is behind, nothing to test
        if constexpr (!Rec::kEnabled) {
            return lit ? Visibility(s, ls, nullptr) * (t.diffuse + t.specular) : Color(0.0f);
        } else {
            RayNode rn;
            const float visibility = lit ? Visibility(s, ls, &rn) : 0.0f;
            const Color term = visibility * (t.diffuse + t.specular);
            rn.parent = node;
            rn.kind = RayKind::Shadow;
            rn.depth = depth + 1;
            rn.light = li;
            rn.light_sample = sample;
            rn.visibility = visibility;
            rn.weight = weight;
            rn.contribution = weight * term;
            if (!lit) {
                rn.origin = s.P;
                rn.direction = ls.L;
                rn.note = "not traced: N.L <= 0 (light behind the surface)";
            }
            rec_.Add(std::move(rn));
            return term;
        }
    }

    // 1 when the light sample is visible from the surface, 0 when something blocks it.
    float Visibility(const SurfacePoint& s, const LightSample& ls, RayNode* rn) {
        const float NgL = glm::dot(s.Ng, ls.L);
        Ray r;
        r.origin = s.P + (NgL >= 0.0f ? f_.eps : -f_.eps) * s.Ng;  // off the surface, light side
        r.direction = ls.L;
        r.t_min = 0.0f;
        r.t_max = std::isinf(ls.distance) ? kInf : std::max(0.0f, ls.distance - f_.eps);
        if constexpr (Rec::kEnabled) {
            rn->origin = r.origin;
            rn->direction = r.direction;
        }
        if (!f_.shadows) {
            if constexpr (Rec::kEnabled)
                rn->note = "not traced: reference shading of a single object";
            return 1.0f;
        }
        // The skipping rule: leaving a convex solid's surface on the front side of its plane, a
        // ray never re-enters it, and there is nothing else in the scene.
        if (f_.skip_unblockable && f_.geo.single_convex() && NgL > 0.0f) {
            ++n_.skipped;
            if constexpr (Rec::kEnabled)
                rn->note = "skipped: one convex object and Ng.L > 0, cannot be blocked";
            return 1.0f;
        }
        ++n_.shadow;
        const bool blocked = f_.geo.Occluded(r);
        if constexpr (Rec::kEnabled) {
            SurfaceHit h;  // the occluder, for the record (the render used Occluded alone)
            if (blocked && f_.geo.Intersect(r, h)) {
                rn->hit = true;
                rn->t = h.t;
                rn->object = h.object;
                rn->primitive = h.shape >= 0 ? 0 : h.face;
                rn->point = r.At(h.t);
                rn->note = "blocked";
            } else {
                rn->note = "reached the light";
            }
        }
        return blocked ? 0.0f : 1.0f;
    }

    const Frame& f_;
    PixelRng rng_;
    RayCounters& n_;
    Rec& rec_;
};

struct PixelResult {
    Color color{0.0f};
    bool covered = false;
    float depth = 1.0f;
    int32_t polygon = -1;
};

// One pixel: n x n primary rays (1 for the reference), averaged; depth and polygon id from the
// ray through the pixel centre.
template <class Rec>
PixelResult TracePixel(const Frame& f, int x, int y, RayCounters& counters, Rec& rec) {
    PixelTracer<Rec> tracer(f, x, y, counters, rec);
    PixelResult out;
    const int n = f.supersample;
    SurfaceHit centre_hit;
    bool centre_found = false;
    if (n == 1) {
        const Ray r = f.camera.Primary(float(x) + 0.5f, float(y) + 0.5f);
        ++counters.primary;
        out.color =
            tracer.TraceRay(r, RayKind::Primary, 0, Color(1.0f), -1, &centre_hit, &centre_found);
        if (centre_found) out.depth = f.camera.WindowDepth(r.At(centre_hit.t));
    } else {
        const float w = 1.0f / float(n * n);
        Color sum(0.0f);
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const Ray r = f.camera.Primary(float(x) + (float(i) + 0.5f) / float(n),
                                               float(y) + (float(j) + 0.5f) / float(n));
                ++counters.primary;
                sum += tracer.TraceRay(r, RayKind::Primary, 0, Color(w), -1);
            }
        }
        out.color = sum * w;
        // The pixel centre's surface, for the depth and polygon buffers.
        const Ray r = f.camera.Primary(float(x) + 0.5f, float(y) + 0.5f);
        ++counters.primary;
        centre_found = f.geo.Intersect(r, centre_hit);
        if (centre_found) out.depth = f.camera.WindowDepth(r.At(centre_hit.t));
    }
    out.covered = centre_found;
    out.polygon = centre_found ? centre_hit.polygon : -1;
    return out;
}

// A progress bar on stderr, drawn only when asked and stderr is a terminal, and only once the
// render has taken more than a second.
class ProgressBar {
public:
    explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(2)), start_(Clock::now()) {}
    void Update(size_t done, size_t total) {
        if (!enabled_) return;
        const double s = std::chrono::duration<double>(Clock::now() - start_).count();
        if (s < 1.0 && !shown_) return;
        shown_ = true;
        const int width = 40, filled = int(double(width) * double(done) / double(total));
        std::fprintf(stderr, "\rray tracing [%.*s%*s] %3d%%", filled,
                     "########################################", width - filled, "",
                     int(100.0 * double(done) / double(total)));
        std::fflush(stderr);
    }
    void Finish() {
        if (enabled_ && shown_) std::fprintf(stderr, "\n");
    }

private:
    using Clock = std::chrono::steady_clock;
    bool enabled_;
    bool shown_ = false;
    Clock::time_point start_;
};

Frame MakeFrame(const Scene& scene, const RenderOptions& o, const RayOptions& ray,
                const TraceGeometry& geo) {
    Frame f{scene, geo, CameraRays(scene.camera, o.width, o.height)};
    f.reference = o.shading == Shading::Reference;
    f.shadows = !f.reference || scene.objects.size() > 1;
    f.skip_unblockable = ray.skip_unblockable_shadows;
    f.fresnel = ray.fresnel;
    f.max_depth = f.reference ? 0 : scene.max_depth;
    f.supersample = f.reference ? 1 : o.supersample;
    f.eps = kOffsetRelative * geo.scale();
    return f;
}

void CheckOptions(const Scene& scene, const RenderOptions& o) {
    if (IsScanline(o.shading))
        throw InputError(scene.source,
                         "the ray tracer renders only raytrace and reference shading");
    CheckImageSize(o.width, o.height, scene.source);
    if (o.supersample < 1 || o.supersample > 16)
        throw InputError(scene.source, "supersample " + std::to_string(o.supersample) +
                                           " is out of range (1..16)");
}

// Renders every pixel over `threads` threads, band by band. Each pixel depends only on its own
// coordinates, so the image is bit-identical for any thread count.
RenderResult RenderImage(const Scene& scene, const RenderOptions& o, const RayOptions& ray,
                         const TraceGeometry& geo) {
    RenderResult result;
    const Frame f = MakeFrame(scene, o, ray, geo);
    result.framebuffer = Framebuffer(o.width, o.height, scene.background);
    Framebuffer& fb = result.framebuffer;
    const size_t bands = size_t((o.height + kBandRows - 1) / kBandRows);
    std::atomic<size_t> next{0}, done{0};
    std::atomic<size_t> shaded{0};
    std::mutex mutex;
    RayCounters total;

    auto worker = [&] {
        RayCounters counters;
        NullRecorder rec;
        size_t covered = 0;
        for (size_t b = next++; b < bands; b = next++) {
            const int y0 = int(b) * kBandRows, y1 = std::min(o.height, y0 + kBandRows);
            for (int y = y0; y < y1; ++y) {
                for (int x = 0; x < o.width; ++x) {
                    const PixelResult p = TracePixel(f, x, y, counters, rec);
                    const size_t i = size_t(y) * size_t(o.width) + size_t(x);
                    fb.color.pixels[i] = p.color;
                    if (p.covered) {
                        fb.depth[i] = p.depth;
                        fb.polygon[i] = p.polygon;
                        ++covered;
                    }
                }
            }
            ++done;
        }
        shaded += covered;
        std::lock_guard<std::mutex> lock(mutex);
        total.Add(counters);
    };

    const auto t0 = std::chrono::steady_clock::now();
    const int threads = std::max(1, o.threads);
    ProgressBar bar(o.progress);
    if (threads == 1 && !o.progress) {
        worker();
    } else {
        std::vector<std::thread> pool;
        for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
        while (o.progress && done.load() < bands) {
            bar.Update(done.load(), bands);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        for (std::thread& th : pool) th.join();
        bar.Update(bands, bands);
        bar.Finish();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    RenderStats& st = result.stats;
    st.shading = std::string(ShadingName(o.shading));
    st.width = o.width;
    st.height = o.height;
    st.threads = st.threads_used = st.threads_in_setup = threads;  // every thread takes its bands
    st.triangles = scene.TriangleCount();
    st.polygons = scene.PolygonCount();
    st.pixels_shaded = shaded.load();
    st.pixels_tested = size_t(o.width) * size_t(o.height);
    st.degenerate_skipped = geo.degenerate_skipped();
    st.bvh_build_ms = geo.build_ms();
    st.ms = ms + geo.build_ms();  // the whole render: BVH build and tracing
    st.primary_rays = total.primary;
    st.shadow_rays = total.shadow;
    st.secondary_rays = total.secondary;
    st.shadow_rays_skipped = total.skipped;
    return result;
}

GeometryMode ModeFor(const RenderOptions& o) {
    return o.shading == Shading::Reference ? GeometryMode::Reference : GeometryMode::Raytrace;
}

}  // namespace

RenderResult RayRender(const Scene& scene, const RenderOptions& options, const RayOptions& ray) {
    CheckOptions(scene, options);
    const TraceGeometry geo(scene, ModeFor(options));
    return RenderImage(scene, options, ray, geo);
}

RenderResult RayRender(const Scene& scene, const RenderOptions& options) {
    return RayRender(scene, options, RayOptions{});
}

Trace RayTraceRecord(const Scene& scene, const RenderOptions& options, const Selection& selection,
                     RenderResult* result, const RayOptions& ray) {
    CheckOptions(scene, options);
    const TraceGeometry geo(scene, ModeFor(options));
    RenderResult render = RenderImage(scene, options, ray, geo);

    TraceRecorder recorder(selection);
    Trace& trace = recorder.trace();
    trace.scene = scene.name.empty() ? scene.source : scene.name;
    trace.shading = std::string(ShadingName(options.shading));
    trace.width = options.width;
    trace.height = options.height;
    trace.y_down = true;

    // The selected pixels, traced again with the recording path: the same arithmetic, so the
    // tree's pixel is bit-identical to the rendered one.
    const int y0 = std::max(0, selection.scanline_min),
              y1 = std::min(options.height - 1, selection.scanline_max);
    const int x0 = selection.HasRect() ? std::max(0, selection.rect_x0) : 0;
    const int x1 =
        selection.HasRect() ? std::min(options.width - 1, selection.rect_x1) : options.width - 1;
    constexpr long kMaxTrees = 1 << 18;
    if (y1 >= y0 && x1 >= x0 && long(y1 - y0 + 1) * long(x1 - x0 + 1) > kMaxTrees)
        throw InputError(scene.source, "the selection covers " +
                                           std::to_string(long(y1 - y0 + 1) * long(x1 - x0 + 1)) +
                                           " pixels; ray trees are recorded for at most " +
                                           std::to_string(kMaxTrees));
    const Frame f = MakeFrame(scene, options, ray, geo);
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            if (!recorder.WantsPixel(x, y)) continue;
            RayCounters unused;
            RayTreeBuilder builder;
            builder.tree.x = x;
            builder.tree.y = y;
            const PixelResult p = TracePixel(f, x, y, unused, builder);
            builder.tree.pixel = p.color;
            recorder.AddRayTree(std::move(builder.tree));
        }
    }
    if (result) *result = std::move(render);
    return recorder.Take();
}

Trace RayTraceRecord(const Scene& scene, const RenderOptions& options, const Selection& selection,
                     RenderResult* result) {
    return RayTraceRecord(scene, options, selection, result, RayOptions{});
}

}  // namespace shadelab
