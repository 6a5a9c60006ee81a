// An Event's equation written out the way the lecture writes it, first with the symbols and then
// with this step's numbers: "I4 = (y4 − y2)/(y1 − y2)·I1 + (y1 − y4)/(y1 − y2)·I2" and
// "= (210.5 − 180)/(250 − 180)·0.31 + … = 0.4125". Plain strings: the equation panel, the
// state dump and the tests use the same text.
#pragma once

#include <string>

#include "trace/trace.h"

namespace shadelab::app {

struct EquationText {
    std::string title;     // "Eq 14-38  intensity at an edge intersection"
    std::string symbolic;  // the equation in the lecture's symbols
    std::string numeric;   // the same with the operands' values ("" when there is no template)
    std::string result;    // "I4 = 0.4125"
    std::string value;     // the result as the panel's "= ..." line gives it: 7 digits, "0.4125"
    bool templated = false;  // a template for this equation matched the event's operands
    bool narrative = false;  // a polygon's begin or end, a guard's decision: the sentence says it all
};

EquationText FormatEquation(const Event& event);

// What an equation id means, in a few words ("span intensity at x from I4, I5").
const char* EqTitle(Eq eq);

// 0.4125, -3.5, 1.25e-07; vectors as (0.1, 0.2, 0.3).
std::string FormatValue(const Value& value, int digits = 5);
std::string FormatNumber(double v, int digits = 5);
// As FormatValue, but an RGB triple with equal channels (a white light on a grey surface) is
// written as one number.
std::string FormatValueCompact(const Value& value, int digits = 5);

// The same text with the few non-ASCII symbols replaced (for fonts without them).
std::string AsciiFallback(const std::string& text);

// One line of equation text as LaTeX math, for slides: I4 -> I_{4}, I_prev -> I_{\mathrm{prev}},
// dIdx -> \frac{dI}{dx}, · -> \cdot, − -> -, √(…) -> \sqrt{…}, x² -> x^{2}, words -> \text{…}.
std::string ToLatex(const std::string& line);

// A ray-traced pixel read as Whitted's sum at its primary hit (one primary ray): its title, the
// sum in symbols, with the tree's numbers, and the result, as the equation panel shows them.
EquationText FormatWhitted(const RayTree& tree);
// The same from the tree's split at its primary hit, where the caller has it already.
EquationText FormatWhitted(const RayTree& tree, const WhittedSplit& split);
// A weight as the panel writes it: one number when the channels agree, else the triple.
std::string FormatWeight(const Color& k);
// What the equation panel's copy buttons put on the clipboard: the title, the equation with its
// symbols, with this step's numbers and "= value" (unless `with_result` is false, in classroom
// mode while the class is to predict it, or the text is a narrative's), as plain text or
// (`latex`) as LaTeX display lines.
std::string ClipboardText(const EquationText& t, bool with_result, bool latex);

}  // namespace shadelab::app
