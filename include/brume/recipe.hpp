// brume/recipe.hpp - the common shader recipe for a volume march, as a baseline to measure
// brume::march against (`brume report`, docs/report.md).
//
// This is the march most tutorials and hand-written fragment shaders use, kept here as a
// kernel so that every comparison runs the same code natively and on both GPU paths:
//   for each of N steps, sample at t_i = t_min + (i + offset)·dt:
//     ρ = density(x);  if ρ < cut-off: skip the sample
//     T_step = exp(−σt·ρ·dt)
//     L += T·(1 − T_step)·S          (S: the source per unit extinction, e.g. tint × shadow)
//     T *= T_step;  stop once T < exit threshold
// with the in-scattered light's shadow taken from ONE density sample at a fixed distance d
// toward the light, exp(−σt·ρ(x + d·l)·d) (one_sample_shadow), or, in the fair variant, marched
// to the medium's far side (brume::shadow_transmittance).
// What it gives up against brume::march, on purpose: transmittance is a running product of
// per-step exponentials (rounding compounds with N), 1 − T_step is formed by subtraction
// (cancels for thin steps where brume uses one_minus_exp), the sums are plain, and the cut-off
// drops thin medium. The one-sample shadow ignores all medium beyond d and before it, so its
// error does not fall with any step count: it is the recipe's floor.
#pragma once

#include <tuple>

#include "geometry.hpp"
#include "kernel.hpp"
#include "march.hpp"
#include "math.hpp"

namespace brume {

/// The recipe's shadow: exp(−σt(x + d·l)·d), one sample of sigma_t(vec3<F>) -> F at distance d
/// toward the light. d ≥ 0; σt ≥ 0 (+inf gives 0).
template <class F, class SigmaT>
F one_sample_shadow(const vec3<F>& position, const vec3<F>& to_light, F distance,
                    SigmaT&& sigma_t) {
    return exp(-(sigma_t(position + to_light * distance) * distance));
}

/// The recipe's march of r over [t_min, t_max] (see the file comment), as written in the
/// common shader: density(vec3<F>) -> F the density factor, extinction σt = sigma_t_per_density·ρ,
/// source(vec3<F> position, F rho) -> vec3<F> the light a step adds per unit of
/// T·(1 − T_step) (for the recipe's single-scattering medium ωs·S_sun·shadow + ωa·Le). Samples
/// with ρ < density_cutoff are skipped (no source, no extinction). Settings as brume::march
/// (steps < 1 marches 1, offset and exit threshold clamped the same way); a skipped or empty
/// interval returns no light, T = 1.
template <class F, class Density, class Source>
march_result<F> recipe_march(const ray<F>& r, F t_min, F t_max, const march_settings<F>& settings,
                             F sigma_t_per_density, F density_cutoff, Density&& density,
                             Source&& source) {
    int_t<F> steps = max(settings.steps, int_t<F>(1));
    F span = t_max - t_min;
    F dt = select(span > F(0), span, F(0)) / F(steps);
    F offset = detail::clamp_offset(settings.offset);
    F exit_transmittance = detail::clamp_exit(settings.exit_transmittance);
    auto state = std::make_tuple(vec3<F>(F(0)), F(1));  // colour, transmit
    state = bounded_loop<F>(steps, state, [&](int_t<F> i, auto& s) {
        auto& [colour, transmit] = s;
        F t = t_min + (F(i) + offset) * dt;
        vec3<F> position = r.origin + r.direction * t;
        F rho = density(position);
        auto stepped =
            if_stmt<F>(rho >= density_cutoff, std::make_tuple(colour, transmit), [&](auto& c) {
                auto& [c_colour, c_transmit] = c;
                F step_transmit = exp(-(sigma_t_per_density * rho * dt));
                c_colour = c_colour + source(position, rho) * (c_transmit * (F(1) - step_transmit));
                c_transmit = c_transmit * step_transmit;
            });
        colour = std::get<0>(stepped);
        transmit = std::get<1>(stepped);
        return transmit >= exit_transmittance;
    });
    return {std::get<0>(state), std::get<1>(state)};
}

}  // namespace brume
