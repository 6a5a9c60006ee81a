// Process-wide allocator policy for the shadelab command.
#pragma once

namespace shadelab {

// Keeps memory the program frees for its next allocations instead of returning it to the
// system. A frame allocates its framebuffer (20 MB at 1024x1024), its set-up tables and, when
// tracing, thousands of events; by default glibc gives large blocks back (munmap, heap trim)
// and the next frame pays a page fault for every 4 KB it touches again, which on the project's
// machines was up to a sixth of a traced frame. Memory use stays at the largest frame's. No-op
// outside glibc.
void KeepFreedMemoryForReuse();

}  // namespace shadelab
