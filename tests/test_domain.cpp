// Domains are enforced: every kernel that takes a cosine, a unit vector or a [0, 1] variate
// clamps it, so that inputs rounded one or two ulp outside the domain (a cosine computed as the
// dot product of two normalised float vectors can be 1 + 1 ulp) give the value at the domain's
// edge, never NaN or a wrong peak. And each kernel's documented behaviour outside its domain
// (NaN, negative temperatures and coefficients, infinities) holds, in float and double.
#include <doctest/doctest.h>

#include <brume/brume.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

template <class F>
F nan() {
    return std::numeric_limits<F>::quiet_NaN();
}
template <class F>
F inf() {
    return std::numeric_limits<F>::infinity();
}

/// x moved `n` representable values toward `to`.
template <class F>
F ulps(F x, int n, F to) {
    for (int k = 0; k < n; ++k) x = std::nextafter(x, to);
    return x;
}

/// The values one and two ulp outside [lo, hi] on each side.
template <class F>
std::vector<F> just_outside(F lo, F hi) {
    return {ulps(lo, 1, -inf<F>()), ulps(lo, 2, -inf<F>()), ulps(hi, 1, inf<F>()),
            ulps(hi, 2, inf<F>())};
}

/// Bitwise equality (so −0 vs +0 and NaN count as different).
template <class F>
bool same(F a, F b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}
template <class F>
bool same(const glm::vec<3, F>& a, const glm::vec<3, F>& b) {
    return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
template <class F>
bool finite(const glm::vec<3, F>& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

template <class F>
const std::vector<F>& asymmetries() {
    static const std::vector<F> g{F(-0.9999), F(-0.9), F(-0.3),  F(0),      F(0.2),   F(0.5),
                                  F(0.9),     F(0.99), F(0.999), F(0.9995), F(0.9999)};
    return g;
}

}  // namespace

// ---- cosines and asymmetry -----------------------------------------------------------------

TEST_CASE_TEMPLATE("hg_phase at a cosine one or two ulp outside [-1, 1] is its value at the edge",
                   F, float, double) {
    for (F g : asymmetries<F>()) {
        for (F c : just_outside(F(-1), F(1))) {
            const F edge = c > F(0) ? F(1) : F(-1);
            INFO("g = ", g, ", cos_theta = ", c);
            CHECK(same(brume::hg_phase(c, g), brume::hg_phase(edge, g)));
        }
    }
    // The unclamped stable form at cosθ = 1 + 1 ulp: the base (1 − g)² + 2g(1 − cosθ) loses
    // 2g·ulp(1), which at g = 0.9995 (float) is 95 % of (1 − g)², a peak 95× too high, and at
    // g = 0.9999 is larger than it (NaN). The clamped kernel gives the true peak.
    if constexpr (std::is_same_v<F, float>) {
        const F c = std::nextafter(F(1), F(2));
        for (F g : {F(0.9995), F(0.9999)}) {
            const F one_minus_g = F(1) - g;
            const F base = one_minus_g * one_minus_g + F(2) * g * (F(1) - c);
            const F unclamped =
                F(0.0795774715) * one_minus_g * (F(1) + g) / (base * std::sqrt(base));
            const F peak = brume::hg_phase(F(1), g);
            INFO("g = ", g, ": unclamped ", unclamped, ", peak ", peak);
            CHECK(!(std::fabs(unclamped - peak) < F(0.5) * peak));  // NaN or far off
            CHECK(brume::hg_phase(c, g) == peak);
        }
    }
}

TEST_CASE_TEMPLATE("hg_phase of the dot product of two normalised vectors stays at the true peak",
                   F, float, double) {
    // Normalised random vectors whose rounded self dot product exceeds 1: the typical upstream
    // cosine of 1 + ulp.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> d(-1, 1);
    int above = 0;
    for (int k = 0; k < 20000 && above < 20; ++k) {
        const glm::vec<3, F> v = glm::normalize(glm::vec<3, F>(F(d(rng)), F(d(rng)), F(d(rng))));
        const F c = glm::dot(v, v);
        if (!(c > F(1))) continue;
        ++above;
        for (F g : {F(0.9), F(0.9995), F(0.9999)}) {
            INFO("cos_theta = ", c, ", g = ", g);
            const F p = brume::hg_phase(c, g);
            CHECK(std::isfinite(p));
            CHECK(p == brume::hg_phase(F(1), g));
            CHECK(brume::dual_lobe_hg_phase(c, g, F(-0.3), F(0.25)) ==
                  brume::dual_lobe_hg_phase(F(1), g, F(-0.3), F(0.25)));
        }
    }
    CHECK(above > 0);  // the sample did contain such cosines
}

TEST_CASE_TEMPLATE("hg_phase at g one or two ulp outside (-1, 1) is the narrowest finite lobe", F,
                   float, double) {
    const F g_max = brume::largest_below_one<F>();
    CHECK(g_max < F(1));
    CHECK(std::nextafter(g_max, F(2)) == F(1));
    for (F g : {F(1), ulps(F(1), 1, F(2)), ulps(F(1), 2, F(2)), F(-1), ulps(F(-1), 1, F(-2)),
                ulps(F(-1), 2, F(-2)), inf<F>(), -inf<F>()}) {
        const F edge = g > F(0) ? g_max : -g_max;
        for (F c : {F(-1), F(-0.5), F(0), F(0.5), F(1)}) {
            INFO("g = ", g, ", cos_theta = ", c);
            const F p = brume::hg_phase(c, g);
            CHECK(std::isfinite(p));
            CHECK(p >= F(0));
            CHECK(same(p, brume::hg_phase(c, edge)));
        }
    }
    // The lobe at g_max is finite at its peak, and the clamped g = 1 is far narrower than any
    // g in the sampled domain.
    CHECK(std::isfinite(brume::hg_phase(F(1), g_max)));
    CHECK(brume::hg_phase(F(1), F(1)) > F(1e6) * brume::hg_phase(F(1), F(0.9999)));
}

TEST_CASE_TEMPLATE("dual_lobe_hg_phase clamps its cosine, its asymmetries and its blend", F, float,
                   double) {
    for (F c : just_outside(F(-1), F(1))) {
        const F edge = c > F(0) ? F(1) : F(-1);
        CHECK(same(brume::dual_lobe_hg_phase(c, F(0.9999), F(-0.5), F(0.3)),
                   brume::dual_lobe_hg_phase(edge, F(0.9999), F(-0.5), F(0.3))));
    }
    for (F w : just_outside(F(0), F(1))) {
        const F edge = w > F(0.5) ? F(1) : F(0);
        INFO("blend = ", w);
        CHECK(same(brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.5), w),
                   brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.5), edge)));
    }
    CHECK(same(brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.5), F(2)),
               brume::hg_phase(F(0.3), F(-0.5))));
    CHECK(same(brume::dual_lobe_hg_phase(F(0.3), F(0.8), F(-0.5), F(-1)),
               brume::hg_phase(F(0.3), F(0.8))));
    CHECK(std::isfinite(brume::dual_lobe_hg_phase(F(1), F(1), F(-1), F(0.5))));
}

TEST_CASE_TEMPLATE("sample_hg at u or g one or two ulp outside the domain is its value at the edge",
                   F, float, double) {
    const F g_max = brume::largest_below_one<F>();
    for (F g : asymmetries<F>()) {
        for (F u : just_outside(F(0), F(1))) {
            const F edge = u > F(0.5) ? F(1) : F(0);
            INFO("g = ", g, ", u = ", u);
            CHECK(same(brume::sample_hg(g, u), brume::sample_hg(g, edge)));
        }
    }
    for (F g : {F(1), ulps(F(1), 1, F(2)), ulps(F(1), 2, F(2)), F(-1), ulps(F(-1), 1, F(-2)),
                ulps(F(-1), 2, F(-2))}) {
        const F edge = g > F(0) ? g_max : -g_max;
        for (F u : {F(0), F(0.25), F(0.5), F(0.75), F(1)}) {
            INFO("g = ", g, ", u = ", u);
            const F c = brume::sample_hg(g, u);
            CHECK(c >= F(-1));
            CHECK(c <= F(1));
            CHECK(same(c, brume::sample_hg(edge, u)));
        }
    }
}

TEST_CASE_TEMPLATE("direction_from_cos_theta clamps cos_theta and u and tolerates a near-unit axis",
                   F, float, double) {
    using V = glm::vec<3, F>;
    const std::vector<V> axes{V(0, 0, 1), V(0, 0, -1), V(1, 0, 0),
                              glm::normalize(V(F(0.3), F(-0.4), F(0.8))),
                              glm::normalize(V(F(-0.2), F(0.1), F(-0.97)))};
    for (const V& axis : axes) {
        for (F c : just_outside(F(-1), F(1))) {
            const F edge = c > F(0) ? F(1) : F(-1);
            INFO("cos_theta = ", c);
            const V d = brume::direction_from_cos_theta(axis, c, F(0.3));
            CHECK(finite(d));
            CHECK(same(d, brume::direction_from_cos_theta(axis, edge, F(0.3))));
        }
        for (F u : just_outside(F(0), F(1))) {
            const F edge = u > F(0.5) ? F(1) : F(0);
            INFO("u = ", u);
            CHECK(same(brume::direction_from_cos_theta(axis, F(0.2), u),
                       brume::direction_from_cos_theta(axis, F(0.2), edge)));
        }
        // An axis one or two ulp longer or shorter than unit: a result off unit length by
        // about as much, never NaN.
        for (int n : {1, 2}) {
            for (F scale : {F(1) + F(n) * std::numeric_limits<F>::epsilon(),
                            F(1) - F(n) * std::numeric_limits<F>::epsilon() / F(2)}) {
                const V a = axis * scale;
                for (F c : {F(-1), F(0), F(0.5), F(1)}) {
                    const V d = brume::direction_from_cos_theta(a, c, F(0.7));
                    INFO("scale = ", scale, ", cos_theta = ", c);
                    CHECK(finite(d));
                    CHECK(std::fabs(glm::length(d) - F(1)) <=
                          F(8) * std::numeric_limits<F>::epsilon());
                }
            }
        }
    }
}

// ---- NaN and other outside-domain inputs ------------------------------------------------------

TEST_CASE_TEMPLATE("phase kernels give their documented values for NaN arguments", F, float,
                   double) {
    const F q = nan<F>();
    for (F g : asymmetries<F>()) {
        INFO("g = ", g);
        CHECK(same(brume::hg_phase(q, g), brume::hg_phase(F(-1), g)));   // NaN cosθ: −1
        CHECK(same(brume::sample_hg(g, q), brume::sample_hg(g, F(0))));  // NaN u: 0
    }
    for (F c : {F(-1), F(0), F(0.7), F(1)}) {
        CHECK(brume::hg_phase(c, q) == brume::isotropic_phase<F>());  // NaN g: isotropic
        CHECK(same(brume::dual_lobe_hg_phase(c, F(0.8), F(-0.4), q), brume::hg_phase(c, F(0.8))));
    }
    for (F u : {F(0), F(0.25), F(0.5), F(1)})
        CHECK(same(brume::sample_hg(q, u), brume::sample_hg(F(0), u)));  // isotropic: 2u − 1
    const glm::vec<3, F> axis(0, 0, 1);
    CHECK(same(brume::direction_from_cos_theta(axis, q, F(0.4)),
               brume::direction_from_cos_theta(axis, F(-1), F(0.4))));
    CHECK(same(brume::direction_from_cos_theta(axis, F(0.5), q),
               brume::direction_from_cos_theta(axis, F(0.5), F(0))));
}

TEST_CASE_TEMPLATE("emission kernels: NaN, negative and infinite temperatures give defined values",
                   F, float, double) {
    for (F lambda : {F(360), F(550), F(830), F(1e4)}) {
        INFO("lambda = ", lambda);
        CHECK(brume::planck(lambda, nan<F>()) == F(0));
        CHECK(brume::planck(lambda, F(-300)) == F(0));
        CHECK(brume::planck(lambda, -inf<F>()) == F(0));
        const F hot = brume::planck(lambda, inf<F>());
        CHECK(std::isfinite(hot));
        CHECK(same(hot, brume::planck(lambda, F(1e20))));
    }
    // The wavelength is clamped to [1, 5e7] nm: finite everywhere, NaN treated as 1 nm.
    for (F t : {F(1), F(1500), F(6500), F(1e7), F(1e20)}) {
        INFO("T = ", t);
        CHECK(same(brume::planck(nan<F>(), t), brume::planck(F(1), t)));
        CHECK(same(brume::planck(F(0), t), brume::planck(F(1), t)));
        CHECK(same(brume::planck(F(-5), t), brume::planck(F(1), t)));
        CHECK(same(brume::planck(F(1e9), t), brume::planck(F(5e7), t)));
        CHECK(std::isfinite(brume::planck(F(1), t)));
    }
    // Colour: NaN and T ≤ 0 give the T → 0 limit; +inf the 1e20 K colour.
    const auto cold = brume::blackbody_rgb(F(1e-3));
    CHECK(finite(cold));
    CHECK(same(brume::blackbody_rgb(nan<F>()), cold));
    CHECK(same(brume::blackbody_rgb(F(-1)), cold));
    CHECK(same(brume::blackbody_xyz(nan<F>()), brume::blackbody_xyz(F(0))));
    CHECK(finite(brume::blackbody_rgb(inf<F>())));
    CHECK(same(brume::blackbody_xyz(inf<F>()), brume::blackbody_xyz(F(1e20))));
    CHECK(brume::blackbody_luminance(nan<F>()) == F(0));
    CHECK(brume::blackbody_luminance(F(-1000)) == F(0));
    CHECK(std::isfinite(brume::blackbody_luminance(inf<F>())));

    // The LUT and the density remap: NaN gives an end entry / kelvin_lo, never a NaN index.
    const auto lut = brume::build_blackbody_lut<F>(8, F(1000), F(8000));
    auto fetch = [&](int k) { return lut.at(std::size_t(k)); };
    CHECK(same(brume::lut_lookup(nan<F>(), F(1000), F(8000), 8, fetch), lut.front()));
    CHECK(same(brume::lut_lookup(F(3000), nan<F>(), F(8000), 8, fetch), lut.back()));
    CHECK(brume::density_to_temperature(nan<F>(), F(0), F(1), F(500), F(2500)) == F(500));
    CHECK(brume::density_to_temperature(F(0.5), F(0), nan<F>(), F(500), F(2500)) == F(2500));
}

TEST_CASE_TEMPLATE("transmittance and medium kernels: negative and NaN coefficients are empty", F,
                   float, double) {
    const F q = nan<F>();
    for (F bad : {F(-1), -inf<F>(), q, F(-0.0)}) {
        INFO("bad = ", bad);
        CHECK(same(brume::optical_depth(bad, F(2)), F(0)));
        CHECK(same(brume::optical_depth(F(2), bad), F(0)));
        CHECK(brume::transmittance(bad, F(2)) == F(1));
        CHECK(brume::transmittance(F(2), bad) == F(1));
        CHECK(brume::accumulate_optical_depth(F(0.5), bad, F(1)) == F(0.5));
    }
    CHECK(brume::optical_depth(inf<F>(), F(0)) == F(0));
    CHECK(brume::optical_depth(inf<F>(), F(1)) == inf<F>());
    CHECK(brume::transmittance(inf<F>(), F(1)) == F(0));
    // extinction is the plain sum outside the domain, as documented.
    CHECK(brume::extinction(F(-1), F(0.25)) == F(-0.75));
    CHECK(std::isnan(brume::extinction(q, F(1))));
    // transmittance_from_optical_depth is not clamped (documented): negative τ gives > 1.
    CHECK(brume::transmittance_from_optical_depth(F(-1)) > F(1));

    // The albedo stays in [0, 1].
    CHECK(brume::single_scatter_albedo(F(1) + std::numeric_limits<F>::epsilon(), F(1)) == F(1));
    CHECK(brume::single_scatter_albedo(F(3), F(1)) == F(1));
    CHECK(brume::single_scatter_albedo(F(-1), F(1)) == F(0));
    CHECK(brume::single_scatter_albedo(q, F(1)) == F(0));
    CHECK(brume::single_scatter_albedo(F(1), q) == F(0));
    CHECK(brume::single_scatter_albedo(F(1), F(-2)) == F(0));
    CHECK(brume::single_scatter_albedo(inf<F>(), inf<F>()) == F(0));
    using C = brume::coefficients<F>;
    CHECK(brume::single_scatter_albedo(C{F(-0.5), F(1)}) == F(1));
    CHECK(brume::single_scatter_albedo(C{F(-1), F(1)}) == F(1));
    CHECK(brume::single_scatter_albedo(C{F(-2), F(1)}) == F(0));
    CHECK(brume::single_scatter_albedo(C{q, F(1)}) == F(0));
    CHECK(brume::single_scatter_albedo(C{F(1), q}) == F(0));
    CHECK(brume::single_scatter_albedo(C{F(1), F(-1)}) == F(0));
    CHECK(brume::single_scatter_albedo(C{inf<F>(), inf<F>()}) == F(0));
    // NaN passes through the exp helpers natively (documented).
    CHECK(std::isnan(brume::one_minus_exp(q)));
    CHECK(std::isnan(brume::one_minus_exp_over_x(q)));
}

TEST_CASE_TEMPLATE("intersect_box misses for any NaN input component and for an inverted box", F,
                   float, double) {
    using V = glm::vec<3, F>;
    const brume::ray<F> good{V(F(0.1), F(0.2), F(-3)), glm::normalize(V(F(0.01), F(0.02), F(1)))};
    REQUIRE(brume::intersect_box(good, V(-1), V(1)).hit);
    for (int axis = 0; axis < 3; ++axis) {
        INFO("axis ", axis);
        brume::ray<F> r = good;
        r.origin[axis] = nan<F>();
        CHECK(!brume::intersect_box(r, V(-1), V(1)).hit);
        r = good;
        r.direction[axis] = nan<F>();
        CHECK(!brume::intersect_box(r, V(-1), V(1)).hit);
        V lo(-1), hi(1);
        lo[axis] = nan<F>();
        CHECK(!brume::intersect_box(good, lo, V(1)).hit);
        hi[axis] = nan<F>();
        CHECK(!brume::intersect_box(good, V(-1), hi).hit);
        lo = V(-1);
        hi = V(1);
        lo[axis] = F(0.5);
        hi[axis] = F(-0.5);
        CHECK(!brume::intersect_box(good, lo, hi).hit);
    }
}

TEST_CASE_TEMPLATE("noise kernels are finite for NaN, infinite and huge coordinates", F, float,
                   double) {
    using V = glm::vec<3, F>;
    const F limit = F(1073741824.0);
    for (F bad : {nan<F>(), inf<F>(), -inf<F>(), F(1e20), F(-1e30)}) {
        INFO("bad = ", bad);
        const F n = brume::value_noise<F>(V(bad, F(0.25), F(-0.5)));
        CHECK(n >= F(0));
        CHECK(n < F(1));
        const F edge = bad > F(0) ? limit : -limit;  // NaN: −2^30
        CHECK(same(n, brume::value_noise<F>(V(edge, F(0.25), F(-0.5)))));
        CHECK(brume::cloud_density<F>(V(F(0.1), bad, F(0.2))) == F(0));
    }
    CHECK(brume::cloud_density<F>(V(nan<F>())) == F(0));
}

TEST_CASE_TEMPLATE("a degenerate camera gives a NaN direction natively, as documented", F, float,
                   double) {
    using V = glm::vec<3, F>;
    const brume::pinhole_camera<F> same_point{V(1, 2, 3), V(1, 2, 3), V(0, 1, 0), F(0.5)};
    CHECK(std::isnan(brume::camera_ray(same_point, 3, 4, 16, 16).direction.x));
    const brume::pinhole_camera<F> up_along_view{V(0, 0, 3), V(0, 0, 0), V(0, 0, 1), F(0.5)};
    CHECK(std::isnan(brume::camera_ray(up_along_view, 3, 4, 16, 16).direction.x));
    // Pixels outside the image extrapolate the projection and stay unit length.
    const brume::pinhole_camera<F> ok{V(0, 0, 3), V(0, 0, 0), V(0, 1, 0), F(0.5)};
    const auto r = brume::camera_ray(ok, -5, 40, 16, 16);
    CHECK(std::fabs(glm::length(r.direction) - F(1)) <= F(4) * std::numeric_limits<F>::epsilon());
}

// ---- deduction like GLM ---------------------------------------------------------------------

TEST_CASE("vector and uint arguments deduce like GLM and give the explicit forms' results") {
    CHECK(brume::hash_pcg(5u) == brume::hash_pcg<float>(5u));
    CHECK(brume::hash_pcg(5u) == brume::hash_pcg<double>(5u));
    CHECK(brume::hash_lattice(1, -2, 3) == brume::hash_lattice<double>(1, -2, 3));
    CHECK(brume::lattice_value(1, -2, 3) == brume::lattice_value<float>(1, -2, 3));
    static_assert(std::is_same_v<decltype(brume::lattice_value(1, 2, 3)), float>);

    const glm::vec3 p{0.3f, -1.7f, 2.25f};
    const glm::dvec3 pd{0.3, -1.7, 2.25};
    static_assert(std::is_same_v<decltype(brume::value_noise(p)), float>);
    static_assert(std::is_same_v<decltype(brume::value_noise(pd)), double>);
    static_assert(
        std::is_same_v<decltype(brume::cloud_density(glm::vec3{0.1f, 0.2f, 0.3f})), float>);
    CHECK(same(brume::value_noise(p), brume::value_noise<float>(p)));
    CHECK(same(brume::value_noise(pd), brume::value_noise<double>(pd)));
    CHECK(same(brume::value_noise(glm::vec3{0.1f, 0.2f, 0.3f}),
               brume::value_noise<float>(glm::vec3{0.1f, 0.2f, 0.3f})));
    CHECK(same(brume::fbm_noise(p, 3), brume::fbm_noise<float>(p, 3)));
    CHECK(same(brume::fbm_noise(pd, 3), brume::fbm_noise<double>(pd, 3)));
    CHECK(same(brume::cloud_density(p * 0.2f), brume::cloud_density<float>(p * 0.2f)));
    CHECK(same(brume::cloud_density(pd * 0.2), brume::cloud_density<double>(pd * 0.2)));
}

static_assert(brume::scalar<float>);
static_assert(brume::scalar<double>);
static_assert(!brume::scalar<int>);
static_assert(brume::vec3_of_scalar<glm::vec3> && brume::vec3_of_scalar<glm::dvec3>);
static_assert(!brume::vec3_of_scalar<glm::vec2> && !brume::vec3_of_scalar<glm::ivec3> &&
              !brume::vec3_of_scalar<float>);
