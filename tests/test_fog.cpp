// Exponential height fog: the closed-form optical depth against quadrature and a march, and
// its edge values (include/brume/fog.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include <brume/fog.hpp>

namespace {

using ld = long double;

/// ∫ σ_ref e^(−(y(t) − h)/H) dt by composite Simpson in long double (n even).
ld quadrature(ld oy, ld dy, ld t0, ld t1, ld sigma, ld h, ld H, int n = 20000) {
    if (!(t1 > t0)) return 0;
    const ld step = (t1 - t0) / n;
    auto f = [&](ld t) { return sigma * std::exp(-(oy + t * dy - h) / H); };
    ld s = f(t0) + f(t1);
    for (int i = 1; i < n; ++i) s += f(t0 + i * step) * (i % 2 ? 4 : 2);
    return s * step / 3;
}

template <class F>
brume::ray<F> ray_of(F ox, F oy, F oz, F dx, F dy, F dz) {
    const brume::vec3<F> d = glm::normalize(brume::vec3<F>(dx, dy, dz));
    return {brume::vec3<F>(ox, oy, oz), d};
}

}  // namespace

TEST_CASE_TEMPLATE("exponential_fog_optical_depth matches a long-double quadrature", F, float,
                   double) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    const double tol = std::is_same_v<F, float> ? 4e-6 : 5e-14;
    double worst = 0;
    for (int k = 0; k < 300; ++k) {
        const brume::ray<F> r = ray_of<F>(F(u(rng) * 4 - 2), F(u(rng) * 6 - 3), F(0),
                                          F(u(rng) * 2 - 1), F(u(rng) * 2 - 1), F(u(rng) * 2 - 1));
        const F t0 = F(u(rng) * 2), t1 = F(t0 + u(rng) * 8);
        const brume::exponential_fog<F> fog{F(0.1 + u(rng) * 3), F(u(rng) * 2 - 1),
                                            F(0.2 + u(rng) * 3)};
        const ld ref = quadrature(r.origin.y, r.direction.y, t0, t1, fog.sigma_ref, fog.ref_height,
                                  fog.scale_height);
        const F got = brume::exponential_fog_optical_depth(r, t0, t1, fog);
        const double rel = double(std::fabs(ld(got) - ref) / ref);
        worst = std::max(worst, rel);
        INFO("k=" << k << " got=" << got << " ref=" << double(ref));
        REQUIRE(rel < tol);
    }
    MESSAGE("worst relative error " << worst);
}

TEST_CASE_TEMPLATE("the fog's closed form agrees with a midpoint march of its density", F, float,
                   double) {
    const brume::ray<F> r = ray_of<F>(F(0), F(-1), F(0), F(0.6), F(0.8), F(0));
    const brume::exponential_fog<F> fog{F(2), F(0), F(0.5)};
    const F t0 = F(0.25), t1 = F(4);
    const int n = 100000;
    double marched = 0;  // in double: the march's own rounding is not under test
    for (int i = 0; i < n; ++i) {
        const double t = t0 + (i + 0.5) * (double(t1) - t0) / n;
        marched += 2 * std::exp(-(-1 + t * double(r.direction.y)) / 0.5) * (double(t1) - t0) / n;
    }
    const F closed = brume::exponential_fog_optical_depth(r, t0, t1, fog);
    // The midpoint rule's error ~ Δ³/(24 n²)·max|f''| ≈ 2e-8 relative here.
    CHECK(std::fabs(double(closed) - marched) / marched < (std::is_same_v<F, float> ? 1e-5 : 1e-7));
}

TEST_CASE_TEMPLATE("fog edge values: empty segments, no fog, level and unbounded rays", F, float,
                   double) {
    const F inf = std::numeric_limits<F>::infinity();
    const brume::exponential_fog<F> fog{F(0.5), F(1), F(2)};
    const brume::ray<F> level = ray_of<F>(F(0), F(3), F(0), F(1), F(0), F(0));
    const brume::ray<F> up = ray_of<F>(F(0), F(3), F(0), F(0), F(1), F(0));
    const brume::ray<F> down = ray_of<F>(F(0), F(3), F(0), F(0), F(-1), F(0));
    // Δ ≤ 0 is an empty segment.
    CHECK(brume::exponential_fog_optical_depth(level, F(5), F(5), fog) == F(0));
    CHECK(brume::exponential_fog_optical_depth(level, F(5), F(1), fog) == F(0));
    // No fog is no fog, also on an infinite segment (not 0·inf).
    CHECK(brume::exponential_fog_optical_depth(
              level, F(0), inf, brume::exponential_fog<F>{F(0), F(1), F(2)}) == F(0));
    // A level ray sees the constant density σ(y)·Δ.
    const F expected_level = F(0.5) * std::exp(F(-1)) * F(10);  // y = 3: (3 − 1)/2 = 1
    CHECK(brume::exponential_fog_optical_depth(level, F(0), F(10), fog) ==
          doctest::Approx(expected_level).epsilon(1e-6));
    // Looking up forever: σ(y0)·H/d_y, finite.
    CHECK(brume::exponential_fog_optical_depth(up, F(0), inf, fog) ==
          doctest::Approx(F(0.5) * std::exp(F(-1)) * F(2)).epsilon(1e-6));
    // Looking down forever: the capped density gives a finite, huge τ (transmittance 0).
    const F deep = brume::exponential_fog_optical_depth(down, F(0), inf, fog);
    CHECK(std::isfinite(deep));
    CHECK(std::exp(-deep) == F(0));
    // A scale height ≤ 0 or NaN is a sheet, never NaN.
    for (F h : {F(0), F(-1), std::numeric_limits<F>::quiet_NaN()}) {
        const F t = brume::exponential_fog_optical_depth(level, F(0), F(10),
                                                         brume::exponential_fog<F>{F(1), F(0), h});
        CHECK(!std::isnan(t));
        CHECK(t >= F(0));
    }
}

TEST_CASE_TEMPLATE(
    "a direction one or two ulps off unit length changes the fog's depth by as many ulps", F, float,
    double) {
    const F eps = std::numeric_limits<F>::epsilon();
    const brume::exponential_fog<F> fog{F(0.7), F(0.5), F(1.5)};
    for (const brume::ray<F>& r : {ray_of<F>(F(0), F(-1), F(0), F(0.6), F(0.8), F(0)),
                                   ray_of<F>(F(1), F(2), F(0), F(0.3), F(-0.9), F(0.2))}) {
        const F exact = brume::exponential_fog_optical_depth(r, F(0), F(3), fog);
        for (F scale : {F(1) + eps, F(1) + 2 * eps, F(1) - eps / 2, F(1) - eps}) {
            const brume::ray<F> off{r.origin, r.direction * scale};
            const F got = brume::exponential_fog_optical_depth(off, F(0), F(3), fog);
            CHECK(std::isfinite(got));
            CHECK(std::fabs(got - exact) <= 8 * eps * exact);
        }
    }
}
