// brume/math.hpp - the scalar abstraction every kernel is written against.
//
// Kernels are templates over a scalar type F. For F = float or double this header supplies
// the native meaning of every operation a kernel may use; another scalar type (the code
// generator's symbolic Float, a test stand-in, later a SIMD type) supplies its own through
// `scalar_traits<F>` and overloads found by argument-dependent lookup.
//
// Rules for kernels (they are what makes a kernel traceable):
//   - call the math below unqualified from inside namespace brume (`exp(x)`, never `std::exp`);
//   - spell literals `F(0.5)`; the symbolic type has no implicit conversion from double;
//   - never branch with a C++ `if` on an F-valued condition: use `select(c, a, b)` for values,
//     `if_stmt<F>` for work that can be skipped and `bounded_loop<F>` for loops; comparisons
//     yield `bool_t<F>`, which for the symbolic type has no conversion to `bool`.
// Function names and semantics mirror GLSL ES 3.00 §8 (Built-in Functions), so that the
// emitted shader computes what the native instantiation computes.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "detail/describe.hpp"
#include "detail/generic_vec.hpp"

/// BRUME_FLATTEN asks GCC and Clang to inline every call in a function's body, recursively. On
/// the native bounded_loop it inlines a march's step (the noise, the hashes, the ray-box test,
/// the shadow loop), where GCC 12 otherwise stops inlining and the double march costs up to
/// 1.4× a hand-written loop (benchmarks/). Define BRUME_NO_FORCE_INLINE to leave the decisions
/// to the compiler.
#if defined(BRUME_NO_FORCE_INLINE) || !(defined(__GNUC__) || defined(__clang__))
#define BRUME_FLATTEN
#else
#define BRUME_FLATTEN [[gnu::flatten]]
#endif

namespace brume {

/// A table of constants baked into a kernel (e.g. the CIE 1931 colour-matching functions).
/// Natively it is indexed directly; the code generator emits it once as a `const float[N]`
/// array named `brume_<name>`.
template <std::size_t N>
struct constant_table {
    const char* name;
    std::array<double, N> values;
    static constexpr std::size_t size = N;
};

/// Customisation point: what bool, int and vectors mean for a scalar type, and how its loops,
/// table reads and function boundaries run. The primary template is deliberately undefined.
template <class F>
struct scalar_traits;

/// Native instantiation: float and double with GLM vectors.
template <std::floating_point F>
struct scalar_traits<F> {
    using bool_type = bool;
    using int_type = int;
    using uint_type = std::uint32_t;
    using vec2 = glm::vec<2, F>;
    using vec3 = glm::vec<3, F>;
    using vec4 = glm::vec<4, F>;

    /// Bits of precision in the significand (24 for float, 53 for double); kernels use it to
    /// pick series lengths. The symbolic type reports 24 (GLSL highp float).
    static constexpr int mantissa_bits = std::numeric_limits<F>::digits;

    /// Runs `body(i, state)` for i = 0, 1, ..., count - 1 and stops after the first iteration
    /// whose body returns false. The body always runs to completion before the test.
    /// Flattened (BRUME_FLATTEN): the body and all it calls are inlined into the loop, as in
    /// a hand-written loop; only this native loop, never the tracing types' instantiations.
    template <class State, class Body>
    BRUME_FLATTEN static State loop(int_type count, State state, Body&& body) {
        // Iterate on a local copy: GCC 12 keeps a by-value parameter (and an NRVO'd local, the
        // return slot) in the caller's memory, and since those stores might alias what the
        // body reads through its captures, it reloaded the march's invariants every step
        // (the float sphere march up to 10 % slower than a hand-written one, benchmarks/).
        State s = std::move(state);
        for (int_type i = 0; i < count; ++i) {
            if (!body(i, s)) break;
        }
        return State(s);  // a prvalue, so s is not the return slot and stays in registers
    }

    /// A real branch: runs `then_body(state)` when `cond` holds, else `else_body(state)`.
    template <class State, class Then, class Else>
    static State branch(bool_type cond, State state, Then&& then_body, Else&& else_body) {
        if (cond) {
            then_body(state);
        } else {
            else_body(state);
        }
        return state;
    }

    template <std::size_t N>
    static F fetch(const constant_table<N>& table, int_type index) {
        return F(table.values[static_cast<std::size_t>(index)]);
    }

    /// The function boundary of a described kernel K (brume/kernel.hpp): natively the call.
    template <class K, class Fn, class... Args>
    static auto call_kernel(Fn&& fn, const Args&... args) {
        return fn(args...);
    }
};

template <class F>
using bool_t = typename scalar_traits<F>::bool_type;
template <class F>
using int_t = typename scalar_traits<F>::int_type;
template <class F>
using uint_t = typename scalar_traits<F>::uint_type;
template <class F>
using vec2 = typename scalar_traits<F>::vec2;
template <class F>
using vec3 = typename scalar_traits<F>::vec3;
template <class F>
using vec4 = typename scalar_traits<F>::vec4;

/// Structured loop with loop-carried `state` and early exit (see scalar_traits::loop).
/// `body` has the signature `bool_t<F>(int_t<F> i, State& state)`; State is a traced value, a
/// std::tuple of them or a described struct (BRUME_STRUCT), so that a tracing type can
/// enumerate the loop-carried values.
template <class F, class State, class Body>
State bounded_loop(int_t<F> count, State state, Body&& body) {
    return scalar_traits<F>::loop(count, std::move(state), std::forward<Body>(body));
}

/// Structured conditional with explicit state, for work that can be skipped (a shadow march
/// where the density is zero); `select` stays the tool for cheap value choices, since it
/// evaluates both sides.
///   state = if_stmt<F>(cond, state, [&](State& s) { ... });                       // no else
///   state = if_stmt<F>(cond, state, [&](State& s) { ... }, [&](State& s) { ... }); // with else
/// Each body takes `State&` and modifies it; the result is the state after the branch taken.
/// State is what bounded_loop accepts: a traced value, a std::tuple of them, or a described
/// struct (BRUME_STRUCT). Bodies must be free of other side effects: a tracing type calls both
/// bodies once each (on copies of the state), a SIMD type may run both and blend by mask.
/// Natively (bool) it is a plain C++ `if`; the code generator records a conditional region
/// and emits `if (cond) { ... } else { ... }` assigning the changed state variables, which are
/// declared before the `if`; work inside a branch is never hoisted out of it.
template <class F, class State, class Then, class Else>
State if_stmt(bool_t<F> cond, State state, Then&& then_body, Else&& else_body) {
    return scalar_traits<F>::branch(std::move(cond), std::move(state),
                                    std::forward<Then>(then_body), std::forward<Else>(else_body));
}

template <class F, class State, class Then>
State if_stmt(bool_t<F> cond, State state, Then&& then_body) {
    return scalar_traits<F>::branch(std::move(cond), std::move(state),
                                    std::forward<Then>(then_body), [](State&) {});
}

/// Reads `table[index]` (index in [0, N)).
template <class F, std::size_t N>
F fetch(const constant_table<N>& table, int_t<F> index) {
    return scalar_traits<F>::fetch(table, index);
}

// ---- Native math (GLSL ES 3.00 §8.1-8.3) ----------------------------------------------------

template <std::floating_point F>
F abs(F x) {
    return std::fabs(x);
}
template <std::floating_point F>
F sqrt(F x) {
    return std::sqrt(x);
}
template <std::floating_point F>
F inversesqrt(F x) {
    return F(1) / std::sqrt(x);
}
template <std::floating_point F>
F exp(F x) {
    return std::exp(x);
}
template <std::floating_point F>
F exp2(F x) {
    return std::exp2(x);
}
template <std::floating_point F>
F log(F x) {
    return std::log(x);
}
template <std::floating_point F>
F log2(F x) {
    return std::log2(x);
}
template <std::floating_point F>
F pow(F x, F y) {
    return std::pow(x, y);
}
template <std::floating_point F>
F sin(F x) {
    return std::sin(x);
}
template <std::floating_point F>
F cos(F x) {
    return std::cos(x);
}
template <std::floating_point F>
F tan(F x) {
    return std::tan(x);
}
template <std::floating_point F>
F floor(F x) {
    return std::floor(x);
}
template <std::floating_point F>
F ceil(F x) {
    return std::ceil(x);
}
/// GLSL fract: x - floor(x).
template <std::floating_point F>
F fract(F x) {
    return x - std::floor(x);
}
/// GLSL min/max: `y < x ? y : x` and `x < y ? y : x` (the spec's definitions).
template <class T>
requires std::floating_point<T> || std::integral<T> T min(T x, T y) { return y < x ? y : x; }
template <class T>
requires std::floating_point<T> || std::integral<T> T max(T x, T y) { return x < y ? y : x; }
template <class T>
requires std::floating_point<T> || std::integral<T> T clamp(T x, T lo, T hi) {
    return min(max(x, lo), hi);
}
/// GLSL mix: x·(1 − a) + y·a (exact at a = 0 and a = 1).
template <std::floating_point F>
F mix(F x, F y, F a) {
    return x * (F(1) - a) + y * a;
}
template <std::floating_point F>
F step(F edge, F x) {
    return x < edge ? F(0) : F(1);
}

/// Value selection without control flow: `c ? a : b` (GLSL `c ? a : b` / `mix(b, a, bvec)`).
/// Both operands are evaluated; an unselected NaN or infinity is discarded.
template <class T>
T select(bool c, const T& a, const T& b) {
    return c ? a : b;
}

/// Constants used by several kernels, given to 36 digits and rounded once to F (π, 2π and
/// 1/(4π) are irrational: F(…) is the nearest F, e.g. π in float is 3.14159274, 8.7e-8 above).
template <class F>
F pi() {
    return F(3.141592653589793238462643383279502884);
}
template <class F>
F two_pi() {
    return F(6.283185307179586476925286766559005768);
}
template <class F>
F inv_four_pi() {
    return F(0.07957747154594766788444188168625718101);
}

/// The smallest positive normal number of F's precision (FLT_MIN for float and the symbolic
/// type, DBL_MIN for double and wider): below it a reciprocal can overflow.
template <class F>
F smallest_normal() {
    return scalar_traits<F>::mantissa_bits > 24 ? F(2.2250738585072014e-308)
                                                : F(1.1754943508222875e-38);
}

/// The largest finite float, usable as an "infinite" sentinel in GLSL ES 3.00, whose
/// implementations need not support infinities (§4.5.1).
template <class F>
F float_max() {
    return F(3.4028234663852886e38);
}

/// The largest value of F's precision below 1: 1 − 2^−p, p = mantissa_bits (0.99999994 for
/// float and the symbolic type). Formed as F(1) − F(2^−p), exact in F.
template <class F>
F largest_below_one() {
    return F(1) - F(std::ldexp(1.0, -scalar_traits<F>::mantissa_bits));
}

/// Clamp to [lo, hi] that also sends NaN to lo: `x > lo ? min(x, hi) : lo`. Kernels use it to
/// enforce their documented domain, so that an input rounded just outside it (a cosine of
/// 1 + 1 ulp from the dot product of two normalised vectors) or a NaN gives a defined result.
/// (GLSL's min, max and clamp are undefined for NaN operands; the comparison is false for NaN
/// natively and on GPUs whose comparisons follow IEEE 754.)
template <class F>
F clamp_to_domain(F x, F lo, F hi) {
    return select(x > lo, min(x, hi), lo);
}
/// Natively the same values written as one nested conditional: GCC 12 turned the select of a
/// min into a compare-and-blend on the critical path of value_noise's lattice index, where this
/// form gives predictable branches (float cloud_density 9 % faster).
template <std::floating_point F>
F clamp_to_domain(F x, F lo, F hi) {
    return x > lo ? (hi < x ? hi : x) : lo;
}

// ---- The scalar concept ---------------------------------------------------------------------

/// What a kernel may rely on of its scalar type F: the traits (bool, int, uint and vector
/// types, mantissa_bits), explicit construction from a literal, arithmetic, comparisons
/// yielding bool_t<F>, select, and the math functions above, found in namespace brume or by
/// argument-dependent lookup. float, double, long double, the code generator's symbolic Float,
/// conformance's per-operation bound type and the test stand-in all satisfy it (checked by
/// static_assert where each is defined or tested).
template <class F>
concept scalar = requires(F a, F b, F c, bool_t<F> cond, int_t<F> i) {
    typename scalar_traits<F>::bool_type;
    typename scalar_traits<F>::int_type;
    typename scalar_traits<F>::uint_type;
    typename scalar_traits<F>::vec2;
    typename scalar_traits<F>::vec3;
    typename scalar_traits<F>::vec4;
    { scalar_traits<F>::mantissa_bits } -> std::convertible_to<int>;
    F(0.5);
    F(i);
    { a + b } -> std::same_as<F>;
    { a - b } -> std::same_as<F>;
    { a* b } -> std::same_as<F>;
    { a / b } -> std::same_as<F>;
    { -a } -> std::same_as<F>;
    { a < b } -> std::same_as<bool_t<F>>;
    { a <= b } -> std::same_as<bool_t<F>>;
    { a > b } -> std::same_as<bool_t<F>>;
    { a >= b } -> std::same_as<bool_t<F>>;
    { a == b } -> std::same_as<bool_t<F>>;
    { cond&& cond } -> std::same_as<bool_t<F>>;
    { cond || cond } -> std::same_as<bool_t<F>>;
    { !cond } -> std::same_as<bool_t<F>>;
    { select(cond, a, b) } -> std::same_as<F>;
    { abs(a) } -> std::same_as<F>;
    { sqrt(a) } -> std::same_as<F>;
    { inversesqrt(a) } -> std::same_as<F>;
    { exp(a) } -> std::same_as<F>;
    { log(a) } -> std::same_as<F>;
    { sin(a) } -> std::same_as<F>;
    { cos(a) } -> std::same_as<F>;
    { floor(a) } -> std::same_as<F>;
    { min(a, b) } -> std::same_as<F>;
    { max(a, b) } -> std::same_as<F>;
    { clamp(a, b, c) } -> std::same_as<F>;
    { mix(a, b, c) } -> std::same_as<F>;
    { step(a, b) } -> std::same_as<F>;
};

static_assert(scalar<float> && scalar<double> && scalar<long double>);
static_assert(!scalar<int> && !scalar<bool>);

// ---- Deducing F from a vector argument, as GLM does -------------------------------------------

/// The component type of a vector type V (glm::vec<N, F> or a generic vector).
template <class V>
using component_t = std::remove_cvref_t<decltype(std::declval<const V&>().x)>;

/// V is vec3<F> of a scalar F: glm::vec3 and glm::dvec3 natively, the generic vec3 of a traced
/// type. Kernels whose only floating-point arguments are vec3<F> (value_noise, fbm_noise,
/// cloud_density) add an overload constrained on it, so `value_noise(glm::vec3{...})` deduces
/// F = float and calls `value_noise<float>`.
template <class V>
concept vec3_of_scalar = requires {
    typename component_t<V>;
}
&&scalar<component_t<V>>&& std::same_as<V, vec3<component_t<V>>>;

}  // namespace brume
