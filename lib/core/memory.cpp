#include "core/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstring>

namespace shadelab {

void Fill32(void* dst, uint32_t pattern, size_t count) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    asm volatile("rep stosl" : "+D"(dst), "+c"(count) : "a"(pattern) : "memory");
#else
    auto* p = static_cast<unsigned char*>(dst);
    for (size_t i = 0; i < count; ++i) std::memcpy(p + 4 * i, &pattern, 4);
#endif
}

void KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);   // blocks up to 32 MB (glibc's maximum) from the heap...
    mallopt(M_MMAP_MAX, 0);                // ... and larger ones too (no block is mmapped)...
    mallopt(M_TRIM_THRESHOLD, 512 << 20);  // ... and the heap keeps up to 512 MB free
#endif
}

}  // namespace shadelab
