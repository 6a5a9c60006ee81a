#include "raster/lanes.h"

#include <cstdlib>

namespace shadelab::raster {

bool ProcessorHasAvx2() {
#if SHADELAB_HAS_AVX2_PATH
    return __builtin_cpu_supports("avx2") && !std::getenv("SHADELAB_NO_AVX2");
#else
    return false;
#endif
}

bool ProcessorHasAvx512() {
#if SHADELAB_HAS_AVX2_PATH
    return ProcessorHasAvx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
           !std::getenv("SHADELAB_NO_AVX512");
#else
    return false;
#endif
}

}  // namespace shadelab::raster
