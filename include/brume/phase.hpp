// brume/phase.hpp - phase functions: the angular distribution of a single scattering event.
//
// Convention: cos_theta is the cosine of the angle between the incident light's propagation
// direction and the scattered light's propagation direction. cos_theta = 1 means no change
// of direction (forward scattering); g > 0 scatters forward, so HG peaks at cos_theta = 1 and
// E[cos_theta] = g. For a directional light whose direction *toward the light* is l and a view
// ray of direction d (from the eye into the scene), cos_theta = dot(l, d).
// Units: phase functions are probability densities per steradian [1/sr]; they integrate to 1
// over the sphere.
//
// Domains are enforced, not assumed: a cosine computed upstream as the dot product of two
// normalised float vectors can be 1 + 1 ulp, and at g near 1 HG's base then goes negative (NaN)
// or several times too small (a peak several times too high). So every kernel here clamps its
// arguments with clamp_to_domain: cosθ to [−1, 1], |g| to [0, 1 − 2^−p] (the largest value
// below 1 in F's precision, so g = ±1 gives the narrowest representable lobe, finite),
// uniform variates u and the blend weight to [0, 1]. Inside the domain the clamps return their
// argument unchanged (the results are bit-identical to unclamped code). NaN arguments: a NaN
// cosθ is treated as −1, a NaN g as 0 (isotropic), a NaN u or blend as 0.
#pragma once

#include "kernel.hpp"
#include "math.hpp"

namespace brume {

namespace describe {  // the descriptions, at the end of this header
struct isotropic_phase;
struct hg_phase;
struct dual_lobe_hg_phase;
struct hg_phase_schlick;
struct sample_hg;
}  // namespace describe

/// Isotropic phase function p = 1/(4π) [1/sr]. Exact to the rounding of 1/(4π).
/// GLSL: brume_isotropic_phase
template <class F>
F isotropic_phase() {
    return call_function<F, describe::isotropic_phase>([]() { return inv_four_pi<F>(); });
}

/// Henyey–Greenstein phase function (Henyey & Greenstein 1941)
///   p(θ) = (1 − g²) / (4π (1 + g² − 2g·cosθ)^{3/2})   [1/sr]
/// Domain: cos_theta ∈ [−1, 1], g ∈ (−1, 1).
/// Stable form: the base 1 + g² − 2g·cosθ cancels catastrophically near g → 1, cosθ → 1
/// (and g → −1, cosθ → −1). It is rewritten as (1 − |g|)² + 2|g|(1 − s·cosθ), s = sign(g),
/// a sum of non-negative terms in which 1 − |g| and 1 ∓ cosθ are exact in floating point
/// (Sterbenz), and 1 − g² as (1 − |g|)(1 + |g|).
/// Outside the domain (see the file comment): cosθ is clamped to [−1, 1] and |g| to
/// [0, 1 − 2^−p], so cosθ = 1 + 1 ulp gives the peak value and g = ±1 a finite, narrowest lobe.
/// Float error: 4.4e-7 relative (6 ulp) measured for |g| ≤ 0.9999 at every cosθ, including
/// ±1 and within 1e-9 of ±1; the naive form is 0.1 off at g = 0.999 (docs/numerics.md).
/// GLSL: brume_hg_phase
template <class F>
F hg_phase(F cos_theta, F g) {
    return call_function<F, describe::hg_phase>([](F cos_theta_, F g_) {
        using G = decltype(g_);
        G c = clamp_to_domain(cos_theta_, G(-1), G(1));
        G abs_g = clamp_to_domain(abs(g_), G(0), largest_below_one<G>());
        // cosθ measured toward the lobe's peak: +cosθ for g ≥ 0, −cosθ for g < 0.
        G toward_peak = select(g_ < G(0), -c, c);
        G one_minus_g = G(1) - abs_g;
        G base = one_minus_g * one_minus_g + G(2) * abs_g * (G(1) - toward_peak);
        return inv_four_pi<G>() * one_minus_g * (G(1) + abs_g) / (base * sqrt(base));
    }, cos_theta, g);
}

/// Dual-lobe Henyey–Greenstein: p = (1 − blend)·HG(cosθ, g1) + blend·HG(cosθ, g2) [1/sr].
/// Typically g1 > 0 (forward corona) and g2 < 0 (back-scatter). Domain: as hg_phase,
/// blend ∈ [0, 1] (clamped; NaN gives 0, the first lobe).
/// Float error: 4.7e-7 relative (6 ulp) measured (docs/numerics.md).
/// GLSL: brume_dual_lobe_hg_phase
template <class F>
F dual_lobe_hg_phase(F cos_theta, F g1, F g2, F blend) {
    return call_function<F, describe::dual_lobe_hg_phase>(
        [](F cos_theta_, F g1_, F g2_, F blend_) {
            using G = decltype(blend_);
            return mix(hg_phase(cos_theta_, g1_), hg_phase(cos_theta_, g2_),
                       clamp_to_domain(blend_, G(0), G(1)));
        },
        cos_theta, g1, g2, blend);
}

/// Schlick's approximation of Henyey–Greenstein (Blasi, Le Saëc & Schlick 1993), a cheaper
/// variant without the 3/2 power:
///   p(θ) = (1 − k²) / (4π (1 − k·cosθ)²)   [1/sr],   k = 1.55g − 0.55g³
/// with the usual fit of k to HG's g (not an exact match: Schlick's mean cosine is then 0.53
/// at g = 0.5, 0.97 at g = 0.9). It integrates to 1 for every |k| < 1.
/// Domain: cos_theta ∈ [−1, 1], g ∈ [−0.9, 0.9]. The fit is ill-conditioned toward |g| ≈ 0.938,
/// where k reaches 1 (above it k > 1 and the density is negative), and its peak is 66× HG's at
/// g = 15/16, so |g| is clamped to 0.9 (k = 0.994); use hg_phase for narrower lobes.
/// Stable form: 1 − |k| = (1 − |g|)(1 − 0.55|g|(1 + |g|)) (the fit's exact factorisation),
/// 1 − k·cosθ = (1 − |k|) + |k|(1 ∓ cosθ), a sum of non-negative terms as in hg_phase,
/// mirrored for g < 0. cosθ clamped to [−1, 1] (NaN → −1), NaN g → 0.
/// Against hg_phase (the approximation, not rounding): largest in the backward tail, 1.5 %
/// relative at g = 0.1, 23 % at 0.5, 89 % at 0.9 (`brume report --kernels`, docs/report.md).
/// Float error: 1.8e-6 relative (24 ulp) measured (docs/numerics.md).
/// GLSL: brume_hg_phase_schlick
template <class F>
F hg_phase_schlick(F cos_theta, F g) {
    return call_function<F, describe::hg_phase_schlick>([](F cos_theta_, F g_) {
        using G = decltype(g_);
        G c = clamp_to_domain(cos_theta_, G(-1), G(1));
        G abs_g = clamp_to_domain(abs(g_), G(0), G(0.9));
        G toward_peak = select(g_ < G(0), -c, c);
        G k = abs_g * (G(1.55) - G(0.55) * abs_g * abs_g);
        G one_minus_k = (G(1) - abs_g) * (G(1) - G(0.55) * abs_g * (G(1) + abs_g));
        G base = one_minus_k + k * (G(1) - toward_peak);
        return inv_four_pi<G>() * one_minus_k * (G(1) + k) / (base * base);
    }, cos_theta, g);
}

namespace detail {

/// Inverse CDF of HG for g ∈ [0, 1) at v ∈ [0, 1], as cosθ. Two algebraically equal forms:
///  classic:  cosθ = (1 + g² − s²)/(2g),  s = (1 − g²)/(1 − g + 2gv)
///  rational: cosθ = (μ + (g/2)(μ² + 3) + g²μ + (g³/2)(μ² − 1)) / (1 + gμ)²,  μ = 2v − 1.
/// The classic form divides by 2g (error ~ε/g as g → 0); the rational form has no 1/g and
/// reduces to μ at g = 0 (isotropic) but cancels near μ = −1 as g → 1. Each is used where it
/// is accurate; both agree to a few ulp at the switch, so the sampler is continuous in g.
template <class G>
G sample_hg_nonnegative(G g, G v) {
    G one_minus_g = G(1) - g;
    G denom = one_minus_g + G(2) * g * v;  // sum of non-negative terms: no cancellation
    G s = one_minus_g * (G(1) + g) / select(denom > G(0), denom, G(1));
    G classic = (G(1) + g * g - s * s) / (G(2) * select(g > G(0), g, G(1)));

    G mu = G(2) * v - G(1);
    G mu2 = mu * mu;
    G one_plus_g_mu = G(1) + g * mu;
    G numerator = mu + G(0.5) * g * (mu2 + G(3)) + g * g * mu + G(0.5) * g * g * g * (mu2 - G(1));
    G rational = numerator / (one_plus_g_mu * one_plus_g_mu);

    return select(g < G(0.25), rational, classic);
}

}  // namespace detail

/// Samples cosθ from HG by inversion: for u uniform in [0, 1), the returned cosθ has density
/// 2π·hg_phase(cosθ, g) on [−1, 1]; u → 1 gives cosθ → 1. Domain: g ∈ (−1, 1), u ∈ [0, 1];
/// outside it |g| is clamped to [0, 1 − 2^−p] and u to [0, 1] (NaN g: isotropic; NaN u: 0).
/// Negative g uses the mirror identity cosθ(g, u) = −cosθ(−g, 1 − u), so only g ≥ 0 needs a
/// stable form. No branch at small |g|: the rational form is exact at g = 0 (cosθ = 2u − 1).
/// The result is clamped to [−1, 1] against rounding.
/// Float error: 1.2e-6 absolute in cosθ (10 ulp of 1), largest for |g| just above ¼, measured
/// against the exact inverse CDF (docs/numerics.md).
/// GLSL: brume_sample_hg
template <class F>
F sample_hg(F g, F u) {
    return call_function<F, describe::sample_hg>([](F g_, F u_) {
        using G = decltype(g_);
        bool_t<G> backward = g_ < G(0);
        G u = clamp_to_domain(u_, G(0), G(1));
        G v = select(backward, G(1) - u, u);
        G c = detail::sample_hg_nonnegative(clamp_to_domain(abs(g_), G(0), largest_below_one<G>()), v);
        return clamp(select(backward, -c, c), G(-1), G(1));
    }, g, u);
}

/// Builds the unit direction at angle θ (given as cos_theta) from the unit `axis` and azimuth
/// φ = 2π·(u − ½) [rad], for u uniform in [0, 1): φ is uniform in [−π, π), the range in which
/// Vulkan bounds the error of sin and cos. With axis the incident propagation direction and
/// cos_theta from sample_hg, the result is a scattered propagation direction.
/// Basis: the branch-free orthonormal basis of Duff et al. (2017), which stays orthonormal for
/// axis = ±z and signed zeros. sinθ = sqrt((1 − cosθ)(1 + cosθ)), cancellation-free at ±1.
/// Domain: axis of unit length, cos_theta ∈ [−1, 1], u ∈ [0, 1]. cos_theta and u are clamped
/// (NaN cos_theta gives −1, NaN u gives 0); the axis is not renormalised: one a few ulp off
/// unit length gives a result off by as much (no NaN for any finite axis with |axis.z| ≤ 1 +
/// a few ulp, since the basis divides by sign(z) + z, whose magnitude is ≥ 1).
/// Float error: 4.3e-7 relative to the unit length (5 ulp), measured (docs/numerics.md).
/// GLSL: brume_direction_from_cos_theta
template <class F>
vec3<F> direction_from_cos_theta(const vec3<F>& axis, F cos_theta, F u) {
    F sign = select(axis.z < F(0), F(-1), F(1));
    F a = F(-1) / (sign + axis.z);
    F b = axis.x * axis.y * a;
    vec3<F> tangent(F(1) + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
    vec3<F> bitangent(b, sign + axis.y * axis.y * a, -axis.y);
    F c = clamp_to_domain(cos_theta, F(-1), F(1));
    F sin_theta = sqrt((F(1) - c) * (F(1) + c));  // both factors ≥ 0 once c is clamped
    // In [−π, π]: where GPU sin/cos precision is defined.
    F phi = two_pi<F>() * (clamp_to_domain(u, F(0), F(1)) - F(0.5));
    return tangent * (sin_theta * cos(phi)) + bitangent * (sin_theta * sin(phi)) + axis * c;
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

namespace describe {

// The float constant 1/(4π): its 0.43-ulp distance from 1/(4π) is the method term; no
// operation at run time.
struct isotropic_phase {
    static constexpr const char* name = "isotropic_phase";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        return {.tolerance = {kernel::flush_floor,
                              "the float constant 1/(4 pi): 0.43 ulp (method term)"}};
    }
    static void evaluate(auto& a) { a.out(brume::isotropic_phase<kernel::scalar_of<decltype(a)>>()); }
};

// base = (1−|g|)² + 2|g|(1 − s·cosθ), sums of non-negative terms (1 ulp per operation, no
// cancellation), base·sqrt(base) (sqrt inherited: 2-ulp inversesqrt and 2.5-ulp division), one
// 2.5-ulp division, three products: 8-26 ulp whatever g.
struct hg_phase {
    static constexpr const char* name = "hg_phase";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {real("cos_theta", uniform(-1, 1), domains::cos_theta_extremes()),
                           real("g", uniform(-0.9999, 0.9999), domains::asymmetry_extremes())},
                .tolerance = {flush_floor,
                              "1-ulp ops, sqrt ~4.5, division 2.5, no cancellation: 8-26 ulp "
                              "(median 16)"}};
    }
    static void evaluate(auto& a) {
        auto c = a.f();
        auto g = a.f();
        a.out(brume::hg_phase(c, g));
    }
};

// Two hg_phase and a mix.
struct dual_lobe_hg_phase {
    static constexpr const char* name = "dual_lobe_hg_phase";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        using domains::one_minus_1e7;
        kernel::description d{
            .params = {real("cos_theta", uniform(-1, 1), domains::cos_theta_extremes()),
                       real("g1", uniform(-0.9999, 0.9999), domains::asymmetry_extremes()),
                       real("g2", uniform(-0.9999, 0.9999), domains::asymmetry_extremes()),
                       real("blend", uniform(0, 1), {0.0f, 1.0f, 0.5f})},
            .tolerance = {flush_floor, "two hg_phase + mix (x(1-a) + y a): 11-29 ulp (median 18)"}};
        for (float c : {1.0f, -1.0f, one_minus_1e7, -one_minus_1e7})
            for (float w : {0.0f, 0.3f, 1.0f}) {
                d.cases.push_back({c, 0.9999f, -0.9999f, w});
                d.cases.push_back({c, -0.9999f, 0.9999f, w});
            }
        return d;
    }
    static void evaluate(auto& a) {
        auto c = a.f();
        auto g1 = a.f();
        auto g2 = a.f();
        auto w = a.f();
        a.out(brume::dual_lobe_hg_phase(c, g1, g2, w));
    }
};

// One sum of non-negative terms, a square, a 2.5-ulp division and a few products; the fit's
// factor 1 − 0.55|g|(1 + |g|) cancels toward |g| = 0.9 (where it is 0.0595).
struct hg_phase_schlick {
    static constexpr const char* name = "hg_phase_schlick";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {real("cos_theta", uniform(-1, 1), domains::cos_theta_extremes()),
                           real("g", uniform(-0.9, 0.9),
                                {0.9f, -0.9f, 0.5f, -0.5f, 0.0f, -0.0f, 1e-4f, -1e-4f})},
                .tolerance = {flush_floor,
                              "1-ulp ops, square, division 2.5; 1 - 0.55|g|(1+|g|) cancels "
                              "toward |g| = 0.9"}};
    }
    static void evaluate(auto& a) {
        auto c = a.f();
        auto g = a.f();
        a.out(brume::hg_phase_schlick(c, g));
    }
};

// The inverse CDF cancels (1 + g² − s² in the classic form, the numerator of the rational one
// near μ = −1); the bound is absolute-like near cosθ = 0, hence large in ulps of small results.
struct sample_hg {
    static constexpr const char* name = "sample_hg";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        using domains::below_one;
        return {.params = {real("g", uniform(-0.9999, 0.9999), domains::asymmetry_extremes()),
                           real("u", uniform(0, 1),
                                {0.0f, 1.0f, 0.5f, 1e-7f, below_one, 0.25f, 0.75f})},
                .tolerance = {flush_floor,
                              "cancelling inverse CDF: median 12 ulp, ~ulp(1) absolute near 0"}};
    }
    static void evaluate(auto& a) {
        auto g = a.f();
        auto u = a.f();
        a.out(brume::sample_hg(g, u));
    }
};

// sin(φ) and cos(φ), φ = 2π(u − ½), at 2^-11 absolute (the assumed rule, precision_rules::sin_cos_abs of
// conformance/tolerances.hpp) times sinθ dominate: ~8000 ulp of a unit component.
struct direction_from_cos_theta {
    static constexpr const char* name = "direction_from_cos_theta";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using domains::below_one;
        return {.params = {vector3("axis", unit_vector(),
                                   {{0.0f, 0.0f, 1.0f},
                                    {0.0f, 0.0f, -1.0f},
                                    {0.0f, -0.0f, 1.0f},
                                    {-0.0f, 0.0f, -1.0f},
                                    {1.0f, 0.0f, 0.0f},
                                    {0.0f, 1.0f, 0.0f},
                                    normalized(1e-4, 0, -1),
                                    normalized(0.6, 0, 0.8)}),
                           real("cos_theta", uniform(-1, 1), domains::cos_theta_extremes()),
                           real("u", uniform(0, 1), {0.0f, 0.25f, 0.5f, 0.75f, below_one})},
                .tolerance = {flush_floor,
                              "sin/cos 2^-11 absolute x sin(theta): median 8.2e3 ulp"}};
    }
    static void evaluate(auto& a) {
        auto axis = a.v3();
        auto c = a.f();
        auto u = a.f();
        a.out(brume::direction_from_cos_theta(axis, c, u));
    }
};

}  // namespace describe

using phase_kernels =
    kernel::list<describe::isotropic_phase, describe::hg_phase, describe::dual_lobe_hg_phase,
                 describe::hg_phase_schlick, describe::sample_hg,
                 describe::direction_from_cos_theta>;

}  // namespace brume
