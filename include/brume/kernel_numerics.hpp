// brume/kernel_numerics.hpp - what a kernel's description adds for the measurement of its
// float error (docs/numerics.md, brume-numerics): the types and sampling helpers of
// `static kernel::numerics::kernel_spec numerics()`, the member of a description (brume/kernel.hpp)
// that names the kernel's domain as sampled, its stable form, its independent long-double
// reference and its extra samples. The samples and references of each kernel are defined in
// its own header, beside its description, in namespace brume::kernel::numerics; the
// measurement itself is conformance/include/brume/conformance/numerics.hpp.
//
// Inputs are deterministic: log-spaced grids (computed in long double, rounded to the type) and
// a fixed-seed mt19937_64 with a hand-made uniform conversion, so every platform draws the same.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <glm/glm.hpp>

namespace brume::kernel::numerics {

using ld = long double;
/// A kernel's inputs in the description's flat layout (kernel::record_floats of them), each
/// value already rounded to the F it is evaluated in.
using record = std::vector<double>;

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
        case 0:
            return F(1 - rng.log_uniform(1e-9L, 2));
        case 1:
            return F(rng.log_uniform(1e-9L, 2) - 1);
        default:
            return F(rng.uniform(-1, 1));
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
        case 0:
            return F(rng.log_uniform(1e-9L, 1));
        case 1:
            return F(1 - rng.log_uniform(1e-9L, 1));
        default:
            return F(rng.uniform());
    }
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

// ---- what a description names for its measurement ---------------------------------------------

enum class precision { single, twice };  // float, double

/// How the outputs of a kernel are measured (docs: "error relative to").
enum class measure {
    relative,  ///< |ref| for a scalar, the largest component for a vector
    absolute,  ///< absolute error, ulp in units of ε (values of order 1)
};

/// A cheaper variant's relation to the kernel it stands in for, which takes the same
/// parameters: `brume report --kernels` measures the variant against that kernel in long double,
/// on that kernel's numerics inputs, only where |restrict_to| <= max_abs when it names a
/// parameter (the variant's own domain).
struct stand_in {
    const char* exact = nullptr;        ///< the kernel's name; null: not a variant
    const char* restrict_to = nullptr;  ///< a parameter the variant's domain bounds
    double max_abs = std::numeric_limits<double>::infinity();
};

/// A parameter `brume report --kernels` sweeps: a row per value, each against the same kernel in
/// long double with the parameter at `reference`.
struct parameter_sweep {
    const char* param = nullptr;
    std::vector<int> values{};
    int reference = 0;
    bool absolute = false;  ///< absolute error (results of order 1), else relative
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
    bool only_where_flags_set =
        false;  /// For a cheaper variant: the kernel it stands in for (brume report --kernels).
    stand_in stands_in_for{};
    /// The parameters brume report --kernels sweeps.
    std::vector<parameter_sweep> sweeps{};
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

}  // namespace brume::kernel::numerics
