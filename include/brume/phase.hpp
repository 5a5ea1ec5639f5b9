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
    return call_function<F, describe::hg_phase>(
        [](F cos_theta_, F g_) {
            using G = decltype(g_);
            G c = clamp_to_domain(cos_theta_, G(-1), G(1));
            G abs_g = clamp_to_domain(abs(g_), G(0), largest_below_one<G>());
            // cosθ measured toward the lobe's peak: +cosθ for g ≥ 0, −cosθ for g < 0.
            G toward_peak = select(g_ < G(0), -c, c);
            G one_minus_g = G(1) - abs_g;
            G base = one_minus_g * one_minus_g + G(2) * abs_g * (G(1) - toward_peak);
            return inv_four_pi<G>() * one_minus_g * (G(1) + abs_g) / (base * sqrt(base));
        },
        cos_theta, g);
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
    return call_function<F, describe::hg_phase_schlick>(
        [](F cos_theta_, F g_) {
            using G = decltype(g_);
            G c = clamp_to_domain(cos_theta_, G(-1), G(1));
            G abs_g = clamp_to_domain(abs(g_), G(0), G(0.9));
            G toward_peak = select(g_ < G(0), -c, c);
            G k = abs_g * (G(1.55) - G(0.55) * abs_g * abs_g);
            G one_minus_k = (G(1) - abs_g) * (G(1) - G(0.55) * abs_g * (G(1) + abs_g));
            G base = one_minus_k + k * (G(1) - toward_peak);
            return inv_four_pi<G>() * one_minus_k * (G(1) + k) / (base * base);
        },
        cos_theta, g);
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
    return call_function<F, describe::sample_hg>(
        [](F g_, F u_) {
            using G = decltype(g_);
            bool_t<G> backward = g_ < G(0);
            G u = clamp_to_domain(u_, G(0), G(1));
            G v = select(backward, G(1) - u, u);
            G c = detail::sample_hg_nonnegative(
                clamp_to_domain(abs(g_), G(0), largest_below_one<G>()), v);
            return clamp(select(backward, -c, c), G(-1), G(1));
        },
        g, u);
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

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

inline constexpr ld ref_inv_four_pi = 0.0795774715459476678844418816862571810L;

/// HG with its base written as (g − cosθ)² + (1 − cosθ)(1 + cosθ) = 1 + g² − 2g·cosθ: both
/// terms are non-negative, so it has no cancellation for either sign of g (the naive
/// 1 + g² − 2g·cosθ in long double would lose ~27 of its 64 bits at g = 0.9999, cosθ → 1:
/// enough for float inputs, not for double).
inline ld ref_hg(ld c, ld g) {
    const ld base = (g - c) * (g - c) + (1 - c) * (1 + c);
    return ref_inv_four_pi * (1 - g) * (1 + g) / (base * std::sqrt(base));
}

/// HG cumulative distribution P(cosθ ≤ c) in closed form without the 1/g of the textbook
/// (1 − g²)/(2g)·(b^(−1/2) − 1/(1 + g)): P = (1 − g)(1 + c) / (√b (1 + g + √b)), b the HG base.
inline ld ref_hg_cdf(ld c, ld g) {
    const ld base =
        g >= 0 ? (1 - g) * (1 - g) + 2 * g * (1 - c) : (1 + g) * (1 + g) - 2 * g * (1 + c);
    const ld root = std::sqrt(base);
    return (1 - g) * (1 + c) / (root * (1 + g + root));
}

/// cosθ with P(cosθ) = u: the classic inverse CDF (1 + g² − s²)/(2g), s = (1 − g²)/(1 − g + 2gu)
/// (isotropic 2u − 1 as the start for |g| < 1e-3, where the classic form loses ε/g), refined by
/// Newton steps on the closed-form CDF; for u > 1/2 the equation is solved as
/// Q(c) = 1 − u with the complementary CDF Q_g(c) = P_{−g}(−c), so that u near 1 keeps its
/// precision. Accurate to a few long-double ulp of cosθ (far below double's).
inline ld ref_sample_hg(ld g, ld u) {
    ld c = 2 * u - 1;
    if (std::fabs(g) >= 1e-3L) {
        const ld s = (1 - g * g) / (1 - g + 2 * g * u);
        c = (1 + g * g - s * s) / (2 * g);
    }
    for (int k = 0; k < 4; ++k) {
        c = std::clamp(c, ld(-1), ld(1));
        const ld residual = u <= 0.5L ? ref_hg_cdf(c, g) - u : (1 - u) - ref_hg_cdf(-c, -g);
        const ld base = (g - c) * (g - c) + (1 - c) * (1 + c);
        const ld density = (1 - g) * (1 + g) / (2 * base * std::sqrt(base));  // dP/dc
        c -= residual / density;
    }
    return std::clamp(c, ld(-1), ld(1));
}

template <class F>
std::vector<record> samples_hg_phase() {
    std::vector<record> out;
    source rng(404);
    const std::vector<F> cs = cos_grid<F>(rng);
    for (F g : g_grid<F>())
        for (F c : cs) out.push_back(make_record(c, g));
    for (int k = 0; k < 400000; ++k) {
        const F g = random_g<F>(rng);
        const F c = random_cos<F>(rng);
        out.push_back(make_record(c, g));
    }
    return out;
}

template <class F>
std::vector<record> samples_dual_lobe_hg_phase() {
    std::vector<record> out;
    source rng(505);
    const std::vector<F> cs = cos_grid<F>(rng);
    for (int k = 0; k < 60; ++k) {
        const F g1 = F(1 - rng.log_uniform(1e-4L, 1));
        const F g2 = F(-(1 - rng.log_uniform(1e-4L, 1)));
        const F w = k == 0 ? F(0) : k == 1 ? F(1) : F(rng.uniform());
        for (F c : cs) out.push_back(make_record(c, g1, g2, w));
    }
    for (int k = 0; k < 100000; ++k) {
        const F c = random_cos<F>(rng);
        const F g1 = F(std::fabs(ld(random_g<F>(rng))));
        const F g2 = F(-std::fabs(ld(random_g<F>(rng))));
        const F w = F(rng.uniform());
        out.push_back(make_record(c, g1, g2, w));
    }
    return out;
}

template <class F>
std::vector<record> samples_sample_hg() {
    std::vector<record> out;
    source rng(606);
    std::vector<F> gs = g_grid<F>();
    // Either side of the switch between the rational and the classic form at |g| = 1/4.
    for (F s : {F(1), F(-1)}) {
        gs.push_back(s * F(0.25));
        gs.push_back(s * std::nextafter(F(0.25), F(0)));
        gs.push_back(s * std::nextafter(F(0.25), F(1)));
    }
    std::vector<F> us{F(0), F(0.5), F(1)};
    for (int j : near_one_exponents<F>()) {
        us.push_back(F(std::ldexp(ld(1), -j)));
        us.push_back(F(1 - std::ldexp(ld(1), -j)));
    }
    for (int k = 0; k < 100; ++k) us.push_back(F(rng.uniform()));
    for (F g : gs)
        for (F u : us) out.push_back(make_record(g, u));
    // The worst inputs of a denser sweep (2.4e7 samples with |g| in [1/4, 0.32] and u near 0 or
    // 1, run once offline): the error peaks there at ~10 ulp of 1, which 3e5 random samples miss.
    for (auto [g, u] :
         {std::pair{-0.254309356f, 0.999996781f}, std::pair{-0.251699269f, 0.999999583f},
          std::pair{0.264333189f, 1.22301908e-05f}})
        out.push_back(make_record(F(g), F(u)));
    // Random: half of the g in ±[1/4, 0.27], just above the switch to the classic form, whose
    // error (≈ ε/g) is largest there.
    for (int k = 0; k < 300000; ++k) {
        F g;
        if (k % 2 == 0) {
            const ld sign = rng.pick(2) ? 1 : -1;
            g = F(sign * rng.uniform(0.25L, 0.27L));
        } else {
            g = random_g<F>(rng);
        }
        const F u = random_u<F>(rng);
        out.push_back(make_record(g, u));
    }
    return out;
}

template <class F>
std::vector<record> samples_direction_from_cos_theta() {
    std::vector<record> out;
    source rng(707);
    std::vector<glm::vec<3, F>> axes{{1, 0, 0},
                                     {-1, 0, 0},
                                     {0, 1, 0},
                                     {0, -1, 0},
                                     {0, 0, 1},
                                     {0, 0, -1},
                                     {F(-0.0), F(-0.0), F(-1)},
                                     {F(0), F(0), F(-0.0)}};
    // Near ±z, where a basis built from 1/(1 + z) would fail for z → −1.
    for (int j : near_one_exponents<F>()) {
        const ld z = 1 - std::ldexp(ld(1), -j), r = std::sqrt(1 - z * z);
        axes.push_back({F(r * 0.6L), F(r * 0.8L), F(-z)});
        axes.push_back({F(r * 0.8L), F(-r * 0.6L), F(z)});
    }
    while (axes.size() < 200) axes.push_back(random_unit<F>(rng));
    const std::vector<F> cs = cos_grid<F>(rng);
    for (const auto& axis : axes)
        for (int k = 0; k < 50; ++k) {
            const F c = cs[std::size_t(rng.pick(int(cs.size())))];
            out.push_back(make_record(axis, c, F(rng.uniform())));
        }
    // 1800 further random axes, half of the cosines random.
    for (int a = 0; a < 1800; ++a) {
        const glm::vec<3, F> axis = random_unit<F>(rng);
        for (int k = 0; k < 50; ++k) {
            const F c = k % 2 ? cs[std::size_t(rng.pick(int(cs.size())))] : random_cos<F>(rng);
            out.push_back(make_record(axis, c, F(rng.uniform())));
        }
    }
    return out;
}

}  // namespace kernel::numerics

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
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "the constant 1/(4π) rounded once",
                .reference = "1/(4π)",
                .ref = [](const record&) { return one(ref_inv_four_pi); }};
    }
    static void evaluate(auto& a) {
        a.out(brume::isotropic_phase<kernel::scalar_of<decltype(a)>>());
    }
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
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {
            .domain =
                "g ∈ ±[0, 0.9999] (81 values of 1 − \\|g\\| log-spaced), cosθ ∈ ±1, ±(1 − 2^−j), "
                "100 uniform",
            .stable_form = "base (1 − \\|g\\|)² + 2\\|g\\|(1 ∓ cosθ), mirrored for g < 0",
            .reference = "(1 − g)(1 + g)/(4π b^(3/2)), b = (g − cosθ)² + (1 − cosθ)(1 + cosθ)",
            .extra = in_both([]<class F>() { return samples_hg_phase<F>(); }),
            .ref = [](const record& r) { return one(ref_hg(ld(r[0]), ld(r[1]))); }};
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
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "g1 ∈ [0, 0.9999], g2 ∈ [−0.9999, 0], blend ∈ [0, 1], cosθ as hg_phase",
                .stable_form = "mix of two stable HG lobes",
                .reference = "(1 − w)·HG(g1) + w·HG(g2), HG as above",
                .extra = in_both([]<class F>() { return samples_dual_lobe_hg_phase<F>(); }),
                .ref = [](const record& r) {
                    const ld c = ld(r[0]), w = std::clamp(ld(r[3]), ld(0), ld(1));
                    return one((1 - w) * ref_hg(c, ld(r[1])) + w * ref_hg(c, ld(r[2])));
                }};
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
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "g and cosθ as hg_phase (\\|g\\| > 0.9 clamped)",
                .stable_form =
                    "1 − k = (1 − \\|g\\|)(1 − 0.55\\|g\\|(1 + \\|g\\|)), base (1 − \\|k\\|) + "
                    "\\|k\\|(1 ∓ cosθ)",
                .extra = in_both([]<class F>() { return samples_hg_phase<F>(); }),
                .stands_in_for = {"hg_phase", "g", 0.9}};  // Schlick's domain: |g| <= 0.9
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
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {
            .domain = "g as hg_phase and ±1/4 ± 1 ulp, u ∈ {0, ½, 1, 2^−j, 1 − 2^−j} ∪ 100 uniform",
            .stable_form =
                "rational inverse CDF (no 1/g) for \\|g\\| < 1/4, classic above; mirror for g < 0",
            .reference = "classic inverse CDF, Newton-refined on the closed-form CDF",
            .relative_to = "1 (cosθ)",
            .extra = in_both([]<class F>() { return samples_sample_hg<F>(); }),
            .ref = [](const record& r) { return one(ref_sample_hg(ld(r[0]), ld(r[1]))); },
            .how = measure::absolute,
            .lo = -1,
            .hi = 1};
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
        return {
            .params = {vector3("axis", unit_vector(),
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
            .tolerance = {flush_floor, "sin/cos 2^-11 absolute x sin(theta): median 8.2e3 ulp"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "axis: ±x, ±y, ±z, ±0, near ±z, random; cosθ as hg_phase; u ∈ [0, 1)",
                .stable_form = "Duff et al. branch-free basis; sinθ = √((1 − c)(1 + c))",
                .extra = in_both([]<class F>() { return samples_direction_from_cos_theta<F>(); }),
                .lo = -signed_range};
    }
    static void evaluate(auto& a) {
        auto axis = a.v3();
        auto c = a.f();
        auto u = a.f();
        a.out(brume::direction_from_cos_theta(axis, c, u));
    }
};

}  // namespace describe

using phase_kernels = kernel::list<describe::isotropic_phase, describe::hg_phase,
                                   describe::dual_lobe_hg_phase, describe::hg_phase_schlick,
                                   describe::sample_hg, describe::direction_from_cos_theta>;

}  // namespace brume
