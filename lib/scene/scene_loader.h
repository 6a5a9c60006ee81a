// Where scenes come from: a built-in name, a scene JSON file, or a bare mesh file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace shadelab {

// Options a built-in scene may take (the command line's --slices, --mesh ...).
struct SceneOptions {
    std::optional<int> slices;        // tessellation (bench-sphere: slices, stacks = slices / 2)
    std::optional<std::string> mesh;  // bench-sphere --mesh FILE: that mesh, same camera/light
    NormalWeighting weighting = NormalWeighting::Unweighted;
};

// Loads SCENE: a built-in name, a path ending in .json (scene file), or a mesh file (framed
// automatically). InputError with the file and the problem on failure.
Scene LoadScene(const std::string& spec, const SceneOptions& options = {});

// Scene JSON (documented in docs/scene-format.md). Mesh paths resolve relative to the file.
Scene ParseSceneJson(const std::string& text, const std::string& path_for_errors,
                     const std::string& base_dir);

// A bare mesh: centred at the origin, camera fitted to its bounding sphere, default light and
// material.
Scene FrameMesh(Mesh mesh, const std::string& name);

struct BuiltinScene {
    std::string name;
    std::string description;
};
const std::vector<BuiltinScene>& BuiltinScenes();
bool IsBuiltinScene(const std::string& name);
Scene MakeBuiltinScene(const std::string& name, const SceneOptions& options);

// An upper bound on the rays the Whitted ray tracer may trace for `scene` at width x height with
// supersample^2 samples per pixel (ray trees to max_depth, shadow rays to every light sample).
double EstimateRayCount(const Scene& scene, int width, int height, int supersample = 1);
// Refuses (InputError naming `what`) work past kMaxRays: about an hour or more on one core.
inline constexpr double kMaxRays = 5e10;
void CheckRayBudget(const Scene& scene, int width, int height, int supersample, const std::string& what);

// The standard benchmark scene, exactly as ../shared/DESIGN.md defines it.
Scene BenchSphere(int slices = 64);

}  // namespace shadelab
