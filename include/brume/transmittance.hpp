// brume/transmittance.hpp - Beer–Lambert attenuation and its stable building blocks.
//
// Physics: along a ray through a medium of extinction σt(x) [1/scene unit], the fraction of
// light that survives a distance d [scene units] is T = exp(−τ), τ = ∫ σt ds the optical
// depth (dimensionless). For a homogeneous medium τ = σt·d.
//
// Numerics: the integrals that recur in a ray march, 1 − e^(−x) and (1 − e^(−x))/x, cancel
// catastrophically for small x when written directly. They are written here without
// std::expm1 (which GLSL lacks) as a Taylor series below ln 2 and the direct form above it,
// so the same expression is accurate natively and in the emitted shader.
#pragma once

#include "kernel.hpp"
#include "math.hpp"

namespace brume {

namespace describe {  // the descriptions, at the end of this header
struct one_minus_exp;
struct one_minus_exp_over_x;
struct transmittance;
struct transmittance_exp2;
}  // namespace describe

namespace detail {

/// Below this argument the series is used; at x ≥ ln 2, e^(−x) ≤ 1/2, so 1 − e^(−x) loses at
/// most one bit to cancellation.
template <class F>
F series_threshold() {
    return F(0.693147180559945309417232121458176568);
}

/// Number of Taylor terms needed for 1 − e^(−x) = x·Σ_{k≥0} (−x)^k/(k+1)! to reach full
/// precision at |x| = ln 2: 10 terms leave a truncation below 2^−26 (float), 17 below 2^−56.
template <class F>
constexpr int series_terms() {
    return scalar_traits<F>::mantissa_bits > 24 ? 17 : 10;
}

/// Σ_{k=0}^{n−1} (−x)^k/(k+1)!  =  (1 − e^(−x))/x  for small |x|, in Horner form.
template <class F>
F one_minus_exp_over_x_series(F x) {
    constexpr int n = series_terms<F>();
    // Horner: s = 1/n!; s = 1/k! − x·s for k = n−1 ... 1. The coefficients are reciprocal
    // factorials computed in double at compile time and rounded once to F.
    constexpr std::array<double, n + 1> inv_factorial = [] {
        std::array<double, n + 1> c{};
        double factorial = 1.0;
        for (int k = 1; k <= n; ++k) {
            factorial *= k;
            c[k] = 1.0 / factorial;
        }
        return c;
    }();
    F s = F(inv_factorial[n]);
    for (int k = n - 1; k >= 1; --k) s = F(inv_factorial[k]) - x * s;
    return s;
}

}  // namespace detail

/// 1 − e^(−x), the fraction of light a layer of optical depth x removes.
/// Domain: x ≥ 0 including +inf (gives 1); also correct for x < 0 (gives 1 − e^|x| < 0).
/// NaN propagates (natively; GLSL ES leaves NaN results unspecified).
/// Form: Taylor series (Horner) for |x| < ln 2, direct 1 − exp(−x) above; no expm1 call.
/// Float error: 1.2e-7 relative (2 ulp) measured against −expm1 in long double
/// (docs/numerics.md).
/// GLSL: brume_one_minus_exp
template <class F>
F one_minus_exp(F x) {
    return call_function<F, describe::one_minus_exp>(
        [](F x_) {
            using G = decltype(x_);
            G small = x_ * detail::one_minus_exp_over_x_series(x_);
            G large = G(1) - exp(-x_);
            return select(abs(x_) < detail::series_threshold<G>(), small, large);
        },
        x);
}

/// (1 − e^(−x))/x, the mean transmittance across a layer of optical depth x; 1 at x = 0.
/// Domain: x ≥ 0 including +inf (gives 0); also correct for finite x < 0; NaN and −inf give
/// NaN (natively). The in-step factor of an energy-conserving march:
/// ∫₀^dt e^(−σt·s) ds = dt · one_minus_exp_over_x(σt·dt), finite as σt → 0 (brume::march
/// forms it as one_minus_exp times albedo weights instead, so that σs·S cannot overflow).
/// Float error: 1.3e-7 relative (2 ulp) measured against −expm1(−x)/x in long double
/// (docs/numerics.md).
/// GLSL: brume_one_minus_exp_over_x
template <class F>
F one_minus_exp_over_x(F x) {
    return call_function<F, describe::one_minus_exp_over_x>(
        [](F x_) {
            using G = decltype(x_);
            G small = detail::one_minus_exp_over_x_series(x_);
            // The divisor is kept away from 0 in the branch that discards it, so no 0/0 is formed.
            G safe_x = select(abs(x_) < detail::series_threshold<G>(), G(1), x_);
            G large = (G(1) - exp(-x_)) / safe_x;
            return select(abs(x_) < detail::series_threshold<G>(), small, large);
        },
        x);
}

/// Optical depth τ = σt·d of a homogeneous segment; exactly 0 when either factor is 0, so a
/// zero-length step through an infinitely dense medium is transparent instead of NaN.
/// Domain: σt ≥ 0 [1/scene unit], d ≥ 0 [scene units]. Outside it the result is 0: a
/// negative or NaN σt or d is an empty segment, so τ ≥ 0 and transmittance ≤ 1 always
/// (a negative coefficient never amplifies light).
/// GLSL: brume_optical_depth
template <class F>
F optical_depth(F sigma_t, F distance) {
    return select(sigma_t > F(0) && distance > F(0), sigma_t * distance, F(0));
}

/// Beer–Lambert transmittance T = exp(−σt·d) of a homogeneous segment.
/// Domain: σt ≥ 0 [1/scene unit], d ≥ 0 [scene units]. Exactly 1 when σt = 0 or d = 0;
/// underflows cleanly to 0 for σt·d ≳ 104 (float) instead of producing a NaN. Outside the
/// domain (σt or d negative or NaN) exactly 1, as optical_depth gives 0: T ∈ [0, 1] always.
/// Float error: 3.9e-6 relative measured (at τ ≈ 68, docs/numerics.md). It is ≤ 1 ulp against
/// exp of the rounded product; against the exact σt·d the product's rounding is amplified by
/// τ, about ε·(1 + τ)/2 relative. Inherent to any evaluation from a float σt·d.
/// GLSL: brume_transmittance
template <class F>
F transmittance(F sigma_t, F distance) {
    return call_function<F, describe::transmittance>(
        [](F sigma_t_, F distance_) { return exp(-optical_depth(sigma_t_, distance_)); }, sigma_t,
        distance);
}

/// Beer–Lambert transmittance through exp2, the cheaper variant shader authors reach for:
///   T = 2^(−log2(e)·σt·d)
/// Domain and behaviour outside it as transmittance (τ exactly 0 when σt or d is 0, T ∈ [0, 1]).
/// GPUs evaluate exp as exp2 of a scaled argument anyway (Mesa's lavapipe does), so the
/// saving is natively at most one multiply and exp2f's cheaper reduction; the cost is a second
/// rounded product: the argument's relative error ε·(1 + τ)/2 becomes about ε·(1 + 2τ)/2
/// relative in T, twice transmittance's amplification at large τ.
/// Float error: 7.3e-6 relative measured, against transmittance's 3.9e-6 (docs/numerics.md).
/// GLSL: brume_transmittance_exp2
template <class F>
F transmittance_exp2(F sigma_t, F distance) {
    return call_function<F, describe::transmittance_exp2>(
        [](F sigma_t_, F distance_) {
            using G = decltype(sigma_t_);
            return exp2(
                -(G(1.44269504088896340735992468100189214) * optical_depth(sigma_t_, distance_)));
        },
        sigma_t, distance);
}

/// Transmittance of an accumulated optical depth (τ ≥ 0). Marching keeps τ as a running sum
/// and exponentiates it, rather than multiplying per-step transmittances, so 1e5 steps do not
/// compound 1e5 rounding errors of exp. Not clamped: τ < 0 gives e^|τ| > 1 and NaN gives NaN;
/// a sum of optical_depth values is never negative.
/// GLSL: brume_transmittance_from_optical_depth
template <class F>
F transmittance_from_optical_depth(F tau) {
    return exp(-tau);
}

/// Adds a homogeneous segment's optical depth to a running total (summed optical depth).
/// GLSL: brume_accumulate_optical_depth
template <class F>
F accumulate_optical_depth(F tau, F sigma_t, F distance) {
    return tau + optical_depth(sigma_t, distance);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

/// −expm1(−x) = 1 − e^(−x).
inline ld ref_one_minus_exp(ld x) { return -std::expm1(-x); }

inline ld ref_one_minus_exp_over_x(ld x) {
    if (x == 0) return 1;
    if (std::isinf(x)) return 0;
    return -std::expm1(-x) / x;
}

template <class F>
std::vector<record> samples_transmittance() {
    std::vector<record> out;
    std::vector<F> sig = log_grid<F>(1e-6L, 1e4L, 61), dist = log_grid<F>(1e-4L, 1e2L, 61);
    sig.push_back(F(0));
    dist.push_back(F(0));
    for (F s : sig)
        for (F d : dist) out.push_back(make_record(s, d));
    source rng(101);
    for (int k = 0; k < 100000; ++k) {
        const F d = F(rng.log_uniform(1e-4L, 1e2L));
        const F s = F(rng.log_uniform(1e-6L, 1e4L));
        out.push_back(make_record(s, d));
    }
    return out;
}

/// x ∈ {0, +inf} ∪ log-spaced [1e-12, 1e6] ∪ the 400 F values either side of ln 2 ∪ uniform
/// [0, 4]; negative: −log-spaced [1e-12, 50] (only for one_minus_exp).
template <class F>
std::vector<record> exp_arguments(bool with_negative) {
    std::vector<F> x{F(0), std::numeric_limits<F>::infinity()};
    for (F v : log_grid<F>(1e-12L, 1e6L, 3601)) x.push_back(v);
    F below = F(0.693147180559945309417232121458176568L), above = below;
    for (int k = 0; k < 400; ++k) {
        x.push_back(below);
        x.push_back(above);
        below = std::nextafter(below, F(0));
        above = std::nextafter(above, F(1));
    }
    source rng(202);
    for (int k = 0; k < 52000; ++k) x.push_back(F(rng.uniform(0, 4)));
    for (int k = 0; k < 50000; ++k) x.push_back(F(rng.log_uniform(1e-12L, 1e6L)));
    if (with_negative) {
        for (F v : log_grid<F>(1e-12L, 50, 1001)) x.push_back(-v);
        for (int k = 0; k < 50000; ++k) x.push_back(-F(rng.log_uniform(1e-12L, 50)));
    } else {
        // Same count as with the negative block: more of [0, 4] instead.
        source more(203);
        for (int k = 0; k < 51001; ++k) x.push_back(F(more.uniform(0, 4)));
    }
    std::vector<record> out;
    for (F v : x) out.push_back(make_record(v));
    return out;
}

}  // namespace kernel::numerics

namespace describe {

// Below ln 2 a 10-term Horner series, 2 correctly rounded operations per term (1 ulp each,
// shrinking geometrically with x): ~2-4 ulp. Above: 1 − exp(−x), exp's 3 + 2x ulp of e^−x ≤ 1/2
// (so ≤ (3 + 2x)/2 ulp of the result near ln 2, vanishing as e^−x for large x) plus the
// subtraction's 1 ulp.
struct one_minus_exp {
    static constexpr const char* name = "one_minus_exp";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel::domains;
        std::vector<float> e = optical_depth_extremes();
        e.insert(e.end(), {-0.0f, flt_min, subnormal, -1e-7f, -1.0f, 1e30f, flt_max});
        return {.params = {kernel::real("x", optical_depth_draw(), e)},
                .tolerance = {kernel::flush_floor,
                              "series ~2-4 ulp; 1 - exp(-x): (3+2x) ulp of e^-x + 1 (median 2, "
                              "max 26 for normal results)"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [−50, −1e-12]",
                .stable_form = "Horner Taylor series for \\|x\\| < ln 2, 1 − e^(−x) above",
                .reference = "−expm1l(−x)",
                .extra = in_both([]<class F>() { return exp_arguments<F>(true); }),
                .ref = [](const record& r) { return one(ref_one_minus_exp(ld(r[0]))); },
                .lo = -signed_range};
    }
    static void evaluate(auto& a) { a.out(brume::one_minus_exp(a.f())); }
};

// The same plus one 2.5-ulp division above ln 2.
struct one_minus_exp_over_x {
    static constexpr const char* name = "one_minus_exp_over_x";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel::domains;
        std::vector<float> e = optical_depth_extremes();
        e.insert(e.end(), {-0.0f, flt_min, subnormal, -1e-7f, -1.0f, 1e30f});
        return {.params = {kernel::real("x", optical_depth_draw(), e)},
                .tolerance = {kernel::flush_floor,
                              "as one_minus_exp + 2.5 ulp division (median 3.7, max 26)"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [0, 4]",
                .stable_form = "the same series without the factor x; divisor kept ≠ 0 by select",
                .reference = "−expm1l(−x)/x",
                .extra = in_both([]<class F>() { return exp_arguments<F>(false); }),
                .ref = [](const record& r) { return one(ref_one_minus_exp_over_x(ld(r[0]))); }};
    }
    static void evaluate(auto& a) { a.out(brume::one_minus_exp_over_x(a.f())); }
};

// One product (1 ulp) or an exact 0 (select on exact inputs).
struct optical_depth {
    static constexpr const char* name = "optical_depth";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel::domains;
        return {
            .params = {kernel::real("sigma_t", coefficient_draw(), {0.0f, 1e-12f, 1e6f, flt_min}),
                       kernel::real("distance", coefficient_draw(), {0.0f, 1e-6f, 1e3f})},
            .tolerance = {kernel::flush_floor, "1 ulp: one product"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "σt·d, exactly 0 (selected) when σt or d is 0",
                .reference = "σt·d",
                .ref = [](const record& r) {
                    return one(r[0] > 0 && r[1] > 0 ? ld(r[0]) * ld(r[1]) : 0);
                }};
    }
    static void evaluate(auto& a) {
        auto s = a.f();
        auto d = a.f();
        a.out(brume::optical_depth(s, d));
    }
};

// exp(−τ) with τ = σt·d rounded: below 1 ulp of τ, i.e. ≤ τ·2^-23 absolute, which exp turns
// into the same relative error of the result, τ to 2τ ulp (an ulp is 2^-24 to 2^-23
// relative); plus exp's own 3 + 2τ: (3 + 3τ) to (3 + 4τ) ulp in all
// (tests/conformance/test_bounded.cpp checks both cases). σt or d = 0 gives exp(0) = 1 up to
// exp's 3 ulp.
struct transmittance {
    static constexpr const char* name = "transmittance";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel::domains;
        return {.params = {kernel::real("sigma_t", coefficient_draw(), {0.0f, 1e-6f, 1.0f, 1e3f}),
                           kernel::real("distance", coefficient_draw(), {0.0f, 1e-6f, 1.0f, 1e3f})},
                .tolerance = {kernel::flush_floor,
                              "exp(-tau): 3 + 2 tau ulp, + tau..2 tau ulp from the product's "
                              "rounding"},
                .cases = {{1e-12f, 1.0f}, {1e6f, 1.0f}, {1.0f, 104.0f}, {0.5f, 1.386294f}}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "σt ∈ {0} ∪ [1e-6, 1e4], d ∈ {0} ∪ [1e-4, 1e2] (τ to 1e6)",
                .stable_form = "exp(−τ), τ exactly 0 when σt or d is 0",
                .reference = "expl(−σt·d)",
                .extra = in_both([]<class F>() { return samples_transmittance<F>(); }),
                .ref =
                    [](const record& r) {
                        return one(r[0] > 0 && r[1] > 0 ? std::exp(-(ld(r[0]) * ld(r[1]))) : 1);
                    },
                .hi = 1};
    }
    static void evaluate(auto& a) {
        auto s = a.f();
        auto d = a.f();
        a.out(brume::transmittance(s, d));
    }
};

// As transmittance, one more product (1 ulp of the argument: a further τ·1.44 ulp), exp2's
// 3 + 2|x| ulp with x = 1.44τ.
struct transmittance_exp2 {
    static constexpr const char* name = "transmittance_exp2";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        kernel::description d = transmittance::describe();
        d.tolerance.derivation =
            "exp2(-1.44 tau): 3 + 2.9 tau ulp, + 2.4..4.3 tau ulp from the "
            "two products' rounding";
        return d;
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "as transmittance",
                .stable_form = "exp2(−log2(e)·τ), τ exactly 0 when σt or d is 0",
                .reference = "expl(−σt·d)",
                .extra = in_both([]<class F>() { return samples_transmittance<F>(); }),
                .ref =
                    [](const record& r) {
                        return one(r[0] > 0 && r[1] > 0 ? std::exp(-(ld(r[0]) * ld(r[1]))) : 1);
                    },
                .hi = 1,
                .stands_in_for = {"transmittance"}};
    }
    static void evaluate(auto& a) {
        auto s = a.f();
        auto d = a.f();
        a.out(brume::transmittance_exp2(s, d));
    }
};

// exp(−τ) of an exact input: 3 + 2τ ulp.
struct transmittance_from_optical_depth {
    static constexpr const char* name = "transmittance_from_optical_depth";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {real("tau", either(0.5, uniform(0, 20), log_uniform(1e-12, 1e6)),
                                domains::optical_depth_extremes())},
                .tolerance = {flush_floor, "exp(-tau): 3 + 2 tau ulp"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "exp(−τ) of the summed depth",
                .reference = "expl(−τ)",
                .ref = [](const record& r) { return one(std::exp(-ld(r[0]))); },
                .hi = 1};
    }
    static void evaluate(auto& a) { a.out(brume::transmittance_from_optical_depth(a.f())); }
};

// One product and one sum: 1 ulp each (≤ 2 ulp of the sum).
struct accumulate_optical_depth {
    static constexpr const char* name = "accumulate_optical_depth";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel::domains;
        return {.params = {kernel::real("tau", kernel::uniform(0, 100), {0.0f, 1e6f}),
                           kernel::real("sigma_t", coefficient_draw(), {0.0f, 1e3f}),
                           kernel::real("distance", coefficient_draw(), {0.0f, 1e3f})},
                .tolerance = {kernel::flush_floor, "2 ulp: product, sum"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "τ + σt·d, the product as optical_depth",
                .reference = "τ + σt·d",
                .ref = [](const record& r) {
                    return one(ld(r[0]) + (r[1] > 0 && r[2] > 0 ? ld(r[1]) * ld(r[2]) : 0));
                }};
    }
    static void evaluate(auto& a) {
        auto t = a.f();
        auto s = a.f();
        auto d = a.f();
        a.out(brume::accumulate_optical_depth(t, s, d));
    }
};

}  // namespace describe

using transmittance_kernels =
    kernel::list<describe::one_minus_exp, describe::one_minus_exp_over_x, describe::optical_depth,
                 describe::transmittance, describe::transmittance_exp2,
                 describe::transmittance_from_optical_depth, describe::accumulate_optical_depth>;

}  // namespace brume
