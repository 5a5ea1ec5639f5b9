// brume/grid.hpp natively: texel-centre addressing, linearity between centres, clamp to edge,
// one-voxel axes, and dense_grid_view's fetch layout and filtered sampling, in float and double.
#include <doctest/doctest.h>

#include <brume/grid.hpp>

#include <cmath>
#include <limits>
#include <vector>

namespace {

/// A grid of nx × ny × nz values v(i, j, k) = 1 + i² + 2j + 3k² (not trilinear), x fastest.
template <class F>
std::vector<F> make_values(int nx, int ny, int nz) {
    std::vector<F> v;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) v.push_back(F(1 + i * i + 2 * j + 3 * k * k));
    return v;
}

template <class F>
struct fixture {
    int nx = 4, ny = 2, nz = 8;
    std::vector<F> values = make_values<F>(nx, ny, nz);
    brume::dense_grid_view<F> view{values.data(), nx, ny, nz};
    glm::vec<3, F> lo{F(-1), F(0), F(2)}, hi{F(1), F(4), F(10)};  // voxels 0.5 × 2 × 1
    F value(int i, int j, int k) const { return F(1 + i * i + 2 * j + 3 * k * k); }
    /// The centre of voxel (i, j, k) in scene units (exact for this box).
    glm::vec<3, F> centre(F i, F j, F k) const {
        return {lo.x + (i + F(0.5)) * F(0.5), lo.y + (j + F(0.5)) * F(2), lo.z + (k + F(0.5))};
    }
    F at(const glm::vec<3, F>& p) const {
        auto fetch = [this](int i, int j, int k) { return view.fetch(i, j, k); };
        return brume::grid_trilinear<F>(p, lo, hi, nx, ny, nz, fetch);
    }
};

}  // namespace

TEST_CASE_TEMPLATE("dense_grid_view::fetch reads x fastest", F, float, double) {
    fixture<F> g;
    CHECK(g.view.fetch(0, 0, 0) == g.value(0, 0, 0));
    CHECK(g.view.fetch(3, 0, 0) == g.value(3, 0, 0));
    CHECK(g.view.fetch(1, 1, 0) == g.value(1, 1, 0));
    CHECK(g.view.fetch(2, 1, 7) == g.value(2, 1, 7));
    CHECK(g.values[2 + 4 * (1 + 2 * 7)] == g.value(2, 1, 7));
}

TEST_CASE_TEMPLATE("grid_trilinear reproduces every voxel exactly at its centre", F, float,
                   double) {
    fixture<F> g;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                INFO("voxel ", i, " ", j, " ", k);
                CHECK(g.at(g.centre(F(i), F(j), F(k))) == g.value(i, j, k));
            }
}

TEST_CASE_TEMPLATE("grid_trilinear is linear along each axis between centres", F, float, double) {
    fixture<F> g;
    const F eps = std::numeric_limits<F>::epsilon();
    for (F t : {F(0.125), F(0.25), F(0.5), F(0.75), F(0.875)}) {
        // Along x between voxels 1 and 2 (j = 1, k = 3): v = v1 + t·(v2 − v1).
        const F vx = g.value(1, 1, 3) + t * (g.value(2, 1, 3) - g.value(1, 1, 3));
        CHECK(g.at(g.centre(F(1) + t, F(1), F(3))) == doctest::Approx(vx).epsilon(4 * eps));
        // Along z between voxels 5 and 6: v(k) = 1 + i² + 2j + 3k² is not linear in k, the
        // interpolant is.
        const F vz = g.value(2, 0, 5) + t * (g.value(2, 0, 6) - g.value(2, 0, 5));
        CHECK(g.at(g.centre(F(2), F(0), F(5) + t)) == doctest::Approx(vz).epsilon(4 * eps));
    }
    // Trilinear at the centre of 8 voxels: the mean of the 8.
    F mean = 0;
    for (int k = 3; k <= 4; ++k)
        for (int j = 0; j <= 1; ++j)
            for (int i = 1; i <= 2; ++i) mean += g.value(i, j, k) / F(8);
    CHECK(g.at(g.centre(F(1.5), F(0.5), F(3.5))) == doctest::Approx(mean).epsilon(4 * eps));
}

TEST_CASE_TEMPLATE("grid_trilinear clamps to the edge outside the outermost centres", F, float,
                   double) {
    fixture<F> g;
    // Between the box face and the first centre, and far outside: the edge voxel.
    CHECK(g.at({F(-1), F(1), F(2.5)}) == g.value(0, 0, 0));
    CHECK(g.at({F(-0.8), F(-5), F(-100)}) == g.value(0, 0, 0));
    CHECK(g.at({F(1), F(4), F(10)}) == g.value(3, 1, 7));
    CHECK(g.at({F(1e30), F(1e30), F(1e30)}) == g.value(3, 1, 7));
    CHECK(g.at({-std::numeric_limits<F>::infinity(), F(3), F(9.5)}) == g.value(0, 1, 7));
    // Clamped on one axis, interpolated on the others.
    const F mid = (g.value(3, 0, 4) + g.value(3, 1, 4)) / F(2);
    CHECK(g.at({F(7), F(2), F(6.5)}) == doctest::Approx(mid));
    // NaN reads voxel 0 on its axis, never out of range.
    CHECK(g.at({std::numeric_limits<F>::quiet_NaN(), F(1), F(2.5)}) == g.value(0, 0, 0));
}

TEST_CASE_TEMPLATE("grids with one voxel along an axis are constant along it", F, float, double) {
    const std::vector<F> one = {F(0.75)};
    brume::dense_grid_view<F> single{one.data(), 1, 1, 1};
    auto fetch1 = [&](int i, int j, int k) { return single.fetch(i, j, k); };
    const glm::vec<3, F> lo(F(0)), hi(F(1));
    for (F x : {F(-1), F(0), F(0.3), F(0.5), F(1), F(2)})
        CHECK(brume::grid_trilinear<F>(glm::vec<3, F>(x, F(0.5), x), lo, hi, 1, 1, 1, fetch1) ==
              F(0.75));
    // n < 1 reads as n = 1 (voxel 0 only).
    CHECK(brume::grid_trilinear<F>(glm::vec<3, F>(F(0.9)), lo, hi, 0, -3, 0, fetch1) == F(0.75));
    // 3 × 1 × 2: linear in x and z, constant in y.
    const std::vector<F> v = make_values<F>(3, 1, 2);
    brume::dense_grid_view<F> flat{v.data(), 3, 1, 2};
    auto fetch = [&](int i, int j, int k) { return flat.fetch(i, j, k); };
    for (F y : {F(-3), F(0.1), F(0.5), F(0.9), F(7)}) {
        const glm::vec<3, F> p(F(0.5), y, F(0.25));  // x at voxel 1's centre, z at voxel 0's
        CHECK(brume::grid_trilinear<F>(p, lo, hi, 3, 1, 2, fetch) == F(1 + 1));
    }
    // A flat box (box_min = box_max on y) reads the middle layer.
    const glm::vec<3, F> flat_hi(F(1), F(0), F(1));
    CHECK(brume::grid_trilinear<F>(glm::vec<3, F>(F(0.5), F(5), F(0.25)), lo, flat_hi, 3, 1, 2,
                                   fetch) == F(2));
}

TEST_CASE_TEMPLATE("grid_coordinates maps the box to the unit cube", F, float, double) {
    const glm::vec<3, F> lo(F(-1), F(2), F(0)), hi(F(3), F(4), F(8));
    const glm::vec<3, F> s = brume::grid_coordinates<F>(glm::vec<3, F>(F(0), F(3.5), F(8)), lo, hi);
    CHECK(s.x == F(0.25));
    CHECK(s.y == F(0.75));
    CHECK(s.z == F(1));
    CHECK(brume::grid_coordinates<F>(lo, lo, hi) == glm::vec<3, F>(F(0)));
    // A non-positive span: the middle.
    CHECK(brume::grid_coordinates<F>(glm::vec<3, F>(F(5)), hi, lo) == glm::vec<3, F>(F(0.5)));
}

TEST_CASE_TEMPLATE("dense_grid_view::sample is grid_trilinear at grid_coordinates", F, float,
                   double) {
    fixture<F> g;
    std::uint32_t state = 12345;
    auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return F(state >> 8) / F(1 << 24);
    };
    for (int n = 0; n < 2000; ++n) {
        const glm::vec<3, F> p(F(-1.5) + F(3) * next(), F(-1) + F(6) * next(),
                               F(1) + F(10) * next());
        CHECK(brume::sample_grid_filtered<F>(g.view, p, g.lo, g.hi) ==
              brume::sample_grid_exact<F>(g.view, p, g.lo, g.hi, g.nx, g.ny, g.nz));
        CHECK(brume::sample_grid_exact<F>(g.view, p, g.lo, g.hi, g.nx, g.ny, g.nz) == g.at(p));
    }
}

TEST_CASE_TEMPLATE("dense_grid_view::sample with 8 sub-texel bits rounds the weights", F, float,
                   double) {
    fixture<F> g;
    brume::dense_grid_view<F> hw = g.view;
    hw.subtexel_bits = 8;
    // Exact where every weight is a multiple of 1/256 (centres, a quarter of the way).
    const glm::vec<3, F> c =
        brume::grid_coordinates<F>(g.centre(F(1.25), F(0), F(3.5)), g.lo, g.hi);
    CHECK(hw.sample(c) == g.view.sample(c));
    // A weight of 1/1000 rounds to 0: the lower voxel exactly.
    const glm::vec<3, F> d = brume::grid_coordinates<F>(g.centre(F(1.001), F(1), F(3)), g.lo, g.hi);
    CHECK(hw.sample(d) == g.value(1, 1, 3));
    CHECK(g.view.sample(d) != g.value(1, 1, 3));
    // In general within half a weight step (1/512) times the largest neighbour difference.
    const glm::vec<3, F> e =
        brume::grid_coordinates<F>(g.centre(F(2.3), F(0.7), F(4.1)), g.lo, g.hi);
    const F step = g.value(2, 1, 5) - g.value(2, 0, 4);  // bounds every neighbour difference
    CHECK(std::fabs(hw.sample(e) - g.view.sample(e)) <= F(3) * step / F(512));
    CHECK(hw.sample(e) != g.view.sample(e));
}

TEST_CASE("grid_trilinear and grid_coordinates deduce F from the vectors") {
    const std::vector<float> v = make_values<float>(2, 2, 2);
    brume::dense_grid_view<float> g{v.data(), 2, 2, 2};
    auto fetch = [&](int i, int j, int k) { return g.fetch(i, j, k); };
    const glm::vec3 lo(0.0f), hi(1.0f), p(0.3f, 0.6f, 0.9f);
    CHECK(brume::grid_trilinear(p, lo, hi, 2, 2, 2, fetch) ==
          brume::grid_trilinear<float>(p, lo, hi, 2, 2, 2, fetch));
    const glm::dvec3 s =
        brume::grid_coordinates(glm::dvec3(0.25), glm::dvec3(0.0), glm::dvec3(2.0));
    CHECK(s == glm::dvec3(0.125));
}

TEST_CASE("unorm8_density encodes a density in [0, scale] as round(255 rho / scale), saturating") {
    CHECK(brume::unorm8_density(0.0f, 2.0f) == 0);
    CHECK(brume::unorm8_density(2.0f, 2.0f) == 255);
    CHECK(brume::unorm8_density(1.0f, 2.0f) == 128);  // 127.5 rounds away from zero
    CHECK(brume::unorm8_density(0.5f / 255.0f * 2.0f * 0.99f, 2.0f) == 0);
    CHECK(brume::unorm8_density(-1.0f, 2.0f) == 0);
    CHECK(brume::unorm8_density(5.0f, 2.0f) == 255);
    CHECK(brume::unorm8_density(std::numeric_limits<float>::quiet_NaN(), 2.0f) == 0);
    // Decoded as texel/255·scale (the GPU's UNORM read): within half a step of the density.
    for (int k = 0; k <= 1000; ++k) {
        const float rho = 2.0f * float(k) / 1000.0f;
        const double back = double(brume::unorm8_density(rho, 2.0f)) / 255.0 * 2.0;
        CHECK(std::abs(back - double(rho)) <= 0.5 * 2.0 / 255.0 + 1e-7);
    }
}
