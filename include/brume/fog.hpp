// brume/fog.hpp - exponential height fog and its optical depth in closed form.
//
// Physics: a fog whose extinction falls off exponentially with height y,
//     σt(y) = σ_ref · e^(−(y − h_ref)/H),
// σ_ref [1/scene unit] at the reference height h_ref [scene units], H > 0 the scale height
// [scene units]. Along a ray x(t) = o + t·d (d unit, y up) the optical depth between t0 and t1
// has a closed form, so a shader computes the fog's transmittance without marching it.
#pragma once

#include "geometry.hpp"
#include "kernel.hpp"
#include "math.hpp"
#include "transmittance.hpp"

namespace brume {

namespace describe {  // the descriptions, at the end of this header
struct exponential_fog_optical_depth;
}  // namespace describe

/// Exponential height fog: σt(y) = sigma_ref · e^(−(y − ref_height)/scale_height).
/// GLSL: struct brume_exponential_fog
template <class F>
struct exponential_fog {
    F sigma_ref;     ///< extinction at ref_height [1/scene unit], ≥ 0
    F ref_height;    ///< height y of sigma_ref [scene units]
    F scale_height;  ///< H [scene units], > 0: σt falls by e per H of height
};
BRUME_STRUCT(exponential_fog, sigma_ref, ref_height, scale_height)

/// Optical depth τ = ∫_{t_min}^{t_max} σt(y(t)) dt of an exponential height fog along a ray
/// with unit direction (y = component 1 is up), in closed form:
///     τ = σ_ref · e^(−m) · L,  a = (y(t_min) − h_ref)/H,  x = Δ·d_y/H,  m = a + min(x, 0),
///     L = Δ·(1 − e^(−|x|))/|x|,  Δ = t_max − t_min,
/// where e^(−m) is the density at the lower end of the segment over σ_ref and L the segment's
/// length weighted by the fall-off (Δ for a level ray). L is (1 − e^(−|x|))·H/|d_y| once
/// |x| ≥ 1, so an unbounded ray (t_max = +inf) looking up gives the finite H/d_y; both forms
/// are free of cancellation (brume::one_minus_exp_over_x, brume::one_minus_exp).
/// Domain: unit direction (a length a few ulps off 1, as normalize gives, changes τ by as
/// many ulps: d_y enters linearly, with no singularity), scale_height > 0, sigma_ref ≥ 0,
/// t_min finite, t_max finite or +inf. Edge values: Δ ≤ 0 gives 0; sigma_ref = 0 gives 0 (also on an infinite segment);
/// the density is capped at sigma_ref·e^80 (80 scale heights below ref_height), so a ray
/// descending forever gives a large finite τ (transmittance 0), never inf·0; scale_height ≤ 0
/// or NaN is taken as 1e-30 (a fog sheet). Units: τ dimensionless; transmittance e^(−τ).
/// Float error: 1.3e-5 relative (174 ulp) against the closed form in long double, from e^(−m):
/// one ulp of m is |m| ulp of e^(−m), m up to 80 (docs/numerics.md); 9.6e-7 against a
/// long-double quadrature on the rays of tests/test_fog.cpp.
/// GLSL: brume_exponential_fog_optical_depth
template <class F>
F exponential_fog_optical_depth(const ray<F>& view, F t_min, F t_max,
                                const exponential_fog<F>& fog) {
    F span = t_max - t_min;
    F length_ = select(span > F(0), span, F(0));
    F scale = select(fog.scale_height > F(0), fog.scale_height, F(1e-30));
    F dy = view.direction.y;
    F a = (view.origin.y + t_min * dy - fog.ref_height) / scale;
    F k = abs(dy) / scale;  // |x| = k·Δ
    F kx = k * length_;
    // m = a + min(x, 0): only a descending ray has its lower end at t_max.
    F m = select(dy < F(0), a - kx, a);
    F density = exp(select(-m < F(80), -m, F(80)));
    F steep = one_minus_exp(kx) / select(k > F(0), k, F(1));
    F weighted = select(kx < F(1), length_ * one_minus_exp_over_x(kx), steep);
    return select(fog.sigma_ref > F(0), fog.sigma_ref * density * weighted, F(0));
}

// ---- Descriptions (brume/kernel.hpp) ------------------------------------------------------

namespace describe {

struct exponential_fog_optical_depth {
    static constexpr const char* name = "exponential_fog_optical_depth";
    static constexpr bool boundary = false;
    static kernel::description describe() {
        using namespace kernel;
        return {
            .params = {structure<ray>("view",
                                      {vector3("origin", components(uniform(-5, 5), uniform(-3, 6),
                                                                    uniform(-5, 5))),
                                       vector3("direction", unit_vector(),
                                               {{1.0f, 0.0f, 0.0f},
                                                {0.0f, 1.0f, 0.0f},
                                                {0.0f, -1.0f, 0.0f},
                                                normalized(1, 1e-4, 0)})}),
                       real("t_min", uniform(0, 2), {0.0f}),
                       real("t_max", either(0.9, uniform(0, 20), log_uniform(20, 1e6)),
                            {0.0f, 1e-6f, 1e6f}),
                       structure<exponential_fog>(
                           "fog", {real("sigma_ref", log_uniform(1e-3, 10), {0.0f, 1.0f}),
                                   real("ref_height", uniform(-2, 2), {0.0f}),
                                   real("scale_height", log_uniform(0.05, 10), {0.05f, 10.0f})})},
            .tolerance = {kernel::flush_floor,
                          "a, x: 2 ops each; exp(-m): 3 + 2|m| ulp; one_minus_exp(_over_x), a "
                          "division, two products"},
            // Level, rising and falling rays through the reference height, one unbounded
            // upward (L = H/d_y), one from 60 scale heights below (the density cap is not
            // reached).
            .cases = {{0, 0, 0, 1, 0, 0, 0, 10, 0.5f, 0, 1},
                      {0, 0, 0, 0, 1, 0, 0, 1e30f, 0.5f, 0, 1},
                      {0, 3, 0, 0, -1, 0, 0, 6, 0.5f, 0, 1},
                      {0, -60, 0, 0.6f, 0.8f, 0, 0, 5, 0.5f, 0, 1}}};
    }
    /// What the measurement of docs/numerics.md adds to this description
    /// (brume/kernel_numerics.hpp).
    static kernel::numerics::kernel_spec numerics() {
        using namespace kernel::numerics;
        return {
            .stable_form =
                "σ·e^(−m)·L, m the lower end's height, L = Δ·(1 − e^(−\\|x\\|))/\\|x\\| (series "
                "below ln 2) or (1 − e^(−\\|x\\|))·H/\\|d_y\\| for \\|x\\| ≥ 1",
            .reference =
                "σ·e^(min(−m, 80))·Δ·(−expm1l(−\\|x\\|))/\\|x\\| in long double (the exact "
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
                const ld weighted = x == 0             ? span
                                    : std::isinf(span) ? H / std::fabs(dy)
                                                       : -std::expm1(-x) * H / std::fabs(dy);
                return one(sigma * density * weighted);
            }};
    }
    static void evaluate(auto& a) {
        auto view = kernel::read<ray>(a);
        auto t0 = a.f();
        auto t1 = a.f();
        auto fog = kernel::read<exponential_fog>(a);
        a.out(brume::exponential_fog_optical_depth(view, t0, t1, fog));
    }
};

}  // namespace describe

using fog_kernels = kernel::list<describe::exponential_fog_optical_depth>;

}  // namespace brume
