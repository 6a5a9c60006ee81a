// Ray tracer speed, measured, never asserted (disabled by default; timings are no pass/fail).
// Run:  build/bin/shadelab_tests --gtest_also_run_disabled_tests --gtest_filter='RaySpeed.*'
// Prints, per scene and thread count: BVH build, primary rays/s (render with the shadow rays of
// the lone convex object skipped) and shadow rays/s (the extra time when they are all traced),
// as wall time and, for one thread, CPU time (less disturbed by other load on the machine).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ctime>

#include "ray/geometry.h"
#include "ray/ray_tracer.h"
#include "scene/generators.h"
#include "scene/scene_loader.h"

namespace shadelab {
namespace {

double CpuMs() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

struct Timing {
    double wall = 1e30, cpu = 1e30, build = 1e30, build_cpu = 1e30;
    RenderStats stats;
};

Timing Measure(const Scene& s, int threads, bool skip, int repeats) {
    RenderOptions o;
    o.shading = Shading::Raytrace;
    o.width = o.height = 1024;
    o.threads = threads;
    RayOptions ro;
    ro.skip_unblockable_shadows = skip;
    Timing t;
    for (int i = 0; i < repeats; ++i) {
        const double c0 = CpuMs();
        RenderResult r = RayRender(s, o, ro);
        const double c1 = CpuMs();
        t.wall = std::min(t.wall, r.stats.ms);
        t.cpu = std::min(t.cpu, c1 - c0);
        t.build = std::min(t.build, r.stats.bvh_build_ms);
        t.stats = r.stats;
        const double b0 = CpuMs();
        const TraceGeometry geo(s, GeometryMode::Raytrace);
        t.build_cpu = std::min(t.build_cpu, CpuMs() - b0);
    }
    return t;
}

TEST(RaySpeed, DISABLED_BenchSphereAndLargeMesh) {
    struct Case {
        std::string name;
        Scene scene;
    };
    std::vector<Case> cases;
    cases.push_back({"bench-sphere --slices 256", BenchSphere(256)});
    cases.push_back({"bench-sphere --slices 512", BenchSphere(512)});
    std::printf("%-28s %8s %3s | %9s %6s | %8s %8s %7s | %8s %8s %7s\n", "scene", "tris", "thr",
                "build ms", "(cpu)", "prim ms", "Mray/s", "(cpu)", "+shad ms", "Mray/s", "(cpu)");
    for (const Case& c : cases) {
        for (int threads : {1, 2}) {
            const Timing skip = Measure(c.scene, threads, true, 3);
            const Timing all = Measure(c.scene, threads, false, 3);
            const double prim_ms = skip.wall - skip.build, prim_cpu = skip.cpu - skip.build_cpu;
            const double extra_rays = double(all.stats.shadow_rays - skip.stats.shadow_rays);
            const double shad_ms = all.wall - skip.wall, shad_cpu = all.cpu - skip.cpu;
            std::printf("%-28s %8zu %3d | %9.1f %6.1f | %8.1f %8.2f %7.2f | %8.1f %8.2f %7.2f\n",
                        c.name.c_str(), skip.stats.triangles, threads, skip.build, skip.build_cpu,
                        prim_ms, double(skip.stats.primary_rays) / prim_ms * 1e-3,
                        threads == 1 ? double(skip.stats.primary_rays) / prim_cpu * 1e-3 : 0.0,
                        shad_ms, extra_rays / shad_ms * 1e-3,
                        threads == 1 ? extra_rays / shad_cpu * 1e-3 : 0.0);
            std::printf(
                "%-28s %8s %3s   one shadow ray per hit: %.1f ms wall, %.1f ms cpu (incl. build)\n",
                "", "", "", all.wall, threads == 1 ? all.cpu : 0.0);
        }
    }
}

}  // namespace
}  // namespace shadelab
