// Classroom mode: before a step's value is shown, the class predicts it (the next
// x-intersection, dI/dx, the pixel's intensity); reveal shows the true value and the error.
#include <cmath>

#include "app/actions.h"
#include "app/equation_text.h"
#include "app/panels.h"

namespace shadelab::app {

namespace {

void Score(ClassroomState& c, const std::string& label, double truth) {
    c.last_label = label;
    c.last_truth = truth;
    c.has_last = c.has_guess;
    if (c.has_guess) {
        c.last_guess = c.guess;
        c.predictions += 1;
        c.sum_abs_error += std::fabs(c.guess - c.last_truth);
    }
    c.has_guess = false;
}

}  // namespace

// Reveals the current step (or, under ray tracing, the picked pixel's I) and scores the guess
// (used by the R shortcut too).
void RevealStep(AppState& s) {
    ClassroomState& c = s.classroom;
    if (const RayTree* tree = RayQuestion(s)) {
        if (!RayAnswerHidden(s, *tree)) return;
        c.ray_revealed_x = tree->x;
        c.ray_revealed_y = tree->y;
        Score(c, "I (red) at (" + std::to_string(tree->x) + ", " + std::to_string(tree->y) + ")",
              SplitAtPrimaryHit(*tree).Sum().r);
        return;
    }
    const Event* e = s.replay.current();
    if (!e || s.replay.cursor() <= c.revealed_upto) return;
    c.revealed_upto = s.replay.cursor();
    Score(c, e->label.empty() ? std::string(EventKindName(e->kind)) : e->label, e->result[0]);
}

void DrawClassroom(AppState& s) {
    ClassroomState& c = s.classroom;
    if (ImGui::Checkbox("classroom mode: hide each new value until revealed (C)", &c.enabled)) ClassroomStartsHere(s);
    ImGui::PushTextWrapPos(0.0f);
    if (!IsScanline(s.options.shading))
        ImGui::TextDisabled("Pick a pixel; the equation panel shows the parts of Whitted's sum but not the sum. Ask "
                            "the class for the value, type it in, then reveal it.");
    else
        ImGui::TextDisabled("Step forward; the equation panel shows the operands but not the result. Ask the class "
                            "for the value, type it in, then reveal it.");
    ImGui::PopTextWrapPos();
    if (!c.enabled) return;
    const Event* e = s.replay.current();
    const RayTree* tree = RayQuestion(s);
    if ((e && s.replay.cursor() > c.revealed_upto) || (tree && RayAnswerHidden(s, *tree))) {
        if (tree) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextUnformatted(U(s, "Predict the red channel of I = I_local + k_r\u00b7I_r + k_t\u00b7I_t at (" +
                                            std::to_string(tree->x) + ", " + std::to_string(tree->y) +
                                            "): the equation panel shows its parts.")
                                       .c_str());
            ImGui::PopTextWrapPos();
        } else {
            ImGui::Text("Predict %s (%s):", e->label.c_str(), std::string(EventKindName(e->kind)).c_str());
        }
        ImGui::SetNextItemWidth(Px(160));
        if (ImGui::InputDouble("##guess", &c.guess, 0.0, 0.0, "%.5f")) c.has_guess = true;
        ImGui::SameLine();
        if (ImGui::Button("Reveal (R)")) RevealStep(s);
    } else {
        ImGui::TextDisabled(tree ? "Pick another pixel for the next question."
                                 : "Step forward for the next question.");
    }
    if (c.has_last) {
        ImGui::Separator();
        ImGui::PushFont(UiFonts().mono);
        ImGui::Text("%s: guess %s, true %s, error %s", c.last_label.c_str(), FormatNumber(c.last_guess).c_str(),
                    FormatNumber(c.last_truth).c_str(), FormatNumber(c.last_guess - c.last_truth).c_str());
        if (c.predictions > 0)
            ImGui::Text("%d predictions, mean |error| %s", c.predictions, FormatNumber(c.sum_abs_error / c.predictions).c_str());
        ImGui::PopFont();
    }
}

}  // namespace shadelab::app
