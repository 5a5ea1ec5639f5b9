// brume/emission.hpp - thermal emission: Planck's law, blackbody colour, temperature LUTs.
//
// Physics: a medium in local thermodynamic equilibrium at temperature T emits, per unit
// absorption coefficient, the Planck spectral radiance B(λ,T); a renderer adds σa·B·dt per
// step (fire, explosions, lava glow). For colour we integrate B against the CIE 1931 2°
// colour-matching functions and convert to linear sRGB.
//
// Constants: SI 2019 (the 26th CGPM redefinition of the SI: h, c, k exact), rounded to 10
// digits (relative rounding 3.3e-10 and 3.5e-10, far below float precision), from the exact
// h = 6.62607015e-34 J·s, c = 299792458 m/s, k = 1.380649e-23 J/K (BIPM, The International
// System of Units, 9th edition, 2019, §2.2):
//   c1L = 2hc² = 1.191042972e-16 W·m²·sr⁻¹,  c2 = hc/k = 1.438776877e-2 m·K.
// Units: wavelength in nm, temperature in kelvin, spectral radiance in W·sr⁻¹·m⁻²·nm⁻¹.
//
// Kernels. Measured errors: the float instantiation against the same formula evaluated in long
// double on the same float inputs. "Float error: X" is the figure of brume-numerics
// (docs/numerics.md, a dense sweep; checked by tests/test_numerics_doc.cpp); the finer
// breakdowns after it come from the sparser sweep of the test "measured float error of the
// emission kernels against long double" in tests/test_emission.cpp, which prints and bounds
// them (g++ 12 -O2 or -O3, x86-64 SSE2).
//
//   planck(λ, T) = c1L·1e36 / λ⁵ · e^(−x) / (1 − e^(−x)),  x = c2·1e9 / (λ·T)      [nm, K]
//     This is 1/(e^x − 1) written with one_minus_exp so that it never overflows: at small T,
//     e^(−x) underflows to 0 (the right answer, never 0/0 or inf/inf); at large T,
//     one_minus_exp(x) ≈ x gives Rayleigh–Jeans. e^(−x) is formed as e^(−x/2)·e^(−x/2) with
//     the prefactor multiplied in between, so the result keeps its relative precision
//     wherever B itself is a normal float (e^(−x) alone goes subnormal at x > 87).
//     Domain: λ ∈ [1, 5e7] nm (λ⁵ must stay below FLT_MAX), T ∈ [0, 1e20] K. Both are
//     clamped (clamp_to_domain): T to [1e-30, 1e20] K, so T ≤ 0 and NaN T give exactly 0,
//     no x/0 is formed, and T = +inf gives the finite B(λ, 1e20 K); λ to [1, 5e7] nm (NaN λ
//     is treated as 1 nm). Result finite and ≥ 0 [W·sr⁻¹·m⁻²·nm⁻¹] for every input.
//     Float error: 1.2e-5 relative, at x ≈ 110 (λ ≈ 106 nm, T ≈ 1240 K), the largest x at which
//     B is still a normal float; 3.0e-6 where x ≤ 30, 4.1e-7 where x ≤ 1 (Rayleigh–Jeans
//     side). x carries ~1.5 ulp from its two divisions, which e^(−x) turns into a relative
//     error of about 1.5·x·2^−24 (x is the condition number).
//
//   blackbody_xyz(T): CIE 1931 XYZ of a blackbody normalised to Y = 1,
//     (X, Y, Z) ∝ Σᵢ wᵢ·(x̄ᵢ, ȳᵢ, z̄ᵢ) over the 95 bands λᵢ = 360 + 5i nm, with the weights
//     taken relative to the 830 nm band so that they cannot underflow:
//       B(λᵢ)/B(830) = (830/λᵢ)⁵ · e^(−(xᵢ − x₈₃₀)) · (1 − e^(−x₈₃₀)) / (1 − e^(−xᵢ)),
//       xᵢ − x₈₃₀ = (c2·1e9/T) · (830 − λᵢ)/(830·λᵢ);
//     the factor (1 − e^(−x₈₃₀)) is common to every band and cancels in the normalisation,
//     leaving wᵢ = (830/λᵢ)⁵ · e^(−(c2·1e9/T)(830 − λᵢ)/(830·λᵢ)) / one_minus_exp(xᵢ).
//     w₈₃₀ = 1/one_minus_exp(x₈₃₀) ≥ 1, so Y > 0 always; at 1 K only the 830 nm band
//     survives, which is the correct T → 0 limit. Y is returned as exactly 1.
//     Domain: any T; T is clamped to [1e-3, 1e20] K (outside, the result equals the limit to
//     float precision; at T → ∞ the unclamped weights would be 0·∞); NaN T is treated as
//     1e-3 K, the T → 0 limit (as T ≤ 0 is). Output finite, ≥ 0, dimensionless.
//     Float error: 9.8e-7 of the largest component; over the test's 400 log-spaced T in
//     [1, 1e7] K, chromaticity x, y within 2e-7 absolute and X/Y, Z/Y within 3e-6 relative
//     (Z/Y where Z/Y > 1e-6).
//
//   blackbody_rgb(T): linear sRGB (Rec. 709 primaries, D65 white) of blackbody_xyz(T)
//     through the XYZ→sRGB matrix of IEC 61966-2-1 (Rec. 709 primaries, D65), rounded to 7
//     digits: [3.2409699, −1.5373832, −0.4986108; −0.9692436, 1.8759675, 0.0415551;
//     0.0556301, −0.2039770, 1.0569715]. Luminance Y = 1.
//     Out-of-gamut colours (a negative component: every blackbody below ~1900 K; from there
//     up to at least 1e7 K the locus stays inside the sRGB triangle) are desaturated toward
//     white (1,1,1), which has Y = 1 in this space, just enough to make the smallest
//     component 0:
//       m = min(0, r, g, b),  rgb' = (rgb − m)/(1 − m).
//     This keeps Y = 1 (an affine combination of two Y = 1 colours with weights summing to
//     1) and the hue around white, and makes every component ≥ 0. At 1 K the result is
//     (4.56, 0, 0.42). Domain as blackbody_xyz.
//     Float error: 2.2e-6 of the largest component (components reach 4.6 at 1 K); over the
//     test's sweep, below 4e-6 absolute per component, and the luminance
//     Y_r·R + Y_g·G + Y_b·B (the exact Y row of the matrix's inverse, ≈ 0.2126, 0.7152, 0.0722)
//     within 5e-7 of 1.
//
//   blackbody_luminance(T) = Σᵢ B(λᵢ, T)·ȳᵢ·Δλ, Δλ = 5 nm (rectangle rule on the CIE table):
//     ȳ-weighted radiance in W·sr⁻¹·m⁻² (multiply by K_m = 683 lm/W for cd/m²). Scales a
//     Y = 1 colour to absolute radiance. Domain: T ≥ 0; in float it is 0 below ~170 K (every
//     band's B underflows) and subnormal up to ~200 K. T ≤ 0 and NaN give 0 (planck's
//     clamp); T = +inf gives the finite value at 1e20 K.
//     Float error: 5.5e-6 relative over [1, 1e7] K (largest near 195 K, where the dominant
//     bands' x is large); below 5e-6 over the test's [300, 1e7] K.
//
//   build_blackbody_lut(entries, T_lo, T_hi, scaling, scale) (host only, float/double):
//     entries colours at T_k = mix(T_lo, T_hi, k/(entries − 1)), k = 0 … entries − 1
//     (lut_node_kelvin); chromaticity: blackbody_rgb(T_k) (Y = 1); radiance:
//     blackbody_rgb(T_k) · blackbody_luminance(T_k) · scale [W·sr⁻¹·m⁻² × scale]. Throws
//     std::invalid_argument naming the argument and its range unless 2 ≤ entries ≤ 2^24,
//     0 < T_lo < T_hi (both finite), scale finite and ≥ 0.
//
//   lut_lookup(T, T_lo, T_hi, entries, fetch): linear interpolation in T between the nodes
//     of such a table, clamped to the end entries outside [T_lo, T_hi]; fetch(int_t<F> k)
//     returns entry k and is only called with 0 ≤ k ≤ entries − 1. Reproduces the entries at
//     the nodes: exactly when the node position (T_k − T_lo)/(T_hi − T_lo)·(entries − 1) is
//     computed exactly (e.g. dyadic spacings, and always at T_lo and T_hi), otherwise to
//     ~1 ulp. T_hi ≤ T_lo gives a step from the first entry to the last at T_lo; NaN T
//     gives the first entry; a NaN T_lo or T_hi gives the last entry; entries = 1 always gives
//     entry 0. entries ≤ 0 is outside the domain: fetch is then called with k = 0.
//     Float error: 2.0e-7 of the largest component (2 ulp) against a long-double
//     interpolation of the same entries.
//
//   density_to_temperature(ρ, ρ_lo, ρ_hi, T_lo, T_hi)
//     = mix(T_lo, T_hi, clamp((ρ − ρ_lo)/(ρ_hi − ρ_lo), 0, 1)) [K]: linear, clamped, exact at
//     the endpoints; ρ_hi < ρ_lo maps reversed; ρ_hi == ρ_lo gives a step (T_lo below ρ_lo,
//     T_hi at and above), never NaN (the unused quotient's divisor is replaced by 1). ρ in any
//     density unit. NaN ρ gives T_lo; NaN ρ_lo or ρ_hi gives the step's value (T_hi unless
//     ρ < ρ_lo); NaN T_lo or T_hi passes through mix (NaN natively).
//     Float error: 2.0e-7 relative (2 ulp): one subtraction, one division and mix.
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "detail/cie1931_2deg.hpp"
#include "kernel.hpp"
#include "math.hpp"
#include "transmittance.hpp"

namespace brume {

namespace describe {  // the descriptions, at the end of this header
struct planck;
struct blackbody_xyz;
struct blackbody_rgb;
struct blackbody_luminance;
struct density_to_temperature;
}  // namespace describe

namespace detail {

/// c1L·1e36: with λ_m = λ_nm·1e-9, c1L/λ_m⁵ = c1L·1e45/λ_nm⁵ per metre of wavelength, and
/// ×1e-9 per nanometre: B [W·sr⁻¹·m⁻²·nm⁻¹] = c1L·1e36/λ_nm⁵ · 1/(e^x − 1). SI 2019.
template <class F>
F planck_c1_nm() {
    return F(1.191042972e20);
}
/// c2·1e9 = hc/k in nm·K. SI 2019.
template <class F>
F planck_c2_nm() {
    return F(1.438776877e7);
}

/// First wavelength, spacing and count of the CIE table in cie1931_2deg.hpp.
inline constexpr int cie_bands = 95;
template <class F>
F cie_first_nm() {
    return F(360);
}
template <class F>
F cie_step_nm() {
    return F(5);
}
template <class F>
F cie_last_nm() {
    return F(830);
}

/// Clamp to [0, 1] that sends NaN to 0 (the comparison is false for NaN), so a NaN never
/// reaches an integer conversion.
template <class F>
F saturate_nan_to_zero(F u) {
    return select(u > F(0), min(u, F(1)), F(0));
}

}  // namespace detail

/// Planck spectral radiance B(λ,T) [W·sr⁻¹·m⁻²·nm⁻¹] of a blackbody at `kelvin` [K] and
/// `wavelength_nm` [nm]. See the file comment for the formula, domain and measured error.
/// GLSL: brume_planck
template <class F>
F planck(F wavelength_nm, F kelvin) {
    return call_function<F, describe::planck>(
        [](F lambda, F t) {
            using G = decltype(lambda);
            // Clamping T away from 0 keeps x finite (GLSL ES leaves x/0 unspecified); below
            // 1e-30 K, e^(−x/2) is 0 for every λ ≤ 5e7 nm, so the result is the exact 0. At
            // 1e20 K and 1 nm, B = 8.3e32 is still below FLT_MAX.
            G temperature = clamp_to_domain(t, G(1e-30), G(1e20));
            lambda = clamp_to_domain(lambda, G(1), G(5e7));
            G x = (detail::planck_c2_nm<G>() / lambda) / temperature;
            G lambda2 = lambda * lambda;
            G lambda5 = lambda2 * lambda2 * lambda;
            G half = exp(-(G(0.5) * x));
            return ((detail::planck_c1_nm<G>() / lambda5) * half) * half / one_minus_exp(x);
        },
        wavelength_nm, kelvin);
}

/// CIE 1931 XYZ of a blackbody at `kelvin` [K], normalised to Y = 1 (dimensionless).
/// See the file comment for the band weights and why they cannot underflow.
/// GLSL: brume_blackbody_xyz
template <class F>
vec3<F> blackbody_xyz(F kelvin) {
    return call_function<F, describe::blackbody_xyz>(
        [](F kelvin_) {
            using G = decltype(kelvin_);
            G temperature = clamp_to_domain(kelvin_, G(1e-3), G(1e20));
            G k = detail::planck_c2_nm<G>() / temperature;  // c2/T in nm
            auto sums = bounded_loop<G>(
                int_t<G>(detail::cie_bands), std::tuple<G, G, G>(G(0), G(0), G(0)),
                [&k](int_t<G> i, std::tuple<G, G, G>& s) {
                    G lambda = detail::cie_first_nm<G>() + detail::cie_step_nm<G>() * G(i);
                    G r = detail::cie_last_nm<G>() / lambda;
                    G r2 = r * r;
                    G r5 = r2 * r2 * r;
                    // (1/λ − 1/830) as (830 − λ)/(830·λ): numerator and denominator are exact,
                    // and the 830 nm band gets exactly 0, so its weight is exactly 1/(1 − e^(−x)).
                    G inv_diff =
                        (detail::cie_last_nm<G>() - lambda) / (detail::cie_last_nm<G>() * lambda);
                    G w = r5 * exp(-(k * inv_diff)) / one_minus_exp(k / lambda);
                    std::get<0>(s) = std::get<0>(s) + w * fetch<G>(detail::cie1931_x, i);
                    std::get<1>(s) = std::get<1>(s) + w * fetch<G>(detail::cie1931_y, i);
                    std::get<2>(s) = std::get<2>(s) + w * fetch<G>(detail::cie1931_z, i);
                    return i >= int_t<G>(0);  // always continue: all 95 bands
                });
            G y_sum = std::get<1>(sums);
            return vec3<G>(std::get<0>(sums) / y_sum, G(1), std::get<2>(sums) / y_sum);
        },
        kelvin);
}

/// Linear sRGB (Rec. 709 primaries, D65) of a blackbody at `kelvin` [K], luminance Y = 1,
/// every component ≥ 0 (out-of-gamut colours desaturated toward white; see the file comment).
/// GLSL: brume_blackbody_rgb
template <class F>
vec3<F> blackbody_rgb(F kelvin) {
    return call_function<F, describe::blackbody_rgb>(
        [](F kelvin_) {
            using G = decltype(kelvin_);
            auto xyz = blackbody_xyz(kelvin_);
            // XYZ → linear sRGB (IEC 61966-2-1 primaries and D65 white; file comment).
            G r = G(3.2409699) * xyz.x + G(-1.5373832) * xyz.y + G(-0.4986108) * xyz.z;
            G g = G(-0.9692436) * xyz.x + G(1.8759675) * xyz.y + G(0.0415551) * xyz.z;
            G b = G(0.0556301) * xyz.x + G(-0.2039770) * xyz.y + G(1.0569715) * xyz.z;
            G m = min(G(0), min(r, min(g, b)));
            G inv = G(1) / (G(1) - m);
            return vec3<G>((r - m) * inv, (g - m) * inv, (b - m) * inv);
        },
        kelvin);
}

/// ∫ B(λ,T)·ȳ(λ) dλ over 360–830 nm [W·sr⁻¹·m⁻²] (rectangle rule, 5 nm); ×683 lm/W gives cd/m².
/// GLSL: brume_blackbody_luminance
template <class F>
F blackbody_luminance(F kelvin) {
    return call_function<F, describe::blackbody_luminance>(
        [](F kelvin_) {
            using G = decltype(kelvin_);
            auto sum = bounded_loop<G>(
                int_t<G>(detail::cie_bands), std::tuple<G>(G(0)),
                [&kelvin_](int_t<G> i, std::tuple<G>& s) {
                    G lambda = detail::cie_first_nm<G>() + detail::cie_step_nm<G>() * G(i);
                    std::get<0>(s) =
                        std::get<0>(s) + planck(lambda, kelvin_) * fetch<G>(detail::cie1931_y, i);
                    return i >= int_t<G>(0);  // always continue: all 95 bands
                });
            return std::get<0>(sum) * detail::cie_step_nm<G>();
        },
        kelvin);
}

/// How build_blackbody_lut scales its colours.
enum class lut_scaling {
    chromaticity,  ///< blackbody_rgb(T): luminance Y = 1 at every temperature
    radiance,      ///< blackbody_rgb(T) · blackbody_luminance(T) · radiance_scale
};

/// Temperature [K] of node `index` of a `entries`-node table over [kelvin_lo, kelvin_hi]:
/// mix(lo, hi, index/(entries − 1)); exactly kelvin_lo and kelvin_hi at the ends.
template <class F>
F lut_node_kelvin(int index, int entries, F kelvin_lo, F kelvin_hi) {
    return mix(kelvin_lo, kelvin_hi, F(index) / F(entries - 1));
}

/// Host-side table of blackbody colours at evenly spaced temperatures, for lut_lookup (or a
/// texture). Native float/double only. Throws std::invalid_argument naming the bad argument
/// and its allowed range.
template <std::floating_point F>
std::vector<glm::vec<3, F>> build_blackbody_lut(int entries, F kelvin_lo, F kelvin_hi,
                                                lut_scaling scaling = lut_scaling::chromaticity,
                                                F radiance_scale = F(1)) {
    constexpr int max_entries = 1 << 24;  // keeps every node index exact in float
    auto fail = [](const std::string& what) {
        throw std::invalid_argument("brume::build_blackbody_lut: " + what);
    };
    auto str = [](auto v) {
        std::ostringstream out;
        out.precision(std::numeric_limits<F>::max_digits10);
        out << v;
        return out.str();
    };
    if (entries < 2 || entries > max_entries)
        fail("entries = " + str(entries) +
             " is out of range; need 2 <= entries <= " + str(max_entries));
    if (!std::isfinite(kelvin_lo) || !(kelvin_lo > F(0)))
        fail("kelvin_lo = " + str(kelvin_lo) +
             " is out of range; need 0 < kelvin_lo < kelvin_hi, finite");
    if (!std::isfinite(kelvin_hi) || !(kelvin_hi > kelvin_lo))
        fail("kelvin_hi = " + str(kelvin_hi) + " is out of range; need kelvin_lo (" +
             str(kelvin_lo) + ") < kelvin_hi, finite");
    if (scaling != lut_scaling::chromaticity && scaling != lut_scaling::radiance)
        fail("scaling = " + str(static_cast<int>(scaling)) + " is not a lut_scaling value");
    if (!std::isfinite(radiance_scale) || !(radiance_scale >= F(0)))
        fail("radiance_scale = " + str(radiance_scale) +
             " is out of range; need finite radiance_scale >= 0");

    std::vector<glm::vec<3, F>> table;
    table.reserve(static_cast<std::size_t>(entries));
    for (int k = 0; k < entries; ++k) {
        F t = lut_node_kelvin(k, entries, kelvin_lo, kelvin_hi);
        glm::vec<3, F> rgb = blackbody_rgb(t);
        if (scaling == lut_scaling::radiance) rgb *= blackbody_luminance(t) * radiance_scale;
        table.push_back(rgb);
    }
    return table;
}

/// Linear interpolation in a table of `entries` colours at evenly spaced temperatures over
/// [kelvin_lo, kelvin_hi] (as built by build_blackbody_lut), clamped to the end entries.
/// `fetch_entry(int_t<F> k)` returns entry k as vec3<F>; it is only called with
/// 0 ≤ k ≤ entries − 1. Traceable: no host-side branch on F values.
/// GLSL: brume_lut_lookup
template <class F, class Fetch>
vec3<F> lut_lookup(F kelvin, F kelvin_lo, F kelvin_hi, int_t<F> entries, Fetch&& fetch_entry) {
    using I = int_t<F>;
    I last = max(entries - I(1), I(0));
    F span = kelvin_hi - kelvin_lo;
    bool_t<F> valid = span > F(0);
    F safe_span = select(valid, span, F(1));
    F u = select(valid, detail::saturate_nan_to_zero((kelvin - kelvin_lo) / safe_span),
                 step(kelvin_lo, kelvin));
    F position = u * F(last);  // in [0, entries − 1]
    I i0 = clamp(I(floor(position)), I(0), max(last - I(1), I(0)));
    I i1 = min(i0 + I(1), last);
    F f = position - F(i0);  // exact; 1 at the last node
    vec3<F> a = fetch_entry(i0);
    vec3<F> b = fetch_entry(i1);
    return a * (F(1) - f) + b * f;  // exact at f = 0 and f = 1
}

/// Linear, clamped remap of a density in [density_lo, density_hi] to a temperature in
/// [kelvin_lo, kelvin_hi] [K]; density_hi == density_lo gives a step at density_lo.
/// GLSL: brume_density_to_temperature
template <class F>
F density_to_temperature(F density, F density_lo, F density_hi, F kelvin_lo, F kelvin_hi) {
    return call_function<F, describe::density_to_temperature>(
        [](F rho, F rho_lo, F rho_hi, F t_lo, F t_hi) {
            using G = decltype(rho);
            G span = rho_hi - rho_lo;
            auto valid = abs(span) > G(0);
            G safe_span = select(valid, span, G(1));
            G u = select(valid, detail::saturate_nan_to_zero((rho - rho_lo) / safe_span),
                         step(rho_lo, rho));
            return mix(t_lo, t_hi, u);
        },
        density, density_lo, density_hi, kelvin_lo, kelvin_hi);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

/// The colour kernels clamp T to [1e-3, 1e20] K; the references do the same.
inline ld colour_temperature(const record& r) { return std::clamp(ld(r[0]), 1e-3L, 1e20L); }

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
    for (int k = 0; k < entries; ++k) one(F(ld(lo) + (ld(hi) - ld(lo)) * ld(k) / ld(entries - 1)));
    one(F(0));
    one(F(1e9));
    source rng(909);
    for (int k = 0; k < 49934; ++k) one(F(rng.uniform(500, 13000)));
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

}  // namespace kernel::numerics

namespace describe {

// x = (c2/λ)/T carries two 2.5-ulp divisions; e^(−x/2)·e^(−x/2) turns them into ~5x ulp
// relative and adds 2·(3 + x) ulp of exp, then one_minus_exp and a division: the kernel's own
// conditioning in x (the native float row shows it too).
struct planck {
    static constexpr const char* name = "planck";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        std::vector<float> t = domains::kelvin_extremes();
        t.push_back(0.0f);
        return {
            .params = {real("wavelength_nm", log_uniform(100, 20000),
                            {360.0f, 830.0f, 100.0f, 1.0f, 5e4f}),
                       real("kelvin", log_uniform(1, 1e7), t)},
            .tolerance = {flush_floor, "~(7x + 15) ulp, x = c2/(lambda T): median 29, p90 250"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "λ ∈ [100, 20000] nm (120) and 360, 550, 830 nm × T ∈ [1, 1e7] K (601), 3e5 "
                    "random, ⅔ at the stiff end",
                .stable_form =
                    "e^(−x/2)·(c1/λ⁵)·e^(−x/2) / (1 − e^(−x)): underflows to 0, never inf/inf",
                .reference = "c1/λ⁵ / expm1l(c2/(λT))",
                .extra = in_both([]<class F>() { return samples_planck<F>(); }),
                .ref = [](const record& r) { return one(ref_planck(ld(r[0]), ld(r[1]))); }};
    }
    static void evaluate(auto& a) {
        auto l = a.f();
        auto t = a.f();
        a.out(brume::planck(l, t));
    }
};

/// Temperatures for the colour kernels: kelvin_extremes, 0, negative, tiny, huge, FLT_MAX.
inline std::vector<float> colour_kelvin_extremes() {
    std::vector<float> e = kernel::domains::kelvin_extremes();
    e.insert(e.end(), {0.0f, -1.0f, 1e-3f, 100.0f, 1e5f, 1e20f, kernel::domains::flt_max});
    return e;
}

// 95 exp/one_minus_exp band weights (3 + 2x ulp each, x up to ~20 for the bands that matter)
// summed and divided by the Y sum.
struct blackbody_xyz {
    static constexpr const char* name = "blackbody_xyz";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        return {
            .params = {kernel::real("kelvin", kernel::log_uniform(1, 1e7),
                                    colour_kelvin_extremes())},
            .tolerance = {kernel::flush_floor, "95 weighted bands / Y: median 120 ulp, p90 280"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
                .stable_form = "band weights relative to 830 nm (no 0/0 at 1 K)",
                .reference = "95-band sum with expm1l, weights relative to 830 nm",
                .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
                .ref = [](const record& r) { return three(ref_xyz(colour_temperature(r))); }};
    }
    static void evaluate(auto& a) { a.out(brume::blackbody_xyz(a.f())); }
};

// blackbody_xyz, then the 3x3 matrix, which cancels, and the desaturation toward white.
struct blackbody_rgb {
    static constexpr const char* name = "blackbody_rgb";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        return {.params = {kernel::real("kelvin", kernel::log_uniform(1, 1e7),
                                        colour_kelvin_extremes())},
                .tolerance = {kernel::flush_floor,
                              "xyz + cancelling 3x3 matrix + desaturation: median 1.9e3 ulp"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
                .stable_form = "XYZ → sRGB matrix, desaturation toward white",
                .reference = "matrix and desaturation of the XYZ reference",
                .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
                .ref = [](const record& r) { return three(ref_rgb(colour_temperature(r))); }};
    }
    static void evaluate(auto& a) { a.out(brume::blackbody_rgb(a.f())); }
};

struct blackbody_luminance {
    static constexpr const char* name = "blackbody_luminance";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        return {
            .params = {kernel::real("kelvin", kernel::log_uniform(1, 1e7),
                                    {0.0f, 1.0f, 170.0f, 200.0f, 300.0f, 6504.0f, 1e7f})},
            .tolerance = {kernel::flush_floor, "95 planck terms summed: median 100 ulp, p90 420"}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "T ∈ [1, 1e7] K (400 log-spaced, 1e4 random)",
                .stable_form = "95-band sum of the stable planck",
                .reference = "Σ B·ȳ·5 nm, B with expm1l",
                .extra = in_both([]<class F>() { return samples_temperature<F>(); }),
                .ref = [](const record& r) {
                    return one(r[0] > 0 ? ref_luminance(std::min(ld(r[0]), 1e20L)) : 0);
                }};
    }
    static void evaluate(auto& a) { a.out(brume::blackbody_luminance(a.f())); }
};

struct density_to_temperature {
    static constexpr const char* name = "density_to_temperature";
    static constexpr bool boundary = true;
    static kernel::description describe() {
        using namespace kernel;
        return {
            .params = {real("density", uniform(-0.5, 2), {0.0f, 1.0f, -0.5f, 2.0f}),
                       real("density_lo", uniform(0, 0.5), {0.0f}),
                       real("density_hi", uniform(0.5, 1.5), {1.0f}),
                       real("kelvin_lo", log_uniform(100, 3000), {300.0f}),
                       real("kelvin_hi", log_uniform(1000, 1e5), {2000.0f, 1e7f})},
            .tolerance = {flush_floor, "subtraction, 2.5-ulp division, clamp, mix: median 6 ulp"},
            // A step (density_hi == density_lo) below, at and above it; a reversed map.
            .cases = {{0.4f, 0.5f, 0.5f, 300.0f, 2000.0f},
                      {0.5f, 0.5f, 0.5f, 300.0f, 2000.0f},
                      {0.6f, 0.5f, 0.5f, 300.0f, 2000.0f},
                      {0.25f, 1.0f, 0.0f, 300.0f, 2000.0f}}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "ranges 1e-3 … 1e3 (⅕ reversed, 1% empty), ρ ± ½ range outside",
                .stable_form = "clamped remap, divisor replaced by 1 where the range is empty",
                .reference = "the same remap",
                .extra = in_both([]<class F>() { return samples_density_to_temperature<F>(); }),
                .ref = [](const record& r) {
                    const ld rho = ld(r[0]), lo = ld(r[1]), span = ld(r[2]) - lo;
                    const ld u = span != 0 ? std::clamp((rho - lo) / span, ld(0), ld(1))
                                           : (rho < lo ? 0 : 1);
                    return one(ld(r[3]) + (ld(r[4]) - ld(r[3])) * u);
                }};
    }
    static void evaluate(auto& a) {
        auto rho = a.f();
        auto lo = a.f();
        auto hi = a.f();
        auto tl = a.f();
        auto th = a.f();
        a.out(brume::density_to_temperature(rho, lo, hi, tl, th));
    }
};

// (x − lo)/span (2.5 ulp) times (entries − 1); a·(1 − f) + b·f of exact entries. The bound
// cannot see that (1 − f) + f = 1, so constant components get ~2·(error of f): the price of
// an interval bound, not of the rules.
struct lut_lookup {
    static constexpr const char* name = "lut_lookup";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {real("kelvin", uniform(0, 12000), {0.0f, 1e7f}),
                           real("kelvin_lo", uniform(500, 2000), {1000.0f}),
                           real("kelvin_hi", uniform(2000, 1e4), {9000.0f}),
                           integer("entries", 0, 64, {0, 1, 2, 3, 256})},
                .tolerance = {flush_floor,
                              "division, floor, lerp: median 200 ulp (interval bound of (1-f)+f)"},
                // The end nodes exactly, an empty span (a step at kelvin_lo), one entry.
                .cases = {{1000.0f, 1000.0f, 9000.0f, 17.0f},
                          {9000.0f, 1000.0f, 9000.0f, 17.0f},
                          {5000.0f, 1000.0f, 9000.0f, 17.0f},
                          {999.0f, 1000.0f, 1000.0f, 8.0f},
                          {1000.0f, 1000.0f, 1000.0f, 8.0f},
                          {5000.0f, 1000.0f, 9000.0f, 1.0f}}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "64 entries on [1000, 12000] K; T at the nodes, 0, 1e9, [500, 13000]",
                .stable_form = "clamped node position, NaN-safe saturate",
                .reference = "linear interpolation of the same entries",
                .extra = in_both([]<class F>() { return samples_lut_lookup<F>(); }),
                .ref = [](const record& r) {
                    // The kernel's documented map: clamped to the end entries, a step where the span
                    // is empty, entry 0 for a single entry (and for entries ≤ 0).
                    const ld t = ld(r[0]), lo = ld(r[1]), span = ld(r[2]) - lo;
                    const long last = std::max(long(r[3]) - 1, 0L);
                    const ld u =
                        span > 0 ? std::clamp((t - lo) / span, ld(0), ld(1)) : (t >= lo ? 1 : 0);
                    const ld pos = u * ld(last);
                    const long i0 = std::clamp(long(std::floor(pos)), 0L, std::max(last - 1, 0L));
                    const long i1 = std::min(i0 + 1, last);
                    const ld f = pos - ld(i0);
                    const auto entry = [](int k) {
                        return brume::ext::lut_entry::reference<ld>(k);
                    };
                    return three(entry(int(i0)) * (1 - f) + entry(int(i1)) * f);
                }};
    }
    static void evaluate(auto& a) {
        auto t = a.f();
        auto lo = a.f();
        auto hi = a.f();
        auto n = a.i();
        a.out(brume::lut_lookup(t, lo, hi, n, a.external(ext::lut_entry{})));
    }
};

}  // namespace describe

using emission_kernels = kernel::list<describe::planck, describe::blackbody_xyz,
                                      describe::blackbody_rgb, describe::blackbody_luminance,
                                      describe::density_to_temperature, describe::lut_lookup>;

}  // namespace brume
