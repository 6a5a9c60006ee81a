// The benchmark runs: scenes, timed renders, errors against the reference, the skip table.
#include "bench/bench.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "core/error.h"
#include "ray/ray_tracer.h"
#include "scene/generators.h"
#include "scene/scene_loader.h"

namespace shadelab {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Light MakePointLight(Vec3 position, Color intensity, const std::string& name) {
    Light l;
    l.kind = LightKind::Point;
    l.position = position;
    l.intensity = intensity;
    l.name = name;
    return l;
}

bool IsRayMethod(Shading s) { return !IsScanline(s); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Scenes
// ---------------------------------------------------------------------------------------------

Scene BenchMultiLight(int slices) {
    Scene s = BenchSphere(slices);
    s.name = "multi-light --slices " + std::to_string(slices);
    s.source = "multi-light";
    s.lights[0].intensity = Color(0.5f);
    s.lights.push_back(MakePointLight(Vec3(-3, 1.5f, 2), Color(0.8f, 0.15f, 0.1f), "red"));
    s.lights.push_back(MakePointLight(Vec3(2.5f, -2, 2), Color(0.1f, 0.7f, 0.2f), "green"));
    s.lights.push_back(MakePointLight(Vec3(0, 4, 0.5f), Color(0.15f, 0.2f, 0.9f), "blue"));
    return s;
}

Scene BenchTorus(int slices, int rings) {
    Scene s = BenchSphere(8);  // camera, light and material of bench-sphere
    s.name = "torus " + std::to_string(slices) + "x" + std::to_string(rings);
    s.source = "torus";
    Object& o = s.objects[0];
    o.name = "torus";
    o.mesh = Torus(slices, rings, 0.75f, 0.3f, Vec3(0));
    o.exact_sphere.reset();
    o.trace_exact = false;
    o.closed = true;
    // Tilt it towards the camera so the hole and both sides of the tube show.
    const float c = std::cos(1.0f), sn = std::sin(1.0f);  // about the x axis by 1 rad
    for (Vec3& p : o.mesh.positions) p = Vec3(p.x, c * p.y - sn * p.z, sn * p.y + c * p.z);
    for (Vec3& n : o.mesh.normals) n = Vec3(n.x, c * n.y - sn * n.z, sn * n.y + c * n.z);
    for (Vec3& n : o.mesh.face_normals) n = Vec3(n.x, c * n.y - sn * n.z, sn * n.y + c * n.z);
    return s;
}

Scene BenchLargeMesh() { return BenchTorus(400, 128); }

std::vector<BenchCase> DefaultBenchCases(bool quick, const std::string& large_mesh) {
    std::vector<BenchCase> cases;
    const std::vector<int> slices =
        quick ? std::vector<int>{16, 64, 256} : std::vector<int>{8, 16, 32, 64, 128, 256, 512};
    for (int n : slices) cases.push_back({"bench-sphere", n, [n] { return BenchSphere(n); }});
    cases.push_back({"multi-light", 64, [] { return BenchMultiLight(64); }});
    if (large_mesh.empty()) {
        cases.push_back({"torus", 400, [] { return BenchLargeMesh(); }});
    } else {
        cases.push_back({large_mesh, 0, [large_mesh] {
                             SceneOptions o;
                             o.mesh = large_mesh;
                             return LoadScene("bench-sphere", o);
                         }});
    }
    return cases;
}

// ---------------------------------------------------------------------------------------------
// Timing and error
// ---------------------------------------------------------------------------------------------

double ProcessCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

Timing SummarizeTimes(std::vector<double> ms) {
    Timing t;
    if (ms.empty()) return t;
    std::sort(ms.begin(), ms.end());
    const size_t n = ms.size();
    t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    t.min = ms.front();
    t.max = ms.back();
    t.runs = int(n);
    return t;
}

Timing TimeRender(const Scene& scene, const RenderOptions& options, int repeats, int warmups,
                  RenderResult* last) {
    // Every run in the same framebuffer, as a viewer's frames would be (RenderInto).
    RenderResult frame;
    for (int i = 0; i < warmups; ++i) RenderInto(scene, options, frame);
    std::vector<double> ms;
    for (int i = 0; i < repeats; ++i) {
        RenderInto(scene, options, frame);
        ms.push_back(frame.stats.ms);
    }
    if (last && (repeats > 0 || warmups > 0)) *last = std::move(frame);
    return SummarizeTimes(std::move(ms));
}

Timing TimeRenderTrace(const Scene& scene, const RenderOptions& options, const Selection& selection,
                       int repeats, int warmups) {
    std::vector<double> ms;
    RenderResult r;  // (every run in the same framebuffer, as TimeRender's)
    for (int i = 0; i < warmups + repeats; ++i) {
        RenderTrace(scene, options, selection, &r);
        if (i >= warmups) ms.push_back(r.stats.ms);
    }
    return SummarizeTimes(std::move(ms));
}

ErrorStats CompareToReference(const Framebuffer& image, const Framebuffer& reference,
                              const Color& background) {
    const Mask a = image.CoverageMask();
    Mask b = reference.CoverageMask();
    if (std::none_of(b.begin(), b.end(), [](uint8_t v) { return v != 0; })) {
        // A reference that does not record polygon ids: covered where it is not background.
        for (size_t i = 0; i < b.size(); ++i) b[i] = reference.color.pixels[i] != background;
    }
    return CompareImages(image.color, reference.color, &a, &b);
}

// ---------------------------------------------------------------------------------------------
// The benchmark
// ---------------------------------------------------------------------------------------------

std::vector<BenchRecord> RunBench(const std::vector<BenchCase>& cases, const BenchConfig& config,
                                  const BenchProgress& progress) {
    std::vector<BenchRecord> records;
    const double units = double(cases.size() * (config.methods.size() + 1));
    double done = 0;
    auto report = [&](const std::string& what) {
        if (progress) progress(done / units, what);
    };

    for (const BenchCase& bc : cases) {
        const std::string label =
            bc.scene + (bc.slices ? " " + std::to_string(bc.slices) : std::string());
        report(label + ": building");
        const Scene scene = bc.make();
        RenderOptions base;
        base.width = config.width;
        base.height = config.height;
        base.threads = config.threads;

        auto make_record = [&](Shading s) {
            BenchRecord r;
            r.scene = bc.scene;
            r.slices = bc.slices;
            r.triangles = scene.TriangleCount();
            r.method = std::string(ShadingName(s));
            r.width = config.width;
            r.height = config.height;
            r.threads = config.threads;
            r.rms_error = r.max_error = r.psnr = kNaN;
            r.setup_ms = r.clear_ms = r.scan_ms = kNaN;
            r.rms_vs_phong = r.max_vs_phong = kNaN;
            return r;
        };

        // The exact reference first: one run (it is the slowest and its time is informative only).
        report(label + ": reference");
        std::optional<Framebuffer> reference;
        BenchRecord ref_record = make_record(Shading::Reference);
        try {
            RenderOptions o = base;
            o.shading = Shading::Reference;
            RenderResult r;
            ref_record.timing = TimeRender(scene, o, 1, 0, &r);
            ref_record.available = true;
            ref_record.stats = r.stats;
            ref_record.pixels_shaded = r.stats.pixels_shaded;
            ref_record.note = "the exact reference, 1 run";
            reference = std::move(r.framebuffer);
        } catch (const std::exception& e) {
            ref_record.note = e.what();
        }
        done += 1;

        // Warm-up: one untimed render of every method, which also gives the images the errors
        // are measured on (renders are deterministic). Then the timed runs, interleaved across
        // the methods (flat, gouraud, ..., flat, gouraud, ...) so that other load on the machine
        // falls on every method alike.
        std::optional<Framebuffer> phong;
        std::optional<Framebuffer> fast_phong;
        const size_t first = records.size();
        std::vector<RenderOptions> options;
        std::vector<std::vector<double>> times(config.methods.size()), cpu(config.methods.size());
        std::vector<std::vector<double>> setup(config.methods.size()), clear(config.methods.size()),
            scan(config.methods.size());
        for (Shading s : config.methods) {
            report(label + ": " + std::string(ShadingName(s)) + " (warm-up)");
            BenchRecord rec = make_record(s);
            RenderOptions o = base;
            o.shading = s;
            options.push_back(o);
            try {
                RenderResult last;
                for (int w = 0; w < std::max(1, config.warmups); ++w) last = Render(scene, o);
                rec.available = true;
                rec.stats = last.stats;
                rec.pixels_shaded = last.stats.pixels_shaded;
                if (reference) rec.SetError(CompareToReference(last.framebuffer, *reference, scene.background));
                if (s == Shading::Phong) phong = std::move(last.framebuffer);
                if (s == Shading::FastPhong) fast_phong = std::move(last.framebuffer);
            } catch (const std::exception& e) {
                rec.note = e.what();
            }
            records.push_back(std::move(rec));
            done += 0.25;
        }
        // Scanline methods first, interleaved among themselves (a ray-traced frame between two
        // 3 ms raster frames would leave the next one a cold cache), then the ray methods. Each
        // frame in the last one's framebuffer (RenderInto), so that every method finds it in the
        // same state, as a viewer's frames would.
        RenderResult frame;
        for (const bool ray : {false, true}) {
            const int rounds = ray ? config.ray_repeats : config.repeats;
            for (int round = 0; round < rounds; ++round) {
                report(label + (ray ? ": ray tracing, round " : ": scanline methods, round ") +
                       std::to_string(round + 1) + "/" + std::to_string(rounds));
                for (size_t m = 0; m < config.methods.size(); ++m) {
                    BenchRecord& rec = records[first + m];
                    if (!rec.available || IsRayMethod(config.methods[m]) != ray) continue;
                    try {
                        const double c0 = ProcessCpuMs();
                        RenderInto(scene, options[m], frame);
                        const RenderResult& r = frame;
                        cpu[m].push_back(ProcessCpuMs() - c0);
                        times[m].push_back(r.stats.ms);
                        setup[m].push_back(r.stats.setup_ms);
                        clear[m].push_back(r.stats.clear_ms);
                        scan[m].push_back(r.stats.scan_ms);
                        rec.stats = r.stats;
                    } catch (const std::exception& e) {  // should not happen after a good warm-up
                        rec.available = false;
                        rec.note = e.what();
                    }
                }
                done += 0.375 * double(config.methods.size()) / double(rounds);
            }
        }
        for (size_t m = 0; m < config.methods.size(); ++m) {
            BenchRecord& rec = records[first + m];
            rec.timing = SummarizeTimes(times[m]);
            rec.cpu = SummarizeTimes(cpu[m]);
            const bool phases = !IsRayMethod(config.methods[m]) && !setup[m].empty();
            rec.setup_ms = phases ? SummarizeTimes(setup[m]).median : kNaN;
            rec.clear_ms = phases ? SummarizeTimes(clear[m]).median : kNaN;
            rec.scan_ms = phases ? SummarizeTimes(scan[m]).median : kNaN;
            if (config.methods[m] == Shading::FastPhong && phong && fast_phong) {
                const ErrorStats e = CompareToReference(*fast_phong, *phong, scene.background);
                rec.rms_vs_phong = e.rms;
                rec.max_vs_phong = e.max_abs;
                rec.max_vs_phong_x = e.max_x;
                rec.max_vs_phong_y = e.max_y;
            }
        }
        records.push_back(std::move(ref_record));
    }
    if (progress) progress(1.0, "done");
    return records;
}

// ---------------------------------------------------------------------------------------------
// Skips
// ---------------------------------------------------------------------------------------------

namespace {

struct SkipRun {
    Scene scene;
    RenderOptions options;
    std::optional<Selection> selection;  // RenderTrace with this selection instead of Render
    std::function<RenderResult()> custom;  // or this instead of Render
};

SkipRun Plain(const Scene& scene, const RenderOptions& options) {
    SkipRun r;
    r.scene = scene;
    r.options = options;
    return r;
}

SkipRun Traced(const Scene& scene, const RenderOptions& options, const Selection& selection) {
    SkipRun r = Plain(scene, options);
    r.selection = selection;
    return r;
}

// Times both runs interleaved (before, after, before, after ...) so drifting clocks and other
// processes hit both alike. `note` receives statistics of the last runs.
// `after_timed` receives the stats of every timed `after` run.
void TimePair(const SkipRun& before, const SkipRun& after, int repeats, int warmups, SkipRecord& rec,
              RenderStats* before_stats = nullptr, RenderStats* after_stats = nullptr,
              std::vector<RenderStats>* after_timed = nullptr) {
    std::vector<double> b, a, bc, ac;
    // Both runs in one framebuffer: each finds the other's in the cache. (In a fresh one each, a
    // pair measured where the heap put them: one run would reuse the last frame's memory and the
    // other not, 0.2 ms of a 1.2 ms Gouraud frame either way; docs/bench.md.)
    RenderResult frame;
    auto once = [&frame](const SkipRun& run, RenderStats* stats, std::vector<double>* cpu) {
        const double c0 = ProcessCpuMs();
        RenderResult& r = frame;
        if (run.custom) r = run.custom();
        else if (run.selection) RenderTrace(run.scene, run.options, *run.selection, &r);
        else RenderInto(run.scene, run.options, r);
        if (stats) *stats = r.stats;
        if (cpu) cpu->push_back(ProcessCpuMs() - c0);
        return r.stats.ms;
    };
    // A frame on another number of threads than the frame before finds the memory it writes in
    // the other core's cache (the rows and set-ups each thread keeps from frame to frame, core/
    // worker_pool.h's SharedPieces): the first one-thread frame after a two-thread one took 1.22 ms
    // against 1.16 in a row, before SharedPieces 1.43 against 1.15, which made two threads look
    // 1.7x faster than one when they were 1.3x. So where the thread counts differ, each timed
    // frame follows an untimed one of its own kind: both are timed as they run frame after frame.
    const bool settle = before.options.threads != after.options.threads;
    for (int i = 0; i < warmups + repeats; ++i) {
        const bool timed = i >= warmups;
        if (settle) once(before, nullptr, nullptr);
        const double tb = once(before, before_stats, timed ? &bc : nullptr);
        RenderStats sa;
        if (settle) once(after, nullptr, nullptr);
        const double ta = once(after, &sa, timed ? &ac : nullptr);
        if (after_stats) *after_stats = sa;
        if (timed && after_timed) after_timed->push_back(sa);
        if (i >= warmups) {
            b.push_back(tb);
            a.push_back(ta);
        }
    }
    rec.before_ms = SummarizeTimes(std::move(b));
    rec.after_ms = SummarizeTimes(std::move(a));
    rec.before_cpu = SummarizeTimes(std::move(bc));
    rec.after_cpu = SummarizeTimes(std::move(ac));
    rec.cpu_meaningful = before.options.threads == after.options.threads;
    rec.available = true;
}

std::string Count(const char* what, size_t n) { return std::string(what) + " " + std::to_string(n); }

}  // namespace

std::vector<SkipRecord> RunSkips(const BenchConfig& config, const BenchProgress& progress) {
    std::vector<SkipRecord> skips;
    const Scene sphere = BenchSphere(64);
    RenderOptions base;
    base.width = config.width;
    base.height = config.height;
    base.threads = 1;
    auto with = [&](Shading s) {
        RenderOptions o = base;
        o.shading = s;
        return o;
    };
    const int reps = config.repeats, warm = config.warmups;
    const int ray_reps = config.ray_repeats;

    using Body = std::function<void(SkipRecord&)>;
    struct Item {
        std::string skip, before, after;
        Body body;
    };
    std::vector<Item> items;

    items.push_back({"specular (phong)", "k_s = 0.5", "k_s = 0", [&](SkipRecord& r) {
                         Scene after = sphere;
                         after.objects[0].material.k_s = 0.0f;
                         TimePair(Plain(sphere, with(Shading::Phong)), Plain(after, with(Shading::Phong)),
                                  reps, warm, r);
                     }});
    items.push_back({"attenuation (phong)", "on, f = 1", "off", [&](SkipRecord& r) {
                         Scene before = sphere;
                         before.lights[0].attenuation = Attenuation{true, 1.0f, 0.0f, 0.0f};
                         TimePair(Plain(before, with(Shading::Phong)), Plain(sphere, with(Shading::Phong)),
                                  reps, warm, r);
                     }});
    items.push_back({"light behind the object (phong)", "+ light at (0,0,-3)", "1 light",
                     [&](SkipRecord& r) {
                         Scene before = sphere;
                         before.lights.push_back(MakePointLight(Vec3(0, 0, -3), Color(1.0f), "behind"));
                         TimePair(Plain(before, with(Shading::Phong)), Plain(sphere, with(Shading::Phong)),
                                  reps, warm, r);
                     }});
    items.push_back({"normal interpolation", "gouraud", "flat", [&](SkipRecord& r) {
                         TimePair(Plain(sphere, with(Shading::Gouraud)), Plain(sphere, with(Shading::Flat)),
                                  reps, warm, r);
                     }});
    items.push_back({"per-pixel illumination", "phong", "gouraud", [&](SkipRecord& r) {
                         TimePair(Plain(sphere, with(Shading::Phong)), Plain(sphere, with(Shading::Gouraud)),
                                  reps, warm, r);
                     }});
    for (Shading s : {Shading::Gouraud, Shading::Phong}) {
        items.push_back({"direct span evaluation (" + std::string(ShadingName(s)) + ")",
                         "incremental (Eq 14-41 style)", "direct (Eq 14-39)", [&, s](SkipRecord& r) {
                             RenderOptions inc = with(s), dir = inc;
                             inc.span_eval = SpanEval::Incremental;
                             dir.span_eval = SpanEval::Direct;
                             TimePair(Plain(sphere, inc), Plain(sphere, dir), reps, warm, r);
                         }});
    }
    items.push_back({"back-face culling (gouraud)", "culling off", "culling on", [&](SkipRecord& r) {
                         RenderOptions off = with(Shading::Gouraud), on = off;
                         off.cull_backfaces = false;
                         on.cull_backfaces = true;
                         RenderStats sa;
                         TimePair(Plain(sphere, off), Plain(sphere, on), reps, warm, r, nullptr, &sa);
                         r.note = Count("culled", sa.polygons_culled);
                     }});
    items.push_back({"off-screen polygons (gouraud)", "+ 8 spheres outside the view", "sphere alone",
                     [&](SkipRecord& r) {
                         Scene before = sphere;
                         for (int k = 0; k < 8; ++k) {
                             Object o = sphere.objects[0];
                             const float a = float(k) * 0.785398f;
                             const Vec3 c(8.0f * std::cos(a), 8.0f * std::sin(a), 0.0f);
                             o.mesh = UvSphere(64, 32, 1.0f, c);
                             o.exact_sphere = Sphere{c, 1.0f};
                             before.objects.push_back(std::move(o));
                         }
                         RenderStats sb;
                         TimePair(Plain(before, with(Shading::Gouraud)), Plain(sphere, with(Shading::Gouraud)),
                                  reps, warm, r, &sb);
                         r.note = Count("rejected outside", sb.polygons_outside);
                     }});
    // The recording rows measure differences of a few percent (their targets are 2% and 5%):
    // five times the pairs, so that their medians move by less than that from run to run (with
    // 21 pairs one recorded scanline measured +2.5% in one run and +8.3% in the next).
    const int fine = 5 * reps;
    items.push_back({"recorder present, nothing selected (gouraud)", "RenderTrace, empty selection",
                     "Render (NullRecorder)", [&](SkipRecord& r) {
                         SkipRun before = Traced(sphere, with(Shading::Gouraud), Selection{});
                         TimePair(before, Plain(sphere, with(Shading::Gouraud)), fine, warm, r);
                     }});
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::FastPhong}) {
        items.push_back({"one recorded scanline (" + std::string(ShadingName(s)) + ")", "RenderTrace Scanline(512)",
                         "Render (NullRecorder)", [&, s](SkipRecord& r) {
                             SkipRun before = Traced(sphere, with(s), Selection::Scanline(512));
                             TimePair(before, Plain(sphere, with(s)), fine, warm, r);
                         }});
    }
    for (Shading s : {Shading::Gouraud, Shading::Phong, Shading::Raytrace}) {
        items.push_back({"2 threads (" + std::string(ShadingName(s)) + ")", "1 thread", "2 threads",
                         [&, s](SkipRecord& r) {
                             RenderOptions one = with(s), two = one;
                             two.threads = 2;
                             std::vector<RenderStats> frames;
                             TimePair(Plain(sphere, one), Plain(sphere, two),
                                      s == Shading::Raytrace ? ray_reps : reps, warm, r, nullptr, nullptr, &frames);
                             if (s != Shading::Raytrace) {
                                 // How often the pool's thread came in time (core/worker_pool.h).
                                 size_t in_setup = 0, in_frame = 0;
                                 for (const RenderStats& st : frames) {
                                     in_setup += st.threads_in_setup >= 2;
                                     in_frame += st.threads_used >= 2;
                                 }
                                 r.note = "2nd thread: set-up " + std::to_string(in_setup) + "/" +
                                          std::to_string(frames.size()) + ", frame " + std::to_string(in_frame);
                             }
                         }});
    }
    items.push_back({"directional light (phong)", "point light", "directional light", [&](SkipRecord& r) {
                         Scene after = sphere;
                         after.lights[0].kind = LightKind::Directional;
                         after.lights[0].direction = -glm::normalize(sphere.lights[0].position);
                         TimePair(Plain(sphere, with(Shading::Phong)), Plain(after, with(Shading::Phong)),
                                  reps, warm, r);
                     }});
    items.push_back({"orthographic view (phong)", "perspective", "orthographic", [&](SkipRecord& r) {
                         Scene after = sphere;
                         after.camera.projection = Projection::Orthographic;
                         after.camera.ortho_height = 2.5f;
                         TimePair(Plain(sphere, with(Shading::Phong)), Plain(after, with(Shading::Phong)),
                                  reps, warm, r);
                     }});
    items.push_back({"shadow rays, lone convex object (raytrace)", "all shadow rays traced",
                     "unblockable ones skipped", [&](SkipRecord& r) {
                         const RenderOptions o = ResolveOptions(sphere, with(Shading::Raytrace), "bench");
                         RayOptions all, skip;
                         all.skip_unblockable_shadows = false;
                         skip.skip_unblockable_shadows = true;
                         SkipRun before = Plain(sphere, o);
                         before.custom = [&] { return RayRender(sphere, o, all); };
                         SkipRun after = Plain(sphere, o);
                         after.custom = [&] { return RayRender(sphere, o, skip); };
                         RenderStats sb, sa;
                         TimePair(before, after, ray_reps, warm, r, &sb, &sa);
                         r.note = "shadow rays " + std::to_string(sb.shadow_rays) + " -> " +
                                  std::to_string(sa.shadow_rays) + ", skipped " +
                                  std::to_string(sa.shadow_rays_skipped);
                     }});

    for (size_t i = 0; i < items.size(); ++i) {
        if (progress) progress(double(i) / double(items.size()), "skips: " + items[i].skip);
        SkipRecord r;
        r.skip = items[i].skip;
        r.before = items[i].before;
        r.after = items[i].after;
        try {
            items[i].body(r);
        } catch (const std::exception& e) {
            r.available = false;
            r.note = e.what();
        }
        skips.push_back(std::move(r));
    }
    if (progress) progress(1.0, "skips done");
    return skips;
}

std::vector<RayThroughput> RunRayThroughput(const BenchConfig& config, const std::string& large_mesh,
                                            const BenchProgress& progress) {
    std::vector<RayThroughput> out;
    std::vector<BenchCase> cases{{"bench-sphere", 256, [] { return BenchSphere(256); }}};
    for (const BenchCase& c : DefaultBenchCases(false, large_mesh))
        if (c.scene != "bench-sphere" && c.scene != "multi-light") cases.push_back(c);
    size_t step = 0;
    for (const BenchCase& c : cases) {
        const Scene scene = c.make();
        for (int threads : {1, 2}) {
            if (progress) progress(double(step++) / double(2 * cases.size()), "ray throughput: " + c.scene);
            RayThroughput t;
            t.scene = c.scene;
            t.slices = c.slices;
            t.triangles = scene.TriangleCount();
            t.threads = threads;
            try {
                RenderOptions o;
                o.shading = Shading::Raytrace;
                o.width = config.width;
                o.height = config.height;
                o.threads = threads;
                RenderResult last;
                t.timing = TimeRender(scene, o, config.ray_repeats, config.warmups, &last);
                t.stats = last.stats;
                t.available = true;
            } catch (const std::exception& e) {
                t.note = e.what();
            }
            out.push_back(std::move(t));
        }
    }
    if (progress) progress(1.0, "ray throughput done");
    return out;
}

}  // namespace shadelab
