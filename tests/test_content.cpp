// Marching a grid's content: the occupied hull (scenes::occupied_hull, intersect_hull) and the
// content interval (grid_content_interval), natively in float and double.
//
// Contract under test: both cuts are conservative (the grid's trilinear read is 0 at every
// point of a ray outside them) and tight where they claim to be (the content interval starts
// and ends in a cell with content, so a sample within one cell of each end has density); the
// whole box as a hull gives intersect_box's interval; an empty grid has an empty hull.
#include <doctest/doctest.h>

#include <brume/scene_render.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace {

namespace sc = brume::scenes;

template <class F>
using V = glm::vec<3, F>;

/// A grid of mostly empty voxels: a few blobs of density (and single voxels) at random places.
sc::density_grid sparse_grid(std::mt19937_64& rng, int nx, int ny, int nz) {
    sc::density_grid g;
    g.dimensions = {nx, ny, nz};
    g.densities.assign(std::size_t(nx) * ny * nz, 0.0f);
    std::uniform_int_distribution<int> ix(0, nx - 1), iy(0, ny - 1), iz(0, nz - 1), blob(0, 2);
    std::uniform_real_distribution<float> value(0.01f, 2.0f);
    for (int b = 0; b < 3; ++b) {
        const int ci = ix(rng), cj = iy(rng), ck = iz(rng), r = blob(rng);
        for (int k = std::max(0, ck - r); k <= std::min(nz - 1, ck + r); ++k)
            for (int j = std::max(0, cj - r); j <= std::min(ny - 1, cj + r); ++j)
                for (int i = std::max(0, ci - r); i <= std::min(nx - 1, ci + r); ++i)
                    g.densities[std::size_t(i) + std::size_t(nx) * (j + std::size_t(ny) * k)] =
                        value(rng);
    }
    return g;
}

template <class F>
brume::slab_hull<F> hull_as(const brume::slab_hull<double>& h) {
    auto v = [](const glm::dvec3& x) { return V<F>(x); };
    return {v(h.axis_lo), v(h.axis_hi), v(h.sum_lo), v(h.sum_hi), v(h.diff_lo),
            v(h.diff_hi), v(h.odd_lo),  v(h.odd_hi), F(h.all_lo), F(h.all_hi)};
}

template <class F>
struct grid_scene {
    sc::density_grid g;
    V<F> lo, hi;
    brume::dense_grid_view<float> view() const {
        return {g.densities.data(), g.dimensions[0], g.dimensions[1], g.dimensions[2]};
    }
    F density(const V<F>& p) const {
        const V<float> pf(p), lf(lo), hf(hi);
        const auto v = view();
        return F(brume::sample_grid_exact<float>(v, pf, lf, hf, v.nx, v.ny, v.nz));
    }
};

template <class F>
V<F> random_point(std::mt19937_64& rng, F lo, F hi) {
    std::uniform_real_distribution<double> u{double(lo), double(hi)};
    return V<F>(F(u(rng)), F(u(rng)), F(u(rng)));
}

template <class F>
V<F> random_direction(std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    glm::dvec3 d(n(rng), n(rng), n(rng));
    return V<F>(glm::normalize(d));
}

}  // namespace

TEST_CASE_TEMPLATE("the whole box as a hull gives intersect_box's interval", F, float, double) {
    std::mt19937_64 rng(7);
    const V<F> lo(F(-1), F(-0.5), F(-2)), hi(F(1.5), F(0.5), F(2));
    const brume::slab_hull<F> whole = brume::box_hull<F>();
    int hits = 0;
    for (int n = 0; n < 4000; ++n) {
        const brume::ray<F> r{random_point<F>(rng, F(-4), F(4)), random_direction<F>(rng)};
        const auto box = brume::intersect_box(r, lo, hi);
        const auto hull = brume::intersect_hull(r, lo, hi, whole);
        CAPTURE(n);
        // Rays that graze an edge or corner may differ in hit; the rest agree to rounding.
        if (box.hit && box.t_exit - box.t_enter > F(1e-3)) {
            REQUIRE(hull.hit);
            CHECK(std::abs(hull.t_enter - box.t_enter) <= F(1e-4) * (F(1) + std::abs(box.t_enter)));
            CHECK(std::abs(hull.t_exit - box.t_exit) <= F(1e-4) * (F(1) + std::abs(box.t_exit)));
            ++hits;
        }
        if (!box.hit) CHECK_FALSE(hull.hit);
    }
    CHECK(hits > 200);
}

TEST_CASE("an empty grid has an empty hull that no ray hits") {
    sc::density_grid g;
    g.dimensions = {3, 4, 5};
    g.densities.assign(60, 0.0f);
    const brume::slab_hull<double> h = sc::occupied_hull(g);
    CHECK(h.axis_lo.x > h.axis_hi.x);
    const brume::ray<double> through{{0.0, 0.0, -3.0}, {0.0, 0.0, 1.0}};
    CHECK_FALSE(brume::intersect_hull(through, glm::dvec3(-1.0), glm::dvec3(1.0), h).hit);
    // One voxel with density: the hull is around it, within one voxel of its centre.
    g.densities[1 + 3 * (2 + 4 * 3)] = 0.5f;  // voxel (1, 2, 3), centre s = (1/2, 5/8, 7/10)
    const brume::slab_hull<double> one = sc::occupied_hull(g);
    CHECK(one.axis_lo.x == doctest::Approx(0.5 - 1.0 / 3.0 - 1.0 / 1024.0));
    CHECK(one.axis_hi.z == doctest::Approx(0.7 + 0.2 + 1.0 / 1024.0));
    CHECK(one.all_hi == doctest::Approx(0.5 + 0.625 + 0.7 + 1.0 / 3.0 + 0.25 + 0.2 + 1.0 / 1024.0));
}

TEST_CASE_TEMPLATE("occupied_hull contains every point where the grid's read is non-zero", F, float,
                   double) {
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 12; ++trial) {
        grid_scene<F> s{sparse_grid(rng, 9 + trial, 7, 12 - trial / 2), V<F>(F(-1), F(-2), F(0)),
                        V<F>(F(1), F(1), F(3))};
        const brume::slab_hull<F> h = hull_as<F>(sc::occupied_hull(s.g));
        int inside = 0, outside = 0;
        for (int n = 0; n < 3000; ++n) {
            const V<F> p(random_point<F>(rng, F(0), F(1)) * (s.hi - s.lo) + s.lo);
            // A ray of zero length through p hits the hull iff p is inside it.
            const brume::ray<F> at{p - V<F>(F(0), F(0), F(1e-3)), V<F>(F(0), F(0), F(1))};
            const auto b = brume::intersect_hull(at, s.lo, s.hi, h);
            const bool in_hull = b.hit && b.t_enter <= F(1e-3) && b.t_exit >= F(1e-3);
            if (s.density(p) > F(0)) {
                CAPTURE(trial);
                CAPTURE(n);
                CHECK(in_hull);
                ++inside;
            } else if (!in_hull) {
                ++outside;
            }
        }
        // The hull excludes most of the empty box (it would fail if it were the box).
        CHECK(inside > 0);
        CHECK(outside > 300);
    }
}

TEST_CASE_TEMPLATE("grid_content_interval is conservative and ends in cells with content", F, float,
                   double) {
    std::mt19937_64 rng(5);
    int with_content = 0, empty_rays = 0, loose = 0;
    for (int trial = 0; trial < 10; ++trial) {
        const int nx = 6 + trial, ny = 10, nz = 8;
        grid_scene<F> s{sparse_grid(rng, nx, ny, nz), V<F>(F(-1), F(-1), F(-1)),
                        V<F>(F(1), F(2), F(1))};
        const V<F> size = s.hi - s.lo;
        const F cell = std::sqrt(std::pow(size.x / F(nx), F(2)) + std::pow(size.y / F(ny), F(2)) +
                                 std::pow(size.z / F(nz), F(2)));
        auto density = [&](const V<F>& p) { return s.density(p); };
        for (int n = 0; n < 300; ++n) {
            const brume::ray<F> r{random_point<F>(rng, F(-3), F(3)), random_direction<F>(rng)};
            const auto box = brume::intersect_box(r, s.lo, s.hi);
            if (!box.hit) continue;
            const F t0 = std::max(box.t_enter, F(0)), t1 = box.t_exit;
            const auto c = brume::grid_content_interval(r, t0, t1, s.lo, s.hi, nx, ny, nz, density);
            CAPTURE(trial);
            CAPTURE(n);
            // Dense samples along the box interval: none outside the content interval has density.
            const int samples = 2000;
            bool any = false;
            F first = t1, last = t0;
            for (int k = 0; k <= samples; ++k) {
                const F t = t0 + (t1 - t0) * F(k) / F(samples);
                if (density(r.origin + r.direction * t) > F(0)) {
                    any = true;
                    first = std::min(first, t);
                    last = std::max(last, t);
                }
            }
            if (!any) {
                ++empty_rays;
                continue;
            }
            ++with_content;
            REQUIRE(c.hit);
            const F slack = F(1e-4) * (F(1) + t1);
            CHECK(c.t_enter <= first + slack);
            CHECK(c.t_exit >= last - slack);
            CHECK(c.t_enter >= t0 - slack);
            CHECK(c.t_exit <= t1 + slack);
            // Tight: the interval's ends lie within a cell (plus the sampling step) of content,
            // unless the ray grazes a content cell's corner between two samples.
            const F step = (t1 - t0) / F(samples);
            loose += (first - c.t_enter > cell + step) ? 1 : 0;
            loose += (c.t_exit - last > cell + step) ? 1 : 0;
        }
    }
    CHECK(with_content > 100);
    CHECK(empty_rays > 10);
    CHECK(loose <= with_content / 50);
}

TEST_CASE("grid_content_interval: an all-empty grid gives no interval, a full one the whole span") {
    const int n = 5;
    std::vector<float> zeros(n * n * n, 0.0f), ones(n * n * n, 1.0f);
    const glm::dvec3 lo(-1.0), hi(1.0);
    const brume::ray<double> r{{-3.0, 0.1, 0.2}, glm::normalize(glm::dvec3(1.0, 0.05, -0.02))};
    const auto box = brume::intersect_box(r, lo, hi);
    REQUIRE(box.hit);
    for (const std::vector<float>* data : {&zeros, &ones}) {
        const brume::dense_grid_view<float> v{data->data(), n, n, n};
        auto density = [&](const glm::dvec3& p) {
            return double(brume::sample_grid_exact<float>(v, glm::vec3(p), glm::vec3(lo),
                                                          glm::vec3(hi), n, n, n));
        };
        const auto c =
            brume::grid_content_interval(r, box.t_enter, box.t_exit, lo, hi, n, n, n, density);
        if (data == &zeros) {
            CHECK_FALSE(c.hit);
            CHECK(c.t_exit == c.t_enter);
        } else {
            REQUIRE(c.hit);
            CHECK(c.t_enter == box.t_enter);
            CHECK(c.t_exit == doctest::Approx(box.t_exit).epsilon(1e-12));
        }
    }
}
