// Errors. Bad external input (a mesh, scene, lesson or trace file, a command-line value) throws
// InputError whose message reads "file:line: what is wrong" (line omitted when it has none).
// lib/ never prints or exits; the command and the viewer catch and show the message.
#pragma once

#include <stdexcept>
#include <string>

namespace shadelab {

class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
    InputError(const std::string& file, const std::string& what)
        : std::runtime_error(file + ": " + what) {}
    InputError(const std::string& file, long line, const std::string& what)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " + what) {}
};

// A broken precondition inside the program (a bug, not bad input). Always checked.
#define SHADELAB_CHECK(cond)                                                               \
    do {                                                                                   \
        if (!(cond))                                                                       \
            throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                   ": check failed: " #cond);                              \
    } while (0)

// Hot-loop invariant: checked in debug builds only.
#ifdef NDEBUG
#define SHADELAB_DCHECK(cond) ((void)0)
#else
#define SHADELAB_DCHECK(cond) SHADELAB_CHECK(cond)
#endif

}  // namespace shadelab
