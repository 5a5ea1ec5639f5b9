// brume/march.hpp - front-to-back ray marching with energy-conserving in-step integration.
//
// Physics: along a view ray the radiance reaching the eye is
//   L = ∫ T(t)·[σs(t)·S(t) + σa(t)·Le(t)] dt,   T(t) = exp(−∫₀ᵗ σt ds),
// with S the in-scattered radiance per unit σs (phase function × incident radiance, for a
// directional light p(θ)·E·T_light) and Le the emitted radiance. Units: t in scene units,
// σ in 1/scene unit, S and Le in the scene's radiance unit, so L is in that unit too.
//
// Discretisation: N equal steps of length dt over [t_min, t_max]; within a step the medium is
// sampled once at t_i = t_min + (i + offset)·dt and held constant, and the step's integral is
// taken exactly under that assumption (Hillaire 2015):
//   L += T·(σs·S + σa·Le)·(1 − exp(−σt·dt))/σt,   τ += σt·dt,   T = exp(−τ).
// It is evaluated as T·(1 − exp(−σt·dt))·(ωs·S + ωa·Le) with albedo weights ωs = σs/σt,
// ωa = σa/σt: no step can add more light than the layer can emit (the naive L += T·σs·S·dt
// overshoots when σt·dt is large), the factor is exact as σt → 0, σs·S is never formed and no
// weight divides by σa + σs, so huge coefficients cannot overflow into inf or NaN (an
// overflowing σa + σs only makes its step opaque, as it nearly is). Transmittance is the exponential of
// the summed optical depth τ, not a product of per-step exponentials; τ and L are compensated
// sums, so the result does not drift with the step count.
#pragma once

#include <tuple>

#include "geometry.hpp"
#include "kernel.hpp"
#include "math.hpp"
#include "medium.hpp"
#include "phase.hpp"
#include "transmittance.hpp"

namespace brume {

/// How a march samples its interval. Values outside the domains below are not errors inside
/// a kernel (a shader cannot report one): each has the defined meaning stated, and the CLI and
/// scene layers reject them before they get here.
/// GLSL: struct brume_march_settings
template <class F>
struct march_settings {
    int_t<F> steps;        ///< number of primary steps N ≥ 1; N < 1 is marched as 1 step
    F offset;              ///< sample position within a step, in [0, 1]; 0.5 = midpoint, jitter
                           ///< otherwise; outside [0, 1] clamped to it, NaN taken as 0.5
    F exit_transmittance;  ///< stop once transmittance falls below this, in [0, 1] (0.01
                           ///< typical; 0 never stops); above 1 taken as 1, below 0 or NaN as 0
};
BRUME_STRUCT(march_settings, steps, offset, exit_transmittance)

/// Result of a march: premultiplied colour (radiance toward the eye) and the transmittance of
/// the whole marched interval; composite as `radiance + transmittance·background`,
/// alpha = 1 − transmittance.
/// GLSL: struct brume_march_result
template <class F>
struct march_result {
    vec3<F> radiance;
    F transmittance;
};
BRUME_STRUCT(march_result, radiance, transmittance)

namespace detail {

/// Adds x to the running sum kept as an unevaluated pair sum + err with sum = fl(sum + err)
/// (a double-word number): Knuth's TwoSum gives the exact rounding error of sum + x, which is
/// added to err and folded back by Dekker's FastTwoSum. The pair then carries the total with
/// O(ε²) relative error per term, so n terms lose about n·ε² + ε instead of n·ε/2 when they
/// all round one way (a plain float sum of 1e6 equal steps is 2–7 % off; a Kahan-style err that
/// only accumulates is still 1e-5 off, its own sum drifting). `sum` alone is the sum rounded to
/// T. Adding x = 0 leaves the pair unchanged, so skipping a zero term gives the same bits as
/// adding it. Needs |sum + x| ≥ the pending error (true for sums of non-negative terms). No
/// product can contract into an FMA, and the code generator's folding is exact, so the traced
/// and native sums are the same operations.
/// A type that bounds the error of each operation separately (conformance::bounded) cannot
/// follow the pair's cancellation and supplies the pair's rule instead, found by
/// argument-dependent lookup as compensated_add_rule(sum, err, x).
template <class T>
void compensated_add(T& sum, T& err, const T& x) {
    if constexpr (requires { compensated_add_rule(sum, err, x); }) {
        compensated_add_rule(sum, err, x);
        return;
    }
    T total = sum + x;
    T x_part = total - sum;
    T e = ((sum - (total - x_part)) + (x - x_part)) + err;
    sum = total + e;
    err = e - (sum - total);
}

/// A step's optical depth, capped at 2^16: e^(−65536) is 0 in float, double and long double,
/// so the cap changes no transmittance, and it keeps the running sum finite (≤ 2^47 for any
/// int step count) when a coefficient is infinite, where TwoSum would form ∞ − ∞.
template <class F>
F step_optical_depth(F sigma_t, F distance) {
    return min(optical_depth(sigma_t, distance), F(65536));
}

/// coefficient × density, exactly 0 where the density is 0 (an infinite coefficient in empty
/// space stays empty instead of forming 0·∞ = NaN).
template <class F>
F per_density(F density, F coefficient) {
    return select(density == F(0), F(0), density * coefficient);
}

/// The source of a homogeneous step per unit extinction, (σs·S + σa·Le)/σt = ωs·S + ωa·Le,
/// as albedo weights of the larger coefficient ω = 1/(1 + q) and the smaller q/(1 + q),
/// q = min/max ∈ [0, 1]: never forms σs·S or σa + σs, so it is finite for any finite S, Le and
/// coefficients up to +inf (σs = 1e30 no longer overflows). Equal coefficients (also both 0 or
/// both +inf) give q = 1, weights ½.
template <class F>
vec3<F> source_per_extinction(F sigma_a, F sigma_s, const vec3<F>& in_scattered,
                              const vec3<F>& emitted) {
    bool_t<F> scattering_larger = sigma_s >= sigma_a;
    F larger = select(scattering_larger, sigma_s, sigma_a);
    F smaller = select(scattering_larger, sigma_a, sigma_s);
    F q = select(smaller == larger, F(1), smaller / select(larger > F(0), larger, F(1)));
    F w_larger = F(1) / (F(1) + q);
    F w_smaller = q * w_larger;
    F w_s = select(scattering_larger, w_larger, w_smaller);
    F w_a = select(scattering_larger, w_smaller, w_larger);
    return in_scattered * w_s + emitted * w_a;
}

/// Clamps the march settings into their domains (see march_settings).
template <class F>
F clamp_offset(F o) {
    return select(o >= F(0), select(o <= F(1), o, F(1)), select(o < F(0), F(0), F(0.5)));
}
template <class F>
F clamp_exit(F e) {
    return select(e > F(0), min(e, F(1)), F(0));
}

}  // namespace detail

/// Marches r from t_min to t_max (r.direction unit length, so t is distance).
///   medium(vec3<F> position) -> medium_sample<F>   coefficients and emitted radiance there
///   in_scattering(vec3<F> position) -> vec3<F>     S: radiance scattered toward the eye per unit σs
/// Per step i, with x = σt·dt:  L += T·(1 − e^(−x))·(ωs·S + ωa·Le),  τ += x,  T = e^(−τ),
/// the same in-step integral as T·(σs·S + σa·Le)·(1 − e^(−σt·dt))/σt, weighted by albedos so that
/// no product σs·S can overflow. L and τ are compensated sums (detail::compensated_add).
/// Domain and edges: σa, σs ≥ 0 including +inf, S and Le finite, t_min, t_max finite. An empty
/// interval (t_max ≤ t_min) returns no light, T = 1. An infinite (or σa + σs overflowing)
/// coefficient makes its sample opaque: it adds T·(ωs·S + ωa·Le) and leaves T = 0. steps < 1
/// marches 1 step; offset and exit threshold as march_settings states.
/// Early exit: an empty interval stops after one step (of length 0); after a step leaves the
/// transmittance below settings.exit_transmittance the loop stops; what it skips is at most
/// that transmittance times the largest remaining source radiance (σs·S + σa·Le)/σt.
/// Float error: 8.6e-6 relative (march_density_box 4.2e-6) against the long-double
/// instantiation, dominated by exp of rounded exponents (docs/numerics.md); the
/// compensated sums keep it there at any step count: 5.2e-8 (L) and 1.6e-7 (T) at 1e5 and at
/// 1e6 steps through a smooth field, where plain running sums gave 3.0e-6 and 7.7e-6 at 1e5
/// steps and up to 4.6 % (T) at 1e6 equal steps (tests/test_stability.cpp, test_march.cpp).
/// GLSL: brume_march
template <class F, class Medium, class InScattering>
march_result<F> march(const ray<F>& r, F t_min, F t_max, const march_settings<F>& settings,
                      Medium&& medium, InScattering&& in_scattering) {
    int_t<F> steps = max(settings.steps, int_t<F>(1));
    F span = t_max - t_min;
    bool_t<F> nonempty = span > F(0);
    F dt = select(nonempty, span, F(0)) / F(steps);
    F offset = detail::clamp_offset(settings.offset);
    F exit_transmittance = detail::clamp_exit(settings.exit_transmittance);
    // radiance and its error, optical depth τ and its error, transmittance e^(−τ) before the step
    auto state = std::make_tuple(vec3<F>(F(0)), vec3<F>(F(0)), F(0), F(0), F(1));
    state = bounded_loop<F>(steps, state, [&](int_t<F> i, auto& s) {
        auto& [radiance, radiance_err, tau, tau_err, transmittance] = s;
        F t = t_min + (F(i) + offset) * dt;
        vec3<F> position = r.origin + r.direction * t;
        medium_sample<F> m = medium(position);
        F sigma_t = extinction(m.sigma_a, m.sigma_s);
        F x = detail::step_optical_depth(sigma_t, dt);
        // A sample with exactly zero extinction adds exactly 0 (an unchanged compensated sum):
        // skip its in-scattering (the shadow ray) and emission. A real branch natively and in
        // the shaders; no cut-off, so no light is lost.
        auto lit =
            if_stmt<F>(sigma_t != F(0), std::make_tuple(radiance, radiance_err), [&](auto& l) {
                auto& [l_sum, l_err] = l;
                vec3<F> source = detail::source_per_extinction(m.sigma_a, m.sigma_s,
                                                               in_scattering(position), m.emission);
                detail::compensated_add(l_sum, l_err, source * (transmittance * one_minus_exp(x)));
            });
        radiance = std::get<0>(lit);
        radiance_err = std::get<1>(lit);
        detail::compensated_add(tau, tau_err, x);
        transmittance = transmittance_from_optical_depth(tau);
        // An empty interval (a ray that misses the volume) stops after its first step, which
        // adds nothing (dt = 0): its remaining samples would add nothing either.
        return nonempty && transmittance >= exit_transmittance;
    });
    return {std::get<0>(state), std::get<4>(state)};
}

/// Transmittance from `position` toward a directional light over `distance` (typically to the
/// volume's exit), by the midpoint rule with `steps` samples of sigma_t(vec3<F>) -> F:
///   T = exp(−Σ_j σt(position + to_light·(j + ½)·ds)·ds),   ds = distance/steps,
/// the sum compensated as in march. Exact for a homogeneous medium.
/// Domain: to_light unit length, distance ≥ 0 (negative or NaN counts as 0: T = 1), σt ≥ 0
/// including +inf (T = 0), steps ≥ 1 (fewer count as 1: one midpoint sample, never an
/// unshadowed 1).
/// Float error: 5.5e-6 relative measured (1 … 64 steps), from exp of the rounded summed depth
/// (docs/numerics.md); 3.0e-8 at 1e6 equal steps, where a plain sum gave 2.3 %.
/// GLSL: brume_shadow_transmittance
template <class F, class SigmaT>
F shadow_transmittance(const vec3<F>& position, const vec3<F>& to_light, F distance, int_t<F> steps,
                       SigmaT&& sigma_t) {
    int_t<F> n = max(steps, int_t<F>(1));
    F ds = select(distance > F(0), distance, F(0)) / F(n);
    auto state = std::make_tuple(F(0), F(0));  // τ and its error
    state = bounded_loop<F>(n, state, [&](int_t<F> j, auto& s) {
        auto& [tau, tau_err] = s;
        vec3<F> sample = position + to_light * ((F(j) + F(0.5)) * ds);
        detail::compensated_add(tau, tau_err, detail::step_optical_depth(sigma_t(sample), ds));
        return bool_t<F>(true);
    });
    return transmittance_from_optical_depth(std::get<0>(state));
}

/// shadow_transmittance with graded steps: step j has length ℓ·q^j, growing geometrically from
/// the sample toward the light so that the last is `growth` times the first (q = growth^(1/(n−1))),
/// and the medium is sampled at each step's midpoint:
///   T = exp(−Σ_j σt(position + to_light·(s_j + ½·ℓ_j))·ℓ_j),   ℓ_j = ℓ·q^j,   s_j = Σ_{i<j} ℓ_i,
///   ℓ = distance·omeox(λ)/(n·growth·omeox(n·λ)),   λ = ln(q),   omeox(x) = (1 − e^(−x))/x,
/// which makes Σ ℓ_j = distance with no cancellation as q → 1 (ℓ → distance/n).
/// Why: the light a sample scatters depends most on the medium next to it (where a shadow ray
/// first enters dense medium, the error of τ matters while T is still large); fine steps there
/// and coarse ones far away cut the relative RMSE of the example scenes' images at 8 shadow
/// steps and growth 3 by 1.6× (noise) and 2.5× (smoke) against uniform steps, for an exp
/// and a compensated sum of the position per step; where shadow rays are
/// short (the cloud, its rays cut to its content) uniform steps are 1.16× better
/// (docs/report.md).
/// Domain: as shadow_transmittance; growth ≥ 1, clamped to [1, 2^20] (NaN counts as 1: uniform
/// steps); one step ignores growth. growth = 1 is the uniform midpoint rule.
/// Float error: 6.3e-6 relative measured (1 … 64 steps, growth 1 … 8), from exp of the
/// rounded summed depth, as the uniform rule (docs/numerics.md); the same at 65 536 steps
/// (tests/test_march.cpp), where step lengths by recurrence were 1.7e-2 off.
/// GLSL: brume_shadow_transmittance_graded
template <class F, class SigmaT>
F shadow_transmittance_graded(const vec3<F>& position, const vec3<F>& to_light, F distance,
                              int_t<F> steps, F growth, SigmaT&& sigma_t) {
    using I = int_t<F>;
    I n = max(steps, I(1));
    F d = select(distance > F(0), distance, F(0));
    F ratio = select(growth > F(1), min(growth, F(1048576)), F(1));
    F lambda = select(n > I(1), log(ratio) / F(max(n - I(1), I(1))), F(0));
    F first =
        d * one_minus_exp_over_x(lambda) / (F(n) * ratio * one_minus_exp_over_x(F(n) * lambda));
    // τ and its error, s_j and its error
    auto state = std::make_tuple(F(0), F(0), F(0), F(0));
    state = bounded_loop<F>(n, state, [&](I j, auto& s) {
        auto& [tau, tau_err, start, start_err] = s;
        // ℓ_j = ℓ·e^(jλ), each from its own exp: a few ulp at any step count (the recurrence
        // ℓ_j = ℓ_(j−1)·q drifted by about j ulp, so that at 16 384 steps the lengths overshot
        // the distance and the clamped remainder left T 4.2e-3 off). The last step is what
        // remains of the distance, so the lengths sum to it; s_j is a compensated sum, so the
        // positions do not drift (plain sums left a float error 44× the uniform rule's).
        F length = select(n > I(1), first * exp(F(j) * lambda), d);
        F step = select(j == n - I(1), max(d - start, F(0)), length);
        vec3<F> sample = position + to_light * (start + F(0.5) * step);
        detail::compensated_add(tau, tau_err, detail::step_optical_depth(sigma_t(sample), step));
        detail::compensated_add(start, start_err, step);
        return bool_t<F>(true);
    });
    return transmittance_from_optical_depth(std::get<0>(state));
}

/// A directional light (the sun): unit direction toward the light and the irradiance it
/// delivers to a surface facing it [radiance unit × sr].
/// GLSL: struct brume_directional_light
template <class F>
struct directional_light {
    vec3<F> to_light;
    vec3<F> irradiance;
};
BRUME_STRUCT(directional_light, to_light, irradiance)

/// A homogeneous-coefficient medium whose density is a field: σa = density·sigma_a,
/// σs = density·sigma_s at every point (coefficients per unit density).
/// GLSL: struct brume_density_medium
template <class F>
struct density_medium {
    F sigma_a;
    F sigma_s;
    F hg_g;  ///< Henyey–Greenstein asymmetry of the scattering
    int_t<F> shadow_steps;
};
BRUME_STRUCT(density_medium, sigma_a, sigma_s, hg_g, shadow_steps)

/// The common case in one call: a density field `density(vec3<F>) -> F` inside the box
/// [box_min, box_max], lit by a directional light with HG phase and shadow rays marched to the
/// box exit. Returns radiance toward the eye and transmittance (1 where the ray misses).
/// GLSL: brume_march_density_box
template <class F, class Density>
march_result<F> march_density_box(const ray<F>& view, const vec3<F>& box_min,
                                  const vec3<F>& box_max, const march_settings<F>& settings,
                                  const density_medium<F>& medium,
                                  const directional_light<F>& light, Density&& density) {
    box_interval<F> span = intersect_box(view, box_min, box_max);
    // A miss marches the empty interval [0, 0], never sampling at a ±float_max sentinel.
    F t_min = select(span.hit, max(span.t_enter, F(0)), F(0));
    F t_max = select(span.hit, span.t_exit, F(0));
    F phase = hg_phase(dot(light.to_light, view.direction), medium.hg_g);
    F sigma_t_per_density = extinction(medium.sigma_a, medium.sigma_s);
    auto sample_medium = [&](const vec3<F>& p) {
        F rho = density(p);
        return medium_sample<F>{detail::per_density(rho, medium.sigma_a),
                                detail::per_density(rho, medium.sigma_s), vec3<F>(F(0))};
    };
    auto sun = [&](const vec3<F>& p) {
        F to_exit = max(intersect_box(ray<F>{p, light.to_light}, box_min, box_max).t_exit, F(0));
        F shadow = shadow_transmittance(
            p, light.to_light, to_exit, medium.shadow_steps,
            [&](const vec3<F>& q) { return detail::per_density(density(q), sigma_t_per_density); });
        return light.irradiance * (phase * shadow);
    };
    return march(view, t_min, t_max, settings, sample_medium, sun);
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

// ---- Numerics: the samples and references of docs/numerics.md -------------------------------

// Extra samples and independent long-double references of this header's kernels, named by
// their descriptions' numerics() (brume/kernel_numerics.hpp).
namespace kernel::numerics {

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

}  // namespace kernel::numerics

namespace describe {

/// The shadow ray's inputs, shared by both shadow kernels: position, to_light, distance, steps.
inline std::vector<kernel::param> shadow_ray_params() {
    using namespace kernel;
    return {vector3("position", components(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)),
                    {{0.0f, 0.0f, 0.0f}}),
            vector3("to_light", unit_vector(), {{0.0f, 0.0f, 1.0f}, {0.0f, -0.0f, -1.0f}}),
            real("distance", uniform(0, 10), {0.0f, 1e-6f, 100.0f}),
            integer("steps", 0, 300, {0, 1, 2, 300})};
}

// Every step's operations, accumulated over `steps` (up to 300 in the batch): two exps of the
// summed depth (3 + 2τ ulp), one_minus_exp_over_x, the sums.
struct shadow_transmittance {
    static constexpr const char* name = "shadow_transmittance";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = shadow_ray_params(),
                .tolerance = {flush_floor,
                              "steps x sigma_t(q) summed, then exp: median 54 ulp, max 530"},
                .cost = 2};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain = "σt = 20/(1 + \\|p\\|²); p ∈ [−1, 1]³, distance [0, 3.5], 1 … 64 steps",
                .stable_form = "exp of the compensated sum of optical depths",
                .extra = in_both([]<class F>() { return samples_shadow_rays<F>(false); }),
                .hi = 1,
                .sweeps = {{"steps", {1, 2, 4, 8, 16, 32}, 4096, true}}};
    }
    static void evaluate(auto& a) {
        auto p = a.v3();
        auto l = a.v3();
        auto d = a.f();
        auto n = a.i();
        a.out(brume::shadow_transmittance(p, l, d, n, a.external(ext::sigma_t{})));
    }
};

// As shadow_transmittance, with the growth ratio of the steps, and the first step's log, exp
// and two one_minus_exp_over_x propagated into every step's position and length. Measured on
// the same batch as shadow_transmittance's (512 records, judged normal-float outputs, the
// bound in ulps of the reference): median 551 ulp, max 8.4e3, against 257 and 2.8e3 for it.
struct shadow_transmittance_graded {
    static constexpr const char* name = "shadow_transmittance_graded";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        std::vector<param> params = shadow_ray_params();
        params.push_back(
            real("growth", either(0.2, constant(1.0f), uniform(1, 8)), {1.0f, 4.0f, 1e6f}));
        return {.params = std::move(params),
                .tolerance = {flush_floor,
                              "steps x sigma_t(q) summed over graded steps, then exp: median 551 "
                              "ulp, max 8.4e3"},
                .cost = 2};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.domain =
                    "σt = 20/(1 + \\|p\\|²); p ∈ [−1, 1]³, distance [0, 3.5], 1 … 64 steps, growth "
                    "1 … 8",
                .stable_form =
                    "first step from omeox ratios (no q − 1 cancellation), step j its own exp "
                    "(no drift), the last the remainder; compensated positions and optical depth",
                .extra = in_both([]<class F>() { return samples_shadow_rays<F>(true); }),
                .hi = 1,
                .sweeps = {{"steps", {1, 2, 4, 8, 16, 32}, 4096, true}}};
    }
    static void evaluate(auto& a) {
        auto p = a.v3();
        auto l = a.v3();
        auto d = a.f();
        auto n = a.i();
        auto growth = a.f();
        a.out(brume::shadow_transmittance_graded(p, l, d, n, growth, a.external(ext::sigma_t{})));
    }
};

struct march {
    static constexpr const char* name = "march";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using domains::below_one;
        return {
            .params = {structure<ray>("view",
                                      {vector3("origin", components(uniform(-3, 3), uniform(-3, 3),
                                                                    uniform(-3, 3))),
                                       vector3("direction", unit_vector(),
                                               {{0.0f, 0.0f, 1.0f}, {-0.0f, 0.0f, -1.0f}})}),
                       real("t_min", uniform(-1, 1), {0.0f}),
                       real("t_max", uniform(0, 8), {0.0f, 1e-6f, 20.0f}),
                       structure<march_settings>(
                           "settings",
                           {integer("steps", 1, 300, {0, 1, 300}),
                            real("offset", uniform(0, 1), {0.0f, 0.5f, below_one}),
                            real("exit_transmittance", either(0.5, constant(0.0f), uniform(0, 0.3)),
                                 {0.0f, 0.01f, 0.5f})})},
            .tolerance = {flush_floor,
                          "steps x (exp, one_minus_exp_over_x, sums): median 160 ulp, max 2.5e3"},
            // Through the medium's centre, long and dense enough to reach the early exit.
            .cases = {{0, 0, -3, 0, 0, 1, 0, 6, 300, 0.5f, 0.0f},
                      {0, 0, -3, 0, 0, 1, 0, 6, 300, 0.5f, 0.01f},
                      {0.2f, -0.1f, -3, 0, 0, 1, 0, 6, 1, 0.5f, 0.0f}},
            .cost = 2};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form =
                    "energy-conserving step T·(1 − e^(−σt·dt))·(ωs·S + ωa·Le), "
                    "compensated L and τ",
                .relative_to = "largest component; \\|ref\\| for T",
                .groups = {3, 1}};
    }
    /// The medium is the external functions medium_coefficients (x = sigma_a, y = sigma_s) and
    /// medium_emission.
    static void evaluate(auto& a) {
        using F = kernel::scalar_of<decltype(a)>;
        auto view = kernel::read<ray>(a);
        auto t0 = a.f();
        auto t1 = a.f();
        auto settings = kernel::read<march_settings>(a);
        auto coefficients = a.external(ext::medium_coefficients{});
        auto emission = a.external(ext::medium_emission{});
        auto medium = [&](const vec3<F>& p) {
            vec2<F> c = coefficients(p);
            return medium_sample<F>{c.x, c.y, emission(p)};
        };
        a.out(brume::march(view, t0, t1, settings, medium, a.external(ext::in_scattering{})));
    }
};

struct march_density_box {
    static constexpr const char* name = "march_density_box";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using namespace kernel::domains;
        kernel::description d{
            .params = {structure<ray>("view",
                                      {vector3("origin", components(uniform(-4, 4), uniform(-4, 4),
                                                                    uniform(-4, 4))),
                                       vector3("direction", unit_vector(),
                                               {{0.0f, 0.0f, 1.0f}, {0.0f, -0.0f, -1.0f}})}),
                       vector3("box_min", components(box_low(), box_low(), box_low())),
                       vector3("box_max", components(box_high(), box_high(), box_high())),
                       structure<march_settings>(
                           "settings",
                           {integer("steps", 1, 200, {0, 1, 200}),
                            real("offset", uniform(0, 1), {0.0f, 0.5f}),
                            real("exit_transmittance", either(0.5, constant(0.0f), uniform(0, 0.3)),
                                 {0.0f, 0.01f})}),
                       structure<density_medium>(
                           "medium", {real("sigma_a", log_uniform(0.01, 10), {0.0f}),
                                      real("sigma_s", log_uniform(0.01, 20), {0.0f}),
                                      real("hg_g", uniform(-0.9, 0.9), {0.9999f, -0.9999f, 0.0f}),
                                      integer("shadow_steps", 0, 16, {0, 1, 32})}),
                       structure<directional_light>(
                           "light", {vector3("to_light", unit_vector(),
                                             {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, -1.0f}}),
                                     vector3("irradiance", components(uniform(0, 3), uniform(0, 3),
                                                                      uniform(0, 3)))})},
            .tolerance = {flush_floor,
                          "march + intersect_box + hg_phase + shadow rays: up to 870 ulp"},
            .constrain = [](std::vector<float>& r) { order_box(r, 6, 9); },
            .cost = 4};
        // Straight through the box centre, toward and against the light, at HG's extremes.
        for (float g : {0.9999f, -0.9999f, 0.3f})
            for (float lz : {1.0f, -1.0f})
                d.cases.push_back({0,    0,    -4,   0,    0, 1, -1, -1, -1, 1, 1, 1, 100,
                                   0.5f, 0.0f, 0.5f, 2.0f, g, 8, 0,  0,  lz, 1, 1, 1});
        return d;
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {
            .domain = "[−1, 1]³, 8 … 256 steps, shadow 1 … 8, σa, σs ∈ [1e-3, 3], \\|g\\| ≤ 0.95",
            .stable_form = "march through intersect_box, hg_phase and shadow rays",
            .relative_to = "largest component; \\|ref\\| for T",
            .extra = in_both([]<class F>() { return samples_march_density_box<F>(); }),
            .groups = {3, 1}};
    }
    /// The density is the external function density.
    static void evaluate(auto& a) {
        auto view = kernel::read<ray>(a);
        auto lo = a.v3();
        auto hi = a.v3();
        auto settings = kernel::read<march_settings>(a);
        auto medium = kernel::read<density_medium>(a);
        auto light = kernel::read<directional_light>(a);
        a.out(brume::march_density_box(view, lo, hi, settings, medium, light,
                                       a.external(ext::density{})));
    }
};

}  // namespace describe

using march_kernels =
    kernel::list<describe::shadow_transmittance, describe::shadow_transmittance_graded,
                 describe::march, describe::march_density_box>;

}  // namespace brume
