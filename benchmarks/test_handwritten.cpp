// The hand-written baseline of the march benchmark computes the kernels' images bit for bit,
// so the benchmark's ratio compares the same arithmetic (benchmarks/handwritten.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "handwritten.hpp"

namespace {

template <class F>
std::size_t differing(const brume_bench::image<F>& a, const brume_bench::image<F>& b) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(F)) != 0;
    return n;
}

}  // namespace

TEST_CASE_TEMPLATE("the hand-written march gives the kernels' image bit for bit", F, float,
                   double) {
    const brume_bench::cloud_scene<F> scene = brume_bench::bench_scene<F>();
    for (brume_bench::field f : {brume_bench::field::cloud, brume_bench::field::sphere}) {
        INFO((f == brume_bench::field::cloud ? "cloud" : "sphere"));
        const auto kernel = brume_bench::kernel_image<F>(scene, f, 24, 16);
        const auto hand = brume_bench::hand_image<F>(scene, f, 24, 16);
        const auto hand_flat = brume_bench::hand_image<F>(scene, f, 24, 16, true);
        REQUIRE(kernel.size() == hand.size());
        REQUIRE(kernel.size() == hand_flat.size());
        CHECK(differing(kernel, hand) == 0);
        CHECK(differing(kernel, hand_flat) == 0);
        // The image is not trivial: some pixels are lit, some opaque, some clear.
        F brightest = F(0), least_t = F(1);
        for (std::size_t k = 0; k < kernel.size(); k += 4) {
            brightest = std::max(brightest, kernel[k]);
            least_t = std::min(least_t, kernel[k + 3]);
        }
        CHECK(brightest > F(0.1));
        CHECK(least_t < F(0.2));
        CHECK(kernel[3] == F(1));  // the corner pixel misses the density
    }
}

TEST_CASE("the identity check sees a one-ulp change") {
    const brume_bench::cloud_scene<float> scene = brume_bench::bench_scene<float>();
    brume_bench::cloud_scene<float> moved = scene;
    moved.medium.sigma_s = std::nextafter(scene.medium.sigma_s, 10.0f);
    const auto a = brume_bench::kernel_image<float>(scene, brume_bench::field::cloud, 24, 16);
    const auto b = brume_bench::hand_image<float>(moved, brume_bench::field::cloud, 24, 16);
    const auto c = brume_bench::hand_image<float>(moved, brume_bench::field::cloud, 24, 16, true);
    CHECK(differing(a, b) > 0);
    CHECK(differing(a, c) > 0);
}
