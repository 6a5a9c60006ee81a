// An evaluator for equations printed with their numbers ("= (300.5 − 73.65)/(416.9 −
// 73.65)·0.1779 + … = 0.3696"), for the tests that check that what the viewer and the lesson
// figures print adds up: numbers, RGB triples "(r, g, b)", + − · × / ( ) and ², per channel, in
// interval arithmetic. Each printed number stands for every value within half a unit of its last
// printed digit (whatever precision the printer chose, and trailing zeros trimmed or not). Text
// after a semicolon ("I = f;  then f += delta") is not part of the equation. A line with anything
// else in it (words, √, Σ, max) is not evaluated (nullopt).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace shadelab::testing {

struct Span3 {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    bool Contains(int k, double v, double slack) const { return v >= lo[k] - slack && v <= hi[k] + slack; }
    bool Meets(const Span3& o, int k) const { return lo[k] <= o.hi[k] && o.lo[k] <= hi[k]; }
};

class NumericLine {
public:
    explicit NumericLine(std::string s) {
        auto replace_all = [&s](const std::string& from, const std::string& to) {
            for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
        };
        replace_all("−", "-");
        replace_all("·", "*");
        replace_all("×", "*");
        replace_all("²", "^");
        text_ = s.substr(0, s.find(';'));
    }
    // The whole line ("= expr" or "expr").
    std::optional<Span3> Evaluate() const { return EvaluateRange(0, text_.size(), true); }
    // "[= ] expr = result": both sides, split at the last " = " (nullopt if either is not plain);
    // after the result, a comment set off by two spaces is allowed ("= 0.3655   (one addition
    // per scan line)").
    std::optional<std::pair<Span3, Span3>> Sides() const {
        const size_t eq = text_.rfind(" = ");
        if (eq == std::string::npos || eq == 0) return std::nullopt;
        const size_t comment = text_.find("  ", eq + 3);
        const std::optional<Span3> left = EvaluateRange(0, eq, true),
                                   right = EvaluateRange(eq + 3, comment == std::string::npos ? text_.size() : comment, false);
        if (!left || !right) return std::nullopt;
        return std::make_pair(*left, *right);
    }

private:
    std::optional<Span3> EvaluateRange(size_t begin, size_t end, bool leading_equals) const {
        Parser p{text_.substr(begin, end - begin)};
        p.Skip();
        if (leading_equals && p.pos < p.s.size() && p.s[p.pos] == '=') ++p.pos;
        std::optional<Span3> r = p.Expr();
        p.Skip();
        if (!r || p.pos != p.s.size()) return std::nullopt;
        return r;
    }
    struct Parser {
        std::string s;
        size_t pos = 0;
        void Skip() {
            while (pos < s.size() && s[pos] == ' ') ++pos;
        }
        bool Eat(char c) {
            Skip();
            if (pos < s.size() && s[pos] == c) {
                ++pos;
                return true;
            }
            return false;
        }
        template <class F>
        static Span3 Map(const Span3& a, const Span3& b, F f) {
            Span3 r;
            for (int k = 0; k < 3; ++k) f(a.lo[k], a.hi[k], b.lo[k], b.hi[k], r.lo[k], r.hi[k]);
            return r;
        }
        static void Add(double a, double b, double c, double d, double& lo, double& hi) { lo = a + c, hi = b + d; }
        static void Sub(double a, double b, double c, double d, double& lo, double& hi) { lo = a - d, hi = b - c; }
        static void Mul(double a, double b, double c, double d, double& lo, double& hi) {
            lo = std::min({a * c, a * d, b * c, b * d});
            hi = std::max({a * c, a * d, b * c, b * d});
        }
        static void Div(double a, double b, double c, double d, double& lo, double& hi) {
            if (c <= 0.0 && d >= 0.0) {  // a divisor that may be zero: no bound
                lo = -INFINITY, hi = INFINITY;
                return;
            }
            Mul(a, b, 1.0 / d, 1.0 / c, lo, hi);
        }
        // operand (op operand)* for two operators of one precedence, left to right.
        template <class Operand, class OpA, class OpB>
        std::optional<Span3> Chain(Operand operand, char a, OpA fa, char b, OpB fb) {
            std::optional<Span3> left = (this->*operand)();
            while (left) {
                const bool first = Eat(a);
                if (!first && !Eat(b)) break;
                const std::optional<Span3> right = (this->*operand)();
                if (!right) return std::nullopt;
                left = first ? Map(*left, *right, fa) : Map(*left, *right, fb);
            }
            return left;
        }
        std::optional<Span3> Expr() { return Chain(&Parser::Term, '+', Add, '-', Sub); }
        std::optional<Span3> Term() { return Chain(&Parser::Power, '*', Mul, '/', Div); }
        std::optional<Span3> Power() {
            std::optional<Span3> a = Unary();
            if (a && Eat('^')) {
                Span3 sq = Map(*a, *a, Mul);
                for (int k = 0; k < 3; ++k)
                    if (a->lo[k] <= 0.0 && a->hi[k] >= 0.0) sq.lo[k] = 0.0;  // x^2 >= 0
                a = sq;
            }
            return a;
        }
        std::optional<Span3> Unary() {
            if (Eat('-')) {
                std::optional<Span3> a = Unary();
                if (a)
                    for (int k = 0; k < 3; ++k) {
                        const double lo = a->lo[k];
                        a->lo[k] = -a->hi[k];
                        a->hi[k] = -lo;
                    }
                return a;
            }
            return Primary();
        }
        std::optional<Span3> Primary() {
            Skip();
            if (Eat('(')) {
                std::optional<Span3> a = Expr();
                if (!a) return std::nullopt;
                if (Eat(',')) {  // a triple: its channels are the first channel of each part
                    std::optional<Span3> g = Expr();
                    if (!g || !Eat(',')) return std::nullopt;
                    std::optional<Span3> b = Expr();
                    if (!b) return std::nullopt;
                    Span3 t = *a;
                    t.lo[1] = g->lo[0], t.hi[1] = g->hi[0];
                    t.lo[2] = b->lo[0], t.hi[2] = b->hi[0];
                    a = t;
                }
                if (!Eat(')')) return std::nullopt;
                return a;
            }
            const char* begin = s.c_str() + pos;
            if (!(*begin >= '0' && *begin <= '9') && *begin != '.') return std::nullopt;  // (no "inf", "nan")
            char* end = nullptr;
            const double x = std::strtod(begin, &end);
            if (end == begin || !std::isfinite(x)) return std::nullopt;
            // Half a unit of the last digit printed: the position of the last mantissa digit,
            // shifted by the exponent.
            const std::string token(begin, size_t(end - begin));
            const size_t e = token.find_first_of("eE");
            const std::string mantissa = token.substr(0, e);
            const int exponent = e == std::string::npos ? 0 : std::atoi(token.c_str() + e + 1);
            const size_t dot = mantissa.find('.');
            const int decimals = dot == std::string::npos ? 0 : int(mantissa.size() - dot - 1);
            const double half = 0.5 * std::pow(10.0, double(exponent - decimals));
            pos += size_t(end - begin);
            Span3 r;
            for (int k = 0; k < 3; ++k) r.lo[k] = x - half, r.hi[k] = x + half;
            return r;
        }
    };
    std::string text_;
};

}  // namespace shadelab::testing
