// libFuzzer target: scene JSON through the loader the command uses (ParseSceneJson, then
// ValidateScene inside it). Bad input must throw InputError; anything else (another exception,
// a sanitizer report, a hang, an allocation past -rss_limit_mb) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_common.h"
#include "scene/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // Mesh paths resolve beside the bad-input scenes, so the seeds' "../mesh_ok/..." load.
        shadelab::Scene scene = shadelab::ParseSceneJson(text, "fuzz.json", SHADELAB_FUZZ_SCENE_DIR);
        shadelab::fuzz::Accepted(std::to_string(scene.objects.size()) + " objects, " +
                                 std::to_string(scene.TriangleCount()) + " triangles");
    } catch (const shadelab::InputError& e) {
        shadelab::fuzz::Refused(e.what());
    }
    return 0;
}
