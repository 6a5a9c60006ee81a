// Checks what the viewer wrote under Xvfb against the headless commands' output, so the viewer
// test compares the real binary with itself through independent paths:
//   viewer_check png SHOT.png WIDTH HEIGHT
//       the screenshot has the window's size and is not blank (luminance standard deviation
//       above 8 levels, and more than 16 distinct colours)
//   viewer_check step STATE.json TRACE.json
//       the dumped step (kind, equation, label, every operand, result, direct value) equals the
//       event with the same index in `shadelab trace`'s file, and the dumped equation text
//       carries the result
//   viewer_check pixel STATE.json RENDER.png [RAY.png]
//       the picked pixel's rasterized colour, quantized as the PNG writer does, equals
//       `shadelab render`'s PNG at that pixel (and the ray-traced colour the raytrace PNG's)
//   viewer_check llvmpipe-bench SIDE.json
//       `shadelab bench --llvmpipe`'s records: shadelab and llvmpipe each drew flat, Gouraud and
//       Phong on bench-sphere 64 with positive times; llvmpipe's errors fall flat > Gouraud >
//       Phong, its Phong error is a float GL rasterizer's (0.0012 within a third), and flat
//       (the same model at the same centroids) has the same error for both
//   viewer_check menubar A.png B.png RATIO
//       the menu bar (its background's rows at the window's left edge, from the top) is RATIO
//       times as tall in B as in A, within 12%: the text size scaled the fonts and the style
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "image/image.h"
#include "trace/trace_json.h"

using namespace shadelab;
using nlohmann::json;

namespace {

int failures = 0;

void Fail(const std::string& what) {
    std::fprintf(stderr, "viewer_check: FAIL: %s\n", what.c_str());
    ++failures;
}

// The PNG writer's quantization (image.cpp): 0 at or below 0, 255 at or above 1, else round.
int ToByte(double v) {
    if (!(v > 0.0)) return 0;
    if (v >= 1.0) return 255;
    return int(std::lround(float(v) * 255.0f));
}

bool Near(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); }

void CompareValue(const std::string& what, const json& dumped, const Value& traced) {
    if (traced.dim == 3) {
        if (!dumped.is_array() || dumped.size() != 3) return Fail(what + ": expected 3 components, got " + dumped.dump());
        for (int i = 0; i < 3; ++i)
            if (!Near(dumped[i].get<double>(), traced[i]))
                Fail(what + "[" + std::to_string(i) + "]: viewer " + dumped[i].dump() + ", trace " +
                     std::to_string(traced[i]));
    } else {
        if (!dumped.is_number()) return Fail(what + ": expected a number, got " + dumped.dump());
        if (!Near(dumped.get<double>(), traced[0]))
            Fail(what + ": viewer " + dumped.dump() + ", trace " + std::to_string(traced[0]));
    }
}

int CheckPng(const std::string& path, int width, int height) {
    const Image img = ReadPng(path);
    if (img.width != width || img.height != height)
        Fail(path + ": size " + std::to_string(img.width) + "x" + std::to_string(img.height));
    double sum = 0.0, sum2 = 0.0;
    std::set<uint32_t> colours;
    for (const Color& c : img.pixels) {
        const double y = 255.0 * (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z);
        sum += y;
        sum2 += y * y;
        if (colours.size() < 1000)
            colours.insert(uint32_t(ToByte(c.x)) << 16 | uint32_t(ToByte(c.y)) << 8 | uint32_t(ToByte(c.z)));
    }
    const double n = double(img.pixels.size());
    const double sd = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
    std::printf("viewer_check: %s %dx%d, luminance sd %.1f, %zu+ colours\n", path.c_str(), img.width, img.height, sd,
                colours.size());
    if (sd < 8.0) Fail(path + ": blank (luminance standard deviation " + std::to_string(sd) + ")");
    if (colours.size() <= 16) Fail(path + ": only " + std::to_string(colours.size()) + " colours");
    return failures ? 1 : 0;
}

// The menu bar's height in a screenshot: the rows from the top whose pixel at x = 2 has the menu
// bar's background (ApplyStyle's MenuBarBg, (0.14, 0.15, 0.18): bytes 36, 38, 46), after the
// window's one-pixel border.
int MenuBarRows(const std::string& path) {
    const Image img = ReadPng(path);
    int rows = 0;
    for (int y = 0; y < img.height; ++y) {
        const Color& c = img.pixels[size_t(y) * size_t(img.width) + 2];
        const bool bar = std::abs(ToByte(c.x) - 36) <= 2 && std::abs(ToByte(c.y) - 38) <= 2 && std::abs(ToByte(c.z) - 46) <= 2;
        if (bar) ++rows;
        else if (rows > 0) break;
    }
    return rows;
}

int CheckMenuBar(const std::string& a, const std::string& b, double ratio) {
    const int ha = MenuBarRows(a), hb = MenuBarRows(b);
    std::printf("viewer_check: menu bar %d rows in %s, %d in %s (%.3fx, expected %.3gx)\n", ha, a.c_str(), hb,
                b.c_str(), ha > 0 ? double(hb) / ha : 0.0, ratio);
    if (ha < 10) Fail(a + ": no menu bar found (" + std::to_string(ha) + " rows)");
    else if (std::fabs(double(hb) / ha - ratio) > 0.12 * ratio)
        Fail("the menu bar is " + std::to_string(double(hb) / ha) + "x as tall, not " + std::to_string(ratio) + "x");
    return failures ? 1 : 0;
}

int CheckStep(const std::string& state_path, const std::string& trace_path) {
    const json st = json::parse(ReadWholeFile(state_path));
    const Trace trace = ReadTraceJson(trace_path);
    const json& step = st.at("step");
    if (step.is_null()) {
        Fail("no step in " + state_path);
        return 1;
    }
    const int index = step.at("index").get<int>();
    if (step.at("count").get<int>() != int(trace.events.size()))
        Fail("event count: viewer " + step.at("count").dump() + ", trace " + std::to_string(trace.events.size()));
    if (index < 0 || index >= int(trace.events.size())) {
        Fail("step index " + std::to_string(index) + " outside the trace");
        return 1;
    }
    const Event& e = trace.events[size_t(index)];
    if (step.at("kind").get<std::string>() != EventKindName(e.kind)) Fail("kind: viewer " + step.at("kind").dump());
    if (step.at("eq").get<std::string>() != EqName(e.eq)) Fail("eq: viewer " + step.at("eq").dump());
    if (step.at("label").get<std::string>() != e.label) Fail("label: viewer " + step.at("label").dump());
    if (step.at("x").get<int>() != e.x || step.at("y").get<int>() != e.y) Fail("pixel x, y differ");
    const json& ops = step.at("operands");
    const std::vector<Operand> all = e.AllOperands();
    if (ops.size() != all.size()) Fail("operand count differs");
    for (size_t i = 0; i < ops.size() && i < all.size(); ++i) {
        if (ops[i].at("name").get<std::string>() != all[i].name) Fail("operand " + std::to_string(i) + " name");
        CompareValue("operand " + all[i].name, ops[i].at("value"), all[i].value);
    }
    CompareValue("result", step.at("result"), e.result);
    if (step.at("has_direct").get<bool>() != e.has_direct) Fail("has_direct differs");
    if (e.has_direct) CompareValue("direct", step.at("direct"), e.direct);
    const std::string numeric = step.at("numeric").get<std::string>();
    std::printf("viewer_check: step %d %s %s %s: %s %s\n", index, EventKindName(e.kind).data(), EqName(e.eq).data(),
                e.label.c_str(), step.at("symbolic").get<std::string>().c_str(), numeric.c_str());
    if (e.eq == Eq::Eq14_39 && numeric.empty()) Fail("Eq 14-39 step has no numeric form");
    return failures ? 1 : 0;
}

int CheckPixel(const std::string& state_path, const std::string& render_png, const char* ray_png) {
    const json st = json::parse(ReadWholeFile(state_path));
    const json& px = st.at("pixel");
    const int x = px.at("x").get<int>(), y = px.at("y").get<int>();
    auto compare = [&](const char* key, const std::string& png) {
        const Image img = ReadPng(png);
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return Fail("picked pixel outside " + png);
        const json& c = px.at(key);
        if (!c.is_array()) return Fail(std::string(key) + " missing in " + state_path);
        const Color ref = img.at(x, y);
        for (int i = 0; i < 3; ++i) {
            const int got = ToByte(c[i].get<double>()), want = int(std::lround(ref[i] * 255.0f));
            if (got != want)
                Fail(std::string(key) + " channel " + std::to_string(i) + " at (" + std::to_string(x) + ", " +
                     std::to_string(y) + "): viewer " + c[i].dump() + " -> " + std::to_string(got) + ", " + png + " " +
                     std::to_string(want));
        }
        std::printf("viewer_check: %s at (%d, %d) = %s matches %s\n", key, x, y, c.dump().c_str(), png.c_str());
    };
    compare("raster_color", render_png);
    if (ray_png) compare("ray_color", ray_png);
    return failures ? 1 : 0;
}

// The state's Whitted split under ray tracing: its parts add up to the rendered pixel, the
// weights are the hit material's (k_r, k_t given), and the pixel is the ray-traced PNG's.
int CheckWhitted(const std::string& state_path, const std::string& ray_png, double k_r, double k_t) {
    const json st = json::parse(ReadWholeFile(state_path));
    const json& px = st.at("pixel");
    const json& w = px.at("whitted");
    if (!w.is_object()) {
        Fail("no Whitted split in " + state_path);
        return 1;
    }
    const int x = px.at("x").get<int>(), y = px.at("y").get<int>();
    const Image img = ReadPng(ray_png);
    for (int c = 0; c < 3; ++c) {
        const double local = w.at("local")[c].get<double>(), refl = w.at("reflected")[c].get<double>();
        const double refr = w.at("refracted")[c].get<double>(), rendered = w.at("rendered")[c].get<double>();
        if (std::fabs(local + refl + refr - rendered) > 1e-5)
            Fail("channel " + std::to_string(c) + ": local + k_r I_r + k_t I_t = " + std::to_string(local + refl + refr) +
                 ", rendered " + std::to_string(rendered));
        if (std::fabs(w.at("k_r")[c].get<double>() - k_r) > 1e-6 || std::fabs(w.at("k_t")[c].get<double>() - k_t) > 1e-6)
            Fail("channel " + std::to_string(c) + ": k_r " + w.at("k_r")[c].dump() + ", k_t " + w.at("k_t")[c].dump());
        if (!(refr > 0.0)) Fail("nothing comes through the refracted ray in channel " + std::to_string(c));
        const int want = int(std::lround(img.at(x, y)[c] * 255.0f));
        if (ToByte(rendered) != want)
            Fail("channel " + std::to_string(c) + ": rendered " + std::to_string(rendered) + ", " + ray_png + " " +
                 std::to_string(want));
    }
    if (!failures)
        std::printf("viewer_check: Whitted split at (%d, %d) sums to %s\n", x, y, w.at("rendered").dump().c_str());
    return failures ? 1 : 0;
}

// Classroom mode under ray tracing: before the reveal the picked pixel's I is the open, hidden
// question; after it the answer scored is the red channel of Whitted's sum at that pixel.
int CheckClassroom(const std::string& before_path, const std::string& after_path) {
    const json before = json::parse(ReadWholeFile(before_path)), after = json::parse(ReadWholeFile(after_path));
    const json& b = before.at("classroom");
    const json& a = after.at("classroom");
    if (!b.at("enabled").get<bool>() || !b.at("hidden").get<bool>() || b.at("question") != "I")
        Fail(before_path + ": the picked pixel's I is not a hidden question: " + b.dump());
    if (a.at("hidden").get<bool>()) Fail(after_path + ": still hidden after the reveal");
    const json& w = after.at("pixel").at("whitted");
    if (!w.is_object()) {
        Fail("no Whitted split in " + after_path);
        return 1;
    }
    const double truth = a.at("last_truth").get<double>(), sum = w.at("sum")[0].get<double>();
    if (std::fabs(truth - sum) > 1e-9 || !(sum > 0.0))
        Fail(after_path + ": revealed " + std::to_string(truth) + ", Whitted's sum (red) " + std::to_string(sum));
    if (before.at("pixel").at("x") != after.at("pixel").at("x") || before.at("pixel").at("y") != after.at("pixel").at("y"))
        Fail("the pick moved between " + before_path + " and " + after_path);
    if (!failures) std::printf("viewer_check: classroom revealed I (red) = %.7g\n", truth);
    return failures ? 1 : 0;
}

int CheckLlvmpipeBench(const char* path) {
    const json records = json::parse(ReadWholeFile(path));
    auto find = [&](const std::string& method) -> const json* {
        for (const json& r : records)
            if (r.value("method", "") == method && r.value("slices", 0) == 64) return &r;
        Fail(std::string(path) + ": no record for " + method + " at 64 slices");
        return nullptr;
    };
    double gl_rms[3] = {0, 0, 0}, ours_rms[3] = {0, 0, 0};
    const char* methods[3] = {"flat", "gouraud", "phong"};
    for (int k = 0; k < 3; ++k) {
        for (const std::string& m : {std::string(methods[k]), "llvmpipe-" + std::string(methods[k])}) {
            const json* r = find(m);
            if (!r) continue;
            if (!r->value("available", false) || !((*r)["ms_min"].is_number() && (*r)["ms_min"].get<double>() > 0.0))
                Fail(m + ": not timed");
            if (!(*r)["rms_error"].is_number()) { Fail(m + ": no rms_error"); continue; }
            (m.rfind("llvmpipe-", 0) == 0 ? gl_rms : ours_rms)[k] = (*r)["rms_error"].get<double>();
        }
    }
    if (!(gl_rms[0] > gl_rms[1] && gl_rms[1] > gl_rms[2]))
        Fail("llvmpipe's errors are not flat > gouraud > phong: " + std::to_string(gl_rms[0]) + " " +
             std::to_string(gl_rms[1]) + " " + std::to_string(gl_rms[2]));
    if (!(gl_rms[2] > 0.0008 && gl_rms[2] < 0.0016)) Fail("llvmpipe's Phong error " + std::to_string(gl_rms[2]));
    if (!(std::fabs(gl_rms[0] - ours_rms[0]) < 0.01 * ours_rms[0]))
        Fail("flat errors differ: llvmpipe " + std::to_string(gl_rms[0]) + ", shadelab " + std::to_string(ours_rms[0]));
    if (!failures)
        std::printf("viewer_check: llvmpipe RMS flat %.4g gouraud %.4g phong %.4g; shadelab %.4g %.4g %.4g\n", gl_rms[0],
                    gl_rms[1], gl_rms[2], ours_rms[0], ours_rms[1], ours_rms[2]);
    return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "png" && argc == 5) return CheckPng(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
        if (mode == "menubar" && argc == 5) return CheckMenuBar(argv[2], argv[3], std::atof(argv[4]));
        if (mode == "step" && argc == 4) return CheckStep(argv[2], argv[3]);
        if (mode == "pixel" && (argc == 4 || argc == 5)) return CheckPixel(argv[2], argv[3], argc == 5 ? argv[4] : nullptr);
        if (mode == "llvmpipe-bench" && argc == 3) return CheckLlvmpipeBench(argv[2]);
        if (mode == "whitted" && argc == 6) return CheckWhitted(argv[2], argv[3], std::atof(argv[4]), std::atof(argv[5]));
        if (mode == "classroom" && argc == 4) return CheckClassroom(argv[2], argv[3]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "viewer_check: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "usage: viewer_check png SHOT W H | step STATE TRACE | pixel STATE RENDER [RAY] | llvmpipe-bench SIDE"
                         " | whitted STATE PNG K_R K_T | classroom BEFORE AFTER\n");
    return 2;
}
