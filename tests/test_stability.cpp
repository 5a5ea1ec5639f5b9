// Stiff and extreme inputs: every kernel stays finite and non-negative (cosθ from sample_hg in
// [−1, 1]) and within a stated relative error of a long-double reference evaluated on the same
// F inputs (cast up exactly). References are those of brume/conformance/numerics.hpp (the
// brume-numerics tool): −expm1l, expl, a cancellation-free HG in long double, the HG inverse
// CDF refined on the closed-form CDF, Planck with expm1l, and the long-double instantiation of
// the march.
//
// Error measure (as in docs/numerics.md): rel = |f − r| / max(|r|, N), N the smallest normal of
// F, so a result that underflows counts by its absolute error against N. ε is the machine
// epsilon of F (1.19e-7 float, 2.22e-16 double). Each bound below states the value measured on
// Debian 12 / g++ 12.2 / glibc 2.36, x86-64, -O2 and -O0 alike (the bounds leave ~1.5–3× room).
#include <doctest/doctest.h>

#include <brume/conformance/numerics.hpp>

#include <brume/brume.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace {

using ld = long double;
namespace nm = brume_numerics;

template <class F>
constexpr ld eps() {
    return ld(std::numeric_limits<F>::epsilon());
}

/// |got − ref| / max(|ref|, smallest normal of F).
template <class F>
ld rel_error(F got, ld ref) {
    if (ld(got) == ref) return 0;
    return std::fabs(ld(got) - ref) / std::max(std::fabs(ref), ld(std::numeric_limits<F>::min()));
}

/// Largest component error relative to the largest reference component.
template <class F>
ld rel_error(const glm::vec<3, F>& got, const glm::vec<3, ld>& ref) {
    const ld scale = std::max(
        {std::fabs(ref.x), std::fabs(ref.y), std::fabs(ref.z), ld(std::numeric_limits<F>::min())});
    ld e = 0;
    for (int i = 0; i < 3; ++i) e = std::max(e, std::fabs(ld(got[i]) - ref[i]) / scale);
    return e;
}

template <class F>
bool finite_non_negative(F v) {
    return std::isfinite(v) && v >= F(0);
}

template <class F>
bool finite_non_negative(const glm::vec<3, F>& v) {
    return finite_non_negative(v.x) && finite_non_negative(v.y) && finite_non_negative(v.z);
}

/// σt·dt from 1e-12 to 1e6, 8 values per decade, each split three ways into σt and dt.
template <class F>
std::vector<std::pair<F, F>> stiff_steps() {
    std::vector<std::pair<F, F>> out;
    for (int k = 0; k <= 18 * 8; ++k) {
        const ld x = std::pow(ld(10), ld(-12) + ld(k) / 8);
        for (ld dt : {1e-3L, 1.0L, 1e3L}) out.push_back({F(x / dt), F(dt)});
    }
    return out;
}

/// g from −0.9999 to 0.9999: 0, ±1e-6, ±1e-3, ±0.25, and 1 − |g| log-spaced in [1e-4, 1].
template <class F>
std::vector<F> extreme_g() {
    std::vector<F> g{F(0), F(1e-6L), F(-1e-6L), F(1e-3L), F(-1e-3L), F(0.25), F(-0.25)};
    for (int k = 0; k <= 16; ++k) {
        const ld a = std::pow(ld(10), -ld(k) / 4);  // 1 … 1e-4
        g.push_back(F(1 - a));
        g.push_back(F(-(1 - a)));
    }
    return g;
}

/// cosθ at ±1, the four F values next to ±1, and 1 − δ for δ ∈ {1e-7, 5e-8, 1e-8} (each
/// rounded to F: in float 1 − 5e-8 and 1 − 1e-8 round to 1 − 2^-24 and 1), plus 0 and ±½.
template <class F>
std::vector<F> extreme_cos() {
    std::vector<F> c{F(0), F(0.5), F(-0.5)};
    for (F s : {F(1), F(-1)}) {
        F v = s;
        for (int k = 0; k < 5; ++k) {
            c.push_back(v);
            v = std::nextafter(v, F(0));
        }
        for (ld d : {1e-7L, 5e-8L, 1e-8L}) c.push_back(F(ld(s) * (1 - d)));
    }
    return c;
}

}  // namespace

// ---- optical depth from 1e-12 to 1e6 ------------------------------------------------------------

TEST_CASE_TEMPLATE(
    "transmittance and its building blocks stay accurate for sigma_t*dt from 1e-12 to 1e6", F,
    float, double) {
    ld worst_t = 0, worst_ome = 0, worst_omex = 0;
    for (auto [sigma_t, dt] : stiff_steps<F>()) {
        const ld tau = ld(sigma_t) * ld(dt);
        INFO("sigma_t = ", sigma_t, ", dt = ", dt);

        const F t = brume::transmittance(sigma_t, dt);
        CHECK(finite_non_negative(t));
        CHECK(t <= F(1));
        // exp of the rounded product: |Δτ| ≤ τ·ε/2 becomes a relative error τ·ε/2, plus exp's.
        worst_t = std::max(worst_t, rel_error(t, std::exp(-tau)) / (eps<F>() * (1 + tau)));

        const F x = sigma_t * dt;  // the kernels below take the optical depth itself
        const F a = brume::one_minus_exp(x);
        const F b = brume::one_minus_exp_over_x(x);
        CHECK(finite_non_negative(a));
        CHECK(finite_non_negative(b));
        CHECK(a <= F(1));
        CHECK(b <= F(1));
        worst_ome = std::max(worst_ome, rel_error(a, nm::ref_one_minus_exp(ld(x))) / eps<F>());
        worst_omex =
            std::max(worst_omex, rel_error(b, nm::ref_one_minus_exp_over_x(ld(x))) / eps<F>());
    }
    // Measured: transmittance 0.38 (float), 0.36 (double) × ε(1 + τ); one_minus_exp 0.56 ε
    // (float), 0.54 ε (double); one_minus_exp_over_x 0.61 ε, 0.49 ε.
    CHECK(worst_t <= 1.0L);
    CHECK(worst_ome <= 1.5L);
    CHECK(worst_omex <= 1.5L);
}

TEST_CASE_TEMPLATE(
    "one energy-conserving march step stays accurate for sigma_t*dt from 1e-12 to 1e6", F, float,
    double) {
    // One step through a homogeneous, purely scattering slab (σa = 0, so σt = σs exactly) with
    // unit in-scattered radiance S: L = S·σs·dt·(1 − e^(−σt·dt))/(σt·dt) = 1 − e^(−σt·dt),
    // T = e^(−σt·dt). Reference: the same expressions in long double on the same σt, dt.
    using V = glm::vec<3, F>;
    ld worst_l = 0, worst_t = 0;
    for (auto [sigma_t, dt] : stiff_steps<F>()) {
        INFO("sigma_t = ", sigma_t, ", dt = ", dt);
        const brume::ray<F> r{V(F(0)), V(F(0), F(0), F(1))};
        const brume::march_settings<F> settings{1, F(0.5), F(0)};
        const auto res = brume::march(
            r, F(0), dt, settings,
            [&](const V&) {
                return brume::medium_sample<F>{F(0), sigma_t, V(F(0))};
            },
            [](const V&) { return V(F(1)); });
        const ld tau = ld(sigma_t) * ld(dt);
        const ld l_ref = ld(sigma_t) * ld(dt) * nm::ref_one_minus_exp_over_x(tau);
        CHECK(finite_non_negative(res.radiance));
        CHECK(finite_non_negative(res.transmittance));
        // Energy: a step never emits more than the layer can (S·σs/σt = 1), even at τ = 1e6.
        // (Up to rounding: σs·dt·fl(1/fl(σt·dt)) can exceed 1 by an ulp at large τ.)
        CHECK(res.radiance.x <= F(1) + F(2) * std::numeric_limits<F>::epsilon());
        CHECK(res.radiance.x + res.transmittance <=
              F(1) + F(4) * std::numeric_limits<F>::epsilon());
        worst_l = std::max(worst_l, rel_error(res.radiance.x, l_ref) / eps<F>());
        worst_t = std::max(worst_t,
                           rel_error(res.transmittance, std::exp(-tau)) / (eps<F>() * (1 + tau)));
    }
    // Measured: radiance 1.00 ε (float), 1.00 ε (double); transmittance 0.38, 0.36 × ε(1 + τ).
    CHECK(worst_l <= 2.5L);
    CHECK(worst_t <= 1.0L);
}

// ---- Henyey–Greenstein at g → ±1 and cosθ → ±1 --------------------------------------------------

TEST_CASE_TEMPLATE(
    "hg_phase and dual_lobe_hg_phase stay accurate for g to 0.9999 and cos_theta at +-1", F, float,
    double) {
    ld worst_hg = 0, worst_dual = 0;
    const std::vector<F> gs = extreme_g<F>();
    for (F g : gs)
        for (F c : extreme_cos<F>()) {
            INFO("g = ", g, ", cos_theta = ", c);
            const F p = brume::hg_phase(c, g);
            CHECK(finite_non_negative(p));
            worst_hg = std::max(worst_hg, rel_error(p, nm::ref_hg(ld(c), ld(g))) / eps<F>());
            for (F g2 : gs) {
                if (!(g > F(0) && g2 < F(0))) continue;  // forward lobe + back lobe
                for (F w : {F(0), F(0.3), F(1)}) {
                    const F q = brume::dual_lobe_hg_phase(c, g, g2, w);
                    CHECK(finite_non_negative(q));
                    const ld ref =
                        (1 - ld(w)) * nm::ref_hg(ld(c), ld(g)) + ld(w) * nm::ref_hg(ld(c), ld(g2));
                    worst_dual = std::max(worst_dual, rel_error(q, ref) / eps<F>());
                }
            }
        }
    // Measured: hg_phase 1.8 ε (float), 2.2 ε (double); dual lobe 2.3 ε, 2.3 ε.
    CHECK(worst_hg <= 5.0L);
    CHECK(worst_dual <= 5.0L);
}

TEST_CASE_TEMPLATE("sample_hg stays in [-1, 1] and accurate for g to 0.9999 and u at 0 and 1", F,
                   float, double) {
    std::vector<F> us{F(0),
                      F(1),
                      F(0.5),
                      std::numeric_limits<F>::denorm_min(),
                      std::numeric_limits<F>::min(),
                      F(1e-30L),
                      F(1e-7L)};
    for (F u = F(1), k = F(0); k < F(5); k += F(1)) us.push_back(u = std::nextafter(u, F(0)));
    nm::source rng(77);
    for (int k = 0; k < 40; ++k) us.push_back(F(rng.uniform()));
    ld worst = 0;
    for (F g : extreme_g<F>())
        for (F u : us) {
            INFO("g = ", g, ", u = ", u);
            const F c = brume::sample_hg(g, u);
            CHECK(std::isfinite(c));
            CHECK(c >= F(-1));
            CHECK(c <= F(1));
            // Absolute error in cosθ (the sample spans [−1, 1] and crosses 0).
            worst = std::max(worst, std::fabs(ld(c) - nm::ref_sample_hg(ld(g), ld(u))) / eps<F>());
        }
    // Measured: 4.2 ε (float), 4.4 ε (double) absolute (near cosθ = −1 at large g, where the
    // classic inverse CDF subtracts s² ≈ (1 + g)² from 1 + g²).
    CHECK(worst <= 8.0L);
}

// ---- thermal emission from 1 K to 1e7 K ---------------------------------------------------------

TEST_CASE_TEMPLATE("planck and the blackbody kernels stay finite and accurate from 1 K to 1e7 K", F,
                   float, double) {
    ld worst_planck = 0, worst_xyz = 0, worst_rgb = 0, worst_lum = 0;
    for (int k = 0; k <= 7 * 20; ++k) {
        const F t = F(std::pow(ld(10), ld(k) / 20));  // 1 K … 1e7 K
        INFO("T = ", t);
        for (F lambda : {F(360), F(550), F(830)}) {
            INFO("lambda = ", lambda);
            const F b = brume::planck(lambda, t);
            CHECK(finite_non_negative(b));
            // x = c2/(λT) is the condition number of e^(−x); it carries ~1.5 ulp from two
            // divisions, so the relative error grows as ~1.5·x·ε/2.
            const ld x = nm::c2_nm / (ld(lambda) * ld(t));
            worst_planck = std::max(worst_planck, rel_error(b, nm::ref_planck(ld(lambda), ld(t))) /
                                                      (eps<F>() * (2 + x)));
        }
        const auto xyz = brume::blackbody_xyz(t);
        CHECK(finite_non_negative(xyz));
        CHECK(xyz.y == F(1));
        worst_xyz = std::max(worst_xyz, rel_error(xyz, nm::ref_xyz(ld(t))) / eps<F>());

        const auto rgb = brume::blackbody_rgb(t);
        CHECK(finite_non_negative(rgb));
        worst_rgb = std::max(worst_rgb, rel_error(rgb, nm::ref_rgb(ld(t))) / eps<F>());

        const F lum = brume::blackbody_luminance(t);
        CHECK(finite_non_negative(lum));
        // Bounded through the argument at 830 nm (the smallest of the 95): the dominant bands
        // (where B·ȳ peaks) sit at shorter λ, hence the factor 4 below.
        const ld x830 = nm::c2_nm / (830 * ld(t));
        worst_lum =
            std::max(worst_lum, rel_error(lum, nm::ref_luminance(ld(t))) / (eps<F>() * (2 + x830)));
    }
    // Measured: planck 0.88 (float), 1.08 (double) × ε(2 + x); blackbody_xyz 4.6 ε, 5.7 ε;
    // blackbody_rgb 8.7 ε, 15.9 ε (largest component); blackbody_luminance 2.1, 1.3 × ε(2 + x₈₃₀).
    CHECK(worst_planck <= 2.0L);
    CHECK(worst_xyz <= 12.0L);
    CHECK(worst_rgb <= 32.0L);
    CHECK(worst_lum <= 4.0L);
}

// ---- 1e5 and 1e6 march steps --------------------------------------------------------------------

namespace {

/// Inputs of the long march, all exactly representable in float, so that the float and double
/// runs see the same values and share one long-double reference.
struct long_march_inputs {
    static constexpr int shadow_steps = 4;
    template <class G>
    static glm::vec<3, G> view_direction() {
        return {G(0.0625), G(-0.03125), G(0.99755859375)};
    }
    template <class G>
    static glm::vec<3, G> to_light() {
        return {G(0.359375), G(0.5), G(0.787109375)};
    }
    static constexpr double hg_g = 0.75, sigma_a = 0.375, sigma_s = 1.125;  // albedo 0.75

    template <class G>
    static brume::march_result<G> run(int steps) {
        using V = glm::vec<3, G>;
        const brume::ray<G> view{V(G(-0.3125), G(0.1875), G(-3)), view_direction<G>()};
        const brume::march_settings<G> settings{steps, G(0.5), G(0)};
        const brume::density_medium<G> medium{G(sigma_a), G(sigma_s), G(hg_g), shadow_steps};
        const brume::directional_light<G> light{to_light<G>(), V(G(1), G(0.875), G(0.75))};
        return brume::march_density_box(view, V(G(-1)), V(G(1)), settings, medium, light,
                                        [](const V& p) { return nm::field(p); });
    }
};

const brume::march_result<ld>& long_march_reference(int steps) {
    static const brume::march_result<ld> ref5 = long_march_inputs::run<ld>(100000);
    static const brume::march_result<ld> ref6 = long_march_inputs::run<ld>(1000000);
    return steps == 100000 ? ref5 : ref6;
}

}  // namespace

TEST_CASE_TEMPLATE("1e5 and 1e6 march steps with 4 shadow steps each stay finite and accurate", F,
                   float, double) {
    for (int steps : {100000, 1000000}) {
        const auto res = long_march_inputs::run<F>(steps);
        const auto& ref = long_march_reference(steps);
        INFO("steps = ", steps, "; radiance = ", res.radiance.x, ", ", res.radiance.y, ", ",
             res.radiance.z, "; transmittance = ", res.transmittance);
        CHECK(finite_non_negative(res.radiance));
        CHECK(finite_non_negative(res.transmittance));
        CHECK(res.transmittance <= F(1));
        // The ray really crosses the box: optical depth of a few units.
        CHECK(ref.transmittance > 0.005L);
        CHECK(ref.transmittance < 0.5L);
        // Energy: with shadow ≤ 1 and albedo ω = σs/σt, Σ T_i·(1 − e^(−σt_i·dt)) telescopes to
        // 1 − T, so L ≤ E·p·ω·(1 − T) per channel.
        using in = long_march_inputs;
        const F p =
            brume::hg_phase(glm::dot(in::to_light<F>(), in::view_direction<F>()), F(in::hg_g));
        const F albedo = F(in::sigma_s / (in::sigma_a + in::sigma_s));
        const F bound = p * albedo * (F(1) - res.transmittance);  // irradiance 1 in the red channel
        CHECK(res.radiance.x <= bound * (F(1) + F(1e-3)));
        // Error: τ and L are compensated sums (march.hpp), so the step count adds nothing
        // measurable. Measured at 1e5 and at 1e6 steps alike: radiance 5.2e-8 (float), 5.8e-16
        // (double) relative to the largest component; transmittance 1.6e-7 (float), 4.3e-16
        // (double). With plain running sums it was 3.0e-6 and 7.7e-6 (float) at 1e5 steps.
        const ld tol_l = std::is_same_v<F, float> ? 1.5e-7L : 2e-15L;
        const ld tol_t = std::is_same_v<F, float> ? 5e-7L : 1.5e-15L;
        CHECK(rel_error(res.radiance, ref.radiance) <= tol_l);
        CHECK(rel_error(res.transmittance, ref.transmittance) <= tol_t);
    }
}
