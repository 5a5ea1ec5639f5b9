// brume/conformance/numerics.hpp - the measurement behind brume-numerics, docs/numerics.md and
// the error columns of `brume report --kernels` (header-only).
//
// The kernels measured are brume::all_kernels (brume/kernels.hpp), in its order, and each is
// evaluated through its one description (brume/kernel.hpp): kernel::evaluate<F, K>(r, media)
// runs K::evaluate on a flat record of inputs, in F = float or double, and the result is
// compared with a reference evaluated in long double on the same F inputs (cast up exactly).
// No kernel call is written here.
//
// Inputs of every kernel: its description's cases, each parameter's extremes (the other
// parameters drawn), and draws from its domain (a fixed count divided by the description's
// cost, extremes mixed in), all from kernel::rng seeded by the kernel's name; plus, for the
// kernels whose worst case needs denser or targeted sampling, an extra sample set keyed by the
// kernel's name (log-spaced grids and a fixed-seed mt19937_64 with a hand-made uniform
// conversion, so every platform draws the same inputs), as flat records in the description's
// parameter order, rounded to F. The reference is an independent long-double formula where one
// exists (keyed by name, like the extra samples), otherwise the long-double instantiation of the
// same description; the table says which. The external functions (the medium a march samples,
// the table a lookup reads) are the code generator's reference media, with the shadow rays'
// extinction scaled up (see `media`).
//
// Error measures (the `relative to` column of the table), chosen per output: the kinds of a
// kernel's outputs (bool, int, uint, F, vecN<F>) are read off one evaluation.
//   |ref|      scalar F outputs: rel = |f − r| / max(|r|, N),  N the smallest normal F (so
//              results that underflow count by their absolute error against N);
//              ulp = |f − fl(r)| / ulp(fl(r)), fl(r) the reference rounded to F, ulp(y) the
//              spacing of F at |y| (2^(e−p) for |y| in [2^(e−1), 2^e), p significand bits;
//              denorm_min below N).
//   largest component (vector outputs): rel = max_i |f_i − r_i| / max_j |r_j| and
//              ulp = max_i |f_i − fl(r_i)| / ulp(max_j |r_j|).
//   1 (cosθ), 1 (absolute): absolute error, and ulp in units of ulp(1) = ε (for results that
//              span [−1, 1] and cross 0, or noise values of order 1).
//   exact      bool, int and uint outputs must equal the reference.
// A kernel's figure is the largest over its outputs. A sample is `bad` when the kernel returns
// a non-finite value where the reference is finite, a value outside the range it promises
// (≥ 0 unless its entry says otherwise; cosθ in [−1, 1]), or an exact output that differs from
// the reference (intersect_box's hit flag). The test tests/test_numerics_doc.cpp requires no
// bad samples.
//
// Used by examples/numerics.cpp (the tool), tools/kernel_report.cpp (brume report --kernels)
// and tests/test_numerics_doc.cpp (which checks the figures quoted in docs/numerics.md against
// a fresh measurement).
#pragma once

#include <brume/brume.hpp>
#include <brume/codegen/reference_media.hpp>
#include <brume/kernels.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace brume_numerics {

using ld = long double;
/// A kernel's inputs in the description's flat layout (kernel::record_floats of them), each
/// value already rounded to the F it is evaluated in.
using record = std::vector<double>;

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


// ---- the external functions -------------------------------------------------------------------

/// The external functions of the descriptions: the code generator's reference media
/// (codegen/include/brume/codegen/reference_media.hpp), except that the shadow rays'
/// extinction is 20/(1 + |p|²), twenty times the reference medium's, so that a shadow ray's
/// optical depth reaches ~60 (its error grows with the depth: the stiff case is the one to
/// measure).
struct media : brume::reference_media::externals {
    using brume::reference_media::externals::get;
    template <class F>
    static auto get(brume::ext::sigma_t) {
        return [](const brume::vec3<F>& p) { return F(20) * brume::ext::sigma_t::reference<F>(p); };
    }
};

// ---- extra samples: records in each description's parameter order -----------------------------

inline void put(record& r, double x) { r.push_back(x); }
template <int N, class G>
void put(record& r, const glm::vec<N, G>& v) {
    for (int c = 0; c < N; ++c) r.push_back(double(v[c]));
}
/// A record of the values given, in order (a vector as its components).
template <class... A>
record make_record(const A&... a) {
    record r;
    (put(r, a), ...);
    return r;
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
    for (auto [g, u] : {std::pair{-0.254309356f, 0.999996781f}, std::pair{-0.251699269f, 0.999999583f},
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
    std::vector<glm::vec<3, F>> axes{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1},
                                     {F(-0.0), F(-0.0), F(-1)}, {F(0), F(0), F(-0.0)}};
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

template <class F>
std::vector<record> samples_intersect_box() {
    std::vector<record> out;
    source rng(808);
    using V = glm::vec<3, F>;
    auto draw3 = [&](ld lo, ld hi) {
        const ld z = rng.uniform(lo, hi), y = rng.uniform(lo, hi), x = rng.uniform(lo, hi);
        return glm::vec<3, ld>(x, y, z);
    };
    for (int k = 0; k < 100000; ++k) {
        const ld size = rng.log_uniform(1e-2L, 1e2L);
        const glm::vec<3, ld> centre = draw3(-10, 10);
        const glm::vec<3, ld> below = draw3(0.2L, 1), above = draw3(0.2L, 1);
        const V lo(centre - size * below), hi(centre + size * above);
        // Origins inside and around the box, aimed roughly at it; a quarter of the directions
        // get one or two components of +0 or −0 (rays parallel to slabs).
        const V origin(centre + 3 * size * draw3(-1, 1));
        V dir = random_unit<F>(rng);
        const glm::vec<3, ld> aim = centre - up(origin);
        if (rng.pick(2) == 0) {
            const ld n = std::sqrt(aim.x * aim.x + aim.y * aim.y + aim.z * aim.z);
            if (n > 0) dir = V(aim / n + 0.2L * up(dir));
        }
        if (rng.pick(4) == 0) {
            const int axis = rng.pick(3);
            dir[axis] = rng.pick(2) ? F(0) : F(-0.0);
            if (rng.pick(2)) dir[(axis + 1) % 3] = rng.pick(2) ? F(0) : F(-0.0);
        }
        out.push_back(make_record(origin, dir, lo, hi));
    }
    return out;
}

template <class F>
std::vector<record> samples_planck() {
    std::vector<record> out;
    const std::vector<F> ts = log_grid<F>(1, 1e7L, 601);
    for (F lambda : log_grid<F>(100, 20000, 120))
        for (F t : ts) out.push_back(make_record(lambda, t));
    for (F lambda : {F(360), F(550), F(830)})
        for (F t : ts) out.push_back(make_record(lambda, t));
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
        out.push_back(make_record(lambda, t));
    }
    return out;
}

/// T ∈ [1, 1e7] K: 400 log-spaced and 10000 log-uniform random.
template <class F>
std::vector<record> samples_temperature() {
    std::vector<record> out;
    for (F t : log_grid<F>(1, 1e7L, 400)) out.push_back(make_record(t));
    source rng(1414);
    for (int k = 0; k < 10000; ++k) out.push_back(make_record(F(rng.log_uniform(1, 1e7L))));
    return out;
}

template <class F>
std::vector<record> samples_lut_lookup() {
    std::vector<record> out;
    const int entries = 64;
    const F lo = F(1000), hi = F(12000);
    auto one = [&](F t) { out.push_back(make_record(t, lo, hi, entries)); };
    // Every node, 0, 1e9 and uniform over [500, 13000] K.
    for (int k = 0; k < entries; ++k)
        one(F(ld(lo) + (ld(hi) - ld(lo)) * ld(k) / ld(entries - 1)));
    one(F(0));
    one(F(1e9));
    source rng(909);
    for (int k = 0; k < 49934; ++k) one(F(rng.uniform(500, 13000)));
    return out;
}

/// A 64 × 32 × 16 grid on [−1, 1]³: every x centre on a line, then uniform points in the box
/// enlarged by ¼ on each side; then the same grid on random boxes.
template <class F>
std::vector<record> samples_grid_trilinear() {
    std::vector<record> out;
    using v3 = glm::vec<3, F>;
    const v3 lo(F(-1)), hi(F(1));
    for (int i = 0; i < 64; ++i)
        out.push_back(make_record(v3(F(-1 + (2 * i + 1) / 64.0), F(0.1), F(0.2)), lo, hi, 64, 32, 16));
    source rng(1111);
    for (int k = 0; k < 25000; ++k) {
        const v3 p(F(rng.uniform(-1.25L, 1.25L)), F(rng.uniform(-1.25L, 1.25L)),
                   F(rng.uniform(-1.25L, 1.25L)));
        out.push_back(make_record(p, lo, hi, 64, 32, 16));
    }
    for (int k = 0; k < 25000; ++k) {
        const v3 a(F(rng.uniform(-3, 0)), F(rng.uniform(-3, 0)), F(rng.uniform(-3, 0)));
        const v3 b(F(ld(a.x) + rng.log_uniform(1e-2L, 1e2L)), F(ld(a.y) + rng.log_uniform(1e-2L, 1e2L)),
                   F(ld(a.z) + rng.log_uniform(1e-2L, 1e2L)));
        const v3 p(F(ld(a.x) + (ld(b.x) - ld(a.x)) * rng.uniform(-0.25L, 1.25L)),
                   F(ld(a.y) + (ld(b.y) - ld(a.y)) * rng.uniform(-0.25L, 1.25L)),
                   F(ld(a.z) + (ld(b.z) - ld(a.z)) * rng.uniform(-0.25L, 1.25L)));
        out.push_back(make_record(p, a, b, 64, 32, 16));
    }
    return out;
}

template <class F>
std::vector<record> samples_density_to_temperature() {
    std::vector<record> out;
    source rng(1010);
    for (int k = 0; k < 50000; ++k) {
        const F rho_lo = F(rng.uniform(-1, 1));
        const ld span = rng.log_uniform(1e-3L, 1e3L) * (rng.pick(5) == 0 ? -1 : 1);
        const F rho_hi = k % 500 == 0 ? rho_lo : F(ld(rho_lo) + span);
        const F rho = F(ld(rho_lo) + span * rng.uniform(-0.5L, 1.5L));
        const F t_lo = F(rng.uniform(100, 2000));
        const F t_hi = F(ld(t_lo) + rng.uniform(0, 1e4L));
        out.push_back(make_record(rho, rho_lo, rho_hi, t_lo, t_hi));
    }
    return out;
}

/// Shadow rays from [−1, 1]³ in random directions over up to 3.5 units, 1 … 64 steps; with
/// `graded`, a growth as well (a tenth 1, the rest uniform in [1, 8]).
template <class F>
std::vector<record> samples_shadow_rays(bool graded) {
    std::vector<record> out;
    source rng(graded ? 1113 : 1111);
    const std::array<int, 7> step_counts{1, 2, 4, 8, 16, 32, 64};
    for (int k = 0; k < 10000; ++k) {
        const ld z = rng.uniform(-1, 1), y = rng.uniform(-1, 1), x = rng.uniform(-1, 1);
        const glm::vec<3, F> p{F(x), F(y), F(z)};
        const glm::vec<3, F> l = random_unit<F>(rng);
        const F distance = k == 0 ? F(0) : F(rng.uniform(0, 3.5L));
        if (!graded) rng.log_uniform(1e-3L, 10);  // the stream of the former σt scale, kept
        const int steps = step_counts[std::size_t(rng.pick(7))];
        if (!graded) {
            out.push_back(make_record(p, l, distance, steps));
            continue;
        }
        const F growth = k % 10 == 0 ? F(1) : F(rng.uniform(1, 8));
        out.push_back(make_record(p, l, distance, steps, growth));
    }
    return out;
}

template <class F>
std::vector<record> samples_march_density_box() {
    std::vector<record> out;
    source rng(1212);
    using V = glm::vec<3, F>;
    const std::array<int, 4> step_counts{8, 32, 128, 256};
    const std::array<int, 3> shadow_counts{1, 4, 8};
    for (int k = 0; k < 600; ++k) {
        // Origin on a sphere of radius 3 (every fifth inside the box), aimed at a random point
        // of the box [−1, 1]³.
        const ld tz = rng.uniform(-0.9L, 0.9L), ty = rng.uniform(-0.9L, 0.9L),
                 tx = rng.uniform(-0.9L, 0.9L);
        V origin(F(0));
        if (k % 5 == 0) {
            const ld oy = rng.uniform(-0.5L, 0.5L), ox = rng.uniform(-0.5L, 0.5L);
            origin = V(F(ox), F(oy), F(0));
        } else {
            origin = random_unit<F>(rng) * F(3);
        }
        const glm::vec<3, ld> d = glm::vec<3, ld>(tx, ty, tz) - up(origin);
        const V dir(d / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
        const int steps = step_counts[std::size_t(rng.pick(4))];
        const F offset = F(rng.uniform());
        const F sigma_a = F(rng.log_uniform(1e-3L, 3)), sigma_s = F(rng.log_uniform(1e-3L, 3));
        const F g = F(rng.uniform(-0.95L, 0.95L));
        const int shadow_steps = shadow_counts[std::size_t(rng.pick(3))];
        const V to_light = random_unit<F>(rng);
        // exit_transmittance 0, so that both precisions run every step.
        out.push_back(make_record(origin, dir, V(F(-1)), V(F(1)), steps, offset, F(0), sigma_a,
                                  sigma_s, g, shadow_steps, to_light, V(F(1), F(0.9), F(0.7))));
    }
    return out;
}

template <class F>
std::vector<record> samples_value_noise() {
    std::vector<record> out;
    source rng(1515);
    for (int k = 0; k < 50000; ++k) {
        const ld scale = k % 5 == 0 ? 1e4L : 100;  // a fifth far from the origin
        const ld z = rng.uniform(-scale, scale), y = rng.uniform(-scale, scale),
                 x = rng.uniform(-scale, scale);
        out.push_back(make_record(glm::vec<3, F>(F(x), F(y), F(z))));
    }
    return out;
}

template <class F>
std::vector<record> samples_cloud_density() {
    std::vector<record> out;
    source rng(1616);
    for (int k = 0; k < 20000; ++k) {
        const ld z = rng.uniform(-1.2L, 1.2L), y = rng.uniform(-1.2L, 1.2L),
                 x = rng.uniform(-1.2L, 1.2L);
        out.push_back(make_record(glm::vec<3, F>(F(x), F(y), F(z))));
    }
    return out;
}

template <class F>
std::vector<record> samples_camera_ray() {
    std::vector<record> out;
    source rng(1717);
    using V = glm::vec<3, F>;
    for (int k = 0; k < 20000; ++k) {
        const F distance = F(rng.uniform(1, 10));
        const V eye = random_unit<F>(rng) * distance;
        const ld z = rng.uniform(-1, 1), y = rng.uniform(-1, 1), x = rng.uniform(-1, 1);
        const V target{F(x), F(y), F(z)};
        const V up_dir = random_unit<F>(rng);
        const F tan_half = F(rng.log_uniform(0.05L, 3));
        const int width = 1 + rng.pick(2048), height = 1 + rng.pick(2048);
        const int px = rng.pick(width), py = rng.pick(height);
        out.push_back(make_record(eye, target, up_dir, tan_half, px, py, width, height));
    }
    return out;
}

// ---- what is kept per kernel, keyed by its name --------------------------------------------------

enum class precision { single, twice };  // float, double

/// How the outputs of a kernel are measured (docs: "error relative to").
enum class measure {
    relative,  ///< |ref| for a scalar, the largest component for a vector
    absolute,  ///< absolute error, ulp in units of ε (values of order 1)
};

/// What a kernel's row needs beyond its description. Every field is optional.
struct kernel_spec {
    const char* domain = nullptr;       ///< the extra samples, as the table's domain cell says
    const char* stable_form = "";       ///< the table's cell (the doc section explains it)
    const char* reference = nullptr;    ///< the independent reference, as the table names it
    const char* relative_to = nullptr;  ///< the table's cell, where the default text is not apt
    /// Extra samples in F (rounded to F), in the description's parameter order.
    std::function<std::vector<record>(precision)> extra{};
    /// An independent long-double reference: the flat outputs of one record.
    std::function<std::vector<ld>(const record&)> ref{};
    measure how = measure::relative;
    /// Regroups the real outputs into vectors of these widths (e.g. {3, 1}: radiance as a
    /// vector, transmittance on its own); empty: as the kernel writes them.
    std::vector<int> groups{};
    /// The range every real output must lie in (a value outside is a bad sample).
    ld lo = 0, hi = std::numeric_limits<ld>::infinity();
    /// Real outputs are measured only where every exact output of the reference is non-zero
    /// (intersect_box: t_enter and t_exit only on a hit).
    bool only_where_flags_set = false;
};

/// Calls g.template operator()<F>() with F = float or double.
template <class G>
std::function<std::vector<record>(precision)> in_both(G g) {
    return [g](precision p) {
        return p == precision::single ? g.template operator()<float>()
                                      : g.template operator()<double>();
    };
}

inline std::vector<ld> one(ld x) { return {x}; }
inline std::vector<ld> three(const glm::vec<3, ld>& v) { return {v.x, v.y, v.z}; }

inline constexpr ld signed_range = std::numeric_limits<ld>::infinity();

inline std::map<std::string, kernel_spec> kernel_specs() {
    std::map<std::string, kernel_spec> s;
    s["one_minus_exp"] = {
        .domain = "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [−50, −1e-12]",
        .stable_form = "Horner Taylor series for \\|x\\| < ln 2, 1 − e^(−x) above",
        .reference = "−expm1l(−x)",
        .extra = in_both([]<class F>() { return exp_arguments<F>(true); }),
        .ref = [](const record& r) { return one(ref_one_minus_exp(ld(r[0]))); },
        .lo = -signed_range};
    s["one_minus_exp_over_x"] = {
        .domain = "x ∈ {0, +∞} ∪ [1e-12, 1e6] ∪ 800 floats at ln 2 ∪ [0, 4]",
        .stable_form = "the same series without the factor x; divisor kept ≠ 0 by select",
        .reference = "−expm1l(−x)/x",
        .extra = in_both([]<class F>() { return exp_arguments<F>(false); }),
        .ref = [](const record& r) { return one(ref_one_minus_exp_over_x(ld(r[0]))); }};
    s["optical_depth"] = {
        .stable_form = "σt·d, exactly 0 (selected) when σt or d is 0",
        .reference = "σt·d",
        .ref = [](const record& r) {
            return one(r[0] > 0 && r[1] > 0 ? ld(r[0]) * ld(r[1]) : 0);
        }};
    s["transmittance"] = {
        .domain = "σt ∈ {0} ∪ [1e-6, 1e4], d ∈ {0} ∪ [1e-4, 1e2] (τ to 1e6)",
        .stable_form = "exp(−τ), τ exactly 0 when σt or d is 0",
        .reference = "expl(−σt·d)",
        .extra = in_both([]<class F>() { return samples_transmittance<F>(); }),
        .ref = [](const record& r) {
            return one(r[0] > 0 && r[1] > 0 ? std::exp(-(ld(r[0]) * ld(r[1]))) : 1);
        },
        .hi = 1};
    s["transmittance_exp2"] = {
        .domain = "as transmittance",
        .stable_form = "exp2(−log2(e)·τ), τ exactly 0 when σt or d is 0",
        .reference = "expl(−σt·d)",
        .extra = in_both([]<class F>() { return samples_transmittance<F>(); }),
        .ref = [](const record& r) {
            return one(r[0] > 0 && r[1] > 0 ? std::exp(-(ld(r[0]) * ld(r[1]))) : 1);
        },
        .hi = 1};
    s["transmittance_from_optical_depth"] = {
        .stable_form = "exp(−τ) of the summed depth",
        .reference = "expl(−τ)",
        .ref = [](const record& r) { return one(std::exp(-ld(r[0]))); },
        .hi = 1};
    s["accumulate_optical_depth"] = {
        .stable_form = "τ + σt·d, the product as optical_depth",
        .reference = "τ + σt·d",
        .ref = [](const record& r) {
            return one(ld(r[0]) + (r[1] > 0 && r[2] > 0 ? ld(r[1]) * ld(r[2]) : 0));
        }};
    s["exponential_fog_optical_depth"] = {
        .stable_form = "σ·e^(−m)·L, m the lower end's height, L = Δ·(1 − e^(−\\|x\\|))/\\|x\\| (series "
                       "below ln 2) or (1 − e^(−\\|x\\|))·H/\\|d_y\\| for \\|x\\| ≥ 1",
        .reference = "σ·e^(min(−m, 80))·Δ·(−expm1l(−\\|x\\|))/\\|x\\| in long double (the exact "
                     "integral below the density cap)",
        .ref = [](const record& r) {
            // view (o, d), t_min, t_max, fog (sigma_ref, ref_height, scale_height)
            const ld oy = ld(r[1]), dy = ld(r[4]), t0 = ld(r[6]), t1 = ld(r[7]);
            const ld sigma = ld(r[8]), h = ld(r[9]), H = ld(r[10]) > 0 ? ld(r[10]) : ld(1e-30);
            const ld span = t1 > t0 ? t1 - t0 : 0;
            if (!(sigma > 0) || span == 0) return one(0);
            const ld a0 = (oy + t0 * dy - h) / H, x = std::fabs(dy) * span / H;
            const ld m = dy < 0 ? a0 - x : a0;
            const ld density = std::exp(std::min(-m, ld(80)));
            const ld weighted = x == 0 ? span
                                : std::isinf(span) ? H / std::fabs(dy)
                                                   : -std::expm1(-x) * H / std::fabs(dy);
            return one(sigma * density * weighted);
        }};
    s["homogeneous_box_sun_integral"] = {
        .stable_form = "≤ 4 pieces where the light distance switches axes, each ∫ e^(−(c + k·u)) du "
                       "written from its brighter end with (1 − e^(−x))/x"};
    s["isotropic_phase"] = {.stable_form = "the constant 1/(4π) rounded once",
                            .reference = "1/(4π)",
                            .ref = [](const record&) { return one(inv_four_pi); }};
    s["hg_phase"] = {
        .domain = "g ∈ ±[0, 0.9999] (81 values of 1 − \\|g\\| log-spaced), cosθ ∈ ±1, ±(1 − 2^−j), "
                  "100 uniform",
        .stable_form = "base (1 − \\|g\\|)² + 2\\|g\\|(1 ∓ cosθ), mirrored for g < 0",
        .reference = "(1 − g)(1 + g)/(4π b^(3/2)), b = (g − cosθ)² + (1 − cosθ)(1 + cosθ)",
        .extra = in_both([]<class F>() { return samples_hg_phase<F>(); }),
        .ref = [](const record& r) { return one(ref_hg(ld(r[0]), ld(r[1]))); }};
    s["dual_lobe_hg_phase"] = {
        .domain = "g1 ∈ [0, 0.9999], g2 ∈ [−0.9999, 0], blend ∈ [0, 1], cosθ as hg_phase",
        .stable_form = "mix of two stable HG lobes",
        .reference = "(1 − w)·HG(g1) + w·HG(g2), HG as above",
        .extra = in_both([]<class F>() { return samples_dual_lobe_hg_phase<F>(); }),
        .ref = [](const record& r) {
            const ld c = ld(r[0]), w = std::clamp(ld(r[3]), ld(0), ld(1));
            return one((1 - w) * ref_hg(c, ld(r[1])) + w * ref_hg(c, ld(r[2])));
        }};
    s["hg_phase_schlick"] = {
        .domain = "g and cosθ as hg_phase (\\|g\\| > 0.9 clamped)",
        .stable_form = "1 − k = (1 − \\|g\\|)(1 − 0.55\\|g\\|(1 + \\|g\\|)), base (1 − \\|k\\|) + \\|k\\|(1 ∓ cosθ)",
        .extra = in_both([]<class F>() { return samples_hg_phase<F>(); })};
    s["sample_hg"] = {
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
    s["direction_from_cos_theta"] = {
        .domain = "axis: ±x, ±y, ±z, ±0, near ±z, random; cosθ as hg_phase; u ∈ [0, 1)",
        .stable_form = "Duff et al. branch-free basis; sinθ = √((1 − c)(1 + c))",
        .extra = in_both([]<class F>() { return samples_direction_from_cos_theta<F>(); }),
        .lo = -signed_range};
    s["extinction"] = {.stable_form = "σa + σs",
                       .reference = "σa + σs",
                       .ref = [](const record& r) { return one(ld(r[0]) + ld(r[1])); }};
    s["single_scatter_albedo"] = {
        .domain = "σt ∈ {0} ∪ [1e-6, 1e6], σs ∈ [0, σt]",
        .stable_form = "σs/σt with the divisor replaced by 1 where σt = 0",
        .reference = "σs/σt",
        .extra = in_both([]<class F>() { return samples_single_scatter_albedo<F>(); }),
        .ref = [](const record& r) {
            return one(r[1] > 0 ? std::clamp(ld(r[0]) / ld(r[1]), ld(0), ld(1)) : 0);
        },
        .hi = 1};
    s["planck"] = {
        .domain = "λ ∈ [100, 20000] nm (120) and 360, 550, 830 nm × T ∈ [1, 1e7] K (601), 3e5 "
                  "random, ⅔ at the stiff end",
        .stable_form = "e^(−x/2)·(c1/λ⁵)·e^(−x/2) / (1 − e^(−x)): underflows to 0, never inf/inf",
        .reference = "c1/λ⁵ / expm1l(c2/(λT))",
        .extra = in_both([]<class F>() { return samples_planck<F>(); }),
        .ref = [](const record& r) { return one(ref_planck(ld(r[0]), ld(r[1]))); }};
    // The colour kernels clamp T to [1e-3, 1e20] K; the references do the same.
    auto colour_t = [](const record& r) { return std::clamp(ld(r[0]), 1e-3L, 1e20L); };
    s["blackbody_xyz"] = {
        .domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
        .stable_form = "band weights relative to 830 nm (no 0/0 at 1 K)",
        .reference = "95-band sum with expm1l, weights relative to 830 nm",
        .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
        .ref = [colour_t](const record& r) { return three(ref_xyz(colour_t(r))); }};
    s["blackbody_rgb"] = {
        .domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
        .stable_form = "XYZ → sRGB matrix, desaturation toward white",
        .reference = "matrix and desaturation of the XYZ reference",
        .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
        .ref = [colour_t](const record& r) { return three(ref_rgb(colour_t(r))); }};
    s["blackbody_luminance"] = {
        .domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
        .stable_form = "95-band sum of the stable planck",
        .reference = "Σ B·ȳ·5 nm, B with expm1l",
        .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
        .ref = [](const record& r) {
            return one(r[0] > 0 ? ref_luminance(std::min(ld(r[0]), 1e20L)) : 0);
        }};
    s["density_to_temperature"] = {
        .domain = "ranges 1e-3 … 1e3 (⅕ reversed, 1% empty), ρ ± ½ range outside",
        .stable_form = "clamped remap, divisor replaced by 1 where the range is empty",
        .reference = "the same remap",
        .extra = in_both([]<class F>() { return samples_density_to_temperature<F>(); }),
        .ref = [](const record& r) {
            const ld rho = ld(r[0]), lo = ld(r[1]), span = ld(r[2]) - lo;
            const ld u = span != 0 ? std::clamp((rho - lo) / span, ld(0), ld(1)) : (rho < lo ? 0 : 1);
            return one(ld(r[3]) + (ld(r[4]) - ld(r[3])) * u);
        }};
    s["lut_lookup"] = {
        .domain = "64 entries on [1000, 12000] K; T at the nodes, 0, 1e9, [500, 13000]",
        .stable_form = "clamped node position, NaN-safe saturate",
        .reference = "linear interpolation of the same entries",
        .extra = in_both([]<class F>() { return samples_lut_lookup<F>(); }),
        .ref = [](const record& r) {
            // The kernel's documented map: clamped to the end entries, a step where the span
            // is empty, entry 0 for a single entry (and for entries ≤ 0).
            const ld t = ld(r[0]), lo = ld(r[1]), span = ld(r[2]) - lo;
            const long last = std::max(long(r[3]) - 1, 0L);
            const ld u = span > 0 ? std::clamp((t - lo) / span, ld(0), ld(1)) : (t >= lo ? 1 : 0);
            const ld pos = u * ld(last);
            const long i0 = std::clamp(long(std::floor(pos)), 0L, std::max(last - 1, 0L));
            const long i1 = std::min(i0 + 1, last);
            const ld f = pos - ld(i0);
            const auto entry = media::get<ld>(brume::ext::lut_entry{});
            return three(entry(int(i0)) * (1 - f) + entry(int(i1)) * f);
        }};
    s["intersect_box"] = {
        .domain = "boxes 1e-2 … 1e2 at ±10, origins in and around, ¼ of directions with ±0 "
                  "components",
        .stable_form = "slab test, ±0 direction selected explicitly (no 0·∞)",
        .relative_to = "\\|ref\\| (t_enter, t_exit, on a hit); hit exact",
        .extra = in_both([]<class F>() { return samples_intersect_box<F>(); }),
        .lo = -signed_range,
        .only_where_flags_set = true};
    s["grid_trilinear"] = {
        .domain = "a 64 × 32 × 16 grid on [−1, 1]³ and on random boxes; p at every x centre, "
                  "uniform in the box ± ¼",
        .stable_form = "u = s·n − ½ clamped to [0, n − 1] before floor; lerps exact at t = 0 and "
                       "for equal neighbours",
        .extra = in_both([]<class F>() { return samples_grid_trilinear<F>(); })};
    s["shadow_transmittance"] = {
        .domain = "σt = 20/(1 + \\|p\\|²); p ∈ [−1, 1]³, distance [0, 3.5], 1 … 64 steps",
        .stable_form = "exp of the compensated sum of optical depths",
        .extra = in_both([]<class F>() { return samples_shadow_rays<F>(false); }),
        .hi = 1};
    s["shadow_transmittance_graded"] = {
        .domain = "σt = 20/(1 + \\|p\\|²); p ∈ [−1, 1]³, distance [0, 3.5], 1 … 64 steps, growth 1 … 8",
        .stable_form = "first step from omeox ratios (no q − 1 cancellation), step j its own exp "
                       "(no drift), the last the remainder; compensated positions and optical depth",
        .extra = in_both([]<class F>() { return samples_shadow_rays<F>(true); }),
        .hi = 1};
    s["march"] = {.stable_form = "energy-conserving step T·(1 − e^(−σt·dt))·(ωs·S + ωa·Le), "
                                 "compensated L and τ",
                  .relative_to = "largest component; \\|ref\\| for T",
                  .groups = {3, 1}};
    s["march_density_box"] = {
        .domain = "[−1, 1]³, 8 … 256 steps, shadow 1 … 8, σa, σs ∈ [1e-3, 3], \\|g\\| ≤ 0.95",
        .stable_form = "march through intersect_box, hg_phase and shadow rays",
        .relative_to = "largest component; \\|ref\\| for T",
        .extra = in_both([]<class F>() { return samples_march_density_box<F>(); }),
        .groups = {3, 1}};
    s["hash_pcg"] = {.stable_form = "32-bit uint arithmetic (wraps)"};
    s["hash_lattice"] = {.stable_form = "nested hash_pcg"};
    s["lattice_value"] = {.stable_form = "top 24 bits of the hash × 2⁻²⁴"};
    s["value_noise"] = {
        .domain = "p ∈ [−100, 100]³ (⅘) and [−1e4, 1e4]³ (⅕), uniform",
        .stable_form = "exact integer-hash lattice, C¹ fade, trilinear mix",
        .extra = in_both([]<class F>() { return samples_value_noise<F>(); }),
        .how = measure::absolute,
        .hi = 1};
    s["fbm_noise"] = {
        .stable_form = "Σ 2^−(k+1)·value_noise(q_k) over Σ 2^−(k+1) (exact), a loop over octaves",
        .how = measure::absolute,
        .hi = 1};
    s["cloud_density"] = {
        .domain = "p ∈ [−1.2, 1.2]³, uniform",
        .stable_form = "4 octaves of value noise carved by a soft sphere, max(·, 0)",
        .extra = in_both([]<class F>() { return samples_cloud_density<F>(); }),
        .how = measure::absolute};
    s["camera_ray"] = {
        .domain = "eye at 1 … 10 from [−1, 1]³ targets, random up, tan(fov/2) ∈ [0.05, 3], "
                  "images up to 2048², random pixels",
        .stable_form = "normalised forward, right = forward × up, pixel-centre offsets",
        .extra = in_both([]<class F>() { return samples_camera_ray<F>(); }),
        .lo = -signed_range};
    return s;
}

// ---- the kinds of a kernel's outputs ----------------------------------------------------------

/// A run of outputs measured together: a scalar or a vector, real or exact.
struct output_group {
    bool exact = false;  ///< bool, int or uint: must equal the reference
    int width = 1;
};

/// Reads a record through native_args (the same reader kernel::evaluate uses) and notes the
/// type of each output, which kernel::evaluate's long-double outputs no longer carry.
template <class F, class Externals>
class output_kinds {
public:
    using scalar = F;
    explicit output_kinds(const record& in, Externals externals = {})
        : externals_(std::move(externals)), in_(in, externals_) {}

    F f() { return in_.f(); }
    brume::int_t<F> i() { return in_.i(); }
    brume::uint_t<F> u() { return in_.u(); }
    brume::vec2<F> v2() { return in_.v2(); }
    brume::vec3<F> v3() { return in_.v3(); }
    brume::vec4<F> v4() { return in_.v4(); }
    template <class Tag>
    auto external(Tag tag) const {
        return in_.external(tag);
    }

    void out(F) { groups.push_back({false, 1}); }
    void out(bool) { groups.push_back({true, 1}); }
    void out(int) { groups.push_back({true, 1}); }
    void out(std::uint32_t) { groups.push_back({true, 1}); }
    template <int N>
    void out(const glm::vec<N, F>&) {
        groups.push_back({false, N});
    }
    template <class T>
    requires brume::described<T>
    void out(const T& v) {
        brume::for_each_field(v, [&](const char*, const auto& field) { out(field); });
    }

    std::vector<output_group> groups;

private:
    Externals externals_;
    brume::kernel::native_args<F, Externals> in_;
};

/// The kernel's output groups, with its real outputs regrouped as the spec says.
inline std::vector<output_group> regroup(const std::vector<output_group>& order,
                                         const kernel_spec& spec, const char* name) {
    if (spec.groups.empty()) return order;
    int real = 0, wanted = 0;
    for (const output_group& x : order) real += x.exact ? 0 : x.width;
    for (int w : spec.groups) wanted += w;
    if (wanted != real)
        throw std::logic_error(std::string(name) + ": the numerics entry groups " +
                               std::to_string(wanted) + " real outputs, the kernel has " +
                               std::to_string(real));
    std::vector<output_group> out;
    for (const output_group& x : order)
        if (x.exact) out.push_back(x);
    for (int w : spec.groups) out.push_back({false, w});
    return out;
}

// ---- the measurement --------------------------------------------------------------------------

/// FNV-1a of the kernel name: every kernel draws its own stream.
inline std::uint32_t name_seed(const char* s) {
    std::uint32_t h = 2166136261u;
    for (; *s; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 16777619u;
    return h;
}

/// Description draws per kernel (divided by the description's cost).
inline constexpr double description_draws = 4000;

/// The scalar and vector leaves of a parameter (a struct parameter, where a description has
/// them, contributes its fields) with their offsets in the record.
struct leaf {
    std::size_t offset;
    const brume::kernel::param* param;
};
template <class P>
void collect_leaves(const P& p, std::size_t& offset, std::vector<leaf>& out) {
    if constexpr (requires { p.fields; }) {
        if (!p.fields.empty()) {
            for (const auto& f : p.fields) collect_leaves(f, offset, out);
            return;
        }
    }
    out.push_back({offset, &p});
    offset += std::size_t(p.width());
}

/// The description's inputs: its cases, each parameter's extremes with the other parameters
/// drawn, then draws with extremes mixed in (one record for a kernel without parameters).
inline std::vector<record> description_records(const brume::kernel::description& d,
                                               const char* name) {
    namespace k = brume::kernel;
    std::vector<std::vector<float>> recs = d.cases;
    k::rng r(name_seed(name));
    std::size_t offset = 0;
    std::vector<leaf> leaves;
    for (const k::param& p : d.params) collect_leaves(p, offset, leaves);
    for (const leaf& l : leaves)
        for (const auto& x : l.param->extremes) {
            std::vector<float> rec = k::draw_record(d, r);
            std::copy(x.begin(), x.end(), rec.begin() + std::ptrdiff_t(l.offset));
            if (d.constrain) d.constrain(rec);
            recs.push_back(std::move(rec));
        }
    if (k::record_floats(d) == 0) {
        recs.push_back({});
    } else {
        const auto n = std::size_t(std::ceil(description_draws / std::max(d.cost, 1.0)));
        for (std::size_t i = 0; i < n; ++i) recs.push_back(k::draw_record(d, r, 0.08));
    }
    std::vector<record> out;
    for (const auto& rec : recs) {
        if (rec.size() != k::record_floats(d))
            throw std::logic_error(std::string(name) + ": a description record has " +
                                   std::to_string(rec.size()) + " floats, the parameters " +
                                   std::to_string(k::record_floats(d)));
        out.emplace_back(rec.begin(), rec.end());
    }
    return out;
}

/// The inputs of a record, named by the description's parameters.
template <class F>
std::string show_record(const brume::kernel::description& d, const record& r) {
    std::string s;
    std::size_t at = 0;
    for (const auto& p : d.params) {
        if (!s.empty()) s += ", ";
        s += p.name + " = ";
        const auto w = std::size_t(p.width());
        if (w != 1) s += "(";
        for (std::size_t c = 0; c < w && at < r.size(); ++c, ++at)
            s += (c ? ", " : "") + num(F(r[at]));
        if (w != 1) s += ")";
    }
    return s;
}

template <class F>
class recorder {
public:
    recorder(const brume::kernel::description& d, const kernel_spec& spec,
             std::vector<output_group> groups)
        : d_(d), spec_(spec), groups_(std::move(groups)) {}

    /// One sample: the kernel's outputs in F against the reference's.
    void sample(const record& in, const std::vector<ld>& got, const std::vector<ld>& ref) {
        ++s.samples;
        if (got.size() != ref.size() || got.size() != width())
            return bad(in, std::to_string(got.size()) + " outputs, the reference " +
                               std::to_string(ref.size()) + ", the kernel's kinds " +
                               std::to_string(width()));
        // Exact outputs first (their positions among the kernel's outputs), then the real ones.
        std::vector<ld> g, r;
        bool flags_set = true;
        std::size_t at = 0;
        for (const output_group& k : kernel_order_) {
            for (int c = 0; c < k.width; ++c, ++at) {
                if (!k.exact) {
                    g.push_back(got[at]);
                    r.push_back(ref[at]);
                } else if (got[at] != ref[at]) {
                    bad(in, "output " + std::to_string(at) + " is " + num(double(got[at])) +
                                ", the reference " + num(double(ref[at])));
                } else if (ref[at] == 0) {
                    flags_set = false;
                }
            }
        }
        if (spec_.only_where_flags_set && !flags_set) return;
        ld rel = 0, ulp = 0;
        std::size_t k = 0;
        for (const output_group& grp : groups_) {
            if (grp.exact) continue;
            ld scale = 0;
            for (int c = 0; c < grp.width; ++c) scale = std::max(scale, std::fabs(r[k + std::size_t(c)]));
            scale = std::max(scale, ld(std::numeric_limits<F>::min()));
            for (int c = 0; c < grp.width; ++c, ++k) {
                const ld x = g[k], y = r[k];
                if (!std::isfinite(x) && std::isfinite(y)) bad(in, "non-finite " + num(double(x)));
                if (x < spec_.lo || x > spec_.hi) bad(in, "out of range: " + num(double(x)));
                if (x == y) continue;
                if (!std::isfinite(y) || !std::isfinite(x)) {
                    rel = ulp = std::numeric_limits<ld>::infinity();
                    continue;
                }
                const ld rounded = ld(F(y));
                if (spec_.how == measure::absolute) {
                    rel = std::max(rel, std::fabs(x - y));
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(1));
                } else if (grp.width == 1) {
                    rel = std::max(rel, std::fabs(x - y) / scale);
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(rounded));
                } else {
                    rel = std::max(rel, std::fabs(x - y) / scale);
                    ulp = std::max(ulp, std::fabs(x - rounded) / ulp_of<F>(scale));
                }
            }
        }
        if (std::isnan(rel) || std::isnan(ulp)) rel = ulp = std::numeric_limits<ld>::infinity();
        s.max_ulp = std::max(s.max_ulp, ulp);
        if (rel > s.max_rel) {
            s.max_rel = rel;
            s.worst = show_record<F>(d_, in);
        }
    }

    /// The kernel's own output kinds, in its order (before the spec's regrouping).
    void kernel_order(std::vector<output_group> k) { kernel_order_ = std::move(k); }

    stats s;

private:
    std::size_t width() const {
        std::size_t n = 0;
        for (const output_group& g : kernel_order_) n += std::size_t(g.width);
        return n;
    }
    void bad(const record& in, const std::string& why) {
        if (s.bad++ == 0) s.first_bad = show_record<F>(d_, in) + ": " + why;
    }

    const brume::kernel::description& d_;
    const kernel_spec& spec_;
    std::vector<output_group> groups_;
    std::vector<output_group> kernel_order_;
};

// ---- the table --------------------------------------------------------------------------------

struct kernel_report {
    std::string kernel;
    std::string domain;
    std::string stable_form;
    std::string reference;
    std::string relative_to;
    stats as_float;
    stats as_double;
};

/// The default "error relative to" text of a kernel's outputs.
inline std::string relative_to_text(const std::vector<output_group>& groups, measure how) {
    std::vector<std::string> parts;
    auto add = [&](const std::string& t) {
        if (std::find(parts.begin(), parts.end(), t) == parts.end()) parts.push_back(t);
    };
    for (const output_group& g : groups) {
        if (g.exact) add("exact");
        else if (how == measure::absolute) add("1 (absolute)");
        else add(g.width == 1 ? "\\|ref\\|" : "largest component");
    }
    std::string t;
    for (const auto& p : parts) t += (t.empty() ? "" : "; ") + p;
    return t;
}

/// K's row. `with_extra` false: the description's inputs only (brume-numerics --reduced, a
/// quick run; its figures are not the quoted ones). `extra_every` n > 1: every n-th extra
/// record only (the sanitizer build's lean run; figures at most the quoted ones).
template <class K>
kernel_report measure_kernel(const std::map<std::string, kernel_spec>& specs,
                             bool with_extra = true, std::size_t extra_every = 1) {
    namespace k = brume::kernel;
    static const kernel_spec no_spec{};
    const auto found = specs.find(K::name);
    const kernel_spec& spec = found == specs.end() ? no_spec : found->second;
    const k::description d = K::describe();

    const std::vector<record> described = description_records(d, K::name);
    output_kinds<float, media> probe(described.front());
    K::evaluate(probe);
    const std::vector<output_group> order = probe.groups;
    const std::vector<output_group> groups = regroup(order, spec, K::name);

    auto reference = [&](const record& r) {
        return spec.ref ? spec.ref(r) : k::evaluate<ld, K>(r, media{});
    };
    std::vector<std::vector<ld>> described_refs;
    for (const record& r : described) described_refs.push_back(reference(r));

    auto run = [&]<class F>(precision p) {
        recorder<F> rec(d, spec, groups);
        rec.kernel_order(order);
        for (std::size_t i = 0; i < described.size(); ++i)
            rec.sample(described[i], k::evaluate<F, K>(described[i], media{}), described_refs[i]);
        if (spec.extra && with_extra) {
            const std::vector<record> extra = spec.extra(p);
            for (std::size_t i = 0; i < extra.size(); i += std::max<std::size_t>(extra_every, 1)) {
                const record& r = extra[i];
                if (r.size() != k::record_floats(d))
                    throw std::logic_error(std::string(K::name) + ": an extra record has " +
                                           std::to_string(r.size()) + " values, the parameters " +
                                           std::to_string(k::record_floats(d)));
                rec.sample(r, k::evaluate<F, K>(r, media{}), reference(r));
            }
        }
        return rec.s;
    };

    kernel_report out;
    out.kernel = K::name;
    out.domain = spec.domain ? std::string("description ∪ ") + spec.domain : "description";
    out.stable_form = spec.stable_form;
    out.reference = spec.reference ? spec.reference : "the kernel in long double";
    out.relative_to = spec.relative_to ? spec.relative_to : relative_to_text(groups, spec.how);
    out.as_float = run.template operator()<float>(precision::single);
    out.as_double = run.template operator()<double>(precision::twice);
    return out;
}

/// Every kernel of brume::all_kernels, in its order (`with_extra`, `extra_every` as for
/// measure_kernel).
inline std::vector<kernel_report> measure_all(bool with_extra = true, std::size_t extra_every = 1) {
    const auto specs = kernel_specs();
    std::vector<kernel_report> out;
    brume::all_kernels::for_each(
        [&]<class K>() { out.push_back(measure_kernel<K>(specs, with_extra, extra_every)); });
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
        t += "| `" + r.kernel + "` | " + r.domain + " | " + r.stable_form + " | " + r.reference +
             " | " + r.relative_to + " | " + std::to_string(r.as_float.samples) + " | " +
             round_up(r.as_float.max_rel) + " | " + round_up(r.as_float.max_ulp) + " | " +
             round_up(r.as_double.max_rel) + " | " + round_up(r.as_double.max_ulp) + " |\n";
    }
    return t;
}

// ---- docs/numerics.md, generated ---------------------------------------------------------------

inline constexpr const char* table_begin = "<!-- numerics-table:begin -->";
inline constexpr const char* table_end = "<!-- numerics-table:end -->";
inline constexpr const char* measured_prefix = "Measured (from the table): ";

/// The sentence that closes each kernel's section of docs/numerics.md: its row's figures.
inline std::string measured_sentence(const kernel_report& r) {
    return std::string(measured_prefix) + "float max rel " + round_up(r.as_float.max_rel) + ", max ulp " +
           round_up(r.as_float.max_ulp) + "; double max rel " + round_up(r.as_double.max_rel) +
           ", max ulp " + round_up(r.as_double.max_ulp) + ".";
}

/// `doc` (docs/numerics.md) with what the measurement `rows` makes of it: the table between
/// table_begin and table_end, and in each kernel's section (from "### `name`" to the next
/// heading) the line that starts with measured_prefix. Only these are generated; the prose is
/// the doc's. Throws std::runtime_error naming what is missing: a marker, a kernel's section,
/// or its measured line (once per section).
inline std::string updated_doc(const std::string& doc, const std::vector<kernel_report>& rows) {
    const std::size_t b = doc.find(table_begin), e = doc.find(table_end);
    if (b == std::string::npos || e == std::string::npos || e < b)
        throw std::runtime_error(std::string("the table markers ") + table_begin + " and " + table_end +
                                 " are missing or out of order");
    std::string out = doc.substr(0, b) + table_begin + "\n" + markdown_table(rows) + doc.substr(e);
    for (const kernel_report& r : rows) {
        const std::string heading = "\n### `" + r.kernel + "`\n";
        const std::size_t at = out.find(heading);
        if (at == std::string::npos) throw std::runtime_error("no section '### `" + r.kernel + "`'");
        const std::size_t next = out.find("\n#", at + heading.size());
        const std::size_t stop = next == std::string::npos ? out.size() : next;
        const std::size_t line = out.find(std::string("\n") + measured_prefix, at);
        if (line == std::string::npos || line >= stop)
            throw std::runtime_error("the section of `" + r.kernel + "` has no line starting '" +
                                     measured_prefix + "'");
        if (out.find(std::string("\n") + measured_prefix, line + 1) < stop)
            throw std::runtime_error("the section of `" + r.kernel + "` has two lines starting '" +
                                     measured_prefix + "'");
        const std::size_t line_end = out.find('\n', line + 1);
        out.replace(line + 1, (line_end == std::string::npos ? out.size() : line_end) - line - 1,
                    measured_sentence(r));
    }
    return out;
}

}  // namespace brume_numerics
