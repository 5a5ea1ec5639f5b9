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
// The factor (1 − exp(−σt·dt))/σt = dt·one_minus_exp_over_x(σt·dt) is finite as σt → 0 and
// bounded by 1/σt as σt·dt → ∞, so no step can add more light than the layer can emit: the
// naive L += T·σs·S·dt overshoots when σt·dt is large. Transmittance is the exponential of the
// summed optical depth τ, not a product of per-step exponentials.
#pragma once

#include <tuple>

#include "geometry.hpp"
#include "math.hpp"
#include "medium.hpp"
#include "phase.hpp"
#include "transmittance.hpp"

namespace brume {

/// How a march samples its interval.
template <class F>
struct march_settings {
    int_t<F> steps;           ///< number of primary steps N ≥ 1
    F offset;                 ///< sample position within a step, in [0, 1); 0.5 = midpoint, jitter otherwise
    F exit_transmittance;     ///< stop once transmittance falls below this (0.01 typical; 0 never stops)
};
BRUME_STRUCT(march_settings, steps, offset, exit_transmittance)

/// Result of a march: premultiplied colour (radiance toward the eye) and the transmittance of
/// the whole marched interval; composite as `radiance + transmittance·background`,
/// alpha = 1 − transmittance.
template <class F>
struct march_result {
    vec3<F> radiance;
    F transmittance;
};
BRUME_STRUCT(march_result, radiance, transmittance)

/// Marches r from t_min to t_max (r.direction unit length, so t is distance).
///   medium(vec3<F> position) -> medium_sample<F>   coefficients and emitted radiance there
///   in_scattering(vec3<F> position) -> vec3<F>     S: radiance scattered toward the eye per unit σs
/// Early exit: after a step leaves the transmittance below settings.exit_transmittance the
/// loop stops; what it skips is at most that transmittance times the largest remaining source
/// radiance (σs·S + σa·Le)/σt. An empty interval (t_max ≤ t_min) returns no light, T = 1.
/// Float error: 3.6e-6 relative for march_density_box against its long-double instantiation,
/// dominated by exp of the rounded optical depth (docs/numerics.md); 1e5 steps stay finite.
template <class F, class Medium, class InScattering>
march_result<F> march(const ray<F>& r, F t_min, F t_max, const march_settings<F>& settings,
                      Medium&& medium, InScattering&& in_scattering) {
    F dt = max(t_max - t_min, F(0)) / F(max(settings.steps, int_t<F>(1)));
    auto state = std::make_tuple(vec3<F>(F(0)), F(0));  // radiance, optical depth τ
    state = bounded_loop<F>(settings.steps, state, [&](int_t<F> i, auto& s) {
        auto& [radiance, tau] = s;
        F t = t_min + (F(i) + settings.offset) * dt;
        vec3<F> position = r.origin + r.direction * t;
        medium_sample<F> m = medium(position);
        F sigma_t = extinction(m.sigma_a, m.sigma_s);
        vec3<F> source = in_scattering(position) * m.sigma_s + m.emission * m.sigma_a;
        F weight = transmittance_from_optical_depth(tau) * dt * one_minus_exp_over_x(sigma_t * dt);
        radiance = radiance + source * weight;
        tau = accumulate_optical_depth(tau, sigma_t, dt);
        return transmittance_from_optical_depth(tau) >= settings.exit_transmittance;
    });
    return {std::get<0>(state), transmittance_from_optical_depth(std::get<1>(state))};
}

/// Transmittance from `position` toward a directional light over `distance` (typically to the
/// volume's exit), by the midpoint rule with `steps` samples of sigma_t(vec3<F>) -> F:
///   T = exp(−Σ_j σt(position + to_light·(j + ½)·ds)·ds),   ds = distance/steps.
/// Exact for a homogeneous medium. Domain: to_light unit length, distance ≥ 0, steps ≥ 1.
/// Float error: 8.2e-6 relative measured, from exp of the rounded summed depth (docs/numerics.md).
template <class F, class SigmaT>
F shadow_transmittance(const vec3<F>& position, const vec3<F>& to_light, F distance,
                       int_t<F> steps, SigmaT&& sigma_t) {
    F ds = max(distance, F(0)) / F(max(steps, int_t<F>(1)));
    auto state = std::make_tuple(F(0));
    state = bounded_loop<F>(steps, state, [&](int_t<F> j, auto& s) {
        auto& [tau] = s;
        vec3<F> sample = position + to_light * ((F(j) + F(0.5)) * ds);
        tau = accumulate_optical_depth(tau, sigma_t(sample), ds);
        return bool_t<F>(true);
    });
    return transmittance_from_optical_depth(std::get<0>(state));
}

/// A directional light (the sun): unit direction toward the light and the irradiance it
/// delivers to a surface facing it [radiance unit × sr].
template <class F>
struct directional_light {
    vec3<F> to_light;
    vec3<F> irradiance;
};
BRUME_STRUCT(directional_light, to_light, irradiance)

/// A homogeneous-coefficient medium whose density is a field: σa = density·sigma_a,
/// σs = density·sigma_s at every point (coefficients per unit density).
template <class F>
struct density_medium {
    F sigma_a;
    F sigma_s;
    F hg_g;            ///< Henyey–Greenstein asymmetry of the scattering
    int_t<F> shadow_steps;
};
BRUME_STRUCT(density_medium, sigma_a, sigma_s, hg_g, shadow_steps)

/// The common case in one call: a density field `density(vec3<F>) -> F` inside the box
/// [box_min, box_max], lit by a directional light with HG phase and shadow rays marched to the
/// box exit. Returns radiance toward the eye and transmittance (1 where the ray misses).
template <class F, class Density>
march_result<F> march_density_box(const ray<F>& view, const vec3<F>& box_min, const vec3<F>& box_max,
                                  const march_settings<F>& settings, const density_medium<F>& medium,
                                  const directional_light<F>& light, Density&& density) {
    box_interval<F> span = intersect_box(view, box_min, box_max);
    // A miss marches the empty interval [0, 0], never sampling at a ±float_max sentinel.
    F t_min = select(span.hit, max(span.t_enter, F(0)), F(0));
    F t_max = select(span.hit, span.t_exit, F(0));
    F phase = hg_phase(dot(light.to_light, view.direction), medium.hg_g);
    F sigma_t_per_density = extinction(medium.sigma_a, medium.sigma_s);
    auto sample_medium = [&](const vec3<F>& p) {
        F rho = density(p);
        return medium_sample<F>{rho * medium.sigma_a, rho * medium.sigma_s, vec3<F>(F(0))};
    };
    auto sun = [&](const vec3<F>& p) {
        F to_exit = max(intersect_box(ray<F>{p, light.to_light}, box_min, box_max).t_exit, F(0));
        F shadow = shadow_transmittance(p, light.to_light, to_exit, medium.shadow_steps,
                                        [&](const vec3<F>& q) { return density(q) * sigma_t_per_density; });
        return light.irradiance * (phase * shadow);
    };
    return march(view, t_min, t_max, settings, sample_medium, sun);
}

}  // namespace brume
