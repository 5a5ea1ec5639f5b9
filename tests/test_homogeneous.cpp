// The homogeneous box's closed-form sun integral against a fine march and its edge values
// (include/brume/homogeneous.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include <brume/geometry.hpp>
#include <brume/homogeneous.hpp>

namespace {

/// ∫ e^(−σt(t − t0)) e^(−σt d(t)) dt by the midpoint rule in double, d(t) from intersect_box
/// toward the light: the marched form the closed form replaces.
double marched(const brume::ray<double>& v, double t0, double t1, const brume::vec3<double>& lo,
               const brume::vec3<double>& hi, double sigma, const brume::vec3<double>& l, int n) {
    double sum = 0;
    const double dt = (t1 - t0) / n;
    for (int i = 0; i < n; ++i) {
        const double t = t0 + (i + 0.5) * dt;
        const brume::vec3<double> p = v.origin + t * v.direction;
        const double d =
            std::max(brume::intersect_box(brume::ray<double>{p, l}, lo, hi).t_exit, 0.0);
        sum += std::exp(-sigma * (t - t0)) * std::exp(-sigma * d) * dt;
    }
    return sum;
}

brume::vec3<double> unit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return glm::normalize(brume::vec3<double>(n(rng), n(rng), n(rng)));
}

}  // namespace

TEST_CASE_TEMPLATE("homogeneous_box_sun_integral matches a fine march of the same box", F, float,
                   double) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    auto round = [](const brume::vec3<double>& v) {
        return brume::vec3<double>(brume::vec3<F>(v));
    };
    double worst = 0;
    for (int k = 0; k < 60; ++k) {
        // Inputs drawn in double, rounded to F; the reference marches the rounded values, so
        // that only the kernel's own rounding is measured.
        const brume::vec3<double> lo = round({-0.5 - u(rng), -0.5 - u(rng), -0.5 - u(rng)});
        const brume::vec3<double> hi = round({0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng)});
        const brume::vec3<double> o = round({u(rng) * 6 - 3, u(rng) * 6 - 3, u(rng) * 6 - 3});
        const brume::vec3<double> target(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);  // in the box
        const brume::ray<double> v{o, round(glm::normalize(target - o))};
        const brume::vec3<double> l = round(unit(rng));
        const double sigma = double(F(std::exp(u(rng) * 6 - 3)));  // 0.05 ... 20
        const brume::box_interval<double> s = brume::intersect_box(v, lo, hi);
        REQUIRE(s.hit);
        const double t0 = double(F(std::max(s.t_enter, 0.0))), t1 = double(F(s.t_exit));
        // The midpoint rule's error is O(dt²) between the kinks where d(t) switches axes and
        // at each kink: below 1e-8 of the integral at 200000 steps for σ ≤ 20.
        const double ref = marched(v, t0, t1, lo, hi, sigma, l, 200000);
        const brume::ray<F> vf{brume::vec3<F>(v.origin), brume::vec3<F>(v.direction)};
        const F got = brume::homogeneous_box_sun_integral(
            vf, F(t0), F(t1), brume::vec3<F>(lo), brume::vec3<F>(hi), F(sigma), brume::vec3<F>(l));
        const double err = std::fabs(double(got) - ref) / ref;
        worst = std::max(worst, err);
        INFO("k=" << k << " got=" << double(got) << " marched=" << ref << " sigma=" << sigma);
        CHECK(err < (std::is_same_v<F, float> ? 1e-5 : 5e-8));
    }
    MESSAGE("worst relative difference " << worst);
}

TEST_CASE_TEMPLATE("homogeneous_box_sun_integral edge values", F, float, double) {
    const brume::ray<F> v{brume::vec3<F>(F(-3), F(0), F(0)), brume::vec3<F>(F(1), F(0), F(0))};
    const brume::vec3<F> lo(F(-1)), hi(F(1)), up(F(0), F(1), F(0));
    // Empty segment, no extinction, no light.
    CHECK(brume::homogeneous_box_sun_integral(v, F(3), F(3), lo, hi, F(2), up) == F(0));
    CHECK(brume::homogeneous_box_sun_integral(v, F(3), F(1), lo, hi, F(2), up) == F(0));
    CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, F(0), up) ==
          doctest::Approx(F(2)));
    CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, F(2), brume::vec3<F>(F(0))) ==
          F(0));
    // Lit from +y along the x axis: d = 1 everywhere, so I = e^(−σ)·(1 − e^(−2σ))/σ.
    const F sigma = F(1.5);
    const F expected = std::exp(-sigma) * (F(1) - std::exp(F(-2) * sigma)) / sigma;
    CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, sigma, up) ==
          doctest::Approx(expected).epsilon(std::is_same_v<F, float> ? 1e-6 : 1e-13));
    // Lit from behind (to_light = −x): d(t) = t − 2, so I = ∫ e^(−2σ(t − 2)) dt = (1 − e^(−4σ))/(2σ).
    const brume::vec3<F> back(F(-1), F(0), F(0));
    CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, sigma, back) ==
          doctest::Approx((F(1) - std::exp(F(-4) * sigma)) / (F(2) * sigma))
              .epsilon(std::is_same_v<F, float> ? 1e-6 : 1e-13));
    // Lit from ahead (+x): d(t) = 4 − t, the integrand e^(−σ·2) is constant: I = 2·e^(−2σ).
    const brume::vec3<F> ahead(F(1), F(0), F(0));
    CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, sigma, ahead) ==
          doctest::Approx(F(2) * std::exp(F(-2) * sigma))
              .epsilon(std::is_same_v<F, float> ? 1e-6 : 1e-13));
}

TEST_CASE_TEMPLATE(
    "homogeneous_box_sun_integral of an opaque or infinitely dense medium: the limit, never NaN", F,
    float, double) {
    const brume::vec3<F> lo(F(-1)), hi(F(1));
    const F inf = std::numeric_limits<F>::infinity();
    // Entering through the lit face (lit from −x, the ray along +x from x = −3): d(t) = t − 2,
    // so I = (1 − e^(−4σ))/(2σ) → 1/(2σ) at any σ, as long as the entry's rounding counts as
    // d = 0 (it gave e^(−σ·ε) ≈ 0 at σ = 1e30 for some rays: pixels lost at random).
    const brume::vec3<F> back(F(-1), F(0), F(0));
    for (double y : {0.0, 0.1, 0.3333333, -0.7, 0.91}) {
        for (double z : {0.0, 0.25, -0.6}) {
            CAPTURE(y);
            CAPTURE(z);
            // A slanted view ray whose entry point on the x = −1 face is rounded.
            const brume::vec3<F> o(F(-3), F(y) - F(0.2), F(z) + F(0.1));
            const brume::vec3<F> d = brume::vec3<F>(glm::normalize(glm::dvec3(2.0, 0.2, -0.1)));
            const brume::ray<F> v{o, d};
            const auto s = brume::intersect_box(v, lo, hi);
            REQUIRE(s.hit);
            for (F sigma : {F(1e10), F(1e30), F(3e38)}) {
                const F got = brume::homogeneous_box_sun_integral(v, s.t_enter, s.t_exit, lo, hi,
                                                                  sigma, back);
                // Along the ray the view depth grows by 1 and the light depth by d.x per unit t.
                const double rate = double(sigma) * (1.0 + double(d.x));
                if (rate * 4 < double(std::numeric_limits<F>::max())) {
                    CHECK(double(got) * rate == doctest::Approx(1.0).epsilon(1e-3));
                } else {
                    // σ·distance overflows float: the limit 0, within 1/rate (below float's
                    // smallest normal number), never NaN.
                    CHECK(got >= F(0));
                    CHECK(double(got) <= 1.0 / rate);
                }
            }
        }
    }
    // σt = +inf: 0 everywhere (the view attenuates at once), never NaN; on an empty segment too.
    const brume::ray<F> v{brume::vec3<F>(F(-3), F(0), F(0)), brume::vec3<F>(F(1), F(0), F(0))};
    const brume::vec3<F> up(F(0), F(1), F(0));
    for (const brume::vec3<F>& l : {up, back, brume::vec3<F>(F(1), F(0), F(0))}) {
        CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, inf, l) == F(0));
        CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(2), lo, hi, inf, l) == F(0));
        CHECK(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, F(3e38), l) >= F(0));
        CHECK(std::isfinite(
            double(brume::homogeneous_box_sun_integral(v, F(2), F(4), lo, hi, F(3e38), l))));
    }
}
