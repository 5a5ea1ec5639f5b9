// brume/homogeneous.hpp - a homogeneous box lit by the sun, in closed form.
//
// Physics: in a box of constant extinction σt [1/scene unit] lit by a directional light, the
// single-scattered radiance toward the eye along the view segment [t_min, t_max] is
//     L = σs · p(θ) · E · I,   I = ∫ e^(−σt·(t − t_min)) · e^(−σt·d(t)) dt   [scene units],
// d(t) the distance from x(t) to the box's surface toward the light. d is the minimum over the
// axes of linear functions of t, so the integrand is a piecewise exponential and I has a
// closed form: no primary march and no shadow loop.
#pragma once

#include <algorithm>
#include <array>

#include "geometry.hpp"
#include "kernel.hpp"
#include "math.hpp"
#include "transmittance.hpp"

namespace brume {

namespace detail {

/// ∫_0^ℓ e^(−σ·(x + s·u)) du for x + s·u ≥ 0 on [0, ℓ]:
///   ℓ·e^(−σ·min(x, x + sℓ))·(1 − e^(−σ|s|ℓ))/(σ|s|ℓ),
/// written from the end where the integrand is largest so that no factor overflows. Every
/// product with σ is brume::optical_depth (0 when the distance is 0), so an infinite or
/// overflowing σ on an empty piece or at the lit face gives 0 or the limit, never ∞·0 = NaN.
template <class F>
F exponential_piece(F sigma, F x, F slope, F len) {
    F lowest = optical_depth(sigma, min(x, max(x + slope * len, F(0))));
    F spread = optical_depth(sigma, abs(slope) * len);
    return len * exp(-lowest) * one_minus_exp_over_x(spread);
}

}  // namespace detail

/// I = ∫_{t_min}^{t_max} e^(−σt·(t − t_min)) · e^(−σt·d(t)) dt, the sun-scattering integral of
/// a homogeneous box [box_min, box_max] along the view ray x(t) = origin + t·direction, with
/// d(t) the distance from x(t) to the box's surface along to_light. Multiply by σs·p(θ)·E
/// (scattering coefficient, phase function of the angle between to_light and −direction,
/// sun irradiance) for the single-scattered radiance, and by nothing else: the view's
/// attenuation from t_min is inside I. [I] = scene units.
/// Form: d(t) = min over the axes with to_light_i ≠ 0 of (B_i − x_i(t))/to_light_i (B_i the
/// box's face toward the light), linear in t on at most four pieces split where two axes'
/// distances cross; each piece is ∫ e^(−(c + k·u)) du in closed form (written from its
/// brighter end, with brume::one_minus_exp_over_x). Domain: direction and to_light unit,
/// box_min ≤ box_max, [t_min, t_max] inside the box (as intersect_box gives: max(t_enter, 0)
/// to t_exit), σt ≥ 0 including +inf. Edge values: t_max ≤ t_min gives 0; σt = 0 gives
/// t_max − t_min; σt = +inf (or large enough that σt·d overflows) gives 0 and never NaN;
/// to_light = 0 gives 0; points rounded just outside the box count as on its surface
/// (d clamped to ≥ 0), and a light distance below 2^-18 of the terms it is computed from
/// counts as 0 (the lit face), so an opaque medium's lit face is lit on every backend.
/// Float error: 4.5e-6 relative (55 ulp) against the long-double instantiation on the same
/// inputs (docs/numerics.md); tests/test_homogeneous.cpp compares it with a fine march.
/// GLSL: brume_homogeneous_box_sun_integral
template <class F>
F homogeneous_box_sun_integral(const ray<F>& view, F t_min, F t_max, const vec3<F>& box_min,
                               const vec3<F>& box_max, F sigma_t, const vec3<F>& to_light) {
    F t1 = select(t_max > t_min, t_max, t_min);
    // d_i(t) = a_i + b_i·t per axis; a parallel axis never limits (a sentinel 1e30, b 0).
    auto component = [](const vec3<F>& v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); };
    std::array<F, 3> a{F(0), F(0), F(0)}, b{F(0), F(0), F(0)};
    for (int i = 0; i < 3; ++i) {  // host loop: unrolled when traced
        F l = component(to_light, i);
        F face = select(l > F(0), component(box_max, i), component(box_min, i));
        F l_safe = select(l == F(0), F(1), l);
        a[i] = select(l == F(0), F(1e30), (face - component(view.origin, i)) / l_safe);
        b[i] = select(l == F(0), F(0), -component(view.direction, i) / l_safe);
    }
    // Where two axes' distances cross, inside [t_min, t1] (else an empty piece at t1).
    auto crossing = [&](int i, int j) {
        F db = b[i] - b[j];
        F t = (a[j] - a[i]) / select(db == F(0), F(1), db);
        return select(db == F(0), t1, clamp_to_domain(t, t_min, t1));
    };
    F p0 = crossing(0, 1), p1 = crossing(0, 2), p2 = crossing(1, 2);
    // Sorted: p0 ≤ p1 ≤ p2.
    F lo = min(p0, p1), hi = max(p0, p1);
    p0 = min(lo, p2);
    F mid = max(lo, p2);
    p1 = min(mid, hi);
    p2 = max(mid, hi);
    const std::array<F, 5> bounds{t_min, p0, p1, p2, t1};
    F sum = F(0);
    for (int k = 0; k < 4; ++k) {  // host loop: four pieces, unrolled when traced
        F s = bounds[k], e = bounds[k + 1];
        F len = e - s;
        F centre = s + F(0.5) * len;
        // The axis that limits d inside the piece.
        F best_a = a[0], best_b = b[0];
        F best_d = a[0] + b[0] * centre;
        for (int i = 1; i < 3; ++i) {
            F d = a[i] + b[i] * centre;
            bool_t<F> closer = d < best_d;
            best_a = select(closer, a[i], best_a);
            best_b = select(closer, b[i], best_b);
            best_d = select(closer, d, best_d);
        }
        // d at the piece's start is a difference of terms of size `magnitude`; below 2^-18 of
        // it (64 times their float rounding) it is the lit face itself, d = 0: a ray entering
        // through that face would otherwise see e^(−σt·ε) for a rounding ε, which at σt = 1e30
        // darkened pixels at random, differently on each backend.
        F d_raw = best_a + best_b * s;
        F magnitude = abs(best_a) + abs(best_b * s);
        F d_start = select(d_raw > magnitude * F(3.814697265625e-06), d_raw, F(0));
        sum = sum + detail::exponential_piece(sigma_t, (s - t_min) + d_start, F(1) + best_b, len);
    }
    return sum;
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

namespace describe {

struct homogeneous_box_sun_integral {
    static constexpr const char* name = "homogeneous_box_sun_integral";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        using namespace kernel::domains;
        return {.params = {structure<ray>(
                               "view", {vector3("origin", components(uniform(-3, 3), uniform(-3, 3),
                                                                     uniform(-3, 3))),
                                        vector3("direction", unit_vector())}),
                           real("t_min", uniform(0, 1)), real("t_max", uniform(0, 4)),
                           vector3("box_min", components(box_low(), box_low(), box_low())),
                           vector3("box_max", components(box_high(), box_high(), box_high())),
                           real("sigma_t", either(0.1, constant(0.0f), log_uniform(0.01, 20)),
                                {0.0f}),
                           vector3("to_light", unit_vector(),
                                   {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, normalized(1, 1, 1)})},
                .tolerance = {flush_floor,
                              "4 pieces: crossings (2 divisions), exp(-c): 3 + 2c ulp, "
                              "one_minus_exp_over_x, sums"},
                // Along the x axis through [-1, 1]^3, lit from +y, from +z at a slant, and
                // from behind; a ray whose light distance switches axes twice.
                .cases = {{-3, 0, 0, 1, 0, 0, 2, 4, -1, -1, -1, 1, 1, 1, 1, 0, 1, 0},
                          {-3, 0.2f, 0.1f, 1, 0, 0, 2, 4, -1, -1, -1, 1, 1, 1, 2, 0.6f, 0, 0.8f},
                          {-3, 0, 0, 1, 0, 0, 2, 4, -1, -1, -1, 1, 1, 1, 0.5f, -1, 0, 0},
                          {-2, -2, -2, 0.57735026f, 0.57735026f, 0.57735026f, 1.7320508f, 5.196152f,
                           -1, -1, -1, 1, 1, 1, 3, 0.26726124f, 0.53452248f, 0.80178373f}},
                // The segment is the view ray's part inside the box, as a renderer passes it.
                .constrain =
                    [](std::vector<float>& r) {
                        order_box(r, 8, 11);
                        const box_interval<double> s = brume::intersect_box(
                            ray<double>{vec3<double>(r[0], r[1], r[2]),
                                        vec3<double>(r[3], r[4], r[5])},
                            vec3<double>(r[8], r[9], r[10]), vec3<double>(r[11], r[12], r[13]));
                        r[6] = s.hit ? static_cast<float>(std::max(s.t_enter, 0.0)) : 0.0f;
                        r[7] = s.hit ? static_cast<float>(s.t_exit) : 0.0f;
                    },
                .cost = 2};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {.stable_form =
                    "≤ 4 pieces where the light distance switches axes, each ∫ e^(−(c + k·u)) du "
                    "written from its brighter end with (1 − e^(−x))/x"};
    }
    static void evaluate(auto& a) {
        auto view = kernel::read<ray>(a);
        auto t0 = a.f();
        auto t1 = a.f();
        auto lo = a.v3();
        auto hi = a.v3();
        auto sigma = a.f();
        auto l = a.v3();
        a.out(brume::homogeneous_box_sun_integral(view, t0, t1, lo, hi, sigma, l));
    }
};

}  // namespace describe

using homogeneous_kernels = kernel::list<describe::homogeneous_box_sun_integral>;

}  // namespace brume
