// brume/conformance/bounded.hpp - a scalar type that carries the error a conforming GPU may make.
//
// `bounded` is a third instantiation of brume's kernel templates (next to float/double and the
// code generator's symbolic Float). It holds
//     v  the value of the operation graph in real arithmetic (evaluated in double), and
//     e  a bound on |x − v| for every float32 result x that an implementation obeying the
//        Vulkan / GLSL ES 3.00 precision rules (tolerances.hpp) may produce for the same graph
//        on the same inputs.
// Each operation propagates the operands' bounds exactly (interval endpoints for the monotone
// functions, |a|·eb + |b|·ea + ea·eb for a product, ...) and adds the allowance of its rule,
// taken at the largest magnitude the result can have. Nothing here is first-order: the bound
// is a rigorous consequence of the rules, given the kernel's order of operations.
//
// Discrete decisions. A comparison whose operands' intervals overlap may go either way on a
// GPU. For a value selection (select, min, max, step) the bound simply covers both outcomes;
// so does a branch (if_stmt runs both and merges), and a loop whose exit flag is open: the run
// goes on to the end from there and merges the state it stops with into the state it reaches
// (a join, as in interval abstract interpretation), so an early exit within rounding is covered,
// not guessed. floor() and int() that can land on two integers are the remaining structural
// decisions: by default floor's bound covers both integers and a table read at an open index
// marks the run ambiguous (diagnostics()), and the conformance check does not judge that input.
// explore_paths() instead evaluates every outcome — each a run on which that floor() or int()
// gives one exact integer — and merges the results: sound, because a GPU's evaluation follows
// one of those runs.
//
// v follows the kernel's float32 formulation exactly, in real arithmetic: constants and table
// entries are the floats the shader holds, and scalar_traits<bounded>::mantissa_bits is 24, so
// kernels pick the series lengths and FLT_MIN thresholds the shaders run.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <brume/math.hpp>

#include "tolerances.hpp"

namespace brume::conformance {

/// What happened during one kernel evaluation on `bounded` (reset before each input).
struct bound_diagnostics {
    int ambiguous = 0;        ///< structural decisions the rules leave open
    std::string ambiguity;    ///< the first of them, for the report
    int trig_outside_pi = 0;  ///< sin/cos arguments outside [−π, π] (see precision_rules)
    std::string unbounded;    ///< the operations that gave up, "; "-separated (may include
                              ///< a branch a select discarded)
    void reset() { *this = bound_diagnostics{}; }
    void flag(const char* what) {
        if (ambiguous++ == 0) ambiguity = what;
    }
    void gave_up(const char* what) {
        if (unbounded.find(what) == std::string::npos)
            unbounded += (unbounded.empty() ? "" : "; ") + std::string(what);
    }
};

inline bound_diagnostics& diagnostics() {
    static thread_local bound_diagnostics d;
    return d;
}

/// The outcomes explore_paths() prescribes to the open integer decisions of one run: the k-th
/// decision takes outcome choices[k] of counts[k] (0, the nominal one, beyond the script).
struct path_script {
    bool active = false;
    std::vector<int> choices, counts;
    std::size_t cursor = 0;
    /// Decisions beyond this many in one run are not explored: their bound covers every
    /// outcome instead (floor's default), so a run stays sound and the runs stay few.
    std::size_t max_decisions = 6;
    std::vector<std::string> decided;  ///< this run's open decisions, for a report
    /// The outcome of the next open decision with `outcomes` possible results.
    int choose(int outcomes, const char* what) {
        if (cursor == choices.size()) {
            choices.push_back(0);
            counts.push_back(outcomes);
        }
        decided.emplace_back(what);
        return choices[cursor++];
    }
};

inline path_script& exploring() {
    static thread_local path_script p;
    return p;
}

namespace detail {

using R = precision_rules;
inline constexpr double inf = std::numeric_limits<double>::infinity();

/// Spacing of float32 at magnitude m (the binade's ulp, the larger one at a power of two),
/// 2^-149 below FLT_MIN.
inline double ulp32(double m) {
    m = std::fabs(m);
    if (!(m >= R::flush_threshold)) return std::ldexp(1.0, -149);
    if (m > R::float_max) return std::ldexp(1.0, 104);
    int k = 0;
    std::frexp(m, &k);  // m = f·2^k, f in [0.5, 1)
    return std::ldexp(1.0, k - 24);
}

inline bool is_float(double v) { return static_cast<double>(static_cast<float>(v)) == v; }

}  // namespace detail

using detail::ulp32;

class bounded_bool;
class bounded_int;
class bounded_uint;

class bounded {
public:
    double v = 0;  ///< value of the operation graph in real arithmetic
    double e = 0;  ///< bound on the error of a conforming float32 evaluation
    /// Every value a conforming implementation can produce here is >= 0 (IEEE 754's sign rules:
    /// sums, products and quotients of non-negative values, exp, sqrt, abs; a flush gives +0).
    bool nonneg = false;

    bounded() = default;
    /// A literal F(c): the shader holds float(c) exactly (the code generator rounds once, as
    /// the native F(c) does), so v is float(c) and the constant carries no error of its own;
    /// its difference from c is part of the method term (tolerances.hpp). A subnormal constant
    /// may be flushed by the instruction that reads it.
    template <class T>
    requires(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) explicit bounded(T c)
        : v(static_cast<double>(static_cast<float>(c))), nonneg(!(v < 0)) {
        if (std::fabs(v) < detail::R::flush_threshold) e = std::fabs(v);  // may read as 0
        if (!std::isfinite(v)) e = detail::inf;
    }
    explicit bounded(const bounded_int& i);
    explicit bounded(const bounded_uint& u);

    static bounded make(double value, double error, bool non_negative = false) {
        bounded b;
        b.v = value;
        b.e = error;
        b.nonneg = non_negative || (value - error >= 0);
        return b;
    }
    /// A float input of the kernel: exact, except that a subnormal may be flushed to 0.
    static bounded input(float x) {
        bounded b;
        b.v = x;
        b.nonneg = !(x < 0);
        b.e = std::fabs(x) < std::numeric_limits<float>::min() ? std::fabs(x) : 0.0;
        return b;
    }
    static bounded unbounded(double value, const char* why);
    bool finite_bound() const { return std::isfinite(e) && std::isfinite(v); }
    /// The smallest value a conforming implementation can produce.
    double lower() const { return nonneg ? std::max(v - e, 0.0) : v - e; }
    double upper() const { return v + e; }

    bounded& operator+=(const bounded& b);
    bounded& operator-=(const bounded& b);
    bounded& operator*=(const bounded& b);
    bounded& operator/=(const bounded& b);
};

inline bounded bounded::unbounded(double value, const char* why) {
    diagnostics().gave_up(why);
    return make(value, std::numeric_limits<double>::infinity());
}

/// A GPU bool whose value may be open: `certain` is false when the comparison that made it
/// could go either way within the operands' bounds.
class bounded_bool {
public:
    bool v = false;
    bool certain = true;
    bounded_bool() = default;
    explicit bounded_bool(bool b) : v(b) {}
    static bounded_bool make(bool value, bool is_certain) {
        bounded_bool r(value);
        r.certain = is_certain;
        return r;
    }
};

/// A GPU int (exact, wrapping). `lo`..`hi` is the range of values a conforming GPU may hold
/// (one value unless it came from an int() of an open float); `v` is the nominal one.
class bounded_int {
public:
    std::int32_t v = 0;
    std::int64_t lo = 0, hi = 0;
    bounded_int() = default;
    explicit bounded_int(int i) : v(i), lo(i), hi(i) {}
    explicit bounded_int(const bounded& x);  // GLSL int(x): truncation toward zero
    explicit bounded_int(const bounded_uint& u);
    bool certain() const { return lo == hi; }
    static bounded_int range(std::int32_t value, std::int64_t low, std::int64_t high);
    static bounded_int open(std::int32_t value) { return range(value, INT32_MIN, INT32_MAX); }
    bounded_int& operator++();
};

/// A GPU uint (exact, modulo 2^32); `certain` is false when it derives from an open value.
class bounded_uint {
public:
    std::uint32_t v = 0;
    bool certain = true;
    bounded_uint() = default;
    explicit bounded_uint(std::uint32_t u) : v(u) {}
    explicit bounded_uint(const bounded_int& i)
        : v(static_cast<std::uint32_t>(i.v)), certain(i.certain()) {}
    explicit bounded_uint(const bounded& x);
    static bounded_uint make(std::uint32_t value, bool is_certain) {
        bounded_uint r(value);
        r.certain = is_certain;
        return r;
    }
};

// ---- The rules applied (tolerances.hpp) ---------------------------------------------------

namespace detail {

/// Completes an operation: value v, propagated operand error ep, rule allowance `allow`
/// (already taken at the largest possible magnitude). Adds the flush allowance where the result
/// may be subnormal and gives up (unbounded) where it may overflow.
inline bounded finish(double v, double ep, double allow, bool nonneg, const char* op) {
    if (std::isnan(v) || std::isnan(ep) || std::isnan(allow)) {
        bounded r = bounded::unbounded(v, op);
        r.nonneg = nonneg;
        return r;
    }
    const double hi = std::fabs(v) + ep;
    if (!(hi <= R::float_max)) {
        bounded r = bounded::unbounded(v, (std::string(op) + " that may overflow").c_str());
        r.nonneg = nonneg;
        return r;
    }
    double e = ep + allow;
    // A result that may be subnormal may be flushed to 0: it moves by less than FLT_MIN, and by
    // no more than its own magnitude.
    if (hi > 0 && std::fabs(v) - ep < R::flush_threshold) e += std::min(R::flush_threshold, hi);
    return bounded::make(v, e, nonneg);
}

/// Allowance of a correctly rounded operation whose exact result is v ± ep; none when the
/// operands are exact and the result v (computed exactly) is a float.
inline double rounded_allowance(double v, double ep, bool exact_result) {
    if (ep == 0 && exact_result && is_float(v)) return 0;
    return R::correctly_rounded_ulp * ulp32(std::fabs(v) + ep);
}

/// |a|·b with 0·inf = 0 (an exact operand contributes nothing).
inline double times(double a, double b) { return (a == 0 || b == 0) ? 0.0 : std::fabs(a) * b; }

/// Whether a + b was computed exactly in double (TwoSum error is zero).
inline bool sum_exact(double a, double b, double s) {
    const double bb = s - a;
    const double err = (a - (s - bb)) + (b - bb);
    return err == 0;
}

/// The conversion of an exact integer to float: correctly rounded.
inline bounded from_integer(double i) {
    const double allow = is_float(i) ? 0.0 : R::correctly_rounded_ulp * ulp32(i);
    return bounded::make(i, allow, i >= 0);
}

}  // namespace detail

/// Rounding allowance of converting any int of i's range to float.
inline double R_ulp_of_range(const bounded_int& i) {
    const double m =
        std::max(std::fabs(static_cast<double>(i.lo)), std::fabs(static_cast<double>(i.hi)));
    return m > 16777216.0 ? detail::ulp32(m) : 0.0;
}
/// float(i): correctly rounded; an open int contributes its whole range to the error.
inline bounded::bounded(const bounded_int& i) : bounded(detail::from_integer(i.v)) {
    const double spread =
        std::max(static_cast<double>(i.hi) - i.v, i.v - static_cast<double>(i.lo));
    if (spread > 0) e += spread + R_ulp_of_range(i);
    nonneg = i.lo >= 0;
}
inline bounded::bounded(const bounded_uint& u) : bounded(detail::from_integer(u.v)) {
    if (!u.certain) e = detail::inf;  // an open uint (a hash of an open int) can be anything
}

inline bounded operator-(const bounded& a) {
    return bounded::make(-a.v, a.e, a.v == 0 && a.e == 0);
}
inline bounded operator+(const bounded& a) { return a; }

inline bounded operator+(const bounded& a, const bounded& b) {
    const double v = a.v + b.v, ep = a.e + b.e;
    return detail::finish(v, ep, detail::rounded_allowance(v, ep, detail::sum_exact(a.v, b.v, v)),
                          a.nonneg && b.nonneg, "a sum");
}
inline bounded operator-(const bounded& a, const bounded& b) { return a + (-b); }
inline bounded operator*(const bounded& a, const bounded& b) {
    const double v = a.v * b.v;
    const double ep = detail::times(a.v, b.e) + detail::times(b.v, a.e) + detail::times(a.e, b.e);
    // A product of two floats is exact in double (24 + 24 < 53 bits).
    return detail::finish(v, ep, detail::rounded_allowance(v, ep, true), a.nonneg && b.nonneg,
                          "a product");
}
inline bounded operator/(const bounded& a, const bounded& b) {
    using detail::R;
    const double lo = std::fabs(b.v) - b.e, hi = std::fabs(b.v) + b.e;
    // "2.5 ULP for |y| in the range [2^-126, 2^126]": outside it, no bound.
    if (!(lo >= R::division_min_divisor) || !(hi <= R::division_max_divisor))
        return bounded::unbounded(a.v / b.v, "a division by |y| outside [2^-126, 2^126]");
    const double q = a.v / b.v;
    const double ep = (a.e + std::fabs(q) * b.e) / lo;
    return detail::finish(q, ep, R::division_ulp * ulp32(std::fabs(q) + ep), a.nonneg && b.nonneg,
                          "a quotient");
}
inline bounded& bounded::operator+=(const bounded& b) { return *this = *this + b; }
inline bounded& bounded::operator-=(const bounded& b) { return *this = *this - b; }
inline bounded& bounded::operator*=(const bounded& b) { return *this = *this * b; }
inline bounded& bounded::operator/=(const bounded& b) { return *this = *this / b; }

// Comparisons: "correct result" on the float values, which lie anywhere in v ± e.
inline bounded_bool operator<(const bounded& a, const bounded& b) {
    const bool value = a.v < b.v;
    const bool certain = (a.e == 0 && b.e == 0) || a.upper() < b.lower() || a.lower() >= b.upper();
    return bounded_bool::make(value, certain);
}
inline bounded_bool operator>(const bounded& a, const bounded& b) { return b < a; }
inline bounded_bool operator<=(const bounded& a, const bounded& b) {
    const bool value = a.v <= b.v;
    const bool certain = (a.e == 0 && b.e == 0) || a.upper() <= b.lower() || a.lower() > b.upper();
    return bounded_bool::make(value, certain);
}
inline bounded_bool operator>=(const bounded& a, const bounded& b) { return b <= a; }
inline bounded_bool operator==(const bounded& a, const bounded& b) {
    const bool value = a.v == b.v;
    const bool certain = (a.e == 0 && b.e == 0) || a.upper() < b.lower() || b.upper() < a.lower();
    return bounded_bool::make(value, certain);
}
inline bounded_bool operator!=(const bounded& a, const bounded& b) {
    bounded_bool r = a == b;
    r.v = !r.v;
    return r;
}

inline bounded_bool operator!(const bounded_bool& a) { return bounded_bool::make(!a.v, a.certain); }
inline bounded_bool operator&&(const bounded_bool& a, const bounded_bool& b) {
    const bool certain = (a.certain && b.certain) || (a.certain && !a.v) || (b.certain && !b.v);
    return bounded_bool::make(a.v && b.v, certain);
}
inline bounded_bool operator||(const bounded_bool& a, const bounded_bool& b) {
    const bool certain = (a.certain && b.certain) || (a.certain && a.v) || (b.certain && b.v);
    return bounded_bool::make(a.v || b.v, certain);
}
inline bounded_bool operator==(const bounded_bool& a, const bounded_bool& b) {
    return bounded_bool::make(a.v == b.v, a.certain && b.certain);
}
inline bounded_bool operator!=(const bounded_bool& a, const bounded_bool& b) {
    return bounded_bool::make(a.v != b.v, a.certain && b.certain);
}

/// `c ? a : b`. With an open condition the GPU may return either side: the bound covers both.
inline bounded select(const bounded_bool& c, const bounded& a, const bounded& b) {
    const bounded& chosen = c.v ? a : b;
    if (c.certain) return chosen;
    const bounded& other = c.v ? b : a;
    const double e = std::max(chosen.e, std::fabs(a.v - b.v) + other.e);
    return bounded::make(chosen.v, std::isnan(e) ? detail::inf : e, a.nonneg && b.nonneg);
}
inline bounded_bool select(const bounded_bool& c, const bounded_bool& a, const bounded_bool& b) {
    const bounded_bool& chosen = c.v ? a : b;
    const bool certain = chosen.certain && (c.certain || (a.v == b.v && a.certain && b.certain));
    return bounded_bool::make(chosen.v, certain);
}

// ---- Built-ins (math.hpp's set) -----------------------------------------------------------

inline bounded abs(const bounded& x) { return bounded::make(std::fabs(x.v), x.e, true); }
/// min, max, clamp: exact selections, so the result lies in the interval the operands'
/// intervals give ([min(lo), min(hi)], [max(lo), max(hi)]): a clamp of a value far beyond its
/// limit is the limit exactly, without the value's error.
namespace detail {
inline bounded from_interval(double v, double lo, double hi, bool nonneg) {
    const double e = std::max(v - lo, hi - v);
    return bounded::make(v, std::isnan(e) ? inf : e, nonneg);
}
}  // namespace detail
inline bounded min(const bounded& x, const bounded& y) {
    return detail::from_interval(brume::min(x.v, y.v), std::min(x.lower(), y.lower()),
                                 std::min(x.upper(), y.upper()), x.nonneg && y.nonneg);
}
inline bounded max(const bounded& x, const bounded& y) {
    return detail::from_interval(brume::max(x.v, y.v), std::max(x.lower(), y.lower()),
                                 std::max(x.upper(), y.upper()), x.nonneg || y.nonneg);
}
inline bounded clamp(const bounded& x, const bounded& lo, const bounded& hi) {
    return min(max(x, lo), hi);
}
/// mix: "inherited from x·(1 − a) + y·a".
inline bounded mix(const bounded& x, const bounded& y, const bounded& a) {
    return x * (bounded(1) - a) + y * a;
}
inline bounded step(const bounded& edge, const bounded& x) {
    return select(x < edge, bounded(0), bounded(1));
}

namespace detail {
/// The integer an open decision among lo..hi (nominal n) takes on this run: n, or under
/// explore_paths one of the others. Ranges of more than 4 integers stay open.
inline bool decide_integer(double lo, double hi, double n, double& chosen, const char* what) {
    path_script& p = exploring();
    if (!p.active || p.cursor >= p.max_decisions || !(hi - lo <= 3)) return false;
    const int k = p.choose(static_cast<int>(hi - lo) + 1, what);
    chosen = k == 0 ? n : lo + (lo + (k - 1) >= n ? k : k - 1);
    return true;
}
}  // namespace detail

inline bounded floor(const bounded& x) {
    const double lo = std::floor(x.lower()), hi = std::floor(x.upper());
    if (!x.finite_bound())
        return bounded::unbounded(std::floor(x.v), "floor of an unbounded value");
    // An argument within rounding of an integer may land on either side: under explore_paths
    // this run takes one of them exactly; otherwise the result's bound covers both (int() of
    // it then carries the range; a table read at it is ambiguous).
    double chosen = 0;
    if (lo != hi && detail::decide_integer(lo, hi, std::floor(x.v), chosen, "floor"))
        return bounded::make(chosen, 0, chosen >= 0);
    return bounded::make(std::floor(x.v), hi - lo, x.nonneg);
}
inline bounded ceil(const bounded& x) { return -floor(-x); }
inline bounded fract(const bounded& x) { return x - floor(x); }

/// exp, exp2: "3 + 2·|x| ULP" of the exact result at the float argument.
inline bounded exp(const bounded& x) {
    using detail::R;
    const double v = std::exp(x.v);
    // exp is convex: the upper endpoint is farther. v·expm1(e) is exact-ish for small e; where
    // v underflows, the endpoint itself.
    const double ep = v > 0 ? v * std::expm1(x.e) : std::exp(x.v + x.e);
    const double arg = std::fabs(x.v) + x.e;
    const double hi = v + ep;
    return detail::finish(v, ep, (R::exp_ulp_base + R::exp_ulp_per_unit * arg) * ulp32(hi), true,
                          "exp");
}
inline bounded exp2(const bounded& x) {
    using detail::R;
    const double v = std::exp2(x.v);
    const double ep = v > 0 ? v * std::expm1(x.e * 0.6931471805599453) : std::exp2(x.v + x.e);
    const double arg = std::fabs(x.v) + x.e;
    return detail::finish(v, ep, (R::exp_ulp_base + R::exp_ulp_per_unit * arg) * ulp32(v + ep),
                          true, "exp2");
}

namespace detail {
/// log/log2 rule at argument interval [lo, hi] and result magnitude m.
inline double log_allowance(double lo, double hi, double m) {
    const bool touches_unit = hi >= 0.5 && lo <= 2.0;
    const bool leaves_unit = lo < 0.5 || hi > 2.0;
    double a = 0;
    if (touches_unit) a = R::log_abs_in_unit_range;
    if (leaves_unit) a = std::max(a, R::log_ulp * ulp32(m));
    return a;
}
}  // namespace detail

inline bounded log(const bounded& x) {
    const double lo = x.v - x.e, hi = x.v + x.e;
    if (!(lo > 0)) return bounded::unbounded(std::log(x.v), "log of a value that may be <= 0");
    const double v = std::log(x.v);
    const double ep = std::log(x.v / lo);  // concave: the lower endpoint is farther
    return detail::finish(v, ep, detail::log_allowance(lo, hi, std::fabs(v) + ep), false, "log");
}
inline bounded log2(const bounded& x) {
    const double lo = x.v - x.e, hi = x.v + x.e;
    if (!(lo > 0)) return bounded::unbounded(std::log2(x.v), "log2 of a value that may be <= 0");
    const double v = std::log2(x.v);
    const double ep = std::log2(x.v / lo);
    return detail::finish(v, ep, detail::log_allowance(lo, hi, std::fabs(v) + ep), false, "log2");
}
/// pow: "inherited from exp2(y · log2(x))".
inline bounded pow(const bounded& x, const bounded& y) { return exp2(y * log2(x)); }

/// inversesqrt: 2 ULP.
inline bounded inversesqrt(const bounded& x) {
    using detail::R;
    const double lo = x.v - x.e;
    if (!(lo > 0))
        return bounded::unbounded(1 / std::sqrt(x.v), "inversesqrt of a value that may be <= 0");
    const double v = 1 / std::sqrt(x.v);
    const double ep = 1 / std::sqrt(lo) - v;  // decreasing: the lower endpoint is farther
    return detail::finish(v, ep, R::inversesqrt_ulp * ulp32(v + ep), true, "inversesqrt");
}
/// sqrt: "inherited from 1.0 / inversesqrt()". An exact 0 gives exactly 0 (IEEE sqrt(±0) and
/// 1/inversesqrt(0) = 1/inf agree); an argument interval reaching 0 gives [0, sqrt(hi)·(1+δ)].
inline bounded sqrt(const bounded& x) {
    using detail::R;
    if (x.v == 0 && x.e == 0) return bounded::make(0, 0, true);
    const double lo = x.lower(), hi = x.upper();
    if (!(hi >= 0)) return bounded::unbounded(std::sqrt(x.v), "sqrt of a negative value");
    if (lo > 0) {
        bounded r = bounded(1) / inversesqrt(x);
        r.nonneg = true;
        return r;
    }
    // Reaches 0: whatever the GPU returns is in [0, sqrt(hi)·(1 + 4.5 ulp relative + ...)].
    const double v = std::sqrt(std::max(x.v, 0.0));
    const double top = std::sqrt(hi) * (1 + (R::inversesqrt_ulp + R::division_ulp + 1) * 0x1p-23);
    return detail::finish(v, std::max(v, top - v), 0, true, "sqrt");
}

/// sin, cos: 2^-11 absolute (see precision_rules: an assumption outside [−π, π]).
inline bounded sin(const bounded& x) {
    if (std::fabs(x.v) + x.e > 3.141592653589793) ++diagnostics().trig_outside_pi;
    return bounded::make(std::sin(x.v), std::min(x.e, 2.0) + detail::R::sin_cos_abs);
}
inline bounded cos(const bounded& x) {
    if (std::fabs(x.v) + x.e > 3.141592653589793) ++diagnostics().trig_outside_pi;
    return bounded::make(std::cos(x.v), std::min(x.e, 2.0) + detail::R::sin_cos_abs);
}

// ---- The compensated sum (march.hpp's detail::compensated_add) ------------------------------

/// The double-word running sum (sum, err) += x as a whole. Bounding its ten operations one by
/// one loses the cancellation that makes it work (err's bound would grow by sum's each step,
/// geometrically). With each operation within 1 ulp of its exact result (d_k) and
/// S = sum + err the value the pair holds, the operations give
///     S' = S + x − d3 + d4 + d5 + d6 + d7 − d9 + d10,   err' = −d8 − d9 + d10,
/// where d3 (total − x_part, a value of sum's size) and d8 (the new sum) are at most
/// ulp(2M), M bounding |sum|, |x| and |err|, and the others are roundings of values no larger
/// than |err| + 8·ulp(2M); each of the ten results may also be flushed (FLT_MIN). In real
/// arithmetic err stays 0 and the sum is exact, so v' = v_sum + v_x + v_err.
/// x exactly 0 with err exactly 0 changes nothing (every operation's result is exact).
inline void compensated_add_rule(bounded& sum, bounded& err, const bounded& x) {
    using detail::R;
    if (x.v == 0 && x.e == 0 && err.v == 0 && err.e == 0) return;
    const double m = std::fabs(sum.v) + sum.e + std::fabs(x.v) + x.e + std::fabs(err.v) + err.e;
    if (!(2 * m <= R::float_max) || !std::isfinite(m)) {
        sum = bounded::unbounded(sum.v + x.v + err.v, "a compensated sum that may overflow");
        err = bounded::unbounded(0, "a compensated sum that may overflow");
        return;
    }
    const double big = ulp32(2 * m);
    const double small = ulp32(std::fabs(err.v) + err.e + 8 * big);
    const double held = sum.e + err.e + x.e + big + 6 * small + 10 * R::flush_threshold;
    const double pending = big + 2 * small + 3 * R::flush_threshold;
    const bool nonneg = sum.nonneg && x.nonneg && err.v == 0;
    const double v = sum.v + x.v + err.v;
    sum = bounded::make(v, held + pending, nonneg);
    err = bounded::make(0, pending);
}

/// The same per component, for the radiance's vec3 pair.
inline void compensated_add_rule(generic::generic_vec3<bounded>& sum,
                                 generic::generic_vec3<bounded>& err,
                                 const generic::generic_vec3<bounded>& x) {
    compensated_add_rule(sum.x, err.x, x.x);
    compensated_add_rule(sum.y, err.y, x.y);
    compensated_add_rule(sum.z, err.z, x.z);
}

// ---- Integers (exact, wrapping) -----------------------------------------------------------

inline bounded_int bounded_int::range(std::int32_t value, std::int64_t low, std::int64_t high) {
    bounded_int r(value);
    r.lo = std::max<std::int64_t>(std::min(low, high), INT32_MIN);
    r.hi = std::min<std::int64_t>(std::max(low, high), INT32_MAX);
    if (r.lo > value) r.lo = value;
    if (r.hi < value) r.hi = value;
    return r;
}
inline bounded_int& bounded_int::operator++() {
    *this = range(static_cast<std::int32_t>(static_cast<std::uint32_t>(v) + 1u), lo + 1, hi + 1);
    return *this;
}
namespace detail {
/// trunc(x) as an int, saturated (GLSL leaves out-of-range conversions undefined; the nominal
/// value then does not matter, the range is open).
inline std::int32_t saturating_trunc(double x) {
    if (!(x > -2147483648.0)) return INT32_MIN;
    if (!(x < 2147483647.0)) return INT32_MAX;
    return static_cast<std::int32_t>(std::trunc(x));
}
}  // namespace detail

inline bounded_int::bounded_int(const bounded& x) {
    v = detail::saturating_trunc(x.v);
    if (!x.finite_bound() || std::fabs(x.v) + x.e >= 2147483647.0) {
        *this = open(v);
        return;
    }
    lo = static_cast<std::int64_t>(std::trunc(x.lower()));
    hi = static_cast<std::int64_t>(std::trunc(x.upper()));
    double chosen = 0;
    if (lo != hi && detail::decide_integer(double(lo), double(hi), double(v), chosen, "int()"))
        *this = bounded_int(static_cast<std::int32_t>(chosen));
}
inline bounded_int::bounded_int(const bounded_uint& u)
    : bounded_int(static_cast<std::int32_t>(u.v)) {
    if (!u.certain) *this = open(v);
}
inline bounded_uint::bounded_uint(const bounded& x) {
    const double lo = std::trunc(x.v - x.e), hi = std::trunc(x.v + x.e);
    const bool in_range = x.v > -1.0 && x.v < 4294967296.0;
    v = in_range ? static_cast<std::uint32_t>(std::trunc(x.v)) : 0u;
    certain = lo == hi && x.finite_bound() && in_range;
}

// Ranges of + - * (no wrap-around inside a range: the kernels' ints are small).
namespace detail {
inline std::int32_t wrap(std::int64_t x) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(x)));
}
inline bounded_int int_range_op(const bounded_int& a, const bounded_int& b, std::int32_t value,
                                std::int64_t c1, std::int64_t c2, std::int64_t c3,
                                std::int64_t c4) {
    if (a.certain() && b.certain()) return bounded_int(value);
    const std::int64_t lo = std::min(std::min(c1, c2), std::min(c3, c4));
    const std::int64_t hi = std::max(std::max(c1, c2), std::max(c3, c4));
    if (lo < INT32_MIN || hi > INT32_MAX) return bounded_int::open(value);
    return bounded_int::range(value, lo, hi);
}
}  // namespace detail

inline bounded_int operator+(const bounded_int& a, const bounded_int& b) {
    return detail::int_range_op(a, b, detail::wrap(std::int64_t(a.v) + b.v), a.lo + b.lo,
                                a.hi + b.hi, a.lo + b.lo, a.hi + b.hi);
}
inline bounded_int operator-(const bounded_int& a, const bounded_int& b) {
    return detail::int_range_op(a, b, detail::wrap(std::int64_t(a.v) - b.v), a.lo - b.hi,
                                a.hi - b.lo, a.lo - b.hi, a.hi - b.lo);
}
inline bounded_int operator*(const bounded_int& a, const bounded_int& b) {
    return detail::int_range_op(a, b, detail::wrap(std::int64_t(a.v) * b.v), a.lo * b.lo,
                                a.lo * b.hi, a.hi * b.lo, a.hi * b.hi);
}
inline bounded_int operator-(const bounded_int& a) { return bounded_int(0) - a; }
inline bounded_int abs(const bounded_int& a) {
    if (a.lo >= 0) return a;
    if (a.hi <= 0) return -a;
    return bounded_int::range(a.v < 0 ? -a.v : a.v, 0, std::max(-a.lo, a.hi));
}
#define BRUME_BOUNDED_INT_BITS(op)                                                        \
    inline bounded_int operator op(const bounded_int& a, const bounded_int& b) {          \
        const auto r = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v)          \
                                                     op static_cast<std::uint32_t>(b.v)); \
        return a.certain() && b.certain() ? bounded_int(r) : bounded_int::open(r);        \
    }
BRUME_BOUNDED_INT_BITS(&)
BRUME_BOUNDED_INT_BITS(|)
BRUME_BOUNDED_INT_BITS(^)
#undef BRUME_BOUNDED_INT_BITS
inline bounded_int operator<<(const bounded_int& a, const bounded_int& b) {
    const auto r = static_cast<std::int32_t>(static_cast<std::uint32_t>(a.v) << (b.v & 31));
    return a.certain() && b.certain() ? bounded_int(r) : bounded_int::open(r);
}
inline bounded_int operator>>(const bounded_int& a, const bounded_int& b) {
    const auto r = static_cast<std::int32_t>(a.v >> (b.v & 31));
    return a.certain() && b.certain() ? bounded_int(r) : bounded_int::open(r);
}
// Comparisons: certain when every pair of values in the ranges gives the same answer.
inline bounded_bool operator<(const bounded_int& a, const bounded_int& b) {
    return bounded_bool::make(a.v < b.v, a.hi < b.lo || a.lo >= b.hi);
}
inline bounded_bool operator<=(const bounded_int& a, const bounded_int& b) {
    return bounded_bool::make(a.v <= b.v, a.hi <= b.lo || a.lo > b.hi);
}
inline bounded_bool operator>(const bounded_int& a, const bounded_int& b) { return b < a; }
inline bounded_bool operator>=(const bounded_int& a, const bounded_int& b) { return b <= a; }
inline bounded_bool operator==(const bounded_int& a, const bounded_int& b) {
    return bounded_bool::make(a.v == b.v,
                              (a.certain() && b.certain()) || a.hi < b.lo || b.hi < a.lo);
}
inline bounded_bool operator!=(const bounded_int& a, const bounded_int& b) { return !(a == b); }
inline bounded_int min(const bounded_int& a, const bounded_int& b) {
    return bounded_int::range(b.v < a.v ? b.v : a.v, std::min(a.lo, b.lo), std::min(a.hi, b.hi));
}
inline bounded_int max(const bounded_int& a, const bounded_int& b) {
    return bounded_int::range(a.v < b.v ? b.v : a.v, std::max(a.lo, b.lo), std::max(a.hi, b.hi));
}
inline bounded_int clamp(const bounded_int& x, const bounded_int& lo, const bounded_int& hi) {
    return min(max(x, lo), hi);
}
inline bounded_int select(const bounded_bool& c, const bounded_int& a, const bounded_int& b) {
    const bounded_int& chosen = c.v ? a : b;
    if (c.certain) return chosen;
    return bounded_int::range(chosen.v, std::min(a.lo, b.lo), std::max(a.hi, b.hi));
}

// uint: exact modulo 2^32; an open operand makes the result open.
#define BRUME_BOUNDED_UINT_OP(op)                                                                  \
    inline bounded_uint operator op(const bounded_uint& a, const bounded_uint& b) {                \
        return bounded_uint::make(static_cast<std::uint32_t>(a.v op b.v), a.certain && b.certain); \
    }
BRUME_BOUNDED_UINT_OP(+)
BRUME_BOUNDED_UINT_OP(-)
BRUME_BOUNDED_UINT_OP(*)
BRUME_BOUNDED_UINT_OP(&)
BRUME_BOUNDED_UINT_OP(|)
BRUME_BOUNDED_UINT_OP(^)
#undef BRUME_BOUNDED_UINT_OP
inline bounded_uint operator<<(const bounded_uint& a, const bounded_uint& b) {
    return bounded_uint::make(a.v << (b.v & 31u), a.certain && b.certain);
}
inline bounded_uint operator>>(const bounded_uint& a, const bounded_uint& b) {
    return bounded_uint::make(a.v >> (b.v & 31u), a.certain && b.certain);
}
#define BRUME_BOUNDED_UINT_CMP(op)                                                  \
    inline bounded_bool operator op(const bounded_uint& a, const bounded_uint& b) { \
        return bounded_bool::make(a.v op b.v, a.certain && b.certain);              \
    }
BRUME_BOUNDED_UINT_CMP(<)
BRUME_BOUNDED_UINT_CMP(<=)
BRUME_BOUNDED_UINT_CMP(>)
BRUME_BOUNDED_UINT_CMP(>=)
BRUME_BOUNDED_UINT_CMP(==)
BRUME_BOUNDED_UINT_CMP(!=)
#undef BRUME_BOUNDED_UINT_CMP
inline bounded_uint min(const bounded_uint& a, const bounded_uint& b) {
    return bounded_uint::make(b.v < a.v ? b.v : a.v, a.certain && b.certain);
}
inline bounded_uint max(const bounded_uint& a, const bounded_uint& b) {
    return bounded_uint::make(a.v < b.v ? b.v : a.v, a.certain && b.certain);
}
inline bounded_uint clamp(const bounded_uint& x, const bounded_uint& lo, const bounded_uint& hi) {
    return min(max(x, lo), hi);
}
inline bounded_uint select(const bounded_bool& c, const bounded_uint& a, const bounded_uint& b) {
    bounded_uint r = c.v ? a : b;
    r.certain = r.certain && (c.certain || (a.v == b.v && a.certain && b.certain));
    return r;
}

}  // namespace brume::conformance

/// brume's kernels on `bounded`: GLSL-sized ints, generic vectors, plain loops and branches. A
/// loop whose continue flag is open, a table read at an open index and a loop count that is open
/// mark the evaluation ambiguous; a branch whose condition is open merges both branches.
template <>
struct brume::scalar_traits<brume::conformance::bounded> {
    using F = brume::conformance::bounded;
    using bool_type = brume::conformance::bounded_bool;
    using int_type = brume::conformance::bounded_int;
    using uint_type = brume::conformance::bounded_uint;
    using vec2 = brume::generic::generic_vec2<F>;
    using vec3 = brume::generic::generic_vec3<F>;
    using vec4 = brume::generic::generic_vec4<F>;
    static constexpr int mantissa_bits = 24;

    template <class State, class Body>
    static State loop(int_type count, State state, Body&& body) {
        if (!count.certain()) brume::conformance::diagnostics().flag("loop count open");
        return iterate(0, count.v, std::move(state), body);
    }
    /// Iterations first..n−1. An exit flag that is open (a GPU may stop or go on) runs the rest
    /// of the loop and merges the state reached with the state stopped at; after the last
    /// iteration the flag changes nothing. The cost is at most the loop run to its end.
    template <class State, class Body>
    static State iterate(int first, int n, State state, Body& body) {
        for (int i = first; i < n; ++i) {
            const bool_type go = body(int_type(i), state);
            if (!go.certain && i + 1 < n) {
                State stopped = state;
                return merge(go, iterate(i + 1, n, std::move(state), body), stopped);
            }
            if (!go.v) break;
        }
        return state;
    }

    /// brume::if_stmt: runs the branch the condition picks. An open condition (a GPU could take
    /// either branch) runs both on copies and merges the states as `select` does: the taken
    /// branch's values with bounds widened to cover the other's.
    template <class State, class Then, class Else>
    static State branch(bool_type cond, State state, Then&& then_body, Else&& else_body) {
        if (cond.certain) {
            if (cond.v)
                then_body(state);
            else
                else_body(state);
            return state;
        }
        State taken = state, other = state;
        then_body(taken);
        else_body(other);
        return merge(cond, taken, other);
    }
    template <class T>
    static T merge(const bool_type& c, const T& a, const T& b) {
        return select(c, a, b);  // by argument-dependent lookup: bounded or generic vectors
    }
    template <class... T>
    static std::tuple<T...> merge(const bool_type& c, const std::tuple<T...>& a,
                                  const std::tuple<T...>& b) {
        return [&]<std::size_t... I>(std::index_sequence<I...>) {
            return std::tuple<T...>{merge(c, std::get<I>(a), std::get<I>(b))...};
        }
        (std::index_sequence_for<T...>{});
    }

    template <std::size_t N>
    static F fetch(const brume::constant_table<N>& table, int_type index) {
        if (!index.certain()) brume::conformance::diagnostics().flag("table index open");
        return F(table.values[static_cast<std::size_t>(index.v)]);
    }

    template <class Fn, class... Args>
    static auto call(const char* /*name*/, std::initializer_list<const char*> /*params*/, Fn&& fn,
                     const Args&... args) {
        return fn(args...);
    }
    template <class K, class Fn, class... Args>
    static auto call_kernel(Fn&& fn, const Args&... args) {
        return fn(args...);
    }
};

namespace brume::conformance {

/// What explore_paths() found: the runs it made and whether it gave up.
struct path_count {
    int runs = 0;
    bool exhausted = true;  ///< false: more than max_runs outcomes; the result is not covered
};

/// `eval()` (a kernel evaluation on bounded) along every outcome of the floor() and int()
/// decisions that the precision rules leave open, each run taking one exact integer per
/// decision, depth first; the results merged as an open select merges (the nominal run's
/// values, bounds widened to cover every run). The first `max_decisions` open decisions of a
/// run are explored; later ones keep floor's covering bound (sound, often unbounded after a
/// table or lattice read). At most `max_runs` runs: beyond, the evaluation is flagged
/// ambiguous ("more outcomes than explored"). diagnostics() afterwards holds every run's flags.
template <class Eval>
auto explore_paths(Eval&& eval, path_count* count = nullptr, int max_runs = 64,
                   std::size_t max_decisions = 6) {
    using traits = brume::scalar_traits<bounded>;
    path_script& script = exploring();
    bound_diagnostics all;
    std::vector<int> choices, counts;
    path_count made;
    auto run = [&] {
        diagnostics().reset();
        script = path_script{true, choices, counts, 0, max_decisions, {}};
        auto r = eval();
        const bound_diagnostics& d = diagnostics();
        if (d.ambiguous > 0 && all.ambiguous == 0) all.ambiguity = d.ambiguity;
        all.ambiguous += d.ambiguous;
        all.trig_outside_pi += d.trig_outside_pi;
        if (!d.unbounded.empty() && all.unbounded.find(d.unbounded) == std::string::npos)
            all.unbounded += (all.unbounded.empty() ? "" : "; ") + d.unbounded;
        choices = script.choices;
        counts = script.counts;
        ++made.runs;
        return r;
    };
    auto result = run();
    const bounded_bool either = bounded_bool::make(true, false);
    for (;;) {
        // The next outcome: the last decision with one left, later decisions back to nominal.
        std::size_t k = choices.size();
        while (k > 0 && choices[k - 1] + 1 >= counts[k - 1]) --k;
        if (k == 0) break;
        if (made.runs >= max_runs) {
            made.exhausted = false;
            if (all.ambiguous++ == 0) {
                all.ambiguity = "more outcomes than explored (" + std::to_string(choices.size()) +
                                " open decisions:";
                for (const std::string& w : script.decided) all.ambiguity += " " + w;
                all.ambiguity += ")";
            }
            break;
        }
        ++choices[k - 1];
        choices.resize(k);
        counts.resize(k);
        result = traits::merge(either, result, run());
    }
    script = path_script{};
    diagnostics() = all;
    if (count) *count = made;
    return result;
}

}  // namespace brume::conformance
