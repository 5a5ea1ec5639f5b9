// brume/medium.hpp - the optical coefficients of a participating medium.
//
// σa (absorption) and σs (scattering) are in 1/scene unit, non-negative. Extinction
// σt = σa + σs is the probability per unit length that a photon interacts; the single-scatter
// albedo ω = σs/σt ∈ [0, 1] is the fraction of those interactions that scatter.
#pragma once

#include "kernel.hpp"
#include "math.hpp"

namespace brume {

/// Absorption and scattering coefficients [1/scene unit] at a point.
template <class F>
struct coefficients {
    F sigma_a;
    F sigma_s;
};

/// Extinction σt = σa + σs [1/scene unit]. Domain: σa, σs ≥ 0. Exact up to one rounding.
/// Outside the domain it is the plain sum (negative or NaN coefficients give a negative or NaN
/// σt); the kernels that take σt (optical_depth, transmittance, single_scatter_albedo) treat
/// σt ≤ 0 and NaN as an empty medium.
/// GLSL: brume_extinction
template <class F>
F extinction(F sigma_a, F sigma_s) {
    return sigma_a + sigma_s;
}

template <class F>
F extinction(const coefficients<F>& c) {
    return extinction(c.sigma_a, c.sigma_s);
}

/// Single-scatter albedo ω = σs/σt, dimensionless; 0 where σt = 0 (a vacuum scatters nothing).
/// The divisor is replaced by 1 where it is 0, so no 0/0 is ever formed.
/// Domain: 0 ≤ σs ≤ σt < +inf (for infinite or overflowing coefficients use the
/// coefficients overload). Outside it the result is clamped to [0, 1] (clamp_to_domain):
/// σs > σt gives 1, σs < 0 gives 0, σt ≤ 0 or NaN gives 0, NaN σs gives 0.
/// Float error: 6.0e-8 relative (one division, correctly rounded: 0 ulp) measured.
/// GLSL: brume_single_scatter_albedo
template <class F>
F single_scatter_albedo(F sigma_s, F sigma_t) {
    bool_t<F> empty = !(sigma_t > F(0));
    return select(empty, F(0), clamp_to_domain(sigma_s / select(empty, F(1), sigma_t), F(0), F(1)));
}

/// Albedo from the coefficients themselves, as ω = 1/(1 + σa/σs): the same value, but it never
/// forms σa + σs, so it stays right where that sum overflows (σa = σs = FLT_MAX gives 0.5) and
/// for an infinitely dense scatterer (σs = +inf gives 1). 0 where σs = 0.
/// Domain: σa, σs ≥ 0, not both infinite. Outside it the result is clamped to [0, 1]:
/// σs ≤ 0 or NaN gives 0; a negative σa gives 1 (σa ≥ −σs) or 0 (below); NaN σa, or both
/// infinite, gives 0.
/// Float error: a division, an addition and a reciprocal, a few ulp (not in the numerics
/// table, which measures the (σs, σt) overload).
template <class F>
F single_scatter_albedo(const coefficients<F>& c) {
    bool_t<F> scatters = c.sigma_s > F(0);
    F albedo = F(1) / (F(1) + c.sigma_a / select(scatters, c.sigma_s, F(1)));
    return select(scatters, clamp_to_domain(albedo, F(0), F(1)), F(0));
}

/// What a march needs from the medium at one point: coefficients and emitted radiance Le
/// (per channel, in the radiance unit of the scene). Emission follows the absorption
/// convention: the source term is σa·Le, so an optically thick emitter glows with radiance Le.
template <class F>
struct medium_sample {
    F sigma_a;
    F sigma_s;
    vec3<F> emission;
};
BRUME_STRUCT(medium_sample, sigma_a, sigma_s, emission)

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

template <class F>
std::vector<record> samples_single_scatter_albedo() {
    std::vector<record> out{make_record(F(0), F(0)), make_record(F(0), F(1))};
    source rng(303);
    for (int k = 0; k < 49999; ++k) {
        const ld t = rng.log_uniform(1e-6L, 1e6L);
        const ld w = rng.uniform();
        out.push_back(make_record(F(t * w), F(t)));  // sigma_s, sigma_t
    }
    return out;
}

}  // namespace kernel::numerics

namespace describe {

struct extinction {
    static constexpr const char* name = "extinction";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel::domains;
        return {.params = {kernel::real("sigma_a", coefficient_draw(), {0.0f, 1e-30f, 1e30f}),
                           kernel::real("sigma_s", coefficient_draw(), {0.0f, 1e-30f, 1e30f})},
                .tolerance = {kernel::flush_floor, "1 ulp: one sum"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "σa + σs", .reference = "σa + σs", .ref = [](const record& r) {
                    return one(ld(r[0]) + ld(r[1]));
                }};
    }
    static void evaluate(auto& a) {
        auto x = a.f();
        auto y = a.f();
        a.out(brume::extinction(x, y));
    }
};

struct single_scatter_albedo {
    static constexpr const char* name = "single_scatter_albedo";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {real("sigma_s", either(0.5, uniform(0, 10), log_uniform(1e-30, 1e30)),
                                {0.0f}),
                           real("sigma_t", either(0.5, uniform(0, 10), log_uniform(1e-30, 1e30)),
                                {0.0f, domains::flt_min, 1e-30f, 1e30f})},
                .tolerance = {flush_floor, "2.5 ulp: one division"},
                // Domain 0 ≤ σs ≤ σt: order the two draws (σt = 0 forces σs = 0).
                .constrain = [](std::vector<float>& r) {
                    if (r[1] == 0.0f)
                        r[0] = 0.0f;
                    else if (r[0] > r[1])
                        std::swap(r[0], r[1]);
                }};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "σt ∈ {0} ∪ [1e-6, 1e6], σs ∈ [0, σt]",
                .stable_form = "σs/σt with the divisor replaced by 1 where σt = 0",
                .reference = "σs/σt",
                .extra = in_both([]<class F>() { return samples_single_scatter_albedo<F>(); }),
                .ref =
                    [](const record& r) {
                        return one(r[1] > 0 ? std::clamp(ld(r[0]) / ld(r[1]), ld(0), ld(1)) : 0);
                    },
                .hi = 1};
    }
    static void evaluate(auto& a) {
        auto x = a.f();
        auto y = a.f();
        a.out(brume::single_scatter_albedo(x, y));
    }
};

}  // namespace describe

using medium_kernels = kernel::list<describe::extinction, describe::single_scatter_albedo>;

}  // namespace brume
