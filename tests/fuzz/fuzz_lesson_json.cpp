// libFuzzer target: lesson JSON through ParseLesson, the parser LoadLesson (and so `shadelab
// export` and the viewer) uses. Bad input must throw InputError; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_common.h"
#include "lesson.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // Relative scene paths resolve beside the bad-input lessons (../scene/*.json exist).
        shadelab::lessons::Lesson lesson = shadelab::lessons::ParseLesson(text, SHADELAB_FUZZ_LESSON_DIR "/fuzz.json");
        shadelab::fuzz::Accepted(std::to_string(lesson.steps.size()) + " steps, " +
                                 std::to_string(lesson.figures.size()) + " figures");
    } catch (const shadelab::InputError& e) {
        shadelab::fuzz::Refused(e.what());
    }
    return 0;
}
