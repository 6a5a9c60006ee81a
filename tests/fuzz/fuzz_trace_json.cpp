// libFuzzer target: trace JSON through ParseTraceJson, the reader the viewer and `shadelab diff`
// use. Bad input must throw InputError; anything else is a bug. A trace that parses must
// survive being written again (TraceToJson).
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz_common.h"
#include "trace/trace_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    shadelab::Trace trace;
    try {
        trace = shadelab::ParseTraceJson(text, "fuzz.json");
    } catch (const shadelab::InputError& e) {
        shadelab::fuzz::Refused(e.what());
        return 0;
    }
    const std::string again = shadelab::TraceToJson(trace);
    shadelab::fuzz::Accepted(std::to_string(again.size()) + " bytes written back");
    return 0;
}
