// Thermal emission: Planck's law, blackbody colour, temperature LUTs (brume/emission.hpp).
//
// Oracles:
//   - Planck: a published value (483 nm at 6000 K, the peak of a 6000 K blackbody:
//     3.1849e4 W·sr⁻¹·m⁻²·nm⁻¹; recomputed here in long double from the exact SI 2019 h, c, k
//     as 3.18479658e4, so the figure holds to 3e-5) and long-double evaluations of
//     B = c1L/λ⁵ / expm1(c2/(λT)) (expm1l, no cancellation).
//   - Chromaticity: (a) a long-double integration of the same formula against the same CIE
//     table (ref_xyz below), and (b) the Kim et al. (2002) cubic-spline fit of the Planckian
//     locus (valid 1667–25000 K). We measured (b) against (a) (last test case): it deviates
//     by at most 3.6e-4 in x and 1.0e-4 in y at the temperatures checked (2000–10000 K), and
//     by 5.6e-4 / 1.5e-4 over its whole range, so a 1e-3 tolerance against it is meaningful. 1000 K
//     and 1500 K lie outside its range and use (a) only.
#include <doctest/doctest.h>

#include <brume/emission.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using LD = long double;

// Same constants as the kernel (SI 2019, rounded to 10 digits as in brume/emission.hpp).
constexpr LD c1_nm = 1.191042972e20L;  // c1L·1e36
constexpr LD c2_nm = 1.438776877e7L;   // c2·1e9

LD ref_planck(LD lambda_nm, LD kelvin) {
    if (kelvin <= 0) return 0;
    return c1_nm / std::pow(lambda_nm, 5) / std::expm1(c2_nm / (lambda_nm * kelvin));
}

struct ref_xyz_t {
    LD x, y, z;  // normalised to y = 1
    LD sum;      // un-normalised ȳ-weighted sum Σ B·ȳ
};

// Long-double integration over the same table with the same band layout.
ref_xyz_t ref_xyz(LD kelvin) {
    LD X = 0, Y = 0, Z = 0;
    for (int i = 0; i < 95; ++i) {
        LD lambda = 360 + 5 * i;
        // Relative to the 830 nm band to avoid underflow at low T (long double has a far
        // wider exponent range, but 1 K would still underflow).
        LD xi = c2_nm / (lambda * kelvin), xr = c2_nm / (830 * kelvin);
        LD w = std::pow(830 / lambda, 5) * std::exp(-(xi - xr)) * (-std::expm1(-xr)) /
               (-std::expm1(-xi));
        X += w * brume::detail::cie1931_x.values[static_cast<std::size_t>(i)];
        Y += w * brume::detail::cie1931_y.values[static_cast<std::size_t>(i)];
        Z += w * brume::detail::cie1931_z.values[static_cast<std::size_t>(i)];
    }
    LD sum = 0;
    for (int i = 0; i < 95; ++i)
        sum += ref_planck(360 + 5 * i, kelvin) *
               brume::detail::cie1931_y.values[static_cast<std::size_t>(i)];
    return {X / Y, 1, Z / Y, sum};
}

// Kim et al. (2002), "Design of advanced color temperature control system for HDTV
// applications", J. Korean Phys. Soc. 41(6): cubic-spline fit of the CIE 1931 xy Planckian
// locus in 1/T (x) and in x (y). Valid 1667 K ≤ T ≤ 25000 K.
void kim_locus(LD T, LD& x, LD& y) {
    LD t = 1e3L / T;  // 1e3/T, so 1e9/T³ = t³ etc.
    if (T <= 4000)
        x = -0.2661239L * t * t * t - 0.2343589L * t * t + 0.8776956L * t + 0.179910L;
    else
        x = -3.0258469L * t * t * t + 2.1070379L * t * t + 0.2226347L * t + 0.240390L;
    if (T <= 2222)
        y = -1.1063814L * x * x * x - 1.34811020L * x * x + 2.18555832L * x - 0.20219683L;
    else if (T <= 4000)
        y = -0.9549476L * x * x * x - 1.37418593L * x * x + 2.09137015L * x - 0.16748867L;
    else
        y = 3.0817580L * x * x * x - 5.87338670L * x * x + 3.75112997L * x - 0.37001483L;
}

// XYZ → linear sRGB (IEC 61966-2-1, as in brume/emission.hpp) and the Y row of its exact inverse (computed in long double).
constexpr LD M[3][3] = {{3.2409699L, -1.5373832L, -0.4986108L},
                        {-0.9692436L, 1.8759675L, 0.0415551L},
                        {0.0556301L, -0.2039770L, 1.0569715L}};

struct y_row_t {
    LD r, g, b;
};
y_row_t inverse_y_row() {
    // Row 1 of M⁻¹ = (cofactor column 1) / det.
    LD det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    return {-(M[1][0] * M[2][2] - M[1][2] * M[2][0]) / det,
            (M[0][0] * M[2][2] - M[0][2] * M[2][0]) / det,
            -(M[0][0] * M[1][2] - M[0][2] * M[1][0]) / det};
}

template <class F>
std::vector<F> log_spaced(F lo, F hi, int n) {
    std::vector<F> v;
    for (int i = 0; i < n; ++i)
        v.push_back(static_cast<F>(std::exp(
            std::log(static_cast<LD>(lo)) +
            (std::log(static_cast<LD>(hi)) - std::log(static_cast<LD>(lo))) * i / (n - 1))));
    return v;
}

template <class F>
bool finite_nonneg(F v) {
    return std::isfinite(v) && v >= F(0);
}

template <class F>
F rel_tol() {
    return std::is_same_v<F, float> ? F(2e-5) : F(1e-11);
}

}  // namespace

// ---- planck ---------------------------------------------------------------------------------

TEST_CASE_TEMPLATE("planck matches published and long-double spectral radiance", F, float, double) {
    // Published: 483 nm at 6000 K = 3.1849e4 W·sr⁻¹·m⁻²·nm⁻¹ (1e-3 relative, as published).
    CHECK(brume::planck(F(483), F(6000)) == doctest::Approx(3.1849e4).epsilon(1e-3));
    // The same from the exact SI 2019 h, c, k in long double: 3.18479658e4 (the 10-digit c1L
    // of brume/emission.hpp differs from exact 2hc² by 3e-10, hence the looser double tolerance).
    CHECK(brume::planck(F(483), F(6000)) ==
          doctest::Approx(3.18479658e4).epsilon(std::max(rel_tol<F>(), F(1e-8))));
    CHECK(brume::planck(F(483), F(6000)) ==
          doctest::Approx(double(ref_planck(483, 6000))).epsilon(rel_tol<F>()));
    // Further values from ref_planck (long double, exact formula, expm1l):
    //   B(500 nm, 5778 K) = 2.6375669904e4, B(700 nm, 1500 K) = 7.9333773766e-1,
    //   B(10000 nm, 300 K) = 9.9240333436e-3, B(360 nm, 1e7 K) = 4.9187623256e9.
    CHECK(brume::planck(F(500), F(5778)) == doctest::Approx(2.6375669904e4).epsilon(rel_tol<F>()));
    CHECK(brume::planck(F(700), F(1500)) == doctest::Approx(7.9333773766e-1).epsilon(rel_tol<F>()));
    CHECK(brume::planck(F(10000), F(300)) ==
          doctest::Approx(9.9240333436e-3).epsilon(rel_tol<F>()));
    CHECK(brume::planck(F(360), F(1e7)) == doctest::Approx(4.9187623256e9).epsilon(rel_tol<F>()));
    // And those figures are what ref_planck gives (guards the helper itself).
    CHECK(static_cast<double>(ref_planck(500, 5778)) ==
          doctest::Approx(2.6375669904e4).epsilon(1e-9));
    CHECK(static_cast<double>(ref_planck(360, 1e7)) ==
          doctest::Approx(4.9187623256e9).epsilon(1e-9));
}

TEST_CASE_TEMPLATE("planck peaks where Wien's displacement law says", F, float, double) {
    // λ_max = b/T, b = 2.897771955e6 nm·K (CODATA 2018, exact from SI 2019 constants).
    for (F T : {F(1000), F(3000), F(5778), F(10000)}) {
        const F wien = F(2.897771955e6) / T;
        // Geometric scan over [λw/4, 4λw], relative step 1.4e-4.
        const int n = 20001;
        F best = F(0), best_lambda = F(0);
        for (int i = 0; i < n; ++i) {
            F lambda = static_cast<F>(wien / 4 * std::exp(std::log(16.0L) * i / (n - 1)));
            F b = brume::planck(lambda, T);
            if (b > best) {
                best = b;
                best_lambda = lambda;
            }
        }
        // The peak is flat: float rounding noise (~1e-6 relative) moves the argmax by ~1e-3.
        const double tol = std::is_same_v<F, float> ? 2e-3 : 2e-4;
        CHECK(best_lambda == doctest::Approx(wien).epsilon(tol));
    }
}

TEST_CASE_TEMPLATE("planck is exactly zero at and near absolute zero, never NaN", F, float,
                   double) {
    CHECK(brume::planck(F(360), F(0)) == F(0));
    CHECK(brume::planck(F(830), F(0)) == F(0));
    CHECK(brume::planck(F(10000), F(0)) == F(0));
    CHECK(brume::planck(F(360), F(1)) == F(0));
    CHECK(brume::planck(F(360), F(-5)) == F(0));
    CHECK(brume::planck(F(360), std::numeric_limits<F>::denorm_min()) == F(0));
    // Finite and non-negative over the visible range for T from 0 to 1e7 K.
    std::vector<F> temps = log_spaced(F(1e-3), F(1e7), 300);
    temps.push_back(F(0));
    for (F T : temps) {
        for (int i = 0; i < 95; ++i) {
            F b = brume::planck(F(360 + 5 * i), T);
            REQUIRE(finite_nonneg(b));
        }
    }
}

// ---- blackbody_xyz --------------------------------------------------------------------------

TEST_CASE_TEMPLATE("blackbody_xyz chromaticity follows the Planckian locus", F, float, double) {
    for (double T : {1000.0, 1500.0, 2000.0, 3000.0, 4000.0, 5000.0, 6500.0, 10000.0}) {
        CAPTURE(T);
        auto xyz = brume::blackbody_xyz(F(T));
        const double s = double(xyz.x) + double(xyz.y) + double(xyz.z);
        const double x = xyz.x / s, y = xyz.y / s;
        // Oracle (a): long-double integration with the same table (all temperatures).
        ref_xyz_t r = ref_xyz(T);
        const double rs = double(r.x + r.y + r.z);
        CHECK(std::fabs(x - double(r.x) / rs) < 1e-6);
        CHECK(std::fabs(y - double(r.y) / rs) < 1e-6);
        // Oracle (b): Kim et al. (2002), only inside its 1667–25000 K range.
        if (T >= 1667) {
            LD kx, ky;
            kim_locus(T, kx, ky);
            CHECK(std::fabs(x - double(kx)) < 1e-3);
            CHECK(std::fabs(y - double(ky)) < 1e-3);
        }
    }
}

TEST_CASE_TEMPLATE("blackbody_xyz has Y = 1 and stays finite and non-negative from 1 K to 1e7 K", F,
                   float, double) {
    std::vector<F> temps = log_spaced(F(1), F(1e7), 200);
    for (F T : {F(0), F(-1), F(1e-20), F(1e30), std::numeric_limits<F>::max(),
                std::numeric_limits<F>::infinity()})
        temps.push_back(T);
    for (F T : temps) {
        CAPTURE(T);
        auto xyz = brume::blackbody_xyz(T);
        REQUIRE(finite_nonneg(xyz.x));
        REQUIRE(finite_nonneg(xyz.z));
        CHECK(std::fabs(xyz.y - F(1)) <= F(1e-6));
    }
    // At 1 K only the 830 nm band survives: the colour is that band's.
    auto cold = brume::blackbody_xyz(F(1));
    CHECK(cold.x == doctest::Approx(1.251141e-6 / 4.5181e-7).epsilon(1e-6));
    CHECK(cold.z == F(0));
}

// ---- blackbody_rgb --------------------------------------------------------------------------

TEST_CASE_TEMPLATE("blackbody_rgb is non-negative with unit luminance", F, float, double) {
    const y_row_t yr = inverse_y_row();
    // The Y row is the familiar Rec. 709 luma row to 4 digits.
    CHECK(double(yr.r) == doctest::Approx(0.2126).epsilon(1e-3));
    CHECK(double(yr.g) == doctest::Approx(0.7152).epsilon(1e-3));
    CHECK(double(yr.b) == doctest::Approx(0.0722).epsilon(1e-3));
    const double tol = std::is_same_v<F, float> ? 1e-5 : 1e-6;  // white's own Y is 1 − 2e-8
    for (F T : log_spaced(F(1), F(1e7), 200)) {
        CAPTURE(T);
        auto rgb = brume::blackbody_rgb(T);
        REQUIRE(finite_nonneg(rgb.x));
        REQUIRE(finite_nonneg(rgb.y));
        REQUIRE(finite_nonneg(rgb.z));
        const double lum = double(yr.r * rgb.x + yr.g * rgb.y + yr.b * rgb.z);
        CHECK(std::fabs(lum - 1) < tol);
        // Out-of-gamut colours were desaturated just enough: the smallest component is 0 or
        // the colour was already inside the gamut.
        CHECK(std::min({rgb.x, rgb.y, rgb.z}) >= F(0));
    }
    auto d65ish = brume::blackbody_rgb(F(6500));
    CHECK(std::fabs(d65ish.x - F(1)) < F(0.1));
    CHECK(std::fabs(d65ish.y - F(1)) < F(0.1));
    CHECK(std::fabs(d65ish.z - F(1)) < F(0.1));
    // Warm is red-heavy, hot is blue-heavy.
    auto warm = brume::blackbody_rgb(F(2000)), hot = brume::blackbody_rgb(F(20000));
    CHECK(warm.x > warm.y);
    CHECK(warm.y > warm.z);
    CHECK(hot.z > hot.x);
}

// ---- blackbody_luminance ------------------------------------------------------------------

TEST_CASE_TEMPLATE("blackbody_luminance integrates B against ybar", F, float, double) {
    for (double T : {1000.0, 2000.0, 5778.0, 1e5}) {
        CAPTURE(T);
        const double ref = double(ref_xyz(T).sum) * 5;
        CHECK(double(brume::blackbody_luminance(F(T))) ==
              doctest::Approx(ref).epsilon(rel_tol<F>()));
    }
    CHECK(brume::blackbody_luminance(F(0)) == F(0));
    CHECK(brume::blackbody_luminance(F(1)) == F(0));
    // Stefan–Boltzmann-like growth: increasing with T.
    F prev = F(0);
    for (F T : log_spaced(F(500), F(1e7), 100)) {
        F l = brume::blackbody_luminance(T);
        CHECK(l > prev);
        prev = l;
    }
}

// ---- LUT ------------------------------------------------------------------------------------

TEST_CASE_TEMPLATE("build_blackbody_lut rejects bad arguments naming them", F, float, double) {
    using brume::build_blackbody_lut;
    using brume::lut_scaling;
    const F inf = std::numeric_limits<F>::infinity(), nan = std::numeric_limits<F>::quiet_NaN();
    CHECK_THROWS_WITH_AS(build_blackbody_lut(1, F(1000), F(2000)), doctest::Contains("entries"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(0, F(1000), F(2000)), doctest::Contains("entries"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(-3, F(1000), F(2000)), doctest::Contains("entries"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(0), F(2000)), doctest::Contains("kelvin_lo"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(-1), F(2000)), doctest::Contains("kelvin_lo"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, nan, F(2000)), doctest::Contains("kelvin_lo"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), F(1000)), doctest::Contains("kelvin_hi"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), F(500)), doctest::Contains("kelvin_hi"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), inf), doctest::Contains("kelvin_hi"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), nan), doctest::Contains("kelvin_hi"),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), F(2000), lut_scaling::radiance, F(-1)),
                         doctest::Contains("radiance_scale"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), F(2000), lut_scaling::radiance, nan),
                         doctest::Contains("radiance_scale"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(build_blackbody_lut(2, F(1000), F(2000), static_cast<lut_scaling>(7)),
                         doctest::Contains("scaling"), std::invalid_argument);
    // The message also states the allowed range.
    CHECK_THROWS_WITH_AS(build_blackbody_lut(1, F(1000), F(2000)),
                         doctest::Contains("2 <= entries"), std::invalid_argument);
    CHECK_NOTHROW(build_blackbody_lut(2, F(1000), F(2000)));
}

TEST_CASE_TEMPLATE("lut_lookup reproduces nodes, interpolates linearly and clamps", F, float,
                   double) {
    using V = glm::vec<3, F>;
    // A dyadic spacing (9 nodes, 1000 K apart): every node position is computed exactly, so
    // the lookup returns the stored entries bit for bit.
    const int n = 9;
    const F lo = F(1000), hi = F(9000);
    const std::vector<V> lut = brume::build_blackbody_lut(n, lo, hi);
    REQUIRE(lut.size() == std::size_t(n));
    auto fetch = [&](int i) {
        REQUIRE(i >= 0);
        REQUIRE(i < int(lut.size()));
        return lut[std::size_t(i)];
    };
    auto look = [&](F T) { return brume::lut_lookup(T, lo, hi, n, fetch); };
    for (int k = 0; k < n; ++k) {
        const F T = brume::lut_node_kelvin(k, n, lo, hi);
        CHECK(T == F(1000 + 1000 * k));
        CHECK(look(T) == lut[std::size_t(k)]);
        CHECK(lut[std::size_t(k)] == brume::blackbody_rgb(T));
    }
    // Linear between nodes.
    for (int k = 0; k + 1 < n; ++k) {
        for (F f : {F(0.25), F(0.5), F(0.75)}) {
            const V got = look(F(1000 + 1000 * k) + F(1000) * f);
            const V want = lut[std::size_t(k)] * (F(1) - f) + lut[std::size_t(k + 1)] * f;
            for (int c = 0; c < 3; ++c) CHECK(got[c] == doctest::Approx(want[c]).epsilon(1e-6));
        }
    }
    // Clamped outside, and robust to non-finite input.
    CHECK(look(F(0)) == lut.front());
    CHECK(look(F(-1e30)) == lut.front());
    CHECK(look(F(999.9)) == lut.front());
    CHECK(look(F(9000.1)) == lut.back());
    CHECK(look(F(1e30)) == lut.back());
    CHECK(look(std::numeric_limits<F>::infinity()) == lut.back());
    CHECK(look(std::numeric_limits<F>::quiet_NaN()) == lut.front());
    // Degenerate ranges: a step at lo; a single entry.
    CHECK(brume::lut_lookup(F(999), lo, lo, n, fetch) == lut.front());
    CHECK(brume::lut_lookup(F(1000), lo, lo, n, fetch) == lut.back());
    CHECK(brume::lut_lookup(F(5000), lo, hi, 1, fetch) == lut.front());

    // A non-dyadic grid: nodes reproduced to ~1 ulp.
    const int m = 77;
    const F lo2 = F(800), hi2 = F(12345);
    const std::vector<V> lut2 = brume::build_blackbody_lut(m, lo2, hi2);
    auto fetch2 = [&](int i) {
        REQUIRE(i >= 0);
        REQUIRE(i < m);
        return lut2[std::size_t(i)];
    };
    for (int k = 0; k < m; ++k) {
        const V got =
            brume::lut_lookup(brume::lut_node_kelvin(k, m, lo2, hi2), lo2, hi2, m, fetch2);
        for (int c = 0; c < 3; ++c)
            CHECK(got[c] == doctest::Approx(lut2[std::size_t(k)][c])
                                .epsilon(std::is_same_v<F, float> ? 1e-6 : 1e-14));
    }
    CHECK(brume::lut_lookup(hi2, lo2, hi2, m, fetch2) == lut2.back());
    CHECK(brume::lut_lookup(lo2, lo2, hi2, m, fetch2) == lut2.front());
}

TEST_CASE_TEMPLATE("radiance-scaled LUT grows monotonically with temperature", F, float, double) {
    const y_row_t yr = inverse_y_row();
    const int n = 64;
    const F lo = F(800), hi = F(20000), scale = F(1e-3);
    auto lut = brume::build_blackbody_lut(n, lo, hi, brume::lut_scaling::radiance, scale);
    double prev = 0;
    for (int k = 0; k < n; ++k) {
        const F T = brume::lut_node_kelvin(k, n, lo, hi);
        const auto& c = lut[std::size_t(k)];
        const double lum = double(yr.r * c.x + yr.g * c.y + yr.b * c.z);
        CHECK(lum > prev);
        CHECK(lum == doctest::Approx(double(brume::blackbody_luminance(T) * scale)).epsilon(1e-5));
        for (int i = 0; i < 3; ++i) CHECK(std::isfinite(c[i]));
        prev = lum;
    }
    // Chromaticity scaling keeps Y = 1 at every node.
    for (const auto& c : brume::build_blackbody_lut(n, lo, hi))
        CHECK(double(yr.r * c.x + yr.g * c.y + yr.b * c.z) == doctest::Approx(1).epsilon(1e-5));
}

// ---- density_to_temperature -----------------------------------------------------------------

TEST_CASE_TEMPLATE("density_to_temperature is a clamped linear remap", F, float, double) {
    using brume::density_to_temperature;
    CHECK(density_to_temperature(F(0.1), F(0.1), F(0.9), F(500), F(3000)) == F(500));
    CHECK(density_to_temperature(F(0.9), F(0.1), F(0.9), F(500), F(3000)) == F(3000));
    CHECK(density_to_temperature(F(0.5), F(0.1), F(0.9), F(500), F(3000)) == doctest::Approx(1750));
    CHECK(density_to_temperature(F(-4), F(0.1), F(0.9), F(500), F(3000)) == F(500));
    CHECK(density_to_temperature(F(40), F(0.1), F(0.9), F(500), F(3000)) == F(3000));
    // Reversed density range maps reversed.
    CHECK(density_to_temperature(F(0.9), F(0.9), F(0.1), F(500), F(3000)) == F(500));
    CHECK(density_to_temperature(F(0.1), F(0.9), F(0.1), F(500), F(3000)) == F(3000));
    // Degenerate range: a step at density_lo, finite everywhere.
    CHECK(density_to_temperature(F(0.4), F(0.5), F(0.5), F(500), F(3000)) == F(500));
    CHECK(density_to_temperature(F(0.5), F(0.5), F(0.5), F(500), F(3000)) == F(3000));
    CHECK(density_to_temperature(F(0.6), F(0.5), F(0.5), F(500), F(3000)) == F(3000));
    // A subnormal span and a NaN density stay finite.
    const F tiny = std::numeric_limits<F>::denorm_min();
    CHECK(std::isfinite(density_to_temperature(F(0.6), F(0), tiny, F(500), F(3000))));
    CHECK(std::isfinite(
        density_to_temperature(std::numeric_limits<F>::quiet_NaN(), F(0), F(1), F(500), F(3000))));
}

// ---- measured float error (the figures quoted in emission.hpp) -----------------------------

TEST_CASE("measured float error of the emission kernels against long double") {
    // planck: λ ∈ [100, 20000] nm (120 log-spaced) × T ∈ [1, 1e7] K (400 log-spaced), float
    // inputs, reference ref_planck on the same (exactly converted) inputs; only where the
    // reference is a normal float. Bucketed by the Planck argument x.
    double planck_all = 0, planck_x30 = 0, planck_x1 = 0, worst_x = 0;
    for (float lambda : log_spaced(100.0f, 20000.0f, 120)) {
        for (float T : log_spaced(1.0f, 1e7f, 400)) {
            const LD ref = ref_planck(lambda, T);
            if (ref < LD(std::numeric_limits<float>::min()) ||
                ref > LD(std::numeric_limits<float>::max()))
                continue;
            const double err = double(std::fabs((LD(brume::planck(lambda, T)) - ref) / ref));
            const double x = double(c2_nm / (LD(lambda) * LD(T)));
            if (err > planck_all) {
                planck_all = err;
                worst_x = x;
            }
            if (x <= 30) planck_x30 = std::max(planck_x30, err);
            if (x <= 1) planck_x1 = std::max(planck_x1, err);
        }
    }
    MESSAGE("planck float max rel err: all " << planck_all << " (at x = " << worst_x << "), x<=30 "
                                             << planck_x30 << ", x<=1 " << planck_x1);
    CHECK(planck_all < 1.5e-5);
    CHECK(planck_x30 < 3e-6);
    CHECK(planck_x1 < 1e-6);

    // blackbody_xyz / blackbody_rgb: T ∈ [1, 1e7] K, 400 log-spaced float temperatures.
    const y_row_t yr = inverse_y_row();
    double chroma = 0, ratio = 0, rgb_abs = 0, lum_err = 0;
    for (float T : log_spaced(1.0f, 1e7f, 400)) {
        const ref_xyz_t r = ref_xyz(T);
        const auto xyz = brume::blackbody_xyz(T);
        const LD s = xyz.x + LD(xyz.y) + xyz.z, rs = r.x + r.y + r.z;
        chroma = std::max({chroma, double(std::fabs(xyz.x / s - r.x / rs)),
                           double(std::fabs(xyz.y / s - r.y / rs))});
        ratio = std::max(ratio, double(std::fabs((xyz.x - r.x) / r.x)));
        if (r.z > 1e-6L) ratio = std::max(ratio, double(std::fabs((xyz.z - r.z) / r.z)));
        // RGB reference: the same matrix and desaturation in long double.
        LD c[3];
        for (int i = 0; i < 3; ++i) c[i] = M[i][0] * r.x + M[i][1] * r.y + M[i][2] * r.z;
        const LD m = std::min({LD(0), c[0], c[1], c[2]});
        const auto rgb = brume::blackbody_rgb(T);
        for (int i = 0; i < 3; ++i)
            rgb_abs = std::max(rgb_abs, double(std::fabs(rgb[i] - (c[i] - m) / (1 - m))));
        lum_err =
            std::max(lum_err, double(std::fabs(yr.r * rgb.x + yr.g * rgb.y + yr.b * rgb.z - 1)));
    }
    MESSAGE("blackbody_xyz float: chromaticity abs " << chroma << ", X/Y Z/Y rel " << ratio);
    MESSAGE("blackbody_rgb float: component abs " << rgb_abs << ", luminance abs " << lum_err);
    CHECK(chroma < 2e-7);
    CHECK(ratio < 3e-6);
    CHECK(rgb_abs < 4e-6);
    CHECK(lum_err < 5e-7);

    double lum_rel = 0;
    for (float T : log_spaced(300.0f, 1e7f, 300)) {
        const LD ref = ref_xyz(T).sum * 5;
        lum_rel = std::max(lum_rel, double(std::fabs((brume::blackbody_luminance(T) - ref) / ref)));
    }
    MESSAGE("blackbody_luminance float max rel err (300 K .. 1e7 K): " << lum_rel);
    CHECK(lum_rel < 5e-6);

    // Kim et al. vs the long-double integration, 1667–25000 K (the oracle's own fidelity to
    // this table; quoted in the file comment).
    double kim_dx = 0, kim_dy = 0;
    for (double T : log_spaced(1667.0, 25000.0, 200)) {
        const ref_xyz_t r = ref_xyz(T);
        const LD rs = r.x + r.y + r.z;
        LD kx, ky;
        kim_locus(T, kx, ky);
        kim_dx = std::max(kim_dx, double(std::fabs(kx - r.x / rs)));
        kim_dy = std::max(kim_dy, double(std::fabs(ky - r.y / rs)));
    }
    MESSAGE("Kim et al. vs long-double locus over 1667..25000 K: dx " << kim_dx << ", dy "
                                                                      << kim_dy);
}
