// numerics_measure.hpp - the measurement behind brume-numerics and docs/numerics.md.
//
// For every public kernel: sample its domain deterministically (log-spaced grids and a
// fixed-seed mt19937_64 with a hand-made uniform conversion, so every platform draws the same
// inputs), evaluate the kernel in F = float or double, and compare with a reference evaluated
// in long double on the same F inputs (cast up exactly). The reference is an independent
// formula where one exists, otherwise the long-double instantiation of the same kernel; the
// table says which.
//
// Error measures (the `relative to` column of the table):
//   |ref|      rel = |f − r| / max(|r|, N),  N the smallest normal F (so results that
//              underflow count by their absolute error against N);
//              ulp = |f − fl(r)| / ulp(fl(r)), fl(r) the reference rounded to F, ulp(y) the
//              spacing of F at |y| (2^(e−p) for |y| in [2^(e−1), 2^e), p significand bits;
//              denorm_min below N).
//   largest component (vectors): rel = max_i |f_i − r_i| / max_j |r_j| and
//              ulp = max_i |f_i − fl(r_i)| / ulp(max_j |r_j|).
//   1 (cosθ):  absolute error, and ulp in units of ulp(1) = ε (the result spans [−1, 1] and
//              crosses 0, where a relative measure says nothing about the sampler).
// A sample is `bad` when the kernel returns a non-finite value, a negative value where it
// promises ≥ 0, a cosθ outside [−1, 1], or (intersect_box) a hit flag that disagrees with the
// reference. The test tests/test_numerics_doc.cpp requires no bad samples.
//
// Used by examples/numerics.cpp (the tool) and tests/test_numerics_doc.cpp (which checks the
// figures quoted in docs/numerics.md against a fresh measurement).
#pragma once

#include <brume/brume.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace brume_numerics {

using ld = long double;

// ---- error bookkeeping ------------------------------------------------------------------------

/// Spacing of F at |y|: 2^(e − p) for |y| in [2^(e−1), 2^e); denorm_min below the normal range.
template <class F>
ld ulp_of(ld y) {
    y = std::fabs(y);
    if (y < ld(std::numeric_limits<F>::min())) return ld(std::numeric_limits<F>::denorm_min());
    int e = 0;
    std::frexp(y, &e);
    return std::ldexp(ld(1), e - std::numeric_limits<F>::digits);
}

/// Shortest round-trip-ish text of an input value (9 digits for float, 17 for double).
template <class F>
std::string num(F x) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*g", std::numeric_limits<F>::max_digits10, double(x));
    return buf;
}

struct stats {
    ld max_rel = 0;
    ld max_ulp = 0;
    long samples = 0;
    long bad = 0;
    std::string worst;      ///< inputs of the sample with the largest relative error
    std::string first_bad;  ///< inputs and result of the first bad sample
};

template <class F>
struct recorder {
    stats s;

    template <class Describe>
    void flag_bad(Describe&& describe, const std::string& why) {
        if (s.bad++ == 0) s.first_bad = describe() + ": " + why;
    }

    template <class Describe>
    void update(ld rel, ld ulp, Describe&& describe) {
        if (std::isnan(rel) || std::isnan(ulp)) rel = ulp = std::numeric_limits<ld>::infinity();
        if (ulp > s.max_ulp) s.max_ulp = ulp;
        if (rel > s.max_rel) {
            s.max_rel = rel;
            s.worst = describe();
        }
    }

    /// One scalar result, measured relative to |ref| (floored at the smallest normal).
    template <class Describe>
    void scalar(F got, ld ref, Describe&& describe, bool non_negative = true, bool count = true) {
        if (count) ++s.samples;
        if (!std::isfinite(got) && std::isfinite(ref)) flag_bad(describe, "non-finite " + num(got));
        if (non_negative && got < F(0)) flag_bad(describe, "negative " + num(got));
        if (ld(got) == ref) return update(0, 0, describe);
        const ld rel =
            std::fabs(ld(got) - ref) / std::max(std::fabs(ref), ld(std::numeric_limits<F>::min()));
        const F rounded = F(ref);
        const ld ulp = std::fabs(ld(got) - ld(rounded)) / ulp_of<F>(ld(rounded));
        update(rel, ulp, describe);
    }

    /// One scalar result measured against a fixed scale (absolute error / scale).
    template <class Describe>
    void scaled(F got, ld ref, ld scale, Describe&& describe, bool count = true) {
        if (count) ++s.samples;
        if (!std::isfinite(got)) flag_bad(describe, "non-finite " + num(got));
        const ld rel = std::fabs(ld(got) - ref) / scale;
        const ld ulp = std::fabs(ld(got) - ld(F(ref))) / ulp_of<F>(scale);
        update(rel, ulp, describe);
    }

    /// A 3-vector result, measured relative to its largest reference component.
    template <class Describe>
    void vector(const glm::vec<3, F>& got, const glm::vec<3, ld>& ref, Describe&& describe,
                bool non_negative, bool count = true) {
        if (count) ++s.samples;
        ld scale = std::max({std::fabs(ref.x), std::fabs(ref.y), std::fabs(ref.z)});
        scale = std::max(scale, ld(std::numeric_limits<F>::min()));
        ld rel = 0, ulp = 0;
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(got[i])) flag_bad(describe, "non-finite component " + num(got[i]));
            if (non_negative && got[i] < F(0))
                flag_bad(describe, "negative component " + num(got[i]));
            rel = std::max(rel, std::fabs(ld(got[i]) - ref[i]) / scale);
            ulp = std::max(ulp, std::fabs(ld(got[i]) - ld(F(ref[i]))) / ulp_of<F>(scale));
        }
        update(rel, ulp, describe);
    }
};

// ---- deterministic inputs ---------------------------------------------------------------------

/// mt19937_64 with a hand-made conversion: the top 53 bits of one draw, scaled to [0, 1)
/// (std::uniform_real_distribution is not specified bit-for-bit across libraries).
struct source {
    std::mt19937_64 engine;
    explicit source(std::uint64_t seed) : engine(seed) {}
    ld uniform() { return ld(engine() >> 11) * std::ldexp(ld(1), -53); }
    ld uniform(ld lo, ld hi) { return lo + (hi - lo) * uniform(); }
    /// Log-uniform in [lo, hi], lo > 0.
    ld log_uniform(ld lo, ld hi) {
        return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * uniform());
    }
    int pick(int n) { return int(engine() % std::uint64_t(n)); }
};

/// n values lo·(hi/lo)^(k/(n−1)), k = 0 … n−1, computed in long double and rounded to F.
template <class F>
std::vector<F> log_grid(ld lo, ld hi, int n) {
    std::vector<F> v;
    for (int k = 0; k < n; ++k)
        v.push_back(F(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * ld(k) / ld(n - 1))));
    return v;
}

/// 24 exponents j spread over 1 … p (p = significand bits): for float 1 … 24, for double a
/// spread up to 53, so both precisions get the same number of samples near ±1.
template <class F>
std::vector<int> near_one_exponents() {
    std::vector<int> js;
    constexpr int p = std::numeric_limits<F>::digits;
    for (int k = 1; k <= 24; ++k) js.push_back(std::max(1, int(std::lround(double(k) * p / 24.0))));
    return js;
}

/// cosθ values: ±1, 0, ±(1 − 2^-j), ±(1 − 1e-7) and 100 uniform in [−1, 1].
template <class F>
std::vector<F> cos_grid(source& rng) {
    std::vector<F> c{F(-1), F(0), F(1), F(1 - 1e-7L), F(-(1 - 1e-7L))};
    for (int j : near_one_exponents<F>()) {
        c.push_back(F(1 - std::ldexp(ld(1), -j)));
        c.push_back(F(-(1 - std::ldexp(ld(1), -j))));
    }
    for (int k = 0; k < 100; ++k) c.push_back(F(rng.uniform(-1, 1)));
    return c;
}

/// Asymmetry values: 0, ±1e-6, ±1e-3, and ±(1 − a) for 81 values of a log-spaced in [1e-4, 1]
/// (g from 0 to ±0.9999).
template <class F>
std::vector<F> g_grid() {
    std::vector<F> g{F(0), F(1e-6L), F(-1e-6L), F(1e-3L), F(-1e-3L)};
    for (F a : log_grid<F>(1e-4L, 1, 81)) {
        g.push_back(F(1 - ld(a)));
        g.push_back(F(-(1 - ld(a))));
    }
    return g;
}

/// A random cosθ: uniform in [−1, 1], or (a quarter each) log-uniformly close to +1 or −1.
template <class F>
F random_cos(source& rng) {
    switch (rng.pick(4)) {
        case 0: return F(1 - rng.log_uniform(1e-9L, 2));
        case 1: return F(rng.log_uniform(1e-9L, 2) - 1);
        default: return F(rng.uniform(-1, 1));
    }
}

/// A random asymmetry in [−0.9999, 0.9999]: uniform, or (half) with 1 − |g| log-uniform.
template <class F>
F random_g(source& rng) {
    const ld sign = rng.pick(2) ? 1 : -1;
    if (rng.pick(2)) return F(sign * (1 - rng.log_uniform(1e-4L, 1)));
    return F(sign * rng.uniform(0, 0.9999L));
}

/// A random u in [0, 1]: uniform, or (a quarter each) log-uniformly close to 0 or to 1.
template <class F>
F random_u(source& rng) {
    switch (rng.pick(4)) {
        case 0: return F(rng.log_uniform(1e-9L, 1));
        case 1: return F(1 - rng.log_uniform(1e-9L, 1));
        default: return F(rng.uniform());
    }
}

// ---- references in long double ----------------------------------------------------------------

inline constexpr ld inv_four_pi = 0.0795774715459476678844418816862571810L;

/// −expm1(−x) = 1 − e^(−x).
inline ld ref_one_minus_exp(ld x) { return -std::expm1(-x); }

inline ld ref_one_minus_exp_over_x(ld x) {
    if (x == 0) return 1;
    if (std::isinf(x)) return 0;
    return -std::expm1(-x) / x;
}

/// HG with its base written as (g − cosθ)² + (1 − cosθ)(1 + cosθ) = 1 + g² − 2g·cosθ: both
/// terms are non-negative, so it has no cancellation for either sign of g (the naive
/// 1 + g² − 2g·cosθ in long double would lose ~27 of its 64 bits at g = 0.9999, cosθ → 1:
/// enough for float inputs, not for double).
inline ld ref_hg(ld c, ld g) {
    const ld base = (g - c) * (g - c) + (1 - c) * (1 + c);
    return inv_four_pi * (1 - g) * (1 + g) / (base * std::sqrt(base));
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

// Planck constants as in brume/emission.hpp (from the SI 2019 exact h, c and k).
inline constexpr ld c1_nm = 1.191042972e20L;  // c1L·1e36
inline constexpr ld c2_nm = 1.438776877e7L;   // c2·1e9

/// B(λ, T) = c1/λ⁵ / expm1(c2/(λT)); 0 for T ≤ 0 and where expm1 overflows long double.
inline ld ref_planck(ld lambda, ld kelvin) {
    if (kelvin <= 0) return 0;
    const ld l2 = lambda * lambda;
    return c1_nm / (l2 * l2 * lambda) / std::expm1(c2_nm / (lambda * kelvin));
}

inline ld cie(const auto& table, int i) { return ld(table.values[std::size_t(i)]); }

/// XYZ / Y by direct summation over the 95 CIE bands, with B(λ)/B(830 nm) as
/// (830/λ)⁵ · e^(−(c2/T)(830 − λ)/(830λ)) · expm1(c2/(830T))/expm1(c2/(λT)) (using expm1 where the
/// kernel uses 1 − e^(−x)), so that 1 K does not underflow; (830 − λ)/(830λ) rather than
/// 1/λ − 1/830 keeps the exponent free of cancellation.
inline glm::vec<3, ld> ref_xyz(ld kelvin) {
    ld X = 0, Y = 0, Z = 0;
    const ld k = c2_nm / kelvin;
    for (int i = 0; i < 95; ++i) {
        const ld lambda = 360 + 5 * i;
        const ld r = 830 / lambda;
        const ld w = r * r * r * r * r * std::exp(-k * (830 - lambda) / (830 * lambda)) *
                     std::expm1(-k / 830) / std::expm1(-k / lambda);
        X += w * cie(brume::detail::cie1931_x, i);
        Y += w * cie(brume::detail::cie1931_y, i);
        Z += w * cie(brume::detail::cie1931_z, i);
    }
    return {X / Y, 1, Z / Y};
}

/// XYZ → linear sRGB (the matrix of brume/emission.hpp, IEC 61966-2-1), then the kernel's documented desaturation toward white.
inline glm::vec<3, ld> ref_rgb(ld kelvin) {
    const glm::vec<3, ld> c = ref_xyz(kelvin);
    ld rgb[3] = {3.2409699L * c.x - 1.5373832L * c.y - 0.4986108L * c.z,
                 -0.9692436L * c.x + 1.8759675L * c.y + 0.0415551L * c.z,
                 0.0556301L * c.x - 0.2039770L * c.y + 1.0569715L * c.z};
    const ld m = std::min({ld(0), rgb[0], rgb[1], rgb[2]});
    return {(rgb[0] - m) / (1 - m), (rgb[1] - m) / (1 - m), (rgb[2] - m) / (1 - m)};
}

inline ld ref_luminance(ld kelvin) {
    ld sum = 0;
    for (int i = 0; i < 95; ++i)
        sum += ref_planck(360 + 5 * i, kelvin) * cie(brume::detail::cie1931_y, i);
    return sum * 5;
}

/// The polynomial density field used by the shadow and march measurements: positive on
/// [−1, 1]³ (≥ 0.25), cheap, and the same expression in every precision.
template <class G>
G field(const glm::vec<3, G>& p) {
    return G(1) + G(0.5) * p.x + G(0.25) * p.y * p.z + G(0.125) * p.x * p.x;
}

template <class F>
glm::vec<3, F> random_unit(source& rng) {
    // Uniform on the sphere: z uniform in [−1, 1], φ uniform; normalised in long double, then
    // rounded to F (so |v| = 1 within F's rounding).
    const ld z = rng.uniform(-1, 1), phi = rng.uniform(0, 6.283185307179586476925286766559L);
    const ld r = std::sqrt(std::max(ld(0), 1 - z * z));
    return {F(r * std::cos(phi)), F(r * std::sin(phi)), F(z)};
}

template <class F>
glm::vec<3, ld> up(const glm::vec<3, F>& v) {
    return {ld(v.x), ld(v.y), ld(v.z)};
}

template <class F>
std::string num(const glm::vec<3, F>& v) {
    return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")";
}

// ---- the kernels ------------------------------------------------------------------------------

template <class F>
stats measure_transmittance() {
    recorder<F> rec;
    source rng(101);
    auto one = [&](F sigma_t, F d) {
        rec.scalar(brume::transmittance(sigma_t, d), std::exp(-(ld(sigma_t) * ld(d))),
                   [&] { return "sigma_t = " + num(sigma_t) + ", d = " + num(d); });
    };
    std::vector<F> sig = log_grid<F>(1e-6L, 1e4L, 61), dist = log_grid<F>(1e-4L, 1e2L, 61);
    sig.push_back(F(0));
    dist.push_back(F(0));
    for (F s : sig)
        for (F d : dist) one(s, d);
    for (int k = 0; k < 100000; ++k)
        one(F(rng.log_uniform(1e-6L, 1e4L)), F(rng.log_uniform(1e-4L, 1e2L)));
    return rec.s;
}

/// x ∈ {0, +inf} ∪ log-spaced [1e-12, 1e6] ∪ the 400 F values either side of ln 2 ∪ uniform
/// [0, 4]; negative: −log-spaced [1e-12, 50] (only for one_minus_exp).
template <class F>
std::vector<F> exp_arguments(bool with_negative) {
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
    for (int k = 0; k < 2000; ++k) x.push_back(F(rng.uniform(0, 4)));
    for (int k = 0; k < 50000; ++k) x.push_back(F(rng.uniform(0, 4)));
    for (int k = 0; k < 50000; ++k) x.push_back(F(rng.log_uniform(1e-12L, 1e6L)));
    if (with_negative) {
        for (F v : log_grid<F>(1e-12L, 50, 1001)) x.push_back(-v);
        for (int k = 0; k < 50000; ++k) x.push_back(-F(rng.log_uniform(1e-12L, 50)));
    }
    return x;
}

template <class F>
stats measure_one_minus_exp() {
    recorder<F> rec;
    for (F x : exp_arguments<F>(true))
        rec.scalar(
            brume::one_minus_exp(x), ref_one_minus_exp(ld(x)), [&] { return "x = " + num(x); },
            x >= F(0));
    return rec.s;
}

template <class F>
stats measure_one_minus_exp_over_x() {
    recorder<F> rec;
    std::vector<F> xs = exp_arguments<F>(false);
    // Same count as one_minus_exp: the negative block is replaced by more of [0, 4].
    source rng(203);
    for (int k = 0; k < 51001; ++k) xs.push_back(F(rng.uniform(0, 4)));
    for (F x : xs)
        rec.scalar(brume::one_minus_exp_over_x(x), ref_one_minus_exp_over_x(ld(x)),
                   [&] { return "x = " + num(x); });
    return rec.s;
}

template <class F>
stats measure_single_scatter_albedo() {
    recorder<F> rec;
    source rng(303);
    auto one = [&](F sigma_s, F sigma_t) {
        const ld ref = sigma_t > F(0) ? ld(sigma_s) / ld(sigma_t) : 0;
        rec.scalar(brume::single_scatter_albedo(sigma_s, sigma_t), ref,
                   [&] { return "sigma_s = " + num(sigma_s) + ", sigma_t = " + num(sigma_t); });
    };
    one(F(0), F(0));
    one(F(0), F(1));
    for (int k = 0; k < 49999; ++k) {
        const ld t = rng.log_uniform(1e-6L, 1e6L);
        const ld w = rng.uniform();
        one(F(t * w), F(t));
    }
    return rec.s;
}

template <class F>
stats measure_hg_phase() {
    recorder<F> rec;
    source rng(404);
    const std::vector<F> cs = cos_grid<F>(rng);
    auto one = [&](F c, F g) {
        rec.scalar(brume::hg_phase(c, g), ref_hg(ld(c), ld(g)),
                   [&] { return "cos_theta = " + num(c) + ", g = " + num(g); });
    };
    for (F g : g_grid<F>())
        for (F c : cs) one(c, g);
    for (int k = 0; k < 400000; ++k) one(random_cos<F>(rng), random_g<F>(rng));
    return rec.s;
}

template <class F>
stats measure_dual_lobe_hg_phase() {
    recorder<F> rec;
    source rng(505);
    const std::vector<F> cs = cos_grid<F>(rng);
    for (int k = 0; k < 60; ++k) {
        const F g1 = F(1 - rng.log_uniform(1e-4L, 1));
        const F g2 = F(-(1 - rng.log_uniform(1e-4L, 1)));
        const F w = k == 0 ? F(0) : k == 1 ? F(1) : F(rng.uniform());
        for (F c : cs) {
            const ld ref = (1 - ld(w)) * ref_hg(ld(c), ld(g1)) + ld(w) * ref_hg(ld(c), ld(g2));
            rec.scalar(brume::dual_lobe_hg_phase(c, g1, g2, w), ref, [&] {
                return "cos_theta = " + num(c) + ", g1 = " + num(g1) + ", g2 = " + num(g2) +
                       ", blend = " + num(w);
            });
        }
    }
    for (int k = 0; k < 100000; ++k) {
        const F c = random_cos<F>(rng), g1 = F(std::fabs(ld(random_g<F>(rng))));
        const F g2 = F(-std::fabs(ld(random_g<F>(rng)))), w = F(rng.uniform());
        const ld ref = (1 - ld(w)) * ref_hg(ld(c), ld(g1)) + ld(w) * ref_hg(ld(c), ld(g2));
        rec.scalar(brume::dual_lobe_hg_phase(c, g1, g2, w), ref, [&] {
            return "cos_theta = " + num(c) + ", g1 = " + num(g1) + ", g2 = " + num(g2) +
                   ", blend = " + num(w);
        });
    }
    return rec.s;
}

template <class F>
stats measure_sample_hg() {
    recorder<F> rec;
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
    auto one = [&](F g, F u) {
        const F c = brume::sample_hg(g, u);
        auto describe = [&] { return "g = " + num(g) + ", u = " + num(u); };
        if (!(c >= F(-1) && c <= F(1)))
            rec.flag_bad(describe, "cos_theta " + num(c) + " outside [-1, 1]");
        rec.scaled(c, ref_sample_hg(ld(g), ld(u)), 1, describe);
    };
    for (F g : gs)
        for (F u : us) one(g, u);
    // Random: half of the g in ±[1/4, 0.27], just above the switch to the classic form, whose
    // error (≈ ε/g) is largest there.
    for (int k = 0; k < 300000; ++k) {
        const F g = k % 2 == 0 ? F((rng.pick(2) ? 1 : -1) * rng.uniform(0.25L, 0.27L))
                               : random_g<F>(rng);
        one(g, random_u<F>(rng));
    }
    return rec.s;
}

template <class F>
stats measure_direction_from_cos_theta() {
    recorder<F> rec;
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
    std::vector<F> cs = cos_grid<F>(rng);
    auto one = [&](const glm::vec<3, F>& axis, F c, F u) {
        const auto got = brume::direction_from_cos_theta(axis, c, u);
        const auto ref = brume::direction_from_cos_theta<ld>(up(axis), ld(c), ld(u));
        rec.vector(
            got, ref,
            [&] { return "axis = " + num(axis) + ", cos_theta = " + num(c) + ", u = " + num(u); },
            false);
    };
    // The original 10000 samples first (so the denser sweep contains them), then 90000 more
    // on 1800 further random axes, half of the cosines random.
    for (const auto& axis : axes)
        for (int k = 0; k < 50; ++k) {
            const F c = cs[std::size_t(rng.pick(int(cs.size())))];
            one(axis, c, F(rng.uniform()));
        }
    for (int a = 0; a < 1800; ++a) {
        const glm::vec<3, F> axis = random_unit<F>(rng);
        for (int k = 0; k < 50; ++k) {
            const F c = k % 2 ? cs[std::size_t(rng.pick(int(cs.size())))] : random_cos<F>(rng);
            one(axis, c, F(rng.uniform()));
        }
    }
    return rec.s;
}

template <class F>
stats measure_intersect_box() {
    recorder<F> rec;
    source rng(808);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 100000; ++k) {
        const ld size = rng.log_uniform(1e-2L, 1e2L);
        const glm::vec<3, ld> centre(rng.uniform(-10, 10), rng.uniform(-10, 10),
                                     rng.uniform(-10, 10));
        const V lo(F(centre.x - size * rng.uniform(0.2L, 1)),
                   F(centre.y - size * rng.uniform(0.2L, 1)),
                   F(centre.z - size * rng.uniform(0.2L, 1)));
        const V hi(F(centre.x + size * rng.uniform(0.2L, 1)),
                   F(centre.y + size * rng.uniform(0.2L, 1)),
                   F(centre.z + size * rng.uniform(0.2L, 1)));
        // Origins inside and around the box, aimed roughly at it; a quarter of the directions
        // get one or two components of +0 or −0 (rays parallel to slabs).
        const V origin(F(centre.x + 3 * size * rng.uniform(-1, 1)),
                       F(centre.y + 3 * size * rng.uniform(-1, 1)),
                       F(centre.z + 3 * size * rng.uniform(-1, 1)));
        V dir = random_unit<F>(rng);
        const glm::vec<3, ld> aim = centre - up(origin);
        if (rng.pick(2) == 0) {
            const ld n = std::sqrt(aim.x * aim.x + aim.y * aim.y + aim.z * aim.z);
            if (n > 0)
                dir = V(F(aim.x / n + 0.2L * ld(dir.x)), F(aim.y / n + 0.2L * ld(dir.y)),
                        F(aim.z / n + 0.2L * ld(dir.z)));
        }
        if (rng.pick(4) == 0) {
            const int axis = rng.pick(3);
            dir[axis] = rng.pick(2) ? F(0) : F(-0.0);
            if (rng.pick(2)) dir[(axis + 1) % 3] = rng.pick(2) ? F(0) : F(-0.0);
        }
        const auto got = brume::intersect_box(brume::ray<F>{origin, dir}, lo, hi);
        const auto ref = brume::intersect_box(brume::ray<ld>{up(origin), up(dir)}, up(lo), up(hi));
        auto describe = [&] {
            return "origin = " + num(origin) + ", direction = " + num(dir) + ", box = " + num(lo) +
                   " .. " + num(hi);
        };
        if (got.hit != ref.hit) rec.flag_bad(describe, "hit flag differs from the reference");
        if (got.hit && ref.hit) {
            rec.scalar(got.t_enter, ref.t_enter, describe, false);
            rec.scalar(got.t_exit, ref.t_exit, describe, false, false);
        } else {
            ++rec.s.samples;
        }
    }
    return rec.s;
}

template <class F>
stats measure_planck() {
    recorder<F> rec;
    auto one = [&](F lambda, F t) {
        rec.scalar(brume::planck(lambda, t), ref_planck(ld(lambda), ld(t)),
                   [&] { return "lambda = " + num(lambda) + " nm, T = " + num(t) + " K"; });
    };
    const std::vector<F> ts = log_grid<F>(1, 1e7L, 601);
    for (F lambda : log_grid<F>(100, 20000, 120))
        for (F t : ts) one(lambda, t);
    for (F lambda : {F(360), F(550), F(830)})
        for (F t : ts) one(lambda, t);
    // Random: a third over the whole domain, a third where x = c2/(λT) ∈ [30, 115], the stiff
    // end where the error (≈ x·ε) grows, and a third at λ ∈ [100, 120] nm, x ∈ [95, 115],
    // where it peaks: the largest x at which B is still a normal float.
    source rng(1313);
    for (int k = 0; k < 300000; ++k) {
        const int part = k % 3;
        const F lambda = F(part == 2 ? rng.uniform(100, 120) : rng.log_uniform(100, 20000));
        const F t = part == 0   ? F(rng.log_uniform(1, 1e7L))
                    : part == 1 ? F(c2_nm / (ld(lambda) * rng.uniform(30, 115)))
                                : F(c2_nm / (ld(lambda) * rng.uniform(95, 115)));
        one(lambda, t);
    }
    return rec.s;
}

/// T ∈ [1, 1e7] K: 400 log-spaced and 10000 log-uniform random.
template <class F>
std::vector<F> temperature_samples() {
    std::vector<F> ts = log_grid<F>(1, 1e7L, 400);
    source rng(1414);
    for (int k = 0; k < 10000; ++k) ts.push_back(F(rng.log_uniform(1, 1e7L)));
    return ts;
}

template <class F>
stats measure_blackbody_xyz() {
    recorder<F> rec;
    for (F t : temperature_samples<F>())
        rec.vector(
            brume::blackbody_xyz(t), ref_xyz(ld(t)), [&] { return "T = " + num(t) + " K"; }, true);
    return rec.s;
}

template <class F>
stats measure_blackbody_rgb() {
    recorder<F> rec;
    for (F t : temperature_samples<F>())
        rec.vector(
            brume::blackbody_rgb(t), ref_rgb(ld(t)), [&] { return "T = " + num(t) + " K"; }, true);
    return rec.s;
}

template <class F>
stats measure_blackbody_luminance() {
    recorder<F> rec;
    for (F t : temperature_samples<F>())
        rec.scalar(brume::blackbody_luminance(t), ref_luminance(ld(t)),
                   [&] { return "T = " + num(t) + " K"; });
    return rec.s;
}

template <class F>
stats measure_lut_lookup() {
    recorder<F> rec;
    source rng(909);
    const int entries = 64;
    const F lo = F(1000), hi = F(12000);
    const auto table = brume::build_blackbody_lut<F>(entries, lo, hi);
    auto one = [&](F t) {
        const auto got =
            brume::lut_lookup(t, lo, hi, entries, [&](int k) { return table[std::size_t(k)]; });
        // Reference: clamped linear interpolation of the same (F) entries, in long double.
        const ld pos =
            std::clamp((ld(t) - ld(lo)) / (ld(hi) - ld(lo)), ld(0), ld(1)) * (entries - 1);
        const int i0 = std::min(int(std::floor(pos)), entries - 2);
        const ld f = pos - i0;
        const glm::vec<3, ld> ref =
            up(table[std::size_t(i0)]) * (1 - f) + up(table[std::size_t(i0 + 1)]) * f;
        rec.vector(
            got, ref, [&] { return "T = " + num(t) + " K"; }, true);
    };
    for (int k = 0; k < entries; ++k) one(brume::lut_node_kelvin(k, entries, lo, hi));
    one(F(0));
    one(F(1e9));
    for (int k = 0; k < 49934; ++k) one(F(rng.uniform(500, 13000)));
    return rec.s;
}

template <class F>
stats measure_density_to_temperature() {
    recorder<F> rec;
    source rng(1010);
    for (int k = 0; k < 50000; ++k) {
        const F rho_lo = F(rng.uniform(-1, 1));
        const ld span = rng.log_uniform(1e-3L, 1e3L) * (rng.pick(5) == 0 ? -1 : 1);
        const F rho_hi = k % 500 == 0 ? rho_lo : F(ld(rho_lo) + span);
        const F rho = F(ld(rho_lo) + span * rng.uniform(-0.5L, 1.5L));
        const F t_lo = F(rng.uniform(100, 2000)), t_hi = F(ld(t_lo) + rng.uniform(0, 1e4L));
        const ld s = ld(rho_hi) - ld(rho_lo);
        const ld u =
            s != 0 ? std::clamp((ld(rho) - ld(rho_lo)) / s, ld(0), ld(1)) : (rho < rho_lo ? 0 : 1);
        const ld ref = ld(t_lo) + (ld(t_hi) - ld(t_lo)) * u;
        rec.scalar(brume::density_to_temperature(rho, rho_lo, rho_hi, t_lo, t_hi), ref, [&] {
            return "density = " + num(rho) + " in [" + num(rho_lo) + ", " + num(rho_hi) +
                   "], T in [" + num(t_lo) + ", " + num(t_hi) + "]";
        });
    }
    return rec.s;
}

template <class F>
stats measure_shadow_transmittance() {
    recorder<F> rec;
    source rng(1111);
    const std::array<int, 7> step_counts{1, 2, 4, 8, 16, 32, 64};
    for (int k = 0; k < 10000; ++k) {
        const glm::vec<3, F> p(F(rng.uniform(-1, 1)), F(rng.uniform(-1, 1)), F(rng.uniform(-1, 1)));
        const glm::vec<3, F> l = random_unit<F>(rng);
        const F distance = k == 0 ? F(0) : F(rng.uniform(0, 3.5L));
        const F scale = F(rng.log_uniform(1e-3L, 10));
        const int steps = step_counts[std::size_t(rng.pick(7))];
        const F got = brume::shadow_transmittance(
            p, l, distance, steps, [&](const glm::vec<3, F>& q) { return scale * field(q); });
        const ld ls = ld(scale);
        const ld ref = brume::shadow_transmittance<ld>(
            up(p), up(l), ld(distance), steps,
            [&](const glm::vec<3, ld>& q) { return ls * field(q); });
        rec.scalar(got, ref, [&] {
            return "position = " + num(p) + ", to_light = " + num(l) +
                   ", distance = " + num(distance) + ", steps = " + std::to_string(steps) +
                   ", sigma_t scale = " + num(scale);
        });
    }
    return rec.s;
}

template <class F>
stats measure_march() {
    recorder<F> rec;
    source rng(1212);
    using V = glm::vec<3, F>;
    using L = glm::vec<3, ld>;
    const std::array<int, 4> step_counts{8, 32, 128, 256};
    const std::array<int, 3> shadow_counts{1, 4, 8};
    for (int k = 0; k < 600; ++k) {
        // Origin on a sphere of radius 3 (every fifth inside the box), aimed at a random point
        // of the box.
        const V target(F(rng.uniform(-0.9L, 0.9L)), F(rng.uniform(-0.9L, 0.9L)),
                       F(rng.uniform(-0.9L, 0.9L)));
        const V origin = k % 5 == 0
                             ? V(F(rng.uniform(-0.5L, 0.5L)), F(rng.uniform(-0.5L, 0.5L)), F(0))
                             : V(random_unit<F>(rng) * F(3));
        const L d = up(target) - up(origin);
        const ld n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
        const V dir(F(d.x / n), F(d.y / n), F(d.z / n));
        const brume::march_settings<F> settings{step_counts[std::size_t(rng.pick(4))],
                                                F(rng.uniform()), F(0)};
        const brume::density_medium<F> medium{
            F(rng.log_uniform(1e-3L, 3)), F(rng.log_uniform(1e-3L, 3)),
            F(rng.uniform(-0.95L, 0.95L)), shadow_counts[std::size_t(rng.pick(3))]};
        const brume::directional_light<F> light{random_unit<F>(rng), V(F(1), F(0.9), F(0.7))};
        const auto got =
            brume::march_density_box(brume::ray<F>{origin, dir}, V(F(-1)), V(F(1)), settings,
                                     medium, light, [](const V& p) { return field(p); });
        const auto ref = brume::march_density_box(
            brume::ray<ld>{up(origin), up(dir)}, L(-1), L(1),
            brume::march_settings<ld>{settings.steps, ld(settings.offset), 0},
            brume::density_medium<ld>{ld(medium.sigma_a), ld(medium.sigma_s), ld(medium.hg_g),
                                      medium.shadow_steps},
            brume::directional_light<ld>{up(light.to_light), up(light.irradiance)},
            [](const L& p) { return field(p); });
        auto describe = [&] {
            return "origin = " + num(origin) + ", direction = " + num(dir) +
                   ", steps = " + std::to_string(settings.steps) +
                   ", offset = " + num(settings.offset) + ", sigma_a = " + num(medium.sigma_a) +
                   ", sigma_s = " + num(medium.sigma_s) + ", g = " + num(medium.hg_g) +
                   ", shadow steps = " + std::to_string(medium.shadow_steps) +
                   ", to_light = " + num(light.to_light);
        };
        rec.vector(got.radiance, ref.radiance, describe, true);
        rec.scalar(got.transmittance, ref.transmittance, describe, true, false);
    }
    return rec.s;
}

template <class F>
stats measure_value_noise() {
    recorder<F> rec;
    source rng(1515);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 50000; ++k) {
        const ld scale = k % 5 == 0 ? 1e4L : 100;  // a fifth far from the origin
        const V p(F(rng.uniform(-scale, scale)), F(rng.uniform(-scale, scale)),
                  F(rng.uniform(-scale, scale)));
        rec.scaled(brume::value_noise<F>(p), brume::value_noise<ld>(up(p)), 1,
                   [&] { return "p = " + num(p); });
    }
    return rec.s;
}

template <class F>
stats measure_cloud_density() {
    recorder<F> rec;
    source rng(1616);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 20000; ++k) {
        const V p(F(rng.uniform(-1.2L, 1.2L)), F(rng.uniform(-1.2L, 1.2L)),
                  F(rng.uniform(-1.2L, 1.2L)));
        const F got = brume::cloud_density<F>(p);
        auto describe = [&] { return "p = " + num(p); };
        if (got < F(0)) rec.flag_bad(describe, "negative " + num(got));
        rec.scaled(got, brume::cloud_density<ld>(up(p)), 1, describe);
    }
    return rec.s;
}

template <class F>
stats measure_camera_ray() {
    recorder<F> rec;
    source rng(1717);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 20000; ++k) {
        const V eye = random_unit<F>(rng) * F(rng.uniform(1, 10));
        const V target(F(rng.uniform(-1, 1)), F(rng.uniform(-1, 1)), F(rng.uniform(-1, 1)));
        const V up_dir = random_unit<F>(rng);
        const F tan_half = F(rng.log_uniform(0.05L, 3));
        const int width = 1 + rng.pick(2048), height = 1 + rng.pick(2048);
        const int x = rng.pick(width), y = rng.pick(height);
        const brume::pinhole_camera<F> camera{eye, target, up_dir, tan_half};
        const brume::pinhole_camera<ld> camera_ld{up(eye), up(target), up(up_dir), ld(tan_half)};
        const auto got = brume::camera_ray(camera, x, y, width, height);
        const auto ref = brume::camera_ray(camera_ld, x, y, width, height);
        rec.vector(
            got.direction, ref.direction,
            [&] {
                return "eye = " + num(eye) + ", target = " + num(target) + ", up = " + num(up_dir) +
                       ", tan_half_fov_y = " + num(tan_half) + ", pixel (" + std::to_string(x) +
                       ", " + std::to_string(y) + ") of " + std::to_string(width) + " x " +
                       std::to_string(height);
            },
            false);
    }
    return rec.s;
}

// ---- the table --------------------------------------------------------------------------------

struct kernel_report {
    const char* kernel;
    const char* domain;
    const char* stable_form;
    const char* reference;
    const char* relative_to;
    stats as_float;
    stats as_double;
};

struct kernel_entry {
    const char* kernel;
    const char* domain;
    const char* stable_form;
    const char* reference;
    const char* relative_to;
    stats (*as_float)();
    stats (*as_double)();
};

#define BRUME_NUMERICS_ENTRY(name, domain, form, reference, relative_to)       \
    kernel_entry {                                                             \
#name, domain, form, reference, relative_to, &measure_##name < float>, \
            &measure_##name < double>                                          \
    }

inline std::vector<kernel_entry> kernels() {
    return {
        BRUME_NUMERICS_ENTRY(transmittance,
                             "σt ∈ {0} ∪ [1e-6, 1e4], d ∈ {0} ∪ [1e-4, 1e2] (τ to 1e6)",
                             "exp(−τ), τ exactly 0 when σt or d is 0", "expl(−σt·d)", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(one_minus_exp,
                             "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [−50, −1e-12]",
                             "Horner Taylor series for \\|x\\| < ln 2, 1 − e^(−x) above",
                             "−expm1l(−x)", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(one_minus_exp_over_x,
                             "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [0, 4]",
                             "the same series without the factor x; divisor kept ≠ 0 by select",
                             "−expm1l(−x)/x", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(single_scatter_albedo, "σt ∈ {0} ∪ [1e-6, 1e6], σs ∈ [0, σt]",
                             "σs/σt with the divisor replaced by 1 where σt = 0", "σs/σt",
                             "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(hg_phase,
                             "g ∈ ±[0, 0.9999] (81 values of 1 − \\|g\\| log-spaced), cosθ ∈ ±1, "
                             "±(1 − 2^−j), 100 uniform",
                             "base (1 − \\|g\\|)² + 2\\|g\\|(1 ∓ cosθ), mirrored for g < 0",
                             "(1 − g)(1 + g)/(4π b^(3/2)), b = (g − cosθ)² + (1 − cosθ)(1 + cosθ)",
                             "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(
            dual_lobe_hg_phase,
            "g1 ∈ [0, 0.9999], g2 ∈ [−0.9999, 0], blend ∈ [0, 1], cosθ as hg_phase",
            "mix of two stable HG lobes", "(1 − w)·HG(g1) + w·HG(g2), HG as above", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(
            sample_hg,
            "g as hg_phase and ±1/4 ± 1 ulp, u ∈ {0, ½, 1, 2^−j, 1 − 2^−j} ∪ 100 uniform",
            "rational inverse CDF (no 1/g) for \\|g\\| < 1/4, classic above; mirror for g < 0",
            "classic inverse CDF, Newton-refined on the closed-form CDF", "1 (cosθ)"),
        BRUME_NUMERICS_ENTRY(direction_from_cos_theta,
                             "axis: ±x, ±y, ±z, ±0, near ±z, random; cosθ as hg_phase; u ∈ [0, 1)",
                             "Duff et al. branch-free basis; sinθ = √((1 − c)(1 + c))",
                             "the kernel in long double", "largest component"),
        BRUME_NUMERICS_ENTRY(
            intersect_box,
            "boxes 1e-2 … 1e2 at ±10, origins in and around, ¼ of directions with ±0 components",
            "slab test, ±0 direction selected explicitly (no 0·∞)", "the kernel in long double",
            "\\|ref\\| (t_enter, t_exit)"),
        BRUME_NUMERICS_ENTRY(
            planck, "λ ∈ [100, 20000] nm (60) and 360, 550, 830 nm × T ∈ [1, 1e7] K (301)",
            "e^(−x/2)·(c1/λ⁵)·e^(−x/2) / (1 − e^(−x)): underflows to 0, never inf/inf",
            "c1/λ⁵ / expm1l(c2/(λT))", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(blackbody_xyz, "T ∈ [1, 1e7] K (400)",
                             "band weights relative to 830 nm (no 0/0 at 1 K)",
                             "95-band sum with expm1l, weights relative to 830 nm",
                             "largest component"),
        BRUME_NUMERICS_ENTRY(blackbody_rgb, "T ∈ [1, 1e7] K (400)",
                             "XYZ → sRGB matrix, desaturation toward white",
                             "matrix and desaturation of the XYZ reference", "largest component"),
        BRUME_NUMERICS_ENTRY(blackbody_luminance, "T ∈ [1, 1e7] K (400)",
                             "95-band sum of the stable planck", "Σ B·ȳ·5 nm, B with expm1l",
                             "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(
            lut_lookup,
            "64-entry chromaticity LUT on [1000, 12000] K; T at nodes, 0, 1e9, [500, 13000]",
            "clamped node position, NaN-safe saturate", "linear interpolation of the same entries",
            "largest component"),
        BRUME_NUMERICS_ENTRY(density_to_temperature,
                             "ranges 1e-3 … 1e3 (⅕ reversed, 1% empty), ρ ± ½ range outside",
                             "clamped remap, divisor replaced by 1 where the range is empty",
                             "the same remap", "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(shadow_transmittance,
                             "polynomial σt field × [1e-3, 10], distance [0, 3.5], 1 … 64 steps",
                             "exp of the compensated sum of optical depths",
                             "the kernel in long double",
                             "\\|ref\\|"),
        BRUME_NUMERICS_ENTRY(march,
                             "march_density_box: [−1, 1]³, 8 … 256 steps, shadow 1 … 8, σa, σs ∈ "
                             "[1e-3, 3], \\|g\\| ≤ 0.95",
                             "energy-conserving step T·(1 − e^(−σt·dt))·(ωs·S + ωa·Le), "
                             "compensated L and τ",
                             "the kernel in long double", "largest component; \\|ref\\| for T"),
        BRUME_NUMERICS_ENTRY(value_noise,
                             "p ∈ [−100, 100]³ (⅘) and [−1e4, 1e4]³ (⅕), uniform",
                             "exact integer-hash lattice, C¹ fade, trilinear mix",
                             "the kernel in long double", "1 (absolute)"),
        BRUME_NUMERICS_ENTRY(cloud_density, "p ∈ [−1.2, 1.2]³, uniform",
                             "4 octaves of value noise carved by a soft sphere, max(·, 0)",
                             "the kernel in long double", "1 (absolute)"),
        BRUME_NUMERICS_ENTRY(camera_ray,
                             "eye at 1 … 10 from [−1, 1]³ targets, random up, tan(fov/2) ∈ "
                             "[0.05, 3], images up to 2048², random pixels",
                             "normalised forward, right = forward × up, pixel-centre offsets",
                             "the kernel in long double", "largest component"),
    };
}

#undef BRUME_NUMERICS_ENTRY

inline std::vector<kernel_report> measure_all() {
    std::vector<kernel_report> out;
    for (const kernel_entry& e : kernels())
        out.push_back({e.kernel, e.domain, e.stable_form, e.reference, e.relative_to, e.as_float(),
                       e.as_double()});
    return out;
}

/// x rounded up to two significant digits, as text that strtod reads back as a value ≥ x
/// ("0" for 0, "inf" for non-finite). The doc quotes these, so it never understates.
inline std::string round_up(ld x) {
    if (x == 0) return "0";
    if (!std::isfinite(x)) return "inf";
    if (x < 1e4L && x == std::floor(x)) return std::to_string(static_cast<long>(x));  // ulp counts
    int e = int(std::floor(std::log10(x)));
    ld m = std::ceil(x / std::pow(ld(10), ld(e - 1)) * (1 - 1e-15L));  // 10 … 100
    if (m < 10) {
        m *= 10;
        --e;
    }
    if (m >= 100) {
        m = 10;
        ++e;
    }
    const int digits = int(m);
    char buf[32];
    if (e >= -4 && e <= 2) {
        // Plain decimal: the value is digits·10^(e−1).
        const ld v = ld(digits) * std::pow(ld(10), ld(e - 1));
        const int decimals = std::max(0, 1 - e);
        std::snprintf(buf, sizeof buf, "%.*Lf", decimals, v);
    } else {
        std::snprintf(buf, sizeof buf, "%d.%de%d", digits / 10, digits % 10, e);
    }
    return buf;
}

inline const char* table_header() {
    return "| kernel | domain sampled | stable form | long-double reference (same inputs) | error "
           "relative to | "
           "samples | float max rel | float max ulp | double max rel | double max ulp |\n"
           "|---|---|---|---|---|---:|---:|---:|---:|---:|\n";
}

inline std::string markdown_table(const std::vector<kernel_report>& rows) {
    std::string t = table_header();
    for (const kernel_report& r : rows) {
        t += "| `" + std::string(r.kernel) + "` | " + r.domain + " | " + r.stable_form + " | " +
             r.reference + " | " + r.relative_to + " | " + std::to_string(r.as_float.samples) +
             " | " + round_up(r.as_float.max_rel) + " | " + round_up(r.as_float.max_ulp) + " | " +
             round_up(r.as_double.max_rel) + " | " + round_up(r.as_double.max_ulp) + " |\n";
    }
    return t;
}

}  // namespace brume_numerics
