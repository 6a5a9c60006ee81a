// Bench JSON (../shared/DESIGN.md): a list of records. Kept in its own file: nlohmann/json is
// slow to compile.
#include <cmath>
#include <nlohmann/json.hpp>

#include "bench/bench.h"

namespace shadelab {

namespace {

using json = nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string BenchJson(const std::vector<BenchRecord>& records) {
    json list = json::array();
    for (const BenchRecord& r : records) {
        json j;
        j["scene"] = r.scene;
        j["slices"] = r.slices;
        j["triangles"] = r.triangles;
        j["method"] = r.method;
        j["width"] = r.width;
        j["height"] = r.height;
        j["threads"] = r.threads;
        j["available"] = r.available;
        j["ms_median"] = r.available ? Number(r.timing.median) : json(nullptr);
        j["ms_min"] = r.available ? Number(r.timing.min) : json(nullptr);
        j["ms_max"] = r.available ? Number(r.timing.max) : json(nullptr);
        j["repeats"] = r.timing.runs;
        j["cpu_ms_median"] = r.available && r.cpu.runs ? Number(r.cpu.median) : json(nullptr);
        j["cpu_ms_min"] = r.available && r.cpu.runs ? Number(r.cpu.min) : json(nullptr);
        if (r.available && !std::isnan(r.setup_ms)) {  // the frame's phases, medians (scanline methods)
            j["setup_ms_median"] = Number(r.setup_ms);
            j["clear_ms_median"] = Number(r.clear_ms);
            j["scan_ms_median"] = Number(r.scan_ms);
        }
        j["rms_error"] = Number(r.rms_error);
        j["max_error"] = Number(r.max_error);
        j["psnr"] = Number(r.psnr);
        j["pixels_shaded"] = r.pixels_shaded;
        j["pixels_compared"] = r.pixels_compared;
        j["only_method"] = r.only_method;        // covered by the method, not by the reference
        j["only_reference"] = r.only_reference;  // covered by the reference, not by the method
        if (r.method == "fast-phong") {
            j["rms_error_vs_phong"] = Number(r.rms_vs_phong);
            j["max_error_vs_phong"] = Number(r.max_vs_phong);
            j["max_error_vs_phong_at"] = {r.max_vs_phong_x, r.max_vs_phong_y};
            j["fast_phong_accepted"] = r.stats.fast_phong_accepted;
            j["fast_phong_quads"] = r.stats.fast_phong_quads;
            j["fast_phong_subdivided"] = r.stats.fast_phong_subdivided;
            j["fast_phong_fallback"] = r.stats.fast_phong_fallback;
            j["fast_phong_small"] = r.stats.fast_phong_small;
            j["fast_phong_unsplit"] = r.stats.fast_phong_unsplit;
            j["fast_phong_clamped"] = r.stats.fast_phong_clamped;
            j["fast_phong_highlight"] = r.stats.fast_phong_highlight;
        }
        if (r.available) {
            j["polygons"] = r.stats.polygons;
            j["polygons_culled"] = r.stats.polygons_culled;
            j["pixels_tested"] = r.stats.pixels_tested;
            if (r.method == "raytrace" || r.method == "reference") {
                j["bvh_build_ms"] = r.stats.bvh_build_ms;
                j["primary_rays"] = r.stats.primary_rays;
                j["shadow_rays"] = r.stats.shadow_rays;
                j["shadow_rays_skipped"] = r.stats.shadow_rays_skipped;
            }
        }
        if (!r.note.empty()) j["note"] = r.note;
        list.push_back(std::move(j));
    }
    return list.dump(2) + "\n";
}

std::string SkipJson(const std::vector<SkipRecord>& skips) {
    json list = json::array();
    for (const SkipRecord& s : skips) {
        json j;
        j["skip"] = s.skip;
        j["before"] = s.before;
        j["after"] = s.after;
        j["available"] = s.available;
        j["before_ms_median"] = s.available ? Number(s.before_ms.median) : json(nullptr);
        j["before_ms_min"] = s.available ? Number(s.before_ms.min) : json(nullptr);
        j["after_ms_median"] = s.available ? Number(s.after_ms.median) : json(nullptr);
        j["after_ms_min"] = s.available ? Number(s.after_ms.min) : json(nullptr);
        j["ratio"] = s.available ? Number(s.ratio()) : json(nullptr);
        j["before_cpu_ms_median"] = s.available ? Number(s.before_cpu.median) : json(nullptr);
        j["after_cpu_ms_median"] = s.available ? Number(s.after_cpu.median) : json(nullptr);
        j["cpu_ratio"] = s.available && s.cpu_meaningful ? Number(s.cpu_ratio()) : json(nullptr);
        j["repeats"] = s.before_ms.runs;
        if (!s.note.empty()) j["note"] = s.note;
        list.push_back(std::move(j));
    }
    return list.dump(2) + "\n";
}

}  // namespace shadelab
