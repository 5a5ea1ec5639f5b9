// The march against closed-form single scattering in a homogeneous box.
//
// Set-up: the box [-1, 1]³ with constant σa, σs; the view ray enters at z = −1 travelling +z
// and crosses D = 2 units. Two light directions give closed forms:
//  - light behind the eye (to_light = −z): a point at depth s sees the light through s units,
//    so L = σs·p(−1)·E·∫₀ᴰ e^(−2σt·s) ds = σs·p·E·(1 − e^(−2σt·D))/(2σt);
//  - light from the side (to_light = +x, ray on x = 0): every point sees it through 1 unit,
//    so L = σs·p(0)·E·e^(−σt)·(1 − e^(−σt·D))/σt, which the in-step integration reproduces
//    exactly at every step count because the source is constant along the ray.
#include <doctest/doctest.h>

#include <brume/march.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

template <class F>
struct homogeneous_box {
    F sigma_a, sigma_s, g;
    glm::vec<3, F> to_light;
    F irradiance = F(1);

    brume::march_result<F> render(int steps, F offset, F exit_transmittance,
                                  int shadow_steps = 4) const {
        using V = glm::vec<3, F>;
        brume::ray<F> view{V(F(0), F(0), F(-3)), V(F(0), F(0), F(1))};
        brume::march_settings<F> settings{steps, offset, exit_transmittance};
        brume::density_medium<F> medium{sigma_a, sigma_s, g, shadow_steps};
        brume::directional_light<F> light{to_light, V(irradiance)};
        return brume::march_density_box(view, V(F(-1)), V(F(1)), settings, medium, light,
                                        [](const V&) { return F(1); });
    }
};

// Closed form for the light behind the eye, in long double.
long double backlit_reference(long double sigma_a, long double sigma_s, long double g) {
    long double sigma_t = sigma_a + sigma_s;
    long double p = (1 - g * g) / (4 * 3.14159265358979323846L * std::pow(1 + g * g + 2 * g, 1.5L));
    return sigma_s * p * -std::expm1(-2 * sigma_t * 2) / (2 * sigma_t);
}

}  // namespace

TEST_CASE("midpoint march converges to closed-form single scattering at second order") {
    homogeneous_box<double> box{0.3, 1.2, 0.4, {0.0, 0.0, -1.0}};
    double reference = static_cast<double>(backlit_reference(0.3, 1.2, 0.4));
    std::vector<double> errors;
    for (int n = 4; n <= 256; n *= 2)
        errors.push_back(std::abs(box.render(n, 0.5, 0.0).radiance.x - reference));
    for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
        double order = std::log2(errors[k] / errors[k + 1]);
        // Observed: 2.00 at every refinement (the error is O(dt²) because the shadow factor is
        // sampled at the step midpoint while view transmittance is integrated exactly).
        INFO("refinement " << k << ": observed order " << order);
        CHECK(order == doctest::Approx(2.0).epsilon(0.03));
    }
    CHECK(errors.back() / reference < 1e-4);
}

TEST_CASE("start offset 0 converges at first order, the midpoint at second") {
    homogeneous_box<double> box{0.3, 1.2, 0.4, {0.0, 0.0, -1.0}};
    double reference = static_cast<double>(backlit_reference(0.3, 1.2, 0.4));
    double e64 = std::abs(box.render(64, 0.0, 0.0).radiance.x - reference);
    double e128 = std::abs(box.render(128, 0.0, 0.0).radiance.x - reference);
    CHECK(std::log2(e64 / e128) == doctest::Approx(1.0).epsilon(0.05));
    // Averaging the end-point rule over stratified offsets recovers the midpoint accuracy.
    double mean = 0;
    for (int k = 0; k < 64; ++k) mean += box.render(64, (k + 0.5) / 64.0, 0.0).radiance.x / 64.0;
    CHECK(std::abs(mean - reference) <
          2 * std::abs(box.render(64, 0.5, 0.0).radiance.x - reference));
}

TEST_CASE_TEMPLATE("constant source along the ray is integrated exactly at every step count", F,
                   float, double) {
    homogeneous_box<F> box{F(0.5), F(2.0), F(0.7), {F(1), F(0), F(0)}};
    long double sigma_t = 2.5L;
    long double p =
        (1 - 0.49L) / (4 * 3.14159265358979323846L * std::pow(1 + 0.49L, 1.5L));  // cosθ = 0
    long double reference = 2.0L * p * std::exp(-sigma_t) * -std::expm1(-sigma_t * 2) / sigma_t;
    double tolerance = sizeof(F) == 4 ? 2e-6 : 1e-13;
    for (int n : {1, 3, 17, 256}) {
        auto r = box.render(n, F(0.5), F(0));
        INFO("steps " << n);
        CHECK(std::abs(r.radiance.x - reference) / reference < tolerance);
        CHECK(std::abs(r.transmittance - std::exp(-sigma_t * 2)) < tolerance);
    }
}

TEST_CASE_TEMPLATE("a thick emitter glows with its emitted radiance and never more", F, float,
                   double) {
    using V = glm::vec<3, F>;
    brume::ray<F> view{V(F(0)), V(F(0), F(0), F(1))};
    for (F sigma_a : {F(1e-6), F(0.1), F(3), F(1e4)}) {
        for (int n : {1, 7, 100}) {
            auto r = brume::march(
                view, F(0), F(2), brume::march_settings<F>{n, F(0.5), F(0)},
                [&](const V&) {
                    return brume::medium_sample<F>{sigma_a, F(0), V(F(2), F(1), F(0.5))};
                },
                [](const V&) { return V(F(0)); });
            double expected = -std::expm1(-static_cast<double>(sigma_a) * 2);  // Le·(1 − e^(−σa·D))
            INFO("sigma_a " << sigma_a << " steps " << n);
            CHECK(r.radiance.y == doctest::Approx(expected).epsilon(sizeof(F) == 4 ? 1e-5 : 1e-12));
            CHECK(r.radiance.x <= F(2));
            CHECK(r.radiance.z ==
                  doctest::Approx(0.5 * expected).epsilon(sizeof(F) == 4 ? 1e-5 : 1e-12));
        }
    }
}

TEST_CASE_TEMPLATE("march never exceeds the energy bound, even for huge optical depth per step", F,
                   float, double) {
    // With albedo ω and a lit medium, single scattering is bounded by ω·p·E·(1 − T): the light
    // that scatters cannot exceed the light removed from the ray. The naive rule
    // L += T·σs·S·dt breaks it by a factor ~σt·dt; the energy-conserving step does not.
    for (F sigma_t : {F(1e-3), F(1), F(50), F(1e4)}) {
        for (int n : {1, 2, 8, 64}) {
            homogeneous_box<F> box{F(0.2) * sigma_t, F(0.8) * sigma_t, F(0.6), {F(0), F(0), F(-1)}};
            auto r = box.render(n, F(0.5), F(0));
            F p = brume::hg_phase(F(-1), F(0.6));
            F bound = F(0.8) * p * (F(1) - r.transmittance);
            INFO("sigma_t " << sigma_t << " steps " << n);
            CHECK(r.radiance.x <= bound * F(1 + 1e-5));
            CHECK(r.radiance.x >= F(0));
        }
    }
    // One step through an optical depth of 100 with a unit source and albedo 1: the layer can
    // scatter at most all the light it removes, 1 − e^(−100). The naive rule, with T taken at
    // the start of the step, would add σs·S·dt = 100.
    using V = glm::vec<3, F>;
    auto one_step = brume::march(
        brume::ray<F>{V(F(0)), V(F(0), F(0), F(1))}, F(0), F(2),
        brume::march_settings<F>{1, F(0.5), F(0)},
        [](const V&) {
            return brume::medium_sample<F>{F(0), F(50), V(F(0))};
        },
        [](const V&) { return V(F(1)); });
    CHECK(one_step.radiance.x <= F(1));
    CHECK(one_step.radiance.x == doctest::Approx(1.0));
}

TEST_CASE_TEMPLATE("early exit changes the result by no more than its threshold allows", F, float,
                   double) {
    homogeneous_box<F> box{F(1), F(4), F(0.3), {F(0), F(0), F(-1)}};
    F threshold = F(0.01);
    auto full = box.render(200, F(0.5), F(0));
    auto early = box.render(200, F(0.5), threshold);
    // The skipped part is at most T_exit·(largest source)/σt = T_exit·ω·p·E.
    F skipped_bound = threshold * F(0.8) * brume::hg_phase(F(-1), F(0.3));
    CHECK(early.transmittance < threshold);                   // it did stop early ...
    CHECK(early.transmittance > full.transmittance * F(10));  // ... well before the end
    CHECK(full.radiance.x - early.radiance.x >= F(0));
    CHECK(full.radiance.x - early.radiance.x <= skipped_bound);
    // A threshold of 0 never exits: identical to the full march.
    CHECK(box.render(200, F(0.5), F(0)).radiance.x == full.radiance.x);
}

TEST_CASE_TEMPLATE("empty intervals and missed boxes add nothing", F, float, double) {
    using V = glm::vec<3, F>;
    auto medium = [](const V&) { return brume::medium_sample<F>{F(1), F(1), V(F(1))}; };
    auto light = [](const V&) { return V(F(1)); };
    brume::ray<F> view{V(F(0)), V(F(0), F(0), F(1))};
    auto reversed =
        brume::march(view, F(2), F(1), brume::march_settings<F>{16, F(0.5), F(0)}, medium, light);
    CHECK(reversed.radiance.x == F(0));
    CHECK(reversed.transmittance == F(1));

    brume::ray<F> miss{V(F(0), F(5), F(-3)), V(F(0), F(0), F(1))};
    auto r = brume::march_density_box(
        miss, V(F(-1)), V(F(1)), brume::march_settings<F>{16, F(0.5), F(0)},
        brume::density_medium<F>{F(1), F(1), F(0), 4},
        brume::directional_light<F>{V(F(0), F(1), F(0)), V(F(1))}, [](const V&) { return F(1); });
    CHECK(r.radiance.x == F(0));
    CHECK(r.transmittance == F(1));
}

TEST_CASE_TEMPLATE("shadow march is exact for a homogeneous medium and sums optical depth", F,
                   float, double) {
    using V = glm::vec<3, F>;
    for (int m : {1, 6, 16}) {
        F t = brume::shadow_transmittance(V(F(0)), V(F(0), F(1), F(0)), F(1.5), m,
                                          [](const V&) { return F(2); });
        CHECK(t == doctest::Approx(std::exp(-3.0)).epsilon(sizeof(F) == 4 ? 1e-6 : 1e-14));
    }
    // A linear density ramp σt = y is integrated exactly by the midpoint rule too.
    F ramp = brume::shadow_transmittance(V(F(0)), V(F(0), F(1), F(0)), F(2), 5,
                                         [](const V& p) { return p.y; });
    CHECK(ramp == doctest::Approx(std::exp(-2.0)).epsilon(sizeof(F) == 4 ? 1e-6 : 1e-14));
}

TEST_CASE("graded shadow steps hold their float error at every step count, as the uniform rule") {
    // σ = 1, d = 10 (T = e^-10), growth 3: with step lengths by recurrence (ℓ_j = ℓ_(j-1)·q)
    // float T was 4.2e-3 off at 16 384 steps and 1.7e-2 at 65 536, above the documented 6.3e-6
    // from 6 949 steps on. The same for a ramp (σ = 1 + y/10) against double.
    using V = glm::vec3;
    using D = glm::dvec3;
    for (int n : {64, 6949, 16384, 65536}) {
        for (double growth : {1.0, 3.0, 8.0}) {
            CAPTURE(n);
            CAPTURE(growth);
            const float homogeneous = brume::shadow_transmittance_graded(
                V(0.0f), V(0, 1, 0), 10.0f, n, float(growth), [](const V&) { return 1.0f; });
            CHECK(std::abs(double(homogeneous) / std::exp(-10.0) - 1.0) < 6.3e-6);
            const float ramp =
                brume::shadow_transmittance_graded(V(0.0f), V(0, 1, 0), 10.0f, n, float(growth),
                                                   [](const V& p) { return 1.0f + p.y * 0.1f; });
            const double ramp_d = brume::shadow_transmittance_graded(
                D(0.0), D(0, 1, 0), 10.0, n, growth, [](const D& p) { return 1.0 + p.y * 0.1; });
            CHECK(std::abs(double(ramp) / ramp_d - 1.0) < 6.3e-6);
        }
    }
}

TEST_CASE_TEMPLATE(
    "graded shadow steps: exact when homogeneous, uniform at growth 1, finer near the sample", F,
    float, double) {
    using V = glm::vec<3, F>;
    const V origin(F(0)), up(F(0), F(1), F(0));
    const double eps = sizeof(F) == 4 ? 2e-6 : 1e-14;
    auto homogeneous = [](const V&) { return F(2); };
    // The step lengths sum to the distance at every growth, so a homogeneous medium is exact.
    for (double growth : {1.0, 1.5, 4.0, 64.0, 1e5})
        for (int m : {1, 2, 6, 16, 300}) {
            INFO("growth " << growth << " steps " << m);
            F t = brume::shadow_transmittance_graded(origin, up, F(1.5), m, F(growth), homogeneous);
            CHECK(t == doctest::Approx(std::exp(-3.0)).epsilon(eps * 4));
        }
    // growth 1 is the uniform midpoint rule (the positions s_j summed, not (j + ½)·ds: a few ulp).
    auto ramp = [](const V& p) { return F(1) + p.y * p.y * F(3); };
    for (int m : {1, 3, 8, 64}) {
        F uniform = brume::shadow_transmittance(origin, up, F(2), m, ramp);
        CHECK(brume::shadow_transmittance_graded(origin, up, F(2), m, F(1), ramp) ==
              doctest::Approx(uniform).epsilon(eps * 8));
    }
    // The steps are finer near the sample: a bump of medium next to it (σt = 3·e^(−(y/0.15)²))
    // is resolved better by 8 graded steps than by 8 uniform ones, the same bump at the far end
    // worse. Errors of T: near 0.0042 against 0.0155, far 0.198 against 0.0155.
    const double bump_depth =
        3.0 * 0.15 * std::sqrt(3.14159265358979323846) / 2.0;  // ∫₀^∞, the far half cut
    auto near_bump = [](const V& p) {
        return F(3) * F(std::exp(-double(p.y / F(0.15)) * double(p.y / F(0.15))));
    };
    auto far_bump = [](const V& p) {
        return F(3) * F(std::exp(-double((p.y - F(2)) / F(0.15)) * double((p.y - F(2)) / F(0.15))));
    };
    auto err = [&](auto sigma, double growth) {
        return std::abs(
            double(brume::shadow_transmittance_graded(origin, up, F(2), 8, F(growth), sigma)) -
            std::exp(-bump_depth));
    };
    CHECK(err(near_bump, 4.0) < 0.5 * err(near_bump, 1.0));
    CHECK(err(far_bump, 4.0) > 2.0 * err(far_bump, 1.0));
    // One step ignores the growth; edge values as shadow_transmittance.
    F one = brume::shadow_transmittance(origin, up, F(1), 1, ramp);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(1), 1, F(7), ramp) == one);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(1), 0, F(7), ramp) == one);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(1), -3, F(7), ramp) == one);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(-1), 4, F(4), ramp) == F(1));
    CHECK(brume::shadow_transmittance_graded(origin, up, std::numeric_limits<F>::quiet_NaN(), 4,
                                             F(4), ramp) == F(1));
    const F inf = std::numeric_limits<F>::infinity();
    CHECK(brume::shadow_transmittance_graded(origin, up, F(1), 4, F(4),
                                             [=](const V&) { return inf; }) == F(0));
    // Growth below 1, NaN or infinite is clamped into [1, 2^20]: a finite, valid transmittance.
    F at_one = brume::shadow_transmittance_graded(origin, up, F(2), 8, F(1), ramp);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(2), 8, F(0.25), ramp) == at_one);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(2), 8,
                                             std::numeric_limits<F>::quiet_NaN(), ramp) == at_one);
    CHECK(brume::shadow_transmittance_graded(origin, up, F(2), 8, inf, ramp) ==
          brume::shadow_transmittance_graded(origin, up, F(2), 8, F(1048576), ramp));
    for (F g : {F(1048576), inf}) {
        F t = brume::shadow_transmittance_graded(origin, up, F(2), 300, g, homogeneous);
        CHECK(t == doctest::Approx(std::exp(-4.0)).epsilon(eps * 16));
    }
}

// ---- Long marches: the compensated sums ----------------------------------------------------

TEST_CASE_TEMPLATE("1e5 and 1e6 equal steps stay at the float error of a short march", F, float,
                   double) {
    // Light from the side: the source is the same at every step, so the in-step integration is
    // exact at every step count and only the summation's rounding remains. A plain running sum
    // of 1e6 equal optical depths rounds the same way each time: before the compensated sums,
    // float was off by 0.1–0.5 % at 1e5 steps and 0.9–4.6 % (T) and 0.3–0.5 % (L) at 1e6.
    // Measured now: T 3.0e-8 … 5.1e-7, L 3.6e-8 … 2.0e-7 relative (float), at every step count.
    for (long double sigma_t : {0.5L, 1.5L, 3.0L}) {
        homogeneous_box<F> box{F(0.2L * sigma_t), F(0.8L * sigma_t), F(0.4), {F(1), F(0), F(0)}};
        long double p = (1 - 0.16L) / (4 * 3.14159265358979323846L * std::pow(1 + 0.16L, 1.5L));
        long double s_a = static_cast<long double>(box.sigma_a),
                    s_s = static_cast<long double>(box.sigma_s);
        long double st = s_a + s_s;
        long double reference = s_s * p * std::exp(-st) * -std::expm1(-st * 2) / st;
        long double t_reference = std::exp(-st * 2);
        double tolerance = sizeof(F) == 4 ? 2e-6 : 1e-13;
        for (int n : {100000, 1000000}) {
            auto r = box.render(n, F(0.5), F(0), 1);
            INFO("sigma_t " << static_cast<double>(sigma_t) << " steps " << n);
            CHECK(std::abs(r.radiance.x - reference) / reference < tolerance);
            CHECK(std::abs(r.transmittance - t_reference) / t_reference < tolerance);
        }
    }
}

TEST_CASE_TEMPLATE("1e6 shadow steps stay at the float error of a short shadow ray", F, float,
                   double) {
    using V = glm::vec<3, F>;
    // σt·ds = 3e-6 added 1e6 times: a plain float sum ends 4.5 % high in τ.
    F t = brume::shadow_transmittance(V(F(0)), V(F(0), F(1), F(0)), F(1.5), 1000000,
                                      [](const V&) { return F(2); });
    CHECK(t == doctest::Approx(std::exp(-3.0)).epsilon(sizeof(F) == 4 ? 2e-6 : 1e-13));
}

TEST_CASE_TEMPLATE("a skipped zero term and an added zero term give the same bits", F, float,
                   double) {
    // The compensated sum is unchanged by adding 0, so a march that skips empty samples is the
    // same computation as one that adds them.
    F sum = F(0), err = F(0);
    for (int k = 0; k < 1000; ++k) brume::detail::compensated_add(sum, err, F(0.1));
    const F s0 = sum, e0 = err;
    brume::detail::compensated_add(sum, err, F(0));
    CHECK(sum == s0);
    CHECK(err == e0);
    CHECK(err != F(0));  // the pair really carries a low part
    // The pair holds 1000·fl(0.1) to far better than one rounding of the sum.
    CHECK(std::abs(static_cast<double>(sum) + static_cast<double>(err) -
                   1000.0 * static_cast<double>(F(0.1))) < 1e-12);
}

// ---- Huge and infinite coefficients ----------------------------------------------------------

namespace {

template <class F>
brume::march_result<F> uniform_march(int steps, F sigma_a, F sigma_s, F in_scattered, F emitted) {
    using V = glm::vec<3, F>;
    return brume::march(
        brume::ray<F>{V(F(0)), V(F(0), F(0), F(1))}, F(0), F(2),
        brume::march_settings<F>{steps, F(0.5), F(0)},
        [=](const V&) {
            return brume::medium_sample<F>{sigma_a, sigma_s, V(emitted)};
        },
        [=](const V&) { return V(in_scattered); });
}

}  // namespace

TEST_CASE_TEMPLATE("huge coefficients give the finite answer: an opaque layer shows its source", F,
                   float, double) {
    const F big = std::numeric_limits<F>::max();
    // σs = 1e30 with S = 1e9: the layer is opaque and shows S. Forming σs·S first overflowed to
    // inf (float), and with a second step T = 0 turned it into inf·0 = NaN.
    for (int n : {1, 2, 16}) {
        auto r = uniform_march<F>(n, F(0), F(1e30), F(1e9), F(0));
        INFO("steps " << n);
        CHECK(r.radiance.x == doctest::Approx(1e9));
        CHECK(r.transmittance == F(0));
        auto q = uniform_march<F>(n, F(0), big / F(4), F(10), F(0));
        CHECK(q.radiance.x == doctest::Approx(10));
    }
    // σa + σs overflows: the sum was inf, the in-step factor 0 and the light lost. The albedo
    // weights never form the sum: (σs·S + σa·Le)/σt with σa = σs is (S + Le)/2.
    auto r = uniform_march<F>(4, big, big, F(2), F(4));
    CHECK(r.radiance.x == doctest::Approx(3));
    CHECK(r.transmittance == F(0));
    // Albedo weights of unequal coefficients.
    auto w = uniform_march<F>(1, big / F(4), big / F(2), F(3), F(6));  // ωs = 2/3, ωa = 1/3
    CHECK(w.radiance.x == doctest::Approx(4));
}

TEST_CASE_TEMPLATE("infinite coefficients make a sample opaque with a defined source", F, float,
                   double) {
    const F inf = std::numeric_limits<F>::infinity();
    // σs = +inf: T drops to 0 at the first sample, which adds ωs·S + ωa·Le = S.
    auto s = uniform_march<F>(8, F(1), inf, F(2), F(5));
    CHECK(s.radiance.x == F(2));
    CHECK(s.transmittance == F(0));
    auto a = uniform_march<F>(8, inf, F(1), F(2), F(5));  // σa = +inf: the emission Le
    CHECK(a.radiance.x == F(5));
    CHECK(a.transmittance == F(0));
    auto both = uniform_march<F>(8, inf, inf, F(2), F(5));  // both: weights ½
    CHECK(both.radiance.x == F(3.5));
    CHECK(both.transmittance == F(0));
    // An infinite coefficient per unit density in a box that is partly empty: 0·inf is never formed.
    using V = glm::vec<3, F>;
    auto box = brume::march_density_box(
        brume::ray<F>{V(F(0), F(0), F(-3)), V(F(0), F(0), F(1))}, V(F(-1)), V(F(1)),
        brume::march_settings<F>{16, F(0.5), F(0)}, brume::density_medium<F>{F(0), inf, F(0), 4},
        brume::directional_light<F>{V(F(1), F(0), F(0)), V(F(1))},
        [](const V& p) { return p.z > F(0) ? F(1) : F(0); });
    CHECK(std::isfinite(box.radiance.x));
    CHECK(box.radiance.x == F(0));  // the lit face is in its own infinitely dense shadow
    CHECK(box.transmittance == F(0));
    F shadow = brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)), F(1), 4,
                                           [=](const V&) { return inf; });
    CHECK(shadow == F(0));
}

// ---- Settings outside their domains ------------------------------------------------------------

TEST_CASE_TEMPLATE("step counts below 1 march one step, never an unshadowed or empty result", F,
                   float, double) {
    homogeneous_box<F> box{F(0.3), F(1.2), F(0.4), {F(1), F(0), F(0)}};
    auto one = box.render(1, F(0.5), F(0));
    for (int n : {0, -1, -1000000}) {
        INFO("steps " << n);
        auto r = box.render(n, F(0.5), F(0));
        CHECK(r.radiance.x == one.radiance.x);
        CHECK(r.transmittance == one.transmittance);
    }
    auto shadowed = box.render(32, F(0.5), F(0), 1);
    for (int m : {0, -3}) {
        INFO("shadow steps " << m);
        auto r = box.render(32, F(0.5), F(0), m);
        // shadow_steps = 0 used to skip the shadow march: the side light arrived unattenuated.
        CHECK(r.radiance.x == shadowed.radiance.x);
    }
    using V = glm::vec<3, F>;
    auto sigma = [](const V&) { return F(2); };
    F one_sample = brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)), F(1), 1, sigma);
    CHECK(brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)), F(1), 0, sigma) == one_sample);
    CHECK(brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)), F(1), -7, sigma) == one_sample);
    // A negative or NaN distance is no distance.
    CHECK(brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)), F(-1), 4, sigma) == F(1));
    CHECK(brume::shadow_transmittance(V(F(0)), V(F(1), F(0), F(0)),
                                      std::numeric_limits<F>::quiet_NaN(), 4, sigma) == F(1));
}

TEST_CASE_TEMPLATE(
    "offsets and exit thresholds outside [0, 1] are clamped, NaN has a fixed meaning", F, float,
    double) {
    homogeneous_box<F> box{F(0.3), F(1.2), F(0.4), {F(0), F(0), F(-1)}};
    const F nan = std::numeric_limits<F>::quiet_NaN();
    auto same = [](const brume::march_result<F>& a, const brume::march_result<F>& b) {
        return a.radiance.x == b.radiance.x && a.transmittance == b.transmittance;
    };
    CHECK(same(box.render(16, nan, F(0)), box.render(16, F(0.5), F(0))));
    CHECK(same(box.render(16, F(-0.25), F(0)), box.render(16, F(0), F(0))));
    CHECK(same(box.render(16, F(3), F(0)), box.render(16, F(1), F(0))));
    CHECK(!same(box.render(16, F(1), F(0)),
                box.render(16, F(0), F(0))));  // the clamp is not a constant
    CHECK(same(box.render(16, F(0.5), nan), box.render(16, F(0.5), F(0))));
    CHECK(same(box.render(16, F(0.5), F(-1)), box.render(16, F(0.5), F(0))));
    CHECK(same(box.render(16, F(0.5), F(7)), box.render(16, F(0.5), F(1))));
    // A threshold of 1 stops after the first step that attenuates: T < 1 there.
    CHECK(box.render(16, F(0.5), F(1)).transmittance > box.render(16, F(0.5), F(0)).transmittance);
    for (F o : {nan, F(-1), F(2)})
        for (F e : {nan, F(-1), F(2)}) {
            auto r = box.render(16, o, e);
            CHECK(std::isfinite(r.radiance.x));
            CHECK(r.transmittance >= F(0));
            CHECK(r.transmittance <= F(1));
        }
}
