// Beer–Lambert transmittance and its building blocks (brume/transmittance.hpp), checked
// against long double references computed on the same F inputs.
//
// Error unit: ulp(r) is the spacing of F at |r| (2^(e−p) for |r| in [2^(e−1), 2^e), p the
// significand bits), denorm_min below the normal range. Machine epsilon ε = 2^(1−p) is 1 ulp
// of 1: 1.19e-7 (float), 2.22e-16 (double).
//
// Measured on Debian 12 / g++ 12.2 / glibc 2.36 x86-64, -O2 (the asserted bounds leave room):
//   one_minus_exp, x in {0} ∪ [1e-30, 1e6] and 2000 floats either side of ln 2:
//     max 1.09 ulp (float), 1.79 ulp (double), both just below ln 2 (the series' last terms).
//   one_minus_exp, x in [−20, −1e-30]: max 1.37 ulp (float), 1.39 ulp (double).
//   one_minus_exp_over_x, same x: max 1.26 ulp (float), 1.37 ulp (double).
//   transmittance vs exp(−σt·d) with the exact product: max relative error / (ε(1 + τ))
//     0.45 (float), 0.47 (double); vs exp of the rounded product fl(σt·d): ≤ 0.50 ulp.
//   1e5-step optical depth, τ ≈ 9: error 1.1e-5 float (0.26 random-walk σ), 1.4e-13 double (1.7σ).
#include <doctest/doctest.h>

#include <brume/transmittance.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

using ld = long double;

template <class F>
ld ulp_of(ld r) {
    r = std::fabs(r);
    if (r < ld(std::numeric_limits<F>::min())) return ld(std::numeric_limits<F>::denorm_min());
    int e = 0;
    std::frexp(r, &e);  // r = m·2^e, m in [0.5, 1)
    return std::ldexp(ld(1), e - std::numeric_limits<F>::digits);
}

template <class F>
ld ulp_error(F got, ld ref) {
    return std::fabs(ld(got) - ref) / ulp_of<F>(ref);
}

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

/// {0} ∪ 10^(a + k/per_decade) for k = 0 ... (b − a)·per_decade, rounded to F.
template <class F>
std::vector<F> log_spaced(int a, int b, int per_decade, bool with_zero) {
    std::vector<F> xs;
    if (with_zero) xs.push_back(F(0));
    for (int k = 0; k <= (b - a) * per_decade; ++k)
        xs.push_back(F(std::pow(ld(10), ld(a) + ld(k) / ld(per_decade))));
    return xs;
}

/// The F values nearest ln 2 (where both kernels switch from the series to the direct form):
/// ln 2 rounded to F and `count` consecutive values on each side.
template <class F>
std::vector<F> around_ln2(int count) {
    std::vector<F> xs;
    const F ln2 = F(0.693147180559945309417232121458176568L);
    F below = ln2, above = ln2;
    for (int k = 0; k < count; ++k) {
        xs.push_back(below);
        xs.push_back(above);
        below = std::nextafter(below, F(0));
        above = std::nextafter(above, F(1));
    }
    return xs;
}

}  // namespace

// ---- transmittance ----------------------------------------------------------------------------

TEST_CASE_TEMPLATE("transmittance equals exp(-sigma_t*d) for optical depths 1e-12 to 1e3", F, float,
                   double) {
    // Reference: expl(−σt·d) with σt, d the F inputs; the long double product is exact for
    // float and within 2^-64 for double. The kernel rounds τ = σt·d to F (relative ε/2), which
    // exp turns into a relative error τ·ε/2 (exp's condition number is τ), and adds exp's own
    // ≤ 1 ulp (≤ ε relative). Bound asserted: |T − ref| ≤ ε·(1 + τ)·ref + denorm_min, the last
    // term for results in F's subnormal range (float: τ ≳ 87), where the grid spacing is fixed.
    // Measured max of |T − ref| / (ε(1 + τ) ref) over normal results: 0.45 float, 0.47 double.
    // Each optical depth is split into several (σt, d) pairs so both factors span decades.
    int checked = 0;
    for (int k = 0; k <= 1500; ++k) {
        const ld tau = std::pow(ld(10), ld(-12) + ld(k) / ld(100));
        for (int split = -6; split <= 6; split += 3) {
            const F sigma_t = F(std::pow(ld(10), ld(split)) * ld(1.37));
            const F d = F(tau / ld(sigma_t));
            const ld tau_exact = ld(sigma_t) * ld(d);
            const ld ref = std::exp(-tau_exact);
            const F got = brume::transmittance(sigma_t, d);
            INFO("sigma_t = ", sigma_t, ", d = ", d, ", tau = ", double(tau_exact));
            REQUIRE(!std::isnan(got));
            const ld bound =
                eps<F>() * (1 + tau_exact) * ref + ld(std::numeric_limits<F>::denorm_min());
            CHECK(std::fabs(ld(got) - ref) <= bound);

            // Nothing is added beyond exp itself: against exp of the *rounded* product the
            // kernel is within exp's 1 ulp (measured 0.50 ulp, i.e. correctly rounded here).
            const F tau_rounded = sigma_t * d;
            const ld ref_rounded = std::exp(-ld(tau_rounded));
            CHECK(ulp_error(got, ref_rounded) <= 1);
            ++checked;
        }
    }
    CHECK(checked == 1501 * 5);
}

TEST_CASE_TEMPLATE("transmittance of twice the distance is the square of the transmittance", F,
                   float, double) {
    // 2d is exact and fl(σt·2d) = 2·fl(σt·d) exactly (scaling by 2 commutes with rounding), so
    // T(2d) and T(d)² share one rounded τ: T(2d) = e^(−2τ)(1 + δ1), T(d)² = e^(−2τ)(1 + δ2)²
    // with |δ| ≤ ε (exp within 1 ulp). Hence |T(2d) − T(d)²| ≤ 3ε·T(d)² + O(ε²) (measured
    // 1.31ε at most); asserted 4ε,
    // relative, with T(d)² formed in long double. Range: τ from 1e-12 up to where e^(−2τ) is
    // still a normal F (subnormal results lose relative precision by design).
    const ld tau_max = -std::log(ld(std::numeric_limits<F>::min())) / 2;
    int checked = 0;
    for (int k = 0; k <= 1500; ++k) {
        const ld tau = std::pow(ld(10), ld(-12) + ld(k) / ld(100));
        if (tau > tau_max) break;
        const F sigma_t = F(0.8125);  // exact in float; d carries the variation
        const F d = F(tau / ld(sigma_t));
        const ld t1 = ld(brume::transmittance(sigma_t, d));
        const ld t2 = ld(brume::transmittance(sigma_t, F(2) * d));
        INFO("tau = ", double(tau), ", T(d) = ", double(t1), ", T(2d) = ", double(t2));
        CHECK(std::fabs(t2 - t1 * t1) <= 4 * eps<F>() * t1 * t1);
        ++checked;
    }
    CHECK(checked > 1300);  // the loop reached τ ≈ 40 (float) / 350 (double)
}

TEST_CASE_TEMPLATE("transmittance is exactly one for zero distance or zero extinction", F, float,
                   double) {
    const F inf = std::numeric_limits<F>::infinity();
    const F big = std::numeric_limits<F>::max();
    const F tiny = std::numeric_limits<F>::denorm_min();
    for (F sigma_t : {F(0), tiny, F(1e-3), F(1), F(1e30), big, inf}) {
        INFO("sigma_t = ", sigma_t);
        CHECK(brume::transmittance(sigma_t, F(0)) == F(1));
        CHECK(brume::transmittance(sigma_t, F(-0.0)) == F(1));
        CHECK(brume::optical_depth(sigma_t, F(0)) == F(0));
    }
    for (F d : {F(0), tiny, F(1), F(1e30), big, inf}) {
        INFO("d = ", d);
        CHECK(brume::transmittance(F(0), d) == F(1));
        CHECK(brume::optical_depth(F(0), d) == F(0));
    }
    // The infinitely dense zero-length step is the case that 0·∞ = NaN would break.
    CHECK(brume::transmittance(inf, F(0)) == F(1));
    CHECK(brume::transmittance(F(0), inf) == F(1));
}

TEST_CASE_TEMPLATE("transmittance underflows to exactly zero instead of NaN", F, float, double) {
    const F inf = std::numeric_limits<F>::infinity();
    CHECK(brume::transmittance(inf, F(1)) == F(0));
    CHECK(brume::transmittance(F(1), inf) == F(0));
    CHECK(brume::transmittance(inf, inf) == F(0));
    CHECK(brume::transmittance(F(1), F(1e30)) == F(0));
    CHECK(brume::transmittance(F(2e3), F(1)) == F(0));  // e^-2000 is below every F's range
    CHECK(brume::transmittance_from_optical_depth(inf) == F(0));
    CHECK(brume::transmittance_from_optical_depth(F(0)) == F(1));
}

// ---- one_minus_exp ----------------------------------------------------------------------------

TEST_CASE_TEMPLATE("one_minus_exp is within 4 ulp of -expm1(-x) from 0 to 1e6 and across ln 2", F,
                   float, double) {
    // Reference −expm1l(−x) on the same F input. Bound 4 ulp (measured 1.09 float, 1.79 double,
    // both just below ln 2). A series one term short or the direct 1 − e^(−x) used below ln 2
    // would miss this by orders of magnitude for small x (e.g. 1e-9: direct gives 0 in float).
    std::vector<F> xs = log_spaced<F>(-30, 6, 200, true);
    const std::vector<F> near = around_ln2<F>(2000);
    xs.insert(xs.end(), near.begin(), near.end());
    ld worst = 0;
    F worst_x = 0;
    for (F x : xs) {
        const ld ref = -std::expm1(-ld(x));
        const ld err = ulp_error(brume::one_minus_exp(x), ref);
        if (err > worst) {
            worst = err;
            worst_x = x;
        }
    }
    INFO("worst x = ", worst_x, ", ulp = ", double(worst));
    CHECK(worst <= 4);
}

TEST_CASE_TEMPLATE("one_minus_exp is within 4 ulp for negative x down to -20", F, float, double) {
    // The header promises 1 − e^|x| < 0 for x < 0 too; same reference and bound
    // (measured 1.37 ulp float, 1.39 ulp double).
    ld worst = 0;
    F worst_x = 0;
    for (F ax : log_spaced<F>(-30, 1, 200, false)) {
        if (ax > F(20)) break;
        const F x = -ax;
        const ld err = ulp_error(brume::one_minus_exp(x), -std::expm1(-ld(x)));
        if (err > worst) {
            worst = err;
            worst_x = x;
        }
    }
    INFO("worst x = ", worst_x, ", ulp = ", double(worst));
    CHECK(worst <= 4);
}

TEST_CASE_TEMPLATE("one_minus_exp is 0 at 0 and 1 at infinity", F, float, double) {
    CHECK(brume::one_minus_exp(F(0)) == F(0));
    CHECK(brume::one_minus_exp(std::numeric_limits<F>::infinity()) == F(1));
    CHECK(brume::one_minus_exp(std::numeric_limits<F>::max()) == F(1));
    // Tiny arguments come back unchanged (1 − e^(−x) = x − x²/2 + ..., x²/2 far below ½ ulp).
    const F tiny = std::numeric_limits<F>::denorm_min();
    CHECK(brume::one_minus_exp(tiny) == tiny);
    CHECK(brume::one_minus_exp(F(1e-20)) == F(1e-20));
}

// ---- one_minus_exp_over_x ---------------------------------------------------------------------

TEST_CASE_TEMPLATE("one_minus_exp_over_x is within 4 ulp of -expm1(-x)/x from 0 to 1e6", F, float,
                   double) {
    // Reference (−expm1l(−x))/x in long double, 1 at x = 0. Bound 4 ulp (measured 1.26 ulp
    // float, 1.37 ulp double, just above ln 2 where the direct form divides).
    std::vector<F> xs = log_spaced<F>(-30, 6, 200, false);
    const std::vector<F> near = around_ln2<F>(2000);
    xs.insert(xs.end(), near.begin(), near.end());
    ld worst = 0;
    F worst_x = 0;
    for (F x : xs) {
        const ld ref = -std::expm1(-ld(x)) / ld(x);
        const ld err = ulp_error(brume::one_minus_exp_over_x(x), ref);
        if (err > worst) {
            worst = err;
            worst_x = x;
        }
    }
    INFO("worst x = ", worst_x, ", ulp = ", double(worst));
    CHECK(worst <= 4);
}

TEST_CASE_TEMPLATE("one_minus_exp_over_x is 1 at 0 and 0 at infinity", F, float, double) {
    CHECK(brume::one_minus_exp_over_x(F(0)) == F(1));
    CHECK(brume::one_minus_exp_over_x(F(-0.0)) == F(1));
    CHECK(brume::one_minus_exp_over_x(std::numeric_limits<F>::infinity()) == F(0));
    CHECK(brume::one_minus_exp_over_x(std::numeric_limits<F>::denorm_min()) == F(1));
    // Large finite x: 1/x (e^(−x) is 0); 1e30 is exact enough that 1/x rounds the same way.
    CHECK(brume::one_minus_exp_over_x(F(1e30)) == F(1) / F(1e30));
}

// ---- optical depth along a march ----------------------------------------------------------------

TEST_CASE_TEMPLATE("summed optical depth of 1e5 steps stays within the summation error bound", F,
                   float, double) {
    // 1e5 steps of dt = 1e-4 through σt_i uniform in [0, 2) (every tenth step empty), τ ≈ 9.
    // Reference: the same products summed in long double (exact products for float).
    // Rigorous bound (Higham, Accuracy and Stability of Numerical Algorithms, §4.2, recursive
    // summation with one rounded product per term): |τ − τ_ref| ≤ γ_n Σ|σt_i·dt|,
    // γ_n = n·u/(1 − n·u), u = ε/2, n = 1e5: 0.054 float, 1e-10 double.
    // That bound is ~300× the typical error, so a second, model-based check: with round-to-
    // nearest on pseudo-random terms the additions' errors behave as independent, uniform in
    // ±ulp(τ_k)/2, giving a random-walk σ = sqrt(Σ ulp(τ_k)²/12); assert |error| ≤ 6σ (fixed
    // seed, so deterministic; measured 0.26σ float, 1.7σ double). Compounding per-step
    // transmittances or losing the running sum's precision would fail it.
    std::mt19937_64 rng(20240611);
    const int n = 100000;
    const F dt = F(1e-4);
    F tau = F(0);
    ld tau_ref = 0, abs_sum = 0, walk_var = 0;
    for (int i = 0; i < n; ++i) {
        F sigma_t = F(2) * uniform01<F>(rng);
        if (i % 10 == 0) sigma_t = F(0);
        tau = brume::accumulate_optical_depth(tau, sigma_t, dt);
        const ld term = ld(sigma_t) * ld(dt);
        tau_ref += term;
        abs_sum += std::fabs(term);
        const ld spacing = ulp_of<F>(ld(tau));
        walk_var += spacing * spacing / 12;
    }
    const ld u = eps<F>() / 2;
    const ld gamma_n = n * u / (1 - n * u);
    const ld err = std::fabs(ld(tau) - tau_ref);
    INFO("tau = ", tau, ", tau_ref = ", double(tau_ref), ", error = ", double(err),
         ", random-walk sigma = ", double(std::sqrt(walk_var)));
    CHECK(tau_ref > 8.5L);  // the march really accumulated τ ≈ 9
    CHECK(tau_ref < 9.5L);
    CHECK(err <= gamma_n * abs_sum);
    CHECK(err <= 6 * std::sqrt(walk_var));

    // The transmittance of the summed depth inherits |Δτ| as a relative error, plus exp's ulp.
    const ld t_ref = std::exp(-tau_ref);
    const F t = brume::transmittance_from_optical_depth(tau);
    CHECK(std::fabs(ld(t) - t_ref) <= (err * (1 + err) + eps<F>()) * t_ref);
}

TEST_CASE_TEMPLATE("accumulate_optical_depth adds sigma_t*d and skips empty steps exactly", F,
                   float, double) {
    const F inf = std::numeric_limits<F>::infinity();
    CHECK(brume::accumulate_optical_depth(F(1.5), F(2), F(0.25)) == F(2));
    CHECK(brume::accumulate_optical_depth(F(1.5), inf, F(0)) == F(1.5));  // not NaN
    CHECK(brume::accumulate_optical_depth(F(1.5), F(0), inf) == F(1.5));
    CHECK(brume::accumulate_optical_depth(F(1.5), F(1), inf) == inf);
    CHECK(brume::optical_depth(F(3), F(0.5)) == F(1.5));
}

TEST_CASE_TEMPLATE("transmittance_exp2 is exp(-sigma_t*d) within the second product's rounding", F,
                   float, double) {
    // exp2(−log2(e)·τ): two rounded products, so the relative error against the exact e^(−σt·d)
    // is about ε·(1 + 2τ)/2 plus exp2's own ulp; asserted as ε·(2 + 2τ).
    const ld e = ld(std::numeric_limits<F>::epsilon());
    for (double s : {1e-6, 1e-3, 0.5, 1.0, 3.0, 17.0}) {
        for (double d : {1e-4, 0.1, 1.0, 2.5, 5.0}) {
            const F sf = F(s), df = F(d);
            const ld tau = ld(sf) * ld(df);
            if (tau > 80) continue;
            const ld want = std::exp(-tau);
            const ld got = ld(brume::transmittance_exp2(sf, df));
            INFO("sigma_t = ", s, ", d = ", d);
            CHECK(std::fabs(got - want) / want <= e * (2 + 2 * tau));
        }
    }
    CHECK(brume::transmittance_exp2(F(0), F(1e30)) == F(1));
    CHECK(brume::transmittance_exp2(F(1e30), F(0)) == F(1));
    CHECK(brume::transmittance_exp2(F(-1), F(2)) == F(1));
    CHECK(brume::transmittance_exp2(F(1), F(1e6)) == F(0));
}
