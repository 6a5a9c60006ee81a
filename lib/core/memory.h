// Process-wide allocator policy for the shadelab command.
#pragma once

#include <cstddef>
#include <cstdint>

namespace shadelab {

// Fills `count` 4-byte words from `dst` with `pattern`. On x86-64 this is the processor's string
// fill (rep stos), which writes whole cache lines without first reading them from memory; a
// vector loop of stores reads every line it is about to overwrite. Clearing a frame's depth and
// colour this way made a Gouraud frame 15% faster than a store loop (docs/bench.md).
void Fill32(void* dst, uint32_t pattern, size_t count);

// Keeps memory the program frees for its next allocations instead of returning it to the
// system. A frame allocates its framebuffer (20 MB at 1024x1024), its set-up tables and, when
// tracing, thousands of events; by default glibc gives large blocks back (munmap, heap trim)
// and the next frame pays a page fault for every 4 KB it touches again, which on the project's
// machines was up to a sixth of a traced frame. Blocks over glibc's largest mmap threshold
// (32 MB: a 1024-slice bench-sphere's clip coordinates, polygons and edge tables) would still be
// mapped and unmapped each frame, so the heap serves every size: that made a 1024-slice Gouraud
// frame 1.5x faster (171 to 101 ms median, docs/bench.md). Memory use stays at the largest
// frame's. No-op outside glibc.
void KeepFreedMemoryForReuse();

}  // namespace shadelab
