#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace shadelab {
namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    fs::path target(path);
    if (fs::is_directory(target)) throw InputError(path, "is a directory, not a file");
    fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!fs::is_directory(dir)) throw InputError(path, "folder " + dir.string() + " does not exist");
    std::string tmpl = (dir / ("." + target.filename().string() + ".tmpXXXXXX")).string();
    int fd = mkstemp(tmpl.data());
    if (fd < 0) throw InputError(path, std::string("cannot create a file here: ") + std::strerror(errno));
    close(fd);
    try {
        {
            std::ofstream out(tmpl, std::ios::binary | std::ios::trunc);
            if (!out) throw InputError(path, "cannot open for writing");
            write(out);
            out.flush();
            if (!out) throw InputError(path, "write failed (disk full?)");
        }
        fs::permissions(tmpl, fs::perms::owner_read | fs::perms::owner_write |
                                  fs::perms::group_read | fs::perms::others_read);
        fs::rename(tmpl, target);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmpl, ec);
        throw;
    }
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
    WriteFileAtomically(path, [&](std::ostream& out) { out.write(bytes.data(), bytes.size()); });
}

std::string ReadWholeFile(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, "no such file");
    if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a file");
    // A FIFO blocks forever and a device such as /dev/urandom never ends (issue 8 corpus).
    if (!fs::is_regular_file(path, ec)) throw InputError(path, "is not a regular file (a pipe or a device?)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open for reading (permission denied?)");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path, "read failed");
    return ss.str();
}

}  // namespace shadelab
