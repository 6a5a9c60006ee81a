// Shared by the fuzz targets. Set SHADELAB_FUZZ_VERBOSE=1 to print, for each input, whether it
// was accepted or refused and why (handy when replaying a corpus: fuzz_x -runs=0 DIR).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace shadelab::fuzz {

inline bool Verbose() {
    static const bool verbose = std::getenv("SHADELAB_FUZZ_VERBOSE") != nullptr;
    return verbose;
}
inline void Accepted(const std::string& what) {
    if (Verbose()) std::fprintf(stderr, "accepted: %s\n", what.c_str());
}
inline void Refused(const char* message) {
    if (Verbose()) std::fprintf(stderr, "refused: %s\n", message);
}

}  // namespace shadelab::fuzz
