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
#include "kernel.hpp"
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

/// Result of a march: premultiplied colour (radiance toward the eye) and the transmittance of
/// the whole marched interval; composite as `radiance + transmittance·background`,
/// alpha = 1 − transmittance.
template <class F>
struct march_result {
    vec3<F> radiance;
    F transmittance;
};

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

/// A homogeneous-coefficient medium whose density is a field: σa = density·sigma_a,
/// σs = density·sigma_s at every point (coefficients per unit density).
template <class F>
struct density_medium {
    F sigma_a;
    F sigma_s;
    F hg_g;            ///< Henyey–Greenstein asymmetry of the scattering
    int_t<F> shadow_steps;
};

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

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------
// Tolerances: the propagated bound over `brume check`'s default batch (seed 1), in ulps of the
// reference where the reference is a normal float: median / max.

namespace describe {

// Every step's operations, accumulated over `steps` (up to 300 in the batch): two exps of the
// summed depth (3 + 2τ ulp), one_minus_exp_over_x, the sums.
struct shadow_transmittance {
    static constexpr const char* name = "shadow_transmittance";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {.params = {vector3("position", components(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)),
                                   {{0.0f, 0.0f, 0.0f}}),
                           vector3("to_light", unit_vector(), {{0.0f, 0.0f, 1.0f}, {0.0f, -0.0f, -1.0f}}),
                           real("distance", uniform(0, 10), {0.0f, 1e-6f, 100.0f}),
                           integer("steps", 0, 300, {0, 1, 2, 300})},
                .tolerance = {flush_floor, "steps x sigma_t(q) summed, then exp: median 54 ulp, max 530"},
                .cost = 2};
    }
    static void evaluate(auto& a) {
        auto p = a.v3();
        auto l = a.v3();
        auto d = a.f();
        auto n = a.i();
        a.out(brume::shadow_transmittance(p, l, d, n, a.external(ext::sigma_t{})));
    }
};

struct march {
    static constexpr const char* name = "march";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using domains::below_one;
        return {.params = {vector3("origin", components(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3))),
                           vector3("direction", unit_vector(), {{0.0f, 0.0f, 1.0f}, {-0.0f, 0.0f, -1.0f}}),
                           real("t_min", uniform(-1, 1), {0.0f}),
                           real("t_max", uniform(0, 8), {0.0f, 1e-6f, 20.0f}),
                           integer("steps", 1, 300, {0, 1, 300}),
                           real("offset", uniform(0, 1), {0.0f, 0.5f, below_one}),
                           real("exit_transmittance", either(0.5, constant(0.0f), uniform(0, 0.3)),
                                {0.0f, 0.01f, 0.5f})},
                .tolerance = {flush_floor,
                              "steps x (exp, one_minus_exp_over_x, sums): median 160 ulp, max 2.5e3"},
                // Through the medium's centre, long and dense enough to reach the early exit.
                .cases = {{0, 0, -3, 0, 0, 1, 0, 6, 300, 0.5f, 0.0f},
                          {0, 0, -3, 0, 0, 1, 0, 6, 300, 0.5f, 0.01f},
                          {0.2f, -0.1f, -3, 0, 0, 1, 0, 6, 1, 0.5f, 0.0f}},
                .cost = 2};
    }
    /// Returns vec4(radiance, transmittance). The medium is the external functions
    /// medium_coefficients (x = sigma_a, y = sigma_s) and medium_emission.
    static void evaluate(auto& a) {
        using F = kernel::scalar_of<decltype(a)>;
        auto o = a.v3();
        auto d = a.v3();
        auto t0 = a.f();
        auto t1 = a.f();
        auto n = a.i();
        auto off = a.f();
        auto ex = a.f();
        auto coefficients = a.external(ext::medium_coefficients{});
        auto emission = a.external(ext::medium_emission{});
        auto medium = [&](const vec3<F>& p) {
            vec2<F> c = coefficients(p);
            return medium_sample<F>{c.x, c.y, emission(p)};
        };
        march_result<F> r = brume::march(ray<F>{o, d}, t0, t1, march_settings<F>{n, off, ex},
                                         medium, a.external(ext::in_scattering{}));
        a.out(vec4<F>(r.radiance.x, r.radiance.y, r.radiance.z, r.transmittance));
    }
};

struct march_density_box {
    static constexpr const char* name = "march_density_box";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using namespace kernel::domains;
        kernel::description d{
            .params = {vector3("origin", components(uniform(-4, 4), uniform(-4, 4), uniform(-4, 4))),
                       vector3("direction", unit_vector(), {{0.0f, 0.0f, 1.0f}, {0.0f, -0.0f, -1.0f}}),
                       vector3("box_min", components(box_low(), box_low(), box_low())),
                       vector3("box_max", components(box_high(), box_high(), box_high())),
                       integer("steps", 1, 200, {0, 1, 200}),
                       real("offset", uniform(0, 1), {0.0f, 0.5f}),
                       real("exit_transmittance", either(0.5, constant(0.0f), uniform(0, 0.3)),
                            {0.0f, 0.01f}),
                       real("sigma_a", log_uniform(0.01, 10), {0.0f}),
                       real("sigma_s", log_uniform(0.01, 20), {0.0f}),
                       real("hg_g", uniform(-0.9, 0.9), {0.9999f, -0.9999f, 0.0f}),
                       integer("shadow_steps", 0, 16, {0, 1, 32}),
                       vector3("to_light", unit_vector(), {{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, -1.0f}}),
                       vector3("irradiance", components(uniform(0, 3), uniform(0, 3), uniform(0, 3)))},
            .tolerance = {flush_floor, "march + intersect_box + hg_phase + shadow rays: up to 870 ulp"},
            .constrain = [](std::vector<float>& r) { order_box(r, 6, 9); },
            .cost = 4};
        // Straight through the box centre, toward and against the light, at HG's extremes.
        for (float g : {0.9999f, -0.9999f, 0.3f})
            for (float lz : {1.0f, -1.0f})
                d.cases.push_back({0,    0,    -4,   0,    0, 1, -1, -1, -1, 1, 1, 1, 100,
                                   0.5f, 0.0f, 0.5f, 2.0f, g, 8, 0,  0,  lz, 1, 1, 1});
        return d;
    }
    /// Returns vec4(radiance, transmittance); the density is the external function density.
    static void evaluate(auto& a) {
        using F = kernel::scalar_of<decltype(a)>;
        auto o = a.v3();
        auto d = a.v3();
        auto lo = a.v3();
        auto hi = a.v3();
        auto n = a.i();
        auto off = a.f();
        auto ex = a.f();
        auto sa = a.f();
        auto ss = a.f();
        auto g = a.f();
        auto sn = a.i();
        auto l = a.v3();
        auto irr = a.v3();
        march_result<F> r = brume::march_density_box(
            ray<F>{o, d}, lo, hi, march_settings<F>{n, off, ex}, density_medium<F>{sa, ss, g, sn},
            directional_light<F>{l, irr}, a.external(ext::density{}));
        a.out(vec4<F>(r.radiance.x, r.radiance.y, r.radiance.z, r.transmittance));
    }
};

}  // namespace describe

using march_kernels =
    kernel::list<describe::shadow_transmittance, describe::march, describe::march_density_box>;

}  // namespace brume
