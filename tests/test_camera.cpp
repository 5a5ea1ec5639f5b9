// brume::project_to_pixel (brume/camera.hpp) as the inverse of brume::camera_ray: every point of
// a pixel's ray in front of the eye lands on that pixel's centre, the target on the image
// centre at its distance, and a point behind the eye on (−1, −1).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

#include <brume/camera.hpp>

namespace {

template <class F>
brume::pinhole_camera<F> test_camera(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    using V = glm::vec<3, F>;
    const V eye(F(4 * u(rng)), F(4 * u(rng)), F(3 + 2 * u(rng)));
    const V target(F(0.5 * u(rng)), F(0.5 * u(rng)), F(0.5 * u(rng)));
    const V up(F(0.2 * u(rng)), F(1), F(0.2 * u(rng)));
    return {eye, target, up, F(0.2 + 0.6 * (u(rng) + 1))};
}

}  // namespace

TEST_CASE_TEMPLATE("project_to_pixel puts every point of a pixel's ray on that pixel's centre", F,
                   float, double) {
    // The point is given in F: p − eye then carries the rounding of both, ε·(|eye| + |p|), and
    // a pixel spans 2·depth·tan(fov/2)/height of the view, so a point near the eye is
    // ill-conditioned in any type. The bound is that conditioning (times 16, for the frame's
    // normalisations and the divisions) plus a fixed 1e-3 px.
    std::mt19937 rng(2026);
    const double eps = std::numeric_limits<F>::epsilon();
    double worst = 0;  // largest offset over its bound
    for (int k = 0; k < 200; ++k) {
        const brume::pinhole_camera<F> cam = test_camera<F>(rng);
        const int width = 64 + int(rng() % 1024), height = 48 + int(rng() % 768);
        const int x = int(rng() % unsigned(width)), y = int(rng() % unsigned(height));
        const brume::ray<F> r = brume::camera_ray(cam, x, y, width, height);
        const glm::vec<3, F> forward = glm::normalize(cam.target - cam.eye);
        for (F t : {F(0.01), F(1), F(7.5), F(300)}) {
            const glm::vec<3, F> p = r.origin + r.direction * t;
            const glm::vec<3, F> q = brume::project_to_pixel(cam, p, width, height);
            CAPTURE(k);
            CAPTURE(t);
            const double depth = double(t) * double(glm::dot(r.direction, forward));
            const double pixels_per_unit = 0.5 * height / (depth * double(cam.tan_half_fov_y));
            const double bound =
                1e-3 + 16 * eps * (double(glm::length(cam.eye)) + double(glm::length(p))) *
                           pixels_per_unit;
            const double off =
                std::max(std::abs(double(q.x) - (x + 0.5)), std::abs(double(q.y) - (y + 0.5)));
            worst = std::max(worst, off / bound);
            CHECK(off <= bound);
            // Depth along the view direction: t times the ray's cosine to it, positive.
            CHECK(double(q.z) == doctest::Approx(depth).epsilon(1e-5));
            CHECK(q.z > F(0));
        }
    }
    MESSAGE("largest pixel offset: " << worst * 100 << " % of its bound");
}

TEST_CASE_TEMPLATE(
    "project_to_pixel: the target is the image centre, a point behind the eye is nowhere", F, float,
    double) {
    std::mt19937 rng(7);
    for (int k = 0; k < 50; ++k) {
        const brume::pinhole_camera<F> cam = test_camera<F>(rng);
        const glm::vec<3, F> c = brume::project_to_pixel(cam, cam.target, 320, 180);
        CHECK(double(c.x) == doctest::Approx(160.0).epsilon(1e-5));
        CHECK(double(c.y) == doctest::Approx(90.0).epsilon(1e-5));
        CHECK(double(c.z) ==
              doctest::Approx(double(glm::length(cam.target - cam.eye))).epsilon(1e-5));
        // Mirrored through the eye: behind it, no image; and the eye itself, depth 0.
        const glm::vec<3, F> behind =
            brume::project_to_pixel(cam, cam.eye - (cam.target - cam.eye), 320, 180);
        CHECK(behind.x == F(-1));
        CHECK(behind.y == F(-1));
        CHECK(behind.z < F(0));
        const glm::vec<3, F> at_eye = brume::project_to_pixel(cam, cam.eye, 320, 180);
        CHECK(at_eye.x == F(-1));
        CHECK(at_eye.z == F(0));
        const glm::vec<3, F> nan_point(std::numeric_limits<F>::quiet_NaN());
        CHECK(brume::project_to_pixel(cam, nan_point, 320, 180).x == F(-1));
    }
}

TEST_CASE("project_to_pixel: a wrong convention would fail (up and right swapped, y not flipped)") {
    // The top-left pixel's ray must come back to (0.5, 0.5), not to the bottom-left or the
    // top-right corner.
    const brume::pinhole_camera<double> cam{{0, 0.3, 3.2}, {0, 0, 0}, {0, 1, 0}, 0.42};
    const brume::ray<double> r = brume::camera_ray(cam, 0, 0, 96, 64);
    const glm::dvec3 q = brume::project_to_pixel(cam, r.origin + r.direction * 2.0, 96, 64);
    CHECK(q.x == doctest::Approx(0.5).epsilon(1e-9));
    CHECK(q.y == doctest::Approx(0.5).epsilon(1e-9));
    // A point above the view centre is in the upper half of the image (small v).
    const glm::dvec3 above = brume::project_to_pixel(cam, glm::dvec3(0, 0.5, 0), 96, 64);
    CHECK(above.y < 32.0);
    const glm::dvec3 right = brume::project_to_pixel(cam, glm::dvec3(0.5, 0, 0), 96, 64);
    CHECK(right.x > 48.0);
}
