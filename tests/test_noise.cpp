// Integer-hash value noise, the procedural cloud and the pinhole camera.
#include <doctest/doctest.h>

#include <brume/camera.hpp>
#include <brume/noise.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <unordered_set>

TEST_CASE("hash_pcg is a bijection with strong avalanche") {
    // Distinct inputs give distinct outputs (it is a permutation of uint32): no collision
    // among 2^20 consecutive inputs.
    std::unordered_set<std::uint32_t> seen;
    for (std::uint32_t v = 0; v < (1u << 20); ++v) seen.insert(brume::hash_pcg<float>(v));
    CHECK(seen.size() == (1u << 20));
    // Flipping one input bit flips about half the output bits on average (16 of 32).
    double flips = 0;
    int count = 0;
    for (std::uint32_t v = 1; v < 4096; v += 3) {
        for (int b = 0; b < 32; ++b) {
            flips +=
                std::popcount(brume::hash_pcg<float>(v) ^ brume::hash_pcg<float>(v ^ (1u << b)));
            ++count;
        }
    }
    CHECK(flips / count == doctest::Approx(16.0).epsilon(0.03));
    // Regression values (the hash is part of the shader interface: changing it changes images).
    CHECK(brume::hash_pcg<float>(0u) == 129708002u);
    CHECK(brume::hash_pcg<float>(1u) == 2831084092u);
    CHECK(brume::hash_pcg<double>(1u) == brume::hash_pcg<float>(1u));
}

TEST_CASE_TEMPLATE("lattice values are exact multiples of 2^-24 below one", F, float, double) {
    for (int x = -5; x <= 5; ++x) {
        for (int y = -5; y <= 5; ++y) {
            F v = brume::lattice_value<F>(x, y, 3);
            CHECK(v >= F(0));
            CHECK(v < F(1));
            CHECK(std::ldexp(double(v), 24) == std::floor(std::ldexp(double(v), 24)));
        }
    }
    // Float and double read the same lattice.
    CHECK(double(brume::lattice_value<float>(7, -2, 11)) ==
          brume::lattice_value<double>(7, -2, 11));
}

TEST_CASE_TEMPLATE("value noise interpolates the lattice and is continuous across cells", F, float,
                   double) {
    using V = glm::vec<3, F>;
    // At lattice points it equals the lattice value.
    CHECK(brume::value_noise<F>(V(F(2), F(-3), F(5))) == brume::lattice_value<F>(2, -3, 5));
    // Across a cell face the value changes by O(step): sample just below and above x = 1.
    for (F y : {F(0.2), F(0.7)}) {
        F below = brume::value_noise<F>(V(F(1) - F(1e-3), y, F(0.4)));
        F above = brume::value_noise<F>(V(F(1) + F(1e-3), y, F(0.4)));
        CHECK(std::abs(double(above - below)) < 1e-2);
    }
    // Range.
    for (int i = 0; i < 1000; ++i) {
        V p(F(0.37) * F(i) - F(100), F(0.11) * F(i), F(-0.23) * F(i));
        F n = brume::value_noise<F>(p);
        CHECK(n >= F(0));
        CHECK(n < F(1));
        F f = brume::fbm_noise<F>(p, 4);
        CHECK(f >= F(0));
        CHECK(f < F(1));
    }
}

TEST_CASE_TEMPLATE("the procedural cloud is non-negative, zero far away and dense at its core", F,
                   float, double) {
    using V = glm::vec<3, F>;
    int inside = 0;
    for (int i = 0; i < 2000; ++i) {
        V p(F(std::sin(i * 1.1)), F(std::cos(i * 0.7)), F(std::sin(i * 0.3)));
        F d = brume::cloud_density<F>(p * F(1.6));
        CHECK(d >= F(0));
        CHECK(std::isfinite(double(d)));
        if (d > F(0)) ++inside;
        // Beyond |p| = 1.4 the carving term exceeds every fbm value: 0.9·(1.4 − 0.55) + 0.3 > 1.
        if (glm::length(p * F(1.6)) > F(1.4)) CHECK(d == F(0));
    }
    CHECK(inside > 20);  // 69 of the 2000 points lie in the cloud
    CHECK(brume::cloud_density<F>(V(F(0))) > F(0.5));
}

TEST_CASE_TEMPLATE("camera rays are unit length and span the field of view symmetrically", F, float,
                   double) {
    using V = glm::vec<3, F>;
    brume::pinhole_camera<F> cam{V(F(0), F(0), F(-3)), V(F(0)), V(F(0), F(1), F(0)), F(0.5)};
    // The centre of a 33×33 image looks at the target.
    auto centre = brume::camera_ray(cam, 16, 16, 33, 33);
    CHECK(centre.direction.z == doctest::Approx(1.0));
    CHECK(std::abs(double(centre.direction.x)) < 1e-6);
    auto top_left = brume::camera_ray(cam, 0, 0, 64, 32);
    auto bottom_right = brume::camera_ray(cam, 63, 31, 64, 32);
    CHECK(glm::length(top_left.direction) == doctest::Approx(1.0));
    // Right-handed: screen right is forward × up, here −x (the camera looks along +z).
    CHECK(top_left.direction.x > F(0));  // left
    CHECK(top_left.direction.y > F(0));  // up: pixel rows go down
    CHECK(top_left.direction.x == doctest::Approx(-bottom_right.direction.x));
    CHECK(top_left.direction.y == doctest::Approx(-bottom_right.direction.y));
    // Vertical half-angle: the pixel-centre ray of the top row is within one pixel of tan = 0.5.
    CHECK(double(top_left.direction.y / top_left.direction.z) ==
          doctest::Approx(0.5 * 31.0 / 32.0));
    CHECK(double(top_left.direction.x / top_left.direction.z) ==
          doctest::Approx(0.5 * 2.0 * 63.0 / 64.0));
}

TEST_CASE_TEMPLATE("fbm_noise takes fewer than one octave as one, and its weights sum exactly", F,
                   float, double) {
    const brume::vec3<F> p(F(0.3), F(-1.7), F(2.2));
    CHECK(brume::fbm_noise(p, 0) == brume::fbm_noise(p, 1));
    CHECK(brume::fbm_noise(p, -5) == brume::fbm_noise(p, 1));
    CHECK(brume::fbm_noise(p, 1) == brume::value_noise(p));  // one octave: 0.5·v / 0.5
    // Two octaves by hand: (0.5·v(p) + 0.25·v(2p + shift)) / 0.75.
    const brume::vec3<F> q = p * F(2) + brume::vec3<F>(F(17.13), F(-3.71), F(9.29));
    CHECK(brume::fbm_noise(p, 2) ==
          (F(0.5) * brume::value_noise(p) + F(0.25) * brume::value_noise(q)) / F(0.75));
}
