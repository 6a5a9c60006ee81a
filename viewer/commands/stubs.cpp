// Subcommands not written yet. Each helper deletes its function from here when it lands the
// real one in its own file (cmd_<name>.cpp).
#include "commands/commands.h"

namespace shadelab::cli {
namespace {
int NotYet(const char* name) { return ReportError(std::string(name) + ": not implemented yet"); }
}  // namespace
}  // namespace shadelab::cli
