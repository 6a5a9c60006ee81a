// What the viewer can be asked to do, by a panel, a keyboard shortcut or a script line. Plain
// functions on AppState (no ImGui): each changes the state and marks what must be redone.
#pragma once

#include <string>
#include <vector>

#include "app/app_state.h"

namespace shadelab::app {

// Opens a lesson (.json lesson file or lesson name), a scene file, a mesh file or a built-in
// scene. Throws InputError naming the target when it cannot be opened.
void OpenTarget(AppState& s, const std::string& target);
void ApplyLessonStep(AppState& s, int step);

void Pick(AppState& s, int x, int y);
void SetScanline(AppState& s, int y);
// Steps the replay; StepUnit::Scanline moves to another scanline (re-recorded in the background).
void StepReplay(AppState& s, StepUnit unit, int count);
void SeekReplay(AppState& s, int index);

// A scene or render parameter by name, as the script's `set` writes it: shading, size, slices,
// ka, kd, ks, n, color, specular, interpolation, span, weighting, light, intensity, scanline,
// zoom, speed, text-size, tab, classroom, grid, edges, wireframe, dim, error-view, heat-scale.
// Throws InputError("set KEY: problem") on an unknown key or a bad value.
void SetParam(AppState& s, const std::string& key, const std::vector<std::string>& values);

// Text size (1 = 100%, 15 px text), for a projector: from kMinTextSize to kMaxTextSize; the
// fonts and the panels' widths follow on the next frame. Throws InputError(what, "must be in
// [0.5, 3]") for a value outside. StepTextSize: one step larger (+1) or smaller (-1), kept in range.
inline constexpr float kMinTextSize = 0.5f, kMaxTextSize = 3.0f;
void SetTextSize(AppState& s, float size, const std::string& what = "set text-size");
void StepTextSize(AppState& s, int direction);
std::string TextSizePercent(float size);  // "150%"

void AddLight(AppState& s, Vec3 position);
void RemoveLight(AppState& s, int index);

// The scene or an option changed: render again (in the background).
void MarkSceneChanged(AppState& s);
// Only the recorded scanline changed: record it again (the other methods stay).
void MarkTraceChanged(AppState& s);
void SetStatus(AppState& s, const std::string& message);

// The current step's equation (title, symbols, numbers, result; no result while classroom mode
// hides it), or under ray tracing the picked pixel's Whitted sum, to the clipboard, as plain text or LaTeX (equation_text.h ClipboardText); the
// main loop hands it to the system clipboard. Throws InputError when there is no step.
void CopyEquation(AppState& s, bool latex);

// Writes the framebuffer (as rendered) to a PNG.
void ExportImagePng(const AppState& s, const std::string& path);

// Called by the main loop when the worker hands back the current method's render.
void ApplyMainResult(AppState& s, MainResult result);
void ApplyMethodResult(AppState& s, MethodResult result);

// The framebuffer's colour at the picked pixel (nullopt without a render or a pick).
std::optional<Color> PickedRasterColor(const AppState& s);
std::optional<Color> MethodColor(const AppState& s, Shading shading);
// The ray tree of the picked pixel (the raytrace method's, or the main trace's).
const RayTree* PickedRayTree(const AppState& s);
// Classroom mode under ray tracing (no scanline steps): the picked pixel's ray tree the question
// is about (null: a scanline step is the question, or there is none), and whether its answer,
// the pixel's I, is still hidden.
const RayTree* RayQuestion(const AppState& s);
// The picked pixel's ray tree when the view is ray traced (the equation panel reads it as
// Whitted's sum), else null.
const RayTree* RayTracedPick(const AppState& s);
// Classroom mode on and the current step not yet revealed: its result is hidden.
bool StepAnswerHidden(const AppState& s);
// When classroom mode is switched on, what the panels show already counts as revealed: the
// current step, and the picked pixel's I under ray tracing.
void ClassroomStartsHere(AppState& s);
bool RayAnswerHidden(const AppState& s, const RayTree& tree);

}  // namespace shadelab::app
