#include "core/memory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace shadelab {

void KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);   // blocks up to 32 MB (glibc's maximum) from the heap...
    mallopt(M_TRIM_THRESHOLD, 512 << 20);  // ... and the heap keeps up to 512 MB free
#endif
}

}  // namespace shadelab
