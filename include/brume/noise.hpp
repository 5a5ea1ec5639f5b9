// brume/noise.hpp - procedural density from integer-hash value noise.
//
// Everything a shader needs to build a cloud without a 3D texture. The lattice values come
// from a 32-bit integer hash, so they are bit-identical natively and on every GPU (GLSL ES
// 3.00 highp uint arithmetic wraps modulo 2^32, §4.1.3 / §5.9); the only float differences
// between back-ends are those of the interpolation arithmetic.
#pragma once

#include <type_traits>

#include "kernel.hpp"
#include "math.hpp"

namespace brume {

namespace describe {  // the descriptions, at the end of this header
struct hash_pcg;
struct value_noise;
struct cloud_density;
}  // namespace describe

/// 32-bit integer hash, the PCG output permutation of one LCG step (O'Neill 2014; the "pcg"
/// hash of Jarzynski & Olano 2020): state = v·747796405 + 2891336453,
/// word = ((state >> ((state >> 28) + 4)) ^ state)·277803737, result = (word >> 22) ^ word,
/// all modulo 2^32. A bijection on uint32 with good avalanche. Defined for every uint.
/// F only selects the uint type; it defaults to float, so `hash_pcg(5u)` compiles natively
/// (every native F gives the same result).
/// GLSL: brume_hash_pcg
template <class F = float>
uint_t<F> hash_pcg(uint_t<F> v) {
    return call_function<F, describe::hash_pcg>(
        [](uint_t<F> v_) {
            using U = decltype(v_);
            U state = v_ * U(747796405u) + U(2891336453u);
            U word = ((state >> ((state >> U(28u)) + U(4u))) ^ state) * U(277803737u);
            return (word >> U(22u)) ^ word;
        },
        v);
}

/// Hash of an integer lattice point, nested so that each axis permutes the next. Defined for
/// every int (the conversion to uint wraps). F defaults to float, as for hash_pcg.
/// GLSL: brume_hash_lattice
template <class F = float>
uint_t<F> hash_lattice(int_t<F> x, int_t<F> y, int_t<F> z) {
    using U = uint_t<F>;
    return hash_pcg<F>(U(x) + hash_pcg<F>(U(y) + hash_pcg<F>(U(z))));
}

/// The lattice value at an integer point: the hash's top 24 bits scaled to [0, 1), exact in
/// float (every 24-bit integer is representable). F defaults to float, as for hash_pcg.
/// GLSL: brume_lattice_value
template <class F = float>
F lattice_value(int_t<F> x, int_t<F> y, int_t<F> z) {
    using U = uint_t<F>;
    return F(hash_lattice<F>(x, y, z) >> U(8u)) * F(5.9604644775390625e-8);  // 2^-24
}

namespace detail {

/// ±2^30: the largest lattice coordinate for which the index and its neighbour fit an int.
template <class F>
F noise_coordinate_limit() {
    return F(1073741824.0);
}

template <class F>
F value_noise_body(const vec3<F>& p) {
    // Clamped, so that no NaN or out-of-range value reaches the int conversion (undefined
    // behaviour in C++, an undefined value in GLSL); the identity for |p| ≤ 2^30.
    const F limit = noise_coordinate_limit<F>();
    F px = clamp_to_domain(p.x, -limit, limit), py = clamp_to_domain(p.y, -limit, limit),
      pz = clamp_to_domain(p.z, -limit, limit);
    F fx = floor(px), fy = floor(py), fz = floor(pz);
    int_t<F> ix = int_t<F>(fx), iy = int_t<F>(fy), iz = int_t<F>(fz);
    int_t<F> one = int_t<F>(1);
    F ux = px - fx, uy = py - fy, uz = pz - fz;
    ux = ux * ux * (F(3) - F(2) * ux);
    uy = uy * uy * (F(3) - F(2) * uy);
    uz = uz * uz * (F(3) - F(2) * uz);
    F c000 = lattice_value<F>(ix, iy, iz), c100 = lattice_value<F>(ix + one, iy, iz);
    F c010 = lattice_value<F>(ix, iy + one, iz), c110 = lattice_value<F>(ix + one, iy + one, iz);
    F c001 = lattice_value<F>(ix, iy, iz + one), c101 = lattice_value<F>(ix + one, iy, iz + one);
    F c011 = lattice_value<F>(ix, iy + one, iz + one);
    F c111 = lattice_value<F>(ix + one, iy + one, iz + one);
    F x00 = mix(c000, c100, ux), x10 = mix(c010, c110, ux);
    F x01 = mix(c001, c101, ux), x11 = mix(c011, c111, ux);
    return mix(mix(x00, x10, uy), mix(x01, x11, uy), uz);
}

}  // namespace detail

/// Value noise in [0, 1): trilinear interpolation of lattice values with the C¹ fade
/// f²(3 − 2f) (Perlin 1985). Continuous everywhere; p in scene units, one lattice cell per unit.
/// Domain: any p; each component is clamped to [−2^30, 2^30] (NaN to −2^30) before the
/// lattice index is formed, so the index always fits an int. A named function
/// boundary, so a shader calls it once per octave instead of inlining every octave.
/// Float error: 1.7e-7 absolute (1.5 ulp of 1) against the long-double instantiation on the
/// same inputs (the lattice values are exact; brume-numerics, docs/numerics.md).
/// GLSL: brume_value_noise
template <class F>
F value_noise(const vec3<F>& p) {
    return call_function<F, describe::value_noise>(
        [](const vec3<F>& p_) {
            using G = std::decay_t<decltype(p_.x)>;
            return detail::value_noise_body<G>(p_);
        },
        p);
}

/// value_noise with F deduced from the vector, as GLM deduces: value_noise(glm::vec3{...}).
template <vec3_of_scalar V>
component_t<V> value_noise(const V& p) {
    return value_noise<component_t<V>>(p);
}

/// Fractal sum of `octaves` value-noise layers, frequency doubling and amplitude halving per
/// octave, normalised to [0, 1): Σ_k 2^−(k+1)·value_noise(q_k) / Σ_k 2^−(k+1), with
/// q_0 = p, q_(k+1) = 2·q_k + (17.13, −3.71, 9.29) (a fixed shift so the lattices do not align).
/// Domain: octaves ≥ 1; fewer than 1 is taken as 1. A loop over `octaves` (a GLSL `for` in the
/// shaders, which a driver unrolls for a constant count).
/// Float error: 1.4e-6 absolute at up to 8 octaves, |p| ≤ 8, against the long-double
/// instantiation on the same inputs (docs/numerics.md).
/// GLSL: brume_fbm_noise
template <class F>
F fbm_noise(const vec3<F>& p, int_t<F> octaves) {
    int_t<F> n = max(octaves, int_t<F>(1));
    auto state = std::make_tuple(F(0), F(0.5), F(0), p);  // sum, amplitude, total, q
    state = bounded_loop<F>(n, state, [](int_t<F>, auto& s) {
        auto& [sum, amplitude, total, q] = s;
        sum = sum + amplitude * value_noise<F>(q);
        total = total + amplitude;
        q = q * F(2) + vec3<F>(F(17.13), F(-3.71), F(9.29));
        amplitude = amplitude * F(0.5);
        return bool_t<F>(true);
    });
    return std::get<0>(state) / std::get<2>(state);
}

/// fbm_noise with F deduced from the vector: fbm_noise(glm::vec3{...}, 4).
template <vec3_of_scalar V>
component_t<V> fbm_noise(const V& p, int octaves) {
    return fbm_noise<component_t<V>>(p, octaves);
}

/// A procedural cumulus-like puff for tests and demos: four octaves of value noise carved by
/// a soft sphere around the origin (the threshold rises with |p| beyond 0.55),
///   ρ(p) = max(0, fbm(2.5·p) − 0.3 − 0.9·(|p| − 0.55)) · 4,
/// dimensionless density (multiplies σa and σs). Zero outside |p| ≳ 1; exactly 0 (not NaN)
/// for a NaN p, and finite for every p.
/// Float error: 5.4e-6 absolute (densities reach ~3) against the long-double instantiation on
/// the same inputs (brume-numerics, docs/numerics.md).
/// GLSL: brume_cloud_density
template <class F>
F cloud_density(const vec3<F>& p) {
    return call_function<F, describe::cloud_density>(
        [](const vec3<F>& p_) {
            using G = typename std::decay_t<decltype(p_.x)>;
            G shape =
                fbm_noise<G>(p_ * G(2.5), int_t<G>(4)) - G(0.3) - G(0.9) * (length(p_) - G(0.55));
            // select rather than max: NaN (a NaN p) gives 0; GLSL's max(NaN, 0) is undefined.
            return select(shape > G(0), shape, G(0)) * G(4);
        },
        p);
}

/// cloud_density with F deduced from the vector: cloud_density(glm::vec3{...}).
template <vec3_of_scalar V>
component_t<V> cloud_density(const V& p) {
    return cloud_density<component_t<V>>(p);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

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

}  // namespace kernel::numerics

namespace describe {

// Integer inputs and outputs travel through the compute modules' float layout (exact below
// 2^24), so hash_pcg's v is drawn below 2^24; render/'s hash probe checks all 32 bits on the GPU.
struct hash_pcg {
    static constexpr const char* name = "hash_pcg";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        return {.params = {kernel::unsigned_integer("v", 0, 16777215u, {0u, 1u, 2u, 16777215u})},
                .tolerance = {kernel::flush_floor, "exact (uint arithmetic mod 2^32)"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "32-bit uint arithmetic (wraps)"};
    }
    static void evaluate(auto& a) { a.out(brume::hash_pcg<kernel::scalar_of<decltype(a)>>(a.u())); }
};

inline std::vector<kernel::param> lattice_params() {
    return {kernel::integer("x", -1000, 1000, {0, -1, 1, -1000}),
            kernel::integer("y", -1000, 1000, {0, -1, 1, 1000}),
            kernel::integer("z", -1000, 1000, {0, -1, 1})};
}

struct hash_lattice {
    static constexpr const char* name = "hash_lattice";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        return {.params = lattice_params(),
                .tolerance = {kernel::flush_floor, "exact (uint arithmetic mod 2^32)"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "nested hash_pcg"};
    }
    static void evaluate(auto& a) {
        auto x = a.i();
        auto y = a.i();
        auto z = a.i();
        a.out(brume::hash_lattice<kernel::scalar_of<decltype(a)>>(x, y, z));
    }
};

struct lattice_value {
    static constexpr const char* name = "lattice_value";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        return {.params = lattice_params(),
                .tolerance = {kernel::flush_floor, "exact: 24-bit integer times 2^-24"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form = "top 24 bits of the hash × 2⁻²⁴"};
    }
    static void evaluate(auto& a) {
        auto x = a.i();
        auto y = a.i();
        auto z = a.i();
        a.out(brume::lattice_value<kernel::scalar_of<decltype(a)>>(x, y, z));
    }
};

// Lattice points and cell centres among the extremes: floor() of an exact integer.
struct value_noise {
    static constexpr const char* name = "value_noise";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {vector3("p", components(uniform(-8, 8), uniform(-8, 8), uniform(-8, 8)),
                                   {{0.0f, 0.0f, 0.0f},
                                    {0.5f, 0.5f, 0.5f},
                                    {-1.0f, 2.0f, -3.0f},
                                    {-0.25f, 7.75f, 3.5f}})},
                .tolerance = {flush_floor, "exact lattice values, fade + 7 mix: ~ulp(1) absolute"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "p ∈ [−100, 100]³ (⅘) and [−1e4, 1e4]³ (⅕), uniform",
                .stable_form = "exact integer-hash lattice, C¹ fade, trilinear mix",
                .extra = in_both([]<class F>() { return samples_value_noise<F>(); }),
                .how = measure::absolute,
                .hi = 1};
    }
    static void evaluate(auto& a) {
        a.out(brume::value_noise<kernel::scalar_of<decltype(a)>>(a.v3()));
    }
};

struct fbm_noise {
    static constexpr const char* name = "fbm_noise";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {vector3("p", components(uniform(-8, 8), uniform(-8, 8), uniform(-8, 8)),
                                   {{0.0f, 0.0f, 0.0f}, {0.2f, -0.3f, 0.1f}}),
                           integer("octaves", 1, 8, {0, 1, 4, 8})},
                .tolerance = {flush_floor,
                              "octaves x value_noise (~ulp(1) absolute), 3 sums, 1 division"},
                .cost = 4};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form =
                    "Σ 2^−(k+1)·value_noise(q_k) over Σ 2^−(k+1) (exact), a loop over octaves",
                .how = measure::absolute,
                .hi = 1,
                .sweeps = {{"octaves", {1, 2, 3, 4, 6, 8}, 16, true}}};
    }
    static void evaluate(auto& a) {
        auto p = a.v3();
        auto octaves = a.i();
        a.out(brume::fbm_noise<kernel::scalar_of<decltype(a)>>(p, octaves));
    }
};

struct cloud_density {
    static constexpr const char* name = "cloud_density";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {vector3(
                    "p", components(uniform(-1.2, 1.2), uniform(-1.2, 1.2), uniform(-1.2, 1.2)),
                    {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}, {0.2f, -0.3f, 0.1f}})},
                .tolerance = {flush_floor, "4 value_noise octaves, length (sqrt 4.5 ulp), max"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "p ∈ [−1.2, 1.2]³, uniform",
                .stable_form = "4 octaves of value noise carved by a soft sphere, max(·, 0)",
                .extra = in_both([]<class F>() { return samples_cloud_density<F>(); }),
                .how = measure::absolute};
    }
    static void evaluate(auto& a) {
        a.out(brume::cloud_density<kernel::scalar_of<decltype(a)>>(a.v3()));
    }
};

}  // namespace describe

using noise_kernels =
    kernel::list<describe::hash_pcg, describe::hash_lattice, describe::lattice_value,
                 describe::value_noise, describe::fbm_noise, describe::cloud_density>;

}  // namespace brume
