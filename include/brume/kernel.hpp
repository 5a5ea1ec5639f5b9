// brume/kernel.hpp - the one description of each public kernel.
//
// Every public kernel of include/brume is described once, in its own header, by a struct in
// namespace brume::describe named like the kernel:
//
//     namespace describe {
//     struct hg_phase {
//         static constexpr const char* name = "hg_phase";
//         static constexpr bool boundary = true;   // traced as the GLSL function brume_hg_phase
//         static kernel::description describe() {  // parameters in order, with their domain
//             return {.params = {kernel::real("cos_theta", kernel::uniform(-1, 1), {1, -1}),
//                                kernel::real("g", kernel::uniform(-0.9999, 0.9999), {0})},
//                     .tolerance = {kernel::flush_floor, "8-26 ulp (median 16)"}};
//         }
//         static void evaluate(auto& a) {            // reads the parameters in order, once
//             auto c = a.f();
//             auto g = a.f();
//             a.out(brume::hg_phase(c, g));
//         }
//     };
//     }
//
// and listed in its header's `kernel::list` (for example `phase_kernels`), which
// include/brume/kernels.hpp concatenates into `all_kernels`. What each field drives:
//   name       the C++ name; the GLSL function is brume_<name>.
//   boundary   whether call_function<F, describe::K> in the kernel makes a function boundary
//              (traced once per signature and called) or inlines the body. Kernels without a
//              call_function are never boundaries inside other kernels; the generator still
//              emits each as brume_<name> for the library.
//   params     name, type (real, integer, unsigned_integer, vec3, ...), the draw that samples
//              the kernel's domain and the extreme values every batch contains. The names are
//              the GLSL parameter names; the order is the kernel's. A parameter of a described
//              struct type is structure<S>(name, {one parameter per field}), checked against
//              BRUME_STRUCT; it is a GLSL struct parameter, and the compute modules' inputs
//              and records flatten it into name_field leaves (leaf_params).
//   outputs    names of the `out` parameters after the return value (kernels that a.out()
//              more than once).
//   tolerance  the conformance allowance added to the propagated error bound, with the
//              one-line derivation `brume check` prints.
//   cases, constrain, cost   whole records every batch holds, a fix-up keeping draws in the
//              domain (e.g. box_min <= box_max), the relative cost of one evaluation.
//   evaluate   the kernel called once, generically: `a.f()`, `a.i()`, `a.u()`, `a.v2()`,
//              `a.v3()`, `a.v4()` read the next parameter as F, int_t<F>, uint_t<F>, vecN<F>,
//              `kernel::read<S>(a)` a structure<S> parameter as S<F>;
//              `a.external(ext::density{})` is the callable of an external function;
//              `a.out(x)` appends an output (return value first; a struct result whole).
//              The same lambda runs on float, double, long double (native_args below),
//              conformance's `bounded` and the code generator's symbolic Float, so no
//              consumer calls the kernel by hand.
// The doc text of a kernel is its `///` comment in the header, nowhere else: the generator
// embeds the headers at build time and prints that comment into shaders/README.md.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "kernel_numerics.hpp"
#include "math.hpp"

namespace brume {

/// Kernel descriptions (one struct per kernel, defined in the kernel's header).
namespace describe {}

/// The external functions kernels are given as callables (the medium a march samples, the
/// table a lookup reads), each described once, here: its GLSL name brume_<name>, parameter
/// names, signature (`signature<F>`), the text the user's definition must satisfy (`doc`, in
/// shaders/brume.glsl and shaders/README.md) and its reference medium (`reference<F>`: what the
/// SPIR-V kernel modules, the interpreter and the native checks use where no user defines it:
/// simple, smooth and positive test media, not physics). Each consumer of the descriptions
/// supplies the callables: the generator as declarations the user's shader defines
/// (codegen/include/brume/codegen/describe_trace.hpp), the checks as the reference media
/// (codegen/include/brume/codegen/reference_media.hpp). The list is ext::all (below).
namespace ext {
struct density {
    static constexpr const char* name = "density";
    static constexpr std::array<const char*, 1> params = {"p"};
    static constexpr const char* doc =
        "Density field for march_density_box at scene position p (unit-less multiplier of\n"
        "sigma_a and sigma_s), >= 0.";
    template <class F>
    using signature = F(vec3<F>);
    /// A Gaussian blob of unit peak density at the origin.
    template <class F>
    static F reference(const vec3<F>& p) {
        return exp(-(p.x * p.x + p.y * p.y + p.z * p.z));
    }
};
struct sigma_t {
    static constexpr const char* name = "sigma_t";
    static constexpr std::array<const char*, 1> params = {"p"};
    static constexpr const char* doc =
        "Extinction coefficient [1/scene unit] at scene position p, >= 0, for "
        "shadow_transmittance and shadow_transmittance_graded.";
    template <class F>
    using signature = F(vec3<F>);
    /// Extinction 1/(1 + |p|²) [1/scene unit].
    template <class F>
    static F reference(const vec3<F>& p) {
        return F(1) / (F(1) + (p.x * p.x + p.y * p.y + p.z * p.z));
    }
};
struct medium_coefficients {
    static constexpr const char* name = "medium_coefficients";
    static constexpr std::array<const char*, 1> params = {"p"};
    static constexpr const char* doc =
        "Medium for march at scene position p: vec2(sigma_a, sigma_s) [1/scene unit], >= 0.";
    template <class F>
    using signature = vec2<F>(vec3<F>);
    /// (σa, σs) = (0.25, 0.75)·density(p).
    template <class F>
    static vec2<F> reference(const vec3<F>& p) {
        F rho = density::reference<F>(p);
        return vec2<F>(F(0.25) * rho, F(0.75) * rho);
    }
};
struct medium_emission {
    static constexpr const char* name = "medium_emission";
    static constexpr std::array<const char*, 1> params = {"p"};
    static constexpr const char* doc =
        "Emitted radiance Le at scene position p for march (the source term is sigma_a * Le).";
    template <class F>
    using signature = vec3<F>(vec3<F>);
    /// Emitted radiance (0.5, 0.25, 0.125)·density(p).
    template <class F>
    static vec3<F> reference(const vec3<F>& p) {
        F rho = density::reference<F>(p);
        return vec3<F>(F(0.5) * rho, F(0.25) * rho, F(0.125) * rho);
    }
};
struct in_scattering {
    static constexpr const char* name = "in_scattering";
    static constexpr std::array<const char*, 1> params = {"p"};
    static constexpr const char* doc =
        "In-scattered radiance per unit sigma_s at scene position p for march\n"
        "(phase function times incident radiance).";
    template <class F>
    using signature = vec3<F>(vec3<F>);
    /// In-scattered radiance (1, 0.9, 0.8)/(1 + |p|²).
    template <class F>
    static vec3<F> reference(const vec3<F>& p) {
        F w = sigma_t::reference<F>(p);
        return vec3<F>(w, F(0.9) * w, F(0.8) * w);
    }
};
struct lut_entry {
    static constexpr const char* name = "lut_entry";
    static constexpr std::array<const char*, 1> params = {"k"};
    static constexpr const char* doc =
        "Entry k (0 <= k < entries) of the colour table read by lut_lookup.";
    template <class F>
    using signature = vec3<F>(int_t<F>);
    /// Entry k = (k, k/2, 1).
    template <class F>
    static vec3<F> reference(int_t<F> k) {
        F x = F(k);
        return vec3<F>(x, F(0.5) * x, F(1));
    }
};
struct grid_voxel {
    static constexpr const char* name = "grid_voxel";
    static constexpr std::array<const char*, 3> params = {"i", "j", "k"};
    static constexpr const char* doc =
        "Voxel (i, j, k) of the grid read by grid_trilinear (0 <= i < nx, ...; x fastest in a\n"
        "buffer, or texelFetch(s, ivec3(i, j, k), 0).r of a 3D texture).";
    template <class F>
    using signature = F(int_t<F>, int_t<F>, int_t<F>);
    /// Voxel (i, j, k) = (1 + i² + 2j + 3k²)/16: exact in every type for the grids the checks
    /// use, positive, and not trilinear (so interpolating it tests the weights, not just the
    /// corners).
    template <class F>
    static F reference(int_t<F> i, int_t<F> j, int_t<F> k) {
        using I = int_t<F>;
        return F(I(1) + i * i + I(2) * j + I(3) * (k * k)) * F(0.0625);
    }
};
}  // namespace ext

namespace kernel {

// ---- Deterministic draws ------------------------------------------------------------------

/// A deterministic random source: std::mt19937 (its sequence is fully specified by the C++
/// standard) with brume's own mapping to floats, so that draws are the same with every
/// standard library (std::uniform_real_distribution is implementation-defined).
class rng {
public:
    explicit rng(std::uint32_t seed) : engine_(seed) {}
    std::uint32_t next() { return static_cast<std::uint32_t>(engine_()); }
    /// [0, 1), 53 random bits.
    double uniform01() {
        const std::uint64_t hi = next() >> 5, lo = next() >> 6;  // 27 + 26 bits
        return static_cast<double>((hi << 26) | lo) * 0x1p-53;
    }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
    /// lo, hi > 0: uniform in log.
    double log_uniform(double lo, double hi) {
        return std::exp(uniform(std::log(lo), std::log(hi)));
    }
    /// Uniform in [lo, hi].
    int integer(int lo, int hi) {
        const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
        return static_cast<int>(lo + static_cast<std::int64_t>(next() % span));
    }
    bool chance(double p) { return uniform01() < p; }

private:
    std::mt19937 engine_;  // its output sequence is fixed by the standard ([rand.predef])
};

using scalar_draw = std::function<float(rng&)>;
using vec3_draw = std::function<std::array<float, 3>(rng&)>;

inline scalar_draw uniform(double lo, double hi) {
    return [lo, hi](rng& r) { return static_cast<float>(r.uniform(lo, hi)); };
}
inline scalar_draw log_uniform(double lo, double hi) {
    return [lo, hi](rng& r) { return static_cast<float>(r.log_uniform(lo, hi)); };
}
/// With probability p the first draw, else the second.
inline scalar_draw either(double p, scalar_draw a, scalar_draw b) {
    return [p, a, b](rng& r) { return r.chance(p) ? a(r) : b(r); };
}
/// Uniform in log over [lo, hi], negated with probability 1/2.
inline scalar_draw signed_log_uniform(double lo, double hi) {
    return [lo, hi](rng& r) {
        const bool negative = r.chance(0.5);
        const float x = static_cast<float>(r.log_uniform(lo, hi));
        return negative ? -x : x;
    };
}
inline scalar_draw constant(float x) {
    return [x](rng&) { return x; };
}
/// Each component drawn independently.
inline vec3_draw components(scalar_draw x, scalar_draw y, scalar_draw z) {
    return [x, y, z](rng& r) {
        const float a = x(r), b = y(r), c = z(r);
        return std::array<float, 3>{a, b, c};
    };
}
/// A random unit vector (normalised in double, then rounded).
inline vec3_draw unit_vector() {
    return [](rng& r) {
        for (;;) {
            const double x = r.uniform(-1, 1), y = r.uniform(-1, 1), z = r.uniform(-1, 1);
            const double n = std::sqrt(x * x + y * y + z * z);
            if (n > 1e-3 && n <= 1)
                return std::array<float, 3>{static_cast<float>(x / n), static_cast<float>(y / n),
                                            static_cast<float>(z / n)};
        }
    };
}
/// (x, y, z)/|(x, y, z)| rounded to float, for extreme values.
inline std::array<float, 3> normalized(double x, double y, double z) {
    const double n = std::sqrt(x * x + y * y + z * z);
    return {static_cast<float>(x / n), static_cast<float>(y / n), static_cast<float>(z / n)};
}

// ---- Parameters ---------------------------------------------------------------------------

/// How a parameter is passed: its C++ type in the kernel's signature, for F.
/// `structure`: a described struct (BRUME_STRUCT), its fields given as parameters of their own.
enum class value_type { real, integer, unsigned_integer, vec2, vec3, vec4, structure };

inline int width(value_type t) {
    switch (t) {
        case value_type::vec2:
            return 2;
        case value_type::vec3:
            return 3;
        case value_type::vec4:
            return 4;
        case value_type::structure:
            return 0;  // the sum of its fields' (param::width)
        default:
            return 1;
    }
}
inline const char* type_name(value_type t) {
    switch (t) {
        case value_type::real:
            return "float";
        case value_type::integer:
            return "int";
        case value_type::unsigned_integer:
            return "uint";
        case value_type::vec2:
            return "vec2";
        case value_type::vec3:
            return "vec3";
        case value_type::vec4:
            return "vec4";
        case value_type::structure:
            return "struct";
    }
    return "?";
}

/// One kernel parameter. Values travel as floats (a vecN as N floats, an int or uint as a
/// float holding the value, exact below 2^24, a struct as its fields' floats in field order),
/// the layout of the compute modules.
struct param {
    std::string name;  ///< the kernel's parameter name (the GLSL one)
    value_type type = value_type::real;
    std::function<std::vector<float>(rng&)> draw;  ///< a value within the kernel's domain
    std::vector<std::vector<float>> extremes;      ///< values every batch contains
    std::string struct_name{};    ///< structure: the BRUME_STRUCT name (GLSL brume_<struct_name>)
    std::vector<param> fields{};  ///< structure: one parameter per field, in field order
    /// Floats of one value.
    int width() const {
        if (type != value_type::structure) return kernel::width(type);
        int n = 0;
        for (const param& f : fields) n += f.width();
        return n;
    }
};

inline param real(std::string name, scalar_draw draw, std::vector<float> extremes = {}) {
    param p{std::move(name), value_type::real, {}, {}};
    p.draw = [draw](rng& r) { return std::vector<float>{draw(r)}; };
    for (float x : extremes) p.extremes.push_back({x});
    return p;
}
inline param integer(std::string name, int lo, int hi, std::vector<int> extremes = {}) {
    param p{std::move(name), value_type::integer, {}, {}};
    p.draw = [lo, hi](rng& r) { return std::vector<float>{static_cast<float>(r.integer(lo, hi))}; };
    for (int x : extremes) p.extremes.push_back({static_cast<float>(x)});
    return p;
}
inline param unsigned_integer(std::string name, std::uint32_t lo, std::uint32_t hi,
                              std::vector<std::uint32_t> extremes = {}) {
    param p{std::move(name), value_type::unsigned_integer, {}, {}};
    p.draw = [lo, hi](rng& r) {
        const std::uint64_t span = std::uint64_t(hi) - lo + 1;
        return std::vector<float>{static_cast<float>(lo + r.next() % span)};
    };
    for (std::uint32_t x : extremes) p.extremes.push_back({static_cast<float>(x)});
    return p;
}
inline param vector3(std::string name, vec3_draw draw,
                     std::vector<std::array<float, 3>> extremes = {}) {
    param p{std::move(name), value_type::vec3, {}, {}};
    p.draw = [draw](rng& r) {
        const std::array<float, 3> v = draw(r);
        return std::vector<float>(v.begin(), v.end());
    };
    for (const auto& v : extremes) p.extremes.emplace_back(v.begin(), v.end());
    return p;
}

namespace detail {

/// The value_type of a field of S<float>, or structure for a described struct.
template <class M>
constexpr value_type field_type() {
    if constexpr (described<M>)
        return value_type::structure;
    else if constexpr (std::is_same_v<M, float>)
        return value_type::real;
    else if constexpr (std::is_same_v<M, int>)
        return value_type::integer;
    else if constexpr (std::is_same_v<M, std::uint32_t>)
        return value_type::unsigned_integer;
    else if constexpr (std::is_same_v<M, vec2<float>>)
        return value_type::vec2;
    else if constexpr (std::is_same_v<M, vec3<float>>)
        return value_type::vec3;
    else if constexpr (std::is_same_v<M, vec4<float>>)
        return value_type::vec4;
    else
        static_assert(sizeof(M) == 0,
                      "a kernel parameter's field must be F, int_t<F>, uint_t<F>, vecN<F> or a "
                      "described struct");
}

}  // namespace detail

/// A parameter of the described struct type S<F> (BRUME_STRUCT): `fields` are its fields'
/// parameters (their draws and extremes), one per field in BRUME_STRUCT order and named like
/// the fields; a nested struct is itself a structure<>. Checked here against BRUME_STRUCT, so
/// a renamed, reordered or retyped field is an error naming both, not a silent shift of floats.
template <template <class> class S>
param structure(std::string name, std::vector<param> fields) {
    using T = S<float>;
    param p{std::move(name), value_type::structure, {}, {}};
    p.struct_name = struct_name<T>();
    auto fail = [&](const std::string& what) {
        throw std::logic_error("parameter '" + p.name + "' (struct " + p.struct_name +
                               "): " + what);
    };
    if (fields.size() != field_count<T>())
        fail(std::to_string(fields.size()) + " fields described, BRUME_STRUCT(" + p.struct_name +
             ") has " + std::to_string(field_count<T>()));
    std::size_t k = 0;
    std::apply(
        [&](const auto&... f) {
            (
                [&] {
                    using M = typename std::remove_cvref_t<decltype(f)>::type;
                    const param& q = fields[k++];
                    if (q.name != f.name)
                        fail("field " + std::to_string(k - 1) + " is '" + q.name +
                             "' in the description, '" + f.name + "' in BRUME_STRUCT");
                    if (q.type != detail::field_type<M>())
                        fail("field '" + q.name + "' is described as " + type_name(q.type) +
                             ", BRUME_STRUCT's is " + type_name(detail::field_type<M>()));
                    if constexpr (described<M>)
                        if (q.struct_name != struct_name<M>())
                            fail("field '" + q.name + "' is described as struct " + q.struct_name +
                                 ", BRUME_STRUCT's is " + struct_name<M>());
                }(),
                ...);
        },
        description<T>().fields);
    p.fields = std::move(fields);
    return p;
}

/// The scalar and vector leaves of a parameter, named `name` for a scalar or vector and
/// `name_field` (recursively `name_field_subfield`) for a struct's fields: the names of the
/// compute and fragment modules' inputs, which flatten structs by this rule.
inline void append_leaves(const param& p, const std::string& name, std::vector<param>& out) {
    if (p.type != value_type::structure) {
        param leaf = p;
        leaf.name = name;
        out.push_back(std::move(leaf));
        return;
    }
    for (const param& f : p.fields) append_leaves(f, name + "_" + f.name, out);
}

// ---- Domains shared by several kernels ------------------------------------------------------

namespace domains {

inline constexpr float flt_min = std::numeric_limits<float>::min();
inline constexpr float flt_max = std::numeric_limits<float>::max();
inline constexpr float subnormal = 1e-40f;
inline constexpr float below_one = 0.99999994f;      // the largest float below 1
inline constexpr float one_minus_1e7 = 0.99999988f;  // float(1 − 1e-7): within 1e-7 of 1

/// cosθ: the forward and backward peaks, within 1e-7 of them, and the signed zeros.
inline std::vector<float> cos_theta_extremes() {
    return {1.0f, -1.0f, below_one, -below_one, one_minus_1e7, -one_minus_1e7, 0.0f, -0.0f, 0.5f};
}
/// g: the most anisotropic values the kernels support, the isotropic limit and its neighbours,
/// the 0.25 switch of sample_hg.
inline std::vector<float> asymmetry_extremes() {
    return {0.9999f, -0.9999f, 0.999f, -0.999f,    0.0f, -0.0f,
            1e-4f,   -1e-4f,   0.25f,  0.2499999f, -0.5f};
}
/// Optical depths from 1e-12 to 1e6, both sides of the series threshold (ln 2), exp's
/// underflow.
inline std::vector<float> optical_depth_extremes() {
    const float ln2 = static_cast<float>(0.6931471805599453);
    return {0.0f, 1e-12f, 1e-7f, std::nextafter(ln2, 0.0f), ln2, 1.0f, 20.0f, 88.0f, 104.0f, 1e6f};
}
/// Temperatures from 1 K to 1e7 K, float exp's overflow region (~450 K at 360 nm), D65.
inline std::vector<float> kelvin_extremes() {
    return {1.0f, 1e7f, 450.0f, 1000.0f, 1900.0f, 6504.0f};
}
/// x for the 1 − e^−x kernels: mostly x ≥ 0 across 1e-12…1e6, some negative.
inline scalar_draw optical_depth_draw() {
    return either(0.1, uniform(-5, 0), either(0.5, uniform(0, 2), log_uniform(1e-12, 1e6)));
}
/// A homogeneous coefficient or a distance: products of two span σt·d = 1e-12…1e6.
inline scalar_draw coefficient_draw() {
    return either(0.05, constant(0.0f), log_uniform(1e-6, 1e3));
}
/// Directions for the slab test: signed zeros, subnormal (treated as parallel) and tiny
/// normal components, the zero vector, axes.
inline std::vector<std::array<float, 3>> direction_extremes() {
    return {{0.0f, 0.0f, 1.0f},    {0.0f, -0.0f, 1.0f},     {-0.0f, 0.0f, -1.0f},
            {1.0f, 0.0f, 0.0f},    {0.0f, -1.0f, -0.0f},    {0.0f, 0.0f, 0.0f},
            {-0.0f, -0.0f, -0.0f}, {subnormal, 0.6f, 0.8f}, {-subnormal, -0.6f, 0.8f},
            {1e-37f, 0.0f, 1.0f},  normalized(1, 1, 1),     normalized(-1, 2, -3)};
}
inline scalar_draw box_low() { return uniform(-2, -0.5); }
inline scalar_draw box_high() { return uniform(0.5, 2); }
/// Swaps box_min/box_max components (floats lo.., hi.. of a record) where a draw made
/// min > max (domain: min ≤ max).
inline void order_box(std::vector<float>& r, std::size_t lo, std::size_t hi) {
    for (std::size_t c = 0; c < 3; ++c)
        if (r[lo + c] > r[hi + c]) std::swap(r[lo + c], r[hi + c]);
}

}  // namespace domains

// ---- Tolerances ---------------------------------------------------------------------------

/// FLT_MIN: any kernel result below it may be flushed to 0 by a GPU's final store or
/// conversion (the conformance rules' per-operation flush allowance covers the arithmetic;
/// this covers the kernel's interface). The usual absolute floor.
inline constexpr double flush_floor = 1.1754943508222875e-38;

/// The conformance allowance of a kernel: |got − ref| ≤ E_spec + |v − ref| + abs_floor
/// (conformance/include/brume/conformance/tolerances.hpp). Never raise a floor without
/// writing the reason next to it.
struct tolerance_rule {
    double abs_floor = flush_floor;
    std::string derivation{};  ///< one line: how the precision rules apply to this kernel
};

// ---- The description ----------------------------------------------------------------------

/// The data part of a kernel's description (its name, boundary flag and evaluation are the
/// static members of the describe:: struct).
struct description {
    std::vector<param> params{};         ///< in the kernel's order
    std::vector<std::string> outputs{};  ///< names of the out parameters after the return value
    tolerance_rule tolerance{};
    /// Whole records every batch contains (the extreme cases that involve several parameters).
    std::vector<std::vector<float>> cases{};
    /// Fix-up applied to drawn records (e.g. order box_min <= box_max); may be empty.
    std::function<void(std::vector<float>&)> constrain{};
    /// Relative cost of one evaluation (a batch of n has max(n / cost, extremes) records).
    double cost = 1;
};

/// A kernel description K: `K::name`, `K::boundary`, `K::describe()`, `K::evaluate(a)`.
template <class K>
concept kernel_description = requires {
    { K::name } -> std::convertible_to<const char*>;
    { K::boundary } -> std::convertible_to<bool>;
    { K::describe() } -> std::same_as<description>;
};

/// The description's parameters with every struct flattened into its fields (append_leaves):
/// the compute modules' inputs, in order.
inline std::vector<param> leaf_params(const description& d) {
    std::vector<param> leaves;
    for (const param& p : d.params) append_leaves(p, p.name, leaves);
    return leaves;
}

/// Floats per record (the compute modules' N_in).
inline std::size_t record_floats(const description& d) {
    std::size_t n = 0;
    for (const param& p : d.params) n += static_cast<std::size_t>(p.width());
    return n;
}

/// One record of inputs: every parameter drawn from its domain, with probability
/// `extreme_chance` one of its extreme values instead; then the description's constrain.
/// A struct parameter draws each field in turn.
inline std::vector<float> draw_record(const description& d, rng& r, double extreme_chance = 0) {
    std::vector<float> rec;
    for (const param& p : leaf_params(d)) {
        std::vector<float> v = p.draw(r);
        if (!p.extremes.empty() && extreme_chance > 0 && r.chance(extreme_chance))
            v = p.extremes[r.next() % p.extremes.size()];
        if (v.size() != static_cast<std::size_t>(p.width()))
            throw std::logic_error("parameter " + p.name + " drew the wrong number of floats");
        rec.insert(rec.end(), v.begin(), v.end());
    }
    if (d.constrain) d.constrain(rec);
    return rec;
}

/// Parameter names followed by output names: a function boundary's names.
template <kernel_description K>
std::vector<std::string> signature_names() {
    const description d = K::describe();
    std::vector<std::string> names;
    for (const param& p : d.params) names.push_back(p.name);
    names.insert(names.end(), d.outputs.begin(), d.outputs.end());
    return names;
}

// ---- Lists of kernels ---------------------------------------------------------------------

template <class... K>
struct list {
    static constexpr std::size_t size = sizeof...(K);
    /// Calls v.template operator()<K>() for each K, in order.
    template <class V>
    static void for_each(V&& v) {
        (v.template operator()<K>(), ...);
    }
};

template <class... L>
struct concat_lists;
template <class... A>
struct concat_lists<list<A...>> {
    using type = list<A...>;
};
template <class... A, class... B, class... L>
struct concat_lists<list<A...>, list<B...>, L...> {
    using type = typename concat_lists<list<A..., B...>, L...>::type;
};
template <class... L>
using concat = typename concat_lists<L...>::type;

}  // namespace kernel

namespace ext {
/// Every external function, in the order of their docs.
using all = kernel::list<density, sigma_t, medium_coefficients, medium_emission, in_scattering,
                         lut_entry, grid_voxel>;
}  // namespace ext

namespace kernel {

// ---- Native evaluation --------------------------------------------------------------------

/// F of an evaluation's argument reader (for callables inside a generic evaluate).
template <class A>
using scalar_of = typename std::decay_t<A>::scalar;

/// What every `a` of an evaluate offers on top of its own `f()`, `i()`, `u()` and scalar
/// `out`s: vectors read and written component by component, described structs field by field
/// in BRUME_STRUCT order (the record layout). `Derived::scalar` is F.
template <class Derived>
class args_base {
public:
    auto v2() {
        auto x = self().f(), y = self().f();
        return vec2<typename Derived::scalar>(x, y);
    }
    auto v3() {
        auto x = self().f(), y = self().f(), z = self().f();
        return vec3<typename Derived::scalar>(x, y, z);
    }
    auto v4() {
        auto x = self().f(), y = self().f(), z = self().f(), w = self().f();
        return vec4<typename Derived::scalar>(x, y, z, w);
    }
    template <class V, class D = Derived>
    requires std::is_same_v<V, vec2<typename D::scalar>>
    void out(const V& v) {
        self().out(v.x);
        self().out(v.y);
    }
    template <class V, class D = Derived>
    requires std::is_same_v<V, vec3<typename D::scalar>>
    void out(const V& v) {
        self().out(v.x);
        self().out(v.y);
        self().out(v.z);
    }
    template <class V, class D = Derived>
    requires std::is_same_v<V, vec4<typename D::scalar>>
    void out(const V& v) {
        self().out(v.x);
        self().out(v.y);
        self().out(v.z);
        self().out(v.w);
    }
    template <class T>
    requires described<T>
    void out(const T& v) {
        for_each_field(v, [&](const char*, const auto& f) { self().out(f); });
    }

private:
    Derived& self() { return static_cast<Derived&>(*this); }
};

/// The next value of type T from `a` (F, int_t<F>, uint_t<F>, vecN<F> or a described struct of
/// those). A reader that passes whole structs (the code generator's, whose struct parameters
/// are GLSL structs) provides `read_struct<T>()`; others are read field by field.
template <class T, class A>
T read_value(A& a) {
    using F = typename std::decay_t<A>::scalar;
    if constexpr (described<T>) {
        if constexpr (requires { a.template read_struct<T>(); }) {
            return a.template read_struct<T>();
        } else {
            T t{};
            for_each_field(t, [&](const char*, auto& f) {
                f = read_value<std::remove_cvref_t<decltype(f)>>(a);
            });
            return t;
        }
    } else if constexpr (std::is_same_v<T, F>) {
        return a.f();
    } else if constexpr (std::is_same_v<T, int_t<F>>) {
        return a.i();
    } else if constexpr (std::is_same_v<T, uint_t<F>>) {
        return a.u();
    } else if constexpr (std::is_same_v<T, vec2<F>>) {
        return a.v2();
    } else if constexpr (std::is_same_v<T, vec3<F>>) {
        return a.v3();
    } else if constexpr (std::is_same_v<T, vec4<F>>) {
        return a.v4();
    } else {
        static_assert(sizeof(T) == 0, "read_value: not a kernel parameter type");
    }
}

/// The next parameter as the described struct S<F>, for a structure<S> parameter:
/// `auto camera = kernel::read<pinhole_camera>(a);`.
template <template <class> class S, class A>
S<typename std::decay_t<A>::scalar> read(A& a) {
    return read_value<S<typename std::decay_t<A>::scalar>>(a);
}

/// Reads a record of inputs (as double: every float input is exact) as F and collects the
/// outputs as long double, for F = float, double or long double. `externals` supplies the
/// external functions: `externals.template get<F>(tag)` returns the callable. It is a value the
/// caller owns (a table an external reads is its member, not a global), and must outlive the
/// reader.
template <class F, class Externals>
class native_args : public args_base<native_args<F, Externals>> {
public:
    using scalar = F;
    using args_base<native_args>::out;

    native_args(std::vector<double> in, const Externals& externals)
        : in_(std::move(in)), externals_(&externals) {}

    F f() { return static_cast<F>(next()); }
    int_t<F> i() { return static_cast<int_t<F>>(next()); }
    uint_t<F> u() { return static_cast<uint_t<F>>(next()); }
    template <class Tag>
    auto external(Tag tag) const {
        return externals_->template get<F>(tag);
    }

    void out(F x) { outputs.push_back(static_cast<long double>(x)); }
    void out(bool b) { outputs.push_back(b ? 1.0L : 0.0L); }
    void out(int x) { outputs.push_back(static_cast<long double>(x)); }
    void out(std::uint32_t x) { outputs.push_back(static_cast<long double>(x)); }

    std::size_t consumed() const { return at_; }
    std::vector<long double> outputs;

private:
    double next() {
        if (at_ >= in_.size()) throw std::out_of_range("native_args: too few inputs");
        return in_[at_++];
    }
    std::vector<double> in_;
    const Externals* externals_;
    std::size_t at_ = 0;
};

/// K evaluated natively in F on one record (floats in the compute modules' layout), its
/// external functions from `externals`.
template <class F, kernel_description K, class Externals>
std::vector<long double> evaluate(const std::vector<double>& record,
                                  const Externals& externals = Externals{}) {
    native_args<F, Externals> a(record, externals);
    K::evaluate(a);
    if (a.consumed() != record.size())
        throw std::logic_error(std::string(K::name) + ": evaluate read " +
                               std::to_string(a.consumed()) + " of " +
                               std::to_string(record.size()) + " inputs");
    return std::move(a.outputs);
}

}  // namespace kernel

/// Marks `fn` as the body of kernel K. When K's description says it is a function boundary,
/// the scalar type's `call_kernel<K>` runs it (the code generator traces it once per signature
/// as brume_<K::name>, parameter names from the description); otherwise, and natively, it is
/// just the call. `fn` must be stateless.
template <class F, class K, class Fn, class... Args>
requires kernel::kernel_description<K>
auto call_function(Fn&& fn, const Args&... args) {
    if constexpr (K::boundary)
        return scalar_traits<F>::template call_kernel<K>(std::forward<Fn>(fn), args...);
    else
        return fn(args...);
}

}  // namespace brume
