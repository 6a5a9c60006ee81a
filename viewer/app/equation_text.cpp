#include "app/equation_text.h"

#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>
#include <vector>

namespace shadelab::app {

namespace {

// Templates: {name} is an operand (or {label}, the event's label). The first template of the
// event's equation whose operands are all present is used. Written with the lecture's symbols;
// several spellings of the same equation cover the names the recorders use.
struct Template {
    Eq eq;
    const char* label;  // the event label it is for ("" any; "x*" any label starting with x)
    const char* text;
};
constexpr Template kTemplates[] = {
    // Set-up of an edge: its slope and the increments of the interpolated value
    {Eq::None, "dxdy", "{label} = ({x2} − {x1})/({y2} − {y1})"},
    {Eq::Eq14_41, "dIdy", "{label} = ({I2} − {I1})/({y2} − {y1})"},
    {Eq::Eq14_42, "dNdy", "{label} = ({N2} − {N1})/({y2} − {y1})"},
    {Eq::Eq14_41, "dNdy", "{label} = ({N2} − {N1})/({y2} − {y1})"},
    // The scanline meets an edge: points 4 and 5
    {Eq::None, "x*", "{label} = {x1} + ({y4} − {y1})·({x2} − {x1})/({y2} − {y1})"},
    {Eq::Eq14_38, "", "{label} = ({y4} − {y2})/({y1} − {y2})·{I1} + ({y1} − {y4})/({y1} − {y2})·{I2}"},
    {Eq::Eq14_38, "", "{label} = ({y} − {y2})/({y1} − {y2})·{I1} + ({y1} − {y})/({y1} − {y2})·{I2}"},
    {Eq::Eq14_42, "P*", "{label} = ({y4} − {y2})/({y1} − {y2})·{P1} + ({y1} − {y4})/({y1} − {y2})·{P2}"},
    {Eq::Eq14_42, "", "{label} = ({y4} − {y2})/({y1} − {y2})·{N1} + ({y1} − {y4})/({y1} − {y2})·{N2}"},
    {Eq::Eq14_42, "", "{label} = ({y} − {y2})/({y1} − {y2})·{N1} + ({y1} − {y})/({y1} − {y2})·{N2}"},
    {Eq::Eq14_40, "", "{label} = {I1} + ({y} − {y1})·({I2} − {I1})/({y2} − {y1})"},
    // Incremental steps [Eq 14-41]: an edge's value at this scanline from the previous one's, a
    // pixel's from the previous pixel's (as the rasterizer records them), then other spellings
    {Eq::Eq14_41, "", "{label} = {I_prev} + {dIdy}"},
    {Eq::Eq14_41, "", "{label} = {N_prev} + {dNdy}"},
    {Eq::Eq14_41, "", "{label} = {P_prev} + {dPdy}"},
    {Eq::Eq14_41, "", "{label} = {I_prev} + {dIdx}"},
    {Eq::Eq14_41, "", "{label} = {N_prev} + {dNdx}"},
    {Eq::Eq14_41, "", "{label} = {I} + ({I2} − {I1})/({y1} − {y2})"},
    {Eq::Eq14_41, "", "{label} = {I} + {dIdy}"},
    {Eq::Eq14_41, "", "{label} = {x} + {dxdy}"},
    {Eq::Eq14_41, "", "{label} = {I} + {dIdx}"},
    {Eq::Eq14_41, "", "{label} = {N} + {dNdy}"},
    {Eq::Eq14_41, "", "{label} = {N} + {dNdx}"},
    {Eq::Eq14_41, "", "{label} = {prev} + {delta}"},
    // A span: its increment, then each pixel [Eq 14-39]
    {Eq::Eq14_39, "dIdx", "{label} = ({I5} − {I4})/({x5} − {x4})"},
    {Eq::Eq14_39, "dNdx", "{label} = ({N5} − {N4})/({x5} − {x4})"},
    {Eq::None, "span", "pixels {x_begin} … {x_end}: the centres x + 0.5 inside [x4, x5] = [{x4}, {x5}]"},
    {Eq::Eq14_39, "", "{label} = ({x5} − {xp})/({x5} − {x4})·{I4} + ({xp} − {x4})/({x5} − {x4})·{I5}"},
    {Eq::Eq14_39, "", "{label} = ({x5} − {xp})/({x5} − {x4})·{N4} + ({xp} − {x4})/({x5} − {x4})·{N5}"},
    {Eq::Eq14_39, "", "{label} = ({x5} − {x})/({x5} − {x4})·{I4} + ({x} − {x4})/({x5} − {x4})·{I5}"},
    {Eq::Eq14_39, "", "{label} = {I4} + ({xp} − {x4})·{dIdx}"},
    // Normals and Phong
    {Eq::Eq14_37, "", "{label} = ΣN_k / |ΣN_k| = {sum} / {length}"},
    {Eq::Eq14_43, "", "{label} = {A}·{x} + {B}·{y} + {C}"},
    {Eq::Eq14_45, "", "{label} = {kd}·{Il}·({N}·{L})/|{N}|"},
    {Eq::Eq14_46, "", "{label} = ({a}·{x} + {b}·{y} + {c}) / √({d}·{x}² + {e}·{x}{y} + {f}·{y}² + {g}·{x} + {h}·{y} + {i})"},
    // Fast Phong [Eq 14-48]: the coefficients, then forward differences along the span
    {Eq::Eq14_48, "T", "{T5}·x² + {T4}·xy + {T3}·y² + {T2}·x + {T1}·y + {T0}"},
    {Eq::Eq14_48, "", "{label} = {T5}·{x}² + {T4}·{x}·{y} + {T3}·{y}² + {T2}·{x} + {T1}·{y} + {T0}"},
    // (A triangle with a term per pixel, s = its set-up's spec_scale: the Taylor forms' specular,
    // or the Quadratic form's terminator clamped, n = 1, or highlight raised to n.)
    {Eq::Eq14_48, "", "{label} = {f} + s·max({spec_base}, 0)ⁿ = {f} + s·{spec}"},
    // Along a span: direct mode (the default) evaluates the span's polynomial in the pixel index
    // i; incremental mode keeps the lecture's two additions a pixel, so this pixel's value is f
    // and the next one's f + delta, delta growing by 2T5.
    {Eq::Eq14_48, "", "{label} = {a} + {i}·({b} + {i}·{c})"},
    {Eq::Eq14_48, "", "{label} = {f};  then f += {delta}, Δ += {2T5}"},
    // The illumination model at a vertex or a pixel
    {Eq::Illumination, "", "{label} = k_a·I_a + I_l·(k_d·N·L + k_s·spec) = {ambient} + {diffuse0} + {specular0}"},
    {Eq::Illumination, "", "{label} = {ka}·{Ia} + {Il}·({kd}·{NdotL} + {ks}·{spec})"},
    {Eq::Illumination, "", "{label} = {ambient} + {diffuse} + {specular}"},
    {Eq::DepthTest, "", "z < z-buffer: {z} < {zbuffer}"},
    {Eq::DepthTest, "", "z < z-buffer: {z} < {depth}"},
};

bool LabelMatches(const char* want, const std::string& label) {
    const std::string_view w(want);
    if (w.empty()) return true;
    if (w.back() == '*') return label.compare(0, w.size() - 1, w.substr(0, w.size() - 1)) == 0;
    return label == w;
}

const Operand* FindOp(const Event& e, std::string_view name) { return e.Find(name); }

// Expands `tpl` with names (numbers = false) or values. Returns false if an operand is missing.
bool Expand(const Event& e, const char* tpl, bool numbers, std::string& out) {
    out.clear();
    for (const char* p = tpl; *p;) {
        if (*p != '{') {
            out += *p++;
            continue;
        }
        const char* close = p + 1;
        while (*close && *close != '}') ++close;
        if (!*close) return false;
        std::string_view name(p + 1, size_t(close - p - 1));
        p = close + 1;
        if (name == "label") {
            out += e.label.empty() ? std::string("value") : e.label;
            continue;
        }
        const Operand* o = FindOp(e, name);
        if (!o) return false;
        out += numbers ? FormatValueCompact(o->value) : std::string(name);
    }
    return true;
}

}  // namespace

const char* EqTitle(Eq eq) {
    switch (eq) {
        case Eq::None: return "";
        case Eq::Eq14_37: return "vertex normal: normalized sum of the face normals";
        case Eq::Eq14_38: return "edge intersection: interpolate along the edge in y";
        case Eq::Eq14_39: return "span: interpolate between points 4 and 5 in x";
        case Eq::Eq14_40: return "edge value at y (general form)";
        case Eq::Eq14_41: return "incremental step to the next scanline / pixel";
        case Eq::Eq14_42: return "normal interpolated along an edge";
        case Eq::Eq14_43: return "N = Ax + By + C over the triangle";
        case Eq::Eq14_44: return "A, B, C from the three vertex normals";
        case Eq::Eq14_45: return "diffuse from the interpolated normal";
        case Eq::Eq14_46: return "the rational form of N.L/|N|";
        case Eq::Eq14_47: return "a = L.A/|L| and the other dot products";
        case Eq::Eq14_48: return "fast Phong: second-order Taylor polynomial";
        case Eq::Illumination: return "illumination model";
        case Eq::DepthTest: return "depth test";
        case Eq::FillRule: return "fill rule: pixel centre and top-left rule";
        default: return "";
    }
}

std::string FormatNumber(double v, int digits) {
    if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    if (v == 0.0) return "0";
    char buf[64];
    const double a = std::fabs(v);
    if (a >= 1e-4 && a < 1e7) {
        // Fixed with `digits` significant digits, trailing zeros removed.
        int decimals = digits - 1 - int(std::floor(std::log10(a)));
        decimals = decimals < 0 ? 0 : (decimals > 10 ? 10 : decimals);
        std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
        std::string s = buf;
        if (s.find('.') != std::string::npos) {
            while (!s.empty() && s.back() == '0') s.pop_back();
            if (!s.empty() && s.back() == '.') s.pop_back();
        }
        if (s == "-0") s = "0";
        return s;
    }
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string FormatValue(const Value& value, int digits) {
    if (value.dim != 3) return FormatNumber(value[0], digits);
    std::string out = "(";
    for (int i = 0; i < 3; ++i) {
        if (i) out.append(", ");
        out.append(FormatNumber(value[i], digits));
    }
    out.push_back(')');
    return out;
}

std::string FormatValueCompact(const Value& value, int digits) {
    if (value.dim == 3 && value[0] == value[1] && value[1] == value[2]) return FormatNumber(value[0], digits);
    return FormatValue(value, digits);
}

EquationText FormatEquation(const Event& e) {
    EquationText t;
    const std::string_view name = EqName(e.eq);
    if (e.eq == Eq::None) {
        t.title = EventKindName(e.kind);
    } else {
        if (e.eq >= Eq::Eq14_37 && e.eq <= Eq::Eq14_48) t.title = "Eq ";
        t.title.append(name);
        t.title.append("  ");
        t.title.append(EqTitle(e.eq));
    }
    const std::string label = e.label.empty() ? std::string("value") : e.label;
    t.result = label + " = " + FormatValueCompact(e.result);
    t.value = FormatValueCompact(e.result, 7);
    t.narrative = e.eq == Eq::None && (e.kind == EventKind::PolygonBegin || e.kind == EventKind::PolygonEnd ||
                                       e.kind == EventKind::GuardDecision);
    for (const Template& tpl : kTemplates) {
        if (tpl.eq != e.eq || !LabelMatches(tpl.label, e.label)) continue;
        std::string sym, num;
        if (Expand(e, tpl.text, false, sym) && Expand(e, tpl.text, true, num)) {
            t.symbolic = sym;
            // Drop "label = " from the numeric line: it reads "= (…)·… = result".
            const bool starts_with_label = std::string_view(tpl.text).substr(0, 7) == "{label}";
            const size_t eq_pos = num.find(" = ");
            t.numeric = (starts_with_label && eq_pos != std::string::npos) ? num.substr(eq_pos + 1) : num;
            // Symbolic parts that repeat in the numeric line ("k_a·I_a + ... = ambient + ...")
            // keep only the last "= ..." of the numeric form.
            if (const size_t last = t.numeric.rfind(" = "); starts_with_label && last != std::string::npos &&
                                                           last > 0)
                t.numeric = t.numeric.substr(last + 1);
            t.templated = true;
            return t;
        }
    }
    // Events that evaluate no equation: say what happened.
    if (e.kind == EventKind::PolygonBegin) {
        t.symbolic = "polygon " + std::to_string(e.polygon) + " begins";
        if (const Operand* v = e.Find("vertices")) t.symbolic += ": " + FormatNumber(v->value[0]) + " vertices";
        if (!e.note.empty()) t.symbolic += " (" + e.note + ")";
        t.templated = true;
        return t;
    }
    if (e.kind == EventKind::PolygonEnd) {
        t.symbolic = "polygon " + std::to_string(e.polygon) + " done: " + FormatValue(e.result) + " " + label;
        t.templated = true;
        return t;
    }
    if (e.kind == EventKind::GuardDecision) {
        t.symbolic = "guard: " + (e.note.empty() ? label : std::string(e.note));
        t.templated = true;
        return t;
    }
    // No template: label = f(operands).
    t.symbolic = label;
    t.symbolic.append(" = ");
    t.symbolic.append(e.eq == Eq::None ? EventKindName(e.kind) : name);
    t.symbolic.push_back('(');
    const std::vector<Operand> ops = e.AllOperands();
    for (size_t i = 0; i < ops.size(); ++i) {
        if (i) t.symbolic.append(", ");
        t.symbolic.append(ops[i].name);
    }
    t.symbolic.push_back(')');
    return t;
}

namespace {

using SymbolMap = std::pair<std::string_view, std::string_view>;

// If one of `map`'s symbols starts text[i]: its replacement appended, i moved past it, true.
template <size_t N>
bool ReplaceSymbolAt(const std::string& text, size_t& i, const SymbolMap (&map)[N], std::string& out) {
    for (const auto& [from, to] : map)
        if (text.compare(i, from.size(), from) == 0) {
            out += to;
            i += from.size();
            return true;
        }
    return false;
}

}  // namespace

std::string AsciiFallback(const std::string& text) {
    static const SymbolMap kMap[] = {
        {"−", "-"}, {"·", "*"}, {"Σ", "sum "}, {"√", "sqrt"}, {"²", "^2"}, {"…", "..."},
        {"Δ", "d"}, {"≤", "<="}, {"≥", ">="}, {"×", "x"}, {"→", "->"}, {"°", " deg"}};
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();)
        if (!ReplaceSymbolAt(text, i, kMap, out)) out += text[i++];
    return out;
}

namespace {

bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A word of a sentence (three or more lower-case letters, not max or min), set as text.
bool IsWord(const std::string& id) {
    if (id.size() < 3 || id == "max" || id == "min") return false;
    for (char c : id)
        if (!(c >= 'a' && c <= 'z')) return false;
    return true;
}

// One identifier (letters, digits, '_', starting with a letter; not a word) in LaTeX.
std::string LatexIdentifier(const std::string& id) {
    if (id == "max" || id == "min") return "\\" + id + " ";
    // dIdx, dNdy, dxdy, dzdx: a derivative
    if (id.size() == 4 && id[0] == 'd' && id[2] == 'd') return "\\frac{d" + id.substr(1, 1) + "}{d" + id.substr(3, 1) + "}";
    size_t letters = 0;
    while (letters < id.size() && IsAlpha(id[letters])) ++letters;
    const std::string base = id.substr(0, letters), rest = id.substr(letters);
    std::string head;
    if (base.size() == 1) head = base;
    else if (base.size() == 2 && std::string("xyzIkNP").find(base[0]) != std::string::npos &&
             base[1] >= 'a' && base[1] <= 'z' && !(base == "xy" || base == "yx"))
        head = base.substr(0, 1) + "_{" + base.substr(1) + "}";  // xp, Ip, k_a's ka, Il
    else head = "\\mathrm{" + base + "}";
    if (rest.empty()) return head;
    if (rest[0] == '_') {  // I_prev, k_r, N_unit
        const std::string sub = rest.substr(1);
        return head + "_{" + (sub.size() > 1 ? "\\mathrm{" + sub + "}" : sub) + "}";
    }
    return head + "_{" + rest + "}";  // I4, T5, diffuse0
}

}  // namespace

std::string ToLatex(const std::string& line) {
    static const SymbolMap kSymbols[] = {
        {"−", "-"}, {"·", " \\cdot "}, {"Σ", "\\sum "}, {"²", "^{2}"}, {"ⁿ", "^{n}"}, {"…", "\\dots "},
        {"Δ", "\\Delta "}, {"≤", "\\le "}, {"≥", "\\ge "}, {"×", "\\times "}, {"→", "\\to "},
        {"°", "^{\\circ}"}, {"{", "\\{"}, {"}", "\\}"}, {"%", "\\%"}, {"#", "\\#"}, {"&", "\\&"}};
    std::string out;
    std::vector<int> sqrt_depth;  // parenthesis depths at which a √( was opened
    int depth = 0;
    for (size_t i = 0; i < line.size();) {
        if (line.compare(i, 8, "z-buffer") == 0) {  // (the one hyphenated word the templates use)
            out += "\\text{z-buffer}";
            i += 8;
            continue;
        }
        if (line.compare(i, std::string_view("√(").size(), "√(") == 0) {
            out += "\\sqrt{";
            i += std::string_view("√(").size();
            sqrt_depth.push_back(++depth);
            continue;
        }
        const char c = line[i];
        if (IsAlpha(c)) {
            size_t j = i;
            while (j < line.size() && (IsAlpha(line[j]) || IsDigit(line[j]) || line[j] == '_')) ++j;
            const std::string id = line.substr(i, j - i);
            if (IsWord(id)) {  // the space after a word stays a space (in the \\text)
                const bool space = j < line.size() && line[j] == ' ';
                out += "\\text{" + id + (space ? " " : "") + "}";
                j += space ? 1 : 0;
            } else {
                out += LatexIdentifier(id);
            }
            i = j;
            continue;
        }
        if (IsDigit(c)) {  // a number, or an operand named like 2T5
            size_t j = i;
            while (j < line.size() && (IsDigit(line[j]) || line[j] == '.' || line[j] == 'e' ||
                                       ((line[j] == '-' || line[j] == '+') && line[j - 1] == 'e')))
                ++j;
            out += line.substr(i, j - i);
            i = j;
            continue;
        }
        if (c == '(') ++depth;
        if (c == ')') {
            if (!sqrt_depth.empty() && sqrt_depth.back() == depth) {
                out += '}';
                sqrt_depth.pop_back();
                --depth;
                ++i;
                continue;
            }
            --depth;
        }
        if (ReplaceSymbolAt(line, i, kSymbols, out)) continue;
        out += c;
        ++i;
    }
    return out;
}

std::string FormatWeight(const Color& k) {
    if (k.r == k.g && k.g == k.b) return FormatValueCompact(Value(double(k.r)), 4);
    return FormatValueCompact(Value(k), 4);
}

EquationText FormatWhitted(const RayTree& tree) { return FormatWhitted(tree, SplitAtPrimaryHit(tree)); }

EquationText FormatWhitted(const RayTree& tree, const WhittedSplit& w) {
    EquationText t;
    t.title = "Ray tracing: the pixel (" + std::to_string(tree.x) + ", " + std::to_string(tree.y) + ") from its ray tree";
    t.symbolic = "I = I_local + k_r·I_r + k_t·I_t";
    t.numeric = "= " + FormatValueCompact(Value(w.local), 5) + " + " + FormatWeight(w.k_r) + "·" +
                FormatValueCompact(Value(w.I_r), 5) + " + " + FormatWeight(w.k_t) + "·" +
                FormatValueCompact(Value(w.I_t), 5);
    t.value = FormatValueCompact(Value(w.Sum()), 7);
    t.result = "I = " + t.value;
    t.templated = w.primaries == 1;
    return t;
}

std::string ClipboardText(const EquationText& t, bool with_result, bool latex) {
    std::vector<std::string> lines{t.symbolic};
    if (!t.numeric.empty()) lines.push_back(t.numeric);
    if (with_result && !t.narrative) lines.push_back("= " + t.value);
    std::string out;
    if (latex) {
        out = "% " + t.title + "\n";
        for (const std::string& l : lines) out += "\\[ " + ToLatex(l) + " \\]\n";
    } else {
        out = t.title + "\n";
        for (size_t k = 0; k < lines.size(); ++k) out += (k ? "  " : "") + lines[k] + "\n";
    }
    return out;
}


}  // namespace shadelab::app
