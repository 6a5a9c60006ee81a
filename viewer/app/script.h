// The viewer's script format (--script FILE): one action per line, '#' starts a comment,
// words separated by blanks. Actions run in order, driven by frame count, each after the
// background render it depends on has arrived, so a script replays identically every time.
//
//   open TARGET              lesson, scene file, mesh file or built-in scene
//   lesson-step N            go to step N (0-based) of the open lesson
//   pick X Y                 select pixel (X, Y) (y = 0 at the top): its scanline is recorded
//   step UNIT [N]            UNIT = event|pixel|span|scanline|polygon; N < 0 steps back (default 1)
//   seek N                   go to event N of the trace
//   set KEY VALUE...         a parameter (see actions.h SetParam): shading phong, ks 0.2, size 256,
//                            slices 16, light 0 2 2 3, intensity 0 0.8, tab rays, classroom on ...
//   add-light X Y Z | remove-light I
//   play | pause
//   key NAME                 press a key as a user would (right, left, space, f1, ...)
//   click X Y                click at window coordinates (X, Y)
//   scroll X Y N             mouse wheel N notches at window coordinates (X, Y)
//   wait N                   let N frames pass
//   screenshot FILE.png      write the window to FILE.png after this frame
//   export FILE.png          write the rendered image to FILE.png
//   dump FILE.json           write the state (as --dump-state does) now
//   quit                     end the run
#pragma once

#include <string>
#include <vector>

namespace shadelab::app {

struct ScriptAction {
    int line = 0;
    std::string verb;
    std::vector<std::string> args;
};

struct Script {
    std::string path;
    std::vector<ScriptAction> actions;
};

// Parses and checks a script; InputError("file:line: problem") on an unknown verb or bad arity.
Script ParseScript(const std::string& text, const std::string& path);
Script LoadScript(const std::string& path);

}  // namespace shadelab::app
