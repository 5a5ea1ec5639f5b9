// Phase functions, HG sampling and the scattered-direction frame (brume/phase.hpp).
//
// Convention under test (brume/phase.hpp): cos_theta is the cosine between the incident and
// the scattered propagation directions; g > 0 peaks at cos_theta = 1 and E[cos_theta] = g.
//
// Measured on Debian 12 / g++ 12.2 / glibc 2.36 x86-64, -O2 (asserted bounds leave room):
//   normalisation 2π∫p dcosθ − 1, g in [−0.99, 0.99]: |.| ≤ 7.2e-8 (float kernel), ≤ 1.1e-11
//     (double); mean cosine − g: ≤ 5.9e-8 float, ≤ 1.1e-11 double.
//   hg_phase relative error vs long double, |g| ≤ 0.9999, cosθ at ±1, near ±1 and on a grid:
//     max 3.1e-7 (float), 5.1e-16 (double). The naive float formula is 0.10 off at g = 0.999,
//     cosθ = 1, and returns +inf at g = 0.9999.
//   sample_hg chi-square (49 dof), 200000 samples: 39.3 ... 61.3 over the seven g (float and
//     double within 0.7 of each other: both use the same 64-bit draws).
//   sample_hg vs the exact inverse CDF: ≤ 7.5e-7 absolute (float), ≤ 1.2e-15 (double);
//     jump across the switch at |g| = 0.25 and near g = 0: ≤ 8.3e-7 float, ≤ 1.6e-15 double.
#include <doctest/doctest.h>

#include <brume/phase.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

using ld = long double;
constexpr ld pi_ld = 3.141592653589793238462643383279502884L;

template <class F>
constexpr ld eps() {
    return ld(std::numeric_limits<F>::epsilon());
}

/// Uniform in [0, 1) from the top 24 (float) or 53 (double) bits of one 64-bit draw; portable,
/// unlike std::uniform_real_distribution.
template <class F>
F uniform01(std::mt19937_64& rng) {
    constexpr int bits = std::numeric_limits<F>::digits;
    return F(rng() >> (64 - bits)) * F(std::ldexp(1.0, -bits));
}

// ---- quadrature over cosθ ---------------------------------------------------------------------
//
// 2π∫_{−1}^{1} f(cosθ) dcosθ with a composite Simpson rule in t = 1 − s·cosθ ∈ [0, 2],
// s = ±1 the side of the peak, on panels graded geometrically toward t = 0:
//   [0, M·h0], [M·h0, 2M·h0], [2M·h0, 4M·h0], ..., [1, 2], each with M = 256 equal steps.
// HG in t is (1 − g²)/(2((1 − |g|)² + 2|g|t)^{3/2}), smooth on the scale t0 = (1 − |g|)²/(2|g|)
// (5e-5 at g = 0.99); a panel [a, 2a] has steps a/M, so the rule resolves the peak at every
// scale above h0. Why Simpson rather than Gauss–Legendre: every node 1 − j·h0 with h0 = 2^-24
// is exactly a float (multiples of 2^-24 are floats throughout [−1, 1]), so the float kernel
// is evaluated at exactly the cosθ the rule assumes. (Rounding Gauss nodes to float would move
// them by up to 3e-8 in cosθ, a 6e-4 relative change of HG near the peak at g = 0.99.) The
// double rule uses h0 = 2^-40, fine enough for g = 0.9999 (t0 = 5e-9). Sums are in double.
// Quadrature error of the rule, measured with the double kernel: ≤ 1.1e-11 for |g| ≤ 0.99.
template <class F, class Fn>
double integrate_sphere(double s, Fn f) {
    const int lg_h0 = std::is_same_v<F, float> ? -24 : -40;
    const int lg_m = 8;
    const int m = 1 << lg_m;
    const int panels = 1 + (1 - lg_h0 - lg_m);  // last panel ends at M·h0·2^(panels−1) = 2
    double total = 0;
    for (int k = 0; k < panels; ++k) {
        const double a = k == 0 ? 0.0 : std::ldexp(1.0, lg_h0 + lg_m + k - 1);
        const double b = std::ldexp(1.0, lg_h0 + lg_m + k);
        const double h = (b - a) / m;
        double sum = 0;
        for (int j = 0; j <= m; ++j) {
            const double t = a + j * h;
            const F cos_theta = F(s * (1 - t));  // exact: see above
            const double w = (j == 0 || j == m) ? 1 : (j % 2 ? 4 : 2);
            sum += w * f(cos_theta);
        }
        total += sum * h / 3;
    }
    return 2 * 3.14159265358979323846 * total;
}

const std::array<double, 11> g_grid = {-0.99, -0.9, -0.5, -0.1, 0.0, 0.001,
                                       0.1,   0.5,  0.9,  0.95, 0.99};

// ---- long double references for HG ------------------------------------------------------------

/// Naive HG in long double. For float g and cosθ the base 1 + g² − 2g·cosθ is exact here: every
/// term is a multiple of 2^-48 below 4, which 64 significand bits hold, so the cancellation
/// that ruins the float version costs nothing; pow and the division add ~1e-19.
ld hg_naive_ld(ld c, ld g) {
    const ld base = 1 + g * g - 2 * g * c;
    return (1 - g * g) / (4 * pi_ld * base * std::sqrt(base));
}

/// Stable-form HG in long double, the reference for double inputs (whose products are not
/// exact in long double, so the naive base would lose ~log2(1/base) bits): (1 − |g|)² +
/// 2|g|(1 − s·cosθ) is a sum of non-negative terms, each within 2^-63 relative.
ld hg_stable_ld(ld c, ld g) {
    const ld a = std::fabs(g);
    const ld toward = g < 0 ? -c : c;
    const ld om = 1 - a;
    const ld base = om * om + 2 * a * (1 - toward);
    return om * (1 + a) / (4 * pi_ld * base * std::sqrt(base));
}

template <class F>
ld hg_reference(F c, F g) {
    if constexpr (std::is_same_v<F, float>)
        return hg_naive_ld(c, g);
    else
        return hg_stable_ld(c, g);
}

/// The naive float formula pbrt clamps g against; used only to show the accuracy test bites.
float hg_naive_float(float c, float g) {
    volatile float base = 1.0f + g * g - 2.0f * g * c;  // volatile: no fusing, no widening
    return (1.0f - g * g) / (4.0f * 3.14159265f * base * std::sqrt(base));
}

// ---- the exact HG distribution in cosθ ------------------------------------------------------
//
// CDF. With D(x) = 1 + g² − 2gx, d/dx D^{−1/2} = g·D^{−3/2}, so
//   P(cosθ ≤ μ) = ∫_{−1}^{μ} ½(1 − g²)D^{−3/2} dx = (1 − g²)/(2g)·[D(μ)^{−1/2} − 1/(1 + g)].
// Rationalising 1/√D − 1/(1 + g) = ((1 + g)² − D)/(√D(1 + g)(1 + g + √D)) and
// (1 + g)² − D = 2g(1 + μ) removes the 1/g:
//   P(μ) = (1 − g)(1 + μ) / (√D · (1 + g + √D)),
// exact at g = 0 ((1 + μ)/2), P(−1) = 0, P(1) = 1 (√D(1) = 1 − g). D itself is formed as a
// sum of non-negative terms, (1 − g)² + 2g(1 − μ) for g ≥ 0 and (1 + g)² − 2g(1 + μ) for g < 0,
// so P(1) = 1 to ~1e-19 even at g = 0.99 (the naive 1 + g² − 2gμ would leave ~1e-16).
ld hg_cdf(ld mu, ld g) {
    const ld d =
        g >= 0 ? (1 - g) * (1 - g) + 2 * g * (1 - mu) : (1 + g) * (1 + g) - 2 * g * (1 + mu);
    const ld sd = std::sqrt(d);
    return (1 - g) * (1 + mu) / (sd * (1 + g + sd));
}

// Inverse CDF for g ≥ 0 at v ∈ [0, 1]. Solving P(μ) = v: √D = (1 − g²)/(1 − g + 2gv) =: s and
// μ = (1 + g² − s²)/(2g). With E = 1 − g + 2gv, (1 + g²)E² − (1 − g²)² =
// 2g[2(1 + g²)v(1 − g + gv) − (1 − g)²], so again without 1/g:
//   μ = (2(1 + g²)·v·(1 − g + g·v) − (1 − g)²) / E².
// Negative g by the mirror μ(g, v) = −μ(−g, 1 − v) (p(μ; g) = p(−μ; −g)).
ld hg_inverse_cdf(ld g, ld u) {
    const bool backward = g < 0;
    const ld a = std::fabs(g);
    const ld v = backward ? 1 - u : u;
    const ld e = 1 - a + 2 * a * v;
    const ld mu = (2 * (1 + a * a) * v * (1 - a + a * v) - (1 - a) * (1 - a)) / (e * e);
    return backward ? -mu : mu;
}

}  // namespace

// ---- normalisation and moments ----------------------------------------------------------------

TEST_CASE("the test oracles are sound: graded quadrature, closed-form CDF and its inverse") {
    // Checks the oracles the kernel tests below rely on, independently of the kernels: the
    // graded rule integrates the long double HG to 1 (bound 1e-10, measured 1.1e-11), hg_cdf
    // rises monotonically from exactly 0 to 1, and hg_inverse_cdf inverts it.
    for (double g : g_grid) {
        const double s = g < 0 ? -1 : 1;
        const double integral =
            integrate_sphere<double>(s, [&](double c) { return double(hg_stable_ld(c, g)); });
        INFO("g = ", g);
        CHECK(std::fabs(integral - 1) <= 1e-10);
        CHECK(hg_cdf(-1, g) == 0);
        CHECK(std::fabs(hg_cdf(1, g) - 1) <= 1e-18L);
        ld prev = 0;
        for (int k = 1; k <= 100; ++k) {
            const ld p = hg_cdf(-1 + ld(k) / 50, g);
            CHECK(p > prev);
            prev = p;
        }
        // The inverse inverts: P(P⁻¹(u)) = u.
        for (ld u : {0.0L, 0.1L, 0.5L, 0.9L, 1.0L})
            CHECK(std::fabs(hg_cdf(hg_inverse_cdf(ld(g), u), g) - u) <= 1e-15L);
    }
}

TEST_CASE_TEMPLATE("isotropic phase integrates to one and equals 1/(4 pi)", F, float, double) {
    const ld p = ld(brume::isotropic_phase<F>());
    // 1/(4π) rounded once to F: within half an ulp, i.e. ε/2 relative.
    CHECK(std::fabs(p - 1 / (4 * pi_ld)) <= eps<F>() / 2 * (1 / (4 * pi_ld)));
    CHECK(std::fabs(4 * pi_ld * p - 1) <= eps<F>());
}

TEST_CASE_TEMPLATE("HG integrates to one over the sphere for g from -0.99 to 0.99", F, float,
                   double) {
    // Brief: error < 1e-4. Asserted tighter, because the rule is good to 1e-11: 1e-6 for the
    // float kernel (its pointwise error ≤ ~3e-7, measured |.| ≤ 7.2e-8) and 1e-10 for double.
    const double tol = std::is_same_v<F, float> ? 1e-6 : 1e-10;
    for (double gd : g_grid) {
        const F g = F(gd);
        const double s = g < F(0) ? -1 : 1;
        const double integral =
            integrate_sphere<F>(s, [&](F c) { return double(brume::hg_phase(c, g)); });
        INFO("g = ", g, ", integral - 1 = ", integral - 1);
        CHECK(std::fabs(integral - 1) < tol);
    }
}

TEST_CASE("HG integrates to one for g up to 0.9999 in double") {
    // Only the double rule (h0 = 2^-40) resolves peaks this narrow (t0 = 5e-9 at 0.9999);
    // float cannot even represent cosθ finely enough there. Bound 1e-6: the rule's error at
    // t0/h0 ≈ 5e3 is still tiny, the kernel contributes ~1e-15 (measured ≤ 1.1e-11).
    for (double g : {-0.9999, -0.999, 0.999, 0.9999}) {
        const double s = g < 0 ? -1 : 1;
        const double integral =
            integrate_sphere<double>(s, [&](double c) { return brume::hg_phase(c, g); });
        INFO("g = ", g, ", integral - 1 = ", integral - 1);
        CHECK(std::fabs(integral - 1) < 1e-6);
    }
}

TEST_CASE_TEMPLATE("HG mean cosine equals g", F, float, double) {
    // 2π∫cosθ·p dcosθ = g (the first Legendre moment of HG is g). Bound: 1e-6 (float kernel,
    // measured ≤ 5.9e-8) and 1e-10 (double, measured ≤ 1.1e-11), as for the normalisation.
    const double tol = std::is_same_v<F, float> ? 1e-6 : 1e-10;
    for (double gd : g_grid) {
        const F g = F(gd);
        const double s = g < F(0) ? -1 : 1;
        const double mean =
            integrate_sphere<F>(s, [&](F c) { return double(c) * double(brume::hg_phase(c, g)); });
        INFO("g = ", g, ", mean - g = ", mean - double(g));
        CHECK(std::fabs(mean - double(g)) < tol);
    }
}

TEST_CASE_TEMPLATE("dual-lobe HG integrates to one and has mean cosine (1-w)g1 + w g2", F, float,
                   double) {
    // Both quantities are linear in the lobes. The grid is graded toward g1's peak; g2's lobe
    // (|g2| ≤ 0.5, broad) is resolved by the ordinary steps wherever it peaks. Bounds 1e-6
    // float, 1e-9 double (measured ≤ 6.9e-8 / 3.9e-10; in double the rule's error on the
    // coarsest panel, [1, 2] with step 1/256, dominates where the g2 lobe peaks there).
    const double tol = std::is_same_v<F, float> ? 1e-6 : 1e-9;
    struct lobes {
        double g1, g2, w;
    };
    for (lobes l : {lobes{0.9, -0.3, 0.3}, lobes{0.99, -0.5, 0.1}, lobes{0.5, 0.2, 0.5},
                    lobes{-0.8, 0.4, 0.25}, lobes{0.3, -0.3, 1.0}, lobes{0.95, -0.1, 0.0}}) {
        const F g1 = F(l.g1), g2 = F(l.g2), w = F(l.w);
        const double s = g1 < F(0) ? -1 : 1;
        const double integral = integrate_sphere<F>(
            s, [&](F c) { return double(brume::dual_lobe_hg_phase(c, g1, g2, w)); });
        const double mean = integrate_sphere<F>(
            s, [&](F c) { return double(c) * double(brume::dual_lobe_hg_phase(c, g1, g2, w)); });
        const double expected_mean = (1 - double(w)) * double(g1) + double(w) * double(g2);
        INFO("g1 = ", g1, ", g2 = ", g2, ", w = ", w);
        CHECK(std::fabs(integral - 1) < tol);
        CHECK(std::fabs(mean - expected_mean) < tol);
    }
}

TEST_CASE_TEMPLATE("dual-lobe HG equals the blend of two separately evaluated HG lobes", F, float,
                   double) {
    // Reference: (1 − w)·HG(g1) + w·HG(g2) from two separate hg_phase calls, combined in long
    // double. The kernel rounds the two products and the sum: ≤ 2ε relative to the
    // combination of the (same) lobe values; asserted 2ε·((1 − w)HG1 + w·HG2), tight enough
    // that swapping w and 1 − w or the lobes fails it.
    std::mt19937_64 rng(99);
    for (int i = 0; i < 2000; ++i) {
        const F c = F(2) * uniform01<F>(rng) - F(1);
        const F g1 = F(1.98) * uniform01<F>(rng) - F(0.99);
        const F g2 = F(1.98) * uniform01<F>(rng) - F(0.99);
        F w = uniform01<F>(rng);
        if (i % 7 == 0) w = F(0);
        if (i % 7 == 1) w = F(1);
        const ld h1 = ld(brume::hg_phase(c, g1));
        const ld h2 = ld(brume::hg_phase(c, g2));
        const ld expected = (1 - ld(w)) * h1 + ld(w) * h2;
        const ld got = ld(brume::dual_lobe_hg_phase(c, g1, g2, w));
        INFO("cos = ", c, ", g1 = ", g1, ", g2 = ", g2, ", w = ", w);
        CHECK(std::fabs(got - expected) <= 2 * eps<F>() * expected);
    }
    // At the blend's ends the result is the lobe itself, exactly (GLSL mix is exact there).
    CHECK(brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.4), F(0)) ==
          brume::hg_phase(F(0.3), F(0.8)));
    CHECK(brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.4), F(1)) ==
          brume::hg_phase(F(0.3), F(-0.4)));
}

// ---- pointwise accuracy ---------------------------------------------------------------------

namespace {

/// cosθ values: ±1, the 20 F values next to ±1, 1 ∓ k·1e-8 and 1 − 1e-7 rounded, and a grid.
template <class F>
std::vector<F> hg_test_cosines() {
    std::vector<F> cs = {F(1), F(-1), F(0), F(1 - 1e-7), F(-1 + 1e-7)};
    F up = F(1), down = F(-1);
    for (int k = 0; k < 20; ++k) {
        up = std::nextafter(up, F(0));
        down = std::nextafter(down, F(0));
        cs.push_back(up);
        cs.push_back(down);
        cs.push_back(F(1 - 5e-9 * k));
        cs.push_back(F(-1 + 5e-9 * k));
    }
    for (int k = 0; k <= 2000; ++k) cs.push_back(F(-1 + k / 1000.0));
    return cs;
}

}  // namespace

TEST_CASE_TEMPLATE("HG is accurate to 1e-6 relative (float) for |g| up to 0.9999 at every angle", F,
                   float, double) {
    // Reference: long double HG on the same F inputs (naive form for float, exact as argued
    // at hg_naive_ld; stable form for double). Bound: 1e-6 relative for float (about 1e-7
    // achievable; measured 3.1e-7), 4e-15 for double (measured 5.1e-16, ~2.3ε).
    const ld bound = std::is_same_v<F, float> ? 1e-6L : 4e-15L;
    const std::vector<F> cs = hg_test_cosines<F>();
    for (double ga : {0.0, 0.5, 0.9, 0.99, 0.999, 0.9999}) {
        for (double sign : {1.0, -1.0}) {
            const F g = F(sign * ga);
            ld worst = 0;
            F worst_c = 0;
            for (F c : cs) {
                const ld ref = hg_reference(c, g);
                const ld rel = std::fabs(ld(brume::hg_phase(c, g)) - ref) / ref;
                if (!(rel <= worst)) {  // also catches NaN
                    worst = rel;
                    worst_c = c;
                }
            }
            INFO("g = ", g, ", worst cos = ", worst_c, ", rel = ", double(worst));
            CHECK(worst <= bound);
        }
    }
}

TEST_CASE("the naive float HG formula fails the accuracy bound that hg_phase meets") {
    // Shows the bound above is meaningful: at g = 0.999, cosθ = 1 the naive base 1 + g² − 2g
    // cancels to a few ulp of 1 and is ~10% off (measured 0.10); at 0.9999 it is 0 → +inf.
    // The long double references themselves agree (naive vs stable: measured 2.6e-19).
    const float g = 0.999f;
    for (float c : {1.0f, std::nextafter(1.0f, 0.0f)}) {
        const ld ref = hg_naive_ld(c, g);
        CHECK(std::fabs(hg_stable_ld(c, g) - ref) <= 1e-17L * ref);
        const ld naive_rel = std::fabs(ld(hg_naive_float(c, g)) - ref) / ref;
        const ld kernel_rel = std::fabs(ld(brume::hg_phase(c, g)) - ref) / ref;
        INFO("cos = ", c, ", naive rel = ", double(naive_rel),
             ", kernel rel = ", double(kernel_rel));
        CHECK(naive_rel > 1e-3L);  // ≫ the 1e-6 bound
        CHECK(kernel_rel <= 1e-6L);
    }
    CHECK(!std::isfinite(hg_naive_float(1.0f, 0.9999f)));
    CHECK(std::isfinite(brume::hg_phase(1.0f, 0.9999f)));
    CHECK(std::isfinite(brume::hg_phase(-1.0f, -0.9999f)));
}

TEST_CASE_TEMPLATE("HG is symmetric under g -> -g, cos -> -cos and is isotropic at g = 0", F, float,
                   double) {
    for (F c : hg_test_cosines<F>()) {
        for (F g : {F(0.3), F(0.9), F(0.999)})
            CHECK(brume::hg_phase(c, g) == brume::hg_phase(-c, -g));
        // At g = 0 the stable form is (1·1)/(4π·1·1): exactly 1/(4π) rounded.
        CHECK(brume::hg_phase(c, F(0)) == brume::isotropic_phase<F>());
    }
}

// ---- sampling -------------------------------------------------------------------------------

TEST_CASE_TEMPLATE("sample_hg follows hg_phase (chi-square over 50 cosine bins)", F, float,
                   double) {
    // 200000 samples, fixed seed, 50 equal bins on [−1, 1]; expected counts from the closed-form
    // CDF above (N·(P(b) − P(a)), smallest 53.4 at g = 0.95, well above the usual 5).
    // Statistic Σ(O − E)²/E, 49 degrees of freedom; threshold 85.35 = its 0.999 quantile, so a
    // correct sampler fails one g with probability 1e-3 (the seed is fixed: deterministic).
    // Measured 39.3 ... 61.3. Also checks that the oracle CDF is the kernel's own density:
    // per bin, 2π∫hg_phase (double kernel, 2000 Simpson steps per bin) agrees with P(b) − P(a)
    // to 1e-8 (measured ≤ 2.0e-9, Simpson's error in the g = 0.95 peak bin; 1e-8 is 0.002 of
    // an expected count at N = 2e5, and a CDF of the wrong g or sign misses it by > 1e-3).
    // Mean of the samples vs g: |mean − g| ≤ 5σ, σ² = Var/N with Var = (1 + 2g²)/3 − g²
    // (E[cos²θ] = (1 + 2g²)/3 from HG's second Legendre moment g²); measured ≤ 1.3σ.
    const int n = 200000, bins = 50;
    const double threshold = 85.35;
    for (double gd : {-0.7, -0.3, 0.0, 0.0005, 0.3, 0.8, 0.95}) {
        const F g = F(gd);
        std::mt19937_64 rng(0x5eed + std::uint64_t(1000 * (gd + 1)));
        std::vector<long> count(bins, 0);
        double sum = 0;
        int outside = 0;
        for (int i = 0; i < n; ++i) {
            const F c = brume::sample_hg(g, uniform01<F>(rng));
            if (!(c >= F(-1) && c <= F(1))) {
                ++outside;
                continue;
            }
            int b = int((double(c) + 1) / 2 * bins);
            if (b == bins) b = bins - 1;
            ++count[std::size_t(b)];
            sum += double(c);
        }
        double chi2 = 0;
        double max_oracle_gap = 0;
        for (int b = 0; b < bins; ++b) {
            const ld lo = -1 + ld(2) * b / bins, hi = -1 + ld(2) * (b + 1) / bins;
            const ld p = hg_cdf(hi, ld(g)) - hg_cdf(lo, ld(g));
            const double expected = double(n * p);
            const double d = double(count[std::size_t(b)]) - expected;
            chi2 += d * d / expected;
            // Oracle check with the double kernel at the same g.
            const int steps = 2000;
            const double h = double(hi - lo) / steps;
            double integral = 0;
            for (int j = 0; j <= steps; ++j) {
                const double w = (j == 0 || j == steps) ? 1 : (j % 2 ? 4 : 2);
                integral += w * brume::hg_phase(double(lo) + j * h, double(g));
            }
            integral *= 2 * 3.14159265358979323846 * h / 3;
            max_oracle_gap = std::max(max_oracle_gap, std::fabs(integral - double(p)));
        }
        const double mean = sum / n;
        const double var = (1 + 2 * double(g) * double(g)) / 3 - double(g) * double(g);
        INFO("g = ", g, ", chi2 = ", chi2, ", mean - g = ", mean - double(g),
             ", sigma = ", std::sqrt(var / n));
        CHECK(outside == 0);
        CHECK(max_oracle_gap <= 1e-8);
        CHECK(chi2 < threshold);
        CHECK(std::fabs(mean - double(g)) <= 5 * std::sqrt(var / n));
    }
}

TEST_CASE_TEMPLATE("sample_hg is the inverse of the HG CDF to a few ulp of cos theta", F, float,
                   double) {
    // Reference hg_inverse_cdf in long double on the same F inputs. Absolute error in cosθ,
    // bound 16ε (1.9e-6 float, 3.6e-15 double; measured 7.5e-7 / 1.2e-15, the worst just above
    // the |g| = 0.25 switch, where the classic form divides by 2g ≈ 0.5 and s² ≈ 4 cancels).
    // Includes u at the top of [0, 1), where the negative lobes' tail is steep in u.
    const ld bound = 16 * eps<F>();
    std::vector<F> us;
    for (int k = 0; k <= 4000; ++k) us.push_back(F(k / 4000.0));
    F top = F(1);
    for (int k = 0; k < 8; ++k) us.push_back(top = std::nextafter(top, F(0)));
    us.push_back(std::nextafter(F(0), F(1)));
    // The g list includes 0.6 ... 0.85, where the rational form's error would grow from 6ε to
    // 80ε (its cancellation near μ = −1 grows with g), so a switch placed well above 0.25
    // (e.g. at 0.9) is caught.
    for (double gd :
         {-0.9999,   -0.999, -0.9, -0.8, -0.5, -0.25, -0.2, -1e-3, -1e-8, 0.0,  1e-8,  1e-3,  0.2,
          0.2499999, 0.25,   0.3,  0.5,  0.6,  0.7,   0.8,  0.85,  0.9,   0.99, 0.999, 0.9999}) {
        const F g = F(gd);
        ld worst = 0;
        F worst_u = 0;
        for (F u : us) {
            const ld err = std::fabs(ld(brume::sample_hg(g, u)) - hg_inverse_cdf(ld(g), ld(u)));
            if (!(err <= worst)) {
                worst = err;
                worst_u = u;
            }
        }
        INFO("g = ", g, ", worst u = ", worst_u, ", error = ", double(worst));
        CHECK(worst <= bound);
    }
}

TEST_CASE_TEMPLATE("sample_hg stays in [-1, 1] without NaN at extreme g and u", F, float, double) {
    // u = 0 must give −1 and u = 1 must give +1 (the ends of the inverse CDF) for every g;
    // bound 8ε (float 9.5e-7) for the rounding of the rational/classic forms (measured ≤ 1.5ε).
    const F largest_float_below_one = F(std::nextafter(1.0f, 0.0f));
    const F one_minus_eps = F(1) - std::numeric_limits<F>::epsilon();
    const F below_one = std::nextafter(F(1), F(0));
    const ld tol = 8 * eps<F>();
    for (double gd : {0.999, -0.999, 0.9999, -0.9999, 1e-8, -1e-8, 0.0, -0.0, 0.2499999, -0.2499999,
                      0.25, -0.25, 0.5, -0.5}) {
        const F g = F(gd);
        INFO("g = ", g);
        for (F u : {F(0), F(0.5), one_minus_eps, largest_float_below_one, below_one, F(1)}) {
            const F c = brume::sample_hg(g, u);
            INFO("u = ", u, ", cos = ", c);
            CHECK(!std::isnan(c));
            CHECK(c >= F(-1));
            CHECK(c <= F(1));
        }
        CHECK(std::fabs(ld(brume::sample_hg(g, F(0))) + 1) <= tol);
        CHECK(std::fabs(ld(brume::sample_hg(g, F(1))) - 1) <= tol);
        // u → 1: cosθ approaches 1 monotonically, to within the exact inverse CDF at each u
        // (for g = −0.9999 the last float below 1 still maps to 0.995: the tail is that thin).
        const F c1 = brume::sample_hg(g, one_minus_eps);
        const F c2 = brume::sample_hg(g, below_one);
        const F c3 = brume::sample_hg(g, F(1));
        CHECK(c1 <= c2);
        CHECK(c2 <= c3);
        CHECK(std::fabs(ld(c2) - hg_inverse_cdf(ld(g), ld(below_one))) <= 16 * eps<F>());
    }
}

TEST_CASE_TEMPLATE("sample_hg is continuous in g across its form switch and near zero", F, float,
                   double) {
    // Compares g and its F neighbours (nextafter both ways) at 1001 u in [0, 1]; bound 1e-5
    // for float (brief) and the same 84ε for double (1.9e-14); measured 8.3e-7 / 1.6e-15.
    // The switch points: |g| = 0.25 (rational ↔ classic form) and g = ±0 (mirror for g < 0),
    // plus |g| = 1e-3, where the usual isotropic cut-off of HG samplers would have been.
    const ld bound = 84 * eps<F>();
    for (F g0 : {F(0.25), F(-0.25), F(0), F(-0.0), F(1e-3), F(-1e-3)}) {
        for (F toward : {F(-1), F(1)}) {
            const F g1 = std::nextafter(g0, toward);
            ld worst = 0;
            for (int k = 0; k <= 1000; ++k) {
                const F u = F(k / 1000.0);
                const ld d = std::fabs(ld(brume::sample_hg(g0, u)) - ld(brume::sample_hg(g1, u)));
                if (!(d <= worst)) worst = d;
            }
            INFO("g0 = ", g0, ", g1 = ", g1, ", max jump = ", double(worst));
            CHECK(worst <= bound);
        }
    }
    // And across the switch on a wider scale: g = 0.25 ± 1e-4 stays within the inverse CDF's
    // own change (|∂μ/∂g| ≤ ~2 here), so the jump is at most 4e-4.
    for (int k = 0; k <= 1000; ++k) {
        const F u = F(k / 1000.0);
        CHECK(std::fabs(brume::sample_hg(F(0.2499), u) - brume::sample_hg(F(0.2501), u)) <=
              F(4e-4));
    }
}

TEST_CASE_TEMPLATE("sample_hg at g = 0 is the isotropic map 2u - 1", F, float, double) {
    // The rational form reduces to μ = 2u − 1 at g = 0 (no isotropic branch is needed).
    for (int k = 0; k <= 1000; ++k) {
        const F u = F(k / 1000.0);
        CHECK(brume::sample_hg(F(0), u) == F(2) * u - F(1));
    }
}

// ---- direction_from_cos_theta ---------------------------------------------------------------

namespace {

template <class F>
std::vector<brume::vec3<F>> test_axes() {
    using V = brume::vec3<F>;
    const F z = F(0), nz = F(-0.0);
    std::vector<V> axes = {
        V(z, z, F(1)),   V(z, z, F(-1)),   V(F(1), z, z),     V(F(-1), z, z),
        V(z, F(1), z),   V(z, F(-1), z),   V(nz, nz, F(1)),   V(nz, nz, F(-1)),
        V(nz, z, F(-1)), V(z, nz, F(-1)),  V(F(1), nz, nz),   V(F(-1), nz, z),
        V(nz, F(1), nz), V(nz, F(-1), nz), V(F(1), F(0), nz), V(F(0), F(-1), nz),
    };
    // Near ±z, where a = −1/(sign + z) is largest in magnitude, and near the equator.
    for (double t : {1e-3, 1e-6}) {
        axes.push_back(glm::normalize(V(F(t), F(-t), F(-1))));
        axes.push_back(glm::normalize(V(F(-t), F(t), F(1))));
        axes.push_back(glm::normalize(V(F(1), F(t), F(-t))));
    }
    std::mt19937_64 rng(4242);
    for (int i = 0; i < 200; ++i) {
        // Uniform on the sphere: z uniform in [−1, 1], azimuth uniform (in double, then F).
        const double zz = 2 * double(uniform01<double>(rng)) - 1;
        const double ph = 2 * 3.14159265358979323846 * uniform01<double>(rng);
        const double r = std::sqrt(std::max(0.0, 1 - zz * zz));
        axes.push_back(glm::normalize(V(F(r * std::cos(ph)), F(r * std::sin(ph)), F(zz))));
    }
    return axes;
}

template <class F>
ld dot_ld(const glm::vec<3, F>& a, const glm::vec<3, F>& b) {
    return ld(a.x) * b.x + ld(a.y) * b.y + ld(a.z) * b.z;
}

}  // namespace

TEST_CASE_TEMPLATE("direction_from_cos_theta gives a unit vector at angle theta from the axis", F,
                   float, double) {
    // |r| = 1 and r·axis = cosθ, computed in long double. Bound 8ε on both: the axis itself is
    // unit only to ~ε (normalised in F), the basis and the sum add a few roundings (measured
    // ≤ 2.2ε on the length, ≤ 3.1ε on the cosine). Covers ±x, ±y, ±z, signed-zero components,
    // near-pole and random axes.
    const ld tol = 8 * eps<F>();
    const std::vector<F> cosines = {F(1),
                                    F(-1),
                                    F(0),
                                    F(0.5),
                                    F(-0.3),
                                    F(0.999999),
                                    F(-0.999999),
                                    std::nextafter(F(1), F(0)),
                                    std::nextafter(F(-1), F(0))};
    for (const auto& axis : test_axes<F>()) {
        const ld axis_len = std::sqrt(dot_ld(axis, axis));
        for (F c : cosines) {
            for (F u : {F(0), F(0.125), F(0.3), F(0.5), F(0.75), F(0.999)}) {
                const brume::vec3<F> r = brume::direction_from_cos_theta(axis, c, u);
                INFO("axis = (", axis.x, ", ", axis.y, ", ", axis.z, "), cos = ", c, ", u = ", u,
                     ", r = (", r.x, ", ", r.y, ", ", r.z, ")");
                REQUIRE(!std::isnan(r.x));
                REQUIRE(!std::isnan(r.y));
                REQUIRE(!std::isnan(r.z));
                CHECK(std::fabs(std::sqrt(dot_ld(r, r)) - 1) <= tol);
                CHECK(std::fabs(dot_ld(r, axis) / axis_len - ld(c)) <= tol);
            }
        }
    }
}

TEST_CASE_TEMPLATE("direction_from_cos_theta spreads the azimuth uniformly around the axis", F,
                   float, double) {
    // With u on a uniform grid u_k = (k + ½)/K the azimuth φ = 2π(u − ½) must sweep the circle
    // perpendicular to the axis at constant speed. Checked three ways, in long double:
    //  - the mean of r is cosθ·axis (the perpendicular parts cancel);
    //  - the second moment of the perpendicular part p = r − cosθ·axis is (sin²θ/2)(I − a aᵀ),
    //    i.e. the circle is round and lies in the plane ⟂ axis (a squashed or tilted frame
    //    fails this even though |r| = 1 and r·a = cosθ would still hold);
    //  - the angle between p(u1) and p(u2) is 2π(u2 − u1): dot = sin²θ·cos(2π(u2 − u1)).
    // Bound 16ε on each component (averages of K terms of size ≤ 1, each with a few ε of
    // rounding; measured ≤ 0.33ε, 1.2ε and 2.1ε for the three checks).
    const ld tol = 16 * eps<F>();
    const int k_count = 64;
    for (const auto& axis : test_axes<F>()) {
        for (F c : {F(0), F(0.6), F(-0.8), F(0.999)}) {
            const ld s2 = (1 - ld(c)) * (1 + ld(c));
            const ld a[3] = {axis.x, axis.y, axis.z};
            ld mean[3] = {0, 0, 0};
            ld m2[3][3] = {};
            for (int k = 0; k < k_count; ++k) {
                const F u = F((k + 0.5) / k_count);
                const brume::vec3<F> r = brume::direction_from_cos_theta(axis, c, u);
                const ld rv[3] = {r.x, r.y, r.z};
                for (int i = 0; i < 3; ++i) {
                    mean[i] += rv[i] / k_count;
                    for (int j = 0; j < 3; ++j)
                        m2[i][j] += (rv[i] - ld(c) * a[i]) * (rv[j] - ld(c) * a[j]) / k_count;
                }
            }
            INFO("axis = (", axis.x, ", ", axis.y, ", ", axis.z, "), cos = ", c);
            for (int i = 0; i < 3; ++i) {
                CHECK(std::fabs(mean[i] - ld(c) * a[i]) <= tol);
                for (int j = 0; j < 3; ++j) {
                    const ld expected = s2 / 2 * ((i == j ? 1 : 0) - a[i] * a[j]);
                    CHECK(std::fabs(m2[i][j] - expected) <= tol);
                }
            }
            for (double du : {0.25, 0.5, 1.0 / 3}) {
                const F u1 = F(0.1), u2 = F(0.1 + du);
                const brume::vec3<F> r1 = brume::direction_from_cos_theta(axis, c, u1);
                const brume::vec3<F> r2 = brume::direction_from_cos_theta(axis, c, u2);
                ld d = 0;
                const ld p1[3] = {r1.x - ld(c) * a[0], r1.y - ld(c) * a[1], r1.z - ld(c) * a[2]};
                const ld p2[3] = {r2.x - ld(c) * a[0], r2.y - ld(c) * a[1], r2.z - ld(c) * a[2]};
                for (int i = 0; i < 3; ++i) d += p1[i] * p2[i];
                const ld expected = s2 * std::cos(2 * pi_ld * (ld(u2) - ld(u1)));
                CHECK(std::fabs(d - expected) <= tol);
            }
        }
    }
}

TEST_CASE_TEMPLATE("direction_from_cos_theta returns the axis itself at cos theta = 1", F, float,
                   double) {
    // sinθ = sqrt((1 − 1)(1 + 1)) = 0 exactly, so r = axis·1 bit for bit, and −axis at −1.
    for (const auto& axis : test_axes<F>()) {
        for (F u : {F(0), F(0.37), F(0.9)}) {
            const brume::vec3<F> r = brume::direction_from_cos_theta(axis, F(1), u);
            CHECK(r.x == axis.x);
            CHECK(r.y == axis.y);
            CHECK(r.z == axis.z);
            const brume::vec3<F> b = brume::direction_from_cos_theta(axis, F(-1), u);
            CHECK(b.x == -axis.x);
            CHECK(b.y == -axis.y);
            CHECK(b.z == -axis.z);
        }
    }
}

// ---- Schlick's approximation (hg_phase_schlick) ------------------------------------------------

/// Schlick's formula with the fitted k, naively in long double (exact enough for float and
/// double inputs with |g| ≤ 0.9: 1 − k·cosθ ≥ 0.006, so its cancellation costs ≤ 8 bits of 64).
ld schlick_ld(ld c, ld g) {
    const ld k = ld(1.55L) * g - ld(0.55L) * g * g * g;
    return (1 - k * k) / (4 * pi_ld * (1 - k * c) * (1 - k * c));
}

TEST_CASE_TEMPLATE("Schlick's phase function integrates to one for g from -0.9 to 0.9", F, float,
                   double) {
    const double tol = std::is_same_v<F, float> ? 1e-6 : 1e-10;
    for (double gd : {-0.9, -0.5, -0.1, 0.0, 0.001, 0.1, 0.5, 0.8, 0.9}) {
        const F g = F(gd);
        const double s = g < F(0) ? -1 : 1;
        const double integral =
            integrate_sphere<F>(s, [&](F c) { return double(brume::hg_phase_schlick(c, g)); });
        INFO("g = ", g, ", integral - 1 = ", integral - 1);
        CHECK(std::fabs(integral - 1) < tol);
    }
}

TEST_CASE_TEMPLATE("Schlick's phase function is the formula with k = 1.55g - 0.55g^3", F, float,
                   double) {
    // Relative to the naive long-double formula: float within 2e-5 (the fit's factor
    // 1 − 0.55|g|(1 + |g|) is 0.06 at |g| = 0.9), double within 1e-13.
    const ld tol = std::is_same_v<F, float> ? 2e-5L : 1e-13L;
    ld worst = 0;
    for (double gd : {-0.9, -0.7, -0.3, 0.0, 0.2, 0.5, 0.75, 0.9})
        for (int j = 0; j <= 200; ++j) {
            const F g = F(gd), c = F(-1 + j / 100.0);
            const ld want = schlick_ld(ld(c), ld(g));
            worst = std::max(worst, std::fabs(ld(brume::hg_phase_schlick(c, g)) - want) / want);
        }
    INFO("max relative error ", double(worst));
    CHECK(worst < tol);
    // g = 0 is isotropic; the lobe mirrors with g; |g| above 0.9 is the 0.9 lobe.
    CHECK(brume::hg_phase_schlick(F(0.3), F(0)) == brume::isotropic_phase<F>());
    CHECK(brume::hg_phase_schlick(F(0.3), F(-0.6)) == brume::hg_phase_schlick(F(-0.3), F(0.6)));
    CHECK(brume::hg_phase_schlick(F(0.8), F(0.99)) == brume::hg_phase_schlick(F(0.8), F(0.9)));
    CHECK(brume::hg_phase_schlick(F(1), F(0.9)) > brume::hg_phase_schlick(F(0.99), F(0.9)));
}

TEST_CASE_TEMPLATE("Schlick's approximation departs from HG as g grows, most in the backward tail",
                   F, float, double) {
    // Not rounding but the approximation (brume report --kernels measures it): the largest
    // relative difference over cosθ is 1.5 % at g = 0.1, 23 % at 0.5, 89 % at 0.9, at cosθ = −1.
    auto worst = [](double gd) {
        double w = 0;
        for (int j = 0; j <= 200; ++j) {
            const F g = F(gd), c = F(-1 + j / 100.0);
            w = std::max(
                w, std::fabs(double(brume::hg_phase_schlick(c, g)) / double(brume::hg_phase(c, g)) -
                             1));
        }
        return w;
    };
    CHECK(worst(0.1) == doctest::Approx(0.0153).epsilon(0.02));
    CHECK(worst(0.5) == doctest::Approx(0.2253).epsilon(0.02));
    CHECK(worst(0.9) == doctest::Approx(0.8923).epsilon(0.02));
    CHECK(worst(-0.5) == doctest::Approx(worst(0.5)).epsilon(1e-4));
}
