// The viewer's entry point. No ImGui or GL in this header: commands/cmd_view.cpp includes it.
#pragma once

#include "commands/commands.h"

namespace shadelab::app {

// What RunViewerWindow returns when there is no display (glfwInit or the window failed): the
// command then falls back to the headless export or reports the problem.
constexpr int kNoDisplay = -100;

// Opens the window on args.target (empty: the default lesson) and runs until it is closed, the
// --frames / --script run ends, or `quit`. Returns the exit code (0 ok, 1 bad input).
int RunViewerWindow(const cli::ViewArgs& args);

}  // namespace shadelab::app
