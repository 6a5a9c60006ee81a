// Writing output files so that a failure never leaves a half-written file: the bytes go to a
// temporary file beside the target, which is renamed over the target only when complete.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace shadelab {

// Calls write(stream) on a temporary file in the target's folder, then renames it to `path`.
// On any failure (the callback throws, the disk fills) the temporary is removed, `path` is left
// as it was, and InputError names the file.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Convenience for content already in memory.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Reads a whole file; InputError when it is missing, a directory or unreadable.
std::string ReadWholeFile(const std::string& path);

}  // namespace shadelab
